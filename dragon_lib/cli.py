"""The command line: ``python -m dragon_lib {answers,export,figures} ...``.

``answers`` prints the answers for a person (``--json``: one JSON object, full float
precision); ``export DIR`` writes the contest's answer workbooks; ``figures DIR`` writes
the book's key figures and animations (``dragon_lib.figures``). Bad input gets one
line on standard error naming the parameter, its value and the valid range, and exit
status 2; no traceback and no partial file.

Progress: each long step (a question, a workbook, a figure) gets one line on standard
error as it starts and ends, with its time: ``[2/5] Q2 when coiling in must stop ...
0.6 s``. By default only when standard error is a terminal (as ``git`` does), so that a
script or a test that captures it still sees exactly one line for bad input;
``--progress`` shows it anyway (e.g. in a CI log), ``-q``/``--quiet`` never. Standard
output is the same either way.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .coiling import Motion, centre_time, coil_in
from .contest import (
    HEAD_SPEED_M_S,
    KEY_HANDLES,
    MAX_HANDLE_SPEED_M_S,
    PITCH_M,
    RATIO,
    START_TURN,
    TURN_RADIUS_M,
    U_TURN_PITCH_M,
    check_digits,
    check_output_dir,
    key_handle_names,
    position_table,
    speed_table,
    unwritable_file,
    write_motion_workbook,
    write_state_workbook,
)
from .head_speed import HeadSpeed, max_head_speed
from .pitch import MinPitch, boundary_pitch, min_pitch
from .stopping import CollisionStop, collision_stop
from .uturn import u_turn
from .validation import check_positive

__all__ = ["main", "answers"]

SUMMARY_TIMES_S = (0.0, 60.0, 120.0, 180.0, 240.0, 300.0)
U_TURN_TIMES_S = (-100.0, -50.0, 0.0, 50.0, 100.0)


class _Progress:
    """Step lines on a stream: ``[i/n] label ... 1.2 s``, or nothing when disabled.

    Called as ``progress(label, index, total)`` it returns a context manager that starts
    the line (flushed, so it shows while the step runs) and ends it with the step's time,
    or with ``failed`` if the step raises (the exception propagates).
    """

    def __init__(self, enabled: bool, stream=None) -> None:
        self.enabled = enabled
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter()

    @contextlib.contextmanager
    def __call__(self, label: str, index: int, total: int) -> Iterator[None]:
        if not self.enabled:
            yield
            return
        self._write(f"[{index}/{total}] {label} ... ")
        start = time.perf_counter()
        try:
            yield
        except BaseException:
            self._write("failed\n")
            raise
        self._write(f"{time.perf_counter() - start:.1f} s\n")

    def done(self) -> None:
        """A last line with the time since the start."""
        if self.enabled:
            self._write(f"done in {time.perf_counter() - self.start:.1f} s\n")

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()


def _progress(args: argparse.Namespace) -> _Progress:
    """Progress on standard error: ``--progress``, ``--quiet`` or whether it is a terminal."""
    enabled = args.progress
    if enabled is None:
        enabled = sys.stderr is not None and sys.stderr.isatty()
    return _Progress(enabled)


_NO_PROGRESS = _Progress(False)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, not usage + message
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m dragon_lib",
        description=(
            "The bench dragon (2024 CUMCM Problem A): a chain of benches coiling in along "
            "an Archimedean spiral. Prints the answers, writes the contest's answer files "
            "and the book's figures."
        ),
        epilog="Examples: 'python -m dragon_lib answers', "
        "'python -m dragon_lib answers --json', 'python -m dragon_lib export out/', "
        "'python -m dragon_lib figures slides/'.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def progress_options(p: argparse.ArgumentParser) -> None:
        group = p.add_mutually_exclusive_group()
        group.add_argument(
            "--progress",
            action="store_true",
            default=None,
            help="show a line per step on standard error with its time (default: only "
            "when standard error is a terminal)",
        )
        group.add_argument(
            "-q",
            "--quiet",
            dest="progress",
            action="store_false",
            help="no progress lines (standard output is unchanged)",
        )

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--pitch", type=float, default=0.55, metavar="M", help="spiral pitch, m (default 0.55)"
        )
        p.add_argument(
            "--head-speed",
            type=float,
            default=1.0,
            metavar="M_S",
            help="speed of the head's front handle, m/s (default 1)",
        )
        p.add_argument(
            "--start-turn",
            type=float,
            default=16,
            metavar="N",
            help="the head starts on this turn of the spiral, on the +x axis (default 16)",
        )

    def u_turn_options(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--u-turn-pitch",
            type=float,
            default=1.7,
            metavar="M",
            help="pitch of the spirals of the U-turn, Q4 and Q5, m (default 1.7)",
        )
        p.add_argument(
            "--ratio",
            type=float,
            default=2.0,
            metavar="K",
            help="radius of the S-curve's first arc over its second's (default 2)",
        )

    p_answers = sub.add_parser(
        "answers",
        help="print the answers",
        description="Print the answers: Q1, positions and speeds of the head, body benches "
        "1, 51, 101, 151, 201 and the tail's rear handle at 0, 60, ..., 300 s; Q2, the "
        "moment coiling in must stop, the benches that touch, and the same handles then; "
        "Q3, the smallest pitch with which the head reaches the U-turn disc (--pitch and "
        "--head-speed do not enter it); Q4, the S-curve's radii and length and the same "
        "handles at -100, -50, 0, 50, 100 s of the U-turn; Q5, the largest head speed.",
    )
    common(p_answers)
    p_answers.add_argument(
        "--turn-radius",
        type=float,
        default=4.5,
        metavar="M",
        help="radius of the U-turn disc for Q3, Q4 and Q5, m (default 4.5: the 9 m disc)",
    )
    u_turn_options(p_answers)
    p_answers.add_argument(
        "--speed-limit",
        type=float,
        default=2.0,
        metavar="M_S",
        help="Q5: no handle may move faster than this, m/s (default 2)",
    )
    p_answers.add_argument(
        "--json", action="store_true", help="print one JSON object at full float precision"
    )
    progress_options(p_answers)

    p_export = sub.add_parser(
        "export",
        help="write the contest's answer files into a directory",
        description="Write DIR/result1.xlsx (every handle, every second from 0 s to "
        "--duration), DIR/result2.xlsx (every handle at the moment coiling in must "
        "stop) and DIR/result4.xlsx (every handle, every second from -100 s to 100 s of "
        "the U-turn) in the layout of the contest's templates.",
    )
    p_export.add_argument("directory", metavar="DIR", help="output directory (created if missing)")
    common(p_export)
    u_turn_options(p_export)
    p_export.add_argument(
        "--digits", type=int, default=6, metavar="N", help="decimals written (default 6)"
    )
    p_export.add_argument(
        "--duration",
        type=float,
        default=300.0,
        metavar="S",
        help="last second of result1.xlsx (default 300)",
    )
    progress_options(p_export)

    from .viz.export import ANIMATION_NAMES, FIGURE_NAMES, NAMES, STILL_FORMATS

    p_figures = sub.add_parser(
        "figures",
        help="write the book's key figures and animations into a directory",
        description="Write the book's key figures (PNG, 150 dpi, or SVG) and animations "
        "(GIF; MP4 too when matplotlib finds ffmpeg) into DIR, for slides, with the "
        "contest's parameters: "
        f"{', '.join(FIGURE_NAMES)}; animations {', '.join(ANIMATION_NAMES)}. "
        "About half a minute for all of them; existing files of those names are replaced.",
    )
    p_figures.add_argument("directory", metavar="DIR", help="output directory (created if missing)")
    p_figures.add_argument(
        "--format",
        dest="formats",
        action="append",
        choices=STILL_FORMATS,
        help="format of the stills; repeat for both (default png)",
    )
    p_figures.add_argument(
        "--dpi",
        type=int,
        default=150,
        metavar="N",
        help="resolution of the PNG stills (default 150)",
    )
    p_figures.add_argument(
        "--no-animations",
        dest="animations",
        action="store_false",
        help="write the stills only (the animations take most of the time)",
    )
    p_figures.add_argument(
        "--frames",
        type=int,
        default=None,
        metavar="N",
        help="at most N frames per animation (default: the chapters', 20 to 61)",
    )
    p_figures.add_argument(
        "--only",
        action="append",
        choices=NAMES,
        metavar="NAME",
        help="write only this figure or animation; repeat for more (names: see above)",
    )
    progress_options(p_figures)
    return parser


def _check_q1_window(pitch: float, head_speed: float, start_turn: float) -> None:
    """Question 1 needs the head on the spiral for 300 s: say which settings prevent it."""
    t_end = centre_time(pitch, head_speed, start_turn)
    if t_end < SUMMARY_TIMES_S[-1]:
        raise ValueError(
            f"pitch = {pitch!r} m, head_speed = {head_speed!r} m/s, start_turn = "
            f"{start_turn!r} are invalid together: the head reaches the spiral's centre at "
            f"{t_end:.6g} s, before the {SUMMARY_TIMES_S[-1]:g} s of question 1; valid: "
            f"settings with which it reaches the centre after {SUMMARY_TIMES_S[-1]:g} s "
            "(a larger start_turn or pitch, or a smaller head_speed)"
        )


_STEPS = (
    "Q1 coil-in at 0, 60, ..., 300 s",
    "Q2 when coiling in must stop",
    "Q3 the smallest pitch",
    "Q4 the U-turn at -100, -50, ..., 100 s",
    "Q5 the largest head speed",
)


class _Solved(NamedTuple):
    """The five questions' results, for ``answers`` (JSON) and the printed tables."""

    q1: Motion
    stop: CollisionStop
    q3: MinPitch
    boundary_pitch_m: float
    turn: Motion
    q5: HeadSpeed


def _solve(
    pitch: float,
    head_speed: float,
    start_turn: float,
    turn_radius: float,
    u_turn_pitch: float,
    ratio: float,
    speed_limit: float,
    progress,
) -> _Solved:
    """Compute the five answers, one progress step each (see ``_Progress``)."""
    _check_q1_window(pitch, head_speed, start_turn)
    with progress(_STEPS[0], 1, 5):
        q1 = coil_in(SUMMARY_TIMES_S, pitch, head_speed=head_speed, start_turn=start_turn)
    with progress(_STEPS[1], 2, 5):
        stop = collision_stop(pitch, head_speed=head_speed, start_turn=start_turn)
    with progress(_STEPS[2], 3, 5):
        q3 = min_pitch(turn_radius, start_turn=start_turn)
        boundary = boundary_pitch(turn_radius)
    with progress(_STEPS[3], 4, 5):
        turn = u_turn(U_TURN_TIMES_S, u_turn_pitch, ratio=ratio, turn_radius=turn_radius)
    with progress(_STEPS[4], 5, 5):
        q5 = max_head_speed(speed_limit, u_turn_pitch, ratio=ratio, turn_radius=turn_radius)
    return _Solved(q1, stop, q3, boundary, turn, q5)


def answers(
    pitch: float = PITCH_M,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    turn_radius: float = TURN_RADIUS_M,
    u_turn_pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    speed_limit: float = MAX_HANDLE_SPEED_M_S,
    *,
    progress=_NO_PROGRESS,
) -> dict:
    """All answers computed so far, as a JSON-ready dict of plain floats (full precision).

    ``progress(label, index, total)``, if given, returns a context manager around each of
    the five questions' computations (see ``_Progress``; the default shows nothing).
    """
    q1, stop, q3, boundary, turn, q5 = _solve(
        pitch, head_speed, start_turn, turn_radius, u_turn_pitch, ratio, speed_limit, progress
    )
    names = key_handle_names(q1.dragon, "en")
    labels = key_handle_names(q1.dragon, "zh")
    handles = [
        {
            "index": i,
            "name": name,
            "label": label,
            "x_m": q1.xy[:, i, 0].tolist(),
            "y_m": q1.xy[:, i, 1].tolist(),
            "speed_m_s": q1.speed[:, i].tolist(),
        }
        for i, name, label in zip(KEY_HANDLES, names, labels, strict=True)
    ]
    return {
        "q1": {
            "pitch_m": float(pitch),
            "head_speed_m_s": float(head_speed),
            "start_turn": float(start_turn),
            "times_s": list(SUMMARY_TIMES_S),
            "handles": handles,
        },
        "stop_time_s": stop.t if stop.collides else None,
        "q2": _state_json(stop),
        **_min_pitch_json(q3, boundary),
        **_u_turn_json(turn, q5, u_turn_pitch, ratio, turn_radius),
    }


def _u_turn_json(motion, q5, pitch: float, ratio: float, turn_radius: float) -> dict:
    """Questions 4 and 5: the S-curve, the summary handles, the largest head speed."""
    path = motion.path
    names = key_handle_names(motion.dragon, "en")
    return {
        "u_turn_length_m": path.length,
        "u_turn_radii_m": list(path.radii),
        "max_head_speed_m_s": q5.speed_m_s,
        "q4": {
            "pitch_m": float(pitch),
            "ratio": float(ratio),
            "turn_radius_m": float(turn_radius),
            "arc_lengths_m": list(path.arc_lengths),
            "turn_angle_rad": path.turn_angle,
            "times_s": list(U_TURN_TIMES_S),
            "handles": [
                {
                    "index": i,
                    "name": name,
                    "x_m": motion.xy[:, i, 0].tolist(),
                    "y_m": motion.xy[:, i, 1].tolist(),
                    "speed_m_s": motion.speed[:, i].tolist(),
                }
                for i, name in zip(KEY_HANDLES, names, strict=True)
            ],
        },
        "q5": {
            "speed_limit_m_s": q5.limit_m_s,
            "max_head_speed_m_s": q5.speed_m_s,
            "peak_ratio": q5.peak_ratio,
            "handles": list(q5.handles),
            "head_arc_m": q5.head_arc_m,
            "t_s": q5.t_s,
        },
    }


def _min_pitch_json(q3: MinPitch, boundary_pitch_m: float) -> dict:
    """Question 3: ``min_pitch_m`` and the critical contact, full precision."""
    c = q3.critical
    return {
        "min_pitch_m": q3.pitch_m,
        "q3": {
            "turn_radius_m": q3.turn_radius_m,
            "min_pitch_m": q3.pitch_m,
            "head_radius_m": c.head_radius_m,
            "benches": list(c.benches),
            "contact": {**c.contact._asdict(), "point_m": c.contact_point.tolist()},
            "boundary_only_pitch_m": boundary_pitch_m,
        },
    }


def _state_json(stop) -> dict:
    """The dragon when coiling in must stop: key handles, contact, full precision."""
    names = key_handle_names(stop.motion.dragon, "en")
    out = {
        "collides": stop.collides,
        "t_s": stop.t,
        "handles": [
            {
                "index": i,
                "name": name,
                "x_m": float(stop.xy[i, 0]),
                "y_m": float(stop.xy[i, 1]),
                "speed_m_s": float(stop.speed[i]),
            }
            for i, name in zip(KEY_HANDLES, names, strict=True)
        ],
    }
    if stop.collides:
        out["contact"] = {**stop.contact._asdict(), "point_m": stop.contact_point.tolist()}
    return out


def _print_answers(args: argparse.Namespace) -> None:
    # checked before anything is printed
    check_positive("turn_radius", args.turn_radius, "m")
    check_positive("u_turn_pitch", args.u_turn_pitch, "m")
    check_positive("ratio", args.ratio, "")
    check_positive("speed_limit", args.speed_limit, "m/s")
    progress = _progress(args)
    if args.json:
        result = answers(
            args.pitch,
            args.head_speed,
            args.start_turn,
            args.turn_radius,
            args.u_turn_pitch,
            args.ratio,
            args.speed_limit,
            progress=progress,
        )
        progress.done()
        print(json.dumps(result, ensure_ascii=False))
        return
    # Everything first, so that the summary can lead.
    q1, stop, q3, boundary, turn, q5 = _solve(
        args.pitch,
        args.head_speed,
        args.start_turn,
        args.turn_radius,
        args.u_turn_pitch,
        args.ratio,
        args.speed_limit,
        progress,
    )
    progress.done()
    r1, r2 = turn.path.radii
    print("The bench dragon (2024 CUMCM Problem A): the five answers\n")
    q2_value = f"{stop.t:.6f} s" if stop.collides else "never (the head reaches the centre)"
    rows = [
        ("Q1", "every handle, 0 to 300 s", "tables below (result1.xlsx: export)"),
        ("Q2", "coiling in must stop at", q2_value),
        ("Q3", f"smallest pitch, {2 * args.turn_radius:g} m U-turn disc", f"{q3.pitch_m:.9f} m"),
        ("Q4", "S-curve: arc radii", f"{r1:.6f} m, {r2:.6f} m"),
        ("", "S-curve: length", f"{turn.path.length:.6f} m (any radius ratio)"),
        (
            "Q5",
            f"largest head speed, handles <= {args.speed_limit:g} m/s",
            f"{q5.speed_m_s:.9f} m/s",
        ),
    ]
    width = max(len(r[1]) for r in rows)
    for q, what, value in rows:
        print(f"  {q:<3} {what:<{width}}  {value}")
    print(
        f"\nQ1  coiling in: pitch {args.pitch:g} m, head {args.head_speed:g} m/s, "
        f"start on turn {args.start_turn:g}\n"
    )
    print(position_table(q1))
    print()
    print(speed_table(q1))
    print(f"\nQ2  when coiling in must stop: {stop.describe()}\n")
    print(position_table(stop.motion))
    print()
    print(speed_table(stop.motion))
    print(f"\nQ3  {q3.describe()}")
    print(
        f"    (checking only the moment the head reaches the disc would give "
        f"{boundary:.9f} m, which is too small)"
    )
    print(
        f"\nQ4  the U-turn (pitch {args.u_turn_pitch:g} m): S-curve of arcs {r1:.6f} m and "
        f"{r2:.6f} m, length {turn.path.length:.6f} m (the same for every radius ratio)\n"
    )
    print(position_table(turn))
    print()
    print(speed_table(turn))
    print(f"\nQ5  {q5.describe()}")


def _check_output_dir_early(directory: str) -> None:
    """Fail now, creating nothing, if ``check_output_dir(directory)`` would fail later.

    The directory is created only once there is something to write; this finds the
    usual failures (a path under a file, an unwritable parent) before the long steps,
    with ``check_output_dir``'s own message: in each case its ``mkdir`` fails at once.
    """
    path = Path(directory)
    existing = path
    try:
        while not existing.exists() and existing.parent != existing:
            existing = existing.parent
        usable = existing.is_dir() and os.access(existing, os.W_OK | os.X_OK)
    except OSError:  # e.g. a parent that cannot be searched: mkdir fails too
        usable = False
    if existing == path or not usable:
        check_output_dir(path)  # creates nothing: the path exists, or mkdir fails


def _export(args: argparse.Namespace) -> None:
    digits = check_digits(args.digits)
    check_positive("u_turn_pitch", args.u_turn_pitch, "m")
    check_positive("ratio", args.ratio, "")
    t_end = centre_time(args.pitch, args.head_speed, args.start_turn)
    if not (math.isfinite(args.duration) and 0 <= args.duration <= t_end):
        raise ValueError(
            f"duration = {args.duration!r} s is invalid; valid range: 0 <= duration <= "
            f"{t_end:.6g} s (the head reaches the spiral's centre at {t_end:.6g} s)"
        )
    _check_output_dir_early(args.directory)
    progress = _progress(args)
    times = np.arange(0.0, math.floor(args.duration) + 1.0)
    with progress(f"result1: every handle, 0 to {times[-1]:g} s", 1, 6):
        motion = coil_in(times, args.pitch, head_speed=args.head_speed, start_turn=args.start_turn)
    with progress("result2: when coiling in must stop", 2, 6):
        stop = collision_stop(args.pitch, head_speed=args.head_speed, start_turn=args.start_turn)
    with progress("result4: every handle, -100 to 100 s of the U-turn", 3, 6):
        turn = u_turn(np.arange(-100.0, 101.0), args.u_turn_pitch, ratio=args.ratio)
    directory = check_output_dir(args.directory)  # only once there is something to write
    writers = {
        "result1.xlsx": lambda path: write_motion_workbook(motion, path, digits),
        "result2.xlsx": lambda path: write_state_workbook(
            stop.xy, stop.speed, stop.motion.dragon, path, digits
        ),
        "result4.xlsx": lambda path: write_motion_workbook(turn, path, digits),
    }
    for index, (name, write) in enumerate(writers.items(), 4):
        with progress(f"writing {name}", index, 6):
            try:
                path = write(directory / name)
            except OSError as error:
                raise unwritable_file(directory / name, error) from None
        print(f"wrote {path}", flush=True)  # after the step's line has ended
    progress.done()
    print(f"(result2.xlsx holds the moment coiling in must stop, {stop.t:.6f} s)")


def _size(n_bytes: int) -> str:
    """A file size for people: ``812 B``, ``438.8 kB``, ``2.75 MB`` (powers of 1000)."""
    if n_bytes < 1000:
        return f"{n_bytes} B"
    if n_bytes < 1_000_000:
        return f"{n_bytes / 1e3:.1f} kB"
    return f"{n_bytes / 1e6:.2f} MB"


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _figures(args: argparse.Namespace) -> None:
    from .viz.export import animation_formats, write_figures

    formats = list(dict.fromkeys(args.formats or ["png"]))  # once each, in order
    if "matplotlib.pyplot" not in sys.modules:  # no window, no GUI toolkit needed
        import matplotlib

        matplotlib.use("Agg")
    progress = _progress(args)
    paths = write_figures(
        args.directory,
        formats=formats,
        animations=args.animations,
        only=args.only,
        frames=args.frames,
        dpi=args.dpi,
        progress=progress,
    )
    progress.done()
    sizes = {path: path.stat().st_size for path in paths}
    width = max(len(str(path)) for path in paths)
    for path, size in sizes.items():
        print(f"wrote {str(path):<{width}}  {_size(size):>9}")
    figures = {p.stem for p in paths if p.suffix[1:] in formats}
    animations = {p.stem for p in paths} - figures
    video = animation_formats()
    kinds = []
    if figures:
        dpi = f", {args.dpi} dpi" if "png" in formats else ""
        kinds.append(_count(len(figures), "figure") + f" ({', '.join(formats).upper()}{dpi})")
    if animations:
        kinds.append(_count(len(animations), "animation") + f" ({', '.join(video).upper()})")
    print(
        f"{_count(len(paths), 'file')}, {_size(sum(sizes.values()))}, in "
        f"{Path(args.directory)}: {' and '.join(kinds)}"
    )
    if animations and "mp4" not in video:
        print(
            "animations: GIF only; MP4 needs ffmpeg, which matplotlib does not find "
            "(install ffmpeg and run again for MP4 too)"
        )


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        {"answers": _print_answers, "export": _export, "figures": _figures}[args.command](args)
    except ValueError as error:
        print(f"python -m dragon_lib: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader stopped early (``| head``): not an error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    return 0
