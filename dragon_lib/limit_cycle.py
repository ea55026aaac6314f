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

What the chapter's figures and tables show is computed here too: :func:`corrected_pitch`
(the corrected bisection on the inward reading) and :func:`pitch_sweep` over one parameter,
:func:`plain_pitch` (its closed form without the control term), :func:`final_radius_curve`
(the final radius against ``b``), :func:`bisection_table` and :func:`trajectory_end` (where
one spiral ends, for the classroom widget). ``dragon_lib.viz.limit_cycle`` only draws them.

Explained in chapter "The paper's limit cycle" (``book/07_limit_cycle.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from scipy.integrate import odeint

from .contest import TURN_RADIUS_M
from .tables import Table
from .validation import check_choice, check_integer, check_number, check_positive, check_with

if TYPE_CHECKING:  # pragma: no cover
    import sympy as sp

__all__ = [
    "ALPHA_CHECKED_MAX",
    "BOUNDARY_TOL_M",
    "PAPER_MIN_PITCH_CM",
    "PAPER_MIN_PITCH_PARAMETER",
    "SWEPT_PARAMETERS",
    "Bisection",
    "FinalRadiusCurve",
    "LimitCycle",
    "TrajectoryEnd",
    "bisect_b",
    "bisection_table",
    "corrected_pitch",
    "final_radius_curve",
    "implicit_derivative",
    "pitch_sweep",
    "plain_pitch",
    "trajectory_end",
]

PAPER_MIN_PITCH_CM = 45.03
"""The paper's section 4.5.4, as printed: "the final helix spacing minimum as R = 45.03 cm"."""
PAPER_MIN_PITCH_PARAMETER = 6.242571
"""The paper's conclusion, as printed: "the minimum pitch parameter (determined to be 6.242571)"."""

ALPHA_CHECKED_MAX = 3.0
"""Largest :math:`\\alpha` (1/m) at which chapter "The paper's limit cycle" checks
``LimitCycle.trajectory`` against an independent integrator (a quadrature of the separable
ODE); the classroom widget's slider stops there."""

READINGS = ("published", "inward")
RULES = ("published", "corrected")
SWEPT_PARAMETERS = ("lam", "alpha", "r0", "rc", "theta_max")
"""The parameters of :class:`LimitCycle` that :func:`pitch_sweep` can vary."""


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
        check_number("lam", self.lam, "m/rad", low=0.0)
        check_positive("alpha", self.alpha, "1/m")
        check_positive("r0", self.r0, "m")
        check_positive("rc", self.rc, "m")
        check_with(
            "theta_max",
            self.theta_max,
            "0 < theta_max <= 2000 pi (finite)",
            lambda v: 0 < v <= 2000 * math.pi,
            "rad",
        )
        check_choice("reading", self.reading, READINGS)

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

    def _scalar_rate(self, b: float):
        """:meth:`rate` for ``odeint``'s one-element state, with ``math`` instead of numpy
        (the integrator calls it hundreds of times a trajectory; numpy's overhead on one
        number was 90 % of the cost). The same formula, term for term."""
        alpha, rc, lam = self.alpha, self.rc, self.lam
        sign = 1.0 if self.reading == "published" else -1.0

        def rate(r, _theta):
            e = math.exp(-abs(alpha * (float(r[0]) - rc)))
            sech = 2 * e / (1 + e * e)
            return sign * (b - lam * sech**2)

        return rate

    def trajectory(self, b: float, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
        """``(theta, r)``: the spiral from ``odeint`` at ``n`` angles from 0 to ``theta_max``.

        Raises
        ------
        ValueError
            For a non-finite ``b`` or ``n < 2``.
        """
        b = check_number("b", b, "m/rad")
        n = check_integer("n", n, low=2)
        theta = np.linspace(0.0, self.theta_max, n)
        # The control term lives in a band of width ~1/alpha around rc, crossed in about
        # 1/(alpha |b|) radians: cap the step below that, or odeint can stride over it.
        hmax = min(1.0, 0.1 / (self.alpha * max(abs(b), 1e-6)))
        r = odeint(
            self._scalar_rate(b),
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
    check_choice("rule", rule, RULES)
    b_low = check_number("b_low", b_low, "m/rad")
    b_high = check_with(
        "b_high", b_high, f"b_high > b_low = {b_low!r} (finite)", lambda v: v > b_low, "m/rad"
    )
    tol = check_positive("tol", tol)
    max_iter = check_integer("max_iter", max_iter, low=1)
    history = []
    converged = False
    for _ in range(max_iter):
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
    import sympy as sp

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


# --- what the chapter's figures and tables show ---------------------------------------------


def corrected_pitch(model: LimitCycle, *, tol: float = 1e-9, **changes: float) -> Bisection:
    """The corrected bisection on the inward reading of ``model`` with some parameters changed.

    Parameters
    ----------
    model : LimitCycle
        The base model; its ``reading`` is replaced by ``"inward"``.
    tol : float
        Bisection tolerance, m (on the final radius) and m/rad (on the bracket); > 0.
    **changes
        ``lam``, ``alpha``, ``r0``, ``rc``, ``theta_max`` to override (checked by
        :class:`LimitCycle`).

    Returns
    -------
    Bisection
        From ``bisect_b(..., rule="corrected")`` over the bracket ``[0, 0.5]`` m/rad;
        ``.pitch_m`` is ``2 pi b``, m.

    Notes
    -----
    "The corrected model" of chapter "The paper's limit cycle" (``book/07_limit_cycle.md``).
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
        The parameter that varies (:data:`SWEPT_PARAMETERS`).
    values : sequence of float
        Its values (in its units: m/rad, 1/m, m, m, rad).
    tol : float
        Bisection tolerance (> 0).

    Returns
    -------
    numpy.ndarray, shape (len(values),)
        The bisection's pitch ``2 pi b`` for each value, m.

    Notes
    -----
    The sweeps of chapter "The paper's limit cycle" (``book/07_limit_cycle.md``), section
    "Any pitch you like".
    """
    check_choice("name", name, SWEPT_PARAMETERS)
    return np.array([corrected_pitch(model, tol=tol, **{name: v}).pitch_m for v in values])


def plain_pitch(model: LimitCycle, **changes: float) -> float:
    """The corrected bisection's answer without the control term, in closed form, m.

    With :math:`\\lambda = 0` the inward reading is the plain spiral
    :math:`r = r_0 - b\\theta`, which ends on :math:`r_c` after :math:`\\theta_{max}` for
    :math:`b = (r_0 - r_c)/\\theta_{max}`: a pitch :math:`2\\pi(r_0 - r_c)/\\theta_{max}`.

    Parameters
    ----------
    model : LimitCycle
        The base model (its ``lam`` and ``reading`` do not matter).
    **changes
        ``r0``, ``rc``, ``theta_max`` (or any other parameter) to override.

    Returns
    -------
    float
        ``2 pi (r0 - rc) / theta_max``, m (negative if ``r0 < rc``).

    Notes
    -----
    Chapter "The paper's limit cycle" (``book/07_limit_cycle.md``), the line "λ = 0".
    """
    m = model.with_(reading="inward", **changes)
    return 2 * math.pi * (m.r0 - m.rc) / m.theta_max


class FinalRadiusCurve(NamedTuple):
    """Result of :func:`final_radius_curve`: the inward reading's end point against ``b``.

    Attributes
    ----------
    b : numpy.ndarray
        Pitch coefficients, m/rad.
    final_radius_m : numpy.ndarray
        :math:`r(\\theta_{max})` at each ``b``, m.
    stall_radius_m : numpy.ndarray
        :meth:`LimitCycle.stall_radius` at each ``b``, m (NaN where the spiral does not
        stall, ``b > lambda``).
    plain_radius_m : numpy.ndarray
        The plain spiral's (:math:`\\lambda = 0`) end point :math:`r_0 - b\\theta_{max}`, m.
    """

    b: np.ndarray
    final_radius_m: np.ndarray
    stall_radius_m: np.ndarray
    plain_radius_m: np.ndarray


def final_radius_curve(model: LimitCycle, bs: Sequence[float]) -> FinalRadiusCurve:
    """The final radius of the inward reading of ``model`` for each ``b``: one odeint per ``b``.

    Parameters
    ----------
    model : LimitCycle
        Supplies ``lam``, ``alpha``, ``r0``, ``rc``, ``theta_max`` (its reading is set to
        inward).
    bs : sequence of float
        Pitch coefficients, m/rad (each finite).

    Returns
    -------
    FinalRadiusCurve
        The final radii, the stall radii and the plain spiral's end points.

    Notes
    -----
    The curves of chapter "The paper's limit cycle" (``book/07_limit_cycle.md``), figure
    "fig-lc-final-radius".
    """
    inward = model.with_(reading="inward")
    bs = np.asarray(bs, dtype=float)
    return FinalRadiusCurve(
        bs,
        np.array([inward.final_radius(b) for b in bs]),
        np.array([inward.stall_radius(b) for b in bs]),
        inward.r0 - bs * inward.theta_max,
    )


def bisection_table(result: Bisection, rows: int | None = None) -> Table:
    """The bisection's steps as a table.

    Parameters
    ----------
    result : Bisection
        From :func:`bisect_b`.
    rows : int, optional
        Show only the first ``rows`` steps (>= 1; default: all).

    Returns
    -------
    Table
        One row per step ("step 1", ...): ``b_low``, ``b_high``, ``b_mid`` (m/rad) and the
        final radius ``r(theta_max)`` at ``b_mid`` (m).

    Notes
    -----
    Chapter "The paper's limit cycle" (``book/07_limit_cycle.md``), section "The bisection".
    """
    if rows is not None:
        rows = check_integer("rows", rows, low=1)
    history = np.array(result.history[:rows], dtype=float)
    return Table(
        "Bisection steps",
        ("b_low (m/rad)", "b_high (m/rad)", "b_mid (m/rad)", "r(θ_max) (m)"),
        tuple(f"step {k + 1}" for k in range(len(history))),
        history,
        (6, 6, 6, 4),
    )


BOUNDARY_TOL_M = 1e-6
"""A final radius closer than this to :math:`r_c` (m) counts as on the disc's boundary."""


@dataclass(frozen=True)
class TrajectoryEnd:
    """Where the spiral of one ``b`` ends: the numbers the classroom widget prints.

    Attributes
    ----------
    b : float
        Pitch coefficient, m/rad.
    pitch_m : float
        ``2 pi b``, m.
    final_radius_m : float
        :math:`r(\\theta_{max})`, m.
    rc_m : float
        The disc's radius, m.
    where : {"inside", "outside", "boundary"}
        The end point against the disc ``r <= rc``: ``"boundary"`` within
        :data:`BOUNDARY_TOL_M` of ``rc``.
    stall_radius_m : float
        The stall radius (inward reading, ``lambda >= b``), m; NaN if the spiral does not
        stall (always NaN as printed).
    """

    b: float
    pitch_m: float
    final_radius_m: float
    rc_m: float
    where: str
    stall_radius_m: float


def trajectory_end(model: LimitCycle, b: float) -> TrajectoryEnd:
    """Where the spiral of ``b`` ends after ``theta_max`` and whether it stalls.

    Parameters
    ----------
    model : LimitCycle
        The model (either reading).
    b : float
        Pitch coefficient, m/rad (finite).

    Returns
    -------
    TrajectoryEnd

    Notes
    -----
    Printed under the widget of chapter "The paper's limit cycle"
    (``book/07_limit_cycle.md``), section "For the classroom".
    """
    r_end = model.final_radius(b)
    stall = model.stall_radius(b) if model.reading == "inward" else math.nan
    if abs(r_end - model.rc) < BOUNDARY_TOL_M:
        where = "boundary"
    else:
        where = "inside" if r_end < model.rc else "outside"
    return TrajectoryEnd(float(b), 2 * math.pi * b, r_end, model.rc, where, stall)
