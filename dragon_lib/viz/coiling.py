r"""Question 1 drawn: snapshots, the speed profile, the animation and the time explorer.

Used in chapter "Coiling in" (``book/04_coiling_in.md``: :func:`plot_dragon_snapshots`,
:func:`plot_speed_profile`, :func:`animate_coil_in`, :func:`coil_in_explorer`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure

from ..coiling import Motion, coil_in
from ..collision import bench_outlines
from ..contest import KEY_HANDLES, PITCH_M
from ..dragon import CONTEST_DRAGON
from . import style
from .animation import CoilInAnimation, closed_animation
from .dragon import (
    _bench_colours,
    _cm,
    _extent,
    _legend_handles,
    _spiral_xy,
    handle_name,
    plot_dragon,
)
from .widgets import time_slider

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = [
    "animate_coil_in",
    "coil_in_explorer",
    "key_handle_table",
    "plot_dragon_snapshots",
    "plot_speed_profile",
]


def plot_dragon_snapshots(
    motion: Motion,
    indices: Sequence[int],
    ncols: int = 3,
    *,
    highlight: Sequence[int] = (0, 223),
    panel_size_in: float = 3.6,
) -> Figure:
    """A grid of :func:`plot_dragon` panels at several moments, on shared axes.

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
    panel_size_in : float
        Width and height of one panel, inches.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per moment (unused grid cells removed), one legend below the grid.

    Notes
    -----
    Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    indices = list(indices)
    if not indices:
        raise ValueError("indices is empty; valid: at least one index into motion.t")
    ncols = max(1, min(int(ncols), len(indices)))
    nrows = math.ceil(len(indices) / ncols)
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
        plot_dragon(motion, indices[j], ax=ax, highlight=highlight, legend=False)
        ax.label_outer()
    fig.legend(handles=_legend_handles(), loc="outside lower center", ncols=3, frameon=False)
    fig.suptitle(f"Coiling in along the spiral of pitch {_cm(motion.spiral.pitch_m)}")
    return fig


def plot_speed_profile(motion: Motion, indices: Sequence[int] | None = None) -> Figure:
    """Speed of every handle along the dragon, one line per moment.

    Parameters
    ----------
    motion : Motion
        A coil-in result.
    indices : sequence of int, optional
        Moments to draw (indices into ``motion.t``); default: up to six, evenly spread
        over the motion.

    Returns
    -------
    matplotlib.figure.Figure
        x: handle index (0 = head's front handle ... ``n_handles - 1`` = tail's rear
        handle); y: speed, m/s. One ``Line2D`` per moment, legend with the times.

    Notes
    -----
    Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    if indices is None:
        indices = np.unique(np.linspace(0, len(motion.t) - 1, min(6, len(motion.t))).round())
    indices = [int(i) for i in indices]
    handle = np.arange(motion.dragon.n_handles)
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(indices)))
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
    ax.legend(title="time", fontsize=8.5, ncols=2 if len(indices) > 6 else 1)
    ax.set_title("Handle speeds along the dragon")
    return fig


def animate_coil_in(
    motion: Motion,
    *,
    frames: int | Sequence[int] | None = None,
    dpi: int = 72,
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
        shows only the animation. With the defaults (396 x 396 px JPEG frames), the 61
        frames of ``coil_in(np.arange(0, 301, 5))`` make a jshtml page of about 2.6 MB,
        rendered in about 4 s; PNG frames would make it about 9 MB.

    Notes
    -----
    Each frame moves one ``PolyCollection`` of benches, the head's trail (the stretch
    of spiral its front handle has covered since the first frame) and the labelled
    head and tail handles. Used in chapter "Coiling in" (``book/04_coiling_in.md``).
    """
    n = len(motion.t)
    if frames is None:
        frames = range(n)
    elif isinstance(frames, (int, np.integer)):
        frames = np.unique(np.linspace(0, n - 1, max(1, int(frames))).round().astype(int))
    frames = [int(i) for i in frames]
    if not frames or min(frames) < -n or max(frames) >= n:
        raise ValueError(
            f"frames = {frames!r} is invalid; valid: indices into motion.t (0..{n - 1})"
        )
    dragon = motion.dragon
    corners = bench_outlines(motion.xy, dragon)
    fig, ax = plt.subplots(figsize=(figsize_in, figsize_in), dpi=dpi, layout="constrained")
    extent = _extent(motion)
    ax.plot(*_spiral_xy(motion).T, color=style.PATH, lw=0.5, zorder=0)
    (trail,) = ax.plot([], [], color=style.HEAD, lw=1.0, alpha=0.8, zorder=3)
    benches = PolyCollection(
        corners[frames[0]],
        facecolors=_bench_colours(dragon),
        edgecolors=style.EDGE,
        linewidths=0.3,
        zorder=2,
    )
    ax.add_collection(benches)
    ends_idx = [0, dragon.n_handles - 1]
    (ends,) = ax.plot([], [], "o", ms=4, mfc="white", mec="k", zorder=4)
    labels = [
        ax.annotate(
            handle_name(k, dragon),
            (0, 0),
            xytext=(0, 0),
            textcoords="offset points",
            fontsize=9,
            ha="center",
            va="center",
            zorder=5,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "0.6", "alpha": 0.85},
            arrowprops={"arrowstyle": "-", "color": "0.35", "lw": 0.7},
        )
        for k in ends_idx
    ]
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = ax.set_title("")

    def draw(i: int):
        xy = motion.xy[i]
        benches.set_verts(corners[i])
        covered = np.linspace(motion.theta[frames[0], 0], motion.theta[i, 0], 400)
        trail.set_data(*motion.spiral.position(covered).T)
        ends.set_data(*xy[ends_idx].T)
        for label, k in zip(labels, ends_idx, strict=True):
            radial = xy[k] / max(np.linalg.norm(xy[k]), 1e-9)
            label.xy = tuple(xy[k])
            label.xyann = tuple(24 * radial)
        title.set_text(f"Coiling in: t = {motion.t[i]:g} s")
        return benches, trail, ends, title, *labels

    draw(frames[0])
    return closed_animation(fig, draw, frames, interval_ms, frame_format)


def key_handle_table(motion: Motion, index: int, handles=KEY_HANDLES) -> str:
    """A fixed-width text table of some handles' positions and speeds at one moment.

    Parameters
    ----------
    motion : Motion
        A coil-in result.
    index : int
        The moment, an index into ``motion.t``.
    handles : sequence of int
        Handle indices (default: the seven the contest's tables report; indices beyond
        the dragon's last handle are skipped).

    Returns
    -------
    str
        One line per handle: name, x (m), y (m) and speed (m/s), 6 decimals.
    """
    lines = [
        f"t = {motion.t[index]:g} s",
        f"{'handle':<13}{'x (m)':>12}{'y (m)':>12}{'v (m/s)':>11}",
    ]
    for k in handles:
        if 0 <= k < motion.dragon.n_handles:
            # rounded first, then + 0.0, so that -1e-15 prints 0.000000, not -0.000000
            x, y = np.round(motion.xy[index, k], 6) + 0.0
            v = np.round(motion.speed[index, k], 6) + 0.0
            lines.append(f"{handle_name(k, motion.dragon):<13}{x:>12.6f}{y:>12.6f}{v:>11.6f}")
    return "\n".join(lines)


def coil_in_explorer(
    motion: Motion | None = None, *, pitch: float = PITCH_M
) -> ipywidgets.interactive:
    """A time slider (with a play button) that redraws the dragon coiling in.

    Parameters
    ----------
    motion : Motion, optional
        The motion to explore; if omitted, ``coil_in(np.arange(0, 301), pitch)``: every
        second from 0 s to 300 s (the contest's question 1).
    pitch : float
        Spiral pitch, m, used only when ``motion`` is omitted.

    Returns
    -------
    ipywidgets.interactive
        Displays a play button and a time slider (s; whole seconds 0..300 by
        default), then :func:`dragon_lib.plotting.plot_dragon` at the nearest moment
        of ``motion`` and a table of the seven key handles' positions and speeds.
        The slider is ``.kwargs_widgets[0]``; the redraw runs once at construction.

    Notes
    -----
    A static page (the built book) shows the widget without a kernel, so the chapter
    shows the figure and the animation first. Used in chapter "Coiling in"
    (``book/04_coiling_in.md``).
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    if motion is None:
        motion = coil_in(np.arange(0, 301, 1), pitch)
    t_s = np.asarray(motion.t, dtype=float)
    slider, play = time_slider(t_s, "t (s)")

    def show(t: float) -> None:
        index = int(np.argmin(np.abs(t_s - t)))
        fig = plot_dragon(motion, index)
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area
        print(key_handle_table(motion, index))

    explorer = widgets.interactive(show, t=slider)
    if play is not None:
        explorer.children = (widgets.HBox([play, slider]), *explorer.children[1:])
    return explorer
