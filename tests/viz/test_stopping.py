"""The figures, animation and widget of chapter "When coiling in must stop"
(dragon_lib.collision_plots, dragon_lib.collision_widgets) and the paper's Table 3
beside the computed state (dragon_lib.review.paper_table3)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from dragon_lib import CONTEST_DRAGON, coil_in, paper  # noqa: E402
from dragon_lib.collision import bench_outlines, clearance, outlines  # noqa: E402
from dragon_lib.review import PAPER_HANDLES, paper_table3  # noqa: E402
from dragon_lib.stopping import collision_stop, separation_curve  # noqa: E402
from dragon_lib.viz import stopping as cp  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.animation import CoilInAnimation

pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


@pytest.fixture(scope="module")
def stop():
    return collision_stop()


# --- closest_points -------------------------------------------------------------------------


def _rect(front, angle_deg, length=1.65):
    a = np.radians(angle_deg)
    front = np.asarray(front, float)
    rear = front - length * np.array([np.cos(a), np.sin(a)])
    return outlines(front, rear, 0.275, 0.30)


def _on_boundary(p, rect, tol=1e-9):
    """Distance from ``p`` to the boundary of ``rect`` is ~0."""
    d = np.inf
    for k in range(4):
        s0, s1 = rect[k], rect[(k + 1) % 4]
        t = np.clip(np.dot(p - s0, s1 - s0) / np.dot(s1 - s0, s1 - s0), 0, 1)
        d = min(d, np.linalg.norm(p - (s0 + t * (s1 - s0))))
    return d < tol


@given(
    x=st.floats(-3, 3),
    y=st.floats(0.6, 3),
    angle=st.floats(-180, 180),
)
def test_closest_points_realise_the_clearance_when_apart(x, y, angle):
    a = _rect((0.8, 0.0), 0.0)
    b = _rect((x, y), angle)
    c = float(clearance(a, b))
    if c <= 1e-9:
        return
    p, q = cp.closest_points(a, b)
    assert np.linalg.norm(p - q) == pytest.approx(c, abs=1e-12)
    assert _on_boundary(p, a) and _on_boundary(q, b)


def test_closest_points_overlapping_draws_the_penetration_depth():
    a = _rect((1.65, 0.0), 0.0)
    # b's highest corner 4 cm inside a's right side (y = -0.15)
    b = _rect((1.0, -0.15 + 0.04 - 0.15), 0.0)  # parallel, shifted: overlap 4 cm
    c = float(clearance(a, b))
    assert c == pytest.approx(-0.04, abs=1e-12)
    p, q = cp.closest_points(a, b)
    assert np.linalg.norm(p - q) == pytest.approx(0.04, abs=1e-12)


# --- the figures ----------------------------------------------------------------------------


def test_collision_model_titles_hold_the_computed_clearances():
    fig = cp.plot_collision_model()
    assert isinstance(fig, Figure) and len(fig.axes) == 4
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[1] == "(b) apart: c = +12 cm"
    assert titles[2] == "(c) overlapping: c = -6 cm"
    assert "broad phase" in titles[3]
    texts = " ".join(t.get_text() for t in fig.axes[3].texts)
    assert "pair skipped" in texts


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


def test_stop_vs_pitch_shows_three_kinds():
    pitches = [0.40, 0.55, 0.70]
    stops = cp.stops_by_pitch(pitches, scan_step_s=1.0)
    assert stops[0] is None
    assert stops[1].collides and not stops[2].collides
    fig = cp.plot_stop_vs_pitch(pitches, stops)
    left = fig.axes[0]
    by_label = {ln.get_label(): ln for ln in left.get_lines()}
    assert by_label["benches touch"].get_xdata().tolist() == [0.55]
    assert by_label["benches touch"].get_ydata()[0] == pytest.approx(412.473838, abs=1e-6)
    assert by_label["no contact: head reaches the centre"].get_xdata().tolist() == [0.70]
    assert by_label["benches overlap already at 0 s"].get_ydata().tolist() == [0.0]
    right = {ln.get_label(): ln for ln in fig.axes[1].get_lines()}
    r = right["benches touch"].get_ydata()[0]
    assert r == pytest.approx(np.hypot(*stops[1].xy[0]))


def test_stops_by_pitch_finds_a_brief_first_contact():
    # at 0.425 m the first contact lasts ~0.4 s, between two samples of a 1 s grid: a plain
    # sign-change scan steps over it; collision_stop looks into the shallow valley
    (fine,) = cp.stops_by_pitch([0.425], scan_step_s=0.25)
    coarse = collision_stop(0.425, scan_step_s=1.0)
    assert fine.t == pytest.approx(106.4229, abs=1e-4)
    assert coarse.t == pytest.approx(fine.t, abs=1e-9)
    t = np.arange(0.0, 200.0, 1.0)
    g = separation_curve(t, 0.425)[0]
    assert t[np.argmax(g <= 0)] > fine.t + 10


# --- the animation and the widget -----------------------------------------------------------


def test_final_approach_animation(stop):
    anim = cp.animate_final_approach(stop, frames=6, duration_s=10.0)
    assert isinstance(anim, CoilInAnimation)
    html = anim.to_jshtml()
    assert html.count("data:image/jpeg;base64") == 6
    assert len(html) < 6 * 60_000
    title = anim._fig.axes[0].get_title()  # after the last frame: the contact
    assert title.endswith("contact") and f"{stop.t:.2f}" in title


def test_final_approach_needs_a_contact():
    free = collision_stop(0.70)
    with pytest.raises(ValueError, match="collides"):
        cp.animate_final_approach(free)


def test_contact_explorer(stop):
    pytest.importorskip("ipywidgets")
    from dragon_lib.viz.stopping import contact_explorer, pair_clearance_text

    explorer = contact_explorer(stop, before_s=2.0, after_s=0.5, step_s=0.5)
    slider = explorer.kwargs_widgets[0]
    assert (slider.min, slider.max, slider.value) == (-2.0, 0.5, 0.0)
    text = pair_clearance_text(stop.xy, stop, stop.t)
    assert "touching" in text and "head bench and body bench 8" in text
    later = coil_in([stop.t + 0.5]).xy[0]
    assert "OVERLAPPING" in pair_clearance_text(later, stop, stop.t + 0.5)


# --- the paper's Table 3 --------------------------------------------------------------------


def test_paper_table3_layout_and_values(stop):
    table = paper_table3()
    assert table.rows == ("head", "body 1", "body 101", "body 201", "tail")
    assert table.columns == (
        "x (m) paper",
        "x (m) computed",
        "y (m) paper",
        "y (m) computed",
        "v (m/s) paper",
        "v (m/s) computed",
    )
    printed = np.array([paper.PAPER_TABLE3[n] for n in table.rows])
    np.testing.assert_array_equal(table.values[:, 0::2], printed)
    computed = np.array(
        [[*stop.xy[PAPER_HANDLES[n]], stop.speed[PAPER_HANDLES[n]]] for n in table.rows]
    )
    np.testing.assert_array_equal(table.values[:, 1::2], computed)
    assert PAPER_HANDLES["tail"] == 223  # the tail's rear handle
    cells = table.cells()
    assert cells[0][:2] == ["-10.529", "1.209931"]
    assert cells[1][4:] == ["0.023", "0.991551"]
    assert "412.473838" in table.title
    # the printed followers crawl at 0.02-0.19 m/s; the computed ones move at ~0.97 m/s
    assert np.all(table.values[1:, 4] < 0.2) and np.all(table.values[1:, 5] > 0.97)
