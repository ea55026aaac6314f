"""The seed paper's printed positions drawn beside the computed dragon.

The points come from :func:`dragon_lib.review.paper_points` (printed, the reading that fits
them, and computed). Panels: :func:`draw_start_circle` and :func:`draw_paper_points`, over
the dragon of :func:`dragon_lib.viz.dragon.draw_dragon`.

Used in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..review import PaperPoints, paper_points
from . import style
from .dragon import draw_dragon
from .labels import annotate_clear

__all__ = ["draw_paper_points", "draw_start_circle", "plot_paper_positions"]


def draw_start_circle(ax: Axes, radius_m: float) -> Axes:
    """The circle of radius ``radius_m`` (m) on which the head starts, dashed. Returns ``ax``."""
    circle = np.linspace(0, 2 * np.pi, 400)
    ax.plot(
        radius_m * np.cos(circle),
        radius_m * np.sin(circle),
        "--",
        color=style.START_CIRCLE,
        lw=1.6,
        zorder=6,
        label=f"start circle, r = {radius_m:.1f} m",
    )
    return ax


def draw_paper_points(ax: Axes, points: PaperPoints) -> Axes:
    """The computed, printed and reconstructed points of ``points``, the first two named.

    Computed: open circles (``style.COMPUTED``); printed: crosses (``style.PRINTED``);
    the reconstructed reading: plus signs (``style.RECONSTRUCTED``). Returns ``ax``.
    """
    on_top = {"zorder": 7}
    ax.plot(
        *points.computed.T,
        "o",
        ms=9,
        mfc="none",
        mec=style.COMPUTED,
        mew=2,
        label="computed",
        **on_top,
    )
    ax.plot(
        *points.printed.T, "X", ms=10, color=style.PRINTED, label="printed in the paper", **on_top
    )
    ax.plot(
        *points.reconstructed.T,
        "+",
        ms=12,
        color=style.RECONSTRUCTED,
        mew=1.5,
        label="reconstructed reading",
        **on_top,
    )
    names = [*points.names, *points.names]
    anchors = np.concatenate([points.printed, points.computed])
    colours = [style.PRINTED] * len(points.names) + [style.COMPUTED] * len(points.names)
    up, down = np.array([0.45, 0.89]), np.array([0.45, -0.89])  # printed above, computed below
    directions = np.array([up] * len(points.names) + [down] * len(points.names))
    annotate_clear(
        ax,
        anchors,
        names,
        directions,
        colours,
        fontsize=style.LABEL_PT,
        distances_pt=(14.0, 24.0, 36.0),
        zorder=8,
        leader_lw=0.6,
    )
    return ax


def plot_paper_positions(t_s: float = 300.0, *, ax: Axes | None = None) -> Figure:
    """The paper's printed handles at ``t_s`` beside the computed dragon and the reading.

    Parameters
    ----------
    t_s : float
        One of the moments the paper prints, s (0, 120, 240 or 300).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new 7 x 7 inch figure if omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The computed dragon drawn whole; the printed points (head, bodies 101 and 201,
        tail) marked, with the reconstructed reading's points and the circle of radius
        8.8 m on which the head starts.

    Notes
    -----
    Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    points = paper_points(t_s)
    ax = style.axes(ax, (style.PLAN_IN, style.PLAN_IN))
    draw_dragon(ax, points.motion, 0, highlight=(), legend=False)
    draw_start_circle(ax, points.start_radius_m)
    extent = 1.1 * max(np.abs(points.printed).max(), np.abs(points.motion.xy).max())
    ax.set_xlim(-extent, extent)  # first: the labels are placed inside
    ax.set_ylim(-extent, extent)
    draw_paper_points(ax, points)
    ax.set_title(f"The paper's printed positions at {t_s:g} s beside the computed dragon")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.08), ncols=2, frameon=False)
    return ax.figure
