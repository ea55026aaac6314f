"""dragon_lib.answers: the five answers as data, against each question's own function."""

import contextlib
import json

import pytest

import dragon_lib
from dragon_lib.answers import STEPS, Answers, solve
from dragon_lib.contest import SUMMARY_TIMES_S
from dragon_lib.stopping import collision_stop


@pytest.fixture(scope="module")
def solved_with_steps():
    """One ``solve()`` for the module, with the progress steps it reported."""
    steps = []

    def progress(label, index, total):
        steps.append((index, total, label))
        return contextlib.nullcontext()

    return solve(progress=progress), steps


@pytest.mark.slow
def test_answers_are_full_precision(solved_with_steps):
    data = json.loads(json.dumps(solved_with_steps[0].to_json()))  # what --json prints
    motion = dragon_lib.coil_in(SUMMARY_TIMES_S)
    handles = data["q1"]["handles"]
    assert [h["index"] for h in handles] == [0, 1, 51, 101, 151, 201, 223]
    for h in handles:
        assert h["x_m"] == motion.xy[:, h["index"], 0].tolist()
        assert h["speed_m_s"] == motion.speed[:, h["index"]].tolist()
    stop = collision_stop()
    assert data["stop_time_s"] == stop.t  # full precision
    assert data["q2"]["contact"]["edge_bench"] == 8
    assert data["q2"]["handles"][-1]["speed_m_s"] == float(stop.speed[223])
    proof = data["q2"]["proof"]
    assert proof["proved"] and proof["until_s"] == stop.t - proof["margin_s"] > stop.t - 1e-4
    q3 = dragon_lib.min_pitch()
    assert data["min_pitch_m"] == q3.pitch_m == data["q3"]["min_pitch_m"]  # full precision
    assert data["q3"]["benches"] == [0, 19] and data["q3"]["contact"]["corner"] == "rear-left"
    assert data["q3"]["boundary_only_pitch_m"] < q3.pitch_m
    assert data["q3"]["proved_pitch_m"] == q3.proved_pitch_m == 0.450338
    path = dragon_lib.UTurnPath()
    assert data["u_turn_length_m"] == path.length
    assert data["u_turn_radii_m"] == list(path.radii)
    assert data["max_head_speed_m_s"] == dragon_lib.max_head_speed().speed_m_s
    turn = dragon_lib.u_turn([-100.0, -50.0, 0.0, 50.0, 100.0])
    assert data["q4"]["handles"][3]["x_m"] == turn.xy[:, 101, 0].tolist()


def test_solve_returns_the_results_and_the_settings(solved_with_steps):
    solved, progress_steps = solved_with_steps
    assert isinstance(solved, Answers)
    assert [s[:2] for s in progress_steps] == [(i, 5) for i in range(1, 6)]
    assert (solved.pitch_m, solved.turn_radius_m, solved.ratio) == (0.55, 4.5, 2.0)
    assert solved.stop.t == collision_stop().t and solved.q5.limit_m_s == 2.0
    assert [s[2] for s in progress_steps] == list(STEPS)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"turn_radius": -1}, "turn_radius = -1 m is invalid; valid range: turn_radius > 0"),
        ({"ratio": 0}, "ratio = 0 is invalid; valid range: ratio > 0"),
        ({"speed_limit": float("inf")}, "speed_limit = inf m/s is invalid"),
        ({"start_turn": 3}, "are invalid together"),
    ],
)
def test_bad_settings_are_refused_before_any_computation(kwargs, message):
    def progress(label, index, total):  # pragma: no cover - must not be reached
        raise AssertionError("a computation started")

    with pytest.raises(ValueError, match=message):
        solve(**kwargs, progress=progress)


def test_answer_files_refuse_an_s_curve_the_chain_cannot_follow(tmp_path):
    from dragon_lib.answers import write_answer_files

    with pytest.raises(ValueError, match=r"^\(turn_radius, ratio\) = \(4.5, 2.5\) is invalid"):
        write_answer_files(tmp_path / "out", ratio=2.5)
    assert not (tmp_path / "out").exists()  # nothing written, not even the folder


def test_answer_files_check_every_target_before_writing(tmp_path):
    from dragon_lib.answers import write_answer_files

    (tmp_path / "result4.xlsx").mkdir()
    with pytest.raises(ValueError, match=r"output file = '.*result4.xlsx' cannot be written"):
        write_answer_files(tmp_path, duration_s=3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result4.xlsx"]
