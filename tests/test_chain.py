"""The roots of the chain constraint (dragon_lib.chain.chord_roots, spiral_chord) against
plain vectors and the chain solver."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dragon_lib import CONTEST_DRAGON, Spiral, UTurnPath
from dragon_lib import chain as chain_module
from dragon_lib.chain import chord_roots, leap_angle, spiral_chain, spiral_chord

B = Spiral(0.55).b
THETA0 = 32 * math.pi
D_HEAD, D_BODY = CONTEST_DRAGON.spacings_m[:2]


def _chord(theta1, theta2, b):
    p1 = b * theta1 * np.array([math.cos(theta1), math.sin(theta1)])
    p2 = b * theta2 * np.array([math.cos(theta2), math.sin(theta2)])
    return float(np.linalg.norm(p2 - p1))


def test_chord_roots_are_at_the_spacing_and_the_first_is_the_chains():
    roots = chord_roots(THETA0, B, D_HEAD, 12 * math.pi)
    assert np.all(np.diff(roots) > 0) and roots[0] > 0
    for delta in roots:
        assert _chord(THETA0, THETA0 + delta, B) == pytest.approx(D_HEAD, abs=1e-12)
    # one nearest root plus two near each of the first floor(d / p) turns
    assert roots.size == 1 + 2 * int(D_HEAD // 0.55)
    chain_step = spiral_chain(np.array([THETA0]), B, np.array([D_HEAD]))[0][0, 1] - THETA0
    assert roots[0] == pytest.approx(chain_step, abs=1e-12)


@given(st.floats(0.0, 150.0), st.floats(0.1, 3.0), st.floats(0.2, 2.0))
def test_nearest_root_matches_the_chain_solver(theta1, d, pitch):
    b = Spiral(pitch).b
    # by r2 - r1 >= d, i.e. delta >= d / b, the point is surely farther than d
    roots = chord_roots(theta1, b, d, d / b + 2 * math.pi)
    chain_step = spiral_chain(np.array([theta1]), b, np.array([d]))[0][0, 1] - theta1
    assert roots.size >= 1
    assert roots[0] == pytest.approx(chain_step, abs=1e-9)


@given(st.floats(0.0, 200.0), st.floats(0.0, 4 * math.pi), st.floats(0.05, 5.0))
def test_spiral_chord_is_the_vector_distance(theta1, delta, pitch):
    b = Spiral(pitch).b
    expected = _chord(theta1, theta1 + delta, b)
    scale = b * (theta1 + delta) + 1.0
    assert float(spiral_chord(theta1, np.array(delta), b)) == pytest.approx(
        expected, abs=1e-12 * scale
    )


def test_spiral_chord_broadcasts_and_starts_at_zero():
    delta = np.linspace(0.0, 2 * math.pi, 5)
    chord = spiral_chord(THETA0, delta, B)
    assert chord.shape == (5,) and chord[0] == 0.0
    # after one turn the point is on the same ray, one pitch further out
    assert chord[-1] == pytest.approx(0.55, rel=1e-12)


def test_near_the_centre_the_first_root_is_beyond_half_a_turn():
    theta1 = 1.0  # r = 0.09 m: a body bench spans more than half a turn
    assert B * (2 * theta1 + math.pi) < D_BODY  # F(pi) < 0
    roots = chord_roots(theta1, B, D_BODY, 8 * math.pi)
    assert roots[0] > math.pi
    chain_step = spiral_chain(np.array([theta1]), B, np.array([D_BODY]))[0][0, 1] - theta1
    assert roots[0] == pytest.approx(chain_step, abs=1e-9)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((-1.0, B, D_HEAD, 1.0), "theta1 = -1.0 rad is invalid; valid range: theta1 >= 0"),
        ((1.0, 0.0, D_HEAD, 1.0), "b = 0.0 m/rad is invalid; valid range: b > 0"),
        ((1.0, B, math.nan, 1.0), "d = nan m is invalid"),
        ((1.0, B, D_HEAD, -2.0), "delta_max = -2.0 rad is invalid"),
    ],
)
def test_chord_roots_checks_its_parameters(args, message):
    with pytest.raises(ValueError, match=message):
        chord_roots(*args)
    if args[1] <= 0:
        with pytest.raises(ValueError, match=message):
            spiral_chord(args[0], np.array([0.1]), args[1])


# --- where the chain leaps ------------------------------------------------------------------


def test_the_chord_never_shortens_as_the_handle_ahead_moves_out():
    """dF/dtheta1 = 4 b^2 (2 theta1 + Delta) sin^2(Delta / 2) >= 0: the fact behind the
    leap (the nearest root can only grow as the handle ahead coils in), checked by sympy."""
    import sympy as sp

    from dragon_lib.symbolic import spiral_expressions

    e = spiral_expressions()
    claimed = 4 * e.b**2 * (2 * e.theta1 + e.delta) * sp.sin(e.delta / 2) ** 2
    assert sp.simplify(sp.diff(e.F, e.theta1) - claimed) == 0


@pytest.mark.parametrize(("pitch", "d"), [(0.55, 2.86), (0.70, 2.86), (0.55, 1.65), (1.7, 2.86)])
def test_leap_angle_is_where_the_nearest_root_jumps_a_turn(pitch, d):
    """Just outside the leap angle the nearest root (every root listed by a grid scan) is on
    the first hump, within a turn; just inside, it is more than a turn round."""
    b = Spiral(pitch).b
    theta = leap_angle(b, d)
    outside = chord_roots(theta + 1e-5, b, d, 4 * math.pi)
    inside = chord_roots(theta - 1e-5, b, d, 4 * math.pi)
    assert math.pi < outside[0] < 2 * math.pi < inside[0]
    assert inside[0] - outside[0] > 2.0  # a jump, not a drift
    # the same with the library's solver, for the handle behind
    for th, root in ((theta + 1e-5, outside[0]), (theta - 1e-5, inside[0])):
        got = spiral_chain(np.array([th]), b, np.array([d]))[0][0, 1] - th
        assert got == pytest.approx(root, abs=1e-9)
    # further out, the nearest root stays on the first hump (no earlier leap)
    for th in np.linspace(theta + 1e-3, theta + 40.0, 400):
        assert chord_roots(th, b, d, 2 * math.pi)[0] < 2 * math.pi
    # near the half-turn radius (d - pitch / 2) / 2, as the chord's first hump suggests
    assert abs(b * theta - (d - pitch / 2) / 2) < 0.04


def test_no_leap_where_a_bench_is_shorter_than_half_a_pitch():
    b = Spiral(3.0).b  # the chord to the opposite side is at least pitch / 2 = 1.5 m > d
    assert leap_angle(b, 1.0) is None
    for th in np.linspace(0.01, 40.0, 200):
        assert chord_roots(th, b, 1.0, 2 * math.pi)[0] <= math.pi


def _exact_chain(theta_head: float, b: float, spacings, near, digits: int = 40) -> np.ndarray:
    """Every handle's angle by mpmath at ``digits`` digits, handle by handle, each root
    polished from ``near`` (the float chain's step: which root is the nearest is
    tested above, against chord_roots), rounded to floats once at the end."""
    import mpmath as mp

    with mp.workdps(digits):
        bb, th, out = mp.mpf(b), mp.mpf(theta_head), [theta_head]
        for d, x0 in zip(spacings, near, strict=True):
            dd = mp.mpf(float(d))

            def f(x, th=th, dd=dd):
                return bb**2 * (x**2 + 4 * th * (th + x) * mp.sin(x / 2) ** 2) - dd**2

            th = th + mp.findroot(f, mp.mpf(float(x0)))
            out.append(float(th))
    return np.array(out)


@pytest.mark.parametrize("t", [-50.0, 0.0, 200.0, 300.0, 412.0, 432.9])
def test_the_whole_chain_solver_is_right_to_round_off(t):
    """The fast path (Newton on the whole chain at once) against 40-digit roots: every
    handle's angle within 4 units in the last place of the tail's angle (about 6e-14
    rad), tighter than the spacing check it must pass (1e-12 m per metre). spiral_chain
    returns it wherever no bench spans over half a turn; at 432.9 s (just before the
    leap) the head bench does, and the safeguarded solver answers instead."""
    spiral = Spiral(0.55)
    theta_head = float(spiral.theta_at(spiral.arc_length(THETA0) - t))
    spacings = CONTEST_DRAGON.spacings_m
    got = chain_module._whole_chain(np.array([theta_head]), B, spacings)[0]
    chain = spiral_chain(np.array([theta_head]), B, spacings)[0][0]
    exact = _exact_chain(theta_head, B, spacings, np.diff(chain))
    assert np.abs(chain - exact).max() <= 4 * np.spacing(exact.max())
    if np.diff(chain).max() <= math.pi:
        assert np.abs(got - exact).max() <= 4 * np.spacing(exact.max())
        assert np.array_equal(chain, got)
    else:
        assert t == 432.9


def test_the_handle_by_handle_solver_agrees_where_the_whole_chain_is_not_used(monkeypatch):
    """With the whole-chain pass disabled (no Newton steps: its first guess fails the
    check), every moment goes to the safeguarded solver handle by handle; the two agree
    to round-off, and a moment with a bench over half a turn (t = 440 s, past the leap)
    goes that way in any case."""
    spiral = Spiral(0.55)
    t = np.array([0.0, 150.0, 300.0, 412.0, 440.0])
    theta_head = spiral.theta_at(spiral.arc_length(THETA0) - t)
    spacings = CONTEST_DRAGON.spacings_m
    fast = spiral_chain(theta_head, B, spacings)[0]
    whole = chain_module._whole_chain(theta_head, B, spacings)
    assert np.all(np.diff(whole[:4], axis=1) <= math.pi)
    assert np.diff(fast[4]).max() > math.pi  # at 440 s the tail spans over half a turn
    monkeypatch.setattr(chain_module, "_WHOLE_MAX_STEPS", 0)
    slow = spiral_chain(theta_head, B, spacings)[0]
    assert np.abs(fast - slow).max() <= 8 * np.spacing(fast.max())


@pytest.mark.parametrize(("lo", "hi"), [(-3.0, -1.0), (-0.5, 0.5), (0.2, 1.5), (1.0, 3.0)])
def test_the_path_s_turning_is_the_tangent_s_turning(lo, hi):
    """chain._turning against the unwrapped angle of the tangent on a fine grid."""
    path = UTurnPath()
    q = np.linspace(lo, hi, 200_001)
    tangent = path.tangent(q)
    angle = np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0]))
    got = chain_module._turning(path, np.array([lo]), np.array([hi]))[0]
    assert got == pytest.approx(np.abs(np.diff(angle)).sum(), rel=1e-9)


@pytest.mark.parametrize("turn_radius", [4.5, 4.2])
def test_the_whole_path_chain_keeps_only_nearest_roots(turn_radius):
    """Wherever the whole-chain pass accepts a moment, it is the handle-by-handle answer
    (the nearest root behind each handle), on a 4.5 m disc and on a 4.2 m one, where the
    head bench's rear handle leaps (a far root exists close by: the pass met it before
    its acceptance asked for a quarter turn at most across a junction)."""
    path = UTurnPath(turn_radius_m=turn_radius)
    spacings = CONTEST_DRAGON.spacings_m[:12]
    q_head = path.q_at(np.arange(-5.0, path.length + 25.0, 0.05))
    q, _, _, ok = chain_module._whole_path_chain(q_head, path, spacings)
    slow, _ = chain_module._path_chain_handles(q_head, path, spacings)
    assert ok.mean() > 0.5
    assert np.abs(q[ok] - slow[ok]).max() < 1e-12
