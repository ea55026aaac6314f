r"""The dragon drawn: one bench with its dimensions, and the whole chain at one moment.

Benches are drawn as the rectangles of :func:`dragon_lib.collision.bench_outlines`, the
same ones the collision analysis uses. Every function returns a matplotlib object and never
shows or saves it.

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

from ..coiling import Motion
from ..collision import bench_outlines, outlines
from ..contest import KEY_HANDLES
from ..dragon import CONTEST_DRAGON, Dragon
from . import style

__all__ = ["bench_outlines", "handle_name", "plot_bench_geometry", "plot_dragon"]


def handle_name(k: int, dragon: Dragon = CONTEST_DRAGON) -> str:
    """English name of handle ``k``: ``head``, ``body k``, ``tail`` or ``tail (rear)``."""
    return dragon.handle_names()[k]


def _cm(length_m: float) -> str:
    """A length in m formatted in cm without float noise: 0.275 -> '27.5 cm'."""
    return f"{round(length_m * 100, 6):g} cm"


# --- chapter "The problem": the bench, dimensioned ------------------------------------------


def _dimension(ax: Axes, p0, p1, text: str, *, offset=(0.0, 0.0), **text_kw) -> None:
    """A dimension line with arrows at both ends from ``p0`` to ``p1``, shifted by ``offset``."""
    p0, p1, off = np.asarray(p0, float), np.asarray(p1, float), np.asarray(offset, float)
    q0, q1 = p0 + off, p1 + off
    ax.annotate(
        "",
        q0,
        q1,
        arrowprops={
            "arrowstyle": "<|-|>",
            "color": "0.2",
            "lw": 0.9,
            "shrinkA": 0,
            "shrinkB": 0,
            "mutation_scale": 9,
        },
    )
    if off.any():  # extension lines from the object to the dimension line
        for p, q in ((p0, q0), (p1, q1)):
            ax.plot(*np.stack([p + 0.15 * off, q + 0.25 * off]).T, color="0.55", lw=0.6)
    kw = {
        "ha": "center",
        "va": "center",
        "fontsize": 9,
        "bbox": {"fc": "white", "ec": "none", "pad": 1.0},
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
        ax.add_patch(Circle(p, 50 * hole_diameter, fc="white", ec=style.EDGE, lw=0.9))
        ax.plot(*p, marker="+", color="k", ms=7, mew=0.9)


def _dimensioned_bench(
    ax: Axes,
    length_m: float,
    spacing_m: float,
    dragon: Dragon,
    hole_diameter: float,
    colour: str,
    title: str,
) -> None:
    """A bench drawn horizontally in cm (front on the right) with its dimensions."""
    a, w, L, d = (100 * v for v in (dragon.hole_offset_m, dragon.width_m, length_m, spacing_m))
    rear, front = np.array([a, 0.0]), np.array([a + d, 0.0])
    _draw_board(ax, front, rear, dragon, hole_diameter, colour)
    _dimension(ax, (0, w / 2), (L, w / 2), f"board {_cm(length_m)}", offset=(0, 22))
    _dimension(ax, rear, front, f"handle spacing {_cm(spacing_m)}", offset=(0, -w / 2 - 26))
    for x0, x1, side in ((0.0, a, "right"), (L - a, L, "left")):  # the hole offsets
        _dimension(ax, (x0, -w / 2), (x1, -w / 2), "", offset=(0, -11))
        x_text = x0 - 3 if side == "right" else x1 + 3
        ax.text(x_text, -w / 2 - 11, _cm(dragon.hole_offset_m), ha=side, va="center", fontsize=8)
    _dimension(
        ax, (L, -w / 2), (L, w / 2), _cm(dragon.width_m), offset=(16, 0), ha="left", bbox=None
    )
    ax.annotate(
        f"hole ⌀ {_cm(hole_diameter)}",
        front + (0.35 * 100 * hole_diameter, 0.0),
        (front[0] - 0.22 * d, w / 2 + 8),
        fontsize=8,
        ha="center",
        va="bottom",
        arrowprops={"arrowstyle": "-", "color": "0.3", "lw": 0.7},
    )
    ink = "white" if colour == style.HEAD else "0.15"
    ax.text(rear[0] + 7, 0, "rear handle", fontsize=8, va="center", color=ink)
    ax.text(front[0] - 7, 0, "front handle", fontsize=8, va="center", ha="right", color=ink)
    ax.set_title(title, loc="left", fontsize=10.5)


def plot_bench_geometry(dragon: Dragon = CONTEST_DRAGON, *, hole_diameter: float = 0.055) -> Figure:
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
        two body benches pinned through one handle, their boards overlapping there.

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
    _dimensioned_bench(
        ax_head, head_L, head_d, dragon, hole_diameter, style.HEAD, "Head bench (bench 1)"
    )
    _dimensioned_bench(
        ax_body,
        body_L,
        body_d,
        dragon,
        hole_diameter,
        style.BODY,
        "Body bench (benches 2 to 222; the tail bench is the same)"
        if dragon == CONTEST_DRAGON
        else "Body and tail benches",
    )
    w = 100 * dragon.width_m
    for ax in (ax_head, ax_body):
        ax.set_ylim(-w / 2 - 40, w / 2 + 40)

    # two body benches pinned at one handle, the rear one turned by a small angle
    d, turn = 100 * body_d, math.radians(24)
    shared = np.array([0.0, 0.0])
    ahead = shared + d * np.array([1.0, 0.0])
    behind = shared - d * np.array([math.cos(turn), math.sin(turn)])
    _draw_board(ax_pair, shared, behind, dragon, hole_diameter, style.BODY, alpha=0.85)
    _draw_board(ax_pair, ahead, shared, dragon, hole_diameter, "#f3d88a", alpha=0.85)
    ax_pair.plot(*shared, "o", ms=6, color="k")
    for p, name in (
        (ahead, "handle k"),
        (shared, "handle k + 1\n(shared)"),
        (behind, "handle k + 2"),
    ):
        ax_pair.annotate(
            name,
            p,
            p + (0, 34),
            ha="center",
            va="bottom",
            fontsize=9,
            arrowprops={"arrowstyle": "-", "color": "0.3", "lw": 0.7},
        )
    ax_pair.text(0.5 * d, -w / 2 - 10, "bench k", ha="center", va="top", fontsize=9.5)
    ax_pair.text(
        *(0.5 * behind + (22, -w / 2 - 10)),
        "bench k + 1",
        ha="center",
        va="top",
        fontsize=9.5,
        rotation=math.degrees(turn),
        rotation_mode="anchor",
    )
    ax_pair.annotate(
        "boards stacked: they overlap\naround the handle they share",
        (8, -8),
        (0.32 * d, -w - 55),
        fontsize=8.5,
        ha="center",
        va="top",
        arrowprops={"arrowstyle": "->", "color": "0.3", "lw": 0.8},
    )
    ax_pair.annotate(
        "",
        ahead + (60, 0),
        ahead + (20, 0),
        arrowprops={"arrowstyle": "-|>", "color": "0.3", "lw": 1.0},
    )
    ax_pair.text(*(ahead + (62, 0)), " direction\n of travel", va="center", fontsize=8.5)
    ax_pair.set_title(
        "Two benches pinned together by the handle they share", loc="left", fontsize=10.5
    )
    ax_pair.set_ylim(behind[1] - 45, 80)
    ax_pair.set_xlim(behind[0] - 50, ahead[0] + 130)
    for ax in (ax_head, ax_body, ax_pair):
        ax.set_aspect("equal")
        ax.set_xlabel("cm")
        ax.tick_params(labelsize=8)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
    ax_head.set_xlim(-45, 100 * max(head_L, body_L) + 45)
    ax_head.tick_params(labelbottom=False)
    ax_head.set_xlabel("")
    fig.suptitle("Bench geometry (top view; a handle is a point at a hole centre)", fontsize=12)
    return fig


# --- chapter "Coiling in": the dragon on the spiral -----------------------------------------


def _extent(motion: Motion) -> float:
    """Half-width, m, of a square window holding every handle at every moment."""
    return float(
        np.abs(motion.xy).max() + motion.dragon.hole_offset_m + motion.dragon.width_m + 0.4
    )


def _spiral_xy(motion: Motion) -> np.ndarray:
    """Points, m, of the path: for a spiral from its centre out to the dragon's outermost
    handle; for the U-turn's path (whose ``theta`` are path parameters, negative on the
    coil-in spiral) from half a turn behind the tail to half a turn beyond the head."""
    if hasattr(motion.path, "turn_angle"):  # UTurnPath
        lo, hi = float(motion.theta.min()) - math.pi, float(motion.theta.max()) + math.pi
        return motion.path.position(np.linspace(lo, hi, max(2000, int(40 * (hi - lo)))))
    theta_max = float(motion.theta.max()) + math.pi
    return motion.spiral.position(np.linspace(0.0, theta_max, max(2000, int(40 * theta_max))))


def _legend_handles() -> list:
    return [
        Patch(fc=style.HEAD, ec=style.EDGE, label="head bench"),
        Patch(fc=style.BODY, ec=style.EDGE, label="body and tail benches"),
        Line2D([], [], ls="", marker="o", mfc="white", mec="k", label="labelled handles"),
    ]


def _bench_colours(dragon: Dragon) -> list[str]:
    return [style.HEAD] + [style.BODY] * (dragon.n_benches - 1)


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
        A coil-in result (``dragon_lib.coil_in``).
    index : int
        Which moment: ``motion.t[index]`` s.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new 7 x 7 inch figure if omitted.
    show_spiral : bool
        Draw the spiral faintly behind the dragon.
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
    every moment), so panels and frames can be compared. Used in chapter "Coiling in"
    (``book/04_coiling_in.md``).
    """
    dragon = motion.dragon
    xy = motion.xy[index]
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 7), layout="constrained")
    extent = _extent(motion)
    if show_spiral:
        ax.plot(*_spiral_xy(motion).T, color=style.PATH, lw=0.6, zorder=0)
    benches = PolyCollection(
        bench_outlines(xy, dragon),
        facecolors=_bench_colours(dragon),
        edgecolors=style.EDGE,
        linewidths=0.4,
        zorder=2,
    )
    benches.set_gid("benches")
    ax.add_collection(benches)
    ax.plot(*xy.T, ".", color="k", ms=1.8, zorder=3)
    keys = [k for k in highlight if 0 <= k < dragon.n_handles]
    ax.plot(*xy[keys].T, "o", ms=5, mfc="white", mec="k", mew=1.0, zorder=4)
    for k in keys:
        radial = xy[k] / max(np.linalg.norm(xy[k]), 1e-9)
        ax.annotate(
            handle_name(k, dragon),
            xy[k],
            xytext=tuple(22 * radial),
            fontsize=9.5,
            textcoords="offset points",
            ha="center",
            va="center",
            zorder=5,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "0.6", "alpha": 0.85},
            arrowprops={"arrowstyle": "-", "color": "0.35", "lw": 0.7},
        )
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"t = {motion.t[index]:g} s")
    if legend:
        ax.legend(
            handles=_legend_handles(),
            loc="upper center",
            bbox_to_anchor=(0.5, -0.08),
            ncols=3,
            fontsize=9,
            frameon=False,
        )
    return ax.figure
