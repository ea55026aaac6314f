r"""Where every handle is: the chain of handles on the spiral, for many head positions.

Handle :math:`i+1` sits on the spiral behind handle :math:`i` (at a larger polar angle,
:math:`\theta_{i+1} = \theta_i + \Delta`) at the straight-line distance :math:`d_i`
(the bench's handle spacing). With the chord constraint from ``dragon_lib.symbolic``,

.. math:: F(\Delta) = b^2\left(\Delta^2 + 4\theta_i(\theta_i+\Delta)\sin^2\tfrac{\Delta}{2}\right) - d_i^2 = 0,

:math:`F` is strictly increasing on :math:`0 \le \Delta \le \pi` (the radius grows and
the angle opens), with :math:`F(0) = -d_i^2 < 0`. So whenever
:math:`F(\pi) = b^2(2\theta_i+\pi)^2 - d_i^2 \ge 0` the nearest root behind the handle
ahead is the unique root in :math:`(0, \pi]`, found by Newton's method kept inside that
bracket (bisection when a step would leave it; in practice two plain Newton steps
from a geometric first guess already land there, and are accepted only after the
check below). Only when the handle ahead is so near the
centre that a bench spans more than half a turn (:math:`F(\pi) < 0`) is the first root
beyond :math:`\pi`; it is then bracketed on a fine grid of :math:`\Delta` and bisected.

All head positions (the time axis) are solved at once with numpy; the loop runs over
the handles, each depending on the one ahead. Every result is checked: each spacing is
recomputed from the positions.

Explained in chapter "Deriving the formulas" (``book/03_formulas.md``).
"""

from __future__ import annotations

import math

import numpy as np

from .symbolic import spiral_functions

__all__ = ["spiral_chain"]

_NEWTON_MAX_ITER = 100
_FAST_NEWTON_STEPS = 2
_WRAP_GRID_STEP = math.pi / 512  # rad, grid for the rare beyond-half-a-turn case
_F_TOL = 1e-14  # |F| <= _F_TOL * d^2 means the spacing is right to 5e-15 * d
_SPACING_TOL_M = 1e-12  # accepted spacing error, m, per metre of radius (plus 1 m)


def _initial_guess(theta1: np.ndarray, b: float, d: float) -> np.ndarray:
    """Angle step for a chord ``d`` behind ``theta1``, from the local geometry, in [0, pi].

    On the osculating circle (radius ``rho = b (1 + theta^2)^(3/2) / (2 + theta^2)``) a
    chord ``d`` spans the arc ``2 rho asin(d / (2 rho))``; that arc spans about
    ``arc / (ds/dtheta)`` radians, with ``ds/dtheta = b sqrt(1 + theta^2)`` taken half a
    step behind. Relative error about 3e-5 on the contest's spiral.
    """
    q = 1.0 + theta1 * theta1
    sqrt_q = np.sqrt(q)
    rho = b * q * sqrt_q / (1.0 + q)
    arc = 2.0 * rho * np.arcsin(np.minimum(d / (2.0 * rho), 1.0))
    mid = theta1 + 0.5 * d / (b * sqrt_q)
    return np.minimum(arc / (b * np.sqrt(1.0 + mid * mid)), math.pi)


def _newton_steps(theta1: np.ndarray, b: float, d: float, steps: int) -> np.ndarray:
    """``steps`` plain Newton steps from :func:`_initial_guess` (checked by the caller)."""
    f = spiral_functions()
    x = _initial_guess(theta1, b, d)
    for _ in range(steps):
        value, slope = f.F_and_dF(theta1, x, b, d)
        x = x - value / slope
    return x


def _safeguarded_root(theta1: np.ndarray, b: float, d: float) -> np.ndarray:
    """Newton kept inside the bracket ``[0, pi]`` (bisection when a step leaves it).

    Where ``F(pi) < 0`` the first root lies beyond half a turn: see
    :func:`_first_root_beyond_pi`.
    """
    f = spiral_functions()
    delta = np.empty_like(theta1)
    wrap = f.F(theta1, math.pi, b, d) < 0
    ok = ~wrap
    if ok.any():
        th = theta1[ok]
        x = _initial_guess(th, b, d)
        lo = np.zeros_like(th)
        hi = np.full_like(th, math.pi)
        tol = _F_TOL * d * d
        for _ in range(_NEWTON_MAX_ITER):
            value, slope = f.F_and_dF(th, x, b, d)
            if np.all(np.abs(value) <= tol):
                break
            neg = value < 0
            lo = np.where(neg, x, lo)
            hi = np.where(neg, hi, x)
            x = x - value / slope
            outside = (x < lo) | (x > hi)
            x = np.where(outside, 0.5 * (lo + hi), x)
        else:  # pragma: no cover - safeguarded Newton on a monotone bracket converges
            raise RuntimeError("chain: Newton iteration did not converge")
        delta[ok] = x
    if wrap.any():
        delta[wrap] = _first_root_beyond_pi(theta1[wrap], b, d)
    return delta


def _first_root_beyond_pi(theta1: np.ndarray, b: float, d: float) -> np.ndarray:
    """First sign change of ``F`` for ``delta > pi`` on a fine grid, then bisection."""
    f = spiral_functions()
    out = np.empty_like(theta1)
    for k, th in enumerate(theta1):
        lo = math.pi
        while True:  # F grows without bound, so a sign change is reached
            grid = lo + _WRAP_GRID_STEP * np.arange(1, 1025)
            positive = np.nonzero(f.F(th, grid, b, d) >= 0)[0]
            if positive.size:
                hi = grid[positive[0]]
                lo = hi - _WRAP_GRID_STEP
                break
            lo = grid[-1]
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            if f.F(th, mid, b, d) < 0:
                lo = mid
            else:
                hi = mid
        out[k] = hi
    return out


def _positions(theta: np.ndarray, b: float) -> np.ndarray:
    r = b * theta
    return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)


def _spacing_error(xy: np.ndarray, spacings_m: np.ndarray) -> np.ndarray:
    """``|chord - d| - tol`` per bench, m: positive where a spacing is off."""
    chord = np.sqrt(np.sum(np.diff(xy, axis=1) ** 2, axis=-1))
    tol = _SPACING_TOL_M * (1.0 + np.abs(xy[:, 1:, 0]) + np.abs(xy[:, 1:, 1]))
    return np.abs(chord - spacings_m) - tol


def spiral_chain(
    theta_head: np.ndarray, b: float, spacings_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Polar angles and positions of all handles, given the head's polar angle.

    A fast pass takes two Newton steps per handle for all moments at once; every
    result is then checked (spacing recomputed from the positions, angle step inside
    ``(0, pi]``). Moments that fail the check, if any, are solved again with the
    safeguarded solver.

    Parameters
    ----------
    theta_head : numpy.ndarray, shape (n,)
        Polar angle of the head's front handle at each of ``n`` moments, rad (>= 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad.
    spacings_m : numpy.ndarray, shape (n_benches,)
        Handle spacing of each bench, head first, m.

    Returns
    -------
    theta : numpy.ndarray, shape (n, n_benches + 1)
        Polar angle of every handle, rad; column 0 is the head, the last the tail's rear.
    xy : numpy.ndarray, shape (n, n_benches + 1, 2)
        Their positions, m.

    Raises
    ------
    RuntimeError
        If even the safeguarded solver leaves a spacing off by more than about
        1e-12 m (never expected).
    """
    theta_head = np.asarray(theta_head, dtype=float).reshape(-1)
    spacings_m = np.asarray(spacings_m, dtype=float)
    theta = np.empty((theta_head.size, spacings_m.size + 1))
    theta[:, 0] = theta_head
    xy = np.empty(theta.shape + (2,))
    # Two Newton steps suffice on the contest's spiral; where the check fails (tight
    # turns near the centre), more steps, then the safeguarded solver.
    redo = np.ones(theta_head.size, dtype=bool)
    for steps in (_FAST_NEWTON_STEPS, 3 * _FAST_NEWTON_STEPS, None):
        th = theta[redo]
        for i, d in enumerate(spacings_m):
            if steps is None:
                th[:, i + 1] = th[:, i] + _safeguarded_root(th[:, i], b, d)
            else:
                th[:, i + 1] = th[:, i] + _newton_steps(th[:, i], b, d, steps)
        theta[redo] = th
        xy_redo = _positions(th, b)
        error = _spacing_error(xy_redo, spacings_m)
        if steps is None:
            if np.any(error > 0):
                raise RuntimeError(f"chain: a handle spacing is off by {error.max():.3g} m")
            xy[redo] = xy_redo
            break
        delta = np.diff(th, axis=1)
        on_branch = (delta > 0) & (delta <= math.pi)  # the unique root in (0, pi]
        good = np.all(on_branch & (error <= 0), axis=1)
        rows = np.flatnonzero(redo)
        xy[rows[good]] = xy_redo[good]
        redo[rows[good]] = False
        if not redo.any():
            break
    return theta, xy
