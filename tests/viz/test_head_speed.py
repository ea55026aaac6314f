"""The figures and widget of chapter "How fast can the head go" (dragon_lib.speed_plots):
the speed factors against an independent computation and finite differences, the
straddling benches at the peak, and the figures drawing the computed values."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.container import BarContainer  # noqa: E402

from dragon_lib import CONTEST_DRAGON, Dragon, max_head_speed, u_turn  # noqa: E402
from dragon_lib.head_speed import HeadSpeed
from dragon_lib.paths import UTurnPath  # noqa: E402
from dragon_lib.viz import head_speed as spp  # noqa: E402
from dragon_lib.viz import style  # noqa: E402

PATH = UTurnPath()


@pytest.fixture(scope="module")
def answer():
    return max_head_speed()


@pytest.fixture(scope="module")
def peak(answer):
    return u_turn([answer.t_s], head_speed=answer.speed_m_s)


def _by_label(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


# --- quantities along the body --------------------------------------------------------------


def test_junctions_are_where_the_pieces_meet():
    joins = spp.junction_arcs_m(PATH)
    np.testing.assert_allclose(joins, [0.0, PATH.arc_lengths[0], PATH.length], atol=1e-12)
    pts = PATH.position(PATH.q_at(joins))
    np.testing.assert_allclose(pts[0], PATH.points["A"], atol=1e-12)
    np.testing.assert_allclose(pts[1], PATH.points["T"], atol=1e-9)
    np.testing.assert_allclose(pts[2], PATH.points["B"], atol=1e-9)


@given(s=st.floats(-60.0, 120.0), v=st.floats(0.3, 3.0))
def test_factors_are_cosine_ratios_and_multiply_to_the_speeds(s, v):
    m = u_turn([s / v], head_speed=v, dragon=Dragon(n_benches=40))
    f = spp.bench_factors(m)[0]
    front, rear = spp.bench_angles_deg(m)
    # independently: the tangents by finite differences of the path, the benches by xy
    q = m.theta[0]
    h = 1e-7
    tangent = PATH.position(q + h) - PATH.position(q - h)
    tangent /= np.linalg.norm(tangent, axis=-1, keepdims=True)
    e = m.xy[0, :-1] - m.xy[0, 1:]
    e /= np.linalg.norm(e, axis=-1, keepdims=True)
    expected = np.sum(tangent[:-1] * e, -1) / np.sum(tangent[1:] * e, -1)
    np.testing.assert_allclose(f, expected, rtol=1e-6)
    np.testing.assert_allclose(f, np.cos(np.radians(front[0])) / np.cos(np.radians(rear[0])))
    np.testing.assert_allclose(v * np.cumprod(f), m.speed[0, 1:], rtol=1e-12)
    assert np.all((front >= 0) & (front < 90) & (rear >= 0) & (rear < 90))


def test_factor_is_one_with_both_handles_on_one_arc():
    m = u_turn(np.arange(0.0, 60.0, 0.37))
    s = PATH.arc_length(m.theta)
    lo, mid, hi = spp.junction_arcs_m(PATH)
    one_arc = ((s[:, :-1] < mid) & (s[:, 1:] > lo)) | ((s[:, :-1] < hi) & (s[:, 1:] > mid))
    assert one_arc.sum() > 300
    np.testing.assert_allclose(spp.bench_factors(m)[one_arc], 1.0, atol=1e-12)


def test_straddling_benches_against_the_arc_lengths():
    m = u_turn([-50.0, 5.0, 14.48, 100.0])
    across = spp.straddling_benches(m)
    assert across.shape == (4, 3)
    np.testing.assert_array_equal(across[0], [-1, -1, -1])  # all on the coil-in spiral
    np.testing.assert_array_equal(across[1, 1:], [-1, -1])  # the head on arc 1
    s = PATH.arc_length(m.theta)
    for i, row in enumerate(across):
        for j, k in zip(spp.junction_arcs_m(PATH), row, strict=True):
            if k >= 0:
                assert s[i, k] > j >= s[i, k + 1]
            else:
                assert not np.any((s[i, :-1] > j) & (s[i, 1:] <= j))


def test_the_peak_as_the_chapter_explains_it(answer, peak):
    assert answer.speed_m_s == pytest.approx(1.246266358, abs=1e-9)
    across = spp.straddling_benches(peak)[0]
    np.testing.assert_array_equal(across, [7, 2, 0])  # A: body 7, T: body 2, B: head bench
    f = spp.bench_factors(peak)[0]
    assert f[0] * f[2] == pytest.approx(answer.peak_ratio, rel=1e-12)
    np.testing.assert_allclose(f[[1, 3, 4, 5, 6]], 1.0, atol=1e-12)
    assert f[0] > 1.5 and 1.0 < f[2] < 1.05 and f[7] < 1.0
    front, rear = spp.bench_angles_deg(peak)
    assert rear[0, 0] > front[0, 0] + 15  # the rear handle meets the path far more steeply
    # the speeds by finite differences of positions: handles 3..7 at the limit
    h = 1e-5
    ahead = u_turn([answer.t_s + h], head_speed=answer.speed_m_s).xy[0]
    behind = u_turn([answer.t_s - h], head_speed=answer.speed_m_s).xy[0]
    fd = np.linalg.norm(ahead - behind, axis=-1) / (2 * h)
    np.testing.assert_allclose(fd, peak.speed[0], atol=1e-6)
    np.testing.assert_allclose(fd[3:8], 2.0, atol=1e-6)
    assert peak.speed.max() == pytest.approx(2.0, abs=1e-9)


# --- figures --------------------------------------------------------------------------------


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
    k = spp.straddling_benches(m)[:, 2].astype(float)
    k[k < 0] = np.nan
    np.testing.assert_allclose(traced[spp.JUNCTION_NAMES["B"]].get_ydata(), k + 0.5)


def test_ratio_profiles_are_speed_over_head_speed(answer):
    m = u_turn(np.array([-50.0, 12.1, answer.head_arc_m]) / 1.5, head_speed=1.5)
    fig = spp.plot_ratio_profiles(m, [0, 2], peak_ratio=answer.peak_ratio)
    lines = _by_label(fig.axes[0])
    np.testing.assert_allclose(lines["head at s = -50.00 m"].get_ydata(), m.speed[0] / 1.5)
    at_peak = lines[f"head at s = {answer.head_arc_m:.2f} m"].get_ydata()
    assert at_peak.max() == pytest.approx(answer.peak_ratio, rel=1e-12)
    assert lines["largest ratio"].get_ydata()[0] == answer.peak_ratio


def test_speed_state_at_the_peak(peak):
    fig = spp.plot_speed_state(peak, 0, limit_m_s=2.0, arrows_bench=0)
    ax, bx = fig.axes[0], fig.axes[1]  # then the colour bar
    benches = next(c for c in ax.collections if isinstance(c, PolyCollection))
    assert benches.get_gid() == "benches" and len(benches.get_paths()) == 223
    colours = benches.get_facecolors()
    for name, k in zip(spp.JUNCTIONS, (7, 2, 0), strict=True):
        np.testing.assert_allclose(colours[k], matplotlib.colors.to_rgba(style.JUNCTIONS[name]))
    speed = next(ln for ln in bx.get_lines() if ln.get_gid() == "speed")
    np.testing.assert_array_equal(speed.get_ydata(), peak.speed[0])
    labels = _by_label(bx)
    assert "limit 2 m/s" in labels
    fastest = next(v for k, v in labels.items() if k.startswith("fastest"))
    np.testing.assert_array_equal(fastest.get_xdata(), [3, 4, 5, 6, 7])
    assert "body 3 to body 7" in fastest.get_label()
    angles = [t.get_text() for t in ax.texts if t.get_text().endswith("°")]
    front, rear = spp.bench_angles_deg(peak)
    assert angles == [f"{front[0, 0]:.1f}°", f"{rear[0, 0]:.1f}°"]


def test_bench_factors_figure(peak):
    fig = spp.plot_bench_factors(peak, 0, front_benches=10)
    ax, bx = fig.axes
    bars = next(c for c in ax.containers if isinstance(c, BarContainer))
    heights = [b.get_height() for b in bars]
    np.testing.assert_allclose(heights, spp.bench_factors(peak)[0, :10])
    product = next(ln for ln in bx.get_lines() if ln.get_gid() == "product")
    np.testing.assert_allclose(product.get_ydata(), peak.speed[0] / peak.speed[0, 0], rtol=1e-12)


def test_junction_factors_figure(answer):
    m = u_turn(np.arange(12.0, 17.0, 0.05))
    fig = spp.plot_junction_factors(m, answer)
    lines = _by_label(fig.axes[0])
    f = spp.bench_factors(m)
    np.testing.assert_allclose(lines["head bench"].get_ydata(), f[:, 0])
    np.testing.assert_allclose(lines["largest ratio"].get_ydata(), m.speed.max(axis=1))
    b = next(v for k, v in lines.items() if k.startswith("B:")).get_ydata()
    across = spp.straddling_benches(m)[:, 2]
    np.testing.assert_array_equal(np.isnan(b), across < 0)
    on = across >= 0
    np.testing.assert_allclose(b[on], f[np.flatnonzero(on), across[on]])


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


def test_speed_explorer():
    pytest.importorskip("ipywidgets")
    m = u_turn(np.arange(10.0, 16.0, 0.5))
    explorer = spp.speed_explorer(m)
    slider = explorer.kwargs_widgets[0]
    assert (slider.min, slider.max, slider.step) == pytest.approx((10.0, 15.5, 0.5))
    assert slider.value == pytest.approx(float(spp.head_arc_m(m)[np.argmax(m.speed.max(axis=1))]))
    speed = explorer.kwargs_widgets[1]
    assert speed.description == "head speed (m/s)" and speed.value == pytest.approx(1.0)


def test_speed_explorer_head_speed_rescales_exactly(capsys):
    """At head speed v every handle's speed is v times its speed at 1 m/s, at the same place."""
    pytest.importorskip("ipywidgets")
    m = u_turn(np.arange(10.0, 16.0, 0.5))
    explorer = spp.speed_explorer(m)  # outside a kernel the widget's output goes to stdout
    k = int(np.argmax(m.speed.max(axis=1)))
    top = m.speed[k].max()
    assert f"at {top:.6f} m/s (within the 2 m/s limit)" in capsys.readouterr().out
    explorer.kwargs_widgets[1].value = 1.5
    fast = u_turn(m.t[[k]] / 1.5, head_speed=1.5)  # the same place, recomputed at 1.5 m/s
    assert fast.speed.max() == pytest.approx(1.5 * top, rel=1e-12)
    out = capsys.readouterr().out
    assert f"at {fast.speed.max():.6f} m/s (OVER the 2 m/s limit)" in out
    assert f"t = {m.t[k] / 1.5:.3f} s" in out
