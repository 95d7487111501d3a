"""The explorer's server (cubicbrdf.explorer.server): loopback only, GET/HEAD only, no way out of its root,
fixed content types, and it keeps serving through bursts of concurrent, malformed and slow clients."""

from __future__ import annotations

import concurrent.futures
import contextlib
import http.client
import os
import re
import socket
import threading
import time
from pathlib import Path

import pytest

from cubicbrdf.explorer.server import CONTENT_TYPES, ExplorerServer, resolve_request_path


@pytest.fixture
def site(tmp_path):
    """A root with a page, a subfolder, links inside and out, and a secret file beside the root."""
    root = tmp_path / "site"
    (root / "sub").mkdir(parents=True)
    (root / "index.html").write_text("<p>index</p>")
    (root / "app.js").write_text("export const a = 1;")
    (root / "style.css").write_text("p {}")
    (root / "data.json").write_text("{}")
    (root / "image.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (root / "sub" / "page.html").write_text("<p>sub</p>")
    (tmp_path / "secret.txt").write_text("SECRET")
    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "secret.txt").write_text("SECRET")
    os.symlink(tmp_path / "secret.txt", root / "link-out.txt")
    os.symlink(tmp_path / "outside", root / "dir-out")
    os.symlink(root / "app.js", root / "link-in.js")
    return root


@contextlib.contextmanager
def running(root, **kwargs):
    server = ExplorerServer(root, 0, **kwargs)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True)
    thread.start()
    try:
        yield server
    finally:
        server.shutdown()
        server.server_close()
        thread.join(5)


def raw(server, data: bytes, timeout: float = 5.0) -> bytes:
    """Send ``data`` as it is and return everything the server answers until it closes."""
    with socket.create_connection(server.server_address, timeout=timeout) as s:
        s.sendall(data)
        chunks = []
        while True:
            try:
                chunk = s.recv(65536)
            except ConnectionResetError:
                break
            if not chunk:
                break
            chunks.append(chunk)
    return b"".join(chunks)


def status_of(answer: bytes) -> int:
    return int(answer.split(b" ", 2)[1]) if answer.startswith(b"HTTP/") else 0


def get(server, target: str, method: str = "GET", host: str | None = None) -> tuple[int, bytes, bytes]:
    host = host or f"127.0.0.1:{server.server_address[1]}"
    answer = raw(server, f"{method} {target} HTTP/1.1\r\nHost: {host}\r\n\r\n".encode("latin-1"))
    head, _, body = answer.partition(b"\r\n\r\n")
    return status_of(answer), head, body


def header(head: bytes, name: str) -> str | None:
    for line in head.split(b"\r\n")[1:]:
        key, _, value = line.decode("latin-1").partition(":")
        if key.strip().lower() == name.lower():
            return value.strip()
    return None


# ----------------------------------------------------------------------------- binding and arguments
def test_binds_loopback_only(site):
    with running(site) as server:
        assert server.server_address[0] == "127.0.0.1"
        assert server.socket.family == socket.AF_INET
        assert server.socket.getsockname()[0] == "127.0.0.1"
        assert server.url == f"http://127.0.0.1:{server.server_address[1]}/"
        # another address of this machine, if it has one, must not reach the server
        with contextlib.suppress(OSError):
            probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            probe.connect(("192.0.2.1", 9))  # TEST-NET-1: no packet is sent, only a route chosen
            own = probe.getsockname()[0]
            probe.close()
            if not own.startswith("127."):
                with pytest.raises(OSError):
                    socket.create_connection((own, server.server_address[1]), timeout=2).close()


@pytest.mark.parametrize(("kwargs", "error", "message"), [
    ({"port": -1}, ValueError, "port must be in [0, 65535], got -1"),
    ({"port": 70000}, ValueError, "port must be in [0, 65535], got 70000"),
    ({"port": "80"}, TypeError, "port must be an integer, got '80'"),
    ({"port": True}, TypeError, "port must be an integer"),
    ({"timeout": 0}, ValueError, "timeout must be a finite number of seconds > 0, got 0"),
    ({"timeout": float("inf")}, ValueError, "timeout must be a finite number"),
    ({"max_connections": 0}, ValueError, "max_connections must be an integer >= 1, got 0"),
])
def test_bad_arguments_are_named(site, kwargs, error, message):
    with pytest.raises(error) as info:
        ExplorerServer(site, **kwargs)
    assert message in str(info.value)


def test_root_must_be_a_directory(tmp_path):
    with pytest.raises(ValueError, match="root must be an existing directory"):
        ExplorerServer(tmp_path / "missing")


def test_port_in_use_is_an_os_error(site):
    with running(site) as server:
        with pytest.raises(OSError):
            ExplorerServer(site, server.server_address[1])


# ----------------------------------------------------------------------------- paths
TRAVERSALS = [
    "/../secret.txt", "/sub/../../secret.txt", "/..%2fsecret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt",
    "/%2e%2e%2fsecret.txt", "/sub%2f..%2f..%2fsecret.txt", "/%252e%252e/secret.txt", "/%252e%252e%252fsecret.txt",
    "/..%5csecret.txt", "/%5c..%5csecret.txt", "/..\\secret.txt", "/sub\\..\\..\\secret.txt",
    "/%c0%ae%c0%ae/secret.txt", "/%ff", "/index.html%00", "/%00", "//etc/passwd", "/etc/passwd",
    "/%2fetc%2fpasswd", "/./index.html", "/sub/./page.html", "/sub/../index.html", "/sub//page.html",
    "/link-out.txt", "/dir-out/secret.txt", "/sub", "/sub/", "/missing.js", "/sub%2fpage.html", "/sub%2Fpage.html",
    "/sub%5cpage.html", "/%2fsub/page.html", "http://127.0.0.1/../secret.txt",
    "index.html", "*",
]


@pytest.mark.parametrize("target", TRAVERSALS)
def test_traversal_and_links_out_are_404(site, target):
    assert resolve_request_path(site, target) is None
    with running(site) as server:
        code, _, body = get(server, target)
    assert code in (404, 400), (target, code)  # 400: a request line http.server itself refuses
    assert b"SECRET" not in body


def test_nul_and_control_characters_are_refused(site):
    with running(site) as server:
        for target in (b"/index.html\x00", b"/\x01index.html", b"/index.html\x7f"):
            answer = raw(server, b"GET " + target + b" HTTP/1.0\r\n\r\n")
            assert status_of(answer) in (400, 404) and b"index</p>" not in answer


def test_plain_paths_and_links_inside_are_served(site):
    with running(site) as server:
        assert get(server, "/")[2] == b"<p>index</p>"
        assert get(server, "/index.html?x=1#frag")[2] == b"<p>index</p>"
        assert get(server, "/sub/page.html")[2] == b"<p>sub</p>"
        assert get(server, "/link-in.js")[2] == b"export const a = 1;"
        assert get(server, "http://127.0.0.1/sub/page.html")[2] == b"<p>sub</p>"  # absolute-form target


@pytest.mark.parametrize(("path", "kind"), [
    ("/index.html", "text/html; charset=utf-8"), ("/app.js", "text/javascript; charset=utf-8"),
    ("/style.css", "text/css; charset=utf-8"), ("/data.json", "application/json"), ("/image.png", "image/png"),
])
def test_content_types(site, path, kind):
    assert CONTENT_TYPES[os.path.splitext(path)[1]] == kind
    with running(site) as server:
        code, head, _ = get(server, path)
    assert code == 200
    assert header(head, "Content-Type") == kind
    assert header(head, "X-Content-Type-Options") == "nosniff"


# ----------------------------------------------------------------------------- methods and hosts
@pytest.mark.parametrize("method", ["POST", "PUT", "DELETE", "PATCH", "OPTIONS", "TRACE", "CONNECT"])
def test_only_get_and_head(site, method):
    with running(site) as server:
        code, head, _ = get(server, "/index.html", method=method)
    assert code == 405
    assert header(head, "Allow") == "GET, HEAD"


def test_unknown_method_is_501(site):
    with running(site) as server:
        assert get(server, "/index.html", method="BREW")[0] == 501


def test_head_has_headers_and_no_body(site):
    with running(site) as server:
        code, head, body = get(server, "/index.html", method="HEAD")
    assert (code, body) == (200, b"")
    assert header(head, "Content-Length") == str(len("<p>index</p>"))


@pytest.mark.parametrize("host", ["evil.example", "evil.example:80", "127.0.0.2", "localhost:1"])
def test_foreign_host_header_is_refused(site, host):
    with running(site) as server:
        assert get(server, "/index.html", host=host)[0] == 400
        port = server.server_address[1]
        assert get(server, "/index.html", host=f"localhost:{port}")[0] == 200
        assert get(server, "/index.html", host="127.0.0.1")[0] == 200


def test_logs_through_the_callback_and_never_prints(site, capsys):
    lines = []
    with running(site, log=lines.append) as server:
        get(server, "/index.html")
        get(server, "/missing")
    out = capsys.readouterr()
    assert (out.out, out.err) == ("", "")
    assert any('"GET /index.html HTTP/1.1" 200' in line for line in lines)
    assert any('"GET /missing HTTP/1.1" 404' in line for line in lines)


# ----------------------------------------------------------------------------- robustness
def test_burst_of_concurrent_and_malformed_requests_then_it_still_serves(site):
    malformed = [
        b"garbage\r\n\r\n", b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03" + os.urandom(64),  # a TLS hello
        b"GET / HTTP/9.9\r\n\r\n", b"GET\r\n\r\n", b"GET / HTTP/1.1\r\n" + b"X: " + b"a" * 70_000 + b"\r\n\r\n",
        b"GET /" + b"a" * 70_000 + b" HTTP/1.1\r\n\r\n",
        b"GET / HTTP/1.1\r\n" + b"".join(b"H%d: v\r\n" % i for i in range(150)) + b"\r\n",
        b"\r\n\r\n", os.urandom(512),
    ]
    start = time.monotonic()
    with running(site, timeout=1.0) as server:
        port = server.server_address[1]

        def good(_):
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
            conn.request("GET", "/app.js")
            response = conn.getresponse()
            result = response.status, response.read()
            conn.close()
            return result

        def bad(data):
            try:
                return raw(server, data, timeout=10)
            except OSError:
                return b""

        with concurrent.futures.ThreadPoolExecutor(50) as pool:
            goods = list(pool.map(good, range(50)))
            bads = list(pool.map(bad, malformed * 3))
        assert goods == [(200, b"export const a = 1;")] * 50
        assert all(not answer.startswith(b"HTTP/1.0 200") for answer in bads)
        assert good(0) == (200, b"export const a = 1;")  # and it keeps serving
    assert time.monotonic() - start < 30


def test_slow_client_is_cut_off_by_the_deadline(site):
    """A client that dribbles its request (slowloris) is dropped when the request deadline passes,
    however often it sends a byte; the server serves others meanwhile."""
    with running(site, timeout=1.0) as server:
        s = socket.create_connection(server.server_address, timeout=10)
        start = time.monotonic()
        closed_at = None
        try:
            for byte in b"GET /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"a" * 100:
                s.sendall(bytes([byte]))
                assert get(server, "/app.js")[0] == 200  # others are served meanwhile
                time.sleep(0.1)
                if time.monotonic() - start > 6:
                    break
        except (BrokenPipeError, ConnectionResetError):
            closed_at = time.monotonic() - start
        if closed_at is None:
            s.settimeout(5)
            try:
                assert s.recv(100) == b""  # closed without an answer
            except ConnectionResetError:
                pass
            closed_at = time.monotonic() - start
        s.close()
        assert closed_at < 4.0, closed_at  # the 1 s deadline, not the ~13 s the dribble would take
        assert get(server, "/index.html")[0] == 200


def test_half_request_is_closed_after_the_timeout(site):
    with running(site, timeout=0.5) as server:
        with socket.create_connection(server.server_address, timeout=10) as s:
            s.sendall(b"GET / HTTP/1.1\r\nHost:")
            start = time.monotonic()
            try:
                assert s.recv(100) == b""
            except ConnectionResetError:
                pass
            assert time.monotonic() - start < 3.0
        assert get(server, "/")[0] == 200


def test_connections_beyond_the_limit_are_closed_at_once(site):
    with running(site, timeout=1.0, max_connections=3) as server:
        idle = [socket.create_connection(server.server_address, timeout=10) for _ in range(3)]
        time.sleep(0.2)  # accepted and waiting for their request lines
        with socket.create_connection(server.server_address, timeout=10) as extra:
            start = time.monotonic()
            extra.sendall(b"GET / HTTP/1.0\r\n\r\n")
            try:
                assert extra.recv(100) == b""  # refused unanswered, not queued
            except ConnectionResetError:
                pass
            assert time.monotonic() - start < 0.9  # before the idle ones' deadline frees a slot
        for s in idle:
            s.close()
        time.sleep(1.5)
        assert get(server, "/")[0] == 200


# ----------------------------------------------------------------------------- the path rule as a property
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_PIECES = st.sampled_from(["/", ".", "..", "%2e", "%2E", "%2f", "%2F", "%5c", "%25", "%00", "\\", "sub", "page.html",
                           "index.html", "secret.txt", "link-out.txt", "dir-out", "link-in.js", "?", "#", "%", "a"])


@settings(max_examples=300, deadline=None)
@given(st.lists(_PIECES, min_size=1, max_size=12).map(lambda p: "/" + "".join(p)))
def test_a_resolved_path_is_always_a_file_inside_the_root(tmp_path_factory, target):
    root = _property_site(tmp_path_factory)
    found = resolve_request_path(root, target)
    if found is not None:
        real = os.path.realpath(root)
        assert os.path.commonpath([real, str(found)]) == real and found.is_file()
        assert found.read_text() != "SECRET"


_SITES: dict = {}


def _property_site(factory):
    """One site for every example (hypothesis runs many in one test)."""
    if "root" not in _SITES:
        base = factory.mktemp("property")
        root = base / "site"
        (root / "sub").mkdir(parents=True)
        (root / "index.html").write_text("i")
        (root / "sub" / "page.html").write_text("p")
        (root / "sub" / "index.html").write_text("s")
        (base / "secret.txt").write_text("SECRET")
        os.symlink(base / "secret.txt", root / "link-out.txt")
        os.symlink(base, root / "dir-out")
        _SITES["root"] = root
    return _SITES["root"]


@pytest.mark.parametrize("rel", ["index.html", "sub/page.html", "sub/index.html"])
def test_every_file_inside_is_reachable_by_its_plain_path(tmp_path_factory, rel):
    root = _property_site(tmp_path_factory)
    assert resolve_request_path(root, "/" + rel) == Path(os.path.realpath(root / rel))
    if "/" in rel:
        assert resolve_request_path(root, "/" + rel.replace("/", "%2f")) is None  # an encoded separator is not one
        assert resolve_request_path(root, "/" + rel.replace("/", "%2F")) is None


# -- the request log: escaped, whole lines, never a stall -------------------------------------------------------


@pytest.mark.parametrize("target", [b"/\x1b]0;PWNED\x07\x1b[2J\x1b[3J", b"/%1b]0;PWNED%07", b"/\x9b31m\x7f"])
def test_the_log_escapes_control_characters(site, target):
    lines = []
    with running(site, log=lines.append) as server:
        raw(server, b"GET " + target + b" HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n")
        deadline = time.monotonic() + 5
        while not lines and time.monotonic() < deadline:
            time.sleep(0.01)
    assert lines
    for line in lines:
        assert not any(ord(c) < 0x20 or 0x7F <= ord(c) < 0xA0 for c in line), repr(line)
    if b"\x1b" in target:
        assert "\\x1b]0;PWNED\\x07\\x1b[2J" in lines[0]


def test_a_failing_log_callback_does_not_fail_the_request(site):
    def broken(line):
        raise OSError(5, "Input/output error")

    with running(site, log=broken) as server:
        assert get(server, "/index.html")[0] == 200


class _Stream:
    """A stream that records each write and, while ``hold`` is clear, blocks in write (a stalled terminal)."""

    def __init__(self):
        self.writes, self.hold = [], threading.Event()

    def write(self, text):
        self.hold.wait(30)
        self.writes.append(text)

    def flush(self):
        pass


def test_the_log_writer_never_interleaves_lines_from_many_threads():
    from cubicbrdf.cli.explore import _LogWriter

    stream = _Stream()
    stream.hold.set()
    log = _LogWriter(stream, capacity=10_000)
    lines = [f"thread {t} line {i} " + "x" * 200 for t in range(8) for i in range(200)]
    with concurrent.futures.ThreadPoolExecutor(8) as pool:
        list(pool.map(log, lines))
    log.close(timeout=30)
    assert all(w.endswith("\n") for w in stream.writes)  # one write a line: nothing can come between its parts
    assert sorted(w[:-1] for w in stream.writes) == sorted(lines)


def test_a_stalled_log_stream_drops_lines_and_counts_them():
    from cubicbrdf.cli.explore import _LogWriter

    stream = _Stream()  # blocked: the writer thread waits in its first write
    log = _LogWriter(stream, capacity=50)
    caller = threading.Thread(target=lambda: [log(f"line {i}") for i in range(1000)])
    caller.start()
    caller.join(30)
    assert not caller.is_alive()  # every call returned while the stream was stalled
    stream.hold.set()
    log.close(timeout=30)
    written = [w[:-1] for w in stream.writes]
    pattern = re.compile(r"cubicbrdf explore: (\d+) log line\(s\) dropped \(stderr was too slow\)")
    counts = [int(m[1]) for m in map(pattern.fullmatch, written) if m]
    kept = [int(w.split()[1]) for w in written if not pattern.fullmatch(w)]
    # the queue's 50, and the line or two the writer thread held when the stream stalled
    assert 1 <= len(counts) <= 2 and 50 <= len(kept) <= 52 and kept == sorted(kept)
    assert sum(counts) + len(kept) == 1000  # every line is written or counted
