"""An independent, slow reference solver for the coiling-in chain (tests only).

It shares no code with ``dragon_lib``: the head's arc length is integrated numerically
(``scipy.integrate.quad``) instead of the closed form, each handle is found by
scanning outwards along the spiral for the first point at the bench's distance and
polishing it with ``scipy.optimize.brentq``, and speeds come from the rigid-bench
condition in vector form (both handles of a bench have the same velocity component
along the bench), not from the sympy speed ratio.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq


def point(theta: float, b: float) -> np.ndarray:
    return np.array([b * theta * math.cos(theta), b * theta * math.sin(theta)])


def unit_tangent(theta: float) -> np.ndarray:
    """Unit tangent of r = b theta towards increasing theta."""
    v = np.array(
        [math.cos(theta) - theta * math.sin(theta), math.sin(theta) + theta * math.cos(theta)]
    )
    return v / np.linalg.norm(v)


def arc_between(theta_a: float, theta_b: float, b: float) -> float:
    """Arc length of the spiral from theta_a to theta_b, by quadrature."""
    value, _ = quad(
        lambda u: b * math.hypot(u, 1.0), theta_a, theta_b, epsabs=1e-12, epsrel=1e-13, limit=200
    )
    return value


def head_theta(t: float, pitch: float, head_speed: float, start_turn: float) -> float:
    """Polar angle of the head after travelling head_speed * t inwards from theta0."""
    b = pitch / (2 * math.pi)
    theta0 = 2 * math.pi * start_turn
    travelled = head_speed * t
    if travelled == 0:
        return theta0
    if travelled > 0:
        if arc_between(0.0, theta0, b) <= travelled:  # at the centre (to quadrature accuracy)
            return 0.0
        return brentq(
            lambda th: arc_between(th, theta0, b) - travelled,
            0.0,
            theta0,
            xtol=1e-14,
            rtol=1e-15,
            maxiter=500,
        )
    hi = 2 * theta0
    while arc_between(theta0, hi, b) < -travelled:
        hi *= 2
    return brentq(
        lambda th: arc_between(theta0, th, b) + travelled,
        theta0,
        hi,
        xtol=1e-14,
        rtol=1e-15,
        maxiter=500,
    )


def next_theta(theta1: float, b: float, d: float, step: float = 2e-3) -> float:
    """First theta > theta1 whose point is at distance d from the point at theta1.

    Brute force: scan outwards on a grid of ``step`` radians for the first grid point
    at least ``d`` away, then polish the crossing with brentq.
    """
    x1, y1 = b * theta1 * math.cos(theta1), b * theta1 * math.sin(theta1)

    def gap(th: float) -> float:
        r = b * th
        return math.hypot(r * math.cos(th) - x1, r * math.sin(th) - y1) - d

    lo = theta1
    while True:
        grid = lo + step * np.arange(1, 501)
        r = b * grid
        hit = np.nonzero(np.hypot(r * np.cos(grid) - x1, r * np.sin(grid) - y1) >= d)[0]
        if hit.size:
            hi = grid[hit[0]]
            lo = hi - step
            break
        lo = grid[-1]
    return brentq(gap, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=500)


def reference_state(
    t: float, pitch: float = 0.55, spacings=None, head_speed: float = 1.0, start_turn: float = 16
) -> tuple[np.ndarray, np.ndarray]:
    """Positions (n_handles, 2) and speeds (n_handles,) at time t, the slow way."""
    if spacings is None:
        spacings = [2.86] + [1.65] * 222
    b = pitch / (2 * math.pi)
    thetas = [head_theta(t, pitch, head_speed, start_turn)]
    for d in spacings:
        thetas.append(next_theta(thetas[-1], b, d))
    xy = np.array([point(th, b) for th in thetas])
    speeds = [head_speed]
    for k in range(len(spacings)):
        e = (xy[k] - xy[k + 1]) / np.linalg.norm(xy[k] - xy[k + 1])
        along = speeds[-1] * float(unit_tangent(thetas[k]) @ e)
        speeds.append(abs(along / float(unit_tangent(thetas[k + 1]) @ e)))
    return xy, np.array(speeds)
