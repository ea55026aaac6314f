"""The one explorer helper: controls, then a figure and printed lines for their values.

Every widget of the book is ``explorer(figure, controls, text=..., play=...)``: each control
is an ipywidgets value widget (a slider, a dropdown); when one moves, the helper calls
``figure(**values)`` and ``text(**values)`` with every control's value and shows the figure
and the text beneath the controls. What it shows is exactly what the static figure of the
same function shows: the widget computes nothing of its own.

``ipywidgets``, matplotlib's pyplot and IPython are imported inside the functions, so that
importing a figure module does not start them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from . import style

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets
    from matplotlib.figure import Figure

__all__ = ["explorer", "float_slider", "play_for", "time_slider"]


def float_slider(
    description: str,
    value: float,
    low: float,
    high: float,
    step: float,
    *,
    readout_format: str = ".2f",
    width: str = style.WIDGET_WIDTH,
) -> ipywidgets.FloatSlider:
    """A FloatSlider from ``low`` to ``high`` by ``step``, redrawing on release."""
    import ipywidgets as widgets

    return widgets.FloatSlider(
        value=float(value),
        min=float(low),
        max=float(high),
        step=float(step),
        description=description,
        readout_format=readout_format,
        continuous_update=False,
        style={"description_width": "initial"},
        layout=widgets.Layout(width=width),
    )


def time_slider(
    t: np.ndarray, description: str, *, width: str = "520px"
) -> tuple[ipywidgets.ValueWidget, ipywidgets.Play | None]:
    """A slider over the moments ``t`` and, when they are whole evenly spaced seconds, a Play.

    Whole, evenly spaced times give an IntSlider and a Play button linked to it; any other
    times a FloatSlider (at their median step) and None.
    """
    import ipywidgets as widgets

    t = np.asarray(t, dtype=float)
    steps = np.diff(t)
    whole = np.all(t == np.round(t)) and (len(t) == 1 or np.all(steps == steps[0]))
    if not whole:
        step = float(np.median(steps)) if len(t) > 1 else 1.0
        slider = float_slider(description, t[0], t.min(), t.max(), step, width=width)
        slider.style = {}
        return slider, None
    step = int(steps[0]) if len(t) > 1 else 1
    slider = widgets.IntSlider(
        value=int(t[0]),
        min=int(t[0]),
        max=int(t[-1]),
        step=step,
        description=description,
        continuous_update=False,
        layout=widgets.Layout(width=width),
    )
    return slider, play_for(slider)


def play_for(slider: ipywidgets.IntSlider, interval_ms: int = 250) -> ipywidgets.Play:
    """A Play button that steps ``slider`` through its values (linked in the page too)."""
    import ipywidgets as widgets

    play = widgets.Play(
        value=slider.value,
        min=slider.min,
        max=slider.max,
        step=slider.step,
        interval=interval_ms,
        description="play",
    )
    widgets.jslink((play, "value"), (slider, "value"))
    return play


def explorer(
    figure: Callable[..., Figure],
    controls: Mapping[str, ipywidgets.ValueWidget],
    *,
    text: Callable[..., str] | None = None,
    play: ipywidgets.Play | None = None,
) -> ipywidgets.interactive:
    """The book's one explorer: ``controls``, then ``figure(**values)`` and ``text(**values)``.

    Parameters
    ----------
    figure : callable
        Called with every control's value by keyword; returns a matplotlib Figure, which
        is shown once and closed.
    controls : mapping of str to ipywidgets value widgets
        The keyword each control's value is passed as, in display order.
    text : callable, optional
        Called with the same keywords; its string is printed under the figure.
    play : ipywidgets.Play, optional
        A Play button (already linked to one of the controls, see :func:`play_for`),
        shown to the left of the first control.

    Returns
    -------
    ipywidgets.interactive
        Its ``.kwargs_widgets`` are the controls in order; the first view is drawn at
        construction.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    def show(**values: Any) -> None:
        fig = figure(**values)
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area
        if text is not None:
            print(text(**values))

    view = widgets.interactive(show, **controls)
    if play is not None:
        view.children = (widgets.HBox([play, view.children[0]]), *view.children[1:])
    return view
