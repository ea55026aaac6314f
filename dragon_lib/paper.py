"""The seed paper's Q1 method, evaluated as written, and the reading behind its tables.

Implements the seed paper's equations (3), (4) and (9)-(15) AS WRITTEN, so that the book
can show what they produce: the head's arc length s(t) = v*sqrt(t) (eq 3); the implicit
head angle theta = theta0 - s/(b*theta) (eq 4, a quadratic in theta, solved exactly here
instead of by Levenberg-Marquardt); bench offsets d_n = 3.41 + (n-1)*2.20 m (eq 10);
s_i = s - d_n, theta_i = theta0 - s_i/b, r_i = b*theta_i (eqs 9, 11-13); speeds from
v_r = -v_head/(2*pi) and v_theta = r*dtheta/dt (eqs 14-15).  None of these reproduces the
paper's printed Tables 1-3 (transcribed below as ``PAPER_TABLE*``).

``reconstructed_*`` is the reading found to lie closest to the printed positions (within
9 mm; see notes/paper_q1_forensics.md and the book's seed-paper chapter):
theta_head = theta0 + v*t/r0 with r0 = b*theta0 (an arc of the circle of radius r0, turned
the WRONG way: counter-clockwise and outward); theta_n = theta_head - 2.20*n/r_head(t)
(n board lengths along the circle of the head's current radius); r = b*theta.  The
printed "tail" row is n = 221.
All lengths in m, angles in rad, times in s, unless a parameter says otherwise.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .validation import check_choice, check_number, check_with

__all__ = [
    "PITCH_M",
    "B_M",
    "THETA0_RAD",
    "R0_M",
    "PAPER_B_CM",
    "PAPER_R0_CM",
    "PAPER_TIMES_S",
    "PAPER_TABLE1_SPEEDS",
    "PAPER_TABLE2_POSITIONS",
    "PAPER_TABLE3",
    "PAPER_ROW_INDEX",
    "paper_head_arc_length",
    "paper_head_theta",
    "paper_eq4_max_arc_length",
    "paper_body_offsets",
    "paper_handle_polar",
    "paper_positions",
    "paper_speeds",
    "reconstructed_theta",
    "reconstructed_positions",
    "reconstructed_speeds",
]

PITCH_M = 0.55
B_M = PITCH_M / (2 * np.pi)  # eq (7): b = p / (2 pi) = 0.0875352 m/rad
THETA0_RAD = 32 * np.pi  # section 2.2.2: 16th turn, on the +x axis
R0_M = B_M * THETA0_RAD  # 8.8 m exactly
PAPER_B_CM = 8.75  # eq (7) as printed (rounded)
PAPER_R0_CM = 897.65  # section 2.2.2 as printed; b*theta0 is 880 cm (8.75*32*pi = 879.65)
PAPER_TIMES_S = (0.0, 120.0, 240.0, 300.0)
# Printed values, transcribed.  Table 1 ("Location information") holds speeds, m/s.
PAPER_TABLE1_SPEEDS = {
    "head": (1.0, 1.0, 1.0, 1.0),
    "body 1": (1.00, 1.13, 1.26, 1.33),
    "body 101": (0.93, 1.08, 1.23, 1.31),
    "body 201": (0.74, 0.96, 1.14, 1.23),
    "tail": (0.69, 0.92, 1.12, 1.21),
}
# Table 2 ("Speed information") holds positions (x, y) in m at PAPER_TIMES_S.
PAPER_TABLE2_POSITIONS = {
    "head": ((8.8, 0.003), (4.802, 8.763), (-6.026, 9.423), (-10.521, 5.310)),
    "body 101": ((6.550, -0.769), (-5.451, -5.919), (4.048, 8.540), (-9.020, 4.610)),
    "body 201": ((4.394, 0.069), (4.245, 4.409), (7.350, 2.372), (-8.140, 2.446)),
    "tail": ((1.068, 3.816), (-5.153, 2.530), (-6.558, 3.410), (5.182, -6.323)),
}
# Table 3 (state when coiling in must stop): (x m, y m, v m/s).
PAPER_TABLE3 = {
    "head": (-10.529, 5.306, 1.0),
    "body 1": (-9.345, 7.151, 0.023),
    "body 101": (-9.021, 4.618, 0.101),
    "body 201": (-8.139, 2.450, 0.186),
    "tail": (5.176, -6.319, 0.189),
}
# Bench index n of each printed row in the reconstructed reading (offset 2.20*n m).
PAPER_ROW_INDEX = {"head": 0, "body 1": 1, "body 101": 101, "body 201": 201, "tail": 221}


def _times(t_s: ArrayLike) -> NDArray[np.float64]:
    """``t_s`` as a float array, every element checked: ``t_s >= 0`` s, finite."""
    t = np.asarray(t_s, dtype=float)
    for value in t[~(np.isfinite(t) & (t >= 0))].flat[:1]:  # the first bad one raises
        check_number("t_s", float(value), "s", low=0.0)
    return t


def _is_index(k: float) -> bool:
    return k >= 0 and k == round(k)


def _indices(n: ArrayLike) -> NDArray[np.float64]:
    """``n`` as a float array, every element checked: an integer >= 0 (0 = the head)."""
    k = np.asarray(n, dtype=float)
    for value in k[~(np.isfinite(k) & (k >= 0) & (k == np.round(k)))].flat[:1]:
        check_with("n", float(value), "integer n >= 0 (0 = head)", _is_index)
    return k


def paper_head_arc_length(t_s: ArrayLike, v: float = 1.0, sqrt_time: bool = True) -> NDArray:
    """Head's arc length travelled, eq (3): ``s = v*sqrt(t)`` (or ``v*t`` if not literal).

    Parameters
    ----------
    t_s : array_like
        Time, s (>= 0).
    v : float
        Head speed, length unit per s (1 for m/s, 100 for cm/s).
    sqrt_time : bool
        True: eq (3) as printed; False: ``s = v*t`` (as in the paper's own eq 8).

    Returns
    -------
    ndarray
        Arc length, in the length unit of ``v``.
    """
    t = _times(t_s)
    return v * np.sqrt(t) if sqrt_time else v * t


def paper_eq4_max_arc_length(b: float = B_M, theta0: float = THETA0_RAD) -> float:
    """Largest arc length for which eq (4) has a real root: ``b*theta0**2/4`` (221.2 m)."""
    return b * theta0**2 / 4


def paper_head_theta(
    t_s: ArrayLike,
    v: float = 1.0,
    b: float = B_M,
    theta0: float = THETA0_RAD,
    sqrt_time: bool = True,
) -> NDArray:
    """Head polar angle from eq (4), ``theta = theta0 - s/(b*theta)``, solved exactly.

    Eq (4) is ``theta**2 - theta0*theta + s/b = 0``; the root near ``theta0`` is
    ``(theta0 + sqrt(theta0**2 - 4*s/b))/2`` (the other root, near 0, is spurious).

    Parameters
    ----------
    t_s : array_like
        Time, s (>= 0).
    v, b : float
        Head speed (length/s) and pitch coefficient (length/rad), same length unit.
    theta0 : float
        Initial polar angle, rad.
    sqrt_time : bool
        Passed to :func:`paper_head_arc_length`.

    Returns
    -------
    ndarray
        Polar angle, rad; NaN where ``s > b*theta0**2/4`` (no real root).
    """
    disc = theta0**2 - 4 * paper_head_arc_length(t_s, v, sqrt_time) / b
    with np.errstate(invalid="ignore"):
        return np.where(disc >= 0, (theta0 + np.sqrt(disc)) / 2, np.nan)


def paper_body_offsets(n: ArrayLike, head_board: float = 3.41, body_board: float = 2.20) -> NDArray:
    """Distance from the head to body section n, eq (10): ``341 + (n-1)*220`` cm, in m.

    ``n = 0`` denotes the head itself (offset 0).  Board lengths in m; note eq (10) uses
    board lengths, not the handle spacings 2.86 m and 1.65 m.
    """
    k = _indices(n)
    return np.where(k > 0, head_board + (k - 1) * body_board, 0.0)


def paper_handle_polar(
    t_s: ArrayLike,
    n: ArrayLike,
    v: float = 1.0,
    b: float = B_M,
    theta0: float = THETA0_RAD,
    sqrt_time: bool = True,
    offsets: ArrayLike | None = None,
) -> tuple[NDArray, NDArray]:
    """Polar coordinates of section n by eqs (9), (11)-(13), as written.

    ``s_i = s(t) - d_n``, ``theta_i = theta0 - s_i/b`` (an arc of a circle of radius b),
    ``r_i = b*theta_i`` (hence ``r_i = b*theta0 - s_i``: the radius falls one-for-one
    with arc length and turns negative once ``s_i > b*theta0``).

    Parameters
    ----------
    t_s, n : array_like
        Time, s (>= 0), and section index (0 = head); broadcast together.
    v, b, theta0, sqrt_time
        As in :func:`paper_head_theta` (``v`` and ``b`` in m-based units here, because
        ``d_n`` is in m unless ``offsets`` is given).
    offsets : array_like, optional
        Overrides ``d_n`` (same length unit as ``v`` and ``b``).

    Returns
    -------
    r, theta : ndarray
        Polar radius (length unit of ``b``) and angle, rad.
    """
    d = paper_body_offsets(n) if offsets is None else np.asarray(offsets, dtype=float)
    theta = theta0 - (paper_head_arc_length(t_s, v, sqrt_time) - d) / b
    return b * theta, theta


def paper_positions(r: ArrayLike, theta: ArrayLike, clockwise: bool = False) -> NDArray:
    """Cartesian position ``(r cos theta, r sin theta)``; ``clockwise`` negates y. Shape (..., 2)."""
    r, theta = np.broadcast_arrays(np.asarray(r, float), np.asarray(theta, float))
    y = -r * np.sin(theta) if clockwise else r * np.sin(theta)
    return np.stack([r * np.cos(theta), y], axis=-1)


def paper_speeds(
    r: ArrayLike, dtheta_dt: ArrayLike, v_head: float = 1.0, radial: str = "eq14", b: float = B_M
) -> NDArray:
    """Speed from eqs (14)-(15): ``hypot(v_r, r*dtheta/dt)``.

    ``radial="eq14"`` uses eq (14) as printed, ``v_r = -v_head/(2*pi)`` (0.159 m/s for any
    handle, at any time); ``radial="kinematic"`` uses ``v_r = b*dtheta/dt``, the true
    radial speed on ``r = b*theta``.  ``r`` in m, ``dtheta_dt`` in rad/s; returns m/s.
    """
    check_choice("radial", radial, ("eq14", "kinematic"))
    w = np.asarray(dtheta_dt, dtype=float)
    v_r = -v_head / (2 * np.pi) if radial == "eq14" else b * w
    return np.hypot(v_r, np.asarray(r, dtype=float) * w)


def reconstructed_theta(
    t_s: ArrayLike,
    n: ArrayLike,
    v: float = 1.0,
    b: float = B_M,
    theta0: float = THETA0_RAD,
    board: float = 2.20,
) -> NDArray:
    """Polar angle, rad, in the reading closest to the printed tables (see module docstring).

    ``theta_head = theta0 + v*t/(b*theta0)``; ``theta_n = theta_head - board*n/(b*theta_head)``.
    ``t_s`` in s (>= 0), ``n`` bench index (0 = head), ``v`` m/s, ``b`` m/rad, ``board`` m.
    """
    theta_head = theta0 + v * _times(t_s) / (b * theta0)
    return theta_head - board * _indices(n) / (b * theta_head)


def reconstructed_positions(t_s: ArrayLike, n: ArrayLike, b: float = B_M, **kw: float) -> NDArray:
    """Positions ``(b*theta cos theta, b*theta sin theta)``, m, shape (..., 2), of that reading."""
    theta = reconstructed_theta(t_s, n, b=b, **kw)
    return paper_positions(b * theta, theta)


def reconstructed_speeds(
    t_s: ArrayLike,
    n: ArrayLike,
    v: float = 1.0,
    b: float = B_M,
    theta0: float = THETA0_RAD,
    board: float = 2.20,
) -> NDArray:
    """Exact speed, m/s, of that reading: ``dtheta/dt * sqrt(r**2 + b**2)``.

    ``dtheta_n/dt = (v/r0) * (1 + board*n/(b*theta_head**2))``; every handle, the head
    included, speeds up as it moves outward (the head reaches 1.34 m/s at 300 s).
    """
    theta_head = theta0 + v * _times(t_s) / (b * theta0)
    w = v / (b * theta0) * (1 + board * _indices(n) / (b * theta_head**2))
    theta = reconstructed_theta(t_s, n, v, b, theta0, board)
    return paper_speeds(b * theta, w, radial="kinematic", b=b)
