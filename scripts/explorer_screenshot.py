"""Screenshots of the explorer for the docs: docs/figures/explorer.png (n = 25) and explorer-n5.png / explorer-n500.png.

    .venv/bin/python scripts/explorer_screenshot.py [--out docs/figures] [--bench docs/figures/bench.json]

The site is the one ``cubicbrdf explore`` serves (cubicbrdf.explorer.page.site_files), on the
package's own server on a free loopback port, shown in Debian's chromium through Playwright with
the flags of tests/_browser.py, at 1280 x 800, the top of the page (controls, views,
numbers).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import threading
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from _browser import CHROMIUM_ARGS, chromium_path  # noqa: E402

from cubicbrdf.explorer.page import bench_costs, site_files  # noqa: E402
from cubicbrdf.explorer.server import ExplorerServer  # noqa: E402

SHOTS = {
    "explorer.png": "#n=25&models=cubic,combined,rational4,poly8&light=35,30&scene=sphere&gain=4",
    "explorer-n5.png": "#n=5&models=cubic,combined,poly8&light=35,30&scene=teapot&gain=4",
    "explorer-n500.png": "#n=500&models=cubic,combined,poly8&light=35,30&scene=teapot&gain=4",
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "figures")
    parser.add_argument("--bench", type=Path, default=REPO / "docs" / "figures" / "bench.json")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    bench = bench_costs(json.loads(args.bench.read_text())) if args.bench else None
    with tempfile.TemporaryDirectory() as root:
        for rel, body in site_files(bench).items():
            path = Path(root, rel)
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(body)
        with ExplorerServer(root, 0) as server:
            threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=chromium_path(), headless=True, args=CHROMIUM_ARGS)
                page = browser.new_page(viewport={"width": 1280, "height": 800})
                errors = []
                page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
                for name, fragment in SHOTS.items():
                    page.goto("about:blank")
                    page.goto(server.url + fragment)
                    page.wait_for_function("window.cubicbrdfExplorer && window.cubicbrdfExplorer.ready", timeout=30_000)
                    page.evaluate("window.cubicbrdfExplorer.idle()")
                    page.screenshot(path=str(args.out / name))
                    print(f"wrote {args.out / name}")
                browser.close()
            server.shutdown()
    if errors:
        print("console errors:", *errors, sep="\n  ", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
