"""The coefficient table: contents equal the closed forms, files round-trip exactly."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cubicbrdf import (
    coefficient_table,
    cubic_coefficients,
    cubic_stable_coefficients,
    split_gap,
    split_point,
    table_row,
    tail_coefficients,
    tail_stable_coefficients,
)
from cubicbrdf.tables import TABLE_COLUMNS, load_table, save_table


def test_table_has_one_row_per_integer_n_and_documented_columns():
    table = coefficient_table(256)
    assert table.shape == (256,)
    assert list(table.dtype.names) == list(TABLE_COLUMNS)
    assert np.array_equal(table["n"], np.arange(1, 257))
    assert all(table.dtype[name] == np.float64 for name in table.dtype.names)


@pytest.mark.parametrize("n", [1, 2, 7, 25, 100, 256])
def test_lookup_gives_the_closed_form(n):
    row = table_row(coefficient_table(256), n)
    expected = {"n": n, "q": split_point(n), "s": split_gap(n)}
    for part in (cubic_coefficients, cubic_stable_coefficients, tail_coefficients, tail_stable_coefficients):
        expected.update(part(n)._asdict())
    assert row == {k: float(v) for k, v in expected.items()}


def test_lookup_outside_the_table():
    with pytest.raises(KeyError, match="n=300 is not in the table"):
        table_row(coefficient_table(10), 300)


@pytest.mark.parametrize("fmt", ["csv", "json", "npy"])
def test_round_trip_is_exact(tmp_path, fmt):
    table = coefficient_table(64)
    path = save_table(table, tmp_path / f"t.{fmt}")
    back = load_table(path)
    assert back.dtype.names == table.dtype.names
    for name in table.dtype.names:
        assert np.array_equal(back[name], table[name])
    assert not list(tmp_path.glob("*.part"))


def test_json_documents_its_columns(tmp_path):
    doc = json.loads(save_table(coefficient_table(3), tmp_path / "t.json").read_text())
    assert doc["columns"] == TABLE_COLUMNS and len(doc["rows"]) == 3


@pytest.mark.parametrize("bad, exc", [(0, ValueError), (-5, ValueError), (2.5, TypeError), ("9", TypeError)])
def test_bad_n_max(bad, exc):
    with pytest.raises(exc, match="n_max"):
        coefficient_table(bad)


def test_unknown_format_leaves_nothing(tmp_path):
    with pytest.raises(ValueError, match="unknown format 'txt'"):
        save_table(coefficient_table(3), tmp_path / "t.txt")
    assert not list(tmp_path.iterdir())
