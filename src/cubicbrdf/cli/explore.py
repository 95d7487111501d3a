"""``cubicbrdf explore``: the explorer in the browser, served on 127.0.0.1 or exported as static files.

    cubicbrdf explore [--port P] [--no-browser] [--bench FILE]
    cubicbrdf explore --export DIR [--bench FILE] [--force]

Serving: the site (:func:`cubicbrdf.explorer.page.site_files`, generated now
from the package's sources) is written to a temporary folder and served by
:class:`cubicbrdf.explorer.server.ExplorerServer` on 127.0.0.1 until Ctrl-C
(exit 130, the temporary folder removed). The URL is printed on stdout;
requests are logged on stderr.

``--export DIR`` writes the same files into DIR, all or nothing: they are
written into a hidden folder beside DIR, which is renamed into place when
complete. DIR must be new, empty, or a previous export (recognised by its
manifest, holding nothing the export did not write); anything else is
refused (exit 2), so no folder of the user's is ever replaced. A previous
export whose files were edited since (their sha256 differs from the
manifest's) is refused too, naming them, unless ``--force`` is given. Also
refused up front, exit 2 naming DIR: the current directory or a folder that
holds it (``--export .``), a mount point, a link loop, a name longer than
the file system takes, and a folder that holds the ``--bench`` file.
``--export`` never opens a browser (``--no-browser`` is accepted and changes
nothing); ``--port`` is refused with it.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import signal
import stat
import sys
import tempfile
import threading
from collections.abc import Mapping
from pathlib import Path

from ._common import UsageError
from ._inputs import Inputs

__all__ = ["register"]

_SIGNALS = {signal.SIGINT, signal.SIGTERM}
_BENCH_MAX_BYTES = 16 << 20  # a bench JSON is tens of kB


def _port(text: str) -> int:
    # ASCII digits only: int() also takes '8_0', '+80', ' 80' and other scripts' digits ('٨٠')
    if not (0 < len(text) <= 5 and all("0" <= c <= "9" for c in text)):
        shown = text if text.lstrip("-").isascii() and text.lstrip("-").isdigit() else repr(text)
        raise argparse.ArgumentTypeError(f"invalid port: {shown} (an integer in 0..65535 in the digits 0-9; "
                                         "0 picks a free one)")
    value = int(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"invalid port: {value} (an integer in 0..65535; 0 picks a free one)")
    return value


def _bench(path: str) -> dict:
    from ..explorer.page import bench_costs

    where = f"cubicbrdf explore: --bench {path!r}"
    try:
        # opened without blocking and checked before reading: a FIFO or a device (/dev/zero) never hangs or fills memory
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except FileNotFoundError:
        raise UsageError(f"{where}: no such file") from None
    except IsADirectoryError:
        raise UsageError(f"{where} is a directory, not a bench JSON file") from None
    except OSError as exc:
        raise UsageError(f"{where}: cannot read it ({exc.strerror or exc})") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode):
        os.close(fd)
        if stat.S_ISDIR(info.st_mode):
            raise UsageError(f"{where} is a directory, not a bench JSON file")
        raise UsageError(f"{where} is not a regular file")
    if info.st_size > _BENCH_MAX_BYTES:
        os.close(fd)
        raise UsageError(f"{where} is {info.st_size:,} bytes; a bench JSON is far smaller "
                         f"(at most {_BENCH_MAX_BYTES:,} read)")
    try:
        with os.fdopen(fd, "rb") as stream:
            text = stream.read(_BENCH_MAX_BYTES + 1).decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{where}: cannot read it ({getattr(exc, 'strerror', None) or exc})") from None
    try:
        doc = json.loads(text)
    except RecursionError:
        raise UsageError(f"{where}: not JSON a bench run writes (nested too deeply)") from None
    except ValueError as exc:
        raise UsageError(f"{where}: not JSON ({exc})") from None
    try:
        return bench_costs(doc)
    except ValueError as exc:
        raise UsageError(f"{where}: {exc}") from None


def _write_tree(files: Mapping[str, bytes], folder: Path) -> None:
    for rel, body in files.items():
        path = folder.joinpath(*rel.split("/"))
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(body)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _edited(folder: Path) -> list[str]:
    """Files of the previous export in ``folder`` whose sha256 is no longer the one its manifest recorded."""
    from ..explorer.page import MANIFEST

    try:
        listed = json.loads((folder / MANIFEST).read_text())["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return []  # is_previous_export has refused such a manifest already
    edited = []
    for rel, digest in sorted(listed.items()):
        path = folder.joinpath(*str(rel).split("/"))
        try:
            if path.is_file() and hashlib.sha256(path.read_bytes()).hexdigest() != digest:
                edited.append(str(rel))
        except OSError:
            edited.append(str(rel))
    return edited


def _check_export_path(where: str, target: str, final: Path) -> None:
    """What the OS would refuse half-way (a link loop, a name too long, a mount point): exit 2 before anything."""
    try:
        os.stat(target)
    except (FileNotFoundError, NotADirectoryError):  # a new folder; a file on the way is named below
        pass
    except OSError as exc:  # ELOOP, ENAMETOOLONG, EACCES, ...
        raise UsageError(f"{where}: {exc.strerror or exc}") from None
    try:
        name_max = os.pathconf(final.parent, "PC_NAME_MAX") if final.parent.is_dir() else 255
    except (OSError, ValueError):
        name_max = 255
    if len(os.fsencode(final.name)) > name_max:
        raise UsageError(f"{where}: the name is {len(os.fsencode(final.name))} bytes long; this file system takes "
                         f"at most {name_max}")
    if final.is_dir() and os.path.ismount(final):
        raise UsageError(f"{where} is a mount point; an export replaces its folder, so give a folder inside it")
    here = Path(os.path.realpath(os.getcwd()))
    if final == here or final in here.parents:
        raise UsageError(f"{where} is the current directory or holds it; give a new folder (an export replaces "
                         "its folder whole)")


def _export(files: Mapping[str, bytes], target: str, force: bool = False, inputs: Inputs | None = None) -> Path:
    """Write ``files`` as the folder ``target``, all or nothing (module docstring)."""
    from ..explorer.page import is_previous_export

    where = f"cubicbrdf explore: --export {target!r}"
    if target.strip() == "":
        raise UsageError(f"{where}: not a directory name")
    final = Path(os.path.realpath(target))  # through a symbolic link, to the folder it names
    _check_export_path(where, target, final)
    if inputs is not None:
        inputs.check_folder(target, "--export")
    replacing = False
    if final.exists() and not final.is_dir():
        raise UsageError(f"{where} exists and is not a directory")
    if final.is_dir() and any(final.iterdir()):
        ok, why = is_previous_export(final)
        if not ok:
            raise UsageError(f"{where} is not empty and not a previous export: {why}; "
                             "give a new or empty directory, or a folder that explore --export wrote")
        edited = _edited(final)
        shown = ", ".join(edited[:3]) + (f" and {len(edited) - 3} more" if len(edited) > 3 else "")
        if edited and force:
            print(f"cubicbrdf explore: --force: replacing {len(edited)} edited file(s) of the previous export "
                  f"({shown})", file=sys.stderr)
        elif edited:
            raise UsageError(f"{where} is a previous export with files changed since it was written ({shown}); "
                             "replacing it would lose those changes: --force replaces them")
        replacing = True
    if not final.parent.is_dir():
        parent = str(Path(target).parent)
        raise UsageError(f"{where}: {parent!r} is not a directory" if final.parent.exists()
                         else f"{where}: folder {parent!r} does not exist")
    try:
        stage = Path(tempfile.mkdtemp(prefix=f".{final.name[:24]}.", suffix=".part", dir=final.parent))
    except OSError as exc:
        raise UsageError(f"{where}: cannot write in {str(final.parent)!r} ({exc.strerror})") from None
    backup = None
    try:
        _write_tree(files, stage)
        os.chmod(stage, 0o777 & ~_umask())
        block = threading.current_thread() is threading.main_thread()
        if block:
            signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
        try:
            if replacing:
                backup = final.with_name(f".{final.name[:24]}.{os.urandom(4).hex()}.old")
                os.rename(final, backup)
            try:
                os.rename(stage, final)  # onto a missing or empty folder: atomic
            except BaseException:
                if backup is not None:
                    os.rename(backup, final)
                    backup = None
                raise
        finally:
            if block:
                signal.pthread_sigmask(signal.SIG_UNBLOCK, _SIGNALS)
    except OSError as exc:
        raise OSError(exc.errno, f"--export {target!r}: {exc.strerror or exc}") from None
    finally:
        if stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
        if backup is not None:
            shutil.rmtree(backup, ignore_errors=True)
    return final


class _LogWriter:
    """The request log on a stream, written by one thread of its own from a bounded queue.

    Request threads only enqueue (never block): each line is written whole by
    the writer thread, so lines from several requests never interleave, and a
    slow stream (a terminal scrolled back, a full pipe) cannot stall the
    server. When ``capacity`` lines are waiting, new ones are dropped and
    counted; the count is written as a line of its own once the stream
    catches up.
    """

    def __init__(self, stream, capacity: int = 1000) -> None:
        import queue

        self._stream = stream
        self._queue: queue.Queue[str | None] = queue.Queue(maxsize=capacity)
        self._full = queue.Full
        self._dropped = 0
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name="cubicbrdf-explore-log", daemon=True)
        self._thread.start()

    def __call__(self, line: str) -> None:
        try:
            self._queue.put_nowait(line)
        except self._full:
            with self._lock:
                self._dropped += 1

    def _run(self) -> None:
        while True:
            line = self._queue.get()
            if line is None:
                return
            with self._lock:
                dropped, self._dropped = self._dropped, 0
            try:
                if dropped:
                    self._stream.write(f"cubicbrdf explore: {dropped} log line(s) dropped (stderr was too slow)\n")
                self._stream.write(line + "\n")
                self._stream.flush()
            except (OSError, ValueError):  # a closed or broken stream: the server goes on without its log
                pass

    def close(self, timeout: float = 1.0) -> None:
        """Write what is queued (for at most ``timeout`` seconds), then stop."""
        try:
            self._queue.put(None, timeout=timeout)
        except self._full:
            return
        self._thread.join(timeout)


def _cmd_explore(args: argparse.Namespace) -> int:
    from ..explorer.page import site_files

    if args.export is not None and args.port is not None:
        raise UsageError("cubicbrdf explore: --port has no effect with --export (an export is not served)")
    if args.force and args.export is None:
        raise UsageError("cubicbrdf explore: --force replaces edited files of a previous export; it needs --export")
    bench = _bench(args.bench) if args.bench is not None else None
    files = site_files(bench)
    if args.export is not None:
        inputs = Inputs("cubicbrdf explore")
        if args.bench is not None:
            inputs.add(args.bench, "--bench")
        _export(files, args.export, force=args.force, inputs=inputs)
        size = sum(len(b) for b in files.values())
        print(f"wrote the explorer ({len(files)} files, {size / 1e6:.1f} MB) to {args.export}; "
              f"it works from any static web server", file=sys.stderr)
        return 0
    from ..explorer.server import ExplorerServer

    with tempfile.TemporaryDirectory(prefix="cubicbrdf-explore-") as root:
        _write_tree(files, Path(root))
        port = 0 if args.port is None else args.port
        log = _LogWriter(sys.stderr)
        try:
            server = ExplorerServer(root, port, log=log)
        except OSError as exc:
            log.close()
            raise UsageError(f"cubicbrdf explore: --port {port}: cannot listen on 127.0.0.1:{port} "
                             f"({exc.strerror or exc})") from None
        try:
            print(f"cubicbrdf explore: serving on {server.url} (Ctrl-C stops)", flush=True)
            if not args.no_browser:
                import webbrowser

                if not webbrowser.open(server.url):
                    print("cubicbrdf explore: no browser could be started; open the URL above", file=sys.stderr)
            server.serve_forever()
        finally:
            server.server_close()
            log.close()
    return 0  # pragma: no cover - serve_forever returns only when shut down from another thread


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``explore`` subcommand."""
    p = sub.add_parser("explore", help="the lobe models live in the browser (three.js views, plots, errors)",
                       description="Serve the explorer on 127.0.0.1, or write it as static files (docs/explorer.md).")
    p.add_argument("--port", type=_port, default=None, metavar="P",
                   help="TCP port on 127.0.0.1 (default 0: any free port)")
    p.add_argument("--no-browser", action="store_true", help="print the URL only; do not open a browser")
    p.add_argument("--export", default=None, metavar="DIR",
                   help="write the page as static files into DIR (new, empty, or a previous export) and exit")
    p.add_argument("--force", action="store_true",
                   help="with --export: replace a previous export even where its files were edited since")
    p.add_argument("--bench", default=None, metavar="FILE",
                   help="a `cubicbrdf bench` JSON: show its measured GL cost of each model")
    p.set_defaults(func=_cmd_explore)
