r"""Figures and an animation of question 2: when coiling in must stop.

The collision model is the one of ``dragon_lib.collision``: bench ``i`` is the rectangle
of its two handle centres :math:`P_i, P_{i+1}`, reaching the hole offset :math:`a`
(27.5 cm) beyond each along the axis :math:`u` and half the width :math:`w/2` (15 cm) to
each side,

.. math:: P_i + a u \pm \tfrac{w}{2} n, \qquad P_{i+1} - a u \mp \tfrac{w}{2} n,

and two benches that do not share a handle must keep a signed clearance
:math:`c(A, B) \ge 0` (distance apart, or minus the penetration depth). The first
contact is the first root of :math:`g(t) = \min_{|i-j| \ge 2} c(B_i(t), B_j(t))`
(``dragon_lib.stopping``).

Every function returns a matplotlib object and never shows or saves it. Used in chapter
"When coiling in must stop" (``book/05_collision.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from ..coiling import Motion, centre_time, coil_in
from ..collision import (
    CORNERS,
    EDGES,
    bench_boxes,
    bench_outlines,
    clearance,
    contact_features,
    min_separation,
    outlines,
)
from ..contest import HEAD_SPEED_M_S, START_TURN, TURN_RADIUS_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..stopping import CollisionStop, collision_stop, separation_curve
from . import style
from .animation import CoilInAnimation, closed_animation

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = [
    "closest_points",
    "stops_by_pitch",
    "plot_collision_model",
    "plot_separation_curve",
    "plot_contact",
    "plot_stop_vs_pitch",
    "animate_final_approach",
]


# --- geometry helpers -----------------------------------------------------------------------


def _foot(p: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> np.ndarray:
    """The point of segment ``s0 s1`` nearest to ``p`` (all (2,), m)."""
    d = s1 - s0
    t = float(np.clip(np.dot(p - s0, d) / np.dot(d, d), 0.0, 1.0))
    return s0 + t * d


def closest_points(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where two rectangles come closest, or where one penetrates the other.

    Parameters
    ----------
    a, b : numpy.ndarray, shape (4, 2)
        Corners of two rectangles, m (as from :func:`dragon_lib.collision.bench_outlines`).

    Returns
    -------
    p, q : numpy.ndarray, shape (2,)
        Apart: the closest points, ``p`` on ``a`` and ``q`` on ``b``, with
        ``|p - q|`` equal to :func:`dragon_lib.collision.clearance`. Overlapping: the
        corner that penetrates deepest (by :func:`dragon_lib.collision.contact_features`)
        and its foot on the edge it crosses, for a drawing of the penetration depth;
        ``p`` always lies on (or in) ``a``.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    if float(clearance(a, b)) > 0:
        best = (math.inf, None, None)
        for p_poly, q_poly, swap in ((a, b, False), (b, a, True)):
            for corner in p_poly:
                for k in range(4):
                    foot = _foot(corner, q_poly[k], q_poly[(k + 1) % 4])
                    d = float(np.linalg.norm(corner - foot))
                    if d < best[0]:
                        best = (d, foot, corner) if swap else (d, corner, foot)
        return best[1], best[2]
    contact = contact_features(a, b, 0, 1)
    corner_poly, edge_poly = (a, b) if contact.corner_bench == 0 else (b, a)
    corner = corner_poly[CORNERS.index(contact.corner)]
    k = EDGES.index(contact.edge)
    foot = _foot(corner, edge_poly[k], edge_poly[(k + 1) % 4])
    return (corner, foot) if contact.corner_bench == 0 else (foot, corner)


def stops_by_pitch(
    pitches: Sequence[float],
    *,
    dragon: Dragon = CONTEST_DRAGON,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    scan_step_s: float = 0.25,
) -> list[CollisionStop | None]:
    """:func:`dragon_lib.stopping.collision_stop` for each pitch, ``None`` if no start.

    Parameters
    ----------
    pitches : sequence of float
        Spiral pitches, m.
    dragon, head_speed, start_turn
        As in :func:`dragon_lib.stopping.collision_stop`.
    scan_step_s : float
        Step of the coarse scan, s. A contact that begins and ends within one step can
        be missed: at some pitches between 0.40 and 0.65 m a first contact lasts under
        a second (0.425 m: about 0.4 s), so 1 s and 2 s steps report a later one. With
        0.25 s, the stops of 0.40 to 0.75 m agree with those of a 0.1 s scan.

    Returns
    -------
    list of CollisionStop or None
        ``None`` where benches already overlap at 0 s (the dragon cannot even be laid
        out on that spiral from the ``start_turn``-th turn outwards); otherwise the
        stop, whose ``.collides`` is False when the head reaches the centre with no
        contact.
    """
    out: list[CollisionStop | None] = []
    for pitch in pitches:
        p = float(pitch)
        g0, _, _ = separation_curve(
            [0.0], p, dragon=dragon, head_speed=head_speed, start_turn=start_turn
        )
        out.append(
            None
            if g0[0] <= 0
            else collision_stop(
                p,
                dragon=dragon,
                head_speed=head_speed,
                start_turn=start_turn,
                scan_step_s=scan_step_s,
            )
        )
    return out


# --- the model ------------------------------------------------------------------------------


def _bench(front, rear, dragon: Dragon) -> np.ndarray:
    return outlines(
        np.asarray(front, float), np.asarray(rear, float), dragon.hole_offset_m, dragon.width_m
    )


def _along(start, angle_deg: float, length: float) -> np.ndarray:
    """The point ``length`` m from ``start`` in direction ``angle_deg``."""
    a = math.radians(angle_deg)
    return np.asarray(start, float) + length * np.array([math.cos(a), math.sin(a)])


def _draw(ax: Axes, corners: np.ndarray, colour: str, **kw) -> None:
    ax.add_patch(
        Polygon(corners, closed=True, fc=colour, ec=style.EDGE, lw=1.0, **({"alpha": 0.85} | kw))
    )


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
        (a) two adjacent benches stacked around their shared handle (never tested);
        (b) two non-adjacent benches apart, the clearance ``c > 0`` drawn between their
        closest points; (c) overlapping, ``c < 0``, the penetration depth drawn; (d) the
        broad phase: two bounding circles more than ``margin_m`` apart, so the pair is
        skipped. The clearances in the titles come from
        :func:`dragon_lib.collision.clearance`.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    d = float(dragon.spacings_m[-1])
    a_off, half_w = dragon.hole_offset_m, 0.5 * dragon.width_m
    fig, axes = plt.subplots(2, 2, figsize=(10, 5.8), layout="constrained")
    axes = axes.ravel()

    # (a) adjacent: stacked around the shared handle
    ax = axes[0]
    shared = np.zeros(2)
    ahead, behind = _along(shared, 0, d), _along(shared, 200, d)
    _draw(ax, _bench(ahead, shared, dragon), style.BODY)
    _draw(ax, _bench(shared, behind, dragon), "#f3d88a")
    ax.plot(*np.stack([ahead, shared, behind]).T, "o", color="k", ms=3.5)
    ax.annotate(
        "shared handle: boards stacked,\nthe pair is never tested",
        shared,
        (0.35 * d, -0.75),
        fontsize=8.5,
        ha="center",
        va="top",
        arrowprops={"arrowstyle": "->", "color": "0.3", "lw": 0.8},
    )
    ax.set_title("(a) adjacent benches", fontsize=10)

    # (b), (c): a bench of the next turn (red) closing corner first on a bench's right side
    def pair(gap_m: float) -> tuple[np.ndarray, np.ndarray]:
        a = _bench(_along((0, 0), 0, d), (0, 0), dragon)  # right side: y = -w/2
        u = _along((0, 0), 14.0, 1.0)
        n = np.array([-u[1], u[0]])
        corner = np.array([0.55 * d, -half_w - gap_m])  # b's front-left corner
        front = corner - a_off * u - half_w * n
        return a, _bench(front, front - d * u, dragon)

    box = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.9}
    for ax, gap, title, colour in (
        (axes[1], 0.12, "(b) apart", "#1a7f37"),
        (axes[2], -0.06, "(c) overlapping", "#b3261e"),
    ):
        a, b = pair(gap)
        _draw(ax, a, style.PAIR[1], alpha=0.55)
        _draw(ax, b, style.PAIR[0], alpha=0.55)
        c = float(clearance(a, b))
        p, q = closest_points(a, b)
        ax.annotate(
            "",
            q,
            p,
            arrowprops={
                "arrowstyle": "<->",
                "color": colour,
                "lw": 1.3,
                "shrinkA": 0,
                "shrinkB": 0,
            },
        )
        what = "distance apart" if c > 0 else "penetration depth"
        ax.annotate(
            f"{what}\n{100 * abs(c):.0f} cm",
            0.5 * (p + q),
            (0.5 * d, 0.55),
            fontsize=8.5,
            ha="center",
            color=colour,
            bbox=box,
            arrowprops={"arrowstyle": "-", "color": colour, "lw": 0.7},
        )
        ax.set_title(f"{title}: c = {100 * c:+.0f} cm", fontsize=10)

    # (d) the broad phase: bounding circles
    ax = axes[3]
    rho = math.hypot(0.5 * d + a_off, half_w)
    a = _bench(_along((0, 0), 0, d), (0, 0), dragon)
    ca = a.mean(axis=0)
    cb = ca + (2 * rho + 4 * margin_m) * np.array([math.cos(-0.2), math.sin(-0.2)])
    b = _bench(_along(cb, 20, 0.5 * d), _along(cb, 200, 0.5 * d), dragon)
    for corners, colour in ((a, style.PAIR[1]), (b, style.PAIR[0])):
        _draw(ax, corners, colour, alpha=0.55)
        centre = corners.mean(axis=0)
        ax.add_patch(Circle(centre, rho, fc="none", ec=colour, lw=1.0, ls="--"))
        ax.plot(*centre, "+", color=colour)
    e = (cb - ca) / np.linalg.norm(cb - ca)
    gap = float(np.linalg.norm(cb - ca)) - 2 * rho
    ax.annotate(
        "",
        cb - rho * e,
        ca + rho * e,
        arrowprops={"arrowstyle": "<->", "color": "k", "lw": 1.0, "shrinkA": 0, "shrinkB": 0},
    )
    ax.annotate(
        f"circles {100 * gap:.0f} cm apart\n> margin {100 * margin_m:.0f} cm:\npair skipped",
        ca + rho * e,
        (ca[0] + 0.3 * rho, ca[1] - 1.35),
        fontsize=8.5,
        ha="left",
        va="top",
        bbox=box,
        arrowprops={"arrowstyle": "-", "color": "0.3", "lw": 0.7},
    )
    ax.set_title("(d) broad phase: bounding circles", fontsize=10)

    for ax in axes:
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.margins(0.1)
        ax.set_xlabel("m")
        ax.tick_params(labelsize=8)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
    for ax in axes[:3]:
        ax.set_ylim(-1.35, 0.95)
        ax.set_xlim(-2.0, 2.3)
    axes[3].set_ylim(-2.1, 1.3)
    fig.suptitle("Benches as rectangles: what the signed clearance c measures", fontsize=12)
    return fig


# --- the smallest clearance against time -----------------------------------------------------


def plot_separation_curve(
    times_s: np.ndarray,
    g_m: np.ndarray,
    stop: CollisionStop,
    *,
    zoom_times_s: np.ndarray | None = None,
    zoom_g_m: np.ndarray | None = None,
) -> Figure:
    """The smallest separation over all non-adjacent pairs against time, contact marked.

    Parameters
    ----------
    times_s, g_m : numpy.ndarray, shape (n,)
        Moments, s, and the smallest separation then, m
        (:func:`dragon_lib.stopping.separation_curve`).
    stop : CollisionStop
        The first contact (:func:`dragon_lib.stopping.collision_stop`); ``stop.t`` is
        marked.
    zoom_times_s, zoom_g_m : numpy.ndarray, optional
        A finer curve near the contact for a second panel (default: the points of
        ``times_s`` within 10 s of ``stop.t``).

    Returns
    -------
    matplotlib.figure.Figure
        Left: the whole curve, cm, with the region after the contact shaded; right: the
        zoom around ``stop.t``, the root marked.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    times_s, g_m = np.asarray(times_s, float), np.asarray(g_m, float)
    if zoom_times_s is None:
        near = np.abs(times_s - stop.t) <= 10
        zoom_times_s, zoom_g_m = times_s[near], g_m[near]
    fig, (ax, zoom) = plt.subplots(
        1, 2, figsize=(11, 4.0), width_ratios=(1.6, 1), layout="constrained"
    )
    for a, t, g in ((ax, times_s, g_m), (zoom, np.asarray(zoom_times_s), np.asarray(zoom_g_m))):
        a.plot(t, 100 * g, color="#2e6fb7", lw=1.3, label="smallest separation $g(t)$")
        a.axhline(0, color="0.3", lw=0.8)
        a.axvspan(stop.t, t.max(), color="#b3261e", alpha=0.12, lw=0, label="benches overlap")
        a.axvline(stop.t, color="#b3261e", lw=1.0, ls="--")
        a.plot(stop.t, 0, "o", color="#b3261e", ms=6, zorder=5, label="first contact")
        a.set_xlabel("t (s)")
        a.set_xlim(t.min(), t.max())
        a.grid(alpha=0.3)
    ax.set_ylabel("separation (cm)")
    ax.set_title("Smallest separation of any two non-adjacent benches")
    ax.legend(loc="lower left", fontsize=9)
    zoom.set_title("Near the contact", fontsize=10)
    zoom.annotate(
        f"t* = {stop.t:.6f} s",
        (stop.t, 0),
        (-12, 30),
        textcoords="offset points",
        ha="right",
        fontsize=9,
        arrowprops={"arrowstyle": "->", "color": "0.3", "lw": 0.8},
    )
    return fig


# --- the contact, zoomed -------------------------------------------------------------------


def _bench_label(dragon: Dragon, k: int) -> str:
    return dragon.bench_name(k).replace("body bench", "body")


def _pair_window(xy: np.ndarray, pair: tuple[int, int], n_benches: int) -> tuple[np.ndarray, float]:
    """Centre and half-side, m, of a square holding the pair's benches and their neighbours."""
    handles = sorted(
        {h for k in pair for b in (k - 1, k, k + 1) if 0 <= b < n_benches for h in (b, b + 1)}
    )
    lo, hi = xy[handles].min(axis=0), xy[handles].max(axis=0)
    return 0.5 * (lo + hi), 0.5 * float((hi - lo).max()) + 0.45


def plot_contact(
    motion: Motion,
    index: int = 0,
    *,
    pair: tuple[int, int] = (0, 8),
    contact_point: np.ndarray | None = None,
    half_width_m: float | None = None,
    centre: np.ndarray | None = None,
    ax: Axes | None = None,
) -> Figure:
    """The two benches of ``pair`` and their neighbours at one moment, zoomed in.

    Parameters
    ----------
    motion : Motion
        A coil-in result (e.g. ``CollisionStop.motion``).
    index : int
        Which moment: ``motion.t[index]`` s.
    pair : (int, int)
        The two benches to show (bench 0 is the head bench, bench ``k`` body bench ``k``).
    contact_point : numpy.ndarray, shape (2,), optional
        A contact corner to mark with a star, m (``CollisionStop.contact_point``).
    half_width_m : float, optional
        Half the side of the square window, m (default: just enough for the pair and
        their neighbours).
    centre : numpy.ndarray, shape (2,), optional
        Centre of the window, m (default: the centre of the pair and their neighbours).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new 6.4 x 6.8 inch figure if omitted.

    Returns
    -------
    matplotlib.figure.Figure
        Every bench (the pair red and blue, their neighbours light, the rest faint),
        the handles, and the pair's clearance drawn between their closest points (red:
        the penetration, when they overlap); the title gives the time and the
        clearance, mm.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``), statically
    and behind its time slider (``dragon_lib.collision_widgets``).
    """
    dragon = motion.dragon
    xy = motion.xy[index]
    corners = bench_outlines(xy, dragon)
    i, j = pair
    c = float(clearance(corners[i], corners[j]))
    p, q = closest_points(corners[i], corners[j])
    auto_centre, auto_half = _pair_window(xy, pair, dragon.n_benches)
    centre = auto_centre if centre is None else np.asarray(centre, float)
    half = auto_half if half_width_m is None else float(half_width_m)
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 6.8), layout="constrained")
    colours = [style.FAINT] * dragon.n_benches
    labelled = []
    for k in pair:
        for nb in (k - 1, k + 1):
            if 0 <= nb < dragon.n_benches and nb not in pair:
                colours[nb] = style.NEIGHBOUR
                labelled.append((nb, "0.2"))
    for k, strong in zip(pair, style.PAIR, strict=True):
        colours[k] = strong
        labelled.append((k, strong))
    spiral = motion.spiral.position(np.linspace(0, float(motion.theta[index].max()), 3000))
    ax.plot(*spiral.T, color=style.PATH, lw=0.6, zorder=0)
    ax.add_collection(
        PolyCollection(corners, facecolors=colours, edgecolors=style.EDGE, linewidths=0.6, zorder=2)
    )
    ax.plot(*xy.T, "o", color="k", ms=2.5, zorder=3)
    box = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85}
    for k, colour in labelled:
        mid = 0.5 * (xy[k] + xy[k + 1])
        if np.all(np.abs(mid - centre) < 0.92 * half):
            ax.text(
                *mid,
                _bench_label(dragon, k),
                fontsize=8.5,
                ha="center",
                va="center",
                color=colour,
                bbox=box,
                zorder=6,
            )
    if abs(c) < 1e-9:
        note = "touching"
    elif c > 0:
        note = f"clearance {1e3 * c:.1f} mm"
    else:
        note = f"overlapping by {1e3 * -c:.1f} mm"
    ax.plot(*np.stack([p, q]).T, "-", color=style.INK if c > 0 else "#b3261e", lw=1.6, zorder=5)
    if contact_point is not None:
        ax.plot(*contact_point, marker="*", ms=15, mfc="white", mec=style.INK, mew=1.3, zorder=7)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    names = f"{dragon.bench_name(i)} and {dragon.bench_name(j)}"
    ax.set_title(f"t = {motion.t[index]:.6f} s: {names}, {note}", fontsize=10)
    handles = [
        Patch(fc=style.PAIR[0], ec=style.EDGE, label=_bench_label(dragon, i)),
        Patch(fc=style.PAIR[1], ec=style.EDGE, label=_bench_label(dragon, j)),
        Patch(fc=style.NEIGHBOUR, ec=style.EDGE, label="their neighbours"),
        Line2D([], [], color=style.INK, label="closest approach"),
    ]
    if contact_point is not None:
        handles.append(
            Line2D([], [], ls="", marker="*", ms=12, mfc="white", mec="k", label="contact corner")
        )
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.09),
        ncols=3,
        fontsize=9,
        frameon=False,
    )
    return ax.figure


# --- how the answer moves with the pitch ---------------------------------------------------


def plot_stop_vs_pitch(
    pitches: Sequence[float],
    stops: Sequence[CollisionStop | None],
    *,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    contest_pitch: float = 0.55,
    u_turn_radius_m: float = TURN_RADIUS_M,
) -> Figure:
    """When coiling in must stop, and where the head is then, against the pitch.

    Parameters
    ----------
    pitches : sequence of float
        Spiral pitches, m.
    stops : sequence of CollisionStop or None
        One per pitch (:func:`stops_by_pitch`): ``None`` where benches overlap from the
        start, ``.collides`` False where the head reaches the centre with no contact.
    head_speed, start_turn
        As passed to :func:`dragon_lib.stopping.collision_stop`; used for the
        reference line "head reaches the centre".
    contest_pitch : float
        Pitch marked by a vertical line, m.
    u_turn_radius_m : float
        Radius of the U-turn space, drawn in the right panel, m.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the stop time, s (filled dots: a contact; hollow squares: no contact, at
        the moment the head reaches the centre; crosses at 0 s: benches overlap from
        the start), with the time the head would reach the centre dashed. Right: the
        head's distance from the centre at the stop, m.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    pitches = np.asarray(pitches, float)
    kinds = np.array(
        ["start" if s is None else ("contact" if s.collides else "free") for s in stops]
    )
    t = np.array([0.0 if s is None else s.t for s in stops])
    r = np.array([np.nan if s is None else float(np.hypot(*s.xy[0])) for s in stops])
    fig, (ax, ax_r) = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    fine = np.linspace(pitches.min(), pitches.max(), 200)
    ax.plot(
        fine,
        [centre_time(p, head_speed, start_turn) for p in fine],
        "--",
        color="0.6",
        lw=1.0,
        label="head would reach the centre",
    )
    styles = {
        "contact": {"marker": "o", "color": "#b3261e", "ls": "", "label": "benches touch"},
        "free": {
            "marker": "s",
            "mfc": "white",
            "mec": "#1a7f37",
            "ls": "",
            "mew": 1.4,
            "label": "no contact: head reaches the centre",
        },
        "start": {
            "marker": "x",
            "color": "k",
            "ls": "",
            "ms": 8,
            "mew": 1.5,
            "label": "benches overlap already at 0 s",
        },
    }
    for kind, kind_style in styles.items():
        sel = kinds == kind
        if sel.any():
            ax.plot(pitches[sel], t[sel], **kind_style)
            if kind != "start":
                ax_r.plot(pitches[sel], r[sel], **kind_style)
    for a in (ax, ax_r):
        a.axvline(contest_pitch, color="0.4", lw=0.8, ls=":")
        a.set_xlabel("pitch (m)")
        a.grid(alpha=0.3)
    ax.text(
        contest_pitch,
        0.02,
        " contest",
        transform=ax.get_xaxis_transform(),
        fontsize=8.5,
        color="0.3",
    )
    ax_r.axhline(
        u_turn_radius_m,
        color="#7a4eb0",
        lw=1.0,
        ls="-.",
        label=f"U-turn space, r = {u_turn_radius_m:g} m",
    )
    ax.set_ylabel("stop time (s)")
    ax.set_title("When coiling in must stop")
    ax_r.set_ylabel("head's distance from the centre at the stop (m)")
    ax_r.set_title("Where the head is then")
    ax.legend(fontsize=8.5, loc="upper left")
    ax_r.legend(fontsize=8.5, loc="upper right")
    return fig


# --- the final approach, animated -----------------------------------------------------------


def animate_final_approach(
    stop: CollisionStop,
    *,
    duration_s: float = 40.0,
    frames: int = 45,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    dpi: int = 72,
    figsize_in: float = 5.5,
    interval_ms: int = 120,
    frame_format: str = "jpeg",
) -> CoilInAnimation:
    """The last ``duration_s`` seconds before the contact, zoomed on the spiral's centre.

    Parameters
    ----------
    stop : CollisionStop
        The contact (``.collides`` True); its pitch and dragon are those of
        ``stop.motion``.
    duration_s : float
        How long before ``stop.t`` the animation starts, s.
    frames : int
        Number of frames, evenly spaced in time; the last one is ``stop.t`` itself.
    head_speed, start_turn
        As passed to :func:`dragon_lib.stopping.collision_stop`.
    dpi, figsize_in, interval_ms, frame_format
        As in :func:`dragon_lib.plotting.animate_coil_in` (JPEG frames keep a page
        small: 50 frames of 396 x 396 px make about 1.5 MB of jshtml).

    Returns
    -------
    CoilInAnimation
        A ``FuncAnimation``; ``.to_jshtml()`` gives a self-contained player. Each frame
        draws every bench (the pair that will touch in red and blue), the head's trail
        over the last 8 s, and in the title the time, the smallest separation of any
        two non-adjacent benches (mm) and the pair attaining it; the last frame marks
        the contact corner. The figure is closed.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    if not stop.collides:
        raise ValueError("stop.collides is False; valid: a CollisionStop with a contact")
    motion = coil_in(
        np.linspace(stop.t - duration_s, stop.t, int(frames)),
        stop.motion.spiral.pitch_m,
        dragon=stop.motion.dragon,
        head_speed=head_speed,
        start_turn=start_turn,
    )
    dragon = motion.dragon
    corners = bench_outlines(motion.xy, dragon)
    i, j = stop.benches
    gap, gi, gj = min_separation(bench_boxes(motion.xy, dragon), 0.3)
    trail_s = 8.0  # the head's trail: the last 8 s of its path
    colours = [style.FAINT] * dragon.n_benches
    colours[0] = style.HEAD
    colours[i], colours[j] = style.PAIR
    extent = float(np.abs(motion.xy[:, : j + 2]).max()) + 0.8
    fig, ax = plt.subplots(figsize=(figsize_in, figsize_in), dpi=dpi, layout="constrained")
    spiral = motion.spiral.position(np.linspace(0, float(motion.theta.max()), 3000))
    ax.plot(*spiral.T, color=style.PATH, lw=0.5, zorder=0)
    benches = PolyCollection(
        corners[0], facecolors=colours, edgecolors=style.EDGE, linewidths=0.4, zorder=2
    )
    ax.add_collection(benches)
    (trail,) = ax.plot([], [], color=style.HEAD, lw=1.0, alpha=0.8, zorder=3)
    (mark,) = ax.plot([], [], marker="*", ms=13, mfc="white", mec="k", ls="", zorder=5)
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = ax.set_title("", fontsize=10)
    names = f"{_bench_label(dragon, i)}–{_bench_label(dragon, j)}"

    def _pair_name(a: int, b: int) -> str:
        return "none near" if a < 0 else f"{_bench_label(dragon, a)}–{_bench_label(dragon, b)}"

    def draw(k: int):
        benches.set_verts(corners[k])
        earlier = max(0, int(np.searchsorted(motion.t, motion.t[k] - trail_s)))
        covered = np.linspace(motion.theta[earlier, 0], motion.theta[k, 0], 200)
        trail.set_data(*motion.spiral.position(covered).T)
        last = k == len(motion.t) - 1
        mark.set_data(*([[stop.contact_point[0]], [stop.contact_point[1]]] if last else [[], []]))
        if last:
            status = f"{names}: contact"
        else:
            status = f"smallest separation {1e3 * gap[k]:.0f} mm ({_pair_name(gi[k], gj[k])})"
        title.set_text(f"t = {motion.t[k]:.2f} s   {status}")
        return benches, trail, mark, title

    draw(0)
    return closed_animation(fig, draw, range(len(motion.t)), interval_ms, frame_format)


def pair_clearance_text(xy: np.ndarray, stop: CollisionStop, t_s: float) -> str:
    """One line: the clearance of ``stop.benches`` for handle positions ``xy`` at ``t_s``.

    Parameters
    ----------
    xy : numpy.ndarray, shape (n_handles, 2)
        Handle positions, m.
    stop : CollisionStop
        Supplies the pair and the dragon.
    t_s : float
        The moment, s (printed, with its offset from ``stop.t``).
    """
    i, j = stop.benches
    corners = bench_outlines(xy, stop.motion.dragon)
    c = float(clearance(corners[i], corners[j]))
    name = stop.motion.dragon.bench_name
    state = "apart" if c > 1e-9 else ("touching" if c > -1e-9 else "OVERLAPPING")
    return (
        f"t = {t_s:.6f} s (t - t* = {t_s - stop.t:+.3f} s): clearance of {name(i)} and "
        f"{name(j)} = {c:+.6f} m ({state})"
    )


def contact_explorer(
    stop: CollisionStop,
    *,
    before_s: float = 20.0,
    after_s: float = 1.0,
    step_s: float = 0.1,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
) -> ipywidgets.interactive:
    """A slider over ``[stop.t - before_s, stop.t + after_s]`` that redraws the contact view.

    Parameters
    ----------
    stop : CollisionStop
        The first contact (``.collides`` True), e.g. ``collision_stop()``.
    before_s, after_s : float
        How far the slider reaches before and after the contact, s.
    step_s : float
        Slider step, s; ``t - t* = 0`` is one of its values.
    head_speed, start_turn
        As passed to :func:`dragon_lib.stopping.collision_stop` (pitch and dragon are
        taken from ``stop.motion``).

    Returns
    -------
    ipywidgets.interactive
        A FloatSlider "t - t* (s)" (``.kwargs_widgets[0]``, starting at 0), then
        :func:`dragon_lib.collision_plots.plot_contact` at that moment (the window
        following the pair) and :func:`pair_clearance_text`. The moments are
        computed once, at construction; the redraw runs once at construction.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``), after the
    static figure of the same function.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    if not stop.collides:
        raise ValueError("stop.collides is False; valid: a CollisionStop with a contact")
    n_before, n_after = round(before_s / step_s), round(after_s / step_s)
    offsets = step_s * np.arange(-n_before, n_after + 1)
    offsets[n_before] = 0.0
    motion = coil_in(
        stop.t + offsets,
        stop.motion.spiral.pitch_m,
        dragon=stop.motion.dragon,
        head_speed=head_speed,
        start_turn=start_turn,
    )
    slider = widgets.FloatSlider(
        value=0.0,
        min=float(offsets[0]),
        max=float(offsets[-1]),
        step=float(step_s),
        description="t − t* (s)",
        readout_format=".1f",
        continuous_update=False,
        style={"description_width": "initial"},
        layout=widgets.Layout(width="560px"),
    )

    def show(offset: float) -> None:
        k = int(np.argmin(np.abs(offsets - offset)))
        touching = k == n_before
        fig = plot_contact(
            motion,
            k,
            pair=stop.benches,
            contact_point=stop.contact_point if touching else None,
        )
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area
        print(pair_clearance_text(motion.xy[k], stop, float(motion.t[k])))

    return widgets.interactive(show, offset=slider)
