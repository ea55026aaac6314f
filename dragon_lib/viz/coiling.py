r"""Question 1 drawn: snapshots, the speed profile, the animation and the time explorer.

Every number comes from the model: the motion from :func:`dragon_lib.coiling.coil_in`,
the head's trail from :func:`dragon_lib.coiling.head_trail`, the explorer's table from
:func:`dragon_lib.coiling.key_handle_table` (importable from here too). Panels:
:func:`draw_speed_profile`, and the dragon's own panels of :mod:`dragon_lib.viz.dragon`.

Used in chapter "Coiling in" (``book/04_coiling_in.md``: :func:`plot_dragon_snapshots`,
:func:`plot_speed_profile`, :func:`animate_coil_in`, :func:`coil_in_explorer`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..coiling import Motion, coil_in, head_trail, key_handle_table
from ..collision import bench_outlines
from ..contest import KEY_HANDLES, PITCH_M, Q1_TIMES_S
from ..dragon import CONTEST_DRAGON, handle_name
from ..validation import check_integer, invalid
from . import style
from .animation import CoilInAnimation, closed_animation
from .dragon import (
    _cm,
    _handle_label,
    _legend_handles,
    _outward,
    _window,
    draw_benches,
    draw_dragon,
    draw_path,
    plot_dragon,
)
from .labels import label_offsets
from .widgets import Explorer, explorer, grid

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "animate_coil_in",
    "coil_in_explorer",
    "draw_speed_profile",
    "key_handle_table",
    "plot_dragon_snapshots",
    "plot_speed_profile",
]


def _spread(n: int, count: int) -> np.ndarray:
    """Up to ``count`` indices into ``n`` moments, evenly spread, first and last kept."""
    return np.unique(np.linspace(0, n - 1, count).round().astype(int))


def plot_dragon_snapshots(
    motion: Motion,
    indices: Sequence[int],
    ncols: int = 2,
    *,
    highlight: Sequence[int] = (KEY_HANDLES[0], KEY_HANDLES[-1]),
    panel_size_in: float | None = None,
) -> Figure:
    """A grid of :func:`~dragon_lib.viz.dragon.draw_dragon` panels at several moments.

    Parameters
    ----------
    motion : Motion
        A coil-in result.
    indices : sequence of int
        The moments to show, indices into ``motion.t``.
    ncols : int
        Panels per row.
    highlight : sequence of int
        Handles labelled in every panel (default: head and tail's rear handle, few
        enough to stay readable in small panels).
    panel_size_in : float, optional
        Width and height of one panel, inches; default: the book's column
        (``style.COLUMN_IN``) shared by ``ncols`` panels.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per moment on shared axes (unused grid cells removed), one legend
        below the grid.

    Notes
    -----
    Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    indices = list(indices)
    if not indices:
        raise invalid("indices", indices, "at least one index into motion.t")
    ncols = max(1, min(int(ncols), len(indices)))
    nrows = math.ceil(len(indices) / ncols)
    if panel_size_in is None:
        panel_size_in = style.COLUMN_IN / ncols
    fig, axes = plt.subplots(
        nrows,
        ncols,
        figsize=(panel_size_in * ncols, panel_size_in * nrows),
        sharex=True,
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    for j, ax in enumerate(axes.flat):
        if j >= len(indices):
            ax.remove()
            continue
        draw_dragon(ax, motion, indices[j], highlight=highlight, legend=False)
        ax.label_outer()
    fig.legend(handles=_legend_handles(), loc="outside lower center", ncols=3, frameon=False)
    fig.suptitle(f"Coiling in along the spiral of pitch {_cm(motion.spiral.pitch_m)}")
    return fig


def draw_speed_profile(ax: Axes, motion: Motion, indices: Sequence[int]) -> Axes:
    """Speed of every handle along the dragon at the moments ``indices``, in ``ax``.

    x: handle index; y: speed, m/s; one ``Line2D`` per moment (viridis, in order),
    labelled with its time. Returns ``ax``.
    """
    indices = [int(i) for i in indices]
    handle = np.arange(motion.dragon.n_handles)
    colours = plt.get_cmap(style.SERIES_CMAP)(np.linspace(0.0, 0.9, len(indices)))
    for i, colour in zip(indices, colours, strict=True):
        ax.plot(handle, motion.speed[i], color=colour, lw=1.6, label=f"t = {motion.t[i]:g} s")
    ticks = sorted({0, *(k for k in KEY_HANDLES[2:] if k < handle[-1]), int(handle[-1])})
    ax.set_xticks(ticks)
    ax.set_xlim(0, handle[-1])
    ax.set_xlabel(
        "handle index (0 = head, 1–221 = body benches, 222–223 = tail)"
        if motion.dragon == CONTEST_DRAGON
        else "handle index (0 = head)"
    )
    ax.set_ylabel("speed (m/s)")
    ax.ticklabel_format(axis="y", useOffset=False)
    ax.grid(alpha=0.3)
    ax.legend(title="time", fontsize=style.SMALL_PT, ncols=2 if len(indices) > 6 else 1)
    ax.set_title("Handle speeds along the dragon")
    return ax


def plot_speed_profile(
    motion: Motion, indices: Sequence[int] | None = None, *, ax: Axes | None = None
) -> Figure:
    """Speed of every handle along the dragon, one line per moment.

    Parameters
    ----------
    motion : Motion
        A coil-in result.
    indices : sequence of int, optional
        Moments to draw (indices into ``motion.t``); default: up to six, evenly spread
        over the motion.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in; a new 8 x 4.5 inch figure if omitted.

    Returns
    -------
    matplotlib.figure.Figure
        x: handle index (0 = head's front handle ... ``n_handles - 1`` = tail's rear
        handle); y: speed, m/s. One ``Line2D`` per moment, legend with the times (the
        panel :func:`draw_speed_profile`).

    Notes
    -----
    Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    if indices is None:
        indices = _spread(len(motion.t), min(6, len(motion.t)))
    ax = style.axes(ax, (style.COLUMN_IN, 4.0))
    draw_speed_profile(ax, motion, indices)
    return ax.figure


def _frames(frames: int | Sequence[int] | None, n: int) -> list[int]:
    """The animation's moments: all ``n``, ``frames`` evenly spread, or the indices given."""
    if frames is None:
        return list(range(n))
    if isinstance(frames, (int, np.integer)):
        count = check_integer("frames", frames, low=1)
        return [int(i) for i in _spread(n, count)]
    chosen = [int(i) for i in frames]
    if not chosen or min(chosen) < -n or max(chosen) >= n:
        raise invalid("frames", chosen, f"indices into motion.t ({-n}..{n - 1}), at least one")
    return chosen


def animate_coil_in(
    motion: Motion,
    *,
    frames: int | Sequence[int] | None = None,
    dpi: int = style.ANIMATION_DPI,
    interval_ms: int = 100,
    figsize_in: float = 5.5,
    frame_format: str = "jpeg",
) -> CoilInAnimation:
    """An animation of the dragon coiling in, one frame per moment of ``motion``.

    Parameters
    ----------
    motion : Motion
        A coil-in result.
    frames : int or sequence of int, optional
        The moments to show: all of ``motion.t`` if omitted, that many evenly spread
        moments for an int, or explicit indices into ``motion.t``.
    dpi : int
        Resolution of the rendered frames, dots per inch.
    interval_ms : int
        Delay between frames, ms.
    figsize_in : float
        Width and height of the figure, inches (``figsize_in * dpi`` pixels a side).
    frame_format : {"jpeg", "png"}
        Image format of the frames embedded by ``to_jshtml`` (see `CoilInAnimation`).

    Returns
    -------
    CoilInAnimation
        A ``matplotlib.animation.FuncAnimation``; call ``.to_jshtml()`` for a
        self-contained player. The figure is closed before returning, so a notebook
        shows only the animation. With the defaults (528 x 528 px JPEG frames of
        quality 60), the 61 frames of ``coil_in(np.arange(0, 301, 5))`` make a jshtml
        page of about 3.6 MB; PNG frames would make it several times larger.

    Notes
    -----
    Each frame moves one ``PolyCollection`` of benches (:func:`draw_benches`), the head's
    trail (:func:`dragon_lib.coiling.head_trail`, the stretch of spiral its front handle
    has covered since the first frame) and the labelled head and tail handles. Used in
    chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    frames = _frames(frames, len(motion.t))
    dragon = motion.dragon
    corners = bench_outlines(motion.xy, dragon)
    fig, ax = plt.subplots(figsize=(figsize_in, figsize_in), dpi=dpi, layout="constrained")
    draw_path(ax, motion, lw=0.5)
    (trail,) = ax.plot([], [], color=style.HEAD, lw=1.0, alpha=0.8, zorder=3)
    draw_benches(ax, motion.xy[frames[0]], dragon, lw=0.3)
    benches = ax.collections[-1]
    ends_idx = [0, dragon.n_handles - 1]
    (ends,) = ax.plot([], [], "o", ms=4, mfc=style.PAPER, mec=style.CURVE, zorder=4)
    labels = [
        _handle_label(ax, handle_name(k, dragon), (0, 0), (0, 0), fontsize=style.LABEL_PT, pad=0.15)
        for k in ends_idx
    ]
    _window(ax, motion)
    title = ax.set_title("")

    def draw(i: int):
        xy = motion.xy[i]
        benches.set_verts(corners[i])
        trail.set_data(*head_trail(motion, frames[0], i).T)
        ends.set_data(*xy[ends_idx].T)
        offsets = label_offsets(
            ax,
            xy[ends_idx],
            [label.get_text() for label in labels],
            np.array([_outward(xy[k]) for k in ends_idx]),
            fontsize=style.LABEL_PT,
            pad=0.15,
            distances_pt=(24.0, 34.0, 46.0),
        )
        for label, k, offset in zip(labels, ends_idx, offsets, strict=True):
            label.xy = tuple(xy[k])
            label.xyann = tuple(offset)
        title.set_text(f"Coiling in: t = {motion.t[i]:g} s")
        return benches, trail, ends, title, *labels

    draw(frames[0])
    return closed_animation(fig, draw, frames, interval_ms, frame_format)


def coil_in_explorer(
    motion: Motion | None = None, *, pitch: float = PITCH_M, step_s: float = 10.0
) -> Explorer:
    """A time slider (with a play button) over the dragon coiling in, live in any page.

    Parameters
    ----------
    motion : Motion, optional
        The motion to explore; if omitted, ``coil_in(contest.Q1_TIMES_S, pitch)``: every
        second from 0 s to 300 s (the contest's question 1).
    pitch : float
        Spiral pitch, m, used only when ``motion`` is omitted.
    step_s : float
        The slider's grid, s: from the motion's first moment to its last every
        ``step_s`` (each shows the nearest moment of ``motion``).

    Returns
    -------
    Explorer
        Built with :func:`dragon_lib.viz.widgets.explorer`: a play button and a time
        slider ``t`` (``.kwargs_widgets[0]``), then :func:`dragon_lib.viz.dragon.plot_dragon`
        at that moment and :func:`dragon_lib.coiling.key_handle_table` of the seven key
        handles, for every state pre-rendered (31 by default, about 6 s).

    Notes
    -----
    Used in chapter "Coiling in" (``book/04_coiling_in.md``) and "For the classroom".
    """
    if motion is None:
        motion = coil_in(np.asarray(Q1_TIMES_S), pitch)
    t_s = np.asarray(motion.t, dtype=float)
    times = grid("t (s)", t_s.min(), t_s.max(), step_s, fmt="g", unit="s", name="t")

    def nearest(t: float) -> int:
        return int(np.argmin(np.abs(t_s - t)))

    return explorer(
        lambda t: plot_dragon(motion, nearest(t)),
        {"t": times},
        text=lambda t: key_handle_table(motion, nearest(t)),
        play="t",
        name="coil-in",
        key=motion,
    )
