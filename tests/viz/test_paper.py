"""The seed paper's printed positions drawn beside the computed dragon: every marker is one
of dragon_lib.review.paper_points' points, in the palette's colours."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dragon_lib.review import paper_points  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.paper import (  # noqa: E402
    draw_paper_points,
    draw_start_circle,
    plot_paper_positions,
)


def _line(ax, label):
    (line,) = [line for line in ax.lines if line.get_label() == label]
    return line


@pytest.mark.parametrize("t_s", [300.0, 120.0])
def test_the_markers_are_the_model_points(t_s):
    points = paper_points(t_s)
    fig = plot_paper_positions(t_s)
    (ax,) = fig.axes
    for label, xy in (
        ("computed", points.computed),
        ("printed in the paper", points.printed),
        ("reconstructed reading", points.reconstructed),
    ):
        np.testing.assert_array_equal(np.column_stack(_line(ax, label).get_data()), xy)
    circle = np.column_stack(_line(ax, "start circle, r = 8.8 m").get_data())
    np.testing.assert_allclose(np.hypot(*circle.T), points.start_radius_m, rtol=1e-14)
    (benches,) = [c for c in ax.collections if c.get_gid() == "benches"]
    assert len(benches.get_paths()) == 223
    names = [t.get_text() for t in ax.texts]
    assert names == [*points.names, *points.names]  # printed, then computed, named
    assert (
        ax.get_title() == f"The paper's printed positions at {t_s:g} s beside the computed dragon"
    )


def test_panels_use_the_palette():
    points = paper_points(300.0)
    fig, ax = plt.subplots()
    assert draw_start_circle(ax, 8.8) is ax and draw_paper_points(ax, points) is ax
    assert matplotlib.colors.same_color(_line(ax, "computed").get_markeredgecolor(), style.COMPUTED)
    printed = _line(ax, "printed in the paper").get_color()
    assert matplotlib.colors.same_color(printed, style.PRINTED)
    assert matplotlib.colors.same_color(ax.lines[0].get_color(), style.START_CIRCLE)
    n = len(points.names)
    colours = [t.get_color() for t in ax.texts]
    assert colours == [style.PRINTED] * n + [style.COMPUTED] * n
    assert plot_paper_positions(300.0, ax=ax) is fig


def test_only_the_printed_moments():
    with pytest.raises(ValueError, match=r"t_s = 60.0 is invalid"):
        plot_paper_positions(60.0)
