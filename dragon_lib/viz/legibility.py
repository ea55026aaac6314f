"""How legible a figure is where the book shows it: its smallest text in screen pixels and
the labels that overlap.

A figure of the book is a PNG shown at its own width, or narrower: a cell's output is
:data:`COLUMN_PX` wide in a 1280 px window (measured in the built book), and a wider PNG
is scaled down to it, its text with it. So a label of ``s`` points in a figure of ``dpi``
dots per inch, saved ``w`` pixels wide, is shown ``s * dpi / 72 * min(1, COLUMN_PX / w)``
pixels tall. The book asks for at least :data:`MIN_TEXT_PX` (11 px) everywhere, and for no
two labels drawn over each other.

:func:`legibility` measures one figure. :func:`record_book_figures`, called by the book's
kernels when the build asks for it (the environment variable :data:`REPORT_ENV` names a
folder), records every figure a chapter displays and every state a widget renders, keyed
by the SHA-256 of its PNG: the tests then find, for every image of the built pages, the
record of the figure it shows (``tests/test_figures.py``).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import struct
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "COLUMN_PX",
    "MIN_TEXT_PX",
    "REPORT_ENV",
    "Legibility",
    "legibility",
    "png_width",
    "record",
    "redraw_after_crop",
    "record_book_figures",
    "records",
]

COLUMN_PX = 672
"""Width of a cell's output in the book at a 1280 px window, CSS pixels (measured)."""
WIDGET_PX = 684
"""Width a widget's figure has in the same window (measured)."""
MIN_TEXT_PX = 11.0
"""The smallest text the book shows, CSS pixels (the issue's floor)."""
REPORT_ENV = "DRAGON_FIGURE_REPORT"
"""Environment variable naming the folder where the book's kernels record their figures."""
OVERLAP_PX = 2.0
"""Two labels overlap when their boxes share more than this, CSS pixels each way (a
glyph box holds a little empty space above and below the ink)."""


@dataclass(frozen=True)
class Legibility:
    """One figure as the book shows it.

    Attributes
    ----------
    width_px : int
        Width of its PNG, pixels.
    shown_px : float
        Width it is shown at, CSS pixels: its own, or the column's if that is narrower.
    smallest_px : float
        Height of its smallest text as shown (the font size, in CSS pixels).
    smallest : str
        That text.
    overlaps : tuple of (str, str)
        Pairs of labels whose boxes overlap, as drawn.
    """

    width_px: int
    shown_px: float
    smallest_px: float
    smallest: str
    overlaps: tuple[tuple[str, str], ...]

    @property
    def ok(self) -> bool:
        """Whether every text is at least :data:`MIN_TEXT_PX` and none overlap."""
        return self.smallest_px >= MIN_TEXT_PX - 1e-9 and not self.overlaps

    def describe(self) -> str:
        words = (
            f"{self.width_px} px shown at {self.shown_px:.0f}: smallest text "
            f"{self.smallest_px:.1f} px ({self.smallest!r})"
        )
        if self.overlaps:
            words += "; overlapping: " + ", ".join(f"{a!r} / {b!r}" for a, b in self.overlaps)
        return words


def png_width(png: bytes) -> int:
    """The width of a PNG, pixels, from its header."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("png: not a PNG image")
    return struct.unpack(">I", png[16:20])[0]


def legibility(
    fig: Figure,
    png: bytes | None = None,
    *,
    width_px: int | None = None,
    dpi: float | None = None,
    column_px: float = COLUMN_PX,
    shown_scale: float = 1.0,
) -> Legibility:
    """How legible ``fig`` is, saved as ``png`` (by default: saved here at ``dpi`` with
    ``bbox_inches="tight"``, as Jupyter shows a figure) and shown in a column of
    ``column_px`` CSS pixels; or, without ``png``, drawn as it is, ``width_px`` wide (an
    animation's frame). ``shown_scale`` is CSS pixels per PNG pixel at the PNG's own
    size (0.5 for a "retina" PNG drawn at twice its shown size).

    Every visible, non-empty text of the figure counts, tick labels and legends included.
    """
    from matplotlib.text import Text

    dpi = float(dpi if dpi is not None else fig.dpi)
    if png is None and width_px is None:
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight")
        png = buffer.getvalue()
        redraw_after_crop(fig)
    width = png_width(png) if png is not None else int(width_px)
    own = width * shown_scale
    scale = shown_scale * min(1.0, column_px / own)
    renderer = _renderer(fig)
    hidden = _ticks_out_of_view(fig)
    texts = [
        t
        for t in fig.findobj(Text)
        if t.get_visible() and t.get_text().strip() and id(t) not in hidden and _drawn(t, renderer)
    ]
    boxes = [_text_box(t, renderer) for t in texts]
    sizes = [t.get_fontsize() * dpi / 72.0 * scale for t in texts]
    if sizes:
        i = min(range(len(sizes)), key=sizes.__getitem__)
        smallest, smallest_px = texts[i].get_text(), sizes[i]
    else:
        smallest, smallest_px = "", float("inf")
    overlaps = []
    pad = OVERLAP_PX / scale * fig.dpi / dpi  # in the renderer's pixels
    for a in range(len(texts)):
        for b in range(a + 1, len(texts)):
            p, q = boxes[a], boxes[b]
            dx = min(p.x1, q.x1) - max(p.x0, q.x0)
            dy = min(p.y1, q.y1) - max(p.y0, q.y0)
            if dx > pad and dy > pad:
                overlaps.append((texts[a].get_text(), texts[b].get_text()))
    return Legibility(width, min(own, column_px), smallest_px, smallest, tuple(overlaps))


def redraw_after_crop(fig: Figure) -> None:
    """Draw ``fig`` again, without rendering, if its axes are placed by hand (no layout
    engine), after a cropped save (``bbox_inches="tight"``, as Jupyter shows figures).

    An axis label's distance from its axis is kept in pixels of the last drawing, the
    cropped one, which is shifted by the crop; the tick labels are measured afresh. Here
    the crop is the empty margin round the hand-placed axes, so a label would be
    measured up to that margin away from where it is drawn (a colour bar's label
    "overlapping" its tick labels). A laid-out figure fills its canvas to the layout's
    pad (4 pt), which bounds the shift; not redrawn (a second layout costs a draw).
    """
    if fig.get_layout_engine() is None:
        fig.draw_without_rendering()


def as_shown(measured: Legibility, width_px: int, dpi_ratio: float = 1.0) -> Legibility:
    """``measured`` (taken with ``width_px=1``, so unscaled) for an image ``width_px``
    wide whose text is ``dpi_ratio`` times the size measured: an animation's frame, saved
    at a resolution of its own."""
    shown = min(width_px, COLUMN_PX)
    px = measured.smallest_px * dpi_ratio * shown / width_px
    return Legibility(width_px, shown, px, measured.smallest, measured.overlaps)


def worst(measured: list[Legibility]) -> Legibility:
    """One record for several drawings of a figure (an animation's frames): the smallest
    text of any, and every pair of labels that overlap in any."""
    smallest = min(measured, key=lambda m: m.smallest_px)
    overlaps = tuple(dict.fromkeys(pair for m in measured for pair in m.overlaps))
    return Legibility(
        smallest.width_px, smallest.shown_px, smallest.smallest_px, smallest.smallest, overlaps
    )


def _renderer(fig: Figure):
    """The renderer ``fig`` was last drawn with, or a new Agg one of its size (a closed
    figure, an animation's, has a plain canvas with none)."""
    get = getattr(fig.canvas, "get_renderer", None)
    if get is not None:
        return get()
    from matplotlib.backends.backend_agg import RendererAgg

    width, height = fig.get_size_inches() * fig.dpi
    return RendererAgg(int(width), int(height), fig.dpi)


def _ticks_out_of_view(fig: Figure) -> set[int]:
    """The ids of tick labels that are not drawn: their ticks lie outside the axis' view
    (matplotlib keeps their labels, with stale text)."""
    hidden = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            slack = 1e-9 * max(abs(lo), abs(hi), 1.0)
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                if not lo - slack <= tick.get_loc() <= hi + slack:
                    hidden.update((id(tick.label1), id(tick.label2)))
    return hidden


def _text_box(text, renderer):
    """The box of ``text``'s letters (an annotation's own extent includes its arrow)."""
    from matplotlib.text import Text

    return Text.get_window_extent(text, renderer)


def _drawn(text, renderer) -> bool:
    """Whether ``text`` is drawn: in a visible axes, and inside its clip box if clipped."""
    axes = text.axes
    if axes is not None and not axes.get_visible():
        return False
    clip = text.get_clip_box() if text.get_clip_on() else None
    if clip is not None:
        box = _text_box(text, renderer)
        if box.x1 < clip.x0 or box.x0 > clip.x1 or box.y1 < clip.y0 or box.y0 > clip.y1:
            return False
    return True


def record(folder: str | os.PathLike, png: bytes, measured: Legibility, where: str) -> None:
    """Append ``measured`` for the PNG ``png`` (by its SHA-256) to ``folder``'s records."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    entry = {"sha256": hashlib.sha256(png).hexdigest(), "where": where, **asdict(measured)}
    with open(folder / f"figures-{os.getpid()}.jsonl", "a", encoding="utf-8") as f:
        f.write(json.dumps(entry) + "\n")


def records(folder: str | os.PathLike) -> dict[str, tuple[str, Legibility]]:
    """What :func:`record` wrote into ``folder``: for each image's SHA-256, where it was
    shown and its measure (the first record of an image shown more than once)."""
    found: dict[str, tuple[str, Legibility]] = {}
    for path in sorted(Path(folder).glob("*.jsonl")):
        for line in path.read_text(encoding="utf-8").splitlines():
            entry = json.loads(line)
            digest, where = entry.pop("sha256"), entry.pop("where")
            entry["overlaps"] = tuple(tuple(pair) for pair in entry["overlaps"])
            found.setdefault(digest, (where, Legibility(**entry)))
    return found


def record_book_figures() -> bool:
    """In an IPython kernel, with :data:`REPORT_ENV` naming a folder: measure every
    figure the kernel displays as PNG and record it there. Returns whether it will.

    ``%matplotlib inline`` (re)registers the PNG formatter of figures when it runs, so
    the measuring wrapper is put around whichever formatter is registered before each cell.
    """
    folder = os.environ.get(REPORT_ENV)
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover
        return False
    shell = get_ipython()
    if not folder or shell is None:
        return False

    def wrap(*_) -> None:
        from matplotlib.figure import Figure

        formatter = shell.display_formatter.formatters["image/png"]
        try:
            shown = formatter.lookup_by_type(Figure)
        except KeyError:
            return
        if getattr(shown, "_dragon_recorded", False):
            return

        def measured(fig):
            data = shown(fig)
            png, meta = data if isinstance(data, tuple) else (data, None)
            if isinstance(png, str):  # base64
                import base64

                png = base64.b64decode(png)
            if png:
                width = png_width(png)
                scale = meta["width"] / width if meta and "width" in meta else 1.0
                redraw_after_crop(fig)  # Jupyter's PNG is cropped
                record(folder, png, legibility(fig, png, shown_scale=scale), "cell")
            return data

        measured._dragon_recorded = True
        formatter.for_type(Figure, measured)

    shell.events.register("pre_run_cell", wrap)
    return True
