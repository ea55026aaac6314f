"""The figures, animation and widget of chapter "When coiling in must stop"
(dragon_lib.viz.stopping). The computations they draw are tested in
tests/test_stopping.py and tests/test_collision.py; the picture of the collision model in
tests/viz/test_collision.py."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from dragon_lib import CONTEST_DRAGON, coil_in  # noqa: E402
from dragon_lib.collision import bench_outlines, clearance, closest_points  # noqa: E402
from dragon_lib.stopping import (  # noqa: E402
    collision_stop,
    separation_curve,
    stop_summary,
    stops_by_pitch,
)
from dragon_lib.viz import stopping as cp  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.animation import CoilInAnimation  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


@pytest.fixture(scope="module")
def stop(contest_stop):
    return contest_stop


# --- the figures ----------------------------------------------------------------------------


def test_separation_curve_marks_the_root(stop):
    t = np.arange(380.0, 420.0, 0.5)
    g, _, _ = separation_curve(t, margin_m=0.3)
    fig = cp.plot_separation_curve(t, g, stop)
    assert len(fig.axes) == 2
    line = fig.axes[0].get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), 100 * g)  # plotted in cm
    marker = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "o"][0]
    assert marker.get_xdata()[0] == stop.t and marker.get_ydata()[0] == 0
    zoom_x = fig.axes[1].get_lines()[0].get_xdata()
    assert np.all(np.abs(zoom_x - stop.t) <= 10)


def test_separation_panel_draws_on_the_given_axes(stop):
    t = np.arange(400.0, 420.0, 0.5)
    g, _, _ = separation_curve(t, margin_m=0.3)
    _, ax = plt.subplots()
    assert cp.draw_separation_curve(ax, t, g, stop) is ax
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), 100 * g)
    assert ax.get_xlim() == (t.min(), t.max())


def test_contact_figure_colours_pair_and_neighbours(stop):
    fig = cp.plot_contact(stop.motion, pair=stop.benches, contact_point=stop.contact_point)
    ax = fig.axes[0]
    (benches,) = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(benches.get_paths()) == CONTEST_DRAGON.n_benches
    face = benches.get_facecolors()
    red, blue = (matplotlib.colors.to_rgba(c) for c in style.PAIR)
    grey = matplotlib.colors.to_rgba(style.NEIGHBOUR)
    np.testing.assert_allclose(face[0], red)
    np.testing.assert_allclose(face[8], blue)
    for k in (1, 7, 9):
        np.testing.assert_allclose(face[k], grey)
    assert "touching" in ax.get_title() and "412.473838" in ax.get_title()
    # the window holds the contact point, the pair and their neighbours' handles
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    for point in (stop.contact_point, *stop.xy[[0, 1, 2, 7, 8, 9, 10]]):
        assert x0 < point[0] < x1 and y0 < point[1] < y1
    star = [ln for ln in ax.get_lines() if ln.get_marker() == "*"][0]
    np.testing.assert_allclose(np.ravel(star.get_xydata()), stop.contact_point)


def test_contact_figure_before_and_after_the_stop(stop):
    m = coil_in([stop.t - 2.0, stop.t + 0.5])
    corners = bench_outlines(m.xy)
    for k, word in ((0, "clearance"), (1, "overlapping")):
        fig = cp.plot_contact(m, k, pair=stop.benches)
        title = fig.axes[0].get_title()
        assert word in title
        c_mm = 1e3 * abs(float(clearance(corners[k, 0], corners[k, 8])))
        assert f"{c_mm:.1f} mm" in title
        # the segment drawn is the model's closest approach (the penetration, overlapping)
        p, q = closest_points(corners[k, 0], corners[k, 8])
        (segment,) = [ln for ln in fig.axes[0].get_lines() if ln.get_linewidth() == 1.6]
        np.testing.assert_array_equal(segment.get_xydata(), np.stack([p, q]))
        colour = style.INK if k == 0 else style.OVERLAP
        assert matplotlib.colors.same_color(segment.get_color(), colour)


def test_contact_draws_on_a_given_axes_and_its_panel_is_the_same(stop):
    fig, (left, right) = plt.subplots(1, 2)
    kwargs = {"pair": stop.benches, "contact_point": stop.contact_point}
    assert cp.plot_contact(stop.motion, ax=left, **kwargs) is fig
    assert cp.draw_contact(right, stop.motion, **kwargs) is right
    assert left.get_title() == right.get_title()
    assert left.get_xlim() == right.get_xlim() and left.get_ylim() == right.get_ylim()
    for a, b in zip(left.get_lines(), right.get_lines(), strict=True):
        np.testing.assert_array_equal(a.get_xydata(), b.get_xydata())
    # an explicit window
    cp.plot_contact(stop.motion, pair=stop.benches, centre=(0.0, 0.0), half_width_m=3.0, ax=left)
    assert left.get_xlim() == (-3.0, 3.0) and left.get_ylim() == (-3.0, 3.0)


def test_stop_vs_pitch_shows_three_kinds():
    pitches = [0.40, 0.55, 0.70]
    stops = stops_by_pitch(pitches, scan_step_s=1.0)
    fig = cp.plot_stop_vs_pitch(pitches, stops)
    left = fig.axes[0]
    by_label = {ln.get_label(): ln for ln in left.get_lines()}
    assert by_label["benches touch"].get_xdata().tolist() == [0.55]
    assert by_label["benches touch"].get_ydata()[0] == pytest.approx(412.473838, abs=1e-6)
    leap = "no contact before a handle would leap (the model breaks down)"
    assert by_label[leap].get_xdata().tolist() == [0.70]
    assert by_label[leap].get_ydata().tolist() == [stops[2].leap.t]
    assert by_label["benches overlap already at 0 s"].get_ydata().tolist() == [0.0]
    right = {ln.get_label(): ln for ln in fig.axes[1].get_lines()}
    r = right["benches touch"].get_ydata()[0]
    assert r == pytest.approx(np.hypot(*stops[1].xy[0]))
    assert "benches overlap already at 0 s" not in right
    summary = stop_summary(stops)
    np.testing.assert_array_equal(right[leap].get_ydata(), summary.head_radius_m[2:])
    # the two panels, each on its own axes
    _, (ax_t, ax_r) = plt.subplots(1, 2)
    assert cp.draw_stop_times(ax_t, pitches, stops) is ax_t
    assert cp.draw_stop_radii(ax_r, pitches, stops) is ax_r
    assert [ln.get_label() for ln in ax_t.get_lines()] == [
        ln.get_label() for ln in left.get_lines()
    ]
    assert ax_r.get_lines()[-1].get_label() == "U-turn space, r = 4.5 m"


# --- the animation and the widget -----------------------------------------------------------


def test_final_approach_animation(stop):
    anim = cp.animate_final_approach(stop, frames=6, duration_s=10.0)
    assert isinstance(anim, CoilInAnimation)
    html = anim.to_jshtml()
    assert html.count("data:image/jpeg;base64") == 6
    assert len(html) < 6 * 90_000  # 528 px JPEG frames (96 dpi: text legible at 1280 px)
    title = anim._fig.axes[0].get_title()  # after the last frame: the contact
    assert title.endswith("contact") and f"{stop.t:.2f}" in title


def test_final_approach_needs_a_contact():
    free = collision_stop(0.70)
    with pytest.raises(ValueError, match="collides"):
        cp.animate_final_approach(free)
    pytest.importorskip("ipywidgets")
    with pytest.raises(ValueError, match="^stop.collides = False is invalid"):
        cp.contact_explorer(free)


def test_contact_explorer(stop):
    pytest.importorskip("ipywidgets")
    from dragon_lib import stopping
    from dragon_lib.viz.stopping import contact_explorer, pair_clearance_text, plot_contact
    from dragon_lib.viz.widgets import Explorer, render_png

    explorer = contact_explorer(stop, before_s=2.0, after_s=0.5, step_s=0.5)
    assert isinstance(explorer, Explorer)
    slider = explorer.kwargs_widgets[0]
    assert explorer.grids["offset"].values == (-2.0, -1.5, -1.0, -0.5, 0.0, 0.5)
    assert explorer.kwargs == {"offset": 0.0} and slider.options[4][0] == "0.0 = t*"
    assert slider.description == "t − t* (s)"
    # the printed line is the model's, still importable from the figure module
    assert pair_clearance_text is stopping.pair_clearance_text
    text = pair_clearance_text(stop.xy, stop, stop.t)
    assert "touching" in text and "head bench and body bench 8" in text
    assert explorer.shown()[1] == text  # at t*, as the model computes it
    slider.index = 1  # 1.5 s before: apart
    near = stopping.motion_near(stop, [stop.t - 1.5])
    png, shown = explorer.shown()
    assert shown == pair_clearance_text(near.xy[0], stop, float(near.t[0]))
    assert png == render_png(plot_contact(near, 0, pair=stop.benches))
    plt.close("all")
