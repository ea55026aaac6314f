r"""Figures, an animation and a widget for question 4: the U-turn along an S-curve.

The head leaves the coil-in spiral :math:`r = b\theta` (:math:`b = p/2\pi`) at the point
:math:`A` of the circle :math:`r = R` (polar angle :math:`\theta_A = R/b`), turns right
along arc 1 (radius :math:`r_1`, centre :math:`C_1`), left along arc 2 (radius
:math:`r_2 = r_1/k`, centre :math:`C_2`) and joins the coil-out spiral at :math:`B = -A`,
tangent at every junction (:func:`dragon_lib.symbolic.s_curve_expressions`):

.. math:: r_1 + r_2 = \frac{R\sqrt{1+\theta_A^2}}{\theta_A}, \qquad
          \varphi = 2\arctan\theta_A, \qquad L = (r_1 + r_2)\,\varphi,

so the length :math:`L` does not depend on :math:`k`. Entering deeper (smaller
:math:`R`) shortens the curve but tightens the arcs; the model (:mod:`dragon_lib.uturn`)
measures what that costs (:func:`~dragon_lib.uturn.sampled_separation`,
:func:`~dragon_lib.uturn.head_peak_ratios`) and where the chain stops having a continuous
motion (:func:`~dragon_lib.uturn.chain_jump`, :func:`~dragon_lib.uturn.chain_break_radius`);
the figures here draw those numbers.

Each figure is a layout of ``draw_*(ax, ...)`` panels, each drawing on the Axes it is given
and returning it. Every function returns a matplotlib object (or a widget) and never shows
or saves it. Used in chapter "The U-turn" (``book/08_u_turn.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..coiling import Motion
from ..collision import bench_boxes, bench_outlines, min_separation
from ..contest import RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..paths import Spiral, UTurnPath
from ..uturn import (
    HEAD_BENCH,
    ChainJump,
    SampledSeparation,
    UTurnClearance,
    chain_break_radius,
    chain_breaks,
    chain_jump,
    handle_track,
    u_turn,
)
from ..validation import invalid
from . import style
from .animation import CoilInAnimation, closed_animation
from .dragon import plot_dragon
from .labels import clear_after_layout, fix_layout
from .stopping import plot_contact
from .widgets import Explorer, explorer, grid

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "animate_u_turn",
    "draw_arc_lengths",
    "draw_benches",
    "draw_construction",
    "draw_entry_length",
    "draw_entry_peaks",
    "draw_entry_separation",
    "draw_handle_tracks",
    "draw_jump",
    "draw_pair",
    "draw_path",
    "draw_pieces",
    "draw_points",
    "draw_ratio_family",
    "draw_space",
    "draw_u_turn_moment",
    "plot_chain_break",
    "plot_closest_approach",
    "plot_construction",
    "plot_deeper_entry",
    "plot_ratio_family",
    "plot_u_turn_moment",
    "u_turn_explorer",
]

_POINTS = (("A", "o"), ("B", "o"), ("T", "o"), ("C1", "x"), ("C2", "x"))  # marker per point


# --- the path, drawn ------------------------------------------------------------------------


def _pieces(path: UTurnPath, turns: float = 3.0) -> dict[str, np.ndarray]:
    """Points to draw, m, of the four pieces of the path (``turns`` turns of each spiral)."""
    phi, far = path.turn_angle, 2 * math.pi * turns
    n = max(400, int(120 * turns))
    return {
        "coil-in": path.position(np.linspace(-far, 0.0, n)),
        "arc 1": path.position(np.linspace(0.0, phi, 200)),
        "arc 2": path.position(np.linspace(phi, 2 * phi, 200)),
        "coil-out": path.position(np.linspace(2 * phi, 2 * phi + far, n)),
    }


def _arrow(ax: Axes, path: UTurnPath, q: float, colour: str, length_m: float = 0.5) -> None:
    """An arrowhead on the path at parameter ``q``, pointing in the direction of travel."""
    p = path.position(np.array(q))
    t = path.tangent(np.array(q))
    ax.annotate(
        "",
        p + 0.5 * length_m * t,
        p - 0.5 * length_m * t,
        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.4, "mutation_scale": 15},
        zorder=4,
    )


def _square(ax: Axes, half_m: float, title: str | None = None) -> None:
    ax.set_xlim(-half_m, half_m)
    ax.set_ylim(-half_m, half_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title is not None:
        ax.set_title(title, fontsize=style.TEXT_PT)


def draw_space(ax: Axes, radius_m: float = TURN_RADIUS_M) -> Axes:
    """The U-turn space: a faint disc of radius ``radius_m`` (m) and its dashed edge
    (gid ``"u-turn space"``; the edge labelled ``"U-turn space, r = ... m"``)."""
    ax.add_patch(
        Circle((0, 0), radius_m, fc=style.DISC, alpha=0.07, ec="none", zorder=0,
               gid="u-turn space")
    )  # fmt: skip
    ax.add_patch(
        Circle((0, 0), radius_m, fill=False, ec=style.DISC, ls="--", lw=1.0, zorder=0,
               label=f"U-turn space, r = {radius_m:g} m")
    )  # fmt: skip
    return ax


def draw_pieces(
    ax: Axes, path: UTurnPath, turns: float = 3.0, *, named: bool = False, **line: object
) -> Axes:
    """The four pieces of ``path`` in their colours (``style.PIECES``), ``turns`` turns of
    each spiral; ``named``: each line labelled and gid'd with its piece's name."""
    for name, xy in _pieces(path, turns).items():
        names = {"label": name, "gid": name} if named else {}
        ax.plot(*xy.T, color=style.PIECES[name], **line, **names)
    return ax


def draw_path(
    ax: Axes,
    path: UTurnPath,
    *,
    space_radius_m: float = TURN_RADIUS_M,
    arrows: bool = True,
    lw: float = 1.8,
    turns: float = 3.0,
) -> Axes:
    """The U-turn space, the unused inner parts of both spirals, the four pieces (named,
    :func:`draw_pieces`) and, if ``arrows``, an arrowhead on each in the direction of travel."""
    draw_space(ax, space_radius_m)
    inner = Spiral(path.pitch_m).position(np.linspace(0.0, path.theta_a, 400))
    for sign in (1.0, -1.0):  # the spirals inside the entry circle, not travelled
        ax.plot(*(sign * inner).T, color=style.PATH, lw=0.7, ls=":", zorder=0)
    draw_pieces(ax, path, turns, named=True, lw=lw, zorder=1)
    if arrows:
        phi = path.turn_angle
        for name, q in (
            ("coil-in", -1.2),
            ("arc 1", 0.5 * phi),
            ("arc 2", 1.5 * phi),
            ("coil-out", 2 * phi + 1.2),
        ):
            _arrow(ax, path, q, style.PIECES[name])
    return ax


def draw_points(ax: Axes, path: UTurnPath, *, labels: bool = True) -> Axes:
    """The junctions A, B, T (hollow) and the centres C1, C2 (crosses) of ``path``, as
    markers with those gids; ``labels``: their names, the centre O and the radii to the
    tangent points too. The names (text gids ``"A label"``, ...) sit on their first side
    (:func:`_first_offset`); :func:`draw_construction` then moves those that overlap
    another text, such as a handle's name drawn there by the dragon."""
    pts = path.points
    if labels:
        for centre, ends in (("C1", ("A", "T")), ("C2", ("T", "B"))):
            for end in ends:
                ax.plot(*np.stack([pts[centre], pts[end]]).T, color=style.GUIDE, lw=0.8, ls=":")
        ax.plot(0, 0, "+", color=style.CURVE, ms=8)
        ax.annotate("O", (0, 0), (-12, -12), textcoords="offset points", fontsize=style.TEXT_PT)
    box = style.LABEL_BOX
    for name, marker in _POINTS:
        colour = {"C1": style.PIECES["arc 1"], "C2": style.PIECES["arc 2"]}.get(name, style.CURVE)
        ax.plot(
            *pts[name], marker, ms=6, mfc=style.PAPER if marker == "o" else colour, mec=colour,
            mew=1.6, color=colour, zorder=6, gid=name,
        )  # fmt: skip
        if labels:
            ax.annotate(
                name.replace("C", "C$_") + "$" if name.startswith("C") else name,
                pts[name],
                tuple(_first_offset(name, pts[name])),
                textcoords="offset points",
                fontsize=style.TEXT_PT,
                ha="center",
                va="center",
                bbox=box,
                zorder=7,
                gid=f"{name} label",
            )
    return ax


def _first_offset(name: str, point: np.ndarray) -> np.ndarray:
    """Where the name of the point ``name`` at ``point`` (m) goes first, offset points:
    outward from O for A and B, up and to the right for T, C1 and C2."""
    if name in ("A", "B"):
        return 16 * point / max(float(np.linalg.norm(point)), 1e-9)
    return np.array([8.0, 8.0])


_TURNS = np.radians((0, 90, -90, 180, 45, -45, 135, -135))
"""Directions a point's name tries, turned from its first one, in order."""


def _clear_point_names(ax: Axes) -> None:
    """Move the names of A, B, T, C1 and C2 (:func:`draw_points`) round their points
    until none overlaps another text of ``ax``, such as a handle's name that the dragon
    drew there; a name stays on its first side if no side is clear. Call it once the
    figure is complete (:func:`dragon_lib.viz.labels.clear_after_layout`)."""

    def places(label):
        first = _first_offset(label.get_gid().split()[0], np.asarray(label.xy))
        for turn in _TURNS:
            c, s = math.cos(turn), math.sin(turn)
            yield (c * first[0] - s * first[1], s * first[0] + c * first[1]), None, None

    names = [t for t in ax.texts if str(t.get_gid()).endswith(" label")]
    clear_after_layout(ax, names, places, pad_pt=style.LABEL_BOX_PAD * style.TEXT_PT)


def draw_construction(
    ax: Axes,
    path: UTurnPath | None = None,
    *,
    motion: Motion | None = None,
    index: int = 0,
    space_radius_m: float = TURN_RADIUS_M,
    extent_m: float | None = None,
    labels: bool = True,
    legend: bool = True,
    clear_names: bool = True,
) -> Axes:
    """The S-curve's construction on ``ax``: :func:`draw_path`, the benches of ``motion``
    at ``index`` if given, :func:`draw_points` (their names moved clear of the handles'
    names), a square window and a title with the radii and the length; parameters as
    in :func:`plot_construction`. ``clear_names=False`` leaves the names where they are
    first put, for a caller that adds text and clears them itself once it is done (each
    clearing lays the figure out: a tenth of a second)."""
    path = UTurnPath() if path is None else path
    half = 1.45 * max(space_radius_m, path.turn_radius_m) if extent_m is None else extent_m
    draw_path(ax, path, space_radius_m=space_radius_m)
    if motion is not None:
        plot_dragon(motion, index, ax=ax, show_spiral=False, highlight=(0,), legend=False)
    draw_points(ax, path, labels=labels)
    r1, r2 = path.radii
    _square(
        ax,
        half,
        f"k = {path.ratio:g}, R = {path.turn_radius_m:g} m: r$_1$ = {r1:.3f} m, "
        f"r$_2$ = {r2:.3f} m, S-curve {path.length:.3f} m",
    )
    if legend:
        ax.legend(
            loc="upper center",
            bbox_to_anchor=(0.5, -0.09),
            ncols=3,
            fontsize=style.LABEL_PT,
            frameon=False,
        )
    if clear_names:
        _clear_point_names(ax)
    return ax


def plot_construction(
    path: UTurnPath | None = None,
    *,
    ax: Axes | None = None,
    motion: Motion | None = None,
    index: int = 0,
    space_radius_m: float = TURN_RADIUS_M,
    extent_m: float | None = None,
    labels: bool = True,
    legend: bool = True,
) -> Figure:
    """The S-curve's construction: disc, both spirals, A, B, the arcs, C1, C2, T.

    Parameters
    ----------
    path : UTurnPath, optional
        The path (default: the contest's, ``UTurnPath()``: pitch 1.7 m, R = 4.5 m, k = 2).
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new figure ``style.WIDGET_IN`` wide if omitted.
    motion : Motion, optional
        A :func:`dragon_lib.u_turn` result on this path: its benches at ``index`` are
        drawn over the construction (:func:`dragon_lib.viz.dragon.plot_dragon`).
    index : int
        Which moment of ``motion``.
    space_radius_m : float
        Radius of the U-turn space, drawn dashed, m (the contest's 4.5).
    extent_m : float, optional
        Half the side of the square window, m (default: 1.45 times the larger of
        ``space_radius_m`` and the entry radius).
    labels : bool
        Label the points and draw the radii to the tangent points.
    legend : bool
        Add a legend below the axes.

    Returns
    -------
    matplotlib.figure.Figure
        Lines with gids ``"coil-in"``, ``"arc 1"``, ``"arc 2"``, ``"coil-out"`` (the four
        pieces, in the direction of travel); markers with gids ``"A"``, ``"B"``, ``"T"``,
        ``"C1"``, ``"C2"`` at :attr:`UTurnPath.points`; an arrowhead on each piece
        pointing the way the dragon moves.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``), and by
    :func:`plot_u_turn_moment` and :func:`u_turn_explorer`. The panel:
    :func:`draw_construction`.
    """
    ax = style.axes(ax, (style.WIDGET_IN, 1.06 * style.WIDGET_IN))
    kw = {"space_radius_m": space_radius_m, "extent_m": extent_m, "labels": labels}
    draw_construction(ax, path, motion=motion, index=index, legend=legend, **kw)
    return ax.figure


# --- one construction, many ratios ----------------------------------------------------------


def draw_ratio_family(
    ax: Axes,
    ratios: Sequence[float] = (0.5, 1.0, 2.0, 4.0),
    *,
    pitch: float = U_TURN_PITCH_M,
    turn_radius: float = TURN_RADIUS_M,
) -> Axes:
    """The S-curves of several ratios between the same A and B: one line per ratio
    (labelled ``"k = ..."``, its T dotted), A and B marked, the entry circle dashed; the
    legend outside the axes, on the right (inside, it would cover the curves near A)."""
    colours = mpl.colormaps[style.SERIES_CMAP](np.linspace(0.0, 0.85, len(ratios)))
    ax.add_patch(Circle((0, 0), turn_radius, fill=False, ec=style.DISC, ls="--", lw=1.0))
    for k, colour in zip(ratios, colours, strict=True):
        path = UTurnPath(pitch, turn_radius, float(k))
        q = np.linspace(0.0, 2 * path.turn_angle, 400)
        ax.plot(*path.position(q).T, color=colour, lw=1.8, label=f"k = {k:g}")
        ax.plot(*path.points["T"], "o", ms=4, color=colour)
    pts = UTurnPath(pitch, turn_radius, 1.0).points
    for name in ("A", "B"):
        ax.plot(*pts[name], "o", ms=7, mfc=style.PAPER, mec=style.CURVE, mew=1.5, zorder=5)
        out = pts[name] / np.linalg.norm(pts[name])
        ax.annotate(
            name, pts[name], tuple(14 * out), textcoords="offset points", ha="center", va="center"
        )
    _square(ax, 1.25 * turn_radius, "Same A and B, same tangents, different ratios")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=style.LABEL_PT)
    return ax


def draw_arc_lengths(
    ax: Axes,
    *,
    pitch: float = U_TURN_PITCH_M,
    turn_radius: float = TURN_RADIUS_M,
    k_range: tuple[float, float] = (0.2, 8.0),
) -> Axes:
    """The lengths of arc 1, arc 2 and the S-curve (lines so labelled), m, against the
    ratio k over ``k_range`` (log scale)."""
    k = np.geomspace(*k_range, 200)
    arcs = np.array([UTurnPath(pitch, turn_radius, float(x)).arc_lengths for x in k])
    ax.plot(k, arcs[:, 0], color=style.PIECES["arc 1"], lw=1.6, label="arc 1")
    ax.plot(k, arcs[:, 1], color=style.PIECES["arc 2"], lw=1.6, label="arc 2")
    ax.plot(k, arcs.sum(axis=1), color=style.CURVE, lw=2.2, label="S-curve")
    ax.set_xscale("log")
    ax.set_xticks([t for t in (0.2, 0.5, 1, 2, 5, 10) if k_range[0] <= t <= k_range[1]])
    ax.xaxis.set_major_formatter(mpl.ticker.FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(mpl.ticker.NullFormatter())
    ax.set_xlabel("ratio k = r$_1$ / r$_2$")
    ax.set_ylabel("length (m)")
    ax.set_ylim(0, 1.1 * float(arcs.sum(axis=1).max()))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=style.LABEL_PT, loc="center right")
    ax.set_title("The two arcs share the length; the total stays", fontsize=style.TEXT_PT)
    return ax


def plot_ratio_family(
    ratios: Sequence[float] = (0.5, 1.0, 2.0, 4.0),
    *,
    pitch: float = U_TURN_PITCH_M,
    turn_radius: float = TURN_RADIUS_M,
    k_range: tuple[float, float] = (0.2, 8.0),
) -> Figure:
    """S-curves with different radius ratios between the same two points, and their lengths.

    Parameters
    ----------
    ratios : sequence of float
        Ratios :math:`k = r_1/r_2` whose S-curves are drawn (top).
    pitch, turn_radius : float
        The spirals' pitch and the entry radius, m.
    k_range : (float, float)
        Range of the ratio in the bottom panel (log scale).

    Returns
    -------
    matplotlib.figure.Figure
        The column's width, the panels stacked. Top (:func:`draw_ratio_family`): the
        S-curves, one line per ratio labelled ``"k = ..."``, between the same :math:`A`
        and :math:`B` (marked). Bottom (:func:`draw_arc_lengths`): the lengths of arc 1
        (``"arc 1"``), of arc 2 (``"arc 2"``) and of the whole S-curve (``"S-curve"``)
        against :math:`k`, m.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    fig, (ax, ax_len) = plt.subplots(
        2, 1, figsize=style.figsize(7.4), height_ratios=(1.5, 1), layout="constrained"
    )
    draw_ratio_family(ax, ratios, pitch=pitch, turn_radius=turn_radius)
    draw_arc_lengths(ax_len, pitch=pitch, turn_radius=turn_radius, k_range=k_range)
    return fig


# --- entering deeper: what it buys and what it costs ----------------------------------------


def _mark_entry(
    ax: Axes, x_m: tuple[float, float], broken_m: float, contest_m: float, loc: str
) -> Axes:
    """Shade the radii without a continuous motion (up to ``broken_m``), mark the
    contest's radius, set the radius range ``x_m`` (m), grid and legend."""
    ax.axvspan(x_m[0], broken_m, color=style.BROKEN, alpha=0.18, lw=0,
               label="no continuous motion")  # fmt: skip
    ax.axvline(contest_m, color=style.DISC, lw=1.0, ls="-.", label="contest")
    ax.grid(alpha=0.3)
    ax.set_xlim(*x_m)
    ax.legend(fontsize=style.SMALL_PT, loc=loc)
    return ax


def draw_entry_length(
    ax: Axes,
    radius_range_m: tuple[float, float],
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
) -> Axes:
    """Panel (a): the S-curve's length against the entry radius (line ``"S-curve
    length"``), m, and half a circle of that radius (dashed)."""
    dense = np.linspace(*radius_range_m, 200)
    length = [UTurnPath(pitch, float(r), ratio).length for r in dense]
    ax.plot(dense, length, color=style.CURVE, lw=1.8, label="S-curve length")
    ax.plot(dense, math.pi * dense, color=style.GUIDE, lw=1.0, ls="--", label="πR (half a circle)")
    ax.set_ylabel("length (m)")
    ax.set_title(
        "(a) What entering deeper buys: a shorter S-curve", loc="left", fontsize=style.TEXT_PT
    )
    return ax


def draw_entry_separation(
    ax: Axes,
    radii: Sequence[float],
    separations: Sequence[SampledSeparation],
    bounded: Sequence[tuple[float, UTurnClearance]] = (),
) -> Axes:
    """Panel (b): the smallest sampled separation against the entry radius (line
    ``"sampled"``), cm, and each whole-motion clearance (:func:`dragon_lib.u_turn_clearance`)
    as its value with a bar down to its lower bound."""
    value = np.array([s.value_m for s in separations])
    ax.plot(radii, 100 * value, "o-", color=style.CLEARANCE, ms=4, lw=1.3, label="sampled")
    ax.axhline(0, color=style.GUIDE, lw=0.8)
    for r, c in bounded:
        ax.plot([r, r], [100 * c.lower_bound_m, 100 * c.value_m], color=style.CLEAR, lw=2.2)
        ax.plot(r, 100 * c.value_m, "s", color=style.CLEAR, ms=6)
    if bounded:
        ax.plot([], [], "s-", color=style.CLEAR, label="whole motion: value and lower bound")
    ax.set_ylabel("smallest separation (cm)")
    ax.set_title(
        "(b) Cost 1: how close two non-adjacent benches come (sampled)",
        loc="left",
        fontsize=style.TEXT_PT,
    )
    ax.set_xlabel("entry radius R (m)")
    return ax


def draw_entry_peaks(
    ax: Axes,
    head_peaks: tuple[Sequence[float], Sequence[float]],
    dragon_peaks: tuple[Sequence[float], Sequence[float]] = ((), ()),
) -> Axes:
    """Panel (c): the peak handle speed over the head's against the entry radius, log
    scale: ``head_peaks`` as a line (``"head bench"``), ``dragon_peaks`` as dots
    (``"whole dragon"``); each a pair (radii in m, ratios)."""
    hr, hv = (np.asarray(x, float) for x in head_peaks)
    order = np.argsort(hr)
    ax.plot(hr[order], hv[order], ".-", color=style.HEAD, lw=1.3, ms=4, label="head bench")
    dr, dv = (np.asarray(x, float) for x in dragon_peaks)
    if dr.size:
        ax.plot(dr, dv, "o", color=style.CURVE, ms=6, mfc=style.PAPER, mew=1.5,
                label="whole dragon")  # fmt: skip
    ax.set_yscale("log")
    for axis_set in (ax.yaxis.set_major_formatter, ax.yaxis.set_minor_formatter):
        axis_set(mpl.ticker.LogFormatter(labelOnlyBase=False))  # 30, not 3 x 10^1
    ax.set_ylabel("fastest handle / head speed")
    ax.set_xlabel("entry radius R (m)")
    ax.set_title(
        "(c) Cost 2: the peak handle speed, per unit of head speed",
        loc="left",
        fontsize=style.TEXT_PT,
    )
    return ax


def plot_deeper_entry(
    separations: Sequence[SampledSeparation],
    radii: Sequence[float],
    *,
    break_bracket: tuple[float, float],
    head_peaks: tuple[Sequence[float], Sequence[float]],
    dragon_peaks: tuple[Sequence[float], Sequence[float]] = ((), ()),
    bounded: Sequence[tuple[float, UTurnClearance]] = (),
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    contest_radius_m: float = TURN_RADIUS_M,
) -> Figure:
    """What entering deeper buys (a shorter S-curve) and costs, against the entry radius.

    Parameters
    ----------
    separations : sequence of SampledSeparation
        One per radius in ``radii`` (:func:`dragon_lib.uturn.sampled_separation`).
    radii : sequence of float
        Entry radii, m.
    break_bracket : (float, float)
        :func:`dragon_lib.uturn.chain_break_radius`: below it the chain has no continuous
        motion (shaded).
    head_peaks : (radii, ratios)
        :func:`dragon_lib.uturn.head_peak_ratios` at radii above the bracket.
    dragon_peaks : (radii, ratios)
        Peak ratios of the whole dragon (:func:`dragon_lib.max_head_speed`), drawn as dots.
    bounded : sequence of (radius, UTurnClearance)
        Whole-motion clearances bounded between samples
        (:func:`dragon_lib.uturn.u_turn_clearance`), drawn as the value with a bar down to
        the lower bound.
    pitch, ratio : float
        The path.
    contest_radius_m : float
        The contest's entry radius, marked by a vertical line, m.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels sharing the radius axis: (a) the S-curve's length, m (line
        ``"S-curve length"``, :func:`draw_entry_length`); (b) the smallest sampled
        separation, cm (line ``"sampled"``, :func:`draw_entry_separation`); (c) the peak
        speed ratio (log scale; line ``"head bench"``, dots ``"whole dragon"``,
        :func:`draw_entry_peaks`). Radii below the bracket are shaded grey.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    radii = np.asarray(radii, float)
    lo_r = min(float(radii.min()), break_bracket[0])
    hi_r = max(float(radii.max()), contest_radius_m) + 0.1  # the contest line off the frame
    fig = plt.figure(figsize=style.figsize(9.6), layout="constrained")
    ax_l = fig.add_subplot(3, 1, 1)
    ax_s = fig.add_subplot(3, 1, 2, sharex=ax_l)
    ax_v = fig.add_subplot(3, 1, 3)
    draw_entry_length(ax_l, (lo_r, hi_r), pitch=pitch, ratio=ratio)
    draw_entry_separation(ax_s, radii, separations, bounded)
    draw_entry_peaks(ax_v, head_peaks, dragon_peaks)
    peak_r = float(np.max(head_peaks[0]))
    v_lo = break_bracket[0] - 0.25 * (peak_r - break_bracket[0])
    for ax, x_m, loc in (
        (ax_l, (lo_r, hi_r), "upper left"),
        (ax_s, (lo_r, hi_r), "upper left"),
        (ax_v, (v_lo, max(peak_r, contest_radius_m) + 0.05), "upper right"),
    ):
        _mark_entry(ax, x_m, break_bracket[1], contest_radius_m, loc)
    return fig


# --- why the chain breaks -------------------------------------------------------------------


def draw_benches(
    ax: Axes,
    corners: np.ndarray,
    *,
    alpha: float | None = None,
    lw: float = 0.6,
    zorder: float = 3,
) -> PolyCollection:
    """Bench outlines ``corners`` (n, 4, 2), m, the first (the head bench) red, the others
    gold; returns the collection (an animation updates its vertices)."""
    benches = PolyCollection(
        corners,
        facecolors=[style.HEAD] + [style.BODY] * (len(corners) - 1),
        edgecolors=style.EDGE,
        linewidths=lw,
        alpha=alpha,
        zorder=zorder,
    )
    ax.add_collection(benches)
    return benches


def draw_handle_tracks(
    ax: Axes,
    turn_radius: float,
    handle: int,
    *,
    compare: Sequence[float] = (),
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
) -> Axes:
    """Where ``handle`` is along the path as the head moves on, m from A, one dotted line
    per entry radius (labelled ``"R = ... m"``; :func:`dragon_lib.uturn.handle_track`):
    the radii ``compare`` in the family's colours, then ``turn_radius`` in red."""
    colours = mpl.colormaps[style.SERIES_CMAP](np.linspace(0.0, 0.7, len(compare)))
    for r, colour in [*zip(compare, colours, strict=True), (turn_radius, style.HEAD)]:
        s, arc = handle_track(float(r), handle, pitch=pitch, ratio=ratio, dragon=dragon)
        ax.plot(s, arc, ".", ms=1.5, color=colour, label=f"R = {r:g} m")
    ax.axhline(0, color=style.GUIDE, lw=0.7)
    ax.set_xlabel("head's arc length from A (m)")
    name = "the head bench's rear handle" if handle == 1 else f"handle {handle}"
    ax.set_ylabel(f"{name}:\narc length from A (m)")
    ax.set_title(f"Where {name} is, as the head moves on", fontsize=style.TEXT_PT)
    ax.legend(fontsize=style.LABEL_PT, markerscale=6, loc="upper left")
    ax.grid(alpha=0.3)
    return ax


def draw_jump(
    ax: Axes,
    jump: ChainJump,
    turn_radius: float,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
) -> Axes:
    """The benches just before (faint) and just after ``jump``, the circle of one spacing
    about the handle ahead of the one that leaps (gid ``"reach"``), an arrow along the
    leap and the path, zoomed on that circle."""
    h = jump.handle
    path = UTurnPath(pitch, turn_radius, ratio)
    kw = {"pitch": pitch, "ratio": ratio, "turn_radius": turn_radius, "dragon": dragon}
    m = u_turn(np.array(jump.head_arc_m), **kw, allow_leaps=True)
    draw_pieces(ax, path, 1.0, lw=1.5, zorder=1)
    for k, alpha in ((0, 0.35), (1, 1.0)):
        draw_benches(ax, bench_outlines(m.xy[k], dragon), alpha=alpha)
        ax.plot(*m.xy[k].T, "o", color=style.CURVE, ms=3.5, alpha=alpha, zorder=4)
    d = float(dragon.spacings_m[h - 1])
    centre = m.xy[1, h - 1]
    ax.add_patch(
        Circle(centre, d, fill=False, ec=style.CURVE, ls="--", lw=0.9, zorder=2, gid="reach")
    )
    leap = {"arrowstyle": "-|>", "color": style.CURVE, "lw": 1.2}
    ax.annotate("", m.xy[1, h], m.xy[0, h], arrowprops=leap, zorder=6)
    _square(ax, 1.25 * d)
    ax.set_xlim(centre[0] - 1.25 * d, centre[0] + 1.25 * d)
    ax.set_ylim(centre[1] - 1.25 * d, centre[1] + 1.25 * d)
    ds_head = jump.head_arc_m[1] - jump.head_arc_m[0]
    ds_handle = jump.handle_arc_m[1] - jump.handle_arc_m[0]
    ax.set_title(
        f"R = {turn_radius:g} m: the head moves {100 * ds_head:.1f} cm, "
        f"its rear handle {ds_handle:.2f} m",
        fontsize=style.TEXT_PT,
    )
    return ax


def plot_chain_break(
    turn_radius: float = 4.2,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    compare: Sequence[float] = (TURN_RADIUS_M,),
    dragon: Dragon = HEAD_BENCH,
    step_m: float = 0.002,
) -> Figure:
    """Why the chain breaks when the arcs get too tight for the head bench.

    Parameters
    ----------
    turn_radius : float
        An entry radius at which the chain jumps (:func:`dragon_lib.uturn.chain_jump` is
        not ``None``), m.
    pitch, ratio, dragon, step_m
        As in :func:`dragon_lib.uturn.chain_jump`.
    compare : sequence of float
        Entry radii at which the chain moves continuously, drawn in the top panel too.

    Returns
    -------
    matplotlib.figure.Figure
        The column's width, the panels stacked. Top (:func:`draw_handle_tracks`): the
        arc length of the jumping handle along the path against the head's, one line per
        radius (labelled ``"R = ... m"``), relative to the S-curve's start. Bottom
        (:func:`draw_jump`): the front benches just before (faint) and just after the
        jump, the circle of radius one handle spacing about the head's front handle (gid
        ``"reach"``), and the path.

    Raises
    ------
    ValueError
        If the chain does not jump at ``turn_radius``.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    jump = chain_jump(turn_radius, pitch=pitch, ratio=ratio, dragon=dragon, step_m=step_m)
    if jump is None:
        raise invalid(
            "turn_radius", turn_radius, "a radius where the chain jumps (chain_jump)", "m"
        )
    fig, (ax, view) = plt.subplots(
        2, 1, figsize=style.figsize(8.4), height_ratios=(1, 1.3), layout="constrained"
    )
    kw = {"pitch": pitch, "ratio": ratio, "dragon": dragon}
    draw_handle_tracks(ax, turn_radius, jump.handle, compare=compare, **kw)
    draw_jump(view, jump, turn_radius, **kw)
    return fig


# --- the dragon in the U-turn --------------------------------------------------------------


_BROKEN_WORDS = (  # narrower than the window: as wide, it would narrow it
    "Not reachable: the S-curve is too tight for the benches\n"
    "(chain_breaks); some handle leaps along the path at some\n"
    "moment, so no continuous motion leads here. The picture\n"
    "is the nearest point one spacing behind."
)
_BROKEN_STYLE = {
    "ha": "center",
    "fontsize": style.LABEL_PT,
    "linespacing": 1.2,  # fixed (matplotlib's "normal" fits each line's letters): blank
    # lines are then exactly as tall as the warning's, and a blank note keeps its place
    "color": style.WARNING,
    "bbox": {"boxstyle": "round", "fc": style.PAPER, "ec": style.WARNING, "alpha": 0.9},
    "zorder": 10,
    "gid": "broken",
}


def draw_u_turn_moment(
    ax: Axes,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    t_s: float = 10.0,
    *,
    pitch: float = U_TURN_PITCH_M,
    dragon: Dragon = CONTEST_DRAGON,
    space_radius_m: float = TURN_RADIUS_M,
    extent_m: float = 7.0,
    keep_place: bool = True,
) -> Axes:
    """:func:`draw_construction` with the dragon at ``t_s``; the title adds the closest
    pair and the fastest handle, or, if the state is unreachable
    (:func:`dragon_lib.uturn.chain_breaks`), that none is measured, and a red warning
    (text gid ``"broken"``) under the legend says why.
    Over the window it would hide A, B or a bench's name. With ``keep_place``, a
    reachable state has as many blank lines there, so that the window stays where it is
    as the widget's sliders go from reachable states to unreachable ones. Parameters as
    in :func:`plot_u_turn_moment`."""
    path = UTurnPath(pitch, turn_radius, ratio)
    motion = u_turn(
        [t_s], pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon, allow_leaps=True
    )
    draw_construction(
        ax,
        path,
        motion=motion,
        space_radius_m=space_radius_m,
        extent_m=extent_m,
        clear_names=False,  # cleared below, once the title and the note are there
    )
    broken = chain_breaks(turn_radius, pitch=pitch, ratio=ratio, dragon=dragon)
    if broken:  # no dance to measure: a handle leaps somewhere on this S-curve
        measured = "no clearance or speed measured:\nthe model does not describe this dance"
    else:
        g, i, j = min_separation(bench_boxes(motion.xy, dragon), 0.5)
        fastest = int(np.argmax(motion.speed[0]))
        if i[0] < 0:
            closest = "no two non-adjacent benches within 50 cm"
        else:
            closest = f"closest: benches {i[0]} and {j[0]}, {100 * g[0]:.1f} cm apart"
        measured = (
            f"{closest}\nfastest handle: "
            f"{dragon.handle_names()[fastest]}, {motion.speed[0, fastest]:.3f} m/s"
        )
    ax.set_title(f"{ax.get_title()}\nt = {t_s:g} s: {measured}", fontsize=style.LABEL_PT)
    if not (broken or keep_place):
        _clear_point_names(ax)  # now that the title has moved the window
        return ax
    note = ax.annotate(
        _BROKEN_WORDS if broken else "\n" * _BROKEN_WORDS.count("\n"),
        (0.5, 0.0),
        xycoords=ax.get_legend(),
        xytext=(0.0, -0.5 * style.LABEL_PT),
        textcoords="offset points",
        va="top",
        **_BROKEN_STYLE,
    )
    if not broken:  # as many blank lines: the window stays where it is in every state
        note.set_gid(None)
        note.get_bbox_patch().set(fc="none", ec="none")
    _clear_point_names(ax)  # now that the title and the note have moved the window
    return ax


def plot_u_turn_moment(
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    t_s: float = 10.0,
    *,
    pitch: float = U_TURN_PITCH_M,
    dragon: Dragon = CONTEST_DRAGON,
    space_radius_m: float = TURN_RADIUS_M,
    extent_m: float = 7.0,
    keep_place: bool = True,
    ax: Axes | None = None,
) -> Figure:
    """The construction for ``(ratio, turn_radius)`` with the dragon at time ``t_s``.

    Parameters
    ----------
    ratio, turn_radius, pitch, dragon
        The path and the dragon, as in :func:`dragon_lib.u_turn` (head speed 1 m/s).
    t_s : float
        The moment, s (0: the head at A).
    space_radius_m, extent_m : float
        As in :func:`plot_construction`, m.
    keep_place : bool
        Keep the warning's place blank when the state is reachable (the widget's
        states: the window does not move from one to another); False: no blank space.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new figure ``style.WIDGET_IN`` wide if omitted (as tall as
        :func:`plot_construction`'s, and the warning's place).

    Returns
    -------
    matplotlib.figure.Figure
        :func:`plot_construction` with the benches; the title adds the time, the
        smallest separation of two non-adjacent benches then (cm, and the pair) and the
        fastest handle's speed, m/s. If :func:`dragon_lib.uturn.chain_breaks`, a red
        warning (text gid ``"broken"``) under the legend says that the state cannot be
        reached by a continuous motion.
        A new figure with ``keep_place`` (the widget's) has its panel where
        ``_STATE_BOX`` puts it, in every state; another new figure is laid out once,
        its point names placed for that layout, which is then kept
        (:func:`dragon_lib.viz.labels.fix_layout`).

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``), statically and behind the
    sliders of :func:`u_turn_explorer`. The panel: :func:`draw_u_turn_moment`.
    """
    note_in = 0.0
    if keep_place or chain_breaks(turn_radius, pitch=pitch, ratio=ratio, dragon=dragon):
        lines = _BROKEN_WORDS.count("\n") + 1
        note_in = (lines * _BROKEN_STYLE["linespacing"] + 1) * style.LABEL_PT / 72.0  # + gap
    new = ax is None
    size = (style.WIDGET_IN, 1.06 * style.WIDGET_IN + note_in)
    if new and keep_place:  # the widget's states: one fixed panel, no layout each
        ax = plt.figure(figsize=(size[0], size[1] + _STATE_ROOM_IN)).add_axes(_STATE_BOX)
    else:
        ax = style.axes(ax, size)
    kw = {"pitch": pitch, "dragon": dragon, "space_radius_m": space_radius_m}
    draw_u_turn_moment(ax, ratio, turn_radius, t_s, extent_m=extent_m, keep_place=keep_place, **kw)
    if new:  # laid out when the names were cleared: drawn as it is
        fix_layout(ax.figure)
    return ax.figure


# The widget's panel, (left, bottom, width, height) as fractions of its figure: the
# same in every state (its titles have the same lines, its ticks the same window), so
# fixed, and no state pays for a layout (40 % of its drawing time). The figure is
# 0.3 in taller than the other new ones (6.5 by 7.9 in with the warning's place), the
# panel as large as a constrained layout made it: that layout, which does not converge
# here (the warning hangs from the legend it moves), cut off the first of the title's
# three lines in every state, and the warning's last line; tested: every text inside.
_STATE_ROOM_IN = 0.3
_STATE_BOX = (0.0843, 0.2200, 0.9093, 0.7083)


def draw_pair(
    ax: Axes, xy: np.ndarray, benches: tuple[int, int], dragon: Dragon = CONTEST_DRAGON
) -> Axes:
    """The two ``benches`` of the handle positions ``xy`` (n_handles, 2), m, filled red and
    blue (``style.PAIR``), over whatever is drawn."""
    corners = bench_outlines(xy, dragon)[list(benches)]
    ax.add_collection(
        PolyCollection(
            corners, facecolors=style.PAIR, edgecolors=style.EDGE, linewidths=0.6, zorder=5
        )
    )
    return ax


def plot_closest_approach(
    clearance: UTurnClearance,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
) -> Figure:
    """The moment of the closest approach of two benches during the U-turn.

    Parameters
    ----------
    clearance : UTurnClearance
        From :func:`dragon_lib.uturn.u_turn_clearance` with the same path and dragon.
    pitch, ratio, turn_radius, dragon
        The path and the dragon (head speed 1 m/s, so the moment is ``head_arc_m`` s).

    Returns
    -------
    matplotlib.figure.Figure
        The column's width, the panels stacked. Top: :func:`draw_construction` with the
        dragon then, the pair in red and blue (:func:`draw_pair`). Bottom:
        :func:`dragon_lib.viz.stopping.plot_contact` of the pair, with the path's pieces
        drawn too.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    path = UTurnPath(pitch, turn_radius, ratio)
    motion = u_turn(
        [clearance.head_arc_m], pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon
    )
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=style.figsize(11.0), layout="constrained")
    draw_construction(ax, path, motion=motion, labels=False, legend=False, extent_m=7.5)
    draw_pair(ax, motion.xy[0], clearance.benches, dragon)
    ax.set_title(f"Closest approach: t = {clearance.head_arc_m:g} s", fontsize=style.TEXT_PT)
    plot_contact(motion, 0, pair=clearance.benches, ax=zoom)
    draw_pieces(zoom, path, lw=0.8, alpha=0.6, zorder=1)
    return fig


def animate_u_turn(
    times: Sequence[float],
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
    space_radius_m: float = TURN_RADIUS_M,
    extent_m: float = 7.0,
    dpi: int = style.ANIMATION_DPI,
    figsize_in: float = 3.75,
    interval_ms: int = 150,
    frame_format: str = "jpeg",
) -> CoilInAnimation:
    """The dragon through the U-turn, one frame per moment, zoomed on the U-turn space.

    Parameters
    ----------
    times : sequence of float
        The moments, s (0: the head at A; head speed 1 m/s).
    pitch, ratio, turn_radius, dragon
        The path and the dragon, as in :func:`dragon_lib.u_turn`.
    space_radius_m, extent_m : float
        The U-turn space drawn, and half the side of the window, m.
    dpi, figsize_in, interval_ms, frame_format
        As in :func:`dragon_lib.viz.coiling.animate_coil_in`. The defaults make frames of
        360 x 360 px, no larger than the 5.5 in at 66 dpi they were (JPEG: 40 frames make
        about 1.6 MB of jshtml, and a page's budget is tight), with their text drawn at
        ``style.ANIMATION_DPI``: 10 pt is 13 px.

    Returns
    -------
    CoilInAnimation
        A ``FuncAnimation``; ``.to_jshtml()`` gives a self-contained player. Each frame
        draws the path (:func:`draw_path`: pieces coloured, arrows), the benches
        (:func:`draw_benches`: the head red) and the head's trail from the first frame;
        the title gives the time. The figure is closed.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    times = np.asarray(times, float)
    path = UTurnPath(pitch, turn_radius, ratio)
    motion = u_turn(times, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    corners = bench_outlines(motion.xy, dragon)
    fig, ax = plt.subplots(figsize=(figsize_in, figsize_in), dpi=dpi, layout="constrained")
    draw_path(ax, path, space_radius_m=space_radius_m, lw=1.2)
    for name in ("A", "B"):
        ax.plot(*path.points[name], "o", ms=5, mfc=style.PAPER, mec=style.CURVE, zorder=6)
    benches = draw_benches(ax, corners[0], lw=0.3, zorder=2)
    (trail,) = ax.plot([], [], color=style.HEAD, lw=1.2, alpha=0.8, zorder=3)
    _square(ax, extent_m)
    title = ax.set_title("")

    def draw(k: int):
        benches.set_verts(corners[k])
        covered = np.linspace(motion.theta[0, 0], motion.theta[k, 0], 400)
        trail.set_data(*path.position(covered).T)
        title.set_text(f"The U-turn: t = {times[k]:.1f} s")
        return benches, trail, title

    draw(0)
    return closed_animation(fig, draw, range(times.size), interval_ms, frame_format)


def u_turn_explorer(
    *,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    t_s: float = 10.0,
    ratio_grid: tuple[float, float, float] = (1.0, 3.0, 1.0),
    radius_grid: tuple[float, float, float] = (3.5, 5.5, 1.0),
    time_grid: tuple[float, float, float] = (-10.0, 40.0, 10.0),
    pitch: float = U_TURN_PITCH_M,
    dragon: Dragon = CONTEST_DRAGON,
) -> Explorer:
    """Sliders for the ratio k, the entry radius R and the time, over :func:`plot_u_turn_moment`.

    Parameters
    ----------
    ratio, turn_radius, t_s : float
        The sliders' first values (k; R in m; t in s), each the nearest grid value.
    ratio_grid, radius_grid, time_grid : (float, float, float)
        Each slider's grid as (first, last, step); the radius at which the chain breaks
        for the contest's ratio (:func:`dragon_lib.uturn.chain_break_radius`) is added to
        the radius grid when it falls inside. 72 states by default (about 18 s).
    pitch, dragon
        As in :func:`dragon_lib.u_turn`.

    Returns
    -------
    Explorer
        :func:`dragon_lib.viz.widgets.explorer`; ``.kwargs_widgets``: the ratio, radius
        and time sliders.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``), after the static figure of the
    same function, and in chapter "For the classroom".
    """

    def figure(ratio: float, turn_radius: float, t_s: float) -> Figure:
        return plot_u_turn_moment(ratio, turn_radius, t_s, pitch=pitch, dragon=dragon)

    r_break = chain_break_radius(pitch=pitch, ratio=RATIO, dragon=dragon)
    grids = {
        "ratio": grid("ratio k = r1/r2", *ratio_grid, start=ratio, fmt=".1f", name="k"),
        "turn_radius": grid(
            "entry radius R (m)",
            *radius_grid,
            start=turn_radius,
            marks={f"R* for k = {RATIO:g}": r_break},
            fmt=".3f",
            unit="m",
            name="R",
            clip=True,
        ),
        "t_s": grid("time t (s)", *time_grid, start=t_s, fmt="g", unit="s", name="t"),
    }
    return explorer(figure, grids, name="u-turn", key=(pitch, dragon))
