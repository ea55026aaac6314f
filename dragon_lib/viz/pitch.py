r"""Figures, an animation and a widget for question 3: the smallest pitch.

For a pitch :math:`p` the head coils in along :math:`r = b\theta` (:math:`b = p/2\pi`)
until its front handle reaches the U-turn disc, :math:`r = R`. With :math:`s` the
separating-axis value of two benches (``dragon_lib.collision.box_separation``: positive
exactly when they are apart), the chapter plots

.. math:: c_p(r) = \min_{|i-j|\ge 2} s\bigl(B_i, B_j\bigr)\ \text{with the head at radius } r,
          \qquad g(p) = \min_{R \le r \le r_0} c_p(r),

the clearance against the head's radius (:func:`dragon_lib.pitch.clearance_along_path`)
and the smallest clearance over the whole path (:func:`dragon_lib.pitch.path_clearance`),
whose root is the smallest pitch (:func:`dragon_lib.pitch.min_pitch`). Checking only
:math:`c_p(R)`, the moment the head reaches the disc, gives
:func:`dragon_lib.pitch.boundary_pitch`, a smaller and wrong answer.

Every function returns a matplotlib object (or a widget) and never shows or saves it.
Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from ..coiling import Motion, coil_in
from ..collision import bench_outlines
from ..contest import HEAD_SPEED_M_S, START_TURN, TURN_RADIUS_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..paths import Spiral
from ..pitch import MinPitch, PathClearance, clearance_along_path
from . import style
from .animation import CoilInAnimation, closed_animation
from .dragon import plot_dragon
from .stopping import plot_contact

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = [
    "ClearanceCurves",
    "animate_critical_passage",
    "clearance_curves",
    "envelope_from_outside",
    "motion_at_radius",
    "pitch_explorer",
    "plot_boundary_shortcut",
    "plot_clearance_curves",
    "plot_critical_contact",
    "plot_min_pitch_vs_diameter",
    "plot_pitch_state",
    "plot_separation_vs_pitch",
]


# --- states and curves ----------------------------------------------------------------------


def motion_at_radius(
    pitch: float,
    head_radius_m: float | Sequence[float],
    *,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
) -> Motion:
    """The coil-in motion at the moments the head's front handle is at given radii.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m.
    head_radius_m : float or sequence of float
        Distances of the head's front handle from the centre, m (at most
        ``start_turn * pitch``, where the head starts).
    dragon : Dragon
        The dragon.
    start_turn : float
        The head starts on this turn, at 1 m/s (as in :func:`dragon_lib.coil_in`).

    Returns
    -------
    Motion
        :func:`dragon_lib.coil_in` at the times ``t = s(2 pi start_turn) - s(r / b)``,
        s: the arc length from the start to each radius, covered at 1 m/s.
    """
    spiral = Spiral(pitch)
    r = np.atleast_1d(np.asarray(head_radius_m, dtype=float))
    start = spiral.arc_length(2 * np.pi * start_turn)
    t = start - spiral.arc_length(r / spiral.b)
    return coil_in(t, pitch, dragon=dragon, head_speed=HEAD_SPEED_M_S, start_turn=start_turn)


class ClearanceCurves(NamedTuple):
    """The smallest separation against the head's radius, for several pitches.

    ``path_r_m[k]``, ``path_value_m[k]``: the whole inward path of ``pitches[k]``, from
    the start to the disc, m; ``zoom_r_m`` (shared) and ``zoom_value_m[k]``: a finer
    grid on the last ``zoom_m`` metres of radius, m. Values are capped at ``margin_m``.
    """

    pitches: np.ndarray
    turn_radius_m: float
    margin_m: float
    path_r_m: list[np.ndarray]
    path_value_m: list[np.ndarray]
    zoom_r_m: np.ndarray
    zoom_value_m: np.ndarray  # (n_pitches, n_zoom)


def clearance_curves(
    pitches: Sequence[float],
    *,
    turn_radius: float = TURN_RADIUS_M,
    start_turn: float = START_TURN,
    n_path: int = 150,
    zoom_m: float = 1.0,
    n_zoom: int = 200,
    margin_m: float = 0.2,
    dragon: Dragon = CONTEST_DRAGON,
) -> ClearanceCurves:
    """:func:`dragon_lib.pitch.clearance_along_path` for each pitch, whole path and zoom.

    Parameters
    ----------
    pitches : sequence of float
        Spiral pitches, m.
    turn_radius : float
        Radius of the U-turn disc, m: every curve ends there.
    start_turn : float
        The head starts at radius ``start_turn * pitch``, m.
    n_path, n_zoom : int
        Radii on the whole path and on the zoom.
    zoom_m : float
        The zoom covers head radii from ``turn_radius`` to ``turn_radius + zoom_m``, m.
    margin_m : float
        Separations are capped at this, m.
    dragon : Dragon
        The dragon.

    Returns
    -------
    ClearanceCurves
        About 2.5 ms per radius and pitch.
    """
    pitches = np.asarray(pitches, dtype=float)
    zoom_r = np.linspace(turn_radius, turn_radius + zoom_m, int(n_zoom))
    path_r, path_v, zoom_v = [], [], []
    for p in pitches:
        r = np.linspace(turn_radius, start_turn * p, int(n_path))
        path_r.append(r)
        path_v.append(clearance_along_path(p, r, dragon=dragon, margin_m=margin_m)[0])
        zoom_v.append(clearance_along_path(p, zoom_r, dragon=dragon, margin_m=margin_m)[0])
    return ClearanceCurves(
        pitches, float(turn_radius), float(margin_m), path_r, path_v, zoom_r, np.array(zoom_v)
    )


# --- the clearance against the head's radius ------------------------------------------------


def _radius_axis(ax: Axes, turn_radius_m: float) -> None:
    """Head radius decreasing to the right (the head coils in), the disc's boundary marked."""
    ax.axvline(turn_radius_m, color=style.DISC, lw=1.2, ls="-.")
    ax.axhline(0, color="0.3", lw=0.8)
    lo, hi = ax.get_xlim()
    ax.set_xlim(max(lo, hi), min(lo, hi))
    ax.set_xlabel("head's distance from the centre (m), decreasing as it coils in")
    ax.grid(alpha=0.3)


def plot_clearance_curves(curves: ClearanceCurves, *, answer_pitch: float | None = None) -> Figure:
    """The smallest separation against the head's radius, one line per pitch.

    Parameters
    ----------
    curves : ClearanceCurves
        From :func:`clearance_curves`.
    answer_pitch : float, optional
        The smallest pitch, m; its line (if among ``curves.pitches``) is drawn thick and
        black, and the contact where it touches zero is marked with a star.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the whole path (cm, capped at ``curves.margin_m``); right: the zoom on the
        last metres, where every dip below zero is shaded (benches overlap) and each
        curve's value at the boundary is a dot. The boundary ``r = R`` is dash-dotted.
        One line per pitch in each panel, labelled ``"p = 0.4300 m"``.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    fig, (ax, zoom) = plt.subplots(
        1, 2, figsize=(11.5, 4.4), width_ratios=(1, 1.35), layout="constrained"
    )
    n = curves.pitches.size
    colours = plt.cm.coolwarm(np.linspace(0.0, 1.0, n))
    star = None
    for k, p in enumerate(curves.pitches):
        is_answer = answer_pitch is not None and np.isclose(p, answer_pitch, rtol=0, atol=1e-12)
        line = (
            {"color": style.INK, "lw": 2.0, "zorder": 4}
            if is_answer
            else {"color": colours[k], "lw": 1.3}
        )
        label = f"p = {p:.4f} m" + (" (smallest)" if is_answer else "")
        ax.plot(curves.path_r_m[k], 100 * curves.path_value_m[k], label=label, **line)
        v = curves.zoom_value_m[k]
        zoom.plot(curves.zoom_r_m, 100 * v, label=label, **line)
        zoom.fill_between(
            curves.zoom_r_m, 100 * v, 0, where=v < 0, color=style.OVERLAP, alpha=0.18, lw=0
        )
        zoom.plot(curves.zoom_r_m[0], 100 * v[0], "o", color=line["color"], ms=5, zorder=5)
        if is_answer:
            star = (curves.zoom_r_m[int(np.argmin(v))], 0.0)
    if star is not None:
        zoom.plot(*star, "*", ms=15, mfc="white", mec=style.INK, mew=1.3, zorder=6)
        zoom.annotate(
            "contact on the way in",
            star,
            (-150, 40),
            textcoords="offset points",
            fontsize=9,
            arrowprops={"arrowstyle": "->", "color": "0.3", "lw": 0.8},
        )
    for a in (ax, zoom):
        _radius_axis(a, curves.turn_radius_m)
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title("The whole inward path", fontsize=10)
    zoom.set_title(
        f"The last {curves.zoom_r_m[-1] - curves.turn_radius_m:g} m (shaded: benches overlap; "
        "dots: at the boundary)",
        fontsize=10,
    )
    zoom.text(
        curves.turn_radius_m,
        0.98,
        " boundary ",
        transform=zoom.get_xaxis_transform(),
        ha="right",
        va="top",
        fontsize=8.5,
        color=style.DISC,
    )
    fig.legend(
        *ax.get_legend_handles_labels(),
        loc="outside lower center",
        ncols=n,
        fontsize=9,
        frameon=False,
    )
    return fig


def plot_separation_vs_pitch(
    pitches: Sequence[float],
    path_value_m: Sequence[float],
    boundary_value_m: Sequence[float],
    *,
    answer_pitch: float,
    boundary_pitch_m: float,
    cap_m: float = 0.1,
) -> Figure:
    """The smallest separation over the whole path, and at the boundary only, against the pitch.

    Parameters
    ----------
    pitches : sequence of float
        Pitches, m.
    path_value_m : sequence of float
        :attr:`dragon_lib.pitch.PathClearance.value_m` for each, m (capped at ``cap_m``).
    boundary_value_m : sequence of float
        The separation at the moment the head reaches the disc, for each, m.
    answer_pitch, boundary_pitch_m : float
        The roots of the two curves, m: :func:`dragon_lib.pitch.min_pitch` and
        :func:`dragon_lib.pitch.boundary_pitch`.
    cap_m : float
        Values of the whole path are not resolved above this, m (dotted).

    Returns
    -------
    matplotlib.figure.Figure
        Separation (cm) against pitch (m): the whole path (line ``"whole path g(p)"``)
        and the boundary only (``"at the boundary only"``), both roots marked, the pitches
        in between (clear at the boundary, collided on the way) shaded.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    p = np.asarray(pitches, float)
    fig, ax = plt.subplots(figsize=(8.5, 4.4), layout="constrained")
    ax.plot(
        p,
        100 * np.asarray(boundary_value_m),
        "s-",
        color="#1a7f37",
        ms=3.5,
        lw=1.0,
        label="at the boundary only",
    )
    ax.plot(
        p,
        100 * np.asarray(path_value_m),
        "o-",
        color="#2e6fb7",
        ms=4,
        lw=1.4,
        label="whole path g(p)",
    )
    ax.axhline(0, color="0.3", lw=0.8)
    ax.axhline(100 * cap_m, color="0.5", lw=0.8, ls=":", label=f"cap of g ({100 * cap_m:g} cm)")
    ax.axvspan(
        boundary_pitch_m,
        answer_pitch,
        color=style.OVERLAP,
        alpha=0.12,
        lw=0,
        label="clear at the boundary, collided on the way",
    )
    ax.plot(
        answer_pitch,
        0,
        "*",
        ms=15,
        mfc="white",
        mec=style.INK,
        mew=1.3,
        zorder=5,
        label=f"smallest pitch {answer_pitch:.6f} m",
    )
    ax.plot(
        boundary_pitch_m,
        0,
        "D",
        ms=7,
        mfc="white",
        mec="#1a7f37",
        mew=1.3,
        zorder=5,
        label=f"boundary-only pitch {boundary_pitch_m:.6f} m",
    )
    ax.set_xlabel("pitch (m)")
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title("Smallest separation of any two non-adjacent benches")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8.5, loc="upper left")
    return fig


# --- states ---------------------------------------------------------------------------------


def _draw_inner_turns(
    ax: Axes,
    motion: Motion,
    index: int,
    pair: tuple[int, int] | tuple[()],
    *,
    turn_radius_m: float,
    extent_m: float,
    contact_point: np.ndarray | None = None,
) -> None:
    """The dragon near the centre (:func:`dragon_lib.plotting.plot_dragon`), the pair in
    red and blue, the U-turn disc dashed, a contact corner starred."""
    plot_dragon(motion, index, ax=ax, highlight=(), legend=False)
    corners = bench_outlines(motion.xy[index], motion.dragon)
    for k, colour in zip(pair, style.PAIR, strict=False):
        ax.add_patch(Polygon(corners[k], fc=colour, ec=style.EDGE, lw=0.6, zorder=3))
    ax.add_patch(Circle((0, 0), turn_radius_m, fc="none", ec=style.DISC, lw=1.3, ls="--", zorder=4))
    if contact_point is not None:
        ax.plot(*contact_point, "*", ms=14, mfc="white", mec=style.INK, mew=1.3, zorder=6)
    ax.set_xlim(-extent_m, extent_m)
    ax.set_ylim(-extent_m, extent_m)


def plot_critical_contact(
    answer: MinPitch,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    extent_m: float = 7.0,
    zoom_m: float = 1.0,
) -> Figure:
    """The dragon at the critical moment of the smallest pitch, and a zoom on the contact.

    Parameters
    ----------
    answer : MinPitch
        From :func:`dragon_lib.pitch.min_pitch`.
    dragon, start_turn
        As passed to :func:`dragon_lib.pitch.min_pitch`.
    extent_m : float
        Half the side of the left panel's window, m.
    zoom_m : float
        Half the side of the right panel's window, centred on the contact corner, m.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the inner turns, the two touching benches red and blue, the contact corner
        starred, the U-turn disc (diameter ``2 * answer.turn_radius_m``) dashed. Right:
        :func:`dragon_lib.collision_plots.plot_contact` of the pair.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    c = answer.critical
    motion = motion_at_radius(answer.pitch_m, c.head_radius_m, dragon=dragon, start_turn=start_turn)
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 6.6), layout="constrained")
    _draw_inner_turns(
        ax,
        motion,
        0,
        c.benches,
        turn_radius_m=answer.turn_radius_m,
        extent_m=extent_m,
        contact_point=c.contact_point,
    )
    ax.set_title(
        f"Pitch {answer.pitch_m:.6f} m, head {c.head_radius_m:.4f} m from the centre\n"
        f"(dashed: the U-turn disc, diameter {2 * answer.turn_radius_m:g} m)",
        fontsize=10,
    )
    plot_contact(
        motion,
        0,
        pair=c.benches,
        contact_point=c.contact_point,
        centre=c.contact_point,
        half_width_m=zoom_m,
        ax=zoom,
    )
    return fig


def plot_boundary_shortcut(
    worst: PathClearance,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
) -> Figure:
    """One pitch, two moments: the worst one on the way in, and the head at the boundary.

    Parameters
    ----------
    worst : PathClearance
        :func:`dragon_lib.pitch.path_clearance` at a pitch between the boundary-only pitch
        and the smallest pitch (benches overlap on the way, ``worst.value_m < 0``).
    dragon, start_turn
        As passed to it.

    Returns
    -------
    matplotlib.figure.Figure
        Two :func:`dragon_lib.collision_plots.plot_contact` panels of the pair
        ``worst.benches``: (a) at ``worst.head_radius_m`` (overlapping, the deepest
        corner starred), (b) with the head at ``worst.turn_radius_m`` (apart). Titles
        give the head's radius.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    radii = [worst.head_radius_m, worst.turn_radius_m]
    motion = motion_at_radius(worst.pitch_m, radii, dragon=dragon, start_turn=start_turn)
    fig, axes = plt.subplots(1, 2, figsize=(12, 6.6), layout="constrained")
    for k, (ax, what) in enumerate(
        zip(axes, ("(a) on the way in", "(b) at the boundary"), strict=True)
    ):
        point = worst.contact_point if k == 0 else None
        plot_contact(motion, k, pair=worst.benches, contact_point=point, ax=ax)
        ax.set_title(
            f"{what}: head {radii[k]:.4f} m from the centre\n{ax.get_title()}", fontsize=10
        )
    fig.suptitle(f"Pitch {worst.pitch_m:.4f} m", fontsize=12)
    return fig


# --- the smallest pitch against the disc's diameter ----------------------------------------


def envelope_from_outside(
    diameters_m: Sequence[float], boundary_pitches_m: Sequence[float]
) -> tuple[np.ndarray, np.ndarray]:
    """The running maximum of the boundary-only pitch, taken from the outside in.

    If the separation with the head at radius ``r`` grows with the pitch (it does for the
    contest's dragon), a pitch is feasible for the disc of radius ``R`` exactly when it
    exceeds ``q(r)`` (:func:`dragon_lib.pitch.boundary_pitch` at ``r``) for every radius
    ``r >= R`` the head passes; so the smallest pitch is ``max_{r >= R} q(r)``.

    Parameters
    ----------
    diameters_m : sequence of float
        Increasing diameters ``2 r``, m.
    boundary_pitches_m : sequence of float
        ``q`` at each, m.

    Returns
    -------
    envelope_m, where_m : numpy.ndarray
        ``max`` of ``q`` over this and every larger diameter, m, and the diameter
        attaining it, m (on the grid: a lower bound of the smallest pitch).
    """
    d = np.asarray(diameters_m, float)
    q = np.asarray(boundary_pitches_m, float)
    if d.ndim != 1 or d.shape != q.shape or np.any(np.diff(d) <= 0):
        raise ValueError("diameters_m must increase and match boundary_pitches_m in length")
    envelope = np.maximum.accumulate(q[::-1])[::-1]
    where = np.empty_like(d)
    best = len(d) - 1
    for k in range(len(d) - 1, -1, -1):
        if q[k] >= q[best]:
            best = k
        where[k] = d[best]
    return envelope, where


def plot_min_pitch_vs_diameter(
    diameters_m: Sequence[float],
    results: Sequence[MinPitch],
    *,
    boundary_diameters_m: Sequence[float],
    boundary_pitches_m: Sequence[float],
    contest_diameter_m: float = 9.0,
) -> Figure:
    """The smallest pitch, and where its critical contact happens, against the disc's size.

    Parameters
    ----------
    diameters_m : sequence of float
        U-turn disc diameters, m.
    results : sequence of MinPitch
        :func:`dragon_lib.pitch.min_pitch` at ``turn_radius = d / 2`` for each.
    boundary_diameters_m, boundary_pitches_m : sequence of float
        :func:`dragon_lib.pitch.boundary_pitch` on a finer, increasing grid of
        diameters, m (its :func:`envelope_from_outside` is drawn too).
    contest_diameter_m : float
        Marked by a vertical line, m.

    Returns
    -------
    matplotlib.figure.Figure
        The boundary-only pitch (line ``"checking only at the boundary"``), its envelope
        from the outside (``"largest boundary-only pitch further out"``) and the smallest
        pitch (dots ``"smallest pitch, whole path"``, labelled with the outer bench of the critical
        contact), m, against the diameter, m.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    d = np.asarray(diameters_m, float)
    pitch = np.array([m.pitch_m for m in results])
    bd = np.asarray(boundary_diameters_m, float)
    envelope, _ = envelope_from_outside(bd, boundary_pitches_m)
    fig, ax = plt.subplots(figsize=(9, 4.8), layout="constrained")
    ax.plot(
        bd, boundary_pitches_m, "-", color="#1a7f37", lw=1.0, label="checking only at the boundary"
    )
    ax.plot(
        bd,
        envelope,
        "-",
        color="0.35",
        lw=2.2,
        alpha=0.6,
        label="largest boundary-only pitch further out",
    )
    ax.plot(d, pitch, "o", color="#2e6fb7", ms=6, zorder=5, label="smallest pitch, whole path")
    for x, y, m in zip(d, pitch, results, strict=True):
        j = m.critical.benches[-1]
        ax.annotate(f"{j}", (x, y), (3, 6), textcoords="offset points", fontsize=8, color="0.2")
    ax.axvline(contest_diameter_m, color="0.4", lw=0.8, ls=":")
    ax.set_xlabel("diameter of the U-turn disc (m)")
    ax.set_ylabel("pitch (m)")
    ax.grid(alpha=0.3)
    ax.set_title("Smallest pitch (numbers: the outer bench touched)", fontsize=10)
    ax.legend(fontsize=8.5, loc="upper right")
    return fig


# --- one pitch, one moment: the figure behind the widget ------------------------------------


def _closest(pitch: float, head_radius_m: float, dragon: Dragon):
    value, i, j = clearance_along_path(pitch, [head_radius_m], dragon=dragon, margin_m=0.3)
    return float(value[0]), ((int(i[0]), int(j[0])) if i[0] >= 0 else ())


def plot_pitch_state(
    pitch: float,
    head_radius_m: float,
    *,
    turn_radius: float = TURN_RADIUS_M,
    curve: tuple[np.ndarray, np.ndarray] | None = None,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    extent_m: float = 6.5,
) -> Figure:
    """One pitch at one moment: the clearance curve, the inner turns, the closest pair.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m.
    head_radius_m : float
        The head's front handle's distance from the centre, m.
    turn_radius : float
        Radius of the U-turn disc, m.
    curve : (numpy.ndarray, numpy.ndarray), optional
        Head radii and separations, m, for the left panel (default: 150 radii from
        ``turn_radius`` to ``turn_radius + 1.5`` by :func:`dragon_lib.pitch.clearance_along_path`).
    dragon, start_turn
        The dragon, and the turn the head starts on.
    extent_m : float
        Half the side of the middle panel's window, m.

    Returns
    -------
    matplotlib.figure.Figure
        Left: separation (cm) against the head's radius, the moment marked by a vertical
        line and a dot. Middle: the inner turns, the closest non-adjacent pair red and
        blue, the disc dashed. Right: :func:`dragon_lib.collision_plots.plot_contact` of
        that pair.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``), statically and
    behind the sliders of :func:`pitch_explorer`.
    """
    if curve is None:
        r = np.linspace(turn_radius, turn_radius + 1.5, 150)
        curve = (r, clearance_along_path(pitch, r, dragon=dragon)[0])
    value, pair = _closest(pitch, head_radius_m, dragon)
    motion = motion_at_radius(pitch, head_radius_m, dragon=dragon, start_turn=start_turn)
    fig, axes = plt.subplots(
        1, 3, figsize=(15, 5.4), width_ratios=(1.1, 1, 1), layout="constrained"
    )
    ax = axes[0]
    r, v = curve
    ax.plot(r, 100 * np.asarray(v), color="#2e6fb7", lw=1.4)
    ax.fill_between(
        r, 100 * np.asarray(v), 0, where=np.asarray(v) < 0, color=style.OVERLAP, alpha=0.18, lw=0
    )
    ax.axvline(head_radius_m, color="0.4", lw=0.9, ls="--")
    ax.plot(
        head_radius_m,
        100 * value,
        "o",
        color=style.OVERLAP if value < 0 else "#1a7f37",
        ms=7,
        zorder=5,
    )
    _radius_axis(ax, turn_radius)
    ax.set_xlabel("head's distance from the centre (m)")
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title(f"Pitch {pitch:.4f} m: separation {100 * value:+.2f} cm", fontsize=10)
    _draw_inner_turns(axes[1], motion, 0, pair, turn_radius_m=turn_radius, extent_m=extent_m)
    axes[1].set_title(f"Head {head_radius_m:.4f} m from the centre", fontsize=10)
    if pair:
        plot_contact(motion, 0, pair=pair, ax=axes[2])
    else:
        axes[2].set_axis_off()
        axes[2].set_title("no two benches within 30 cm", fontsize=10)
    return fig


def pitch_explorer(
    *,
    turn_radius: float = TURN_RADIUS_M,
    pitch_range: tuple[float, float] = (0.40, 0.55),
    pitch_step: float = 0.005,
    pitch: float = 0.45,
    radius_span_m: float = 1.5,
    radius_step_m: float = 0.005,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
) -> ipywidgets.interactive:
    """Two sliders, the pitch and the head's radius, that redraw :func:`plot_pitch_state`.

    Parameters
    ----------
    turn_radius : float
        Radius of the U-turn disc, m; the radius slider starts there.
    pitch_range, pitch_step : (float, float), float
        The pitch slider's range and step, m.
    pitch : float
        The pitch slider's first value, m.
    radius_span_m, radius_step_m : float
        The radius slider covers ``[turn_radius, turn_radius + radius_span_m]`` in steps
        of ``radius_step_m``, m.
    dragon, start_turn
        The dragon, and the turn the head starts on.

    Returns
    -------
    ipywidgets.interactive
        ``.kwargs_widgets``: the pitch slider, then the radius slider (starting at the
        boundary). Each pitch's clearance curve is computed once (about 0.4 s) and
        kept; the redraw runs once at construction.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``), after the static
    figure of the same function.
    """
    import ipywidgets as widgets
    from IPython.display import display

    layout = widgets.Layout(width="560px")
    style = {"description_width": "initial"}
    pitch_slider = widgets.FloatSlider(
        value=float(pitch),
        min=float(pitch_range[0]),
        max=float(pitch_range[1]),
        step=float(pitch_step),
        description="pitch (m)",
        readout_format=".4f",
        continuous_update=False,
        style=style,
        layout=layout,
    )
    radius_slider = widgets.FloatSlider(
        value=float(turn_radius),
        min=float(turn_radius),
        max=float(turn_radius + radius_span_m),
        step=float(radius_step_m),
        description="head's distance from the centre (m)",
        readout_format=".3f",
        continuous_update=False,
        style=style,
        layout=layout,
    )
    r = np.linspace(turn_radius, turn_radius + radius_span_m, 150)
    cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    def show(pitch: float, head_radius: float) -> None:
        if pitch not in cache:
            cache[pitch] = (r, clearance_along_path(pitch, r, dragon=dragon)[0])
        fig = plot_pitch_state(
            pitch,
            head_radius,
            turn_radius=turn_radius,
            curve=cache[pitch],
            dragon=dragon,
            start_turn=start_turn,
        )
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area

    return widgets.interactive(show, pitch=pitch_slider, head_radius=radius_slider)


# --- the head passing the critical spot, animated ------------------------------------------


def animate_critical_passage(
    answer: MinPitch,
    *,
    from_radius_m: float | None = None,
    frames: int = 20,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    window_m: float = 1.9,
    dpi: int = 68,
    interval_ms: int = 180,
    frame_format: str = "jpeg",
) -> CoilInAnimation:
    """The head coiling in past the critical contact at the smallest pitch.

    Parameters
    ----------
    answer : MinPitch
        From :func:`dragon_lib.pitch.min_pitch`.
    from_radius_m : float, optional
        The head's radius in the first frame, m (default: 0.7 m outside the disc); the
        last frame has the head at the disc's boundary. The critical moment is one frame.
    frames : int
        Number of frames.
    dragon, start_turn
        As passed to :func:`dragon_lib.pitch.min_pitch`.
    window_m : float
        Half the side of the right panel's window, which follows the head bench, m.
    dpi, interval_ms, frame_format
        As in :func:`dragon_lib.plotting.animate_coil_in`.

    Returns
    -------
    CoilInAnimation
        Left: the clearance against the head's radius, a dot at the frame's moment.
        Right: :func:`dragon_lib.collision_plots.plot_contact` of the closest pair, the
        window centred on the head bench, its title on two lines (time and pair, then
        the clearance). The figure is closed.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    p, big_r = answer.pitch_m, answer.turn_radius_m
    r0 = big_r + 0.7 if from_radius_m is None else float(from_radius_m)
    radii = np.sort(np.r_[np.linspace(r0, big_r, int(frames) - 1), answer.critical.head_radius_m])[
        ::-1
    ]
    value, gi, gj = clearance_along_path(p, radii, dragon=dragon, margin_m=0.3)
    motion = motion_at_radius(p, radii, dragon=dragon, start_turn=start_turn)
    r_curve = np.linspace(big_r, r0, 200)
    v_curve = clearance_along_path(p, r_curve, dragon=dragon)[0]
    critical = int(np.argmin(np.abs(radii - answer.critical.head_radius_m)))
    fig, (ax, view) = plt.subplots(
        1, 2, figsize=(10, 4.6), dpi=dpi, width_ratios=(1.15, 1), layout="constrained"
    )

    def draw(k: int):
        ax.clear()
        view.clear()
        ax.plot(r_curve, 100 * v_curve, color="#2e6fb7", lw=1.3)
        ax.plot(radii[k], 100 * value[k], "o", color=style.OVERLAP, ms=7, zorder=5)
        ax.set_xlim(r0, big_r)
        _radius_axis(ax, big_r)
        ax.set_xlabel("head's distance from the centre (m)")
        ax.set_ylabel("smallest separation (cm)")
        ax.set_title(f"Pitch {p:.6f} m: head {radii[k]:.3f} m from the centre", fontsize=10)
        if gi[k] >= 0:
            centre = motion.xy[k, :2].mean(axis=0)
            point = answer.critical.contact_point if k == critical else None
            plot_contact(
                motion,
                k,
                pair=(int(gi[k]), int(gj[k])),
                contact_point=point,
                centre=centre,
                half_width_m=window_m,
                ax=view,
            )
            view.get_legend().remove()
            # the time and the pair on one line, the clearance on the next: fits the panel
            view.set_title(view.get_title().replace(", ", "\n", 1), fontsize=9.5)
        return ()

    draw(0)
    fig.canvas.draw()  # lay the panels out once, then keep that layout for every frame
    fig.set_layout_engine("none")
    return closed_animation(fig, draw, range(radii.size), interval_ms, frame_format)
