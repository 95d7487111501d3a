"""The explorer page in Debian's chromium (Playwright), and ``cubicbrdf explore`` (serve, --export, --bench).

The page is served by the package's own server on a free loopback port. What the browser tests
measure is compared with the library: the page's error numbers with cubicbrdf.analysis (what
``cubicbrdf analyze`` prints), its curves with the numpy models, its views by their pixels.
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from _browser import browser, page, static_server  # noqa: F401 - fixtures
import cubicbrdf
from cubicbrdf import lobe
from cubicbrdf.analysis import epicentre_errors, whole_lobe_errors
from cubicbrdf.cli import main
from cubicbrdf.explorer.page import MANIFEST, bench_costs, is_previous_export, site_files
from cubicbrdf.explorer.server import ExplorerServer
from cubicbrdf.lobes import registry

REPO = Path(__file__).resolve().parents[1]
BENCH = REPO / "docs" / "figures" / "bench.json"
ALL = list(registry())


def write_site(files, folder: Path) -> None:
    for rel, body in files.items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(body)


@pytest.fixture(scope="module")
def site_url(tmp_path_factory):
    root = tmp_path_factory.mktemp("explorer-site")
    write_site(site_files(), root)
    server = ExplorerServer(root, 0)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)
    thread.start()
    yield server.url
    server.shutdown()
    server.server_close()


def open_page(pg, url: str, fragment: str = "") -> None:
    pg.goto(url + fragment)
    pg.wait_for_function("window.cubicbrdfExplorer && window.cubicbrdfExplorer.ready", timeout=30_000)
    settle(pg)


def settle(pg) -> None:
    pg.evaluate("window.cubicbrdfExplorer.idle()")


def pixels(pg, selector: str) -> np.ndarray:
    """The element as the user sees it: an RGB float array in [0, 1]."""
    from PIL import Image

    png = pg.locator(selector).screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.float64) / 255.0


def set_exponent(pg, n: float) -> None:
    pg.fill("#exponent-value", str(n))
    pg.press("#exponent-value", "Enter")  # a change event
    pg.wait_for_function(f"window.cubicbrdfExplorer.state.n === {n}")
    settle(pg)


def highlight_area(image: np.ndarray) -> int:
    """The highlight's area: pixels within 0.1 of the view's brightest (brightest channel, 8-bit sRGB read-back).

    At n = 5 the normalised lobe is wide and dim, so its top is a broad plateau of the lit side; at
    n = 500 it is a small saturated disc."""
    value = image.max(axis=2)
    return int((value >= value.max() - 0.1).sum())


# ----------------------------------------------------------------------------- the page
@pytest.mark.slow
def test_views_are_drawn_and_the_highlight_shrinks_from_n5_to_n500(page, site_url, tmp_path):  # noqa: F811
    open_page(page, site_url, "#n=5")
    views = page.eval_on_selector_all(".view[data-model]", "els => els.map(e => e.dataset.model)")
    state = page.evaluate("window.cubicbrdfExplorer.state")
    assert views == ["stock", *state["models"]] and len(state["models"]) >= 1
    # one WebGL context draws them all
    assert page.evaluate("document.querySelectorAll('canvas').length") == 1 + 4  # the GL canvas + 4 plot canvases
    areas = {}
    for n in (5, 500):
        if n != 5:
            set_exponent(page, n)
        shot = tmp_path / f"explorer-n{n}.png"
        page.screenshot(path=str(shot), full_page=True)
        print(f"explorer screenshot at n = {n}: {shot}")
        for name in views:
            image = pixels(page, f'.view[data-model="{name}"]')
            assert image.std() > 0.05, (name, n, image.std())  # not blank: a lit object on a background
            areas[name, n] = highlight_area(image)
    print("highlight pixels (n = 5, n = 500):", {m: (areas[m, 5], areas[m, 500]) for m in views})
    # three.js's pow and the recommended model: the highlight shrinks (measured 1916 -> 226 pixels, 150 px views).
    # Not asserted for the others, whose views show what they are: the cubic alone saturates the whole
    # sphere at n = 500 (no tail), the tail alone and combined keep a wide saturated tail (1466 pixels).
    for name in ("stock", cubicbrdf.RECOMMENDED_METHOD):
        assert areas[name, 5] > 4 * max(areas[name, 500], 1), (name, areas[name, 5], areas[name, 500])
        assert areas[name, 500] > 0  # the small highlight is still there
    assert page.errors == []


@pytest.mark.slow
def test_switching_a_model_changes_its_view(page, site_url):  # noqa: F811
    open_page(page, site_url, "#n=25&models=exact,cubic")
    stock = pixels(page, '.view[data-model="stock"]')
    exact = pixels(page, '.view[data-model="exact"]')
    cubic = pixels(page, '.view[data-model="cubic"]')
    # the patch with exact pow is three.js's own pow, to 8-bit read-back
    assert np.abs(exact - stock).max() <= 2 / 255
    assert np.abs(cubic - stock).max() > 0.2  # the cubic outside its epicentre: much brighter
    page.uncheck('input[data-model="cubic"]')
    page.check('input[data-model="schlick"]')
    settle(page)
    assert page.evaluate("window.cubicbrdfExplorer.state.models") == ["exact", "schlick"]
    assert page.locator('.view[data-model="cubic"]').count() == 0
    schlick = pixels(page, '.view[data-model="schlick"]')
    assert np.abs(schlick - cubic).mean() > 0.01
    assert np.abs(schlick - stock).max() > 0.05  # Schlick's wider lobe is visible
    # the difference view brightens with the gain; the object can be switched
    diff = pixels(page, '.diff[data-diff="schlick"]')
    page.fill("#gain", "8")  # x256 (from the default x16)
    settle(page)
    brighter = pixels(page, '.diff[data-diff="schlick"]')
    assert (brighter >= diff - 2 / 255).all()  # no pixel darker (the display saturates at 1)
    assert brighter.mean() > 1.3 * diff.mean() > 0
    page.select_option("#scene", "torus")
    settle(page)
    torus = pixels(page, '.view[data-model="stock"]')
    assert np.abs(torus - stock).mean() > 0.02 and torus.std() > 0.05
    # every registry model has a toggle, in registry order
    assert page.eval_on_selector_all("#model-toggles input", "els => els.map(e => e.dataset.model)") == ALL
    assert page.errors == []


@pytest.mark.slow
def test_numbers_match_analyze_and_curves_match_numpy(page, site_url):  # noqa: F811
    open_page(page, site_url, f"#n=5&models={','.join(ALL)}")
    reports = []
    for n in (5, 500):
        if n != 5:
            set_exponent(page, n)
        errors = page.evaluate("window.cubicbrdfExplorer.errors")
        whole = whole_lobe_errors([n], models=ALL)
        epi = epicentre_errors([n], models=ALL)
        worst = 0.0
        for name in ALL:
            for mine, ref in ((errors[name]["wholeLobeAbs"]["value"], whole[name].value[0]),
                              (errors[name]["epicentreRel"]["value"], epi[name]["rel"].value[0])):
                assert np.isfinite(mine) and np.isfinite(ref)
                assert abs(mine - ref) <= 0.01 * abs(ref) + 1e-15, (name, n, mine, ref)
                worst = max(worst, abs(mine - ref) / max(abs(ref), 1e-300)) if ref else worst
            # the table shows them (4 significant digits)
            row = page.locator(f'#numbers-body tr[data-model="{name}"]')
            for measure, ref in (("whole-lobe-abs", whole[name].value[0]), ("epicentre-rel", epi[name]["rel"].value[0])):
                shown = float(row.locator(f'td[data-measure="{measure}"]').inner_text())
                assert abs(shown - ref) <= 0.01 * abs(ref) + 1e-15, (name, n, measure, shown, ref)
        curves = page.evaluate("""() => { const c = window.cubicbrdfExplorer.curves;
            return {n: c.n, x: Array.from(c.x), exact: Array.from(c.exact),
                    models: Object.fromEntries(Object.entries(c.models).map(([k, v]) => [k, Array.from(v)]))}; }""")
        assert curves["n"] == n
        x = np.asarray(curves["x"])
        assert x.size > 700 and x.min() >= 0 and x.max() == 1.0
        mismatch = {}
        for name in ALL:
            ref = np.asarray(lobe(x, n, method=name, backend="numpy"), dtype=np.float64)
            got = np.asarray(curves["models"][name])
            mismatch[name] = float((np.abs(got - ref) / np.maximum(1.0, np.abs(ref))).max())
        assert np.abs(np.asarray(curves["exact"]) - x ** n).max() <= 1e-15
        # the polar plot's points are (f sin t, f cos t) of the same models
        polar = page.evaluate("window.cubicbrdfExplorer.polar")  # [exact, *models], each [xs, ys]
        px, py = (np.asarray(v) for v in polar[0])
        theta = np.arctan2(px, py)
        keep = np.hypot(px, py) > 1e-300
        assert keep.sum() > 100
        assert np.abs(np.hypot(px, py)[keep] - np.cos(theta[keep]) ** n).max() <= 1e-12
        reports.append((n, worst, mismatch))
        assert max(mismatch.values()) <= 1e-6, mismatch
    for n, worst, mismatch in reports:
        print(f"n = {n}: page vs analysis, worst relative difference {worst:.3g}; "
              f"curves vs numpy, worst |f_page - f_numpy| / max(1, |f|) {max(mismatch.values()):.3g} "
              f"({max(mismatch, key=mismatch.get)})")
    assert page.errors == []


@pytest.mark.slow
def test_permalink_restores_the_state_and_the_light_can_be_dragged(page, site_url, browser):  # noqa: F811
    open_page(page, site_url, "#n=123.4&models=schlick,poly8&light=-40,20&scene=torus&gain=6")
    state = page.evaluate("window.cubicbrdfExplorer.state")
    assert state == {"n": 123.4, "models": ["schlick", "poly8"], "light": {"azimuth": -40, "elevation": 20},
                     "scene": "torus", "gain": 6}
    assert page.input_value("#exponent-value") == "123.4"
    assert page.input_value("#scene") == "torus"
    assert page.is_checked('input[data-model="poly8"]') and not page.is_checked('input[data-model="cubic"]')
    assert page.input_value("#light-azimuth") == "-40"
    # the light: arrow keys on a focused view, then a Shift-drag
    before = pixels(page, '.view[data-model="poly8"]')
    page.focus('.view[data-model="poly8"]')
    page.keyboard.press("ArrowLeft")
    page.wait_for_function("window.cubicbrdfExplorer.state.light.azimuth === -45")
    box = page.locator('.view[data-model="poly8"]').bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.keyboard.down("Shift")
    page.mouse.move(cx, cy)
    page.mouse.down()
    page.mouse.move(cx + 0.3 * box["width"], cy - 0.2 * box["height"], steps=4)
    page.mouse.up()
    page.keyboard.up("Shift")
    settle(page)
    light = page.evaluate("window.cubicbrdfExplorer.state.light")
    assert light != {"azimuth": -45, "elevation": 20}
    assert np.abs(pixels(page, '.view[data-model="poly8"]') - before).max() > 0.05
    # Shift + arrows on a focused view orbit the (shared) camera
    camera = page.evaluate("window.cubicbrdfExplorer.views.camera.position.toArray()")
    page.focus('.view[data-model="stock"]')
    page.keyboard.press("Shift+ArrowLeft")
    settle(page)
    moved = page.evaluate("window.cubicbrdfExplorer.views.camera.position.toArray()")
    assert np.abs(np.subtract(moved, camera)).max() > 0.01
    assert np.linalg.norm(moved) == pytest.approx(np.linalg.norm(camera), rel=1e-6)  # an orbit, not a zoom
    # the slider, by keyboard: one step is 1/100 decade
    page.focus("#exponent")
    page.keyboard.press("ArrowRight")
    page.wait_for_function("window.cubicbrdfExplorer.state.n !== 123.4")
    settle(page)
    after = page.evaluate("window.cubicbrdfExplorer.state")
    slider = int(page.input_value("#exponent"))
    assert abs(slider - 1000 * np.log10(123.4)) <= 11  # one step of 10 from where 123.4 put it
    assert after["n"] == pytest.approx(10 ** (slider / 1000), rel=1e-3)
    url = page.url
    assert "#n=" in url and "light=" in url
    # a fresh page at that URL comes back in the same state
    other = browser.new_context(viewport={"width": 1280, "height": 800}).new_page()
    errors = []
    other.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    open_page(other, url)
    assert other.evaluate("window.cubicbrdfExplorer.state") == after
    # an edited permalink (a hash change, no reload) is applied; what is wrong in it is reported on the page
    other.goto(site_url + "#n=abc&models=cubic,nosuch")
    other.wait_for_function("window.cubicbrdfExplorer.state.models.join() === 'cubic'")
    problems = other.inner_text("#problems")
    assert "n must be a number in [1, 10000], got 'abc'" in problems and "unknown models nosuch" in problems
    assert other.evaluate("window.cubicbrdfExplorer.state.n") == 25  # the bad n takes the default
    other.context.close()
    assert errors == [] and page.errors == []


@pytest.fixture(scope="module")
def explorer(browser, site_url):  # noqa: F811
    """One explorer page for the small interaction tests below (each sets the hash it needs)."""
    context = browser.new_context(viewport={"width": 1280, "height": 800},
                                  permissions=["clipboard-read", "clipboard-write"])
    pg = context.new_page()
    pg.errors = []
    pg.on("console", lambda msg: pg.errors.append(f"console.{msg.type}: {msg.text}") if msg.type == "error" else None)
    pg.on("pageerror", lambda exc: pg.errors.append(f"pageerror: {exc}"))
    open_page(pg, site_url, "#n=25&models=poly8")
    yield pg
    context.close()


def set_hash(pg, fragment: str, ready: str) -> None:
    """Edit the URL's hash (no reload) and wait until the page shows ``ready`` (a JS condition)."""
    pg.evaluate("(h) => { location.hash = h; }", fragment)
    pg.wait_for_function(ready)
    settle(pg)


@pytest.mark.slow
def test_plot_drag_zoom_changes_the_x_range_and_a_double_click_resets_it(explorer):
    set_hash(explorer, "#n=25&models=poly8", "window.cubicbrdfExplorer.state.n === 25")
    for plot in ("lobe", "log"):
        before = explorer.evaluate("window.cubicbrdfExplorer.plotRanges()")[plot]
        box = explorer.locator(f"#plot-{plot} .u-over").bounding_box()
        y = box["y"] + box["height"] / 2
        explorer.mouse.move(box["x"] + 0.3 * box["width"], y)
        explorer.mouse.down()
        explorer.mouse.move(box["x"] + 0.6 * box["width"], y, steps=5)
        explorer.mouse.up()
        after = explorer.evaluate("window.cubicbrdfExplorer.plotRanges()")[plot]
        span = before[1] - before[0]
        assert before[0] == 0 and span > 0
        assert after[0] == pytest.approx(before[0] + 0.3 * span, abs=0.03 * span), (plot, before, after)
        assert after[1] == pytest.approx(before[0] + 0.6 * span, abs=0.03 * span), (plot, before, after)
        explorer.mouse.dblclick(box["x"] + box["width"] / 2, y)
        assert explorer.evaluate("window.cubicbrdfExplorer.plotRanges()")[plot] == before
    assert explorer.errors == []


@pytest.mark.slow
def test_a_hash_edit_takes_the_defaults_for_what_it_leaves_out(explorer):
    set_hash(explorer, "#n=50&models=poly8&light=-40,20&scene=torus&gain=6",
             "window.cubicbrdfExplorer.state.n === 50")
    assert explorer.evaluate("window.cubicbrdfExplorer.state")["light"] == {"azimuth": -40, "elevation": 20}
    set_hash(explorer, "#n=30&models=cubic", "window.cubicbrdfExplorer.state.n === 30")
    state = explorer.evaluate("window.cubicbrdfExplorer.state")
    assert state == {"n": 30, "models": ["cubic"], "light": {"azimuth": 35, "elevation": 30}, "scene": "sphere", "gain": 4}
    assert explorer.input_value("#light-azimuth") == "35" and explorer.input_value("#gain") == "4"
    # a bad value takes the default too (and is reported)
    set_hash(explorer, "#n=abc&models=cubic&gain=6", "window.cubicbrdfExplorer.state.gain === 6")
    assert explorer.evaluate("window.cubicbrdfExplorer.state.n") == 25
    assert explorer.errors == []


@pytest.mark.slow
def test_permalink_problems_are_shown_where_the_user_looks(explorer):
    set_hash(explorer, "#n=25&models=poly8", "window.cubicbrdfExplorer.state.n === 25")
    explorer.evaluate("window.scrollTo(0, document.body.scrollHeight)")  # the user is down at the plots
    set_hash(explorer, "#n=25&models=poly8&gain=99", "!document.getElementById('problems').hidden")
    assert "gain must be an integer in [0, 12], got '99'" in explorer.inner_text("#problems")
    seen = explorer.evaluate("""() => {
        const el = document.getElementById('problems'), r = el.getBoundingClientRect();
        const hit = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
        return {top: r.top, bottom: r.bottom, height: r.height, view: innerHeight, hit: el.contains(hit)}; }""")
    assert seen["height"] > 0 and 0 <= seen["top"] and seen["bottom"] <= 0.25 * seen["view"], seen  # at the top
    assert seen["hit"], seen  # on top of whatever is under it
    explorer.click("#problems-dismiss")
    assert explorer.is_hidden("#problems")
    set_hash(explorer, "#n=25&models=poly8", "document.getElementById('problems').hidden")


@pytest.mark.slow
def test_copied_reverts_to_copy(explorer):
    set_hash(explorer, "#n=40&models=poly8", "window.cubicbrdfExplorer.state.n === 40")
    explorer.click("#copy-permalink")
    explorer.wait_for_function("document.getElementById('copy-permalink').textContent === 'Copied'", timeout=2000)
    start = time.monotonic()
    assert explorer.evaluate("navigator.clipboard.readText()") == explorer.url
    explorer.wait_for_function("document.getElementById('copy-permalink').textContent === 'Copy'", timeout=5000)
    assert time.monotonic() - start >= 1.0  # it said so long enough to be read (about 2 s)
    assert explorer.errors == []


# ----------------------------------------------------------------------------- the command line
@pytest.mark.slow
def test_export_works_from_a_plain_static_server_with_bench_costs(page, tmp_path, capsys):  # noqa: F811
    target = tmp_path / "site"
    assert main(["explore", "--export", str(target), "--bench", str(BENCH)]) == 0
    assert "wrote the explorer" in capsys.readouterr().err
    assert is_previous_export(target) == (True, "")
    bench = json.loads(BENCH.read_text())
    with static_server(tmp_path) as url:  # in a sub-folder of the host: every URL of the page is relative
        open_page(page, url + "site/", "#models=cubic,poly8")
        for name in ("stock", "cubic", "poly8"):
            assert pixels(page, f'.view[data-model="{name}"]').std() > 0.05
        cell = page.inner_text('#numbers-body tr[data-model="cubic"] td[data-measure="gl-cost"]')
        assert cell.startswith(f"{bench['gl']['cubic']['marginal_ms']:.2f} ms")
        assert f"({bench['gl']['cubic']['ratio_to_pow']:.2f}× pow)" in cell
    assert page.errors == []
    # again over it: a previous export is replaced
    assert main(["explore", "--export", str(target)]) == 0
    assert json.loads((target / "config.json").read_text())["bench"] is None


def test_export_refuses_a_folder_it_did_not_write(tmp_path, capsys):
    target = tmp_path / "mine"
    target.mkdir()
    (target / "notes.txt").write_text("keep me")
    assert main(["explore", "--export", str(target)]) == 2
    err = capsys.readouterr().err
    assert "is not empty and not a previous export: it has no cubicbrdf-explorer.json" in err
    assert sorted(p.name for p in target.iterdir()) == ["notes.txt"]
    # a previous export with a file added to it is not replaced either
    site = tmp_path / "site"
    assert main(["explore", "--export", str(site)]) == 0
    (site / "extra.html").write_text("mine")
    assert main(["explore", "--export", str(site)]) == 2
    assert "holds files the export did not write (extra.html)" in capsys.readouterr().err
    assert (site / "extra.html").read_text() == "mine"
    # a file is refused; an empty folder is taken
    (tmp_path / "file").write_text("x")
    assert main(["explore", "--export", str(tmp_path / "file")]) == 2
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["explore", "--export", str(empty)]) == 0
    assert (empty / MANIFEST).is_file() and (empty / "index.html").is_file()
    assert main(["explore", "--export", str(tmp_path / "no" / "such")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_export_failure_leaves_nothing(tmp_path, monkeypatch, capsys):
    import cubicbrdf.cli.explore as explore

    calls = {"n": 0}
    real = Path.write_bytes

    def failing(self, data):
        calls["n"] += 1
        if calls["n"] == 5:
            raise OSError(28, "No space left on device")
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", failing)
    assert main(["explore", "--export", str(tmp_path / "site")]) == 1
    assert "No space left on device" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []  # neither the folder nor its hidden staging folder
    assert explore  # the module whose writer failed


@pytest.mark.parametrize(("argv", "message"), [
    (["--port", "abc"], "argument --port: invalid port: 'abc'"),
    (["--port", "-1"], "argument --port: invalid port: -1"),
    (["--port", "65536"], "argument --port: invalid port: 65536"),
    (["--port", "8000", "--export", "x"], "--port has no effect with --export"),
    (["--bench", "/nonexistent/bench.json"], "--bench '/nonexistent/bench.json': no such file"),
])
def test_bad_arguments_exit_2(argv, message, capsys):
    assert main(["explore", "--no-browser", *argv]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(("doc", "message"), [
    ("{not json", "not JSON"),
    ("[1, 2]", "the bench JSON must be an object, got list"),
    ('{"cpu": {}}', "the bench JSON has no 'gl' part"),
    ('{"gl": {"nosuch": {"marginal_ms": 1.0}}}', "the bench JSON's 'gl' has a model 'nosuch' that is not in the registry"),
    ('{"gl": {"cubic": {"marginal_ms": "fast"}}}', "gl.cubic.marginal_ms must be a finite number, got 'fast'"),
    ('{"gl": {"cubic": {"marginal_ms": 1.0, "ratio_to_pow": NaN}}}', "gl.cubic.ratio_to_pow must be a finite number"),
    ('{"gl": {"evaluations": 5}}', "the bench JSON's 'gl' part has no model rows"),
    # an integer beyond float range was an OverflowError (exit 1); nesting past the recursion limit a line without --bench
    ('{"gl": {"cubic": {"marginal_ms": 1' + "0" * 400 + '}}}', "gl.cubic.marginal_ms must be a finite number"),
    ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    (" " * (16 << 20) + "{}", "bytes; a bench JSON is far smaller"),
])
def test_bad_bench_files_exit_2(tmp_path, doc, message, capsys):
    path = tmp_path / "bench.json"
    path.write_text(doc)
    assert main(["explore", "--export", str(tmp_path / "site"), "--bench", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"--bench '{path}'" in err and message in err
    assert not (tmp_path / "site").exists()


def test_bench_costs_copies_the_measured_numbers():
    doc = json.loads(BENCH.read_text())
    costs = bench_costs(doc)
    assert costs["models"]["cubic"]["marginal_ms"] == doc["gl"]["cubic"]["marginal_ms"]
    assert costs["size"] == doc["gl_size"] and costs["lights"] == doc["gl_lights"]
    assert set(costs["models"]) == {k for k, v in doc["gl"].items() if isinstance(v, dict)}


def test_port_in_use_exits_2(tmp_path, capsys):
    with ExplorerServer(tmp_path, 0) as busy:
        port = busy.server_address[1]
        assert main(["explore", "--no-browser", "--port", str(port)]) == 2
    assert f"--port {port}: cannot listen on 127.0.0.1:{port}" in capsys.readouterr().err


def test_serve_prints_the_url_serves_the_site_and_exits_130_on_ctrl_c(tmp_path):
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    proc = subprocess.Popen([sys.executable, "-m", "cubicbrdf", "explore", "--no-browser", "--port", "0"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        line = proc.stdout.readline()
        assert line.startswith("cubicbrdf explore: serving on http://127.0.0.1:"), line
        url = line.split()[4]
        with urllib.request.urlopen(url) as response:
            assert response.headers["Content-Type"] == "text/html; charset=utf-8"
            assert b'id="exponent"' in response.read()
        for path, kind in (("generated/cubicbrdf.js", "text/javascript"), ("generated/three-patch.js", "text/javascript"),
                           ("vendor/three/three.module.js", "text/javascript"), ("config.json", "application/json")):
            with urllib.request.urlopen(url + path) as response:
                assert response.headers["Content-Type"].split(";")[0] == kind
        assert [p.name for p in tmp_path.iterdir() if p.name.startswith("cubicbrdf-explore-")]
        time.sleep(0.2)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 130
    assert "Traceback" not in err and "cubicbrdf: interrupted" in err
    assert '"GET / HTTP/1.1" 200' in err  # requests are logged on stderr
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("cubicbrdf-explore-")]  # the site is removed


def test_without_webgl_the_page_says_so_and_still_computes(page, site_url):  # noqa: F811
    page.add_init_script("""const get = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
            return String(kind).startsWith('webgl') ? null : get.call(this, kind, ...rest); };""")
    open_page(page, site_url, "#models=poly8")
    assert page.inner_text("#gl-problem").startswith("No views: this browser gives no WebGL 2 context")
    errors = page.evaluate("window.cubicbrdfExplorer.errors")
    assert errors["poly8"]["wholeLobeAbs"]["value"] == pytest.approx(whole_lobe_errors([25], models=["poly8"])["poly8"].value[0], rel=0.01)
    # three.js's own console message about the context is the only one
    assert page.errors == ["console.error: THREE.WebGLRenderer: THREE.WebGLRenderer: Error creating WebGL context."]
