"""Question 2: the latest moment the dragon can go on coiling in with no benches colliding.

Let :math:`g(t)` be the smallest separation (``dragon_lib.collision``) over every pair
of benches that do not share a handle. :math:`g` is continuous, positive while all
benches are apart and zero at the first contact, so the answer is the first root of
:math:`g`:

1. scan :math:`g` on a coarse grid of moments (``scan_step_s``, default 1 s), in
   chunks, until it first turns negative;
2. between the last moment that is clear and the first that is not, and around every
   sampled valley of :math:`g` shallower than 3 cm (where a brief contact could hide
   between two samples), scan again on a finer grid (so the first of several roots is
   the one taken), then bracket the root
   and polish it with ``scipy.optimize.brentq`` to ``1e-9`` s or better. Only the benches
   that can be involved are recomputed (the chain up to the last of them), so each
   evaluation is cheap.

Around the answer: :func:`stops_by_pitch` runs it for many pitches (and
:func:`stop_summary` sorts the results into their three kinds), :func:`motion_near` replays
the coil-in of a stop at other moments, and :func:`pair_clearance` follows the clearance of
the two benches that touch.

Explained in chapter "When coiling in must stop" (``book/05_collision.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from ._vec import dot, norm
from .coiling import Leap, Motion, centre_time, coil_in, first_leap
from .collision import (
    CORNERS,
    Boxes,
    Contact,
    bench_boxes,
    bench_outlines,
    box_separation,
    candidate_pairs,
    clearance,
    contact_features,
    min_separation,
    select_boxes,
)
from .contest import HEAD_SPEED_M_S, PITCH_M, START_TURN
from .dragon import CONTEST_DRAGON, Dragon
from .paths import Spiral
from .validation import check_number, check_positive, check_with, invalid

__all__ = [
    "CollisionStop",
    "FirstContactProof",
    "StopSummary",
    "check_contact",
    "collision_stop",
    "contact_offsets",
    "motion_near",
    "pair_clearance",
    "pair_clearance_text",
    "prove_first_contact",
    "separation_curve",
    "stop_summary",
    "stops_by_pitch",
]

_MARGIN_M = 0.05  # broad phase of the scan (must exceed _DIP_M): farther pairs are left out
_CHUNK = 64  # moments per chunk of the coarse scan
_MAX_MOMENTS = 200_000  # coarse scan moments at most (the contest's scan has 443)
_FINE = 32  # sub-intervals of the fine scan inside the bracketing step
_DIP_M = 0.03  # sampled valleys of the separation shallower than this are looked into
_PROOF_MARGINS_S = (1e-6, 1e-5, 1e-4, 1e-3)  # how far before a contact its proof reaches


class FirstContactProof(NamedTuple):
    """The proof that a stop's contact is the first (:func:`prove_first_contact`).

    Attributes
    ----------
    proved : bool
        True if no two benches touch at any moment from the start to ``until_s``.
    until_s : float
        ``stop.t - margin_s``, s.
    margin_s : float
        How far before the contact the proof reaches, s (the smallest of the margins
        tried that could be proved; at the contact itself the clearance is zero).
    lower_bound_m : float
        The proved lower bound of every pair's clearance up to ``until_s``, m.
    evaluations : int
        Pair evaluations of the proof.
    """

    proved: bool
    until_s: float
    margin_s: float
    lower_bound_m: float
    evaluations: int


@dataclass(frozen=True)
class CollisionStop:
    """When coiling in must stop, and the dragon at that moment.

    Attributes
    ----------
    collides : bool
        True if two benches touch (``outcome == "contact"``).
    t : float
        The latest moment the dragon can coil in without collision, s; when no benches
        touch, the moment a handle would leap (``outcome == "leap"``) or the head reaches
        the centre (``"centre"``).
    xy : numpy.ndarray, shape (n_handles, 2)
        Handle positions at ``t``, m (for a leap: just before it, at the float before
        ``t``).
    speed : numpy.ndarray, shape (n_handles,)
        Handle speeds at ``t``, m/s.
    benches : tuple of int
        The two benches that touch (bench 0 is the head bench, bench ``k`` the one whose
        front handle is handle ``k``); empty if none do.
    contact : Contact or None
        Which corner of which bench meets which edge of the other.
    contact_point : numpy.ndarray, shape (2,)
        Where: the touching corner, m (NaN if no contact).
    clearance_m : float
        The clearance of the two benches at ``t`` (zero to within the root's tolerance).
    motion : Motion
        The state at ``t`` as a one-moment ``Motion``.
    leap : Leap or None
        Where the model stops describing a dance (``dragon_lib.first_leap``) when that
        comes before any contact; else None.
    proof : FirstContactProof or None
        For a contact found with ``prove=True``: the proof that no benches touch earlier
        (:func:`prove_first_contact`).
    """

    collides: bool
    t: float
    xy: np.ndarray
    speed: np.ndarray
    benches: tuple[int, ...]
    contact: Contact | None
    contact_point: np.ndarray
    clearance_m: float
    motion: Motion = field(repr=False)
    leap: Leap | None = None
    proof: FirstContactProof | None = field(default=None, repr=False)

    @property
    def outcome(self) -> str:
        """``"contact"`` (two benches touch), ``"leap"`` (a handle would leap first: the
        model stops describing a dance) or ``"centre"`` (the head reaches the centre)."""
        if self.collides:
            return "contact"
        return "centre" if self.leap is None else "leap"

    def describe(self) -> str:
        """One sentence for a person."""
        if self.leap is not None:
            return f"no two benches touch before the model breaks down: {self.leap.describe()}"
        if not self.collides:
            return (
                f"no collision: the head reaches the spiral's centre at {self.t:.6f} s "
                "with no two benches touching"
            )
        name = self.motion.dragon.bench_name
        c = self.contact
        return (
            f"coiling in must stop at {self.t:.6f} s: the {c.corner} corner of the "
            f"{name(c.corner_bench)} touches the {c.edge} of {name(c.edge_bench)}"
        )


def prove_first_contact(
    stop: CollisionStop, margins_s: Sequence[float] = _PROOF_MARGINS_S
) -> FirstContactProof:
    """Prove that no two benches touch before ``stop.t`` (to within a margin).

    ``collision_stop`` finds the contact by sampling and a safeguard for brief contacts;
    this runs question 3's whole-path check (:func:`dragon_lib.pitch.path_clearance`, a
    proof between samples: the chapter "The smallest pitch") on the coil-in from the start
    to the moment ``margin_s`` before the contact, for each margin in turn until one is
    proved. With the root of the pair's clearance at ``stop.t``, that makes ``stop.t`` the
    first contact at any instant, to within the margin.

    Raises
    ------
    ValueError
        If the stop is not a contact (``stop.outcome != "contact"``).
    RuntimeError
        If the check finds benches overlapping before the contact (a stop that is not the
        first contact: ``collision_stop`` with ``prove=True`` corrects itself instead).
    """
    if stop.outcome != "contact":
        raise invalid(
            "stop", stop.outcome, 'a stop whose outcome is "contact" (nothing to prove)', ""
        )
    proof, clear = _check_before(stop, margins_s)
    if proof is None:
        raise RuntimeError(
            f"benches overlap before the contact at {stop.t:.6f} s (pitch "
            f"{stop.motion.spiral.pitch_m!r} m): benches {clear.benches}, the head "
            f"{clear.head_radius_m:.6f} m from the centre"
        )
    return proof


def _check_before(stop: CollisionStop, margins_s: Sequence[float]):
    """The whole-path check from the start to ``margin`` before the contact, for each
    margin until one is proved: ``(proof, clearance)``, or ``(None, clearance)`` where
    benches overlap before the contact."""
    from .pitch import path_clearance  # pitch imports coiling, as this module does

    spiral, here, speed = _head_place(stop)
    start_turn = float(spiral.theta_at(here + speed * stop.t)) / (2 * math.pi)
    proof = clear = None
    for margin in margins_s:
        margin = check_positive("margins_s", margin, "s")
        radius = spiral.b * float(spiral.theta_at(here + speed * margin))
        clear = path_clearance(
            spiral.pitch_m, radius, dragon=stop.motion.dragon, start_turn=start_turn
        )
        if clear.value_m < 0:
            return None, clear
        proof = FirstContactProof(
            clear.proved, stop.t - margin, margin, clear.lower_bound_m, clear.evaluations
        )
        if proof.proved:
            break
    return proof, clear


def _head_place(stop: CollisionStop) -> tuple[Spiral, float, float]:
    """The stop's spiral, the head's arc length from the centre then (m) and its speed."""
    motion = stop.motion
    here = float(motion.spiral.arc_length(motion.theta[0, 0]))
    return motion.spiral, here, float(motion.speed[0, 0])


def _proved(found: CollisionStop, args) -> CollisionStop:
    """``found`` with its proof; where the proof meets benches overlapping before it (a
    contact too brief for the sampled search), the first root of that overlap instead."""
    for _ in range(8):
        proof, clear = _check_before(found, _PROOF_MARGINS_S)
        if proof is not None:
            return replace(found, proof=proof)
        # The overlap the proof met: the head there, back to a moment the pair is clear.
        spiral, here, speed = _head_place(found)
        there = float(spiral.arc_length(clear.head_radius_m / spiral.b))
        t_hit = found.t - (there - here) / speed
        pair = (np.array([clear.benches[0]]), np.array([clear.benches[1]]))
        step = 1e-3
        while _pair_separation(t_hit - step, pair, args)[0] <= 0:
            step *= 2
        better = _refine(t_hit - step, t_hit, args)
        if better is None or better.t >= found.t:
            raise RuntimeError("collision_stop: an overlap met by the proof was not found again")
        found = better
    raise RuntimeError("collision_stop: the proof kept meeting earlier overlaps")


def _motion(t, pitch, dragon, head_speed, start_turn) -> Motion:
    return coil_in(t, pitch, dragon=dragon, head_speed=head_speed, start_turn=start_turn)


def separation_curve(
    times: np.ndarray,
    pitch: float = PITCH_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    margin_m: float = _MARGIN_M,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The smallest separation over all non-adjacent bench pairs at each of ``times``.

    Returns ``(g, i, j)``: ``g`` in m (capped at ``margin_m``), and the pair attaining it
    (``-1`` where none comes within ``margin_m``). See :func:`dragon_lib.collision.min_separation`.
    """
    motion = _motion(np.asarray(times, float), pitch, dragon, head_speed, start_turn)
    return min_separation(bench_boxes(motion.xy, dragon), margin_m)


def collision_stop(
    pitch: float = PITCH_M,
    *,
    dragon: Dragon = CONTEST_DRAGON,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    scan_step_s: float = 1.0,
    t_start: float = 0.0,
    prove: bool = True,
) -> CollisionStop:
    """The latest moment up to which the dragon can coil in with no benches overlapping.

    Parameters
    ----------
    pitch, dragon, head_speed, start_turn
        As in :func:`dragon_lib.coil_in` (defaults: the contest's Q1/Q2).
    scan_step_s : float
        Step of the coarse scan, s (> 0). The answer does not depend on it as long as
        no contact comes and goes unseen within one step. Some contacts are brief (at
        pitch 0.425 m the head bench grazes the next turn for about 0.4 s), so every
        shallow valley of the sampled separation is scanned again finely. With that,
        the default 1 s gives the same moments as 0.1 s at 34 pitches from 0.41 to
        0.75 m (2 s does not at four of them); it is a safeguard, not a proof that no
        shorter contact exists.
    t_start : float
        Start of the scan, s (the benches must be clear then).
    prove : bool
        Prove that the contact found is the first (:func:`prove_first_contact`, kept in
        ``.proof``). Where the proof meets benches overlapping earlier (a contact too brief
        for the samples and the valley safeguard: near a width at which the first contact
        changes pair, it can last milliseconds), the first root of that overlap is taken
        instead and proved in turn. About 0.4 s more.

    Returns
    -------
    CollisionStop
        ``.t`` (s), ``.xy`` (n_handles, 2), ``.speed`` (n_handles,), ``.benches``,
        ``.contact`` and ``.contact_point``; ``.collides`` is False if no benches touch
        before a handle would leap (``.outcome == "leap"``, ``.leap``: where the model
        stops describing a dance, :func:`dragon_lib.first_leap`) or the head reaches the
        centre (``"centre"``).

    Raises
    ------
    ValueError
        For invalid parameters (see :func:`dragon_lib.coil_in`), a non-positive or
        non-finite ``scan_step_s``, or benches already overlapping at ``t_start``.
    """
    scan_step_s = check_positive("scan_step_s", scan_step_s, "s")
    t_end = centre_time(pitch, head_speed, start_turn)
    leap = first_leap(pitch, dragon=dragon, head_speed=head_speed, start_turn=start_turn)
    if leap is not None:  # the model holds up to (not at) the leap: scan to the float before
        t_end = float(np.nextafter(leap.t, -np.inf))
    check_with(  # t_start itself is kept, as passed, for the message below
        "t_start",
        t_start,
        f"t_start < {t_end:.6g} s (finite), before the head reaches the spiral's centre"
        + ("" if leap is None else " or a handle would leap (dragon_lib.first_leap)"),
        lambda t: t < t_end,
        "s",
    )
    moments = (t_end - float(t_start)) / scan_step_s
    if moments > _MAX_MOMENTS:  # e.g. a crawling head: say so rather than fill the memory
        raise invalid(
            "(head_speed, scan_step_s)",
            (head_speed, scan_step_s),
            f"at most {_MAX_MOMENTS} scan moments from t_start to the centre (here "
            f"{moments:.3g}): scan_step_s >= {(t_end - float(t_start)) / _MAX_MOMENTS:.3g} s, "
            "or a faster head",
            "",
        )
    args = (pitch, dragon, head_speed, start_turn)
    grid = np.append(np.arange(t_start, t_end, scan_step_s), t_end)
    g0 = min_separation(bench_boxes(_motion(grid[:1], *args).xy, dragon), _MARGIN_M)[0][0]
    if g0 <= 0:
        raise invalid(
            "t_start",
            t_start,
            f"a moment with every bench clear (benches overlap then: separation {g0:.3g} m)",
            "s",
        )
    # The search looks at the pairs led by benches 0 and 1 (_lead_separation) when a proof
    # follows, which covers every pair; where it finds no contact, every pair is scanned.
    found = _search(grid, args, lead=prove)
    if found is None and prove:
        found = _search(grid, args, lead=False)
    if found is not None:
        return _proved(found, args) if prove else found
    if leap is not None:
        return replace(_result(t_end, args, collides=False), t=leap.t, leap=leap)
    return _result(t_end, args, collides=False)


def _search(grid: np.ndarray, args, *, lead: bool) -> CollisionStop | None:
    """The first contact the coarse scan on ``grid`` finds (its valleys looked into, its
    bracketing step refined), or None; ``lead``: only the pairs led by bench 0 or 1
    (:func:`_lead_separation`), else every pair."""
    for lo in range(0, grid.size, _CHUNK):
        times = grid[max(lo - 1, 0) : lo + _CHUNK]
        if lead:
            boxes, g = _lead_separation(times, args)
        else:
            boxes = bench_boxes(_motion(times, *args).xy, args[1])
            g, _, _ = min_separation(boxes, _MARGIN_M)
        hit = np.flatnonzero(g <= 0)
        end = int(hit[0]) if hit.size else g.size - 1
        # A brief contact can fall between two samples. Where the sampled separation has a
        # shallow valley (a local minimum below _DIP_M), look inside it on a fine grid.
        valley = (
            np.flatnonzero(
                (g[1:end] < _DIP_M) & (g[1:end] <= g[: end - 1]) & (g[1:end] <= g[2 : end + 1])
            )
            + 1
        )
        for k in valley:
            bracket = _valley_contact(
                times[k - 1 : k + 2], select_boxes(boxes, slice(k - 1, k + 2)), args
            )
            if bracket is not None:
                found = _refine(*bracket, args)
                if found is not None:
                    return found
        if hit.size:
            found = _refine(times[end - 1], times[end], args)
            if found is not None:
                return found
            raise RuntimeError("collision_stop: a sampled overlap was not found again")
    return None


def _lead_separation(times: np.ndarray, args) -> tuple[Boxes, np.ndarray]:
    """The search's view of ``times``: the boxes of the shortest chain holding every bench
    that can come within ``_MARGIN_M`` of bench 0 or 1, and the smallest separation of the
    pairs led by bench 0 or 1 at each moment (at most ``_MARGIN_M``).

    Why those pairs: behind the head every spacing is the same, so the chain behind any
    handle ``i >= 1`` is a function of that handle's place alone (each next handle is the
    nearest root of the same equation). Bench pair ``(i, i + m)`` at time ``t`` is thus
    congruent to pair ``(1, 1 + m)`` at the earlier moment when handle 1 was where handle
    ``i`` is at ``t``: a first contact is led by bench 0 or 1, unless handle ``i`` is still
    outside where handle 1 started. That exception, and the chain's length (how far back a
    bench can still reach the two leading ones, from the handles' radii at the two ends of
    ``times``), are left to the proof that follows a contact found
    (:func:`prove_first_contact`, every pair at every instant), which corrects the search
    where it missed an earlier contact; where the search finds none, ``collision_stop``
    scans every pair.
    """
    pitch, dragon, head_speed, start_turn = args
    ends = bench_boxes(_motion(times[[0, -1]], *args).xy, dragon)  # (2, n_benches)
    # The origin in each box's frame: the box's nearest point is this far from the centre
    # of the spiral, and its farthest (a corner, the radius being convex) at most this far.
    c, u = ends.centre, ends.u
    along = np.abs(dot(c, u))
    across = np.abs(c[..., 0] * u[..., 1] - c[..., 1] * u[..., 0])
    nearest = np.hypot(
        np.maximum(along - ends.half_length, 0.0), np.maximum(across - ends.half_width, 0.0)
    )
    farthest = np.hypot(along + ends.half_length, across + ends.half_width)
    lead = farthest[:, :2].max(axis=1, keepdims=True)
    near = np.flatnonzero((nearest <= lead + _MARGIN_M).any(axis=0))
    prefix = dragon.prefix(int(near.max()) + 3)  # two handles of slack
    boxes = bench_boxes(_motion(times, pitch, prefix, head_speed, start_turn).xy, prefix)
    nb = prefix.n_benches
    i = np.r_[np.zeros(max(nb - 2, 0), int), np.ones(max(nb - 3, 0), int)]
    j = np.r_[np.arange(2, nb), np.arange(3, nb)]
    if i.size == 0:
        return boxes, np.full(times.size, _MARGIN_M)
    s = box_separation(select_boxes(boxes, (slice(None), i)), select_boxes(boxes, (slice(None), j)))
    return boxes, np.minimum(s.min(axis=1), _MARGIN_M)


def _pair_separation(t, pairs, args):
    """Separation of each candidate pair at moment ``t``, on the shortest chain needed."""
    pitch, dragon, head_speed, start_turn = args
    i, j = pairs
    prefix = dragon.prefix(int(j.max()) + 1)
    motion = _motion([t], pitch, prefix, head_speed, start_turn)
    boxes = bench_boxes(motion.xy[0], prefix)
    sel_i, sel_j = select_boxes(boxes, i), select_boxes(boxes, j)
    return box_separation(sel_i, sel_j)


def _valley_contact(times: np.ndarray, boxes, args) -> tuple[float, float] | None:
    """Look for an overlap inside a sampled valley ``times = (t0, t1, t2)`` of the separation
    (``boxes``: the benches at those three moments).

    The pairs that shape the valley (within ``2 * _DIP_M`` of touching at one of the three
    samples) are followed on a fine grid, on the shortest chain that holds them. Returns
    the first fine step ``(a, b)`` whose end overlaps, or None.
    """
    dragon = args[1]
    k, i, j = candidate_pairs(boxes, 2 * _DIP_M)
    if k.size == 0:
        return None
    s = box_separation(select_boxes(boxes, (k, i)), select_boxes(boxes, (k, j)))
    near = s <= 2 * _DIP_M
    pairs = np.unique(np.stack([i[near], j[near]]), axis=1)
    prefix = dragon.prefix(int(pairs[1].max()) + 1)
    fine = np.linspace(times[0], times[-1], 2 * _FINE + 1)
    motion = _motion(fine, args[0], prefix, args[2], args[3])
    fine_boxes = bench_boxes(motion.xy, prefix)
    sel = [select_boxes(fine_boxes, (slice(None), idx)) for idx in pairs]
    g = box_separation(*sel).min(axis=1)
    hit = np.flatnonzero(g <= 0)
    if hit.size == 0:
        return None
    m = int(hit[0])
    return float(fine[max(m - 1, 0)]), float(fine[m])


def _corner_speed_bound(motion: Motion) -> float:
    """Largest speed of any bench corner, m/s: ``|v_c| + rho |v_f - v_r| / d`` per bench.

    A bench is rigid: a corner moves with the bench centre's velocity plus the turn rate
    (at most ``|v_f - v_r| / d``) times its distance from the centre (at most the
    half-diagonal ``rho``).
    """
    v = motion.velocity
    front, rear = v[:, :-1], v[:, 1:]
    d = motion.dragon.spacings_m
    rho = np.hypot(0.5 * d + motion.dragon.hole_offset_m, 0.5 * motion.dragon.width_m)
    centre = 0.5 * norm(front + rear)
    turn = norm(front - rear) / d
    return float((centre + rho * turn).max())


def _refine(t_clear: float, t_hit: float, args) -> CollisionStop | None:
    """First root of the smallest separation in ``[t_clear, t_hit]``, to 1e-9 s or better
    (None if the fine scan finds every bench clear throughout).

    A fine scan of the step finds the first sub-interval ``[a, b]`` where the separation
    turns negative. Over ``[a, b]`` a pair's separation changes by at most ``L (b - a)``,
    ``L`` twice the largest corner speed, so only pairs within ``L (b - a) / 2`` of
    touching at ``a`` or ``b`` can reach zero first; brentq runs on those alone, on the
    shortest chain that holds them.
    """
    dragon = args[1]
    fine = np.linspace(t_clear, t_hit, _FINE + 1)
    motion = _motion(fine, *args)
    boxes = bench_boxes(motion.xy, dragon)
    reach = 1.25 * _corner_speed_bound(motion) * (fine[1] - fine[0])  # 25 % margin
    k, i, j = candidate_pairs(boxes, reach)
    s = box_separation(select_boxes(boxes, (k, i)), select_boxes(boxes, (k, j)))
    if not np.any(s <= 0):
        return None
    first = int(k[s <= 0].min())
    if first == 0:  # never expected: t_clear was seen clear
        raise RuntimeError(f"collision_stop: benches overlap at {t_clear!r} s, seen clear")
    a, b = fine[first - 1], fine[first]
    near = ((k == first - 1) | (k == first)) & (s <= reach)
    pairs = np.unique(np.stack([i[near], j[near]]), axis=1)

    def smallest(t: float) -> float:
        return float(_pair_separation(t, pairs, args).min())

    t_star = brentq(smallest, a, b, xtol=1e-12, rtol=4 * np.finfo(float).eps, maxiter=200)
    if smallest(t_star) < 0:  # report the clear side of the root
        t_star = float(np.nextafter(t_star, -np.inf))
    return _result(t_star, args, collides=True, pairs=pairs)


def _result(t: float, args, collides: bool, pairs=None) -> CollisionStop:
    pitch, dragon, head_speed, start_turn = args
    motion = _motion([t], *args)
    if not collides:
        return CollisionStop(
            False,
            float(t),
            motion.xy[0],
            motion.speed[0],
            (),
            None,
            np.full(2, np.nan),
            math.nan,
            motion,
        )
    s = _pair_separation(t, pairs, args)
    m = int(np.argmin(s))
    i, j = int(pairs[0, m]), int(pairs[1, m])
    corners = bench_outlines(motion.xy[0], dragon)
    contact = contact_features(corners[i], corners[j], i, j)
    point = corners[contact.corner_bench, CORNERS.index(contact.corner)]
    return CollisionStop(
        True,
        float(t),
        motion.xy[0],
        motion.speed[0],
        (i, j),
        contact,
        point,
        float(clearance(corners[i], corners[j])),
        motion,
    )


# --- around the answer ----------------------------------------------------------------------


def check_contact(stop: CollisionStop) -> CollisionStop:
    """``stop`` if it is a contact (``stop.collides``); else a ValueError in the one form.

    Figures of the moments before a contact need one (``dragon_lib.viz.stopping``).
    """
    if not stop.collides:
        raise invalid(
            "stop.collides", stop.collides, "stop.collides True (a CollisionStop with a contact)"
        )
    return stop


def motion_near(
    stop: CollisionStop,
    times_s,
    *,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
) -> Motion:
    """The coil-in of ``stop``'s spiral and dragon at other moments.

    Parameters
    ----------
    stop : CollisionStop
        Supplies the pitch (``stop.motion.spiral.pitch_m``) and the dragon.
    times_s : array_like, shape (n,)
        Moments, s.
    head_speed, start_turn
        As passed to :func:`collision_stop` (a ``CollisionStop`` does not keep them).

    Returns
    -------
    Motion
        :func:`dragon_lib.coil_in` at ``times_s``. Used for the animation and the slider of
        chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    return _motion(
        np.asarray(times_s, float),
        stop.motion.spiral.pitch_m,
        stop.motion.dragon,
        head_speed,
        start_turn,
    )


def contact_offsets(before_s: float, after_s: float, step_s: float) -> np.ndarray:
    """Moments relative to a contact, s: ``-before_s`` to ``after_s`` by ``step_s``, 0 among them.

    Parameters
    ----------
    before_s, after_s : float
        How far before and after the contact, s (>= 0; rounded to whole steps).
    step_s : float
        The step, s (> 0).

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``step_s * k`` for ``k`` from ``-round(before_s / step_s)`` to
        ``round(after_s / step_s)``, the one for ``k = 0`` exactly 0. The moments of the
        contact slider in chapter "When coiling in must stop" (``book/05_collision.md``).
    """
    before_s = check_number("before_s", before_s, "s", low=0.0)
    after_s = check_number("after_s", after_s, "s", low=0.0)
    step_s = check_positive("step_s", step_s, "s")
    n_before, n_after = round(before_s / step_s), round(after_s / step_s)
    offsets = step_s * np.arange(-n_before, n_after + 1)
    offsets[n_before] = 0.0
    return offsets


def pair_clearance(xy: np.ndarray, stop: CollisionStop) -> float:
    """Signed clearance of the two benches of ``stop.benches`` for handle positions ``xy``, m.

    Parameters
    ----------
    xy : numpy.ndarray, shape (n_handles, 2)
        Handle positions, m (of ``stop.motion.dragon``).
    stop : CollisionStop
        Supplies the pair and the dragon.

    Returns
    -------
    float
        :func:`dragon_lib.collision.clearance` of the pair: positive apart, zero touching,
        negative overlapping. Followed through the contact in chapter "When coiling in
        must stop" (``book/05_collision.md``).
    """
    i, j = check_contact(stop).benches
    corners = bench_outlines(xy, stop.motion.dragon)
    return float(clearance(corners[i], corners[j]))


def pair_clearance_text(xy: np.ndarray, stop: CollisionStop, t_s: float) -> str:
    """One line: the clearance of ``stop.benches`` for handle positions ``xy`` at ``t_s``.

    Parameters
    ----------
    xy : numpy.ndarray, shape (n_handles, 2)
        Handle positions, m.
    stop : CollisionStop
        Supplies the pair and the dragon.
    t_s : float
        The moment, s (printed, with its offset from ``stop.t``).

    Returns
    -------
    str
        The moment, the pair and :func:`pair_clearance` in m, with "apart", "touching"
        (within 1e-9 m) or "OVERLAPPING". Printed under the contact slider of chapter
        "When coiling in must stop" (``book/05_collision.md``).
    """
    i, j = stop.benches
    c = pair_clearance(xy, stop)
    name = stop.motion.dragon.bench_name
    state = "apart" if c > 1e-9 else ("touching" if c > -1e-9 else "OVERLAPPING")
    return (
        f"t = {t_s:.6f} s (t - t* = {t_s - stop.t:+.3f} s): clearance of {name(i)} and "
        f"{name(j)} = {c:+.6f} m ({state})"
    )


def stops_by_pitch(
    pitches: Sequence[float],
    *,
    dragon: Dragon = CONTEST_DRAGON,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    scan_step_s: float = 0.25,
) -> list[CollisionStop | None]:
    """:func:`collision_stop` for each pitch, ``None`` where the benches overlap at 0 s.

    Parameters
    ----------
    pitches : sequence of float
        Spiral pitches, m.
    dragon, head_speed, start_turn
        As in :func:`collision_stop`.
    scan_step_s : float
        Step of the coarse scan, s. A contact that begins and ends within one step can
        be missed: at some pitches between 0.40 and 0.65 m a first contact lasts under
        a second (0.425 m: about 0.4 s), so 1 s and 2 s steps report a later one. With
        0.25 s, the stops of 0.40 to 0.75 m agree with those of a 0.1 s scan.

    Returns
    -------
    list of CollisionStop or None
        ``None`` where benches already overlap at 0 s (the dragon cannot even be laid
        out on that spiral from the ``start_turn``-th turn outwards); otherwise the
        stop, whose ``.collides`` is False when the head reaches the centre with no
        contact.

    Notes
    -----
    Explained in chapter "When coiling in must stop" (``book/05_collision.md``, section
    "How the answer moves with the pitch").
    """
    scan_step_s = check_positive("scan_step_s", scan_step_s, "s")
    out: list[CollisionStop | None] = []
    for pitch in pitches:
        p = float(pitch)
        g0, _, _ = separation_curve(
            [0.0], p, dragon=dragon, head_speed=head_speed, start_turn=start_turn
        )
        out.append(
            None
            if g0[0] <= 0
            else collision_stop(
                p,
                dragon=dragon,
                head_speed=head_speed,
                start_turn=start_turn,
                scan_step_s=scan_step_s,
            )
        )
    return out


class StopSummary(NamedTuple):
    """The results of :func:`stops_by_pitch` as arrays, one entry per pitch.

    Attributes
    ----------
    kind : numpy.ndarray of str
        ``"start"`` (benches overlap at 0 s), ``"contact"`` (two benches touch),
        ``"leap"`` (a handle would leap first: the model stops describing a dance) or
        ``"centre"`` (the head reaches the centre with no contact).
    t_s : numpy.ndarray of float
        The stop time, s (0 for ``"start"``; the leap's moment for ``"leap"``).
    head_radius_m : numpy.ndarray of float
        The head's distance from the centre at the stop, m (NaN for ``"start"``).
    """

    kind: np.ndarray
    t_s: np.ndarray
    head_radius_m: np.ndarray


def stop_summary(stops: Sequence[CollisionStop | None]) -> StopSummary:
    """Kind, stop time and the head's distance from the centre of each stop.

    Parameters
    ----------
    stops : sequence of CollisionStop or None
        As from :func:`stops_by_pitch`.

    Returns
    -------
    StopSummary
        Three arrays of ``len(stops)``. Shown against the pitch in chapter "When coiling
        in must stop" (``book/05_collision.md``).
    """
    kind = np.array(["start" if s is None else s.outcome for s in stops])
    t = np.array([0.0 if s is None else s.t for s in stops])
    r = np.array([np.nan if s is None else float(np.hypot(*s.xy[0])) for s in stops])
    return StopSummary(kind, t, r)
