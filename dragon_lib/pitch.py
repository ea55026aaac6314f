r"""Question 3: the smallest pitch with which the head can coil in to the U-turn disc.

For a pitch :math:`p` the head's front handle coils in along :math:`r = b\theta`,
:math:`b = p / 2\pi`, from turn ``start_turn`` to the circle :math:`r = R` (the U-turn
disc's boundary). The pitch is **feasible** when no two benches overlap at any moment
on the way. Let :math:`g(p)` be the smallest separating-axis value
(:func:`dragon_lib.collision.box_separation`: positive exactly when two benches are
apart) over every pair of non-adjacent benches and every moment of the path. Then
:math:`p` is feasible exactly when :math:`g(p) > 0`; :math:`g` is continuous in
:math:`p`, and the smallest pitch is the root of :math:`g` (``scipy.optimize.brentq``).

**One parameter per pair.** Every handle sits at a fixed spacing behind the one ahead,
so the chain behind a handle is a function of that handle's polar angle alone. All
body benches are alike, so body benches :math:`i` and :math:`i+m` are in the same
relative position whenever handle :math:`i` is at the same angle, whatever :math:`i`
is and whenever it happens. Over the whole motion the body-body pairs therefore sweep
one family of shapes, "a body bench with front handle at angle :math:`\theta` and the
bench :math:`m` behind it", for :math:`\theta` in the union of the angles the body
handles pass; the head bench sweeps another as the head moves. Two one-parameter scans
(the head's path, and one body handle's sweep) cover every pair at every moment.

**Between the samples: a proof.** Each scan samples its parameter (the front handle's
arc length :math:`\sigma`) every :data:`_STEP_M` and bounds, for each pair, how far the two
benches can move relative to each other between two samples. Three facts:

1. *The handles turn one way, each more slowly than the one ahead*
   (:func:`monotone_benches`): while every bench spans less than half a turn of the
   spiral (a condition on the angles, checked once at the innermost sample; it then holds
   at every sample further out), :math:`0 < d\theta_{k+1}/d\theta_k < 1`. So between two
   samples every handle's polar angle :math:`\theta_j`, and every
   :math:`\psi_j = \theta_j - \theta_0`, moves monotonically from its value at one
   sample to its value at the next.
2. *In the frame that turns with the pair's front handle*, handle :math:`j` sits at
   :math:`b\theta_j e^{i\psi_j}`, so between the samples it moves at most
   :math:`b|\Delta\theta_j| + r_{\max}|\Delta\psi_j|` (:func:`handle_drift`): exact
   differences of sampled angles, no rate taken anywhere. Benches on neighbouring turns
   move almost as one rigid coil, so in that frame they barely move.
3. *A rigid bench's points move at most* :math:`\kappa(|\Delta P| + |\Delta Q|)` when its
   handles move by :math:`\Delta P, \Delta Q`, with
   :math:`\kappa = \sqrt{(1 + e/d)^2 + (w/d)^2}` (:func:`bench_reach`; sharp).

A turn of the frame moves both benches alike and changes no distance, so the pair's
clearance at a moment between samples :math:`h` apart with separations :math:`s_0, s_1`
(lower bounds of the clearance) is at least :math:`\tfrac12(s_0 + s_1 - D)`, where
:math:`D` is the sum of both benches' bounds over the whole step
(:func:`step_lower_bound`). Steps where this does not clear the smallest separation seen so
far (less :data:`_TOL_M`; and zero, while that is positive) are halved, a branch and
bound, down to :data:`_MIN_WIDTH_M`, and while the smallest separation is positive the
steps not yet proved clear are halved further, down to :data:`_FLOOR_M`. So
``lower_bound_m > 0`` (``PathClearance.proved``) is a proof that no two benches touch at
any moment of the path, up to float64 rounding of the samples' own values. What is left is
polished by bounded Brent minimisation, to report the smallest separation and where.

**The root.** :func:`min_pitch` walks the pitch up in steps of ``scan_step_m`` until the
path is feasible, finds the root of the separation of the pair that is critical there (a
continuous function of the pitch, minimised over the positions near its valley) with
``brentq``, and then checks the whole path again at the root: feasible just above it,
the critical pair overlapping just below.

**What the chapter draws** is computed here too, and only drawn by
:mod:`dragon_lib.viz.pitch`: the dragon with the head at given radii
(:func:`motion_at_radius`), the direct separation on a grid of radii
(:func:`clearance_curve`, :func:`clearance_curves`), the closest pair at one moment
(:func:`closest_pair`), the boundary-only pitch's envelope from the outside
(:func:`envelope_from_outside`) and the frames of the critical passage
(:func:`critical_passage`).

Explained in chapter "The smallest pitch" (``book/06_min_pitch.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ._vec import norm
from .chain import spiral_chain
from .coiling import Motion, coil_in, first_leap
from .collision import (
    CORNERS,
    Boxes,
    Contact,
    bench_boxes,
    bench_outlines,
    box_separation,
    clearance,
    contact_features,
    min_separation,
    outlines,
)
from .contest import HEAD_SPEED_M_S, START_TURN, TURN_RADIUS_M
from .dragon import CONTEST_DRAGON, Dragon
from .paths import Spiral
from .validation import (
    MAX_TURNS,
    check_array,
    check_integer,
    check_number,
    check_pitch,
    check_positive,
    check_start_turn,
    check_with,
    invalid,
)

__all__ = [
    "ClearanceCurves",
    "CriticalPassage",
    "MinPitch",
    "PathClearance",
    "boundary_pitch",
    "clearance_along_path",
    "clearance_curve",
    "clearance_curves",
    "closest_pair",
    "critical_passage",
    "envelope_from_outside",
    "min_pitch",
    "motion_at_radius",
    "path_clearance",
    "StepProof",
    "bench_reach",
    "handle_drift",
    "monotone_benches",
    "step_lower_bound",
    "step_proof",
]

_STEP_M = 0.5  # coarse step of each scan, m of the front handle's path
_MIN_WIDTH_M = 1e-3  # steps are halved down to this; then the valley is polished
_CAP_M = 0.1  # separations above this are not resolved (reported as at least this)
_TOL_M = 1e-4  # steps are not halved further once they cannot beat the best by this
_FLOOR_M = 1e-8  # a step not yet proved clear is halved down to this width (then: unproved)


# --------------------------------------------------------------------------- checks


def _check_path(pitch, turn_radius, start_turn) -> tuple[float, float, float]:
    """A pitch, a disc radius and a start turn with the head starting outside the disc."""
    pitch = check_pitch(pitch)
    turn_radius = check_positive("turn_radius", turn_radius, "m")
    start_turn = check_start_turn(start_turn)
    start_m = start_turn * pitch
    check_with(
        "turn_radius",
        turn_radius,
        f"0 < turn_radius < start_turn * pitch = {start_m:.6g} m (pitch {pitch!r} m, "
        f"start_turn {start_turn!r}: the head must start outside the U-turn disc)",
        lambda r: r < start_m,
        "m",
    )
    return pitch, turn_radius, start_turn


def _check_radii(head_radius_m) -> np.ndarray:
    """``head_radius_m`` as a 1-d float array of finite radii > 0, m; else a ValueError."""
    return check_array(
        "head_radius_m", head_radius_m, "m", "head_radius_m > 0 (finite)", lambda r: r > 0, ndim=1
    )


# --------------------------------------------------------------- the chain behind a handle


class _Benches(NamedTuple):
    """Benches of a chain at ``n`` parameter values."""

    boxes: Boxes  # fields (n, nb, ...)
    rho: np.ndarray  # (nb,), half-diagonal, m
    theta: np.ndarray  # (n, nb + 1), every handle's polar angle, rad
    xy: np.ndarray  # (n, nb + 1, 2), every handle, m


def _benches(
    spiral: Spiral, sigma: np.ndarray | None, spacings: np.ndarray, dragon: Dragon, theta=None
) -> _Benches:
    """The chain whose front handle is at arc length ``sigma`` (n,) (or polar angle
    ``theta``), with ``spacings``."""
    front = spiral.theta_at(sigma) if theta is None else np.asarray(theta, dtype=float)
    return _benches_of(*spiral_chain(front, spiral.b, spacings), spacings, dragon)


def _benches_of(theta: np.ndarray, xy: np.ndarray, spacings, dragon: Dragon) -> _Benches:
    rho = np.hypot(0.5 * spacings + dragon.hole_offset_m, 0.5 * dragon.width_m)
    with np.errstate(invalid="ignore"):  # NaN handles (see _node_benches) stay NaN
        return _Benches(bench_boxes(xy, dragon), rho, theta, xy)


_NODE_BLOCK = 128  # nodes solved together, on the longest chain any of them needs
_CUT_CHUNK = 48  # benches added at a time to a block's chains while seeking their cutoff


def radial_cutoff_holds(spiral: Spiral, spacings: np.ndarray, theta_inner) -> bool:
    r"""Whether :func:`radial_gap` bounds every pair (bench 0, bench ``m``) of a scan: the
    chain at its innermost node (polar angles ``theta_inner``) is in the monotone regime
    everywhere (:func:`monotone_benches`, so every handle moves outwards with the front
    one), every spacing is at least :math:`(\pi + \pi^2/4)\,b`, and the spacings behind
    the first bench are all alike (then the bound grows with ``m``, the radii growing along
    the chain, and a pair beyond the first one past the cap is past it too).

    The second condition keeps the line of each bench at least
    :math:`\sqrt{r_m^2 - d_m^2/4}` from the centre (:math:`r_m` its front handle's
    radius): that line's distance is :math:`\sqrt{r_m^2 - \kappa^2}` with
    :math:`\kappa = (r_{m+1}^2 - r_m^2 - d^2)/2d`, and :math:`|\kappa| \le d/2` when
    :math:`0 \le r_{m+1}^2 - r_m^2 \le 2d^2`, i.e. :math:`2\theta_m\Delta \le \Delta^2 +
    8\theta_m\theta_{m+1}\sin^2(\Delta/2)`. With :math:`\sin(\Delta/2) \ge \Delta/\pi` on
    :math:`(0, \pi]` it suffices that :math:`\theta_{m+1}\Delta \ge \pi^2/4`, and from
    :math:`d \le b\Delta(1 + \theta_{m+1})`, :math:`\theta_{m+1}\Delta \ge d/b - \pi`.
    """
    spacings = np.asarray(spacings, dtype=float)
    d_min = float(np.min(spacings))
    regime = bool(np.all(monotone_benches(np.asarray(theta_inner, dtype=float))))
    alike = bool(np.all(spacings[1:] == spacings[1:2]))  # the bound then grows with m
    return regime and alike and d_min >= (math.pi + 0.25 * math.pi**2) * spiral.b


def radial_gap(spiral, dragon: Dragon, theta_m, d_m, r1_outer):
    r"""A lower bound of the clearance of bench 0 and a bench ``m`` behind it, m, over a
    step of a scan, when :func:`radial_cutoff_holds`.

    ``theta_m``: the polar angle of bench ``m``'s front handle at the step's inner node
    (the smallest it is in the step); ``d_m`` its spacing; ``r1_outer``: the radius of
    bench 0's rear handle at the outer node (the largest). Every point of bench ``m`` is
    at least :math:`\sqrt{r_m^2 - d_m^2/4} - w/2` from the centre (its line's distance,
    see :func:`radial_cutoff_holds`, less half its width), every point of bench 0 at most
    :math:`r_1 + e + w/2` (its far end, ``e`` the hole offset): the difference separates
    them. It grows with ``m`` (the radii grow along the chain), so once it exceeds the
    scan's cap no bench further back can come within the cap either.
    """
    r_m = spiral.b * np.asarray(theta_m, dtype=float)
    line = np.sqrt(np.maximum(r_m * r_m - 0.25 * d_m * d_m, 0.0))
    return line - dragon.width_m - dragon.hole_offset_m - r1_outer


def _node_benches(spiral, nodes, spacings, dragon, exists, cap=math.inf) -> _Benches:
    """:func:`_benches` at the scan's ``nodes``, each chain only as long as the pairs the
    scan keeps there need; every handle beyond is NaN. The first node (the innermost,
    where :func:`monotone_benches` is read) always has the whole chain.

    A pair (bench 0, bench ``m``) is left out of a step when it does not exist there
    (``exists``: (steps, pairs m = 2, 3, ...), from the scan's ``valid``: far out, the
    body scan's front handle is a bench near the tail, with few benches behind it) or
    when :func:`radial_gap` exceeds ``cap`` (benches more than about two turns behind:
    their clearance, above the cap, is not resolved by the scan anyway). Each block of
    nodes extends its chains ``_CUT_CHUNK`` benches at a time until every node of the
    block has passed its cutoff; then every node's chain is extended, if need be, to the
    cutoff of the step inside it.
    """
    nb = spacings.size
    last_m = np.where(exists.any(axis=1), exists.shape[1] - np.argmax(exists[:, ::-1], 1), 0)
    need = np.maximum(np.r_[last_m, 0], np.r_[0, last_m]) + 1  # pair m: handles up to m + 2
    need[0] = nb - 1
    benches = np.minimum(need + 1, nb)  # benches (spacings) each node's pairs would need
    b = spiral.b
    front = spiral.theta_at(nodes)
    theta = np.full((nodes.size, nb + 1), np.nan)
    xy = np.full((nodes.size, nb + 1, 2), np.nan)
    theta[:1], xy[:1] = spiral_chain(front[:1], b, spacings)
    extent = np.zeros(nodes.size, dtype=int)  # benches solved at each node
    extent[0] = nb
    if nodes.size > 1 and math.isfinite(cap) and radial_cutoff_holds(spiral, spacings, theta[0]):
        r1 = b * spiral_chain(front, b, spacings[:1])[0][:, 1]
        r1_outer = np.r_[r1[1:], np.inf]  # per node: its step's outer end (none: the last)

        def gap(rows, m):  # radial_gap of pair m at the step starting at node `rows`
            return radial_gap(spiral, dragon, theta[rows, m], spacings[m], r1_outer[rows])
    else:
        gap = None
    for lo in range(1, nodes.size, _NODE_BLOCK):
        rows = np.arange(lo, min(lo + _NODE_BLOCK, nodes.size))
        target = int(benches[rows].max())
        j = 0
        theta[rows, 0] = front[rows]
        while j < target:
            k = target if gap is None else min(j + _CUT_CHUNK, target)
            th, p = spiral_chain(theta[rows, j], b, spacings[j:k])
            theta[rows, j : k + 1], xy[rows, j : k + 1] = th, p
            j = k
            if gap is not None and j < target and np.all(gap(rows, j) > cap):
                break  # every node of the block is past its cutoff
        extent[rows] = j
    if gap is not None:  # each step's cutoff, and the chains its outer node must reach
        m = np.arange(2, nb)
        with np.errstate(invalid="ignore"):
            beyond = gap(np.arange(nodes.size)[:, None], m[None, :]) > cap  # NaN: False
        cut = np.where(beyond.any(axis=1), 2 + np.argmax(beyond, axis=1), nb)  # first m out
        cut = np.minimum(cut, benches)  # no pair beyond what exists is needed either
        short = np.flatnonzero(extent[1:] < cut[:-1]) + 1
        for k in short:  # rare: the cutoff fell from one node to the next
            th, p = spiral_chain(theta[[k], extent[k]], b, spacings[extent[k] : cut[k - 1]])
            theta[k, extent[k] : cut[k - 1] + 1], xy[k, extent[k] : cut[k - 1] + 1] = th[0], p[0]
            extent[k] = cut[k - 1]
        if np.any(extent < np.minimum(cut, benches)):  # pragma: no cover - by construction
            raise RuntimeError("pitch scan: a node's chain stops before its step's cutoff")
    return _benches_of(theta, xy, spacings, dragon)


def _corners(st: _Benches, dragon: Dragon) -> np.ndarray:
    """Every bench's corners (n, nb, 4, 2), m, from its handles (for exact clearances)."""
    return outlines(st.xy[:, :-1], st.xy[:, 1:], dragon.hole_offset_m, dragon.width_m)


def _separations(st: _Benches, k: np.ndarray, m: np.ndarray) -> np.ndarray:
    bx = st.boxes
    a = Boxes(bx.centre[k, 0], bx.u[k, 0], bx.half_length[k, 0], bx.half_width[k, 0])
    b = Boxes(bx.centre[k, m], bx.u[k, m], bx.half_length[k, m], bx.half_width[k, m])
    return box_separation(a, b)


# ------------------------------------------------------- the certificate between samples


def monotone_benches(theta: np.ndarray) -> np.ndarray:
    r"""Which benches of a spiral chain are in the regime where the proof between samples
    holds, from their handles' polar angles ``theta`` (..., n_handles) at one moment.

    Bench :math:`k` (front handle at :math:`\theta_1 = \theta_k`, rear at
    :math:`\theta_2 = \theta_1 + \Delta`) qualifies when :math:`0 < \Delta < \pi` and
    either :math:`\Delta \le \pi/2` and :math:`\theta_1 \ge 1`, or
    :math:`\sin\Delta > 1/\theta_1 + 1/\theta_2`. Both make
    :math:`f = \theta_2\cos\Delta + \theta_1\theta_2\sin\Delta - \theta_1 > 0` (with
    :math:`\cos\Delta \ge 1 - 2\Delta/\pi` and :math:`\sin\Delta \ge 2\Delta/\pi` on
    :math:`[0, \pi/2]`, :math:`f \ge \Delta + \tfrac{2\Delta}{\pi}\theta_2(\theta_1 - 1)`; beyond,
    :math:`f \ge \theta_1\theta_2\sin\Delta - \theta_1 - \theta_2`), and :math:`2b^2 f` is
    :math:`\partial F/\partial\Delta - \partial F/\partial\theta_1` for the chord constraint
    :math:`F` of :mod:`dragon_lib.chain`. With
    :math:`\partial F/\partial\theta_1 = 4b^2(2\theta_1+\Delta)\sin^2\tfrac{\Delta}{2} > 0`
    and :math:`\partial F/\partial\Delta > 0` on :math:`(0, \pi)`, the rear handle then turns
    the same way as the front one, and more slowly:

    .. math:: 0 < \frac{d\theta_2}{d\theta_1} = 1 - \frac{\partial F/\partial\theta_1}
              {\partial F/\partial\Delta} < 1 .

    Moving outwards (:math:`\theta_1` up) :math:`\Delta` only shrinks and the angles only
    grow, so a bench that qualifies at one moment qualifies at every moment further out.
    """
    theta = np.asarray(theta, dtype=float)
    t1, t2 = theta[..., :-1], theta[..., 1:]
    delta = t2 - t1
    with np.errstate(divide="ignore"):
        wide = np.sin(delta) > 1.0 / t1 + 1.0 / t2
    return (delta > 0) & (delta < math.pi) & (((delta <= 0.5 * math.pi) & (t1 >= 1.0)) | wide)


def bench_reach(spacings: np.ndarray, dragon: Dragon) -> np.ndarray:
    r"""The factor :math:`\kappa` of each bench: when its handles move by :math:`\Delta P` and
    :math:`\Delta Q` (a rigid motion of the bench), no point of the bench moves further
    than :math:`\kappa\,(|\Delta P| + |\Delta Q|)`.

    A point of the board is :math:`X = (1-\alpha)P + \alpha Q + \beta\,n` with
    :math:`n = J(Q-P)/d`, :math:`-e/d \le \alpha \le 1 + e/d` (``e`` the hole offset) and
    :math:`|\beta| \le w` (half the width). So
    :math:`\Delta X = ((1-\alpha)I - \tfrac{\beta}{d}J)\,\Delta P + (\alpha I + \tfrac{\beta}{d}J)\,\Delta Q`,
    and :math:`|aI + cJ| = \sqrt{a^2 + c^2}`: the largest coefficient, at a corner, is
    :math:`\kappa = \sqrt{(1 + e/d)^2 + (w/d)^2}`. Sharp: turning the bench about one handle
    moves the far corners by exactly :math:`\kappa\,|\Delta Q|`.
    """
    d = np.asarray(spacings, dtype=float)
    return np.hypot(1.0 + dragon.hole_offset_m / d, 0.5 * dragon.width_m / d)


def handle_drift(b: float, theta_a: np.ndarray, theta_b: np.ndarray) -> np.ndarray:
    r"""A bound on how far each handle moves between two moments, seen in the frame that
    turns with handle 0 (column 0), m.

    ``theta_a``, ``theta_b`` (..., k): the handles' polar angles at the two moments; in
    between every angle :math:`\theta_j` and every :math:`\psi_j = \theta_j - \theta_0` moves
    monotonically (:func:`monotone_benches`), so at any two moments in between, handle
    :math:`j`, at :math:`b\theta_j e^{i\psi_j}` in that frame, is at most
    :math:`b\,|\Delta\theta_j| + r_{\max}|\Delta\psi_j|` apart, and these add up along
    the way to the totals returned here.
    """
    theta_a, theta_b = np.asarray(theta_a, float), np.asarray(theta_b, float)
    psi = np.abs((theta_b - theta_b[..., :1]) - (theta_a - theta_a[..., :1]))
    return b * (np.abs(theta_b - theta_a) + np.maximum(theta_a, theta_b) * psi)


def _pair_handles(m: np.ndarray) -> np.ndarray:
    """The handles of pairs (bench 0, bench ``m``): 0, 1, m, m + 1, shape ``m.shape + (4,)``."""
    m = np.asarray(m)
    return np.stack([np.zeros_like(m), np.ones_like(m), m, m + 1], -1)


def _pair_drift(b, reach, m, ta, tb):
    """Bound on the pair's displacement in the turning frame between two moments: ``ta``,
    ``tb`` (n, 4) are the angles of handles 0, 1, m, m + 1 then."""
    dz = handle_drift(b, ta, tb)
    return reach[0] * (dz[:, 0] + dz[:, 1]) + reach[m] * (dz[:, 2] + dz[:, 3])


def step_lower_bound(s0, s1, drift):
    r"""The clearance between two samples is at least :math:`\tfrac12(s_0 + s_1 - D)`.

    ``s0``, ``s1``: lower bounds of the clearance at the two ends (separating-axis values,
    or bounding-circle gaps); ``drift``: :math:`D`, the most the two benches can move
    relative to each other over the whole step (:func:`bench_reach` times
    :func:`handle_drift`, summed over both benches). At a moment in between, the moves
    :math:`D_0` from the start and :math:`D_1` to the end add up to at most :math:`D`, and
    the clearance is at least :math:`s_0 - D_0` and at least :math:`s_1 - D_1`.
    """
    return 0.5 * (s0 + s1 - drift)


class _Valley(NamedTuple):
    value: float  # smallest separation found, m
    sigma: float  # where: the front handle's arc length, m
    m: int  # the pair (front bench, bench m behind it)
    lower_bound: float  # a proved lower bound of every pair's clearance (-inf: none)
    evaluations: int  # pair evaluations made


def _threshold(best: float) -> float:
    """Steps whose lower bound exceeds this cannot hold a smaller separation worth finding.

    Within ``_TOL_M`` of the best value found, except that a step is only dropped for
    being clear (bound > 0) while the best is still positive: so a positive result comes
    with a proof that every pair stays apart.
    """
    if 0 < best < _TOL_M:
        return 0.0
    return best - _TOL_M


def _scan(
    spiral: Spiral,
    spacings: np.ndarray,
    dragon: Dragon,
    lo: float,
    hi: float,
    breaks: np.ndarray,
    valid,
    cap: float,
    best: float = math.inf,
    quick: bool = False,
    prove: bool = True,
) -> _Valley | None:
    """Smallest separation of pairs (front bench, bench ``m`` behind), ``m >= 2``, as the
    front handle sweeps arc lengths ``[lo, hi]`` (a branch and bound, see module doc).

    ``valid(sigma, m)`` says which pairs exist at which parameter values; it must be
    constant between consecutive ``breaks``. Separations above ``cap`` are not resolved;
    ``best`` is a separation already found elsewhere (steps that cannot beat it are dropped).
    ``quick``: return at the first sampled overlap (its value is then only a witness).
    ``prove``: where the best is positive, halve the steps not yet proved clear below
    ``_MIN_WIDTH_M`` (down to ``_FLOOR_M``) to complete the proof.
    """
    nb = spacings.size
    ms = np.arange(2, nb)
    if ms.size == 0 or hi <= lo:
        return None
    n = max(2, math.ceil((hi - lo) / _STEP_M) + 1)
    inner = breaks[(breaks > lo) & (breaks < hi)]
    nodes = np.unique(np.concatenate([np.linspace(lo, hi, n), inner]))
    nodes = nodes[np.r_[True, np.diff(nodes) > 1e-9]]
    mid = 0.5 * (nodes[:-1] + nodes[1:])
    exists = valid(mid[:, None], ms[None, :])  # (steps, pairs): the pairs there are
    st = _node_benches(spiral, nodes, spacings, dragon, exists, cap)
    b_sp, reach = spiral.b, bench_reach(spacings, dragon)
    # The proof holds for pair (0, m) when benches 0..m are in the monotone regime at the
    # innermost sample (then at every sample further out).
    provable = np.cumprod(monotone_benches(st.theta[0])).astype(bool)
    # Stage 1, on the grid: bounding circles (a lower bound of the clearance) and the
    # pair's drift over the step, for every pair that exists (a NaN, beyond a node's
    # chain, is never kept).
    centre = st.boxes.centre
    gap = norm(centre[:, 2:] - centre[:, :1]) - st.rho[0] - st.rho[2:]
    dz = handle_drift(b_sp, st.theta[:-1], st.theta[1:])
    drift = reach[0] * (dz[:, :1] + dz[:, 1:2]) + reach[2:] * (dz[:, 2:nb] + dz[:, 3:])
    bound = step_lower_bound(gap[:-1], gap[1:], drift)
    keep = (bound <= cap) & exists
    kk, col = np.nonzero(keep)
    mm = ms[col]
    # Stage 2: separations at both ends and the pair's own drift; then halve steps.
    s0, s1 = _separations(st, kk, mm), _separations(st, kk + 1, mm)
    four = _pair_handles(mm)
    ta, tb = st.theta[kk[:, None], four], st.theta[kk[:, None] + 1, four]
    a, b = nodes[kk], nodes[kk + 1]
    evaluations = 2 * int(kk.size)
    seen = [(a, mm, s0), (b, mm, s1)]
    best = min(best, cap, float(s0.min(initial=cap)), float(s1.min(initial=cap)))
    if quick and best < 0:
        k = int(np.argmin(s0))
        return _Valley(float(s0[k]), float(a[k]), int(mm[k]), -math.inf, evaluations)
    lower = cap
    runs = []  # steps that could not be cleared down to the smallest width
    while a.size:
        bound = step_lower_bound(s0, s1, _pair_drift(b_sp, reach, mm, ta, tb))
        limit = _threshold(best)
        prune = bound > limit
        width = b - a
        # Narrow steps stop here, unless the best is positive and the step cannot yet be
        # proved clear: those are halved on (down to _FLOOR_M) to complete the proof.
        narrow = width <= _MIN_WIDTH_M
        unproved = prove & provable[mm] & (bound <= 0) & (best > 0) & (width > _FLOOR_M)
        small = ~prune & narrow & ~unproved
        lower = min(lower, float(bound[prune | small].min(initial=cap)))
        runs.append((a[small], b[small], mm[small]))
        live = ~prune & ~small
        a, b, s0, s1, mm = a[live], b[live], s0[live], s1[live], mm[live]
        ta, tb = ta[live], tb[live]
        if a.size == 0:
            break
        c = 0.5 * (a + b)
        st_mid = _benches(spiral, c, spacings[: int(mm.max()) + 1], dragon)
        idx = np.arange(c.size)
        sc = _separations(st_mid, idx, mm)
        tc = st_mid.theta[idx[:, None], _pair_handles(mm)]
        evaluations += c.size
        seen.append((c, mm, sc))
        best = min(best, float(sc.min()))
        a, b = np.concatenate([a, c]), np.concatenate([c, b])
        s0, s1 = np.concatenate([s0, sc]), np.concatenate([sc, s1])
        ta, tb = np.concatenate([ta, tc]), np.concatenate([tc, tb])
        mm = np.concatenate([mm, mm])
    sigma = np.concatenate([x[0] for x in seen])
    pair = np.concatenate([x[1] for x in seen])
    value = np.concatenate([x[2] for x in seen])
    if not provable[2:].all() and np.any(valid(mid[:, None], ms[None, :])[:, ~provable[2:]]):
        lower = -math.inf  # some pair that exists lies outside the proof's regime
    if value.size == 0 or value.min() >= cap:
        return _Valley(cap, math.nan, -1, lower, evaluations)
    # Polish (bounded Brent) every run of steps that could not be cleared, and the valley
    # of every pair that came within _TOL_M of the best (between the neighbours of its
    # lowest sample).
    windows = []
    ra = np.concatenate([r[0] for r in runs])
    rb = np.concatenate([r[1] for r in runs])
    rm = np.concatenate([r[2] for r in runs])
    order = np.lexsort((ra, rm))
    ra, rb, rm = ra[order], rb[order], rm[order]
    if ra.size:
        first = np.flatnonzero(np.r_[True, (rm[1:] != rm[:-1]) | (ra[1:] > rb[:-1] + 1e-12)])
        last = np.r_[first[1:], ra.size] - 1
        windows += [
            (float(ra[f]), float(rb[e]), int(rm[f])) for f, e in zip(first, last, strict=True)
        ]
    for m in np.unique(pair[value <= value.min() + _TOL_M]):
        on = pair == m
        x, order = np.unique(sigma[on], return_index=True)
        k = int(np.argmin(value[on][order]))
        windows.append((float(x[max(k - 1, 0)]), float(x[min(k + 1, x.size - 1)]), int(m)))
    k = int(np.argmin(value))
    found = [(float(value[k]), float(sigma[k]), int(pair[k]))]
    for left, right, m in windows:

        def sep(t: float, m: int = m) -> float:
            one = _benches(spiral, np.array([t]), spacings[: m + 1], dragon)
            return float(_separations(one, np.array([0]), np.array([m]))[0])

        res = minimize_scalar(sep, bounds=(left, right), method="bounded", options={"xatol": 1e-9})
        evaluations += int(res.nfev)
        found.append((float(res.fun), float(res.x), m))
    v, where, m = min(found)
    return _Valley(min(v, cap), where, m, lower, evaluations)


# ------------------------------------------------------------------- one pitch, whole path


@dataclass(frozen=True)
class PathClearance:
    """The smallest separation of any two benches along the whole inward path, for one pitch.

    Attributes
    ----------
    pitch_m, turn_radius_m : float
        The spiral's pitch and the U-turn disc's radius, m.
    value_m : float
        Smallest separating-axis value over every pair of non-adjacent benches and every
        moment from the start to the head reaching the disc, m: positive exactly when the
        pitch is feasible. Values above ``cap_m`` are reported as ``cap_m``.
    head_radius_m : float
        The head's front handle's distance from the centre at that moment, m.
    benches : tuple of int
        The pair attaining it (0 is the head bench).
    contact : Contact or None
        Which corner of which bench is nearest which edge of the other (meaningful where
        ``value_m`` is close to 0).
    contact_point : numpy.ndarray, shape (2,)
        That corner, m.
    clearance_m : float
        The exact clearance of the pair then, m (equal to ``value_m`` at contact).
    xy : numpy.ndarray, shape (n_handles, 2)
        Every handle at that moment, m.
    lower_bound_m : float
        A proved lower bound of every pair's clearance at every moment of the path, m
        (see the module doc): positive only when no two benches touch anywhere on the
        path. ``-inf`` when some bench lies outside the regime where the proof holds
        (:func:`monotone_benches`).
    evaluations : int
        Pair evaluations made (for the benchmarks).
    """

    pitch_m: float
    turn_radius_m: float
    value_m: float
    head_radius_m: float
    benches: tuple[int, int]
    contact: Contact | None
    contact_point: np.ndarray
    clearance_m: float
    xy: np.ndarray = field(repr=False)
    lower_bound_m: float = math.inf
    evaluations: int = 0

    @property
    def feasible(self) -> bool:
        """True if the smallest separation found is positive (no overlap was found)."""
        return self.value_m > 0

    @property
    def proved(self) -> bool:
        """True if it is proved that no two benches touch anywhere on the path: the
        lower bound is positive. A clearance smaller than about 1e-9 m cannot be proved
        (steps are not halved below ``_FLOOR_M``)."""
        return self.lower_bound_m > 0


def _membership(lo: np.ndarray, hi: np.ndarray, n_benches: int):
    """``valid(sigma, m)`` for the body scan: some body bench ``i`` (1 <= i <= n - 1 - m)
    has its front handle at arc length ``sigma`` at some moment (``lo[i-1] <= sigma <= hi[i-1]``)."""

    def valid(sigma: np.ndarray, m: np.ndarray) -> np.ndarray:
        sigma, m = np.broadcast_arrays(sigma, m)
        count = np.searchsorted(
            lo, sigma, side="right"
        )  # benches 1..count start at or before sigma
        i = np.minimum(count, n_benches - 1 - m)
        ok = i >= 1
        out = np.zeros(sigma.shape, bool)
        out[ok] = hi[i[ok] - 1] >= sigma[ok]
        return out

    return valid


def path_clearance(
    pitch: float,
    turn_radius: float = TURN_RADIUS_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    cap_m: float = _CAP_M,
) -> PathClearance:
    """Smallest separation of any two benches as the head coils in to ``turn_radius``.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m (> 0).
    turn_radius : float
        Radius of the U-turn disc, m (contest: 4.5); the head coils in until its front
        handle reaches it.
    dragon : Dragon
        The dragon (default: the contest's).
    start_turn : float
        The head starts on this turn, at radius ``start_turn * pitch`` (> turn_radius).
    cap_m : float
        Separations above this are not resolved, m.

    Returns
    -------
    PathClearance
        ``.value_m`` (> 0 exactly when feasible), where it happens and which benches.

    Raises
    ------
    ValueError
        For a non-positive or non-finite pitch, radius or start turn, or a start inside
        the disc.
    """
    pitch, turn_radius, start_turn = _check_path(pitch, turn_radius, start_turn)
    cap_m = check_positive("cap_m", cap_m, "m")
    return _path_clearance(pitch, turn_radius, dragon, start_turn, cap_m)


def _check_no_leap(
    pitch, head_radius_m, dragon, start_turn=START_TURN, name="turn_radius", which="pitch"
):
    """A ValueError if a handle would leap before the head comes in to ``head_radius_m``
    (the smallest of them): from there on the model no longer describes a dance.
    ``which`` names the pitch in the message (the caller's, or the one it tried)."""
    leap = first_leap(pitch, dragon=dragon, start_turn=start_turn)
    smallest = float(np.min(head_radius_m))
    if leap is not None and smallest <= leap.head_radius_m:
        raise invalid(
            name,
            smallest,
            f"{name} > {leap.head_radius_m:.6g} m at {which} {pitch!r} m: nearer the centre "
            f"{leap.name} would leap across a turn of the spiral (dragon_lib.first_leap), "
            "and the model no longer describes a dance",
            "m",
        )


def _path_clearance(
    pitch, turn_radius, dragon, start_turn, cap_m, quick=False, prove=True
) -> PathClearance:
    _check_no_leap(pitch, turn_radius, dragon, start_turn)
    spiral = Spiral(pitch)
    spacings = dragon.spacings_m
    theta_ends = np.array([turn_radius / spiral.b, 2 * math.pi * start_turn])
    theta, _ = spiral_chain(theta_ends, spiral.b, spacings)
    sigma = spiral.arc_length(theta)  # (2, n_handles): each handle's arc length, end and start
    head = _scan(
        spiral,
        spacings,
        dragon,
        sigma[0, 0],
        sigma[1, 0],
        np.empty(0),
        lambda s, m: np.ones(np.broadcast_shapes(np.shape(s), np.shape(m)), bool),
        cap_m,
        quick=quick,
        prove=prove,
    )
    nb = dragon.n_benches
    body = None
    skip = quick and head is not None and head.value < 0  # an overlap is already seen
    if nb >= 4 and not skip:  # body benches 1 and 3: the first body pair sharing no handle
        lo, hi = sigma[0, 1:nb], sigma[1, 1:nb]  # body benches 1..nb-1
        body = _scan(
            spiral,
            spacings[1:],
            dragon,
            lo[0],
            hi[nb - 4],  # bench nb - 3 is the last with a non-adjacent bench behind it
            np.concatenate([lo, hi]),
            _membership(lo, hi, nb),
            cap_m,
            best=head.value if head is not None else math.inf,
            quick=quick,
            prove=prove,
        )
    found = [v for v in (head, body) if v is not None and v.m >= 0]
    lower = min([cap_m] + [v.lower_bound for v in (head, body) if v is not None])
    evaluations = sum(v.evaluations for v in (head, body) if v is not None)
    if not found:  # no pair comes within cap_m (or the dragon is too short to have pairs)
        return _path_result(
            spiral, turn_radius, dragon, theta_ends[0], None, cap_m, lower, evaluations
        )
    best = min(found, key=lambda v: v.value)
    if best is head:
        theta_head, pair = float(spiral.theta_at(best.sigma)), (0, best.m)
    else:
        i = int(np.flatnonzero((lo <= best.sigma) & (best.sigma <= hi))[0]) + 1
        theta_head = _head_angle_for(spiral, spacings, i, best.sigma, theta_ends)
        pair = (i, i + best.m)
    return _path_result(
        spiral, turn_radius, dragon, theta_head, pair, best.value, lower, evaluations
    )


def _head_angle_for(spiral, spacings, i, sigma_i, theta_ends) -> float:
    """The head's polar angle at the moment handle ``i`` is at arc length ``sigma_i``."""
    target = float(spiral.theta_at(sigma_i))

    def behind(theta_head: float) -> float:
        theta, _ = spiral_chain(np.array([theta_head]), spiral.b, spacings[:i])
        return float(theta[0, i]) - target

    if behind(theta_ends[0]) >= 0:
        return float(theta_ends[0])
    if behind(theta_ends[1]) <= 0:
        return float(theta_ends[1])
    return float(brentq(behind, *theta_ends, xtol=1e-13, rtol=4 * np.finfo(float).eps))


def _path_result(spiral, turn_radius, dragon, theta_head, pair, value, lower, evaluations):
    _, xy = spiral_chain(np.array([theta_head]), spiral.b, dragon.spacings_m)
    xy = xy[0]
    if pair is None:
        contact, point, exact = None, np.full(2, np.nan), math.nan
    else:
        corners = bench_outlines(xy, dragon)
        i, j = pair
        contact = contact_features(corners[i], corners[j], i, j)
        point = corners[contact.corner_bench, CORNERS.index(contact.corner)]
        exact = float(clearance(corners[i], corners[j]))
    return PathClearance(
        pitch_m=spiral.pitch_m,
        turn_radius_m=turn_radius,
        value_m=float(value),
        head_radius_m=float(spiral.b * theta_head),
        benches=pair if pair is not None else (),
        contact=contact,
        contact_point=point,
        clearance_m=exact,
        xy=xy,
        lower_bound_m=float(lower),
        evaluations=int(evaluations),
    )


# ---------------------------------------------------------------------- for the figures


class StepProof(NamedTuple):
    """One pair over one step of a scan, for the figure of the proof (:func:`step_proof`)."""

    sigma_m: np.ndarray  # (n,) the head's arc length at dense moments, m
    clearance_m: np.ndarray  # (n,) the pair's exact clearance then, m
    levels: tuple  # per halving: (nodes (k + 1,), the proved lower bound of each step (k,))
    fixed: np.ndarray  # (5, 2, 4, 2) corners of the two benches at 5 moments, m
    turning: np.ndarray  # (5, 2, 4, 2) the same in the frame turning with the head
    drift_m: float  # D over the whole step: the most the pair can move relative to each other
    moved_m: float  # the most a corner moves over the step in the fixed frame, m
    moved_turning_m: float  # and in the turning frame, m


def step_proof(
    pitch: float,
    head_radius_m: float,
    bench: int,
    *,
    step_m: float = _STEP_M,
    halvings: int = 3,
    dragon: Dragon = CONTEST_DRAGON,
    n: int = 401,
) -> StepProof:
    """The proof between samples for the pair (head bench, ``bench``), on one step of the
    head scan centred on the head at ``head_radius_m``, and on its halves.

    Returns the pair's exact clearance at ``n`` moments of the step (a direct evaluation,
    for comparison), the lower bound that :func:`step_lower_bound` proves on each step after
    0, 1, ..., ``halvings`` halvings, and the two benches' outlines at five moments, in the
    fixed frame and in the frame turning with the head (what :func:`handle_drift` bounds).
    Quoted in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    spiral = Spiral(check_pitch(pitch))
    r = check_positive("head_radius_m", head_radius_m, "m")
    bench = check_integer("bench", bench, low=2, high=dragon.n_benches - 1)
    step_m = check_positive("step_m", step_m, "m")
    halvings = check_integer("halvings", halvings, low=0, high=12)
    centre = float(spiral.arc_length(r / spiral.b))
    check_with(
        "step_m",
        step_m,
        f"0 < step_m < 2 * (the head's arc length, {centre:.6g} m)",
        lambda h: h < 2 * centre,
        "m",
    )
    spacings = dragon.spacings_m[: bench + 1]
    reach = bench_reach(spacings, dragon)
    lo, hi = centre - 0.5 * step_m, centre + 0.5 * step_m
    sigma = np.linspace(lo, hi, n)
    st = _benches(spiral, sigma, spacings, dragon)
    rect = _corners(st, dragon)[:, [0, bench]]
    exact = clearance(rect[:, 0], rect[:, 1])
    levels = []
    m = np.array([bench])
    for k in range(halvings + 1):
        nodes = np.linspace(lo, hi, 2**k + 1)
        at = _benches(spiral, nodes, spacings, dragon)
        sep = _separations(at, np.arange(nodes.size), np.full(nodes.size, bench))
        four = at.theta[:, _pair_handles(bench)]
        drift = _pair_drift(spiral.b, reach, np.repeat(m, nodes.size - 1), four[:-1], four[1:])
        levels.append((nodes, step_lower_bound(sep[:-1], sep[1:], drift)))
    four = st.theta[[0, -1]][:, _pair_handles(bench)]
    drift = float(_pair_drift(spiral.b, reach, m, four[:1], four[1:])[0])
    # the frame turning with the head: every moment turned by minus the head's angle
    c, sn = np.cos(-st.theta[:, 0])[:, None, None], np.sin(-st.theta[:, 0])[:, None, None]
    x, y = rect[..., 0], rect[..., 1]
    turned = np.stack([c * x - sn * y, sn * x + c * y], -1)
    moved = float(np.linalg.norm(rect - rect[:1], axis=-1).max())
    moved_turning = float(np.linalg.norm(turned - turned[:1], axis=-1).max())
    pick = np.linspace(0, n - 1, 5).round().astype(int)
    return StepProof(
        sigma, exact, tuple(levels), rect[pick], turned[pick], drift, moved, moved_turning
    )


def clearance_along_path(
    pitch: float,
    head_radius_m: np.ndarray,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    margin_m: float = 0.2,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Smallest separation over all non-adjacent pairs with the head at each radius.

    A direct evaluation (every bench, a broad phase of ``margin_m``), for figures and
    checks.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m.
    head_radius_m : float or numpy.ndarray, shape (n,)
        The head's front handle's distances from the centre, m (finite, > 0).
    dragon : Dragon
        The dragon.
    margin_m : float
        Broad phase: pairs provably further apart than this are not examined, m.

    Returns
    -------
    value, i, j : numpy.ndarray, shape (n,)
        As :func:`dragon_lib.collision.min_separation`: the smallest separation, capped at
        ``margin_m``, m, and the pair attaining it (``-1`` where none comes that close).

    Notes
    -----
    The curves of chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    spiral = Spiral(check_pitch(pitch))
    r = _check_radii(head_radius_m)
    _check_no_leap(pitch, r, dragon, name="head_radius")
    _, xy = spiral_chain(r / spiral.b, spiral.b, dragon.spacings_m)
    return min_separation(bench_boxes(xy, dragon), margin_m)


def closest_pair(
    pitch: float,
    head_radius_m: float,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    margin_m: float = 0.3,
) -> tuple[float, tuple[int, int] | tuple[()]]:
    """The closest non-adjacent pair of benches with the head at one radius, and its separation.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m.
    head_radius_m : float
        The head's front handle's distance from the centre, m.
    dragon : Dragon
        The dragon.
    margin_m : float
        Pairs further apart than this are not examined, m.

    Returns
    -------
    value_m : float
        The smallest separation (:func:`clearance_along_path`), capped at ``margin_m``, m.
    benches : (int, int) or ()
        The pair attaining it (0 is the head bench); ``()`` when no pair comes within
        ``margin_m``.

    Notes
    -----
    The state behind the sliders of chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    head_radius_m = check_positive("head_radius_m", head_radius_m, "m")
    margin_m = check_positive("margin_m", margin_m, "m")
    value, i, j = clearance_along_path(pitch, [head_radius_m], dragon=dragon, margin_m=margin_m)
    return float(value[0]), ((int(i[0]), int(j[0])) if i[0] >= 0 else ())


def clearance_curve(
    pitch: float,
    inner_m: float,
    outer_m: float,
    *,
    n: int = 150,
    dragon: Dragon = CONTEST_DRAGON,
    margin_m: float = 0.2,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`clearance_along_path` on ``n`` evenly spaced radii, ``inner_m`` to ``outer_m``.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m.
    inner_m, outer_m : float
        The first and last head radius, m (``0 < inner_m < outer_m``).
    n : int
        Number of radii (>= 2).
    dragon : Dragon
        The dragon.
    margin_m : float
        Separations are capped at this, m.

    Returns
    -------
    radius_m, value_m : numpy.ndarray, shape (n,)
        The head radii, m, and the smallest separation of any two non-adjacent benches
        with the head at each, m.

    Notes
    -----
    The curves of chapter "The smallest pitch" (``book/06_min_pitch.md``): about 2.5 ms per
    radius.
    """
    inner_m = check_positive("inner_m", inner_m, "m")
    outer_m = check_number("outer_m", outer_m, "m", low=inner_m, low_open=True)
    n = check_integer("n", n, low=2)
    margin_m = check_positive("margin_m", margin_m, "m")
    r = np.linspace(inner_m, outer_m, n)
    return r, clearance_along_path(pitch, r, dragon=dragon, margin_m=margin_m)[0]


def motion_at_radius(
    pitch: float,
    head_radius_m: float | Sequence[float],
    *,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
) -> Motion:
    """The coil-in motion at the moments the head's front handle is at given radii.

    Parameters
    ----------
    pitch : float
        Spiral pitch, m.
    head_radius_m : float or sequence of float
        Distances of the head's front handle from the centre, m (at most
        ``start_turn * pitch``, where the head starts).
    dragon : Dragon
        The dragon.
    start_turn : float
        The head starts on this turn, at 1 m/s (as in :func:`dragon_lib.coil_in`).

    Returns
    -------
    Motion
        :func:`dragon_lib.coil_in` at the times ``t = s(2 pi start_turn) - s(r / b)``,
        s: the arc length from the start to each radius, covered at 1 m/s.

    Notes
    -----
    The states drawn in chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    spiral = Spiral(check_pitch(pitch))
    start_turn = check_start_turn(start_turn)
    r = _check_radii(head_radius_m)
    start = spiral.arc_length(2 * np.pi * start_turn)
    t = start - spiral.arc_length(r / spiral.b)
    return coil_in(t, pitch, dragon=dragon, head_speed=HEAD_SPEED_M_S, start_turn=start_turn)


class ClearanceCurves(NamedTuple):
    """The smallest separation against the head's radius, for several pitches.

    ``path_r_m[k]``, ``path_value_m[k]``: the whole inward path of ``pitches[k]``, from
    the start to the disc, m; ``zoom_r_m`` (shared) and ``zoom_value_m[k]``: a finer
    grid on the last ``zoom_m`` metres of radius, m. Values are capped at ``margin_m``.
    """

    pitches: np.ndarray
    turn_radius_m: float
    margin_m: float
    path_r_m: list[np.ndarray]
    path_value_m: list[np.ndarray]
    zoom_r_m: np.ndarray
    zoom_value_m: np.ndarray  # (n_pitches, n_zoom)

    def zoom_lowest(self, k: int) -> tuple[float, float]:
        """The head radius, m, and the value, m, of the lowest zoom sample of ``pitches[k]``."""
        v = self.zoom_value_m[k]
        lowest = int(np.argmin(v))
        return float(self.zoom_r_m[lowest]), float(v[lowest])


def clearance_curves(
    pitches: Sequence[float],
    *,
    turn_radius: float = TURN_RADIUS_M,
    start_turn: float = START_TURN,
    n_path: int = 150,
    zoom_m: float = 1.0,
    n_zoom: int = 200,
    margin_m: float = 0.2,
    dragon: Dragon = CONTEST_DRAGON,
) -> ClearanceCurves:
    """:func:`clearance_along_path` for each pitch, whole path and zoom.

    Parameters
    ----------
    pitches : sequence of float
        Spiral pitches, m.
    turn_radius : float
        Radius of the U-turn disc, m: every curve ends there.
    start_turn : float
        The head starts at radius ``start_turn * pitch``, m (outside the disc).
    n_path, n_zoom : int
        Radii on the whole path and on the zoom (>= 2 each).
    zoom_m : float
        The zoom covers head radii from ``turn_radius`` to ``turn_radius + zoom_m``, m.
    margin_m : float
        Separations are capped at this, m.
    dragon : Dragon
        The dragon.

    Returns
    -------
    ClearanceCurves
        About 2.5 ms per radius and pitch.

    Notes
    -----
    The curves of the first figure of chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    turn_radius = check_positive("turn_radius", turn_radius, "m")
    start_turn = check_start_turn(start_turn)
    pitches = np.atleast_1d(np.asarray(pitches, dtype=float))
    for p in pitches:
        _check_path(p, turn_radius, start_turn)
    n_path = check_integer("n_path", n_path, low=2)
    n_zoom = check_integer("n_zoom", n_zoom, low=2)
    zoom_m = check_positive("zoom_m", zoom_m, "m")
    margin_m = check_positive("margin_m", margin_m, "m")
    zoom_r = np.linspace(turn_radius, turn_radius + zoom_m, n_zoom)
    path_r, path_v, zoom_v = [], [], []
    for p in pitches:
        r = np.linspace(turn_radius, start_turn * p, n_path)
        path_r.append(r)
        path_v.append(clearance_along_path(p, r, dragon=dragon, margin_m=margin_m)[0])
        zoom_v.append(clearance_along_path(p, zoom_r, dragon=dragon, margin_m=margin_m)[0])
    return ClearanceCurves(
        pitches, float(turn_radius), float(margin_m), path_r, path_v, zoom_r, np.array(zoom_v)
    )


def envelope_from_outside(
    diameters_m: Sequence[float], boundary_pitches_m: Sequence[float]
) -> tuple[np.ndarray, np.ndarray]:
    """The running maximum of the boundary-only pitch, taken from the outside in.

    If the separation with the head at radius ``r`` grows with the pitch (it does for the
    contest's dragon), a pitch is feasible for the disc of radius ``R`` exactly when it
    exceeds ``q(r)`` (:func:`boundary_pitch` at ``r``) for every radius ``r >= R`` the
    head passes; so the smallest pitch is ``max_{r >= R} q(r)``.

    Parameters
    ----------
    diameters_m : sequence of float
        Increasing diameters ``2 r``, m.
    boundary_pitches_m : sequence of float
        ``q`` at each, m.

    Returns
    -------
    envelope_m, where_m : numpy.ndarray
        ``max`` of ``q`` over this and every larger diameter, m, and the diameter
        attaining it, m (on the grid: a lower bound of the smallest pitch).

    Notes
    -----
    The staircase of chapter "The smallest pitch" (``book/06_min_pitch.md``), section "How
    the answer depends on the disc".
    """
    d = np.asarray(diameters_m, float)
    q = np.asarray(boundary_pitches_m, float)
    if d.ndim != 1 or np.any(np.diff(d) <= 0):
        raise invalid("diameters_m", diameters_m, "a 1-d sequence of diameters that increase", "m")
    if q.shape != d.shape:
        raise invalid(
            "boundary_pitches_m",
            boundary_pitches_m,
            f"one pitch per diameter ({d.size} values, as many as diameters_m)",
            "m",
        )
    envelope = np.maximum.accumulate(q[::-1])[::-1]
    where = np.empty_like(d)
    best = len(d) - 1
    for k in range(len(d) - 1, -1, -1):
        if q[k] >= q[best]:
            best = k
        where[k] = d[best]
    return envelope, where


# ------------------------------------------------------------------------ the smallest pitch


@dataclass(frozen=True)
class MinPitch:
    """The smallest feasible pitch and its critical contact.

    Attributes
    ----------
    pitch_m : float
        The smallest pitch, m, to about 1e-12 m: every pitch a little above it is
        feasible, every pitch a little below is not.
    turn_radius_m : float
        The U-turn disc's radius, m.
    critical : PathClearance
        The path at that pitch: where the benches touch (``head_radius_m``,
        ``benches``, ``contact``, ``contact_point``, ``xy``).
    scanned : tuple of (float, float)
        The pitches tried while bracketing the root, with their ``value_m``.
    proof : PathClearance
        The whole path at ``proved_pitch_m``, the answer rounded up to the micrometre (at
        least 0.5 um above it): ``proof.proved`` is True, no two benches touch there.
    """

    pitch_m: float
    turn_radius_m: float
    critical: PathClearance = field(repr=False)
    scanned: tuple[tuple[float, float], ...] = field(repr=False, default=())
    proof: PathClearance | None = field(repr=False, default=None)

    @property
    def proved_pitch_m(self) -> float:
        """The pitch at which the path is proved clear, m (NaN if the proof failed)."""
        p = self.proof
        return p.pitch_m if p is not None and p.proved else math.nan

    def describe(self) -> str:
        """One sentence for a person."""
        c = self.critical
        name = CONTEST_DRAGON.bench_name if c.contact is None else _bench_namer(c)
        contact = c.contact
        where = (
            f"the {contact.corner} corner of the {name(contact.corner_bench)} touches the "
            f"{contact.edge} of {name(contact.edge_bench)}"
            if contact is not None
            else "no pair of benches comes close"
        )
        return (
            f"smallest pitch for the {2 * self.turn_radius_m:g} m U-turn disc: "
            f"{self.pitch_m:.9f} m; at that pitch {where} when the head is "
            f"{c.head_radius_m:.6f} m from the centre"
        )


def _bench_namer(c: PathClearance):
    n = (c.xy.shape[0]) - 1
    return (
        Dragon(n_benches=n).bench_name
        if n != CONTEST_DRAGON.n_benches
        else (CONTEST_DRAGON.bench_name)
    )


def _bracket(
    f,
    lo: float,
    step: float,
    hi_max: float,
    what: str,
    feasible_at_lo: ValueError | None = None,
    probe=None,
):
    """First pair of grid pitches ``lo, lo + step, ...`` with ``f`` <= 0 then > 0.

    ``feasible_at_lo``: the error raised if ``f(lo) > 0`` (default: about ``pitch_range``).
    ``probe(p, q)``, if given, is asked before each ``f(q)``: when it returns True (it has
    found the change between ``p`` and ``q`` itself), the walk stops there, and ``f(q)``
    is not evaluated (returned as None).
    """
    scanned = []
    p = lo
    v = f(p)
    scanned.append((p, v))
    if v > 0:
        raise feasible_at_lo or invalid(
            "pitch_range",
            (lo, hi_max),
            f"a range whose lower end is infeasible (at {lo!r} m {what} is already feasible: "
            "pass a smaller pitch_range[0])",
            "m",
        )
    while True:
        q = min(p + step, hi_max)
        if probe is not None and probe(p, q):
            return p, q, v, None, scanned
        w = f(q)
        scanned.append((q, w))
        if w > 0:
            return p, q, v, w, scanned
        if q >= hi_max:
            raise invalid(
                "pitch_range",
                (lo, hi_max),
                f"a range whose upper end is feasible (at {hi_max!r} m {what} is still "
                "infeasible: pass a larger pitch_range[1])",
                "m",
            )
        p, v = q, w


def _pitch_range(pitch_range, dragon, turn_radius, start_turn):
    if pitch_range is None:
        lo = max(dragon.width_m, 1.001 * turn_radius / start_turn)
        return lo, max(4 * lo, 2.0)
    if np.ndim(pitch_range) != 1 or len(pitch_range) != 2:
        raise invalid("pitch_range", pitch_range, "(lo, hi) with 0 < lo < hi (finite)", "m")
    lo = check_positive("pitch_range[0]", pitch_range[0], "m")
    hi = check_number("pitch_range[1]", pitch_range[1], "m", low=lo, low_open=True)
    return lo, hi


def min_pitch(
    turn_radius: float = TURN_RADIUS_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
    pitch_range: tuple[float, float] | None = None,
    scan_step_m: float = 0.05,
) -> MinPitch:
    """The smallest pitch with which the head coils in to the U-turn disc without collision.

    Parameters
    ----------
    turn_radius : float
        Radius of the U-turn disc, m (contest Q3: 4.5, the disc of diameter 9 m).
    dragon : Dragon
        The dragon (default: the contest's).
    start_turn : float
        The head starts on this turn of each spiral tried (contest: 16).
    pitch_range : (float, float), optional
        Pitches to search, m. Default: from the bench width (or the smallest pitch that
        starts the head outside the disc) to four times that.
    scan_step_m : float
        The range is walked up in steps of this until the first feasible pitch; the root
        is then found between the last infeasible and the first feasible one. (Before the
        whole path is checked at the next step, the pair overlapping at the last one is
        followed alone; where it clears within the step and the whole path is clear at
        its root, that root is the answer, and the full check at the step is spared.)

    Returns
    -------
    MinPitch
        ``.pitch_m`` (to about 1e-12 m) and ``.critical``: where and which benches touch.

    Notes
    -----
    Feasibility is decided over the whole path (:func:`path_clearance`), so a contact that
    comes and goes before the head reaches the disc counts. The walk up the range finds
    the lowest change from infeasible to feasible on its grid: a feasible window narrower
    than ``scan_step_m`` below it would be missed (the book's chapter "The smallest pitch"
    shows the separation against the pitch for the contest's dragon; it is increasing).
    """
    turn_radius = check_positive("turn_radius", turn_radius, "m")
    scan_step_m = check_positive("scan_step_m", scan_step_m, "m")
    lo, hi = _pitch_range(pitch_range, dragon, turn_radius, start_turn)
    _check_path(lo, turn_radius, start_turn)
    # the walk's first scan would refuse this too, but as if the pitch were the caller's
    _check_no_leap(lo, turn_radius, dragon, start_turn, which="the smallest pitch searched,")

    def full(p: float, quick: bool = False, prove: bool = False) -> PathClearance:
        return _path_clearance(p, turn_radius, dragon, start_turn, _CAP_M, quick, prove)

    # Walk up to the first feasible pitch; below it only the sign matters (quick).
    walked = {}

    def sign_value(p: float) -> float:
        walked[p] = full(p, quick=True)
        return walked[p].value_m

    no_collision = None
    if pitch_range is None:  # lo is the smallest pitch whose start turn lies outside the disc
        no_collision = invalid(
            "turn_radius",
            turn_radius,
            "a turn_radius small enough that the tightest admissible spiral collides, or a "
            f"larger start_turn (with start_turn = {start_turn!r}, already at {lo:.6g} m, the "
            "smallest pitch whose start lies outside the disc (or the bench width), no "
            "benches collide on the way in, so no collision limits the pitch)",
            "m",
        )

    def root(f, a: float, b: float) -> float:
        """The root of ``f`` in ``(a, b)``, on its feasible side."""
        p_star = brentq(f, a, b, xtol=1e-13, rtol=4 * np.finfo(float).eps, maxiter=200)
        step = 1e-13
        while f(p_star) <= 0 and p_star < b:  # the feasible side of the root
            p_star, step = min(p_star + step, b), 2 * step
        return p_star

    found = []

    def probe(p: float, q: float) -> bool:
        """Before a full scan at ``q``: the overlap seen at ``p``, followed alone to its
        root below ``q``; if the whole path is clear there, that is the change (below it
        that pair still overlaps). Spares the full scan at the first feasible grid pitch."""
        local = _Tracked.of(walked[p], turn_radius, dragon)
        if not local(p) < 0 < local(q):
            return False
        p_star = root(local, p, q)
        critical = full(p_star)
        found.append((p_star, critical))
        return critical.feasible

    a, b, _, w, scanned = _bracket(sign_value, lo, scan_step_m, hi, "the path", no_collision, probe)
    if w is None:  # the probe found it: the root, and the whole path clear there
        p_star, critical = found[-1]
    else:
        # Root: on the critical valley at b alone (cheap), then the whole path is checked
        # at the root; if another valley turns out lower there, the root is sought again.
        clear = walked[b]
        while True:
            local = _Tracked.of(clear, turn_radius, dragon)
            f = local if local(a) < 0 < local(b) else (lambda p: full(p).value_m)
            p_star = root(f, a, b)
            critical = full(p_star)
            if critical.feasible:
                break
            a, clear = p_star, full(b)  # another valley is lower at p_star: bracket again
    # The proof, a little above the root (at the root itself the clearance is 0).
    proof = full(math.ceil((p_star + 5e-7) * 1e6) / 1e6, prove=True)
    return MinPitch(float(p_star), turn_radius, critical, tuple(scanned), proof)


class _Tracked:
    """The separation at one pitch of the pair ``benches``, minimised over positions near
    the front handle's radius ``front_radius_m`` (bounded Brent on that radius).

    :meth:`of` follows the pair that is critical in a :class:`PathClearance`.
    """

    def __init__(self, benches, front_radius_m: float, turn_radius: float, dragon: Dragon):
        i, j = benches
        self.m, self.turn_radius, self.dragon = j - i, turn_radius, dragon
        self.spacings = dragon.spacings_m[i:] if i == 0 else dragon.spacings_m[1:]
        self.spacings = self.spacings[: self.m + 1]
        self.head = i == 0
        self.r = float(front_radius_m)

    @classmethod
    def of(cls, clear: PathClearance, turn_radius: float, dragon: Dragon) -> _Tracked:
        i = clear.benches[0]
        return cls(clear.benches, float(np.hypot(*clear.xy[i])), turn_radius, dragon)

    def __call__(self, pitch: float) -> float:
        spiral = Spiral(pitch)
        idx = np.array([0])

        def sep(r: float) -> float:
            one = _benches(spiral, None, self.spacings, self.dragon, theta=[r / spiral.b])
            return float(_separations(one, idx, np.array([self.m]))[0])

        width = 0.05
        for _ in range(6):
            lo = self.r - width
            if self.head:  # the head stops at the disc
                lo = max(lo, self.turn_radius)
            res = minimize_scalar(
                sep, bounds=(lo, self.r + width), method="bounded", options={"xatol": 1e-12}
            )
            inside = res.x < self.r + width - 1e-6 and (res.x > lo + 1e-6 or lo > self.r - width)
            if inside:
                return float(res.fun)
            width *= 2
        return float(res.fun)


def boundary_pitch(
    turn_radius: float = TURN_RADIUS_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    pitch_range: tuple[float, float] | None = None,
    scan_step_m: float = 0.05,
) -> float:
    """The smallest pitch if only the moment the head reaches the disc were checked, m.

    This is the tempting shortcut, and it is wrong: a contact on the way in can come and
    go before the head reaches the boundary (chapter "The smallest pitch").
    """
    turn_radius = check_positive("turn_radius", turn_radius, "m")
    scan_step_m = check_positive("scan_step_m", scan_step_m, "m")
    lo, hi = _pitch_range(pitch_range, dragon, turn_radius, MAX_TURNS)

    def value(p: float) -> float:
        return float(clearance_along_path(p, [turn_radius], dragon=dragon, margin_m=_CAP_M)[0][0])

    a, b, *_ = _bracket(value, lo, scan_step_m, hi, "the moment at the boundary")
    p = brentq(value, a, b, xtol=1e-13, rtol=4 * np.finfo(float).eps, maxiter=200)
    return float(p if value(p) > 0 else np.nextafter(p, np.inf))


# ----------------------------------------------------- the critical passage, frame by frame


class CriticalPassage(NamedTuple):
    """The head coiling in past the critical contact at the smallest pitch, frame by frame.

    Attributes
    ----------
    pitch_m, turn_radius_m : float
        The smallest pitch and the U-turn disc's radius, m.
    from_radius_m : float
        The head's radius in the first frame, m.
    radii_m : numpy.ndarray, shape (n,)
        The head's radius in each frame, decreasing to ``turn_radius_m``, m; one frame is
        the critical moment.
    value_m : numpy.ndarray, shape (n,)
        The smallest separation of any two non-adjacent benches in each frame, capped at
        0.3 m, m.
    benches : numpy.ndarray of int, shape (n, 2)
        The pair attaining it (``(-1, -1)`` where no pair comes within 0.3 m).
    critical_frame : int
        The frame of the critical contact.
    contact_point : numpy.ndarray, shape (2,)
        The contact corner at the critical moment, m.
    motion : Motion
        The dragon in each frame (:func:`motion_at_radius`).
    curve_r_m, curve_value_m : numpy.ndarray
        The clearance curve from the disc out to ``from_radius_m`` (:func:`clearance_curve`),
        m.
    """

    pitch_m: float
    turn_radius_m: float
    from_radius_m: float
    radii_m: np.ndarray
    value_m: np.ndarray
    benches: np.ndarray
    critical_frame: int
    contact_point: np.ndarray
    motion: Motion
    curve_r_m: np.ndarray
    curve_value_m: np.ndarray


def critical_passage(
    answer: MinPitch,
    *,
    from_radius_m: float | None = None,
    frames: int = 20,
    n_curve: int = 200,
    dragon: Dragon = CONTEST_DRAGON,
    start_turn: float = START_TURN,
) -> CriticalPassage:
    """The frames of the head's passage past the critical contact, at the smallest pitch.

    Parameters
    ----------
    answer : MinPitch
        From :func:`min_pitch`.
    from_radius_m : float, optional
        The head's radius in the first frame, m (default: 0.7 m outside the disc; more
        than ``answer.turn_radius_m``). The last frame has the head at the disc's boundary.
    frames : int
        Number of frames (>= 2): ``frames - 1`` evenly spaced radii, and the critical one.
    n_curve : int
        Radii of the clearance curve (>= 2).
    dragon, start_turn
        As passed to :func:`min_pitch`.

    Returns
    -------
    CriticalPassage
        The frames' radii, separations, closest pairs and states, and the curve.

    Notes
    -----
    The animation of chapter "The smallest pitch" (``book/06_min_pitch.md``).
    """
    p, big_r = answer.pitch_m, answer.turn_radius_m
    r0 = (
        big_r + 0.7
        if from_radius_m is None
        else check_number("from_radius_m", from_radius_m, "m", low=big_r, low_open=True)
    )
    frames = check_integer("frames", frames, low=2)
    r_crit = answer.critical.head_radius_m
    radii = np.sort(np.r_[np.linspace(r0, big_r, frames - 1), r_crit])[::-1]
    value, i, j = clearance_along_path(p, radii, dragon=dragon, margin_m=0.3)
    motion = motion_at_radius(p, radii, dragon=dragon, start_turn=start_turn)
    curve_r, curve_value = clearance_curve(p, big_r, r0, n=n_curve, dragon=dragon)
    return CriticalPassage(
        pitch_m=p,
        turn_radius_m=big_r,
        from_radius_m=float(r0),
        radii_m=radii,
        value_m=value,
        benches=np.stack([i, j], axis=1),
        critical_frame=int(np.argmin(np.abs(radii - r_crit))),
        contact_point=answer.critical.contact_point,
        motion=motion,
        curve_r_m=curve_r,
        curve_value_m=curve_value,
    )
