r"""Figures and a widget for question 5: how fast the head can go through the U-turn.

Along a rigid bench both handles have the same velocity component along the bench, so
with :math:`e` the unit vector along bench :math:`i` (front handle :math:`i`, rear handle
:math:`i+1`) and :math:`T` the unit tangents of the path in the direction of travel,

.. math:: v_{i+1} = v_i \, f_i, \qquad f_i = \frac{T_i \cdot e}{T_{i+1} \cdot e},
          \qquad \frac{v_k}{v_0} = \prod_{i<k} f_i

(:func:`dragon_lib.kinematics.path_rates`). The factors :math:`f_i` depend only on where
the handles are, hence only on where the head is: every handle's speed is the head's
times a ratio fixed by the head's position, and the largest head speed is the limit over
the largest ratio over the whole motion (:func:`dragon_lib.max_head_speed`). A factor is
exactly 1 for a bench with both handles on one circular arc, close to 1 on the spirals,
and far from 1 for a bench that straddles a junction of the path where the curvature
jumps: ``A`` (coil-in spiral to arc 1), ``T`` (arc 1 to arc 2, where the turning
direction reverses) and ``B`` (arc 2 to the coil-out spiral).

Every function returns a matplotlib figure (or a widget) and never shows or saves it.
Used in chapter "How fast can the head go" (``book/09_head_speed.md``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..coiling import Motion
from ..contest import MAX_HANDLE_SPEED_M_S, RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from ..dragon import CONTEST_DRAGON, Dragon
from ..head_speed import HeadSpeed
from ..paths import UTurnPath
from ..uturn import u_turn
from . import style
from .coiling import plot_speed_profile
from .dragon import plot_dragon

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = [
    "bench_angles_deg",
    "bench_factors",
    "head_arc_m",
    "junction_arcs_m",
    "plot_bench_factors",
    "plot_junction_factors",
    "plot_ratio_map",
    "plot_ratio_profiles",
    "plot_scan_steps",
    "plot_speed_state",
    "plot_speed_vs_ratio",
    "speed_explorer",
    "straddling_benches",
]

JUNCTIONS = ("A", "T", "B")
JUNCTION_NAMES = {
    "A": "A: coil-in spiral → arc 1",
    "T": "T: arc 1 → arc 2",
    "B": "B: arc 2 → coil-out spiral",
}


# --- quantities along the body --------------------------------------------------------------


def junction_arcs_m(path: UTurnPath) -> np.ndarray:
    """Arc lengths of the junctions ``A``, ``T``, ``B`` from the S-curve's start, m."""
    l1, l2 = path.arc_lengths
    return np.array([0.0, l1, l1 + l2])


def head_arc_m(motion: Motion) -> np.ndarray:
    """The head's arc length at each moment, m from the S-curve's start (shape (n,))."""
    return motion.path.arc_length(motion.theta[:, 0])


def bench_factors(motion: Motion) -> np.ndarray:
    """The speed factor of every bench, ``v_rear / v_front``, at every moment.

    Parameters
    ----------
    motion : Motion
        A U-turn result (:func:`dragon_lib.u_turn`).

    Returns
    -------
    numpy.ndarray, shape (n, n_benches)
        ``(T_front . e) / (T_rear . e)`` for each bench (dimensionless): the ratio of the
        signed path speeds of its rear and front handles. Their running product along the
        body is each handle's speed over the head's.
    """
    return motion.ds_dt[:, 1:] / motion.ds_dt[:, :-1]


def bench_angles_deg(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Angles between each bench and the path's tangent at its front and rear handles.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray), each of shape (n, n_benches)
        Front and rear angles, degrees, in [0, 90) while the chain moves forwards: the
        factor of :func:`bench_factors` is ``cos(front) / cos(rear)``.
    """
    e = motion.xy[:, :-1] - motion.xy[:, 1:]
    e /= np.linalg.norm(e, axis=-1, keepdims=True)
    tangent = motion.path.tangent(motion.theta)
    front = np.sum(tangent[:, :-1] * e, axis=-1)
    rear = np.sum(tangent[:, 1:] * e, axis=-1)
    return np.degrees(np.arccos(np.clip(front, -1, 1))), np.degrees(np.arccos(np.clip(rear, -1, 1)))


def straddling_benches(motion: Motion) -> np.ndarray:
    """Which bench straddles each junction, at every moment.

    Returns
    -------
    numpy.ndarray of int, shape (n, 3)
        For ``A``, ``T``, ``B`` (columns): the bench whose front handle is past the
        junction and whose rear handle is not yet (0 the head bench), or -1 if none.
    """
    s = motion.path.arc_length(motion.theta)
    joins = junction_arcs_m(motion.path)
    across = (s[:, :-1, None] > joins) & (s[:, 1:, None] <= joins)  # (n, benches, 3)
    return np.where(across.any(axis=1), across.argmax(axis=1), -1)


def _ratios(motion: Motion) -> np.ndarray:
    return motion.speed / motion.speed[:, :1]


# --- the ratios over the whole motion -------------------------------------------------------


def _mark_peak(ax: Axes, answer: HeadSpeed | None, y: float) -> None:
    if answer is not None:
        ax.plot(answer.head_arc_m, y, "*", ms=15, mfc="white", mec=style.INK, mew=1.3, zorder=6)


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
        The head positions of the right-hand column, m.

    Returns
    -------
    matplotlib.figure.Figure
        Top: the largest ratio over the handles. Bottom: a heat map, handle index
        against the head's arc length (m from the S-curve's start), colour the ratio
        (white at 1, red above, blue below; an ``AxesImage`` with gid ``"ratios"`` of
        shape (n_handles, n)). The right-hand column zooms on ``zoom_m``, with the
        benches straddling ``A``, ``T`` and ``B`` traced.
    """
    s = head_arc_m(motion)
    ratios = _ratios(motion)
    best = ratios.max(axis=1)
    across = straddling_benches(motion)
    norm = TwoSlopeNorm(vcenter=1.0, vmin=min(float(ratios.min()), 0.99), vmax=float(best.max()))
    fig, axes = plt.subplots(
        2,
        2,
        figsize=(13, 7.4),
        sharex="col",
        height_ratios=(1, 1.6),
        width_ratios=(1.5, 1),
        layout="constrained",
    )
    axes[0, 1].sharey(axes[0, 0])  # the top row shares its ratio axis; the bottom row does
    # not: the whole motion shows every handle, the zoom only the front of the dragon
    n = motion.dragon.n_handles
    step = 0.5 * float(np.median(np.diff(s))) if s.size > 1 else 0.5
    for col, (lo, hi) in enumerate(((float(s[0]), float(s[-1])), zoom_m)):
        ax = axes[0, col]
        ax.plot(s, best, color="k", lw=0.9)
        ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
        _mark_peak(ax, answer, float(best.max()) if answer is None else answer.peak_ratio)
        ax.grid(alpha=0.3)
        ax.set_xlim(lo, hi)
        image = axes[1, col].imshow(
            ratios.T,
            origin="lower",
            aspect="auto",
            interpolation="nearest",
            cmap="RdBu_r",
            norm=norm,
            extent=(s[0] - step, s[-1] + step, -0.5, n - 0.5),
        )
        image.set_gid("ratios")
        axes[1, col].set_xlim(lo, hi)
        axes[1, col].set_xlabel("head's position s (m from the S-curve's start)")
    for j, name in enumerate(JUNCTIONS):
        k = across[:, j].astype(float)
        k[k < 0] = np.nan
        axes[1, 1].plot(s, k + 0.5, color=style.JUNCTIONS[name], lw=1.4, label=JUNCTION_NAMES[name])
    axes[1, 1].set_ylim(-0.5, min(n, 40) - 0.5)
    axes[1, 1].legend(title="the bench straddling", fontsize=8, loc="upper left")
    if answer is not None:
        axes[1, 1].plot(
            answer.head_arc_m, answer.handle, "*", ms=14, mfc="white", mec=style.INK, zorder=6
        )
    axes[0, 0].set_ylabel("largest ratio")
    axes[1, 0].set_ylabel("handle index (0 = head)")
    axes[0, 0].set_title("The whole motion")
    axes[0, 1].set_title("Zoom: the front of the dragon through the S-curve")
    fig.colorbar(image, ax=axes[1, :], label="handle speed / head speed", shrink=0.9)
    return fig


def plot_ratio_profiles(
    motion: Motion, indices: Sequence[int], *, peak_ratio: float | None = None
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

    Returns
    -------
    matplotlib.figure.Figure
        :func:`dragon_lib.plotting.plot_speed_profile` of the ratios (one ``Line2D`` per
        moment), labelled with the head's position (m from the S-curve's start).
    """
    s = head_arc_m(motion)
    scaled = Motion(
        t=motion.t,
        xy=motion.xy,
        speed=_ratios(motion),
        ds_dt=motion.ds_dt / motion.ds_dt[:, :1],
        theta=motion.theta,
        spiral=motion.path,
        dragon=motion.dragon,
    )
    fig = plot_speed_profile(scaled, indices)
    ax = fig.axes[0]
    for line, i in zip(ax.get_lines(), indices, strict=True):
        line.set_label(f"head at s = {s[i]:.2f} m")
    if peak_ratio is not None:
        ax.axhline(peak_ratio, color=style.INK, lw=0.9, ls=":", label="largest ratio")
    ax.legend(fontsize=8.5, loc="lower right", ncols=2)
    ax.set_ylabel("handle speed / head speed")
    ax.set_title("Speeds along the dragon, as multiples of the head's speed")
    return fig


# --- one moment: the dragon in the S-curve and the speeds along its body --------------------


def _draw_path(ax: Axes, path: UTurnPath, reach_m: float = 60.0) -> None:
    """The coil-in spiral, the two arcs, the coil-out spiral and the junctions."""
    joins = junction_arcs_m(path)
    pieces = (
        (-reach_m, joins[0], style.PATH, "coil-in spiral"),
        (joins[0], joins[1], style.ARCS[0], f"arc 1 (r = {path.radii[0]:.3f} m)"),
        (joins[1], joins[2], style.ARCS[1], f"arc 2 (r = {path.radii[1]:.3f} m)"),
        (joins[2], joins[2] + reach_m, style.PATH, None),
    )
    for lo, hi, colour, label in pieces:
        xy = path.position(path.q_at(np.linspace(lo, hi, 1500)))
        ax.plot(
            *xy.T,
            color=colour,
            lw=2.2 if label and "arc" in label else 0.9,
            zorder=2.5 if label and "arc" in label else 1,
            alpha=0.85,
            label=label,
            ls="--" if label is None else "-",
        )
    ax.add_patch(Circle((0, 0), path.turn_radius_m, fill=False, ec="0.55", lw=0.8, ls=":"))
    points = path.position(path.q_at(joins))
    for name, p in zip(JUNCTIONS, points, strict=True):
        ax.plot(*p, "D", ms=7, mfc=style.JUNCTIONS[name], mec="k", zorder=7)
        ax.annotate(
            name,
            p,
            xytext=(7, 7),
            textcoords="offset points",
            fontsize=12,
            fontweight="bold",
            color=style.JUNCTIONS[name],
            zorder=8,
        )


def _tangent_arrows(ax: Axes, motion: Motion, index: int, bench: int) -> None:
    """The path's tangents at the two handles of ``bench`` and their angles to it."""
    front, rear = bench_angles_deg(motion)
    tangent = motion.path.tangent(motion.theta[index, bench : bench + 2])
    for k, (p, t) in enumerate(zip(motion.xy[index, bench : bench + 2], tangent, strict=True)):
        ax.annotate(
            "", p + 1.3 * t, p, arrowprops={"arrowstyle": "->", "lw": 1.6, "color": "k"}, zorder=8
        )
        angle = (front if k == 0 else rear)[index, bench]
        ax.annotate(
            f"{angle:.1f}°",
            p + 1.3 * t,
            xytext=(4, -12),
            textcoords="offset points",
            fontsize=10,
            zorder=8,
            bbox={"fc": "white", "ec": "none", "alpha": 0.8},
        )


def plot_speed_state(
    motion: Motion,
    index: int,
    *,
    limit_m_s: float | None = None,
    window_m: float = 6.5,
    arrows_bench: int | None = None,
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
        Half the side of the left panel's square window round the centre, m.
    arrows_bench : int, optional
        Draw the path's tangents at this bench's handles, with their angles to it.

    Returns
    -------
    matplotlib.figure.Figure
        Left: :func:`dragon_lib.plotting.plot_dragon` on the U-turn path (arc 1 orange,
        arc 2 purple, junctions ``A``, ``T``, ``B`` as diamonds), the benches straddling
        a junction in that junction's colour, the handles coloured by speed. Right: the
        speeds (m/s) against the handle index (``Line2D`` with gid ``"speed"``), the
        straddling benches marked by vertical lines, the fastest handle by a dot.
    """
    dragon = motion.dragon
    speed = motion.speed[index]
    across = straddling_benches(motion)[index]
    fig, (ax, bx) = plt.subplots(
        1, 2, figsize=(14, 6.6), width_ratios=(1, 1.15), layout="constrained"
    )
    plot_dragon(motion, index, ax=ax, show_spiral=False, highlight=(0,), legend=False)
    _draw_path(ax, motion.path, reach_m=8 * window_m)
    benches = next(c for c in ax.collections if c.get_gid() == "benches")
    colours = list(benches.get_facecolors())
    for name, k in zip(JUNCTIONS, across, strict=True):
        if k >= 0:
            colours[k] = style.JUNCTIONS[name]
    benches.set_facecolors(colours)
    dots = ax.scatter(
        *motion.xy[index].T,
        c=speed,
        cmap="viridis",
        s=18,
        zorder=5,
        vmin=float(speed.min()),
        vmax=float(speed.max()),
    )
    fig.colorbar(dots, ax=ax, label="handle speed (m/s)", shrink=0.8)
    if arrows_bench is not None:
        _tangent_arrows(ax, motion, index, arrows_bench)
    ax.set_xlim(-window_m, window_m)
    ax.set_ylim(-window_m, window_m)
    ax.legend(loc="lower left", fontsize=8)
    s_head = float(head_arc_m(motion)[index])
    ax.set_title(f"Head {s_head:.2f} m from A (t = {motion.t[index]:.3f} s)")

    handle = np.arange(dragon.n_handles)
    bx.plot(handle, speed, "-", color="k", lw=1.2, gid="speed")
    bx.plot(handle[:16], speed[:16], "o", color="k", ms=3)
    ties = np.flatnonzero(speed >= speed.max() * (1 - 1e-9))
    names = dragon.handle_names()
    who = names[ties[0]] if ties.size == 1 else f"{names[ties[0]]} to {names[ties[-1]]}"
    bx.plot(
        ties,
        speed[ties],
        "o",
        ms=9,
        mfc="none",
        mec=style.HEAD,
        mew=1.8,
        label=f"fastest: {who}, {speed[ties[0]]:.4f} m/s",
    )
    for name, k in zip(JUNCTIONS, across, strict=True):
        if k >= 0:
            bx.axvspan(
                k,
                k + 1,
                color=style.JUNCTIONS[name],
                alpha=0.3,
                lw=0,
                label=f"{dragon.bench_name(k)} straddles {name}",
            )
    if limit_m_s is not None:
        bx.axhline(limit_m_s, color=style.HEAD, ls="--", lw=1, label=f"limit {limit_m_s:g} m/s")
    bx.set_xscale("symlog", linthresh=20, linscale=1.5)
    bx.set_xlim(0, handle[-1])
    bx.set_xticks([0, 2, 4, 6, 8, 10, 15, 20, 50, 100, 223])
    bx.set_xticklabels(["0", "2", "4", "6", "8", "10", "15", "20", "50", "100", "223"])
    bx.set_xlabel("handle index (0 = head; linear to 20, then logarithmic)")
    bx.set_ylabel("speed (m/s)")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=8.5, loc="best")
    bx.set_title(f"Head speed {speed[0]:.6f} m/s")
    return fig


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
        Left: bars of :func:`bench_factors` for the first ``front_benches`` benches
        (a ``BarContainer``; straddling benches in their junction's colour, the value
        printed above each bar). Right: the running product, each handle's speed over
        the head's, for the whole body (``Line2D`` with gid ``"product"``).
    """
    dragon = motion.dragon
    factors = bench_factors(motion)[index]
    across = straddling_benches(motion)[index]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.8), layout="constrained")
    n = min(front_benches, dragon.n_benches)
    colours = ["#e8b94a"] * n
    for name, k in zip(JUNCTIONS, across, strict=True):
        if 0 <= k < n:
            colours[k] = style.JUNCTIONS[name]
    ax.bar(np.arange(n), factors[:n], color=colours, edgecolor="0.3", width=0.75)
    for k in range(n):
        ax.annotate(
            f"{factors[k]:.4f}",
            (k, factors[k]),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            fontsize=7.5,
            rotation=90,
        )
    lo = float(min(factors[:n].min(), 1.0))
    hi = float(max(factors[:n].max(), 1.0))
    ax.set_ylim(lo - 0.1 * (hi - lo) - 0.02, hi + 0.22 * (hi - lo) + 0.02)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(np.arange(n))
    ax.set_xticklabels(["head"] + [str(k) for k in range(1, n)])
    ax.set_xlabel("bench (head, then body bench 1, 2, ...)")
    ax.set_ylabel("factor (T_front·e) / (T_rear·e)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=style.JUNCTIONS[m]) for m in JUNCTIONS]
    ax.legend(
        handles,
        [f"straddles {JUNCTION_NAMES[m]}" for m in JUNCTIONS],
        fontsize=8,
        loc="upper right",
    )
    ax.set_title("Speed factor of each bench: rear handle / front handle")
    product = np.r_[1.0, np.cumprod(factors)]
    bx.plot(np.arange(dragon.n_handles), product, color="k", lw=1.3, gid="product")
    bx.plot(np.arange(16), product[:16], "o", color="k", ms=3)
    for name, k in zip(JUNCTIONS, across, strict=True):
        if k >= 0:
            bx.axvspan(k, k + 1, color=style.JUNCTIONS[name], alpha=0.3, lw=0)
    bx.set_xscale("symlog", linthresh=20, linscale=1.5)
    bx.set_xlim(0, dragon.n_handles - 1)
    bx.set_xticks([0, 2, 4, 6, 8, 10, 15, 20, 50, 100, 223])
    bx.set_xticklabels(["0", "2", "4", "6", "8", "10", "15", "20", "50", "100", "223"])
    bx.set_xlabel("handle index (linear to 20, then logarithmic)")
    bx.set_ylabel("handle speed / head speed")
    bx.grid(alpha=0.3)
    bx.set_title("The running product of the factors")
    return fig


def plot_junction_factors(motion: Motion, answer: HeadSpeed | None = None) -> Figure:
    """The factors of the benches straddling ``A``, ``T`` and ``B`` as the head moves.

    Parameters
    ----------
    motion : Motion
        A U-turn result on a fine grid of moments around the peak.
    answer : HeadSpeed, optional
        Its peak is starred.

    Returns
    -------
    matplotlib.figure.Figure
        Against the head's position (m from ``A``): one ``Line2D`` per junction (label
        starting with the junction's letter; NaN while no bench straddles it), the head
        bench's own factor dashed (label ``"head bench"``), and the largest ratio over
        the handles in black (label ``"largest ratio"``).
    """
    s = head_arc_m(motion)
    factors = bench_factors(motion)
    across = straddling_benches(motion)
    rows = np.arange(s.size)
    fig, ax = plt.subplots(figsize=(11, 5), layout="constrained")
    ax.plot(s, _ratios(motion).max(axis=1), color="k", lw=2.4, label="largest ratio", zorder=3)
    for j, name in enumerate(JUNCTIONS):
        value = np.where(across[:, j] >= 0, factors[rows, np.maximum(across[:, j], 0)], np.nan)
        ax.plot(
            s,
            value,
            color=style.JUNCTIONS[name],
            lw=1.5,
            label=f"{JUNCTION_NAMES[name]}: factor of the bench across it",
        )
    ax.plot(s, factors[:, 0], ls="--", color=style.HEAD, lw=1.2, label="head bench", zorder=4)
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    _mark_peak(ax, answer, 0.0 if answer is None else answer.peak_ratio)
    ax.set_xlim(s[0], s[-1])
    ax.set_xlabel("head's position s (m from the S-curve's start)")
    ax.set_ylabel("factor, ratio")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8.5, loc="upper right")
    return fig


# --- the scan does not miss the peak --------------------------------------------------------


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
        Left: the largest ratio over the handles on a fine grid (gid ``"fine"``) and the
        samples of each scan (one marker ``Line2D`` per step, label ``"step ... m"``),
        each result's refined peak as a star. Right: the sampled maximum (hollow) and the
        refined peak ratio (filled) against the step, log x.
    """
    steps = sorted(results)
    centre = results[steps[0]].head_arc_m
    s = np.arange(centre - half_width_m, centre + half_width_m, fine_step_m)
    fine = u_turn(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon).speed.max(axis=1)
    fig, (ax, bx) = plt.subplots(
        1, 2, figsize=(13, 4.8), width_ratios=(1.6, 1), layout="constrained"
    )
    ax.plot(s, fine, color="0.3", lw=1.0, gid="fine", label=f"every {fine_step_m * 1e3:g} mm")
    colours = plt.cm.plasma(np.linspace(0.05, 0.8, len(steps)))
    for step, colour in zip(steps, colours, strict=True):
        r = results[step]
        x, y, _ = r.scan
        inside = (x >= s[0]) & (x <= s[-1])
        ax.plot(
            x[inside],
            y[inside],
            "o",
            color=colour,
            ms=4 + 2 * (step == steps[-1]),
            label=f"step {step:g} m",
        )
        ax.plot(r.head_arc_m, r.peak_ratio, "*", ms=13, mfc=colour, mec="k", zorder=5)
        bx.plot(step, y.max(), "o", mfc="white", mec=colour, ms=8, mew=1.6)
        bx.plot(step, r.peak_ratio, "o", color=colour, ms=6)
    ax.set_xlabel("head's position s (m from the S-curve's start)")
    ax.set_ylabel("largest ratio over the handles")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8.5)
    ax.set_title("Samples of the scan near the peak; stars: after refinement")
    bx.axhline(fine.max(), color="0.3", lw=0.9, ls=":", label="fine grid's maximum")
    bx.plot([], [], "o", mfc="white", mec="k", label="largest sample")
    bx.plot([], [], "o", color="k", label="after refinement")
    bx.set_xscale("log")
    bx.set_xlabel("scan step (m)")
    bx.set_ylabel("peak ratio")
    bx.grid(alpha=0.3, which="both")
    bx.legend(fontsize=8.5)
    return fig


# --- the answer against the ratio of the radii ----------------------------------------------


def plot_speed_vs_ratio(
    ratios: Sequence[float], results: Sequence[HeadSpeed], *, head_spacing_m: float = 2.86
) -> Figure:
    """The largest head speed against the ratio ``k`` of the S-curve's radii.

    Parameters
    ----------
    ratios : sequence of float
        The ratios ``k = r1 / r2``.
    results : sequence of HeadSpeed
        :func:`dragon_lib.max_head_speed` at each ratio.
    head_spacing_m : float
        The head bench's handle spacing, m, compared with arc 2's diameter.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the largest head speed (m/s, dots with gid ``"speed"``). Right: the
        diameter of arc 2 (m) against ``k`` on a fine grid, with the head bench's
        spacing as a horizontal line.
    """
    k = np.asarray(ratios, dtype=float)
    speed = np.array([r.speed_m_s for r in results])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.4), layout="constrained")
    ax.plot(k, speed, "o-", color="#2e6fb7", gid="speed")
    for x, r in zip(k, results, strict=True):
        ax.annotate(
            f"{r.speed_m_s:.3f}",
            (x, r.speed_m_s),
            xytext=(6, 4),
            textcoords="offset points",
            fontsize=8.5,
        )
    ax.set_xlabel("k = r1 / r2")
    ax.set_ylabel("largest head speed (m/s)")
    ax.grid(alpha=0.3)
    fine = np.linspace(k.min(), k.max(), 200)
    diameter = np.array([2 * UTurnPath(ratio=float(x)).radii[1] for x in fine])
    bx.plot(fine, diameter, color=style.ARCS[1], label="diameter of arc 2")
    bx.axhline(head_spacing_m, color=style.HEAD, ls="--", label="head bench's handle spacing")
    bx.set_xlabel("k = r1 / r2")
    bx.set_ylabel("m")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=9)
    return fig


# --- the widget -----------------------------------------------------------------------------


def speed_explorer(
    motion: Motion | None = None,
    *,
    head_speed: float | None = None,
    limit_m_s: float = MAX_HANDLE_SPEED_M_S,
    step_m: float = 0.25,
    speed_range: tuple[float, float] = (0.5, 2.0),
) -> ipywidgets.interactive:
    """Sliders for the head's position and speed that redraw :func:`plot_speed_state`.

    Parameters
    ----------
    motion : Motion, optional
        The moments to explore; default: :func:`dragon_lib.u_turn` every ``step_m`` of
        the head's path from -100 m until the tail's rear handle leaves the S-curve, at
        ``head_speed``.
    head_speed : float, optional
        Used only when ``motion`` is omitted, m/s; default: the largest head speed
        (:func:`dragon_lib.max_head_speed`), so the fastest handle touches the limit.
    limit_m_s : float
        The limit drawn, m/s.
    step_m : float
        The slider's step, m.
    speed_range : (float, float)
        The head-speed slider's range, m/s.

    Returns
    -------
    ipywidgets.interactive
        A FloatSlider "head s (m)" (``.kwargs_widgets[0]``) over the head's positions and
        one "head speed (m/s)" (``.kwargs_widgets[1]``, starting at the motion's head
        speed), then :func:`plot_speed_state` at the nearest moment and one line naming
        the fastest handle and whether it is within the limit. The positions depend on
        the head's place only and every speed is proportional to the head's, so a
        different head speed rescales the motion exactly (no new computation). The
        redraw runs once at construction.
    """
    import ipywidgets as widgets
    from IPython.display import display

    from ..head_speed import max_head_speed
    from ..uturn import tail_exit_arc_m

    if motion is None:
        if head_speed is None:
            head_speed = max_head_speed(limit_m_s).speed_m_s
        end = tail_exit_arc_m(UTurnPath(1.7)) + step_m
        motion = u_turn(np.arange(-100.0, end, step_m) / head_speed, head_speed=head_speed)
    s = head_arc_m(motion)
    slider = widgets.FloatSlider(
        value=float(s[np.argmax(motion.speed.max(axis=1))]),
        min=float(s[0]),
        max=float(s[-1]),
        step=float(np.median(np.diff(s))) if s.size > 1 else 1.0,
        description="head s (m)",
        readout_format=".2f",
        continuous_update=False,
        style={"description_width": "initial"},
        layout=widgets.Layout(width="620px"),
    )

    v0 = float(motion.speed[0, 0])  # the head's speed in ``motion``
    lo, hi = speed_range
    speed_slider = widgets.FloatSlider(
        value=min(max(v0, lo), hi),
        min=lo,
        max=hi,
        step=0.001,
        description="head speed (m/s)",
        readout_format=".3f",
        continuous_update=False,
        style={"description_width": "initial"},
        layout=widgets.Layout(width="620px"),
    )

    def show(head_s: float, head_speed: float) -> None:
        k = int(np.argmin(np.abs(s - head_s)))
        f = head_speed / v0
        moment = replace(motion, t=motion.t / f, speed=motion.speed * f, ds_dt=motion.ds_dt * f)
        fig = plot_speed_state(moment, k, limit_m_s=limit_m_s)
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area
        fastest = int(np.argmax(moment.speed[k]))
        top = float(moment.speed[k, fastest])
        verdict = "within" if top <= limit_m_s else "OVER"
        print(
            f"head at s = {s[k]:.2f} m, t = {moment.t[k]:.3f} s, head speed {head_speed:.3f} m/s: "
            f"fastest handle {motion.dragon.handle_names()[fastest]} at {top:.6f} m/s "
            f"({verdict} the {limit_m_s:g} m/s limit)"
        )

    return widgets.interactive(show, head_s=slider, head_speed=speed_slider)
