"""Question 4: the S-curve, the chain through the U-turn, the speeds, and what entering
deeper costs (where the chain breaks), against an independent construction and a
brute-force chain written here."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq, fsolve

import dragon_lib
from dragon_lib.collision import bench_boxes, min_separation
from dragon_lib.head_speed import max_head_speed
from dragon_lib.paths import UTurnPath
from dragon_lib.symbolic import s_curve_expressions
from dragon_lib.uturn import (
    HEAD_BENCH,
    chain_break_radius,
    chain_breaks,
    chain_jump,
    handle_track,
    head_peak_ratios,
    sampled_separation,
    u_turn,
    u_turn_clearance,
)

from reference import arc_between

PITCH, R, K = 1.7, 4.5, 2.0
B = PITCH / (2 * math.pi)


# ----------------------------------------------------------- an independent construction


def _spiral_point(theta):
    return np.array([B * theta * math.cos(theta), B * theta * math.sin(theta)])


def _reference_s_curve(k=K, radius=R):
    """Radii and centres by solving the tangency condition numerically (no sympy)."""
    th = radius / B
    a = _spiral_point(th)
    tangent = np.array([math.cos(th) - th * math.sin(th), math.sin(th) + th * math.cos(th)])
    tangent /= np.linalg.norm(tangent)
    n = np.array([-tangent[1], tangent[0]])  # towards the inside of the first arc
    (r2,) = fsolve(lambda r: np.linalg.norm((a + k * r * n) - (-a - r * n)) - (k + 1) * r, 1.0)
    c1, c2 = a + k * r2 * n, -a - r2 * n
    tp = c1 + k * r2 * (c2 - c1) / np.linalg.norm(c2 - c1)
    phi1 = math.acos(np.dot(a - c1, tp - c1) / (k * r2) ** 2)
    phi2 = math.acos(np.dot(tp - c2, -a - c2) / r2**2)
    return k * r2, r2, c1, c2, a, tp, phi1, phi2


def _reference_point(s, ref):
    """The path point at head arc length s (0 at A), by quadrature on the spirals."""
    r1, r2, c1, c2, a, tp, phi1, phi2 = ref
    th_a = R / B
    l1, l2 = r1 * phi1, r2 * phi2
    if s <= 0:  # coil-in, further out: arc length -s beyond A
        th = brentq(lambda t: arc_between(th_a, t, B) + s, th_a, th_a + 200)
        return _spiral_point(th)
    if s <= l1:
        ang = math.atan2(*(a - c1)[::-1]) - s / r1
        return c1 + r1 * np.array([math.cos(ang), math.sin(ang)])
    if s <= l1 + l2:
        ang = math.atan2(*(tp - c2)[::-1]) + (s - l1) / r2
        return c2 + r2 * np.array([math.cos(ang), math.sin(ang)])
    th = brentq(lambda t: arc_between(th_a, t, B) - (s - l1 - l2), th_a, th_a + 200)
    return -_spiral_point(th)


def _reference_chain(t, spacings, ref, step=0.01):
    """Each handle: scan back along the path for the first point a spacing away, brentq."""
    s = [t]
    pts = [_reference_point(t, ref)]
    for d in spacings:

        def gap(x, p=pts[-1], d=d):
            return np.linalg.norm(_reference_point(x, ref) - p) - d

        lo = s[-1] - d  # the chord is shorter than its arc
        while gap(lo) < 0:
            lo -= step
        x = brentq(gap, lo, lo + step if lo + step < s[-1] else s[-1], xtol=1e-14, rtol=1e-15)
        s.append(x)
        pts.append(_reference_point(x, ref))
    return np.array(pts)


# ------------------------------------------------------------------------------- tests


def test_s_curve_matches_the_contest_construction():
    path = UTurnPath()
    r1, r2, c1, c2, a, tp, phi1, phi2 = _reference_s_curve()
    assert path.radii == pytest.approx((r1, r2), abs=1e-12)
    assert path.turn_angle == pytest.approx(phi1, abs=1e-12) and phi1 == pytest.approx(
        phi2, abs=1e-12
    )
    pts = path.points
    for name, value in (("A", a), ("C1", c1), ("C2", c2), ("T", tp)):
        np.testing.assert_allclose(pts[name], value, atol=1e-12)
    assert path.length == pytest.approx(r1 * phi1 + r2 * phi2, abs=1e-12)
    assert path.radii[0] == pytest.approx(3.005418, abs=1e-6)
    assert path.length == pytest.approx(13.621245, abs=1e-6)


def test_length_does_not_depend_on_the_ratio():
    e = s_curve_expressions()
    assert e.dlength_dk == 0 and e.tangency == 0
    assert sp.simplify(e.r1 / e.r2 - e.k) == 0
    lengths = [UTurnPath(ratio=k).length for k in (0.5, 1.0, 2.0, 3.0, 7.0)]
    np.testing.assert_allclose(lengths, lengths[0], rtol=1e-14)
    for k in (0.5, 3.0):  # the independent construction agrees
        r1, r2, *_, phi1, phi2 = _reference_s_curve(k)
        assert r1 * phi1 + r2 * phi2 == pytest.approx(lengths[0], abs=1e-10)


def test_path_is_continuous_and_tangent_at_every_junction():
    path = UTurnPath()
    phi = path.turn_angle
    for q0 in (0.0, phi, 2 * phi):
        xy, tangent, _ = path._frame(np.array([q0 - 1e-12, q0 + 1e-12]))
        np.testing.assert_allclose(xy[0], xy[1], atol=1e-11)
        np.testing.assert_allclose(tangent[0], tangent[1], atol=1e-11)
    q = np.linspace(-20, 20, 4001)
    q = q[np.min(np.abs(q[:, None] - np.array([0, phi, 2 * phi])), axis=1) > 1e-3]
    h = 1e-6
    xy, tangent, ds = path._frame(q)
    fd = (path.position(q + h) - path.position(q - h)) / (2 * h)
    np.testing.assert_allclose(fd, tangent * ds[:, None], atol=1e-7)
    s = np.linspace(-80, 90, 171)
    np.testing.assert_allclose(path.arc_length(path.q_at(s)), s, atol=1e-12)


@pytest.mark.parametrize("t", [-100.0, -3.0, 0.0, 4.0, 9.5, 13.0, 50.0, 100.0])
def test_positions_match_an_independent_brute_force_chain(t):
    spacings = dragon_lib.CONTEST_DRAGON.spacings_m[:30]
    ref = _reference_chain(t, spacings, _reference_s_curve())
    dragon = dragon_lib.Dragon(n_benches=30)
    got = u_turn([t], dragon=dragon).xy[0]
    np.testing.assert_allclose(got, ref, atol=1e-9, rtol=0)


def test_speeds_match_finite_differences_also_across_junctions():
    times = np.linspace(-5.0, 60.0, 131)
    path = UTurnPath()
    h = 1e-4
    motion = u_turn(times)
    ahead = u_turn(times + h).xy
    behind = u_turn(times - h).xy
    fd = (ahead - behind) / (2 * h)
    # skip handles with a handle ahead (or themselves) crossing a junction within +-h:
    # a handle's acceleration jumps when one ahead of it crosses (the curvature jumps)
    s = path.arc_length(motion.theta)
    joins = np.array([0.0, path.arc_lengths[0], path.length])
    near = np.min(np.abs(s[..., None] - joins), axis=-1) < 2 * h * 1.7
    near = np.logical_or.accumulate(near, axis=1)
    err = np.linalg.norm(fd - motion.velocity, axis=-1)[~near]
    assert err.max() < 1e-7
    # and benches straddling a junction were among those checked
    straddle = np.any((s[:, :-1, None] > joins) & (s[:, 1:, None] < joins), axis=-1)
    assert straddle.sum() > 100
    np.testing.assert_allclose(np.linalg.norm(motion.velocity, axis=-1), motion.speed, rtol=1e-12)


def test_rigid_benches_and_spacings():
    motion = u_turn(np.arange(-100.0, 101.0))
    d = dragon_lib.CONTEST_DRAGON.spacings_m
    np.testing.assert_allclose(
        np.linalg.norm(np.diff(motion.xy, axis=1), axis=-1),
        np.broadcast_to(d, (201, d.size)),
        atol=1e-11,
    )
    e = motion.xy[:, :-1] - motion.xy[:, 1:]
    e /= np.linalg.norm(e, axis=-1, keepdims=True)
    v = motion.velocity
    np.testing.assert_allclose(np.sum(v[:, :-1] * e, -1), np.sum(v[:, 1:] * e, -1), atol=1e-12)
    assert motion.xy[100, 0] == pytest.approx(UTurnPath().points["A"], abs=1e-12)


def test_contest_summary_values():
    m = u_turn([-100.0, 0.0, 100.0])
    np.testing.assert_allclose(m.xy[1, 0], (-2.711856, -3.591078), atol=5e-7)
    np.testing.assert_allclose(m.xy[0, 0], (7.778034, 3.717164), atol=5e-7)
    assert np.all(m.speed[:, 0] == 1.0)


@pytest.mark.slow
def test_no_benches_overlap_during_the_u_turn():
    result = u_turn_clearance()
    assert result.clear and result.lower_bound_m > 0.1


@pytest.mark.parametrize(
    ("call", "word"),
    [
        (lambda: u_turn([0.0], pitch=-1), "pitch"),
        (lambda: u_turn([0.0], ratio=0), "ratio"),
        (lambda: u_turn([float("nan")]), "times"),
        (lambda: u_turn([-1e9]), "times"),
        (lambda: u_turn([0.0], head_speed=0), "head_speed"),
        (lambda: max_head_speed(limit=-2), "limit"),
        (lambda: max_head_speed(start_arc_m=50.0), "start_arc_m"),
        (lambda: UTurnPath(turn_radius_m=float("inf")), "turn_radius_m"),
        (lambda: max_head_speed(turn_radius=3.0), "cannot follow the S-curve"),
        (lambda: max_head_speed(ratio=3.0, start_arc_m=0.0), "cannot follow the S-curve"),
        (lambda: u_turn_clearance(ratio=2.4, start_arc_m=0.0), "cannot follow the S-curve"),
        (lambda: u_turn(np.zeros((2, 2))), r"times.shape = \(2, 2\) is invalid; valid range"),
        (lambda: u_turn([0.0], turn_radius=0), "turn_radius = 0 m is invalid"),
        (lambda: sampled_separation(step_m=0), "step_m = 0 m is invalid; valid range: step_m > 0"),
        (lambda: sampled_separation(before_m=-1.0), "before_m = -1.0 m is invalid"),
        (lambda: sampled_separation(after_m=float("nan")), "after_m = nan m is invalid"),
        (lambda: chain_jump(4.5, step_m=-1e-3), "step_m = -0.001 m is invalid"),
        (lambda: chain_jump(-4.5), "turn_radius = -4.5 m is invalid"),
        (lambda: handle_track(4.5, 3), "handle = 3 is invalid; valid range: integer 0 <= handle"),
        (lambda: handle_track(4.5, 1, step_m=0), "step_m = 0 m is invalid"),
        (lambda: chain_breaks(4.5, ratio=0), "ratio = 0 is invalid"),
        (lambda: chain_break_radius(4.5, 4.0), "hi = 4.0 m is invalid; valid range: hi > 4.5"),
        (lambda: chain_break_radius(0, 4.5), "turn_radius = 0 m is invalid"),
        (lambda: head_peak_ratios([4.0]), "cannot follow the S-curve"),
    ],
)
def test_bad_input(call, word):
    with pytest.raises(ValueError, match=word):
        call()


def test_leaps_are_found_by_the_exact_condition_just_below_the_break():
    """Between 4.2688 and 4.2700 m the sampled watch can miss the leaps (they are short);
    the exact condition on arc 2 does not."""
    from dragon_lib.uturn import chain_leaps

    assert not chain_leaps(UTurnPath())
    assert not chain_leaps(UTurnPath(turn_radius_m=4.2702))
    assert chain_leaps(UTurnPath(turn_radius_m=4.2695))
    assert chain_leaps(UTurnPath(ratio=2.17))
    with pytest.raises(ValueError, match="cannot follow the S-curve"):
        max_head_speed(turn_radius=4.2695)


def test_leaps_are_found_for_a_tiny_disc():
    """With a 1 cm disc the coil-out spiral needs several turns to get one spacing away
    from arc 2 (a single turn was searched once, and it raised IndexError)."""
    from dragon_lib.uturn import chain_leaps

    assert chain_leaps(UTurnPath(turn_radius_m=0.01))
    with pytest.raises(
        ValueError, match=r"\(turn_radius, ratio\) = \(0.01, 2.0\) .* cannot follow"
    ):
        max_head_speed(turn_radius=0.01)


def test_an_unreachable_s_curve_names_both_parameters_in_the_one_form():
    with pytest.raises(ValueError) as error:
        u_turn_clearance(ratio=2.4, start_arc_m=0.0)
    assert str(error.value).startswith(
        "(turn_radius, ratio) = (4.5, 2.4) is invalid; valid range: an S-curve the chain can "
        "follow continuously: a larger turn_radius or a ratio closer to 1 (here the chain "
        "cannot follow the S-curve continuously: arc 2, radius 1.326 m"
    )


# ------------------------------------------------ entering deeper: what it buys and costs


def test_sampled_separation_matches_a_direct_computation():
    sep = sampled_separation(4.0, before_m=2.0, after_m=20.0, step_m=0.5)
    path = UTurnPath(turn_radius_m=4.0)
    s = np.arange(-2.0, path.length + 20.0 + 0.25, 0.5)
    m = u_turn(s, turn_radius=4.0, allow_leaps=True)
    g, i, j = min_separation(bench_boxes(m.xy), 0.5)
    k = int(np.argmin(g))
    assert sep.value_m == g[k] and sep.head_arc_m == s[k] and sep.benches == (i[k], j[k])
    assert sep.window_m == (s[0], s[-1]) and sep.step_m == 0.5


def test_chain_jump_at_a_tight_turn_and_not_at_the_contest():
    assert chain_jump(4.5) is None
    jump = chain_jump(4.2)
    assert jump.handle == 1  # the head bench's rear handle
    (s0, s1), (a0, a1) = jump.head_arc_m, jump.handle_arc_m
    assert s1 - s0 == pytest.approx(0.002)
    assert a1 - a0 > 0.5  # a leap of more than half a metre in 2 mm of the head's travel
    # the two states are genuine: the rear handle on the path, a spacing behind the head
    path = UTurnPath(turn_radius_m=4.2)
    m = u_turn([s0, s1], turn_radius=4.2, dragon=HEAD_BENCH, allow_leaps=True)
    np.testing.assert_allclose(path.arc_length(m.theta[:, 1]), [a0, a1])
    np.testing.assert_allclose(np.linalg.norm(m.xy[:, 0] - m.xy[:, 1], axis=1), 2.86, atol=1e-9)


def test_handle_track_is_the_chain_on_a_grid():
    s, arc = handle_track(4.2, 1)
    path = UTurnPath(turn_radius_m=4.2)
    span = float(HEAD_BENCH.spacings_m.sum())  # one dragon length past the S-curve
    np.testing.assert_array_equal(s, np.arange(0.0, path.length + span, 0.01))
    m = u_turn(s[::50], turn_radius=4.2, dragon=HEAD_BENCH, allow_leaps=True)
    np.testing.assert_allclose(arc[::50], path.arc_length(m.theta[:, 1]), rtol=0, atol=1e-12)
    # at 4.2 m the rear handle leaps where chain_jump finds it; at 4.5 m it moves smoothly
    jump = chain_jump(4.2)
    k = int(np.argmax(np.diff(arc)))
    assert np.diff(arc)[k] > 0.5 and s[k] <= jump.head_arc_m[1] and s[k + 1] >= jump.head_arc_m[0]
    assert np.diff(handle_track(4.5, 1)[1]).max() < 0.05
    assert handle_track(4.5, 0)[1] == pytest.approx(handle_track(4.5, 0)[0], abs=1e-9)


def test_chain_break_radius_is_the_exact_touching_radius():
    r_star = chain_break_radius(4.2, 4.3)
    assert r_star == pytest.approx(4.269997, abs=2e-6)  # the reviewer's independent value
    # at R*, the circle of 2.86 m about the head touches arc 2 exactly at T
    path = UTurnPath(turn_radius_m=r_star)
    pts, r2 = path.points, path.radii[1]
    x = pts["T"] + 2.86 * (pts["C2"] - pts["T"]) / r2
    q = 2 * path.turn_angle + np.linspace(0.0, 1.0, 200_001)
    assert np.linalg.norm(path.position(q) - x, axis=1).min() < 1e-5
    # below R* a handle leaps, above it none does: on a fine grid away from R*, and by
    # the exact condition close to it
    assert chain_jump(r_star - 2e-3, step_m=5e-4) is not None
    assert chain_jump(r_star + 2e-3, step_m=5e-4) is None
    assert chain_breaks(r_star - 1e-5) and not chain_breaks(r_star + 1e-5)
    # R* itself is on the continuous side (the widgets show it as a state), and within
    # the root's tolerance of the break
    assert not chain_breaks(r_star) and chain_breaks(r_star - 1e-9)
    assert not chain_breaks(chain_break_radius()) and not chain_breaks(
        chain_break_radius(2.5, 4.5, ratio=1.0), ratio=1.0
    )
    with pytest.raises(
        ValueError,
        match=r"\(lo, hi\) = \(4.4, 4.5\) m is invalid; valid range: .* the chain breaks at lo",
    ):
        chain_break_radius(4.4, 4.5)


def test_chain_breaks_at_the_known_limits():
    assert not chain_breaks(4.5)  # the contest
    assert chain_breaks(4.5, ratio=2.17) and not chain_breaks(4.5, ratio=2.15)
    assert chain_breaks(4.5, ratio=4.0) and chain_breaks(3.0)
    assert chain_break_radius(2.5, 4.5, ratio=1.0) == pytest.approx(2.834249, abs=2e-6)


@pytest.mark.slow
def test_head_peak_ratios_are_the_front_of_the_dragon():
    (ratio,) = head_peak_ratios([4.5])
    # the first three handles of the whole dragon, sampled densely, never exceed it
    s = np.arange(-4.5, 30.0, 0.01)
    m = u_turn(s)
    assert m.speed[:, :3].max() <= ratio + 1e-9
    assert m.speed[:, :3].max() > ratio - 1e-3
    assert ratio < max_head_speed().peak_ratio  # body benches further back peak higher


def test_a_leap_on_the_coil_in_spiral_before_the_s_curve_is_caught():
    """Entering at 0.9 m with a tiny first arc (k = 0.05): arc 2 is wide enough, but the
    head bench would leap on the coil-in spiral first, at 0.977 m (as in question 2)."""
    from dragon_lib.chain import leap_angle
    from dragon_lib.uturn import _touch_offset, chain_leaps, coil_in_leap_radius

    path = dragon_lib.UTurnPath(1.7, 0.9, 0.05)
    assert all(_touch_offset(path, float(d)) <= 0 for d in (2.86, 1.65))  # arc 2 alone: fine
    b = 1.7 / (2 * math.pi)
    assert coil_in_leap_radius(path) == pytest.approx(b * leap_angle(b, 2.86), rel=1e-15)
    assert 0.9 < coil_in_leap_radius(path) < 1.0 and chain_leaps(path)
    with pytest.raises(ValueError, match=r"on the coil-in spiral, with its front handle 0\.9767 m"):
        dragon_lib.max_head_speed(turn_radius=0.9, ratio=0.05)
    with pytest.raises(ValueError, match="would leap across a turn"):
        dragon_lib.u_turn_clearance(turn_radius=0.9, ratio=0.05)
    assert not chain_leaps(dragon_lib.UTurnPath())  # the contest's path: no leap anywhere


def test_u_turn_refuses_a_path_with_a_leap_unless_allowed():
    """R = 4.2 m: arc 2 is too tight for the head bench. The states exist only on request,
    flagged; the contest's path is not flagged."""
    with pytest.raises(
        ValueError, match=r"\(turn_radius, ratio\) = \(4\.2, 2\.0\) is invalid.*arc 2"
    ):
        u_turn([0.0], turn_radius=4.2)
    m = u_turn([0.0, 5.0], turn_radius=4.2, allow_leaps=True)
    assert m.leaps and m.xy.shape == (2, 224, 2)
    assert not u_turn([0.0]).leaps and not dragon_lib.coil_in([0.0]).leaps
