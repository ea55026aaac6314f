"""The five answers of the contest, as data, and its answer files.

:func:`solve` computes all five questions for one set of parameters (the contest's by
default) and returns them as an :class:`Answers`, whose :meth:`Answers.to_json` is the
JSON-ready dict of plain floats (full precision) that ``python -m dragon_lib answers
--json`` prints; :func:`answers` is that dict in one call. :func:`write_answer_files`
writes the contest's workbooks (``result1.xlsx``, ``result2.xlsx``, ``result4.xlsx``).
The command line (:mod:`dragon_lib.cli`) only parses, calls these and prints.

A long computation reports its steps to an optional ``progress`` callable:
``progress(label, index, total)`` returns a context manager around the step (the command
line prints a line per step; the default does nothing).

Explained in chapter "Introduction" (``book/01_introduction.md``).
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .coiling import Motion, centre_time, coil_in, first_leap
from .contest import (
    HEAD_SPEED_M_S,
    KEY_HANDLES,
    MAX_HANDLE_SPEED_M_S,
    PITCH_M,
    Q4_TIMES_S,
    RATIO,
    START_TURN,
    SUMMARY_TIMES_S,
    TURN_RADIUS_M,
    U_TURN_PITCH_M,
    U_TURN_TIMES_S,
    check_digits,
    key_handle_names,
    write_motion_workbook,
    write_state_workbook,
)
from .dragon import CONTEST_DRAGON
from .head_speed import HeadSpeed, max_head_speed
from .paths import UTurnPath
from .pitch import MinPitch, boundary_pitch, min_pitch
from .stopping import CollisionStop, collision_stop
from .uturn import check_reachable, u_turn
from .validation import (
    check_output_dir,
    check_output_dir_early,
    check_output_files,
    check_positive,
    check_with,
    unwritable_file,
)

__all__ = ["Answers", "STEPS", "answers", "check_q1_window", "solve", "write_answer_files"]

Progress = Callable[[str, int, int], contextlib.AbstractContextManager[None]]
"""``progress(label, index, total)``: a context manager around one step of a computation."""


def no_progress(label: str, index: int, total: int) -> contextlib.AbstractContextManager[None]:
    """The default ``progress``: reports nothing."""
    return contextlib.nullcontext()


STEPS = (
    "Q1 coil-in at 0, 60, ..., 300 s",
    "Q2 when coiling in must stop",
    "Q3 the smallest pitch",
    "Q4 the U-turn at -100, -50, ..., 100 s",
    "Q5 the largest head speed",
)
"""The labels of :func:`solve`'s five progress steps."""


def check_q1_window(pitch: float, head_speed: float, start_turn: float) -> None:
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


@dataclass(frozen=True)
class Answers:
    """The five questions' results for one set of parameters (see :func:`solve`).

    Attributes
    ----------
    pitch_m, head_speed_m_s, start_turn, turn_radius_m, u_turn_pitch_m, ratio, speed_limit_m_s
        The parameters they were computed with (m, m/s, turns, m, m, -, m/s).
    q1 : Motion
        Q1: every handle at :data:`~dragon_lib.contest.SUMMARY_TIMES_S` (0, 60, ..., 300 s).
    stop : CollisionStop
        Q2: the moment coiling in must stop, and the dragon then.
    q3 : MinPitch
        Q3: the smallest pitch with which the head reaches the U-turn disc.
    boundary_pitch_m : float
        Q3 checked at the disc's boundary only (too small: the book shows why), m.
    turn : Motion
        Q4: every handle at :data:`~dragon_lib.contest.U_TURN_TIMES_S` of the U-turn.
    q5 : HeadSpeed
        Q5: the largest head speed with every handle at or below ``speed_limit_m_s``.
    """

    pitch_m: float
    head_speed_m_s: float
    start_turn: float
    turn_radius_m: float
    u_turn_pitch_m: float
    ratio: float
    speed_limit_m_s: float
    q1: Motion
    stop: CollisionStop
    q3: MinPitch
    boundary_pitch_m: float
    turn: Motion
    q5: HeadSpeed

    def to_json(self) -> dict:
        """The answers as a JSON-ready dict of plain floats, lists and strings (full
        precision): what ``python -m dragon_lib answers --json`` prints."""
        q1 = self.q1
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
                "pitch_m": float(self.pitch_m),
                "head_speed_m_s": float(self.head_speed_m_s),
                "start_turn": float(self.start_turn),
                "times_s": list(SUMMARY_TIMES_S),
                "handles": handles,
            },
            "stop_time_s": self.stop.t if self.stop.collides else None,
            "q2": _state_json(self.stop),
            **_min_pitch_json(self.q3, self.boundary_pitch_m),
            **_u_turn_json(self.turn, self.q5, self.u_turn_pitch_m, self.ratio, self.turn_radius_m),
        }


def solve(
    pitch: float = PITCH_M,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    turn_radius: float = TURN_RADIUS_M,
    u_turn_pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    speed_limit: float = MAX_HANDLE_SPEED_M_S,
    *,
    progress: Progress = no_progress,
) -> Answers:
    """The five answers for these parameters (the contest's by default).

    Parameters
    ----------
    pitch, head_speed, start_turn
        Questions 1 and 2: the coil-in spiral's pitch (m), the head's speed (m/s) and the
        turn it starts on.
    turn_radius
        Questions 3 to 5: the U-turn disc's radius, m.
    u_turn_pitch, ratio
        Questions 4 and 5: the spirals' pitch (m) and the S-curve's radius ratio.
    speed_limit
        Question 5: the largest speed any handle may have, m/s.
    progress : callable, optional
        ``progress(label, index, total)``, a context manager around each of the five
        questions (labels :data:`STEPS`).

    Returns
    -------
    Answers

    Raises
    ------
    ValueError
        For any parameter out of its range (checked before anything is computed), and for
        settings with which the head reaches the spiral's centre before 300 s.
    """
    check_positive("turn_radius", turn_radius, "m")
    check_positive("u_turn_pitch", u_turn_pitch, "m")
    check_positive("ratio", ratio, "")
    check_positive("speed_limit", speed_limit, "m/s")
    check_q1_window(pitch, head_speed, start_turn)
    with progress(STEPS[0], 1, 5):
        q1 = coil_in(SUMMARY_TIMES_S, pitch, head_speed=head_speed, start_turn=start_turn)
    with progress(STEPS[1], 2, 5):
        stop = collision_stop(pitch, head_speed=head_speed, start_turn=start_turn)
    with progress(STEPS[2], 3, 5):
        q3 = min_pitch(turn_radius, start_turn=start_turn)
        boundary = boundary_pitch(turn_radius)
    with progress(STEPS[3], 4, 5):
        turn = u_turn(U_TURN_TIMES_S, u_turn_pitch, ratio=ratio, turn_radius=turn_radius)
    with progress(STEPS[4], 5, 5):
        q5 = max_head_speed(speed_limit, u_turn_pitch, ratio=ratio, turn_radius=turn_radius)
    return Answers(
        pitch,
        head_speed,
        start_turn,
        turn_radius,
        u_turn_pitch,
        ratio,
        speed_limit,
        q1,
        stop,
        q3,
        boundary,
        turn,
        q5,
    )


def answers(
    pitch: float = PITCH_M,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    turn_radius: float = TURN_RADIUS_M,
    u_turn_pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    speed_limit: float = MAX_HANDLE_SPEED_M_S,
    *,
    progress: Progress = no_progress,
) -> dict:
    """``solve(...).to_json()``: the five answers as a JSON-ready dict (full precision)."""
    return solve(
        pitch,
        head_speed,
        start_turn,
        turn_radius,
        u_turn_pitch,
        ratio,
        speed_limit,
        progress=progress,
    ).to_json()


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
            "proved_pitch_m": q3.proved_pitch_m,
        },
    }


def _state_json(stop: CollisionStop) -> dict:
    """The dragon when coiling in must stop: key handles, contact, full precision."""
    names = key_handle_names(stop.motion.dragon, "en")
    out = {
        "collides": stop.collides,
        "outcome": stop.outcome,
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
    if stop.proof is not None:  # the contact proved the first (collision_stop, prove=True)
        out["proof"] = {k: stop.proof._asdict()[k] for k in ("proved", "until_s", "margin_s")}
    if stop.leap is not None:  # no contact first: where the model stops describing a dance
        out["leap"] = asdict(stop.leap)
    return out


ANSWER_FILES = ("result1.xlsx", "result2.xlsx", "result4.xlsx")
"""The contest's answer workbooks that :func:`write_answer_files` writes."""


def write_answer_files(
    directory: str | os.PathLike,
    pitch: float = PITCH_M,
    head_speed: float = HEAD_SPEED_M_S,
    start_turn: float = START_TURN,
    u_turn_pitch: float = U_TURN_PITCH_M,
    ratio: float = RATIO,
    turn_radius: float = TURN_RADIUS_M,
    *,
    digits: int = 6,
    duration_s: float = 300.0,
    progress: Progress = no_progress,
    wrote: Callable[[Path], None] | None = None,
) -> tuple[tuple[Path, ...], CollisionStop]:
    """Write the contest's answer workbooks into ``directory`` (created if missing).

    ``result1.xlsx``: every handle, every second from 0 s to ``duration_s``;
    ``result2.xlsx``: every handle at the moment coiling in must stop; ``result4.xlsx``:
    every handle, every second from -100 s to 100 s of the U-turn; in the layout of the
    contest's templates (附件), ``digits`` decimals.

    Parameters
    ----------
    directory : path
        Where to write; checked (and its usual failures reported) before the long steps.
    pitch, head_speed, start_turn, u_turn_pitch, ratio, turn_radius
        As for :func:`solve` (m, m/s, turns, m, -, m).
    digits : int
        Decimals written, 0 to 15.
    duration_s : float
        Last second of ``result1.xlsx``, s (0 to the moment the head reaches the centre).
    progress : callable, optional
        As for :func:`solve`: six steps (three computations, three workbooks).
    wrote : callable, optional
        Called with each file's path as soon as it is written.

    Returns
    -------
    paths : tuple of Path
        The three files written.
    stop : CollisionStop
        The moment ``result2.xlsx`` holds.

    Raises
    ------
    ValueError
        For a parameter out of its range, an S-curve too tight for the chain to follow
        (a handle would leap: ``result4.xlsx`` would hold no dance), or an unwritable
        directory or file; all checked before anything is written (and a file that
        fails to save leaves nothing behind).
    """
    digits = check_digits(digits)
    check_positive("u_turn_pitch", u_turn_pitch, "m")
    check_positive("ratio", ratio, "")
    check_positive("turn_radius", turn_radius, "m")
    check_reachable(UTurnPath(u_turn_pitch, turn_radius, ratio), CONTEST_DRAGON)
    t_end = centre_time(pitch, head_speed, start_turn)
    leap = first_leap(pitch, head_speed=head_speed, start_turn=start_turn)
    if leap is None:
        valid = f"0 <= duration <= {t_end:.6g} s (the head reaches the spiral's centre at {t_end:.6g} s)"
        duration_s = check_with("duration", duration_s, valid, lambda v: 0 <= v <= t_end, "s")
    else:
        valid = (
            f"0 <= duration < {leap.t:.6g} s (then {leap.name} would leap across a turn: "
            "the model no longer describes a dance)"
        )
        duration_s = check_with("duration", duration_s, valid, lambda v: 0 <= v < leap.t, "s")
    check_output_dir_early(directory)
    check_output_files(directory, ANSWER_FILES)
    times = np.arange(0.0, math.floor(duration_s) + 1.0)
    with progress(f"result1: every handle, 0 to {times[-1]:g} s", 1, 6):
        motion = coil_in(times, pitch, head_speed=head_speed, start_turn=start_turn)
    with progress("result2: when coiling in must stop", 2, 6):
        stop = collision_stop(pitch, head_speed=head_speed, start_turn=start_turn)
    with progress("result4: every handle, -100 to 100 s of the U-turn", 3, 6):
        turn = u_turn(Q4_TIMES_S, u_turn_pitch, ratio=ratio, turn_radius=turn_radius)
    folder = check_output_dir(directory)  # created only once there is something to write
    writers = {
        "result1.xlsx": lambda path: write_motion_workbook(motion, path, digits),
        "result2.xlsx": lambda path: write_state_workbook(
            stop.xy, stop.speed, stop.motion.dragon, path, digits
        ),
        "result4.xlsx": lambda path: write_motion_workbook(turn, path, digits),
    }
    paths = []
    for index, (name, write) in enumerate(writers.items(), 4):
        with progress(f"writing {name}", index, 6):
            try:
                path = write(folder / name)
            except OSError as error:
                raise unwritable_file(folder / name, error) from None
        paths.append(path)
        if wrote is not None:
            wrote(path)  # after the step has ended
    return tuple(paths), stop
