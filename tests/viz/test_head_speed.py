"""The figures and widget of chapter "How fast can the head go" (dragon_lib.viz.head_speed):
each figure draws the values dragon_lib.head_speed computes, its panels draw on a given
Axes, and the explorer rescales the motion exactly. The computations themselves are tested
in tests/test_head_speed.py."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from drawn import widget_state_panels  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.container import BarContainer  # noqa: E402

from dragon_lib import CONTEST_DRAGON, max_head_speed, u_turn  # noqa: E402
from dragon_lib.head_speed import (  # noqa: E402
    JUNCTION_NAMES,
    JUNCTIONS,
    HeadSpeed,
    bench_angles_deg,
    bench_factors,
    junction_factors,
    straddling_benches,
)
from dragon_lib.paths import UTurnPath  # noqa: E402
from dragon_lib.viz import head_speed as spp  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.legibility import WIDGET_PX, legibility  # noqa: E402

PATH = UTurnPath()


def _assert_legible(fig):
    """``fig`` as the book shows a cell's figure: text >= 11 px, no labels overlapping."""
    measured = legibility(fig)
    assert measured.ok, measured.describe()


@pytest.fixture(scope="module")
def answer(contest_head_speed):
    return contest_head_speed


@pytest.fixture(scope="module")
def peak(answer):
    return u_turn([answer.t_s], head_speed=answer.speed_m_s)


def _by_label(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


# --- figures --------------------------------------------------------------------------------


@pytest.mark.slow
def test_ratio_map_shows_the_ratios(answer):
    s = np.arange(-20.0, 60.0, 0.5)
    m = u_turn(s / 2.0, head_speed=2.0)  # any head speed: the ratios are drawn
    fig = spp.plot_ratio_map(m, answer)
    images = [im for ax in fig.axes for im in ax.get_images()]
    assert len(images) == 2 and all(im.get_gid() == "ratios" for im in images)
    np.testing.assert_allclose(images[0].get_array(), (m.speed / 2.0).T, rtol=1e-12)
    top = fig.axes[0].get_lines()[0]
    np.testing.assert_allclose(top.get_xdata(), s, atol=1e-9)
    np.testing.assert_allclose(top.get_ydata(), m.speed.max(axis=1) / 2.0, rtol=1e-12)
    stars = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "*"]
    assert stars[0].get_xdata()[0] == answer.head_arc_m
    assert stars[0].get_ydata()[0] == answer.peak_ratio
    traced = _by_label(fig.axes[3])
    k = straddling_benches(m)[:, 2].astype(float)
    k[k < 0] = np.nan
    np.testing.assert_allclose(traced[JUNCTION_NAMES["B"]].get_ydata(), k + 0.5)
    tops = [ax.get_position().y0 for ax in fig.axes[:4]]
    assert tops == sorted(tops, reverse=True)  # stacked: whole, its map, zoom, its map
    _assert_legible(fig)


def test_ratio_profiles_are_speed_over_head_speed(answer):
    m = u_turn(np.array([-50.0, 12.1, answer.head_arc_m]) / 1.5, head_speed=1.5)
    fig = spp.plot_ratio_profiles(m, [0, 2], peak_ratio=answer.peak_ratio)
    lines = _by_label(fig.axes[0])
    np.testing.assert_allclose(lines["head at s = -50.00 m"].get_ydata(), m.speed[0] / 1.5)
    at_peak = lines[f"head at s = {answer.head_arc_m:.2f} m"].get_ydata()
    assert at_peak.max() == pytest.approx(answer.peak_ratio, rel=1e-12)
    assert lines["largest ratio"].get_ydata()[0] == answer.peak_ratio
    assert fig.axes[0].get_legend() is None and len(fig.legends) == 1  # under the axes
    _assert_legible(fig)


def test_ratio_profiles_on_a_given_axes(answer):
    m = u_turn(np.array([-50.0, answer.head_arc_m]))
    fig, (ax, bx) = plt.subplots(1, 2)
    assert spp.plot_ratio_profiles(m, [0, 1], ax=bx) is fig
    lines = _by_label(bx)
    np.testing.assert_allclose(lines["head at s = -50.00 m"].get_ydata(), m.speed[0])
    assert not ax.get_lines() and "largest ratio" not in lines
    plt.close(fig)


def test_speed_state_at_the_peak(peak):
    fig = spp.plot_speed_state(peak, 0, limit_m_s=2.0, arrows_bench=0)
    ax, bx = fig.axes[0], fig.axes[1]  # then the colour bar
    benches = next(c for c in ax.collections if isinstance(c, PolyCollection))
    assert benches.get_gid() == "benches" and len(benches.get_paths()) == 223
    colours = benches.get_facecolors()
    for name, k in zip(JUNCTIONS, (7, 2, 0), strict=True):
        np.testing.assert_allclose(colours[k], matplotlib.colors.to_rgba(style.JUNCTIONS[name]))
    speed = next(ln for ln in bx.get_lines() if ln.get_gid() == "speed")
    np.testing.assert_array_equal(speed.get_ydata(), peak.speed[0])
    labels = _by_label(bx)
    assert "limit 2 m/s" in labels
    fastest = next(v for k, v in labels.items() if k.startswith("fastest"))
    np.testing.assert_array_equal(fastest.get_xdata(), [3, 4, 5, 6, 7])
    assert "body 3 to body 7" in fastest.get_label()
    angles = [t.get_text() for t in ax.texts if t.get_text().endswith("°")]
    front, rear = bench_angles_deg(peak)
    assert angles == [f"{front[0, 0]:.1f}°", f"{rear[0, 0]:.1f}°"]
    assert bx.get_position().y1 < ax.get_position().y0  # stacked, the column's width
    _assert_legible(fig)


def test_speed_state_at_the_slowest_moment_is_legible(answer):
    # the chapter's second view: the head bench on T, the angles beside the head's name
    slow = u_turn([12.1 / answer.speed_m_s], head_speed=answer.speed_m_s)
    _assert_legible(spp.plot_speed_state(slow, 0, limit_m_s=2.0, arrows_bench=0))


def test_bench_factors_figure(peak):
    fig = spp.plot_bench_factors(peak, 0, front_benches=10)
    ax, bx = fig.axes
    bars = next(c for c in ax.containers if isinstance(c, BarContainer))
    heights = [b.get_height() for b in bars]
    np.testing.assert_allclose(heights, bench_factors(peak)[0, :10])
    product = next(ln for ln in bx.get_lines() if ln.get_gid() == "product")
    np.testing.assert_allclose(product.get_ydata(), peak.speed[0] / peak.speed[0, 0], rtol=1e-12)
    _assert_legible(spp.plot_bench_factors(peak, 0))  # the chapter's twelve benches


def test_junction_factors_figure(answer):
    m = u_turn(np.arange(12.0, 17.0, 0.05))
    fig = spp.plot_junction_factors(m, answer)
    lines = _by_label(fig.axes[0])
    f = bench_factors(m)
    np.testing.assert_allclose(lines["head bench"].get_ydata(), f[:, 0])
    np.testing.assert_allclose(lines["largest ratio"].get_ydata(), m.speed.max(axis=1))
    b = next(v for k, v in lines.items() if k.startswith("B:")).get_ydata()
    across = straddling_benches(m)[:, 2]
    np.testing.assert_array_equal(np.isnan(b), across < 0)
    on = across >= 0
    np.testing.assert_allclose(b[on], f[np.flatnonzero(on), across[on]])
    assert fig.axes[0].get_legend() is None and len(fig.legends) == 1  # under the axes
    _assert_legible(fig)


def test_scan_steps_figure(answer):
    coarse = max_head_speed(scan_step_m=1.0)
    fig = spp.plot_scan_steps({0.1: answer, 1.0: coarse}, half_width_m=1.0, fine_step_m=0.01)
    ax, bx = fig.axes
    stars = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
    assert [(s.get_xdata()[0], s.get_ydata()[0]) for s in stars] == [
        (answer.head_arc_m, answer.peak_ratio),
        (coarse.head_arc_m, coarse.peak_ratio),
    ]
    fine = next(ln for ln in ax.get_lines() if ln.get_gid() == "fine")
    assert fine.get_ydata().max() <= answer.peak_ratio + 1e-12
    assert coarse.peak_ratio < answer.peak_ratio - 0.03  # a 1 m step misses the peak
    samples = _by_label(ax)["step 1 m"]
    assert np.all(np.isin(np.round(samples.get_xdata(), 9), np.round(coarse.scan[0], 9)))
    _assert_legible(fig)


def test_speed_vs_ratio_figure():
    fake = [
        HeadSpeed(v, 2.0, 2.0 / v, 3, (3,), 14.0, 14.0 / v, (0.0, 380.0), (None, None, None))
        for v in (1.6, 1.2)
    ]
    fig = spp.plot_speed_vs_ratio([1.0, 2.0], fake)
    ax, bx = fig.axes
    dots = next(ln for ln in ax.get_lines() if ln.get_gid() == "speed")
    np.testing.assert_array_equal(dots.get_ydata(), [1.6, 1.2])
    diameter = bx.get_lines()[0]
    assert diameter.get_ydata()[-1] == pytest.approx(2 * PATH.radii[1], rel=1e-9)
    assert bx.get_lines()[1].get_ydata()[0] == pytest.approx(CONTEST_DRAGON.spacings_m[0])
    _assert_legible(fig)


def test_panels_draw_on_the_given_axes(peak):
    m = u_turn(np.arange(12.0, 17.0, 0.25))
    fig, axes = plt.subplots(2, 4)
    panels = [
        spp.draw_largest_ratio(axes[0, 0], m),
        spp.draw_ratio_heat_map(axes[0, 1], m),
        spp.draw_straddling_traces(axes[0, 2], m),
        spp.draw_junction_factors(axes[0, 3], m),
        spp.draw_dragon_in_s_curve(axes[1, 0], peak, 0),
        spp.draw_handle_speeds(axes[1, 1], peak, 0, limit_m_s=2.0),
        spp.draw_bench_factor_bars(axes[1, 2], peak, 0),
        spp.draw_factor_product(axes[1, 3], peak, 0),
    ]
    assert panels == list(axes.flat)
    assert len(fig.axes) == 8  # no panel adds an Axes of its own
    image = axes[0, 1].get_images()[0]
    assert image.get_cmap().name == style.RATIO_CMAP
    np.testing.assert_allclose(image.get_array(), (m.speed / m.speed[:, :1]).T, rtol=1e-12)
    plt.close(fig)


def test_junction_factors_on_a_given_axes(answer):
    m = u_turn(np.arange(12.0, 17.0, 0.05))
    fig, (ax, bx) = plt.subplots(1, 2)
    assert spp.plot_junction_factors(m, answer, ax=bx) is fig
    lines = _by_label(bx)
    for name, value in zip(JUNCTIONS, junction_factors(m).T, strict=True):
        line = next(v for k, v in lines.items() if k.startswith(f"{name}:"))
        np.testing.assert_array_equal(line.get_ydata(), value)
        assert line.get_color() == style.JUNCTIONS[name]
    assert not ax.get_lines()
    plt.close(fig)


def test_s_curve_colours_come_from_the_palette():
    fig, ax = plt.subplots()
    assert spp.draw_s_curve(ax, PATH) is ax
    arcs = {ln.get_label(): ln.get_color() for ln in ax.get_lines() if "arc" in ln.get_label()}
    assert list(arcs.values()) == [style.ARC_1, style.ARC_2]
    (disc,) = ax.patches
    assert disc.get_edgecolor() == matplotlib.colors.to_rgba(style.DISC)
    diamonds = [ln for ln in ax.get_lines() if ln.get_marker() == "D"]
    assert [d.get_markerfacecolor() for d in diamonds] == [style.JUNCTIONS[j] for j in JUNCTIONS]
    for d, name in zip(diamonds, JUNCTIONS, strict=True):
        np.testing.assert_allclose(np.r_[d.get_xdata(), d.get_ydata()], PATH.points[name])
    plt.close(fig)


def test_bad_panel_arguments(peak):
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="front_benches = 0 is invalid"):
        spp.draw_bench_factor_bars(ax, peak, 0, front_benches=0)
    with pytest.raises(ValueError, match="bench = 223 is invalid"):
        spp.draw_tangent_arrows(ax, peak, 0, 223)
    with pytest.raises(ValueError, match="window_m = -1 m is invalid"):
        spp.draw_dragon_in_s_curve(ax, peak, 0, window_m=-1)
    plt.close(fig)


@pytest.mark.slow
def test_speed_explorer_starts_at_the_answer(answer):
    pytest.importorskip("ipywidgets")
    explorer = spp.speed_explorer(answer, arc_grid=(10.0, 16.0, 2.0), speed_grid=(1.0, 2.0, 1.0))
    arcs, speeds = explorer.grids.values()
    assert arcs.values == (10.0, 12.0, 14.0, answer.head_arc_m, 16.0)
    assert speeds.values == (1.0, answer.speed_m_s, 2.0)
    assert explorer.kwargs == {"head_s": answer.head_arc_m, "head_speed": answer.speed_m_s}
    _, text = explorer.shown()
    # at v* the fastest handle is at the limit, to round-off: "at", neither within nor over
    assert "at 2.000000 m/s (at the 2 m/s limit)" in text
    names = CONTEST_DRAGON.handle_names()
    first, last = names[answer.handles[0]], names[answer.handles[-1]]
    assert f"fastest handles {first} to {last} at 2.000000 m/s" in text  # all that tie
    plt.close("all")


@pytest.mark.slow
def test_speed_explorer_head_speed_rescales_exactly(answer):
    """At head speed v every handle's speed is v times its speed at 1 m/s, at the same place."""
    pytest.importorskip("ipywidgets")
    from dragon_lib.viz.widgets import render_png

    explorer = spp.speed_explorer(answer, arc_grid=(12.0, 14.0, 2.0), speed_grid=(1.0, 1.5, 0.5))
    head_s, head_speed = explorer.kwargs_widgets
    head_s.index, head_speed.index = 1, 2  # the head 14 m along, at 1.5 m/s (1, v*, 1.5)
    png, text = explorer.shown()
    fast = u_turn([14.0 / 1.5], head_speed=1.5)  # the same place, recomputed at 1.5 m/s
    top = fast.speed.max()
    assert f"at {top:.6f} m/s (OVER the 2 m/s limit)" in text
    assert f"t = {14.0 / 1.5:.3f} s" in text
    slow = u_turn([14.0], head_speed=1.0)
    assert top == pytest.approx(1.5 * slow.speed.max(), rel=1e-12)
    fig = spp.plot_speed_state(fast, 0, limit_m_s=2.0, stacked=True)
    assert png == render_png(fig)
    measured = legibility(fig, png, dpi=style.WIDGET_DPI, column_px=WIDGET_PX)
    assert measured.ok, measured.describe()
    plt.close("all")


@pytest.mark.slow
def test_the_widgets_states_share_one_layout_with_room_for_every_label(answer):
    """The stacked figure (the widget's) has fixed panels: the same in every state, and
    every text of every state inside the figure, none overlapping, at the extremes of
    the widget's grids (the first and last places, the peak; 1 m/s and 2 m/s)."""
    from dragon_lib.head_speed import at_head_speed

    motion = u_turn([-5.0, 0.0, answer.head_arc_m, 25.0], head_speed=1.0)
    places = set()
    for v in (1.0, answer.speed_m_s, 2.0):
        moment = at_head_speed(motion, v)
        for k in range(moment.t.size):
            fig = spp.plot_speed_state(moment, k, limit_m_s=2.0, stacked=True)
            places.add(widget_state_panels(fig, v, k))
    assert len(places) == 1
