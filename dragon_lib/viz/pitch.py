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

Everything drawn here is computed by :mod:`dragon_lib.pitch` (the states, the curves, the
envelope, the frames of the animation); this module only draws. Each figure is a layout of
``draw_*(ax, ...)`` panels; every function returns a matplotlib object (or a widget) and
never shows or saves it. Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from ..coiling import Motion
from ..collision import bench_outlines
from ..contest import START_TURN, TURN_RADIUS_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..pitch import (
    ClearanceCurves,
    CriticalPassage,
    MinPitch,
    PathClearance,
    StepProof,
    clearance_curve,
    closest_pair,
    critical_passage,
    envelope_from_outside,
    min_pitch,
    motion_at_radius,
)
from . import style
from .animation import CoilInAnimation, closed_animation
from .dragon import plot_dragon
from .stopping import plot_contact
from .widgets import Explorer, explorer, grid

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "animate_critical_passage",
    "draw_inner_turns",
    "draw_min_pitch_vs_diameter",
    "draw_passage_curve",
    "draw_passage_pair",
    "draw_path_clearance",
    "draw_separation_vs_pitch",
    "draw_state_curve",
    "draw_zoom_clearance",
    "pitch_explorer",
    "plot_boundary_shortcut",
    "plot_clearance_curves",
    "plot_critical_contact",
    "plot_min_pitch_vs_diameter",
    "plot_pitch_state",
    "plot_separation_vs_pitch",
    "plot_step_proof",
]

# a contact corner: a hollow star
_STAR = {"marker": "*", "ls": "none", "mfc": style.PAPER, "mec": style.INK, "mew": 1.3}


def _radius_axis(ax: Axes, turn_radius_m: float) -> None:
    """Head radius decreasing to the right (the head coils in), the disc's boundary marked."""
    ax.axvline(turn_radius_m, color=style.DISC, lw=1.2, ls="-.")
    ax.axhline(0, color=style.ZERO_LINE, lw=0.8)
    lo, hi = ax.get_xlim()
    ax.set_xlim(max(lo, hi), min(lo, hi))
    ax.set_xlabel("head's distance from the centre (m), decreasing as it coils in")
    ax.grid(alpha=0.3)


# --- the clearance against the head's radius ------------------------------------------------


def _pitch_lines(
    curves: ClearanceCurves, answer_pitch: float | None
) -> list[tuple[str, dict, bool]]:
    """Label, line style and whether it is the smallest pitch, for each pitch's curve."""
    colours = plt.get_cmap(style.PITCH_CMAP)(np.linspace(0.0, 1.0, curves.pitches.size))
    out = []
    for k, p in enumerate(curves.pitches):
        is_answer = answer_pitch is not None and np.isclose(p, answer_pitch, rtol=0, atol=1e-12)
        line = (
            {"color": style.INK, "lw": 2.0, "zorder": 4}
            if is_answer
            else {"color": colours[k], "lw": 1.3}
        )
        out.append((f"p = {p:.4f} m" + (" (smallest)" if is_answer else ""), line, is_answer))
    return out


def draw_path_clearance(
    ax: Axes, curves: ClearanceCurves, *, answer_pitch: float | None = None
) -> Axes:
    """The smallest separation (cm) on the whole inward path, one line per pitch.

    Lines labelled ``"p = 0.4300 m"`` (the smallest pitch's black, ``" (smallest)"``), the
    boundary ``r = curves.turn_radius_m`` dash-dotted, the radius decreasing to the right.
    """
    for k, (label, line, _) in enumerate(_pitch_lines(curves, answer_pitch)):
        ax.plot(curves.path_r_m[k], 100 * curves.path_value_m[k], label=label, **line)
    _radius_axis(ax, curves.turn_radius_m)
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title("The whole inward path", fontsize=style.TEXT_PT)
    return ax


def draw_zoom_clearance(
    ax: Axes, curves: ClearanceCurves, *, answer_pitch: float | None = None
) -> Axes:
    """The smallest separation (cm) on the last metres before the disc, one line per pitch.

    Dips below zero shaded (benches overlap), each curve's value at the boundary a dot, and
    the smallest pitch's lowest sample (its contact on the way in) a star at zero.
    """
    star = None
    for k, (label, line, is_answer) in enumerate(_pitch_lines(curves, answer_pitch)):
        v = curves.zoom_value_m[k]
        ax.plot(curves.zoom_r_m, 100 * v, label=label, **line)
        ax.fill_between(
            curves.zoom_r_m, 100 * v, 0, where=v < 0, color=style.OVERLAP, alpha=0.18, lw=0
        )
        ax.plot(curves.zoom_r_m[0], 100 * v[0], "o", color=line["color"], ms=5, zorder=5)
        if is_answer:
            star = (curves.zoom_lowest(k)[0], 0.0)
    if star is not None:
        ax.plot(*star, ms=15, zorder=6, **_STAR)
        ax.annotate(
            "contact on the way in",
            star,
            (-150, 40),
            textcoords="offset points",
            fontsize=style.LABEL_PT,
            arrowprops={"arrowstyle": "->", "color": style.ZERO_LINE, "lw": 0.8},
        )
    _radius_axis(ax, curves.turn_radius_m)
    ax.set_title(
        f"The last {curves.zoom_r_m[-1] - curves.turn_radius_m:g} m (shaded: benches overlap; "
        "dots: at the boundary)",
        fontsize=style.TEXT_PT,
    )
    ax.text(
        curves.turn_radius_m,
        0.98,
        " boundary ",
        transform=ax.get_xaxis_transform(),
        ha="right",
        va="top",
        fontsize=style.SMALL_PT,
        color=style.DISC,
    )
    return ax


def plot_clearance_curves(curves: ClearanceCurves, *, answer_pitch: float | None = None) -> Figure:
    """The smallest separation against the head's radius, one line per pitch.

    Parameters
    ----------
    curves : ClearanceCurves
        From :func:`dragon_lib.pitch.clearance_curves`.
    answer_pitch : float, optional
        The smallest pitch, m; its line (if among ``curves.pitches``) is drawn thick and
        black, and the contact where it touches zero is marked with a star.

    Returns
    -------
    matplotlib.figure.Figure
        Top: the whole path (cm, capped at ``curves.margin_m``, :func:`draw_path_clearance`);
        bottom: the zoom on the last metres (:func:`draw_zoom_clearance`), where every dip
        below zero is shaded (benches overlap) and each curve's value at the boundary is a
        dot. The boundary ``r = R`` is dash-dotted. One line per pitch in each panel,
        labelled ``"p = 0.4300 m"``, and one legend beneath.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    fig, (ax, zoom) = plt.subplots(
        2, 1, figsize=(style.COLUMN_IN, 7.4), height_ratios=(1, 1.2), layout="constrained"
    )
    draw_path_clearance(ax, curves, answer_pitch=answer_pitch)
    draw_zoom_clearance(zoom, curves, answer_pitch=answer_pitch)
    fig.legend(
        *ax.get_legend_handles_labels(),
        loc="outside lower center",
        ncols=min(3, curves.pitches.size),
        fontsize=style.LABEL_PT,
        frameon=False,
    )
    return fig


# --- the smallest separation against the pitch ----------------------------------------------


def draw_separation_vs_pitch(
    ax: Axes,
    pitches: Sequence[float],
    path_value_m: Sequence[float],
    boundary_value_m: Sequence[float],
    *,
    answer_pitch: float,
    boundary_pitch_m: float,
    cap_m: float = 0.1,
) -> Axes:
    """Separation (cm) against pitch (m): the whole path and the boundary only, both roots.

    The lines ``"whole path g(p)"`` and ``"at the boundary only"``, the cap dotted, the
    pitches between the two roots shaded, the roots a star and a diamond at zero.
    """
    p = np.asarray(pitches, float)
    boundary = {"ms": 3.5, "lw": 1.0, "label": "at the boundary only"}
    ax.plot(p, 100 * np.asarray(boundary_value_m), "s-", color=style.BOUNDARY_ONLY, **boundary)
    whole = {"ms": 4, "lw": 1.4, "label": "whole path g(p)"}
    ax.plot(p, 100 * np.asarray(path_value_m), "o-", color=style.CLEARANCE, **whole)
    ax.axhline(0, color=style.ZERO_LINE, lw=0.8)
    cap = f"cap of g ({100 * cap_m:g} cm)"
    ax.axhline(100 * cap_m, color=style.MARK, lw=0.8, ls=":", label=cap)
    ax.axvspan(
        boundary_pitch_m,
        answer_pitch,
        color=style.OVERLAP,
        alpha=0.12,
        lw=0,
        label="clear at the boundary, collided on the way",
    )
    star = {**_STAR, "ms": 15, "zorder": 5, "label": f"smallest pitch {answer_pitch:.6f} m"}
    ax.plot(answer_pitch, 0, **star)
    diamond = {"ms": 7, "mfc": style.PAPER, "mec": style.BOUNDARY_ONLY, "mew": 1.3, "zorder": 5}
    diamond["label"] = f"boundary-only pitch {boundary_pitch_m:.6f} m"
    ax.plot(boundary_pitch_m, 0, "D", **diamond)
    ax.set_xlabel("pitch (m)")
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title("Smallest separation of any two non-adjacent benches")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=style.SMALL_PT, loc="upper left")
    return ax


def plot_separation_vs_pitch(
    pitches: Sequence[float],
    path_value_m: Sequence[float],
    boundary_value_m: Sequence[float],
    *,
    answer_pitch: float,
    boundary_pitch_m: float,
    cap_m: float = 0.1,
    ax: Axes | None = None,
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
    ax : matplotlib.axes.Axes, optional
        Axes to draw in (:func:`draw_separation_vs_pitch`); a new 8.5 x 4.4 inch figure
        if omitted.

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
    ax = style.axes(ax, (style.COLUMN_IN, 3.8))
    draw_separation_vs_pitch(
        ax,
        pitches,
        path_value_m,
        boundary_value_m,
        answer_pitch=answer_pitch,
        boundary_pitch_m=boundary_pitch_m,
        cap_m=cap_m,
    )
    return ax.figure


# --- states ---------------------------------------------------------------------------------


def draw_inner_turns(
    ax: Axes,
    motion: Motion,
    index: int,
    pair: tuple[int, int] | tuple[()],
    *,
    turn_radius_m: float,
    extent_m: float,
    contact_point: np.ndarray | None = None,
) -> Axes:
    """The dragon near the centre at ``motion.t[index]``, the pair red and blue, the disc dashed.

    :func:`dragon_lib.viz.dragon.plot_dragon` in a window of half side ``extent_m``, m; the
    benches of ``pair`` (``()``: none) in :data:`style.PAIR`, the U-turn disc of radius
    ``turn_radius_m`` dashed, and ``contact_point`` (m) starred if given.
    """
    plot_dragon(motion, index, ax=ax, highlight=(), legend=False)
    corners = bench_outlines(motion.xy[index], motion.dragon)
    for k, colour in zip(pair, style.PAIR, strict=False):
        ax.add_patch(Polygon(corners[k], fc=colour, ec=style.EDGE, lw=0.6, zorder=3))
    ax.add_patch(Circle((0, 0), turn_radius_m, fc="none", ec=style.DISC, lw=1.3, ls="--", zorder=4))
    if contact_point is not None:
        ax.plot(*contact_point, ms=14, zorder=6, **_STAR)
    ax.set_xlim(-extent_m, extent_m)
    ax.set_ylim(-extent_m, extent_m)
    return ax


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
        Left (:func:`draw_inner_turns`): the inner turns, the two touching benches red and
        blue, the contact corner starred, the U-turn disc (diameter
        ``2 * answer.turn_radius_m``) dashed. Right:
        :func:`dragon_lib.viz.stopping.plot_contact` of the pair.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    c = answer.critical
    motion = motion_at_radius(answer.pitch_m, c.head_radius_m, dragon=dragon, start_turn=start_turn)
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(style.COLUMN_IN, 4.3), layout="constrained")
    draw_inner_turns(
        ax,
        motion,
        0,
        c.benches,
        turn_radius_m=answer.turn_radius_m,
        extent_m=extent_m,
        contact_point=c.contact_point,
    )
    ax.set_title(
        f"Pitch {answer.pitch_m:.6f} m,\nhead {c.head_radius_m:.4f} m from the centre\n"
        f"(dashed: the U-turn disc, {2 * answer.turn_radius_m:g} m across)",
        fontsize=style.TEXT_PT,
    )
    plot_contact(
        motion,
        0,
        pair=c.benches,
        contact_point=c.contact_point,
        centre=c.contact_point,
        half_width_m=zoom_m,
        narrow=True,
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
        Two :func:`dragon_lib.viz.stopping.plot_contact` panels of the pair
        ``worst.benches``: (a) at ``worst.head_radius_m`` (overlapping, the deepest
        corner starred), (b) with the head at ``worst.turn_radius_m`` (apart). Titles
        give the head's radius.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    radii = [worst.head_radius_m, worst.turn_radius_m]
    motion = motion_at_radius(worst.pitch_m, radii, dragon=dragon, start_turn=start_turn)
    fig, axes = plt.subplots(1, 2, figsize=(style.COLUMN_IN, 4.3), layout="constrained")
    for k, (ax, what) in enumerate(
        zip(axes, ("(a) on the way in", "(b) at the boundary"), strict=True)
    ):
        point = worst.contact_point if k == 0 else None
        plot_contact(motion, k, pair=worst.benches, contact_point=point, narrow=True, ax=ax)
        ax.set_title(
            f"{what}:\nhead {radii[k]:.4f} m from the centre\n{ax.get_title()}",
            fontsize=style.TEXT_PT,
        )
    fig.suptitle(f"Pitch {worst.pitch_m:.4f} m", fontsize=style.TITLE_PT)
    fig.get_layout_engine().execute(fig)  # once more: one pass leaves the titles too high
    return fig


# --- the smallest pitch against the disc's diameter ----------------------------------------


def draw_min_pitch_vs_diameter(
    ax: Axes,
    diameters_m: Sequence[float],
    results: Sequence[MinPitch],
    *,
    boundary_diameters_m: Sequence[float],
    boundary_pitches_m: Sequence[float],
    contest_diameter_m: float = 9.0,
) -> Axes:
    """Pitch (m) against the disc's diameter (m): boundary-only, its envelope, the answers.

    The lines ``"checking only at the boundary"`` and ``"largest boundary-only pitch further
    out"`` (:func:`dragon_lib.pitch.envelope_from_outside`), the dots ``"smallest pitch,
    whole path"`` numbered with the outer bench of each critical contact, the contest's
    diameter dotted.
    """
    d = np.asarray(diameters_m, float)
    pitch = np.array([m.pitch_m for m in results])
    bd = np.asarray(boundary_diameters_m, float)
    envelope, _ = envelope_from_outside(bd, boundary_pitches_m)
    boundary = {"color": style.BOUNDARY_ONLY, "lw": 1.0, "label": "checking only at the boundary"}
    ax.plot(bd, boundary_pitches_m, "-", **boundary)
    further = "largest boundary-only pitch further out"
    ax.plot(bd, envelope, "-", color=style.ENVELOPE, lw=2.2, alpha=0.6, label=further)
    whole = {"color": style.CLEARANCE, "ms": 6, "zorder": 5, "label": "smallest pitch, whole path"}
    ax.plot(d, pitch, "o", **whole)
    for x, y, m in zip(d, pitch, results, strict=True):
        j = m.critical.benches[-1]
        number = {"textcoords": "offset points", "fontsize": 8, "color": style.ZERO_LINE}
        ax.annotate(f"{j}", (x, y), (3, 6), **number)
    ax.axvline(contest_diameter_m, color=style.MARK, lw=0.8, ls=":")
    ax.set_xlabel("diameter of the U-turn disc (m)")
    ax.set_ylabel("pitch (m)")
    ax.grid(alpha=0.3)
    ax.set_title("Smallest pitch (numbers: the outer bench touched)", fontsize=style.TEXT_PT)
    ax.legend(fontsize=style.SMALL_PT, loc="upper right")
    return ax


def plot_min_pitch_vs_diameter(
    diameters_m: Sequence[float],
    results: Sequence[MinPitch],
    *,
    boundary_diameters_m: Sequence[float],
    boundary_pitches_m: Sequence[float],
    contest_diameter_m: float = 9.0,
    ax: Axes | None = None,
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
        diameters, m (its :func:`dragon_lib.pitch.envelope_from_outside` is drawn too).
    contest_diameter_m : float
        Marked by a vertical line, m.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in (:func:`draw_min_pitch_vs_diameter`); a new 9 x 4.8 inch figure if
        omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The boundary-only pitch (line ``"checking only at the boundary"``), its envelope
        from the outside (``"largest boundary-only pitch further out"``) and the smallest
        pitch (dots ``"smallest pitch, whole path"``, labelled with the outer bench of the
        critical contact), m, against the diameter, m.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    ax = style.axes(ax, (style.COLUMN_IN, 4.2))
    draw_min_pitch_vs_diameter(
        ax,
        diameters_m,
        results,
        boundary_diameters_m=boundary_diameters_m,
        boundary_pitches_m=boundary_pitches_m,
        contest_diameter_m=contest_diameter_m,
    )
    return ax.figure


# --- one pitch, one moment: the figure behind the widget ------------------------------------


def draw_state_curve(
    ax: Axes,
    curve: tuple[np.ndarray, np.ndarray],
    head_radius_m: float,
    value_m: float,
    *,
    pitch: float,
    turn_radius_m: float,
) -> Axes:
    """Separation (cm) against the head's radius (m), the moment marked by a line and a dot.

    ``curve``: head radii and separations, m; the overlaps shaded; the dot at
    ``(head_radius_m, value_m)`` red if the benches overlap, green if apart; the title
    gives the pitch and the separation.
    """
    r, v = curve
    v = np.asarray(v)
    ax.plot(r, 100 * v, color=style.CLEARANCE, lw=1.4)
    ax.fill_between(r, 100 * v, 0, where=v < 0, color=style.OVERLAP, alpha=0.18, lw=0)
    ax.axvline(head_radius_m, color=style.MARK, lw=0.9, ls="--")
    dot = style.OVERLAP if value_m < 0 else style.CLEAR
    ax.plot(head_radius_m, 100 * value_m, "o", color=dot, ms=7, zorder=5)
    _radius_axis(ax, turn_radius_m)
    ax.set_xlabel("head's distance from the centre (m)")
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title(f"Pitch {pitch:.4f} m: separation {100 * value_m:+.2f} cm", fontsize=style.TEXT_PT)
    return ax


def plot_pitch_state(
    pitch: float,
    head_radius_m: float,
    *,
    turn_radius: float = TURN_RADIUS_M,
    curve: tuple[np.ndarray, np.ndarray] | None = None,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    extent_m: float = 6.5,
    stacked: bool = True,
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
        ``turn_radius`` to ``turn_radius + 1.5`` by :func:`dragon_lib.pitch.clearance_curve`).
    dragon, start_turn
        The dragon, and the turn the head starts on.
    extent_m : float
        Half the side of the middle panel's window, m.
    stacked : bool
        Lay the panels out for a narrow column (``style.WIDGET_IN`` wide, the widget's
        figure): the curve across the top, the other two below it.

    Returns
    -------
    matplotlib.figure.Figure
        Top (:func:`draw_state_curve`): separation (cm) against the head's radius, the
        moment marked by a vertical line and a dot. Bottom left (:func:`draw_inner_turns`): the
        inner turns, the closest non-adjacent pair (:func:`dragon_lib.pitch.closest_pair`)
        red and blue, the disc dashed. Bottom right:
        :func:`dragon_lib.viz.stopping.plot_contact` of that pair; stacked, the panels
        stay where ``_STACKED_BOXES`` puts them in every state. With ``stacked=False``,
        the three side by side (15 in wide: for a page wider than the book's column).

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``), statically and
    behind the sliders of :func:`pitch_explorer`.
    """
    if curve is None:
        curve = clearance_curve(pitch, turn_radius, turn_radius + 1.5, n=150, dragon=dragon)
    value, pair = closest_pair(pitch, head_radius_m, dragon=dragon)
    motion = motion_at_radius(pitch, head_radius_m, dragon=dragon, start_turn=start_turn)
    if stacked:  # the widget's figure: one fixed layout for every state
        fig = plt.figure(figsize=(style.WIDGET_IN, 7.0))
        axes = [fig.add_axes(box) for box in _STACKED_BOXES]
    else:
        fig, axes = plt.subplots(
            1, 3, figsize=(15, 5.4), width_ratios=(1.1, 1, 1), layout="constrained"
        )
    draw_state_curve(axes[0], curve, head_radius_m, value, pitch=pitch, turn_radius_m=turn_radius)
    draw_inner_turns(axes[1], motion, 0, pair, turn_radius_m=turn_radius, extent_m=extent_m)
    axes[1].set_title(f"Head {head_radius_m:.4f} m from the centre", fontsize=style.TEXT_PT)
    if pair:
        plot_contact(motion, 0, pair=pair, narrow=stacked, ax=axes[2])
    else:
        axes[2].set_axis_off()
        axes[2].set_title("no two benches within 30 cm", fontsize=style.TEXT_PT)
    return fig


# The stacked figure's axes, (left, bottom, width, height) as fractions of its 6.5 x 7 in:
# the curve across the top, the inner turns and the closest pair below. Fixed, so that
# the widget's states keep their panels in place as its sliders move and no state pays
# for a constrained layout (half of its drawing time); room for the widest tick labels
# and the two-line title of any state (the union of the constrained layouts), tested.
_STACKED_BOXES = (
    (0.098, 0.657, 0.896, 0.309),
    (0.098, 0.127, 0.405, 0.384),
    (0.589, 0.127, 0.405, 0.384),
)


def pitch_explorer(
    *,
    turn_radius: float = TURN_RADIUS_M,
    pitch_range: tuple[float, float] = (0.40, 0.55),
    pitch_step: float = 0.02,
    pitch: float = 0.45,
    radius_span_m: float = 1.5,
    radius_step_m: float = 0.5,
    critical: MinPitch | None = None,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
) -> Explorer:
    """Two sliders, the pitch and the head's radius, over :func:`plot_pitch_state`.

    Parameters
    ----------
    turn_radius : float
        Radius of the U-turn disc, m; the radius slider starts there.
    pitch_range, pitch_step : (float, float), float
        The pitch slider's range and grid step, m; the smallest pitch p* is added.
    pitch : float
        The pitch slider's first value, m (the nearest grid value).
    radius_span_m, radius_step_m : float
        The radius slider covers ``[turn_radius, turn_radius + radius_span_m]`` every
        ``radius_step_m``, m; the head's radius at the critical contact is added.
    critical : MinPitch, optional
        The smallest pitch (default: :func:`dragon_lib.pitch.min_pitch` for
        ``turn_radius``, about 1 s); its pitch and contact radius are grid values when they
        fall in the ranges.
    dragon, start_turn
        The dragon, and the turn the head starts on.

    Returns
    -------
    Explorer
        :func:`dragon_lib.viz.widgets.explorer`; ``.kwargs_widgets``: the pitch slider
        (``pitch``), then the radius slider (``head_radius``, starting at the boundary);
        each state is :func:`plot_pitch_state` stacked for the column (45 by default).
        Each pitch's clearance curve (:func:`dragon_lib.pitch.clearance_curve`, 150 radii
        over the radius slider's range) is computed once and kept.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``), after the static
    figure of the same function, and in chapter "For the classroom".
    """
    if critical is None:
        critical = min_pitch(turn_radius, dragon=dragon, start_turn=start_turn)
    outer_m = turn_radius + radius_span_m
    p_star, r_star = critical.pitch_m, critical.critical.head_radius_m
    pitches = grid(
        "pitch (m)",
        *pitch_range,
        pitch_step,
        start=pitch,
        marks={"p*": p_star},
        fmt=".4f",
        unit="m",
        name="pitch",
        clip=True,
    )
    radii = grid(
        "head's distance from the centre (m)",
        turn_radius,
        outer_m,
        radius_step_m,
        marks={"contact at p*": r_star},
        fmt=".3f",
        unit="m",
        name="the head's radius",
        clip=True,
    )
    curves: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    def figure(pitch: float, head_radius: float) -> Figure:
        if pitch not in curves:
            curves[pitch] = clearance_curve(pitch, turn_radius, outer_m, n=150, dragon=dragon)
        return plot_pitch_state(
            pitch,
            head_radius,
            turn_radius=turn_radius,
            curve=curves[pitch],
            dragon=dragon,
            start_turn=start_turn,
            stacked=True,
        )

    key = (turn_radius, outer_m, dragon, start_turn)
    return explorer(figure, {"pitch": pitches, "head_radius": radii}, name="pitch", key=key)


# --- the head passing the critical spot, animated ------------------------------------------


def draw_passage_curve(ax: Axes, passage: CriticalPassage, k: int) -> Axes:
    """Frame ``k``'s left panel: the clearance (cm) against the head's radius, a dot at the
    frame's moment, the radius running from ``passage.from_radius_m`` in to the disc."""
    ax.plot(passage.curve_r_m, 100 * passage.curve_value_m, color=style.CLEARANCE, lw=1.3)
    r, v = passage.radii_m[k], passage.value_m[k]
    ax.plot(r, 100 * v, "o", color=style.OVERLAP, ms=7, zorder=5)
    ax.set_xlim(passage.from_radius_m, passage.turn_radius_m)
    _radius_axis(ax, passage.turn_radius_m)
    ax.set_xlabel("head's distance from the centre (m)")
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title(
        f"Pitch {passage.pitch_m:.6f} m\nhead {r:.3f} m from the centre", fontsize=style.TEXT_PT
    )
    return ax


def draw_passage_pair(ax: Axes, passage: CriticalPassage, k: int, *, window_m: float) -> Axes:
    """Frame ``k``'s right panel: :func:`dragon_lib.viz.stopping.plot_contact` of the closest
    pair, in a window of half side ``window_m`` (m) centred on the head bench, the contact
    starred in the critical frame; its title on three lines (time, pair, clearance)."""
    i, j = (int(x) for x in passage.benches[k])
    if i < 0:  # no pair within 0.3 m: nothing to zoom on
        return ax
    critical = k == passage.critical_frame
    plot_contact(
        passage.motion,
        k,
        pair=(i, j),
        contact_point=passage.contact_point if critical else None,
        centre=passage.motion.xy[k, :2].mean(axis=0),  # the head bench's centre
        half_width_m=window_m,
        ax=ax,
    )
    ax.get_legend().remove()
    # the time, the pair and the clearance each on a line: fits the panel
    title = ax.get_title().replace(": ", "\n", 1).replace(", ", "\n", 1)
    ax.set_title(title, fontsize=style.LABEL_PT)
    return ax


def animate_critical_passage(
    answer: MinPitch,
    *,
    from_radius_m: float | None = None,
    frames: int = 20,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    window_m: float = 1.9,
    dpi: int = 100,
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
        As in :func:`dragon_lib.viz.coiling.animate_coil_in`.

    Returns
    -------
    CoilInAnimation
        The frames of :func:`dragon_lib.pitch.critical_passage`. Left
        (:func:`draw_passage_curve`): the clearance against the head's radius, a dot at
        the frame's moment. Right (:func:`draw_passage_pair`):
        :func:`dragon_lib.viz.stopping.plot_contact` of the closest pair, the window
        centred on the head bench, its title on three lines (time, pair, clearance). The
        figure is closed.

    Notes
    -----
    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    passage = critical_passage(
        answer, from_radius_m=from_radius_m, frames=frames, dragon=dragon, start_turn=start_turn
    )
    fig, (ax, view) = plt.subplots(
        1, 2, figsize=(style.COLUMN_IN, 4.0), dpi=dpi, width_ratios=(1.15, 1), layout="constrained"
    )

    def draw(k: int):
        ax.clear()
        view.clear()
        draw_passage_curve(ax, passage, k)
        draw_passage_pair(view, passage, k, window_m=window_m)
        return ()

    draw(0)
    fig.canvas.draw()  # lay the panels out once, then keep that layout for every frame
    fig.set_layout_engine("none")
    return closed_animation(fig, draw, range(passage.radii_m.size), interval_ms, frame_format)


def _draw_step_frames(ax: Axes, corners: np.ndarray, title: str, names: Sequence[str]) -> Axes:
    """The two benches (corners (k, 2, 4, 2)) at k moments, lightest first, named at the
    last moment."""
    shades = plt.get_cmap(style.SERIES_CMAP)(np.linspace(0.15, 0.85, corners.shape[0]))
    for k, colour in enumerate(shades):
        for rect in corners[k]:
            ax.add_patch(Polygon(rect, closed=True, fill=False, ec=colour, lw=1.2))
    for rect, name in zip(corners[-1], names, strict=True):
        x, y = rect.mean(axis=0)
        ax.text(x, y, name, fontsize=style.SMALL_PT, ha="center", va="center", bbox=style.LABEL_BOX)
    pts = corners.reshape(-1, 2)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.15 * (hi - lo).max()
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=style.TEXT_PT)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def plot_step_proof(proof: StepProof, *, bench: int = 19) -> Figure:
    """The proof between two samples, for one pair on one step (computed by
    :func:`dragon_lib.pitch.step_proof`; ``bench``: the pair's other bench, for its label).

    Top: the head bench and the other bench at five moments of the step (light to dark), in
    the fixed frame (they move about a metre) and in the frame that turns with the head's
    front handle (they barely move: what the drift bound measures). Bottom: the pair's
    exact clearance over the step (a direct evaluation at every moment, black) and, for
    the step and each of its halvings, the lower bound proved on each piece from its two
    ends alone; a piece is clear once its bound is above zero.

    Used in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    fig = plt.figure(figsize=(style.WIDGET_IN, 6.8), layout="constrained")
    top, bottom = fig.subfigures(2, 1, height_ratios=[1.0, 1.1])
    left, right = top.subplots(1, 2)
    names = ("head", str(bench))
    _draw_step_frames(left, proof.fixed, f"fixed frame: corners move\n{proof.moved_m:.2f} m", names)
    _draw_step_frames(
        right,
        proof.turning,
        f"turning with the head: {proof.moved_turning_m:.2f} m\n(bound {proof.drift_m:.2f} m)",
        names,
    )
    ax = bottom.subplots()
    x0 = 0.5 * (proof.sigma_m[0] + proof.sigma_m[-1])
    ax.plot(
        100 * (proof.sigma_m - x0),
        100 * proof.clearance_m,
        color=style.CURVE,
        lw=2.2,
        label="exact clearance, every moment",
    )
    shades = plt.get_cmap(style.SERIES_CMAP)(np.linspace(0.1, 0.85, len(proof.levels)))
    for k, ((nodes, bound), colour) in enumerate(zip(proof.levels, shades, strict=True)):
        x = 100 * (nodes - x0)
        ax.hlines(
            100 * bound,
            x[:-1],
            x[1:],
            color=colour,
            lw=1.8,
            label=f"bound, {nodes.size - 1} step{'s' if k else ''}",
        )
    ax.axhline(0.0, color=style.ZERO_LINE, lw=0.8)
    ax.set_xlabel("head's position within the step (cm)")
    ax.set_ylabel("clearance (cm)")
    ax.legend(
        fontsize=style.SMALL_PT,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.22),
        ncol=3,
        frameon=False,
    )
    return fig
