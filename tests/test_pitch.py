"""Question 3: the smallest pitch, checked against a slow independent chain, shapely, and a
naive fixed-step scan of the whole path."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Polygon

import dragon_lib
from dragon_lib import coil_in
from dragon_lib.collision import bench_boxes, bench_outlines, box_separation, select_boxes
from dragon_lib.paths import Spiral
from dragon_lib.pitch import (
    boundary_pitch,
    clearance_along_path,
    clearance_curve,
    clearance_curves,
    closest_pair,
    critical_passage,
    envelope_from_outside,
    min_pitch,
    motion_at_radius,
    path_clearance,
    step_proof,
)

from reference import next_theta, point


@pytest.fixture(scope="module")
def answer(contest_min_pitch):
    return contest_min_pitch


def _reference_corners(pitch, head_radius, spacings, offset=0.275, width=0.30):
    """Bench rectangles from the slow brute-force chain (tests/reference.py), by hand."""
    b = pitch / (2 * math.pi)
    thetas = [head_radius / b]
    for d in spacings:
        thetas.append(next_theta(thetas[-1], b, d))
    xy = np.array([point(t, b) for t in thetas])
    out = []
    for front, rear in zip(xy[:-1], xy[1:], strict=True):
        u = (front - rear) / np.linalg.norm(front - rear)
        n = np.array([-u[1], u[0]])
        out.append(
            [
                front + offset * u + width / 2 * n,
                front + offset * u - width / 2 * n,
                rear - offset * u - width / 2 * n,
                rear - offset * u + width / 2 * n,
            ]
        )
    return np.array(out)


def test_contest_answer_and_critical_contact(answer):
    assert answer.pitch_m == pytest.approx(0.4503373930, abs=1e-9)
    c = answer.critical
    assert c.feasible and 0 <= c.value_m < 1e-9
    assert c.benches == (0, 19)
    assert (c.contact.corner_bench, c.contact.corner) == (0, "rear-left")
    assert (c.contact.edge_bench, c.contact.edge) == (19, "right side")
    assert 4.5 < c.head_radius_m < 4.6  # before the boundary: a window that closes again
    assert abs(c.clearance_m) < 1e-9
    assert "0.450337393 m" in answer.describe() and "body bench 19" in answer.describe()


def test_critical_contact_with_an_independent_chain_and_shapely(answer):
    c = answer.critical
    spacings = dragon_lib.CONTEST_DRAGON.spacings_m[:20]
    touching = _reference_corners(answer.pitch_m, c.head_radius_m, spacings)
    assert Polygon(touching[0]).distance(Polygon(touching[19])) < 1e-9
    # a hair smaller, the same head position overlaps; a hair larger, it is clear
    below = _reference_corners(answer.pitch_m - 1e-8, c.head_radius_m, spacings)
    above = _reference_corners(answer.pitch_m + 1e-8, c.head_radius_m, spacings)
    assert Polygon(below[0]).intersects(Polygon(below[19]))
    assert not Polygon(above[0]).intersects(Polygon(above[19]))
    np.testing.assert_allclose(bench_outlines(c.xy)[:20], touching, atol=1e-9)


@pytest.mark.slow
def test_whole_path_clear_above_the_answer_by_a_naive_scan(answer):
    """All 24,753 pairs (through the broad phase) every 1 mm of head radius, from the start
    (turn 16) to the disc: clear just above the answer, overlapping just below it."""
    p = answer.pitch_m
    radii = np.linspace(4.5, 16 * p, 2701)
    above = np.concatenate(
        [clearance_along_path(p + 1e-9, r)[0] for r in np.array_split(radii, 10)]
    )
    assert above.min() > 0
    r_min = radii[np.argmin(above)]
    assert abs(r_min - answer.critical.head_radius_m) < 2e-3
    below = clearance_along_path(p - 1e-7, [answer.critical.head_radius_m])[0]
    assert below[0] < 0


def test_boundary_check_alone_gives_a_smaller_wrong_pitch(answer):
    p_boundary = boundary_pitch()
    assert 0.40 < p_boundary < answer.pitch_m - 0.02
    # at the boundary-only pitch the head reaches the disc clear, but overlapped on the way
    at_end = clearance_along_path(p_boundary + 1e-9, [4.5])[0][0]
    assert at_end > 0
    assert not path_clearance(p_boundary + 1e-9).feasible


def test_value_matches_a_direct_minimisation():
    """The path scan's smallest value against scipy minimising the direct all-pairs function."""
    from scipy.optimize import minimize_scalar

    for p in (0.44, 0.46, 0.5):
        scan = path_clearance(p)

        def direct(r, p=p):
            return float(clearance_along_path(p, [r])[0][0])

        res = minimize_scalar(
            direct,
            bounds=(scan.head_radius_m - 0.02, scan.head_radius_m + 0.02),
            method="bounded",
            options={"xatol": 1e-10},
        )
        assert scan.value_m == pytest.approx(res.fun, abs=1e-10)
        assert scan.head_radius_m == pytest.approx(res.x, abs=1e-4)
        assert scan.feasible == (p > 0.4503373930)


def test_reported_state_reproduces_the_value():
    scan = path_clearance(0.46)
    boxes = bench_boxes(scan.xy)
    i, j = scan.benches
    assert float(box_separation(select_boxes(boxes, i), select_boxes(boxes, j))) == pytest.approx(
        scan.value_m, abs=1e-12
    )


def _naive_min(pitch, radius, dragon, start_turn, step_m=0.02):
    """Smallest separation on a fixed grid of head arc length (every pair, every moment)."""
    spiral = dragon_lib.Spiral(pitch)
    s_end = float(spiral.arc_length(radius / spiral.b))
    s_start = float(spiral.arc_length(2 * math.pi * start_turn))
    s = np.linspace(s_end, s_start, max(3, math.ceil((s_start - s_end) / step_m)))
    r = spiral.b * spiral.theta_at(s)
    return np.concatenate(
        [
            clearance_along_path(pitch, part, dragon=dragon, margin_m=1.0)[0]
            for part in np.array_split(r, 20)
        ]
    )


def test_body_pairs_through_the_one_parameter_reduction():
    """A dragon with a short head, so that two body benches come closest: the body scan's
    reduction (one sweep of one body handle) against a naive scan of every moment."""
    dragon = dragon_lib.Dragon(n_benches=40, head_length_m=1.2)
    scan = path_clearance(0.42, 2.0, dragon=dragon, start_turn=10)
    assert scan.benches[0] >= 1  # a body-body pair
    naive = _naive_min(0.42, 2.0, dragon, 10)
    assert scan.value_m <= naive.min() + 1e-12
    assert scan.value_m >= naive.min() - 0.02 * 0.5  # a grid misses at most rate * step / 2
    boxes = bench_boxes(scan.xy, dragon)
    i, j = scan.benches
    assert float(box_separation(select_boxes(boxes, i), select_boxes(boxes, j))) == pytest.approx(
        scan.value_m, abs=1e-9
    )


@pytest.mark.slow
@given(
    pitch=st.floats(0.32, 0.7),
    n=st.integers(4, 30),
    head=st.floats(1.0, 4.0),
    radius=st.floats(1.5, 3.0),
)
def test_path_scan_never_above_a_naive_scan(pitch, n, head, radius):
    dragon = dragon_lib.Dragon(n_benches=n, head_length_m=head)
    start_turn = radius / pitch + 3
    leap = dragon_lib.first_leap(pitch, dragon=dragon, start_turn=start_turn)
    if leap is not None and leap.head_radius_m >= radius:  # a long head leaps before the disc
        with pytest.raises(ValueError, match="would leap across a turn"):
            path_clearance(pitch, radius, dragon=dragon, start_turn=start_turn, cap_m=1.0)
        return
    scan = path_clearance(pitch, radius, dragon=dragon, start_turn=start_turn, cap_m=1.0)
    naive = _naive_min(pitch, radius, dragon, start_turn, step_m=0.05)
    assert scan.value_m <= min(naive.min(), 1.0) + 1e-12
    assert scan.value_m >= naive.min() - 0.05  # rate (< 2 m per m) * step / 2


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"pitch": -0.4}, "pitch"),
        ({"pitch": float("nan")}, "pitch"),
        ({"pitch": 0.2, "turn_radius": 4.5}, "turn_radius"),
        ({"pitch": 0.45, "turn_radius": 0.0}, "turn_radius"),
        ({"pitch": 0.45, "start_turn": 2000}, "start_turn"),
        ({"pitch": 0.45, "cap_m": -1}, "cap_m"),
    ],
)
def test_path_clearance_rejects_bad_input(kwargs, word):
    with pytest.raises(ValueError, match=word):
        path_clearance(**kwargs)


def test_min_pitch_rejects_bad_ranges():
    with pytest.raises(ValueError, match="pitch_range"):
        min_pitch(pitch_range=(0.5, 0.4))
    with pytest.raises(ValueError, match=r"pitch_range\[1\] = 0.4 m is invalid; valid range"):
        min_pitch(pitch_range=(0.5, 0.4))
    with pytest.raises(ValueError, match=r"pitch_range = \(0.5,\) m is invalid"):
        min_pitch(pitch_range=(0.5,))
    with pytest.raises(ValueError, match="already feasible"):
        min_pitch(pitch_range=(0.46, 0.6))
    with pytest.raises(ValueError, match="still infeasible"):
        min_pitch(pitch_range=(0.35, 0.44))
    with pytest.raises(ValueError, match="turn_radius"):
        min_pitch(turn_radius=-1)


def test_min_pitch_says_when_no_collision_limits_the_pitch():
    """For a 40 m disc, the tightest spiral that starts outside it (pitch 20/16 m) is clear
    already: the error names turn_radius and start_turn, not the internal pitch_range."""
    with pytest.raises(ValueError, match=r"turn_radius = 20.0 m .* start_turn = 16.*no collision"):
        min_pitch(turn_radius=20.0)
    assert path_clearance(1.001 * 20.0 / 16, turn_radius=20.0).feasible


@pytest.mark.slow
def test_answer_does_not_depend_on_where_the_head_starts(answer):
    for start_turn in (12, 24):
        assert min_pitch(start_turn=start_turn).pitch_m == pytest.approx(answer.pitch_m, abs=1e-12)


# --- states and curves for the figures ------------------------------------------------------


@pytest.mark.parametrize("pitch", [0.43, 0.55])
def test_motion_at_radius_puts_the_head_there(pitch):
    radii = np.array([16 * pitch, 6.0, 4.5])
    m = motion_at_radius(pitch, radii)
    np.testing.assert_allclose(np.hypot(*m.xy[:, 0].T), radii, atol=1e-9)
    assert m.t[0] == pytest.approx(0.0, abs=1e-9) and np.all(np.diff(m.t) > 0)
    # the same chain as coil_in at those times, and the arc covered equals the time (1 m/s)
    spiral = Spiral(pitch)
    arc = spiral.arc_length(m.theta[0, 0]) - spiral.arc_length(m.theta[:, 0])
    np.testing.assert_allclose(arc, m.t, atol=1e-9)
    np.testing.assert_allclose(coil_in(m.t, pitch).xy, m.xy)


def test_motion_at_the_critical_radius_is_the_critical_state(answer):
    c = answer.critical
    m = motion_at_radius(answer.pitch_m, [c.head_radius_m])
    np.testing.assert_allclose(m.xy[0], c.xy, atol=1e-9)


def test_clearance_curves_are_clearance_along_path():
    curves = clearance_curves([0.44, 0.47], n_path=20, n_zoom=15)
    assert curves.zoom_value_m.shape == (2, 15)
    assert curves.path_r_m[1][0] == 4.5 and curves.path_r_m[1][-1] == pytest.approx(16 * 0.47)
    np.testing.assert_allclose(
        curves.zoom_value_m[0], clearance_along_path(0.44, curves.zoom_r_m)[0]
    )
    np.testing.assert_allclose(
        curves.path_value_m[1], clearance_along_path(0.47, curves.path_r_m[1])[0]
    )
    assert curves.zoom_r_m[-1] == pytest.approx(5.5)


def test_envelope_from_outside():
    d = np.array([6.0, 6.5, 7.0, 7.5, 8.0])
    q = np.array([0.50, 0.47, 0.49, 0.44, 0.45])
    envelope, where = envelope_from_outside(d, q)
    np.testing.assert_array_equal(envelope, [0.50, 0.49, 0.49, 0.45, 0.45])
    np.testing.assert_array_equal(where, [6.0, 7.0, 7.0, 8.0, 8.0])
    with pytest.raises(ValueError, match="increase"):
        envelope_from_outside(d[::-1], q)
    with pytest.raises(ValueError, match=r"diameters_m = .* m is invalid; valid range: .*increase"):
        envelope_from_outside(d[::-1], q)
    with pytest.raises(ValueError, match=r"boundary_pitches_m = .* is invalid; valid range: one"):
        envelope_from_outside(d, q[:-1])


def test_clearance_curve_is_clearance_along_path_on_a_grid():
    r, v = clearance_curve(0.44, 4.5, 5.0, n=40)
    np.testing.assert_array_equal(r, np.linspace(4.5, 5.0, 40))
    np.testing.assert_array_equal(v, clearance_along_path(0.44, r)[0])
    with pytest.raises(ValueError, match=r"outer_m = 4.0 m is invalid; valid range: outer_m > 4.5"):
        clearance_curve(0.44, 4.5, 4.0)
    with pytest.raises(ValueError, match="n = 1 is invalid"):
        clearance_curve(0.44, 4.5, 5.0, n=1)


def test_closest_pair_is_the_direct_minimum():
    value, i, j = clearance_along_path(0.44, [4.6], margin_m=0.3)
    assert closest_pair(0.44, 4.6) == (float(value[0]), (int(i[0]), int(j[0])))
    # far out on a wide spiral no pair comes within a centimetre
    far, pair = closest_pair(0.55, 8.0, margin_m=0.01)
    assert (far, pair) == (0.01, ())
    with pytest.raises(ValueError, match="margin_m = 0 m is invalid"):
        closest_pair(0.44, 4.6, margin_m=0)


def test_critical_passage_frames(answer):
    passage = critical_passage(answer, frames=5, from_radius_m=4.7)
    r = passage.radii_m
    assert r.size == 5 and r[0] == 4.7 and r[-1] == 4.5 and np.all(np.diff(r) < 0)
    k = passage.critical_frame
    assert r[k] == answer.critical.head_radius_m  # one frame is the critical moment
    value, i, j = clearance_along_path(answer.pitch_m, r, margin_m=0.3)
    np.testing.assert_array_equal(passage.value_m, value)
    np.testing.assert_array_equal(passage.benches, np.stack([i, j], axis=1))
    assert tuple(passage.benches[k]) == (0, 19) and abs(passage.value_m[k]) < 1e-9
    np.testing.assert_allclose(np.hypot(*passage.motion.xy[:, 0].T), r, atol=1e-9)
    np.testing.assert_array_equal(passage.curve_r_m, np.linspace(4.5, 4.7, 200))
    np.testing.assert_array_equal(
        passage.curve_value_m, clearance_along_path(answer.pitch_m, passage.curve_r_m)[0]
    )
    assert critical_passage(answer, frames=3).from_radius_m == pytest.approx(4.5 + 0.7)
    with pytest.raises(ValueError, match="from_radius_m = 4.4 m is invalid"):
        critical_passage(answer, from_radius_m=4.4)
    with pytest.raises(ValueError, match="frames = 1 is invalid"):
        critical_passage(answer, frames=1)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: motion_at_radius(-0.4, 5.0), r"pitch = -0.4 m is invalid; valid range"),
        (lambda: motion_at_radius(0.44, [5.0, -1.0]), r"head_radius_m = -1.0 m is invalid"),
        (
            lambda: motion_at_radius(0.44, [[5.0]]),
            r"head_radius_m.shape = \(1, 1\) is invalid; valid range",
        ),
        (lambda: clearance_along_path(0.44, [np.nan]), r"head_radius_m = nan m is invalid"),
        (lambda: clearance_curves([0.2]), r"turn_radius = 4.5 m is invalid; valid range: 0 <"),
        (lambda: clearance_curves([0.44], n_zoom=1), r"n_zoom = 1 is invalid"),
        (lambda: clearance_curves([0.44], zoom_m=0), r"zoom_m = 0 m is invalid"),
        (lambda: step_proof(0.45, 4.6, 1), r"bench = 1 is invalid; valid range: integer 2 <="),
        (lambda: step_proof(0.45, 4.6, 2.0), r"bench = 2.0 is invalid"),
        (lambda: step_proof(0.45, 4.6, 19, step_m=-1), r"step_m = -1 m is invalid"),
        (lambda: step_proof(0.45, 4.6, 19, step_m=1e4), r"step_m = 10000.0 m is invalid"),
        (lambda: path_clearance(0.2), r"turn_radius = 4.5 m is invalid; valid range: 0 < turn"),
    ],
)
def test_checks_name_the_parameter_value_and_range(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_disc_inside_the_leap_radius_is_refused():
    """Inside about 1.29 m (pitch 0.55 m) the head bench's rear handle would leap: the
    smallest pitch for such a disc is not a question the model can answer."""
    from dragon_lib.pitch import clearance_along_path

    leap_r = dragon_lib.first_leap(0.55).head_radius_m
    message = (
        r"valid range: turn_radius > 1\.2898 m at pitch 0\.55 m: nearer the centre the head bench"
    )
    with pytest.raises(ValueError, match=message):
        dragon_lib.path_clearance(0.55, turn_radius=1.0)
    with pytest.raises(ValueError, match="would leap across a turn") as refused:
        dragon_lib.min_pitch(turn_radius=1.0)
    # the pitch it names is the search's (the bench width), said to be so (the caller
    # gave none)
    assert "at the smallest pitch searched, 0.3 m: nearer the centre" in str(refused.value)
    with pytest.raises(ValueError, match=r"^head_radius = 1\.2 m is invalid"):
        clearance_along_path(0.55, [2.0, 1.2])
    clearance_along_path(0.55, [leap_r + 1e-6])  # just outside: fine
