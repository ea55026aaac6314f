r"""Question 5: the largest head speed with every handle at or below a limit.

Each handle's speed is the head's times a ratio that depends only on where the head is
(the constraints are scale-free in time), so the largest head speed keeping every handle
at or below a limit is the limit over the largest ratio, taken over the whole motion
through the U-turn (:mod:`dragon_lib.uturn`): :func:`max_head_speed` finds it by a dense
scan of the head's position and a local maximisation around the best samples.

Explained in chapter "How fast can the head go" (``book/09_head_speed.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from .contest import MAX_HANDLE_SPEED_M_S, RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from .dragon import CONTEST_DRAGON, Dragon
from .uturn import _BLOCK, _arc_range, _check_reachable, _path, _scan_blocks, _state
from .validation import check_positive

__all__ = ["HeadSpeed", "max_head_speed"]

_REFINED = 4  # local maxima of the sampled peak ratio polished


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
    maxima of the sampled peak ratio, the ratio of the handle that peaks there is
    maximised with bounded Brent over the two neighbouring steps. The tests hold the
    result against a scan ten times denser.
    """
    limit = check_positive("limit", limit, "m/s")
    scan_step_m = check_positive("scan_step_m", scan_step_m, "m")
    path = _path(pitch, ratio, turn_radius)
    first, _ = _arc_range(path, dragon)
    if not (math.isfinite(start_arc_m) and first <= start_arc_m < path.length):
        raise ValueError(
            f"start_arc_m = {start_arc_m!r} m is invalid; valid range: {first:.6g} <= "
            f"start_arc_m < {path.length:.6g} m (before the end of the S-curve, finite)"
        )
    _check_reachable(path, dragon)
    # The scan, in blocks, until the tail's rear handle has passed the S-curve's end.
    arcs, best, which = [], [], []
    for s, _, _, rates in _scan_blocks(path, dragon, start_arc_m, scan_step_m, _BLOCK):
        ratios = np.abs(rates)
        k = np.argmax(ratios, axis=1)
        arcs.append(s)
        which.append(k)
        best.append(ratios[np.arange(s.size), k])
    s, best, which = np.concatenate(arcs), np.concatenate(best), np.concatenate(which)
    # Around the best local maxima of the sampled peak ratio: bounded Brent on the ratio
    # of the handle that peaks there, over the two neighbouring steps.
    interior = np.r_[True, best[1:] >= best[:-1]] & np.r_[best[:-1] >= best[1:], True]
    candidates = np.flatnonzero(interior)
    candidates = candidates[np.argsort(best[candidates])[::-1][:_REFINED]]
    peak = (0.0, 0, math.nan)
    for k in candidates:
        handle = int(which[k])
        prefix = dragon.prefix(handle)  # handles 0..handle

        def minus_ratio(x: float, handle: int = handle, prefix: Dragon = prefix) -> float:
            _, _, rates = _state(path, np.array([x]), prefix, 1.0)
            return -abs(float(rates[0, handle]))

        a, b = s[max(k - 1, 0)], s[min(k + 1, s.size - 1)]
        res = minimize_scalar(
            minus_ratio, bounds=(a, b), method="bounded", options={"xatol": 1e-10}
        )
        value, where = (-res.fun, res.x) if -res.fun > best[k] else (best[k], s[k])
        if value > peak[0]:
            peak = (float(value), handle, float(where))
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
