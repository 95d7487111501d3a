"""Browser test support: Debian's chromium driven by Playwright, and a loopback static server.

Chromium is Debian's (/usr/bin/chromium, installed by scripts/bootstrap), never a browser that
``playwright install`` downloads. The flags are the ones checked on these machines (Debian 12, chromium 156):
WebGL2 through ANGLE/SwiftShader, and no background networking (the machine has no network).
Outside CI a missing chromium or playwright skips; in CI it fails (tests/_support.require).
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import shutil
import threading
from pathlib import Path

import pytest

from _support import require

CHROMIUM_ARGS = [
    "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--no-first-run", "--disable-quic",
]


def chromium_path() -> str:
    path = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
    if path is None:
        require("chromium", "no chromium on PATH (scripts/bootstrap installs Debian's)")
    return path


_SHARED: dict = {"users": 0}
"""The one chromium: each test module that imports ``browser`` gets its own session fixture (pytest
keys fixtures by module), and a second ``sync_playwright()`` in one process fails, so they share it."""


@pytest.fixture(scope="session")
def browser():
    """One headless chromium for the test session, shared by every module that imports this fixture."""
    if _SHARED["users"] == 0:
        try:
            from playwright.sync_api import sync_playwright
        except ImportError as exc:
            require("playwright", str(exc))
        executable = chromium_path()
        playwright = sync_playwright().start()
        try:
            _SHARED["browser"] = playwright.chromium.launch(executable_path=executable, headless=True,
                                                            args=CHROMIUM_ARGS)
        except BaseException:
            playwright.stop()
            raise
        _SHARED["playwright"] = playwright
    _SHARED["users"] += 1
    try:
        yield _SHARED["browser"]
    finally:
        _SHARED["users"] -= 1
        if _SHARED["users"] == 0:
            _SHARED.pop("browser").close()
            _SHARED.pop("playwright").stop()


@pytest.fixture
def page(browser):
    """A fresh page (give test pages `<link rel="icon" href="data:,">`, or the favicon 404 is a console error); console errors and page errors collected in ``page.errors`` (tests assert it empty)."""
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    pg = context.new_page()
    pg.errors = []
    pg.on("console", lambda msg: pg.errors.append(f"console.{msg.type}: {msg.text}") if msg.type == "error" else None)
    pg.on("pageerror", lambda exc: pg.errors.append(f"pageerror: {exc}"))
    yield pg
    context.close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep test output clean
        pass


@contextlib.contextmanager
def static_server(root):
    """Serve ``root`` on 127.0.0.1 at a free port for a test page; yields the base URL (``http://127.0.0.1:P/``).

    For test fixtures only (the package's own server is cubicbrdf.explorer's)."""
    handler = functools.partial(_QuietHandler, directory=str(root))
    handler.extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map, ".js": "text/javascript",
                              ".mjs": "text/javascript"}
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
