r"""Figures, an animation and a widget of question 2: when coiling in must stop.

Draws :mod:`dragon_lib.stopping`. The first contact is the first root of
:math:`g(t) = \min_{|i-j| \ge 2} c(B_i(t), B_j(t))`, the smallest signed clearance
(:mod:`dragon_lib.collision`) of any two benches that do not share a handle. Every number
drawn here comes from the model: :func:`dragon_lib.stopping.collision_stop` and
:func:`~dragon_lib.stopping.separation_curve` (the curve and its root),
:func:`~dragon_lib.stopping.stops_by_pitch` and :func:`~dragon_lib.stopping.stop_summary`
(the stop against the pitch), :func:`~dragon_lib.stopping.motion_near` (the moments around
a contact), :func:`dragon_lib.collision.clearance` and
:func:`~dragon_lib.collision.closest_points` (a pair's clearance). The picture of the
collision model itself is ``dragon_lib.viz.collision``.

Panels (each draws on a given Axes and returns it): :func:`draw_separation_curve`,
:func:`draw_contact`, :func:`draw_stop_times` and :func:`draw_stop_radii`. Every function
returns a matplotlib object (or a widget) and never shows or saves it. Used in chapter
"When coiling in must stop" (``book/05_collision.md``); :func:`plot_contact` also by
``viz.pitch`` and ``viz.uturn``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..coiling import Motion, centre_time
from ..collision import bench_boxes, bench_outlines, clearance, closest_points, min_separation
from ..contest import HEAD_SPEED_M_S, PITCH_M, START_TURN, TURN_RADIUS_M
from ..dragon import Dragon
from ..stopping import (
    CollisionStop,
    check_contact,
    contact_offsets,
    motion_near,
    pair_clearance_text,  # a model function, importable from here for the widget's callers
    stop_summary,
)
from . import style
from .animation import CoilInAnimation, closed_animation
from .labels import annotate_clear
from .widgets import Explorer, explorer, grid

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "animate_final_approach",
    "contact_explorer",
    "draw_contact",
    "draw_separation_curve",
    "draw_stop_radii",
    "draw_stop_times",
    "plot_contact",
    "plot_separation_curve",
    "plot_stop_vs_pitch",
]


def _bench_label(dragon: Dragon, k: int) -> str:
    return dragon.bench_name(k).replace("body bench", "body")


# --- the smallest clearance against time -----------------------------------------------------


def draw_separation_curve(
    ax: Axes, times_s: np.ndarray, g_m: np.ndarray, stop: CollisionStop
) -> Axes:
    """The smallest separation ``g_m`` (plotted in cm) against ``times_s``, contact marked.

    The curve blue, zero grey, the moments after ``stop.t`` shaded (benches overlap) and
    the root ``stop.t`` dashed with a red dot; ``x`` spans ``times_s``. Returns ``ax``.
    """
    t, g = np.asarray(times_s, float), np.asarray(g_m, float)
    ax.plot(t, 100 * g, color=style.CLEARANCE, lw=1.3, label="smallest separation $g(t)$")
    ax.axhline(0, color=style.ZERO_LINE, lw=0.8)
    ax.axvspan(stop.t, t.max(), color=style.OVERLAP, alpha=0.12, lw=0, label="benches overlap")
    ax.axvline(stop.t, color=style.OVERLAP, lw=1.0, ls="--")
    ax.plot(stop.t, 0, "o", color=style.OVERLAP, ms=6, zorder=5, label="first contact")
    ax.set_xlabel("t (s)")
    ax.set_xlim(t.min(), t.max())
    ax.grid(alpha=0.3)
    return ax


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
        Top: the whole curve, cm, with the region after the contact shaded; bottom: the
        zoom around ``stop.t``, the root marked (both :func:`draw_separation_curve`).

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    times_s, g_m = np.asarray(times_s, float), np.asarray(g_m, float)
    if zoom_times_s is None:
        near = np.abs(times_s - stop.t) <= 10
        zoom_times_s, zoom_g_m = times_s[near], g_m[near]
    fig, (ax, zoom) = plt.subplots(
        2, 1, figsize=(style.COLUMN_IN, 6.4), height_ratios=(1.2, 1), layout="constrained"
    )
    draw_separation_curve(ax, times_s, g_m, stop)
    draw_separation_curve(zoom, zoom_times_s, zoom_g_m, stop)
    ax.set_ylabel("separation (cm)")
    ax.set_title("Smallest separation of any two non-adjacent benches")
    ax.legend(loc="lower left", fontsize=style.LABEL_PT)
    zoom.set_title("Near the contact", fontsize=style.TEXT_PT)
    zoom.annotate(
        f"t* = {stop.t:.6f} s",
        (stop.t, 0),
        (-12, 30),
        textcoords="offset points",
        ha="right",
        fontsize=style.LABEL_PT,
        arrowprops={"arrowstyle": "->", "color": style.ZERO_LINE, "lw": 0.8},
    )
    return fig


# --- the contact, zoomed -------------------------------------------------------------------


def _pair_window(xy: np.ndarray, pair: tuple[int, int], n_benches: int) -> tuple[np.ndarray, float]:
    """Centre and half-side, m, of a square holding the pair's benches and their neighbours."""
    handles = sorted(
        {h for k in pair for b in (k - 1, k, k + 1) if 0 <= b < n_benches for h in (b, b + 1)}
    )
    lo, hi = xy[handles].min(axis=0), xy[handles].max(axis=0)
    return 0.5 * (lo + hi), 0.5 * float((hi - lo).max()) + 0.45


def _pair_colours(n_benches: int, pair: tuple[int, int]) -> tuple[list, list]:
    """Face colour of every bench (pair red and blue, neighbours light, the rest faint), and
    the benches to label with their label colours."""
    colours = [style.FAINT] * n_benches
    labelled = []
    for k in pair:
        for nb in (k - 1, k + 1):
            if 0 <= nb < n_benches and nb not in pair:
                colours[nb] = style.NEIGHBOUR
                labelled.append((nb, style.ZERO_LINE))
    for k, strong in zip(pair, style.PAIR, strict=True):
        colours[k] = strong
        labelled.append((k, strong))
    return colours, labelled


def _draw_chain(
    ax: Axes, motion: Motion, index: int, pair: tuple[int, int], centre: np.ndarray, half: float
) -> None:
    """The path, every bench coloured for ``pair``, the handles, and the labels in the window."""
    dragon = motion.dragon
    xy = motion.xy[index]
    colours, labelled = _pair_colours(dragon.n_benches, pair)
    spiral = motion.spiral.position(np.linspace(0, float(motion.theta[index].max()), 3000))
    ax.plot(*spiral.T, color=style.PATH, lw=0.6, zorder=0)
    corners = bench_outlines(xy, dragon)
    ax.add_collection(
        PolyCollection(corners, facecolors=colours, edgecolors=style.EDGE, linewidths=0.6, zorder=2)
    )
    ax.plot(*xy.T, "o", color=style.CURVE, ms=2.5, zorder=3)
    ax.set_xlim(centre[0] - half, centre[0] + half)  # the labels are placed inside
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_aspect("equal")
    shown = [
        (k, colour, 0.5 * (xy[k] + xy[k + 1]))
        for k, colour in labelled
        if np.all(np.abs(0.5 * (xy[k] + xy[k + 1]) - centre) < 0.92 * half)
    ]
    if not shown:
        return
    names = [_bench_label(dragon, k) for k, _, _ in shown]
    mids = np.array([mid for _, _, mid in shown])
    annotate_clear(
        ax,
        mids,
        names,
        mids / np.linalg.norm(mids, axis=1, keepdims=True),  # outward, across the turns
        [colour for _, colour, _ in shown],
        fontsize=style.SMALL_PT,
        distances_pt=(0.0, 16.0, 26.0, 38.0),  # on the bench itself if it is clear there
        zorder=6,
        leader_lw=0.7,
    )


def _contact_legend(
    ax: Axes, dragon: Dragon, pair: tuple[int, int], star: bool, narrow: bool = False
) -> None:
    """The legend under the contact view: the pair, their neighbours, the closest approach
    (``narrow``: under the whole figure, in smaller type, once for all its panels: a
    later panel adds none; draw the panel with the star first)."""
    i, j = pair
    if narrow and ax.figure.legends:
        return
    handles = [
        Patch(fc=style.PAIR[0], ec=style.EDGE, label=_bench_label(dragon, i)),
        Patch(fc=style.PAIR[1], ec=style.EDGE, label=_bench_label(dragon, j)),
        Patch(fc=style.NEIGHBOUR, ec=style.EDGE, label="their neighbours"),
        Line2D([], [], color=style.INK, label="closest approach"),
    ]
    if star:
        handles.append(
            Line2D(
                [],
                [],
                ls="",
                marker="*",
                ms=12,
                mfc=style.PAPER,
                mec=style.CURVE,
                label="contact corner",
            )
        )
    if narrow:
        ax.figure.legend(
            handles=handles, loc="outside lower center", ncols=3, fontsize=style.SMALL_PT
        )
        return
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.09),
        ncols=3,
        fontsize=style.LABEL_PT,
        frameon=False,
    )


def draw_contact(
    ax: Axes,
    motion: Motion,
    index: int = 0,
    *,
    pair: tuple[int, int] = (0, 8),
    contact_point: np.ndarray | None = None,
    half_width_m: float | None = None,
    centre: np.ndarray | None = None,
    narrow: bool = False,
) -> Axes:
    """The two benches of ``pair`` and their neighbours at ``motion.t[index]``, zoomed in.

    Parameters as in :func:`plot_contact`; ``narrow`` (a panel of a narrow figure): the
    title on three lines and the legend under the whole figure. Draws every bench (the pair red and blue, their
    neighbours light, the rest faint), the handles, the pair's clearance as the segment
    between :func:`dragon_lib.collision.closest_points` (dark red: the penetration) and the
    contact corner's star; the title gives the time and the clearance, mm. Returns ``ax``.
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
    _draw_chain(ax, motion, index, pair, centre, half)
    if abs(c) < 1e-9:
        note = "touching"
    elif c > 0:
        note = f"clearance {1e3 * c:.1f} mm"
    else:
        note = f"overlapping by {1e3 * -c:.1f} mm"
    ax.plot(*np.stack([p, q]).T, "-", color=style.INK if c > 0 else style.OVERLAP, lw=1.6, zorder=5)
    if contact_point is not None:
        ax.plot(
            *contact_point, marker="*", ms=15, mfc=style.PAPER, mec=style.INK, mew=1.3, zorder=7
        )
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    names = f"{dragon.bench_name(i)} and {dragon.bench_name(j)}"
    when = f"t = {motion.t[index]:.6f} s"
    title = f"{when}\n{names}\n{note}" if narrow else f"{when}: {names}, {note}"
    ax.set_title(title, fontsize=style.TEXT_PT)
    _contact_legend(ax, dragon, pair, contact_point is not None, narrow)
    return ax


def plot_contact(
    motion: Motion,
    index: int = 0,
    *,
    pair: tuple[int, int] = (0, 8),
    contact_point: np.ndarray | None = None,
    half_width_m: float | None = None,
    centre: np.ndarray | None = None,
    narrow: bool = False,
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
    narrow : bool
        For a panel of a narrow figure: the title on three lines (time, pair, clearance)
        and the legend under the whole figure.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new 6.4 x 6.8 inch figure if omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of :func:`draw_contact`: every bench (the pair red and blue, their
        neighbours light, the rest faint), the handles, and the pair's clearance drawn
        between their closest points (dark red: the penetration, when they overlap); the
        title gives the time and the clearance, mm.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``), statically
    and behind its time slider (:func:`contact_explorer`), and by the contact panels of
    ``viz.pitch`` and ``viz.uturn``.
    """
    ax = style.axes(ax, (6.4, 6.8))
    draw_contact(
        ax,
        motion,
        index,
        pair=pair,
        contact_point=contact_point,
        half_width_m=half_width_m,
        centre=centre,
        narrow=narrow,
    )
    return ax.figure


# --- how the answer moves with the pitch ---------------------------------------------------

_KINDS = {  # how each kind of stop_summary is drawn
    "contact": {"marker": "o", "color": style.OVERLAP, "ls": "", "label": "benches touch"},
    "leap": {
        "marker": "D",
        "mfc": style.PAPER,
        "mec": style.BROKEN,
        "ls": "",
        "mew": 1.4,
        "label": "no contact before a handle would leap (the model breaks down)",
    },
    "centre": {
        "marker": "s",
        "mfc": style.PAPER,
        "mec": style.CLEAR,
        "ls": "",
        "mew": 1.4,
        "label": "no contact: head reaches the centre",
    },
    "start": {
        "marker": "x",
        "color": style.CURVE,
        "ls": "",
        "ms": 8,
        "mew": 1.5,
        "label": "benches overlap already at 0 s",
    },
}


def _contest_line(ax: Axes, contest_pitch: float) -> None:
    ax.axvline(contest_pitch, color=style.MARK, lw=0.8, ls=":")
    ax.set_xlabel("pitch (m)")
    ax.grid(alpha=0.3)


def draw_stop_times(
    ax: Axes,
    pitches: Sequence[float],
    stops: Sequence[CollisionStop | None],
    *,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    contest_pitch: float = PITCH_M,
) -> Axes:
    """The stop time against the pitch, by kind, and when the head would reach the centre.

    Parameters as in :func:`plot_stop_vs_pitch`. Filled dots: a contact; hollow grey
    diamonds: no contact before a handle would leap (at the leap's moment); hollow squares:
    no contact (at the moment the head reaches the centre); crosses at 0 s: benches
    overlap from the start (:func:`dragon_lib.stopping.stop_summary`); dashed:
    :func:`dragon_lib.coiling.centre_time`. Returns ``ax``.
    """
    pitches = np.asarray(pitches, float)
    summary = stop_summary(stops)
    fine = np.linspace(pitches.min(), pitches.max(), 200)
    ax.plot(
        fine,
        [centre_time(p, head_speed, start_turn) for p in fine],
        "--",
        color=style.GUIDE,
        lw=1.0,
        label="head would reach the centre",
    )
    for kind, kind_style in _KINDS.items():
        sel = summary.kind == kind
        if sel.any():
            ax.plot(pitches[sel], summary.t_s[sel], **kind_style)
    _contest_line(ax, contest_pitch)
    ax.text(
        contest_pitch,
        0.02,
        " contest",
        transform=ax.get_xaxis_transform(),
        fontsize=style.SMALL_PT,
        color=style.ZERO_LINE,
    )
    ax.set_ylabel("stop time (s)")
    ax.set_title("When coiling in must stop")
    ax.legend(fontsize=style.SMALL_PT, loc="upper left")
    return ax


def draw_stop_radii(
    ax: Axes,
    pitches: Sequence[float],
    stops: Sequence[CollisionStop | None],
    *,
    contest_pitch: float = PITCH_M,
    u_turn_radius_m: float = TURN_RADIUS_M,
) -> Axes:
    """The head's distance from the centre at the stop against the pitch, by kind.

    Parameters as in :func:`plot_stop_vs_pitch`; the U-turn space's radius dash-dotted
    purple. Returns ``ax``.
    """
    pitches = np.asarray(pitches, float)
    summary = stop_summary(stops)
    for kind, kind_style in _KINDS.items():
        sel = summary.kind == kind
        if sel.any() and kind != "start":
            ax.plot(pitches[sel], summary.head_radius_m[sel], **kind_style)
    _contest_line(ax, contest_pitch)
    ax.axhline(
        u_turn_radius_m,
        color=style.DISC,
        lw=1.0,
        ls="-.",
        label=f"U-turn space, r = {u_turn_radius_m:g} m",
    )
    ax.set_ylabel("head's distance from the centre at the stop (m)")
    ax.set_title("Where the head is then")
    ax.legend(fontsize=style.SMALL_PT, loc="upper right")
    return ax


def plot_stop_vs_pitch(
    pitches: Sequence[float],
    stops: Sequence[CollisionStop | None],
    *,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    contest_pitch: float = PITCH_M,
    u_turn_radius_m: float = TURN_RADIUS_M,
) -> Figure:
    """When coiling in must stop, and where the head is then, against the pitch.

    Parameters
    ----------
    pitches : sequence of float
        Spiral pitches, m.
    stops : sequence of CollisionStop or None
        One per pitch (:func:`dragon_lib.stopping.stops_by_pitch`): ``None`` where benches
        overlap from the start, ``.collides`` False where the head reaches the centre with
        no contact.
    head_speed, start_turn
        As passed to :func:`dragon_lib.stopping.collision_stop`; used for the
        reference line "head reaches the centre".
    contest_pitch : float
        Pitch marked by a vertical line, m.
    u_turn_radius_m : float
        Radius of the U-turn space, drawn in the bottom panel, m.

    Returns
    -------
    matplotlib.figure.Figure
        Top (:func:`draw_stop_times`): the stop time, s (filled dots: a contact; hollow
        squares: no contact, at the moment the head reaches the centre; crosses at 0 s:
        benches overlap from the start), with the time the head would reach the centre
        dashed. Bottom (:func:`draw_stop_radii`): the head's distance from the centre at
        the stop, m.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    fig, (ax, ax_r) = plt.subplots(2, 1, figsize=(style.COLUMN_IN, 6.6), layout="constrained")
    draw_stop_times(
        ax,
        pitches,
        stops,
        head_speed=head_speed,
        start_turn=start_turn,
        contest_pitch=contest_pitch,
    )
    draw_stop_radii(
        ax_r, pitches, stops, contest_pitch=contest_pitch, u_turn_radius_m=u_turn_radius_m
    )
    return fig


# --- the final approach, animated -----------------------------------------------------------


def _approach_artists(ax: Axes, motion: Motion, stop: CollisionStop):
    """Draw the first frame's stage: path, benches (pair red and blue), an empty trail and
    star, limits holding the pair; return the artists a frame changes."""
    dragon = motion.dragon
    i, j = stop.benches
    colours = [style.FAINT] * dragon.n_benches
    colours[0] = style.HEAD
    colours[i], colours[j] = style.PAIR
    extent = float(np.abs(motion.xy[:, : j + 2]).max()) + 0.8
    spiral = motion.spiral.position(np.linspace(0, float(motion.theta.max()), 3000))
    ax.plot(*spiral.T, color=style.PATH, lw=0.5, zorder=0)
    benches = PolyCollection(
        bench_outlines(motion.xy[0], dragon),
        facecolors=colours,
        edgecolors=style.EDGE,
        linewidths=0.4,
        zorder=2,
    )
    ax.add_collection(benches)
    (trail,) = ax.plot([], [], color=style.HEAD, lw=1.0, alpha=0.8, zorder=3)
    (mark,) = ax.plot([], [], marker="*", ms=13, mfc=style.PAPER, mec=style.CURVE, ls="", zorder=5)
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = ax.set_title("", fontsize=style.TEXT_PT)
    return benches, trail, mark, title


def animate_final_approach(
    stop: CollisionStop,
    *,
    duration_s: float = 40.0,
    frames: int = 45,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    dpi: int = style.ANIMATION_DPI,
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
        As in :func:`dragon_lib.viz.coiling.animate_coil_in` (JPEG frames keep a page
        small).

    Returns
    -------
    CoilInAnimation
        A ``FuncAnimation``; ``.to_jshtml()`` gives a self-contained player. Each frame
        draws every bench (the pair that will touch in red and blue), the head's trail
        over the last 8 s, and in the title the time, the smallest separation of any
        two non-adjacent benches (mm, :func:`dragon_lib.collision.min_separation`) and the
        pair attaining it; the last frame marks the contact corner. The figure is closed.

    Raises
    ------
    ValueError
        If ``stop`` is not a contact (:func:`dragon_lib.stopping.check_contact`).

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    check_contact(stop)
    times = np.linspace(stop.t - duration_s, stop.t, int(frames))
    motion = motion_near(stop, times, head_speed=head_speed, start_turn=start_turn)
    dragon = motion.dragon
    corners = bench_outlines(motion.xy, dragon)
    gap, gi, gj = min_separation(bench_boxes(motion.xy, dragon), 0.3)
    trail_s = 8.0  # the head's trail: the last 8 s of its path
    fig, ax = plt.subplots(figsize=(figsize_in, figsize_in), dpi=dpi, layout="constrained")
    benches, trail, mark, title = _approach_artists(ax, motion, stop)

    def _pair_name(a: int, b: int) -> str:
        return "none near" if a < 0 else f"{_bench_label(dragon, a)}–{_bench_label(dragon, b)}"

    names = _pair_name(*stop.benches)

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


# --- the contact, behind a slider -----------------------------------------------------------


def contact_explorer(
    stop: CollisionStop,
    *,
    before_s: float = 20.0,
    after_s: float = 1.0,
    step_s: float = 0.5,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
) -> Explorer:
    """A slider over ``[stop.t - before_s, stop.t + after_s]`` showing the contact view.

    Parameters
    ----------
    stop : CollisionStop
        The first contact (``.collides`` True), e.g. ``collision_stop()``.
    before_s, after_s : float
        How far the slider reaches before and after the contact, s.
    step_s : float
        The slider's grid, s; ``t - t* = 0`` is one of its values
        (:func:`dragon_lib.stopping.contact_offsets`).
    head_speed, start_turn
        As passed to :func:`dragon_lib.stopping.collision_stop` (pitch and dragon are
        taken from ``stop.motion``).

    Returns
    -------
    Explorer
        Built with :func:`dragon_lib.viz.widgets.explorer`: a slider "t − t* (s)"
        (``.kwargs_widgets[0]``, starting at 0, the contact), then :func:`plot_contact`
        at that moment (the window following the pair, the contact corner starred at 0)
        and :func:`dragon_lib.stopping.pair_clearance_text`; 43 states by default.

    Raises
    ------
    ValueError
        If ``stop`` is not a contact (:func:`dragon_lib.stopping.check_contact`).

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``), after the
    static figure of the same function, and in "For the classroom".
    """
    check_contact(stop)
    offsets = contact_offsets(before_s, after_s, step_s)
    motion = motion_near(stop, stop.t + offsets, head_speed=head_speed, start_turn=start_turn)
    moments = grid(
        "t − t* (s)",
        offsets[0],
        offsets[-1],
        step_s,
        start=0.0,
        marks={"t*": 0.0},
        fmt=".1f",
        unit="s",
        name="t − t*",
    )

    def moment(offset: float) -> int:
        return int(np.argmin(np.abs(offsets - offset)))

    def figure(offset: float) -> Figure:
        k = moment(offset)
        touching = offsets[k] == 0.0
        return plot_contact(
            motion, k, pair=stop.benches, contact_point=stop.contact_point if touching else None
        )

    def text(offset: float) -> str:
        k = moment(offset)
        return pair_clearance_text(motion.xy[k], stop, float(motion.t[k]))

    key = (stop, head_speed, start_turn)  # what a state depends on besides its offset
    return explorer(figure, {"offset": moments}, text=text, name="contact", key=key)
