"""Classroom widgets: the library's figures behind ipywidgets sliders.

A widget is an extra on top of a static figure, never the only output: each one redraws a
``dragon_lib.plotting`` function, so what a student explores is exactly what the book
prints. ``ipywidgets`` (and IPython) are imported inside the functions, so
``import dragon_lib`` stays light and works without them.

Used in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .coiling import Motion, coil_in
from .contest import KEY_HANDLES
from .plotting import handle_name, plot_dragon

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = ["coil_in_explorer", "key_handle_table"]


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


def _time_slider(t: np.ndarray, description: str):
    """An IntSlider for whole, evenly spaced times, else a FloatSlider; plus a Play or None."""
    import ipywidgets as widgets

    steps = np.diff(t)
    whole = np.all(t == np.round(t)) and (len(t) == 1 or np.all(steps == steps[0]))
    if whole:
        step = int(steps[0]) if len(t) > 1 else 1
        slider = widgets.IntSlider(
            value=int(t[0]),
            min=int(t[0]),
            max=int(t[-1]),
            step=step,
            description=description,
            continuous_update=False,
            layout=widgets.Layout(width="520px"),
        )
        play = widgets.Play(
            value=int(t[0]),
            min=int(t[0]),
            max=int(t[-1]),
            step=step,
            interval=250,
            description="play",
        )
        widgets.jslink((play, "value"), (slider, "value"))
        return slider, play
    slider = widgets.FloatSlider(
        value=float(t[0]),
        min=float(t.min()),
        max=float(t.max()),
        step=float(np.median(steps)) if len(t) > 1 else 1.0,
        description=description,
        continuous_update=False,
        layout=widgets.Layout(width="520px"),
    )
    return slider, None


def coil_in_explorer(
    motion: Motion | None = None, *, pitch: float = 0.55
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
    slider, play = _time_slider(t_s, "t (s)")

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
