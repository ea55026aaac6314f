r"""Question 4: the U-turn along an S-curve, every handle through it, where the chain leaps.

The path (:class:`dragon_lib.paths.UTurnPath`): the coil-in spiral of pitch 1.7 m, an arc
of radius :math:`r_1`, an arc of radius :math:`r_2 = r_1/k` turning the other way, and the
coil-out spiral (the coil-in one turned half a turn about the centre), tangent at every
junction. The head moves along it at a constant speed, :math:`t = 0` when it reaches the
start of the S-curve; every other handle follows from the chain constraint on the path
(:func:`dragon_lib.chain.path_chain`) and every speed from the rigid-bench constraint
(:func:`dragon_lib.kinematics.path_rates`).

The scans of the whole motion that question 5 (:mod:`dragon_lib.head_speed`) and the
clearance check share are here too: blocks of head positions, watched for leaps.

Entering the S-curve deeper than the contest's 4.5 m (a smaller entry radius :math:`R`)
shortens it but tightens the arcs. :func:`sampled_separation`, :func:`head_peak_ratios`
and :func:`handle_track` measure what that costs; :func:`chain_breaks` (exact),
:func:`chain_jump` (on a grid) and :func:`chain_break_radius` (the root :math:`R^*`) say
where the chain stops having a continuous motion at all.

Explained in chapter "The U-turn" (``book/08_u_turn.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from .chain import leap_angle, path_chain, path_chain_frame
from .coiling import Motion
from .collision import bench_boxes, min_separation
from .contest import HEAD_SPEED_M_S, RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from .dragon import CONTEST_DRAGON, Dragon
from .kinematics import path_rates
from .paths import UTurnPath
from .pitch import bench_reach, monotone_benches
from .validation import MAX_TURNS, check_integer, check_number, check_pitch, check_positive, invalid

__all__ = [
    "HEAD_BENCH",
    "ChainJump",
    "SampledSeparation",
    "UTurnClearance",
    "chain_break_radius",
    "chain_breaks",
    "chain_jump",
    "chain_leaps",
    "coil_in_leap_radius",
    "check_reachable",
    "handle_track",
    "head_peak_ratios",
    "sampled_separation",
    "tail_exit_arc_m",
    "u_turn",
    "u_turn_clearance",
]

_BLOCK = 2048  # moments per block of the head-speed scan
_BOX_DEPTH = 8  # a bench's box that cannot be proved is split in four, at most this often


def _path(pitch, ratio, turn_radius) -> UTurnPath:
    return UTurnPath(
        check_pitch(pitch),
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
    q, xy, tangent = path_chain_frame(q_head, path, dragon.spacings_m)
    return q, xy, path_rates(tangent, xy, head_speed)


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
    """Whether some handle must leap on this path (no continuous motion exists).

    Two exact conditions, checked for every distinct spacing :math:`d` of ``dragon``:

    * arc 2 (chapter "The U-turn"): a handle leaps when the circle of one spacing about the
      handle ahead, moving on along the coil-out spiral, first touches arc 2 past the
      junction T: a new, nearer point one spacing behind appears there at once. Possible
      only when :math:`2 r_2 < d`;
    * the coil-in spiral, before the S-curve: a bench whose front handle comes in to
      :func:`coil_in_leap_radius` while both its handles are still on the spiral leaps
      there, as in question 2 (:func:`dragon_lib.chain.leap_angle`). Possible only when
      the entry radius is below it (about 1 m for the contest's dragon at pitch 1.7 m).
    """
    return coil_in_leap_radius(path, dragon) > path.turn_radius_m or _arc_2_leaps(path, dragon)


def _arc_2_leaps(path: UTurnPath, dragon: Dragon) -> bool:
    """The arc-2 condition of :func:`chain_leaps`, for every distinct spacing."""
    return any(_touch_offset(path, float(d)) > 0 for d in np.unique(dragon.spacings_m))


def coil_in_leap_radius(path: UTurnPath, dragon: Dragon = CONTEST_DRAGON) -> float:
    """The largest front-handle radius at which a bench of ``dragon`` would leap on the
    path's coil-in spiral (:func:`dragon_lib.chain.leap_angle`), m; 0 if none would."""
    b = path.pitch_m / (2 * math.pi)
    angles = [leap_angle(b, float(d)) for d in np.unique(dragon.spacings_m)]
    return max((b * a for a in angles if a is not None), default=0.0)


_REACHABLE = (
    "an S-curve the chain can follow continuously: a larger turn_radius or a ratio closer to 1"
)


def _unreachable(path: UTurnPath, why: str) -> ValueError:
    """The error for an S-curve too tight for the dragon: both parameters named, then why."""
    return invalid(
        "(turn_radius, ratio)",
        (float(path.turn_radius_m), float(path.ratio)),
        f"{_REACHABLE} (here the chain cannot follow the S-curve continuously: {why})",
    )


def check_reachable(path: UTurnPath, dragon: Dragon) -> None:
    """Raise the one-form ValueError if some handle must leap on ``path`` (:func:`chain_leaps`):
    the S-curve is too tight for the chain to follow it continuously."""
    leap_r = coil_in_leap_radius(path, dragon)
    if leap_r > path.turn_radius_m:
        raise _unreachable(
            path,
            f"on the coil-in spiral, with its front handle {leap_r:.4g} m from the centre, "
            "before the S-curve, a bench's rear handle would leap across a turn",
        )
    if _arc_2_leaps(path, dragon):
        r2 = path.radii[1]
        raise _unreachable(
            path,
            f"arc 2, radius {r2:.4g} m, is too tight for a bench of handle spacing "
            f"{dragon.spacings_m.max():.4g} m, a handle would leap",
        )


class _Continuity:
    """Watches a scan of the head's position for a handle that leaps along the path.

    A second, sampled line of defence: :func:`chain_leaps` decides exactly, for the whole
    path, whether a handle must leap, and the scans refuse such paths before they start
    (:func:`check_reachable`); this check would catch a kind of leap those conditions
    missed, where it shows between two samples.

    Each handle sits at the nearest point one spacing behind the handle ahead. When the
    S-curve is too tight for a bench (arc 2 narrower than the head bench, say), a nearer
    point appears and the handle behind leaps to it: no continuous motion follows the
    head. Between two samples ``h`` apart a handle moving continuously advances by about
    its speed ratio times ``h``; three times that (plus 1e-9 m) counts as a leap.
    """

    def __init__(self, path: UTurnPath, step_m: float):
        self.path, self.step, self.last = path, step_m, None

    def check(self, s_head: np.ndarray, q: np.ndarray, ratios: np.ndarray) -> None:
        """Consecutive samples ``s_head`` (and the last of the previous call): every
        handle's path parameter ``q`` and speed ratio. A call may hold fewer or more
        handles than the one before (chains solved only as far as needed): across the
        two calls, the handles both hold are compared."""
        arc = self.path.arc_length(q)
        if self.last is not None:
            width = min(arc.shape[1], self.last[1].size)
            self._compare(
                np.r_[self.last[0], s_head[0]],
                np.vstack([self.last[1][:width], arc[0, :width]]),
                np.vstack([self.last[2][:width], ratios[0, :width]]),
            )
        self.last = (s_head[-1], arc[-1], ratios[-1])
        self._compare(s_head, arc, ratios)

    def _compare(self, s_head: np.ndarray, arc: np.ndarray, ratios: np.ndarray) -> None:
        move = np.diff(arc, axis=0)
        allowed = 3 * self.step * np.maximum(ratios[1:], ratios[:-1]) + 1e-9
        bad = np.argwhere((np.abs(move) > allowed) | (move < -1e-9))
        if bad.size:
            k, h = (int(v) for v in bad[0])
            r1, r2 = self.path.radii
            raise _unreachable(
                self.path,
                f"handle {h} leaps {move[k, h]:.3g} m along the path while the head moves "
                f"{self.step:g} m, head at {s_head[k]:.6g} m; the arcs, radii {r1:.4g} m and "
                f"{r2:.4g} m, are too tight for the benches",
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
    allow_leaps: bool = False,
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
    allow_leaps : bool
        If the S-curve is too tight for the dragon (some handle must leap: no continuous
        motion exists, :func:`chain_leaps`), raise (the default), or, with True, return
        the states anyway with ``Motion.leaps`` True (for studying such paths: the
        chapter's widget draws them with a warning).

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
        infinite time, a time so early that the head is past the coil-in spiral's
        centre or the tail beyond turn ``MAX_TURNS``, or (unless ``allow_leaps``) an
        S-curve the chain cannot follow continuously.

    Notes
    -----
    Each moment is solved on its own: every handle at the nearest point one spacing
    behind the handle ahead. If the S-curve is too tight for the benches (for the
    contest's dragon: an entry radius below about 4.270 m, or a ratio above about 2.160),
    that nearest point jumps at some moments and the motion is not continuous: the
    exact conditions of :func:`chain_leaps` decide it for the whole path at once, for
    every moment, sampled or not.

    Examples
    --------
    >>> import dragon_lib
    >>> m = dragon_lib.u_turn([-100, 0, 100])
    >>> m.xy.shape, [round(r, 6) for r in m.path.radii]
    ((3, 224, 2), [3.005418, 1.502709])
    """
    path = _path(pitch, ratio, turn_radius)
    head_speed = check_positive("head_speed", head_speed, "m/s")
    leaps = chain_leaps(path, dragon)
    if leaps and not allow_leaps:
        check_reachable(path, dragon)  # raises, saying why
    t = np.atleast_1d(np.asarray(times, dtype=float))
    if t.ndim != 1:
        raise invalid("times.shape", t.shape, "() or (n,): a scalar or a 1-d array")
    first, last = _arc_range(path, dragon)
    bad = ~np.isfinite(t) | (head_speed * t < first) | (head_speed * t > last)
    if bad.any():
        raise invalid(
            "times",
            float(t[bad][0]),
            f"{first / head_speed:.6g} s <= t <= {last / head_speed:.6g} s (finite): beyond, "
            f"the dragon would reach past turn {MAX_TURNS} of a spiral",
            "s",
        )
    q, xy, rates = _state(path, head_speed * t, dragon, head_speed)
    return Motion(
        t=t,
        xy=xy,
        speed=np.abs(rates),
        ds_dt=rates,
        theta=q,
        spiral=path,
        dragon=dragon,
        leaps=leaps,
    )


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
        A proved lower bound of every pair's clearance at every moment of the motion, m
        (see :func:`u_turn_clearance`); ``-inf`` if the handles could not be proved to move
        forward between some two samples.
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
        """True if the lower bound is positive: it is proved that no two benches touch at
        any moment of the motion (see :func:`u_turn_clearance`)."""
        return self.lower_bound_m > 0


def _forward(path: UTurnPath, q: np.ndarray, arc: np.ndarray, spacings: np.ndarray) -> bool:
    r"""Whether every handle is proved to move forward along the path between samples.

    ``q``, ``arc`` (n + 1, n_handles): every handle's path parameter and arc length at
    ``n + 1`` consecutive samples (the ``n`` steps between them). Each rear handle is a function of its front handle's place alone,
    :math:`y = f(x)`, with :math:`f'(x) = (u\cdot T_x)/(u\cdot T_y)` (:math:`u` the unit
    vector from rear to front, :math:`T` the tangents); :math:`u\cdot T_y > 0` at the
    nearest point behind unless the chain folds (:func:`chain_leaps` rules that out), so
    :math:`f` is increasing where :math:`F(x, y) = (P(x) - P(y))\cdot T(x) > 0`. By
    induction from the head, while the front handle moves forward within
    :math:`[x_a, x_b]` the rear lies in :math:`[y_a, x_b - d]` (a chord is never longer
    than its arc), so :math:`F > 0` on that box keeps it moving forward throughout (a
    continuous-induction argument: the first moment it stopped would be inside the box).
    :math:`F` is Lipschitz: :math:`|F_x| \le 1 + \kappa_{\max}(x - y)`, :math:`|F_y| \le 1`,
    so its value at the box's centre less half the widths times those bounds is a lower
    bound; a box that does not clear is split in four, down to :data:`_BOX_DEPTH` times.
    Benches entirely on the coil-in spiral use the spiral's own lemma instead
    (:func:`dragon_lib.pitch.monotone_benches`, checked at both samples).
    """
    arc_a, arc_b = arc[:-1], arc[1:]
    d = np.broadcast_to(spacings, arc_a[:, :-1].shape)
    xa, xb, ya = arc_a[:, :-1], arc_b[:, :-1], arc_a[:, 1:]
    if np.any(arc_b < arc_a):  # a handle behind its own place at the sample before
        return False
    spiral = xb <= 0  # both handles stay on the coil-in spiral
    if spiral.any():
        ok = monotone_benches(path.theta_a - q)  # the coil-in's polar angles, every sample
        if not (np.all(ok[:-1][spiral]) and np.all(ok[1:][spiral])):
            return False
    kappa = path.largest_curvature
    x_lo, x_hi = xa[~spiral], xb[~spiral]
    y_lo, y_hi = ya[~spiral], (xb - d)[~spiral]
    for _ in range(_BOX_DEPTH + 1):
        if x_lo.size == 0:
            return True
        xc, yc = 0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi)
        xy, tangent, _ = path._frame(path.q_at(np.concatenate([xc, yc])))
        n = xc.size
        value = np.einsum("ij,ij->i", xy[:n] - xy[n:], tangent[:n])
        slack = 0.5 * ((1 + kappa * (x_hi - y_lo)) * (x_hi - x_lo) + (y_hi - y_lo))
        bad = value - slack <= 0
        x_lo, x_hi, y_lo, y_hi = x_lo[bad], x_hi[bad], y_lo[bad], y_hi[bad]
        xm, ym = 0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi)
        x_lo, x_hi = np.concatenate([x_lo, x_lo, xm, xm]), np.concatenate([xm, xm, x_hi, x_hi])
        y_lo, y_hi = np.concatenate([y_lo, ym, y_lo, ym]), np.concatenate([ym, y_hi, ym, y_hi])
    return x_lo.size == 0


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
    0.5 m is measured (:func:`dragon_lib.collision.min_separation`). Between two samples:

    * every handle moves forward along the path (proved by :func:`_forward`), so it moves
      at most the arc length between its two sampled places, :math:`\\Delta\\ell`;
    * a bench's points then move at most :math:`\\kappa(\\Delta\\ell_P + \\Delta\\ell_Q)`
      (:func:`dragon_lib.pitch.bench_reach`), and a pair's clearance changes by at most
      :math:`D`, twice the largest of these over the benches;
    * so it is at least :math:`(g_0 + g_1 - D)/2` (:func:`dragon_lib.pitch.step_lower_bound`),
      with :math:`g` the smallest sampled separation.

    ``lower_bound_m > 0`` (``.clear``) is therefore a proof that the benches stay apart
    throughout. ``value_m`` is the smallest sampled separation; the true closest approach
    lies between the two.

    Raises
    ------
    ValueError
        For an S-curve too tight for the dragon (a handle must leap: no continuous motion
        exists, :func:`chain_leaps`), or a non-positive step.
    """
    scan_step_m = check_positive("scan_step_m", scan_step_m, "m")
    path = _path(pitch, ratio, turn_radius)
    check_reachable(path, dragon)
    reach = bench_reach(dragon.spacings_m, dragon)
    found = (math.inf, math.nan, (-1, -1))
    lower, forward = math.inf, True
    previous = None
    for s, q, xy, _ in _scan_blocks(path, dragon, start_arc_m, scan_step_m, _BLOCK // 4):
        g, i, j = min_separation(bench_boxes(xy, dragon), 0.5)
        arc = path.arc_length(q)
        k = int(np.argmin(g))
        if g[k] < found[0]:
            found = (float(g[k]), float(s[k]), (int(i[k]), int(j[k])))
        if previous is not None:  # the step joining this block to the last
            g, arc = np.r_[previous[0], g], np.vstack([previous[1], arc])
            q = np.vstack([previous[2], q])
        if g.size > 1:
            forward = forward and _forward(path, q, arc, dragon.spacings_m)
            moved = np.diff(arc, axis=0)
            drift = 2 * (reach * (moved[:, :-1] + moved[:, 1:])).max(axis=1)
            lower = min(lower, float(np.min(0.5 * (g[1:] + g[:-1] - drift))))
        previous = (g[-1], arc[-1], q[-1])
    return UTurnClearance(
        found[0],
        found[1],
        found[2],
        lower if forward else -math.inf,
        (float(start_arc_m), float(s[-1])),
    )


# --- entering deeper: what a smaller entry radius buys and costs -----------------------------

HEAD_BENCH = Dragon(n_benches=2)
"""The front of the contest's dragon: the head bench and body bench 1 (handles 0, 1, 2 are
the contest dragon's handles 0, 1, 2, since each handle only depends on the ones ahead)."""


class SampledSeparation(NamedTuple):
    """The smallest separation of non-adjacent benches on a grid of the head's positions.

    Attributes
    ----------
    value_m : float
        The smallest sampled separating-axis value, m (negative: two benches overlap).
    head_arc_m : float
        Where the head is then, m of path from the S-curve's start.
    benches : (int, int)
        The pair.
    window_m : (float, float)
        The head's arc lengths sampled, m.
    step_m : float
        The grid's step, m.
    """

    value_m: float
    head_arc_m: float
    benches: tuple[int, int]
    window_m: tuple[float, float]
    step_m: float


def sampled_separation(
    turn_radius: float = TURN_RADIUS_M,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = CONTEST_DRAGON,
    before_m: float = 10.0,
    after_m: float = 30.0,
    step_m: float = 0.25,
) -> SampledSeparation:
    """The smallest separation of any two non-adjacent benches, sampled only (no bound
    between samples).

    Parameters
    ----------
    turn_radius, pitch, ratio, dragon
        The path and the dragon, as in :func:`u_turn`.
    before_m, after_m : float
        The head is sampled from ``before_m`` before the S-curve's start to ``after_m``
        after its end, m (>= 0): the stretch where the head bench, leaving the S-curve,
        passes the benches still coiling in.
    step_m : float
        Step of the head's positions, m (> 0).

    Returns
    -------
    SampledSeparation
        The smallest value on the grid (:func:`dragon_lib.collision.min_separation`,
        margin 0.5 m), where and which pair. Between samples and outside the window
        nothing is said: :func:`u_turn_clearance` bounds a whole motion between samples.

    Notes
    -----
    Explained in chapter "The U-turn" (``book/08_u_turn.md``), section "Beyond the
    contest: entering deeper".
    """
    path = _path(pitch, ratio, turn_radius)
    before_m = check_number("before_m", before_m, "m", low=0.0)
    after_m = check_number("after_m", after_m, "m", low=0.0)
    step_m = check_positive("step_m", step_m, "m")
    s = np.arange(-before_m, path.length + after_m + 0.5 * step_m, step_m)
    motion = u_turn(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon, allow_leaps=True)
    g, i, j = min_separation(bench_boxes(motion.xy, dragon), 0.5)
    k = int(np.argmin(g))
    return SampledSeparation(
        float(g[k]), float(s[k]), (int(i[k]), int(j[k])), (float(s[0]), float(s[-1])), step_m
    )


class ChainJump(NamedTuple):
    """A handle leaping along the path between two nearby positions of the head.

    Attributes
    ----------
    head_arc_m : (float, float)
        The head's arc lengths just before and just after, m (one step apart).
    handle : int
        The first handle that jumps.
    handle_arc_m : (float, float)
        That handle's arc length along the path before and after, m.
    """

    head_arc_m: tuple[float, float]
    handle: int
    handle_arc_m: tuple[float, float]


def chain_jump(
    turn_radius: float,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
    step_m: float = 0.002,
) -> ChainJump | None:
    """The first discontinuity of the chain while the front of the dragon crosses the S-curve.

    Each handle sits at the nearest point of the path that lies one spacing behind the
    handle ahead. When a circle of that radius about a handle becomes tangent to the
    path behind it, a nearer point appears, and the handle behind leaps to it: no
    continuous motion follows the head.

    Parameters
    ----------
    turn_radius, pitch, ratio
        The path, as in :func:`u_turn` (m, m, dimensionless).
    dragon : Dragon
        The benches checked (default :data:`HEAD_BENCH`: the contest's first two).
    step_m : float
        Step of the head's positions, m (> 0); the head is sampled from the dragon's
        length before the S-curve to twice its length after it.

    Returns
    -------
    ChainJump or None
        The first step in which a handle's arc length changes by more than 1.5 times the
        step times its smaller rate at the two ends and, bisected down to 1e-9 m of the
        head's travel, still changes by more than 0.1 mm (a leap; a steep but continuous
        motion shrinks with the step), or ``None`` if there is none.

    Notes
    -----
    A scan on a grid, so a leap shorter than a few steps can be missed:
    :func:`chain_breaks` is the exact test. Explained in chapter "The U-turn"
    (``book/08_u_turn.md``), section "Beyond the contest: entering deeper".
    """
    path = _path(pitch, ratio, turn_radius)
    step_m = check_positive("step_m", step_m, "m")
    span = float(dragon.spacings_m.sum())
    s = np.arange(-span, path.length + 2 * span, step_m)
    motion = u_turn(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon, allow_leaps=True)
    arc = path.arc_length(motion.theta)
    rate = np.minimum(np.abs(motion.ds_dt[1:]), np.abs(motion.ds_dt[:-1]))
    suspects = np.argwhere(np.abs(np.diff(arc, axis=0)) > 1.5 * step_m * rate + 1e-9)
    kw = {"pitch": pitch, "ratio": ratio, "turn_radius": turn_radius, "dragon": dragon}
    for k, h in suspects[:200]:  # confirmed by bisection: a leap stays, a steep motion shrinks
        a, b = float(s[k]), float(s[k + 1])
        arc_a, arc_b = float(arc[k, h]), float(arc[k + 1, h])
        while b - a > 1e-9:
            mid = 0.5 * (a + b)
            arc_m = float(path.arc_length(u_turn([mid], **kw, allow_leaps=True).theta[0, h]))
            if abs(arc_m - arc_a) >= abs(arc_b - arc_m):
                b, arc_b = mid, arc_m
            else:
                a, arc_a = mid, arc_m
        if abs(arc_b - arc_a) > 1e-4:
            return ChainJump(
                (float(s[k]), float(s[k + 1])), int(h), (float(arc[k, h]), float(arc[k + 1, h]))
            )
    return None


def handle_track(
    turn_radius: float,
    handle: int,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
    step_m: float = 0.01,
) -> tuple[np.ndarray, np.ndarray]:
    """Where one handle is along the path while the head crosses the S-curve, on a grid.

    Parameters
    ----------
    turn_radius, pitch, ratio
        The path, as in :func:`u_turn` (m, m, dimensionless).
    handle : int
        Which handle (0 the head's front handle, 1 its rear one, ...).
    dragon : Dragon
        The benches (default :data:`HEAD_BENCH`).
    step_m : float
        Step of the head's positions, m (> 0).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The head's arc lengths, m, every ``step_m`` from the S-curve's start ``A`` to one
        dragon length past its end, and the handle's arc length at each, m (0 at ``A``;
        a jump in it is a leap, :func:`chain_jump`).

    Notes
    -----
    Drawn in chapter "The U-turn" (``book/08_u_turn.md``), figure "Why the chain breaks".
    """
    path = _path(pitch, ratio, turn_radius)
    handle = check_integer("handle", handle, low=0, high=dragon.n_handles - 1)
    step_m = check_positive("step_m", step_m, "m")
    s = np.arange(0.0, path.length + float(dragon.spacings_m.sum()), step_m)
    motion = u_turn(s, pitch, ratio=ratio, turn_radius=turn_radius, dragon=dragon, allow_leaps=True)
    return s, path.arc_length(motion.theta[:, handle])


def chain_breaks(
    turn_radius: float,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = CONTEST_DRAGON,
) -> bool:
    """Whether the chain has no continuous motion on this S-curve (exact condition).

    A handle leaps when the circle of one spacing :math:`d` about the handle ahead, moving
    on along the coil-out spiral, first touches arc 2 at a point of arc 2 (past the
    junction T): a new, nearer point one spacing behind appears there at once. This can
    only happen when :math:`2r_2 < d`. Checked for every distinct spacing of ``dragon``
    (:func:`chain_leaps` on the path of entry radius ``turn_radius``, m, pitch ``pitch``,
    m, and ratio ``ratio``).

    Notes
    -----
    Explained in chapter "The U-turn" (``book/08_u_turn.md``).
    """
    return chain_leaps(_path(pitch, ratio, turn_radius), dragon)


def chain_break_radius(
    lo: float = 4.0,
    hi: float = 4.5,
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
) -> float:
    r"""The smallest entry radius at which the chain still moves continuously, R*.

    The root of the exact condition of :func:`chain_breaks` for the head bench's spacing
    :math:`d`: the circle of radius :math:`d` about the head's front handle first touches
    arc 2 exactly at the junction T, that is, the point :math:`T + d\,(C_2 - T)/r_2` lies
    on the coil-out spiral (:func:`scipy.optimize.brentq`, to 1e-12 m).

    Parameters
    ----------
    lo, hi : float
        A bracket, m (0 < lo < hi): the chain must break at ``lo`` and not at ``hi``.
    pitch, ratio, dragon
        As in :func:`chain_jump`; ``dragon``'s first spacing is used.

    Returns
    -------
    float
        R*, m: below it a handle leaps (:func:`chain_jump` finds the leap on a fine grid
        once it is larger than about three steps times the handle's rate). The root to
        1e-12 m, taken on its continuous side: ``chain_breaks(R*)`` is False.

    Raises
    ------
    ValueError
        If ``lo``, ``hi`` do not bracket the change.

    Notes
    -----
    Explained in chapter "The U-turn" (``book/08_u_turn.md``), section "Beyond the
    contest: entering deeper".
    """
    lo = _path(pitch, ratio, lo).turn_radius_m  # pitch, ratio and lo checked
    hi = check_number("hi", hi, "m", low=lo, low_open=True)
    d = float(dragon.spacings_m[0])

    def outside(r: float) -> float:  # > 0: that point lies outside the coil-out spiral
        path = UTurnPath(pitch, r, ratio)
        pts, b = path.points, path.pitch_m / (2 * math.pi)
        x = pts["T"] + d * (pts["C2"] - pts["T"]) / path.radii[1]
        # the coil-out spiral is -b theta (cos theta, sin theta); its turn through B
        theta = path.theta_a + (math.atan2(x[1], x[0]) - path.theta_a) % (2 * math.pi) - math.pi
        return float(np.hypot(*x)) - b * theta

    if not (outside(lo) > 0 > outside(hi)):
        raise invalid(
            "(lo, hi)", (lo, hi), "a bracket of R*: the chain breaks at lo and not at hi", "m"
        )
    root = float(brentq(outside, lo, hi, xtol=1e-12))
    # brentq's root may sit on either side of the true one by round-off; return the first
    # radius on the continuous side, so that chain_breaks(R*) is False, as R* promises
    step = 1e-13
    for k in range(200):
        r = root + k * step
        if outside(r) <= 0 and not chain_leaps(UTurnPath(pitch, r, ratio), dragon):
            return r
    raise RuntimeError(f"chain_break_radius: no continuous radius within 2e-11 m of {root!r}")


def head_peak_ratios(
    radii: Sequence[float],
    *,
    pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    dragon: Dragon = HEAD_BENCH,
    scan_step_m: float = 0.01,
) -> np.ndarray:
    """The largest handle speed over the head's, for the front of the dragon, per radius.

    Parameters
    ----------
    radii : sequence of float
        Entry radii, m (each checked by :func:`dragon_lib.head_speed.max_head_speed`).
    pitch, ratio
        The path, as in :func:`u_turn`.
    dragon : Dragon
        The benches (default :data:`HEAD_BENCH`, about 0.05 s a radius).
    scan_step_m : float
        Step of the head's positions, m.

    Returns
    -------
    numpy.ndarray
        :func:`dragon_lib.head_speed.max_head_speed`'s ``peak_ratio`` (dimensionless) at
        each radius, the head starting one dragon length before ``A``: a lower bound of the
        whole dragon's peak ratio, since the first handles move as they do in the whole
        dragon. Meaningful only where the chain moves continuously (:func:`chain_jump` is
        ``None``; elsewhere it raises).

    Notes
    -----
    Explained in chapter "The U-turn" (``book/08_u_turn.md``), section "Beyond the
    contest: entering deeper".
    """
    from .head_speed import max_head_speed  # head_speed builds on this module

    return np.array(
        [
            max_head_speed(
                1.0,
                pitch,
                ratio=ratio,
                turn_radius=float(r),
                dragon=dragon,
                start_arc_m=-float(dragon.spacings_m.sum()),
                scan_step_m=scan_step_m,
            ).peak_ratio
            for r in radii
        ]
    )
