r"""Figures for the chapter "Deriving the formulas" (``book/03_formulas.md``).

Each ``plot_*`` function returns a matplotlib ``Figure`` (never shown or saved here) that
illustrates one formula of ``dragon_lib.symbolic`` on the spiral :math:`r = b\theta`:

* :func:`plot_arc_length_newton` — inverting the arc length
  :math:`s(\theta) = \tfrac{b}{2}(\theta\sqrt{1+\theta^2} + \operatorname{asinh}\theta)`
  by Newton's method from :math:`\sqrt{2s/b}`, which lies right of the root because
  :math:`s(\theta) \ge b\theta^2/2`;
* :func:`plot_chord_roots` — the distance from a handle at :math:`\theta_1` to the point
  of the spiral at :math:`\theta_1 + \Delta`, whose crossings of the handle spacing
  :math:`d` are the roots of the chord constraint
  :math:`F = b^2(\Delta^2 + 4\theta_1(\theta_1+\Delta)\sin^2\tfrac{\Delta}{2}) - d^2`
  (:func:`chord_roots` lists them);
* :func:`plot_cancellation` — the relative error of the squared chord written naively,
  :math:`b^2(\theta_1^2 + \theta_2^2 - 2\theta_1\theta_2\cos\Delta)`, and in the stable
  form above (:func:`cancellation_errors` computes them against mpmath);
* :func:`plot_constraint_branches` — :math:`F/d^2` against :math:`\Delta` for several
  :math:`\theta_1`: increasing on :math:`[0, \pi]`, and near the centre a first root
  beyond half a turn;
* :func:`plot_speed_ratios` — the speed ratio across each bench and its running product
  down the chain, the handle speeds over the head's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib.pyplot as plt
import mpmath
import numpy as np
from matplotlib.figure import Figure
from scipy.optimize import brentq

from ..symbolic import spiral_functions
from . import style

__all__ = [
    "cancellation_errors",
    "chord_roots",
    "plot_arc_length_newton",
    "plot_cancellation",
    "plot_chord_roots",
    "plot_constraint_branches",
    "plot_speed_ratios",
]


def _chord(theta1: float | np.ndarray, delta: np.ndarray, b: float) -> np.ndarray:
    """Distance between the spiral's points at ``theta1`` and ``theta1 + delta``, m."""
    f = spiral_functions()
    return np.sqrt(np.maximum(f.F(theta1, delta, b, 0.0), 0.0))


def chord_roots(theta1: float, b: float, d: float, delta_max: float) -> np.ndarray:
    """Every angle step ``delta`` in ``(0, delta_max]`` at which the chord equals ``d``.

    Sign changes of the chord constraint ``F(theta1, delta)`` on a grid of step at most
    1e-4 rad, each refined by ``scipy.optimize.brentq``. A double root (the chord just
    touching ``d``) may be missed; this is an illustration, not the solver
    (``dragon_lib.chain`` is).

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad (>= 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    d : float
        Handle spacing, m (> 0).
    delta_max : float
        Largest angle step searched, rad.

    Returns
    -------
    numpy.ndarray
        The roots in increasing order, rad; the first is the nearest handle position.
    """
    f = spiral_functions()
    n = max(int(math.ceil(delta_max / 1e-4)), 16)
    grid = np.linspace(0.0, delta_max, n + 1)
    value = f.F(theta1, grid, b, d)
    change = np.nonzero(np.sign(value[:-1]) * np.sign(value[1:]) < 0)[0]
    roots = [
        brentq(lambda x: float(f.F(theta1, x, b, d)), grid[i], grid[i + 1], xtol=1e-15)
        for i in change
    ]
    roots += [grid[i] for i in np.nonzero(value[1:] == 0)[0] + 1]  # exact hits on the grid
    return np.sort(np.asarray(roots, dtype=float))


def plot_arc_length_newton(s_target_m: float, b: float, n_steps: int = 4) -> Figure:
    """Newton's method for ``s(theta) = s_target`` started from ``sqrt(2 s_target / b)``.

    Parameters
    ----------
    s_target_m : float
        Arc length from the centre, m (> 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    n_steps : int
        Newton steps drawn.

    Returns
    -------
    matplotlib.figure.Figure
        One axes: ``s(theta)``, the lower bound ``b theta^2 / 2``, the target level and
        the Newton iterates (the line labelled ``"Newton iterates"``, x data = iterates,
        rad), each step drawn as its tangent line.
    """
    f = spiral_functions()
    iterates = [math.sqrt(2.0 * s_target_m / b)]
    for _ in range(n_steps):
        th = iterates[-1]
        iterates.append(th - (float(f.s(th, b)) - s_target_m) / float(f.ds_dtheta(th, b)))
    theta = np.linspace(0.0, 1.15 * iterates[0], 400)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    ax.plot(theta, f.s(theta, b), color="k", label=r"$s(\theta)$")
    ax.plot(theta, 0.5 * b * theta**2, color="0.5", ls="--", label=r"$b\theta^2/2 \leq s(\theta)$")
    ax.axhline(s_target_m, color=style.LATER, lw=0.8, label=r"target $s$")
    for th, nxt in zip(iterates[:-1], iterates[1:], strict=True):
        ax.plot([th, th], [s_target_m, float(f.s(th, b))], color=style.NEAREST, lw=0.8, ls=":")
        ax.plot([th, nxt], [float(f.s(th, b)), s_target_m], color=style.NEAREST, lw=1.0)
    ax.plot(
        iterates,
        np.full(len(iterates), s_target_m),
        "o",
        color=style.NEAREST,
        ms=4,
        label="Newton iterates",
    )
    ax.annotate(
        r"start $\sqrt{2s/b}$",
        (iterates[0], s_target_m),
        xytext=(8, -16),
        textcoords="offset points",
        fontsize=9,
    )
    ax.set_xlabel(r"polar angle $\theta$ (rad)")
    ax.set_ylabel("arc length from the centre (m)")
    ax.set_xlim(0.0, theta[-1])
    ax.set_ylim(0.0, 1.6 * s_target_m)
    ax.legend(loc="upper left", fontsize=9)
    return fig


def plot_chord_roots(theta1: float, b: float, d: float, turns: float = 6.0) -> Figure:
    """Distance from a handle to the points of the spiral behind it, and its roots.

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad (>= 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    d : float
        Handle spacing of the bench, m.
    turns : float
        How far behind the handle to look, in turns (``delta`` up to ``2 pi turns``).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes. Left: the spiral, the handle and the candidate rear handles (the roots
        of :func:`chord_roots`), the nearest in red. Right: the distance, m, against
        ``delta / (2 pi)``, the spacing ``d`` as a horizontal line (label ``"spacing d"``)
        and the roots marked (labels ``"nearest root"``, ``"later roots"``).
    """
    delta_max = 2.0 * math.pi * turns
    roots = chord_roots(theta1, b, d, delta_max)
    delta = np.linspace(0.0, delta_max, 4000)
    fig, (ax_xy, ax_d) = plt.subplots(
        1, 2, figsize=(10.0, 4.4), layout="constrained", width_ratios=[1.0, 1.5]
    )

    th = np.linspace(max(theta1 - 1.0, 0.0), theta1 + delta_max + 1.0, 4000)
    ax_xy.plot(b * th * np.cos(th), b * th * np.sin(th), color=style.PATH, lw=0.8)
    head = np.array([b * theta1 * math.cos(theta1), b * theta1 * math.sin(theta1)])
    for k, root in enumerate(roots):
        th2 = theta1 + root
        pt = np.array([b * th2 * math.cos(th2), b * th2 * math.sin(th2)])
        colour = style.NEAREST if k == 0 else style.LATER
        ax_xy.plot(*zip(head, pt, strict=True), color=colour, lw=1.6 if k == 0 else 0.7)
        ax_xy.plot(*pt, "o", color=colour, ms=4)
    ax_xy.plot(*head, "ko", ms=5)
    ax_xy.annotate("handle ahead", head, xytext=(-78, -4), textcoords="offset points", fontsize=9)
    half = 1.6 * d  # zoom on the handle and its candidates
    ax_xy.set_xlim(head[0] - half, head[0] + half)
    ax_xy.set_ylim(head[1] - half, head[1] + half)
    ax_xy.set_aspect("equal")
    ax_xy.set_xlabel("x (m)")
    ax_xy.set_ylabel("y (m)")
    ax_xy.set_title("candidate rear handles", fontsize=10)

    x = delta / (2.0 * math.pi)
    ax_d.plot(x, _chord(theta1, delta, b), color="k", lw=1.0, label="distance")
    ax_d.axhline(d, color="0.4", ls="--", lw=1.0, label="spacing d")
    ax_d.plot(
        roots[:1] / (2 * math.pi),
        [d] * min(1, roots.size),
        "o",
        color=style.NEAREST,
        ms=7,
        label="nearest root",
    )
    ax_d.plot(
        roots[1:] / (2 * math.pi),
        [d] * max(roots.size - 1, 0),
        "o",
        color=style.LATER,
        ms=5,
        label="later roots",
    )
    ax_d.set_xlabel(r"angle behind the handle $\Delta / 2\pi$ (turns)")
    ax_d.set_ylabel("distance to the handle (m)")
    ax_d.set_xlim(0.0, turns)
    ax_d.set_ylim(0.0, 2.5 * d)
    ax_d.legend(loc="upper right", fontsize=9, framealpha=0.95)
    return fig


def cancellation_errors(
    theta1: float, b: float, deltas: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Relative errors, in float64, of the squared chord in its naive and stable forms.

    Naive: ``b^2 (theta1^2 + theta2^2 - 2 theta1 theta2 cos(delta))``, ``theta2 =
    theta1 + delta``; stable: ``b^2 (delta^2 + 4 theta1 theta2 sin^2(delta / 2))``. The
    reference is the stable form evaluated by mpmath at 50 digits with the same
    (float64) inputs, so only the formula's own rounding is measured.

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad.
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    deltas : sequence of float
        Angle steps, rad (> 0).

    Returns
    -------
    naive, stable : numpy.ndarray
        Relative errors ``|value - exact| / exact`` of the two forms, one per ``delta``.
    """
    deltas = np.asarray(deltas, dtype=float)
    theta2 = theta1 + deltas
    naive = b * b * (theta1**2 + theta2**2 - 2.0 * theta1 * theta2 * np.cos(deltas))
    stable = spiral_functions().F(theta1, deltas, b, 0.0)
    with mpmath.workdps(50):
        exact = np.array(
            [
                float(
                    mpmath.mpf(b) ** 2
                    * (
                        mpmath.mpf(dl) ** 2
                        + 4
                        * mpmath.mpf(theta1)
                        * (mpmath.mpf(theta1) + mpmath.mpf(dl))
                        * mpmath.sin(mpmath.mpf(dl) / 2) ** 2
                    )
                )
                for dl in deltas
            ]
        )
    return np.abs(naive - exact) / exact, np.abs(stable - exact) / exact


def plot_cancellation(theta1: float, b: float, deltas: Sequence[float] | np.ndarray) -> Figure:
    """Relative error of the naive and stable squared chord against ``delta`` (log-log).

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad.
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    deltas : sequence of float
        Angle steps, rad (> 0).

    Returns
    -------
    matplotlib.figure.Figure
        One log-log axes with the lines ``"naive"`` and ``"stable"`` (relative errors of
        :func:`cancellation_errors`, floored at 1e-18 so that exact values show) and the
        machine epsilon.
    """
    deltas = np.asarray(deltas, dtype=float)
    naive, stable = cancellation_errors(theta1, b, deltas)
    eps = np.finfo(float).eps
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    ax.loglog(
        deltas,
        np.maximum(naive, 1e-18),
        "o-",
        color=style.NEAREST,
        ms=3,
        label=r"naive: $\theta_1^2+\theta_2^2-2\theta_1\theta_2\cos\Delta$",
    )
    ax.loglog(
        deltas,
        np.maximum(stable, 1e-18),
        "s-",
        color=style.LATER,
        ms=3,
        label=r"stable: $\Delta^2+4\theta_1\theta_2\sin^2(\Delta/2)$",
    )
    ax.axhline(eps, color="0.4", ls="--", lw=0.8, label="machine epsilon")
    ax.set_xlabel(r"angle step $\Delta$ (rad)")
    ax.set_ylabel("relative error of the squared chord")
    ax.set_ylim(1e-18, 10.0)
    ax.legend(loc="upper right", fontsize=9)
    return fig


def plot_constraint_branches(
    thetas1: Sequence[float], b: float, d: float, turns: float = 2.0
) -> Figure:
    """The chord constraint ``F / d^2`` against ``delta`` for several handles ahead.

    Parameters
    ----------
    thetas1 : sequence of float
        Polar angles of the handle ahead, rad, one curve each.
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    d : float
        Handle spacing, m.
    turns : float
        ``delta`` runs from 0 to ``2 pi turns``.

    Returns
    -------
    matplotlib.figure.Figure
        One axes: a curve per ``theta1`` (labelled with it and with whether
        ``F(pi) >= 0``), the first root of each marked, the line ``delta = pi`` and the
        zero level.
    """
    f = spiral_functions()
    delta = np.linspace(0.0, 2.0 * math.pi * turns, 3000)
    fig, ax = plt.subplots(figsize=(6.8, 4.4), layout="constrained")
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, len(thetas1)))
    for th1, colour in zip(thetas1, colours, strict=True):
        f_pi = float(f.F(th1, math.pi, b, d))
        tag = r"$F(\pi) \geq 0$" if f_pi >= 0 else r"$F(\pi) < 0$"
        ax.plot(
            delta / math.pi,
            f.F(th1, delta, b, d) / d**2,
            color=colour,
            label=rf"$\theta_1 = {th1:.3g}$, {tag}",
        )
        roots = chord_roots(th1, b, d, delta[-1])
        if roots.size:
            ax.plot(roots[0] / math.pi, 0.0, "o", color=colour, ms=6)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(1.0, color="0.4", ls="--", lw=0.8)
    ax.annotate(
        r"$\Delta = \pi$", (1.0, 1.0), xytext=(4, 0), textcoords="offset points", fontsize=9
    )
    ax.set_xlabel(r"angle step $\Delta / \pi$")
    ax.set_ylabel(r"$F / d^2$ (dimensionless)")
    ax.set_xlim(0.0, 2.0 * turns)
    ax.set_ylim(-1.2, 3.0)
    ax.legend(loc="upper left", fontsize=9)
    return fig


def plot_speed_ratios(theta: np.ndarray, labels: Sequence[str]) -> Figure:
    """Speed ratio across each bench, and its running product, along the chain.

    Parameters
    ----------
    theta : numpy.ndarray, shape (n, n_handles)
        Polar angles of every handle (head first) at ``n`` moments, rad.
    labels : sequence of str
        One legend label per moment.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes against the bench (handle) index. Left: the ratio
        ``speed_ratio(theta_i, theta_{i+1})``, one line per moment. Right: the running
        product, each handle's speed over the head's.
    """
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    if len(labels) != theta.shape[0]:
        raise ValueError(f"got {len(labels)} labels for {theta.shape[0]} moments")
    ratio = spiral_functions().speed_ratio(theta[:, :-1], theta[:, 1:])
    product = np.concatenate([np.ones((theta.shape[0], 1)), np.cumprod(ratio, axis=1)], axis=1)
    fig, (ax_r, ax_p) = plt.subplots(1, 2, figsize=(10.0, 4.0), layout="constrained")
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, theta.shape[0]))
    for k, (label, colour) in enumerate(zip(labels, colours, strict=True)):
        ax_r.plot(np.arange(1, ratio.shape[1] + 1), ratio[k], color=colour, lw=1.0, label=label)
        ax_p.plot(np.arange(product.shape[1]), product[k], color=colour, lw=1.2, label=label)
    ax_r.axhline(1.0, color="0.5", lw=0.6)
    ax_r.set_xlabel("bench (1 = head)")
    ax_r.set_ylabel(r"$v_{i+1} / v_i$ across the bench")
    ax_p.set_xlabel("handle (0 = head's front handle)")
    ax_p.set_ylabel("handle speed / head speed")
    ax_p.legend(loc="lower left", fontsize=9)
    return fig
