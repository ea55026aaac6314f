"""Figures, animation and widget: bench outlines are exact rectangles; the figure functions
build what the chapters show; the widget's slider covers 0..300 s."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from dragon_lib import CONTEST_DRAGON, Dragon, coil_in  # noqa: E402
from dragon_lib.viz.coiling import animate_coil_in, plot_dragon_snapshots, plot_speed_profile
from dragon_lib.viz.dragon import bench_outlines, handle_name, plot_bench_geometry, plot_dragon

TOL = 1e-12
# FuncAnimation warns when one is garbage-collected unrendered, as most here are, by design
pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


@pytest.fixture(scope="module")
def motion():
    return coil_in(np.arange(0, 301, 60))


def random_chain(rng: np.random.Generator, dragon: Dragon, lead: tuple = ()) -> np.ndarray:
    """Handle centres at exactly the dragon's spacings, in random directions, shape lead + (n, 2)."""
    angle = rng.uniform(-np.pi, np.pi, lead + (dragon.n_benches,))
    steps = dragon.spacings_m[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    start = rng.uniform(-10, 10, lead + (1, 2))
    return np.concatenate([start, start - np.cumsum(steps, axis=-2)], axis=-2)


def check_rectangles(xy: np.ndarray, dragon: Dragon) -> None:
    corners = bench_outlines(xy, dragon)
    assert corners.shape == xy.shape[:-2] + (dragon.n_benches, 4, 2)
    c0, c1, c2, c3 = (corners[..., j, :] for j in range(4))
    side = lambda p, q: np.linalg.norm(q - p, axis=-1)  # noqa: E731
    length = np.broadcast_to(dragon.spacings_m + 2 * dragon.hole_offset_m, corners.shape[:-2])
    for p, q in ((c1, c2), (c3, c0)):  # the long sides
        np.testing.assert_allclose(side(p, q), length, rtol=0, atol=TOL)
    for p, q in ((c0, c1), (c2, c3)):  # the short sides (front and rear ends)
        np.testing.assert_allclose(side(p, q), dragon.width_m, rtol=0, atol=TOL)
    # right angles: a long side is perpendicular to a short side
    np.testing.assert_allclose(np.sum((c1 - c0) * (c2 - c1), axis=-1), 0.0, rtol=0, atol=TOL)
    # handle centres on the axis (midpoints of the ends), hole_offset in from each end
    front_mid, rear_mid = 0.5 * (c0 + c1), 0.5 * (c2 + c3)
    front, rear = xy[..., :-1, :], xy[..., 1:, :]
    axis = (front_mid - rear_mid) / side(rear_mid, front_mid)[..., None]
    for handle, end, sign in ((front, front_mid, 1.0), (rear, rear_mid, -1.0)):
        np.testing.assert_allclose(
            end, handle + sign * dragon.hole_offset_m * axis, rtol=0, atol=TOL
        )
        off_axis = (handle - rear_mid)[..., 0] * axis[..., 1] - (handle - rear_mid)[..., 1] * axis[
            ..., 0
        ]
        np.testing.assert_allclose(off_axis, 0.0, rtol=0, atol=TOL)
    np.testing.assert_allclose(side(front, front_mid), dragon.hole_offset_m, rtol=0, atol=TOL)
    np.testing.assert_allclose(side(rear, rear_mid), dragon.hole_offset_m, rtol=0, atol=TOL)


def test_outlines_are_the_contest_benches_on_a_random_chain():
    check_rectangles(random_chain(np.random.default_rng(1), CONTEST_DRAGON), CONTEST_DRAGON)


def test_outlines_vectorise_over_leading_axes(motion):
    xy = random_chain(np.random.default_rng(2), CONTEST_DRAGON, lead=(3, 2))
    corners = bench_outlines(xy)
    check_rectangles(xy, CONTEST_DRAGON)
    np.testing.assert_array_equal(corners[2, 1], bench_outlines(xy[2, 1]))
    assert bench_outlines(motion.xy).shape == (len(motion.t), 223, 4, 2)


@given(
    n=st.integers(2, 12),
    body=st.floats(0.8, 4.0),
    head=st.floats(0.8, 4.0),
    width=st.floats(0.05, 0.6),
    offset=st.floats(0.05, 0.35),
    seed=st.integers(0, 2**32 - 1),
)
def test_outlines_for_random_dragons(n, body, head, width, offset, seed):
    dragon = Dragon(n, head_length_m=head, body_length_m=body, width_m=width, hole_offset_m=offset)
    check_rectangles(random_chain(np.random.default_rng(seed), dragon), dragon)


def test_outlines_on_the_coil_in_motion(motion):
    """On the library's own motion the long side is the board length (the chain keeps spacing)."""
    corners = bench_outlines(motion.xy)
    long_side = np.linalg.norm(corners[..., 2, :] - corners[..., 1, :], axis=-1)
    lengths = np.broadcast_to(CONTEST_DRAGON.lengths_m, long_side.shape)
    np.testing.assert_allclose(long_side, lengths, rtol=0, atol=1e-9)


def test_outlines_reject_a_wrong_handle_count():
    with pytest.raises(ValueError, match=r"\(\.\.\., 224, 2\)"):
        bench_outlines(np.zeros((223, 2)))


def test_handle_names():
    names = [handle_name(k) for k in (0, 1, 51, 221, 222, 223)]
    assert names == ["head", "body 1", "body 51", "body 221", "tail", "tail (rear)"]


def _texts(fig: Figure) -> str:
    return " | ".join(t.get_text() for ax in fig.axes for t in ax.texts + [ax.title])


def test_bench_geometry_numbers_come_from_the_dragon():
    text = _texts(plot_bench_geometry())
    for label in ("341 cm", "220 cm", "286 cm", "165 cm", "27.5 cm", "30 cm", "5.5 cm"):
        assert label in text
    other = Dragon(10, head_length_m=3.0, body_length_m=2.0, width_m=0.25, hole_offset_m=0.2)
    text = _texts(plot_bench_geometry(other, hole_diameter=0.04))
    for label in ("300 cm", "200 cm", "260 cm", "160 cm", "20 cm", "25 cm", "4 cm"):
        assert label in text
    assert "341 cm" not in text


def _benches(ax):
    (collection,) = [c for c in ax.collections if c.get_gid() == "benches"]
    return collection


def test_plot_dragon(motion):
    fig = plot_dragon(motion, 2)
    assert isinstance(fig, Figure) and len(fig.axes) == 1
    ax = fig.axes[0]
    benches = _benches(ax)
    assert len(benches.get_paths()) == CONTEST_DRAGON.n_benches
    colours = benches.get_facecolors()
    assert not np.allclose(colours[0], colours[1]) and np.allclose(colours[1:], colours[1])
    np.testing.assert_allclose(benches.get_paths()[5].vertices[:4], bench_outlines(motion.xy[2])[5])
    labels = [t.get_text() for t in ax.texts]
    assert labels == [
        "head",
        "body 1",
        "body 51",
        "body 101",
        "body 151",
        "body 201",
        "tail (rear)",
    ]
    assert ax.get_title() == "t = 120 s"
    assert ax.get_aspect() == 1.0 and "(m)" in ax.get_xlabel() and "(m)" in ax.get_ylabel()


def test_plot_dragon_in_given_axes_without_spiral(motion):
    fig, ax = plt.subplots()
    assert plot_dragon(motion, 0, ax=ax, show_spiral=False, highlight=()) is fig
    assert len(ax.lines) == 2 and len(ax.texts) == 0  # handle dots and (empty) key-handle markers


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


def test_widget_slider_covers_0_to_300_seconds():
    pytest.importorskip("ipywidgets")
    from dragon_lib.viz.coiling import coil_in_explorer, key_handle_table

    explorer = coil_in_explorer()
    slider = explorer.kwargs_widgets[0]
    assert (slider.min, slider.max, slider.step) == (0, 300, 1)
    play = explorer.children[0].children[0]
    assert (play.min, play.max) == (0, 300)
    slider.value = 120  # redraws without error
    table = key_handle_table(coil_in([0]), 0)
    assert "-0.000000" not in table and "head" in table and "tail (rear)" in table
    assert len(table.splitlines()) == 2 + 7


def test_plot_dragon_draws_the_u_turn_path_under_the_dragon():
    """For a U-turn motion the faint path covers the whole dragon, not a spiral from q = 0."""
    from dragon_lib import u_turn

    motion = u_turn([50.0])
    fig = plot_dragon(motion)
    path_line = min(fig.axes[0].lines, key=lambda line: line.get_zorder())
    xy = np.column_stack(path_line.get_data())
    # every handle lies on the drawn polyline (to within the chord sag of its sampling)
    a, b = xy[:-1], xy[1:]
    p = motion.xy[0][:, None, :]
    t = np.clip(np.sum((p - a) * (b - a), -1) / np.sum((b - a) ** 2, -1), 0, 1)
    gaps = np.linalg.norm(p - (a + t[..., None] * (b - a)), axis=-1).min(axis=1)
    assert gaps.max() < 0.01
