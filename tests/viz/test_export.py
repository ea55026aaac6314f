"""``python -m dragon_lib figures DIR``: the files written, the animations, bad input, progress."""

import re
import subprocess
import sys

import pytest
from PIL import Image

from dragon_lib.cli import main
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.export import (
    ANIMATION_NAMES,
    FIGURE_NAMES,
    NAMES,
    animation_formats,
    write_figures,
)

STEP = re.compile(r"^\[(\d+)/(\d+)\] .+ \.\.\. \d+\.\d s$")


def _run(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "dragon_lib", *argv], capture_output=True, text=True, timeout=300
    )


def _steps(stderr: str) -> list[tuple[int, int]]:
    """The ``[i/n] label ... 1.2 s`` lines of ``stderr`` as (i, n); every other line but
    the closing ``done in ... s`` fails the test."""
    lines = stderr.splitlines()
    assert lines and re.fullmatch(r"done in \d+\.\d s", lines[-1]), stderr
    steps = []
    for line in lines[:-1]:
        match = STEP.match(line)
        assert match, line
        steps.append((int(match[1]), int(match[2])))
    return steps


@pytest.mark.slow
def test_the_command_writes_every_still(tmp_path):
    out = tmp_path / "new" / "figs"  # created, parents too
    proc = _run("figures", str(out), "--no-animations", "--progress")
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.png" for n in FIGURE_NAMES)
    for name in FIGURE_NAMES:
        path = out / f"{name}.png"
        with Image.open(path) as image:
            assert image.format == "PNG"
            width, height = image.size  # 150 dpi figures of 4 to 13 inches a side
            assert 600 <= width <= 2500 and 400 <= height <= 2500, (name, image.size)
            image.load()  # the whole file decodes
            colours = image.convert("RGB").getcolors(maxcolors=1 << 20)
            assert colours is None or len(colours) > 50  # a drawing, not a blank canvas
        assert 20_000 < path.stat().st_size < 3_000_000
    # standard output: one line per file, path and size, then the summary; no progress
    lines = proc.stdout.splitlines()
    wrote = [line for line in lines if line.startswith("wrote ")]
    assert len(wrote) == len(FIGURE_NAMES)
    for line, name in zip(wrote, FIGURE_NAMES, strict=True):
        assert re.fullmatch(rf"wrote {re.escape(str(out / name))}\.png +\d+(\.\d+)? (kB|MB)", line)
    assert lines[-1] == f"9 files, {lines[-1].split(', ')[1]}, in {out}: 9 figures (PNG, 150 dpi)"
    assert "[1/" not in proc.stdout and "done in" not in proc.stdout
    # standard error: exactly one timed line per figure, in order
    assert _steps(proc.stderr) == [(i, 9) for i in range(1, 10)]


@pytest.mark.slow
def test_write_figures_animations_and_svg(tmp_path):
    calls = []

    class Recorder:
        def __init__(self, label, index, total):
            calls.append(("start", label, index, total))

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            calls.append(("end",))

    only = ["q4_construction", "q1_coil_in", "q4_u_turn"]
    paths = write_figures(
        tmp_path, formats=("png", "svg"), only=only, frames=3, dpi=60, progress=Recorder
    )
    video = animation_formats()
    expected = [tmp_path / "q4_construction.png", tmp_path / "q4_construction.svg"] + [
        tmp_path / f"{name}.{fmt}" for name in ("q1_coil_in", "q4_u_turn") for fmt in video
    ]
    assert paths == expected
    assert sorted(tmp_path.iterdir()) == sorted(expected)  # no temporary file left
    with Image.open(tmp_path / "q4_construction.png") as image:
        width, height = image.size  # the plan view's inches at 60 dpi, cropped to its contents
        side = 60 * style.WIDGET_IN
        assert abs(width - side) <= 30 and abs(height - 1.06 * side) <= 30, image.size
    svg = (tmp_path / "q4_construction.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and svg.rstrip().endswith("</svg>")
    for name, duration_ms in (("q1_coil_in", 100), ("q4_u_turn", 150)):
        with Image.open(tmp_path / f"{name}.gif") as gif:
            assert gif.format == "GIF" and gif.n_frames == 3 and gif.is_animated
            assert gif.size[0] > 300 and gif.size == (gif.size[0], gif.size[0])
            assert gif.info["loop"] == 0 and abs(gif.info["duration"] - duration_ms) <= 10
            first = gif.convert("RGB").tobytes()
            gif.seek(2)
            assert gif.convert("RGB").tobytes() != first  # the dragon moves
    labels = [c[1] for c in calls if c[0] == "start"]
    assert [c[0] for c in calls] == ["start", "end"] * 3
    assert [c[2:] for c in calls if c[0] == "start"] == [(1, 3), (2, 3), (3, 3)]
    assert labels[0].startswith("Q4") and labels[1].startswith("Q1 animation")


def test_names_are_unique_and_complete():
    assert len(set(NAMES)) == len(NAMES) == len(FIGURE_NAMES) + len(ANIMATION_NAMES)
    assert {n[:2] for n in FIGURE_NAMES} == {"q1", "q2", "q3", "q4", "q5"}
    assert {"q1_coil_in", "q4_u_turn"} <= set(ANIMATION_NAMES)


@pytest.mark.slow
def test_bad_directory_is_one_line_exit_2_and_writes_nothing(tmp_path):
    (tmp_path / "file.txt").write_text("not a directory")
    for target, reason in (("file.txt/out/deeper", "Not a directory"), ("file.txt", "File exists")):
        proc = _run("figures", str(tmp_path / target), "--progress")  # even with progress
        assert proc.returncode == 2 and proc.stdout == ""
        lines = proc.stderr.splitlines()
        assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
        assert lines[0].startswith("python -m dragon_lib: error: output directory = ")
        assert f"'{tmp_path / target}'" in lines[0] and reason in lines[0]
        assert "valid: a directory that exists or can be created, and is writable" in lines[0]
        assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--frames", "1"], "error: frames = 1 is invalid; valid range: integer frames >= 2"),
        (["--dpi", "0"], "error: dpi = 0 is invalid; valid range: integer dpi >= 1"),
        (["--only", "q1_coil_in", "--no-animations"], "names only animations"),
        (["--only", "q9"], "argument --only: invalid choice: 'q9' (choose from 'q1_dragon_300s'"),
        (["--format", "jpg"], "argument --format: invalid choice: 'jpg'"),
    ],
)
def test_bad_options_are_one_line_and_write_nothing(tmp_path, capsys, argv, message):
    out = tmp_path / "figs"
    try:
        status = main(["figures", str(out), "--progress", *argv])
    except SystemExit as exit:  # argparse's own errors
        status = exit.code
    captured = capsys.readouterr()
    assert status == 2 and captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1 and message in lines[0], captured.err
    assert not out.exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    "flags, tty, shown",
    [([], True, True), ([], False, False), (["-q"], True, False), (["--quiet"], True, False)],
)
def test_progress_by_default_on_a_terminal_and_never_with_quiet(
    tmp_path, capsys, monkeypatch, flags, tty, shown
):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: tty)
    assert main(["figures", str(tmp_path), "--only", "q4_construction", *flags]) == 0
    captured = capsys.readouterr()
    assert captured.out.splitlines()[0].startswith(f"wrote {tmp_path / 'q4_construction.png'} ")
    assert "[1/1]" not in captured.out
    if shown:
        assert _steps(captured.err) == [(1, 1)]
        assert "Q4 the S-curve's construction" in captured.err
    else:
        assert captured.err == ""


def test_mp4_needs_ffmpeg_and_says_so(tmp_path, capsys):
    assert main(["figures", str(tmp_path), "--only", "q4_u_turn", "--frames", "2", "-q"]) == 0
    out = capsys.readouterr().out
    if "mp4" in animation_formats():
        assert (tmp_path / "q4_u_turn.mp4").stat().st_size > 0
        assert "1 animation (GIF, MP4)" in out
    else:
        assert sorted(p.name for p in tmp_path.iterdir()) == ["q4_u_turn.gif"]
        assert "1 animation (GIF)" in out and "MP4 needs ffmpeg" in out


def test_help_lists_the_figures():
    proc = _run("figures", "--help")
    assert proc.returncode == 0 and "usage:" in proc.stdout
    for word in ("--no-animations", "--format", "--only", "--quiet", "--progress", "ffmpeg"):
        assert word in proc.stdout
    assert "q1_dragon_300s" in proc.stdout and "q4_u_turn" in proc.stdout
