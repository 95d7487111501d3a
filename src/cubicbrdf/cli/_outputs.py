"""All-or-nothing output files for the subcommands.

A command that writes files declares every one of them *before* it computes
anything (:meth:`Outputs.reserve`): each is checked (not a folder, its
folder exists, it is a regular file or does not exist yet) and a hidden
temporary file is created beside it, which proves the folder is writable.
The command then writes each output to its temporary name and, when all of
them are written, :meth:`Outputs.commit` renames them into place together.

Guarantees (docs/reliability.md):

- A failure, SIGINT or SIGTERM before the commit leaves every pre-existing
  file byte for byte as it was, and no temporary file behind.
- The commit renames the files with SIGINT and SIGTERM blocked. A signal
  that came while the outputs were written makes the commit roll back; one
  that comes during the renames is handled right after them. If a rename
  fails, the files already renamed are put back (old contents restored from
  hard links taken just before).
- A symbolic link given as an output is written *through*: its target is
  replaced and the link stays. FIFOs, devices and sockets are refused (exit
  2): cubicbrdf writes regular files only, and never replaces a special file.
- A new file gets the mode ``0o666 & ~umask``; a replaced file keeps its mode.

SIGKILL and power loss are out of scope (no fsync).
"""

from __future__ import annotations

import os
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path

from ._common import UsageError

__all__ = ["OutputError", "Outputs"]

_SIGNALS = {signal.SIGINT, signal.SIGTERM}


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _kind(mode: int) -> str:
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


class OutputError(OSError):
    """A failure writing an output; its text names the option and the path the user gave."""

    def __str__(self) -> str:
        return str(self.strerror)


_PROBE_BYTES = 1 << 16


def _errno_of(exc: BaseException | None) -> int | None:
    """The first errno along an exception's chain of causes."""
    seen = 0
    while exc is not None and seen < 8:
        if isinstance(exc, OSError) and exc.errno:
            return exc.errno
        exc, seen = exc.__cause__ or exc.__context__, seen + 1
    return None


def _probe(tmp: Path) -> int | None:
    """The errno of one more write (and flush) at the end of ``tmp``: what the file system says now."""
    try:
        with open(tmp, "ab") as fh:
            fh.write(b"\0" * _PROBE_BYTES)
            fh.flush()
            os.fsync(fh.fileno())
    except OSError as exc:
        return exc.errno or None
    return None


def _reason(exc: BaseException, tmp: Path, shown: Path) -> tuple[int | None, str]:
    """The errno and the one-line reason of a failed write, in the user's words (their path, not ours)."""
    if isinstance(exc, OSError) and exc.errno and exc.strerror:
        return exc.errno, str(exc.strerror)
    code = _errno_of(exc) or _probe(tmp)
    if code is not None:
        return code, os.strerror(code)
    text = " ".join(str(exc).split()).replace(str(tmp), str(shown)).replace(tmp.name, shown.name)
    return None, text or type(exc).__name__


class _Entry:
    __slots__ = ("final", "tmp", "backup", "mode", "shown", "option")

    def __init__(self, final: Path, tmp: Path, mode: int, shown: Path, option: str) -> None:
        self.final, self.tmp, self.mode, self.shown, self.option = final, tmp, mode, shown, option
        self.backup: Path | None = None


class Outputs:
    """The output files of one command, written together or not at all.

    Parameters
    ----------
    prog : str
        The command's name for messages (``"cubicbrdf render"``).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> with Outputs("demo") as out:
    ...     a = out.reserve(folder / "a.txt", "-o")
    ...     _ = out.write(a, lambda tmp: tmp.write_text("A"))
    ...     written = out.commit()
    >>> [p.name for p in written], (folder / "a.txt").read_text()
    (['a.txt'], 'A')
    """

    def __init__(self, prog: str) -> None:
        self.prog = prog
        self._entries: dict[Path, _Entry] = {}
        self._dirs: list[Path] = []
        self._made: list[Path] = []
        self._committed = False

    # -- declaring ------------------------------------------------------------------------------------
    def reserve(self, path: str | os.PathLike, option: str) -> Path:
        """Check ``path`` as the value of ``option`` and hold a temporary file beside it.

        Returns the path to pass to :meth:`write` (the link's target when
        ``path`` is a symbolic link). Raises :class:`UsageError` (exit 2)
        naming ``option`` and ``path`` when it cannot be written.
        """
        shown = Path(path)
        where = f"{self.prog}: {option} {str(path)!r}"
        if str(shown) in ("", ".") or shown.name in ("", ".", "..") or str(path).endswith(os.sep):
            raise UsageError(f"{where}: not a file name")
        final = Path(os.path.realpath(shown))  # through symbolic links, to the file they name
        try:
            st = os.stat(final)
        except FileNotFoundError:
            st = None
        except OSError as exc:
            raise UsageError(f"{where}: {exc.strerror}") from None
        if st is not None:
            if stat.S_ISDIR(st.st_mode):
                raise UsageError(f"{where} is a directory")
            if not stat.S_ISREG(st.st_mode):
                raise UsageError(f"{where} is {_kind(st.st_mode)}; cubicbrdf writes regular files only")
        if final in self._entries:
            raise UsageError(f"{where}: the same file is already the output of {self._entries[final].shown}")
        folder = final.parent
        if not folder.is_dir():
            if shown.is_symlink():
                raise UsageError(f"{where} is a link to {str(final)!r}, whose folder does not exist")
            raise UsageError(f"{where}: folder {str(shown.parent)!r} does not exist")
        mode = stat.S_IMODE(st.st_mode) if st is not None else 0o666 & ~_umask()
        try:
            # short: a name the file system takes must stay takeable with our prefix and suffix
            fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{final.stem[:24]}.", suffix=f".part{final.suffix[:16]}")
        except OSError as exc:
            raise UsageError(f"{where}: cannot write in folder {str(folder)!r} ({exc.strerror})") from None
        os.close(fd)
        self._entries[final] = _Entry(final, Path(tmp), mode, shown, option)
        return final

    def reserve_folder(self, folder: str | os.PathLike, option: str) -> Path:
        """Check ``folder`` (created if missing) and return a hidden staging folder inside it.

        Files written into the staging folder are committed to ``folder``
        under the same names by :meth:`adopt`.
        """
        target = Path(folder)
        where = f"{self.prog}: {option} {str(target)!r}"
        if target.exists() and not target.is_dir():
            raise UsageError(f"{where} must name a directory, got a file")
        missing = [p for p in (target, *target.parents) if not p.exists()]
        try:
            target.mkdir(parents=True, exist_ok=True)
            self._made.extend(missing)  # removed again (when empty) if nothing is committed
            stage = Path(tempfile.mkdtemp(prefix=".cubicbrdf-", dir=target))
        except OSError as exc:
            raise UsageError(f"{where}: cannot write there ({exc.strerror})") from None
        self._dirs.append(stage)
        return stage

    def adopt(self, staged: Path, option: str) -> Path:
        """Take a file written in a staging folder as an output of the folder above it."""
        final = self.reserve(staged.parent.parent / staged.name, option)
        os.replace(staged, self._entries[final].tmp)
        return final

    # -- writing --------------------------------------------------------------------------------------
    def write(self, final: Path, write: Callable[[Path], object]) -> Path:
        """Run ``write(tmp)`` for the reserved output ``final``.

        A failure to write (an ``OSError``, or the ``RuntimeError`` an
        encoder such as OpenEXR raises) is raised again as an
        :class:`OutputError` naming the option and the path the user gave,
        never the temporary name, with the operating system's reason: the
        error's own errno, or, for an error that carries none (numpy's
        ``"12288 requested and 992 written"``, OpenEXR's message), the
        errno of one more write into the temporary file (``No space left on
        device``, ``File too large``, ...); failing that, the error's text
        with the temporary name replaced by the user's path.
        """
        entry = self._entries[final]
        try:
            write(entry.tmp)
        except (OSError, RuntimeError) as exc:
            code, reason = _reason(exc, entry.tmp, entry.shown)
            raise OutputError(code, f"{entry.option} {str(entry.shown)!r}: {reason}") from None
        return final

    # -- committing -----------------------------------------------------------------------------------
    def commit(self) -> list[Path]:
        """Rename every temporary file into place, all or none; return the paths as the user gave them.

        Raises ``InterruptedError`` (after the signal's own handler, which
        normally raises first) if SIGINT or SIGTERM came while the outputs
        were written: then nothing is committed.
        """
        entries = list(self._entries.values())
        block = threading.current_thread() is threading.main_thread()
        done: list[_Entry] = []
        interrupted = False
        try:
            if block:
                signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
                # an ignored signal (nohup, a background job) is pending too, but is no interrupt
                handled = {sig for sig in _SIGNALS if signal.getsignal(sig) is not signal.SIG_IGN}
                interrupted = bool(signal.sigpending() & handled)
            if not interrupted:
                for entry in entries:
                    os.chmod(entry.tmp, entry.mode)
                try:
                    for entry in entries:
                        if entry.final.exists():
                            entry.backup = entry.final.with_name(f".cubicbrdf-{os.urandom(6).hex()}.old")
                            try:
                                os.link(entry.final, entry.backup)
                            except OSError:  # no hard links on this file system: a copy
                                shutil.copy2(entry.final, entry.backup)
                        done.append(entry)  # before the rename: an interrupt right after it still rolls back
                        os.replace(entry.tmp, entry.final)
                except BaseException:
                    for entry in reversed(done):
                        if entry.backup is not None:
                            os.replace(entry.backup, entry.final)
                        elif not entry.tmp.exists():  # renamed into place: it was new, so it goes
                            entry.final.unlink(missing_ok=True)
                    raise
                self._committed = True
        finally:
            self._cleanup()
            if block:
                signal.pthread_sigmask(signal.SIG_UNBLOCK, _SIGNALS)  # a pending handled signal is raised here
        if interrupted:
            raise InterruptedError("interrupted before the outputs were written; every old file is as it was")
        return [entry.shown for entry in entries]

    def _cleanup(self) -> None:
        for entry in self._entries.values():
            entry.tmp.unlink(missing_ok=True)
            if entry.backup is not None:
                entry.backup.unlink(missing_ok=True)
        for stage in self._dirs:
            for child in stage.iterdir() if stage.is_dir() else ():
                child.unlink(missing_ok=True)
            try:
                stage.rmdir()
            except OSError:
                pass
        if not self._committed:
            for made in self._made:  # the deepest first: each goes only if empty
                try:
                    made.rmdir()
                except OSError:
                    pass
        self._entries.clear()
        self._dirs.clear()
        self._made.clear()

    def __enter__(self) -> Outputs:
        return self

    def __exit__(self, *exc: object) -> None:
        self._cleanup()  # nothing committed: every old file stays as it was
