r"""The seed paper's Q3 "limit cycle" model, reproduced as published, and what it yields.

The paper (section 4) starts from the spiral :math:`r = r_0 + b\theta` (its eq. 20), adds
a control term :math:`-\lambda\tanh(\alpha(r - r_c))` (eqs. 21-22), and integrates

.. math:: \frac{dr}{d\theta} = b - \lambda\,\operatorname{sech}^2(\alpha(r - r_c))
          \qquad\text{(eq. 25)}

with ``scipy.integrate.odeint`` from :math:`r_0 = 10` m over :math:`\theta \in [0, 40\pi]`,
:math:`r_c = 4.5` m. A bisection on :math:`b` (section 4.5.2) compares the final radius
:math:`r(40\pi)` with :math:`r_c`. The paper gives no values for :math:`\lambda` and
:math:`\alpha`; here they are parameters.

Two things about the model as printed, both shown in chapter "The paper's limit cycle":

* With :math:`b > 0` and :math:`r_0 > r_c`, eq. (25) makes :math:`r` *grow*: the spiral
  coils out, away from the disc. Reading ``"inward"`` reverses the sign,
  :math:`dr/d\theta = -(b - \lambda\operatorname{sech}^2(\alpha(r - r_c)))`: the spiral
  coils in from :math:`r_0` and slows near :math:`r_c`, as the contest's dragon does. (Parts
  of the paper's wording describe the mirror image instead, a spiral growing outwards
  from inside :math:`r_c`; the chapter shows both lead to the same verdict.)
* Both branches of the printed bisection set :math:`b_\text{high} = b_\text{mid}`, so it
  can only move down, to :math:`b_\text{low}`. Rule ``"corrected"`` raises
  :math:`b_\text{low}` when the final radius is still outside :math:`r_c` (the spiral
  has not reached the disc) and lowers :math:`b_\text{high}` when it is inside.

Eq. (25) is not the derivative of eq. (22) either: :func:`implicit_derivative` derives it
with sympy. Nothing in the model involves the benches, so nothing it yields is a
statement about collisions. Lengths in m, angles in rad.

Explained in chapter "The paper's limit cycle" (``book/07_limit_cycle.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import sympy as sp
from scipy.integrate import odeint

from .contest import TURN_RADIUS_M

__all__ = [
    "PAPER_MIN_PITCH_CM",
    "PAPER_MIN_PITCH_PARAMETER",
    "Bisection",
    "LimitCycle",
    "bisect_b",
    "implicit_derivative",
]

PAPER_MIN_PITCH_CM = 45.03
"""The paper's section 4.5.4, as printed: "the final helix spacing minimum as R = 45.03 cm"."""
PAPER_MIN_PITCH_PARAMETER = 6.242571
"""The paper's conclusion, as printed: "the minimum pitch parameter (determined to be 6.242571)"."""

READINGS = ("published", "inward")
RULES = ("published", "corrected")


def _finite(name: str, value, valid: str, ok) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is invalid; valid range: {valid}") from None
    if not (math.isfinite(value) and ok(value)):
        raise ValueError(f"{name} = {value!r} is invalid; valid range: {valid}")
    return value


@dataclass(frozen=True)
class LimitCycle:
    """The paper's model (eq. 25) with its stated values and our choice of the others.

    Parameters
    ----------
    lam : float
        :math:`\\lambda`, strength of the control term, m/rad (>= 0). Not given in the
        paper; default 0.05.
    alpha : float
        :math:`\\alpha`, its sharpness, 1/m (> 0). Not given in the paper; default 2.
    r0 : float
        Starting radius, m (paper: 10).
    rc : float
        Radius of the U-turn disc, m (paper: 4.5).
    theta_max : float
        End of the integration, rad (paper: 40 pi).
    reading : {"published", "inward"}
        Eq. (25) as printed, or with its sign reversed so that the spiral coils in.
    """

    lam: float = 0.05
    alpha: float = 2.0
    r0: float = 10.0
    rc: float = TURN_RADIUS_M
    theta_max: float = 40 * math.pi
    reading: str = "published"

    def __post_init__(self) -> None:
        _finite("lam", self.lam, "lam >= 0 (finite), m/rad", lambda v: v >= 0)
        _finite("alpha", self.alpha, "alpha > 0 (finite), 1/m", lambda v: v > 0)
        _finite("r0", self.r0, "r0 > 0 (finite), m", lambda v: v > 0)
        _finite("rc", self.rc, "rc > 0 (finite), m", lambda v: v > 0)
        _finite(
            "theta_max",
            self.theta_max,
            "0 < theta_max <= 2000 pi (finite), rad",
            lambda v: 0 < v <= 2000 * math.pi,
        )
        if self.reading not in READINGS:
            raise ValueError(f"reading = {self.reading!r} is invalid; valid: one of {READINGS}")

    def with_(self, **changes) -> LimitCycle:
        """A copy with some parameters changed."""
        return replace(self, **changes)

    def rate(self, r: np.ndarray, b: float) -> np.ndarray:
        """:math:`dr/d\\theta` at radius ``r`` for pitch coefficient ``b``, m/rad."""
        x = np.abs(self.alpha * (np.asarray(r, dtype=float) - self.rc))
        e = np.exp(-x)
        sech = 2 * e / (1 + e * e)  # no overflow for large |x|
        value = b - self.lam * sech**2
        return value if self.reading == "published" else -value

    def trajectory(self, b: float, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
        """``(theta, r)``: the spiral from ``odeint`` at ``n`` angles from 0 to ``theta_max``.

        Raises
        ------
        ValueError
            For a non-finite ``b`` or ``n < 2``.
        """
        b = _finite("b", b, "finite b, m/rad", lambda v: True)
        if int(n) < 2:
            raise ValueError(f"n = {n!r} is invalid; valid range: n >= 2")
        theta = np.linspace(0.0, self.theta_max, int(n))
        # The control term lives in a band of width ~1/alpha around rc, crossed in about
        # 1/(alpha |b|) radians: cap the step below that, or odeint can stride over it.
        hmax = min(1.0, 0.1 / (self.alpha * max(abs(b), 1e-6)))
        r = odeint(
            lambda r, _t: self.rate(r, b),
            self.r0,
            theta,
            rtol=1e-10,
            atol=1e-12,
            hmax=hmax,
            mxstep=int(10 * self.theta_max / hmax) + 500,
        )[:, 0]
        return theta, r

    def final_radius(self, b: float) -> float:
        """:math:`r(\\theta_{max})`, m."""
        return float(self.trajectory(b, n=2)[1][-1])

    def stall_radius(self, b: float) -> float:
        """Where :math:`dr/d\\theta = 0`: :math:`r_c + \\operatorname{arccosh}(\\sqrt{\\lambda/b})
        /\\alpha` (the outer root), m; NaN if :math:`\\lambda < b` (no stall, the spiral passes
        through :math:`r_c`) or :math:`b \\le 0`."""
        if b <= 0 or self.lam < b:
            return math.nan
        return self.rc + math.acosh(math.sqrt(self.lam / b)) / self.alpha


@dataclass(frozen=True)
class Bisection:
    """Result of :func:`bisect_b`.

    Attributes
    ----------
    b : float
        The last midpoint, m/rad.
    pitch_m : float
        ``2 pi b``: the distance between turns of the plain spiral of that ``b``, m.
    final_radius_m : float
        :math:`r(\\theta_{max})` at ``b``, m.
    converged : bool
        True if ``|r_final - rc| < tol`` or the bracket shrank below ``tol``.
    history : tuple of (b_low, b_high, b_mid, r_final)
        Every step.
    """

    b: float
    pitch_m: float
    final_radius_m: float
    converged: bool
    history: tuple[tuple[float, float, float, float], ...] = field(repr=False)


def bisect_b(
    model: LimitCycle = LimitCycle(),
    b_low: float = 0.0,
    b_high: float = 0.5,
    *,
    rule: str = "published",
    tol: float = 1e-9,
    max_iter: int = 100,
) -> Bisection:
    """The paper's bisection on ``b`` (section 4.5.2), with its rule or the corrected one.

    Parameters
    ----------
    model : LimitCycle
        The model (its ``reading`` decides which ODE is integrated).
    b_low, b_high : float
        The initial bracket, m/rad (``b_low < b_high``).
    rule : {"published", "corrected"}
        ``"published"``: both branches set ``b_high = b_mid``, as printed.
        ``"corrected"``: ``r_final > rc`` raises ``b_low``, ``r_final < rc`` lowers ``b_high``.
    tol : float
        Stop when ``|r_final - rc| < tol`` (m) or ``b_high - b_low < tol`` (> 0).
    max_iter : int
        At most this many steps (>= 1).
    """
    if rule not in RULES:
        raise ValueError(f"rule = {rule!r} is invalid; valid: one of {RULES}")
    b_low = _finite("b_low", b_low, "finite, b_low < b_high", lambda v: True)
    b_high = _finite("b_high", b_high, f"finite, b_high > b_low = {b_low!r}", lambda v: v > b_low)
    tol = _finite("tol", tol, "tol > 0 (finite)", lambda v: v > 0)
    if int(max_iter) < 1:
        raise ValueError(f"max_iter = {max_iter!r} is invalid; valid range: max_iter >= 1")
    history = []
    converged = False
    for _ in range(int(max_iter)):
        mid = 0.5 * (b_low + b_high)
        r_end = model.final_radius(mid)
        history.append((b_low, b_high, mid, r_end))
        if abs(r_end - model.rc) < tol:
            converged = True
            break
        if rule == "published" or r_end < model.rc:
            b_high = mid  # as printed, in both branches
        else:
            b_low = mid
        if b_high - b_low < tol:
            converged = True
            break
    b_mid, r_end = history[-1][2], history[-1][3]
    return Bisection(b_mid, 2 * math.pi * b_mid, r_end, converged, tuple(history))


def implicit_derivative() -> dict[str, sp.Expr]:
    """Eq. (22) differentiated implicitly (sympy), beside eq. (25) as printed.

    Returns ``{"eq22": ..., "dr_dtheta_from_eq22": ..., "eq25": ..., "difference": ...}``:
    from :math:`r = r_0 + b\\theta - \\lambda\\tanh(\\alpha(r - r_c))`,
    :math:`dr/d\\theta = b / (1 + \\lambda\\alpha\\operatorname{sech}^2(\\alpha(r - r_c)))`,
    which is not eq. (25).
    """
    theta, r0, b, lam, alpha, rc = sp.symbols("theta r_0 b lambda alpha r_c", real=True)
    r = sp.Function("r")(theta)
    eq22 = sp.Eq(r, r0 + b * theta - lam * sp.tanh(alpha * (r - rc)))
    d = sp.symbols("D")
    lhs = sp.diff(eq22.lhs - eq22.rhs, theta).subs(sp.Derivative(r, theta), d)
    from_22 = sp.simplify(sp.solve(lhs, d)[0].rewrite(sp.sech))
    eq25 = b - lam * sp.sech(alpha * (r - rc)) ** 2
    return {
        "eq22": eq22,
        "dr_dtheta_from_eq22": from_22,
        "eq25": eq25,
        "difference": sp.simplify(from_22 - eq25),
    }
