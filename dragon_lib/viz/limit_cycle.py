r"""Figures and a widget for the seed paper's "limit cycle" model (its Q3 method).

The model is the one of :mod:`dragon_lib.limit_cycle`: the paper's eq. (25),

.. math:: \frac{dr}{d\theta} = b - \lambda\,\operatorname{sech}^2(\alpha(r - r_c)),
          \qquad r(0) = r_0,\quad \theta \in [0, \theta_{max}],

integrated with ``odeint`` as printed (reading ``"published"``: the spiral coils out) or
with its sign reversed (reading ``"inward"``), and a bisection on :math:`b` that compares
:math:`r(\theta_{max})` with :math:`r_c` (its printed rule or the corrected one). Every
number drawn here comes from that module (the trajectories, the bisections, the final
radius against ``b``, the sweeps, the closed form without the control term); this one
only draws. Lengths in m, angles in rad.

Each figure is a layout of ``draw_*(ax, ...)`` panels, which draw on a given Axes and
return it: :func:`draw_radius_curves` and :func:`draw_spirals` (:func:`plot_trajectories`),
:func:`draw_bisection_bracket` and :func:`draw_bisection_radius` (:func:`plot_bisection`),
:func:`draw_final_radius` (:func:`plot_final_radius`), :func:`draw_pitch_against_lambda`,
:func:`draw_pitch_against` and :func:`draw_reference_pitches`
(:func:`plot_pitch_dependence`), and :func:`draw_disc`. Every ``plot_*`` function returns a
matplotlib ``Figure`` and never shows or saves it. :func:`trajectory_explorer` puts
:func:`plot_trajectories` behind sliders, built with :func:`dragon_lib.viz.widgets.explorer`.

Used in chapter "The paper's limit cycle" (``book/07_limit_cycle.md``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..contest import TURN_RADIUS_M
from ..limit_cycle import (
    PAPER_MIN_PITCH_CM,
    Bisection,
    FinalRadiusCurve,
    LimitCycle,
    final_radius_curve,
    plain_pitch,
    trajectory_end,
)
from . import style
from .widgets import Explorer, choice, explorer, grid

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "draw_bisection_bracket",
    "draw_bisection_radius",
    "draw_disc",
    "draw_final_radius",
    "draw_pitch_against",
    "draw_pitch_against_lambda",
    "draw_radius_curves",
    "draw_reference_pitches",
    "draw_spirals",
    "plot_bisection",
    "plot_final_radius",
    "plot_pitch_dependence",
    "plot_trajectories",
    "trajectory_explorer",
    "trajectory_text",
]

READING_TITLES = {
    "published": "eq. (25) as printed: coils out",
    "inward": "sign reversed (inward reading): coils in",
}
WHERE_WORDS = {"inside": "inside", "outside": "outside", "boundary": "on the boundary of"}


def _colours(n: int) -> np.ndarray:
    return plt.get_cmap(style.SERIES_CMAP)(np.linspace(0.0, 0.85, max(n, 1)))


# --- trajectories ---------------------------------------------------------------------------


def draw_disc(ax: Axes, rc: float, label: str | None = None) -> Axes:
    """The disc ``r <= rc`` (m), shaded in the U-turn disc's colour; returns ``ax``."""
    ax.add_patch(Circle((0, 0), rc, fc=style.DISC, alpha=0.08, ec=style.DISC, lw=1.2, label=label))
    return ax


def _trajectories(model: LimitCycle, bs: Sequence[float], n: int, trajectories):
    return [model.trajectory(b, n=n) for b in bs] if trajectories is None else trajectories


def draw_radius_curves(
    ax: Axes,
    model: LimitCycle,
    bs: Sequence[float],
    *,
    n: int = 2001,
    trajectories: Sequence[tuple[np.ndarray, np.ndarray]] | None = None,
) -> Axes:
    """``r`` (m) against ``theta / 2 pi`` (turns) for each ``b``, with ``r = rc`` and the stalls.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    model : LimitCycle
        The model; its reading and parameters make the title.
    bs : sequence of float
        Pitch coefficients, m/rad: one line each, labelled ``"b = ... m/rad"``.
    n : int
        Angles per trajectory (when ``trajectories`` is not given).
    trajectories : sequence of (theta, r), optional
        ``model.trajectory(b, n=n)`` for each ``b``, if already computed.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, with the line ``r = rc`` (label ``"$r_c$ = ... m"``) and, in the inward
        reading where the spiral stalls (``lambda >= b``), its stall radius dotted.
    """
    trajectories = _trajectories(model, bs, n, trajectories)
    for b, (theta, r), colour in zip(bs, trajectories, _colours(len(bs)), strict=True):
        ax.plot(theta / (2 * math.pi), r, color=colour, lw=1.5, label=f"b = {b:.4g} m/rad")
        stall = model.stall_radius(b)
        if model.reading == "inward" and math.isfinite(stall):
            ax.axhline(stall, color=colour, lw=0.9, ls=":")
    ax.axhline(model.rc, color=style.DISC, lw=1.0, ls="--", label=f"$r_c$ = {model.rc:g} m")
    ax.set_xlabel(r"$\theta / 2\pi$ (turns)")
    ax.set_ylabel("r (m)")
    ax.set_xlim(0.0, model.theta_max / (2 * math.pi))
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=style.SMALL_PT, framealpha=0.95)
    ax.set_title(
        f"{READING_TITLES[model.reading]}\n"
        f"λ = {model.lam:g} m/rad, α = {model.alpha:g} 1/m, $r_0$ = {model.r0:g} m",
        fontsize=style.TEXT_PT,
    )
    return ax


def draw_spirals(
    ax: Axes,
    model: LimitCycle,
    bs: Sequence[float],
    *,
    n: int = 2001,
    trajectories: Sequence[tuple[np.ndarray, np.ndarray]] | None = None,
) -> Axes:
    """The spirals of :func:`draw_radius_curves` in the plane, the disc and the start.

    Same parameters as :func:`draw_radius_curves`. Draws ``(r cos theta, r sin theta)``
    for each ``b`` (m), the disc ``r <= rc`` shaded and the start ``(r0, 0)`` marked, on
    equal axes that hold every spiral; returns ``ax``.
    """
    trajectories = _trajectories(model, bs, n, trajectories)
    extent = model.r0
    for (theta, r), colour in zip(trajectories, _colours(len(bs)), strict=True):
        ax.plot(r * np.cos(theta), r * np.sin(theta), color=colour, lw=0.8)
        extent = max(extent, float(np.abs(r).max()))
    draw_disc(ax, model.rc, label=f"disc $r \\leq$ {model.rc:g} m")
    ax.plot(model.r0, 0.0, "o", color=style.CURVE, ms=4, label=f"start, $r_0$ = {model.r0:g} m")
    lim = 1.05 * extent
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left", fontsize=style.SMALL_PT, framealpha=0.9)
    return ax


def plot_trajectories(
    models: LimitCycle | Sequence[LimitCycle],
    bs: Sequence[float],
    *,
    n: int = 2001,
    width_in: float = style.COLUMN_IN,
) -> Figure:
    """The model's spiral :math:`r(\\theta)` for several ``b``: against the angle and in the plane.

    Parameters
    ----------
    models : LimitCycle or sequence of LimitCycle
        One row of panels per model (e.g. the two readings).
    bs : sequence of float
        Pitch coefficients ``b``, m/rad: one line per value in every row.
    n : int
        Angles per trajectory (``LimitCycle.trajectory``).
    width_in : float
        The figure's width, inches (default the book's column, so that its text is shown
        at its own size; the height is 4.3 inches a model, scaled with it).

    Returns
    -------
    matplotlib.figure.Figure
        Per model, two axes. Left (:func:`draw_radius_curves`): ``r`` (m) against
        ``theta / 2 pi`` (turns), one line per ``b`` labelled ``"b = ... m/rad"`` (x data
        ``theta / 2 pi``, y data ``r``), the line ``r = rc`` and, where the spiral stalls
        (``lambda >= b``), its stall radius dotted. Right (:func:`draw_spirals`): the same
        spirals as ``(r cos theta, r sin theta)`` with the disc ``r <= rc`` shaded and the
        start marked. The title names the reading and the parameters. One legend under
        the panels names the lines of every row (the rows share ``bs``, ``rc`` and ``r0``):
        inside panels this narrow it would hide the curves.
    """
    models = [models] if isinstance(models, LimitCycle) else list(models)
    fig, axes = plt.subplots(
        len(models),
        2,
        figsize=style.figsize(4.3 * len(models) * min(1.0, width_in / 9.0), width_in),
        width_ratios=(1.55, 1.0),
        layout="constrained",
        squeeze=False,
    )
    for model, (ax_r, ax_xy) in zip(models, axes, strict=True):
        trajectories = [model.trajectory(b, n=n) for b in bs]
        draw_radius_curves(ax_r, model, bs, trajectories=trajectories)
        draw_spirals(ax_xy, model, bs, trajectories=trajectories)
    handles, labels = [], []
    for ax in axes[0]:
        h, lab = ax.get_legend_handles_labels()
        handles += h
        labels += lab
    for ax in axes.flat:
        ax.get_legend().remove()
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncols=min(len(labels), 4),
        fontsize=style.SMALL_PT,
        frameon=False,
    )
    return fig


# --- the bisection --------------------------------------------------------------------------


def draw_bisection_bracket(ax: Axes, result: Bisection, title: str = "") -> Axes:
    """``b_low``, ``b_high`` and ``b_mid`` (m/rad) at each step of a bisection.

    Lines labelled ``"$b_{low}$"``, ``"$b_{high}$"``, ``"$b_{mid}$"``, x data the step 1,
    2, ... of ``result.history``; returns ``ax``.
    """
    history = np.array(result.history, dtype=float)
    step = np.arange(1, len(history) + 1)
    ax.plot(step, history[:, 0], "s-", color=style.LOW, ms=3.5, lw=1.0, label="$b_{low}$")
    ax.plot(step, history[:, 1], "^-", color=style.HIGH, ms=3.5, lw=1.0, label="$b_{high}$")
    ax.plot(step, history[:, 2], "o", color=style.CURVE, ms=2.5, label="$b_{mid}$")
    ax.set_ylabel("b (m/rad)")
    ax.set_title(title, fontsize=style.TEXT_PT)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=style.SMALL_PT)
    return ax


def draw_bisection_radius(ax: Axes, result: Bisection, rc: float = TURN_RADIUS_M) -> Axes:
    """The final radius at ``b_mid`` (m) at each step of a bisection, and ``r = rc``.

    The line labelled ``r"$r(\\theta_{max})$"`` (x data the step) and the target ``rc``
    (m) dashed; returns ``ax``.
    """
    history = np.array(result.history, dtype=float)
    step = np.arange(1, len(history) + 1)
    ax.plot(
        step, history[:, 3], "o-", color=style.CURVE, ms=2.5, lw=0.8, label=r"$r(\theta_{max})$"
    )
    ax.axhline(rc, color=style.DISC, ls="--", lw=1.0, label=f"$r_c$ = {rc:g} m")
    ax.set_xlabel("step")
    ax.set_ylabel(r"$r(\theta_{max})$ at $b_{mid}$ (m)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=style.SMALL_PT)
    return ax


def plot_bisection(
    printed: Bisection, corrected: Bisection, *, rc: float = TURN_RADIUS_M
) -> Figure:
    """The steps of the printed and the corrected bisection side by side.

    Parameters
    ----------
    printed : Bisection
        ``bisect_b(..., rule="published")`` (on either reading).
    corrected : Bisection
        ``bisect_b(..., rule="corrected")`` on the inward reading.
    rc : float
        The target radius, m.

    Returns
    -------
    matplotlib.figure.Figure
        Two columns (printed, corrected), two rows. Top (:func:`draw_bisection_bracket`):
        ``b_low``, ``b_high`` and ``b_mid`` (m/rad) at each step; the printed one on a log
        scale, since ``b_high`` halves each step. Bottom (:func:`draw_bisection_radius`):
        the final radius at ``b_mid`` (m) and ``r = rc``.
    """
    fig, axes = plt.subplots(2, 2, figsize=style.figsize(6.4), sharex="col", layout="constrained")
    titles = (
        "as printed: both branches set $b_{high} = b_{mid}$",
        "corrected: $r > r_c$ raises $b_{low}$",
    )
    for col, (result, title) in enumerate(zip((printed, corrected), titles, strict=True)):
        draw_bisection_bracket(axes[0, col], result, title)
        draw_bisection_radius(axes[1, col], result, rc)
    axes[0, 0].set_yscale("symlog", linthresh=1e-6)
    axes[0, 0].set_ylim(bottom=min(0.0, float(np.min(np.array(printed.history)[:, :3]))))
    return fig


# --- the final radius against b -------------------------------------------------------------


def draw_final_radius(
    ax: Axes,
    model: LimitCycle,
    alphas: Sequence[float],
    curves: Sequence[FinalRadiusCurve],
    results: Sequence[Bisection] | None = None,
    *,
    zoom: bool = False,
) -> Axes:
    """The inward reading's final radius against ``b``, one curve per ``alpha``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    model : LimitCycle
        Supplies ``lam``, ``r0``, ``rc``, ``theta_max`` for the lines and the title.
    alphas : sequence of float
        The sharpness of each curve, 1/m (labels ``"α = ... 1/m"``).
    curves : sequence of FinalRadiusCurve
        :func:`dragon_lib.limit_cycle.final_radius_curve` for each ``alpha`` (same ``b``).
    results : sequence of Bisection, optional
        The corrected bisection for each ``alpha``, marked at ``(b, final_radius_m)``
        (label ``"bisection, α = ..."``).
    zoom : bool
        False: the whole range, with the labels, title and legend; True: ``r`` near ``rc``
        and ``b`` near ``lambda``.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, with the stall radii dotted, the lines ``r = rc`` and ``b = lambda`` and
        the plain spiral ``r0 - b theta_max`` dash-dotted.
    """
    for k, (alpha, curve, colour) in enumerate(
        zip(alphas, curves, _colours(len(alphas)), strict=True)
    ):
        ax.plot(curve.b, curve.final_radius_m, color=colour, lw=1.5, label=f"α = {alpha:g} 1/m")
        ax.plot(curve.b, curve.stall_radius_m, color=colour, lw=0.9, ls=":")
        if results is not None:
            res = results[k]
            ax.plot(
                res.b,
                res.final_radius_m,
                "o",
                color=colour,
                mec=style.CURVE,
                ms=6,
                zorder=5,
                label=f"bisection, α = {alpha:g}",
            )
    bs, plain = curves[0].b, curves[0].plain_radius_m
    ax.plot(
        bs, plain, color=style.GUIDE, lw=1.0, ls="-.", label=r"plain spiral $r_0 - b\theta_{max}$"
    )
    ax.axhline(model.rc, color=style.DISC, ls="--", lw=1.0)
    ax.axvline(model.lam, color=style.GUIDE, ls="--", lw=0.8)
    ax.set_xlabel("b (m/rad)")
    ax.set_ylabel(r"final radius $r(\theta_{max})$ (m)")
    ax.grid(alpha=0.3)
    if zoom:
        width = max(0.25 * model.lam, 0.01)
        ax.set_xlim(model.lam - width, model.lam + width)
        ax.set_ylim(model.rc - 0.5, model.rc + 0.5)
        ax.set_title(
            "near $b = \\lambda$, $r = r_c$ (dotted: stall radius)", fontsize=style.TEXT_PT
        )
    else:
        _label_whole_range(ax, model, bs, plain)
    return ax


def _label_whole_range(ax: Axes, model: LimitCycle, bs: np.ndarray, plain: np.ndarray) -> None:
    """Limits, labels, title and legend of :func:`draw_final_radius` over the whole range."""
    ax.set_xlim(bs.min(), bs.max())
    ax.set_ylim(min(0.0, float(plain.min())), model.r0)
    ax.annotate(
        f"$b = \\lambda$ = {model.lam:g}",
        (model.lam, model.r0),
        xytext=(4, -14),
        textcoords="offset points",
        fontsize=style.LABEL_PT,
    )
    ax.text(bs.min(), model.rc, f" $r_c$ = {model.rc:g} m", va="bottom", fontsize=style.LABEL_PT)
    ax.set_title(
        f"inward reading, λ = {model.lam:g} m/rad, {model.theta_max / (2 * math.pi):g} turns "
        f"from $r_0$ = {model.r0:g} m",
        fontsize=style.TEXT_PT,
    )
    ax.legend(loc="lower left", fontsize=style.SMALL_PT, ncol=2)


def plot_final_radius(
    model: LimitCycle,
    bs: Sequence[float],
    alphas: Sequence[float],
    results: Sequence[Bisection] | None = None,
) -> Figure:
    """The final radius :math:`r(\\theta_{max})` of the inward reading against ``b``.

    Parameters
    ----------
    model : LimitCycle
        Supplies ``lam``, ``r0``, ``rc``, ``theta_max`` (its reading is set to inward).
    bs : sequence of float
        Pitch coefficients, m/rad (the x grid).
    alphas : sequence of float
        One curve per sharpness ``alpha``, 1/m (at least one).
    results : sequence of Bisection, optional
        The corrected bisection for each ``alpha``; each result is marked with a dot
        at ``(result.b, result.final_radius_m)`` (label ``"bisection, alpha = ..."``).

    Returns
    -------
    matplotlib.figure.Figure
        Top: the curves of :func:`dragon_lib.limit_cycle.final_radius_curve` (labelled
        ``"alpha = ... 1/m"``), the stall radius ``rc + arccosh(sqrt(lambda / b)) / alpha``
        dotted for ``b <= lambda``, the lines ``r = rc`` and ``b = lambda`` and the plain
        spiral ``r0 - b theta_max``. Bottom: a zoom on ``r`` near ``rc`` and ``b`` near
        ``lambda`` with the same curves (:func:`draw_final_radius` both). Stacked, the
        column's width: side by side the panels' text would be shown too small.
    """
    inward = model.with_(reading="inward")
    curves = [final_radius_curve(inward.with_(alpha=alpha), bs) for alpha in alphas]
    fig, (ax, zoom) = plt.subplots(
        2, 1, figsize=style.figsize(7.8), height_ratios=(1.3, 1), layout="constrained"
    )
    draw_final_radius(ax, inward, alphas, curves, results)
    draw_final_radius(zoom, inward, alphas, curves, results, zoom=True)
    return fig


# --- what the answer depends on -------------------------------------------------------------


def draw_reference_pitches(ax: Axes, collision_pitch_m: float | None = None) -> Axes:
    """The printed 45.03 cm and, if given, the collision-based pitch (m) as horizontal lines.

    Labels ``'printed "R = 45.03 cm"'`` and ``"collision-based pitch ... m"``; returns
    ``ax`` (with a grid).
    """
    if collision_pitch_m is not None:
        ax.axhline(
            collision_pitch_m,
            color=style.INK,
            lw=1.0,
            label=f"collision-based pitch {collision_pitch_m:.4f} m",
        )
    ax.axhline(
        PAPER_MIN_PITCH_CM / 100,
        color=style.DISC,
        lw=1.4,
        ls=(0, (2, 3)),
        label=f'printed "R = {PAPER_MIN_PITCH_CM:g} cm"',
    )
    ax.grid(alpha=0.3)
    return ax


def draw_pitch_against_lambda(
    ax: Axes,
    lams: Sequence[float],
    pitch_by_alpha: Mapping[float, Sequence[float]],
    *,
    collision_pitch_m: float | None = None,
    model: LimitCycle | None = None,
) -> Axes:
    """The corrected bisection's pitch (m) against ``lambda`` (m/rad), one line per ``alpha``.

    Lines labelled ``"α = ... 1/m"`` (y data ``pitch_by_alpha[alpha]``), the line
    ``2 pi lambda`` (label ``"2π λ"``) and :func:`draw_reference_pitches`; ``model``
    (default ``LimitCycle()``) names ``r0`` and the turns in the title. Returns ``ax``.
    """
    model = LimitCycle() if model is None else model
    lams = np.asarray(lams, dtype=float)
    for (alpha, pitch), colour in zip(
        pitch_by_alpha.items(), _colours(len(pitch_by_alpha)), strict=True
    ):
        ax.plot(lams, pitch, "o-", color=colour, ms=3, lw=1.3, label=f"α = {alpha:g} 1/m")
    ax.plot(lams, 2 * math.pi * lams, color=style.GUIDE, ls="-.", lw=1.0, label="2π λ")
    draw_reference_pitches(ax, collision_pitch_m)
    ax.set_xlabel("λ (m/rad)")
    ax.set_ylabel("pitch 2πb from the bisection (m)")
    ax.set_ylim(0.0, 1.15 * max(float(np.max(p)) for p in pitch_by_alpha.values()))
    ax.set_title(
        f"against λ ($r_0$ = {model.r0:g} m, {model.theta_max / (2 * math.pi):g} turns)",
        fontsize=style.TEXT_PT,
    )
    ax.legend(loc="upper left", fontsize=style.SMALL_PT)
    return ax


def draw_pitch_against(
    ax: Axes,
    x: Sequence[float],
    pitch: Sequence[float],
    plain: Sequence[float],
    xlabel: str,
    *,
    collision_pitch_m: float | None = None,
    title: str = "",
    legend: bool = True,
) -> Axes:
    """The bisection's pitch (m, label ``"bisection"``) and the plain spiral's (``"λ = 0"``)
    against one input ``x``, with :func:`draw_reference_pitches` and, if ``legend``, a
    legend; returns ``ax``."""
    ax.plot(x, pitch, "o-", color=style.LOW, ms=3.5, lw=1.3, label="bisection")
    ax.plot(x, plain, color=style.GUIDE, ls="-.", lw=1.0, label="λ = 0")
    draw_reference_pitches(ax, collision_pitch_m)
    ax.set_xlabel(xlabel)
    ax.set_title(title, fontsize=style.TEXT_PT)
    if legend:
        ax.legend(loc="best", fontsize=style.SMALL_PT)
    return ax


def plot_pitch_dependence(
    lams: Sequence[float],
    pitch_by_alpha: dict[float, Sequence[float]],
    r0s: Sequence[float],
    pitch_by_r0: Sequence[float],
    turns: Sequence[float],
    pitch_by_turns: Sequence[float],
    *,
    collision_pitch_m: float | None = None,
    model: LimitCycle | None = None,
) -> Figure:
    """The corrected bisection's pitch against the model's free inputs.

    Parameters
    ----------
    lams : sequence of float
        Control strengths ``lambda``, m/rad (x of the top panel).
    pitch_by_alpha : dict of float to sequence of float
        For each ``alpha`` (1/m), the pitch at each ``lam``, m
        (:func:`dragon_lib.limit_cycle.pitch_sweep`).
    r0s, pitch_by_r0 : sequence of float
        Starting radii, m, and the pitch at each (other inputs from ``model``), m.
    turns, pitch_by_turns : sequence of float
        The angle range ``theta_max / 2 pi``, turns, and the pitch at each, m.
    collision_pitch_m : float, optional
        The collision-based smallest pitch (chapter "The smallest pitch"), drawn as a line.
    model : LimitCycle, optional
        The base model of the bottom panels, for their titles and the ``lambda = 0``
        lines (default: ``LimitCycle()``).

    Returns
    -------
    matplotlib.figure.Figure
        Three axes of pitch (m), in this order. Top, the column's width: against
        ``lambda`` (:func:`draw_pitch_against_lambda`: one line per ``alpha``, labelled
        ``"alpha = ... 1/m"``, and the line ``2 pi lambda`` labelled ``"2π λ"``, with its
        legend). Bottom, side by side: against ``r0`` and against the turns
        (:func:`draw_pitch_against`: lines labelled ``"bisection"``, with the plain spiral
        ``2 pi (r0 - rc) / theta_max`` of :func:`dragon_lib.limit_cycle.plain_pitch`
        labelled ``"λ = 0"``), one legend under both (inside panels this narrow it would
        hide the curves). Every panel shows the printed 45.03 cm and, if given, the
        collision-based pitch.
    """
    model = LimitCycle() if model is None else model
    fig = plt.figure(figsize=style.figsize(7.4), layout="constrained")
    rows = fig.add_gridspec(2, 2, height_ratios=(1.2, 1))
    ax_l = fig.add_subplot(rows[0, :])
    ax_r0 = fig.add_subplot(rows[1, 0])
    ax_t = fig.add_subplot(rows[1, 1])
    draw_pitch_against_lambda(
        ax_l, lams, pitch_by_alpha, collision_pitch_m=collision_pitch_m, model=model
    )
    turns_of = model.theta_max / (2 * math.pi)
    draw_pitch_against(
        ax_r0,
        r0s,
        pitch_by_r0,
        [plain_pitch(model, r0=r0) for r0 in r0s],
        "$r_0$ (m)",
        collision_pitch_m=collision_pitch_m,
        title=f"against $r_0$\n(λ = {model.lam:g}, α = {model.alpha:g}, {turns_of:g} turns)",
        legend=False,
    )
    draw_pitch_against(
        ax_t,
        turns,
        pitch_by_turns,
        [plain_pitch(model, theta_max=2 * math.pi * t) for t in turns],
        r"$\theta_{max} / 2\pi$ (turns)",
        collision_pitch_m=collision_pitch_m,
        title=f"against the angle range\n($r_0$ = {model.r0:g} m)",
        legend=False,
    )
    ax_r0.set_ylabel("pitch 2πb (m)")
    fig.legend(
        *ax_r0.get_legend_handles_labels(),
        loc="outside lower center",
        ncols=2,
        fontsize=style.SMALL_PT,
        frameon=False,
    )
    return fig


# --- the classroom widget -------------------------------------------------------------------


def trajectory_text(model: LimitCycle, b: float) -> str:
    """One line: where the spiral of ``b`` ends and whether it stalls, for the widget.

    The numbers are :func:`dragon_lib.limit_cycle.trajectory_end`'s.

    Parameters
    ----------
    model : LimitCycle
        The model.
    b : float
        Pitch coefficient, m/rad.
    """
    end = trajectory_end(model, b)
    text = (
        f"b = {end.b:.4f} m/rad (pitch 2πb = {end.pitch_m:.4f} m): "
        f"r(θ_max) = {end.final_radius_m:.4f} m, "
        f"{WHERE_WORDS[end.where]} the disc r ≤ {end.rc_m:g} m"
    )
    if end.final_radius_m < 0:  # the integrated r went through zero
        text += " (below zero: the curve has run through the centre)"
    if math.isfinite(end.stall_radius_m):
        text += f"; λ ≥ b, so it stalls at {end.stall_radius_m:.4f} m"
    return text


def trajectory_explorer(
    model: LimitCycle | None = None,
    b: float = 0.05,
    *,
    b_grid: tuple[float, float, float] = (0.01, 0.15, 0.02),
    lam_grid: tuple[float, float, float] = (0.0, 0.1, 0.05),
    marks: dict[str, float] | None = None,
) -> Explorer:
    """Sliders for ``b`` and ``lambda`` and a menu for the reading, over the model's spiral.

    Parameters
    ----------
    model : LimitCycle, optional
        The model: its ``alpha``, ``r0`` and ``theta_max`` are kept, its ``lam`` and
        reading are where the controls start; default ``LimitCycle(reading="inward")``.
    b : float
        The first ``b``, m/rad (the nearest grid value).
    b_grid, lam_grid : (float, float, float)
        The grids of ``b`` and ``lambda`` (m/rad) as (first, last, step).
    marks : dict of str to float, optional
        Values of ``b`` to add to its grid by name (the chapter adds the corrected
        bisection's ``b``).

    Returns
    -------
    Explorer
        From :func:`dragon_lib.viz.widgets.explorer`. Its ``kwargs_widgets`` are sliders
        ``b`` and ``λ`` and a menu ``reading``; each state is :func:`plot_trajectories`
        for that model and ``b`` (column width) and :func:`trajectory_text`. 48 states by
        default (54 with one mark).

    Notes
    -----
    Used in chapter "The paper's limit cycle" (``book/07_limit_cycle.md``), after the
    static figure of the same function, and in chapter "For the classroom". To explore
    ``alpha``, ``r0`` or the number of turns, pass a model with other values.
    """
    model = LimitCycle(reading="inward") if model is None else model
    grids = {
        "b": grid("b (m/rad)", *b_grid, start=b, marks=marks, fmt=".4f", unit="m/rad", name="b"),
        "lam": grid("λ (m/rad)", *lam_grid, start=model.lam, fmt=".3f", unit="m/rad", name="λ"),
        "reading": choice(
            "reading",
            [("inward (sign reversed)", "inward"), ("as printed", "published")],
            start=model.reading,
        ),
    }

    def figure(b: float, lam: float, reading: str) -> Figure:
        return plot_trajectories(
            model.with_(lam=lam, reading=reading), [b], width_in=style.WIDGET_IN
        )

    def text(b: float, lam: float, reading: str) -> str:
        return trajectory_text(model.with_(lam=lam, reading=reading), b)

    return explorer(figure, grids, text=text, name="limit-cycle", key=model)
