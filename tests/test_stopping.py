"""Question 2: when coiling in must stop, checked by brute force and an independent
polygon library just before and just after the reported moment; the stop against the
pitch, and the moments and clearances around a contact."""

import re

import numpy as np
import pytest
from shapely.geometry import Polygon

import dragon_lib
from dragon_lib.collision import bench_outlines, bench_pairs, clearance
from dragon_lib.stopping import (
    check_contact,
    collision_stop,
    contact_offsets,
    motion_near,
    pair_clearance,
    pair_clearance_text,
    prove_first_contact,
    separation_curve,
    stop_summary,
    stops_by_pitch,
)


@pytest.fixture(scope="module")
def stop(contest_stop):
    return contest_stop


def _all_pairs_clearance(t, pitch=0.55, dragon=dragon_lib.CONTEST_DRAGON):
    corners = bench_outlines(dragon_lib.coil_in([t], pitch, dragon=dragon).xy[0], dragon)
    i, j = bench_pairs(dragon.n_benches)
    return clearance(corners[i], corners[j]), corners, i, j


@pytest.mark.slow
def test_contest_stop_time_is_the_first_contact(stop):
    assert stop.collides and stop.t == pytest.approx(412.473838, abs=5e-7)
    before, corners_b, i, j = _all_pairs_clearance(stop.t - 1e-8)
    after, corners_a, _, _ = _all_pairs_clearance(stop.t + 1e-8)
    assert before.min() > 0  # every pair of non-adjacent benches apart 1e-8 s earlier
    assert after.min() < 0  # and a pair overlapping 1e-8 s later
    k = int(np.argmin(after))
    assert (i[k], j[k]) == stop.benches == (0, 8)
    # the independent polygon test agrees on both sides
    assert Polygon(corners_a[0]).intersects(Polygon(corners_a[8]))
    assert not Polygon(corners_b[0]).intersects(Polygon(corners_b[8]))
    # nothing touched earlier either: a scan of the whole way in, by brute force
    for t in np.arange(0.0, stop.t, 7.0):
        assert _all_pairs_clearance(t)[0].min() > 0


def test_stop_time_does_not_depend_on_the_scan_step(stop):
    for step in (0.5, 2.0):  # half and double the default 1 s
        assert collision_stop(scan_step_s=step).t == pytest.approx(stop.t, abs=1e-9)


def test_contact_and_state(stop):
    c = stop.contact
    assert (c.corner_bench, c.corner, c.edge_bench, c.edge) == (0, "front-left", 8, "right side")
    assert abs(stop.clearance_m) < 1e-9
    corners = bench_outlines(stop.xy)
    np.testing.assert_array_equal(stop.contact_point, corners[0, 0])
    state = dragon_lib.coil_in([stop.t])
    np.testing.assert_array_equal(stop.xy, state.xy[0])
    np.testing.assert_array_equal(stop.speed, state.speed[0])
    assert stop.xy.shape == (224, 2) and stop.speed.shape == (224,)
    assert "412.473838 s" in stop.describe() and "body bench 8" in stop.describe()


def test_a_short_dragon_coils_in_until_its_head_bench_would_leap():
    dragon = dragon_lib.Dragon(n_benches=3)
    result = collision_stop(dragon=dragon)
    assert not result.collides and result.benches == () and result.contact is None
    assert result.outcome == "leap" and result.t == dragon_lib.first_leap(dragon=dragon).t
    assert result.t < dragon_lib.centre_time() - 9
    assert "no two benches touch before the model breaks down" in result.describe()


@pytest.mark.parametrize("pitch", [0.45, 0.6])
def test_other_pitches_against_brute_force(pitch):
    result = collision_stop(pitch)
    assert result.collides
    assert _all_pairs_clearance(result.t - 1e-7, pitch)[0].min() > 0
    assert _all_pairs_clearance(result.t + 1e-7, pitch)[0].min() < 0


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"scan_step_s": 0}, "scan_step_s = 0 s is invalid; valid range: scan_step_s > 0"),
        ({"scan_step_s": float("nan")}, "scan_step_s = nan s is invalid"),
        (
            {"t_start": 1e4},
            "t_start = 10000.0 s is invalid; valid range: t_start < 432.918 s (finite), before "
            "the head reaches the spiral's centre or a handle would leap",
        ),
        ({"pitch": -1.0}, "pitch = -1.0 m is invalid"),
        (
            {"t_start": 413.0},
            "t_start = 413.0 s is invalid; valid range: a moment with every bench clear",
        ),
        ({"t_start": "0"}, "t_start = '0' s is invalid; valid range: t_start < 432.918"),
        ({"scan_step_s": True}, "scan_step_s = True s is invalid"),
        ({"pitch": 1e50}, "pitch = 1e+50 m is invalid; valid range: 0 < pitch <= 100"),
        (  # a crawling head: a clear error at once, not a scan of 4e11 moments
            {"head_speed": 1e-9},
            "(head_speed, scan_step_s) = (1e-09, 1.0) is invalid; valid range: at most 200000",
        ),
    ],
)
def test_bad_input(kwargs, message):
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        collision_stop(**kwargs)


def test_a_brief_grazing_contact_is_found():
    """At 0.425 m the head bench grazes the next turn for ~0.4 s near 106.4 s, between
    two 1 s samples. The default scan finds it, as brute force confirms."""
    result = collision_stop(0.425)
    assert result.t == pytest.approx(106.4228546, abs=1e-6)
    assert _all_pairs_clearance(result.t - 1e-7, 0.425)[0].min() > 0
    assert _all_pairs_clearance(result.t + 1e-7, 0.425)[0].min() < 0
    assert _all_pairs_clearance(result.t + 0.6, 0.425)[0].min() > 0  # clear again


@pytest.mark.slow
def test_a_wide_pitch_never_collides_by_brute_force():
    """Pitch 0.7 m: every pair of benches is apart until a handle would leap."""
    result = collision_stop(0.7)
    assert not result.collides and result.outcome == "leap"
    for t in np.linspace(0.0, result.motion.t[0], 60):
        assert _all_pairs_clearance(t, 0.7)[0].min() > 0


@pytest.mark.slow
@pytest.mark.parametrize("pitch", [0.425, 0.475, 0.6125])
def test_default_step_agrees_with_a_fine_scan(pitch):
    """Pitches where a plain 1-2 s scan steps over a brief contact: the default (1 s,
    with shallow valleys looked into) and a 0.1 s scan agree."""
    default = collision_stop(pitch)
    fine = collision_stop(pitch, scan_step_s=0.1)
    assert default.collides and fine.collides
    assert default.t == pytest.approx(fine.t, abs=1e-9)


# --- the stop against the pitch -------------------------------------------------------------


def test_stops_by_pitch_three_kinds():
    pitches = [0.40, 0.55, 0.70]
    stops = stops_by_pitch(pitches, scan_step_s=1.0)
    assert stops[0] is None  # benches overlap at 0 s
    assert stops[1].collides and not stops[2].collides
    assert separation_curve([0.0], 0.40)[0][0] < 0
    assert stops[1].t == pytest.approx(412.473838, abs=1e-6)
    leap = dragon_lib.first_leap(0.70)
    assert stops[2].outcome == "leap" and stops[2].leap == leap and stops[2].t == leap.t
    assert stops[2].t < dragon_lib.centre_time(0.70) - 7  # 7 s before the centre
    assert stops[2].motion.t[0] == np.nextafter(leap.t, -np.inf)  # the state just before
    summary = stop_summary(stops)
    assert summary.kind.tolist() == ["start", "contact", "leap"]
    assert summary.t_s[0] == 0.0 and summary.t_s[1] == stops[1].t and summary.t_s[2] == stops[2].t
    assert np.isnan(summary.head_radius_m[0])
    np.testing.assert_array_equal(
        summary.head_radius_m[1:], [np.hypot(*s.xy[0]) for s in stops[1:]]
    )


@pytest.mark.slow
def test_stops_by_pitch_finds_a_brief_first_contact():
    # at 0.425 m the first contact lasts ~0.4 s, between two samples of a 1 s grid: a plain
    # sign-change scan steps over it; collision_stop looks into the shallow valley
    (fine,) = stops_by_pitch([0.425], scan_step_s=0.25)
    coarse = collision_stop(0.425, scan_step_s=1.0)
    assert fine.t == pytest.approx(106.4229, abs=1e-4)
    assert coarse.t == pytest.approx(fine.t, abs=1e-9)
    t = np.arange(0.0, 200.0, 1.0)
    g = separation_curve(t, 0.425)[0]
    assert t[np.argmax(g <= 0)] > fine.t + 10


def test_stops_by_pitch_bad_step():
    with pytest.raises(ValueError, match=r"^scan_step_s = -1 s is invalid; valid range"):
        stops_by_pitch([0.55], scan_step_s=-1)


# --- around a contact -----------------------------------------------------------------------


def test_pair_clearance_through_the_contact(stop):
    assert pair_clearance(stop.xy, stop) == stop.clearance_m
    near = dragon_lib.coil_in([stop.t - 0.5, stop.t + 0.5])
    corners = bench_outlines(near.xy)
    before, after = (pair_clearance(xy, stop) for xy in near.xy)
    assert before == float(clearance(corners[0, 0], corners[0, 8])) and before > 0
    assert after == float(clearance(corners[1, 0], corners[1, 8])) and after < 0
    text = pair_clearance_text(stop.xy, stop, stop.t)
    assert "touching" in text and "head bench and body bench 8" in text
    assert text.startswith("t = 412.473838 s (t - t* = +0.000 s)")
    later = dragon_lib.coil_in([stop.t + 0.5]).xy[0]
    assert "OVERLAPPING" in pair_clearance_text(later, stop, stop.t + 0.5)
    earlier = dragon_lib.coil_in([stop.t - 0.5]).xy[0]
    assert f"= {before:+.6f} m (apart)" in pair_clearance_text(earlier, stop, stop.t - 0.5)


def test_contact_offsets_hold_zero():
    offsets = contact_offsets(2.0, 0.5, 0.5)
    np.testing.assert_array_equal(offsets, [-2.0, -1.5, -1.0, -0.5, 0.0, 0.5])
    fine = contact_offsets(20.0, 1.0, 0.1)
    assert fine.size == 211 and fine[200] == 0.0 and np.count_nonzero(fine == 0.0) == 1
    assert fine[0] == pytest.approx(-20.0) and fine[-1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match=r"^step_s = 0 s is invalid; valid range: step_s > 0"):
        contact_offsets(1.0, 1.0, 0)
    with pytest.raises(
        ValueError, match=r"^before_s = -1 s is invalid; valid range: before_s >= 0"
    ):
        contact_offsets(-1, 1.0, 0.1)


def test_motion_near_is_the_coil_in_of_the_stop(stop):
    t = [stop.t - 3.0, stop.t]
    m = motion_near(stop, t)
    np.testing.assert_array_equal(m.xy, dragon_lib.coil_in(t).xy)
    np.testing.assert_array_equal(m.xy[1], stop.xy)
    narrow = collision_stop(dragon=dragon_lib.Dragon(n_benches=40))
    assert motion_near(narrow, [1.0]).dragon == narrow.motion.dragon


def test_check_contact():
    stop = collision_stop(dragon=dragon_lib.Dragon(n_benches=3))
    assert not stop.collides
    with pytest.raises(ValueError, match=r"^stop\.collides = False is invalid; valid range"):
        check_contact(stop)
    with pytest.raises(ValueError, match="collides"):
        pair_clearance(stop.xy, stop)


def test_a_leap_is_its_own_outcome():
    """At 0.70 m no benches touch before the head bench's rear handle would leap: the
    answer says so, neither "collision" nor "no collision"."""
    stop = collision_stop(0.70)
    assert stop.outcome == "leap" and not stop.collides and stop.benches == ()
    text = stop.describe()
    assert text.startswith("no two benches touch before the model breaks down: at 556.0762")
    assert "the head bench's rear handle (handle 1) would leap across a turn" in text
    assert "no collision" not in text and "reaches the spiral's centre" not in text
    # a dragon whose boards are much narrower than a turn reaches the centre: never leaps?
    short = dragon_lib.Dragon(
        n_benches=3, head_length_m=0.6, body_length_m=0.6, width_m=0.05, hole_offset_m=0.05
    )
    free = collision_stop(3.0, dragon=short, start_turn=2.0)
    assert dragon_lib.first_leap(3.0, dragon=short, start_turn=2.0) is None
    assert free.outcome == "centre" and free.leap is None
    assert free.describe().startswith("no collision: the head reaches the spiral's centre")


# --- the proof that the contact is the first -------------------------------------------------


@pytest.mark.parametrize(
    "pitch",
    [0.425, 0.45, 0.55, 0.6125, pytest.param(0.41, marks=pytest.mark.slow)]
    + [pytest.param(p, marks=pytest.mark.slow) for p in np.arange(0.4375, 0.63, 0.025)],
)
def test_the_contact_is_proved_to_be_the_first(pitch):
    """The whole-path check between samples (a proof: tests/test_proof.py) finds no contact
    before the stop, within a few microseconds; 0.425 m is the brief grazing contact."""
    from dragon_lib.stopping import prove_first_contact

    stop = collision_stop(pitch)
    proof = prove_first_contact(stop)
    assert proof.proved and proof.lower_bound_m > 0
    assert proof.margin_s <= 1e-4 and proof.until_s == stop.t - proof.margin_s


def test_a_stop_after_the_true_first_contact_is_caught():
    """A doctored stop 5 s late: the proof finds the benches overlapping before it."""
    from dataclasses import replace

    from dragon_lib.stopping import prove_first_contact

    stop = collision_stop()
    late = replace(stop, t=stop.t + 5.0, motion=dragon_lib.coil_in([stop.t + 5.0]))
    with pytest.raises(RuntimeError, match=r"benches overlap before the contact at 417\.47"):
        prove_first_contact(late)


def test_only_a_contact_can_be_proved():
    from dragon_lib.stopping import prove_first_contact

    with pytest.raises(
        ValueError,
        match=r"stop = 'leap' is invalid; valid range: a stop whose outcome is \"contact\"",
    ):
        prove_first_contact(collision_stop(0.7))


@pytest.mark.slow
def test_the_proof_corrects_a_contact_too_brief_for_the_samples():
    """A micrometre wider than the width at which the first contact changes pair, the head
    bench dips into body bench 11 for a few milliseconds: the samples and the valley
    safeguard step over it, the proof meets it and the stop is corrected."""
    wider = dragon_lib.Dragon(width_m=0.300975)
    sampled = collision_stop(dragon=wider, prove=False)
    proved = collision_stop(dragon=wider)
    assert sampled.benches == (0, 8) and sampled.proof is None
    assert proved.benches == (0, 11) and proved.t < sampled.t - 2.5
    assert proved.proof.proved and prove_first_contact(proved).proved
    with pytest.raises(RuntimeError, match="benches overlap before the contact"):
        prove_first_contact(sampled)


# --- the search: pairs led by bench 0 or 1 ------------------------------------------------


@pytest.mark.parametrize(("i", "m", "t"), [(5, 9, 300.0), (40, 11, 150.0), (120, 2, 400.0)])
def test_a_pair_behind_is_the_pair_led_by_bench_1_earlier(i, m, t):
    """The search's premise (stopping._lead_separation): with equal spacings behind the
    head, bench pair (i, i + m) at t has the shape of pair (1, 1 + m) at the moment t'
    when handle 1 was where handle i is at t. t' found by brentq on handle 1's angle."""
    from scipy.optimize import brentq

    from dragon_lib.collision import bench_boxes, box_separation, select_boxes

    theta_i = dragon_lib.coil_in([t]).theta[0, i]
    short = dragon_lib.CONTEST_DRAGON.prefix(2)
    earlier = brentq(
        lambda s: dragon_lib.coil_in([s], dragon=short).theta[0, 1] - theta_i,
        0.0,
        t,
        xtol=1e-13,
    )
    assert 0 < earlier < t - 1.6 * (i - 1)  # handle 1 is i - 1 spacings of arc ahead
    now, then = (dragon_lib.coil_in([s]).xy[0] for s in (t, earlier))
    assert np.allclose(now[i : i + m + 2], then[1 : m + 3], rtol=0, atol=1e-9)
    a, b = bench_boxes(now), bench_boxes(then)
    pair_now = box_separation(select_boxes(a, i), select_boxes(a, i + m))
    pair_then = box_separation(select_boxes(b, 1), select_boxes(b, 1 + m))
    assert abs(pair_now - pair_then) <= 1e-9


@pytest.mark.slow
@pytest.mark.parametrize("pitch", [0.41, 0.425, 0.5, 0.55, 0.6125, 0.63])
def test_the_lead_search_finds_what_scanning_every_pair_finds(pitch):
    from dragon_lib import stopping

    args = (pitch, dragon_lib.CONTEST_DRAGON, 1.0, 16.0)
    grid = np.arange(0.0, collision_stop(pitch, prove=False).t + 3.0, 1.0)  # past the contact
    lead = stopping._search(grid, args, lead=True)
    every = stopping._search(grid, args, lead=False)
    assert lead is not None and every is not None
    assert (lead.t, lead.benches) == (every.t, every.benches)
    assert lead.benches[0] in (0, 1)


def test_where_the_lead_search_finds_nothing_every_pair_is_scanned(monkeypatch):
    from dragon_lib import stopping

    expected = collision_stop()
    blind = lambda times, args: (None, np.full(len(times), stopping._MARGIN_M))  # noqa: E731
    monkeypatch.setattr(stopping, "_lead_separation", blind)
    again = collision_stop()
    assert (again.t, again.benches) == (expected.t, expected.benches) and again.proof.proved


def test_the_shared_answer_cannot_be_written_into(contest_stop):
    """The session's Q2 answer (``tests/conftest.py``) is read by many modules: its arrays
    are read-only, so a test writing into it fails here instead of changing it for
    the tests after it."""
    with pytest.raises(ValueError, match="read-only"):
        contest_stop.motion.xy[0, 0, 0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        contest_stop.motion.speed[...] = 0.0
