"""Question 1 drawn: snapshots on shared axes, the speed profile, the animation and the
time explorer (its slider covers 0..300 s and a Play drives it)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402

from dragon_lib import coil_in  # noqa: E402
from dragon_lib.viz.coiling import (  # noqa: E402
    animate_coil_in,
    draw_speed_profile,
    plot_dragon_snapshots,
    plot_speed_profile,
)

# FuncAnimation warns when one is garbage-collected unrendered, as most here are, by design
pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


@pytest.fixture(scope="module")
def motion():
    return coil_in(np.arange(0, 301, 60))


def _benches(ax):
    (collection,) = [c for c in ax.collections if c.get_gid() == "benches"]
    return collection


def test_snapshots_share_limits(motion):
    fig = plot_dragon_snapshots(motion, [0, 1, 2, 3, 5], ncols=3)
    assert len(fig.axes) == 5
    limits = {(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes}
    assert len(limits) == 1
    assert [ax.get_title() for ax in fig.axes] == [
        "t = 0 s",
        "t = 60 s",
        "t = 120 s",
        "t = 180 s",
        "t = 300 s",
    ]
    assert all(len(_benches(ax).get_paths()) == 223 for ax in fig.axes)


def test_speed_profile(motion):
    fig = plot_speed_profile(motion)
    (ax,) = fig.axes
    assert len(ax.lines) == len(motion.t)
    np.testing.assert_array_equal(ax.lines[3].get_xdata(), np.arange(224))
    np.testing.assert_array_equal(ax.lines[3].get_ydata(), motion.speed[3])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [f"t = {t:g} s" for t in motion.t]
    assert "m/s" in ax.get_ylabel()
    assert len(plot_speed_profile(motion, [0, 5]).axes[0].lines) == 2


@pytest.mark.parametrize(("frames", "count"), [(None, 6), (4, 4), ([0, 2, 5], 3)])
def test_animation_frame_count(motion, frames, count):
    anim = animate_coil_in(motion, frames=frames)
    assert isinstance(anim, FuncAnimation)
    assert len(list(anim.new_frame_seq())) == count
    assert not plt.fignum_exists(anim._fig.number)  # closed: a notebook shows only the animation


def test_animation_jshtml_is_small():
    anim = animate_coil_in(coil_in(np.arange(0, 301, 100)))
    html = anim.to_jshtml()
    assert html.count("data:image/jpeg;base64") == 4
    assert len(html) < 4 * 80_000  # ~45 kB per 396 px JPEG frame, base64 included


def test_animation_rejects_bad_frames(motion):
    with pytest.raises(ValueError, match="frames"):
        animate_coil_in(motion, frames=[0, 99])


def test_speed_profile_in_given_axes(motion):
    fig, ax = plt.subplots()
    assert plot_speed_profile(motion, [1, 4], ax=ax) is fig
    assert draw_speed_profile(ax, motion, [2]) is ax
    assert [line.get_label() for line in ax.lines] == ["t = 60 s", "t = 240 s", "t = 120 s"]
    np.testing.assert_array_equal(ax.lines[2].get_ydata(), motion.speed[2])


def test_animation_frames_move_benches_trail_and_labels(motion):
    from dragon_lib.coiling import head_trail
    from dragon_lib.collision import bench_outlines
    from dragon_lib.viz import style

    anim = animate_coil_in(motion, frames=[1, 4])
    ax = anim._fig.axes[0]
    anim._func(4)
    path, trail, ends = ax.lines
    assert matplotlib.colors.same_color(trail.get_color(), style.HEAD)
    np.testing.assert_array_equal(np.column_stack(trail.get_data()), head_trail(motion, 1, 4))
    np.testing.assert_array_equal(np.column_stack(ends.get_data()), motion.xy[4, [0, 223]])
    vertices = np.array([p.vertices[:4] for p in _benches(ax).get_paths()])
    np.testing.assert_allclose(vertices, bench_outlines(motion.xy[4]))
    assert [t.get_text() for t in ax.texts] == ["head", "tail (rear)"]
    assert ax.texts[0].xy == tuple(motion.xy[4, 0]) and ax.get_title() == "Coiling in: t = 240 s"


@pytest.mark.slow
def test_widget_shows_the_dragon_and_the_key_handles_at_every_grid_moment():
    pytest.importorskip("ipywidgets")
    from dragon_lib.coiling import key_handle_table
    from dragon_lib.viz import coiling
    from dragon_lib.viz.dragon import plot_dragon
    from dragon_lib.viz.widgets import render_png

    explorer = coiling.coil_in_explorer()  # the book's: t every 10 s over 0..300 s
    assert explorer.grids["t"].values == tuple(float(t) for t in range(0, 301, 10))
    assert (explorer.play.min, explorer.play.max) == (0, 30)
    m = coil_in(np.arange(0.0, 11.0))
    small = coiling.coil_in_explorer(m, step_s=5.0)
    slider = small.kwargs_widgets[0]
    slider.index = 2  # t = 10 s
    png, text = small.shown()
    assert text == key_handle_table(coil_in([0.0, 10.0]), 1)  # computed again, independently
    assert png == render_png(plot_dragon(m, 10))
    assert small.kwargs == {"t": 10.0}
    assert coiling.key_handle_table is key_handle_table  # importable from viz too
    plt.close("all")


def test_widget_on_uneven_times_shows_the_nearest_moment():
    pytest.importorskip("ipywidgets")
    from dragon_lib.coiling import key_handle_table
    from dragon_lib.viz.coiling import coil_in_explorer

    m = coil_in([0.0, 0.5, 2.0])
    explorer = coil_in_explorer(m, step_s=1.0)  # 0, 1, 2 s: 1 s shows the moment 0.5 s
    assert explorer.grids["t"].values == (0.0, 1.0, 2.0)
    explorer.kwargs_widgets[0].index = 1
    assert explorer.shown()[1] == key_handle_table(m, 1)
    plt.close("all")
