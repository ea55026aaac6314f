"""Checks shared by the figure tests: a figure drawn whole, nothing outside its canvas;
a widget state shown whole and legible at the widget's size."""

from __future__ import annotations


def assert_drawn_whole(fig, *context) -> None:
    """Everything ``fig`` drew last (texts, legends, ticks, colour bars: its tight box)
    lies inside its canvas: a widget shows the whole figure, not a crop round what was
    drawn, so anything outside is cut off. ``context`` goes into the message."""
    drawn = fig.get_tightbbox(fig.canvas.get_renderer())
    width, height = fig.get_size_inches()
    assert 0 <= drawn.x0 and drawn.x1 <= width, (*context, "cut off", drawn.bounds)
    assert 0 <= drawn.y0 and drawn.y1 <= height, (*context, "cut off", drawn.bounds)


def widget_state_panels(fig, *context) -> tuple:
    """A widget's state as the widget shows it: rendered to its PNG, drawn whole
    (:func:`assert_drawn_whole`) and legible at the widget's size, then closed. Returns
    its panels' places (``get_position(original=True)``: an equal-aspect window shrinks
    to its data inside its place), for the caller to hold equal across states.
    ``context`` goes into the messages."""
    import matplotlib.pyplot as plt

    from dragon_lib.viz import style
    from dragon_lib.viz.legibility import WIDGET_PX, legibility
    from dragon_lib.viz.widgets import render_png

    png = render_png(fig)
    places = tuple(a.get_position(original=True).bounds for a in fig.axes)
    assert_drawn_whole(fig, *context)
    shown = legibility(fig, png, dpi=style.WIDGET_DPI, column_px=WIDGET_PX)
    assert shown.ok, (*context, shown.describe())
    plt.close(fig)
    return places
