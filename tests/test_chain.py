"""The roots of the chain constraint (dragon_lib.chain.chord_roots, spiral_chord) against
plain vectors and the chain solver."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import dragon_lib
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


@pytest.mark.slow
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


def _heads(t) -> np.ndarray:
    """The head's polar angle at times ``t`` (s) of the contest's coil-in."""
    spiral = Spiral(0.55)
    return spiral.theta_at(spiral.arc_length(THETA0) - np.asarray(t, dtype=float))


@pytest.mark.parametrize("t", [-50.0, 0.0, 200.0, 300.0, 412.0, 432.9])
def test_the_whole_chain_solver_is_right_to_round_off(t):
    """The fast path (Newton on the whole chain at once) against 40-digit roots: every
    handle's angle within 4 units in the last place of the tail's angle (about 6e-14
    rad), tighter than the spacing check it must pass (1e-12 m per metre). spiral_chain
    returns it wherever no bench spans over half a turn; at 432.9 s (just before the
    leap) the head bench does, and the safeguarded solver answers instead."""
    theta_head = float(_heads(t))
    spacings = CONTEST_DRAGON.spacings_m
    got = chain_module._whole_chain(np.array([theta_head]), B, spacings)[0][0]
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
    theta_head = _heads([0.0, 150.0, 300.0, 412.0, 440.0])
    spacings = CONTEST_DRAGON.spacings_m
    fast = spiral_chain(theta_head, B, spacings)[0]
    whole = chain_module._whole_chain(theta_head, B, spacings)[0]
    assert np.all(np.diff(whole[:4], axis=1) <= math.pi)
    assert np.diff(fast[4]).max() > math.pi  # at 440 s the tail spans over half a turn
    monkeypatch.setattr(chain_module, "_WHOLE_MAX_STEPS", 0)
    slow = spiral_chain(theta_head, B, spacings)[0]
    assert np.abs(fast - slow).max() <= 8 * np.spacing(fast.max())


EPS = np.finfo(float).eps


@pytest.mark.parametrize("largest_change", [1e-7, 2e-3, 0.5])
def test_turned_half_angles_are_the_sine_and_cosine_to_round_off(largest_change):
    """chain._turn_half_angles (the sine and cosine of half an angle step, from those of
    a step close to it) against numpy's sin and cos of the new half step: within 2
    units in the last place, for changes in each of its three regimes (two terms of the
    series, the longer series, numpy's own functions where a step changed by more than
    chain._HALF_TURN_MAX). A series one term short, or a wrong sign, fails by orders of
    magnitude (a term of h^2 / 2 at h = 1e-3 is 5e-7)."""
    rng = np.random.default_rng(7)
    last = rng.uniform(0.01, 3.0, 20000)
    step = last + rng.uniform(-largest_change, largest_change, last.size)
    sine, cosine = chain_module._turn_half_angles(
        np.sin(0.5 * last), np.cos(0.5 * last), last, step
    )
    for got, want in ((sine, np.sin(0.5 * step)), (cosine, np.cos(0.5 * step))):
        assert np.all(np.abs(got - want) <= 2 * np.spacing(np.abs(want)))
    if largest_change > chain_module._HALF_TURN_MAX:  # the regime is the one named
        assert np.any(np.abs(step - last) > chain_module._HALF_TURN_MAX)


def test_positions_turned_from_the_half_angles_are_the_plain_ones():
    """chain._positions from the half angles of the steps (one handle in _PHASOR_GROUP
    by its own cosine and sine, the rest by turning: a running complex product) against
    b theta (cos theta, sin theta): within 4 units of round-off of the radius per turn,
    _PHASOR_GROUP turns at most (every factor and product of the running product is
    within about 4 units of round-off); then the half angles themselves against numpy's
    sine and cosine of the half steps, within 2 units in the last place."""
    theta_head = _heads(np.arange(-100.0, 430.0))
    spacings = CONTEST_DRAGON.spacings_m
    theta, xy, sine, cosine = chain_module._spiral_chain(theta_head, B, spacings, True)
    assert sine is not None and np.array_equal(theta, spiral_chain(theta_head, B, spacings)[0])
    plain = chain_module._positions(theta, B)
    bound = 4 * chain_module._PHASOR_GROUP * EPS * B * theta
    assert np.all(np.abs(xy - plain).max(axis=-1) <= bound)
    half = 0.5 * np.diff(theta, axis=1)
    for got, want in ((sine, np.sin(half)), (cosine, np.cos(half))):
        assert np.all(np.abs(got - want) <= 2 * np.spacing(np.abs(want)))


def test_coil_in_carries_the_half_angles_only_on_large_arrays(monkeypatch):
    """coil_in turns the half angles of the chain solver (_TURN_MIN_SIZE elements on),
    and on a smaller array evaluates its cosines and sines: the same motion to
    round-off either way; and with the whole-chain Newton switched off (every moment by
    the safeguarded solver, handle by handle), the half angles from numpy give the
    positions and speeds of that solver's angles."""
    t = np.linspace(380.0, 432.9, 40)  # 40 x 224 elements: carried
    big = dragon_lib.coil_in(t)
    assert t.size * big.xy.shape[1] >= chain_module._TURN_MIN_SIZE
    for k in (0, 20, 39):  # one moment alone: not carried
        one = dragon_lib.coil_in(t[k : k + 1])
        assert np.all(np.abs(one.xy[0] - big.xy[k]) <= 64 * EPS * (1 + np.abs(big.xy[k])))
        assert np.allclose(one.speed[0], big.speed[k], rtol=32 * EPS, atol=0)
    monkeypatch.setattr(chain_module, "_WHOLE_MAX_STEPS", 0)
    slow = dragon_lib.coil_in(t)  # its own angles (the solvers agree to 8 ulp: above)
    plain = chain_module._positions(slow.theta, B)
    assert np.all(np.abs(slow.xy - plain).max(axis=-1) <= 64 * EPS * B * slow.theta)
    rates = dragon_lib.kinematics.spiral_path_rates(slow.theta, -1.0)
    assert np.allclose(slow.ds_dt, rates, rtol=32 * EPS, atol=0)


def _one_by_one(monkeypatch, theta_head, half_angles=False):
    """chain._spiral_chain with no nodes: every moment from the arc's guess."""
    with monkeypatch.context() as m:
        m.setattr(chain_module, "_NODE_MIN_ROWS", 10**9)
        return chain_module._spiral_chain(theta_head, B, CONTEST_DRAGON.spacings_m, half_angles)


@pytest.mark.parametrize(
    "t",
    [
        np.arange(301.0),  # the Q1 table
        np.r_[np.arange(0.0, 430.0, 1.0), np.arange(0.0, 430.0, 7.0)][::-1],  # repeats
        np.random.default_rng(3).permutation(np.arange(380.0, 440.0, 0.25)),  # past the leap
    ],
    ids=["q1", "repeated", "shuffled-to-the-leap"],
)
@pytest.mark.parametrize("half_angles", [False, True])
def test_moments_started_from_the_nodes_are_those_solved_alone(monkeypatch, t, half_angles):
    """Many moments at once: the chain at nodes, every other moment's Newton started from
    the nodes' cubic (chain._by_nodes), against every moment started from the arc's
    guess: the same angles to round-off (8 units in the last place of the largest), in
    the order asked for, whether the heads come sorted, repeated, shuffled, or past the
    leap (where a bench spans over half a turn and the checks hand the moment to the
    safeguarded solver). The positions and half angles are those of the angles found
    (as in the test above; two solvers' angles a unit apart give steps, so sines, apart
    by that unit, not by a unit of the step)."""
    theta_head = _heads(t)
    used = []  # what ran: the nodes' slopes, the safeguarded solver
    for name in ("_gearing", "_safeguarded_root"):
        real = getattr(chain_module, name)
        monkeypatch.setattr(
            chain_module, name, lambda *a, real=real, name=name: used.append(name) or real(*a)
        )
    theta, xy, sine, cosine = chain_module._spiral_chain(
        theta_head, B, CONTEST_DRAGON.spacings_m, half_angles
    )
    assert "_gearing" in used  # by nodes
    assert ("_safeguarded_root" in used) == (t.max() > 432.9)  # past the leap: handed on
    alone = _one_by_one(monkeypatch, theta_head, half_angles)[0]
    assert np.array_equal(theta[:, 0], theta_head)
    assert np.abs(theta - alone).max() <= 8 * np.spacing(alone.max())
    bound = 4 * chain_module._PHASOR_GROUP * EPS * B * theta
    assert np.all(np.abs(xy - chain_module._positions(theta, B)).max(axis=-1) <= bound)
    if half_angles:  # (a cosine by sqrt(1 - sine^2): near a quarter turn, to a unit of 1)
        half = 0.5 * np.diff(theta, axis=1)
        assert np.all(np.abs(sine - np.sin(half)) <= 2 * np.spacing(np.abs(np.sin(half))))
        assert np.all(np.abs(cosine - np.cos(half)) <= 2 * np.spacing(np.cos(half)) + EPS)
    else:
        assert sine is None and cosine is None


def test_many_moments_by_nodes_are_right_to_round_off():
    """2000 moments at once (0-410 s), started from the nodes' cubic: every handle within
    4 units in the last place of 40-digit roots, at three moments, the last near the
    centre. (The handle-by-handle pass that answered from 1024 moments on before
    session 18, two plain Newton steps a handle accepted by the spacing check, was 125
    units off at 401.6 s.)"""
    t = np.linspace(0.0, 410.0, 2000)
    theta_head = _heads(t)
    theta = spiral_chain(theta_head, B, CONTEST_DRAGON.spacings_m)[0]
    for k in (1000, 1958, 1999):
        exact = _exact_chain(theta_head[k], B, CONTEST_DRAGON.spacings_m, np.diff(theta[k]))
        assert np.abs(theta[k] - exact).max() <= 4 * np.spacing(exact.max()), t[k]


def test_the_nodes_cubic_lands_each_moment_within_one_newton_step(monkeypatch):
    """The nodes' cubic puts every handle of every other moment within
    chain._WHOLE_STEP_TOL of its root (within a tenth of it on the Q1 table; 350-412 s
    every 0.2 s, nearer the centre, within it), so one Newton step ends each of those
    moments (the error squares: below round-off after it), where the arc's guess at the
    nodes takes two or more. With the slopes taken as 0 (the cubic then a smooth step
    between the two nodes' angles) the guess misses by over 1e-5 rad."""
    whole, settle = chain_module._whole_chain, chain_module._unsettled
    calls = []  # [started from a guess, largest error of the guess, Newton steps]

    def spy(theta_head, b, d, half_angles=False, guess=None):
        calls.append([guess is not None, 0.0, 0])
        got = whole(theta_head, b, d, half_angles, guess)
        if guess is not None:
            calls[-1][1] = np.abs(guess[:, 1:] - got[0][:, 1:]).max()
        return got

    def steps(delta):
        calls[-1][2] += 1
        return settle(delta)

    monkeypatch.setattr(chain_module, "_whole_chain", spy)
    monkeypatch.setattr(chain_module, "_unsettled", steps)
    # (the moments, the largest error of the cubic allowed, in _WHOLE_STEP_TOL)
    for t, within in ((np.arange(301.0), 0.1), (np.arange(350.0, 412.0, 0.2), 1.0)):
        calls.clear()
        chain_module._spiral_chain(_heads(t), B, CONTEST_DRAGON.spacings_m, True)
        guessed = [(error, n) for by_guess, error, n in calls if by_guess]
        assert guessed and all(n == 1 for _, n in guessed)
        assert max(e for e, _ in guessed) <= within * chain_module._WHOLE_STEP_TOL
        assert all(n >= 2 for by_guess, _, n in calls if not by_guess)  # the nodes
    # the slopes matter: without them the guess is poor
    monkeypatch.setattr(chain_module, "_gearing", lambda theta, *_: np.zeros_like(theta))
    calls.clear()
    chain_module._spiral_chain(_heads(np.arange(301.0)), B, CONTEST_DRAGON.spacings_m, True)
    assert max(error for by_guess, error, _ in calls if by_guess) > 1e-5


def test_the_gearing_is_the_chains_slope():
    """chain._gearing (d theta_i / d theta_head from each bench's -A/B) against central
    differences of chains solved h = 1e-4 rad of the head apart: within 2e-9. The
    differences' own error is their round-off, a few units in the last place of the
    tail's angle (136 rad) over 2 h, about 3e-10 (measured 1.5e-10), plus h^2 / 6 times
    the third derivative, about 2e-12 (1.9e-8 at h = 1e-2)."""
    theta_head = _heads([0.0, 150.0, 300.0, 412.0])
    theta, _, sine, cosine = chain_module._spiral_chain(
        theta_head, B, CONTEST_DRAGON.spacings_m, True
    )
    h = 1e-4
    ahead = spiral_chain(theta_head + h, B, CONTEST_DRAGON.spacings_m)[0]
    behind = spiral_chain(theta_head - h, B, CONTEST_DRAGON.spacings_m)[0]
    slope = chain_module._gearing(theta, sine, cosine)
    assert np.array_equal(slope[:, 0], np.ones(4))
    assert np.abs(slope - (ahead - behind) / (2 * h)).max() <= 2e-9


def _tangent_angle(path, q):
    tangent = path.tangent(q)
    return np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0]))


@pytest.mark.parametrize(("lo", "hi"), [(-3.0, -1.0), (-0.5, 0.5), (0.2, 1.5), (1.0, 3.0)])
def test_the_path_s_turning_is_the_tangent_s_turning(lo, hi):
    """chain._turning against the unwrapped angle of the tangent on a fine grid."""
    path = UTurnPath()
    angle = _tangent_angle(path, np.linspace(lo, hi, 200_001))
    got = chain_module._turning(path, np.array([lo]), np.array([hi]))[0]
    assert got == pytest.approx(np.abs(np.diff(angle)).sum(), rel=1e-9)


@pytest.mark.parametrize(("radius", "ratio"), [(4.5, 2.0), (4.2, 2.0), (3.0, 1.0), (6.0, 3.5)])
def test_the_tangent_turns_back_only_at_the_end_of_arc_1(radius, ratio):
    """What chain._tangent_spread rests on: along the U-turn's path the tangent's angle
    falls up to the end of arc 1 (q = phi) and rises after it."""
    path = UTurnPath(turn_radius_m=radius, ratio=ratio)
    phi = path.turn_angle
    q = np.linspace(-20.0, 2 * phi + 20.0, 400_001)
    change = np.diff(_tangent_angle(path, q))
    middle = 0.5 * (q[1:] + q[:-1])
    assert np.all(change[middle < phi] < 0) and np.all(change[middle > phi] > 0)


@pytest.mark.parametrize(
    ("lo", "hi"), [(-3.0, -1.0), (-0.5, 0.5), (0.2, 1.5), (1.0, 3.0), (2.5, 6.5), (-1.0, 8.0)]
)
def test_the_tangent_spread_is_the_tangents_widest_angle(lo, hi):
    """chain._tangent_spread against the largest minus the smallest tangent angle on a
    fine grid, also across arc 1's end (q = 3.02), where it is less than the turning."""
    path = UTurnPath()
    q = np.sort(np.append(np.linspace(lo, hi, 200_001), np.clip(path.turn_angle, lo, hi)))
    angle = _tangent_angle(path, q)
    got = chain_module._tangent_spread(path, np.array([lo]), np.array([hi]))[0]
    assert got == pytest.approx(angle.max() - angle.min(), rel=1e-9)


PATHS = {  # (pitch, turn radius, ratio): the contest's, a leap's, and two others
    "contest": (1.7, 4.5, 2.0),
    "leaps": (1.7, 4.2, 2.0),
    "equal arcs": (1.7, 3.0, 1.0),
    "tight": (1.0, 2.5, 3.0),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", PATHS)
def test_chord_grows_only_where_the_distance_grows(name):
    """chain._chord_grows against the distance sampled on a fine grid, for random front
    points and spans over every piece of the path, the coil-out spiral far enough for
    its own clause to matter: where it says the distance from the front grows all the
    way back, it does; it says so for most spans where it does, and never for one
    where the distance turns back."""
    pitch, radius, ratio = PATHS[name]
    path = UTurnPath(pitch, radius, ratio)
    phi = path.turn_angle
    rng = np.random.default_rng(7)
    q_front = rng.uniform(-2.0, 2 * phi + 8.0, 400)
    q_rear = q_front - rng.uniform(0.05, 6.0, 400)
    front_xy = path.position(q_front)
    grows = chain_module._chord_grows(path, q_rear, q_front, front_xy)
    truly = np.empty_like(grows)
    for k in range(q_front.size):
        q = np.linspace(q_rear[k], q_front[k], 20_001)
        dist = np.linalg.norm(path.position(q) - front_xy[k], axis=-1)
        truly[k] = np.all(np.diff(dist) < 0)
    assert not np.any(grows & ~truly)
    assert grows.sum() > 0.5 * truly.sum() and (~truly).sum() > 50


@pytest.mark.parametrize(("piece", "tol_m"), [(2, 1e-12), (1, 2e-3), (3, 2e-3)])
def test_a_bench_across_a_junction_is_guessed_on_its_two_circles(piece, tol_m):
    """chain._arc_across (the whole path chain's first guess for a bench across A, T or
    B) against the path itself: the handle that far back along the path is the spacing
    away from the front one. Exactly (to round-off) across T, where both pieces are
    circles; within 2 mm across A and B, where a spiral is taken as its osculating
    circle at the junction (the old guess, one circle at the bench's middle, was up to
    0.87 m off across T). A wrong sign of a curvature misses by centimetres."""
    path = UTurnPath(1.7, 4.5, 2.0)  # question 5's: arcs of 3.0 and 1.5 m radius
    r1, r2 = path.radii
    phi = path.turn_angle
    joint = [0.0, r1 * phi, (r1 + r2) * phi][piece - 1]
    spiral = float(chain_module._spiral_curvature_radius(np.array(path.theta_a), path))
    radius = [spiral, r1, r2, spiral][piece]  # the front piece's
    for d in (CONTEST_DRAGON.spacings_m[0], CONTEST_DRAGON.spacings_m[1]):
        a = np.linspace(0.05, 0.95, 7) * d
        circle = 2 * radius * np.arcsin(min(d / (2 * radius), 1.0))  # the caller's guess
        start = np.full(a.size, max(circle, d + 0.01))
        arc = chain_module._arc_across(path, np.full(a.size, piece), a, np.full(a.size, d), start)
        assert np.all(arc != start)  # Newton settled: not the fallback
        front = path.position(path.q_at(joint + a))
        rear = path.position(path.q_at(joint + a - arc))
        assert np.all(np.abs(np.linalg.norm(front - rear, axis=1) - d) <= tol_m)


def test_every_moment_of_the_u_turn_table_is_certified_whole():
    """The Q4 table's moments, the head bench across arc 2 included (t = 12 and 14 s),
    pass the whole-chain pass's check: no moment is solved again handle by handle."""
    path = UTurnPath()
    q_head = path.q_at(np.arange(-100.0, 101.0))
    q, _, _, ok = chain_module._whole_path_chain(q_head, path, CONTEST_DRAGON.spacings_m)
    assert ok.all()
    slow, _ = chain_module._path_chain_handles(q_head, path, CONTEST_DRAGON.spacings_m)
    assert np.abs(q - slow).max() < 1e-12


def _nearest_chain_by_scanning(path, q_head, spacings, step_m=0.002):
    """Each handle at the first point behind the one ahead at its spacing, found with no
    solver: the distance sampled every ``step_m`` of arc from one spacing behind (nearer,
    the chord is shorter than the arc), a metre of arc at a time until every row has
    crossed, then bisected. A crossing and its return within one step could be missed."""
    q = np.empty((q_head.size, spacings.size + 1))
    q[:, 0] = q_head
    for i, d in enumerate(spacings):
        s_ahead, ahead = path.arc_length(q[:, i]), path.position(q[:, i])
        lo, hi = np.full(q_head.size, np.nan), s_ahead - d
        start = d
        while np.isnan(lo).any():
            todo = np.flatnonzero(np.isnan(lo))
            arcs = start + np.arange(1, 501) * step_m
            s = s_ahead[todo, None] - arcs[None, :]
            dist = np.linalg.norm(path.position(path.q_at(s)) - ahead[todo, None], axis=-1)
            far = dist >= d
            crossed = far.any(axis=1)
            k = np.argmax(far, axis=1)[crossed]
            rows = todo[crossed]
            lo[rows] = s[crossed, k]
            hi[rows] = np.where(k > 0, s[crossed, np.maximum(k - 1, 0)], hi[rows])
            hi[todo[~crossed]] = s[~crossed, -1]
            start = arcs[-1]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            out = np.linalg.norm(path.position(path.q_at(mid)) - ahead, axis=-1) >= d
            lo, hi = np.where(out, mid, lo), np.where(out, hi, mid)
        q[:, i + 1] = path.q_at(0.5 * (lo + hi))
    return q


@pytest.mark.slow
@pytest.mark.parametrize("name", PATHS)
def test_the_first_crossing_is_the_nearest_point_at_the_spacing(name):
    """chain._first_crossing (the handle-by-handle solver's search when no other test
    proves a root the nearest) against the distance scanned along the path, for random
    front points and spacings up to longer than the arcs' diameters: the same point,
    at the spacing."""
    pitch, radius, ratio = PATHS[name]
    path = UTurnPath(pitch, radius, ratio)
    rng = np.random.default_rng(3)
    q_front = rng.uniform(-1.0, 2 * path.turn_angle + 4.0, 300)
    ahead = path.position(q_front)
    for d in (1.65, 2.86, 4.0, 6.0):
        q, (xy, _, _) = chain_module._first_crossing(path, ahead, q_front, d)
        nearest = _nearest_chain_by_scanning(path, q_front, np.array([d]))[:, 1]
        assert np.abs(np.linalg.norm(xy - ahead, axis=-1) - d).max() < 1e-12
        assert np.abs(q - nearest).max() < 1e-9  # the same crossing (others are mm away)


@pytest.mark.slow
@pytest.mark.parametrize("turn_radius", [4.5, 4.2])
def test_the_path_chain_solvers_keep_only_nearest_roots(turn_radius):
    """Wherever the whole-chain pass accepts a moment, and at every moment of the
    handle-by-handle solver, each handle is the nearest root behind the one ahead (found
    by scanning the distance along the path), on a 4.5 m disc and on a 4.2 m one, where
    the head bench's rear handle leaps: a far root exists close by (the whole-chain pass
    once accepted one; the handle-by-handle solver took one, 13.2 m into the S-curve,
    until its roots were proved the nearest)."""
    path = UTurnPath(turn_radius_m=turn_radius)
    spacings = CONTEST_DRAGON.spacings_m[:12]
    q_head = path.q_at(np.arange(-5.0, path.length + 25.0, 0.05))
    nearest = _nearest_chain_by_scanning(path, q_head, spacings)
    q, _, _, ok = chain_module._whole_path_chain(q_head, path, spacings)
    slow, _ = chain_module._path_chain_handles(q_head, path, spacings)
    assert ok.mean() > 0.9
    assert np.abs(q[ok] - nearest[ok]).max() < 1e-12
    assert np.abs(slow - nearest).max() < 1e-12


def test_near_the_centre_only_the_benches_over_half_a_turn_go_handle_by_handle(monkeypatch):
    """With the head bench longer than the turn it sits on (head 1.3 m from the centre,
    after the contest's collision), the safeguarded solver places the handles only while
    a bench still to come may span more than half a turn, and the whole chain the rest:
    the same chain, to round-off, as the safeguarded solver handle by handle."""
    spacings = CONTEST_DRAGON.spacings_m
    theta_head = np.array([14.73461935, 9.0, 60.0])
    calls = []
    real = chain_module._safeguarded_root
    monkeypatch.setattr(
        chain_module, "_safeguarded_root", lambda t, b, d: calls.append(d) or real(t, b, d)
    )
    theta, _ = spiral_chain(theta_head, B, spacings)
    assert 1 <= len(calls) <= 3  # the head bench's rear handle, and not the 222 behind
    slow = np.repeat(theta_head[:, None], spacings.size + 1, axis=1)
    for i, d in enumerate(spacings):
        slow[:, i + 1] = slow[:, i] + real(slow[:, i], B, d)
    assert np.abs(theta - slow).max() <= 16 * np.spacing(theta.max())
    # a longer bench further back (the tenth, 4 m) keeps the safeguarded solver on until
    # no handle left could carry it over half a turn (b (2 theta + pi) >= 4 m), past
    # where the head bench no longer can
    longer = spacings[:40].copy()
    longer[9] = 4.0
    calls.clear()
    theta, _ = spiral_chain(theta_head[:1], B, longer)
    assert len(calls) == np.argmax(B * (2 * theta[0] + math.pi) >= 4.0) == 5
    slow = np.repeat(theta_head[:1, None], longer.size + 1, axis=1)
    for i, d in enumerate(longer):
        slow[:, i + 1] = slow[:, i] + real(slow[:, i], B, d)
    assert np.abs(theta - slow).max() <= 16 * np.spacing(theta.max())
