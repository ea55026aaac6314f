r"""Question 5: the largest head speed with every handle at or below a limit.

Each handle's speed is the head's times a ratio that depends only on where the head is
(the constraints are scale-free in time), so the largest head speed keeping every handle
at or below a limit is the limit over the largest ratio, taken over the whole motion
through the U-turn (:mod:`dragon_lib.uturn`): :func:`max_head_speed` finds it by a dense
scan of the head's position and a local maximisation around the best samples.

The ratios bench by bench: both handles of a rigid bench have the same velocity component
along it, so with :math:`e` the unit vector along bench :math:`i` (front handle :math:`i`,
rear handle :math:`i+1`) and :math:`T` the unit tangents of the path in the direction of
travel,

.. math:: v_{i+1} = v_i \, f_i, \qquad f_i = \frac{T_i \cdot e}{T_{i+1} \cdot e}
          = \frac{\cos\alpha_i}{\cos\beta_i}, \qquad \frac{v_k}{v_0} = \prod_{i<k} f_i

(:func:`dragon_lib.kinematics.path_rates`; :func:`bench_factors`, :func:`bench_angles_deg`,
:func:`factor_products`). A factor is exactly 1 for a bench with both handles on one
circular arc, close to 1 on the spirals, and far from 1 for a bench that straddles a
junction of the path where the curvature jumps (:func:`straddling_benches`,
:func:`junction_factors`): ``A`` (coil-in spiral to arc 1), ``T`` (arc 1 to arc 2, where
the turning direction reverses) and ``B`` (arc 2 to the coil-out spiral).

Explained in chapter "How fast can the head go" (``book/09_head_speed.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ._vec import dot, norm
from .chain import _turning, spiral_chain
from .coiling import Motion
from .contest import (
    HEAD_SPEED_M_S,
    MAX_HANDLE_SPEED_M_S,
    RATIO,
    TURN_RADIUS_M,
    U_TURN_PITCH_M,
)
from .dragon import CONTEST_DRAGON, Dragon
from .paths import UTurnPath
from .uturn import (
    _BLOCK,
    _arc_range,
    _Continuity,
    _path,
    _scan_blocks,
    _state,
    check_reachable,
    tail_exit_arc_m,
    u_turn,
)
from .validation import check_integer, check_number, check_positive, check_with

__all__ = [
    "JUNCTIONS",
    "JUNCTION_NAMES",
    "HeadSpeed",
    "arc_2_diameter_m",
    "at_head_speed",
    "bench_angles_deg",
    "bench_factors",
    "factor_products",
    "fastest_handles",
    "fastest_moment",
    "followers_slower_on_coil_in",
    "head_arc_m",
    "junction_arcs_m",
    "junction_factors",
    "largest_ratio",
    "max_head_speed",
    "ratio_motion",
    "speed_ratios",
    "straddling_benches",
    "u_turn_window",
]

_REFINED = 4  # local maxima of the sampled peak ratio polished
_POLISH_POINTS = 32  # samples per bracket and round of the polish (it shrinks 16-fold a round)
_POLISH_XTOL_M = 1e-10  # the polish stops when every bracket is this narrow, m
_TIE = 1e-9  # handles within this (relative) of the fastest count as equally fast

JUNCTIONS = ("A", "T", "B")
"""The S-curve's junctions in path order: the columns of :func:`junction_arcs_m`,
:func:`straddling_benches` and :func:`junction_factors`."""

JUNCTION_NAMES = {
    "A": "A: coil-in spiral → arc 1",
    "T": "T: arc 1 → arc 2",
    "B": "B: arc 2 → coil-out spiral",
}
"""What each junction joins, as the chapter and its figures name it."""


@dataclass(frozen=True)
class HeadSpeed:
    """The largest constant head speed with every handle at or below a limit (Q5).

    Attributes
    ----------
    speed_m_s : float
        The largest head speed, m/s.
    limit_m_s : float
        The limit on every handle's speed, m/s.
    peak_ratio : float
        The largest handle speed over the head's, over the whole motion.
    handle : int
        The first handle that attains it (0 the head's front handle).
    handles : tuple of int
        Every handle within 1e-9 of the peak ratio then (handles on one arc move equally
        fast).
    head_arc_m : float
        Where the head is then, m of path from the S-curve's start.
    t_s : float
        The moment, at the head speed ``speed_m_s``, s.
    window_m : tuple of float
        The head's arc lengths scanned, m: from ``start_arc_m`` to the first sample after
        the tail's rear handle has left the S-curve.
    scan : tuple of numpy.ndarray
        ``(head_arc_m, largest ratio over the handles, which handle)`` at every sample.
    """

    speed_m_s: float
    limit_m_s: float
    peak_ratio: float
    handle: int
    handles: tuple[int, ...]
    head_arc_m: float
    t_s: float
    window_m: tuple[float, float]
    scan: tuple[np.ndarray, np.ndarray, np.ndarray] = field(repr=False)

    def describe(self, dragon: Dragon = CONTEST_DRAGON) -> str:
        """One sentence for a person."""
        names = dragon.handle_names()
        who = names[self.handles[0]]
        if len(self.handles) > 1:
            who = f"{who} to {names[self.handles[-1]]} (on one arc, equally fast)"
        return (
            f"largest head speed {self.speed_m_s:.9f} m/s: then {who} reach "
            f"{self.limit_m_s:g} m/s, {self.peak_ratio:.9f} times the head's speed, when the "
            f"head is {self.head_arc_m:.6f} m along the path from the S-curve's start"
        )


def max_head_speed(
    limit: float = MAX_HANDLE_SPEED_M_S,
    pitch: float = U_TURN_PITCH_M,
    *,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
    start_arc_m: float = -100.0,
    scan_step_m: float = 0.1,
) -> HeadSpeed:
    """The largest constant head speed for which no handle exceeds ``limit`` (contest Q5).

    Parameters
    ----------
    limit : float
        Largest speed allowed for any handle, m/s (> 0). Contest: 2.
    pitch, ratio, turn_radius, dragon
        The path and the dragon, as in :func:`u_turn`.
    start_arc_m : float
        The motion considered starts with the head this far along the path (m; negative:
        before the S-curve, on the coil-in spiral) and ends when the tail's rear handle
        leaves the S-curve. Default: -100 m, where question 4's table starts.
    scan_step_m : float
        Step of the dense scan of the head's position, m (> 0).

    Returns
    -------
    HeadSpeed
        ``.speed_m_s`` (to about 1e-12 relative), the handle and moment of the peak, and the
        scan.

    Raises
    ------
    ValueError
        For a non-positive limit or step, a start outside the path, or an S-curve too
        tight for the dragon: if a handle leaps along the path between two samples (the
        nearest point behind the handle ahead jumps), no continuous motion exists and no
        head speed is safe.

    Notes
    -----
    The ratio of each handle's speed to the head's is a function of the head's position
    only. It is scanned every ``scan_step_m`` over the window; around the four best local
    maxima of the sampled peak ratio (those within the largest change between two
    neighbouring samples of the best), the ratio of the handle that peaks there is
    maximised over the two neighbouring steps by a bracketed search (:func:`_polish`).
    The tests hold the result against a scan ten times denser. Where every bench on the
    coil-in spiral turns the path by less than a quarter turn
    (:func:`followers_slower_on_coil_in`, true of the contest's path), each sample's chain
    is solved only as far as its first handle on the coil-in spiral: the handles behind
    it are slower.
    """
    limit = check_positive("limit", limit, "m/s")
    scan_step_m = check_positive("scan_step_m", scan_step_m, "m")
    path = _path(pitch, ratio, turn_radius)
    first, _ = _arc_range(path, dragon)
    start_arc_m = check_with(
        "start_arc_m",
        start_arc_m,
        f"{first:.6g} <= start_arc_m < {path.length:.6g} (before the end of the S-curve, finite)",
        lambda s: first <= s < path.length,
        "m",
    )
    check_reachable(path, dragon)
    # The scan until the tail's rear handle has passed the S-curve's end.
    if followers_slower_on_coil_in(path, dragon):
        s, best, which = _peak_scan(path, dragon, start_arc_m, scan_step_m)
    else:  # every handle at every sample
        arcs, best, which = [], [], []
        for s, _, _, rates in _scan_blocks(path, dragon, start_arc_m, scan_step_m, _BLOCK):
            ratios = np.abs(rates)
            k = np.argmax(ratios, axis=1)
            arcs.append(s)
            which.append(k)
            best.append(ratios[np.arange(s.size), k])
        s, best, which = np.concatenate(arcs), np.concatenate(best), np.concatenate(which)
    # Around the best local maxima of the sampled peak ratio: a bracketed search on the
    # ratio of the handle that peaks there, over the two neighbouring steps.
    interior = np.r_[True, best[1:] >= best[:-1]] & np.r_[best[:-1] >= best[1:], True]
    candidates = np.flatnonzero(interior)
    candidates = candidates[np.argsort(best[candidates])[::-1][:_REFINED]]
    # A local maximum sampled further below the best sample than the largest change
    # between two neighbouring samples is not polished: within its two steps it would have
    # to rise faster than the scan ever saw (a sampled judgement, as the polish is).
    jump = float(np.abs(np.diff(best)).max(initial=0.0))
    candidates = candidates[best[candidates] >= best[candidates[0]] - jump]
    values, wheres = _polish(path, dragon, s, best, which, candidates)
    top = int(np.argmax(values))
    peak = (float(values[top]), int(which[candidates[top]]), float(wheres[top]))
    value, handle, where = peak
    _, _, rates = _state(path, np.array([where]), dragon, 1.0)
    ties = np.flatnonzero(np.abs(rates[0]) >= value - 1e-9)
    speed = limit / value
    return HeadSpeed(
        speed_m_s=speed,
        limit_m_s=limit,
        peak_ratio=value,
        handle=int(ties[0]),
        handles=tuple(int(h) for h in ties),
        head_arc_m=where,
        t_s=where / speed,
        window_m=(float(start_arc_m), float(s[-1])),
        scan=(s, best, which),
    )


def followers_slower_on_coil_in(path: UTurnPath, dragon: Dragon = CONTEST_DRAGON) -> bool:
    r"""Whether every bench with both handles on the coil-in spiral turns the path's tangent
    by less than a quarter turn: then its rear handle is strictly slower than its front one,
    at every moment, and on the coil-in spiral no handle is faster than the first one there.

    The lemma: along a bench's arc, from its front (inner) handle :math:`P_1` to its rear
    :math:`P_2`, let :math:`\varphi(s)` be the tangent's angle. The spiral's curvature
    :math:`\kappa = (\theta^2 + 2)/(b(\theta^2 + 1)^{3/2})` decreases outwards, so
    :math:`\varphi` is concave and lies above the line :math:`\ell` through its ends. The
    chord's angle :math:`\chi` solves :math:`\int \sin(\varphi - \chi)\,ds = 0`; for the line
    the root is the middle :math:`m = (\varphi(0) + \varphi(L))/2` (by symmetry), and with
    :math:`\varphi \ge \ell` and a total turning :math:`\tau < \pi/2` (where the sine
    increases and the integral decreases in :math:`\chi`), :math:`\chi > m`. So the chord
    makes a larger angle with the front tangent than with the rear one,
    :math:`\alpha_1 = \chi - \varphi(0) > \varphi(L) - \chi = \alpha_2`, and the bench's
    factor (:func:`bench_factors`) is :math:`\cos\alpha_1/\cos\alpha_2 < 1`.

    A bench turns the tangent most at the spiral's innermost point, its front handle at
    ``A`` (the angle step and the change of the tangent's angle
    :math:`\theta + \arctan\theta` both shrink outwards), so each spacing is checked there.
    """
    b, theta_a = path.spiral.b, path.theta_a
    for d in np.unique(dragon.spacings_m):
        theta, _ = spiral_chain(np.array([theta_a]), b, np.array([d]))
        behind = np.array([theta_a - theta[0, 1]])  # the rear handle's q, the front at A
        if not _turning(path, behind, np.zeros(1))[0] < 0.5 * math.pi:
            return False
    return True


_PEAK_BLOCK = 128  # moments solved together in the scan of the peak ratio


def _peak_scan(path: UTurnPath, dragon: Dragon, start_arc_m: float, step_m: float):
    """``(s, best ratio, which handle)`` at the head arc lengths ``start_arc_m + k step_m``
    up to the first at which the tail's rear handle has left the S-curve, each moment's
    chain solved only as far as its first handle on the coil-in spiral.

    Valid where :func:`followers_slower_on_coil_in`: every handle behind that one is
    slower than it, so the fastest handle is among those solved. The first handle on the
    coil-in spiral is at most the first ``j`` with ``d_0 + ... + d_{j-1} >= s`` (an arc
    is never shorter than its chord); with the head itself on the coil-in spiral
    (``s <= 0``) the head is the fastest, at ratio 1. Each sample's last handle is checked
    to lie on the coil-in spiral, and every handle solved is watched for leaps (as the
    full scan does). Until the head is a dragon's length past ``A`` no chain reaches the
    tail, which is then still on the coil-in spiral; from there on the chains are whole,
    and the scan stops after the first sample with the tail past ``B``.
    """
    spacings = dragon.spacings_m
    nb, end_q = spacings.size, 2 * path.turn_angle
    reach = np.concatenate([[0.0], np.cumsum(spacings)])
    k = max(0, math.floor(-start_arc_m / step_m) - 1)  # samples before k: head at s <= 0
    while start_arc_m + k * step_m <= 0:
        k += 1
    arcs = [start_arc_m + step_m * np.arange(k)]
    best, which = [np.ones(k)], [np.zeros(k, dtype=int)]
    continuity = _Continuity(path, step_m)
    while True:
        s = start_arc_m + step_m * np.arange(k, k + _PEAK_BLOCK)
        first_in = np.searchsorted(reach, s, side="left")  # bound on the first coil-in handle
        last = np.minimum(first_in, nb)  # the last handle solved (the tail: all of them)
        q, _, rates = _state(path, s, dragon.prefix(int(last.max())), 1.0)
        rows = np.arange(s.size)
        if np.any((q[rows, last] > 0) & (first_in <= nb)):  # pragma: no cover - see above
            raise RuntimeError("max_head_speed: a prefix chain ends before the coil-in spiral")
        out = np.flatnonzero((first_in > nb) & (q[rows, last] >= end_q))  # the tail past B
        n = int(out[0]) + 1 if out.size else s.size
        ratios = np.abs(rates[:n])
        continuity.check(s[:n], q[:n], ratios)
        peak = np.argmax(ratios, axis=1)
        arcs.append(s[:n])
        which.append(peak)
        best.append(ratios[rows[:n], peak])
        if out.size:
            return np.concatenate(arcs), np.concatenate(best), np.concatenate(which)
        k += _PEAK_BLOCK


def _polish(path, dragon, s, best, which, candidates):
    """The largest ratio of the peaking handle near each candidate sample, and where.

    Candidate ``k`` is the sample ``s[k]`` where handle ``which[k]`` peaks at ``best[k]``;
    its bracket is the two neighbouring steps. Each round samples every bracket at
    ``_POLISH_POINTS + 1`` points, in one evaluation of the chain for all candidates
    (handle ``h`` depends on handles ``0..h`` only, so the shortest chain holding the
    highest of them serves all), and narrows each bracket to the two steps around its best
    sample, until every bracket is ``_POLISH_XTOL_M`` wide. A bracketed search, not a
    proof that no higher peak hides between the scan's samples: the tests hold the
    result against a scan ten times denser.
    """
    handles = which[candidates]
    lo = s[np.maximum(candidates - 1, 0)].astype(float)
    hi = s[np.minimum(candidates + 1, s.size - 1)].astype(float)
    values, wheres = best[candidates].astype(float), s[candidates].astype(float)
    prefix = dragon.prefix(int(handles.max()))  # handles 0..max
    fractions = np.linspace(0.0, 1.0, _POLISH_POINTS + 1)
    rows = np.arange(candidates.size)
    while np.any(hi - lo > _POLISH_XTOL_M):
        x = lo[:, None] + (hi - lo)[:, None] * fractions  # (candidates, points)
        _, _, rates = _state(path, x.ravel(), prefix, 1.0)
        ratio = np.abs(rates.reshape(*x.shape, -1)[rows, :, handles])
        j = np.argmax(ratio, axis=1)
        better = ratio[rows, j] > values
        values = np.where(better, ratio[rows, j], values)
        wheres = np.where(better, x[rows, j], wheres)
        lo = x[rows, np.maximum(j - 1, 0)]
        hi = x[rows, np.minimum(j + 1, _POLISH_POINTS)]
    return values, wheres


# --- the ratios along the body: what the chapter's figures draw ------------------------------


def junction_arcs_m(path: UTurnPath) -> np.ndarray:
    """Arc lengths of the junctions ``A``, ``T``, ``B`` (:data:`JUNCTIONS`), m.

    Parameters
    ----------
    path : UTurnPath
        The U-turn's path.

    Returns
    -------
    numpy.ndarray, shape (3,)
        ``(0, l1, l1 + l2)``: m of path from the S-curve's start ``A``, with ``l1`` and
        ``l2`` the lengths of arc 1 and arc 2.
    """
    l1, l2 = path.arc_lengths
    return np.array([0.0, l1, l1 + l2])


def head_arc_m(motion: Motion) -> np.ndarray:
    """The head's arc length at each moment, m from the S-curve's start (shape (n,)).

    ``motion`` is a U-turn result (:func:`dragon_lib.u_turn`): at head speed ``v`` it is
    ``v * t``, negative while the head is still on the coil-in spiral.
    """
    return motion.path.arc_length(motion.theta[:, 0])


def speed_ratios(motion: Motion) -> np.ndarray:
    """Every handle's speed over the head's at every moment, ``rho_k`` (eq-q5-ratio).

    Returns
    -------
    numpy.ndarray, shape (n, n_handles)
        Dimensionless; column 0 (the head) is 1. It depends on the head's position only,
        not on its speed (chapter "How fast can the head go").
    """
    return motion.speed / motion.speed[:, :1]


def ratio_motion(motion: Motion) -> Motion:
    """``motion`` with every speed divided by the head's at the same moment.

    Positions and times are unchanged; ``speed`` becomes :func:`speed_ratios` and
    ``ds_dt`` the signed path speeds over the head's, so that a figure drawing speeds
    draws the ratios ``rho_k`` (dimensionless) instead.
    """
    return replace(motion, speed=speed_ratios(motion), ds_dt=motion.ds_dt / motion.ds_dt[:, :1])


def at_head_speed(motion: Motion, head_speed: float) -> Motion:
    """The same positions with the head moving at ``head_speed`` instead (exact).

    Positions depend on the head's place only and every speed is proportional to the
    head's, so a U-turn motion at another constant head speed is the same positions at
    the times ``t / f`` with every speed times ``f = head_speed / v0`` (``v0`` the head's
    speed in ``motion``): no new computation.

    Parameters
    ----------
    motion : Motion
        A U-turn result (:func:`dragon_lib.u_turn`).
    head_speed : float
        The new head speed, m/s (> 0).

    Returns
    -------
    Motion
        What :func:`dragon_lib.u_turn` returns for the moments ``motion.t / f`` at
        ``head_speed``, to rounding.
    """
    head_speed = check_positive("head_speed", head_speed, "m/s")
    f = head_speed / float(motion.speed[0, 0])
    return replace(motion, t=motion.t / f, speed=motion.speed * f, ds_dt=motion.ds_dt * f)


def bench_factors(motion: Motion) -> np.ndarray:
    """The speed factor of every bench, ``v_rear / v_front``, at every moment.

    Parameters
    ----------
    motion : Motion
        A U-turn result (:func:`dragon_lib.u_turn`).

    Returns
    -------
    numpy.ndarray, shape (n, n_benches)
        ``f_i = (T_front . e) / (T_rear . e)`` for each bench (dimensionless): the ratio
        of the signed path speeds of its rear and front handles. Their running product
        along the body (:func:`factor_products`) is each handle's speed over the head's.
    """
    return motion.ds_dt[:, 1:] / motion.ds_dt[:, :-1]


def factor_products(motion: Motion) -> np.ndarray:
    """The running product of the bench factors along the body, 1 at the head.

    Returns
    -------
    numpy.ndarray, shape (n, n_handles)
        ``prod_{i<k} f_i`` (dimensionless): handle ``k``'s speed over the head's, built
        bench by bench from :func:`bench_factors` (equal to :func:`speed_ratios` to
        rounding while the chain moves forwards).
    """
    factors = bench_factors(motion)
    return np.concatenate([np.ones((factors.shape[0], 1)), np.cumprod(factors, axis=1)], axis=1)


def bench_angles_deg(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Angles between each bench and the path's tangent at its front and rear handles.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray), each of shape (n, n_benches)
        Front and rear angles ``alpha_i``, ``beta_i``, degrees, in [0, 90) while the chain
        moves forwards: the factor of :func:`bench_factors` is
        ``cos(alpha_i) / cos(beta_i)``.
    """
    e = motion.xy[:, :-1] - motion.xy[:, 1:]
    e /= norm(e)[..., None]
    tangent = motion.path.tangent(motion.theta)
    front = dot(tangent[:, :-1], e)
    rear = dot(tangent[:, 1:], e)
    return np.degrees(np.arccos(np.clip(front, -1, 1))), np.degrees(np.arccos(np.clip(rear, -1, 1)))


def straddling_benches(motion: Motion) -> np.ndarray:
    """Which bench straddles each junction, at every moment.

    Returns
    -------
    numpy.ndarray of int, shape (n, 3)
        For ``A``, ``T``, ``B`` (columns, :data:`JUNCTIONS`): the bench whose front handle
        is past the junction and whose rear handle is not yet (0 the head bench), or -1
        if none.
    """
    s = motion.path.arc_length(motion.theta)
    joins = junction_arcs_m(motion.path)
    across = (s[:, :-1, None] > joins) & (s[:, 1:, None] <= joins)  # (n, benches, 3)
    return np.where(across.any(axis=1), across.argmax(axis=1), -1)


def junction_factors(motion: Motion) -> np.ndarray:
    """The factor of the bench straddling each junction, at every moment.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        For ``A``, ``T``, ``B`` (columns): :func:`bench_factors` of the bench
        :func:`straddling_benches` names (dimensionless), NaN while no bench straddles
        that junction.
    """
    factors = bench_factors(motion)
    across = straddling_benches(motion)
    rows = np.arange(factors.shape[0])[:, None]
    return np.where(across >= 0, factors[rows, np.maximum(across, 0)], np.nan)


def fastest_handles(motion: Motion, index: int) -> np.ndarray:
    """The handles moving fastest at moment ``index`` (within 1e-9 relative of the top).

    Handles on one circular arc move equally fast, so several can share the top speed.

    Returns
    -------
    numpy.ndarray of int
        Their indices, ascending (0 the head's front handle).
    """
    index = check_integer("index", index, low=-len(motion.t), high=len(motion.t) - 1)
    speed = motion.speed[index]
    return np.flatnonzero(speed >= speed.max() * (1 - _TIE))


def fastest_moment(motion: Motion) -> int:
    """The moment (index into ``motion.t``) at which the fastest handle is fastest.

    The first such moment: where the largest speed over the handles, sampled at the
    moments of ``motion``, is largest.
    """
    return int(np.argmax(motion.speed.max(axis=1)))


def largest_ratio(
    arc_m: np.ndarray,
    pitch: float = U_TURN_PITCH_M,
    *,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
) -> np.ndarray:
    """The largest handle speed over the head's with the head at each of ``arc_m``.

    Parameters
    ----------
    arc_m : array_like, shape (n,)
        The head's positions, m of path from the S-curve's start.
    pitch, ratio, turn_radius, dragon
        The path and the dragon, as in :func:`dragon_lib.u_turn`.

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``max_k rho_k(s)`` (dimensionless): the quantity whose maximum over the motion
        :func:`max_head_speed` finds, here on a grid of the caller's choosing (e.g. a
        fine one round the peak, to check the scan).
    """
    arc_m = np.asarray(arc_m, dtype=float)  # the head at 1 m/s: t = s
    motion = u_turn(arc_m, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon)
    return motion.speed.max(axis=1)


def arc_2_diameter_m(
    ratios: np.ndarray, pitch: float = U_TURN_PITCH_M, *, turn_radius: float = TURN_RADIUS_M
) -> np.ndarray:
    """The diameter of the S-curve's second arc for each ratio ``k = r1 / r2``, m.

    Parameters
    ----------
    ratios : array_like, shape (n,)
        The ratios of the radii (each > 0).
    pitch, turn_radius : float
        The spiral's pitch and the radius where the S-curve starts, m (contest: 1.7, 4.5).

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``2 r2`` (m), compared in the chapter with the head bench's handle spacing: the
        largest head speed collapses as they meet.
    """
    ratios = np.atleast_1d(np.asarray(ratios, dtype=float))
    return np.array([2 * UTurnPath(pitch, turn_radius, float(k)).radii[1] for k in ratios])


def u_turn_window(
    head_speed: float = HEAD_SPEED_M_S,
    *,
    step_m: float = 0.25,
    start_arc_m: float = -100.0,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
) -> Motion:
    """The U-turn with the head every ``step_m`` of its path, through the whole motion.

    Parameters
    ----------
    head_speed : float
        The head's constant speed, m/s (> 0).
    step_m : float
        The head's path between two moments, m (> 0).
    start_arc_m : float
        The first moment's head position, m from the S-curve's start (default: -100 m,
        where question 4's table starts).
    pitch, ratio, turn_radius, dragon
        The path and the dragon, as in :func:`dragon_lib.u_turn`.

    Returns
    -------
    Motion
        :func:`dragon_lib.u_turn` at the head positions ``start_arc_m, + step_m, ...`` up
        to one step past the moment the tail's rear handle leaves the S-curve
        (:func:`dragon_lib.uturn.tail_exit_arc_m`).
    """
    head_speed = check_positive("head_speed", head_speed, "m/s")
    step_m = check_positive("step_m", step_m, "m")
    start_arc_m = check_number("start_arc_m", start_arc_m, "m")
    path = _path(pitch, ratio, turn_radius)
    end = tail_exit_arc_m(path, dragon) + step_m
    s = np.arange(start_arc_m, end, step_m)
    return u_turn(
        s / head_speed,
        pitch,
        ratio=ratio,
        turn_radius=turn_radius,
        head_speed=head_speed,
        dragon=dragon,
    )
