r"""The collision model drawn: bench rectangles, their signed clearance, the broad phase.

Draws :mod:`dragon_lib.collision`. Bench ``i`` is the rectangle of its two handle centres
:math:`P_i, P_{i+1}`, reaching the hole offset :math:`a` beyond each along the axis
:math:`u` and half the width :math:`w/2` to each side,

.. math:: P_i + a u \pm \tfrac{w}{2} n, \qquad P_{i+1} - a u \mp \tfrac{w}{2} n,

and two benches that do not share a handle must keep a signed clearance
:math:`c(A, B) \ge 0` (distance apart, or minus the penetration depth). Every rectangle,
clearance and closest point drawn here comes from the model
(:func:`dragon_lib.collision.adjacent_pair`, :func:`~dragon_lib.collision.closing_pair`,
:func:`~dragon_lib.collision.broad_phase_pair`,
:func:`~dragon_lib.collision.closest_points`); these functions only draw.

Panels (each draws on a given Axes and returns it): :func:`draw_adjacent_pair`,
:func:`draw_pair_clearance` and :func:`draw_broad_phase`; :func:`plot_collision_model` is
their layout. Used in chapter "When coiling in must stop" (``book/05_collision.md``).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from ..collision import (
    adjacent_pair,
    broad_phase_pair,
    clearance,
    closest_points,
    closing_pair,
)
from ..dragon import CONTEST_DRAGON, Dragon
from . import style

__all__ = [
    "draw_adjacent_pair",
    "draw_broad_phase",
    "draw_pair_clearance",
    "plot_collision_model",
]


def _board(ax: Axes, corners: np.ndarray, colour: str, **kw) -> None:
    """One bench rectangle, filled ``colour`` and outlined."""
    ax.add_patch(
        Polygon(corners, closed=True, fc=colour, ec=style.EDGE, lw=1.0, **({"alpha": 0.85} | kw))
    )


def _frame(ax: Axes) -> None:
    """Equal aspect, a margin round the drawing, m on x, no top or right spine."""
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.1)
    ax.set_xlabel("m")
    ax.tick_params(labelsize=style.SMALL_PT)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)


def draw_adjacent_pair(ax: Axes, dragon: Dragon = CONTEST_DRAGON) -> Axes:
    """Two adjacent benches stacked around their shared handle (a pair never tested).

    The benches are :func:`dragon_lib.collision.adjacent_pair`'s: the one ahead light gold,
    the one behind gold, the three handles dotted. Returns ``ax``.
    """
    pair = adjacent_pair(dragon)
    d = float(dragon.spacings_m[-1])
    _board(ax, pair.ahead, style.BENCH_AHEAD)
    _board(ax, pair.behind, style.BODY)
    ax.plot(*pair.handles.T, "o", color=style.CURVE, ms=3.5)
    ax.annotate(
        "shared handle: boards stacked,\nthe pair is never tested",
        pair.handles[1],
        (0.35 * d, -0.75),
        fontsize=style.SMALL_PT,
        ha="center",
        va="top",
        arrowprops={"arrowstyle": "->", "color": style.ZERO_LINE, "lw": 0.8},
    )
    ax.set_title("(a) adjacent benches", fontsize=style.TEXT_PT)
    return ax


def draw_pair_clearance(
    ax: Axes, gap_m: float, title: str, dragon: Dragon = CONTEST_DRAGON
) -> Axes:
    """A bench and a bench of the next turn closing on it, their clearance drawn.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    gap_m : float
        How far apart the two benches are, m (negative: how deep they overlap), as in
        :func:`dragon_lib.collision.closing_pair`.
    title : str
        The panel's title, before the clearance ``c`` (cm).
    dragon : Dragon
        Supplies the benches' dimensions.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``: the two benches (blue, and the red one closing corner first), and the
        segment between :func:`dragon_lib.collision.closest_points` labelled with the
        distance apart (green) or the penetration depth (dark red).
    """
    a, b = closing_pair(gap_m, dragon)
    _board(ax, a, style.PAIR[1], alpha=0.55)
    _board(ax, b, style.PAIR[0], alpha=0.55)
    c = float(clearance(a, b))
    p, q = closest_points(a, b)
    colour = style.CLEAR if c > 0 else style.OVERLAP
    arrows = {"arrowstyle": "<->", "color": colour, "lw": 1.3, "shrinkA": 0, "shrinkB": 0}
    ax.annotate("", q, p, arrowprops=arrows)
    what = "distance apart" if c > 0 else "penetration depth"
    ax.annotate(
        f"{what}\n{100 * abs(c):.0f} cm",
        0.5 * (p + q),
        (0.5 * float(dragon.spacings_m[-1]), 0.55),
        fontsize=style.SMALL_PT,
        ha="center",
        color=colour,
        bbox=style.LABEL_BOX,
        arrowprops={"arrowstyle": "-", "color": colour, "lw": 0.7},
    )
    ax.set_title(f"{title}: c = {100 * c:+.0f} cm", fontsize=style.TEXT_PT)
    return ax


def draw_broad_phase(ax: Axes, dragon: Dragon = CONTEST_DRAGON, *, margin_m: float = 0.1) -> Axes:
    """Two benches whose bounding circles are further apart than ``margin_m``: skipped.

    The benches, circles and gap are :func:`dragon_lib.collision.broad_phase_pair`'s; the
    circles dashed, their centres marked, the gap between them labelled. Returns ``ax``.
    """
    pair = broad_phase_pair(dragon, margin_m=margin_m)
    rho = pair.radius_m
    for corners, centre, colour in (
        (pair.a, pair.centre_a, style.PAIR[1]),
        (pair.b, pair.centre_b, style.PAIR[0]),
    ):
        _board(ax, corners, colour, alpha=0.55)
        ax.add_patch(Circle(centre, rho, fc="none", ec=colour, lw=1.0, ls="--"))
        ax.plot(*centre, "+", color=colour)
    ca, cb = pair.centre_a, pair.centre_b
    e = (cb - ca) / np.linalg.norm(cb - ca)
    arrows = {"arrowstyle": "<->", "color": style.CURVE, "lw": 1.0, "shrinkA": 0, "shrinkB": 0}
    ax.annotate("", cb - rho * e, ca + rho * e, arrowprops=arrows)
    ax.annotate(
        f"circles {100 * pair.gap_m:.0f} cm apart\n> margin {100 * margin_m:.0f} cm:\npair skipped",
        ca + rho * e,
        (ca[0] + rho + 0.2, 1.2),  # above the gap, inside the panel (ylim below)
        fontsize=style.SMALL_PT,
        ha="left",
        va="top",
        bbox=style.LABEL_BOX,
        arrowprops={"arrowstyle": "-", "color": style.ZERO_LINE, "lw": 0.7},
    )
    ax.set_title("(d) broad phase: bounding circles", fontsize=style.TEXT_PT)
    return ax


def plot_collision_model(dragon: Dragon = CONTEST_DRAGON, *, margin_m: float = 0.1) -> Figure:
    """The collision model in four panels, drawn to scale with ``dragon``'s benches.

    Parameters
    ----------
    dragon : Dragon
        Supplies the spacing, hole offset and width of a body bench.
    margin_m : float
        Broad-phase margin drawn in the last panel, m.

    Returns
    -------
    matplotlib.figure.Figure
        (a) two adjacent benches stacked around their shared handle (never tested,
        :func:`draw_adjacent_pair`); (b) two non-adjacent benches apart, the clearance
        ``c > 0`` drawn between their closest points; (c) overlapping, ``c < 0``, the
        penetration depth drawn (both :func:`draw_pair_clearance`); (d) the broad phase:
        two bounding circles more than ``margin_m`` apart, so the pair is skipped
        (:func:`draw_broad_phase`). The clearances in the titles come from
        :func:`dragon_lib.collision.clearance`.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    fig, axes = plt.subplots(2, 2, figsize=(style.COLUMN_IN, 4.4), layout="constrained")
    axes = axes.ravel()
    draw_adjacent_pair(axes[0], dragon)
    draw_pair_clearance(axes[1], 0.12, "(b) apart", dragon)
    draw_pair_clearance(axes[2], -0.06, "(c) overlapping", dragon)
    draw_broad_phase(axes[3], dragon, margin_m=margin_m)
    for ax in axes:
        _frame(ax)
    for ax in axes[:3]:
        ax.set_ylim(-1.35, 0.95)
        ax.set_xlim(-2.0, 2.3)
    axes[3].set_ylim(-2.1, 1.3)
    fig.suptitle(
        "Benches as rectangles: what the signed clearance c measures", fontsize=style.TITLE_PT
    )
    return fig
