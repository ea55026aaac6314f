r"""Questions 4 and 5: the U-turn along an S-curve, and the largest head speed.

The path (:class:`dragon_lib.paths.UTurnPath`): the coil-in spiral of pitch 1.7 m, an arc
of radius :math:`r_1`, an arc of radius :math:`r_2 = r_1/k` turning the other way, and the
coil-out spiral (the coil-in one turned half a turn about the centre), tangent at every
junction. The head moves along it at a constant speed, :math:`t = 0` when it reaches the
start of the S-curve; every other handle follows from the chain constraint on the path
(:func:`dragon_lib.chain.path_chain`) and every speed from the rigid-bench constraint
(:func:`dragon_lib.kinematics.path_rates`).

Each handle's speed is the head's times a ratio that depends only on where the head is
(the constraints are scale-free in time), so the largest head speed keeping every handle
at or below a limit is the limit over the largest ratio, taken over the whole motion:
:func:`max_head_speed` finds it by a dense scan of the head's position and a local
maximisation around the best samples.

Explained in chapters "The U-turn" (``book/08_u_turn.md``) and "How fast can the head go"
(``book/09_head_speed.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .chain import path_chain
from .coiling import Motion
from .contest import HEAD_SPEED_M_S, RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from .dragon import CONTEST_DRAGON, Dragon
from .kinematics import path_rates
from .paths import UTurnPath
from .validation import MAX_TURNS, check_positive

__all__ = [
    "UTurnClearance",
    "chain_leaps",
    "tail_exit_arc_m",
    "u_turn",
    "u_turn_clearance",
]

_BLOCK = 2048  # moments per block of the head-speed scan
_SAFETY = 1.25  # margin on a rate bound taken at the samples


def _path(pitch, ratio, turn_radius) -> UTurnPath:
    return UTurnPath(
        check_positive("pitch", pitch, "m"),
        check_positive("turn_radius", turn_radius, "m"),
        check_positive("ratio", ratio, ""),
    )


def _arc_range(path: UTurnPath, dragon: Dragon) -> tuple[float, float]:
    """The head arc lengths allowed: the tail on the coil-in spiral, and the head on the
    coil-out one, within MAX_TURNS turns (where angles still carry 1e-9 m precision)."""
    spiral = path.spiral
    far = float(spiral.arc_length(2 * math.pi * MAX_TURNS))
    sigma_a = float(spiral.arc_length(path.theta_a))
    return sigma_a - far + 1.6 * float(dragon.spacings_m.sum()), path.length + far - sigma_a


def _state(path: UTurnPath, s_head: np.ndarray, dragon: Dragon, head_speed: float):
    q_head = path.q_at(np.asarray(s_head, dtype=float))
    q, xy = path_chain(q_head, path, dragon.spacings_m)
    rates = path_rates(path.tangent(q), xy, head_speed)
    return q, xy, rates


def _touch_offset(path: UTurnPath, d: float) -> float:
    """How far past the junction T, along arc 2, the circle of radius ``d`` about the head
    first touches arc 2 while the head coils out (radians about C2; > 0: on arc 2, so the
    handle behind leaps; ``-inf`` if it never touches, when ``2 r2 >= d``).

    Arc 2 is the circle of radius :math:`r_2` about :math:`C_2`. The circle of radius
    :math:`d` about the head :math:`H` touches it from outside in when
    :math:`|H - C_2| + r_2 = d`, at the point opposite :math:`H`. At :math:`B`,
    :math:`|B - C_2| = r_2`, and the distance grows as the head coils out.
    """
    r2 = path.radii[1]
    if 2 * r2 >= d:
        return -math.inf
    pts, q_b = path.points, 2 * path.turn_angle
    turns = 1  # the coil-out spiral leaves arc 2's circle by a pitch a turn: look far enough
    while True:
        q = q_b + np.linspace(0.0, 2 * math.pi * turns, 2000 * turns + 1)
        gap = np.linalg.norm(path.position(q) - pts["C2"], axis=1) + r2 - d
        if (gap >= 0).any() or turns >= MAX_TURNS:
            break
        turns *= 2
    k = int(np.flatnonzero(gap >= 0)[0])

    def g(x: float) -> float:
        return float(np.linalg.norm(path.position(np.array(x)) - pts["C2"])) + r2 - d

    q_h = brentq(g, q[k - 1], q[k], xtol=1e-14)
    y = pts["C2"] - (path.position(np.array(q_h)) - pts["C2"])  # the point opposite H
    u, v = pts["T"] - pts["C2"], y - pts["C2"]
    return float(math.atan2(u[0] * v[1] - u[1] * v[0], u @ v))  # arc 2 turns anticlockwise


def chain_leaps(path: UTurnPath, dragon: Dragon = CONTEST_DRAGON) -> bool:
    """Whether some handle must leap on this S-curve (no continuous motion exists).

    The exact condition for arc 2 (chapter "The U-turn"): a handle leaps when the circle
    of one spacing :math:`d` about the handle ahead, moving on along the coil-out spiral,
    first touches arc 2 past the junction T: a new, nearer point one spacing behind
    appears there at once. Possible only when :math:`2 r_2 < d`; checked for every
    distinct spacing of ``dragon``.
    """
    return any(_touch_offset(path, float(d)) > 0 for d in np.unique(dragon.spacings_m))


def _check_reachable(path: UTurnPath, dragon: Dragon) -> None:
    if chain_leaps(path, dragon):
        r1, r2 = path.radii
        raise ValueError(
            f"turn_radius = {path.turn_radius_m!r} m and ratio = {path.ratio!r} are invalid "
            f"for this dragon: the chain cannot follow the S-curve continuously (arc 2, "
            f"radius {r2:.4g} m, is too tight for a bench of handle spacing "
            f"{dragon.spacings_m.max():.4g} m: a handle would leap); valid: a larger "
            "turn_radius or a ratio closer to 1"
        )


class _Continuity:
    """Watches a scan of the head's position for a handle that leaps along the path.

    Each handle sits at the nearest point one spacing behind the handle ahead. When the
    S-curve is too tight for a bench (arc 2 narrower than the head bench, say), a nearer
    point appears and the handle behind leaps to it: no continuous motion follows the
    head. Between two samples ``h`` apart a handle moving continuously advances by about
    its speed ratio times ``h``; three times that (plus 1e-9 m) counts as a leap.
    """

    def __init__(self, path: UTurnPath, step_m: float):
        self.path, self.step, self.last = path, step_m, None

    def check(self, s_head: np.ndarray, q: np.ndarray, ratios: np.ndarray) -> None:
        arc = self.path.arc_length(q)
        if self.last is not None:
            s_head = np.r_[self.last[0], s_head]
            arc, ratios = np.vstack([self.last[1], arc]), np.vstack([self.last[2], ratios])
        self.last = (s_head[-1], arc[-1], ratios[-1])
        move = np.diff(arc, axis=0)
        allowed = 3 * self.step * np.maximum(ratios[1:], ratios[:-1]) + 1e-9
        bad = np.argwhere((np.abs(move) > allowed) | (move < -1e-9))
        if bad.size:
            k, h = (int(v) for v in bad[0])
            r1, r2 = self.path.radii
            raise ValueError(
                f"turn_radius = {self.path.turn_radius_m!r} m and ratio = {self.path.ratio!r} "
                f"are invalid for this dragon: the chain cannot follow the S-curve "
                f"continuously. Handle {h} leaps {move[k, h]:.3g} m along the path while the "
                f"head moves {self.step:g} m (head at {s_head[k]:.6g} m). The arcs "
                f"(radii {r1:.4g} m, {r2:.4g} m) are too tight for the benches; valid: a "
                "larger turn_radius or a ratio closer to 1"
            )


def _scan_blocks(path: UTurnPath, dragon: Dragon, start_arc_m: float, step_m: float, block: int):
    """The motion at head arc lengths ``start_arc_m, + step_m, ...``, in blocks of ``block``
    moments, until the first sample at which the tail's rear handle has left the S-curve.

    Yields ``(s, q, xy, rates)`` per block (the last one cut after that sample); rates are
    per unit head speed. Every block is watched for leaping handles (:class:`_Continuity`).
    """
    end_q = 2 * path.turn_angle
    continuity = _Continuity(path, step_m)
    lo = float(start_arc_m)
    while True:
        s = lo + step_m * np.arange(block)
        q, xy, rates = _state(path, s, dragon, 1.0)
        continuity.check(s, q, np.abs(rates))
        out = np.flatnonzero(q[:, -1] >= end_q)
        if out.size:
            n = int(out[0]) + 1
            yield s[:n], q[:n], xy[:n], rates[:n]
            return
        yield s, q, xy, rates
        lo = s[-1] + step_m


def u_turn(
    times: np.ndarray | float,
    pitch: float = U_TURN_PITCH_M,
    *,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    head_speed: float = HEAD_SPEED_M_S,
    dragon: Dragon = CONTEST_DRAGON,
) -> Motion:
    """Positions and speeds of all handles through the U-turn (contest Q4).

    Parameters
    ----------
    times : array_like, shape (n,) or scalar
        Moments, s; ``t = 0`` when the head reaches the start of the S-curve (negative:
        still coiling in).
    pitch : float
        Pitch of the coil-in and coil-out spirals, m (> 0). Contest: 1.7.
    ratio : float
        Radius of the first arc over the second's (> 0). Contest: 2.
    turn_radius : float
        Radius at which the S-curve starts and ends, m (> 0). Contest: 4.5.
    head_speed : float
        The head's constant speed along the path, m/s (> 0). Contest: 1.
    dragon : Dragon
        The dragon (default: the contest's).

    Returns
    -------
    Motion
        As :func:`dragon_lib.coil_in` returns: ``.t``, ``.xy`` (n, n_handles, 2) in m,
        ``.speed`` (n, n_handles) in m/s, ``.ds_dt`` (signed, positive in the direction of
        travel), ``.velocity``; ``.theta`` holds the path parameters and ``.path`` the
        :class:`~dragon_lib.paths.UTurnPath` (``.radii``, ``.length``, ``.points``).

    Raises
    ------
    ValueError
        For a non-positive or non-finite pitch, ratio, radius or head speed, a NaN or
        infinite time, or a time so early that the head is past the coil-in spiral's
        centre or the tail beyond turn ``MAX_TURNS``.

    Notes
    -----
    Each moment is solved on its own: every handle at the nearest point one spacing
    behind the handle ahead. If the S-curve is too tight for the benches (for the
    contest's dragon: an entry radius below about 4.270 m, or a ratio above about 2.160),
    that nearest point jumps at some moments and the motion is not continuous;
    :func:`max_head_speed` and :func:`u_turn_clearance` detect this and raise.

    Examples
    --------
    >>> import dragon_lib
    >>> m = dragon_lib.u_turn([-100, 0, 100])
    >>> m.xy.shape, [round(r, 6) for r in m.path.radii]
    ((3, 224, 2), [3.005418, 1.502709])
    """
    path = _path(pitch, ratio, turn_radius)
    head_speed = check_positive("head_speed", head_speed, "m/s")
    t = np.atleast_1d(np.asarray(times, dtype=float))
    if t.ndim != 1:
        raise ValueError(f"times has shape {t.shape}; valid: a scalar or a 1-d array")
    first, last = _arc_range(path, dragon)
    bad = ~np.isfinite(t) | (head_speed * t < first) | (head_speed * t > last)
    if bad.any():
        raise ValueError(
            f"times = {float(t[bad][0])!r} s is invalid; valid range: "
            f"{first / head_speed:.6g} s <= t <= {last / head_speed:.6g} s (finite): beyond, "
            f"the dragon would reach past turn {MAX_TURNS} of a spiral"
        )
    q, xy, rates = _state(path, head_speed * t, dragon, head_speed)
    return Motion(t=t, xy=xy, speed=np.abs(rates), ds_dt=rates, theta=q, spiral=path, dragon=dragon)


def tail_exit_arc_m(path: UTurnPath, dragon: Dragon = CONTEST_DRAGON) -> float:
    """The head's arc length (m, 0 at the S-curve's start) when the tail's rear handle
    leaves the S-curve (reaches its end ``B``)."""
    end_q = 2 * path.turn_angle

    def behind(s: float) -> float:
        q, _ = path_chain(path.q_at(np.array([s])), path, dragon.spacings_m)
        return float(q[0, -1]) - end_q

    lo = path.length + float(dragon.spacings_m.sum())  # an arc is never shorter than its chord
    hi = path.length + 1.6 * float(dragon.spacings_m.sum())  # arcs are at most 1.6 chords
    return float(brentq(behind, lo, hi, xtol=1e-12, rtol=4 * np.finfo(float).eps))


@dataclass(frozen=True)
class UTurnClearance:
    """The smallest separation of any two non-adjacent benches over the U-turn motion.

    Attributes
    ----------
    value_m : float
        Smallest sampled separating-axis value, m (capped at the broad phase's 0.5 m); the
        closest approach between samples can be a little smaller, never below
        ``lower_bound_m``.
    head_arc_m : float
        Where the head is then, m from the S-curve's start.
    benches : tuple of int
        The pair.
    lower_bound_m : float
        A lower bound of every pair's clearance at every moment in between the samples,
        m: the samples' values less the largest change a step allows (twice the fastest
        bench corner's speed, per metre of the head's path, with a 25 % margin).
    window_m : tuple of float
        The head's arc lengths scanned, m.
    """

    value_m: float
    head_arc_m: float
    benches: tuple[int, int]
    lower_bound_m: float
    window_m: tuple[float, float]

    @property
    def clear(self) -> bool:
        """True if the certified lower bound is positive: no two benches ever touch."""
        return self.lower_bound_m > 0


def u_turn_clearance(
    pitch: float = U_TURN_PITCH_M,
    *,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    dragon: Dragon = CONTEST_DRAGON,
    start_arc_m: float = -100.0,
    scan_step_m: float = 0.05,
) -> UTurnClearance:
    """Check that no two benches overlap at any moment of the U-turn (question 4).

    The head's position is scanned every ``scan_step_m`` from ``start_arc_m`` until the
    tail has left the S-curve; at each sample every pair of non-adjacent benches within
    0.5 m is measured (:func:`dragon_lib.collision.min_separation`). Between two samples a
    pair's clearance changes by at most the step times twice the fastest corner speed, so
    ``lower_bound_m > 0`` certifies that the benches stay apart throughout (up to that
    speed bound, taken at the samples with a 25 % margin). ``value_m`` is the smallest
    sampled separation; the true closest approach lies between the two.

    Raises
    ------
    ValueError
        For an S-curve too tight for the dragon (a handle leaps along the path between
        two samples: no continuous motion exists), or a non-positive step.
    """
    from .collision import bench_boxes, min_separation

    scan_step_m = check_positive("scan_step_m", scan_step_m, "m")
    path = _path(pitch, ratio, turn_radius)
    _check_reachable(path, dragon)
    rho = np.hypot(0.5 * dragon.spacings_m + dragon.hole_offset_m, 0.5 * dragon.width_m)
    found = (math.inf, math.nan, (-1, -1))
    lower = math.inf
    previous = None
    for s, q, xy, rates in _scan_blocks(path, dragon, start_arc_m, scan_step_m, _BLOCK // 4):
        g, i, j = min_separation(bench_boxes(xy, dragon), 0.5)
        v = rates[..., None] * path.tangent(q)
        centre = 0.5 * np.linalg.norm(v[:, :-1] + v[:, 1:], axis=-1)
        turn = np.linalg.norm(v[:, :-1] - v[:, 1:], axis=-1) / dragon.spacings_m
        fastest = (centre + rho * turn).max(axis=1)
        k = int(np.argmin(g))
        if g[k] < found[0]:
            found = (float(g[k]), float(s[k]), (int(i[k]), int(j[k])))
        if previous is not None:  # the step joining this block to the last
            g, fastest = np.r_[previous[0], g], np.r_[previous[1], fastest]
        if g.size > 1:
            rate = 2 * _SAFETY * np.maximum(fastest[1:], fastest[:-1])
            lower = min(lower, float(np.min(0.5 * (g[1:] + g[:-1] - rate * scan_step_m))))
        previous = (g[-1], fastest[-1])
    return UTurnClearance(found[0], found[1], found[2], lower, (float(start_arc_m), float(s[-1])))
