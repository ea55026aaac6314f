"""One palette and one set of sizes for every figure, animation and widget of the book.

Every colour a figure uses comes from here, so the same thing has the same colour in
every chapter: the head bench is red, the U-turn disc purple, the S-curve's pieces blue,
orange, magenta and green wherever they are drawn. Import the module (``from . import
style``) and write ``style.HEAD``: a reader sees at the call which role a colour plays.
"""

from __future__ import annotations

__all__ = [
    "ARC_1",
    "ARC_2",
    "ARCS",
    "BODY",
    "BROKEN",
    "COIL_IN",
    "COIL_OUT",
    "DISC",
    "EDGE",
    "FAINT",
    "HEAD",
    "HIGH",
    "INK",
    "JUNCTIONS",
    "LATER",
    "LOW",
    "NEAREST",
    "NEIGHBOUR",
    "OVERLAP",
    "PAIR",
    "PATH",
    "PIECES",
    "WIDGET_WIDTH",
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

# --- sizes
COLUMN_IN = 9.0  # width of a figure that fills the book's text column, inches
WIDGET_WIDTH = "560px"  # width of a widget's slider


def figsize(height_in: float, width_in: float = COLUMN_IN) -> tuple[float, float]:
    """A figure size, inches: the column's width (or ``width_in``) by ``height_in``."""
    return (float(width_in), float(height_in))
