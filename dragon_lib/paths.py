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

import numpy as np

from .symbolic import spiral_functions

__all__ = ["Spiral"]


@dataclass(frozen=True)
class Spiral:
    """The Archimedean spiral ``r = b * theta`` of a given pitch (distance between turns).

    Parameters
    ----------
    pitch_m : float
        Distance between successive turns, m (> 0). Contest Q1: 0.55.
    """

    pitch_m: float = 0.55

    def __post_init__(self) -> None:
        p = self.pitch_m
        if not (isinstance(p, (int, float, np.floating)) and math.isfinite(p) and p > 0):
            raise ValueError(f"pitch = {p!r} m is invalid; valid range: pitch > 0 (finite)")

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
        s_target = np.asarray(arc_length_m, dtype=float)
        bad = ~np.isfinite(s_target) | (s_target < 0)
        if bad.any():
            value = s_target[bad].flat[0]
            raise ValueError(
                f"arc_length = {value!r} m is invalid; valid range: 0 <= arc_length "
                "(finite): the spiral ends at its centre"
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
