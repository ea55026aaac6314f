"""dragon_lib.viz.labels: names placed clear of each other and inside the axes."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from dragon_lib.viz import legibility
from dragon_lib.viz.labels import label_offsets


def _draw(points, texts, offsets):
    fig, ax = plt.subplots(figsize=(4, 4), layout="constrained")
    ax.set_xlim(-10, 10)
    ax.set_ylim(-10, 10)
    ax.set_aspect("equal")
    ax.set_title("a title over the axes")
    for text, point, offset in zip(texts, points, offsets, strict=True):
        ax.annotate(
            text,
            point,
            offset,
            textcoords="offset points",
            ha="center",
            va="center",
            fontsize=9,
            bbox={"boxstyle": "round,pad=0.2"},
        )
    return fig, ax


def test_crowded_names_are_placed_apart_where_outward_ones_overlap():
    """Five handles a few cm apart on a circle: straight outward, their names overlap
    (so the test can fail); placed, none does, and every name stays inside the axes."""
    angles = np.radians([40, 44, 48, 52, 56])
    points = 6.0 * np.c_[np.cos(angles), np.sin(angles)]
    texts = [f"body {k}" for k in (1, 51, 101, 151, 201)]
    outward = points / np.linalg.norm(points, axis=1, keepdims=True)
    fig, _ = _draw(points, texts, 22 * outward)
    assert legibility.legibility(fig).overlaps, "the outward names should overlap"
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(4, 4), layout="constrained")
    ax.set_xlim(-10, 10)
    ax.set_ylim(-10, 10)
    ax.set_aspect("equal")
    offsets = label_offsets(ax, points, texts, outward, fontsize=9, pad=0.2)
    plt.close(fig)
    fig, ax = _draw(points, texts, offsets)
    measured = legibility.legibility(fig)
    assert measured.overlaps == (), measured.describe()
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    for t in ax.texts:
        box = t.get_window_extent(renderer)
        assert inside.x0 <= box.x0 and box.x1 <= inside.x1 and box.y1 <= inside.y1
    plt.close(fig)


def test_a_name_near_the_edge_turns_inside():
    fig, ax = plt.subplots(figsize=(4, 4))
    ax.set_xlim(-10, 10)
    ax.set_ylim(-10, 10)
    ax.set_aspect("equal")
    (offset,) = label_offsets(
        ax, np.array([[0.0, 9.6]]), ["tail (rear)"], np.array([[0.0, 1.0]]), fontsize=9, pad=0.2
    )
    assert offset[1] < 0  # pushed below the handle, not above the axes' top (the title)
    plt.close(fig)


def test_a_lone_name_keeps_its_preferred_place():
    fig, ax = plt.subplots(figsize=(4, 4))
    ax.set_xlim(-10, 10)
    ax.set_ylim(-10, 10)
    (offset,) = label_offsets(
        ax, np.array([[2.0, 1.0]]), ["head"], np.array([[0.6, 0.8]]), fontsize=9, pad=0.2
    )
    np.testing.assert_allclose(offset, [22 * 0.6, 22 * 0.8])
    plt.close(fig)


def test_a_name_moves_after_layout_off_another_text_and_stays_if_nothing_is_clear():
    from dragon_lib.viz.labels import clear_after_layout

    fig, ax = plt.subplots(figsize=(4, 4), layout="constrained")
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    ax.text(5.0, 5.6, "in the way", ha="center", va="center", fontsize=9)
    name = ax.annotate("A", (5, 5), (0, 12), textcoords="offset points", ha="center")
    places = [((0, 12), None, None), ((0, -14), None, None)]
    clear_after_layout(ax, [name], lambda _: places, pad_pt=1.0)
    assert name.xyann == (0, -14)  # above was taken
    assert legibility.legibility(fig).overlaps == ()
    crowded = [((0, 12), None, None)]
    clear_after_layout(ax, [name], lambda _: crowded, pad_pt=1.0)
    assert name.xyann == (0, 12)  # nowhere clear: the first place
    plt.close(fig)


def test_translate_rewrites_whole_texts_keeps_their_numbers_and_reports_the_rest():
    from dragon_lib.viz.labels import translate

    fig, ax = plt.subplots()
    ax.set_title("t = 412.473838 s: head bench and body bench 8, touching")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("handle speed (m/s)")
    ax.text(0.5, 0.5, "head bench")  # matched whole: "head" alone must not match it
    table = (
        (r"head", "龙头"),
        (r"head bench", "龙头板凳"),
        (r"t = (\S+) s: head bench and body bench (\d+), touching", r"t = \1 s：第 \2 节"),
    )
    left = translate(fig, table)
    assert ax.get_title() == "t = 412.473838 s：第 8 节"
    assert ax.texts[0].get_text() == "龙头板凳"
    assert ax.get_xlabel() == "x (m)"  # no word to translate
    assert left == ["handle speed (m/s)"]  # no pattern for it: reported
    plt.close(fig)


def test_translate_adds_the_font_to_what_it_rewrote_and_refuses_a_missing_one():
    import pytest

    from dragon_lib.viz.labels import has_font, translate

    fig, ax = plt.subplots()
    ax.set_title("head")
    ax.set_xlabel("x (m)")
    assert has_font("DejaVu Sans") and not has_font("No Such Font 12345")
    with pytest.raises(ValueError, match="font = 'No Such Font 12345' is invalid"):
        translate(fig, [(r"head", "龙头")], font="No Such Font 12345")
    assert ax.get_title() == "head"  # nothing rewritten before the error
    translate(fig, [(r"head", "龙头")], font="DejaVu Sans")
    assert ax.title.get_fontfamily()[-1] == "DejaVu Sans"
    assert "DejaVu Sans" not in ax.xaxis.label.get_fontfamily()
    plt.close(fig)


def test_translate_refuses_chinese_inside_mathtext():
    import pytest

    from dragon_lib.viz.labels import translate

    fig, ax = plt.subplots()
    ax.set_ylabel("smallest separation $g(t)$")
    with pytest.raises(ValueError, match="mixes Chinese with mathtext"):
        translate(fig, [(r"smallest separation (\$g\(t\)\$)", r"最小间隙 \1")])
    translate(fig, [(r"smallest separation \$g\(t\)\$", "最小间隙 g(t)")])
    assert ax.get_ylabel() == "最小间隙 g(t)"
    plt.close(fig)
