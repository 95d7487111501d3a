"""Coefficient tables for integer exponents: the paper's "constant memory" table.

The paper proposes precomputing the cubic's coefficients for every exponent
in use and keeping them in a table in constant memory. One row per integer n
in [1, n_max], all float64, with these columns (:data:`TABLE_COLUMNS`):

=========  ==================================================================
column     meaning
=========  ==================================================================
n          specular exponent
q          split point :math:`0.5^{1/n}`
s          gap :math:`1 - q`
a b c d    the paper's cubic :math:`a x^3 + b x^2 + c x + d` (monomial form)
inv_s      :math:`1/s`: the stable cubic's scale, :math:`t = (1 - x)/s`
h1 h2      the stable cubic :math:`x (1 + t (H_1 + t H_2))`
A B        the paper's tail :math:`x / (A - B x)` (monomial form)
alpha beta the stable tail :math:`x / (\\alpha + \\beta (1 - x))`
=========  ==================================================================

Every entry is exactly the closed form of :mod:`cubicbrdf.coefficients`
evaluated at that n; :func:`table_row` looks one up.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from ._checks import check_choice, check_positive_int
from .coefficients import (
    cubic_coefficients,
    cubic_stable_coefficients,
    split_gap,
    split_point,
    tail_coefficients,
    tail_stable_coefficients,
)

__all__ = ["TABLE_COLUMNS", "TABLE_FORMATS", "coefficient_table", "load_table", "save_table", "table_row"]

TABLE_COLUMNS: dict[str, str] = {
    "n": "specular exponent (integer)",
    "q": "split point 0.5**(1/n), where x**n = 1/2",
    "s": "gap 1 - q, computed as -expm1(-ln 2 / n)",
    "a": "paper's cubic, coefficient of x**3",
    "b": "paper's cubic, coefficient of x**2",
    "c": "paper's cubic, coefficient of x",
    "d": "paper's cubic, constant term (0)",
    "inv_s": "stable cubic: t = (1 - x) * inv_s",
    "h1": "stable cubic x*(1 + t*(h1 + t*h2)), coefficient of t",
    "h2": "stable cubic x*(1 + t*(h1 + t*h2)), coefficient of t**2",
    "A": "paper's tail x / (A - B x)",
    "B": "paper's tail x / (A - B x)",
    "alpha": "stable tail x / (alpha + beta*(1 - x)), alpha = A - B",
    "beta": "stable tail x / (alpha + beta*(1 - x)), beta = B",
}

TABLE_FORMATS = ("csv", "json", "npy")

_DTYPE = np.dtype([(name, np.float64) for name in TABLE_COLUMNS])


def coefficient_table(n_max: int = 256) -> np.ndarray:
    """Build the coefficient table for n = 1, 2, ..., ``n_max``.

    Parameters
    ----------
    n_max : int, default 256
        Largest exponent, >= 1.

    Returns
    -------
    numpy.ndarray
        Structured array of ``n_max`` rows with the fields of
        :data:`TABLE_COLUMNS`, all float64.

    Examples
    --------
    >>> table = coefficient_table(4)
    >>> table["n"].tolist()
    [1.0, 2.0, 3.0, 4.0]
    >>> float(table[0]["c"]), float(table[0]["alpha"])
    (1.0, 1.0)
    """
    n_max = check_positive_int(n_max, "n_max", minimum=1, maximum=10_000_000)
    n = np.arange(1, n_max + 1, dtype=np.float64)
    table = np.zeros(n_max, dtype=_DTYPE)
    columns = {"n": n, "q": split_point(n), "s": split_gap(n)}
    columns.update(cubic_coefficients(n)._asdict())
    columns.update(cubic_stable_coefficients(n)._asdict())
    columns.update(tail_coefficients(n)._asdict())
    columns.update(tail_stable_coefficients(n)._asdict())
    for name in TABLE_COLUMNS:
        table[name] = columns[name]
    return table


def table_row(table: np.ndarray, n: Any) -> dict[str, float]:
    """Look up the row of integer exponent ``n`` as a dict of floats.

    Examples
    --------
    >>> row = table_row(coefficient_table(30), 25)
    >>> row["n"], round(row["q"], 6)
    (25.0, 0.972655)
    """
    matches = np.flatnonzero(table["n"] == n)
    if matches.size == 0:
        lo, hi = table["n"].min(), table["n"].max()
        raise KeyError(f"n={n!r} is not in the table (integers {lo:g} to {hi:g})")
    return {name: float(table[matches[0]][name]) for name in table.dtype.names}


def _fmt(value: float) -> str:
    return repr(float(value))  # shortest repr round-trips float64 exactly


def save_table(table: np.ndarray, path: str | os.PathLike, fmt: str | None = None) -> Path:
    """Write ``table`` as csv, json or npy (by ``fmt`` or the file extension).

    The file is written to a temporary name and renamed, so a failure leaves
    no partial file behind. csv and json keep every float64 exactly.
    """
    path = Path(path)
    fmt = check_choice(fmt if fmt is not None else path.suffix.lstrip("."), TABLE_FORMATS, what="format")
    tmp = path.with_name(path.name + ".part")
    try:
        if fmt == "npy":
            with open(tmp, "wb") as fh:
                np.save(fh, table)
        elif fmt == "csv":
            with open(tmp, "w", newline="") as fh:
                writer = csv.writer(fh)
                writer.writerow(table.dtype.names)
                for row in table:
                    writer.writerow([_fmt(v) for v in row])
        else:
            doc = {
                "columns": {name: TABLE_COLUMNS.get(name, "") for name in table.dtype.names},
                "rows": [{name: float(row[name]) for name in table.dtype.names} for row in table],
            }
            tmp.write_text(json.dumps(doc, indent=1) + "\n")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def load_table(path: str | os.PathLike) -> np.ndarray:
    """Read a table written by :func:`save_table` back into a structured array."""
    path = Path(path)
    fmt = check_choice(path.suffix.lstrip("."), TABLE_FORMATS, what="format")
    if fmt == "npy":
        return np.load(path, allow_pickle=False)
    if fmt == "csv":
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
        names, body = rows[0], rows[1:]
        values = [tuple(float(v) for v in r) for r in body]
    else:
        doc = json.loads(path.read_text())
        names = list(doc["columns"])
        values = [tuple(r[name] for name in names) for r in doc["rows"]]
    return np.array(values, dtype=np.dtype([(name, np.float64) for name in names]))
