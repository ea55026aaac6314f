"""The book's key figures and animations as files, for slides and handouts.

:func:`write_figures` renders, with the plotting functions the chapters call and the
contest's parameters (pitch 0.55 m coiling in, 1.7 m for the U-turn, head at 1 m/s,
start on turn 16, the 9 m U-turn disc, radius ratio 2, speed limit 2 m/s):

* stills (PNG at 150 dpi, or SVG): the dragon at 300 s, the six snapshots and the speed
  profile of question 1; the contact when coiling in must stop (question 2); the critical
  contact at the smallest pitch (question 3); the S-curve's construction and the dragon
  20 s into the U-turn (question 4); the speed-ratio map and the moment of the peak
  (question 5);
* animations (GIF with Pillow, and MP4 too when matplotlib finds ffmpeg): coiling in,
  the last 40 s before the contact, the passage past the critical contact, the U-turn;
  the frames and frame rates of the chapters.

Each file is written to a temporary name beside it and renamed into place, so a failed
write leaves no partial file. Used by the command line,
``python -m dragon_lib figures DIR`` (``dragon_lib.cli``); the figures themselves are
explained in chapters "Coiling in" (``book/04_coiling_in.md``) to "The largest head
speed" (``book/09_head_speed.md``).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from ..coiling import coil_in
from ..contest import write_atomically
from ..head_speed import max_head_speed
from ..paths import UTurnPath
from ..pitch import min_pitch
from ..stopping import collision_stop
from ..uturn import tail_exit_arc_m, u_turn
from ..validation import (
    check_choices,
    check_integer,
    check_output_dir,
    check_output_files,
    unwritable_file,
)

__all__ = [
    "ANIMATION_NAMES",
    "FIGURE_NAMES",
    "NAMES",
    "STILL_FORMATS",
    "animation_formats",
    "write_figures",
]

STILL_FORMATS = ("png", "svg")
"""File formats for the stills (``formats`` of :func:`write_figures`)."""

Progress = Callable[[str, int, int], contextlib.AbstractContextManager]
"""``progress(label, index, total)``: called as each step starts (``index`` from 1); the
context manager it returns is exited when the step ends (e.g. to time it)."""


@dataclass(frozen=True)
class _Item:
    """One output: a still (``fps is None``) or an animation, and how to make it."""

    name: str
    label: str
    make: Callable[[_Data, int | None], Any]  # (data, frames) -> Figure or FuncAnimation
    fps: float | None = None


class _Data:
    """The results the figures share, computed once and only when first needed."""

    @cached_property
    def q1(self):  # the moments of the contest's summary tables: 0, 60, ..., 300 s
        return coil_in(np.arange(0.0, 301.0, 60.0))

    @cached_property
    def stop(self):
        return collision_stop()

    @cached_property
    def q3(self):
        return min_pitch()

    @cached_property
    def path(self):
        return UTurnPath()

    @cached_property
    def q5(self):
        return max_head_speed()

    @cached_property
    def field(self):  # every handle's speed ratio at every scanned head position
        return u_turn(self.q5.scan[0])


def _fewer(n: int, frames: int | None) -> np.ndarray:
    """Indices of at most ``frames`` of ``n`` frames, evenly spread, first and last kept."""
    if frames is None or frames >= n:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, frames).round().astype(int))


def _q1_dragon_300s(data: _Data, frames: int | None):
    from .dragon import plot_dragon

    return plot_dragon(coil_in([300.0]), 0)


def _q1_snapshots(data: _Data, frames: int | None):
    from .coiling import plot_dragon_snapshots

    return plot_dragon_snapshots(data.q1, range(len(data.q1.t)))


def _q1_speed_profile(data: _Data, frames: int | None):
    from .coiling import plot_speed_profile

    return plot_speed_profile(data.q1, range(len(data.q1.t)))


def _q2_contact(data: _Data, frames: int | None):
    from .stopping import plot_contact

    stop = data.stop
    return plot_contact(stop.motion, pair=stop.benches, contact_point=stop.contact_point)


def _q3_critical_contact(data: _Data, frames: int | None):
    from .pitch import plot_critical_contact

    return plot_critical_contact(data.q3)


def _q4_construction(data: _Data, frames: int | None):
    from .uturn import plot_construction

    return plot_construction(data.path)


def _q4_u_turn_20s(data: _Data, frames: int | None):
    from .uturn import plot_u_turn_moment

    return plot_u_turn_moment(2.0, 4.5, 20.0)


def _q5_ratio_map(data: _Data, frames: int | None):
    from .head_speed import plot_ratio_map

    return plot_ratio_map(data.field, data.q5)


def _q5_peak(data: _Data, frames: int | None):
    from .head_speed import plot_speed_state

    answer = data.q5
    peak = u_turn([answer.t_s], head_speed=answer.speed_m_s)
    return plot_speed_state(peak, 0, limit_m_s=answer.limit_m_s, arrows_bench=0)


def _anim_coil_in(data: _Data, frames: int | None):
    from .coiling import animate_coil_in

    motion = coil_in(np.arange(0.0, 301.0, 5.0))  # 61 frames, as in the chapter
    return animate_coil_in(motion, frames=_fewer(len(motion.t), frames))


def _anim_final_approach(data: _Data, frames: int | None):
    from .stopping import animate_final_approach

    return animate_final_approach(data.stop, frames=45 if frames is None else min(frames, 45))


def _anim_critical_passage(data: _Data, frames: int | None):
    from .pitch import animate_critical_passage

    return animate_critical_passage(data.q3, frames=20 if frames is None else min(frames, 20))


def _anim_u_turn(data: _Data, frames: int | None):
    from .uturn import animate_u_turn

    t_end = tail_exit_arc_m(data.path) + 5.0
    times = np.r_[np.arange(-10.0, 40.0, 2.0), np.linspace(40.0, t_end, 15)]  # the chapter's
    return animate_u_turn(times[_fewer(times.size, frames)])


_FIGURES = (
    _Item("q1_dragon_300s", "Q1 the dragon at 300 s", _q1_dragon_300s),
    _Item("q1_snapshots", "Q1 the dragon at 0, 60, ..., 300 s", _q1_snapshots),
    _Item("q1_speed_profile", "Q1 speed along the body", _q1_speed_profile),
    _Item("q2_contact", "Q2 the contact when coiling in must stop", _q2_contact),
    _Item(
        "q3_critical_contact", "Q3 the critical contact at the smallest pitch", _q3_critical_contact
    ),
    _Item("q4_construction", "Q4 the S-curve's construction", _q4_construction),
    _Item("q4_u_turn_20s", "Q4 the dragon 20 s into the U-turn", _q4_u_turn_20s),
    _Item("q5_ratio_map", "Q5 the speed-ratio map", _q5_ratio_map),
    _Item("q5_peak", "Q5 the moment of the peak ratio", _q5_peak),
)
# frame rates: the chapters' frame intervals (100, 120, 180 and 150 ms)
_ANIMATIONS = (
    _Item("q1_coil_in", "Q1 animation: coiling in, 0 to 300 s", _anim_coil_in, 10.0),
    _Item("q2_final_approach", "Q2 animation: the last 40 s", _anim_final_approach, 1000 / 120),
    _Item(
        "q3_critical_passage",
        "Q3 animation: past the critical contact",
        _anim_critical_passage,
        1000 / 180,
    ),
    _Item("q4_u_turn", "Q4 animation: the U-turn", _anim_u_turn, 1000 / 150),
)

FIGURE_NAMES = tuple(item.name for item in _FIGURES)
"""Names of the stills, in the order written (the file name without its extension)."""
ANIMATION_NAMES = tuple(item.name for item in _ANIMATIONS)
"""Names of the animations, in the order written."""
NAMES = FIGURE_NAMES + ANIMATION_NAMES
"""Every name :func:`write_figures` accepts in ``only``."""


def animation_formats() -> tuple[str, ...]:
    """The animation formats this installation can write: ``("gif",)`` or ``("gif", "mp4")``.

    GIF needs Pillow (a dependency of matplotlib); MP4 needs the ``ffmpeg`` program,
    found by ``matplotlib.animation.writers.is_available("ffmpeg")``.
    """
    from matplotlib.animation import writers

    return ("gif", "mp4") if writers.is_available("ffmpeg") else ("gif",)


def _selection(
    only: str | Iterable[str] | None, animations: bool, formats: Sequence[str]
) -> list[_Item]:
    """The items to write, validated (``ValueError`` naming the parameter otherwise)."""
    check_choices("formats", formats, STILL_FORMATS)
    items = [*_FIGURES, *_ANIMATIONS]
    if only is not None:
        only = check_choices("only", only, NAMES)
        items = [item for item in items if item.name in only]
    if not animations:
        items = [item for item in items if item.fps is None]
    if not items:
        raise ValueError(
            f"only = {only!r} names only animations, and animations = False "
            "(--no-animations): nothing to write; valid: name a figure too, or allow animations"
        )
    return items


def _save(path: Path, save: Callable[..., Any], **options) -> Path:
    """:func:`~dragon_lib.contest.write_atomically`, an ``OSError`` as a one-line
    ``ValueError``."""
    try:
        write_atomically(path, save, **options)
    except OSError as error:
        raise unwritable_file(path, error) from None
    return path


def write_figures(
    directory: str | os.PathLike,
    *,
    formats: Sequence[str] = ("png",),
    animations: bool = True,
    only: str | Iterable[str] | None = None,
    frames: int | None = None,
    dpi: int = 150,
    progress: Progress | None = None,
) -> list[Path]:
    """Write the book's key figures and animations into ``directory``.

    Parameters
    ----------
    directory : path-like
        Output directory, created if missing; files are named after :data:`NAMES`
        (``q1_dragon_300s.png``, ..., ``q4_u_turn.gif``) and replaced if present.
    formats : sequence of {"png", "svg"}
        Formats of the stills (one file per format).
    animations : bool
        Write the animations too (GIF, and MP4 when :func:`animation_formats` has it).
    only : str or iterable of str, optional
        Write only these of :data:`NAMES` (default: all).
    frames : int, optional
        At most this many frames per animation, evenly spread over the chapter's frames
        (default: the chapter's, 20 to 61 frames of about 400 x 400 px, 66 to 72 dpi).
    dpi : int
        Resolution of the raster stills, dots per inch (the SVG stills are vector
        drawings; their few raster parts, such as the ratio map, use it too).
    progress : callable, optional
        ``progress(label, index, total)`` is called as each output starts, ``index``
        counting from 1 to ``total``; the context manager it returns is exited when that
        output is written (the command line prints and times the steps this way).

    Returns
    -------
    list of pathlib.Path
        The files written, in order: the stills (each in every format), then the
        animations (each in every available format).

    Raises
    ------
    ValueError
        For a bad parameter, a directory that cannot be created or written, or a file
        that cannot be written; the message names the parameter, its value and what is
        valid. Nothing is written when the parameters are bad; a failed write leaves no
        partial file.

    Notes
    -----
    The whole set (9 stills, 4 animations of 20 to 61 frames, about 10 MB) takes about
    25 s on two cores, two thirds of it rendering and encoding the animations; a MP4 is
    rendered and encoded separately from its GIF, which doubles that part (about 55 s
    in all with ffmpeg). The command line is ``python -m dragon_lib figures DIR``
    (``dragon_lib.cli``).
    """
    formats = tuple(dict.fromkeys(formats))  # once each, in order
    items = _selection(only, animations, formats)
    if frames is not None:
        check_integer("frames", frames, low=2)
    check_integer("dpi", dpi, low=1)
    directory = check_output_dir(directory)
    video = animation_formats()
    check_output_files(  # every target first, so that a bad one leaves nothing written
        directory,
        [
            f"{item.name}.{fmt}"
            for item in items
            for fmt in (formats if item.fps is None else video)
        ],
    )

    import matplotlib.pyplot as plt
    from matplotlib.animation import FFMpegWriter, PillowWriter

    data = _Data()
    written: list[Path] = []
    for index, item in enumerate(items, 1):
        step = progress(item.label, index, len(items)) if progress else contextlib.nullcontext()
        with step:
            made = item.make(data, frames)
            if item.fps is None:  # a still: a Figure, closed once saved
                try:
                    for fmt in formats:
                        path = directory / f"{item.name}.{fmt}"
                        _save(
                            path,
                            made.savefig,
                            format=fmt,
                            dpi=dpi,
                            bbox_inches="tight",
                            pad_inches=0.1,
                        )
                        written.append(path)
                finally:
                    plt.close(made)
            else:  # an animation (its figure is already closed)
                for fmt in video:
                    writer = PillowWriter if fmt == "gif" else FFMpegWriter
                    path = directory / f"{item.name}.{fmt}"
                    _save(path, made.save, writer=writer(fps=item.fps))
                    written.append(path)
    return written
