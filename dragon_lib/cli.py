"""The command line: ``python -m dragon_lib {answers,export,figures} ...``.

``answers`` prints the answers for a person (``--json``: one JSON object, full float
precision); ``export DIR`` writes the contest's answer workbooks; ``figures DIR`` writes
the book's key figures and animations (``dragon_lib.viz.export``; it needs the ``viz``
extra). This module only parses and prints: the answers and the answer files are
:mod:`dragon_lib.answers`'s, computed there as data. Bad input gets one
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
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

from .answers import Answers, answers, solve, write_answer_files
from .contest import (
    HEAD_SPEED_M_S,
    MAX_HANDLE_SPEED_M_S,
    PITCH_M,
    RATIO,
    START_TURN,
    TURN_RADIUS_M,
    U_TURN_PITCH_M,
    position_table,
    speed_table,
)

__all__ = ["main", "answers"]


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
            "--pitch",
            type=float,
            default=PITCH_M,
            metavar="M",
            help=f"spiral pitch, m (default {PITCH_M:g})",
        )
        p.add_argument(
            "--head-speed",
            type=float,
            default=HEAD_SPEED_M_S,
            metavar="M_S",
            help=f"speed of the head's front handle, m/s (default {HEAD_SPEED_M_S:g})",
        )
        p.add_argument(
            "--start-turn",
            type=float,
            default=START_TURN,
            metavar="N",
            help=f"the head starts on this turn of the spiral, on the +x axis (default {START_TURN:g})",
        )

    def turn_radius_option(p: argparse.ArgumentParser, used_by: str) -> None:
        p.add_argument(
            "--turn-radius",
            type=float,
            default=TURN_RADIUS_M,
            metavar="M",
            help=f"radius of the U-turn disc for {used_by}, m (default {TURN_RADIUS_M:g}: "
            f"the {2 * TURN_RADIUS_M:g} m disc)",
        )

    def u_turn_options(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--u-turn-pitch",
            type=float,
            default=U_TURN_PITCH_M,
            metavar="M",
            help=f"pitch of the spirals of the U-turn, Q4 and Q5, m (default {U_TURN_PITCH_M:g})",
        )
        p.add_argument(
            "--ratio",
            type=float,
            default=RATIO,
            metavar="K",
            help=f"radius of the S-curve's first arc over its second's (default {RATIO:g})",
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
    turn_radius_option(p_answers, "Q3, Q4 and Q5")
    u_turn_options(p_answers)
    p_answers.add_argument(
        "--speed-limit",
        type=float,
        default=MAX_HANDLE_SPEED_M_S,
        metavar="M_S",
        help=f"Q5: no handle may move faster than this, m/s (default {MAX_HANDLE_SPEED_M_S:g})",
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
    turn_radius_option(p_export, "result4.xlsx")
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

    p_sens = sub.add_parser(
        "sensitivity",
        help="how each answer moves with the model's parameters, and where it jumps",
        description="For each answer and each parameter (board width, hole offset, head and "
        "body board lengths, pitch, head speed, start turn, disc radius, arc ratio): the "
        "derivative, the nearest parameter values where the answer jumps (a near miss "
        "becomes the contact), the near misses with their margins, and, from stated "
        "tolerances of a real dance, how many printed decimals survive. About 20 s.",
    )
    common(p_sens)
    turn_radius_option(p_sens, "Q3, Q4 and Q5")
    u_turn_options(p_sens)
    p_sens.add_argument(
        "--question",
        dest="questions",
        type=int,
        action="append",
        choices=range(1, 6),
        metavar="Q",
        help="only this question (1-5); repeat for several (default all five)",
    )
    p_sens.add_argument(
        "--json", action="store_true", help="print one JSON list at full float precision"
    )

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


def _settings(args: argparse.Namespace) -> dict:
    """The parameters of :func:`dragon_lib.answers.solve`, from the options."""
    return {
        "pitch": args.pitch,
        "head_speed": args.head_speed,
        "start_turn": args.start_turn,
        "turn_radius": args.turn_radius,
        "u_turn_pitch": args.u_turn_pitch,
        "ratio": args.ratio,
        "speed_limit": args.speed_limit,
    }


def _print_answers(args: argparse.Namespace) -> None:
    progress = _progress(args)
    solved: Answers = solve(**_settings(args), progress=progress)  # checks come first
    progress.done()
    if args.json:
        print(json.dumps(solved.to_json(), ensure_ascii=False))
        return
    q1, stop, q3, boundary, turn, q5 = (
        solved.q1,
        solved.stop,
        solved.q3,
        solved.boundary_pitch_m,
        solved.turn,
        solved.q5,
    )
    r1, r2 = turn.path.radii
    print("The bench dragon (2024 CUMCM Problem A): the five answers\n")
    q2_value = {
        "contact": f"{stop.t:.6f} s",
        "leap": f"no contact before a handle would leap, at {stop.t:.6f} s",
        "centre": "never (the head reaches the centre)",
    }[stop.outcome]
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
    print(f"\nQ2  when coiling in must stop: {stop.describe()}")
    proof = stop.proof
    if proof is not None:
        print(
            "    (proved: no two benches touch at any moment before "
            f"{proof.until_s:.6f} s, {proof.margin_s:g} s before the contact)"
            if proof.proved
            else f"    (not proved: the check between samples could not clear {proof.until_s:.6f} s)"
        )
    print()
    print(position_table(stop.motion))
    print()
    print(speed_table(stop.motion))
    print(f"\nQ3  {q3.describe()}")
    if q3.proof is not None and q3.proof.proved:
        print(
            f"    (proved: at {q3.proved_pitch_m:.6f} m no two benches touch anywhere on the way in)"
        )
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


def _export(args: argparse.Namespace) -> None:
    progress = _progress(args)
    _, stop = write_answer_files(
        args.directory,
        args.pitch,
        args.head_speed,
        args.start_turn,
        args.u_turn_pitch,
        args.ratio,
        args.turn_radius,
        digits=args.digits,
        duration_s=args.duration,
        progress=progress,
        wrote=lambda path: print(f"wrote {path}", flush=True),
    )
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
    try:  # not in the core install (the model, the answers and the answer files only)
        import matplotlib
        import PIL  # noqa: F401  (GIF frames)
    except ImportError as error:
        raise ValueError(
            f"figures needs {error.name}, which is not installed; valid: an install with "
            "the figures extra, pip install 'dragon_lib[viz]' (or the book's requirements.txt)"
        ) from None
    from .viz.export import animation_formats, write_figures

    formats = list(dict.fromkeys(args.formats or ["png"]))  # once each, in order
    if "matplotlib.pyplot" not in sys.modules:  # no window, no GUI toolkit needed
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


def _print_sensitivity(args: argparse.Namespace) -> None:
    from .dragon import CONTEST_DRAGON
    from .sensitivity import PARAMETERS, TOLERANCES, Settings, sensitivity

    settings = Settings(
        CONTEST_DRAGON,
        args.pitch,
        args.head_speed,
        args.start_turn,
        args.turn_radius,
        args.u_turn_pitch,
        args.ratio,
    )
    found = sensitivity(tuple(args.questions or range(1, 6)), settings)
    if args.json:
        print(json.dumps([a.to_json() for a in found], ensure_ascii=False))
        return
    for a in found:
        head = f"Q{a.question}  {a.answer}"
        if a.question != 1:
            head += f" = {a.value:.{a.decimals}f} {a.unit}"
        print(head)
        print(
            f"    {'parameter':<34} {'value':>8} {'derivative':>13} {'tolerance':>10} {'effect':>10}  jumps"
        )
        for e in a.effects:
            what = PARAMETERS[e.parameter][1]
            unit = f"{a.unit}/{e.unit}" if e.unit else a.unit
            jumps = "; ".join(f"at {x:.6g} {e.unit} ({n.label})" for x, n in e.jumps)
            tol = TOLERANCES[e.parameter]
            print(
                f"    {what:<34} {e.value:>8.4g} {e.derivative:>+13.5g} {tol:>10g} "
                f"{abs(e.derivative) * tol:>10.3g}  {jumps or '-'}  ({unit})"
            )
        for n in a.near_misses:
            print(f"    near miss: {n.label} at {n.where:.6g}, margin {n.margin:.4g}")
        within = a.jumps_within()
        print(
            f"    spread within the tolerances: {a.spread():.3g} {a.unit}; decimals a dance "
            f"could trust: {a.trusted_decimals()} of {a.decimals}"
            + (f" (a jump lies within tolerance: {within[0][0]})" if within else "")
            + "\n"
        )


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        commands = {
            "answers": _print_answers,
            "export": _export,
            "figures": _figures,
            "sensitivity": _print_sensitivity,
        }
        commands[args.command](args)
    except ValueError as error:
        print(f"python -m dragon_lib: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader stopped early (``| head``): not an error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    return 0
