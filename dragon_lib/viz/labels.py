"""Labels that keep clear of each other: a greedy placement of boxed names beside points.

A handle's name is drawn a few points from its handle, outward from the spiral's centre.
Where the dragon is coiled, handles a few turns apart sit close together and their names
would be drawn over each other (or over the panel's title). :func:`label_offsets` tries,
for each label in turn, directions turned away from the preferred one and longer
leaders, and takes the first box that overlaps no label placed before it and stays inside
the axes. Sizes are computed in points from the font's metrics and the axes' size before
layout; constrained layout usually makes the axes larger, so a placement clear here
usually stays clear, but not always (a figure whose axes shrink, like the U-turn widget's,
places its names after the layout). The book's figures are measured as drawn
(``legibility``), so a label that ends up overlapping fails the tests.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from . import style

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

__all__ = [
    "annotate_clear",
    "clear_after_layout",
    "fix_layout",
    "has_font",
    "label_offsets",
    "translate",
]

TURNS_DEG = (0, 30, -30, 60, -60, 95, -95, 135, -135, 180)
"""Directions tried, degrees from the preferred one, in order."""
GAP_PT = 3.0
"""Least space between two labels' boxes, points."""


@functools.lru_cache(maxsize=1024)
def _text_size_pt(text: str, fontsize: float) -> tuple[float, float]:
    """Width and height of ``text`` at ``fontsize``, points (the font's metrics)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    width, height, _ = TextToPath().get_text_width_height_descent(
        text, FontProperties(size=fontsize), ismath=False
    )
    return width, max(height, fontsize)


def label_offsets(
    ax: Axes,
    points: np.ndarray,
    texts: Sequence[str],
    directions: np.ndarray,
    *,
    fontsize: float,
    pad: float,
    distances_pt: Sequence[float] = (22.0, 32.0, 44.0),
) -> np.ndarray:
    """Offsets, points, for labels ``texts`` centred beside ``points`` (data coordinates,
    shape (n, 2)), each preferably along ``directions[i]`` (unit vectors), so that no
    two boxes overlap and each stays inside ``ax``.

    ``pad`` is the box's padding as a fraction of ``fontsize`` (matplotlib's
    ``boxstyle`` pad). The axes' limits must be set. A label with no clear place takes
    the one that overlaps least.
    """
    fig = ax.get_figure(root=True)  # the whole figure, for an axes in a subfigure too
    box = ax.get_position()
    width_pt = box.width * fig.get_figwidth() * 72.0
    height_pt = box.height * fig.get_figheight() * 72.0
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    scale = np.array([width_pt / (x1 - x0), height_pt / (y1 - y0)])
    if ax.get_aspect() == 1.0:  # equal aspect: the smaller scale on both axes
        scale[:] = scale.min()
        width_pt, height_pt = scale[0] * (x1 - x0), scale[1] * (y1 - y0)
    placed: list[tuple[float, float, float, float]] = []
    offsets = np.zeros((len(texts), 2))
    for i, (text, point, direction) in enumerate(zip(texts, points, directions, strict=True)):
        w, h = _text_size_pt(text, fontsize)
        half = np.array([w, h]) / 2 + pad * fontsize + GAP_PT / 2
        centre = (np.asarray(point, float) - (x0, y0)) * scale
        best, best_cost = None, np.inf
        for distance in distances_pt:
            for turn in np.radians(TURNS_DEG):
                c, s = np.cos(turn), np.sin(turn)
                offset = distance * np.array(
                    [c * direction[0] - s * direction[1], s * direction[0] + c * direction[1]]
                )
                lo, hi = centre + offset - half, centre + offset + half
                outside = max(0.0, -lo[0], -lo[1], hi[0] - width_pt, hi[1] - height_pt)
                overlap = sum(
                    max(0.0, min(hi[0], b[2]) - max(lo[0], b[0]))
                    * max(0.0, min(hi[1], b[3]) - max(lo[1], b[1]))
                    for b in placed
                )
                cost = overlap + 100.0 * outside
                if cost < best_cost:
                    best, best_cost = (offset, lo, hi), cost
                if cost == 0.0:
                    break
            if best_cost == 0.0:
                break
        offset, lo, hi = best
        offsets[i] = offset
        placed.append((lo[0], lo[1], hi[0], hi[1]))
    return offsets


def annotate_clear(
    ax: Axes,
    points: np.ndarray,
    texts: Sequence[str],
    directions: np.ndarray,
    colours: Sequence,
    *,
    fontsize: float,
    distances_pt: Sequence[float],
    zorder: float,
    leader_lw: float,
) -> list:
    """Each of ``texts`` in the palette's white box (``style.LABEL_BOX``), in its colour,
    at the place :func:`label_offsets` finds beside its point, joined to it by a leader
    line of ``leader_lw`` unless it sits on the point itself (a distance of 0). Returns
    the annotations."""
    offsets = label_offsets(
        ax,
        points,
        texts,
        directions,
        fontsize=fontsize,
        pad=style.LABEL_BOX_PAD,
        distances_pt=distances_pt,
    )
    return [
        ax.annotate(
            text,
            tuple(point),
            xytext=tuple(offset),
            textcoords="offset points",
            color=colour,
            fontsize=fontsize,
            ha="center",
            va="center",
            bbox=style.LABEL_BOX,
            zorder=zorder,
            arrowprops=None
            if not offset.any()
            else {"arrowstyle": "-", "color": colour, "lw": leader_lw, "shrinkA": 0},
        )
        for text, point, colour, offset in zip(texts, points, colours, offsets, strict=True)
    ]


def clear_after_layout(ax: Axes, labels: Sequence, places, *, pad_pt: float) -> None:
    """Give each annotation of ``labels`` the first of its ``places(label)`` (a list of
    ``(xyann, ha, va)``, ``ha``/``va`` None to keep them) where its box, padded by
    ``pad_pt`` points, overlaps no other text of ``ax``; the first place if none is clear.

    Measured after the figure's layout, which sets the scale of the data: for a figure
    whose axes shrink in its layout (where :func:`label_offsets`' estimate before layout
    can fail); call it again once the figure is complete.
    """
    from matplotlib.text import Text

    get_renderer = getattr(ax.figure.canvas, "get_renderer", None)
    if get_renderer is None:  # pragma: no cover - the book's canvases have one
        return
    renderer = get_renderer()
    layout = ax.figure.get_layout_engine()
    if layout is not None:  # laid out even with no labels: fix_layout may follow
        layout.execute(ax.figure)
    else:  # placed by hand: an equal-aspect window takes its final place only now
        ax.apply_aspect()
    if not labels:
        return
    gap = pad_pt * ax.figure.dpi / 72.0

    def box(text):
        """The text's own box (not an annotation's arrow), padded, where it is now: an
        annotation's offset is set at a draw or a layout, which a figure placed by hand
        has not had, so it is set here."""
        if hasattr(text, "update_positions"):
            text.update_positions(renderer)
        return Text.get_window_extent(text, renderer).padded(gap)

    for label in labels:
        others = [
            box(t) for t in ax.texts if t is not label and t.get_visible() and t.get_text().strip()
        ]
        options = list(places(label))
        for xyann, ha, va in options:
            label.xyann = xyann
            if ha is not None:
                label.set(ha=ha, va=va)
            mine = box(label)
            if not any(mine.overlaps(other) for other in others):
                break
        else:  # none clear: back to the first
            xyann, ha, va = options[0]
            label.xyann = xyann
            if ha is not None:
                label.set(ha=ha, va=va)


def fix_layout(fig) -> None:
    """Keep ``fig``'s axes where its layout last put them: the layout the names were
    cleared for (:func:`clear_after_layout`), so that drawing the figure does not lay it
    out again (a constrained layout is most of a widget state's drawing time) and move the
    axes under the names. Call it once the figure is complete, after its last
    :func:`clear_after_layout` (which lays it out, labels or none).
    ``fig.set_layout_engine("constrained")`` undoes it."""
    fig.set_layout_engine("none")


def has_font(family: str) -> bool:
    """Whether matplotlib finds an installed font of ``family`` (no fallback)."""
    from matplotlib.font_manager import FontProperties, findfont

    try:
        findfont(FontProperties(family=family), fallback_to_default=False)
    except ValueError:
        return False
    return True


def translate(fig, table: Sequence[tuple[str, str]], font: str | None = None) -> list[str]:
    """Rewrite every text of ``fig`` in another language, in place.

    ``table`` holds ``(pattern, replacement)`` pairs (regular expressions matched against
    a text's whole string, tried in order, the first that matches wins; replacements may
    use the pattern's groups, so "t = 412.47 s: ..." keeps its number). A text that no
    pattern matches is left as it is. ``font``, a family, is added after each rewritten
    text's own families, for the glyphs they lack (matplotlib falls back per glyph).
    Returns the texts left that still hold a word of three or more Latin letters, so that
    a caller can assert that nothing was missed. The figure's numbers are not touched:
    the table changes words only. A rewritten text that mixes Chinese with mathtext
    (``$...$``, drawn with matplotlib's own fonts, which have no Chinese glyphs) is a
    ``ValueError``.
    """
    from matplotlib.text import Text

    if font is not None and not has_font(font):
        raise ValueError(f"font = {font!r} is invalid; valid: an installed font family")
    rules = [(re.compile(pattern, re.DOTALL), replacement) for pattern, replacement in table]
    left = []
    for text in fig.findobj(Text):
        string = text.get_text()
        if not string.strip():
            continue
        for pattern, replacement in rules:
            if pattern.fullmatch(string):
                new = pattern.sub(replacement, string)
                if "$" in new and re.search(r"[\u3000-\u9fff\uff00-\uffef]", new):
                    raise ValueError(  # mathtext draws with its own fonts: no CJK glyphs
                        f"table is invalid: {new!r} mixes Chinese with mathtext ($...$); "
                        "valid: plain text (r₁ rather than r$_1$)"
                    )
                text.set_text(new)
                if font is not None:
                    text.set_fontfamily([*text.get_fontfamily(), font])
                break
        else:
            if re.search(r"(?<![$\\_{])[A-Za-z]{3,}", string):
                left.append(string)
    return left
