"""A check shared by the figure tests: a figure drawn whole, nothing outside its canvas."""

from __future__ import annotations


def assert_drawn_whole(fig, *context) -> None:
    """Everything ``fig`` drew last (texts, legends, ticks, colour bars: its tight box)
    lies inside its canvas: a widget shows the whole figure, not a crop round what was
    drawn, so anything outside is cut off. ``context`` goes into the message."""
    drawn = fig.get_tightbbox(fig.canvas.get_renderer())
    width, height = fig.get_size_inches()
    assert 0 <= drawn.x0 and drawn.x1 <= width, (*context, "cut off", drawn.bounds)
    assert 0 <= drawn.y0 and drawn.y1 <= height, (*context, "cut off", drawn.bounds)
