r"""A small static file server for the explorer, on the loopback interface only.

:class:`ExplorerServer` serves the files of one folder (the site that
:func:`cubicbrdf.explorer.page.site_files` makes) to a browser on the same
machine. It is the standard library's :class:`http.server.ThreadingHTTPServer`
with the defences a local tool needs:

- it binds ``127.0.0.1`` and nothing else (no other address can be given);
- it answers ``GET`` and ``HEAD`` only: other known methods get 405 with
  ``Allow: GET, HEAD``, unknown ones 501;
- a request path must be plain: ``/``-separated segments of printable
  characters, no ``.`` or ``..`` segment, no empty segment, no backslash, no
  NUL, no segment that holds a ``/`` or ``%`` once decoded (so ``%2e%2e``,
  ``%2f``, ``%252e`` and the like are refused), and the file it names, after
  symbolic links are resolved, must be a regular file inside the root;
  everything else is 404 (the server never says why, and never lists a folder);
- the ``Host`` header must name the loopback address or ``localhost`` (a
  defence against DNS rebinding: a web page elsewhere cannot read the server
  through a name of its own);
- each request has a deadline (``timeout`` seconds from the moment its
  connection is accepted to the end of its headers, whatever the client
  dribbles), one request per
  connection (HTTP/1.0), and at most ``max_connections`` connections are
  served at once (more are closed at once), so slow or malformed clients
  cannot hang it or exhaust it;
- responses carry ``X-Content-Type-Options: nosniff``, ``Cache-Control:
  no-store`` and a content type from a fixed table (``.js`` is
  ``text/javascript``, as ES modules require).

The server never prints: each request's line goes to the ``log`` callback
when one is given, with its control characters escaped as ``\xNN`` (as
http.server's own log does).

Public objects: :class:`ExplorerServer`, :data:`CONTENT_TYPES`, :func:`escape_controls`,
:func:`resolve_request_path`.
"""

from __future__ import annotations

import email.utils
import http.server
import io
import os
import socket
import stat
import threading
import time
import urllib.parse
from collections.abc import Callable
from pathlib import Path

__all__ = ["CONTENT_TYPES", "ExplorerServer", "escape_controls", "resolve_request_path"]

HOST = "127.0.0.1"

CONTENT_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".mjs": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".json": "application/json",
    ".png": "image/png",
    ".svg": "image/svg+xml",
    ".md": "text/markdown; charset=utf-8",
    ".txt": "text/plain; charset=utf-8",
}
"""Content type by file suffix; any other suffix is served as ``application/octet-stream``."""

_ALLOWED_HOSTS = ("127.0.0.1", "localhost")


def resolve_request_path(root: str | os.PathLike, target: str) -> Path | None:
    """The file inside ``root`` that the request target ``target`` names, or None if it names none.

    The rules (module docstring): the path (query and fragment dropped) is
    split at ``/``, then each segment is percent-decoded once and may then hold
    no ``/``, backslash, ``%`` or control character (so ``%2f``, ``%5c`` and
    double encoding are refused); no segment may be empty, ``.`` or ``..``; a
    trailing ``/`` means that folder's ``index.html``; the resolved path
    (symbolic links followed) must be a regular file under the resolved root.

    Parameters
    ----------
    root : path
        The served folder.
    target : str
        The request target as sent (``/a/b.js?x=1``; an absolute-form
        ``http://host/a`` is read for its path).

    Returns
    -------
    pathlib.Path or None

    Examples
    --------
    >>> import tempfile, pathlib
    >>> root = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (root / "index.html").write_text("hi")
    >>> resolve_request_path(root, "/").name, resolve_request_path(root, "/index.html?x=1").name
    ('index.html', 'index.html')
    >>> [resolve_request_path(root, t) for t in ("/../etc/passwd", "/%2e%2e/x", "/a%2fb", "/x\\\\y", "//etc")]
    [None, None, None, None, None]
    """
    if not target or any(ord(c) < 0x21 or ord(c) == 0x7F for c in target) or "\\" in target:
        return None
    parts = urllib.parse.urlsplit(target)
    raw = parts.path
    if not raw.startswith("/"):
        return None
    segments = []
    for piece in raw[1:].split("/"):  # split first: an encoded "/" (%2f) is never a separator
        try:
            segment = urllib.parse.unquote(piece, errors="strict")
        except UnicodeDecodeError:
            return None
        if any(c in segment for c in "/\\%") or any(ord(c) < 0x20 or ord(c) == 0x7F for c in segment):
            return None  # an encoded separator, double encoding, or a control character
        segments.append(segment)
    if segments[-1] == "":
        segments[-1] = "index.html"
    if any(s in ("", ".", "..") for s in segments):
        return None
    base = os.path.realpath(root)
    candidate = os.path.realpath(os.path.join(base, *segments))
    if os.path.commonpath([base, candidate]) != base:
        return None  # a symbolic link out of the root
    try:
        st = os.stat(candidate)
    except (OSError, ValueError):
        return None
    return Path(candidate) if stat.S_ISREG(st.st_mode) else None


class _DeadlineReader(io.RawIOBase):
    """The socket's bytes, with reads that fail once the request's deadline has passed."""

    def __init__(self, sock: socket.socket, deadline: float) -> None:
        self.sock, self.deadline = sock, deadline

    def readable(self) -> bool:
        return True

    def readinto(self, buffer) -> int:
        left = self.deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError("request deadline passed")
        self.sock.settimeout(left)
        return self.sock.recv_into(buffer)


class _Handler(http.server.BaseHTTPRequestHandler):
    server: ExplorerServer
    protocol_version = "HTTP/1.0"  # one request per connection: a connection cannot be held open
    server_version = "cubicbrdf-explorer"
    sys_version = ""

    def setup(self) -> None:
        self.request.settimeout(self.server.timeout)
        super().setup()  # makes rfile / wfile (with the timeout above)
        deadline = time.monotonic() + self.server.timeout
        self.rfile = io.BufferedReader(_DeadlineReader(self.request, deadline))

    def parse_request(self) -> bool:
        ok = super().parse_request()
        self.request.settimeout(self.server.timeout)  # the answer gets the full timeout per write
        return ok

    def handle_one_request(self) -> None:
        try:
            super().handle_one_request()
        except (TimeoutError, ConnectionError, ValueError):
            self.close_connection = True  # a slow, vanished or garbled client: drop it quietly

    # -- answers ----------------------------------------------------------------------------------
    def _headers(self, code: int, length: int, content_type: str, extra: dict[str, str] | None = None) -> None:
        self.send_response(code)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(length))
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Cache-Control", "no-store")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("X-Frame-Options", "DENY")
        for key, value in (extra or {}).items():
            self.send_header(key, value)
        self.end_headers()

    def _plain(self, code: int, text: str, extra: dict[str, str] | None = None) -> None:
        body = f"{code} {text}\n".encode()
        self._headers(code, len(body), "text/plain; charset=utf-8", extra)
        if self.command != "HEAD":
            self.wfile.write(body)

    def _host_ok(self) -> bool:
        host = self.headers.get("Host")
        if host is None:
            return True  # HTTP/1.0 clients may leave it out
        name, _, port = host.strip().rpartition(":") if host.strip().count(":") == 1 else (host.strip(), "", "")
        return name.lower() in _ALLOWED_HOSTS and (not port or port == str(self.server.server_address[1]))

    def _serve(self) -> None:
        if not self._host_ok():
            self._plain(400, "Bad Request")
            return
        found = resolve_request_path(self.server.root, self.path)
        if found is None:
            self._plain(404, "Not Found")
            return
        try:
            with open(found, "rb") as f:
                body = f.read()
                mtime = os.fstat(f.fileno()).st_mtime
        except OSError:
            self._plain(404, "Not Found")
            return
        kind = CONTENT_TYPES.get(found.suffix.lower(), "application/octet-stream")
        self._headers(200, len(body), kind, {"Last-Modified": email.utils.formatdate(mtime, usegmt=True)})
        if self.command != "HEAD":
            self.wfile.write(body)

    def do_GET(self) -> None:  # noqa: N802 - http.server's naming
        self._serve()

    def do_HEAD(self) -> None:  # noqa: N802
        self._serve()

    def _not_allowed(self) -> None:
        self._plain(405, "Method Not Allowed", {"Allow": "GET, HEAD"})

    do_POST = do_PUT = do_DELETE = do_PATCH = do_OPTIONS = do_TRACE = do_CONNECT = _not_allowed  # noqa: N815

    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - http.server's signature
        self.server.emit(f"{self.address_string()} {format % args}")


# C0 and C1 control characters, DEL included, as http.server's own log_message escapes them
_CONTROLS = {c: f"\\x{c:02x}" for c in (*range(0x20), *range(0x7F, 0xA0))}


def escape_controls(text: str) -> str:
    r"""``text`` with every control character written as ``\xNN``: a request line cannot drive the terminal.

    A request for ``/\x1b]0;PWNED\x07\x1b[2J`` (percent-decoded or not) would
    otherwise retitle and clear the terminal of whoever reads the log.

    Examples
    --------
    >>> escape_controls("GET /\x1b[2J HTTP/1.1")
    'GET /\\x1b[2J HTTP/1.1'
    """
    return text.translate(_CONTROLS)


class ExplorerServer(http.server.ThreadingHTTPServer):
    """Serve the files under ``root`` on ``http://127.0.0.1:port/`` (module docstring: the rules).

    Parameters
    ----------
    root : path
        The folder to serve (an existing directory).
    port : int
        TCP port, 0..65535; 0 lets the system pick a free one (read it from
        :attr:`url` or ``server_address``).
    timeout : float
        Seconds a request may take from the moment its connection is
        accepted to the end of its headers, and the socket timeout for each
        read and write (> 0).
    max_connections : int
        Connections served at once (>= 1); one more is closed unanswered.
    log : callable, optional
        Called with one line per request (and per error), control characters
        escaped (:func:`escape_controls`), from the request's thread; nothing
        is printed. An exception it raises is ignored.

    Raises
    ------
    ValueError, TypeError
        For a bad argument (named in the message).
    OSError
        When the port cannot be bound (in use, or privileged).

    Examples
    --------
    >>> import tempfile, pathlib, threading, urllib.request
    >>> root = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (root / "index.html").write_text("<p>hi</p>")
    >>> with ExplorerServer(root, port=0) as server:
    ...     thread = threading.Thread(target=server.serve_forever, daemon=True)
    ...     thread.start()
    ...     with urllib.request.urlopen(server.url) as response:
    ...         answer = response.status, response.headers["Content-Type"], response.read()
    ...     server.shutdown()
    >>> answer
    (200, 'text/html; charset=utf-8', b'<p>hi</p>')
    """

    daemon_threads = True
    block_on_close = False
    request_queue_size = 64

    def __init__(self, root: str | os.PathLike, port: int = 0, *, timeout: float = 10.0,
                 max_connections: int = 64, log: Callable[[str], None] | None = None) -> None:
        if isinstance(port, bool) or not isinstance(port, int):
            raise TypeError(f"port must be an integer, got {port!r} ({type(port).__name__})")
        if not 0 <= port <= 65535:
            raise ValueError(f"port must be in [0, 65535], got {port}")
        if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not 0 < timeout < float("inf"):
            raise ValueError(f"timeout must be a finite number of seconds > 0, got {timeout!r}")
        if isinstance(max_connections, bool) or not isinstance(max_connections, int) or max_connections < 1:
            raise ValueError(f"max_connections must be an integer >= 1, got {max_connections!r}")
        root = Path(root)
        if not root.is_dir():
            raise ValueError(f"root must be an existing directory, got {str(root)!r}")
        self.root = Path(os.path.realpath(root))
        self.timeout = float(timeout)
        self.log = log
        self._slots = threading.BoundedSemaphore(max_connections)
        super().__init__((HOST, port), _Handler)

    @property
    def url(self) -> str:
        """``http://127.0.0.1:PORT/``."""
        return f"http://{HOST}:{self.server_address[1]}/"

    def process_request(self, request, client_address) -> None:
        if not self._slots.acquire(blocking=False):
            self.shutdown_request(request)  # full: refuse at once rather than queue without bound
            return
        try:
            super().process_request(request, client_address)
        except BaseException:
            self._slots.release()
            raise

    def process_request_thread(self, request, client_address) -> None:
        try:
            super().process_request_thread(request, client_address)
        finally:
            self._slots.release()

    def handle_error(self, request, client_address) -> None:
        if self.log is not None:
            import traceback

            self.emit(f"{client_address[0]} error: {traceback.format_exc(limit=1).strip().splitlines()[-1]}")

    def emit(self, line: str) -> None:
        """Hand ``line`` to the ``log`` callback with its control characters escaped (never raises)."""
        if self.log is None:
            return
        try:
            self.log(escape_controls(line))
        except Exception:  # noqa: BLE001 - a failing log must not fail the request or the server
            pass
