"""Coiling in (Q1): the library against the slow reference solver, finite differences
and the chain's constraints, for the contest's dragon and for random ones."""

import math
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import dragon_lib
from dragon_lib import Dragon, coil_in

from reference import reference_state

SECONDS = np.arange(301.0)


@pytest.fixture(scope="module")
def q1():
    return coil_in(SECONDS)


def test_shapes_and_defaults(q1):
    assert q1.t.shape == (301,) and q1.xy.shape == (301, 224, 2) and q1.speed.shape == (301, 224)
    np.testing.assert_allclose(q1.xy[0, 0], [8.8, 0.0], rtol=0, atol=1e-13)  # sin(32 pi) in floats
    np.testing.assert_allclose(q1.speed[:, 0], 1.0, rtol=0, atol=1e-15)


@pytest.mark.slow
def test_every_second_matches_the_slow_solver(q1):
    """Positions and speeds to 1e-9 m and 1e-9 m/s at every second 0-300 s."""
    worst_xy = worst_v = 0.0
    for k, t in enumerate(SECONDS):
        xy, speed = reference_state(t)
        worst_xy = max(worst_xy, np.abs(q1.xy[k] - xy).max())
        worst_v = max(worst_v, np.abs(q1.speed[k] - speed).max())
    assert worst_xy < 1e-9
    assert worst_v < 1e-9


@pytest.mark.parametrize("t", [-50.0, 350.0, 420.0, 432.9])
def test_outside_the_contest_window_matches_the_slow_solver(t):
    """Further out, deep inside, and just before the first leap (432.918 s)."""
    xy, speed = reference_state(t)
    m = coil_in([t])
    assert np.abs(m.xy[0] - xy).max() < 1e-9
    assert np.abs(m.speed[0] - speed).max() < 1e-9 * max(1.0, speed.max())


@pytest.mark.parametrize("t", [440.0, 442.5])
def test_the_chain_solver_past_the_leap_matches_the_slow_solver(t):
    """Near the centre, where benches span over half a turn and coil_in refuses the moment
    (a handle has leapt), the solver still finds the nearest root the slow way does."""
    xy, _ = reference_state(t)
    spiral = dragon_lib.Spiral(0.55)
    theta = spiral.theta_at(spiral.arc_length(32 * math.pi) - np.array([t]))
    got = dragon_lib.chain.spiral_chain(theta, spiral.b, dragon_lib.CONTEST_DRAGON.spacings_m)[1]
    assert np.abs(got[0] - xy).max() < 1e-9
    with pytest.raises(ValueError, match="would leap across a turn"):
        coil_in([t])


def test_speeds_match_finite_differences(q1):
    """Fourth-order central differences of positions (h = 1e-3 s) against exact velocities."""
    h = 1e-3
    t = SECONDS
    xy = {k: coil_in(t + k * h).xy for k in (-2, -1, 1, 2)}
    fd = (xy[-2] - 8 * xy[-1] + 8 * xy[1] - xy[2]) / (12 * h)
    np.testing.assert_allclose(fd, q1.velocity, rtol=0, atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(fd, axis=-1), q1.speed, rtol=0, atol=1e-8)


def test_followers_are_slower_than_the_head_while_coiling_in(q1):
    assert np.all(q1.speed[:, 1:] < 1.0)
    assert np.all(np.diff(q1.speed, axis=1) < 0)  # slower and slower down the body


def test_handles_lie_inside_the_starting_circle(q1):
    """The head starts at 8.8 m; the head only moves in (cf. the paper's 11.8 m at 300 s)."""
    r_head = np.linalg.norm(q1.xy[:, 0], axis=-1)
    assert r_head[0] == pytest.approx(8.8, abs=1e-14)
    assert np.all(np.diff(r_head) < 0)


# --- properties over random pitches, times and dragons --------------------------------

dragons = st.builds(
    Dragon,
    n_benches=st.integers(2, 40),
    head_length_m=st.floats(0.7, 5.0),
    body_length_m=st.floats(0.7, 4.0),
    hole_offset_m=st.floats(0.05, 0.3),
)


@st.composite
def scenarios(draw):
    dragon = draw(dragons)
    pitch = draw(st.floats(0.2, 3.0))
    start_turn = draw(st.floats(2.0, 30.0))
    t_end = dragon_lib.centre_time(pitch, 1.0, start_turn)
    leap = dragon_lib.first_leap(pitch, dragon=dragon, start_turn=start_turn)
    if leap is not None:  # coil_in takes the moments before a handle would leap
        t_end = float(np.nextafter(leap.t, -np.inf))
    times = draw(st.lists(st.floats(min(-30.0, t_end - 30.0), t_end), min_size=1, max_size=8))
    return dragon, pitch, start_turn, np.array(times)


def _check_chain(m, pitch, dragon):
    b = pitch / (2 * math.pi)
    xy, theta = m.xy, m.theta
    scale = 1.0 + np.abs(xy).max()
    # on the spiral: radius b*theta and polar angle theta (mod 2 pi)
    r = np.linalg.norm(xy, axis=-1)
    np.testing.assert_allclose(r, b * theta, rtol=0, atol=1e-12 * scale)
    far = r > 1e-9
    angle_error = np.angle(np.exp(1j * (np.arctan2(xy[..., 1], xy[..., 0]) - theta)))
    assert np.all(np.abs(angle_error[far]) * r[far] < 1e-11 * scale)
    # every spacing exact
    chord = np.linalg.norm(np.diff(xy, axis=1), axis=-1)
    np.testing.assert_allclose(
        chord, np.broadcast_to(dragon.spacings_m, chord.shape), rtol=0, atol=1e-11 * scale
    )
    # nearest root behind: no spiral point strictly between two handles is as far as d
    frac = np.linspace(0, 1, 257)[1:-1]
    between = theta[:, :-1, None] + frac * np.diff(theta, axis=1)[..., None]
    pts = np.stack([b * between * np.cos(between), b * between * np.sin(between)], -1)
    dist = np.linalg.norm(pts - xy[:, :-1, None, :], axis=-1)
    assert np.all(dist < dragon.spacings_m[None, :, None] + 1e-12 * scale)


def _check_speeds(m):
    # head speed exact; both handles of a bench share the velocity component along it
    np.testing.assert_allclose(m.speed[:, 0], 1.0, rtol=1e-15)
    e = np.diff(m.xy, axis=1)
    e /= np.linalg.norm(e, axis=-1, keepdims=True)
    along_front = np.sum(m.velocity[:, :-1] * e, axis=-1)
    along_rear = np.sum(m.velocity[:, 1:] * e, axis=-1)
    np.testing.assert_allclose(along_front, along_rear, rtol=0, atol=1e-11 * (1 + m.speed.max()))
    np.testing.assert_allclose(np.linalg.norm(m.velocity, axis=-1), m.speed, rtol=1e-13, atol=1e-15)


@given(scenarios())
def test_random_dragons_satisfy_every_constraint(scenario):
    dragon, pitch, start_turn, times = scenario
    m = coil_in(times, pitch, dragon=dragon, start_turn=start_turn)
    assert m.xy.shape == (times.size, dragon.n_handles, 2)
    _check_chain(m, pitch, dragon)
    _check_speeds(m)


@given(st.floats(0.3, 2.0), st.floats(0.0, 1.0))
def test_random_pitches_match_the_slow_solver(pitch, fraction):
    dragon = Dragon(n_benches=30)
    leap = dragon_lib.first_leap(pitch, dragon=dragon)
    # up to the centre, or to 1 s before a leap: at the leap two roots merge, and the slow
    # solver's grid no longer tells them apart (the library brackets its root exactly)
    t = fraction * (dragon_lib.centre_time(pitch) if leap is None else leap.t - 1.0)
    m = coil_in([t], pitch, dragon=dragon)
    xy, speed = reference_state(t, pitch, dragon.spacings_m)
    assert np.abs(m.xy[0] - xy).max() < 1e-9
    assert np.abs(m.speed[0] - speed).max() < 1e-9 * max(1.0, speed.max())


# --- bad input ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"pitch": 0.0}, "pitch = 0.0 m is invalid; valid range: 0 < pitch <= 100 (finite)"),
        ({"pitch": -0.55}, "pitch = -0.55 m is invalid; valid range: 0 < pitch <= 100 (finite)"),
        ({"pitch": float("nan")}, "pitch = nan m is invalid"),
        ({"head_speed": 0}, "head_speed = 0 m/s is invalid"),
        ({"start_turn": -1}, "start_turn = -1 turns is invalid"),
        ({"times": [0, float("nan")]}, "times = nan s is invalid"),
        ({"times": [500.0]}, "times = 500.0 s is invalid; valid range: t < 432.91"),
        (
            {
                "times": [3000.0],
                "pitch": 3.0,
                "dragon": Dragon(head_length_m=1.0, body_length_m=1.0),
            },
            "times = 3000.0 s is invalid; valid range: t <= 2414.128",  # no leap: the centre
        ),
        ({"times": [[0, 1]]}, "times.shape = (1, 2) is invalid; valid range: () or (n,)"),
        (
            {"start_turn": 1001},
            "start_turn = 1001 turns is invalid; valid range: 0 < start_turn <= 1000",
        ),
        ({"times": [-1e7]}, "times = -10000000.0 s is invalid; valid range: t >= "),
    ],
)
def test_bad_input_is_a_clear_value_error(kwargs, message):
    kwargs = {"times": [0.0], **kwargs}
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        coil_in(**kwargs)


# --- what the figures and the explorer show, computed here ------------------------------


def test_key_handle_table_rounds_the_contest_way():
    from dragon_lib.coiling import key_handle_table

    table = key_handle_table(coil_in([0]), 0)
    assert "-0.000000" not in table and "head" in table and "tail (rear)" in table
    assert len(table.splitlines()) == 2 + 7
    lines = table.splitlines()
    assert lines[0] == "t = 0 s"
    assert lines[2] == f"{'head':<13}{8.8:>12.6f}{0.0:>12.6f}{1.0:>11.6f}"


def test_key_handle_table_rows_are_the_motion(q1):
    from dragon_lib.coiling import key_handle_table
    from dragon_lib.contest import KEY_HANDLES

    lines = key_handle_table(q1, 120).splitlines()
    assert lines[0] == "t = 120 s"
    for line, k in zip(lines[2:], KEY_HANDLES, strict=True):
        x, y, v = (float(w) for w in line[13:].split())
        assert abs(x - q1.xy[120, k, 0]) <= 5e-7 and abs(y - q1.xy[120, k, 1]) <= 5e-7
        assert abs(v - q1.speed[120, k]) <= 5e-7
    # handles the dragon does not have are skipped; a moment it does not have is refused
    short = coil_in([0.0], dragon=Dragon(n_benches=40))
    assert len(key_handle_table(short, 0).splitlines()) == 2 + 2  # head, body 1
    with pytest.raises(ValueError, match=r"^index = 1 is invalid; valid range: integer -1 <= "):
        key_handle_table(short, 1)


def test_path_points_cover_the_spiral_under_the_dragon(q1):
    from dragon_lib.coiling import path_points

    xy = path_points(q1)
    theta_max = q1.theta.max() + math.pi
    assert len(xy) == max(2000, int(40 * theta_max))
    np.testing.assert_allclose(xy[0], [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(xy[-1], q1.spiral.position(theta_max), rtol=1e-15)
    r = np.hypot(*xy.T)
    assert r.max() > np.hypot(*q1.xy.reshape(-1, 2).T).max()  # beyond every handle


def test_path_points_of_the_u_turn_run_under_every_handle():
    """For a U-turn the points follow the composite path from behind the tail to past the head."""
    from dragon_lib import u_turn
    from dragon_lib.coiling import path_points

    motion = u_turn([50.0])
    xy = path_points(motion)
    a, b = xy[:-1], xy[1:]
    p = motion.xy[0][:, None, :]
    t = np.clip(np.sum((p - a) * (b - a), -1) / np.sum((b - a) ** 2, -1), 0, 1)
    gaps = np.linalg.norm(p - (a + t[..., None] * (b - a)), axis=-1).min(axis=1)
    assert gaps.max() < 0.01  # the chord sag of the sampling


def test_head_trail_runs_from_one_head_position_to_another(q1):
    from dragon_lib.coiling import head_trail

    trail = head_trail(q1, 0, 60)
    assert trail.shape == (400, 2)
    np.testing.assert_allclose(trail[[0, -1]], q1.xy[[0, 60], 0], rtol=0, atol=1e-12)
    step = np.linalg.norm(np.diff(trail, axis=0), axis=-1).sum()
    assert step == pytest.approx(60.0, rel=1e-4)  # 60 s at 1 m/s along the spiral
    with pytest.raises(ValueError, match=r"^samples = 1 is invalid"):
        head_trail(q1, 0, 1, samples=1)
    with pytest.raises(ValueError, match=r"^last = 301 is invalid"):
        head_trail(q1, 0, 301)


# --- where coiling in stops describing a dance ------------------------------------------------


def _angle_steps(pitch, dragon, times):
    """Every bench's angle step at ``times``, by the chain solver alone (no range check)."""
    spiral = dragon_lib.Spiral(pitch)
    s0 = spiral.arc_length(2 * math.pi * 16)
    theta = spiral.theta_at(s0 - np.asarray(times, float))
    return np.diff(dragon_lib.chain.spiral_chain(theta, spiral.b, dragon.spacings_m)[0], axis=1)


def test_first_leap_is_where_a_dense_chain_first_jumps():
    """At 0.70 m the head bench's rear handle leaps when the head is 1.2506 m from the
    centre: every handle moves continuously on a 1 ms grid up to it, and handle 1's angle
    step jumps by more than a turn across it."""
    leap = dragon_lib.first_leap(0.70)
    assert (leap.bench, leap.handle, leap.exact) == (0, 1, True)
    assert leap.head_radius_m == pytest.approx(1.2506, abs=1e-4)
    dragon = dragon_lib.CONTEST_DRAGON
    before = _angle_steps(0.70, dragon, np.arange(leap.t - 7.0, leap.t - 1e-6, 1e-3))
    assert np.abs(np.diff(before, axis=0)).max() < 0.05  # rad per ms: no jump anywhere
    across = _angle_steps(0.70, dragon.prefix(1), [leap.t - 1e-6, leap.t + 1e-6])[:, 0]
    assert across[1] - across[0] > 2.0
    # and coil_in takes every moment before it, none from it on
    assert coil_in([np.nextafter(leap.t, -np.inf)], 0.70).xy.shape == (1, 224, 2)
    with pytest.raises(ValueError, match=r"^times = 556\.07\d+ s is invalid; valid range: t < 556"):
        coil_in([leap.t], 0.70)
    message = "the head bench's rear handle \\(handle 1\\) would leap across a turn"
    with pytest.raises(ValueError, match=message):
        coil_in([0.0, 560.0], 0.70)


def test_a_body_bench_longer_than_the_head_leaps_first():
    """With a short head the first leap is body bench 1's (found by a scan, not exact)."""
    dragon = Dragon(head_length_m=1.5)
    leap = dragon_lib.first_leap(0.55, dragon=dragon)
    assert (leap.bench, leap.handle, leap.exact) == (1, 2, False)
    steps = _angle_steps(0.55, dragon.prefix(2), [leap.t - 1e-6, leap.t + 1e-6])
    assert steps[1, 1] - steps[0, 1] > 2.0 and abs(steps[1, 0] - steps[0, 0]) < 1e-4
    before = _angle_steps(0.55, dragon, np.arange(leap.t - 5.0, leap.t - 1e-6, 1e-3))
    assert np.abs(np.diff(before, axis=0)).max() < 0.05


def test_the_contest_leap_comes_after_the_contact():
    leap = dragon_lib.first_leap()
    assert leap.t > dragon_lib.collision_stop().t + 20
    assert leap.describe().startswith("at 432.9")
