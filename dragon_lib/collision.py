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

Explained in chapter "When coiling in must stop" (``book/05_collision.md``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .dragon import CONTEST_DRAGON, Dragon

__all__ = [
    "CORNERS",
    "EDGES",
    "Boxes",
    "Contact",
    "bench_boxes",
    "bench_outlines",
    "box_separation",
    "bench_pairs",
    "candidate_pairs",
    "clearance",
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
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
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
        raise ValueError(
            f"xy has shape {xy.shape}; valid: (..., {dragon.n_handles}, 2), "
            f"one point per handle of a {dragon.n_benches}-bench dragon"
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
    edges /= np.linalg.norm(edges, axis=-1, keepdims=True)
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
    t = np.clip(np.sum((p - s0) * d, -1) / np.sum(d * d, -1), 0.0, 1.0)
    return np.linalg.norm(p - (s0 + t[..., None] * d), axis=-1)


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
    d = np.linalg.norm(axis, axis=-1)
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
    dc = b.centre - a.centre
    na = np.stack([-a.u[..., 1], a.u[..., 0]], -1)
    nb = np.stack([-b.u[..., 1], b.u[..., 0]], -1)
    uu = np.abs(np.sum(a.u * b.u, -1))  # |u_a.u_b| = |n_a.n_b|
    un = np.abs(np.sum(a.u * nb, -1))  # |u_a.n_b| = |n_a.u_b|
    gaps = (
        np.abs(np.sum(dc * a.u, -1)) - a.half_length - b.half_length * uu - b.half_width * un,
        np.abs(np.sum(dc * na, -1)) - a.half_width - b.half_length * un - b.half_width * uu,
        np.abs(np.sum(dc * b.u, -1)) - b.half_length - a.half_length * uu - a.half_width * un,
        np.abs(np.sum(dc * nb, -1)) - b.half_width - a.half_length * un - a.half_width * uu,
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

    Returns
    -------
    k, i, j : numpy.ndarray of int
        Moment index and bench pair (``i < j - 1``) of every candidate. Every pair left
        out has clearance (and separation) greater than ``margin_m``: a conservative
        broad phase (a k-d tree on the box centres, then the bounding-circle gap).
    """
    from scipy.spatial import cKDTree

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
    p, q = pairs.min(axis=1), pairs.max(axis=1)
    if big.size:
        ordinary = ~np.isin(p % nb, big) & ~np.isin(q % nb, big)
        p, q = p[ordinary], q[ordinary]
        others = np.arange(nb)
        bi, bj = np.meshgrid(big, others, indexing="ij")
        bi, bj = bi.ravel(), bj.ravel()
        keep = (bi != bj) & ~(np.isin(bj, big) & (bj < bi))  # each big-big pair once
        bi, bj = np.minimum(bi[keep], bj[keep]), np.maximum(bi[keep], bj[keep])
        moment = np.repeat(np.arange(n), bi.size) * nb
        p = np.concatenate([p, moment + np.tile(bi, n)])
        q = np.concatenate([q, moment + np.tile(bj, n)])
    flat = radius.reshape(-1)
    gap = np.linalg.norm(centre[p] - centre[q], axis=-1) - flat[p] - flat[q]
    keep = (q - p >= 2) & (gap <= margin_m)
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
        Broad phase: pairs provably further apart than this are not examined.

    Returns
    -------
    value : numpy.ndarray, shape (n,)
        ``min(smallest separation of the examined pairs, margin_m)``, m: negative
        exactly when two benches overlap.
    i, j : numpy.ndarray of int, shape (n,)
        The pair attaining it (``-1`` where no pair comes within ``margin_m``).
    """
    n = boxes.centre.shape[0]
    value = np.full(n, float(margin_m))
    best_i = np.full(n, -1)
    best_j = np.full(n, -1)
    k, i, j = candidate_pairs(boxes, margin_m)
    if k.size:
        s = box_separation(select_boxes(boxes, (k, i)), select_boxes(boxes, (k, j)))
        starts = np.flatnonzero(np.r_[True, k[1:] != k[:-1]])  # k is sorted
        smallest = np.minimum.reduceat(s, starts)
        hit = np.flatnonzero(s == np.repeat(smallest, np.diff(np.r_[starts, s.size])))
        first = hit[np.r_[True, k[hit][1:] != k[hit][:-1]]]  # first pair attaining it
        first = first[s[first] < value[k[first]]]
        value[k[first]], best_i[k[first]], best_j[k[first]] = s[first], i[first], j[first]
    return value, best_i, best_j
