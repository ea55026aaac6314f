r"""Handle speeds from the rigid-bench constraint: exact, no finite differences.

Along a rigid bench both handles have the same velocity component along the bench.
For handles at :math:`\theta_1` (front) and :math:`\theta_2` (rear) of the spiral,
differentiating the chord constraint :math:`F(\theta_1(t), \theta_2(t)) = 0` in time
gives :math:`\dot\theta_2/\dot\theta_1 = -F_{\theta_1}/F_{\theta_2}`, and with
:math:`ds/d\theta = b\sqrt{1+\theta^2}` the ratio of their signed path speeds

.. math:: \frac{\dot s_2}{\dot s_1} = -\frac{F_{\theta_1}}{F_{\theta_2}}
          \frac{\sqrt{1+\theta_2^2}}{\sqrt{1+\theta_1^2}},

the expression ``speed_ratio`` derived in ``dragon_lib.symbolic``. The speeds down the
chain are the head's speed times the running product of these ratios.

Explained in chapter "Deriving the formulas" (``book/03_formulas.md``).
"""

from __future__ import annotations

import numpy as np

from ._vec import dot, norm
from .paths import Spiral
from .symbolic import spiral_functions

__all__ = ["path_rates", "spiral_path_rates", "spiral_velocities"]


def spiral_path_rates(
    theta: np.ndarray, head_rate_m_s: float | np.ndarray, half_angles=None
) -> np.ndarray:
    """Signed path speed ``ds/dt`` of every handle, m/s.

    Parameters
    ----------
    theta : numpy.ndarray, shape (n, n_handles)
        Polar angles of the handles, head first, rad.
    head_rate_m_s : float or numpy.ndarray of shape (n,)
        The head's ``ds/dt``, m/s; negative when coiling in (``theta`` decreasing).
    half_angles : tuple of two numpy.ndarray of shape (n, n_handles - 1), optional
        The sine and cosine of half of every angle step ``theta[:, 1:] - theta[:, :-1]``,
        when the caller has them (``speed_ratio_half`` then needs no sine or cosine).

    Returns
    -------
    numpy.ndarray, shape (n, n_handles)
        ``ds/dt`` of every handle; its absolute value is the handle's speed.
    """
    theta = np.asarray(theta, dtype=float)
    f = spiral_functions()
    if half_angles is None:
        ratio = f.speed_ratio(theta[:, :-1], theta[:, 1:])
    else:
        ratio = f.speed_ratio_half(theta[:, :-1], theta[:, 1:], *half_angles)
    rates = np.empty_like(theta)
    rates[:, 0] = head_rate_m_s
    np.cumprod(ratio, axis=1, out=rates[:, 1:])
    rates[:, 1:] *= rates[:, :1]
    return rates


def spiral_velocities(spiral: Spiral, theta: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Velocity vectors ``ds/dt * unit tangent``, m/s, shape ``theta.shape + (2,)``."""
    return rates[..., None] * spiral.tangent(theta)


def path_rates(tangent: np.ndarray, xy: np.ndarray, head_rate_m_s) -> np.ndarray:
    """Signed path speeds ``ds/dt`` of every handle on a general path, m/s.

    Both handles of a rigid bench have the same velocity component along it:
    ``v_{k+1} T_{k+1} . e = v_k T_k . e`` with ``e`` the unit vector along the bench and
    ``T`` the unit tangents of the path in the direction of travel, so
    ``v_{k+1} = v_k (T_k . e) / (T_{k+1} . e)``. Exact, no finite differences.

    Parameters
    ----------
    tangent : numpy.ndarray, shape (n, n_handles, 2)
        Unit tangents at the handles (direction of travel).
    xy : numpy.ndarray, shape (n, n_handles, 2)
        Handle positions, m.
    head_rate_m_s : float or numpy.ndarray of shape (n,)
        The head's ``ds/dt``, m/s.
    """
    e = xy[:, :-1] - xy[:, 1:]
    e /= norm(e)[..., None]
    ratio = dot(tangent[:, :-1], e) / dot(tangent[:, 1:], e)
    rates = np.empty(xy.shape[:2])
    rates[:, 0] = head_rate_m_s
    np.cumprod(ratio, axis=1, out=rates[:, 1:])
    rates[:, 1:] *= rates[:, :1]
    return rates
