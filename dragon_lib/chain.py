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
beyond :math:`\pi`: on the rising side of the chord's first hump when there is one (up to
its top, the first local maximum of :math:`F` past :math:`\pi`, bracketed exactly), else
bracketed on a fine grid of :math:`\Delta` and bisected.

**Where the chain leaps.** For every :math:`\Delta`,
:math:`\partial F/\partial\theta_i = 4b^2(2\theta_i+\Delta)\sin^2\tfrac{\Delta}{2} \ge 0`:
a handle further out sees every point behind it at least as far away. So the nearest root
:math:`\Delta^*(\theta_i)` never shrinks as the handle ahead coils in. It moves
continuously while it lies on the rising side of the first hump, and when the top of that
hump sinks to :math:`d_i` (:math:`F = 0` and :math:`\partial F/\partial\Delta = 0`: a
fold), it jumps to the next hump, more than a turn further round: the rear handle leaps
across the spiral, and no continuous motion of the benches follows the head any more.
:func:`leap_angle` finds the polar angle of the handle ahead at that fold.

**The whole chain at once.** Writing the constraint of bench :math:`i` as
:math:`G_i(\theta_i, \theta_{i+1}) = 0`, the chain is a system whose Jacobian is lower
bidiagonal: Newton's step :math:`\delta` solves
:math:`A_i\delta_i + B_i\delta_{i+1} = -G_i` with :math:`\delta_0 = 0` (the head is
given), :math:`A_i = \partial G_i/\partial\theta_i`,
:math:`B_i = \partial G_i/\partial\theta_{i+1} = \partial F/\partial\Delta > 0`. That is
the linear recurrence :math:`\delta_{i+1} = a_i\delta_i + c_i`,
:math:`a_i = -A_i/B_i`, :math:`c_i = -G_i/B_i`, solved for every handle and every moment at
once with a cumulative product and a cumulative sum:
:math:`\delta_{k+1} = P_k\sum_{j\le k} c_j/P_j`, :math:`P_k = \prod_{j\le k} a_j`
(:math:`a_i = \mathrm{d}\theta_{i+1}/\mathrm{d}\theta_i`, the chain's own gearing, near 1
on the contest's spiral, so the products neither overflow nor vanish). The first guess puts
each handle behind the one ahead by its bench's arc on the spiral's osculating circle
(:func:`_theta_guess`, and the arc's first correction over the spacing); the
whole-chain steps repeat until the largest is below 1e-7 rad (its error squares at every
step, so what is left is below round-off). It is the fast path, about 110 times faster
than the safeguarded loop over the handles for one moment and 40 times for ten
(``benchmarks/bench_chain.py``): the loop's cost is numpy's overhead per handle, not its
arithmetic. Where many moments are asked for at once, the chain is solved first at nodes
of the head's polar angle, and every other moment starts from the cubic through the two
nodes around it, matching their angles and their slopes
:math:`\mathrm{d}\theta_i/\mathrm{d}\theta_0 = P_{i-1}`: one Newton step then ends it
(:func:`_by_nodes`).

Every result is checked, whichever solver gave it: each spacing is recomputed from the
positions, and every angle step must lie in :math:`(0, \pi]`, where the root is unique and
so the nearest. Moments that fail (a bench near the centre spanning more than half a
turn, or a whole-chain Newton that did not settle) are solved again: handle by handle
with the safeguarded solver while a bench still to come may span more than half a turn
(:math:`b(2\theta_i + \pi) < d` for some spacing :math:`d` behind), the whole chain
behind that; what fails even then, handle by handle all the way, the loop over the
handles solving all those moments at once with numpy.

:func:`chord_roots` lists *every* root of :math:`F` up to a given angle step (a grid scan
and ``brentq``), independently of the solver: the chapter shows them, and the tests check
that the solver's root is the nearest of them. :func:`spiral_chord` is the distance whose
crossings of :math:`d` they are.

Explained in chapter "Deriving the formulas" (``book/03_formulas.md``).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.optimize import brentq

from ._vec import dot, norm
from .symbolic import spiral_functions
from .validation import check_number, check_positive

__all__ = ["chord_roots", "leap_angle", "path_chain", "spiral_chain", "spiral_chord"]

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


def _newton_steps_inward(theta1: np.ndarray, b: float, d: float, steps: int) -> np.ndarray:
    """Angle step to the handle a chord ``d`` INSIDE ``theta1`` (at ``theta1 - delta``), by
    ``steps`` Newton steps on the inward constraint (checked by the caller)."""
    f = spiral_functions().F_inward_and_dF
    delta = _initial_guess(np.maximum(theta1 - d / (b * np.sqrt(1 + theta1 * theta1)), 0.0), b, d)
    for _ in range(steps):
        F, dF = f(theta1, delta, b, d)
        delta = delta - F / dF
    return delta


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


_HUMP_GRID = 256  # samples of dF/dDelta over (pi, 2 pi) looking for the first hump's top


def _hump_top(theta1: float, b: float, d: float) -> float | None:
    """The first local maximum of ``F(theta1, .)`` past ``pi``, rad (None if ``F`` keeps
    rising through the first turn, as it does near the centre).

    ``dF/dDelta`` is positive at ``pi`` and at ``2 pi``; the top is its first root between,
    found by brentq after the first negative sample of a grid (a dip narrower than the
    grid, a hump of almost no height, is taken as none).
    """
    f = spiral_functions()
    grid = np.linspace(math.pi, 2 * math.pi, _HUMP_GRID + 1)
    slope = f.dF_ddelta(theta1, grid, b, d)
    down = np.flatnonzero(slope < 0)
    if down.size == 0:
        return None
    k = int(down[0])
    return brentq(lambda x: float(f.dF_ddelta(theta1, x, b, d)), grid[k - 1], grid[k], xtol=1e-15)


def _first_root_beyond_pi(theta1: np.ndarray, b: float, d: float) -> np.ndarray:
    """First root of ``F`` for ``delta > pi``: on the first hump's rising side when its top
    reaches ``d`` (brentq between ``pi`` and the top), else the first sign change on a
    fine grid, then bisection."""
    f = spiral_functions()
    out = np.empty_like(theta1)
    for k, th in enumerate(theta1):
        top = _hump_top(float(th), b, d)
        if top is not None and f.F(th, top, b, d) >= 0:
            out[k] = brentq(lambda x, th=th: float(f.F(th, x, b, d)), math.pi, top, xtol=1e-15)
            continue
        lo = math.pi if top is None else top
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


@functools.lru_cache(maxsize=256)
def leap_angle(b: float, d: float) -> float | None:
    """Polar angle of a bench's front handle at which its rear handle leaps, rad.

    Coming in from outside, the nearest root ``Delta*`` of the chord constraint lies on the
    rising side of the chord's first hump; it leaps to the next hump (across a turn) when
    the top of the first hump sinks to ``d``: ``F = dF/dDelta = 0`` (see the module's
    notes). Returns the largest front-handle angle ``theta1`` at which that happens (the
    first the handle meets, coiling in), to about 1e-13 rad, or None if the first hump
    stays above ``d`` until it vanishes near the centre.

    Parameters
    ----------
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad (> 0).
    d : float
        The bench's handle spacing, m (> 0).

    Notes
    -----
    The top of the first hump is about ``b (2 theta1 + pi)``, so the leap comes near the
    front-handle radius ``(d - pitch / 2) / 2``: where a bench spans half a turn. Chapter
    "When coiling in must stop" (``book/05_collision.md``).
    """
    b = check_positive("b", b, "m/rad")
    d = check_positive("d", d, "m")
    f = spiral_functions()

    def height(theta1: float) -> float:  # F at the first hump's top (> 0: no leap yet)
        top = _hump_top(theta1, b, d)
        return math.inf if top is None else float(f.F(theta1, top, b, d))

    # Beyond radius d the top (>= F(pi) = b^2 (2 theta1 + pi)^2 - d^2) is above d: start
    # one pitch outside the estimate, or there. Where the hump exists its top's height
    # grows with theta1 (envelope theorem: dF/dtheta1 >= 0 at every Delta, and
    # dF/dDelta = 0 at the top), so there is at most one sign change: bisect between
    # "no hump" (further out) and "a hump above d" (further in) until a point at or below
    # zero brackets it, then brentq. None if the two meet first.
    pitch = 2 * math.pi * b
    hi = min(d / b, (0.5 * (d - 0.5 * pitch) + pitch) / b)  # > 0, as d and the pitch are
    if not height(hi) > 0:
        hi = d / b
    lo, x = 0.0, 0.5 * (d - 0.5 * pitch) / b  # the estimate
    if not 0.0 < x < hi:
        x = 0.5 * hi
    while hi - lo > 1e-12 * (1.0 + hi):
        value = height(x)
        if value <= 0:
            return brentq(height, x, hi, xtol=1e-13, rtol=4 * np.finfo(float).eps)
        if value == math.inf:  # no hump here: the leap, if any, is further out
            lo = x
        else:  # a hump still above d: further in
            hi = x
        x = 0.5 * (lo + hi)
    return None


# Moments solved together: 128 rows of a 224-handle chain keep each array (about 230 kB)
# in the cache; a whole 4000-moment scan at once was 1.5 to 2 times slower (measured).
# A shorter chain on the spiral takes more rows a block, as many elements in all
_ROW_BLOCK = 128
_BLOCK_ELEMENTS = _ROW_BLOCK * 224
# From this many moments on, path_chain's handle-by-handle solver is faster than its whole
# chain (measured: benchmarks/bench_chain.py); both are checked the same way
_WHOLE_ROWS = 1024
_WHOLE_MAX_STEPS = 12  # whole-chain Newton steps before the rows go handle by handle
# rad: a step no larger than this ends the iteration. Newton's error squares at every
# step, with a constant of about 0.1 / rad on the contest's spiral (measured, Q1's
# table: largest steps of 2.4e-3, 4.7e-7, 3e-14 rad from a guess of one spacing of arc;
# 6.6e-4, 6.8e-8 from the osculating circle's arc), so what is left after it is below
# round-off (the final check makes sure of it)
_WHOLE_STEP_TOL = 1e-7


def _in_blocks(
    solve, heads: np.ndarray, *args, block: int = _ROW_BLOCK, **rows
) -> tuple[np.ndarray, ...]:
    """``solve(heads, *args, **rows)`` (a tuple of arrays, one row per head) on ``block``
    heads at a time, with the same rows of each array of ``rows`` (None passed as it
    is), joined: blocks whose arrays stay in the cache."""
    parts = [
        solve(
            heads[k : k + block],
            *args,
            **{key: None if v is None else v[k : k + block] for key, v in rows.items()},
        )
        for k in range(0, heads.size, block)
    ]
    return tuple(
        None if field[0] is None else np.concatenate(field) for field in zip(*parts, strict=True)
    )


def _theta_guess(target: np.ndarray) -> np.ndarray:
    """About the polar angle whose arc length from the centre is ``s``, given
    ``target = 2 s / b - 1/2 - ln 2`` (or anything differing from it by a constant fixed
    by a known angle): ``2 s / b = theta^2 + ln theta + 1/2 + ln 2 + O(1/theta^2)``,
    solved for ``theta^2 + ln theta = target`` by two fixed-point steps (angles of at
    least 1 rad). A first guess for Newton's method."""
    theta = np.sqrt(np.maximum(target, 1.0))
    for _ in range(2):
        theta = np.sqrt(np.maximum(target - np.log(theta), 1.0))
    return theta


def _bench_slopes(step, both, front, rear, sine, cosine):
    """For chains at an iterate (each bench's angle step ``step``, the product ``both`` of
    its two angles, the sine and cosine of half its step): ``4 sin^2(step / 2)``, then
    ``B = dG/dtheta_{i+1}`` and ``-A = -dG/dtheta_i``, over ``b^2`` (the module's notes)."""
    half4 = 4.0 * sine * sine
    # 2 step + 2 theta_i theta_{i+1} sin(step), with sin(step) = 2 sin cos(step / 2)
    common = 2.0 * step + 4.0 * both * sine * cosine
    return half4, common + front * half4, common - rear * half4


def _newton_step(g: np.ndarray, dg_rear: np.ndarray, minus_dg_front: np.ndarray) -> np.ndarray:
    """Newton's step on a whole chain (see the module's notes): the solution of
    ``A_i delta_i + B_i delta_{i+1} = -g_i``, ``delta_0 = 0``, with ``B = dg_rear`` and
    ``A = -minus_dg_front``, for every row at once, shape ``g.shape``."""
    gearing = np.cumprod(minus_dg_front / dg_rear, axis=1)
    return gearing * np.cumsum(-g / (dg_rear * gearing), axis=1)


def _arc_guess(theta_head: np.ndarray, b: float, d: np.ndarray) -> np.ndarray:
    """The whole-chain Newton's first guess, shape ``(n, n_benches + 1)``: each handle
    behind the one ahead by its bench's arc on the spiral's osculating circle."""
    reach = np.concatenate([[0.0], np.cumsum(d)])
    # each handle a spacing of arc length behind the one ahead (the head's angle fixes
    # the constant of theta^2 + ln theta)
    head = theta_head[:, None]
    theta = _theta_guess(head * head + np.log(head) + (2.0 / b) * reach[None, :])
    theta[:, 0] = theta_head
    # then each bench's arc on the osculating circle at its middle (radius rho):
    # d + d^3 / (24 rho^2) to first order, moving each handle further back by the
    # sum of those extras ahead of it (d(theta^2 + ln theta)/dtheta = 2 theta + 1/theta)
    mid = 0.5 * (theta[:, 1:] + theta[:, :-1])
    mid2 = mid * mid
    top, bottom = mid2 + 2.0, mid2 + 1.0
    curvature2 = (top * top) / ((b * b) * (bottom * bottom * bottom))
    extra = np.cumsum((d * d * d / 24.0) * curvature2, axis=1)
    rear = theta[:, 1:]
    rear += (2.0 / b) * extra * rear / (2.0 * rear * rear + 1.0)
    return theta


def _whole_chain(
    theta_head: np.ndarray,
    b: float,
    spacings_m: np.ndarray,
    half_angles: bool = False,
    guess: np.ndarray | None = None,
):
    """Polar angles of all handles by Newton's method on the whole chain at once (see the
    module's notes), shape ``(n, n_benches + 1)``; NaN or off-branch where it did not
    settle (the caller checks every row). Then the sine and cosine of half of every
    angle step, shape ``(n, n_benches)``, if ``half_angles`` (else None, None): those of
    the last Newton iterate turned by its step (:func:`_turn_half_angles`, arithmetic
    only), which pays on large arrays only. Newton starts from ``guess`` (that shape,
    column 0 ignored) if given, else from :func:`_arc_guess`."""
    d = spacings_m
    with np.errstate(all="ignore"):
        if guess is None:
            theta = _arc_guess(theta_head, b, d)
        else:
            theta = np.array(guess, dtype=float)
            theta[:, 0] = theta_head
        d2 = (d / b) ** 2
        n = theta.shape[0]
        # the angle steps at the last iterate, and the sine and cosine of their halves
        step_at = sine = cosine = None
        active = np.arange(n)  # rows (moments) not yet settled
        for _ in range(_WHOLE_MAX_STEPS):
            if active.size == 0:
                break
            everything = active.size == n  # all rows: update in place
            rows = theta if everything else theta[active]
            front, rear = rows[:, :-1], rows[:, 1:]
            step = rear - front
            s = np.sin(0.5 * step)
            c = np.sqrt(1.0 - s * s)
            both = front * rear
            half4, dg_rear, minus_dg_front = _bench_slopes(step, both, front, rear, s, c)
            g = step * step + both * half4 - d2  # G / b^2
            delta = _newton_step(g, dg_rear, minus_dg_front)
            if everything:
                rear += delta
            else:
                theta[active, 1:] = rear + delta
            if half_angles and everything:
                step_at, sine, cosine = step, s, c
            elif half_angles:
                step_at[active], sine[active], cosine[active] = step, s, c
            active = active[_unsettled(delta)]
        if not half_angles:
            return theta, None, None
        if step_at is None:  # no Newton step at all
            return theta, *_half_angles(theta)
        # the half angles of the final steps (the last Newton step moved every handle)
        sine, cosine = _turn_half_angles(sine, cosine, step_at, theta[:, 1:] - theta[:, :-1])
    return theta, sine, cosine


# |change| of an angle step up to which _turn_half_angles' series are exact to round-off
_HALF_TURN_MAX = 4e-3  # rad
# |h| up to which sin h = h and cos h - 1 = -h^2 / 2 are exact to round-off: the terms
# left out (h^3 / 6, h^4 / 24) are below 2e-22, under a unit in the last place of any
# half-angle sine above 1e-6 (a bench spanning 2e-6 rad: none does)
_HALF_TURN_SHORT = 1e-7  # rad


def _turn_half_angles(sine: np.ndarray, cosine: np.ndarray, last: np.ndarray, step: np.ndarray):
    """``sin`` and ``cos`` of ``step / 2`` from those of ``last / 2``, an angle step close
    to it: by the addition formulas, with ``sin h`` and ``cos h - 1`` of
    ``h = (step - last) / 2`` from their Taylor series (for ``|h| <= 2e-3`` the first term
    left out is below 1e-20 of the last kept, so the result is exact to round-off; two
    terms when every ``|h| <= _HALF_TURN_SHORT``);
    numpy's ``sin`` and ``cos`` where a step changed by more than ``_HALF_TURN_MAX``."""
    h = 0.5 * (step - last)
    size = np.abs(h)
    big = size > 0.5 * _HALF_TURN_MAX
    any_big = bool(big.any())
    if any_big:
        h = np.where(big, 0.0, h)
    h2 = h * h
    if size.max(initial=0.0) <= _HALF_TURN_SHORT:  # the usual case: Newton has settled
        sin_h, cos_h_1 = h, -0.5 * h2
    else:
        sin_h = h * (1.0 - (h2 / 6.0) * (1.0 - h2 / 20.0))
        cos_h_1 = -(h2 / 2.0) * (1.0 - h2 / 12.0)  # cos h - 1
    turned_sine = sine + (sine * cos_h_1 + cosine * sin_h)
    turned_cosine = cosine + (cosine * cos_h_1 - sine * sin_h)
    if any_big:
        turned_sine[big], turned_cosine[big] = np.sin(0.5 * step[big]), np.cos(0.5 * step[big])
    return turned_sine, turned_cosine


def _half_angles(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``sin`` and ``cos`` of half of every angle step of ``theta`` (rows of handles), by
    numpy (the cosine by its own function: a step may exceed half a turn)."""
    half = 0.5 * np.diff(theta, axis=1)
    return np.sin(half), np.cos(half)


def _unsettled(delta: np.ndarray) -> np.ndarray:
    """Rows of a whole-chain Newton step to step again: a largest step above
    ``_WHOLE_STEP_TOL`` (a row gone NaN or infinite is left for the caller's check)."""
    biggest = np.max(np.abs(delta), axis=1, initial=0.0)
    return np.isfinite(biggest) & (biggest > _WHOLE_STEP_TOL)


# handles per group of _positions: the first by its own cosine and sine, the rest turned
_PHASOR_GROUP = 16
# elements (moments x handles) from which coil_in asks _spiral_chain for the half angles
# of the last Newton iterate, for the speeds and positions: numpy's sine of a float64
# costs about 10 ns an element, the dozen arithmetic passes that replace it 1 to 2
# microseconds a call each, plus 0.2 ns an element (measured on the Q1 table's blocks,
# 128 x 224)
_TURN_MIN_SIZE = 4096


def _positions(theta: np.ndarray, b: float, sine=None, cosine=None) -> np.ndarray:
    """Positions ``b theta (cos theta, sin theta)`` of handles at polar angles ``theta``
    (shape ``(n, m)``), shape ``(n, m, 2)``.

    Given ``sine`` and ``cosine`` of half of every angle step (``(n, m - 1)``), only one
    handle in ``_PHASOR_GROUP`` has its cosine and sine evaluated; each handle after it
    in its group is the one ahead turned by its step, ``e^{i theta_{j+1}} = e^{i theta_j}
    (1 - 2 sine^2 + 2 i sine cosine)``: a running complex product, each factor of it
    and each product within a few units of round-off, so a handle's unit phasor is off
    by at most about ``4 * _PHASOR_GROUP`` units of round-off (tested)."""
    r = b * theta
    if sine is None:
        return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)
    n, m = theta.shape
    groups = -(-m // _PHASOR_GROUP)
    turn = np.empty((n, groups * _PHASOR_GROUP), dtype=complex)
    turn.real[:, 1:m] = 1.0 - 2.0 * sine * sine  # cos(step)
    turn.imag[:, 1:m] = 2.0 * sine * cosine  # sin(step)
    turn[:, m:] = 1.0
    turn = turn.reshape(n, groups, _PHASOR_GROUP)
    first = theta[:, ::_PHASOR_GROUP]
    turn.real[:, :, 0], turn.imag[:, :, 0] = np.cos(first), np.sin(first)
    phasor = np.cumprod(turn, axis=2).view(float).reshape(n, -1, 2)[:, :m]
    return r[..., None] * phasor


def _spacing_error(xy: np.ndarray, spacings_m: np.ndarray) -> np.ndarray:
    """``|chord - d| - tol`` per bench, m: positive where a spacing is off."""
    chord = norm(np.diff(xy, axis=1))
    tol = _SPACING_TOL_M * (1.0 + np.abs(xy[:, 1:, 0]) + np.abs(xy[:, 1:, 1]))
    return np.abs(chord - spacings_m) - tol


def spiral_chain(
    theta_head: np.ndarray, b: float, spacings_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Polar angles and positions of all handles, given the head's polar angle.

    A fast pass solves the whole chain at once by Newton's method (see the module's
    notes; for many moments, from the chains at nodes of the head's angle); every result
    is then checked (spacing recomputed from the positions, angle step inside
    ``(0, pi]``). Moments that fail the check, if any, are solved again with the
    safeguarded solver, handle by handle.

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
    theta, xy, _, _ = _spiral_chain(theta_head, b, spacings_m)
    return theta, xy


def _spiral_chain(theta_head, b: float, spacings_m, half_angles: bool = False):
    """:func:`spiral_chain`'s ``theta`` and ``xy``, then, if ``half_angles``, the sine
    and cosine of half of every angle step, shape ``(n, n_benches)`` each (the speeds
    need them), else None, None. Those come from the whole-chain Newton's last iterate
    and give the positions too (:func:`_positions`); that pays from ``_TURN_MIN_SIZE``
    elements on only, so ask for them only then.

    From ``_NODE_MIN_ROWS`` moments on, the chain is solved first at nodes, and the
    other moments start from the nodes' chains (:func:`_by_nodes`)."""
    theta_head = np.asarray(theta_head, dtype=float).reshape(-1)
    spacings_m = np.asarray(spacings_m, dtype=float)
    if theta_head.size >= _NODE_MIN_ROWS:
        return _by_nodes(theta_head, b, spacings_m, half_angles)
    return _chain_rows(theta_head, b, spacings_m, half_angles)


# The chain as a function of the head's polar angle is smooth (away from the centre), so
# where many moments are asked for at once, the chain is solved first at nodes: the
# first head in every _NODE_SPACING of polar angle, and the last (on a dense set of
# heads, nodes about _NODE_SPACING apart). Every other moment starts Newton's method
# from the cubic through the two nodes around it that has the nodes' angles and their
# slopes d theta_i / d theta_head (:func:`_gearing`). On the Q1 table (heads 0.11 to
# 0.2 rad apart, nodes 0.6 to 0.8 rad, the last pair closer) that first guess is within 7.9e-9 rad of the
# root, within 8.7e-8 rad 350-412 s (nearer the centre), both measured and tested; the
# cubic's error goes as the fourth power of the nodes' spacing. So one Newton step ends
# each such moment (its step is below _WHOLE_STEP_TOL, and the error squares: below
# round-off after it), where the arc's guess takes two. Correctness does not rest on
# the guess: every moment iterates until its step is below _WHOLE_STEP_TOL and is
# checked as any other. A node spacing of 1 rad made some moments near the centre take
# two steps.
_NODE_SPACING = 0.6  # rad of the head's polar angle
# moments from which nodes are tried; they are used only when they are at most half of
# the moments and the Newton steps they save cover at least _NODE_MIN_SAVED elements
# (moments x handles): below that, solving twice costs more than it saves (measured on
# the calls Q2 and Q3 make, chains of 1 to 224 handles)
_NODE_MIN_ROWS = 16
_NODE_MIN_SAVED = 8192


def _gearing(theta: np.ndarray, sine: np.ndarray, cosine: np.ndarray) -> np.ndarray:
    """``d theta_i / d theta_0`` along chains at ``theta`` (rows), with ``sine`` and
    ``cosine`` of half of every angle step: 1, then the cumulative product of each
    bench's gearing ``-A_i / B_i`` (the module's notes), shape ``theta.shape``."""
    front, rear = theta[:, :-1], theta[:, 1:]
    _, dg_rear, minus_dg_front = _bench_slopes(
        rear - front, front * rear, front, rear, sine, cosine
    )
    out = np.ones_like(theta)
    np.cumprod(minus_dg_front / dg_rear, axis=1, out=out[:, 1:])
    return out


def _by_nodes(theta_head: np.ndarray, b: float, spacings_m: np.ndarray, half_angles: bool):
    """:func:`_spiral_chain` by nodes (see the notes above): the nodes, the first head
    of every ``_NODE_SPACING`` of polar angle and the last; then the other moments
    from the nodes' cubic. Every moment from the arc's guess instead if the nodes would
    be more than half the moments or save fewer than ``_NODE_MIN_SAVED`` elements."""
    n = theta_head.size
    order = np.argsort(theta_head, kind="stable")
    heads = theta_head[order]
    span = np.floor((heads - heads[0]) * (1.0 / _NODE_SPACING))
    at = np.flatnonzero(np.diff(span, prepend=-1.0) > 0)  # sorted places of the nodes
    if at[-1] != n - 1:
        at = np.append(at, n - 1)
    saved = (n - at.size) * (spacings_m.size + 1)  # elements a Newton step fewer
    if not np.isfinite(span[-1]) or 2 * at.size > n or saved < _NODE_MIN_SAVED:
        return _chain_rows(theta_head, b, spacings_m, half_angles)
    node_heads = heads[at]
    node = _chain_rows(node_heads, b, spacings_m, True)
    rest = np.setdiff1d(np.arange(n), at, assume_unique=True)
    j = np.searchsorted(at, rest) - 1  # between nodes j and j + 1
    x0, width = node_heads[j], np.diff(node_heads)[j]
    u = np.divide(heads[rest] - x0, width, out=np.zeros_like(width), where=width > 0)[:, None]
    # cubic Hermite: values h00, h01 = 1 - h00; slopes h10, h11 (times the width)
    u2 = u * u
    h00 = 1.0 + u2 * (2.0 * u - 3.0)
    h10, h11 = width[:, None] * (u * (u - 1.0) ** 2), width[:, None] * (u2 * (u - 1.0))
    theta_at, slope = node[0], _gearing(node[0], node[2], node[3])
    guess = h00 * theta_at[j] + (1.0 - h00) * theta_at[j + 1] + h10 * slope[j] + h11 * slope[j + 1]
    others = _chain_rows(heads[rest], b, spacings_m, half_angles, guess=guess)
    out = []
    for at_nodes, at_rest in zip(node, others, strict=True):
        if at_rest is None:
            out.append(None)
            continue
        field = np.empty((n, *at_rest.shape[1:]))
        field[order[at]], field[order[rest]] = at_nodes, at_rest
        out.append(field)
    return tuple(out)


def _chain_rows(theta_head, b: float, spacings_m, half_angles: bool = False, guess=None):
    """:func:`_spiral_chain` moment by moment (in blocks), the whole-chain Newton started
    from ``guess`` (one row per head) if given, else from the arc's guess."""
    block = max(_ROW_BLOCK, _BLOCK_ELEMENTS // (spacings_m.size + 1))
    if theta_head.size > block:
        return _in_blocks(
            _chain_rows, theta_head, b, spacings_m, half_angles, block=block, guess=guess
        )
    theta = np.empty((theta_head.size, spacings_m.size + 1))
    theta[:, 0] = theta_head
    xy = np.empty(theta.shape + (2,))
    half_sine, half_cosine = (
        np.empty((2, theta_head.size, spacings_m.size)) if half_angles else (None,) * 2
    )
    # The whole chain at once, in blocks. Where the check fails (tight turns near the
    # centre), the safeguarded solver, handle by handle, for the handles where a bench
    # may span more than half a turn, and the whole chain behind them; where that fails
    # too, the safeguarded solver for every handle. (Up to session 18, from 1024 moments
    # on, two plain Newton steps a handle, handle by handle, took the whole chain's
    # place: no faster now, blocks sized by elements (equal on the contest's chain, up
    # to 1.27 times slower on 1500-5000 scattered heads), and accepted by the spacing
    # check, not at round-off: 125 ulp off 40-digit roots at 2000 moments.)
    # the longest spacing from each bench on: behind a handle with b (2 theta + pi) at
    # least that, every nearest root is the one in (0, pi] (F(pi) >= 0, module notes).
    # Correctness does not rest on this switch (F rises on [0, pi], so a step accepted
    # in (0, pi] is the nearest root wherever it is): it decides where the whole chain
    # can take over.
    longest = np.maximum.accumulate(spacings_m[::-1])[::-1]
    redo = np.ones(theta_head.size, dtype=bool)
    for steps in ("whole", "near", None):
        th = theta[redo]
        lead = 0  # handles placed by the safeguarded solver (right by construction)
        sine = cosine = None  # the half angles of the steps, if half_angles
        if steps == "whole":
            th, sine, cosine = _whole_chain(th[:, 0], b, spacings_m, half_angles, guess)
        elif steps == "near":
            rest = []  # the half angles behind the handles placed one by one
            while lead < spacings_m.size and np.any(
                b * (2 * th[:, lead] + math.pi) < longest[lead]
            ):
                th[:, lead + 1] = th[:, lead] + _safeguarded_root(th[:, lead], b, spacings_m[lead])
                lead += 1
            if lead < spacings_m.size:
                th[:, lead:], *rest = _whole_chain(th[:, lead], b, spacings_m[lead:], half_angles)
            if half_angles:
                sine, cosine = _half_angles(th[:, : lead + 1])
                if rest:
                    sine, cosine = (
                        np.concatenate(p, axis=1) for p in zip((sine, cosine), rest, strict=True)
                    )
        else:  # the safeguarded solver, handle by handle
            for i, d in enumerate(spacings_m):
                th[:, i + 1] = th[:, i] + _safeguarded_root(th[:, i], b, d)
            if half_angles:
                sine, cosine = _half_angles(th)
        theta[redo] = th
        xy_redo = _positions(th, b, sine, cosine)
        error = _spacing_error(xy_redo, spacings_m)
        if steps is None:
            if np.any(error > 0):
                raise RuntimeError(f"chain: a handle spacing is off by {error.max():.3g} m")
            xy[redo] = xy_redo
            if half_angles:
                half_sine[redo], half_cosine[redo] = sine, cosine
            break
        delta = np.diff(th[:, lead:], axis=1)
        on_branch = (delta > 0) & (delta <= math.pi)  # the unique root in (0, pi]
        good = np.all(on_branch, axis=1) & np.all(error <= 0, axis=1)
        rows = np.flatnonzero(redo)
        xy[rows[good]] = xy_redo[good]
        if half_angles:
            half_sine[rows[good]], half_cosine[rows[good]] = sine[good], cosine[good]
        redo[rows[good]] = False
        if not redo.any():
            break
    return theta, xy, half_sine, half_cosine


def _path_newton(path, ahead, x, d, lo=None, hi=None, steps=_NEWTON_MAX_ITER, tol=None):
    """Newton's method on ``h(q) = |P(q) - ahead| - d`` (nearly linear in arc length), kept
    inside ``[lo, hi]`` when a bracket is given; at most ``steps`` evaluations. Returns
    ``(q, h, (P, unit tangent, ds/dq))`` at the last point evaluated."""
    for k in range(steps):
        frame = path._frame(x)
        p, t, ds = frame
        diff = p - ahead
        dist = np.sqrt(np.sum(diff * diff, axis=-1))
        h = dist - d
        if lo is not None:
            lo = np.where(h >= 0, x, lo)
            hi = np.where(h < 0, x, hi)
            if np.all((np.abs(h) <= 1e-14 * d) | (hi - lo <= 4e-16 * (1.0 + np.abs(x)))):
                break
        if k == steps - 1 or (tol is not None and np.all(np.abs(h) <= tol)):
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            new = x - h * dist / (np.sum(diff * t, axis=-1) * ds)
        if lo is not None:
            bad = ~((new > lo) & (new < hi)) | ~np.isfinite(new)
            new = np.where(bad, 0.5 * (lo + hi), new)
        x = new
    return x, h, frame


def path_chain(q_head: np.ndarray, path, spacings_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Path parameters and positions of all handles on the U-turn's path.

    Handle ``i + 1`` is the nearest point behind handle ``i`` along ``path`` (smaller path
    parameter ``q``) at the straight-line distance ``spacings_m[i]``. All moments and all
    handles are first solved at once, by Newton's method on the whole chain (as
    :func:`spiral_chain` does); a moment where any bench fails the acceptance below (the
    spacing, and the nearest root) is solved again handle by handle, all such moments at
    once:

    * a bench with both handles on one piece is solved there: on the coil-in spiral by
      its chain solver, on the coil-out spiral by the same looking inwards, on an arc
      exactly (a chord ``d`` of a circle of radius ``r`` spans ``2 asin(d / 2r)``);
    * a bench across a junction by Newton's method on the distance, from a guess one
      spacing of arc behind. It is accepted if the spacing is right and the arc to it
      is less than 1.6 spacings (so it is the nearest root); otherwise it is solved
      again safely: march back by half spacings until the chord is long enough (a chord
      is never longer than its arc, so the first crossing is bracketed), then Newton
      kept inside the bracket;
    * once a handle is on the coil-in spiral, every handle behind it is too: the rest of
      such rows goes to :func:`spiral_chain` in one call (when the spacings behind are
      all alike, as for every dragon of body benches).

    Every spacing is checked afterwards from the positions.

    Parameters
    ----------
    q_head : numpy.ndarray, shape (n,)
        The head's path parameter at each moment.
    path : UTurnPath
        The path (``_frame(q) -> (xy, unit tangent, ds/dq)``, ``arc_length(q)``, the
        spirals' ``theta_a`` and coefficient).
    spacings_m : numpy.ndarray, shape (n_benches,)
        Handle spacing of each bench, head first, m.

    Returns
    -------
    q : numpy.ndarray, shape (n, n_benches + 1)
    xy : numpy.ndarray, shape (n, n_benches + 1, 2)
    """
    return path_chain_frame(q_head, path, spacings_m)[:2]


def path_chain_frame(q_head: np.ndarray, path, spacings_m: np.ndarray):
    """:func:`path_chain`, and the unit tangents at the handles: ``(q, xy, tangent)``."""
    q_head = np.asarray(q_head, dtype=float).reshape(-1)
    spacings_m = np.asarray(spacings_m, dtype=float)
    if _ROW_BLOCK < q_head.size < _WHOLE_ROWS:
        return _in_blocks(path_chain_frame, q_head, path, spacings_m)
    if q_head.size >= _WHOLE_ROWS:  # many moments: handle by handle is faster (as above)
        q, xy = _path_chain_handles(q_head, path, spacings_m)
        tangent = path.tangent(q)
        ok = np.ones(q_head.size, dtype=bool)
    else:
        q, xy, tangent, ok = _whole_path_chain(q_head, path, spacings_m)  # checked below
    if not ok.all():
        redo = np.flatnonzero(~ok)
        q[redo], xy[redo] = _path_chain_handles(q_head[redo], path, spacings_m)
        tangent[redo] = path.tangent(q[redo])
    error = _spacing_error(xy, spacings_m)
    if np.any(error > 0):
        raise RuntimeError(f"path_chain: a handle spacing is off by {error.max():.3g} m")
    return q, xy, tangent


def _path_chain_handles(q_head, path, spacings_m):
    """:func:`path_chain` handle by handle (for the rows the whole-chain pass leaves)."""
    nb = spacings_m.size
    uniform = nb > 1 and bool(np.all(spacings_m[1:] == spacings_m[1]))
    q = np.empty((q_head.size, nb + 1))
    xy = np.empty(q.shape + (2,))
    b, theta_a = path.spiral.b, path.theta_a
    inward = q_head <= 0  # the whole dragon on the coil-in spiral
    entry = np.full(q_head.size, nb)
    if inward.any():
        head_only = 1 if uniform else nb  # the head bench, then with the others (below)
        theta, xy[inward, : head_only + 1] = spiral_chain(
            theta_a - q_head[inward], b, spacings_m[:head_only]
        )
        q[inward, : head_only + 1] = theta_a - theta
        entry[inward] = head_only
    rows = np.flatnonzero(~inward)
    if rows.size:
        entry[rows] = _path_chain_rows(q_head[rows], path, spacings_m, q, xy, rows, uniform)
    handed = np.flatnonzero(entry < nb)  # rows whose handle `entry` is on the coil-in spiral
    if handed.size:
        if True:
            r, e = handed, entry[handed]
            e_min = int(e.min())
            theta, chain_xy = spiral_chain(theta_a - q[r, e], b, np.full(nb - e_min, spacings_m[1]))
            handle = e[:, None] + np.arange(1, nb - e_min + 1)[None, :]
            keep = handle <= nb
            row_index = np.broadcast_to(r[:, None], handle.shape)[keep]
            q[row_index, handle[keep]] = theta_a - theta[:, 1:][keep]
            xy[row_index, handle[keep]] = chain_xy[:, 1:][keep]
    return q, xy


def _turning(path, q_lo: np.ndarray, q_hi: np.ndarray) -> np.ndarray:
    """Total turning of the U-turn path's unit tangent from ``q_lo`` to ``q_hi``
    (``q_lo <= q_hi``), rad.

    On the arcs ``q`` is the turning angle itself. On a spiral ``r = b theta`` the tangent
    makes the angle ``theta + atan(theta)`` (up to a constant) with the x axis, increasing
    in ``theta``, so over a stretch it turns by ``|d theta| + |d atan(theta)|``.
    """
    phi, theta_a = path.turn_angle, path.theta_a
    on_arcs = np.clip(q_hi, 0.0, 2 * phi) - np.clip(q_lo, 0.0, 2 * phi)
    inner_lo, inner_hi = np.minimum(q_lo, 0.0), np.minimum(q_hi, 0.0)  # coil-in: q <= 0
    coil_in = (inner_hi - inner_lo) + (
        np.arctan(theta_a - inner_lo) - np.arctan(theta_a - inner_hi)
    )
    outer_lo, outer_hi = np.maximum(q_lo, 2 * phi), np.maximum(q_hi, 2 * phi)  # coil-out
    coil_out = (outer_hi - outer_lo) + (
        np.arctan(theta_a + outer_hi - 2 * phi) - np.arctan(theta_a + outer_lo - 2 * phi)
    )
    return on_arcs + coil_in + coil_out


def _tangent_spread(path, q_lo: np.ndarray, q_hi: np.ndarray) -> np.ndarray:
    """Largest angle between the path's unit tangents at two points of ``[q_lo, q_hi]``
    (``q_lo <= q_hi``), rad: at most :func:`_turning`, and less across the S-curve's
    inflection.

    The tangent turns one way from the coil-in spiral to the end of arc 1 (``q = phi``)
    and back the other way along arc 2 and the coil-out spiral: on the coil-in spiral
    its angle is ``theta + atan(theta)`` plus a constant with ``theta = theta_A - q``,
    falling as ``q`` grows; arc 1 turns clockwise, arc 2 anticlockwise, each at rate 1 in
    ``q``; on the coil-out spiral ``theta = theta_A + q - 2 phi`` and the angle rises; the
    junctions are tangent (tested on a grid too). So the unwrapped angle has one minimum,
    at ``phi``: over a stretch it is least at ``m = clip(phi, q_lo, q_hi)`` and the spread
    is the larger of the turnings on ``[q_lo, m]`` and ``[m, q_hi]``. (An unwrapped
    spread can only overstate the angle between two tangents.)
    """
    inflection = np.clip(path.turn_angle, q_lo, q_hi)
    return np.maximum(_turning(path, q_lo, inflection), _turning(path, inflection, q_hi))


def _chord_grows(path, q_rear: np.ndarray, q_front: np.ndarray, front_xy: np.ndarray):
    """Whether the distance from ``front_xy`` (the point at ``q_front``) to the path's
    point at ``q`` grows strictly as ``q`` goes back from ``q_front`` to ``q_rear``: a
    sufficient test, (n,) bools, for a bench between two pieces of the U-turn's path.

    That distance grows wherever ``(F - P(q)) . T(q) > 0`` (``F`` the front point, ``T``
    the unit tangent at ``P(q)``). On an arc of centre ``C`` this is ``(F - C) . T(q)``,
    because ``P - C`` is normal to the arc: with ``F`` on the arc itself it holds less
    than half a turn back, which an arc's part never exceeds here (checked); with ``F``
    beyond the arc, the tangent turns by less than pi along the arc's part (checked), and
    the directions with ``(F - C) . T > 0`` are an open half-circle: a tangent starting
    and ending in it while sweeping less than pi cannot leave it (it would have to cross
    the other, closed half-circle, pi long), so ``(F - C) . T > 0`` at both ends of the
    part means all along. On a spiral's part, ``F - P(q)`` is the integral of the
    tangent from ``q`` to the front (the path is tangent-continuous, arcs included), so
    it holds when no tangent there is a quarter turn from ``T(q)``: the spread of
    :func:`_tangent_spread` over the largest such stretch covers every ``q`` of the part
    (the coil-in part is the bench's rear, so ``[q_rear, q_front]``; the coil-out part is
    its front, where the tangent turns one way, so the plain turning from the part's
    start).
    """
    phi = path.turn_angle
    pts = path._geometry[1]
    quarter = 0.5 * math.pi
    grows = q_rear < q_front
    inner = np.flatnonzero(q_rear < 0.0)  # a coil-in part, from q_rear on
    if inner.size:
        grows[inner] &= _tangent_spread(path, q_rear[inner], q_front[inner]) < quarter
    outer = np.flatnonzero(q_front > 2 * phi)  # a coil-out part, from 2 phi (or q_rear) on
    if outer.size:  # the tangent turns one way on the coil-out spiral
        outer_from = np.maximum(q_rear[outer], 2 * phi)
        grows[outer] &= _turning(path, outer_from, q_front[outer]) < quarter
    for lo, hi, centre in ((0.0, phi, pts["C1"]), (phi, 2 * phi, pts["C2"])):
        a, b = np.clip(q_rear, lo, hi), np.clip(q_front, lo, hi)
        part = a < b
        front_here = part & (q_front > lo) & (q_front <= hi)
        grows &= ~front_here | (q_front - a < math.pi)
        beyond = np.flatnonzero(part & ~front_here)
        if beyond.size:
            arm = front_xy[beyond] - centre
            ends = path.tangent(np.stack([a[beyond], b[beyond]]))
            facing = np.all(np.sum(arm * ends, axis=-1) > 0.0, axis=0)
            grows[beyond] &= (b[beyond] - a[beyond] < math.pi) & facing
    return grows


def _q_guess(path, s: np.ndarray) -> np.ndarray:
    """About :meth:`UTurnPath.q_at`, cheaply (a first guess): exact on the arcs; on the
    spirals, the polar angle from the arc length from the centre by :func:`_theta_guess`."""
    (r1, r2, phi), _, _, sigma_a, spiral = path._geometry
    b, theta_a = spiral.b, path.theta_a
    total = (r1 + r2) * phi
    sigma = np.where(s <= 0, sigma_a - s, sigma_a + s - total)  # on a spiral, from its centre
    theta = _theta_guess(2.0 * sigma / b - (0.5 + math.log(2.0)))
    on_arcs = np.where(s <= r1 * phi, s / r1, phi + (s - r1 * phi) / r2)
    return np.where(
        s <= 0, theta_a - theta, np.where(s >= total, 2 * phi + theta - theta_a, on_arcs)
    )


def _arc_across(path, piece, a, d, arc):
    """The path's length between two handles ``d`` apart across a junction, its front
    handle ``a`` into ``piece`` (1: arc 1, after A; 2: arc 2, after T; 3: the coil-out
    spiral, after B): a first guess. The path is taken as the two circles that meet
    there (a spiral as its osculating circle at the junction), the rear part of length
    ``c`` found by Newton's method on ``|C(c)|^2 = d^2`` from ``arc - a``, with ``C``
    the chord of the two circles (signed curvatures, > 0 turning left). Where that does
    not settle (to 1e-9 of ``d``), ``arc`` is kept: the caller's Newton corrects any guess.
    """
    r1, r2 = path.radii
    spiral = 1.0 / float(_spiral_curvature_radius(np.array(path.theta_a), path))
    # both spirals' curvature at the junction; the coil-in path and arc 1 turn right
    kappa = np.array([-spiral, -1.0 / r1, 1.0 / r2, spiral])
    front, rear = kappa[piece], kappa[piece - 1]
    bend_front = np.exp(1j * front * a)
    front_chord = (bend_front - 1.0) / (1j * front)  # the front part, from its start
    c = np.maximum(arc - a, 1e-3 * d)
    for _ in range(6):
        bend = np.exp(1j * rear * c)
        chord = (bend - 1.0) / (1j * rear) + bend * front_chord
        slope = 2.0 * np.real(np.conj(chord) * bend * (1.0 + 1j * rear * front_chord))
        c = c - (np.abs(chord) ** 2 - d * d) / slope
    bend = np.exp(1j * rear * c)
    miss = np.abs(np.abs((bend - 1.0) / (1j * rear) + bend * front_chord) - d)
    return np.where(np.isfinite(c) & (c > 0) & (miss <= 1e-9 * d), a + c, arc)


def _spiral_curvature_radius(theta: np.ndarray, path) -> np.ndarray:
    """Radius of curvature of the path's spirals at polar angle ``theta``, m."""
    q = 1.0 + theta * theta
    return path.spiral.b * q * np.sqrt(q) / (1.0 + q)


def _whole_path_chain(q_head: np.ndarray, path, spacings_m: np.ndarray):
    """Every handle on the U-turn's path by Newton's method on the whole chain at once
    (the spiral's method, see the module's notes, with the path's frame for the
    derivatives), from a guess one spacing of arc behind the handle ahead, lengthened
    to the arc of that chord on the osculating circle at the bench's middle, or across a
    junction on the two circles that meet there (:func:`_arc_across`).

    Returns ``(q, xy, tangent, ok)``: ``ok`` (n,) marks the rows where every bench has the
    spacing right and is the nearest root behind the handle ahead, by one of two
    sufficient conditions: a bench on the coil-in spiral or on one arc steps by an angle
    in ``(0, pi]`` (``q`` is the polar angle on the coil-in spiral, where the chord
    constraint is increasing there, and the turning angle on the arcs, where the chord
    is); any other bench (across a junction, or on the coil-out spiral, whose rear handle
    lies inwards, where the chord need not grow all the way to half a turn) passes
    :func:`_chord_grows`: the distance from the handle ahead grows all the way back to
    the rear handle, so it meets the spacing once there. (The handle-by-handle solver,
    which these rows skip, starts one spacing of arc behind, so near a leap it finds the
    nearest root where a whole-chain step may not: the test at a 4.2 m U-turn disc
    caught one.)
    """
    d = spacings_m
    phi = path.turn_angle
    reach = np.concatenate([[0.0], np.cumsum(d)])
    s_head = path.arc_length(q_head)[:, None]
    with np.errstate(all="ignore"):
        q = _q_guess(path, s_head - reach[None, :])
        # then a chord's arc on the osculating circle at the bench's middle: 2 rho
        # asin(d / 2 rho)
        r1, r2 = path.radii
        mid = 0.5 * (q[:, 1:] + q[:, :-1])
        th = np.where(mid <= 0, path.theta_a - mid, path.theta_a + mid - 2 * phi)
        on_arc = (mid > 0) & (mid < 2 * phi)
        rho = np.where(on_arc, np.where(mid <= phi, r1, r2), _spiral_curvature_radius(th, path))
        arc = 2.0 * rho * np.arcsin(np.minimum(d / (2.0 * rho), 1.0))
        # a bench across a junction (A, T or B): on the two circles that meet there
        joints = np.array([0.0, r1 * phi, (r1 + r2) * phi])  # where pieces 1, 2, 3 begin
        s_front = s_head - np.cumsum(arc, axis=1) + arc
        after = np.searchsorted(joints, s_front, side="right")  # the front handle's piece
        a = s_front - joints[np.maximum(after - 1, 0)]  # the bench's part on that piece
        across = np.nonzero((after > 0) & (a < arc))
        if across[0].size:
            arc[across] = _arc_across(path, after[across], a[across], d[across[1]], arc[across])
        q[:, 1:] = _q_guess(path, s_head - np.cumsum(arc, axis=1))
        q[:, 0] = q_head
        active = np.arange(q.shape[0])  # rows (moments) not yet settled
        for _ in range(_WHOLE_MAX_STEPS):
            if active.size == 0:
                break
            rows = q[active]
            xy, tangent, ds_dq = path._frame(rows)
            dx, dy = xy[:, 1:, 0] - xy[:, :-1, 0], xy[:, 1:, 1] - xy[:, :-1, 1]  # rear - front
            tx, ty = tangent[..., 0], tangent[..., 1]
            g = dx * dx + dy * dy - d * d
            dg_rear = 2.0 * (dx * tx[:, 1:] + dy * ty[:, 1:]) * ds_dq[:, 1:]
            minus_dg_front = 2.0 * (dx * tx[:, :-1] + dy * ty[:, :-1]) * ds_dq[:, :-1]
            delta = _newton_step(g, dg_rear, minus_dg_front)
            q[active, 1:] = rows[:, 1:] + delta
            active = active[_unsettled(delta)]
        xy, tangent, _ = path._frame(q)
        front, rear = q[:, :-1], q[:, 1:]
        dist = norm(xy[:, 1:] - xy[:, :-1])
        tol = 0.1 * _SPACING_TOL_M * (1.0 + np.abs(xy[:, :-1]).sum(axis=-1))
        piece = (q > 0).astype(np.int8) + (q > phi) + (q >= 2 * phi)
        step = front - rear
        # one piece: the coil-in spiral or an arc (steps in (0, pi]); else, the coil-out
        # spiral too, the tangent's turning (see the docstring)
        same = (piece[:, :-1] == piece[:, 1:]) & (piece[:, 1:] < 3)
        nearest = np.where(same, (step > 0) & (step <= math.pi), False)
        across = np.nonzero(~same)
        nearest[across] = _chord_grows(path, rear[across], front[across], xy[:, :-1][across])
        ok = np.all(nearest & (np.abs(dist - d) <= tol), axis=1)
    return q, xy, tangent, ok


def _path_chain_rows(q_head, path, spacings_m, q_out, xy_out, rows, hand_off: bool):
    """The handle-by-handle solve for the moments ``rows`` (written into ``q_out``,
    ``xy_out``). With ``hand_off``, a row stops at its first handle on the coil-in spiral
    (from handle 1 on); returns that handle's index per row (``n_benches`` if none)."""
    nb = spacings_m.size
    q = np.empty((q_head.size, nb + 1))
    xy = np.empty(q.shape + (2,))
    q[:, 0] = q_head
    xy[:, 0], _, ds_all = path._frame(q_head)
    entry = np.full(q_head.size, nb)
    act = np.arange(q_head.size)  # rows still being solved
    ds_dq = ds_all
    b, theta_a = path.spiral.b, path.theta_a
    r1, r2 = path.radii
    phi = path.turn_angle
    for i, d in enumerate(spacings_m):
        ahead, qa = xy[act, i], q[act, i]
        x = qa - d / ds_dq  # first guess: one spacing of arc behind
        # Rows whose bench lies on one piece: the coil-in spiral (its chain solver), the
        # coil-out spiral (the same, looking inwards) or an arc (exact).
        single = np.zeros(qa.shape, dtype=bool)
        for on, step in (
            (qa <= 0, lambda qq, d=d: _newton_steps(theta_a - qq, b, d, _FAST_NEWTON_STEPS)),
            (qa >= 2 * phi, lambda qq, d=d: _newton_steps_inward(theta_a + qq - 2 * phi, b, d, 2)),
        ):
            if on.any():
                delta = step(qa[on])
                x[on] = qa[on] - delta
                single[on] = (delta > 0) & (delta <= math.pi)
        single &= (qa <= 0) | (x >= 2 * phi)  # coil-out rows must stay on it
        outer = single & (qa >= 2 * phi)  # where the chord need not grow to half a turn
        if outer.any():
            single[outer] = _chord_grows(path, x[outer], qa[outer], ahead[outer])
        for lo_q, hi_q, r in ((0.0, phi, r1), (phi, 2 * phi, r2)):
            on = (qa > lo_q) & (qa <= hi_q) & (d < 2 * r)
            if on.any():
                x[on] = qa[on] - 2 * np.arcsin(d / (2 * r))
                single[on] = x[on] >= lo_q
        p, tangent, ds_new = path._frame(x)
        diff = p - ahead
        dist = np.sqrt(np.sum(diff * diff, axis=-1))
        h = dist - d
        # positions carry rounding of about eps * |xy| * theta: accept that, as spiral_chain
        tol = 0.1 * _SPACING_TOL_M * (1.0 + np.abs(ahead).sum(axis=-1))
        polish = np.flatnonzero(~single | ~(np.abs(h) <= tol))
        if polish.size:  # benches across a junction: Newton on the distance
            k = polish  # its first step from the frame already at hand
            slope = np.sum(diff[k] * tangent[k], axis=-1) * ds_new[k] / dist[k]
            with np.errstate(divide="ignore", invalid="ignore"):
                start = x[k] - h[k] / slope
            start = np.where(np.isfinite(start) & (start < qa[k]), start, x[k])
            xs, hs, (ps, _, dss) = _path_newton(
                path, ahead[polish], start, d, steps=6, tol=tol[polish]
            )
            nearest = _chord_grows(path, xs, qa[polish], ahead[polish])
            bad = ~(np.abs(hs) <= tol[polish]) | ~nearest
            if bad.any():  # not converged, or not proved the nearest root: search for it
                k = polish[bad]
                xs[bad], (ps[bad], _, dss[bad]) = _first_crossing(path, ahead[k], qa[k], d)
            x[polish], p[polish], ds_new[polish] = xs, ps, dss
        q[act, i + 1], xy[act, i + 1], ds_dq = x, p, ds_new
        if hand_off:
            done = x <= 0
            if done.any():
                entry[act[done]] = i + 1
                act, ds_dq = act[~done], ds_dq[~done]
                if act.size == 0:
                    break
    q_out[rows], xy_out[rows] = q, xy
    return entry


def _first_crossing(path, ahead, q_ahead, d):
    """The nearest point behind ``q_ahead`` on the path at distance ``d`` from ``ahead``
    (arrays of rows): ``(q, (P, unit tangent, ds/dq))``, proved the nearest.

    Behind ``q_ahead``, at ``sigma`` of arc, let ``h`` be the distance from ``ahead`` and
    ``c = dh/dsigma``. The rate ``c`` changes by at most ``L = 1/h + kappa`` per metre
    (the chord's direction turns at ``1/h`` at most, the tangent at the path's largest
    curvature ``kappa``), so ``h`` stays below ``h + c x + L x^2 / 2`` for ``x`` of arc
    further back: from a point with ``h < d``, no point before the root ``x`` of that
    bound is ``d`` away. The search steps back by it each time (``h`` halved at most on
    the way, hence ``L`` with ``2 / h``), from ``sigma = d`` (nearer, the chord is
    shorter than the arc), and so skips no point. It stops at a point within the
    solver's tolerance of ``d`` (a touching point, where the chain leaps, is one), or
    where ``h`` rises fast enough: over the next ``c / (2 L)`` of arc the rate stays
    above ``c / 2``, so if ``d - h`` is at most a quarter of ``c`` times that, the
    crossing is there and is the only one, and Newton's method kept inside that bracket
    finds it.

    In more detail: ``|h'| <= 1`` (a unit-speed path), so a step of ``d - h`` is safe too,
    and the step taken is the larger of the two safe ones, at most ``h / 2`` (so that
    ``h`` stays above ``h / 2``: hence ``2 / h`` in ``L``). Every point visited has
    ``h <= d`` up to round-off, so "at the spacing to the tolerance" (``d - h`` at most
    ``tol``) is one-sided and the point is one the chain accepts; "nearest" means no
    nearer point reaches ``d``, so a distance that only touches ``d`` within the
    tolerance is taken there (a fold, where the chain leaps). ``span = c / (2 L)`` is at
    most ``h / 4``, so ``L`` holds over the bracket, where ``h' >= c / 2`` and ``h`` rises
    by at least ``c span / 2``, twice the largest gap accepted.
    """
    s_ahead = path.arc_length(q_ahead)
    tol = 0.1 * _SPACING_TOL_M * (1.0 + np.abs(ahead).sum(axis=-1))
    kappa = path.largest_curvature
    sigma = np.full(q_ahead.shape, float(d))
    lo, hi = np.empty(q_ahead.shape), np.empty(q_ahead.shape)
    todo = np.arange(q_ahead.size)
    for _ in range(10_000):
        if todo.size == 0:
            break
        q = path.q_at(s_ahead[todo] - sigma[todo])
        p, tangent, _ = path._frame(q)
        chord = p - ahead[todo]
        h = norm(chord)
        gap = d - h
        bound = 2.0 / h + kappa
        with np.errstate(divide="ignore", invalid="ignore"):
            rate = -dot(chord, tangent) / h  # dh/dsigma: sigma grows backwards
            span = rate / (2.0 * bound)
            step = (np.sqrt(rate * rate + 2.0 * bound * gap) - rate) / bound
        close = gap <= tol[todo]  # at the spacing, to the tolerance
        found = close | ((rate > 0) & (gap <= 0.25 * rate * span))
        rows = todo[found]
        hi[rows] = q[found]
        behind = sigma[rows] + np.where(close[found], 0.0, span[found])
        lo[rows] = np.where(close[found], q[found], path.q_at(s_ahead[rows] - behind))
        sigma[todo[~found]] += np.minimum(np.maximum(step, gap), 0.5 * h)[~found]
        todo = todo[~found]
    else:  # pragma: no cover - a distance hugging d over a long stretch
        raise RuntimeError("path_chain: no handle position found behind")
    bracketed = lo < hi
    x = lo.copy()
    frame = path._frame(x)
    if bracketed.any():
        k = np.flatnonzero(bracketed)
        x[k], _, inner = _path_newton(
            path, ahead[k], 0.5 * (lo[k] + hi[k]), d, lo[k].copy(), hi[k].copy()
        )
        for whole, part in zip(frame, inner, strict=True):
            whole[k] = part
    return x, frame


def spiral_chord(theta1: float | np.ndarray, delta: np.ndarray, b: float) -> np.ndarray:
    """Distance between the spiral's points at ``theta1`` and ``theta1 + delta``, m.

    ``sqrt(F(theta1, delta) + d^2)`` from the stable form of the chord constraint (with
    ``d = 0``; rounding below zero clipped).

    Parameters
    ----------
    theta1 : float or numpy.ndarray
        Polar angle of the handle ahead, rad.
    delta : numpy.ndarray
        Angle steps behind it, rad.
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad (> 0).

    Returns
    -------
    numpy.ndarray
        The distances, m, broadcast over ``theta1`` and ``delta``.

    Notes
    -----
    Chapter "Deriving the formulas" (``book/03_formulas.md``), section "Many roots, and the
    right one".
    """
    b = check_positive("b", b, "m/rad")
    f = spiral_functions()
    return np.sqrt(np.maximum(f.F(theta1, delta, b, 0.0), 0.0))


def chord_roots(theta1: float, b: float, d: float, delta_max: float) -> np.ndarray:
    """Every angle step ``delta`` in ``(0, delta_max]`` at which the chord equals ``d``.

    Sign changes of the chord constraint ``F(theta1, delta)`` on a grid of step at most
    1e-4 rad, each refined by ``scipy.optimize.brentq``. A double root (the chord just
    touching ``d``) may be missed; this is an independent scan for the chapter and the
    tests, not the solver (:func:`spiral_chain` is).

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad (>= 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad (> 0).
    d : float
        Handle spacing, m (> 0).
    delta_max : float
        Largest angle step searched, rad (> 0).

    Returns
    -------
    numpy.ndarray
        The roots in increasing order, rad; the first is the nearest handle position.

    Notes
    -----
    Chapter "Deriving the formulas" (``book/03_formulas.md``), section "Many roots, and the
    right one".
    """
    theta1 = check_number("theta1", theta1, "rad", low=0.0)
    b = check_positive("b", b, "m/rad")
    d = check_positive("d", d, "m")
    delta_max = check_positive("delta_max", delta_max, "rad")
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
