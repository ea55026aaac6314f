r"""Figures, tables and a widget for the seed paper's "limit cycle" model (its Q3 method).

The model is the one of :mod:`dragon_lib.limit_cycle`: the paper's eq. (25),

.. math:: \frac{dr}{d\theta} = b - \lambda\,\operatorname{sech}^2(\alpha(r - r_c)),
          \qquad r(0) = r_0,\quad \theta \in [0, \theta_{max}],

integrated with ``odeint`` as printed (reading ``"published"``: the spiral coils out) or
with its sign reversed (reading ``"inward"``), and a bisection on :math:`b` that compares
:math:`r(\theta_{max})` with :math:`r_c` (its printed rule or the corrected one). The
"pitch" of a result is :math:`2\pi b`, the turn-to-turn distance of the plain spiral
:math:`r = r_0 - b\theta` of that :math:`b`. Lengths in m, angles in rad.

Every ``plot_*`` function returns a matplotlib ``Figure`` and never shows or saves it.
:func:`trajectory_explorer` puts :func:`plot_trajectories` behind ipywidgets sliders
(ipywidgets and IPython are imported inside it, so ``import dragon_lib`` stays light).

Used in chapter "The paper's limit cycle" (``book/07_limit_cycle.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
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
    LimitCycle,
    bisect_b,
)
from ..tables import Table
from . import style

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = [
    "ALPHA_CHECKED_MAX",
    "bisection_table",
    "corrected_pitch",
    "pitch_sweep",
    "plot_bisection",
    "plot_final_radius",
    "plot_pitch_dependence",
    "plot_trajectories",
    "trajectory_explorer",
    "trajectory_text",
]

ALPHA_CHECKED_MAX = 3.0
"""Largest :math:`\\alpha` (1/m) at which the chapter checks ``LimitCycle.trajectory``
against an independent integrator; the widget's slider stops there."""

READING_TITLES = {
    "published": "eq. (25) as printed: coils out",
    "inward": "sign reversed (inward reading): coils in",
}


def _colours(n: int) -> np.ndarray:
    return plt.get_cmap("viridis")(np.linspace(0.0, 0.85, max(n, 1)))


# --- computations the figures show ----------------------------------------------------------


def corrected_pitch(model: LimitCycle, *, tol: float = 1e-9, **changes) -> Bisection:
    """The corrected bisection on the inward reading of ``model`` with some parameters changed.

    Parameters
    ----------
    model : LimitCycle
        The base model; its ``reading`` is replaced by ``"inward"``.
    tol : float
        Bisection tolerance, m (on the final radius) and m/rad (on the bracket).
    **changes
        ``lam``, ``alpha``, ``r0``, ``rc``, ``theta_max`` to override.

    Returns
    -------
    Bisection
        From ``bisect_b(..., rule="corrected")`` over the bracket ``[0, 0.5]`` m/rad;
        ``.pitch_m`` is ``2 pi b``, m.
    """
    return bisect_b(model.with_(reading="inward", **changes), rule="corrected", tol=tol)


def pitch_sweep(
    model: LimitCycle, name: str, values: Sequence[float], *, tol: float = 1e-9
) -> np.ndarray:
    """:func:`corrected_pitch` for each value of one parameter, m.

    Parameters
    ----------
    model : LimitCycle
        The base model (inward reading used).
    name : {"lam", "alpha", "r0", "rc", "theta_max"}
        The parameter that varies.
    values : sequence of float
        Its values (in its units: m/rad, 1/m, m, m, rad).
    tol : float
        Bisection tolerance.

    Returns
    -------
    numpy.ndarray, shape (len(values),)
        The bisection's pitch ``2 pi b`` for each value, m.
    """
    return np.array([corrected_pitch(model, tol=tol, **{name: v}).pitch_m for v in values])


def bisection_table(result: Bisection, rows: int | None = None) -> Table:
    """The bisection's steps as a table.

    Parameters
    ----------
    result : Bisection
        From :func:`dragon_lib.limit_cycle.bisect_b`.
    rows : int, optional
        Show only the first ``rows`` steps (default: all).

    Returns
    -------
    Table
        One row per step ("step 1", ...): ``b_low``, ``b_high``, ``b_mid`` (m/rad) and the
        final radius ``r(theta_max)`` at ``b_mid`` (m).
    """
    history = np.array(result.history[:rows], dtype=float)
    return Table(
        "Bisection steps",
        ("b_low (m/rad)", "b_high (m/rad)", "b_mid (m/rad)", "r(θ_max) (m)"),
        tuple(f"step {k + 1}" for k in range(len(history))),
        history,
        (6, 6, 6, 4),
    )


# --- trajectories ---------------------------------------------------------------------------


def _draw_disc(ax: Axes, rc: float, label: str | None = None) -> None:
    ax.add_patch(Circle((0, 0), rc, fc=style.DISC, alpha=0.08, ec=style.DISC, lw=1.2, label=label))


def plot_trajectories(
    models: LimitCycle | Sequence[LimitCycle],
    bs: Sequence[float],
    *,
    n: int = 2001,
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

    Returns
    -------
    matplotlib.figure.Figure
        Per model, two axes. Left: ``r`` (m) against ``theta / 2 pi`` (turns), one line
        per ``b`` labelled ``"b = ... m/rad"`` (x data ``theta / 2 pi``, y data ``r``), the
        line ``r = rc`` and, where the spiral stalls (``lambda >= b``), its stall radius
        dotted. Right: the same spirals as ``(r cos theta, r sin theta)`` with the disc
        ``r <= rc`` shaded and the start marked. The title names the reading and the
        parameters.
    """
    models = [models] if isinstance(models, LimitCycle) else list(models)
    fig, axes = plt.subplots(
        len(models),
        2,
        figsize=(11.0, 4.3 * len(models)),
        width_ratios=(1.55, 1.0),
        layout="constrained",
        squeeze=False,
    )
    for model, (ax_r, ax_xy) in zip(models, axes, strict=True):
        extent = model.r0
        for b, colour in zip(bs, _colours(len(bs)), strict=True):
            theta, r = model.trajectory(b, n=n)
            label = f"b = {b:.4g} m/rad"
            ax_r.plot(theta / (2 * math.pi), r, color=colour, lw=1.5, label=label)
            stall = model.stall_radius(b)
            if model.reading == "inward" and math.isfinite(stall):
                ax_r.axhline(stall, color=colour, lw=0.9, ls=":")
            ax_xy.plot(r * np.cos(theta), r * np.sin(theta), color=colour, lw=0.8)
            extent = max(extent, float(np.abs(r).max()))
        ax_r.axhline(model.rc, color=style.DISC, lw=1.0, ls="--", label=f"$r_c$ = {model.rc:g} m")
        ax_r.set_xlabel(r"$\theta / 2\pi$ (turns)")
        ax_r.set_ylabel("r (m)")
        ax_r.set_xlim(0.0, model.theta_max / (2 * math.pi))
        ax_r.grid(alpha=0.3)
        ax_r.legend(loc="best", fontsize=8.5, framealpha=0.95)
        ax_r.set_title(
            f"{READING_TITLES[model.reading]}\n"
            f"λ = {model.lam:g} m/rad, α = {model.alpha:g} 1/m, $r_0$ = {model.r0:g} m",
            fontsize=10,
        )
        _draw_disc(ax_xy, model.rc, label=f"disc $r \\leq$ {model.rc:g} m")
        ax_xy.plot(model.r0, 0.0, "ko", ms=4, label=f"start, $r_0$ = {model.r0:g} m")
        lim = 1.05 * extent
        ax_xy.set_xlim(-lim, lim)
        ax_xy.set_ylim(-lim, lim)
        ax_xy.set_aspect("equal")
        ax_xy.set_xlabel("x (m)")
        ax_xy.set_ylabel("y (m)")
        ax_xy.legend(loc="upper left", fontsize=8, framealpha=0.9)
    return fig


# --- the bisection --------------------------------------------------------------------------


def _draw_steps(ax_b: Axes, ax_r: Axes, result: Bisection, rc: float, title: str) -> None:
    history = np.array(result.history, dtype=float)
    step = np.arange(1, len(history) + 1)
    ax_b.plot(step, history[:, 0], "s-", color=style.LOW, ms=3.5, lw=1.0, label="$b_{low}$")
    ax_b.plot(step, history[:, 1], "^-", color=style.HIGH, ms=3.5, lw=1.0, label="$b_{high}$")
    ax_b.plot(step, history[:, 2], "o", color="k", ms=2.5, label="$b_{mid}$")
    ax_b.set_ylabel("b (m/rad)")
    ax_b.set_title(title, fontsize=10)
    ax_b.grid(alpha=0.3)
    ax_b.legend(loc="best", fontsize=8.5)
    ax_r.plot(step, history[:, 3], "o-", color="k", ms=2.5, lw=0.8, label=r"$r(\theta_{max})$")
    ax_r.axhline(rc, color=style.DISC, ls="--", lw=1.0, label=f"$r_c$ = {rc:g} m")
    ax_r.set_xlabel("step")
    ax_r.set_ylabel(r"$r(\theta_{max})$ at $b_{mid}$ (m)")
    ax_r.grid(alpha=0.3)
    ax_r.legend(loc="best", fontsize=8.5)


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
        Two columns (printed, corrected), two rows. Top: ``b_low``, ``b_high`` and
        ``b_mid`` (m/rad) at each step (lines labelled ``"$b_{low}$"`` etc., x data the
        step 1, 2, ...); the printed one on a log scale, since ``b_high`` halves each
        step. Bottom: the final radius at ``b_mid`` (m) and ``r = rc``.
    """
    fig, axes = plt.subplots(2, 2, figsize=(11.0, 6.4), sharex="col", layout="constrained")
    _draw_steps(*axes[:, 0], printed, rc, "as printed: both branches set $b_{high} = b_{mid}$")
    _draw_steps(*axes[:, 1], corrected, rc, "corrected: $r > r_c$ raises $b_{low}$")
    axes[0, 0].set_yscale("symlog", linthresh=1e-6)
    axes[0, 0].set_ylim(bottom=min(0.0, float(np.min(np.array(printed.history)[:, :3]))))
    return fig


# --- the final radius against b -------------------------------------------------------------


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
        One curve per sharpness ``alpha``, 1/m.
    results : sequence of Bisection, optional
        The corrected bisection for each ``alpha``; each result is marked with a dot
        at ``(result.b, result.final_radius_m)`` (label ``"bisection, alpha = ..."``).

    Returns
    -------
    matplotlib.figure.Figure
        Left: the curves (labelled ``"alpha = ... 1/m"``), the stall radius
        ``rc + arccosh(sqrt(lambda / b)) / alpha`` dotted for ``b <= lambda``, the lines
        ``r = rc`` and ``b = lambda`` and the plain spiral ``r0 - b theta_max``. Right: a
        zoom on ``r`` near ``rc`` and ``b`` near ``lambda`` with the same curves.
    """
    inward = model.with_(reading="inward")
    bs = np.asarray(bs, dtype=float)
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(11.0, 4.3), layout="constrained")
    for k, (alpha, colour) in enumerate(zip(alphas, _colours(len(alphas)), strict=True)):
        m = inward.with_(alpha=alpha)
        r_end = np.array([m.final_radius(b) for b in bs])
        stall = np.array([m.stall_radius(b) for b in bs])
        for a in (ax, zoom):
            a.plot(bs, r_end, color=colour, lw=1.5, label=f"α = {alpha:g} 1/m")
            a.plot(bs, stall, color=colour, lw=0.9, ls=":")
            if results is not None:
                res = results[k]
                a.plot(
                    res.b,
                    res.final_radius_m,
                    "o",
                    color=colour,
                    mec="k",
                    ms=6,
                    zorder=5,
                    label=f"bisection, α = {alpha:g}",
                )
    plain = inward.r0 - bs * inward.theta_max
    for a in (ax, zoom):
        a.plot(
            bs, plain, color="0.55", lw=1.0, ls="-.", label=r"plain spiral $r_0 - b\theta_{max}$"
        )
        a.axhline(inward.rc, color=style.DISC, ls="--", lw=1.0)
        a.axvline(inward.lam, color="0.3", ls="--", lw=0.8)
        a.set_xlabel("b (m/rad)")
        a.grid(alpha=0.3)
    ax.set_ylabel(r"final radius $r(\theta_{max})$ (m)")
    ax.set_xlim(bs.min(), bs.max())
    ax.set_ylim(min(0.0, float(plain.min())), inward.r0)
    ax.annotate(
        f"$b = \\lambda$ = {inward.lam:g}",
        (inward.lam, inward.r0),
        xytext=(4, -14),
        textcoords="offset points",
        fontsize=9,
    )
    ax.text(bs.min(), inward.rc, f" $r_c$ = {inward.rc:g} m", va="bottom", fontsize=9)
    ax.set_title(
        f"inward reading, λ = {inward.lam:g} m/rad, {inward.theta_max / (2 * math.pi):g} turns "
        f"from $r_0$ = {inward.r0:g} m",
        fontsize=10,
    )
    ax.legend(loc="lower left", fontsize=8, ncol=2)
    width = max(0.25 * inward.lam, 0.01)
    zoom.set_xlim(inward.lam - width, inward.lam + width)
    zoom.set_ylim(inward.rc - 0.5, inward.rc + 0.5)
    zoom.set_title("near $b = \\lambda$, $r = r_c$ (dotted: stall radius)", fontsize=10)
    return fig


# --- what the answer depends on -------------------------------------------------------------


def _reference_lines(ax: Axes, collision_pitch_m: float | None) -> None:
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
        Control strengths ``lambda``, m/rad (x of the left panel).
    pitch_by_alpha : dict of float to sequence of float
        For each ``alpha`` (1/m), the pitch at each ``lam``, m (:func:`pitch_sweep`).
    r0s, pitch_by_r0 : sequence of float
        Starting radii, m, and the pitch at each (other inputs from ``model``), m.
    turns, pitch_by_turns : sequence of float
        The angle range ``theta_max / 2 pi``, turns, and the pitch at each, m.
    collision_pitch_m : float, optional
        The collision-based smallest pitch (chapter "The smallest pitch"), drawn as a line.
    model : LimitCycle, optional
        The base model of the middle and right panels, for their titles and the
        ``lambda = 0`` lines (default: ``LimitCycle()``).

    Returns
    -------
    matplotlib.figure.Figure
        Three axes of pitch (m): against ``lambda`` (one line per ``alpha``, labelled
        ``"alpha = ... 1/m"``, and the line ``2 pi lambda`` labelled ``"2π λ"``), against
        ``r0`` and against the turns (lines labelled ``"bisection"``, with the plain
        spiral ``2 pi (r0 - rc) / theta_max`` labelled ``"λ = 0"``). Every panel shows the
        printed 45.03 cm and, if given, the collision-based pitch.
    """
    model = LimitCycle() if model is None else model
    lams = np.asarray(lams, dtype=float)
    fig, (ax_l, ax_r0, ax_t) = plt.subplots(
        1, 3, figsize=(12.5, 4.3), width_ratios=(1.5, 1, 1), layout="constrained"
    )
    for (alpha, pitch), colour in zip(
        pitch_by_alpha.items(), _colours(len(pitch_by_alpha)), strict=True
    ):
        ax_l.plot(lams, pitch, "o-", color=colour, ms=3, lw=1.3, label=f"α = {alpha:g} 1/m")
    ax_l.plot(lams, 2 * math.pi * lams, color="0.5", ls="-.", lw=1.0, label="2π λ")
    _reference_lines(ax_l, collision_pitch_m)
    ax_l.set_xlabel("λ (m/rad)")
    ax_l.set_ylabel("pitch 2πb from the bisection (m)")
    ax_l.set_ylim(0.0, 1.15 * max(float(np.max(p)) for p in pitch_by_alpha.values()))
    ax_l.set_title(
        f"against λ ($r_0$ = {model.r0:g} m, {model.theta_max / (2 * math.pi):g} turns)",
        fontsize=10,
    )
    ax_l.legend(loc="upper left", fontsize=8)
    r0s, turns = np.asarray(r0s, dtype=float), np.asarray(turns, dtype=float)
    panels = (
        (ax_r0, r0s, pitch_by_r0, 2 * math.pi * (r0s - model.rc) / model.theta_max, "$r_0$ (m)"),
        (
            ax_t,
            turns,
            pitch_by_turns,
            (model.r0 - model.rc) / turns,
            r"$\theta_{max} / 2\pi$ (turns)",
        ),
    )
    for ax, x, pitch, plain, xlabel in panels:
        ax.plot(x, pitch, "o-", color=style.LOW, ms=3.5, lw=1.3, label="bisection")
        ax.plot(x, plain, color="0.5", ls="-.", lw=1.0, label="λ = 0")
        _reference_lines(ax, collision_pitch_m)
        ax.set_xlabel(xlabel)
        ax.legend(loc="best", fontsize=8)
    ax_r0.set_title(
        f"against $r_0$ (λ = {model.lam:g}, α = {model.alpha:g}, "
        f"{model.theta_max / (2 * math.pi):g} turns)",
        fontsize=10,
    )
    ax_t.set_title(f"against the angle range ($r_0$ = {model.r0:g} m)", fontsize=10)
    return fig


# --- the classroom widget -------------------------------------------------------------------


def trajectory_text(model: LimitCycle, b: float) -> str:
    """One line: where the spiral of ``b`` ends and whether it stalls, for the widget.

    Parameters
    ----------
    model : LimitCycle
        The model.
    b : float
        Pitch coefficient, m/rad.
    """
    r_end = model.final_radius(b)
    stall = model.stall_radius(b) if model.reading == "inward" else math.nan
    if abs(r_end - model.rc) < 1e-6:
        where = "on the boundary of"
    else:
        where = "inside" if r_end < model.rc else "outside"
    text = (
        f"b = {b:.4f} m/rad (pitch 2πb = {2 * math.pi * b:.4f} m): r(θ_max) = {r_end:.4f} m, "
        f"{where} the disc r ≤ {model.rc:g} m"
    )
    if math.isfinite(stall):
        text += f"; λ ≥ b, so it stalls at {stall:.4f} m"
    return text


def trajectory_explorer(model: LimitCycle | None = None, b: float = 0.05) -> ipywidgets.interactive:
    """Sliders for ``b``, ``lambda``, ``alpha``, ``r0`` and the angle range, redrawing the spiral.

    Parameters
    ----------
    model : LimitCycle, optional
        The starting values of the sliders and the reading (a dropdown switches it);
        default ``LimitCycle(reading="inward")``.
    b : float
        The starting ``b``, m/rad.

    Returns
    -------
    ipywidgets.interactive
        Its ``kwargs_widgets`` are FloatSliders ``b`` (m/rad), ``λ`` (m/rad), ``α``
        (1/m, up to :data:`ALPHA_CHECKED_MAX`), ``r0`` (m) and ``turns``
        (``theta_max / 2 pi``), and a Dropdown ``reading``; each change redraws
        :func:`plot_trajectories` for that model and ``b`` and prints
        :func:`trajectory_text`. The redraw runs once at construction.

    Notes
    -----
    Used in chapter "The paper's limit cycle" (``book/07_limit_cycle.md``), after the
    static figure of the same function.
    """
    import ipywidgets as widgets
    from IPython.display import display

    model = LimitCycle(reading="inward") if model is None else model

    def slider(description: str, value: float, lo: float, hi: float, step: float, fmt: str):
        return widgets.FloatSlider(
            value=float(np.clip(value, lo, hi)),
            min=lo,
            max=hi,
            step=step,
            description=description,
            readout_format=fmt,
            continuous_update=False,
            style={"description_width": "initial"},
            layout=widgets.Layout(width="460px"),
        )

    controls = {
        "b": slider("b (m/rad)", b, 0.005, 0.15, 0.0005, ".4f"),
        "lam": slider("λ (m/rad)", model.lam, 0.0, 0.15, 0.0025, ".4f"),
        "alpha": slider("α (1/m)", model.alpha, 0.25, ALPHA_CHECKED_MAX, 0.05, ".2f"),
        "r0": slider("r0 (m)", model.r0, 5.0, 15.0, 0.25, ".2f"),
        "turns": slider(
            "θ_max / 2π (turns)", model.theta_max / (2 * math.pi), 2.0, 40.0, 0.5, ".1f"
        ),
        "reading": widgets.Dropdown(
            options=[("inward (sign reversed)", "inward"), ("as printed", "published")],
            value=model.reading,
            description="reading",
        ),
    }

    def show(b, lam, alpha, r0, turns, reading) -> None:
        m = model.with_(lam=lam, alpha=alpha, r0=r0, theta_max=2 * math.pi * turns, reading=reading)
        fig = plot_trajectories(m, [b])
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area
        print(trajectory_text(m, b))

    return widgets.interactive(show, **controls)
