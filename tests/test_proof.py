"""The proof between samples of question 3's whole-path check (dragon_lib.pitch).

Each lemma is checked against an independent computation, and where the lemma is sharp a
deliberately weakened version must fail the same check: the tests could catch a bound
that is too small.
"""

import math

import numpy as np
import pytest

import dragon_lib
from dragon_lib.collision import clearance, outlines
from dragon_lib.pitch import (
    _benches,
    _corners,
    _pair_drift,
    _separations,
    bench_reach,
    handle_drift,
    monotone_benches,
    path_clearance,
    step_lower_bound,
)

DRAGON = dragon_lib.CONTEST_DRAGON


# --- lemma 1: the handles turn one way, each more slowly than the one ahead ----------------


def test_the_chord_constraint_identities_behind_the_monotone_regime():
    """sympy: dF/dtheta1 = 4 b^2 (2 theta1 + Delta) sin^2(Delta/2), and
    dF/dDelta - dF/dtheta1 = 2 b^2 f with f = theta2 cos(Delta) + theta1 theta2 sin(Delta) - theta1."""
    import sympy as sp

    from dragon_lib.symbolic import spiral_expressions

    e = spiral_expressions()
    t1, dl, b = e.theta1, e.delta, e.b
    t2 = t1 + dl
    f = t2 * sp.cos(dl) + t1 * t2 * sp.sin(dl) - t1
    d_theta = sp.diff(e.F, t1)
    assert sp.simplify(d_theta - 4 * b**2 * (2 * t1 + dl) * sp.sin(dl / 2) ** 2) == 0
    assert sp.simplify(sp.diff(e.F, dl) - d_theta - 2 * b**2 * f) == 0


def test_the_two_lower_bounds_of_f_hold_on_a_dense_grid():
    """f >= Delta + (2 Delta / pi) theta2 (theta1 - 1) on (0, pi/2], and
    f >= theta1 theta2 sin(Delta) - theta1 - theta2 on (0, pi): what monotone_benches uses."""
    t1 = np.geomspace(1.0, 500.0, 400)[:, None]
    dl = np.linspace(1e-6, math.pi - 1e-6, 2001)[None, :]
    t2 = t1 + dl
    f = t2 * np.cos(dl) + t1 * t2 * np.sin(dl) - t1
    tol = 1e-9 * (1 + t1 * t2)
    low = dl <= 0.5 * math.pi
    first = dl + 2 * dl / math.pi * t2 * (t1 - 1)
    assert np.all((f >= first - tol)[np.broadcast_to(low, f.shape)])
    assert np.all(f >= t1 * t2 * np.sin(dl) - t1 - t2 - tol)
    # and the regime implies f > 0
    regime = monotone_benches(np.stack(np.broadcast_arrays(t1, t2), -1))[..., 0]
    assert regime.any() and np.all(f[regime] > 0)


@pytest.mark.parametrize("pitch", [0.35, 0.55, 0.8])
def test_in_the_regime_each_handle_turns_forward_more_slowly_than_the_one_ahead(pitch):
    """Central differences of the chain's angles: 0 < d theta_(k+1) / d theta_k < 1 for every
    bench in the regime; and every bench qualifies from about 2 m outwards."""
    spiral = dragon_lib.Spiral(pitch)
    front = np.linspace(1.2, 9.0, 300) / spiral.b
    h = 1e-6
    th = [dragon_lib.chain.spiral_chain(front + s, spiral.b, DRAGON.spacings_m)[0] for s in (-h, h)]
    ratio = (th[1][:, 1:] - th[0][:, 1:]) / (th[1][:, :-1] - th[0][:, :-1])
    theta = dragon_lib.chain.spiral_chain(front, spiral.b, DRAGON.spacings_m)[0]
    regime = monotone_benches(theta)
    assert np.all((ratio[regime] > 0) & (ratio[regime] < 1))
    assert regime[spiral.b * front >= 2.0].all()
    # outwards a qualifying bench stays qualified (the regime is closed moving out)
    first_ok = np.argmax(regime, axis=0)
    for k in range(regime.shape[1]):
        assert regime[first_ok[k] :, k].all()


# --- lemma 2: a handle's drift in the frame that turns with handle 0 -----------------------


def _dense_chain(rng, n=401):
    pitch = rng.uniform(0.35, 0.8)
    spiral = dragon_lib.Spiral(pitch)
    spacings = (DRAGON.spacings_m if rng.random() < 0.5 else DRAGON.spacings_m[1:])[:60]
    a = float(spiral.arc_length(rng.uniform(2.5, 9.0) / spiral.b))
    h = float(rng.choice([0.01, 0.1, 0.5, 2.0]))
    sigma = np.linspace(a, a + h, n)
    return spiral, spacings, _benches(spiral, sigma, spacings, DRAGON)


def _drift_usage(drift_fn, trials=40):
    """Largest (actual displacement / bound) of any handle over dense samples of steps."""
    rng = np.random.default_rng(7)
    used = 0.0
    for _ in range(trials):
        spiral, _, st = _dense_chain(rng)
        th = st.theta
        psi = th - th[:, :1]
        z = spiral.b * th[..., None] * np.stack([np.cos(psi), np.sin(psi)], -1)
        moved = np.linalg.norm(z - z[:1], axis=-1).max(axis=0)[1:]
        bound = drift_fn(spiral.b, th[:1], th[-1:])[0, 1:]
        used = max(used, float(np.max(moved / bound)))
    return used


def test_a_handle_never_drifts_further_than_the_bound_and_the_bound_is_sharp():
    used = _drift_usage(handle_drift)
    assert used <= 1 + 1e-9
    assert used > 0.95  # nearly all of it is used: the bound is close to sharp


def test_a_weakened_drift_bound_is_caught():
    """5 % less, or the frame's turn left out (a rigid coil), and the check fails."""
    assert _drift_usage(lambda b, ta, tb: 0.95 * handle_drift(b, ta, tb)) > 1

    def no_turn(b, ta, tb):
        return b * np.abs(tb - ta)

    assert _drift_usage(no_turn) > 1


def test_the_drift_bound_adds_up_along_a_step():
    """The two halves' drifts add up to at most the whole step's (what the two-sided bound
    needs), and the handles' angles move monotonically along it."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        spiral, _, st = _dense_chain(rng, n=3)
        th = st.theta
        whole = handle_drift(spiral.b, th[:1], th[2:])
        halves = handle_drift(spiral.b, th[:1], th[1:2]) + handle_drift(spiral.b, th[1:2], th[2:])
        assert np.all(halves <= whole * (1 + 1e-12) + 1e-15)


# --- lemma 3: a rigid bench's points move at most kappa (|dP| + |dQ|) -----------------------


def _rectangle(p, q, dragon=DRAGON):
    return outlines(p, q, dragon.hole_offset_m, dragon.width_m)


def _reach_usage(kappa_of, trials=2000):
    """Largest (corner displacement / (kappa (|dP| + |dQ|))) over random rigid motions of a
    head bench and a body bench, and turns about a handle (where the lemma is sharp)."""
    rng = np.random.default_rng(11)
    used = 0.0
    for d in DRAGON.spacings_m[:2]:
        kappa = kappa_of(np.array([d]))[0]
        for k in range(trials):
            p0 = rng.normal(size=2) * 5
            phi = rng.uniform(0, 2 * math.pi)
            q0 = p0 + d * np.array([math.cos(phi), math.sin(phi)])
            eps = rng.uniform(-0.3, 0.3)
            pivot = [p0, q0, p0 + rng.normal(size=2)][k % 3]  # turn about a handle, or a point
            rot = np.array([[math.cos(eps), -math.sin(eps)], [math.sin(eps), math.cos(eps)]])
            shift = rng.normal(size=2) * 0.3 * (k % 3 == 2)
            p1, q1 = pivot + rot @ (p0 - pivot) + shift, pivot + rot @ (q0 - pivot) + shift
            moved = np.linalg.norm(_rectangle(q1, p1) - _rectangle(q0, p0), axis=-1).max()
            handles = np.linalg.norm(p1 - p0) + np.linalg.norm(q1 - q0)
            used = max(used, moved / (kappa * handles))
    return used


def test_a_bench_point_moves_at_most_kappa_times_its_handles_and_kappa_is_sharp():
    used = _reach_usage(lambda d: bench_reach(d, DRAGON))
    assert used <= 1 + 1e-9
    assert used > 0.999  # turning about a handle uses all of it


def test_a_weakened_reach_is_caught():
    assert _reach_usage(lambda d: 0.99 * bench_reach(d, DRAGON)) > 1
    # the half-diagonal over the spacing plus one half (a common first guess) is not sharp
    # but is valid; the hole offset alone, without the width, is too small
    assert _reach_usage(lambda d: 1 + DRAGON.hole_offset_m / d) > 1


# --- the step bound, on real chains ---------------------------------------------------------


def _step_usage(scale=1.0, trials=30):
    """Over dense samples of random steps and every pair within 30 cm: the largest
    (drop of the exact clearance below the mean of the ends' separations) / (half the
    drift). At most 1 for a valid bound."""
    rng = np.random.default_rng(5)
    used = 0.0
    for _ in range(trials):
        spiral, spacings, st = _dense_chain(rng)
        corners = _corners(st, DRAGON)
        reach = bench_reach(spacings, DRAGON)
        last = st.theta.shape[0] - 1
        for m in range(2, spacings.size):
            exact = clearance(corners[:, 0], corners[:, m])
            if exact.min() > 0.3:
                continue
            k0, k1, mm = np.array([0]), np.array([last]), np.array([m])
            s0, s1 = _separations(st, k0, mm)[0], _separations(st, k1, mm)[0]
            four = np.array([0, 1, m, m + 1])
            drift = (
                scale
                * _pair_drift(spiral.b, reach, mm, st.theta[k0][:, four], st.theta[k1][:, four])[0]
            )
            assert step_lower_bound(s0, s1, drift) <= exact.min() + 1e-12 or scale < 1
            drop = 0.5 * (s0 + s1) - exact.min()
            if drift == 0:
                used = max(used, math.inf if drop > 0 else 0.0)
            else:
                used = max(used, drop / (0.5 * drift))
    return used


def test_the_step_bound_is_the_worst_case_of_its_premises():
    """``step_lower_bound`` itself, apart from the drift that feeds it: a separation that
    moves at most ``D`` in all over a step (its premise: the benches move at most ``D``
    relative to each other, and a separation changes no more than they move) can fall at
    full speed from one end and rise at full speed to the other. Its lowest point is then
    exactly the bound, for any ends within ``D`` of each other: so the bound holds (every
    such path stays above it) and is sharp (a larger bound, e.g. one with 0.95 D, is
    broken by one of these paths; the real benches use only 10-30 % of D, too little to
    tell, see the test below)."""
    rng = np.random.default_rng(11)
    tau = np.linspace(0.0, 1.0, 20_001)
    for _ in range(200):
        drift = rng.uniform(1e-4, 0.2)
        s0 = rng.uniform(-0.1, 0.3)
        s1 = s0 + rng.uniform(-drift, drift)
        down = 0.5 * (s0 - s1 + drift)  # the move from s0 to the lowest point; D - down up
        turn = down / drift
        path = np.where(tau <= turn, s0 - drift * tau, s1 - drift * (1.0 - tau))
        assert abs(path[0] - s0) < 1e-15 and abs(path[-1] - s1) < 1e-15
        moved = np.abs(np.diff(path)).sum()
        assert moved <= drift * (1 + 1e-12)  # the path keeps the premise
        bound = step_lower_bound(s0, s1, drift)
        assert bound <= path.min() + 1e-12  # holds
        assert bound >= s0 - down - 1e-12  # and is the path's lowest point: sharp


@pytest.mark.slow
def test_the_step_bound_holds_for_every_pair_between_samples():
    used = _step_usage()
    assert 0.05 < used <= 1  # valid; in practice it uses 10-30 % of the drift
    # without the drift (the ends alone) it fails
    assert _step_usage(scale=0.0) > 1


# --- the whole path ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("pitch", "radius", "n"),
    [
        (0.47, 4.5, 2_000),
        (0.6, 2.5, 2_000),
        pytest.param(0.55, 4.5, 20_000, marks=pytest.mark.slow),
        pytest.param(0.47, 4.5, 20_000, marks=pytest.mark.slow),
    ],
)
def test_a_proved_path_is_clear_on_a_dense_grid_and_above_the_lower_bound(pitch, radius, n):
    """Independently: every non-adjacent pair at n head positions (a direct evaluation)."""
    clear = path_clearance(pitch, radius)
    assert clear.proved
    r = np.linspace(radius, 16 * pitch, n)
    value, _, _ = dragon_lib.pitch.clearance_along_path(pitch, r, margin_m=0.3)
    assert value.min() > 0
    assert clear.lower_bound_m <= value.min() + 1e-12
    assert clear.lower_bound_m <= clear.value_m


def test_an_infeasible_path_is_never_proved():
    clear = path_clearance(0.44)
    assert not clear.proved and clear.lower_bound_m < 0 and clear.value_m < 0


def test_min_pitch_proves_the_answer_rounded_up_to_the_micrometre(contest_min_pitch):
    answer = contest_min_pitch
    assert answer.proved_pitch_m == math.ceil((answer.pitch_m + 5e-7) * 1e6) / 1e6
    assert answer.proof.proved and answer.proof.lower_bound_m > 0
    assert not path_clearance(answer.pitch_m - 1e-9).feasible  # an overlap just below


def test_step_proof_pieces_lie_below_the_exact_clearance_and_rise_as_steps_halve(
    contest_min_pitch,
):
    answer = contest_min_pitch
    proof = dragon_lib.pitch.step_proof(
        answer.proved_pitch_m, answer.critical.head_radius_m + 0.4, 19, step_m=1.0, halvings=4
    )
    for nodes, bound in proof.levels:
        for k in range(bound.size):
            inside = (proof.sigma_m >= nodes[k] - 1e-12) & (proof.sigma_m <= nodes[k + 1] + 1e-12)
            assert bound[k] <= proof.clearance_m[inside].min()
    firsts = [float(b.min()) for _, b in proof.levels]
    assert firsts[0] < 0 < firsts[-1] and np.all(np.diff(firsts) > 0)
    assert proof.moved_turning_m < proof.drift_m < proof.moved_m  # the frame's point


# --- the U-turn: handles move forward, each by at most its arc length -------------------------


def _u_turn_dense(step=0.002, start=-3.0, stop=20.0):
    path = dragon_lib.UTurnPath()
    s = np.arange(start, stop, step)
    m = dragon_lib.u_turn(s)
    return path, s, m, path.arc_length(m.theta)


def test_u_turn_handles_move_forward_and_each_step_is_proved_so():
    """Independently, on dense samples through the S-curve: every handle's arc length only
    grows; and the proof accepts the contest's steps, and refuses a handle going back."""
    from dragon_lib.uturn import _forward

    path, s, m, arc = _u_turn_dense()
    assert np.all(np.diff(arc, axis=0) >= -1e-12)
    q, coarse = m.theta[::25], arc[::25]  # 5 cm steps, as u_turn_clearance takes them
    spacings = dragon_lib.CONTEST_DRAGON.spacings_m
    assert _forward(path, q, coarse, spacings)
    back = coarse.copy()
    back[4, 40] = coarse[3, 40] - 1e-3  # handle 40 set back behind its place at sample 3
    assert not _forward(path, q, back, spacings)


def _arc_usage(scale=1.0):
    """Largest (straight-line move / (scale * arc-length move)) of any handle over 5 cm steps."""
    path, s, m, arc = _u_turn_dense()
    k = np.arange(0, s.size - 25, 25)
    moved = np.linalg.norm(m.xy[k + 25] - m.xy[k], axis=-1)
    along = scale * (arc[k + 25] - arc[k])
    ok = along > 1e-9
    return float(np.max(moved[ok] / along[ok]))


@pytest.mark.slow
def test_a_handle_moves_at_most_its_arc_length_and_nearly_that():
    used = _arc_usage()
    assert 0.999 < used <= 1 + 1e-12  # on the spirals the chord is almost the arc
    assert _arc_usage(0.99) > 1  # 1 % less and it fails


def test_the_box_function_is_lipschitz_as_the_proof_says():
    """F(x, y) = (P(x) - P(y)) . T(x): |dF/dx| <= 1 + kappa_max (x - y), |dF/dy| <= 1, by
    central differences at random places across the S-curve."""
    path = dragon_lib.UTurnPath()
    kappa = path.largest_curvature
    rng = np.random.default_rng(2)
    x = rng.uniform(-5.0, path.length + 5.0, 4000)
    y = x - rng.uniform(0.5, 4.0, x.size)
    h = 1e-6

    def f(x, y):
        xy, t, _ = path._frame(path.q_at(np.concatenate([x, y])))
        return np.einsum("ij,ij->i", xy[: x.size] - xy[x.size :], t[: x.size])

    fx = (f(x + h, y) - f(x - h, y)) / (2 * h)
    fy = (f(x, y + h) - f(x, y - h)) / (2 * h)
    assert np.all(np.abs(fx) <= 1 + kappa * (x - y) + 1e-6)
    assert np.all(np.abs(fy) <= 1 + 1e-6)
    assert np.max(np.abs(fy)) > 0.999  # sharp


# --- the radial cutoff: benches about two turns behind are left out of the scan -------------


@pytest.mark.parametrize(
    "pitch",
    [pytest.param(0.45, marks=pytest.mark.slow), 0.55, pytest.param(0.8, marks=pytest.mark.slow)],
)
def test_the_radial_gap_is_below_every_clearance_within_its_step(pitch):
    """radial_gap over a step (its inner node's bench m, its outer node's bench 0) against
    the exact clearance of every pair (0, m) at five moments inside each step of 0.5 m;
    and within 0.25 m of it somewhere, so a bound 0.25 m too large would fail here."""
    from dragon_lib.pitch import radial_cutoff_holds, radial_gap

    spiral = dragon_lib.Spiral(pitch)
    lo = spiral.arc_length(4.5 / spiral.b)  # from the disc, 150 m of the front handle out
    hi = lo + 150.0
    nodes = np.arange(lo, hi, 0.5)
    inside = (nodes[:-1, None] + 0.5 * np.linspace(0.0, 1.0, 5)[None, :]).ravel()
    at_nodes = _benches(spiral, nodes, DRAGON.spacings_m, DRAGON)
    assert radial_cutoff_holds(spiral, DRAGON.spacings_m, at_nodes.theta[0])
    m = np.arange(2, DRAGON.n_benches)
    bound = radial_gap(
        spiral,
        DRAGON,
        at_nodes.theta[:-1, m],
        DRAGON.spacings_m[m],
        spiral.b * at_nodes.theta[1:, 1:2],
    )
    bound = np.repeat(bound, 5, axis=0)  # each step's bound at its five moments
    st = _benches(spiral, inside, DRAGON.spacings_m, DRAGON)
    corners = _corners(st, DRAGON)
    exact = clearance(np.broadcast_to(corners[:, :1], corners[:, m].shape), corners[:, m])
    assert np.all(exact >= bound)
    assert np.any(exact < bound + 0.25)


def test_the_radial_cutoff_is_not_used_where_its_conditions_fail():
    """Benches shorter than (pi + pi^2/4) b, and a chain outside the monotone regime."""
    from dragon_lib.pitch import radial_cutoff_holds

    spiral = dragon_lib.Spiral(0.55)
    theta = dragon_lib.chain.spiral_chain(np.array([60.0]), spiral.b, DRAGON.spacings_m)[0][0]
    assert radial_cutoff_holds(spiral, DRAGON.spacings_m, theta)
    assert not radial_cutoff_holds(spiral, np.full(3, 5.0 * spiral.b), theta[:4])
    near_centre = dragon_lib.chain.spiral_chain(np.array([3.0]), spiral.b, DRAGON.spacings_m)[0][0]
    assert not radial_cutoff_holds(spiral, DRAGON.spacings_m, near_centre)


@pytest.mark.parametrize("pitch", [0.45, 0.5, 0.55])
def test_the_scan_with_the_radial_cutoff_finds_what_it_finds_without(pitch, monkeypatch):
    """path_clearance with and without the cutoff: the same smallest separation, pair,
    place and proved lower bound."""
    with_cut = dragon_lib.pitch._path_clearance(pitch, 4.5, DRAGON, 16, 0.1, False, True)
    monkeypatch.setattr(dragon_lib.pitch, "radial_cutoff_holds", lambda *args: False)
    without = dragon_lib.pitch._path_clearance(pitch, 4.5, DRAGON, 16, 0.1, False, True)
    assert with_cut.value_m == without.value_m
    assert with_cut.benches == without.benches
    assert with_cut.head_radius_m == without.head_radius_m
    assert with_cut.lower_bound_m == without.lower_bound_m
