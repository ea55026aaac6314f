"""dragon_lib.sensitivity: each derivative against finite differences of the question's own
solver, each jump against the solver on both sides of it."""

import json

import numpy as np
import pytest

import dragon_lib
from dragon_lib import sensitivity as sens
from dragon_lib.sensitivity import AnswerSensitivity, Effect, NearMiss, Settings, sensitivity


@pytest.fixture(scope="module")
def found(contest_sensitivity):
    return contest_sensitivity


def _effect(a, name):
    (e,) = [e for e in a.effects if e.parameter == name]
    return e


@pytest.mark.slow
def test_q2_derivatives_match_the_solver(found, contest_stop):
    a = found[2]
    assert a.value == contest_stop.t
    # the head's speed: the contact is at a fixed place, so t* v is constant
    assert _effect(a, "head_speed_m_s").derivative == pytest.approx(-a.value, rel=1e-7)
    h = 1e-5
    for name in ("width_m", "hole_offset_m"):
        up = dragon_lib.Dragon(**{name: getattr(dragon_lib.CONTEST_DRAGON, name) + h})
        down = dragon_lib.Dragon(**{name: getattr(dragon_lib.CONTEST_DRAGON, name) - h})
        fd = (dragon_lib.collision_stop(dragon=up).t - dragon_lib.collision_stop(dragon=down).t) / (
            2 * h
        )
        assert _effect(a, name).derivative == pytest.approx(fd, rel=1e-4)


@pytest.mark.slow
def test_q2_width_jump_is_where_the_solver_changes_pair(found):
    a = found[2]
    ((x, miss),) = _effect(a, "width_m").jumps
    assert miss.what == (0, 11) and miss.margin == pytest.approx(8.65e-4, abs=1e-6)
    before = dragon_lib.collision_stop(dragon=dragon_lib.Dragon(width_m=x - 1e-6))
    after = dragon_lib.collision_stop(dragon=dragon_lib.Dragon(width_m=x + 1e-6))
    assert before.benches == (0, 8) and after.benches == (0, 11)
    assert after.t == pytest.approx(miss.where, abs=0.05)  # the stop jumps to the near miss
    assert a.near_misses[0] is miss and a.trusted_decimals() == 0


@pytest.mark.slow
def test_q3_derivative_and_the_flat_disc_match_the_solver(found):
    a = found[3]
    h = 1e-5
    up = dragon_lib.min_pitch(dragon=dragon_lib.Dragon(width_m=0.3 + h)).pitch_m
    down = dragon_lib.min_pitch(dragon=dragon_lib.Dragon(width_m=0.3 - h)).pitch_m
    assert _effect(a, "width_m").derivative == pytest.approx((up - down) / (2 * h), rel=1e-4)
    below, above = _effect(a, "turn_radius_m").jumps
    assert below[0] < 4.5 < above[0]
    for r in (below[0] + 1e-3, above[0] - 1e-3):  # flat in between
        assert dragon_lib.min_pitch(r).pitch_m == pytest.approx(a.value, abs=1e-11)
    assert dragon_lib.min_pitch(below[0] - 1e-2).pitch_m > a.value + 1e-5
    assert dragon_lib.min_pitch(above[0] + 1e-2).pitch_m < a.value - 1e-5


@pytest.mark.slow
@pytest.mark.parametrize("name", ["hole_offset_m", "pitch_m"])
def test_q2_other_jumps_are_where_the_solver_changes_pair(found, name):
    """Just short of the jump the head bench still meets body bench 8; just past it, the
    near miss comes first."""
    ((x, miss),) = _effect(found[2], name).jumps
    settings = Settings()
    below = settings.with_(name, x - 2e-6 * np.sign(x - settings.get(name, 2)), 2)
    beyond = settings.with_(name, x + 2e-6 * np.sign(x - settings.get(name, 2)), 2)
    assert dragon_lib.collision_stop(below.pitch_m, dragon=below.dragon).benches == (0, 8)
    assert dragon_lib.collision_stop(beyond.pitch_m, dragon=beyond.dragon).benches == miss.what


@pytest.mark.slow
def test_q3_has_no_jump_within_ten_tolerances_of_the_width(found):
    """The solver on a grid of widths, +-1 cm: the critical pair stays (0, 19), and the
    answer follows the derivative to second order."""
    a = found[3]
    d = _effect(a, "width_m").derivative
    for w in np.linspace(0.29, 0.31, 11):
        answer = dragon_lib.min_pitch(dragon=dragon_lib.Dragon(width_m=w))
        assert answer.critical.benches == (0, 19)
        assert answer.pitch_m == pytest.approx(a.value + d * (w - 0.3), abs=2e-4)


@pytest.mark.slow
def test_q4_and_q5_derivatives_match_the_solvers(found, contest_head_speed):
    q4, q5 = found[4], found[5]
    assert _effect(q4, "ratio").derivative == 0.0  # the length does not depend on the ratio
    h = 1e-6
    length = [dragon_lib.UTurnPath(turn_radius_m=4.5 + s).length for s in (h, -h)]
    assert _effect(q4, "turn_radius_m").derivative == pytest.approx(
        (length[0] - length[1]) / (2 * h), rel=1e-6
    )
    h = 1e-5
    v = [dragon_lib.max_head_speed(ratio=2.0 + s).speed_m_s for s in (h, -h)]
    assert _effect(q5, "ratio").derivative == pytest.approx((v[0] - v[1]) / (2 * h), rel=1e-3)
    assert q5.value == contest_head_speed.speed_m_s


@pytest.mark.slow
def test_q1_derivative_is_the_largest_change_of_a_table_entry(found):
    e = _effect(found[1], "head_speed_m_s")
    h = 1e-4
    xy = [
        dragon_lib.coil_in(dragon_lib.contest.SUMMARY_TIMES_S, head_speed=1 + s).xy for s in (h, -h)
    ]
    fd = np.linalg.norm((xy[0] - xy[1]) / (2 * h), axis=-1)[:, [0, 1, 51, 101, 151, 201, 223]].max()
    assert e.derivative == pytest.approx(fd, rel=1e-5)


def test_trusted_decimals_and_spread_follow_the_tolerances():
    miss = NearMiss((0, 5), 1.0, 1e-3)
    a = AnswerSensitivity(
        9, "x", 1.0, "m", 6, (Effect("width_m", 0.3, 2.0, ((0.3005, miss),)),), (miss,)
    )
    assert a.spread() == pytest.approx(2.0 * sens.TOLERANCES["width_m"])
    assert a.jumps_within() == [("width_m", 0.3005, miss)] and a.trusted_decimals() == 0
    assert (
        a.trusted_decimals({**sens.TOLERANCES, "width_m": 1e-4}) == 3
    )  # spread 2e-4: 2 x it is 4e-4
    b = AnswerSensitivity(9, "x", 1.0, "m", 6, (Effect("ratio", 2.0, 0.0),), ())
    assert b.spread() == 0 and b.trusted_decimals() == 6


@pytest.mark.slow
def test_json(found):
    data = json.loads(json.dumps(found[2].to_json()))
    assert data["value"] == found[2].value and data["effects"][0]["parameter"] == "width_m"
    assert data["effects"][0]["jumps"][0]["near_miss"]["what"] == [0, 11]


def test_errors():
    with pytest.raises(
        ValueError, match=r"questions = 6 is invalid; valid range: integers from 1 to 5"
    ):
        sensitivity([6])
    with pytest.raises(ValueError, match=r"settings = 'leap' is invalid"):
        sensitivity([2], Settings(pitch_m=0.7))


def test_a_near_miss_names_its_benches_or_handle():
    assert NearMiss((0, 11), 409.8, 8.7e-4).label == "benches 0, 11"
    assert NearMiss((206,), 347.8, 0.49).label == "handle 206"
