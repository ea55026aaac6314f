"""Figures and a widget for question 5: how fast the head can go through the U-turn.

Every figure draws what :mod:`dragon_lib.head_speed` computes: each handle's speed over
the head's (:func:`~dragon_lib.head_speed.speed_ratios`), the speed factor of each bench
and their running product (:func:`~dragon_lib.head_speed.bench_factors`,
:func:`~dragon_lib.head_speed.factor_products`), the benches straddling the junctions
``A``, ``T``, ``B`` and their factors, and :func:`dragon_lib.max_head_speed`'s scan.

The figures are built from panels: each ``draw_*(ax, ...)`` draws one Axes and returns
it; each ``plot_*`` lays out its panels and returns the figure, and never shows or saves
it. :func:`speed_explorer` redraws :func:`plot_speed_state` with
:func:`dragon_lib.viz.widgets.explorer`. Used in chapter "How fast can the head go"
(``book/09_head_speed.md``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from ..coiling import Motion
from ..contest import MAX_HANDLE_SPEED_M_S, RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..head_speed import (
    JUNCTION_NAMES,
    JUNCTIONS,
    HeadSpeed,
    arc_2_diameter_m,
    at_head_speed,
    bench_angles_deg,
    bench_factors,
    factor_products,
    fastest_handles,
    head_arc_m,
    junction_arcs_m,
    junction_factors,
    largest_ratio,
    max_head_speed,
    ratio_motion,
    speed_ratios,
    straddling_benches,
)
from ..paths import UTurnPath
from ..uturn import u_turn
from ..validation import check_integer, check_positive
from . import style
from .coiling import plot_speed_profile
from .dragon import plot_dragon
from .labels import clear_after_layout, fix_layout
from .widgets import Explorer, explorer, grid

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "draw_arc_2_diameter",
    "draw_bench_factor_bars",
    "draw_dragon_in_s_curve",
    "draw_factor_product",
    "draw_handle_speeds",
    "draw_junction_factors",
    "draw_largest_ratio",
    "draw_peak_by_step",
    "draw_ratio_heat_map",
    "draw_ratio_profile_labels",
    "draw_s_curve",
    "draw_scan_samples",
    "draw_speed_vs_ratio",
    "draw_straddling_traces",
    "draw_tangent_arrows",
    "plot_bench_factors",
    "plot_junction_factors",
    "plot_ratio_map",
    "plot_ratio_profiles",
    "plot_scan_steps",
    "plot_speed_state",
    "plot_speed_vs_ratio",
    "speed_explorer",
]

_HEAD_SPACING_M = float(CONTEST_DRAGON.spacings_m[0])  # the head bench's handle spacing
_HANDLE_TICKS = (0, 2, 4, 6, 8, 10, 15, 20, 50, 100, 223)
_S_LABEL = "head's position s (m from the S-curve's start)"


def _mark_peak(ax: Axes, answer: HeadSpeed | None) -> None:
    """Star :func:`dragon_lib.max_head_speed`'s peak: the head's position, the ratio."""
    if answer is not None:
        ax.plot(
            answer.head_arc_m,
            answer.peak_ratio,
            "*",
            ms=15,
            mfc=style.PAPER,
            mec=style.INK,
            mew=1.3,
            zorder=6,
        )


def _handle_axis(ax: Axes, n_handles: int, label: str) -> None:
    """The handle index as x: linear to 20, then logarithmic."""
    ax.set_xscale("symlog", linthresh=20, linscale=1.5)
    ax.set_xlim(0, n_handles - 1)
    ax.set_xticks(list(_HANDLE_TICKS))
    ax.set_xticklabels([str(k) for k in _HANDLE_TICKS])
    ax.set_xlabel(label)


def _straddling_bands(ax: Axes, motion: Motion, index: int, *, labelled: bool = False) -> None:
    """A band over each bench straddling a junction at moment ``index``, in its colour."""
    dragon = motion.dragon
    for name, k in zip(JUNCTIONS, straddling_benches(motion)[index], strict=True):
        if k >= 0:
            label = {"label": f"{dragon.bench_name(k)} straddles {name}"} if labelled else {}
            ax.axvspan(k, k + 1, color=style.JUNCTIONS[name], alpha=0.3, lw=0, **label)


# --- the ratios over the whole motion -------------------------------------------------------


def draw_largest_ratio(ax: Axes, motion: Motion, answer: HeadSpeed | None = None) -> Axes:
    """The largest ratio over the handles against the head's position (first line).

    ``motion`` is a U-turn result at any head speed; ``answer``'s peak is starred.
    """
    ax.plot(head_arc_m(motion), speed_ratios(motion).max(axis=1), color=style.CURVE, lw=0.9)
    ax.axhline(1.0, color=style.GUIDE, lw=0.8, ls=":")
    _mark_peak(ax, answer)
    ax.grid(alpha=0.3)
    return ax


def _ratio_norm(motion: Motion) -> TwoSlopeNorm:
    """Colour scale of the ratios: white at 1, up to the largest ratio."""
    ratios = speed_ratios(motion)
    return TwoSlopeNorm(
        vcenter=1.0, vmin=min(float(ratios.min()), 0.99), vmax=float(ratios.max(axis=1).max())
    )


def draw_ratio_heat_map(ax: Axes, motion: Motion, *, norm: TwoSlopeNorm | None = None) -> Axes:
    """Every handle's speed over the head's: handle index against the head's position.

    An ``AxesImage`` with gid ``"ratios"`` of shape (n_handles, n), coloured with
    ``norm`` (default: white at 1, red above, blue below, up to the largest ratio).
    """
    s = head_arc_m(motion)
    n = motion.dragon.n_handles
    step = 0.5 * float(np.median(np.diff(s))) if s.size > 1 else 0.5
    image = ax.imshow(
        speed_ratios(motion).T,
        origin="lower",
        aspect="auto",
        interpolation="nearest",
        cmap=style.RATIO_CMAP,
        norm=_ratio_norm(motion) if norm is None else norm,
        extent=(s[0] - step, s[-1] + step, -0.5, n - 0.5),
    )
    image.set_gid("ratios")
    ax.set_xlabel(_S_LABEL)
    return ax


def draw_straddling_traces(
    ax: Axes, motion: Motion, answer: HeadSpeed | None = None, *, handles: int = 40
) -> Axes:
    """The bench straddling ``A``, ``T`` and ``B`` against the head's position.

    One line per junction (label :data:`~dragon_lib.head_speed.JUNCTION_NAMES`, y the
    bench's index + 0.5, NaN while none straddles it); y limited to the first ``handles``
    handles; ``answer``'s fastest handle starred.
    """
    s = head_arc_m(motion)
    across = straddling_benches(motion)
    for j, name in enumerate(JUNCTIONS):
        k = across[:, j].astype(float)
        k[k < 0] = np.nan
        ax.plot(s, k + 0.5, color=style.JUNCTIONS[name], lw=1.4, label=JUNCTION_NAMES[name])
    ax.set_ylim(-0.5, min(motion.dragon.n_handles, handles) - 0.5)
    ax.legend(title="the bench straddling", fontsize=style.SMALL_PT, loc="upper left")
    if answer is not None:
        ax.plot(
            answer.head_arc_m, answer.handle, "*", ms=14, mfc=style.PAPER, mec=style.INK, zorder=6
        )
    return ax


def plot_ratio_map(
    motion: Motion,
    answer: HeadSpeed | None = None,
    *,
    zoom_m: tuple[float, float] = (-5.0, 40.0),
) -> Figure:
    """Every handle's speed over the head's, against the head's position: the whole motion.

    Parameters
    ----------
    motion : Motion
        A U-turn result on a grid of moments (any head speed: the ratios are plotted).
    answer : HeadSpeed, optional
        :func:`dragon_lib.max_head_speed`'s result: its peak is starred.
    zoom_m : (float, float)
        The head positions of the zoom (the lower pair of panels), m.

    Returns
    -------
    matplotlib.figure.Figure
        Four panels stacked, the column's width (side by side, their text would be shown
        too small), in this order: the whole motion, :func:`draw_largest_ratio` above
        :func:`draw_ratio_heat_map` (white at 1, red above, blue below); then the same
        two zoomed on ``zoom_m``, with :func:`draw_straddling_traces`. Each pair shares
        its position axis; the two ratio panels share their ratio axis; one colour bar,
        at the bottom, serves both heat maps.
    """
    s = head_arc_m(motion)
    norm = _ratio_norm(motion)
    fig, axes = plt.subplots(
        4, 1, figsize=style.figsize(10.4), height_ratios=(1, 1.6, 1, 1.6), layout="constrained"
    )
    axes[1].sharex(axes[0])
    axes[3].sharex(axes[2])
    axes[2].sharey(axes[0])  # the heat maps do not share theirs: the whole motion shows
    # every handle, the zoom only the front of the dragon
    for top, (lo, hi) in zip((0, 2), ((float(s[0]), float(s[-1])), zoom_m), strict=True):
        draw_largest_ratio(axes[top], motion, answer).set_xlim(lo, hi)
        draw_ratio_heat_map(axes[top + 1], motion, norm=norm).set_xlim(lo, hi)
        axes[top].tick_params(labelbottom=False)
        axes[top].set_ylabel("largest ratio")
        axes[top + 1].set_ylabel("handle index (0 = head)")
    draw_straddling_traces(axes[3], motion, answer)
    axes[0].set_title("The whole motion")
    axes[2].set_title("Zoom: the front of the dragon through the S-curve")
    image = axes[3].get_images()[0]
    fig.colorbar(
        image, ax=axes[3], location="bottom", label="handle speed / head speed", shrink=0.6
    )
    return fig


def draw_ratio_profile_labels(
    ax: Axes, motion: Motion, indices: Sequence[int], *, peak_ratio: float | None = None
) -> Axes:
    """Label a speed profile of the ratios with the head's positions; draw the peak ratio.

    ``ax`` holds one line per moment of ``indices`` (in that order), as
    :func:`dragon_lib.viz.coiling.plot_speed_profile` draws them; ``peak_ratio``, the
    largest ratio of the whole motion, becomes a dotted line.
    """
    s = head_arc_m(motion)
    for line, i in zip(ax.get_lines(), indices, strict=True):
        line.set_label(f"head at s = {s[i]:.2f} m")
    if peak_ratio is not None:
        ax.axhline(peak_ratio, color=style.INK, lw=0.9, ls=":", label="largest ratio")
    ax.legend(fontsize=style.SMALL_PT, loc="lower right", ncols=2)
    ax.set_ylabel("handle speed / head speed")
    ax.set_title("Speeds along the dragon, as multiples of the head's speed")
    return ax


def plot_ratio_profiles(
    motion: Motion,
    indices: Sequence[int],
    *,
    peak_ratio: float | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Each handle's speed over the head's, along the body, at a few moments.

    Parameters
    ----------
    motion : Motion
        A U-turn result.
    indices : sequence of int
        The moments drawn (indices into ``motion.t``).
    peak_ratio : float, optional
        The largest ratio of the whole motion, drawn as a dotted line.
    ax : matplotlib.axes.Axes, optional
        Draw there; default: a new figure, the column's width, its legend under the axes.

    Returns
    -------
    matplotlib.figure.Figure
        :func:`dragon_lib.viz.coiling.plot_speed_profile` of the ratios
        (:func:`dragon_lib.head_speed.ratio_motion`; one ``Line2D`` per moment), labelled
        with the head's position (m from the S-curve's start) by
        :func:`draw_ratio_profile_labels`.
    """
    own = ax is None
    ax = style.axes(ax, style.figsize(4.8))  # taller than the profile's own: and the legend
    fig = plot_speed_profile(ratio_motion(motion), indices, ax=ax)
    draw_ratio_profile_labels(ax, motion, indices, peak_ratio=peak_ratio)
    if own:  # under the axes: inside, across the column, it would hide a profile
        ax.get_legend().remove()
        fig.legend(
            *ax.get_legend_handles_labels(),
            loc="outside lower center",
            ncols=3,
            fontsize=style.SMALL_PT,
            frameon=False,
        )
    return fig


# --- one moment: the dragon in the S-curve and the speeds along its body --------------------


def draw_s_curve(ax: Axes, path: UTurnPath, reach_m: float = 60.0) -> Axes:
    """The coil-in spiral, the two arcs, the coil-out spiral, the disc and the junctions.

    The spirals are drawn ``reach_m`` (m of path) either side of the S-curve; arc 1 and
    arc 2 in :data:`style.ARCS`, labelled with their radii; the junctions ``A``, ``T``,
    ``B`` as diamonds in :data:`style.JUNCTIONS`.
    """
    reach_m = check_positive("reach_m", reach_m, "m")
    joins = junction_arcs_m(path)
    pieces = (  # from, to (m of path), colour, label, line width, z-order, line style
        (-reach_m, joins[0], style.PATH, "coil-in spiral", 0.9, 1, "-"),
        (joins[0], joins[1], style.ARC_1, f"arc 1 (r = {path.radii[0]:.3f} m)", 2.2, 2.5, "-"),
        (joins[1], joins[2], style.ARC_2, f"arc 2 (r = {path.radii[1]:.3f} m)", 2.2, 2.5, "-"),
        (joins[2], joins[2] + reach_m, style.PATH, None, 0.9, 1, "--"),
    )
    for lo, hi, colour, label, lw, z, ls in pieces:
        xy = path.position(path.q_at(np.linspace(lo, hi, 1500)))
        ax.plot(*xy.T, color=colour, lw=lw, zorder=z, alpha=0.85, label=label, ls=ls)
    ax.add_patch(Circle((0, 0), path.turn_radius_m, fill=False, ec=style.DISC, lw=0.8, ls=":"))
    for name in JUNCTIONS:
        p = path.points[name]
        ax.plot(*p, "D", ms=7, mfc=style.JUNCTIONS[name], mec=style.CURVE, zorder=7)
        ax.annotate(
            name,
            p,
            xytext=(7, 7),
            textcoords="offset points",
            fontsize=style.TITLE_PT,
            fontweight="bold",
            color=style.JUNCTIONS[name],
            zorder=8,
        )
    return ax


def draw_tangent_arrows(ax: Axes, motion: Motion, index: int, bench: int) -> Axes:
    """The path's tangents at the two handles of ``bench`` and their angles to it (°).

    The angles are :func:`dragon_lib.head_speed.bench_angles_deg` at moment ``index``.
    """
    bench = check_integer("bench", bench, low=0, high=motion.dragon.n_benches - 1)
    front, rear = bench_angles_deg(motion)
    tangent = motion.path.tangent(motion.theta[index, bench : bench + 2])
    for k, (p, t) in enumerate(zip(motion.xy[index, bench : bench + 2], tangent, strict=True)):
        arrow = {"arrowstyle": "->", "lw": 1.6, "color": style.CURVE}
        ax.annotate("", p + 1.3 * t, p, arrowprops=arrow, zorder=8)
        angle = (front if k == 0 else rear)[index, bench]
        ax.annotate(
            f"{angle:.1f}°",
            p + 1.3 * t,
            xytext=_ANGLE_PLACES[0][0],
            textcoords="offset points",
            ha=_ANGLE_PLACES[0][1],
            va=_ANGLE_PLACES[0][2],
            fontsize=style.TEXT_PT,
            zorder=8,
            bbox={"fc": style.PAPER, "ec": "none", "alpha": 0.8},
            gid="angle",
        )
    _clear_angles(ax)
    return ax


_ANGLE_PLACES = (  # offset from the arrow's tip (points), alignment: below right first
    ((4.0, -4.0), "left", "top"),
    ((4.0, 4.0), "left", "bottom"),
    ((-4.0, -4.0), "right", "top"),
    ((-4.0, 4.0), "right", "bottom"),
)


def _clear_angles(ax: Axes) -> None:
    """Put each angle of :func:`draw_tangent_arrows` at the first corner of its arrow's
    tip (:data:`_ANGLE_PLACES`) where it overlaps no other text of ``ax`` (a handle's
    name, a junction's letter); at the first if none is clear. Call it again once the
    figure is complete (:func:`dragon_lib.viz.labels.clear_after_layout`)."""
    angles = [t for t in ax.texts if t.get_gid() == "angle"]
    # 0.3 of the font: the white box's padding (its default)
    clear_after_layout(ax, angles, lambda _: _ANGLE_PLACES, pad_pt=0.3 * style.TEXT_PT)


def draw_dragon_in_s_curve(
    ax: Axes,
    motion: Motion,
    index: int,
    *,
    window_m: float = 6.5,
    arrows_bench: int | None = None,
) -> Axes:
    """The dragon at moment ``index`` in the S-curve, the handles coloured by speed.

    :func:`dragon_lib.viz.dragon.plot_dragon` on :func:`draw_s_curve`; the benches
    straddling a junction in that junction's colour; the handles a scatter (gid
    ``"handle speeds"``, coloured by speed in m/s); with ``arrows_bench``,
    :func:`draw_tangent_arrows` on that bench. The window is ``window_m`` (m) either side
    of the centre.
    """
    window_m = check_positive("window_m", window_m, "m")
    speed = motion.speed[index]
    plot_dragon(motion, index, ax=ax, show_spiral=False, highlight=(0,), legend=False)
    draw_s_curve(ax, motion.path, reach_m=8 * window_m)
    benches = next(c for c in ax.collections if c.get_gid() == "benches")
    colours = list(benches.get_facecolors())
    for name, k in zip(JUNCTIONS, straddling_benches(motion)[index], strict=True):
        if k >= 0:
            colours[k] = style.JUNCTIONS[name]
    benches.set_facecolors(colours)
    ax.scatter(
        *motion.xy[index].T,
        c=speed,
        cmap=style.SPEED_CMAP,
        s=18,
        zorder=5,
        vmin=float(speed.min()),
        vmax=float(speed.max()),
        gid="handle speeds",
    )
    if arrows_bench is not None:
        draw_tangent_arrows(ax, motion, index, arrows_bench)
    ax.set_xlim(-window_m, window_m)
    ax.set_ylim(-window_m, window_m)
    ax.legend(loc="lower left", fontsize=style.SMALL_PT)
    s_head = float(head_arc_m(motion)[index])
    ax.set_title(f"Head {s_head:.2f} m from A (t = {motion.t[index]:.3f} s)")
    return ax


def draw_handle_speeds(
    ax: Axes, motion: Motion, index: int, *, limit_m_s: float | None = None
) -> Axes:
    """Every handle's speed (m/s) at moment ``index`` against the handle index.

    A ``Line2D`` with gid ``"speed"``; the fastest handles
    (:func:`dragon_lib.head_speed.fastest_handles`) circled and named; the benches
    straddling a junction as bands; ``limit_m_s`` (m/s) dashed.
    """
    dragon = motion.dragon
    speed = motion.speed[index]
    handle = np.arange(dragon.n_handles)
    ax.plot(handle, speed, "-", color=style.CURVE, lw=1.2, gid="speed")
    ax.plot(handle[:16], speed[:16], "o", color=style.CURVE, ms=3)
    ties = fastest_handles(motion, index)
    names = dragon.handle_names()
    who = names[ties[0]] if ties.size == 1 else f"{names[ties[0]]} to {names[ties[-1]]}"
    label = f"fastest: {who}, {speed[ties[0]]:.4f} m/s"
    ax.plot(ties, speed[ties], "o", ms=9, mfc="none", mec=style.HEAD, mew=1.8, label=label)
    _straddling_bands(ax, motion, index, labelled=True)
    if limit_m_s is not None:
        ax.axhline(limit_m_s, color=style.HEAD, ls="--", lw=1, label=f"limit {limit_m_s:g} m/s")
    _handle_axis(ax, dragon.n_handles, "handle index (0 = head; linear to 20, then logarithmic)")
    ax.set_ylabel("speed (m/s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=style.SMALL_PT, loc="best")
    ax.set_title(f"Head speed {speed[0]:.6f} m/s")
    return ax


def plot_speed_state(
    motion: Motion,
    index: int,
    *,
    limit_m_s: float | None = None,
    window_m: float = 6.5,
    arrows_bench: int | None = None,
    stacked: bool = True,
) -> Figure:
    """The dragon in the S-curve at one moment, and every handle's speed along its body.

    Parameters
    ----------
    motion : Motion
        A U-turn result.
    index : int
        Which moment: ``motion.t[index]`` s.
    limit_m_s : float, optional
        A speed limit to draw (m/s), e.g. 2.
    window_m : float
        Half the side of the top panel's square window round the centre, m.
    arrows_bench : int, optional
        Draw the path's tangents at this bench's handles, with their angles to it.
    stacked : bool
        One panel above the other, ``style.WIDGET_IN`` wide: the book's column and the
        widget's figure. False: side by side, 14 in wide (for a page wider than the
        book's column).

    Returns
    -------
    matplotlib.figure.Figure
        Top: :func:`draw_dragon_in_s_curve` (arc 1 orange, arc 2 magenta, junctions
        ``A``, ``T``, ``B`` as diamonds, the straddling benches in their junction's
        colour, the handles coloured by speed, with its colour bar). Bottom:
        :func:`draw_handle_speeds` (``Line2D`` with gid ``"speed"``, the straddling
        benches as bands, the fastest handles circled). Side by side (``stacked=False``),
        the first is on the left.
        Stacked, the panels are where ``_STACKED_BOXES`` puts them, the same for every
        state; side by side, laid out once (constrained), its angles placed for that
        layout, which is then kept (:func:`dragon_lib.viz.labels.fix_layout`).
    """
    if stacked:  # the widget's figure: one fixed layout for every state
        fig = plt.figure(figsize=(style.WIDGET_IN, 9.2))
        ax, bx, cax = (fig.add_axes(box) for box in _STACKED_BOXES)  # the bar last, as before
    else:
        fig, (ax, bx) = plt.subplots(
            1, 2, figsize=(14, 6.6), width_ratios=(1, 1.15), layout="constrained"
        )
    draw_dragon_in_s_curve(ax, motion, index, window_m=window_m, arrows_bench=arrows_bench)
    dots = next(c for c in ax.collections if c.get_gid() == "handle speeds")
    bar = {"cax": cax} if stacked else {"ax": ax, "shrink": 0.8}
    fig.colorbar(dots, label="handle speed (m/s)", **bar)
    draw_handle_speeds(bx, motion, index, limit_m_s=limit_m_s)
    _clear_angles(ax)  # again, the figure complete
    fix_layout(fig)  # laid out when the angles were cleared: drawn as it is
    return fig


# The stacked figure's axes, (left, bottom, width, height) as fractions of its
# 6.5 x 9.2 in: the window, the speeds, the window's colour bar. Fixed, so that a
# widget's states keep their panels in place as its sliders move and no state pays for
# a constrained layout (half of its drawing time); room for the widest tick labels of
# any state (the union of the constrained layouts of the widget's states), tested.
_STACKED_BOXES = (
    (0.115, 0.462, 0.700, 0.500),
    (0.115, 0.052, 0.700, 0.323),
    (0.862, 0.507, 0.029, 0.414),
)


# --- the factors bench by bench -------------------------------------------------------------


def draw_bench_factor_bars(
    ax: Axes, motion: Motion, index: int, *, front_benches: int = 12
) -> Axes:
    """Bars of :func:`dragon_lib.head_speed.bench_factors` for the first benches.

    A ``BarContainer`` of the first ``front_benches`` benches at moment ``index``, the
    benches straddling a junction in its colour, each value printed above its bar.
    """
    front_benches = check_integer("front_benches", front_benches, low=1)
    n = min(front_benches, motion.dragon.n_benches)
    factors = bench_factors(motion)[index, :n]
    colours = [style.BODY] * n
    for name, k in zip(JUNCTIONS, straddling_benches(motion)[index], strict=True):
        if 0 <= k < n:
            colours[k] = style.JUNCTIONS[name]
    ax.bar(np.arange(n), factors, color=colours, edgecolor=style.EDGE, width=0.75)
    for k in range(n):
        ax.annotate(
            f"{factors[k]:.4f}",
            (k, factors[k]),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            fontsize=style.SMALL_PT,
            rotation=90,
        )
    lo, hi = float(min(factors.min(), 1.0)), float(max(factors.max(), 1.0))
    ax.set_ylim(lo - 0.1 * (hi - lo) - 0.02, hi + 0.22 * (hi - lo) + 0.02)
    ax.axhline(1.0, color=style.CURVE, lw=0.8)
    ax.set_xticks(np.arange(n))
    ax.set_xticklabels(["head"] + [str(k) for k in range(1, n)])
    ax.set_xlabel("bench (head, then body bench 1, 2, ...)")
    ax.set_ylabel("factor (T_front·e) / (T_rear·e)")
    patches = [Rectangle((0, 0), 1, 1, color=style.JUNCTIONS[m]) for m in JUNCTIONS]
    labels = [f"straddles {JUNCTION_NAMES[m]}" for m in JUNCTIONS]
    ax.legend(patches, labels, fontsize=style.SMALL_PT, loc="upper right")
    ax.set_title("Speed factor of each bench: rear handle / front handle")
    return ax


def draw_factor_product(ax: Axes, motion: Motion, index: int) -> Axes:
    """The running product of the factors, each handle's speed over the head's.

    :func:`dragon_lib.head_speed.factor_products` at moment ``index`` for the whole body
    (``Line2D`` with gid ``"product"``), the benches straddling a junction as bands.
    """
    n = motion.dragon.n_handles
    product = factor_products(motion)[index]
    ax.plot(np.arange(n), product, color=style.CURVE, lw=1.3, gid="product")
    ax.plot(np.arange(16), product[:16], "o", color=style.CURVE, ms=3)
    _straddling_bands(ax, motion, index)
    _handle_axis(ax, n, "handle index (linear to 20, then logarithmic)")
    ax.set_ylabel("handle speed / head speed")
    ax.grid(alpha=0.3)
    ax.set_title("The running product of the factors")
    return ax


def plot_bench_factors(motion: Motion, index: int, *, front_benches: int = 12) -> Figure:
    """Each bench's speed factor at one moment, and their running product along the body.

    Parameters
    ----------
    motion : Motion
        A U-turn result.
    index : int
        Which moment.
    front_benches : int
        How many benches, from the head, the bar chart shows.

    Returns
    -------
    matplotlib.figure.Figure
        The column's width, the panels stacked. Top: :func:`draw_bench_factor_bars` (a
        ``BarContainer``; straddling benches in their junction's colour, the value
        printed above each bar). Bottom: :func:`draw_factor_product` for the whole body
        (``Line2D`` with gid ``"product"``).
    """
    fig, (ax, bx) = plt.subplots(2, 1, figsize=style.figsize(8.4), layout="constrained")
    draw_bench_factor_bars(ax, motion, index, front_benches=front_benches)
    draw_factor_product(bx, motion, index)
    return fig


def draw_junction_factors(ax: Axes, motion: Motion, answer: HeadSpeed | None = None) -> Axes:
    """The factors of the benches straddling ``A``, ``T``, ``B`` against the head's position.

    One ``Line2D`` per junction (:func:`dragon_lib.head_speed.junction_factors`, label
    starting with the junction's letter), the head bench's own factor dashed (label
    ``"head bench"``), the largest ratio over the handles (label ``"largest ratio"``),
    ``answer``'s peak starred.
    """
    s = head_arc_m(motion)
    best = speed_ratios(motion).max(axis=1)
    ax.plot(s, best, color=style.CURVE, lw=2.4, label="largest ratio", zorder=3)
    for name, value in zip(JUNCTIONS, junction_factors(motion).T, strict=True):
        label = f"{JUNCTION_NAMES[name]}: factor of the bench across it"
        ax.plot(s, value, color=style.JUNCTIONS[name], lw=1.5, label=label)
    head = bench_factors(motion)[:, 0]
    ax.plot(s, head, ls="--", color=style.HEAD, lw=1.2, label="head bench", zorder=4)
    ax.axhline(1.0, color=style.GUIDE, lw=0.8, ls=":")
    _mark_peak(ax, answer)
    ax.set_xlim(s[0], s[-1])
    ax.set_xlabel(_S_LABEL)
    ax.set_ylabel("factor, ratio")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=style.SMALL_PT, loc="upper right")
    return ax


def plot_junction_factors(
    motion: Motion, answer: HeadSpeed | None = None, *, ax: Axes | None = None
) -> Figure:
    """The factors of the benches straddling ``A``, ``T`` and ``B`` as the head moves.

    Parameters
    ----------
    motion : Motion
        A U-turn result on a fine grid of moments around the peak.
    answer : HeadSpeed, optional
        Its peak is starred.
    ax : matplotlib.axes.Axes, optional
        Draw there; default: a new figure, the column's width, with the legend under the
        axes (inside, across the column, it would hide the peak).

    Returns
    -------
    matplotlib.figure.Figure
        :func:`draw_junction_factors` against the head's position (m from ``A``): one
        ``Line2D`` per junction (NaN while no bench straddles it), the head bench's own
        factor dashed, the largest ratio over the handles.
    """
    if ax is not None:
        return draw_junction_factors(ax, motion, answer).figure
    ax = draw_junction_factors(style.axes(None, style.figsize(5.4)), motion, answer)
    ax.get_legend().remove()
    handles, labels = ax.get_legend_handles_labels()
    across = [i for i, label in enumerate(labels) if "across" in label]  # the long labels
    order = across + [i for i in range(len(labels)) if i not in across]  # in one column
    ax.figure.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        loc="outside lower center",
        ncols=2,
        fontsize=style.SMALL_PT,
        frameon=False,
    )
    return ax.figure


# --- the scan does not miss the peak --------------------------------------------------------


def _step_colours(n: int) -> np.ndarray:
    """One colour per scan step, smallest step first."""
    return matplotlib.colormaps[style.SERIES_CMAP](np.linspace(0.05, 0.8, n))


def draw_scan_samples(
    ax: Axes,
    results: Mapping[float, HeadSpeed],
    arc_m: np.ndarray,
    fine_ratio: np.ndarray,
    *,
    fine_step_m: float,
) -> Axes:
    """The largest ratio on a fine grid, each scan's samples on it, each refined peak.

    ``fine_ratio`` (gid ``"fine"``) at the head positions ``arc_m`` (m, every
    ``fine_step_m``); the samples of each result's scan inside them (one marker
    ``Line2D`` per step, label ``"step ... m"``); each refined peak a star.
    """
    label = f"every {fine_step_m * 1e3:g} mm"
    ax.plot(arc_m, fine_ratio, color=style.GUIDE, lw=1.0, gid="fine", label=label)
    steps = sorted(results)
    for step, colour in zip(steps, _step_colours(len(steps)), strict=True):
        r = results[step]
        x, y, _ = r.scan
        inside = (x >= arc_m[0]) & (x <= arc_m[-1])
        size = 4 + 2 * (step == steps[-1])
        ax.plot(x[inside], y[inside], "o", color=colour, ms=size, label=f"step {step:g} m")
        ax.plot(r.head_arc_m, r.peak_ratio, "*", ms=13, mfc=colour, mec=style.CURVE, zorder=5)
    ax.set_xlabel(_S_LABEL)
    ax.set_ylabel("largest ratio over the handles")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=style.SMALL_PT)
    ax.set_title("Samples of the scan near the peak; stars: after refinement")
    return ax


def draw_peak_by_step(ax: Axes, results: Mapping[float, HeadSpeed], fine_max: float) -> Axes:
    """The largest sample (hollow) and the refined peak ratio (filled) against the step.

    Log x (m); ``fine_max``, the fine grid's maximum, dotted.
    """
    steps = sorted(results)
    for step, colour in zip(steps, _step_colours(len(steps)), strict=True):
        r = results[step]
        ax.plot(step, r.scan[1].max(), "o", mfc=style.PAPER, mec=colour, ms=8, mew=1.6)
        ax.plot(step, r.peak_ratio, "o", color=colour, ms=6)
    ax.axhline(fine_max, color=style.GUIDE, lw=0.9, ls=":", label="fine grid's maximum")
    ax.plot([], [], "o", mfc=style.PAPER, mec=style.CURVE, label="largest sample")
    ax.plot([], [], "o", color=style.CURVE, label="after refinement")
    ax.set_xscale("log")
    ax.set_xlabel("scan step (m)")
    ax.set_ylabel("peak ratio")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=style.SMALL_PT)
    return ax


def plot_scan_steps(
    results: Mapping[float, HeadSpeed],
    *,
    half_width_m: float = 1.5,
    fine_step_m: float = 0.001,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
) -> Figure:
    """The sampled peak ratio near the peak at several scan steps, and what each finds.

    Parameters
    ----------
    results : mapping of float to HeadSpeed
        :func:`dragon_lib.max_head_speed` results by their ``scan_step_m`` (m), all on
        the same path and dragon; the smallest step's peak centres the window.
    half_width_m : float
        Half the width of the window round the peak, m.
    fine_step_m : float
        Step of the reference curve drawn through the window, m.
    pitch, ratio, turn_radius, dragon
        The path and the dragon the results were computed for, as in
        :func:`dragon_lib.u_turn`.

    Returns
    -------
    matplotlib.figure.Figure
        The column's width, the panels stacked. Top: :func:`draw_scan_samples`, the
        reference curve being :func:`dragon_lib.head_speed.largest_ratio` on the fine
        grid. Bottom: :func:`draw_peak_by_step`.
    """
    half_width_m = check_positive("half_width_m", half_width_m, "m")
    fine_step_m = check_positive("fine_step_m", fine_step_m, "m")
    centre = results[min(results)].head_arc_m
    s = np.arange(centre - half_width_m, centre + half_width_m, fine_step_m)
    fine = largest_ratio(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    fig, (ax, bx) = plt.subplots(
        2, 1, figsize=style.figsize(8.0), height_ratios=(1.3, 1), layout="constrained"
    )
    draw_scan_samples(ax, results, s, fine, fine_step_m=fine_step_m)
    draw_peak_by_step(bx, results, float(fine.max()))
    return fig


# --- the answer against the ratio of the radii ----------------------------------------------


def draw_speed_vs_ratio(ax: Axes, ratios: Sequence[float], results: Sequence[HeadSpeed]) -> Axes:
    """The largest head speed (m/s, dots with gid ``"speed"``, values printed) against k."""
    k = np.asarray(ratios, dtype=float)
    speed = np.array([r.speed_m_s for r in results])
    ax.plot(k, speed, "o-", color=style.INK, gid="speed")
    for x, v in zip(k, speed, strict=True):
        ax.annotate(
            f"{v:.3f}", (x, v), xytext=(6, 4), textcoords="offset points", fontsize=style.SMALL_PT
        )
    ax.set_xlabel("k = r1 / r2")
    ax.set_ylabel("largest head speed (m/s)")
    ax.grid(alpha=0.3)
    ax.margins(x=0.08, y=0.1)  # room for the values printed beside the dots
    return ax


def draw_arc_2_diameter(
    ax: Axes, ratios: np.ndarray, *, head_spacing_m: float = _HEAD_SPACING_M
) -> Axes:
    """Arc 2's diameter (m, :func:`dragon_lib.head_speed.arc_2_diameter_m`) against k.

    With the head bench's handle spacing ``head_spacing_m`` (m) as a dashed line.
    """
    ax.plot(ratios, arc_2_diameter_m(ratios), color=style.ARC_2, label="diameter of arc 2")
    ax.axhline(head_spacing_m, color=style.HEAD, ls="--", label="head bench's handle spacing")
    ax.set_xlabel("k = r1 / r2")
    ax.set_ylabel("m")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=style.LABEL_PT)
    return ax


def plot_speed_vs_ratio(
    ratios: Sequence[float],
    results: Sequence[HeadSpeed],
    *,
    head_spacing_m: float = _HEAD_SPACING_M,
) -> Figure:
    """The largest head speed against the ratio ``k`` of the S-curve's radii.

    Parameters
    ----------
    ratios : sequence of float
        The ratios ``k = r1 / r2``.
    results : sequence of HeadSpeed
        :func:`dragon_lib.max_head_speed` at each ratio.
    head_spacing_m : float
        The head bench's handle spacing, m (default: the contest dragon's, 2.86 m),
        compared with arc 2's diameter.

    Returns
    -------
    matplotlib.figure.Figure
        The column's width, the panels stacked and sharing the axis of ``k``. Top:
        :func:`draw_speed_vs_ratio` (dots with gid ``"speed"``). Bottom:
        :func:`draw_arc_2_diameter` on a fine grid of ``k`` over the same range.
    """
    k = np.asarray(ratios, dtype=float)
    fig, (ax, bx) = plt.subplots(
        2, 1, figsize=style.figsize(7.6), sharex=True, layout="constrained"
    )
    draw_speed_vs_ratio(ax, k, results)
    ax.set_xlabel("")  # the panels share their k axis: labelled once, at the bottom
    draw_arc_2_diameter(bx, np.linspace(k.min(), k.max(), 200), head_spacing_m=head_spacing_m)
    bx.margins(x=ax.margins()[0])  # the shared k axis keeps the room of the values printed
    return fig


# --- the widget -----------------------------------------------------------------------------


def _handle_range(names: Sequence[str], handles: Sequence[int]) -> str:
    """ "handle body 3" or "handles body 3 to body 7" (consecutive handles, as they tie)."""
    if len(handles) == 1:
        return f"handle {names[handles[0]]}"
    return f"handles {names[handles[0]]} to {names[handles[-1]]}"


def speed_explorer(
    answer: HeadSpeed | None = None,
    *,
    head_speed: float | None = None,
    limit_m_s: float = MAX_HANDLE_SPEED_M_S,
    arc_grid: tuple[float, float, float] = (-5.0, 25.0, 2.5),
    speed_grid: tuple[float, float, float] = (1.0, 2.0, 0.5),
) -> Explorer:
    """Sliders for the head's position and speed over :func:`plot_speed_state`.

    Parameters
    ----------
    answer : HeadSpeed, optional
        Question 5's answer (default: :func:`dragon_lib.max_head_speed` for ``limit_m_s``,
        about 1.5 s); its head position at the peak and its speed v* are grid values.
    head_speed : float, optional
        The speed slider's first value, m/s; default v*.
    limit_m_s : float
        The limit drawn, m/s.
    arc_grid, speed_grid : (float, float, float)
        The head position's grid (m along the path from the S-curve's start) and the head
        speed's grid (m/s), each as (first, last, step). 56 states by default.

    Returns
    -------
    Explorer
        Built with :func:`dragon_lib.viz.widgets.explorer`: a slider "head s (m)"
        (``.kwargs_widgets[0]``, starting at the peak) and one "head speed (m/s)"
        (``.kwargs_widgets[1]``), then :func:`plot_speed_state` (stacked) and one line
        naming the fastest handle and whether it is within the limit. The positions are
        computed once at head speed 1 m/s (:func:`dragon_lib.u_turn`); every speed is
        proportional to the head's, so another head speed rescales them exactly
        (:func:`dragon_lib.head_speed.at_head_speed`).
    """
    limit_m_s = check_positive("limit_m_s", limit_m_s, "m/s")
    if answer is None:
        answer = max_head_speed(limit_m_s)
    v_star, s_star = answer.speed_m_s, answer.head_arc_m
    arcs = grid(
        "head s (m)",
        *arc_grid,
        start=s_star,
        marks={"fastest": s_star},
        fmt=".2f",
        unit="m",
        name="the head's place s",
        clip=True,
    )
    speeds = grid(
        "head speed (m/s)",
        *speed_grid,
        start=v_star if head_speed is None else head_speed,
        marks={"v*": v_star},
        clip=True,
        fmt=".4f",
        unit="m/s",
        name="the head's speed",
    )
    s = np.asarray(arcs.values, dtype=float)
    motion = u_turn(s, head_speed=1.0)  # at 1 m/s the moment t is the head's place s
    names = motion.dragon.handle_names()
    at = {v: at_head_speed(motion, v) for v in speeds.values}  # each speed's motion, once

    def figure(head_s: float, head_speed: float) -> Figure:
        return plot_speed_state(
            at[head_speed], arcs.index(head_s), limit_m_s=limit_m_s, stacked=True
        )

    def text(head_s: float, head_speed: float) -> str:
        k = arcs.index(head_s)
        moment = at[head_speed]
        tied = fastest_handles(moment, k)  # handles on one arc move equally fast
        top = float(moment.speed[k].max())
        if abs(top - limit_m_s) <= 1e-9 * limit_m_s:  # v*: the limit is reached, to round-off
            verdict = "at"
        else:
            verdict = "within" if top < limit_m_s else "OVER"
        return (
            f"head at s = {s[k]:.2f} m, t = {moment.t[k]:.3f} s, head speed {head_speed:.4f} m/s:\n"
            f"fastest {_handle_range(names, tied)} at {top:.6f} m/s "
            f"({verdict} the {limit_m_s:g} m/s limit)"
        )

    grids = {"head_s": arcs, "head_speed": speeds}
    # a state depends on its values and the limit only (the U-turn is the contest's)
    return explorer(figure, grids, text=text, name="speed", key=limit_m_s)
