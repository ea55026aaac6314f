r"""Sympy derivations: the single source of truth for the spiral formulas.

The coil-in path is the Archimedean spiral :math:`r = b\theta`, :math:`b = p/(2\pi)`
for pitch :math:`p`, traced clockwise as :math:`\theta` decreases. This module derives,
with sympy, and turns into numpy functions with ``sympy.lambdify(..., cse=True)``:

* the arc-length element and the arc length from the centre,
  :math:`s(\theta) = \tfrac{b}{2}\left(\theta\sqrt{1+\theta^2} + \operatorname{asinh}\theta\right)`;
* the chord (handle-spacing) constraint between a handle at :math:`\theta_1` and the
  one behind it at :math:`\theta_2 = \theta_1 + \Delta`,
  :math:`F = b^2\left(\theta_1^2 + \theta_2^2 - 2\theta_1\theta_2\cos\Delta\right) - d^2 = 0`;
* the speed ratio across a rigid bench, by implicit differentiation of :math:`F` in time,
  :math:`v_2/v_1 = -\dfrac{\partial F/\partial\theta_1}{\partial F/\partial\theta_2}
  \dfrac{\sqrt{1+\theta_2^2}}{\sqrt{1+\theta_1^2}}`.

The chapter "Deriving the formulas" (``book/03_formulas.md``) displays these very
expressions; the numeric code (``dragon_lib.chain``, ``dragon_lib.kinematics``) calls
the lambdified functions below, so book and code cannot drift apart.
"""

from __future__ import annotations

from functools import cache
from types import SimpleNamespace

import sympy as sp

__all__ = ["spiral_expressions", "spiral_functions"]


@cache
def spiral_expressions() -> SimpleNamespace:
    """Derive the spiral's formulas symbolically.

    Returns
    -------
    types.SimpleNamespace
        Symbols ``theta, theta1, theta2, delta, b, d`` and expressions:
        ``x, y`` (position), ``ds_dtheta`` (arc-length element, m/rad), ``s`` (arc
        length from the centre, m), ``chord2`` (squared distance between two points of
        the spiral, m^2), ``F`` (chord constraint, m^2, in ``theta1, delta``),
        ``dF_ddelta``, ``dtheta2_dtheta1`` (angular-rate ratio across a bench) and
        ``speed_ratio`` (speed of the rear handle over the front one).
    """
    theta, theta1, theta2, delta = sp.symbols("theta theta_1 theta_2 Delta", nonnegative=True)
    b, d = sp.symbols("b d", positive=True)

    r = b * theta
    x, y = r * sp.cos(theta), r * sp.sin(theta)
    ds_dtheta = sp.simplify(sp.sqrt(sp.diff(x, theta) ** 2 + sp.diff(y, theta) ** 2))
    t = sp.Dummy("t", nonnegative=True)
    s = sp.simplify(sp.integrate(ds_dtheta.subs(theta, t), (t, 0, theta)))

    p1 = sp.Matrix([x, y]).subs(theta, theta1)
    p2 = sp.Matrix([x, y]).subs(theta, theta2)
    chord2 = sp.trigsimp(sp.expand((p2 - p1).dot(p2 - p1)))
    chord2 = sp.simplify(chord2)

    # Constraint in (theta1, delta), the handle behind at theta1 + delta. Rewritten with
    # 1 - cos(delta) = 2 sin^2(delta/2): no cancellation between theta1^2 + theta2^2 and
    # the cosine term, so full float precision for small delta. Checked equal below.
    F_raw = (chord2 - d**2).subs(theta2, theta1 + delta)
    F = b**2 * (delta**2 + 4 * theta1 * (theta1 + delta) * sp.sin(delta / 2) ** 2) - d**2
    if sp.simplify(F - F_raw) != 0:  # pragma: no cover - a derivation error
        raise AssertionError("stable form of the chord constraint differs")
    dF_ddelta = sp.diff(F, delta).subs(sp.sin(delta / 2) * sp.cos(delta / 2), sp.sin(delta) / 2)

    # d/dt F(theta1(t), theta2(t)) = 0  =>  theta2' / theta1' = -F_1 / F_2.
    G = chord2 - d**2
    dtheta2_dtheta1 = sp.simplify(-sp.diff(G, theta1) / sp.diff(G, theta2))
    speed_ratio = sp.simplify(
        dtheta2_dtheta1 * ds_dtheta.subs(theta, theta2) / ds_dtheta.subs(theta, theta1)
    )
    return SimpleNamespace(
        theta=theta,
        theta1=theta1,
        theta2=theta2,
        delta=delta,
        b=b,
        d=d,
        x=x,
        y=y,
        ds_dtheta=ds_dtheta,
        s=s,
        chord2=chord2,
        F=F,
        dF_ddelta=dF_ddelta,
        dtheta2_dtheta1=dtheta2_dtheta1,
        speed_ratio=speed_ratio,
    )


@cache
def spiral_functions() -> SimpleNamespace:
    """Numpy functions lambdified from :func:`spiral_expressions`.

    Returns
    -------
    types.SimpleNamespace
        ``s(theta, b)`` and ``ds_dtheta(theta, b)`` (m, m/rad);
        ``F(theta1, delta, b, d)`` and ``dF_ddelta(theta1, delta, b, d)`` (m^2), and
        ``F_and_dF`` returning both at once (sharing the sine and cosine);
        ``speed_ratio(theta1, theta2)`` (dimensionless, > 0 on a monotone branch).
    """
    e = spiral_expressions()

    def fn(args, expr):
        return sp.lambdify(args, expr, modules="numpy", cse=True)

    return SimpleNamespace(
        s=fn((e.theta, e.b), e.s),
        ds_dtheta=fn((e.theta, e.b), e.ds_dtheta),
        F=fn((e.theta1, e.delta, e.b, e.d), e.F),
        dF_ddelta=fn((e.theta1, e.delta, e.b, e.d), e.dF_ddelta),
        F_and_dF=fn((e.theta1, e.delta, e.b, e.d), (e.F, e.dF_ddelta)),
        speed_ratio=fn((e.theta1, e.theta2), e.speed_ratio),
    )
