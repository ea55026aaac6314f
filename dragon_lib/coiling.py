"""Question 1: the dragon coiling in along the spiral, every handle at every moment.

The head's front handle starts at polar angle ``theta0 = 2 pi * start_turn`` (on the
positive x axis, radius ``start_turn * pitch``) and moves clockwise inwards along the
spiral at constant speed, so its arc length from the centre is
``s(theta0) - head_speed * t``. Every other handle follows from the chain constraint
(``dragon_lib.chain``) and every speed from the rigid-bench constraint
(``dragon_lib.kinematics``).

Explained in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .chain import spiral_chain
from .contest import HEAD_SPEED_M_S, PITCH_M, START_TURN
from .dragon import CONTEST_DRAGON, Dragon
from .kinematics import spiral_path_rates, spiral_velocities
from .paths import Spiral
from .validation import MAX_TURNS, check_positive, check_start_turn

__all__ = ["MAX_TURNS", "Motion", "check_positive", "check_start_turn", "coil_in", "centre_time"]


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

    @property
    def path(self):
        """The path the handles are on (the same object as ``.spiral``; for the U-turn a
        :class:`~dragon_lib.paths.UTurnPath`, whose ``theta`` are path parameters)."""
        return self.spiral

    @cached_property
    def velocity(self) -> np.ndarray:
        """Handle velocities, m/s, shape (n, n_handles, 2): ``ds/dt`` times the unit tangent."""
        return spiral_velocities(self.spiral, self.theta, self.ds_dt)


def centre_time(
    pitch: float = PITCH_M, head_speed: float = HEAD_SPEED_M_S, start_turn: float = START_TURN
) -> float:
    """The moment the head's front handle would reach the spiral's centre, s."""
    spiral = Spiral(check_positive("pitch", pitch, "m"))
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
        infinite time, or a time after the head has reached the centre.

    Examples
    --------
    >>> import dragon_lib
    >>> m = dragon_lib.coil_in([0, 300])
    >>> m.xy.shape, m.speed.shape
    ((2, 224, 2), (2, 224))
    """
    t_end = centre_time(pitch, head_speed, start_turn)
    t = np.atleast_1d(np.asarray(times, dtype=float))
    if t.ndim != 1:
        raise ValueError(f"times has shape {t.shape}; valid: a scalar or a 1-d array")
    bad = ~np.isfinite(t) | (t > t_end)
    if bad.any():
        raise ValueError(
            f"times = {float(t[bad][0])!r} s is invalid; valid range: t <= {t_end!r} s "
            f"(finite), the moment the head reaches the spiral's centre"
        )
    spiral = Spiral(float(pitch))
    s0 = spiral.arc_length(2 * math.pi * start_turn)
    # the tail trails the head by at most the sum of its spacings along the spiral
    s_far = spiral.arc_length(2 * math.pi * MAX_TURNS) - dragon.spacings_m.sum()
    t_far = (s0 - s_far) / head_speed
    if np.any(t < t_far):
        raise ValueError(
            f"times = {float(t[t < t_far][0])!r} s is invalid; valid range: t >= {t_far:.6g} s: "
            f"earlier, the dragon would reach beyond turn {MAX_TURNS} of the spiral"
        )
    theta_head = spiral.theta_at(np.maximum(s0 - head_speed * t, 0.0))
    theta, xy = spiral_chain(theta_head, spiral.b, dragon.spacings_m)
    rates = spiral_path_rates(theta, -float(head_speed))
    return Motion(
        t=t,
        xy=xy,
        speed=np.abs(rates),
        ds_dt=rates,
        theta=theta,
        spiral=spiral,
        dragon=dragon,
    )
