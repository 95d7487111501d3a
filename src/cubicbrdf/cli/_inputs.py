"""The input files of a command, so that none of its outputs can replace one of them.

``render --scene m/map.json -o m/ok8.png`` once replaced the scene's own
exponent map with the render (and the next render failed); ``--metrics
scene.json`` replaced the scene. Every subcommand that reads files declares
them here (:meth:`Inputs.add`, :func:`scene_inputs` for a scene file and the
meshes and exponent maps it names) and checks each output against them
before anything is written (:meth:`Inputs.check`, :meth:`Inputs.check_folder`):
an output that *is* an input is refused, exit 2, naming the option, the path
and the input.

"Is" means the same file: the same device and inode where the output
exists (so a symbolic or a hard link to an input is caught too), otherwise
the same path once every symbolic link is resolved.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ._common import UsageError
from ._outputs import Outputs

__all__ = ["GuardedOutputs", "Inputs", "scene_inputs"]

_SCENE_SUFFIXES = (".toml", ".json")
_MAX_SCENE_BYTES = 16 << 20  # as the scene loader: a larger file is refused there, by name


def _identity(path: Path) -> tuple[int, int] | None:
    try:
        st = os.stat(path)  # through symbolic links
    except (OSError, ValueError):  # missing, unreadable, a NUL in the name
        return None
    return st.st_dev, st.st_ino


def _real(path: Path) -> str:
    try:
        return os.path.realpath(path)
    except (OSError, ValueError):
        return os.path.abspath(path)


class Inputs:
    """The files one command reads.

    Parameters
    ----------
    prog : str
        The command's name for messages (``"cubicbrdf render"``).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> (folder / "scene.json").write_text("{}")
    2
    >>> inputs = Inputs("demo")
    >>> inputs.add(folder / "scene.json", "the scene file")
    >>> inputs.check(folder / "out.json", "--metrics")
    >>> inputs.check(folder / "scene.json", "--metrics")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cubicbrdf.cli._common.UsageError: demo: --metrics '...scene.json' is the scene file of this command...
    """

    def __init__(self, prog: str) -> None:
        self.prog = prog
        self._files: list[tuple[str, Path, tuple[int, int] | None, str]] = []

    def add(self, path: str | os.PathLike, what: str) -> None:
        """Declare ``path`` an input; ``what`` says which (``"the scene file"``, ``"--bench"``)."""
        p = Path(path)
        self._files.append((what, p, _identity(p), _real(p)))

    def _same(self, path: Path) -> tuple[str, Path] | None:
        ident, real = _identity(path), _real(path)
        for what, shown, their_ident, their_real in self._files:
            if (ident is not None and ident == their_ident) or real == their_real:
                return what, shown
        return None

    def check(self, path: str | os.PathLike, option: str) -> None:
        """Raise :class:`UsageError` if the output ``path`` of ``option`` is one of the inputs."""
        found = self._same(Path(path))
        if found is not None:
            what, shown = found
            same = "" if str(shown) == str(path) else f" ({str(shown)!r})"
            raise UsageError(f"{self.prog}: {option} {str(path)!r} is {what}{same} of this command; writing it would "
                             "replace what the command reads: give another output path")

    def check_folder(self, folder: str | os.PathLike, option: str) -> None:
        """Raise :class:`UsageError` if an input lies in ``folder`` (an output folder that is replaced whole)."""
        top = _real(Path(folder))
        for what, shown, _, real in self._files:
            if real == top or real.startswith(top.rstrip(os.sep) + os.sep):
                raise UsageError(f"{self.prog}: {option} {str(folder)!r} holds {what} {str(shown)!r}, an input of "
                                 "this command; give another folder")


class GuardedOutputs(Outputs):
    """:class:`~cubicbrdf.cli._outputs.Outputs` that refuse any output which is one of ``inputs``.

    Every path reserved (files, and folders with :meth:`reserve_folder`) is
    checked against the inputs first, so a command that writes through it
    cannot replace what it reads.
    """

    def __init__(self, prog: str, inputs: Inputs) -> None:
        super().__init__(prog)
        self.inputs = inputs

    def reserve(self, path: str | os.PathLike, option: str) -> Path:
        self.inputs.check(path, option)
        return super().reserve(path, option)

    def reserve_folder(self, folder: str | os.PathLike, option: str) -> Path:
        self.inputs.check_folder(folder, option)
        return super().reserve_folder(folder, option)


def scene_inputs(spec: str) -> list[tuple[Path, str]]:
    """The files the scene ``spec`` reads: the scene file, and the meshes and exponent-map PNGs it names.

    A built-in scene reads none. A file that cannot be read or parsed gives
    itself only (the scene loader reports what is wrong with it). Paths in
    the file are relative to its folder, as the loader takes them.

    Examples
    --------
    >>> scene_inputs("spheres")
    []
    """
    path = Path(spec)
    if path.suffix.lower() not in _SCENE_SUFFIXES:
        return []
    found = [(path, "the scene file")]
    try:
        if not path.is_file() or path.stat().st_size > _MAX_SCENE_BYTES:
            return found
        text = path.read_bytes().decode("utf-8-sig")
        if path.suffix.lower() == ".toml":
            import tomllib

            doc = tomllib.loads(text)
        else:
            doc = json.loads(text)
    except (OSError, ValueError, RecursionError):  # the loader says what is wrong, by name
        return found
    objects = doc.get("objects") if isinstance(doc, dict) else None
    for i, obj in enumerate(objects if isinstance(objects, list) else ()):
        if not isinstance(obj, dict):
            continue
        named = [("file", f"the mesh objects[{i}].file")]
        emap = obj.get("exponent_map")
        if isinstance(emap, dict) and isinstance(emap.get("file"), str):
            found.append((_relative(path, emap["file"]), f"the exponent map objects[{i}].exponent_map.file"))
        for key, what in named:
            if isinstance(obj.get(key), str):
                found.append((_relative(path, obj[key]), what))
    return found


def _relative(scene: Path, file: str) -> Path:
    p = Path(file)
    return p if p.is_absolute() else scene.parent / p
