"""One palette and one set of sizes for every figure, animation and widget of the book.

Every colour a figure uses comes from here, so the same thing has the same colour in
every chapter: the head bench is red, the U-turn disc purple, the S-curve's pieces blue,
orange, magenta and green wherever they are drawn. Import the module (``from . import
style``) and write ``style.HEAD``: a reader sees at the call which role a colour plays.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

__all__ = [
    "axes",
    "named_colours",
    "ARC_1",
    "ARC_2",
    "ARCS",
    "BENCH_AHEAD",
    "BODY",
    "BOUNDARY_ONLY",
    "BROKEN",
    "CLEAR",
    "CLEARANCE",
    "COIL_IN",
    "COIL_OUT",
    "COMPUTED",
    "CURVE",
    "DISC",
    "EDGE",
    "ENVELOPE",
    "FAINT",
    "GUIDE",
    "HEAD",
    "HIGH",
    "INK",
    "JUNCTIONS",
    "LABEL_BOX",
    "LABEL_BOX_PAD",
    "LATER",
    "LOW",
    "MARK",
    "NEAREST",
    "NEIGHBOUR",
    "OVERLAP",
    "PAIR",
    "PAPER",
    "PATH",
    "PIECES",
    "PITCH_CMAP",
    "PRINTED",
    "RATIO_CMAP",
    "RECONSTRUCTED",
    "SERIES_CMAP",
    "SPEED_CMAP",
    "START_CIRCLE",
    "WARNING",
    "ANIMATION_DPI",
    "COLUMN_IN",
    "LABEL_PT",
    "PLAN_IN",
    "SMALL_PT",
    "TEXT_PT",
    "TITLE_PT",
    "WIDGET_DPI",
    "WIDGET_IN",
    "WIDGET_WIDTH",
    "ZERO_LINE",
    "figsize",
]

# --- the dragon
HEAD = "#c0392b"  # the head bench (and the first bench of a pair that meets): red
BODY = "#e8b94a"  # body and tail benches: gold
EDGE = "#5a3e1b"  # bench outlines: dark brown
PATH = "0.75"  # the path the handles move on (spiral, S-curve): light grey

# --- contacts (chapters 5, 6 and 8)
PAIR = (HEAD, "#2e6fb7")  # the two benches that meet: red, blue
NEIGHBOUR = "#c9d3df"  # their neighbours: light grey-blue
FAINT = "#f1e2b8"  # every other bench: pale gold
INK = "#111111"  # contact points, answers, targets and peaks: near black
OVERLAP = "#b3261e"  # a region where benches overlap: dark red

# --- the U-turn (chapters 6 to 9)
DISC = "#7a4eb0"  # the U-turn disc (radius 4.5 m in the contest): purple, in every figure
COIL_IN = "#2e6fb7"  # blue
ARC_1 = "#e07b00"  # orange
ARC_2 = "#b8336a"  # magenta
COIL_OUT = "#1a7f37"  # green
ARCS = (ARC_1, ARC_2)
PIECES = {"coil-in": COIL_IN, "arc 1": ARC_1, "arc 2": ARC_2, "coil-out": COIL_OUT}
JUNCTIONS = {"A": "#00798c", "T": "#555555", "B": "#3d348b"}  # teal, grey, indigo
BROKEN = "0.55"  # settings without a continuous motion (the chain leaps): grey

# --- roots and brackets (chapters 3 and 7)
NEAREST = HEAD  # the root the chain takes: red
LATER = PAIR[1]  # the roots it does not take: blue
LOW, HIGH = PAIR[1], ARC_1  # a bisection's lower and upper ends: blue, orange

# --- the bench drawn dimensioned (chapter 2)
BENCH_AHEAD = "#f3d88a"  # the front bench of two pinned together: light gold

# --- the seed paper beside the computation (chapter 4)
PRINTED = "#d62728"  # a value printed in the seed paper: red (matplotlib's tab:red)
COMPUTED = "#1f77b4"  # the value dragon_lib computes: blue (tab:blue)
RECONSTRUCTED = "k"  # the reading of the paper's method that fits its tables: black
START_CIRCLE = "#9467bd"  # the circle the head starts on: purple (tab:purple)

# --- speeds along the body (chapter 9, and any curve of a value)
CURVE = "k"  # a figure's main curve, tangent arrows and marker outlines: black
GUIDE = "0.55"  # reference lines and curves (a ratio of 1, a fine grid): mid grey
PAPER = "white"  # hollow markers' faces, the boxes behind labels
RATIO_CMAP = "RdBu_r"  # ratios about 1: white at 1, red above, blue below
SPEED_CMAP = "viridis"  # handles coloured by speed
SERIES_CMAP = "viridis"  # one colour per member of a series or family (scan steps, ratios, radii)

# --- clearances (chapters 5, 6 and 8)
CLEARANCE = PAIR[1]  # a clearance or separation curve (against time, radius or pitch): blue
CLEAR = COIL_OUT  # benches apart: a clearance drawn between them, a pitch with no contact: green

# --- the U-turn, entered deeper (chapter 8)
WARNING = "#b00020"  # a warning written on a figure (a state no continuous motion reaches): red

# --- the smallest pitch (chapter 6)
BOUNDARY_ONLY = COIL_OUT  # the check at the boundary only (the wrong short cut): green
ENVELOPE = "0.35"  # the boundary-only pitch's envelope from the outside: dark grey
PITCH_CMAP = "coolwarm"  # one colour per pitch: the smaller ones blue, the larger ones red
ZERO_LINE = "0.3"  # the zero of a signed separation, arrows and numbers pointing at data
MARK = "0.4"  # a value marked by a dashed or dotted line (the moment shown, a size, a cap)

LABEL_BOX_PAD = 0.15  # the padding of LABEL_BOX, a fraction of the font size
LABEL_BOX = {"boxstyle": f"round,pad={LABEL_BOX_PAD}", "fc": PAPER, "ec": "none", "alpha": 0.85}
"""The white box behind a label drawn over data (``bbox=style.LABEL_BOX``)."""

# --- sizes
SMALL_PT = 8.5  # labels in dense figures: bench numbers, tick-side notes, legends of many lines
LABEL_PT = 9.0  # annotations and labels beside the data
TEXT_PT = 10.0  # text boxes and the main annotations of a panel
TITLE_PT = 12.0  # a figure's own title lines
COLUMN_IN = 6.5  # width of a figure that fills the book's text column, inches: at the
# inline backend's 100 dpi, 650 px plus the tight bounding box's margins, inside the 672 px a
# cell's output has in a 1280 px window (measured), so a figure is shown at its own size and
# SMALL_PT (8.5 pt) text is 11.8 px (legibility.MIN_TEXT_PX is 11). Panels side by side
# that do not fit are stacked (one column) instead.
WIDGET_WIDTH = "560px"  # widest a widget's slider grows (it shrinks with the screen)
WIDGET_DPI = 104  # widgets' figures are rendered at this: SMALL_PT (8.5 pt) is 12.3 px
WIDGET_IN = 6.5  # the widest widget figure, inches: 676 px, inside the 684 px that a
# widget has in a 1280 px window (measured), so it is shown at its own size and its text
# stays >= 12 px
ANIMATION_DPI = 96  # animations' frames: 5.5 in is 528 px, SMALL_PT (8.5 pt) text 11.3 px
PLAN_IN = WIDGET_IN  # side of a square plan view of the dragon, inches (a widget's too)


def axes(ax: Axes | None, figsize: tuple[float, float]) -> Axes:
    """``ax``, or the one Axes of a new figure of ``figsize`` inches (constrained layout):
    how a single-panel ``plot_*(..., ax=None)`` gets the Axes it draws on."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


def figsize(height_in: float, width_in: float = COLUMN_IN) -> tuple[float, float]:
    """A figure size, inches: the column's width (or ``width_in``) by ``height_in``."""
    return (float(width_in), float(height_in))


@functools.cache
def named_colours() -> tuple[tuple[int, int, int], ...]:
    """Every colour this module names (the colour maps aside), with white and black, as
    8-bit RGB triples: the colours a widget's palette image keeps exactly
    (``widgets.palette_png``)."""
    from matplotlib import colormaps
    from matplotlib.colors import is_color_like, to_rgb

    found = {(255, 255, 255), (0, 0, 0)}

    def add(value) -> None:
        if isinstance(value, str) and value not in colormaps and is_color_like(value):
            found.add(tuple(round(255 * c) for c in to_rgb(value)))
        elif isinstance(value, tuple | list):
            for item in value:
                add(item)
        elif isinstance(value, dict):
            for item in value.values():
                add(item)

    for name, value in globals().items():
        if name.isupper() and isinstance(value, str | tuple | list | dict):
            add(value)
    return tuple(sorted(found))
