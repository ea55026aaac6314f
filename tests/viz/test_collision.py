"""The picture of the collision model (dragon_lib.viz.collision): four panels drawn from
the configurations and clearances of dragon_lib.collision (tested in tests/test_collision.py)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from dragon_lib.collision import (  # noqa: E402
    adjacent_pair,
    broad_phase_pair,
    clearance,
    closing_pair,
)
from dragon_lib.viz import collision as vc  # noqa: E402
from dragon_lib.viz import style  # noqa: E402


def test_collision_model_titles_hold_the_computed_clearances():
    fig = vc.plot_collision_model()
    assert isinstance(fig, Figure) and len(fig.axes) == 4
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[1] == "(b) apart: c = +12 cm"
    assert titles[2] == "(c) overlapping: c = -6 cm"
    assert "broad phase" in titles[3]
    texts = " ".join(t.get_text() for t in fig.axes[3].texts)
    assert "pair skipped" in texts


def _boards(ax):
    return [p for p in ax.patches if isinstance(p, Polygon)]


def test_adjacent_panel_draws_the_model_pair():
    _, ax = plt.subplots()
    assert vc.draw_adjacent_pair(ax) is ax
    pair = adjacent_pair()
    ahead, behind = _boards(ax)
    np.testing.assert_array_equal(ahead.get_xy()[:4], pair.ahead)
    np.testing.assert_array_equal(behind.get_xy()[:4], pair.behind)
    assert matplotlib.colors.same_color(ahead.get_facecolor()[:3], style.BENCH_AHEAD)
    assert matplotlib.colors.same_color(behind.get_facecolor()[:3], style.BODY)
    np.testing.assert_array_equal(ax.get_lines()[0].get_xydata(), pair.handles)


def test_pair_panel_labels_the_clearance():
    for gap, colour, what in (
        (0.12, style.CLEAR, "distance apart"),
        (-0.06, style.OVERLAP, "penetration depth"),
    ):
        _, ax = plt.subplots()
        assert vc.draw_pair_clearance(ax, gap, "x") is ax
        a, b = closing_pair(gap)
        np.testing.assert_array_equal(_boards(ax)[0].get_xy()[:4], a)
        np.testing.assert_array_equal(_boards(ax)[1].get_xy()[:4], b)
        c = float(clearance(a, b))
        assert ax.get_title() == f"x: c = {100 * c:+.0f} cm"
        (label,) = [t for t in ax.texts if what in t.get_text()]
        assert label.get_text() == f"{what}\n{100 * abs(c):.0f} cm"
        assert matplotlib.colors.same_color(label.get_color(), colour)


def test_broad_phase_panel_draws_the_circles():
    _, ax = plt.subplots()
    assert vc.draw_broad_phase(ax, margin_m=0.05) is ax
    pair = broad_phase_pair(margin_m=0.05)
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert [c.get_radius() for c in circles] == [pair.radius_m] * 2
    np.testing.assert_array_equal(circles[1].center, pair.centre_b)
    text = " ".join(t.get_text() for t in ax.texts)
    assert f"circles {100 * pair.gap_m:.0f} cm apart" in text and "margin 5 cm" in text
