"""Answer workbooks against the contest's templates; summary tables; the command line."""

import json
import re
import subprocess
import sys

import numpy as np
import openpyxl
import pytest

import dragon_lib
from dragon_lib.cli import SUMMARY_TIMES_S, main
from dragon_lib.contest import position_table, speed_table, write_motion_workbook
from dragon_lib.stopping import collision_stop
from dragon_lib.tables import rounded


def _layout(path):
    book = openpyxl.load_workbook(path, read_only=True)
    layout = {}
    for sheet in book.worksheets:
        rows = list(sheet.iter_rows(values_only=True))
        layout[sheet.title] = ([c for c in rows[0]], [r[0] for r in rows[1:]])
    return layout


@pytest.fixture(scope="module")
def result1(tmp_path_factory):
    out = tmp_path_factory.mktemp("export")
    assert main(["export", str(out)]) == 0
    return out / "result1.xlsx"


def test_result1_has_the_templates_layout(result1, contest_dir):
    ours, template = _layout(result1), _layout(contest_dir / "result1-template.xlsx")
    assert list(ours) == list(template) == ["位置", "速度"]
    for sheet in template:
        assert ours[sheet][0] == template[sheet][0]  # header row: None, '0 s', ..., '300 s'
        assert ours[sheet][1] == template[sheet][1]  # row labels
    assert len(template["位置"][1]) == 448 and len(template["速度"][1]) == 224


def test_result1_values_are_the_rounded_motion(result1):
    motion = dragon_lib.coil_in(np.arange(301.0))
    book = openpyxl.load_workbook(result1, read_only=True)
    pos = np.array([r[1:] for r in book["位置"].iter_rows(min_row=2, values_only=True)], float)
    speed = np.array([r[1:] for r in book["速度"].iter_rows(min_row=2, values_only=True)], float)
    expected_pos = rounded(motion.xy, 6).transpose(1, 2, 0).reshape(448, 301)
    np.testing.assert_array_equal(pos, expected_pos)
    np.testing.assert_array_equal(speed, rounded(motion.speed, 6).T)
    assert pos[1, 0] == 0.0 and not np.signbit(pos[1, 0])  # head y at 0 s: not -0.0
    assert not np.any(np.signbit(pos) & (pos == 0))
    cell = openpyxl.load_workbook(result1)["位置"]["B2"]
    assert cell.number_format == "0.000000" and cell.value == 8.8


def test_result2_has_the_templates_layout_and_the_stop_state(result1, contest_dir):
    result2 = result1.parent / "result2.xlsx"
    ours, template = _layout(result2), _layout(contest_dir / "result2-template.xlsx")
    assert list(ours) == list(template) == ["Sheet1"]
    assert ours["Sheet1"] == template["Sheet1"]  # header and the 224 row labels
    stop = collision_stop()
    rows = openpyxl.load_workbook(result2, read_only=True)["Sheet1"].iter_rows(
        min_row=2, values_only=True
    )
    values = np.array([r[1:] for r in rows], float)
    np.testing.assert_array_equal(values, rounded(np.column_stack([stop.xy, stop.speed]), 6))


def test_result4_has_the_templates_layout_and_the_u_turn(result1, contest_dir):
    result4 = result1.parent / "result4.xlsx"
    ours, template = _layout(result4), _layout(contest_dir / "result4-template.xlsx")
    assert list(ours) == list(template) == ["位置", "速度"]
    for sheet in template:
        assert ours[sheet] == template[sheet]  # header '-100 s' ... '100 s' and row labels
    assert template["位置"][0][1] == "-100 s" and template["位置"][0][-1] == "100 s"
    motion = dragon_lib.u_turn(np.arange(-100.0, 101.0))
    book = openpyxl.load_workbook(result4, read_only=True)
    pos = np.array([r[1:] for r in book["位置"].iter_rows(min_row=2, values_only=True)], float)
    speed = np.array([r[1:] for r in book["速度"].iter_rows(min_row=2, values_only=True)], float)
    np.testing.assert_array_equal(pos, rounded(motion.xy, 6).transpose(1, 2, 0).reshape(448, 201))
    np.testing.assert_array_equal(speed, rounded(motion.speed, 6).T)


def test_digits_option(tmp_path):
    assert main(["export", str(tmp_path), "--digits", "9", "--duration", "3"]) == 0
    sheet = openpyxl.load_workbook(tmp_path / "result1.xlsx")["速度"]
    expected = rounded(dragon_lib.coil_in(np.arange(4.0)).speed, 9).T
    got = np.array([[c.value for c in row[1:]] for row in sheet.iter_rows(min_row=2)], float)
    np.testing.assert_array_equal(got, expected)
    assert sheet["B3"].number_format == "0.000000000"


def test_failed_save_leaves_no_file(tmp_path, monkeypatch):
    motion = dragon_lib.coil_in([0.0, 1.0])

    def broken_save(self, filename):
        with open(filename, "wb") as f:
            f.write(b"half a file")
        raise OSError("disk full")

    monkeypatch.setattr(openpyxl.Workbook, "save", broken_save)
    with pytest.raises(OSError, match="disk full"):
        write_motion_workbook(motion, tmp_path / "result1.xlsx")
    assert list(tmp_path.iterdir()) == []


def test_rounding_never_gives_negative_zero():
    values = rounded(np.array([-3.4e-14, -4e-7, 4e-7, -0.0, -1.2345675]), 6)
    assert not np.any(np.signbit(values[:4]))
    assert values[4] == -1.234568 or values[4] == -1.234567  # round-half-even of a binary float


def test_summary_tables_hold_the_motion():
    motion = dragon_lib.coil_in(SUMMARY_TIMES_S)
    pos, spd = position_table(motion), speed_table(motion)
    assert pos.columns == ("0 s", "60 s", "120 s", "180 s", "240 s", "300 s")
    assert pos.rows[:2] == ("head x (m)", "head y (m)") and pos.rows[-1] == "tail (rear) y (m)"
    np.testing.assert_array_equal(pos.values[2], motion.xy[:, 1, 0])  # body 1 x
    np.testing.assert_array_equal(spd.values[-1], motion.speed[:, 223])
    zh = speed_table(motion, language="zh")
    assert zh.rows[0] == "龙头 (m/s)" and zh.rows[-1] == "龙尾（后） (m/s)"
    assert "-0.000000" not in str(pos)
    assert "<table" in pos._repr_html_()


def test_answers_json_is_full_precision(capsys):
    assert main(["answers", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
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
    q3 = dragon_lib.min_pitch()
    assert data["min_pitch_m"] == q3.pitch_m == data["q3"]["min_pitch_m"]  # full precision
    assert data["q3"]["benches"] == [0, 19] and data["q3"]["contact"]["corner"] == "rear-left"
    assert data["q3"]["boundary_only_pitch_m"] < q3.pitch_m
    path = dragon_lib.UTurnPath()
    assert data["u_turn_length_m"] == path.length
    assert data["u_turn_radii_m"] == list(path.radii)
    assert data["max_head_speed_m_s"] == dragon_lib.max_head_speed().speed_m_s
    turn = dragon_lib.u_turn([-100.0, -50.0, 0.0, 50.0, 100.0])
    assert data["q4"]["handles"][3]["x_m"] == turn.xy[:, 101, 0].tolist()


def _progress_steps(stderr):
    """The ``[i/n] label ... 1.2 s`` lines of ``stderr`` as (i, n, label), then ``done in``."""
    lines = stderr.splitlines()
    assert re.fullmatch(r"done in \d+\.\d s", lines[-1]), stderr
    steps = [re.fullmatch(r"\[(\d+)/(\d+)\] (.+) \.\.\. \d+\.\d s", line) for line in lines[:-1]]
    assert all(steps), stderr
    return [(int(m[1]), int(m[2]), m[3]) for m in steps]


@pytest.mark.slow
def test_answers_json_with_progress(capsys):
    assert main(["answers", "--json", "--progress"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)  # standard output is the JSON object alone
    assert data["stop_time_s"] == collision_stop().t
    steps = _progress_steps(captured.err)
    assert [s[:2] for s in steps] == [(i, 5) for i in range(1, 6)]
    assert [s[2][:2] for s in steps] == ["Q1", "Q2", "Q3", "Q4", "Q5"]


@pytest.mark.slow
def test_export_with_progress(tmp_path, capsys):
    assert main(["export", str(tmp_path), "--duration", "3", "--progress"]) == 0
    captured = capsys.readouterr()
    assert captured.out.splitlines() == [
        *(f"wrote {tmp_path / name}" for name in ("result1.xlsx", "result2.xlsx", "result4.xlsx")),
        f"(result2.xlsx holds the moment coiling in must stop, {collision_stop().t:.6f} s)",
    ]
    steps = _progress_steps(captured.err)
    assert [s[:2] for s in steps] == [(i, 6) for i in range(1, 7)]
    assert steps[0][2] == "result1: every handle, 0 to 3 s"
    assert steps[3][2] == "writing result1.xlsx" and steps[5][2] == "writing result4.xlsx"


@pytest.mark.parametrize("flags", [[], ["--progress"]])
def test_a_late_error_ends_the_progress(capsys, flags):
    # turn_radius = 20 m passes the checks up front; question 3 then finds it invalid
    assert main(["answers", "--turn-radius", "20", *flags]) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert captured.out == "" and lines[-1].startswith("python -m dragon_lib: error: ")
    if flags:  # the steps so far, the failed one, then the error
        assert re.fullmatch(r"\[1/5\] Q1 .+ \.\.\. \d+\.\d s", lines[0])
        assert lines[2] == "[3/5] Q3 the smallest pitch ... failed" and len(lines) == 4
    else:  # by default (standard error not a terminal): the one line
        assert len(lines) == 1


def test_answers_text(capsys):
    # with --progress: the text on standard output is the same, the steps go to stderr
    assert main(["answers", "--progress"]) == 0
    captured = capsys.readouterr()
    out = captured.out
    assert [s[2][:2] for s in _progress_steps(captured.err)] == ["Q1", "Q2", "Q3", "Q4", "Q5"]
    assert "[1/5]" not in out and "done in" not in out
    assert "Q1" in out and "body 201 x (m)" in out and "0.999311" in out
    assert "Q2" in out and "412.473838 s" in out and "0.972938" in out
    assert "Q3" in out and "0.450337393 m" in out and "body bench 19" in out
    assert "Q4" in out and "13.621245 m" in out and "-2.711856" in out and "-100 s" in out
    assert "Q5" in out and "1.246266358 m/s" in out
    summary = out.split("\n\nQ1")[0]  # the five answers lead, with units
    for value in ("412.473838 s", "0.450337393 m", "3.005418 m, 1.502709 m", "13.621245 m"):
        assert value in summary
    assert "1.246266358 m/s" in summary


@pytest.mark.parametrize(
    "argv, message",
    [
        (["answers", "--pitch", "0"], "pitch = 0.0 m is invalid; valid range: pitch > 0"),
        (["answers", "--pitch", "-0.55"], "pitch = -0.55 m is invalid"),
        (["answers", "--pitch", "nan"], "pitch = nan m is invalid"),
        (["answers", "--head-speed", "-1"], "head_speed = -1.0 m/s is invalid"),
        (
            ["export", "{tmp}/out", "--duration", "500"],
            "duration = 500.0 s is invalid; valid range: 0 <= duration <= 442.59 s",
        ),
        (["export", "{tmp}/out", "--duration", "nan"], "duration = nan s is invalid"),
        (["export", "{tmp}/out", "--digits", "16"], "digits = 16 is invalid"),
        (["export", "{tmp}/file.txt/out"], "output directory = "),
        (["answers", "--pitch", "abc"], "argument --pitch: invalid float value: 'abc'"),
        (
            ["answers", "--start-turn", "3000"],
            "start_turn = 3000.0 turns is invalid; valid range: 0 < start_turn <= 1000",
        ),
        (
            ["answers", "--start-turn", "3"],
            "are invalid together: the head reaches the spiral's centre at 15.7316 s",
        ),
        (["export", "{tmp}/file.txt"], "output directory = "),
        (["answers", "--turn-radius", "-1"], "turn_radius = -1.0 m is invalid"),
        (["answers", "--turn-radius", "nan"], "turn_radius = nan m is invalid"),
        (["answers", "--ratio", "0"], "ratio = 0.0 is invalid"),
        (["answers", "--u-turn-pitch", "-1"], "u_turn_pitch = -1.0 m is invalid"),
        (["answers", "--speed-limit", "0"], "speed_limit = 0.0 m/s is invalid"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, argv, message):
    (tmp_path / "file.txt").write_text("not a directory")
    argv = [a.format(tmp=tmp_path) for a in argv]
    proc = subprocess.run(
        [sys.executable, "-m", "dragon_lib", *argv], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]  # nothing written


def test_output_file_that_is_a_directory(tmp_path):
    (tmp_path / "result1.xlsx").mkdir()
    proc = subprocess.run(
        [sys.executable, "-m", "dragon_lib", "export", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "output file = " in proc.stderr and "Is a directory" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result1.xlsx"]


def test_help_explains_every_command():
    for argv in (["--help"], ["answers", "--help"], ["export", "--help"]):
        proc = subprocess.run(
            [sys.executable, "-m", "dragon_lib", *argv], capture_output=True, text=True
        )
        assert proc.returncode == 0 and "usage:" in proc.stdout
    proc = subprocess.run(
        [sys.executable, "-m", "dragon_lib", "export", "--help"], capture_output=True, text=True
    )
    assert (
        "--digits" in proc.stdout and "--duration" in proc.stdout and "result1.xlsx" in proc.stdout
    )
