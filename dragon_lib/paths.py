r"""Paths the head follows, evaluated on arrays.

The coil-in path is the Archimedean spiral :math:`r = b\theta`, :math:`b = p/(2\pi)`,
with position :math:`(b\theta\cos\theta,\ b\theta\sin\theta)`; moving in means
:math:`\theta` decreasing, which is clockwise. Its arc length from the centre,
:math:`s(\theta) = \tfrac{b}{2}(\theta\sqrt{1+\theta^2} + \operatorname{asinh}\theta)`,
comes from ``dragon_lib.symbolic``; :meth:`Spiral.theta_at` inverts it by Newton's
method, which converges monotonically from :math:`\sqrt{2s/b}` because :math:`s` is
increasing and convex and :math:`s(\theta) \ge b\theta^2/2`.

Explained in chapter "Deriving the formulas" (``book/03_formulas.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .contest import PITCH_M, RATIO, TURN_RADIUS_M, U_TURN_PITCH_M
from .symbolic import spiral_functions
from .validation import check_array, check_pitch, check_positive

__all__ = ["Spiral", "UTurnPath"]


@dataclass(frozen=True)
class Spiral:
    """The Archimedean spiral ``r = b * theta`` of a given pitch (distance between turns).

    Parameters
    ----------
    pitch_m : float
        Distance between successive turns, m (> 0). Contest Q1: 0.55.
    """

    pitch_m: float = PITCH_M

    def __post_init__(self) -> None:
        check_pitch(self.pitch_m)

    @property
    def b(self) -> float:
        """Radial growth per radian, ``pitch / (2 pi)``, m/rad."""
        return self.pitch_m / (2 * math.pi)

    def position(self, theta: np.ndarray) -> np.ndarray:
        """Points at polar angles ``theta`` (rad), shape ``theta.shape + (2,)``, m."""
        theta = np.asarray(theta, dtype=float)
        r = self.b * theta
        return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)

    def tangent(self, theta: np.ndarray) -> np.ndarray:
        """Unit tangent in the direction of increasing ``theta`` (outwards, anticlockwise)."""
        theta = np.asarray(theta, dtype=float)
        c, s = np.cos(theta), np.sin(theta)
        dxy = np.stack([c - theta * s, s + theta * c], axis=-1)
        return dxy / np.sqrt(1.0 + theta**2)[..., None]

    def arc_length(self, theta: np.ndarray) -> np.ndarray:
        """Arc length from the centre to polar angle ``theta``, m."""
        return spiral_functions().s(np.asarray(theta, dtype=float), self.b)

    def theta_at(self, arc_length_m: np.ndarray) -> np.ndarray:
        """Polar angle at arc length ``arc_length_m`` (>= 0) from the centre, rad.

        Raises
        ------
        ValueError
            If an arc length is negative or not finite (a point past the centre).
        """
        s_target = check_array(
            "arc_length",
            arc_length_m,
            "m",
            "0 <= arc_length (finite): the spiral ends at its centre",
            lambda s: s >= 0,
        )
        f = spiral_functions()
        b = self.b
        theta = np.sqrt(2.0 * s_target / b)  # to the right of the root, see module doc
        for _ in range(60):
            step = (f.s(theta, b) - s_target) / f.ds_dtheta(theta, b)
            theta = theta - step
            if np.all(np.abs(step) <= 4e-16 * (1.0 + theta)):
                break
        else:  # pragma: no cover - Newton on a convex increasing function always converges
            raise RuntimeError("Spiral.theta_at did not converge")
        return theta


@dataclass(frozen=True)
class UTurnPath:
    r"""The U-turn path of question 4: coil-in spiral, arc 1, arc 2, coil-out spiral.

    The coil-in spiral has pitch ``pitch_m``; the coil-out spiral is the coil-in spiral
    turned half a turn about the centre. The S-curve (``dragon_lib.symbolic``
    :func:`~dragon_lib.symbolic.s_curve_expressions`) leaves the coil-in spiral at its point
    ``A`` on the circle ``r = turn_radius_m``, turns right along arc 1 (radius
    ``r1 = ratio * r2``), then left along arc 2 (radius ``r2``), and joins the coil-out
    spiral at ``B = -A``, tangent at every junction.

    Points are addressed by one path parameter ``q``, increasing in the direction of
    travel (the head's arc length ``s`` is a cheap monotone function of it):

    * ``q <= 0``: coil-in spiral, polar angle ``theta_A - q`` (``s < 0``);
    * ``0 <= q <= phi``: arc 1, turned through ``q`` (``s = r1 q``);
    * ``phi <= q <= 2 phi``: arc 2, turned through ``q - phi`` (``s = r1 phi + r2 (q - phi)``);
    * ``q >= 2 phi``: coil-out spiral, polar angle ``theta_A + q - 2 phi``.

    Parameters
    ----------
    pitch_m : float
        Pitch of both spirals, m (> 0). Contest Q4: 1.7.
    turn_radius_m : float
        Where the S-curve starts and ends: the radius of ``A`` and ``B``, m (> 0).
        Contest: 4.5, the boundary of the U-turn disc.
    ratio : float
        ``r1 / r2`` (> 0). Contest: 2.

    Explained in chapter "The U-turn" (``book/08_u_turn.md``).
    """

    pitch_m: float = U_TURN_PITCH_M
    turn_radius_m: float = TURN_RADIUS_M
    ratio: float = RATIO

    def __post_init__(self) -> None:
        check_pitch(self.pitch_m, "pitch_m")
        check_positive("turn_radius_m", self.turn_radius_m, "m")
        check_positive("ratio", self.ratio)

    # --- the S-curve's construction (from the sympy derivation)
    @property
    def spiral(self) -> Spiral:
        return Spiral(self.pitch_m)

    @property
    def theta_a(self) -> float:
        """Polar angle of ``A`` on the coil-in spiral, rad."""
        return self.turn_radius_m / self.spiral.b

    @cached_property
    def _geometry(self):
        from .symbolic import s_curve_functions

        f = s_curve_functions()
        args = (self.theta_a, self.turn_radius_m, self.ratio)
        r1, r2, phi = float(f.r1(*args)), float(f.r2(*args)), float(f.phi(*args))
        spiral = self.spiral
        a = spiral.position(self.theta_a)
        t_hat = spiral.tangent(self.theta_a)
        n = np.array([-t_hat[1], t_hat[0]])  # J T_hat: towards the inside of arc 1
        c1, c2 = a + r1 * n, -a - r2 * n
        pts = {"A": a, "B": -a, "C1": c1, "C2": c2, "T": c1 + r1 * (c2 - c1) / (r1 + r2)}
        start1 = math.atan2(*(a - c1)[::-1])
        start2 = math.atan2(*(pts["T"] - c2)[::-1])
        sigma_a = float(spiral.arc_length(self.theta_a))
        return (r1, r2, phi), pts, (start1, start2), sigma_a, spiral

    def _s_curve(self):
        return self._geometry[0]

    @property
    def radii(self) -> tuple[float, float]:
        """``(r1, r2)``, m."""
        r1, r2, _ = self._s_curve()
        return r1, r2

    @property
    def turn_angle(self) -> float:
        """``phi``: the angle each arc turns through, rad."""
        return self._s_curve()[2]

    @property
    def arc_lengths(self) -> tuple[float, float]:
        """Lengths of arc 1 and arc 2, m."""
        r1, r2, phi = self._s_curve()
        return r1 * phi, r2 * phi

    @property
    def largest_curvature(self) -> float:
        """An upper bound of the path's curvature, 1/m: the arcs', and the spirals' at
        ``A`` and ``B`` (a spiral's curvature only falls further out; the path never goes
        inside)."""
        b, theta = self.spiral.b, self.theta_a
        spiral = (theta * theta + 2) / (b * (theta * theta + 1) ** 1.5)
        return max(1.0 / min(self.radii), spiral)

    @property
    def length(self) -> float:
        """Length of the S-curve, m."""
        return sum(self.arc_lengths)

    @property
    def points(self) -> dict[str, np.ndarray]:
        """``A``, ``B``, the centres ``C1``, ``C2`` and the tangent point ``T`` of the arcs, m."""
        return {k: v.copy() for k, v in self._geometry[1].items()}

    # --- evaluation on arrays of the path parameter q
    def _pieces(self, q: np.ndarray):
        phi = self._geometry[0][2]
        return q <= 0, (q > 0) & (q <= phi), (q > phi) & (q < 2 * phi), q >= 2 * phi

    def _frame(self, q: np.ndarray):
        """Positions, unit tangents (direction of travel) and ds/dq at ``q``.

        Every point is first computed as on a spiral (``numpy.where`` picks the coil-in
        or the coil-out one), then the few points on the arcs are computed again as on
        their arc: the same arithmetic for each point as one formula per piece.
        """
        shape = np.shape(q)
        q = np.asarray(q, dtype=float).reshape(-1)
        (r1, r2, phi), pts, (start1, start2), _, spiral = self._geometry
        b = spiral.b
        # coil-out: the coil-in spiral turned by pi, travelled outwards; arc 1 turns right
        # (clockwise) from A, arc 2 left into B
        before = q <= phi  # the coil-in spiral (or arc 1, computed again below)
        th = np.where(before, self.theta_a - q, self.theta_a + q - 2 * phi)
        c, s = np.cos(th), np.sin(th)
        root = np.sqrt(1.0 + th * th)
        r_spiral = np.where(before, b, -b) * th
        xy = np.empty(q.shape + (2,))
        tangent = np.empty(q.shape + (2,))
        xy[:, 0] = r_spiral * c
        xy[:, 1] = r_spiral * s
        tangent[:, 0] = (th * s - c) / root
        tangent[:, 1] = -(s + th * c) / root
        ds_dq = b * root
        on_arcs = np.flatnonzero((q > 0) & (q < 2 * phi))
        if on_arcs.size:
            qa = q[on_arcs]
            arc1 = qa <= phi
            angle = np.where(arc1, start1 - qa, start2 + (qa - phi))
            c, s = np.cos(angle), np.sin(angle)
            r_arc = np.where(arc1, r1, r2)
            sign = np.where(arc1, -1.0, 1.0)
            xy[on_arcs, 0] = np.where(arc1, pts["C1"][0], pts["C2"][0]) + r_arc * c
            xy[on_arcs, 1] = np.where(arc1, pts["C1"][1], pts["C2"][1]) + r_arc * s
            tangent[on_arcs, 0] = -sign * s
            tangent[on_arcs, 1] = sign * c
            ds_dq[on_arcs] = r_arc
        return xy.reshape(shape + (2,)), tangent.reshape(shape + (2,)), ds_dq.reshape(shape)

    def position(self, q: np.ndarray) -> np.ndarray:
        """Points at path parameters ``q``, shape ``q.shape + (2,)``, m."""
        return self._frame(q)[0]

    def tangent(self, q: np.ndarray) -> np.ndarray:
        """Unit tangents in the direction of travel (increasing ``q``)."""
        return self._frame(q)[1]

    def arc_length(self, q: np.ndarray) -> np.ndarray:
        """The head's arc length at ``q``, m: 0 at ``A``, negative on the coil-in spiral."""
        q = np.asarray(q, dtype=float)
        (r1, r2, phi), _, _, sigma_a, spiral = self._geometry
        inward, arc1, arc2, outward = self._pieces(q)
        s = np.empty(q.shape)
        s[inward] = sigma_a - spiral.arc_length(self.theta_a - q[inward])
        s[arc1] = r1 * q[arc1]
        s[arc2] = r1 * phi + r2 * (q[arc2] - phi)
        s[outward] = (
            (r1 + r2) * phi + spiral.arc_length(self.theta_a + q[outward] - 2 * phi) - sigma_a
        )
        return s

    def q_at(self, arc_length_m: np.ndarray) -> np.ndarray:
        """Path parameter at the head's arc length ``arc_length_m`` (m, 0 at ``A``).

        Raises
        ------
        ValueError
            For a non-finite arc length, or one past the coil-in spiral's centre.
        """
        s = check_array("arc_length", arc_length_m, "m", "arc_length finite")
        (r1, r2, phi), _, _, sigma_a, spiral = self._geometry
        total = (r1 + r2) * phi
        q = np.empty(s.shape)
        inward, outward = s <= 0, s >= total
        arc1 = ~inward & (s <= r1 * phi)
        arc2 = ~inward & ~arc1 & ~outward
        q[inward] = self.theta_a - spiral.theta_at(sigma_a - s[inward])
        q[arc1] = s[arc1] / r1
        q[arc2] = phi + (s[arc2] - r1 * phi) / r2
        q[outward] = 2 * phi + spiral.theta_at(sigma_a + s[outward] - total) - self.theta_a
        return q
