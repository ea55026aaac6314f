"""The figures and widget of chapter "The paper's limit cycle" (dragon_lib.viz.limit_cycle):
lines at the computed trajectories, markers at the bisection results, the widget's controls.
The computations they draw are tested in tests/test_limit_cycle.py."""

import math

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from dragon_lib.limit_cycle import (  # noqa: E402
    PAPER_MIN_PITCH_CM,
    LimitCycle,
    bisect_b,
    corrected_pitch,
    pitch_sweep,
)
from dragon_lib.viz import limit_cycle as lcp  # noqa: E402
from dragon_lib.viz.legibility import WIDGET_PX, legibility  # noqa: E402

MODEL = LimitCycle()
INWARD = MODEL.with_(reading="inward")


def _lines(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


def _assert_legible(fig):
    """``fig`` as the book shows a cell's figure: text >= 11 px, no labels overlapping."""
    measured = legibility(fig)
    assert measured.ok, measured.describe()


def test_trajectories_are_drawn_at_the_computed_spirals():
    bs = [0.03, 0.08]
    fig = lcp.plot_trajectories([MODEL, INWARD], bs, n=501)
    assert isinstance(fig, Figure) and len(fig.axes) == 4
    for row, model in enumerate((MODEL, INWARD)):
        ax_r, ax_xy = fig.axes[2 * row], fig.axes[2 * row + 1]
        lines = _lines(ax_r)
        for k, b in enumerate(bs):
            theta, r = model.trajectory(b, n=501)
            line = lines[f"b = {b:.4g} m/rad"]
            np.testing.assert_allclose(line.get_xdata(), theta / (2 * math.pi))
            np.testing.assert_allclose(line.get_ydata(), r)
            plane = [ln for ln in ax_xy.get_lines() if len(ln.get_xdata()) == 501][k]
            np.testing.assert_allclose(
                plane.get_xydata(), np.c_[r * np.cos(theta), r * np.sin(theta)]
            )
        assert lines["$r_c$ = 4.5 m"].get_ydata()[0] == 4.5
        assert ax_xy.patches[0].get_radius() == 4.5  # the disc
    # as printed it coils out; inward, b = 0.03 < lambda stalls at the dotted radius
    assert "coils out" in fig.axes[0].get_title() and "coils in" in fig.axes[2].get_title()
    dotted = [ln for ln in fig.axes[2].get_lines() if ln.get_linestyle() == ":"]
    assert len(dotted) == 1
    assert dotted[0].get_ydata()[0] == pytest.approx(INWARD.stall_radius(0.03))
    # one legend under the panels names the lines of both rows
    assert [ax.get_legend() for ax in fig.axes] == [None] * 4
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()][:2] == ["b = 0.03 m/rad", "b = 0.08 m/rad"]


@pytest.mark.slow
def test_trajectories_as_the_chapter_draws_them_are_legible():
    fig = lcp.plot_trajectories([MODEL, INWARD], [0.03, 0.045, 0.06, 0.08])
    assert fig.get_figwidth() <= lcp.style.COLUMN_IN
    _assert_legible(fig)
    _assert_legible(lcp.plot_trajectories(INWARD, [corrected_pitch(MODEL).b]))


@pytest.mark.slow
def test_bisection_figure_shows_each_step():
    printed = bisect_b(MODEL, rule="published")
    corrected = bisect_b(INWARD, rule="corrected")
    fig = lcp.plot_bisection(printed, corrected)
    assert len(fig.axes) == 4
    for col, result in enumerate((printed, corrected)):
        history = np.array(result.history)
        top = _lines(fig.axes[col])  # the 2 x 2 grid, row-major: top row first
        for k, name in enumerate(("$b_{low}$", "$b_{high}$", "$b_{mid}$")):
            np.testing.assert_array_equal(top[name].get_ydata(), history[:, k])
            np.testing.assert_array_equal(top[name].get_xdata(), np.arange(1, len(history) + 1))
        bottom = _lines(fig.axes[2 + col])
        np.testing.assert_array_equal(bottom[r"$r(\theta_{max})$"].get_ydata(), history[:, 3])
    printed_top = _lines(fig.axes[0])
    assert set(printed_top["$b_{low}$"].get_ydata()) == {0.0}  # b_low never moves
    assert np.all(np.diff(printed_top["$b_{high}$"].get_ydata()) < 0)  # b_high only falls
    assert _lines(fig.axes[3])[r"$r(\theta_{max})$"].get_ydata()[-1] == pytest.approx(4.5, abs=1e-7)
    _assert_legible(fig)  # the chapter's arguments


@pytest.mark.slow
def test_final_radius_figure_marks_the_bisection_results():
    alphas = [1.0, 2.0]
    results = [corrected_pitch(MODEL, alpha=a) for a in alphas]
    bs = np.linspace(0.01, 0.09, 9)
    fig = lcp.plot_final_radius(MODEL, bs, alphas, results)
    ax, zoom = fig.axes
    for a, res in zip(alphas, results, strict=True):
        curve = _lines(ax)[f"α = {a:g} 1/m"]
        m = INWARD.with_(alpha=a)
        np.testing.assert_allclose(curve.get_ydata(), [m.final_radius(b) for b in bs])
        for axes in (ax, zoom):
            dot = _lines(axes)[f"bisection, α = {a:g}"]
            assert dot.get_xdata()[0] == res.b and dot.get_ydata()[0] == res.final_radius_m
            assert res.final_radius_m == pytest.approx(4.5, abs=1e-7)
    plain = _lines(ax)[r"plain spiral $r_0 - b\theta_{max}$"]
    np.testing.assert_allclose(plain.get_ydata(), 10 - bs * 40 * math.pi)
    x0, x1 = zoom.get_xlim()
    assert x0 < MODEL.lam < x1
    assert zoom.get_position().y1 < ax.get_position().y0  # stacked: the zoom below
    _assert_legible(fig)


@pytest.mark.slow
def test_final_radius_as_the_chapter_draws_it_is_legible():
    alphas = [0.5, 1.0, 2.0, 3.0]
    results = [corrected_pitch(MODEL, alpha=a) for a in alphas]
    bs = np.unique(np.r_[np.linspace(0.005, 0.1, 58), np.linspace(0.0375, 0.0625, 61)])
    _assert_legible(lcp.plot_final_radius(MODEL, bs, alphas, results))


def test_pitch_dependence_draws_the_sweeps_and_the_reference_pitches():
    lams = [0.0, 0.05]
    by_alpha = {2.0: pitch_sweep(MODEL, "lam", lams, tol=1e-6)}
    r0s, turns = [8.0, 12.0], [10.0, 20.0]
    by_r0 = pitch_sweep(MODEL, "r0", r0s, tol=1e-6)
    by_turns = pitch_sweep(MODEL, "theta_max", 2 * math.pi * np.array(turns), tol=1e-6)
    fig = lcp.plot_pitch_dependence(
        lams, by_alpha, r0s, by_r0, turns, by_turns, collision_pitch_m=0.4503373930, model=MODEL
    )
    ax_l, ax_r0, ax_t = fig.axes
    np.testing.assert_array_equal(_lines(ax_l)["α = 2 1/m"].get_ydata(), by_alpha[2.0])
    np.testing.assert_allclose(_lines(ax_l)["2π λ"].get_ydata(), 2 * math.pi * np.array(lams))
    np.testing.assert_array_equal(_lines(ax_r0)["bisection"].get_ydata(), by_r0)
    np.testing.assert_array_equal(_lines(ax_t)["bisection"].get_ydata(), by_turns)
    np.testing.assert_allclose(_lines(ax_t)["λ = 0"].get_ydata(), 5.5 / np.array(turns))
    for ax in fig.axes:
        lines = _lines(ax)
        assert lines["collision-based pitch 0.4503 m"].get_ydata()[0] == 0.4503373930
        assert lines['printed "R = 45.03 cm"'].get_ydata()[0] == PAPER_MIN_PITCH_CM / 100
    # lambda across the top; r0 and the turns below, one legend under both
    assert ax_l.get_position().y0 > max(ax_r0.get_position().y1, ax_t.get_position().y1)
    assert ax_r0.get_legend() is None and ax_t.get_legend() is None and len(fig.legends) == 1
    _assert_legible(fig)


def test_trajectory_text_reports_end_and_stall():
    text = lcp.trajectory_text(INWARD, 0.03)
    assert f"{INWARD.final_radius(0.03):.4f} m, outside" in text
    assert f"stalls at {INWARD.stall_radius(0.03):.4f} m" in text
    assert "inside" in lcp.trajectory_text(INWARD, 0.08) and "stalls" not in (
        lcp.trajectory_text(INWARD, 0.08)
    )
    assert "stalls" not in lcp.trajectory_text(MODEL, 0.03)  # as printed it never stalls
    b_star = corrected_pitch(MODEL).b
    assert "on the boundary of the disc" in lcp.trajectory_text(INWARD, b_star)
    # a large b runs the integrated radius through zero: the line says so
    assert INWARD.final_radius(0.15) < 0 < INWARD.final_radius(0.08)
    assert "run through the centre" in lcp.trajectory_text(INWARD, 0.15)
    assert "run through the centre" not in lcp.trajectory_text(INWARD, 0.08)


@pytest.mark.slow
def test_explorer_has_the_controls_on_their_grids():
    pytest.importorskip("ipywidgets")
    import ipywidgets as widgets

    explorer = lcp.trajectory_explorer(
        INWARD.with_(lam=0.05), b=0.04, b_grid=(0.03, 0.05, 0.01), marks={"b*": 0.0437}
    )
    controls = {w.description: w for w in explorer.kwargs_widgets}
    assert list(controls) == ["b (m/rad)", "λ (m/rad)", "reading"]
    assert explorer.grids["b"].values == (0.03, 0.04, 0.0437, 0.05)
    assert explorer.grids["lam"].values == (0.0, 0.05, 0.1)
    assert explorer.kwargs == {"b": 0.04, "lam": 0.05, "reading": "inward"}
    assert isinstance(controls["reading"], widgets.Dropdown)
    assert isinstance(controls["b (m/rad)"], widgets.SelectionSlider)
    controls["reading"].index = 1
    assert explorer.kwargs["reading"] == "published"
    assert explorer.n_states == 4 * 3 * 2


def test_panels_draw_on_the_given_axes():
    import matplotlib.pyplot as plt

    from dragon_lib.limit_cycle import final_radius_curve, plain_pitch
    from dragon_lib.viz import style

    fig, axes = plt.subplots(2, 3)
    ax = axes.flat
    assert lcp.draw_radius_curves(ax[0], INWARD, [0.03], n=101) is ax[0]
    assert lcp.draw_spirals(ax[1], INWARD, [0.03], n=101) is ax[1]
    disc = ax[1].patches[0]  # the U-turn disc, in its one colour
    assert disc.get_radius() == 4.5
    assert matplotlib.colors.same_color(disc.get_edgecolor()[:3], style.DISC)
    result = bisect_b(INWARD, rule="corrected", tol=1e-4)
    assert lcp.draw_bisection_bracket(ax[2], result) is ax[2]
    assert lcp.draw_bisection_radius(ax[3], result) is ax[3]
    curves = [final_radius_curve(INWARD, [0.04, 0.06])]
    assert lcp.draw_final_radius(ax[4], INWARD, [2.0], curves, zoom=True) is ax[4]
    drawn = lcp.draw_pitch_against(ax[5], [8.0], [0.3], [plain_pitch(MODEL, r0=8.0)], "r0")
    assert drawn is ax[5]
    assert _lines(ax[5])["λ = 0"].get_ydata()[0] == plain_pitch(MODEL, r0=8.0)
    assert lcp.draw_reference_pitches(ax[5], 0.45) is ax[5]
    plt.close(fig)


@pytest.mark.slow
def test_explorer_shows_the_static_figure_and_the_text():
    pytest.importorskip("ipywidgets")
    import matplotlib.pyplot as plt

    from dragon_lib.viz import style
    from dragon_lib.viz.widgets import render_png

    explorer = lcp.trajectory_explorer(INWARD, b=0.03, b_grid=(0.03, 0.08, 0.05))
    assert explorer.shown()[1] == lcp.trajectory_text(INWARD, 0.03)  # the first view
    b, lam, reading = explorer.kwargs_widgets
    b.index, lam.index, reading.index = 1, 0, 1  # b = 0.08, λ = 0, as printed
    png, text = explorer.shown()
    published = INWARD.with_(lam=0.0, reading="published")
    assert text == lcp.trajectory_text(published, 0.08)
    fig = lcp.plot_trajectories(published, [0.08], width_in=style.WIDGET_IN)
    assert png == render_png(fig)
    measured = legibility(fig, png, dpi=style.WIDGET_DPI, column_px=WIDGET_PX)
    assert measured.ok, measured.describe()
    plt.close("all")
