"""The dragon drawn: the bench dimensioned, the whole chain at one moment, and its panels.

(The outline tests check :func:`dragon_lib.collision.bench_outlines`, the rectangles every
figure draws, on random chains and random dragons.)"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from dragon_lib import CONTEST_DRAGON, Dragon, coil_in  # noqa: E402
from dragon_lib.coiling import path_points  # noqa: E402
from dragon_lib.collision import bench_outlines  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.dragon import (  # noqa: E402
    draw_bench,
    draw_benches,
    draw_dragon,
    draw_key_handles,
    draw_path,
    draw_pinned_pair,
    plot_bench_geometry,
    plot_dragon,
)

TOL = 1e-12


@pytest.fixture(scope="module")
def motion():
    return coil_in(np.arange(0, 301, 60))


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


def test_the_model_names_stay_importable_from_viz_dragon():
    """``from .dragon import handle_name`` (and ``bench_outlines``) keep working in viz."""
    from dragon_lib import collision, dragon
    from dragon_lib.viz import dragon as viz_dragon

    assert viz_dragon.handle_name is dragon.handle_name
    assert viz_dragon.bench_outlines is collision.bench_outlines


def test_draw_bench_is_one_dimensioned_panel():
    fig, ax = plt.subplots()
    assert draw_bench(ax, 3.41, 2.86, colour=style.HEAD, title="head") is ax
    text = " | ".join(t.get_text() for t in ax.texts)
    for label in ("board 341 cm", "handle spacing 286 cm", "27.5 cm", "30 cm", "hole ⌀ 5.5 cm"):
        assert label in text
    (board,) = [p for p in ax.patches if p.get_facecolor()[:3] != (1.0, 1.0, 1.0)]
    assert matplotlib.colors.same_color(board.get_facecolor()[:3], style.HEAD)
    assert ax.get_title(loc="left") == "head" and ax.get_aspect() == 1.0


def test_draw_pinned_pair_turns_the_rear_bench_about_the_shared_handle():
    fig, ax = plt.subplots()
    assert draw_pinned_pair(ax, turn_deg=30.0) is ax
    boards = [p for p in ax.patches if p.get_facecolor()[:3] != (1.0, 1.0, 1.0)]
    assert len(boards) == 2
    colours = [b.get_facecolor()[:3] for b in boards]
    assert matplotlib.colors.same_color(colours[1], style.BENCH_AHEAD)
    names = [t.get_text() for t in ax.texts]
    assert "handle k + 1\n(shared)" in names and "bench k + 1" in names
    (rotated,) = [t for t in ax.texts if t.get_text() == "bench k + 1"]
    assert rotated.get_rotation() == pytest.approx(30.0)


def test_draw_dragon_panels(motion):
    fig, ax = plt.subplots()
    assert draw_path(ax, motion) is ax
    np.testing.assert_array_equal(np.column_stack(ax.lines[0].get_data()), path_points(motion))
    assert draw_benches(ax, motion.xy[1], motion.dragon) is ax
    (benches,) = [c for c in ax.collections if c.get_gid() == "benches"]
    np.testing.assert_allclose(
        np.array([p.vertices[:4] for p in benches.get_paths()]), bench_outlines(motion.xy[1])
    )
    assert draw_key_handles(ax, motion.xy[1], motion.dragon, (0, 101, 999)) is ax
    assert [t.get_text() for t in ax.texts] == ["head", "body 101"]  # 999: no such handle
    fig, ax = plt.subplots()
    assert draw_dragon(ax, motion, 3, legend=False) is ax
    assert ax.get_title() == "t = 180 s" and ax.get_legend() is None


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
