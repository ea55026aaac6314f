"""Question 1: the dragon coiling in along the spiral, every handle at every moment.

The head's front handle starts at polar angle ``theta0 = 2 pi * start_turn`` (on the
positive x axis, radius ``start_turn * pitch``) and moves clockwise inwards along the
spiral at constant speed, so its arc length from the centre is
``s(theta0) - head_speed * t``. Every other handle follows from the chain constraint
(``dragon_lib.chain``) and every speed from the rigid-bench constraint
(``dragon_lib.kinematics``).

Near the centre a bench spans half a turn, and its rear handle would leap across the
spiral (``dragon_lib.chain.leap_angle``): there the model stops describing a dance.
:func:`first_leap` gives that moment, and :func:`coil_in` refuses moments from it on, as
it refuses moments past the centre.

Explained in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.optimize import brentq

from .chain import _TURN_MIN_SIZE, _spiral_chain, leap_angle, spiral_chain
from .contest import HEAD_SPEED_M_S, KEY_HANDLES, PITCH_M, START_TURN
from .dragon import CONTEST_DRAGON, Dragon, handle_name
from .kinematics import spiral_path_rates, spiral_velocities
from .paths import Spiral, UTurnPath
from .tables import rounded
from .validation import (
    MAX_TURNS,
    check_array,
    check_integer,
    check_pitch,
    check_positive,
    check_start_turn,
    invalid,
)

__all__ = [
    "MAX_TURNS",
    "Motion",
    "centre_time",
    "check_positive",
    "check_start_turn",
    "Leap",
    "coil_in",
    "first_leap",
    "head_trail",
    "key_handle_table",
    "path_points",
]


@dataclass(frozen=True)
class Motion:
    """Where every handle is and how fast it moves, at each of ``n`` moments.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Times, s.
    xy : numpy.ndarray, shape (n, n_handles, 2)
        Handle centres, m. Handle 0 is the head's front handle, handle ``k`` (1..221
        for the contest dragon) the front handle of body bench ``k``, then the tail's
        front handle and, last, the tail's rear handle.
    speed : numpy.ndarray, shape (n, n_handles)
        Handle speeds, m/s.
    ds_dt : numpy.ndarray, shape (n, n_handles)
        Signed path speeds, m/s (negative: moving towards the centre).
    theta : numpy.ndarray, shape (n, n_handles)
        Polar angles on the spiral, rad.
    spiral : Spiral
        The path.
    dragon : Dragon
        The dragon.
    leaps : bool
        True for states of a path on which some handle must leap, so that no continuous
        motion passes through them (only from ``dragon_lib.u_turn(..., allow_leaps=True)``:
        :func:`coil_in` refuses moments at or past the leap).

    The velocity vectors, ``.velocity`` (n, n_handles, 2) in m/s, are computed on
    first use.
    """

    t: np.ndarray
    xy: np.ndarray
    speed: np.ndarray
    ds_dt: np.ndarray
    theta: np.ndarray
    spiral: Spiral = field(repr=False)
    dragon: Dragon = field(repr=False)
    leaps: bool = False

    @property
    def path(self):
        """The path the handles are on (the same object as ``.spiral``; for the U-turn a
        :class:`~dragon_lib.paths.UTurnPath`, whose ``theta`` are path parameters)."""
        return self.spiral

    @cached_property
    def velocity(self) -> np.ndarray:
        """Handle velocities, m/s, shape (n, n_handles, 2): ``ds/dt`` times the unit tangent."""
        return spiral_velocities(self.spiral, self.theta, self.ds_dt)


@dataclass(frozen=True)
class Leap:
    """Where the model of coiling in stops describing a dance: a handle would leap.

    Attributes
    ----------
    t : float
        The moment, s: the front handle of bench ``bench`` reaches the angle at which the
        nearest point one spacing behind it jumps more than a turn further round
        (:func:`dragon_lib.chain.leap_angle`).
    head_radius_m : float
        The head's distance from the centre then, m.
    bench : int
        The bench whose rear handle leaps (0: the head bench).
    handle : int
        The handle that leaps (``bench + 1``).
    name : str
        The handle's name, e.g. "the head bench's rear handle (handle 1)".
    exact : bool
        True when the moment is exact (to the root finder's tolerance): the head bench's
        leap, found from the head's own angle, and proved the first when no body bench is
        longer than it (a body bench's front handle is always further out than the head).
        False for a body bench's leap found by a scan of its front handle's angle every
        0.25 s, then brentq (a dragon whose body benches are longer than its head).
    """

    t: float
    head_radius_m: float
    bench: int
    handle: int
    name: str
    exact: bool

    def describe(self) -> str:
        """One sentence for a person."""
        return (
            f"at {self.t:.6f} s, with the head {self.head_radius_m:.4f} m from the centre, "
            f"{self.name} would leap across a turn of the spiral: from then on the model "
            "no longer describes a dance"
        )


_LEAP_SCAN_S = 0.25  # step of the scan for a body bench's leap (only when longer than the head)


@functools.lru_cache(maxsize=64)
def first_leap(
    pitch: float = PITCH_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
) -> Leap | None:
    """The first moment a handle would leap while coiling in, or None if none does before
    the head reaches the centre.

    Parameters
    ----------
    pitch, dragon, head_speed, start_turn
        As in :func:`coil_in`.

    Returns
    -------
    Leap or None
        See :class:`Leap`. For the contest's dragon, whose head bench is its longest, the
        head bench leaps first, when the head's own polar angle reaches
        ``leap_angle(b, head spacing)``: an exact moment, since every other bench's front
        handle is further out and needs a smaller angle (``leap_angle`` grows with the
        spacing).

    Notes
    -----
    At the contest's pitch 0.55 m the head bench would leap at about 1.29 m from the centre,
    long after the benches collide; from a pitch of about 0.64 m there is no contact
    first (chapter "When coiling in must stop", ``book/05_collision.md``).
    """
    spiral = Spiral(check_pitch(pitch))
    head_speed = check_positive("head_speed", head_speed, "m/s")
    start_turn = check_start_turn(start_turn)
    b = spiral.b
    s0 = float(spiral.arc_length(2 * math.pi * start_turn))
    t_end = s0 / head_speed

    def head_at(theta: float) -> float:  # when the head's polar angle is theta
        return (s0 - float(spiral.arc_length(theta))) / head_speed

    def leap(t: float, bench: int, exact: bool) -> Leap:
        radius = float(b * spiral.theta_at(max(s0 - head_speed * t, 0.0)))
        name = dragon.bench_name(bench)
        return Leap(
            t, radius, bench, bench + 1, f"the {name}'s rear handle (handle {bench + 1})", exact
        )

    spacings = dragon.spacings_m
    found = None
    theta_head = leap_angle(b, float(spacings[0]))
    if theta_head is not None and head_at(theta_head) < t_end:
        found = leap(head_at(theta_head), 0, True)
    if dragon.n_benches > 1 and spacings[1] > spacings[0]:  # a body bench longer than the head
        theta_body = leap_angle(b, float(spacings[1]))
        if theta_body is not None:
            # body bench 1's front handle (handle 1) is behind the head: not before this
            lo = head_at(theta_body)
            hi = t_end if found is None else found.t
            one = dragon.prefix(1)

            def margin(t: float) -> float:  # handle 1's angle over its leap angle
                theta_h = spiral.theta_at(np.maximum(s0 - head_speed * np.atleast_1d(t), 0.0))
                return spiral_chain(theta_h, b, one.spacings_m)[0][:, 1] - theta_body

            if lo < hi:
                grid = np.append(np.arange(lo, hi, _LEAP_SCAN_S), hi)
                below = np.flatnonzero(margin(grid) <= 0)
                if below.size and below[0] > 0:
                    k = int(below[0])
                    t = brentq(lambda x: float(margin(x)[0]), grid[k - 1], grid[k], xtol=1e-12)
                    found = leap(t, 1, False)
    return found


def centre_time(
    pitch: float = PITCH_M, head_speed: float = HEAD_SPEED_M_S, start_turn: float = START_TURN
) -> float:
    """The moment the head's front handle would reach the spiral's centre, s."""
    spiral = Spiral(check_pitch(pitch))
    head_speed = check_positive("head_speed", head_speed, "m/s")
    start_turn = check_start_turn(start_turn)
    return float(spiral.arc_length(2 * math.pi * start_turn)) / head_speed


def coil_in(
    times: np.ndarray | float,
    pitch: float = PITCH_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
) -> Motion:
    """Positions and speeds of all handles while the dragon coils in (contest Q1).

    Parameters
    ----------
    times : array_like, shape (n,) or scalar
        Moments, s, from the start (t = 0 with the head on the positive x axis).
        Negative times are allowed (the head further out); a time at or after which
        the head would be past the spiral's centre is not.
    pitch : float
        Spiral pitch, m (> 0). Contest: 0.55.
    dragon : Dragon
        The dragon (default: the contest's 223 benches).
    head_speed : float
        Speed of the head's front handle along the spiral, m/s (> 0). Contest: 1.
    start_turn : float
        The head starts on this turn of the spiral, at radius ``start_turn * pitch``
        on the positive x axis (> 0). Contest: 16.

    Returns
    -------
    Motion
        ``.t`` (n,), ``.xy`` (n, n_handles, 2) in m, ``.speed`` (n, n_handles) in m/s.

    Raises
    ------
    ValueError
        For a non-positive or non-finite pitch, head speed or start turn, a NaN or
        infinite time, or a time after the head has reached the centre or from the first
        leap of a handle on (:func:`first_leap`).

    Examples
    --------
    >>> import dragon_lib
    >>> m = dragon_lib.coil_in([0, 300])
    >>> m.xy.shape, m.speed.shape
    ((2, 224, 2), (2, 224))
    """
    t_end = centre_time(pitch, head_speed, start_turn)
    leap = first_leap(pitch, dragon=dragon, head_speed=head_speed, start_turn=start_turn)
    if leap is None:
        valid, ok = (
            f"t <= {t_end!r} s (finite), the moment the head reaches the spiral's centre",
            lambda t: t <= t_end,
        )
    else:
        valid, ok = (
            f"t < {leap.t!r} s (finite): then, with the head {leap.head_radius_m:.4f} m from "
            f"the centre, {leap.name} would leap across a turn of the spiral, and the model "
            "no longer describes a dance (dragon_lib.first_leap)",
            lambda t: t < leap.t,
        )
    t = check_array("times", times, "s", valid, ok, ndim=1)
    spiral = Spiral(float(pitch))
    s0 = spiral.arc_length(2 * math.pi * start_turn)
    # the tail trails the head by at most the sum of its spacings along the spiral
    s_far = spiral.arc_length(2 * math.pi * MAX_TURNS) - dragon.spacings_m.sum()
    t_far = (s0 - s_far) / head_speed
    if np.any(t < t_far):
        raise invalid(
            "times",
            float(t[t < t_far][0]),
            f"t >= {t_far:.6g} s: earlier, the dragon would reach beyond turn {MAX_TURNS} "
            "of the spiral",
            "s",
        )
    theta_head = spiral.theta_at(np.maximum(s0 - head_speed * t, 0.0))
    # the solver's half angles carried to the speeds and positions where that pays
    carry = theta_head.size * (dragon.spacings_m.size + 1) >= _TURN_MIN_SIZE
    theta, xy, sine, cosine = _spiral_chain(theta_head, spiral.b, dragon.spacings_m, carry)
    half_angles = None if sine is None else (sine, cosine)  # of every angle step
    rates = spiral_path_rates(theta, -float(head_speed), half_angles)
    return Motion(
        t=t,
        xy=xy,
        speed=np.abs(rates),
        ds_dt=rates,
        theta=theta,
        spiral=spiral,
        dragon=dragon,
    )


def _moment(motion: Motion, index: int, name: str = "index") -> int:
    """``index`` checked as an index into ``motion.t`` (negative ones count from the end)."""
    n = len(motion.t)
    return check_integer(name, index, low=-n, high=n - 1)


def path_points(
    motion: Motion, *, margin_rad: float = math.pi, per_rad: float = 40.0, at_least: int = 2000
) -> np.ndarray:
    """Points of the path under the dragon, m: what a figure draws the handles moving on.

    Parameters
    ----------
    motion : Motion
        A coil-in result (``coil_in``) or a U-turn one (``dragon_lib.u_turn``, whose path
        is a :class:`~dragon_lib.paths.UTurnPath` and whose ``theta`` are its parameters).
    margin_rad : float
        How far the points reach beyond the handles, rad (of polar angle or path parameter).
    per_rad : float
        Points per radian.
    at_least : int
        The fewest points returned.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        For a spiral: from its centre out to ``margin_rad`` beyond the outermost handle at
        any moment. For a U-turn path: from ``margin_rad`` behind the smallest parameter of
        any handle (on the coil-in spiral) to ``margin_rad`` beyond the largest.

    Notes
    -----
    Drawn under the dragon in chapters "The problem" and "Coiling in"
    (``book/02_problem.md``, ``book/04_coiling_in.md``) and wherever the chain is drawn.
    """
    margin_rad = check_positive("margin_rad", margin_rad, "rad")
    per_rad = check_positive("per_rad", per_rad, "1/rad")
    at_least = check_integer("at_least", at_least, low=2)
    if isinstance(motion.path, UTurnPath):
        lo = float(motion.theta.min()) - margin_rad
        hi = float(motion.theta.max()) + margin_rad
        return motion.path.position(np.linspace(lo, hi, max(at_least, int(per_rad * (hi - lo)))))
    theta_max = float(motion.theta.max()) + margin_rad
    theta = np.linspace(0.0, theta_max, max(at_least, int(per_rad * theta_max)))
    return motion.path.position(theta)


def head_trail(motion: Motion, first: int, last: int, samples: int = 400) -> np.ndarray:
    """Points of the path the head's front handle covers from moment ``first`` to ``last``, m.

    Parameters
    ----------
    motion : Motion
        A coil-in (or U-turn) result.
    first, last : int
        Indices into ``motion.t``.
    samples : int
        Number of points (>= 2), evenly spread in the head's polar angle (path parameter).

    Returns
    -------
    numpy.ndarray, shape (samples, 2)
        From the head's position at ``motion.t[first]`` to that at ``motion.t[last]``.

    Notes
    -----
    The trail of the animation in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    first, last = _moment(motion, first, "first"), _moment(motion, last, "last")
    samples = check_integer("samples", samples, low=2)
    theta = np.linspace(motion.theta[first, 0], motion.theta[last, 0], samples)
    return motion.path.position(theta)


def key_handle_table(motion: Motion, index: int, handles: Sequence[int] = KEY_HANDLES) -> str:
    """A fixed-width text table of some handles' positions and speeds at one moment.

    Parameters
    ----------
    motion : Motion
        A coil-in result.
    index : int
        The moment, an index into ``motion.t``.
    handles : sequence of int
        Handle indices (default: the seven the contest's tables report; indices beyond
        the dragon's last handle are skipped).

    Returns
    -------
    str
        A line ``t = ... s``, a header, then one line per handle: name, x (m), y (m) and
        speed (m/s), rounded to 6 decimals the contest's way (never ``-0.000000``, see
        :func:`dragon_lib.tables.rounded`).

    Notes
    -----
    Printed under the time explorer of chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    index = _moment(motion, index)
    lines = [
        f"t = {motion.t[index]:g} s",
        f"{'handle':<13}{'x (m)':>12}{'y (m)':>12}{'v (m/s)':>11}",
    ]
    for k in handles:
        if 0 <= k < motion.dragon.n_handles:
            x, y = rounded(motion.xy[index, k])
            v = rounded(motion.speed[index, k])
            lines.append(f"{handle_name(k, motion.dragon):<13}{x:>12.6f}{y:>12.6f}{v:>11.6f}")
    return "\n".join(lines)
