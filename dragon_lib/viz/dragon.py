r"""The dragon drawn: one bench with its dimensions, and the whole chain at one moment.

Benches are drawn as the rectangles of :func:`dragon_lib.collision.bench_outlines`, the
same ones the collision analysis uses; the path under them is
:func:`dragon_lib.coiling.path_points` and the handles' names are
:func:`dragon_lib.dragon.handle_name`. Every function draws and returns a matplotlib object
and never shows or saves it.

Panels (each draws on a given Axes and returns it): :func:`draw_bench` (one bench,
dimensioned), :func:`draw_pinned_pair` (two benches pinned through a handle),
:func:`draw_path`, :func:`draw_benches`, :func:`draw_key_handles` and :func:`draw_dragon`
(the whole dragon at one moment, made of the three before).

Used in chapters "The problem" (``book/02_problem.md``: :func:`plot_bench_geometry`) and
"Coiling in" (``book/04_coiling_in.md``: :func:`plot_dragon`), and by every figure that
draws the chain.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from ..coiling import Motion, path_points
from ..collision import bench_outlines, outlines
from ..contest import HOLE_DIAMETER_M, KEY_HANDLES
from ..dragon import CONTEST_DRAGON, Dragon, handle_name
from . import style
from .labels import label_offsets

__all__ = [
    "draw_bench",
    "draw_benches",
    "draw_dragon",
    "draw_key_handles",
    "draw_path",
    "draw_pinned_pair",
    "plot_bench_geometry",
    "plot_dragon",
]

# ``handle_name`` (dragon_lib.dragon) and ``bench_outlines`` (dragon_lib.collision) are model
# functions, imported here for drawing; ``from .dragon import handle_name`` keeps working.


def _cm(length_m: float) -> str:
    """A length in m formatted in cm without float noise: 0.275 -> '27.5 cm'."""
    return f"{round(length_m * 100, 6):g} cm"


def _plain(ax: Axes) -> None:
    """Equal aspect, cm on x, small ticks, no top or right spine: the bench panels' frame."""
    ax.set_aspect("equal")
    ax.set_xlabel("cm")
    ax.tick_params(labelsize=style.SMALL_PT)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)


# --- chapter "The problem": the bench, dimensioned ------------------------------------------


def _dimension(ax: Axes, p0, p1, text: str, *, offset=(0.0, 0.0), **text_kw) -> None:
    """A dimension line with arrows at both ends from ``p0`` to ``p1``, shifted by ``offset``."""
    p0, p1, off = np.asarray(p0, float), np.asarray(p1, float), np.asarray(offset, float)
    q0, q1 = p0 + off, p1 + off
    arrows = {
        "arrowstyle": "<|-|>",
        "color": style.ZERO_LINE,
        "lw": 0.9,
        "shrinkA": 0,
        "shrinkB": 0,
    }
    ax.annotate("", q0, q1, arrowprops=arrows | {"mutation_scale": 9})
    if off.any():  # extension lines from the object to the dimension line
        for p, q in ((p0, q0), (p1, q1)):
            ax.plot(*np.stack([p + 0.15 * off, q + 0.25 * off]).T, color=style.GUIDE, lw=0.6)
    kw = {
        "ha": "center",
        "va": "center",
        "fontsize": 9,
        "bbox": {"fc": style.PAPER, "ec": "none", "pad": 1.0},
    }
    ax.text(*(0.5 * (q0 + q1)), text, **(kw | text_kw))


def _draw_board(
    ax: Axes, front, rear, dragon: Dragon, hole_diameter: float, colour: str, alpha: float = 1.0
) -> None:
    """One bench in cm: board, two holes, handle centre marks."""
    corners = outlines(
        np.asarray(front, float),
        np.asarray(rear, float),
        100 * dragon.hole_offset_m,
        100 * dragon.width_m,
    )
    ax.add_patch(Polygon(corners, closed=True, fc=colour, ec=style.EDGE, lw=1.2, alpha=alpha))
    for p in (front, rear):
        ax.add_patch(Circle(p, 50 * hole_diameter, fc=style.PAPER, ec=style.EDGE, lw=0.9))
        ax.plot(*p, marker="+", color=style.CURVE, ms=7, mew=0.9)


def draw_bench(
    ax: Axes,
    length_m: float,
    spacing_m: float,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    hole_diameter: float = HOLE_DIAMETER_M,
    colour: str = style.BODY,
    title: str = "",
) -> Axes:
    """One bench drawn horizontally in cm (front on the right), with its dimensions.

    ``length_m`` is the board length and ``spacing_m`` the handle spacing, m; the hole
    offset and width are ``dragon``'s, the holes ``hole_diameter`` m across. Every label
    is formatted from these numbers. Returns ``ax``.
    """
    a, w, L, d = (100 * v for v in (dragon.hole_offset_m, dragon.width_m, length_m, spacing_m))
    rear, front = np.array([a, 0.0]), np.array([a + d, 0.0])
    _draw_board(ax, front, rear, dragon, hole_diameter, colour)
    _dimension(ax, (0, w / 2), (L, w / 2), f"board {_cm(length_m)}", offset=(0, 22))
    _dimension(ax, rear, front, f"handle spacing {_cm(spacing_m)}", offset=(0, -w / 2 - 26))
    for x0, x1, side in ((0.0, a, "right"), (L - a, L, "left")):  # the hole offsets
        _dimension(ax, (x0, -w / 2), (x1, -w / 2), "", offset=(0, -11))
        x_text = x0 - 3 if side == "right" else x1 + 3
        ax.text(
            x_text,
            -w / 2 - 11,
            _cm(dragon.hole_offset_m),
            ha=side,
            va="center",
            fontsize=style.SMALL_PT,
        )
    _dimension(
        ax, (L, -w / 2), (L, w / 2), _cm(dragon.width_m), offset=(16, 0), ha="left", bbox=None
    )
    ax.annotate(
        f"hole ⌀ {_cm(hole_diameter)}",
        front + (0.35 * 100 * hole_diameter, 0.0),
        (front[0] + 0.35 * 100 * hole_diameter, w / 2 + 6),  # above the hole, clear of
        # the board's dimension (centred on the board) and of "front handle" (to its left)
        fontsize=style.SMALL_PT,
        ha="center",
        va="bottom",
        arrowprops={"arrowstyle": "-", "color": style.ZERO_LINE, "lw": 0.7},
    )
    ink = style.PAPER if colour == style.HEAD else style.CURVE
    ax.text(rear[0] + 7, 0, "rear handle", fontsize=style.SMALL_PT, va="center", color=ink)
    ax.text(
        front[0] - 7, 0, "front handle", fontsize=style.SMALL_PT, va="center", ha="right", color=ink
    )
    ax.set_title(title, loc="left", fontsize=style.TEXT_PT)
    ax.set_ylim(-w / 2 - 40, w / 2 + 40)
    _plain(ax)
    return ax


def _pair_labels(ax: Axes, ahead, shared, behind, turn_rad: float, w: float, d: float) -> None:
    """The names of the three handles and two benches of the pinned pair, and the arrows."""
    line = {"arrowstyle": "-", "color": style.ZERO_LINE, "lw": 0.7}
    for p, name in (
        (ahead, "handle k"),
        (shared, "handle k + 1\n(shared)"),
        (behind, "handle k + 2"),
    ):
        ax.annotate(
            name, p, p + (0, 34), ha="center", va="bottom", fontsize=style.LABEL_PT, arrowprops=line
        )
    ax.text(0.5 * d, -w / 2 - 10, "bench k", ha="center", va="top", fontsize=style.LABEL_PT)
    ax.text(
        *(0.5 * behind + (22, -w / 2 - 10)),
        "bench k + 1",
        ha="center",
        va="top",
        fontsize=style.LABEL_PT,
        rotation=math.degrees(turn_rad),
        rotation_mode="anchor",
    )
    ax.annotate(
        "boards stacked: they overlap\naround the handle they share",
        (8, -8),
        (0.32 * d, -w - 55),
        fontsize=style.SMALL_PT,
        ha="center",
        va="top",
        arrowprops={"arrowstyle": "->", "color": style.ZERO_LINE, "lw": 0.8},
    )
    arrow = {"arrowstyle": "-|>", "color": style.ZERO_LINE, "lw": 1.0}
    ax.annotate("", ahead + (60, 0), ahead + (20, 0), arrowprops=arrow)
    ax.text(*(ahead + (62, 0)), " direction\n of travel", va="center", fontsize=style.SMALL_PT)


def draw_pinned_pair(
    ax: Axes,
    dragon: Dragon = CONTEST_DRAGON,
    *,
    hole_diameter: float = HOLE_DIAMETER_M,
    turn_deg: float = 24.0,
) -> Axes:
    """Two body benches of ``dragon`` pinned through the handle they share, in cm.

    The bench ahead points along +x (the direction of travel); the one behind is turned by
    ``turn_deg`` degrees about the shared handle, their boards overlapping there. A
    schematic: the angle is chosen for the drawing, not computed. Returns ``ax``.
    """
    d, turn = 100 * dragon.spacings_m[-1], math.radians(turn_deg)
    w = 100 * dragon.width_m
    shared = np.array([0.0, 0.0])
    ahead = shared + d * np.array([1.0, 0.0])
    behind = shared - d * np.array([math.cos(turn), math.sin(turn)])
    _draw_board(ax, shared, behind, dragon, hole_diameter, style.BODY, alpha=0.85)
    _draw_board(ax, ahead, shared, dragon, hole_diameter, style.BENCH_AHEAD, alpha=0.85)
    ax.plot(*shared, "o", ms=6, color=style.CURVE)
    _pair_labels(ax, ahead, shared, behind, turn, w, d)
    ax.set_title(
        "Two benches pinned together by the handle they share", loc="left", fontsize=style.TEXT_PT
    )
    ax.set_ylim(behind[1] - 45, 80)
    ax.set_xlim(behind[0] - 50, ahead[0] + 130)
    _plain(ax)
    return ax


def plot_bench_geometry(
    dragon: Dragon = CONTEST_DRAGON, *, hole_diameter: float = HOLE_DIAMETER_M
) -> Figure:
    """The head bench, a body bench and two pinned benches, dimensioned (top view, cm).

    Every number on the drawing is formatted from ``dragon``: board lengths, hole
    offset, width and handle spacings, so a different dragon gets a correct drawing.

    Parameters
    ----------
    dragon : Dragon
        The dragon whose benches are drawn (default: the contest's).
    hole_diameter : float
        Diameter of the holes, m (the contest's 5.5 cm; the model treats a handle as a
        point, so this is only drawn).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: the head bench, a body bench (the tail bench is the same), and
        two body benches pinned through one handle, their boards overlapping there
        (:func:`draw_bench` twice, :func:`draw_pinned_pair`).

    Notes
    -----
    Used in chapter "The problem" (``book/02_problem.md``).
    """
    head_L, body_L = dragon.lengths_m[0], dragon.lengths_m[-1]
    head_d, body_d = dragon.spacings_m[0], dragon.spacings_m[-1]
    fig = plt.figure(figsize=(10, 7.2), layout="constrained")
    grid = fig.add_gridspec(3, 1, height_ratios=[1, 1, 1.55])
    ax_head = fig.add_subplot(grid[0])
    ax_body = fig.add_subplot(grid[1], sharex=ax_head)
    ax_pair = fig.add_subplot(grid[2])
    bench = {"dragon": dragon, "hole_diameter": hole_diameter}
    draw_bench(ax_head, head_L, head_d, colour=style.HEAD, title="Head bench (bench 1)", **bench)
    body_title = (
        "Body bench (benches 2 to 222; the tail bench is the same)"
        if dragon == CONTEST_DRAGON
        else "Body and tail benches"
    )
    draw_bench(ax_body, body_L, body_d, colour=style.BODY, title=body_title, **bench)
    draw_pinned_pair(ax_pair, dragon, hole_diameter=hole_diameter)
    ax_head.set_xlim(-45, 100 * max(head_L, body_L) + 45)
    ax_head.tick_params(labelbottom=False)
    ax_head.set_xlabel("")
    fig.suptitle(
        "Bench geometry (top view; a handle is a point at a hole centre)", fontsize=style.TITLE_PT
    )
    return fig


# --- chapter "Coiling in": the dragon on the spiral -----------------------------------------


def _extent(motion: Motion) -> float:
    """Half-width, m, of a square window holding every handle at every moment."""
    return float(
        np.abs(motion.xy).max() + motion.dragon.hole_offset_m + motion.dragon.width_m + 0.4
    )


def _window(ax: Axes, motion: Motion) -> None:
    """The square window of :func:`_extent`, equal aspect, axes in m."""
    extent = _extent(motion)
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def _legend_handles() -> list:
    return [
        Patch(fc=style.HEAD, ec=style.EDGE, label="head bench"),
        Patch(fc=style.BODY, ec=style.EDGE, label="body and tail benches"),
        Line2D(
            [], [], ls="", marker="o", mfc=style.PAPER, mec=style.CURVE, label="labelled handles"
        ),
    ]


def _bench_colours(dragon: Dragon) -> list[str]:
    return [style.HEAD] + [style.BODY] * (dragon.n_benches - 1)


def _handle_label(ax: Axes, text: str, point, offset_pt, *, fontsize: float, pad: float):
    """A boxed label ``offset_pt`` points from ``point``, joined to it by a thin line."""
    return ax.annotate(
        text,
        tuple(point),
        xytext=tuple(offset_pt),
        fontsize=fontsize,
        textcoords="offset points",
        ha="center",
        va="center",
        zorder=5,
        bbox={"boxstyle": f"round,pad={pad}", "fc": style.PAPER, "ec": style.GUIDE, "alpha": 0.85},
        arrowprops={"arrowstyle": "-", "color": style.ZERO_LINE, "lw": 0.7},
    )


def _outward(point: np.ndarray) -> np.ndarray:
    """The unit vector from the centre towards ``point`` (label placement)."""
    return point / max(np.linalg.norm(point), 1e-9)


def draw_path(ax: Axes, motion: Motion, *, lw: float = 0.6) -> Axes:
    """The path under the dragon (:func:`dragon_lib.coiling.path_points`), faint. Returns ``ax``."""
    ax.plot(*path_points(motion).T, color=style.PATH, lw=lw, zorder=0)
    return ax


def draw_benches(ax: Axes, xy: np.ndarray, dragon: Dragon, *, lw: float = 0.4) -> Axes:
    """Every bench of ``dragon`` with handles at ``xy`` (m, shape (n_handles, 2)).

    One ``PolyCollection`` with gid ``"benches"`` (``n_benches`` polygons, the head's in
    ``style.HEAD``, the others ``style.BODY``). Returns ``ax``.
    """
    benches = PolyCollection(
        bench_outlines(xy, dragon),
        facecolors=_bench_colours(dragon),
        edgecolors=style.EDGE,
        linewidths=lw,
        zorder=2,
    )
    benches.set_gid("benches")
    ax.add_collection(benches)
    return ax


def draw_key_handles(
    ax: Axes, xy: np.ndarray, dragon: Dragon, highlight: Sequence[int] = KEY_HANDLES
) -> Axes:
    """Every handle as a dot; those in ``highlight`` ringed and named. Returns ``ax``.

    Indices in ``highlight`` beyond the dragon's last handle are skipped; each name sits
    outward from the centre.
    """
    ax.plot(*xy.T, ".", color=style.CURVE, ms=1.8, zorder=3)
    keys = [k for k in highlight if 0 <= k < dragon.n_handles]
    ax.plot(*xy[keys].T, "o", ms=5, mfc=style.PAPER, mec=style.CURVE, mew=1.0, zorder=4)
    names = [handle_name(k, dragon) for k in keys]
    offsets = label_offsets(
        ax,
        xy[keys],
        names,
        np.array([_outward(xy[k]) for k in keys]).reshape(-1, 2),
        fontsize=style.LABEL_PT,
        pad=0.2,
    )
    for k, name, offset in zip(keys, names, offsets, strict=True):
        _handle_label(ax, name, xy[k], offset, fontsize=style.LABEL_PT, pad=0.2)
    return ax


def draw_dragon(
    ax: Axes,
    motion: Motion,
    index: int = 0,
    *,
    show_spiral: bool = True,
    highlight: Sequence[int] = KEY_HANDLES,
    legend: bool = True,
) -> Axes:
    """The whole dragon at ``motion.t[index]`` in ``ax``: path, benches, key handles.

    See :func:`plot_dragon` for the parameters; returns ``ax``.
    """
    xy = motion.xy[index]
    if show_spiral:
        draw_path(ax, motion)
    draw_benches(ax, xy, motion.dragon)
    _window(ax, motion)  # first: the labels are placed inside it
    draw_key_handles(ax, xy, motion.dragon, highlight)
    ax.set_title(f"t = {motion.t[index]:g} s")
    if legend:
        ax.legend(
            handles=_legend_handles(),
            loc="upper center",
            bbox_to_anchor=(0.5, -0.08),
            ncols=3,
            fontsize=style.LABEL_PT,
            frameon=False,
        )
    return ax


def plot_dragon(
    motion: Motion,
    index: int = 0,
    ax: Axes | None = None,
    *,
    show_spiral: bool = True,
    highlight: Sequence[int] = KEY_HANDLES,
    legend: bool = True,
) -> Figure:
    """The whole dragon at one moment: spiral, benches, handles, key handles labelled.

    Parameters
    ----------
    motion : Motion
        A coil-in result (``dragon_lib.coil_in``) or a U-turn one (``dragon_lib.u_turn``).
    index : int
        Which moment: ``motion.t[index]`` s.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new 7 x 7 inch figure if omitted.
    show_spiral : bool
        Draw the path faintly behind the dragon.
    highlight : sequence of int
        Handles to mark and label (default: the seven the contest's tables report;
        indices beyond the dragon's last handle are skipped).
    legend : bool
        Add a legend (head bench, other benches, handles).

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding ``ax``. The benches are one ``PolyCollection`` with gid
        ``"benches"`` (``n_benches`` polygons, the head's in red).

    Notes
    -----
    The window is the same for every ``index`` of one motion (it holds every handle at
    every moment), so panels and frames can be compared. The panel is
    :func:`draw_dragon`. Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    ax = style.axes(ax, (style.PLAN_IN, style.PLAN_IN))
    draw_dragon(ax, motion, index, show_spiral=show_spiral, highlight=highlight, legend=legend)
    return ax.figure
