"""The figures, animation and widget of chapter "The smallest pitch" (dragon_lib.viz.pitch):
they draw the values dragon_lib.pitch computes, where they should."""

import matplotlib

matplotlib.use("Agg")

import inspect  # noqa: E402
import re  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from drawn import widget_state_panels  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from dragon_lib import CONTEST_DRAGON  # noqa: E402
from dragon_lib.collision import bench_outlines  # noqa: E402
from dragon_lib.pitch import (  # noqa: E402
    clearance_along_path,
    clearance_curves,
    critical_passage,
    path_clearance,
)
from dragon_lib.viz import pitch as pp  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.animation import CoilInAnimation  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


@pytest.fixture(scope="module")
def answer(contest_min_pitch):
    return contest_min_pitch


def _by_label(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


# --- the figures ----------------------------------------------------------------------------


def test_clearance_curves_figure(answer):
    p = answer.pitch_m
    curves = clearance_curves([0.43, p], n_path=30, n_zoom=120)
    fig = pp.plot_clearance_curves(curves, answer_pitch=p)
    ax, zoom = fig.axes
    lines = _by_label(zoom)
    black = lines[f"p = {p:.4f} m (smallest)"]
    np.testing.assert_allclose(black.get_ydata(), 100 * curves.zoom_value_m[1])  # cm
    assert black.get_color() == style.INK
    np.testing.assert_allclose(
        _by_label(ax)["p = 0.4300 m"].get_ydata(), 100 * curves.path_value_m[0]
    )
    # the boundary line at 4.5 m, the x axis running inwards
    assert any(np.all(ln.get_xdata() == 4.5) for ln in zoom.get_lines())
    x0, x1 = zoom.get_xlim()
    assert x0 > x1
    # the star at the critical dip, at zero, near the critical radius
    (star,) = [ln for ln in zoom.get_lines() if ln.get_marker() == "*"]
    assert star.get_ydata()[0] == 0
    assert abs(star.get_xdata()[0] - answer.critical.head_radius_m) < 0.01
    # dots at the boundary values
    dots = [ln for ln in zoom.get_lines() if ln.get_marker() == "o"]
    np.testing.assert_allclose(
        sorted(d.get_ydata()[0] for d in dots), sorted(100 * curves.zoom_value_m[:, 0])
    )
    # overlap shaded only for 0.43 m (the answer's curve never goes below zero)
    assert curves.zoom_value_m[0].min() < 0 <= curves.zoom_value_m[1].min() + 1e-9
    shaded = [c for c in zoom.collections if len(c.get_paths())]
    assert len(shaded) == 1
    lowest = min(v[1] for path in shaded[0].get_paths() for v in path.vertices)
    assert lowest == pytest.approx(100 * curves.zoom_value_m[0].min())


def test_separation_vs_pitch_marks_both_roots():
    pitches = [0.40, 0.45, 0.50]
    path = [-0.05, -0.0003, 0.05]
    boundary = [-0.02, 0.02, 0.07]
    fig = pp.plot_separation_vs_pitch(
        pitches, path, boundary, answer_pitch=0.4503, boundary_pitch_m=0.4202
    )
    ax = fig.axes[0]
    lines = _by_label(ax)
    np.testing.assert_allclose(lines["whole path g(p)"].get_ydata(), [-5, -0.03, 5])
    np.testing.assert_allclose(lines["at the boundary only"].get_ydata(), [-2, 2, 7])
    star = lines["smallest pitch 0.450300 m"]
    diamond = lines["boundary-only pitch 0.420200 m"]
    assert (star.get_xdata()[0], star.get_ydata()[0]) == (0.4503, 0)
    assert (diamond.get_xdata()[0], diamond.get_ydata()[0]) == (0.4202, 0)
    (span,) = [p for p in ax.patches if p.get_label().startswith("clear at the boundary")]
    x0, x1 = span.get_x(), span.get_x() + span.get_width()
    assert (x0, x1) == (pytest.approx(0.4202), pytest.approx(0.4503))


def test_critical_contact_figure(answer):
    c = answer.critical
    fig = pp.plot_critical_contact(answer)
    overview, zoom = fig.axes[:2]
    # the disc, diameter 9 m
    (disc,) = [p for p in overview.patches if isinstance(p, Circle)]
    assert disc.get_radius() == 4.5
    # the touching pair highlighted red and blue, at the critical state
    highlighted = [p for p in overview.patches if isinstance(p, Polygon)]
    assert len(highlighted) == 2
    corners = bench_outlines(c.xy)
    for patch, k, colour in zip(highlighted, c.benches, style.PAIR, strict=True):
        np.testing.assert_allclose(patch.get_xy()[:4], corners[k])
        np.testing.assert_allclose(patch.get_facecolor(), matplotlib.colors.to_rgba(colour))
    # the contact corner starred in both panels; the zoom is centred on it and says touching
    for ax in (overview, zoom):
        (star,) = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
        np.testing.assert_allclose(np.ravel(star.get_xydata()), c.contact_point)
    x0, x1 = zoom.get_xlim()
    assert (x0 + x1) / 2 == pytest.approx(c.contact_point[0]) and x1 - x0 == pytest.approx(2.0)
    assert "touching" in zoom.get_title() and "body bench 19" in zoom.get_title()
    assert f"{answer.pitch_m:.6f}" in overview.get_title()


def test_boundary_shortcut_shows_overlap_then_clear():
    worst = path_clearance(0.435)
    assert worst.value_m < 0
    fig = pp.plot_boundary_shortcut(worst)
    a, b = fig.axes[:2]
    assert "overlapping" in a.get_title() and f"{worst.head_radius_m:.4f}" in a.get_title()
    assert "clearance" in b.get_title() and "head 4.5000 m" in b.get_title()
    c_boundary = clearance_along_path(0.435, [4.5])[0][0]
    assert c_boundary > 0
    (star,) = [ln for ln in a.get_lines() if ln.get_marker() == "*"]
    np.testing.assert_allclose(np.ravel(star.get_xydata()), worst.contact_point)
    assert not [ln for ln in b.get_lines() if ln.get_marker() == "*"]


def test_min_pitch_vs_diameter_figure(answer):
    bd = np.array([8.9, 9.0, 9.1, 9.2])
    bq = np.array([0.43, 0.42, 0.445, 0.44])
    fig = pp.plot_min_pitch_vs_diameter(
        [9.0], [answer], boundary_diameters_m=bd, boundary_pitches_m=bq
    )
    ax = fig.axes[0]
    lines = _by_label(ax)
    assert lines["smallest pitch, whole path"].get_ydata().tolist() == [answer.pitch_m]
    np.testing.assert_array_equal(lines["checking only at the boundary"].get_ydata(), bq)
    np.testing.assert_array_equal(
        lines["largest boundary-only pitch further out"].get_ydata(), [0.445, 0.445, 0.445, 0.44]
    )
    assert [t.get_text() for t in ax.texts] == ["19"]  # the outer bench touched


def test_pitch_state_figure():
    r = np.linspace(4.5, 5.0, 40)
    v = clearance_along_path(0.44, r)[0]
    fig = pp.plot_pitch_state(0.44, 4.6, curve=(r, v))
    curve_ax, turns, zoom = fig.axes[:3]
    np.testing.assert_allclose(curve_ax.get_lines()[0].get_ydata(), 100 * v)
    value, i, j = clearance_along_path(0.44, [4.6], margin_m=0.3)
    (dot,) = [ln for ln in curve_ax.get_lines() if ln.get_marker() == "o"]
    assert dot.get_xdata()[0] == 4.6 and dot.get_ydata()[0] == pytest.approx(100 * value[0])
    assert f"{100 * value[0]:+.2f} cm" in curve_ax.get_title()
    (benches,) = [c for c in turns.collections if isinstance(c, PolyCollection)]
    assert len(benches.get_paths()) == CONTEST_DRAGON.n_benches
    assert any(isinstance(p, Circle) and p.get_radius() == 4.5 for p in turns.patches)
    names = CONTEST_DRAGON.bench_name
    assert f"{names(int(i[0]))} and {names(int(j[0]))}" in zoom.get_title()


def test_single_panel_figures_draw_on_a_given_axes(answer):
    fig, (left, right) = plt.subplots(1, 2)
    out = pp.plot_separation_vs_pitch(
        [0.40, 0.45],
        [-0.05, 0.05],
        [-0.02, 0.07],
        answer_pitch=0.4503,
        boundary_pitch_m=0.42,
        ax=left,
    )
    assert out is fig and "whole path g(p)" in _by_label(left)
    out = pp.plot_min_pitch_vs_diameter(
        [9.0], [answer], boundary_diameters_m=[8.9, 9.0], boundary_pitches_m=[0.43, 0.42], ax=right
    )
    assert out is fig and "smallest pitch, whole path" in _by_label(right)
    plt.close(fig)


def test_panels_return_their_axes(answer):
    curves = clearance_curves([0.43, answer.pitch_m], n_path=10, n_zoom=20)
    fig, axes = plt.subplots(1, 4)
    assert pp.draw_path_clearance(axes[0], curves, answer_pitch=answer.pitch_m) is axes[0]
    assert pp.draw_zoom_clearance(axes[1], curves) is axes[1]
    assert not [ln for ln in axes[1].get_lines() if ln.get_marker() == "*"]  # no answer: no star
    r = np.linspace(4.5, 4.8, 10)
    curve = (r, clearance_along_path(0.44, r)[0])
    drawn = pp.draw_state_curve(axes[2], curve, 4.6, -0.01, pitch=0.44, turn_radius_m=4.5)
    (dot,) = [ln for ln in drawn.get_lines() if ln.get_marker() == "o"]
    assert dot.get_color() == style.OVERLAP and dot.get_ydata()[0] == pytest.approx(-1.0)
    pp.draw_state_curve(axes[3], curve, 4.6, 0.01, pitch=0.44, turn_radius_m=4.5)
    (dot,) = [ln for ln in axes[3].get_lines() if ln.get_marker() == "o"]
    assert dot.get_color() == style.CLEAR
    plt.close(fig)


def test_passage_panels_draw_the_frames(answer):
    passage = critical_passage(answer, frames=4, from_radius_m=4.7)
    fig, (ax, view) = plt.subplots(1, 2)
    for k in range(4):
        ax.clear()
        view.clear()
        pp.draw_passage_curve(ax, passage, k)
        pp.draw_passage_pair(view, passage, k, window_m=1.9)
        (dot,) = [ln for ln in ax.get_lines() if ln.get_marker() == "o"]
        assert dot.get_ydata()[0] == pytest.approx(100 * passage.value_m[k])
        assert f"head {passage.radii_m[k]:.3f} m" in ax.get_title()
        stars = [ln for ln in view.get_lines() if ln.get_marker() == "*"]
        assert bool(stars) == (k == passage.critical_frame)
    assert ax.get_xlim() == (4.7, 4.5)
    plt.close(fig)


def test_colours_come_from_style():
    source = inspect.getsource(pp)
    assert not re.findall(r"[\"'](#[0-9a-fA-F]{3,8}|0\.\d+|white|black|k)[\"']", source)
    assert "plt.cm." not in source


# --- the animation and the widget -----------------------------------------------------------


@pytest.mark.slow
def test_critical_passage_animation(answer):
    anim = pp.animate_critical_passage(answer, frames=5, from_radius_m=4.7)
    assert isinstance(anim, CoilInAnimation)
    html = anim.to_jshtml()
    assert html.count("data:image/jpeg;base64") == 5  # 4 evenly spaced + the critical moment
    assert len(html) < 5 * 80_000
    ax = anim._fig.axes[0]  # after the last frame: the head at the boundary
    assert "head 4.500 m" in ax.get_title()
    (dot,) = [ln for ln in ax.get_lines() if ln.get_marker() == "o"]
    assert dot.get_ydata()[0] == pytest.approx(
        100 * clearance_along_path(answer.pitch_m, [4.5])[0][0]
    )


def test_critical_passage_stars_one_frame(answer):
    anim = pp.animate_critical_passage(answer, frames=4, from_radius_m=4.7)
    view = anim._fig.axes[1]
    starred = []
    for k in range(4):
        anim._func(k)  # draw frame k
        stars = [ln for ln in view.get_lines() if ln.get_marker() == "*"]
        if stars:
            starred.append(k)
            np.testing.assert_allclose(
                np.ravel(stars[0].get_xydata()), answer.critical.contact_point
            )
            assert "touching" in view.get_title()
    assert len(starred) == 1
    title = view.get_title()  # time, pair and clearance on three lines: fits the panel
    assert title.count("\n") == 2 and title.startswith("t = ")


@pytest.mark.slow
def test_pitch_explorer_has_the_answer_among_its_states(answer):
    pytest.importorskip("ipywidgets")
    from dragon_lib.viz.widgets import render_png

    explorer = pp.pitch_explorer(
        pitch=0.44, pitch_range=(0.44, 0.46), pitch_step=0.02, radius_span_m=0.5, critical=answer
    )
    pitch, radius = explorer.kwargs_widgets
    p_star, r_star = answer.pitch_m, answer.critical.head_radius_m
    assert explorer.grids["pitch"].values == (0.44, p_star, 0.46)
    assert explorer.grids["head_radius"].values == (4.5, r_star, 5.0)
    assert explorer.kwargs == {"pitch": 0.44, "head_radius": 4.5}
    assert pitch.description == "pitch (m)" and pitch.options[1][0] == f"{p_star:.4f} = p*"
    pitch.index, radius.index = 1, 1  # p*, with the head where its benches touch
    png, _ = explorer.shown()
    curve = pp.clearance_curve(p_star, 4.5, 5.0, n=150)
    assert png == render_png(pp.plot_pitch_state(p_star, r_star, curve=curve, stacked=True))
    plt.close("all")


def test_step_proof_figure_draws_the_computed_bounds_and_benches(answer):
    from dragon_lib.pitch import step_proof

    proof = step_proof(answer.proved_pitch_m, answer.critical.head_radius_m + 0.4, 19, step_m=1.0)
    fig = pp.plot_step_proof(proof)
    fixed, turning, curve = fig.axes
    assert len(fixed.patches) == len(turning.patches) == 10  # two benches at five moments
    assert np.allclose(fixed.patches[-1].get_xy()[:4], proof.fixed[-1, 1])
    assert np.allclose(turning.patches[0].get_xy()[:4], proof.turning[0, 0])
    line = _by_label(curve)["exact clearance, every moment"]
    assert np.allclose(line.get_ydata(), 100 * proof.clearance_m)
    segments = [c for c in curve.collections if c.get_label().startswith("bound")]
    assert len(segments) == len(proof.levels)
    for seg, (_, bound) in zip(segments, proof.levels, strict=True):
        assert np.allclose([s[0, 1] for s in seg.get_segments()], 100 * bound)
    plt.close(fig)


@pytest.mark.slow
def test_the_widgets_states_share_one_layout_with_room_for_every_label(answer):
    """The stacked figure (the widget's) has fixed panels: the same in every state, and
    every text of every state inside the figure, none overlapping, at the extremes of the
    widget's grids (its first and last pitch, p*; the disc's edge, the contact, 6 m)."""
    places = set()
    for p in (0.40, answer.pitch_m, 0.55):
        curve = pp.clearance_curve(p, 4.5, 6.0, n=150)
        for r in (4.5, answer.critical.head_radius_m, 6.0):
            fig = pp.plot_pitch_state(p, r, curve=curve, stacked=True)
            places.add(widget_state_panels(fig, p, r))
    assert len(places) == 1
