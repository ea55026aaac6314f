"""The command line: it parses, calls dragon_lib.answers and prints; one line for bad input."""

import json
import re
import subprocess
import sys

import pytest

from dragon_lib.answers import answers
from dragon_lib.cli import main
from dragon_lib.stopping import collision_stop


@pytest.mark.slow
def test_answers_json_is_the_answers_module_printed(capsys):
    assert main(["answers", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads(json.dumps(answers()))  # the same floats, to the last bit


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


@pytest.mark.slow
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
        (["answers", "--pitch", "0"], "pitch = 0.0 m is invalid; valid range: 0 < pitch <= 100"),
        (["answers", "--pitch", "-0.55"], "pitch = -0.55 m is invalid"),
        (["answers", "--pitch", "nan"], "pitch = nan m is invalid"),
        (["answers", "--head-speed", "-1"], "head_speed = -1.0 m/s is invalid"),
        (
            ["export", "{tmp}/out", "--duration", "500"],
            "duration = 500.0 s is invalid; valid range: 0 <= duration < 432.918 s (then the "
            "head bench's rear handle (handle 1) would leap across a turn",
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
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    (tmp_path / "file.txt").write_text("not a directory")
    argv = [a.format(tmp=tmp_path) for a in argv]
    status, out, err = _in_process(argv, capsys)
    assert status == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]  # nothing written


def _in_process(argv, capsys):
    """``main(argv)``'s exit status (argparse's own exits included), stdout and stderr."""
    try:
        status = main(argv)
    except SystemExit as exit:  # argparse: a bad option or --help
        status = exit.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv, message",
    [
        (["answers", "--pitch", "-0.55"], "pitch = -0.55 m is invalid"),
        (["answers", "--pitch", "abc"], "argument --pitch: invalid float value: 'abc'"),
    ],
)
def test_bad_input_from_the_shell_is_one_line_and_exit_2(argv, message):
    """The same as a user sees it, in a process of its own (the cases above call ``main``):
    the model's ValueError and argparse's own error each end in one line, no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "dragon_lib", *argv], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in proc.stderr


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


def test_help_explains_every_command(capsys):
    proc = subprocess.run(
        [sys.executable, "-m", "dragon_lib", "--help"], capture_output=True, text=True
    )
    assert proc.returncode == 0 and "usage: python -m dragon_lib" in proc.stdout
    for command in ("answers", "export", "figures", "sensitivity"):
        assert command in proc.stdout  # the top-level help lists it
        status, out, _ = _in_process([command, "--help"], capsys)
        assert status == 0 and "usage:" in out
    _, out, _ = _in_process(["export", "--help"], capsys)
    assert "--digits" in out and "--duration" in out and "result1.xlsx" in out


def test_sensitivity_prints_the_module_s_results(capsys):
    from dragon_lib.sensitivity import sensitivity

    assert main(["sensitivity", "--question", "4", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == [a.to_json() for a in sensitivity([4])]
    assert main(["sensitivity", "--question", "5"]) == 0
    out = capsys.readouterr().out
    (q5,) = sensitivity([5])
    assert out.startswith(f"Q5  largest head speed = {q5.value:.6f} m/s")
    assert f"near miss: {q5.near_misses[0].label} at" in out
    assert f"decimals a dance could trust: {q5.trusted_decimals()} of 6" in out
