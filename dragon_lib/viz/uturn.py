r"""Figures, an animation and a widget for question 4: the U-turn along an S-curve.

The head leaves the coil-in spiral :math:`r = b\theta` (:math:`b = p/2\pi`) at the point
:math:`A` of the circle :math:`r = R` (polar angle :math:`\theta_A = R/b`), turns right
along arc 1 (radius :math:`r_1`, centre :math:`C_1`), left along arc 2 (radius
:math:`r_2 = r_1/k`, centre :math:`C_2`) and joins the coil-out spiral at :math:`B = -A`,
tangent at every junction (:func:`dragon_lib.symbolic.s_curve_expressions`):

.. math:: r_1 + r_2 = \frac{R\sqrt{1+\theta_A^2}}{\theta_A}, \qquad
          \varphi = 2\arctan\theta_A, \qquad L = (r_1 + r_2)\,\varphi,

so the length :math:`L` does not depend on :math:`k`. Entering deeper (smaller
:math:`R`) shortens the curve but tightens the arcs; the helpers here measure what that
costs: the benches' smallest separation (sampled, :func:`sampled_separation`), the peak
handle speed, and where the chain stops having a continuous motion at all
(:func:`chain_jump`, :func:`chain_break_radius`).

Every function returns a matplotlib object (or a widget, or numbers for one) and never
shows or saves it. Used in chapter "The U-turn" (``book/08_u_turn.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from scipy.optimize import brentq

from ..coiling import Motion
from ..collision import bench_boxes, bench_outlines, min_separation
from ..contest import RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..head_speed import max_head_speed
from ..paths import Spiral, UTurnPath
from ..uturn import UTurnClearance, chain_leaps, u_turn
from . import style
from .animation import CoilInAnimation, closed_animation
from .dragon import plot_dragon
from .stopping import plot_contact

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = [
    "HEAD_BENCH",
    "ChainJump",
    "SampledSeparation",
    "animate_u_turn",
    "chain_break_radius",
    "chain_breaks",
    "chain_jump",
    "head_peak_ratios",
    "plot_chain_break",
    "plot_closest_approach",
    "plot_construction",
    "plot_deeper_entry",
    "plot_ratio_family",
    "plot_u_turn_moment",
    "sampled_separation",
    "u_turn_explorer",
]

HEAD_BENCH = Dragon(n_benches=2)
"""The front of the contest's dragon: the head bench and body bench 1 (handles 0, 1, 2 are
the contest dragon's handles 0, 1, 2, since each handle only depends on the ones ahead)."""


# --- the path, drawn ------------------------------------------------------------------------


def _pieces(path: UTurnPath, turns: float = 3.0) -> dict[str, np.ndarray]:
    """Points, m, of the four pieces of the path (``turns`` turns of each spiral)."""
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


def _draw_path(
    ax: Axes,
    path: UTurnPath,
    *,
    space_radius_m: float = TURN_RADIUS_M,
    arrows: bool = True,
    lw: float = 1.8,
    turns: float = 3.0,
) -> None:
    """The U-turn space, the unused inner parts of both spirals, and the four pieces."""
    ax.add_patch(
        Circle(
            (0, 0),
            space_radius_m,
            fc=style.DISC,
            alpha=0.07,
            ec="none",
            zorder=0,
            gid="u-turn space",
        )
    )
    ax.add_patch(
        Circle(
            (0, 0),
            space_radius_m,
            fill=False,
            ec=style.DISC,
            ls="--",
            lw=1.0,
            zorder=0,
            label=f"U-turn space, r = {space_radius_m:g} m",
        )
    )
    inner = Spiral(path.pitch_m).position(np.linspace(0.0, path.theta_a, 400))
    for sign in (1.0, -1.0):  # the spirals inside the entry circle, not travelled
        ax.plot(*(sign * inner).T, color="0.75", lw=0.7, ls=":", zorder=0)
    phi = path.turn_angle
    for name, xy in _pieces(path, turns).items():
        ax.plot(*xy.T, color=style.PIECES[name], lw=lw, zorder=1, label=name, gid=name)
    if arrows:
        for name, q in (
            ("coil-in", -1.2),
            ("arc 1", 0.5 * phi),
            ("arc 2", 1.5 * phi),
            ("coil-out", 2 * phi + 1.2),
        ):
            _arrow(ax, path, q, style.PIECES[name])


def _square(ax: Axes, half_m: float, title: str | None = None) -> None:
    ax.set_xlim(-half_m, half_m)
    ax.set_ylim(-half_m, half_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title is not None:
        ax.set_title(title, fontsize=10)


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
        Axes to draw in; a new 7 x 7.4 inch figure if omitted.
    motion : Motion, optional
        A :func:`dragon_lib.u_turn` result on this path: its benches at ``index`` are
        drawn over the construction (:func:`dragon_lib.plotting.plot_dragon`).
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
    :func:`plot_u_turn_moment` and :func:`u_turn_explorer`.
    """
    path = UTurnPath() if path is None else path
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 7.4), layout="constrained")
    half = 1.45 * max(space_radius_m, path.turn_radius_m) if extent_m is None else extent_m
    _draw_path(ax, path, space_radius_m=space_radius_m)
    if motion is not None:
        plot_dragon(motion, index, ax=ax, show_spiral=False, highlight=(0,), legend=False)
    pts = path.points
    r1, r2 = path.radii
    if labels:
        for centre, ends in (("C1", ("A", "T")), ("C2", ("T", "B"))):
            for end in ends:
                ax.plot(*np.stack([pts[centre], pts[end]]).T, color="0.45", lw=0.8, ls=":")
        ax.plot(0, 0, "+", color="k", ms=8)
        ax.annotate("O", (0, 0), (-12, -12), textcoords="offset points", fontsize=10)
    box = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8}
    for name, marker in (
        ("A", "o"),
        ("B", "o"),
        ("T", "o"),
        ("C1", "x"),
        ("C2", "x"),
    ):
        colour = {"C1": style.PIECES["arc 1"], "C2": style.PIECES["arc 2"]}.get(name, "k")
        ax.plot(
            *pts[name], marker, ms=6, mfc="white" if marker == "o" else colour, mec=colour,
            mew=1.6, color=colour, zorder=6, gid=name,
        )  # fmt: skip
        if labels:
            out = pts[name] / max(float(np.linalg.norm(pts[name])), 1e-9)
            ax.annotate(
                name.replace("C", "C$_") + "$" if name.startswith("C") else name,
                pts[name],
                tuple(16 * out) if name in "AB" else (8, 8),
                textcoords="offset points",
                fontsize=11,
                ha="center",
                va="center",
                bbox=box,
                zorder=7,
            )
    k = path.ratio
    _square(
        ax,
        half,
        f"k = {k:g}, R = {path.turn_radius_m:g} m: r$_1$ = {r1:.3f} m, r$_2$ = {r2:.3f} m, "
        f"S-curve {path.length:.3f} m",
    )
    if legend:
        ax.legend(
            loc="upper center", bbox_to_anchor=(0.5, -0.09), ncols=3, fontsize=9, frameon=False
        )
    return ax.figure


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
        Ratios :math:`k = r_1/r_2` whose S-curves are drawn (left).
    pitch, turn_radius : float
        The spirals' pitch and the entry radius, m.
    k_range : (float, float)
        Range of the ratio in the right panel (log scale).

    Returns
    -------
    matplotlib.figure.Figure
        Left: the S-curves, one line per ratio labelled ``"k = ..."``, between the same
        :math:`A` and :math:`B` (marked). Right: the lengths of arc 1 (``"arc 1"``), of
        arc 2 (``"arc 2"``) and of the whole S-curve (``"S-curve"``) against :math:`k`, m.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    fig, (ax, ax_len) = plt.subplots(1, 2, figsize=(11.5, 5.2), layout="constrained")
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, len(ratios)))
    ax.add_patch(Circle((0, 0), turn_radius, fill=False, ec=style.DISC, ls="--", lw=1.0))
    for k, colour in zip(ratios, colours, strict=True):
        path = UTurnPath(pitch, turn_radius, float(k))
        q = np.linspace(0.0, 2 * path.turn_angle, 400)
        ax.plot(*path.position(q).T, color=colour, lw=1.8, label=f"k = {k:g}")
        ax.plot(*path.points["T"], "o", ms=4, color=colour)
    pts = UTurnPath(pitch, turn_radius, 1.0).points
    for name in ("A", "B"):
        ax.plot(*pts[name], "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=5)
        out = pts[name] / np.linalg.norm(pts[name])
        ax.annotate(
            name, pts[name], tuple(14 * out), textcoords="offset points", ha="center", va="center"
        )
    _square(ax, 1.25 * turn_radius, "Same A and B, same tangents, different ratios")
    ax.legend(loc="lower left", fontsize=9)
    k = np.geomspace(*k_range, 200)
    arcs = np.array([UTurnPath(pitch, turn_radius, float(x)).arc_lengths for x in k])
    ax_len.plot(k, arcs[:, 0], color=style.PIECES["arc 1"], lw=1.6, label="arc 1")
    ax_len.plot(k, arcs[:, 1], color=style.PIECES["arc 2"], lw=1.6, label="arc 2")
    ax_len.plot(k, arcs.sum(axis=1), color="k", lw=2.2, label="S-curve")
    ax_len.set_xscale("log")
    ax_len.set_xticks([t for t in (0.2, 0.5, 1, 2, 5, 10) if k_range[0] <= t <= k_range[1]])
    ax_len.xaxis.set_major_formatter(mpl.ticker.FormatStrFormatter("%g"))
    ax_len.xaxis.set_minor_formatter(mpl.ticker.NullFormatter())
    ax_len.set_xlabel("ratio k = r$_1$ / r$_2$")
    ax_len.set_ylabel("length (m)")
    ax_len.set_ylim(0, 1.1 * float(arcs.sum(axis=1).max()))
    ax_len.grid(alpha=0.3)
    ax_len.legend(fontsize=9, loc="center right")
    ax_len.set_title("The two arcs share the length; the total stays", fontsize=10)
    return fig


# --- entering deeper: what it buys and what it costs ----------------------------------------


class SampledSeparation(NamedTuple):
    """The smallest separation of non-adjacent benches on a grid of the head's positions.

    Attributes
    ----------
    value_m : float
        The smallest sampled separating-axis value, m (negative: two benches overlap).
    head_arc_m : float
        Where the head is then, m of path from the S-curve's start.
    benches : (int, int)
        The pair.
    window_m : (float, float)
        The head's arc lengths sampled, m.
    step_m : float
        The grid's step, m.
    """

    value_m: float
    head_arc_m: float
    benches: tuple[int, int]
    window_m: tuple[float, float]
    step_m: float


def sampled_separation(
    turn_radius: float = TURN_RADIUS_M,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = CONTEST_DRAGON,
    before_m: float = 10.0,
    after_m: float = 30.0,
    step_m: float = 0.25,
) -> SampledSeparation:
    """The smallest separation of any two non-adjacent benches, sampled (not certified).

    Parameters
    ----------
    turn_radius, pitch, ratio, dragon
        The path and the dragon, as in :func:`dragon_lib.u_turn`.
    before_m, after_m : float
        The head is sampled from ``before_m`` before the S-curve's start to ``after_m``
        after its end, m: the stretch where the head bench, leaving the S-curve, passes
        the benches still coiling in.
    step_m : float
        Step of the head's positions, m.

    Returns
    -------
    SampledSeparation
        The smallest value on the grid (:func:`dragon_lib.collision.min_separation`,
        margin 0.5 m), where and which pair. Between samples and outside the window
        nothing is proved: :func:`dragon_lib.uturn.u_turn_clearance` certifies a
        whole motion.
    """
    path = UTurnPath(pitch, turn_radius, ratio)
    s = np.arange(-before_m, path.length + after_m + 0.5 * step_m, step_m)
    motion = u_turn(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    g, i, j = min_separation(bench_boxes(motion.xy, dragon), 0.5)
    k = int(np.argmin(g))
    return SampledSeparation(
        float(g[k]), float(s[k]), (int(i[k]), int(j[k])), (float(s[0]), float(s[-1])), step_m
    )


class ChainJump(NamedTuple):
    """A handle leaping along the path between two nearby positions of the head.

    Attributes
    ----------
    head_arc_m : (float, float)
        The head's arc lengths just before and just after, m (one step apart).
    handle : int
        The first handle that jumps.
    handle_arc_m : (float, float)
        That handle's arc length along the path before and after, m.
    """

    head_arc_m: tuple[float, float]
    handle: int
    handle_arc_m: tuple[float, float]


def chain_jump(
    turn_radius: float,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
    step_m: float = 0.002,
) -> ChainJump | None:
    """The first discontinuity of the chain while the front of the dragon crosses the S-curve.

    Each handle sits at the nearest point of the path that lies one spacing behind the
    handle ahead. When a circle of that radius about a handle becomes tangent to the
    path behind it, a nearer point appears, and the handle behind leaps to it: no
    continuous motion follows the head.

    Parameters
    ----------
    turn_radius, pitch, ratio
        The path, as in :func:`dragon_lib.u_turn`.
    dragon : Dragon
        The benches checked (default :data:`HEAD_BENCH`: the contest's first two).
    step_m : float
        Step of the head's positions, m; the head is sampled from the dragon's length
        before the S-curve to twice its length after it.

    Returns
    -------
    ChainJump or None
        The first step in which a handle's arc length changes by more than 1.5 times the
        step times its smaller rate at the two ends and, bisected down to 1e-9 m of the
        head's travel, still changes by more than 0.1 mm (a leap; a steep but continuous
        motion shrinks with the step), or ``None`` if there is none.
    """
    path = UTurnPath(pitch, turn_radius, ratio)
    span = float(dragon.spacings_m.sum())
    s = np.arange(-span, path.length + 2 * span, step_m)
    motion = u_turn(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    arc = path.arc_length(motion.theta)
    rate = np.minimum(np.abs(motion.ds_dt[1:]), np.abs(motion.ds_dt[:-1]))
    suspects = np.argwhere(np.abs(np.diff(arc, axis=0)) > 1.5 * step_m * rate + 1e-9)
    kw = {"pitch": pitch, "ratio": ratio, "turn_radius": turn_radius, "dragon": dragon}
    for k, h in suspects[:200]:  # confirmed by bisection: a leap stays, a steep motion shrinks
        a, b = float(s[k]), float(s[k + 1])
        arc_a, arc_b = float(arc[k, h]), float(arc[k + 1, h])
        while b - a > 1e-9:
            mid = 0.5 * (a + b)
            arc_m = float(path.arc_length(u_turn([mid], **kw).theta[0, h]))
            if abs(arc_m - arc_a) >= abs(arc_b - arc_m):
                b, arc_b = mid, arc_m
            else:
                a, arc_a = mid, arc_m
        if abs(arc_b - arc_a) > 1e-4:
            return ChainJump(
                (float(s[k]), float(s[k + 1])), int(h), (float(arc[k, h]), float(arc[k + 1, h]))
            )
    return None


def chain_breaks(
    turn_radius: float,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = CONTEST_DRAGON,
) -> bool:
    """Whether the chain has no continuous motion on this S-curve (exact condition).

    A handle leaps when the circle of one spacing :math:`d` about the handle ahead, moving
    on along the coil-out spiral, first touches arc 2 at a point of arc 2 (past the
    junction T): a new, nearer point one spacing behind appears there at once. This can
    only happen when :math:`2r_2 < d`. Checked for every distinct spacing of ``dragon``.
    """
    return chain_leaps(UTurnPath(pitch, turn_radius, ratio), dragon)


def chain_break_radius(
    lo: float = 4.0,
    hi: float = 4.5,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
) -> float:
    r"""The smallest entry radius at which the chain still moves continuously, R*.

    The root of the exact condition of :func:`chain_breaks` for the head bench's spacing
    :math:`d`: the circle of radius :math:`d` about the head's front handle first touches
    arc 2 exactly at the junction T, that is, the point :math:`T + d\,(C_2 - T)/r_2` lies
    on the coil-out spiral (:func:`scipy.optimize.brentq`, to 1e-12 m).

    Parameters
    ----------
    lo, hi : float
        A bracket, m: the chain must break at ``lo`` and not at ``hi``.
    pitch, ratio, dragon
        As in :func:`chain_jump`; ``dragon``'s first spacing is used.

    Returns
    -------
    float
        R*, m: below it a handle leaps (:func:`chain_jump` finds the leap on a fine grid
        once it is larger than about three steps times the handle's rate).

    Raises
    ------
    ValueError
        If ``lo``, ``hi`` do not bracket the change.
    """
    d = float(dragon.spacings_m[0])

    def outside(r: float) -> float:  # > 0: that point lies outside the coil-out spiral
        path = UTurnPath(pitch, r, ratio)
        pts, b = path.points, path.pitch_m / (2 * math.pi)
        x = pts["T"] + d * (pts["C2"] - pts["T"]) / path.radii[1]
        # the coil-out spiral is -b theta (cos theta, sin theta); its turn through B
        theta = path.theta_a + (math.atan2(x[1], x[0]) - path.theta_a) % (2 * math.pi) - math.pi
        return float(np.hypot(*x)) - b * theta

    if not (outside(lo) > 0 > outside(hi)):
        raise ValueError(
            f"lo = {lo!r} m, hi = {hi!r} m is invalid; valid: the chain breaks at lo and not at hi"
        )
    return float(brentq(outside, lo, hi, xtol=1e-12))


def head_peak_ratios(
    radii: Sequence[float],
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
    scan_step_m: float = 0.01,
) -> np.ndarray:
    """The largest handle speed over the head's, for the front of the dragon, per radius.

    :func:`dragon_lib.max_head_speed` on ``dragon`` (default :data:`HEAD_BENCH`, about
    0.05 s a radius): a lower bound of the whole dragon's peak ratio, since the first
    handles move as they do in the whole dragon. Meaningful only where the chain moves
    continuously (:func:`chain_jump` is ``None``).
    """
    return np.array(
        [
            max_head_speed(
                1.0,
                pitch,
                ratio=ratio,
                turn_radius=float(r),
                dragon=dragon,
                start_arc_m=-float(dragon.spacings_m.sum()),
                scan_step_m=scan_step_m,
            ).peak_ratio
            for r in radii
        ]
    )


def plot_deeper_entry(
    separations: Sequence[SampledSeparation],
    radii: Sequence[float],
    *,
    break_bracket: tuple[float, float],
    head_peaks: tuple[Sequence[float], Sequence[float]],
    dragon_peaks: tuple[Sequence[float], Sequence[float]] = ((), ()),
    certified: Sequence[tuple[float, UTurnClearance]] = (),
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    contest_radius_m: float = 4.5,
) -> Figure:
    """What entering deeper buys (a shorter S-curve) and costs, against the entry radius.

    Parameters
    ----------
    separations : sequence of SampledSeparation
        One per radius in ``radii`` (:func:`sampled_separation`).
    radii : sequence of float
        Entry radii, m.
    break_bracket : (float, float)
        :func:`chain_break_radius`: below it the chain has no continuous motion (shaded).
    head_peaks : (radii, ratios)
        :func:`head_peak_ratios` at radii above the bracket.
    dragon_peaks : (radii, ratios)
        Peak ratios of the whole dragon (:func:`dragon_lib.max_head_speed`), drawn as dots.
    certified : sequence of (radius, UTurnClearance)
        Certified whole-motion clearances (:func:`dragon_lib.uturn.u_turn_clearance`),
        drawn as the value with a bar down to the lower bound.
    pitch, ratio : float
        The path.
    contest_radius_m : float
        The contest's entry radius, marked by a vertical line, m.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels sharing the radius axis: (a) the S-curve's length, m (line
        ``"S-curve length"``); (b) the smallest sampled separation, cm (line
        ``"sampled"``); (c) the peak speed ratio (log scale; line ``"head bench"``,
        dots ``"whole dragon"``). Radii below the bracket are shaded grey.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    radii = np.asarray(radii, float)
    lo_r = min(float(radii.min()), break_bracket[0])
    hi_r = max(float(radii.max()), contest_radius_m) + 0.1  # the contest line off the frame
    fig = plt.figure(figsize=(8.5, 10.5), layout="constrained")
    ax_l = fig.add_subplot(3, 1, 1)
    ax_s = fig.add_subplot(3, 1, 2, sharex=ax_l)
    ax_v = fig.add_subplot(3, 1, 3)
    dense = np.linspace(lo_r, hi_r, 200)
    ax_l.plot(
        dense,
        [UTurnPath(pitch, float(r), ratio).length for r in dense],
        color="k",
        lw=1.8,
        label="S-curve length",
    )
    ax_l.plot(dense, math.pi * dense, color="0.5", lw=1.0, ls="--", label="πR (half a circle)")
    ax_l.set_ylabel("length (m)")
    ax_l.set_title("(a) What entering deeper buys: a shorter S-curve", loc="left", fontsize=10)
    value = np.array([s.value_m for s in separations])
    ax_s.plot(radii, 100 * value, "o-", color="#2e6fb7", ms=4, lw=1.3, label="sampled")
    ax_s.axhline(0, color="0.3", lw=0.8)
    for r, c in certified:
        ax_s.plot([r, r], [100 * c.lower_bound_m, 100 * c.value_m], color="#1a7f37", lw=2.2)
        ax_s.plot(r, 100 * c.value_m, "s", color="#1a7f37", ms=6)
    if certified:
        ax_s.plot([], [], "s-", color="#1a7f37", label="certified: value and lower bound")
    ax_s.set_ylabel("smallest separation (cm)")
    ax_s.set_title(
        "(b) Cost 1: how close two non-adjacent benches come (sampled)", loc="left", fontsize=10
    )
    hr, hv = (np.asarray(x, float) for x in head_peaks)
    order = np.argsort(hr)
    ax_v.plot(hr[order], hv[order], ".-", color=style.HEAD, lw=1.3, ms=4, label="head bench")
    dr, dv = (np.asarray(x, float) for x in dragon_peaks)
    if dr.size:
        ax_v.plot(dr, dv, "o", color="k", ms=6, mfc="white", mew=1.5, label="whole dragon")
    ax_v.set_yscale("log")
    ax_v.set_ylabel("fastest handle / head speed")
    ax_s.set_xlabel("entry radius R (m)")
    ax_v.set_xlabel("entry radius R (m)")
    ax_v.set_title(
        "(c) Cost 2: the peak handle speed, per unit of head speed", loc="left", fontsize=10
    )
    v_lo = break_bracket[0] - 0.25 * (float(hr.max()) - break_bracket[0])
    for ax, (x0, x1) in (
        (ax_l, (lo_r, hi_r)),
        (ax_s, (lo_r, hi_r)),
        (ax_v, (v_lo, max(float(hr.max()), contest_radius_m) + 0.05)),
    ):
        ax.axvspan(x0, break_bracket[1], color=style.BROKEN, alpha=0.18, lw=0,
                   label="no continuous motion")  # fmt: skip
        ax.axvline(contest_radius_m, color=style.DISC, lw=1.0, ls="-.", label="contest")
        ax.grid(alpha=0.3)
        ax.set_xlim(x0, x1)
    for ax in (ax_l, ax_s, ax_v):
        ax.legend(fontsize=8.5, loc="upper left" if ax is not ax_v else "upper right")
    return fig


def _head_bench_view(ax: Axes, path: UTurnPath, xy: np.ndarray, dragon: Dragon, alpha: float):
    corners = bench_outlines(xy, dragon)
    ax.add_collection(
        PolyCollection(
            corners,
            facecolors=[style.HEAD] + [style.BODY] * (len(corners) - 1),
            edgecolors=style.EDGE,
            linewidths=0.6,
            alpha=alpha,
            zorder=3,
        )
    )
    ax.plot(*xy.T, "o", color="k", ms=3.5, alpha=alpha, zorder=4)


def plot_chain_break(
    turn_radius: float = 4.2,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    compare: Sequence[float] = (4.5,),
    dragon: Dragon = HEAD_BENCH,
    step_m: float = 0.002,
) -> Figure:
    """Why the chain breaks when the arcs get too tight for the head bench.

    Parameters
    ----------
    turn_radius : float
        An entry radius at which the chain jumps (:func:`chain_jump` is not ``None``), m.
    pitch, ratio, dragon, step_m
        As in :func:`chain_jump`.
    compare : sequence of float
        Entry radii at which the chain moves continuously, drawn in the left panel too.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the arc length of the jumping handle along the path against the head's,
        one line per radius (labelled ``"R = ... m"``), relative to the S-curve's start.
        Right: the front benches just before (faint) and just after the jump, the circle
        of radius one handle spacing about the head's front handle (gid ``"reach"``),
        and the path.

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
        raise ValueError(
            f"turn_radius = {turn_radius!r} m is invalid; valid: a radius where the chain jumps"
        )
    h = jump.handle
    fig, (ax, view) = plt.subplots(1, 2, figsize=(12, 5.6), layout="constrained")
    span = float(dragon.spacings_m.sum())
    colours = plt.cm.viridis(np.linspace(0.0, 0.7, len(compare)))
    for r, colour in [*zip(compare, colours, strict=True), (turn_radius, style.HEAD)]:
        path = UTurnPath(pitch, float(r), ratio)
        s = np.arange(0.0, path.length + span, 0.01)
        m = u_turn(s, pitch, ratio=ratio, turn_radius=float(r), dragon=dragon)
        arc = path.arc_length(m.theta[:, h])
        ax.plot(s, arc, ".", ms=1.5, color=colour, label=f"R = {r:g} m")
    ax.axhline(0, color="0.6", lw=0.7)
    ax.set_xlabel("head's arc length from A (m)")
    name = "the head bench's rear handle" if h == 1 else f"handle {h}"
    ax.set_ylabel(f"{name}: arc length from A (m)")
    ax.set_title(f"Where {name} is, as the head moves on", fontsize=10)
    ax.legend(fontsize=9, markerscale=6, loc="upper left")
    ax.grid(alpha=0.3)
    path = UTurnPath(pitch, turn_radius, ratio)
    m = u_turn(
        np.array(jump.head_arc_m), pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon
    )
    for name, xy in _pieces(path, 1.0).items():
        view.plot(*xy.T, color=style.PIECES[name], lw=1.5, zorder=1)
    _head_bench_view(view, path, m.xy[0], dragon, 0.35)
    _head_bench_view(view, path, m.xy[1], dragon, 1.0)
    d = float(dragon.spacings_m[h - 1])
    view.add_patch(
        Circle(m.xy[1, h - 1], d, fill=False, ec="k", ls="--", lw=0.9, zorder=2, gid="reach")
    )
    view.annotate(
        "",
        m.xy[1, h],
        m.xy[0, h],
        arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.2},
        zorder=6,
    )
    centre = m.xy[1, h - 1]
    _square(view, 1.25 * d)
    view.set_xlim(centre[0] - 1.25 * d, centre[0] + 1.25 * d)
    view.set_ylim(centre[1] - 1.25 * d, centre[1] + 1.25 * d)
    ds_head = jump.head_arc_m[1] - jump.head_arc_m[0]
    ds_handle = jump.handle_arc_m[1] - jump.handle_arc_m[0]
    view.set_title(
        f"R = {turn_radius:g} m: the head moves {100 * ds_head:.1f} cm, "
        f"its rear handle {ds_handle:.2f} m",
        fontsize=10,
    )
    return fig


# --- the dragon in the U-turn --------------------------------------------------------------


def plot_u_turn_moment(
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    t_s: float = 10.0,
    *,
    pitch: float = U_TURN_PITCH_M,
    dragon: Dragon = CONTEST_DRAGON,
    space_radius_m: float = TURN_RADIUS_M,
    extent_m: float = 7.0,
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
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.figure.Figure
        :func:`plot_construction` with the benches; the title adds the time, the
        smallest separation of two non-adjacent benches then (cm, and the pair) and the
        fastest handle's speed, m/s. If :func:`chain_breaks`, a red warning (text gid
        ``"broken"``) says that the state cannot be reached by a continuous motion.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``), statically and behind the
    sliders of :func:`u_turn_explorer`.
    """
    path = UTurnPath(pitch, turn_radius, ratio)
    motion = u_turn([t_s], pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    fig = plot_construction(
        path, ax=ax, motion=motion, space_radius_m=space_radius_m, extent_m=extent_m
    )
    ax = fig.axes[0] if ax is None else ax
    g, i, j = min_separation(bench_boxes(motion.xy, dragon), 0.5)
    fastest = int(np.argmax(motion.speed[0]))
    if i[0] < 0:
        closest = "no two non-adjacent benches within 50 cm"
    else:
        closest = f"closest: benches {i[0]} and {j[0]}, {100 * g[0]:.1f} cm apart"
    ax.set_title(
        f"{ax.get_title()}\nt = {t_s:g} s: {closest}\nfastest handle: "
        f"{dragon.handle_names()[fastest]}, {motion.speed[0, fastest]:.3f} m/s",
        fontsize=9.5,
    )
    if chain_breaks(turn_radius, pitch=pitch, ratio=ratio, dragon=dragon):
        ax.text(
            0.5,
            0.97,
            "Not reachable: the S-curve is too tight for the benches (chain_breaks);\n"
            "some handle leaps along the path at some moment, so no continuous motion\n"
            "leads here. The picture is the nearest point one spacing behind.",
            transform=ax.transAxes,
            ha="center",
            va="top",
            fontsize=9,
            color="#b00020",
            bbox={"boxstyle": "round", "fc": "white", "ec": "#b00020", "alpha": 0.9},
            zorder=10,
            gid="broken",
        )
    return fig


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
        Left: :func:`plot_construction` with the dragon then, the pair in red and blue.
        Right: :func:`dragon_lib.collision_plots.plot_contact` of the pair, with the
        coil-in spiral drawn too.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    path = UTurnPath(pitch, turn_radius, ratio)
    motion = u_turn(
        [clearance.head_arc_m], pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon
    )
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(13, 7), layout="constrained")
    plot_construction(path, ax=ax, motion=motion, labels=False, legend=False, extent_m=7.5)
    corners = bench_outlines(motion.xy[0], dragon)
    pair = list(clearance.benches)
    ax.add_collection(
        PolyCollection(
            corners[pair], facecolors=style.PAIR, edgecolors=style.EDGE, linewidths=0.6, zorder=5
        )
    )
    ax.set_title(f"Closest approach: t = {clearance.head_arc_m:g} s", fontsize=10)
    plot_contact(motion, 0, pair=clearance.benches, ax=zoom)
    for name, xy in _pieces(path).items():
        zoom.plot(*xy.T, color=style.PIECES[name], lw=0.8, alpha=0.6, zorder=1)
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
    dpi: int = 72,
    figsize_in: float = 5.5,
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
        As in :func:`dragon_lib.plotting.animate_coil_in` (JPEG frames: 50 frames of
        396 x 396 px make about 1.5 MB of jshtml).

    Returns
    -------
    CoilInAnimation
        A ``FuncAnimation``; ``.to_jshtml()`` gives a self-contained player. Each frame
        draws the path (pieces coloured, arrows), the benches (the head red) and the
        head's trail from the first frame; the title gives the time. The figure is
        closed.

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    times = np.asarray(times, float)
    path = UTurnPath(pitch, turn_radius, ratio)
    motion = u_turn(times, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    corners = bench_outlines(motion.xy, dragon)
    fig, ax = plt.subplots(figsize=(figsize_in, figsize_in), dpi=dpi, layout="constrained")
    _draw_path(ax, path, space_radius_m=space_radius_m, lw=1.2)
    for name in ("A", "B"):
        ax.plot(*path.points[name], "o", ms=5, mfc="white", mec="k", zorder=6)
    benches = PolyCollection(
        corners[0],
        facecolors=[style.HEAD] + [style.BODY] * (dragon.n_benches - 1),
        edgecolors=style.EDGE,
        linewidths=0.3,
        zorder=2,
    )
    ax.add_collection(benches)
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
    ratio_range: tuple[float, float] = (0.5, 4.0),
    radius_range: tuple[float, float] = (3.0, 6.0),
    time_range: tuple[float, float] = (-30.0, 80.0),
    pitch: float = U_TURN_PITCH_M,
    dragon: Dragon = CONTEST_DRAGON,
) -> ipywidgets.interactive:
    """Sliders for the ratio k, the entry radius R and the time, redrawing :func:`plot_u_turn_moment`.

    Parameters
    ----------
    ratio, turn_radius, t_s : float
        The sliders' first values (k; R in m; t in s).
    ratio_range, radius_range, time_range : (float, float)
        The sliders' ranges (steps 0.1, 0.05 m and 0.5 s).
    pitch, dragon
        As in :func:`dragon_lib.u_turn`.

    Returns
    -------
    ipywidgets.interactive
        ``.kwargs_widgets``: the ratio, radius and time sliders; the redraw runs once at
        construction (about 0.3 s each).

    Notes
    -----
    Used in chapter "The U-turn" (``book/08_u_turn.md``), after the static figure of the
    same function.
    """
    import ipywidgets as widgets
    from IPython.display import display

    layout = widgets.Layout(width="560px")
    style = {"description_width": "initial"}

    def slider(value, bounds, step, description, fmt):
        return widgets.FloatSlider(
            value=float(value),
            min=float(bounds[0]),
            max=float(bounds[1]),
            step=step,
            description=description,
            readout_format=fmt,
            continuous_update=False,
            style=style,
            layout=layout,
        )

    def show(ratio: float, turn_radius: float, t_s: float) -> None:
        fig = plot_u_turn_moment(ratio, turn_radius, t_s, pitch=pitch, dragon=dragon)
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area

    return widgets.interactive(
        show,
        ratio=slider(ratio, ratio_range, 0.1, "ratio k = r1/r2", ".1f"),
        turn_radius=slider(turn_radius, radius_range, 0.05, "entry radius R (m)", ".2f"),
        t_s=slider(t_s, time_range, 0.5, "time t (s)", ".1f"),
    )
