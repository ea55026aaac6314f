r"""Benches as rectangles, and a signed clearance between two of them.

Bench ``i`` joins handle ``i`` (front, :math:`P_i`) and handle ``i + 1`` (rear,
:math:`P_{i+1}`). With the unit axis :math:`u = (P_i - P_{i+1}) / |P_i - P_{i+1}|`, its
normal :math:`n = (-u_y, u_x)`, the hole offset :math:`a` and the width :math:`w`, its
corners are

.. math:: P_i + a u \pm \tfrac{w}{2} n, \qquad P_{i+1} - a u \mp \tfrac{w}{2} n

(front-left, front-right, rear-right, rear-left, "left" seen in the direction of travel).

The **clearance** of two rectangles :math:`A, B` is their signed distance: the
Euclidean distance between them when they are apart, and minus the penetration depth
when they overlap. For convex polygons the penetration depth is the smallest overlap of
their projections on the four edge normals (the separating-axis theorem), so

.. math:: c(A, B) = \begin{cases} \operatorname{dist}(A, B) & s > 0 \\ s & s \le 0
          \end{cases}, \qquad
          s = \max_{k \in \text{edge normals}} \operatorname{gap}_k(A, B),

where :math:`\operatorname{gap}_k` is the gap between the two projections on normal
:math:`k` (negative when they overlap). :math:`c` is continuous in the corners, hence in
time and pitch, positive exactly when the benches are apart and zero at first contact,
so contact moments are roots of :math:`c`. At contact, the normal attaining :math:`s`
names the edge that is touched and the extreme corner of the other bench the corner
that touches it.

Where two rectangles come closest (:func:`closest_points`: the segment whose length is
:math:`|c|`) and the small configurations that picture the model (:func:`adjacent_pair`,
:func:`closing_pair`, :func:`broad_phase_pair`) live here too, so that a figure only draws
them (``dragon_lib.viz.collision``).

Explained in chapter "When coiling in must stop" (``book/05_collision.md``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._vec import dot, norm
from .dragon import CONTEST_DRAGON, Dragon
from .validation import check_number, check_positive, invalid

__all__ = [
    "CORNERS",
    "EDGES",
    "AdjacentPair",
    "BroadPhasePair",
    "Boxes",
    "Contact",
    "adjacent_pair",
    "bench_boxes",
    "bench_outlines",
    "bench_rectangle",
    "bounding_radius",
    "box_separation",
    "bench_pairs",
    "broad_phase_pair",
    "candidate_pairs",
    "clearance",
    "closest_points",
    "closing_pair",
    "contact_features",
    "min_separation",
    "select_boxes",
    "separation",
]

CORNERS = ("front-left", "front-right", "rear-right", "rear-left")
"""Corner names, in the order :func:`bench_outlines` returns them."""
EDGES = ("front end", "right side", "rear end", "left side")
"""Edge ``k`` runs from corner ``k`` to corner ``k + 1`` (mod 4)."""


def outlines(front: np.ndarray, rear: np.ndarray, hole_offset_m: float, width_m: float):
    """Corners (..., 4, 2) of rectangles with handle centres ``front`` and ``rear`` (..., 2)."""
    axis = front - rear
    u = axis / norm(axis)[..., None]
    n = np.stack([-u[..., 1], u[..., 0]], axis=-1)
    tip, tail, half = front + hole_offset_m * u, rear - hole_offset_m * u, 0.5 * width_m * n
    return np.stack([tip + half, tip - half, tail - half, tail + half], axis=-2)


def bench_outlines(xy: np.ndarray, dragon: Dragon = CONTEST_DRAGON) -> np.ndarray:
    """Corners of every bench rectangle, from the handle centres.

    Parameters
    ----------
    xy : numpy.ndarray, shape (..., n_handles, 2)
        Handle centres, m, in chain order (handle 0 the head's front handle); any
        leading axes (time, pitch, ...) are carried through.
    dragon : Dragon
        Supplies ``hole_offset_m`` (how far a board reaches beyond a handle centre
        along its axis) and ``width_m``.

    Returns
    -------
    numpy.ndarray, shape (..., n_benches, 4, 2)
        Corners, m, in the order of :data:`CORNERS` (a closed polygon when joined in
        order). Bench ``i`` spans handles ``i`` and ``i + 1``.

    Raises
    ------
    ValueError
        If ``xy`` does not have ``dragon.n_handles`` points of two coordinates.

    Notes
    -----
    The long side is the actual handle distance plus ``2 * hole_offset_m``; it equals
    the board length when the handles keep their spacing. Explained in chapters "The
    problem" (``book/02_problem.md``) and "When coiling in must stop".
    """
    xy = np.asarray(xy, dtype=float)
    if xy.ndim < 2 or xy.shape[-2:] != (dragon.n_handles, 2):
        raise invalid(
            "xy.shape",
            xy.shape,
            f"(..., {dragon.n_handles}, 2), one point per handle of a "
            f"{dragon.n_benches}-bench dragon",
        )
    return outlines(xy[..., :-1, :], xy[..., 1:, :], dragon.hole_offset_m, dragon.width_m)


def bench_pairs(n_benches: int) -> tuple[np.ndarray, np.ndarray]:
    """Every pair ``(i, j)``, ``i < j - 1``, of benches that do not share a handle."""
    i, j = np.triu_indices(n_benches, k=2)
    return i, j


def _normals(corners: np.ndarray) -> np.ndarray:
    """Unit outward normals (..., 2, 2) of edges 0 (front end) and 1 (right side)."""
    edges = np.stack(
        [corners[..., 1, :] - corners[..., 0, :], corners[..., 2, :] - corners[..., 1, :]], -2
    )
    edges /= norm(edges)[..., None]
    return np.stack([-edges[..., 1], edges[..., 0]], axis=-1)  # left of a clockwise edge


def _separation(a: np.ndarray, b: np.ndarray):
    """Gaps on the four edge normals (..., 4): a's two normals, then b's two."""
    axes = np.concatenate([_normals(a), _normals(b)], axis=-2)  # (..., 4, 2)
    pa = np.einsum("...cx,...kx->...kc", a, axes)  # (..., 4 axes, 4 corners)
    pb = np.einsum("...cx,...kx->...kc", b, axes)
    gap_ab = pb.min(-1) - pa.max(-1)  # b beyond a along +axis
    gap_ba = pa.min(-1) - pb.max(-1)  # b beyond a along -axis
    return np.maximum(gap_ab, gap_ba), gap_ab >= gap_ba, axes, pa, pb


def _point_segment_distance(p: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> np.ndarray:
    d = s1 - s0
    t = np.clip(dot(p - s0, d) / dot(d, d), 0.0, 1.0)
    return norm(p - (s0 + t[..., None] * d))


def _polygon_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance between disjoint convex quadrilaterals (..., 4, 2): a corner to an edge."""
    best = np.full(a.shape[:-2], np.inf)
    for p, q in ((a, b), (b, a)):
        s0, s1 = q, np.roll(q, -1, axis=-2)  # the four edges of q
        for c in range(4):
            corner = p[..., c : c + 1, :]
            best = np.minimum(best, _point_segment_distance(corner, s0, s1).min(-1))
    return best


def clearance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Signed clearance of rectangles ``a`` and ``b`` (corners (..., 4, 2)), m.

    Positive: the distance between them. Zero: touching. Negative: minus the depth by
    which they overlap (the shortest translation that separates them). See the module
    docstring; continuous in the corners.
    """
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    s = np.asarray(_separation(a, b)[0].max(-1))
    apart = s > 0
    if not apart.any():
        return s
    out = s.copy()
    out[apart] = _polygon_distance(a[apart], b[apart])
    return out


class Contact(NamedTuple):
    """Which feature of which bench meets which: ``corner_bench``'s ``corner`` meets
    ``edge_bench``'s ``edge`` (names from :data:`CORNERS` and :data:`EDGES`)."""

    corner_bench: int
    corner: str
    edge_bench: int
    edge: str


def contact_features(a: np.ndarray, b: np.ndarray, i: int, j: int) -> Contact:
    """The corner and edge that touch, for benches ``i`` (corners ``a``) and ``j`` (``b``).

    Meaningful at (or very near) a contact, where the separating axis that attains the
    clearance is the normal of the touched edge.
    """
    gaps, b_ahead, _, pa, pb = _separation(np.asarray(a, float), np.asarray(b, float))
    k = int(np.argmax(gaps))
    edge_of_a = k < 2
    # the touched edge's outward normal points at the other bench
    if edge_of_a:
        edge = k if b_ahead[k] else k + 2
        corner = int(np.argmin(pb[k]) if b_ahead[k] else np.argmax(pb[k]))
        return Contact(j, CORNERS[corner], i, EDGES[edge])
    edge = (k - 2) if not b_ahead[k] else (k - 2) + 2
    corner = int(np.argmax(pa[k]) if b_ahead[k] else np.argmin(pa[k]))
    return Contact(i, CORNERS[corner], j, EDGES[edge])


# --- where two rectangles come closest ------------------------------------------------------


def _foot(p: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> np.ndarray:
    """The point of segment ``s0 s1`` nearest to ``p`` (all (2,), m)."""
    d = s1 - s0
    t = float(np.clip(np.dot(p - s0, d) / np.dot(d, d), 0.0, 1.0))
    return s0 + t * d


def closest_points(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where two rectangles come closest, or where one penetrates the other.

    Parameters
    ----------
    a, b : numpy.ndarray, shape (4, 2)
        Corners of two rectangles, m (as from :func:`bench_outlines`).

    Returns
    -------
    p, q : numpy.ndarray, shape (2,)
        Apart: the closest points, ``p`` on ``a`` and ``q`` on ``b``, with ``|p - q|``
        equal to :func:`clearance` (a corner of one and its foot on an edge of the other,
        the pair of the four corners against the four edges that is closest). Overlapping:
        the corner that penetrates deepest (by :func:`contact_features`) and its foot on
        the edge it crosses, whose distance is the penetration depth when the corner
        crosses that edge alone; ``p`` always lies on (or in) ``a``.

    Notes
    -----
    The segment ``p q`` is what chapter "When coiling in must stop"
    (``book/05_collision.md``) draws as the clearance of two benches.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    if float(clearance(a, b)) > 0:
        best = (math.inf, None, None)
        for p_poly, q_poly, swap in ((a, b, False), (b, a, True)):
            for corner in p_poly:
                for k in range(4):
                    foot = _foot(corner, q_poly[k], q_poly[(k + 1) % 4])
                    d = float(np.linalg.norm(corner - foot))
                    if d < best[0]:
                        best = (d, foot, corner) if swap else (d, corner, foot)
        return best[1], best[2]
    contact = contact_features(a, b, 0, 1)
    corner_poly, edge_poly = (a, b) if contact.corner_bench == 0 else (b, a)
    corner = corner_poly[CORNERS.index(contact.corner)]
    k = EDGES.index(contact.edge)
    foot = _foot(corner, edge_poly[k], edge_poly[(k + 1) % 4])
    return (corner, foot) if contact.corner_bench == 0 else (foot, corner)


class Boxes(NamedTuple):
    """Bench rectangles as oriented boxes: centre (..., 2), unit axis ``u`` (..., 2),
    half-length (...,) and half-width (...,), m."""

    centre: np.ndarray
    u: np.ndarray
    half_length: np.ndarray
    half_width: np.ndarray


def bench_boxes(xy: np.ndarray, dragon: Dragon = CONTEST_DRAGON) -> Boxes:
    """Every bench as an oriented box, from handle centres ``xy`` (..., n_handles, 2).

    The box of bench ``i`` is centred midway between its handles (the board reaches
    ``hole_offset_m`` beyond each), along ``u = (P_i - P_{i+1}) / d``: the same rectangle
    as :func:`bench_outlines`.
    """
    xy = np.asarray(xy, dtype=float)
    front, rear = xy[..., :-1, :], xy[..., 1:, :]
    axis = front - rear
    d = norm(axis)
    half_length = 0.5 * d + dragon.hole_offset_m
    half_width = np.full_like(d, 0.5 * dragon.width_m)
    return Boxes(0.5 * (front + rear), axis / d[..., None], half_length, half_width)


def box_separation(a: Boxes, b: Boxes) -> np.ndarray:
    """Separating-axis value of two sets of oriented boxes (broadcast together), m.

    On a unit axis ``e`` a box of centre ``c``, axis ``u``, half-sizes ``h, w`` projects
    to ``c.e +- (h |u.e| + w |n.e|)``; the gap of two boxes on ``e`` is
    ``|(c_b - c_a).e| - r_a(e) - r_b(e)``. The value is the largest gap over the four
    axes ``u_a, n_a, u_b, n_b``: positive exactly when the boxes are apart, zero when
    they touch, minus the penetration depth when they overlap (see :func:`separation`).
    """
    # in components (n = J u = (-u_y, u_x)), each dot product summed x then y
    ax, ay, bx, by = a.u[..., 0], a.u[..., 1], b.u[..., 0], b.u[..., 1]
    dx = b.centre[..., 0] - a.centre[..., 0]
    dy = b.centre[..., 1] - a.centre[..., 1]
    uu = np.abs(ax * bx + ay * by)  # |u_a.u_b| = |n_a.n_b|
    un = np.abs(ax * -by + ay * bx)  # |u_a.n_b| = |n_a.u_b|
    gaps = (
        np.abs(dx * ax + dy * ay) - a.half_length - b.half_length * uu - b.half_width * un,
        np.abs(dx * -ay + dy * ax) - a.half_width - b.half_length * un - b.half_width * uu,
        np.abs(dx * bx + dy * by) - b.half_length - a.half_length * uu - a.half_width * un,
        np.abs(dx * -by + dy * bx) - b.half_width - a.half_length * un - a.half_width * uu,
    )
    return np.maximum(np.maximum(gaps[0], gaps[1]), np.maximum(gaps[2], gaps[3]))


def separation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Separating-axis value ``s`` of rectangles ``a`` and ``b`` (corners (..., 4, 2)), m.

    ``s > 0`` exactly when they are apart, ``s = 0`` when they touch, and ``-s`` is the
    penetration depth when they overlap; apart, ``0 < s <= clearance``. Continuous, with
    the same sign and roots as :func:`clearance`; :func:`box_separation` computes the
    same value from oriented boxes, faster.
    """
    return _separation(np.asarray(a, float), np.asarray(b, float))[0].max(-1)


def select_boxes(boxes: Boxes, index) -> Boxes:
    """The boxes at ``index`` (any numpy index into the leading axes of every field)."""
    return Boxes(*(field[index] for field in boxes))


def candidate_pairs(boxes: Boxes, margin_m: float):
    """Non-adjacent bench pairs whose bounding circles are within ``margin_m``, per moment.

    Parameters
    ----------
    boxes : Boxes
        Bench boxes with fields of shape (n, n_benches, ...) (:func:`bench_boxes`).
    margin_m : float
        How close two bounding circles may come for the pair to be kept, m (>= 0).

    Returns
    -------
    k, i, j : numpy.ndarray of int
        Moment index and bench pair (``i < j - 1``) of every candidate. Every pair left
        out has clearance (and separation) greater than ``margin_m``: a conservative
        broad phase (a k-d tree on the box centres, then the bounding-circle gap).

    Raises
    ------
    ValueError
        If ``margin_m`` is negative or not a finite number.
    """
    from scipy.spatial import cKDTree

    margin_m = check_number("margin_m", margin_m, "m", low=0.0)
    n, nb = boxes.centre.shape[:2]
    centre = boxes.centre.reshape(-1, 2)
    radius = np.hypot(boxes.half_length, boxes.half_width)  # (n, nb), bounding circles
    # Outsize benches (a head longer than the body benches) are paired with every other
    # bench directly; the k-d tree handles the rest with a reach fitted to them.
    largest = radius.max(axis=0)
    typical = float(np.median(largest))
    big = np.flatnonzero(largest > typical * (1 + 1e-12))
    reach = 2 * typical + margin_m
    # One tree for all moments: a third coordinate keeps different moments out of reach.
    span = float(np.ptp(centre, axis=0).max()) + 2 * reach
    points = np.column_stack([centre, np.repeat(np.arange(n) * span, nb)])
    pairs = cKDTree(points).query_pairs(reach, output_type="ndarray")
    p, q = pairs[:, 0], pairs[:, 1]  # p < q (query_pairs)
    keep = q - p >= 2  # a bench and its neighbours share a handle: never a collision pair
    p, q = p[keep], q[keep]
    if big.size:
        is_big = np.zeros(nb, dtype=bool)
        is_big[big] = True
        ordinary = ~is_big[p % nb] & ~is_big[q % nb]
        p, q = p[ordinary], q[ordinary]
        others = np.arange(nb)
        bi, bj = np.meshgrid(big, others, indexing="ij")
        bi, bj = bi.ravel(), bj.ravel()
        keep = (bi != bj) & ~(is_big[bj] & (bj < bi)) & (np.abs(bi - bj) >= 2)  # big-big once
        bi, bj = np.minimum(bi[keep], bj[keep]), np.maximum(bi[keep], bj[keep])
        moment = np.repeat(np.arange(n), bi.size) * nb
        p = np.concatenate([p, moment + np.tile(bi, n)])
        q = np.concatenate([q, moment + np.tile(bj, n)])
    flat = radius.reshape(-1)
    cx, cy = centre[:, 0].copy(), centre[:, 1].copy()  # contiguous: faster gathers
    dx, dy = cx[p] - cx[q], cy[p] - cy[q]
    reach_pq = flat[p] + flat[q] + margin_m  # the bounding circles' gap <= margin_m:
    keep = dx * dx + dy * dy <= reach_pq * reach_pq  # |dx| <= r_p + r_q + margin
    p, q = p[keep], q[keep]
    order = np.argsort(p // nb, kind="stable")  # by moment
    p, q = p[order], q[order]
    return p // nb, p % nb, q % nb


def min_separation(
    boxes: Boxes, margin_m: float = 0.5
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Smallest separation over all non-adjacent bench pairs at each moment.

    Parameters
    ----------
    boxes : Boxes
        Bench boxes with fields of shape (n, n_benches, ...) (:func:`bench_boxes`).
    margin_m : float
        Broad phase: pairs provably further apart than this are not examined, m (>= 0).

    Returns
    -------
    value : numpy.ndarray, shape (n,)
        ``min(smallest separation of the examined pairs, margin_m)``, m: negative
        exactly when two benches overlap.
    i, j : numpy.ndarray of int, shape (n,)
        The pair attaining it (``-1`` where no pair comes within ``margin_m``).

    Raises
    ------
    ValueError
        If ``margin_m`` is negative or not a finite number.
    """
    margin_m = check_number("margin_m", margin_m, "m", low=0.0)
    n = boxes.centre.shape[0]
    value = np.full(n, float(margin_m))
    best_i = np.full(n, -1)
    best_j = np.full(n, -1)
    k, i, j = candidate_pairs(boxes, margin_m)
    if k.size:
        flat = Boxes(*(f.reshape(n * f.shape[1], *f.shape[2:]) for f in boxes))
        nb = boxes.centre.shape[1]
        s = box_separation(select_boxes(flat, k * nb + i), select_boxes(flat, k * nb + j))
        starts = np.flatnonzero(np.r_[True, k[1:] != k[:-1]])  # k is sorted
        smallest = np.minimum.reduceat(s, starts)
        hit = np.flatnonzero(s == np.repeat(smallest, np.diff(np.r_[starts, s.size])))
        first = hit[np.r_[True, k[hit][1:] != k[hit][:-1]]]  # first pair attaining it
        first = first[s[first] < value[k[first]]]
        value[k[first]], best_i[k[first]], best_j[k[first]] = s[first], i[first], j[first]
    return value, best_i, best_j


# --- the configurations that picture the model ----------------------------------------------


def bench_rectangle(front, rear, dragon: Dragon = CONTEST_DRAGON) -> np.ndarray:
    """Corners (4, 2) of one of ``dragon``'s boards with handle centres ``front`` and ``rear``.

    Parameters
    ----------
    front, rear : array_like, shape (2,)
        The two handle centres, m (any distance apart).
    dragon : Dragon
        Supplies ``hole_offset_m`` and ``width_m``.

    Returns
    -------
    numpy.ndarray, shape (4, 2)
        Corners, m, in the order of :data:`CORNERS`, as :func:`bench_outlines` gives them.
    """
    return outlines(
        np.asarray(front, float), np.asarray(rear, float), dragon.hole_offset_m, dragon.width_m
    )


def bounding_radius(dragon: Dragon = CONTEST_DRAGON) -> float:
    """Radius of a body bench's bounding circle, m: ``hypot(d / 2 + a, w / 2)``.

    The circle centred midway between the two handles (``d`` apart, the body spacing) that
    passes through the four corners; :func:`candidate_pairs` compares these circles.
    """
    return math.hypot(
        0.5 * float(dragon.spacings_m[-1]) + dragon.hole_offset_m, 0.5 * dragon.width_m
    )


def _along(start, angle_deg: float, length_m: float) -> np.ndarray:
    """The point ``length_m`` from ``start`` in direction ``angle_deg`` (degrees), m."""
    a = math.radians(angle_deg)
    return np.asarray(start, float) + length_m * np.array([math.cos(a), math.sin(a)])


class AdjacentPair(NamedTuple):
    """Two adjacent body benches around their shared handle: corners (4, 2) of the one ahead
    and of the one behind, and the three handle centres (3, 2), m (ahead, shared, behind)."""

    ahead: np.ndarray
    behind: np.ndarray
    handles: np.ndarray


def adjacent_pair(dragon: Dragon = CONTEST_DRAGON, *, turn_deg: float = 200.0) -> AdjacentPair:
    """Two adjacent body benches sharing the handle at the origin, the one ahead along +x.

    Parameters
    ----------
    dragon : Dragon
        Supplies the body spacing, hole offset and width.
    turn_deg : float
        Direction from the shared handle to the rear handle of the bench behind, degrees.

    Returns
    -------
    AdjacentPair
        Their boards overlap around the shared handle by construction; such a pair is
        never tested. Pictured in chapter "When coiling in must stop"
        (``book/05_collision.md``).
    """
    turn_deg = check_number("turn_deg", turn_deg, "deg")
    d = float(dragon.spacings_m[-1])
    shared = np.zeros(2)
    ahead, behind = _along(shared, 0, d), _along(shared, turn_deg, d)
    return AdjacentPair(
        bench_rectangle(ahead, shared, dragon),
        bench_rectangle(shared, behind, dragon),
        np.stack([ahead, shared, behind]),
    )


def closing_pair(
    gap_m: float, dragon: Dragon = CONTEST_DRAGON, *, tilt_deg: float = 14.0
) -> tuple[np.ndarray, np.ndarray]:
    """A bench and a tilted bench of the next turn closing on it corner first, ``gap_m`` apart.

    Bench ``a`` runs from its rear handle at the origin to its front handle at ``(d, 0)``
    (``d`` the body spacing), so its right side is the line ``y = -w/2``. Bench ``b``
    points at ``tilt_deg`` to the x-axis, below ``a``, with its front-left corner at
    ``(0.55 d, -w/2 - gap_m)``: that corner is the point of ``b`` nearest to ``a``.

    Parameters
    ----------
    gap_m : float
        How far the corner is below ``a``'s right side, m: positive apart, negative
        overlapping (finite, ``|gap_m| < w``).
    dragon : Dragon
        Supplies the body spacing, hole offset and width.
    tilt_deg : float
        Direction of ``b``'s axis, degrees (``0 < tilt_deg < 90``).

    Returns
    -------
    a, b : numpy.ndarray, shape (4, 2)
        Corners, m. Their :func:`clearance` is ``gap_m``: the distance apart, or minus
        the penetration depth. Pictured in chapter "When coiling in must stop"
        (``book/05_collision.md``).
    """
    d = float(dragon.spacings_m[-1])
    a_off, half_w = dragon.hole_offset_m, 0.5 * dragon.width_m
    gap_m = check_number(
        "gap_m", gap_m, "m", low=-dragon.width_m, high=dragon.width_m, low_open=True, high_open=True
    )
    tilt = check_number(
        "tilt_deg", tilt_deg, "deg", low=0.0, high=90.0, low_open=True, high_open=True
    )
    a = bench_rectangle(_along((0, 0), 0, d), (0, 0), dragon)  # right side: y = -w/2
    u = _along((0, 0), tilt, 1.0)
    n = np.array([-u[1], u[0]])
    corner = np.array([0.55 * d, -half_w - gap_m])  # b's front-left corner
    front = corner - a_off * u - half_w * n
    return a, bench_rectangle(front, front - d * u, dragon)


class BroadPhasePair(NamedTuple):
    """Two body benches whose bounding circles are apart: corners ``a``, ``b`` (4, 2) and
    circle centres ``centre_a``, ``centre_b`` (2,), m; the circles' radius
    (:func:`bounding_radius`) and the gap between the circles, m."""

    a: np.ndarray
    b: np.ndarray
    centre_a: np.ndarray
    centre_b: np.ndarray
    radius_m: float
    gap_m: float


def broad_phase_pair(
    dragon: Dragon = CONTEST_DRAGON, *, margin_m: float = 0.1, direction_rad: float = -0.2
) -> BroadPhasePair:
    """Two benches whose bounding circles are ``4 margin_m`` apart: a pair the broad phase skips.

    Bench ``a`` is the one of :func:`closing_pair`; bench ``b`` lies in direction
    ``direction_rad`` from ``a``'s centre, turned by 20 degrees to it.

    Parameters
    ----------
    dragon : Dragon
        Supplies the body spacing, hole offset and width.
    margin_m : float
        The broad phase's margin, m (> 0).
    direction_rad : float
        Direction from ``a``'s centre to ``b``'s, rad.

    Returns
    -------
    BroadPhasePair
        The two boards, their circles' centres and radius, and the gap between the
        circles (``4 margin_m``, more than the margin: :func:`candidate_pairs` leaves the
        pair out, and the boards are further apart than their circles). Pictured in
        chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    margin_m = check_positive("margin_m", margin_m, "m")
    angle = check_number("direction_rad", direction_rad, "rad")
    d = float(dragon.spacings_m[-1])
    rho = bounding_radius(dragon)
    a = bench_rectangle(_along((0, 0), 0, d), (0, 0), dragon)
    ca = a.mean(axis=0)
    cb = ca + (2 * rho + 4 * margin_m) * np.array([math.cos(angle), math.sin(angle)])
    b = bench_rectangle(_along(cb, 20, 0.5 * d), _along(cb, 200, 0.5 * d), dragon)
    gap = float(np.linalg.norm(cb - ca)) - 2 * rho
    return BroadPhasePair(a, b, ca, cb, rho, gap)
