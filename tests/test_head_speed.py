"""Question 5: the largest head speed against a denser scan and the motion it allows, and
the quantities the chapter explains it with (speed ratios, bench factors, the benches
straddling the junctions) against independent computations and finite differences."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dragon_lib import Dragon
from dragon_lib.head_speed import (
    JUNCTION_NAMES,
    JUNCTIONS,
    arc_2_diameter_m,
    at_head_speed,
    bench_angles_deg,
    bench_factors,
    factor_products,
    fastest_handles,
    fastest_moment,
    head_arc_m,
    junction_arcs_m,
    junction_factors,
    largest_ratio,
    max_head_speed,
    ratio_motion,
    speed_ratios,
    straddling_benches,
    u_turn_window,
)
from dragon_lib.paths import UTurnPath
from dragon_lib.uturn import tail_exit_arc_m, u_turn

PATH = UTurnPath()


@pytest.fixture(scope="module")
def answer(contest_head_speed):
    return contest_head_speed


@pytest.fixture(scope="module")
def peak(answer):
    return u_turn([answer.t_s], head_speed=answer.speed_m_s)


@pytest.mark.slow
def test_peak_head_speed_against_a_ten_times_denser_scan():
    result = max_head_speed()
    dense = max_head_speed(scan_step_m=0.01)
    assert result.peak_ratio == pytest.approx(dense.peak_ratio, rel=1e-12)
    assert result.peak_ratio >= dense.scan[1].max()  # no sample of the dense scan is higher
    assert result.speed_m_s == pytest.approx(2.0 / result.peak_ratio, rel=1e-15)
    # at that head speed the fastest handle moves at exactly the limit
    m = u_turn([result.t_s], head_speed=result.speed_m_s)
    assert m.speed.max() == pytest.approx(2.0, rel=1e-9)
    assert result.handles[0] == result.handle and len(result.handles) >= 1
    assert result.window_m[1] >= tail_exit_arc_m(UTurnPath())


@pytest.mark.slow
@pytest.mark.parametrize(("pitch", "ratio", "radius"), [(1.7, 2.0, 4.5), (2.0, 2.0, 5.0)])
def test_the_prefix_scan_is_the_full_scan(pitch, ratio, radius):
    """The scan that solves each chain only as far as its first coil-in handle gives the
    full scan's peak ratio at every sample (and the same samples): so no faster handle
    hides behind it. And behind that handle, in the full chains, every handle is slower
    than the one ahead (the lemma of followers_slower_on_coil_in, here sampled)."""
    from dragon_lib.head_speed import _peak_scan, followers_slower_on_coil_in
    from dragon_lib.uturn import _BLOCK, _scan_blocks

    path = UTurnPath(pitch, radius, ratio)
    assert followers_slower_on_coil_in(path)
    s, best, _ = _peak_scan(path, Dragon(), -20.0, 0.1)
    full = list(_scan_blocks(path, Dragon(), -20.0, 0.1, _BLOCK))
    full_s = np.concatenate([b[0] for b in full])
    ratios = np.abs(np.concatenate([b[3] for b in full]))
    q = np.concatenate([b[1] for b in full])
    np.testing.assert_allclose(s, full_s, rtol=0, atol=1e-12)
    np.testing.assert_allclose(best, ratios.max(axis=1), rtol=1e-12, atol=0)
    inward = q <= 0
    behind = inward[:, 1:] & inward[:, :-1]  # benches with both handles on the coil-in spiral
    assert behind.sum() > 10_000
    assert np.all(ratios[:, 1:][behind] < ratios[:, :-1][behind])


def test_followers_are_not_assumed_slower_where_a_bench_turns_a_quarter_turn():
    """A coil-in spiral so tight at the disc that the head bench turns the path by more
    than a quarter turn: the lemma does not apply, and the full scan is used."""
    from dragon_lib.head_speed import followers_slower_on_coil_in

    assert not followers_slower_on_coil_in(UTurnPath(1.7, 1.0, 2.0))
    assert followers_slower_on_coil_in(UTurnPath(1.7, 1.0, 2.0), Dragon(head_length_m=1.0))
    # benches of 2 m spacing turn it by 1.91 rad there: more than the proof's quarter
    # turn, less than half a turn (a condition loosened to pi would pass them)
    assert not followers_slower_on_coil_in(
        UTurnPath(1.7, 1.0, 2.0), Dragon(head_length_m=2.55, body_length_m=2.55)
    )


def test_start_of_the_scan_in_the_one_message_form():
    with pytest.raises(ValueError, match=r"^start_arc_m = 50.0 m is invalid; valid range: "):
        max_head_speed(start_arc_m=50.0)
    with pytest.raises(ValueError, match=r"^start_arc_m = nan m is invalid"):
        max_head_speed(start_arc_m=float("nan"))


# --- quantities along the body --------------------------------------------------------------


def test_junctions_are_where_the_pieces_meet():
    joins = junction_arcs_m(PATH)
    np.testing.assert_allclose(joins, [0.0, PATH.arc_lengths[0], PATH.length], atol=1e-12)
    pts = PATH.position(PATH.q_at(joins))
    np.testing.assert_allclose(pts[0], PATH.points["A"], atol=1e-12)
    np.testing.assert_allclose(pts[1], PATH.points["T"], atol=1e-9)
    np.testing.assert_allclose(pts[2], PATH.points["B"], atol=1e-9)
    assert JUNCTIONS == ("A", "T", "B") and [n[0] for n in JUNCTION_NAMES.values()] == list("ATB")


@given(s=st.floats(-60.0, 120.0), v=st.floats(0.3, 3.0))
def test_factors_are_cosine_ratios_and_multiply_to_the_speeds(s, v):
    m = u_turn([s / v], head_speed=v, dragon=Dragon(n_benches=40))
    f = bench_factors(m)[0]
    front, rear = bench_angles_deg(m)
    # independently: the tangents by finite differences of the path, the benches by xy
    q = m.theta[0]
    h = 1e-7
    tangent = PATH.position(q + h) - PATH.position(q - h)
    tangent /= np.linalg.norm(tangent, axis=-1, keepdims=True)
    e = m.xy[0, :-1] - m.xy[0, 1:]
    e /= np.linalg.norm(e, axis=-1, keepdims=True)
    expected = np.sum(tangent[:-1] * e, -1) / np.sum(tangent[1:] * e, -1)
    np.testing.assert_allclose(f, expected, rtol=1e-6)
    np.testing.assert_allclose(f, np.cos(np.radians(front[0])) / np.cos(np.radians(rear[0])))
    np.testing.assert_allclose(v * np.cumprod(f), m.speed[0, 1:], rtol=1e-12)
    assert np.all((front >= 0) & (front < 90) & (rear >= 0) & (rear < 90))
    # the running product and the ratios: each handle's speed over the head's
    np.testing.assert_allclose(factor_products(m)[0], m.speed[0] / v, rtol=1e-12)
    np.testing.assert_allclose(speed_ratios(m)[0], m.speed[0] / v, rtol=1e-15)
    assert head_arc_m(m)[0] == pytest.approx(s, abs=1e-9)


def test_factor_is_one_with_both_handles_on_one_arc():
    m = u_turn(np.arange(0.0, 60.0, 0.37))
    s = PATH.arc_length(m.theta)
    lo, mid, hi = junction_arcs_m(PATH)
    one_arc = ((s[:, :-1] < mid) & (s[:, 1:] > lo)) | ((s[:, :-1] < hi) & (s[:, 1:] > mid))
    assert one_arc.sum() > 300
    np.testing.assert_allclose(bench_factors(m)[one_arc], 1.0, atol=1e-12)


def test_straddling_benches_against_the_arc_lengths():
    m = u_turn([-50.0, 5.0, 14.48, 100.0])
    across = straddling_benches(m)
    assert across.shape == (4, 3)
    np.testing.assert_array_equal(across[0], [-1, -1, -1])  # all on the coil-in spiral
    np.testing.assert_array_equal(across[1, 1:], [-1, -1])  # the head on arc 1
    s = PATH.arc_length(m.theta)
    for i, row in enumerate(across):
        for j, k in zip(junction_arcs_m(PATH), row, strict=True):
            if k >= 0:
                assert s[i, k] > j >= s[i, k + 1]
            else:
                assert not np.any((s[i, :-1] > j) & (s[i, 1:] <= j))


def test_junction_factors_are_the_straddling_benches_factors():
    m = u_turn(np.arange(12.0, 17.0, 0.05))
    f, across, jf = bench_factors(m), straddling_benches(m), junction_factors(m)
    assert jf.shape == (m.t.size, 3)
    np.testing.assert_array_equal(np.isnan(jf), across < 0)
    for j in range(3):
        on = np.flatnonzero(across[:, j] >= 0)
        assert on.size > 0
        np.testing.assert_array_equal(jf[on, j], f[on, across[on, j]])


def test_the_peak_as_the_chapter_explains_it(answer, peak):
    assert answer.speed_m_s == pytest.approx(1.246266358, abs=1e-9)
    across = straddling_benches(peak)[0]
    np.testing.assert_array_equal(across, [7, 2, 0])  # A: body 7, T: body 2, B: head bench
    f = bench_factors(peak)[0]
    assert f[0] * f[2] == pytest.approx(answer.peak_ratio, rel=1e-12)
    np.testing.assert_allclose(f[[1, 3, 4, 5, 6]], 1.0, atol=1e-12)
    assert f[0] > 1.5 and 1.0 < f[2] < 1.05 and f[7] < 1.0
    front, rear = bench_angles_deg(peak)
    assert rear[0, 0] > front[0, 0] + 15  # the rear handle meets the path far more steeply
    # the speeds by finite differences of positions: handles 3..7 at the limit
    h = 1e-5
    ahead = u_turn([answer.t_s + h], head_speed=answer.speed_m_s).xy[0]
    behind = u_turn([answer.t_s - h], head_speed=answer.speed_m_s).xy[0]
    fd = np.linalg.norm(ahead - behind, axis=-1) / (2 * h)
    np.testing.assert_allclose(fd, peak.speed[0], atol=1e-6)
    np.testing.assert_allclose(fd[3:8], 2.0, atol=1e-6)
    assert peak.speed.max() == pytest.approx(2.0, abs=1e-9)
    # the fastest handles are the peak's ties
    assert tuple(fastest_handles(peak, 0)) == answer.handles == (3, 4, 5, 6, 7)


# --- rescaling the head's speed -------------------------------------------------------------


@given(v=st.floats(0.3, 3.0))
def test_another_head_speed_rescales_exactly(v):
    m = u_turn(np.arange(-20.0, 40.0, 2.5))  # head at 1 m/s
    fast = at_head_speed(m, v)
    direct = u_turn(m.t / v, head_speed=v)  # the same places, recomputed at v
    np.testing.assert_allclose(fast.t, direct.t, rtol=1e-15)
    np.testing.assert_allclose(fast.xy, direct.xy, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.speed, direct.speed, rtol=1e-12)
    np.testing.assert_allclose(fast.ds_dt, direct.ds_dt, rtol=1e-12)
    np.testing.assert_allclose(speed_ratios(fast), speed_ratios(m), rtol=1e-14)


def test_ratio_motion_is_the_motion_in_units_of_the_head_speed():
    m = u_turn(np.array([-50.0, 12.1, 14.5]) / 1.5, head_speed=1.5)
    r = ratio_motion(m)
    np.testing.assert_array_equal(r.speed, m.speed / m.speed[:, :1])
    np.testing.assert_array_equal(r.ds_dt, m.ds_dt / m.ds_dt[:, :1])
    np.testing.assert_array_equal(r.xy, m.xy)
    np.testing.assert_array_equal(r.t, m.t)
    np.testing.assert_allclose(r.speed, u_turn(m.t * 1.5).speed, rtol=1e-12)


def test_fastest_moment_and_handles():
    m = u_turn(np.arange(10.0, 16.0, 0.5))
    k = fastest_moment(m)
    assert m.speed[k].max() == m.speed.max()
    top = fastest_handles(m, k)
    assert np.argmax(m.speed[k]) in top
    np.testing.assert_allclose(m.speed[k, top], m.speed[k].max(), rtol=1e-9)
    with pytest.raises(ValueError, match="index = 12 is invalid"):
        fastest_handles(m, 12)


# --- the scan's check, the radii, the explorer's motion -------------------------------------


def test_largest_ratio_is_the_largest_speed_at_one_metre_per_second(answer):
    s = answer.head_arc_m + np.array([-0.5, 0.0, 0.5])
    np.testing.assert_array_equal(largest_ratio(s), u_turn(s).speed.max(axis=1))
    assert largest_ratio(s)[1] == pytest.approx(answer.peak_ratio, rel=1e-12)
    # another path: the same as u_turn on it
    other = largest_ratio([5.0], ratio=1.5)
    np.testing.assert_array_equal(other, u_turn([5.0], ratio=1.5).speed.max(axis=1))


def test_arc_2_diameter():
    d = arc_2_diameter_m([1.0, 2.0, 3.0])
    assert d[1] == pytest.approx(2 * PATH.radii[1], rel=1e-15)
    for k, dk in zip([1.0, 2.0, 3.0], d, strict=True):
        r1, r2 = UTurnPath(ratio=k).radii
        assert r1 == pytest.approx(k * r2, rel=1e-12) and dk == pytest.approx(2 * r2)
    assert np.all(np.diff(d) < 0)  # a larger ratio: a tighter arc 2
    with pytest.raises(ValueError, match="ratio"):
        arc_2_diameter_m([0.0])


def test_u_turn_window_runs_until_the_tail_has_left():
    v = 1.25
    m = u_turn_window(v, step_m=1.0)
    s = head_arc_m(m)
    np.testing.assert_allclose(s, np.arange(-100.0, s[-1] + 0.5, 1.0), atol=1e-9)
    exit_m = tail_exit_arc_m(PATH)
    assert s[-1] >= exit_m and s[-2] < exit_m + 1.0
    np.testing.assert_allclose(m.speed[:, 0], v, rtol=1e-15)
    np.testing.assert_allclose(m.t, s / v, atol=1e-9)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda m: at_head_speed(m, 0.0), "head_speed = 0.0 m/s is invalid; valid range: "),
        (lambda m: at_head_speed(m, float("inf")), "head_speed = inf m/s is invalid"),
        (lambda m: u_turn_window(-1.0), "head_speed = -1.0 m/s is invalid"),
        (lambda m: u_turn_window(step_m=0), "step_m = 0 m is invalid"),
        (lambda m: u_turn_window(start_arc_m=float("nan")), "start_arc_m = nan m is invalid"),
    ],
)
def test_bad_input(call, message):
    m = u_turn([0.0, 1.0])
    with pytest.raises(ValueError, match=f"^{message}"):
        call(m)
