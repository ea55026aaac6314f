r"""Figures for the chapter "Deriving the formulas" (``book/03_formulas.md``).

Each figure illustrates one formula of :mod:`dragon_lib.symbolic` on the spiral
:math:`r = b\theta`; every number it draws comes from the model (this module only draws):

* :func:`plot_arc_length_newton` — inverting the arc length
  :math:`s(\theta) = \tfrac{b}{2}(\theta\sqrt{1+\theta^2} + \operatorname{asinh}\theta)`
  by Newton's method from :math:`\sqrt{2s/b}`, which lies right of the root because
  :math:`s(\theta) \ge b\theta^2/2` (iterates from :func:`dragon_lib.symbolic.arc_length_newton`);
* :func:`plot_chord_roots` — the distance from a handle at :math:`\theta_1` to the point
  of the spiral at :math:`\theta_1 + \Delta` (:func:`dragon_lib.chain.spiral_chord`), whose
  crossings of the handle spacing :math:`d` are the roots of the chord constraint
  :math:`F = b^2(\Delta^2 + 4\theta_1(\theta_1+\Delta)\sin^2\tfrac{\Delta}{2}) - d^2`
  (:func:`dragon_lib.chain.chord_roots` lists them);
* :func:`plot_cancellation` — the relative error of the squared chord written naively,
  :math:`b^2(\theta_1^2 + \theta_2^2 - 2\theta_1\theta_2\cos\Delta)`, and in the stable
  form above (:func:`dragon_lib.symbolic.cancellation_errors` computes them against mpmath);
* :func:`plot_constraint_branches` — :math:`F/d^2` against :math:`\Delta` for several
  :math:`\theta_1`: increasing on :math:`[0, \pi]`, and near the centre a first root
  beyond half a turn;
* :func:`plot_speed_ratios` — the speed ratio across each bench and its running product
  down the chain (:func:`dragon_lib.kinematics.spiral_path_rates`), the handle speeds over
  the head's.

Each figure is made of ``draw_*(ax, ...)`` panels that draw on a given Axes and return it;
a single-panel ``plot_*`` takes ``ax=None`` (a new figure) and returns the Figure, never
shown or saved here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..chain import chord_roots, spiral_chord
from ..kinematics import spiral_path_rates
from ..symbolic import arc_length_newton, cancellation_errors, spiral_functions
from . import style

__all__ = [
    "draw_arc_length_newton",
    "draw_cancellation",
    "draw_candidate_handles",
    "draw_chord_distance",
    "draw_constraint_branches",
    "draw_speed_products",
    "draw_speed_ratios",
    "plot_arc_length_newton",
    "plot_cancellation",
    "plot_chord_roots",
    "plot_constraint_branches",
    "plot_speed_ratios",
]


def _colours(n: int) -> np.ndarray:
    return plt.get_cmap(style.SERIES_CMAP)(np.linspace(0.0, 0.85, n))


# --- the arc length, inverted by Newton's method --------------------------------------------


def draw_arc_length_newton(ax: Axes, s_target_m: float, b: float, n_steps: int = 4) -> Axes:
    """``s(theta)``, its lower bound, the target and the Newton iterates, on ``ax``.

    The iterates are :func:`dragon_lib.symbolic.arc_length_newton` (the line labelled
    ``"Newton iterates"``, x data the iterates, rad), each step drawn as its tangent line;
    returns ``ax``.
    """
    f = spiral_functions()
    iterates = arc_length_newton(s_target_m, b, n_steps)
    theta = np.linspace(0.0, 1.15 * iterates[0], 400)
    ax.plot(theta, f.s(theta, b), color=style.CURVE, label=r"$s(\theta)$")
    ax.plot(
        theta, 0.5 * b * theta**2, color=style.GUIDE, ls="--", label=r"$b\theta^2/2 \leq s(\theta)$"
    )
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
        fontsize=style.LABEL_PT,
    )
    ax.set_xlabel(r"polar angle $\theta$ (rad)")
    ax.set_ylabel("arc length from the centre (m)")
    ax.set_xlim(0.0, theta[-1])
    ax.set_ylim(0.0, 1.6 * s_target_m)
    ax.legend(loc="upper left", fontsize=style.LABEL_PT)
    return ax


def plot_arc_length_newton(
    s_target_m: float, b: float, n_steps: int = 4, *, ax: Axes | None = None
) -> Figure:
    """Newton's method for ``s(theta) = s_target`` started from ``sqrt(2 s_target / b)``.

    Parameters
    ----------
    s_target_m : float
        Arc length from the centre, m (> 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    n_steps : int
        Newton steps drawn.
    ax : matplotlib.axes.Axes, optional
        Draw there (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
        One axes (:func:`draw_arc_length_newton`): ``s(theta)``, the lower bound
        ``b theta^2 / 2``, the target level and the Newton iterates (the line labelled
        ``"Newton iterates"``, x data = iterates, rad), each step drawn as its tangent line.
    """
    ax = style.axes(ax, style.figsize(4.2, 6.4))
    fig = ax.figure
    draw_arc_length_newton(ax, s_target_m, b, n_steps)
    return fig


# --- the roots of the chord constraint ------------------------------------------------------


def draw_candidate_handles(
    ax: Axes, theta1: float, b: float, d: float, roots: np.ndarray, delta_max: float
) -> Axes:
    """The spiral near the handle at ``theta1`` and a chord to every root, on ``ax``.

    ``roots`` are angle steps behind the handle, rad (:func:`dragon_lib.chain.chord_roots`):
    the first (nearest) in the nearest-root colour, the later ones thinner; the view is
    ``1.6 d`` (m) around the handle. Returns ``ax``.
    """
    th = np.linspace(max(theta1 - 1.0, 0.0), theta1 + delta_max + 1.0, 4000)
    ax.plot(b * th * np.cos(th), b * th * np.sin(th), color=style.PATH, lw=0.8)
    head = np.array([b * theta1 * math.cos(theta1), b * theta1 * math.sin(theta1)])
    for k, root in enumerate(roots):
        th2 = theta1 + root
        pt = np.array([b * th2 * math.cos(th2), b * th2 * math.sin(th2)])
        colour = style.NEAREST if k == 0 else style.LATER
        ax.plot(*zip(head, pt, strict=True), color=colour, lw=1.6 if k == 0 else 0.7)
        ax.plot(*pt, "o", color=colour, ms=4)
    ax.plot(*head, "o", color=style.CURVE, ms=5)
    ax.annotate(
        "handle ahead", head, xytext=(-78, -4), textcoords="offset points", fontsize=style.LABEL_PT
    )
    half = 1.6 * d  # zoom on the handle and its candidates
    ax.set_xlim(head[0] - half, head[0] + half)
    ax.set_ylim(head[1] - half, head[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("candidate rear handles", fontsize=style.TEXT_PT)
    return ax


def draw_chord_distance(
    ax: Axes, theta1: float, b: float, d: float, roots: np.ndarray, turns: float
) -> Axes:
    """The distance from the handle at ``theta1`` to the point ``delta`` behind it, m.

    Against ``delta / (2 pi)`` up to ``turns`` (label ``"distance"``, from
    :func:`dragon_lib.chain.spiral_chord`), the spacing ``d`` dashed (``"spacing d"``) and
    the ``roots`` (rad) marked (``"nearest root"``, ``"later roots"``); returns ``ax``.
    """
    delta = np.linspace(0.0, 2.0 * math.pi * turns, 4000)
    x = delta / (2.0 * math.pi)
    ax.plot(x, spiral_chord(theta1, delta, b), color=style.CURVE, lw=1.0, label="distance")
    ax.axhline(d, color=style.GUIDE, ls="--", lw=1.0, label="spacing d")
    ax.plot(
        roots[:1] / (2 * math.pi),
        [d] * min(1, roots.size),
        "o",
        color=style.NEAREST,
        ms=7,
        label="nearest root",
    )
    ax.plot(
        roots[1:] / (2 * math.pi),
        [d] * max(roots.size - 1, 0),
        "o",
        color=style.LATER,
        ms=5,
        label="later roots",
    )
    ax.set_xlabel(r"angle behind the handle $\Delta / 2\pi$ (turns)")
    ax.set_ylabel("distance to the handle (m)")
    ax.set_xlim(0.0, turns)
    ax.set_ylim(0.0, 2.5 * d)
    ax.legend(loc="upper right", fontsize=style.LABEL_PT, framealpha=0.95)
    return ax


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
        Two axes. Top (:func:`draw_candidate_handles`): the spiral, the handle and the
        candidate rear handles (the roots of :func:`dragon_lib.chain.chord_roots`), the
        nearest in red. Bottom (:func:`draw_chord_distance`): the distance, m, against
        ``delta / (2 pi)``, the spacing ``d`` as a horizontal line (label ``"spacing d"``)
        and the roots marked (labels ``"nearest root"``, ``"later roots"``).
    """
    delta_max = 2.0 * math.pi * turns
    roots = chord_roots(theta1, b, d, delta_max)
    fig, (ax_xy, ax_d) = plt.subplots(
        2, 1, figsize=style.figsize(8.0), layout="constrained", height_ratios=[1.3, 1.0]
    )
    draw_candidate_handles(ax_xy, theta1, b, d, roots, delta_max)
    draw_chord_distance(ax_d, theta1, b, d, roots, turns)
    return fig


# --- cancellation ---------------------------------------------------------------------------


def draw_cancellation(
    ax: Axes, theta1: float, b: float, deltas: Sequence[float] | np.ndarray
) -> Axes:
    """Relative errors of the naive and the stable squared chord against ``delta``, log-log.

    Lines ``"naive: ..."`` and ``"stable: ..."`` (the errors of
    :func:`dragon_lib.symbolic.cancellation_errors`, floored at 1e-18 so that exact values
    show) and the machine epsilon; returns ``ax``.
    """
    deltas = np.asarray(deltas, dtype=float)
    naive, stable = cancellation_errors(theta1, b, deltas)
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
    ax.axhline(np.finfo(float).eps, color=style.GUIDE, ls="--", lw=0.8, label="machine epsilon")
    ax.set_xlabel(r"angle step $\Delta$ (rad)")
    ax.set_ylabel("relative error of the squared chord")
    ax.set_ylim(1e-18, 10.0)
    ax.legend(loc="upper right", fontsize=style.LABEL_PT)
    return ax


def plot_cancellation(
    theta1: float, b: float, deltas: Sequence[float] | np.ndarray, *, ax: Axes | None = None
) -> Figure:
    """Relative error of the naive and stable squared chord against ``delta`` (log-log).

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad.
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    deltas : sequence of float
        Angle steps, rad (> 0).
    ax : matplotlib.axes.Axes, optional
        Draw there (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
        One log-log axes (:func:`draw_cancellation`) with the lines ``"naive"`` and
        ``"stable"`` (relative errors of :func:`dragon_lib.symbolic.cancellation_errors`,
        floored at 1e-18 so that exact values show) and the machine epsilon.
    """
    ax = style.axes(ax, style.figsize(4.2, 6.4))
    fig = ax.figure
    draw_cancellation(ax, theta1, b, deltas)
    return fig


# --- the branches of the constraint ---------------------------------------------------------


def draw_constraint_branches(
    ax: Axes, thetas1: Sequence[float], b: float, d: float, turns: float = 2.0
) -> Axes:
    """``F / d^2`` against ``delta / pi`` for each ``theta1``, its first root marked.

    One curve per ``theta1`` (labelled with it and with whether ``F(pi) >= 0``), the first
    root of :func:`dragon_lib.chain.chord_roots` as a dot, the line ``delta = pi`` and the
    zero level; returns ``ax``.
    """
    f = spiral_functions()
    delta = np.linspace(0.0, 2.0 * math.pi * turns, 3000)
    for th1, colour in zip(thetas1, _colours(len(thetas1)), strict=True):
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
    ax.axhline(0.0, color=style.GUIDE, lw=0.6)
    ax.axvline(1.0, color=style.GUIDE, ls="--", lw=0.8)
    ax.annotate(
        r"$\Delta = \pi$",
        (1.0, 1.0),
        xytext=(4, 0),
        textcoords="offset points",
        fontsize=style.LABEL_PT,
    )
    ax.set_xlabel(r"angle step $\Delta / \pi$")
    ax.set_ylabel(r"$F / d^2$ (dimensionless)")
    ax.set_xlim(0.0, 2.0 * turns)
    ax.set_ylim(-1.2, 3.0)
    ax.legend(loc="upper left", fontsize=style.LABEL_PT)
    return ax


def plot_constraint_branches(
    thetas1: Sequence[float], b: float, d: float, turns: float = 2.0, *, ax: Axes | None = None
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
    ax : matplotlib.axes.Axes, optional
        Draw there (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
        One axes (:func:`draw_constraint_branches`): a curve per ``theta1`` (labelled with
        it and with whether ``F(pi) >= 0``), the first root of each marked, the line
        ``delta = pi`` and the zero level.
    """
    ax = style.axes(ax, style.figsize(4.4))
    fig = ax.figure
    draw_constraint_branches(ax, thetas1, b, d, turns)
    return fig


# --- speeds down the chain ------------------------------------------------------------------


def draw_speed_ratios(ax: Axes, theta: np.ndarray, labels: Sequence[str]) -> Axes:
    """The speed ratio across each bench (``speed_ratio(theta_i, theta_{i+1})``), one line
    per moment (row of ``theta``, rad) labelled ``labels[k]``, against the bench; returns
    ``ax``."""
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    ratio = spiral_functions().speed_ratio(theta[:, :-1], theta[:, 1:])
    bench = np.arange(1, ratio.shape[1] + 1)
    for k, (label, colour) in enumerate(zip(labels, _colours(theta.shape[0]), strict=True)):
        ax.plot(bench, ratio[k], color=colour, lw=1.0, label=label)
    ax.axhline(1.0, color=style.GUIDE, lw=0.6)
    ax.set_xlabel("bench (1 = head)")
    ax.set_ylabel(r"$v_{i+1} / v_i$ across the bench")
    return ax


def draw_speed_products(ax: Axes, theta: np.ndarray, labels: Sequence[str]) -> Axes:
    """Each handle's speed over the head's (the running product of the ratios,
    :func:`dragon_lib.kinematics.spiral_path_rates` at a head rate of 1), one line per
    moment labelled ``labels[k]``, against the handle; returns ``ax``."""
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    product = spiral_path_rates(theta, 1.0)
    handle = np.arange(product.shape[1])
    for k, (label, colour) in enumerate(zip(labels, _colours(theta.shape[0]), strict=True)):
        ax.plot(handle, product[k], color=colour, lw=1.2, label=label)
    ax.set_xlabel("handle (0 = head's front handle)")
    ax.set_ylabel("handle speed / head speed")
    ax.legend(loc="lower left", fontsize=style.LABEL_PT)
    return ax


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
        Two axes against the bench (handle) index. Top (:func:`draw_speed_ratios`): the
        ratio ``speed_ratio(theta_i, theta_{i+1})``, one line per moment. Bottom
        (:func:`draw_speed_products`): the running product, each handle's speed over the
        head's.

    Raises
    ------
    ValueError
        If ``labels`` does not hold one label per moment.
    """
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    if len(labels) != theta.shape[0]:
        raise ValueError(f"got {len(labels)} labels for {theta.shape[0]} moments")
    fig, (ax_r, ax_p) = plt.subplots(2, 1, figsize=style.figsize(6.6), layout="constrained")
    draw_speed_ratios(ax_r, theta, labels)
    draw_speed_products(ax_p, theta, labels)
    return fig
