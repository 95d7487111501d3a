"""Figures: every function writes non-empty PNG and SVG, is titled, labelled, has a legend, opens no window."""

from __future__ import annotations

import html

import numpy as np
import pytest
from matplotlib import _pylab_helpers
from matplotlib.figure import Figure

from cubicbrdf.analysis import Grid, analyze
from cubicbrdf.plotting import (
    FIGURES,
    plot_attenuation_relative_error,
    plot_combined,
    plot_cubic_error_vs_n,
    plot_cubic_outside_epicentre,
    plot_cubic_vs_exact,
    plot_error_vs_angle,
    plot_float16_error_vs_n,
    plot_schlick_phong_lobes,
    plot_whole_lobe_error_vs_n,
    write_figures,
)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def report():
    return analyze(1, 6, grid=Grid(points=129))


CALLS = {
    "schlick_phong": lambda r, f: plot_schlick_phong_lobes(filename=f),
    "cubic_vs_exact": lambda r, f: plot_cubic_vs_exact(25, filename=f),
    "cubic_error_vs_n": lambda r, f: plot_cubic_error_vs_n(r, filename=f),
    "cubic_outside": lambda r, f: plot_cubic_outside_epicentre(filename=f),
    "combined": lambda r, f: plot_combined(25, filename=f),
    "whole_lobe": lambda r, f: plot_whole_lobe_error_vs_n(r, filename=f),
    "error_vs_angle": lambda r, f: plot_error_vs_angle(filename=f),
    "attenuation": lambda r, f: plot_attenuation_relative_error(25, filename=f),
    "float16": lambda r, f: plot_float16_error_vs_n(r, filename=f),
}


def _axes(axes):
    return list(np.atleast_1d(axes).flat)


@pytest.mark.parametrize("name", list(CALLS))
def test_figure_writes_png_and_svg(name, report, tmp_path):
    png, svg = tmp_path / f"{name}.png", tmp_path / f"{name}.svg"
    fig, axes = CALLS[name](report, [png, svg])
    assert isinstance(fig, Figure)
    assert png.stat().st_size > 1000 and png.read_bytes()[:8] == PNG_SIGNATURE
    text = svg.read_text()
    assert svg.stat().st_size > 1000 and text.lstrip().startswith("<?xml") and "<svg" in text
    visible = [ax for ax in _axes(axes) if ax.get_visible()]
    title = fig.get_suptitle() or visible[0].get_title()
    assert title and html.escape(title, quote=False) in text  # titled; text kept as text in the SVG
    for ax in visible:
        assert ax.get_title() and ax.get_xlabel() and ax.get_ylabel()
    assert any(ax.get_legend() is not None for ax in visible)


def test_no_window_and_no_pyplot_figure(report, tmp_path):
    before = _pylab_helpers.Gcf.get_num_fig_managers()
    for call in CALLS.values():
        call(report, None)
    assert _pylab_helpers.Gcf.get_num_fig_managers() == before == 0


def test_single_filename_and_deterministic_svg(tmp_path):
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    plot_combined(25, filename=a)
    plot_combined(25, filename=str(b))
    assert a.read_bytes() == b.read_bytes()  # no date, fixed ids: regenerated docs diff cleanly


def test_cubic_figure_marks_the_off_scale_peak():
    fig, ax = plot_cubic_vs_exact(25)
    assert any("22.9" in t.get_text() for t in ax.texts)


def test_error_vs_angle_panels():
    fig, axes = plot_error_vs_angle((5, 25, 100))
    assert axes.shape == (2, 2) and not axes.flat[3].get_visible()
    assert [ax.get_title().split(" (")[0] for ax in axes.flat[:3]] == ["n = 5", "n = 25", "n = 100"]


@pytest.mark.slow
def test_write_figures_writes_every_figure(report, tmp_path, monkeypatch):
    # each figure itself is drawn and checked by test_figure_writes_png_and_svg and, all of them through
    # write_figures, by test_analysis.py's CLI test: here cheap stand-ins check which, where and in what order
    import matplotlib.pyplot as plt

    import cubicbrdf.plotting as plotting

    calls = []

    def stand_in(stem):
        def make(got):
            calls.append((stem, got))
            fig, ax = plt.subplots()
            ax.set_title(stem)
            return fig, ax
        return make

    monkeypatch.setattr(plotting, "FIGURES", {stem: stand_in(stem) for stem in FIGURES})
    paths = write_figures(report, tmp_path)
    assert [p.name for p in paths] == [f"{stem}.{fmt}" for stem in FIGURES for fmt in ("png", "svg")]
    assert calls == [(stem, report) for stem in FIGURES]  # each figure drawn once, from the report
    assert all(p.stat().st_size > 1000 for p in paths)
    assert all(p.parent == tmp_path for p in paths)


def test_write_figures_errors(report, tmp_path):
    with pytest.raises(ValueError, match="directory must be an existing directory"):
        write_figures(report, tmp_path / "missing")
    with pytest.raises(ValueError, match="unknown format 'gif'"):
        write_figures(report, tmp_path, formats=("gif",))
    with pytest.raises(TypeError, match="formats must be a sequence"):
        write_figures(report, tmp_path, formats="png")
