"""The one explorer helper: a figure and printed lines for every state on a grid of controls.

Every widget of the book is ``explorer(figure, grids, text=..., play=...)``. Each grid is
the list of values one control can take (:func:`grid` for numbers, :func:`choice` for a
list of named options); the critical values of the question (the stop time, p*, the break
radius, v*) are added to the grid as marks, so that the answer itself is a state of the
widget. At construction the helper calls ``figure(**values)`` and ``text(**values)`` for
every combination of values, renders each figure once to a PNG and keeps the text, and
puts them in nested ``ipywidgets.Stack`` widgets whose shown child is linked in the page
(``jslink``) to the controls' ``index``. So the widget works wherever the page is opened,
with no kernel: the built book from disk, offline, or a live notebook. What it shows is
exactly what the static figure of the same function shows: the widget computes nothing
of its own, and a state off the grid is not shown.

``ipywidgets``, matplotlib's pyplot and PIL are imported inside the functions, so that
importing a figure module does not start them.
"""

from __future__ import annotations

import functools
import hashlib
import html
import io
import itertools
import json
import math
import os
import pickle
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..validation import check_choice, check_integer, check_number, check_positive
from . import legibility, style

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "Explorer",
    "Grid",
    "choice",
    "explorer",
    "grid",
    "palette_png",
    "render_png",
    "render_rgb",
]

MAX_STATES = 400
"""The most states one explorer may pre-render (about 50 kB and 0.2 s each)."""

CACHE_ENV = "DRAGON_WIDGET_CACHE"
"""If this environment variable names a folder, explorers given a ``key`` keep their
rendered states there and reuse them (the book's build sets it: a chapter and the
classroom page show the same widgets, and the tests execute the chapters again)."""


@dataclass(frozen=True)
class Grid:
    """The values one control of an explorer can take, in order.

    Attributes
    ----------
    description : str
        The control's label.
    values : tuple
        The values passed to the figure, in slider order (numbers or option values).
    labels : tuple of str
        What the control shows for each value (a mark's name follows its number).
    start : int
        The index of the first value shown.
    note : str
        How the grid is spaced, for the caption ("t every 5 s, and t*").
    kind : {"slider", "dropdown"}
        The control drawn.
    """

    description: str
    values: tuple
    labels: tuple[str, ...]
    start: int
    note: str
    kind: str = "slider"

    def __len__(self) -> int:
        return len(self.values)

    def index(self, value: Any) -> int:
        """The index of ``value`` (the nearest one for a number)."""
        if self.kind == "dropdown":
            return self.values.index(value)
        return int(np.argmin(np.abs(np.asarray(self.values, dtype=float) - float(value))))


def grid(
    description: str,
    low: float,
    high: float,
    step: float,
    *,
    start: float | None = None,
    marks: Mapping[str, float] | None = None,
    fmt: str = ".2f",
    unit: str = "",
    name: str | None = None,
    clip: bool = False,
) -> Grid:
    """A slider's grid: ``low`` to ``high`` every ``step``, with the ``marks`` added.

    Parameters
    ----------
    description : str
        The slider's label.
    low, high, step : float
        The regular part of the grid (``high`` included when it falls on a step).
    start : float, optional
        The first value shown (the nearest grid value); default ``low``.
    marks : mapping of str to float, optional
        Critical values by name ("p*": 0.450337...), inserted into the grid; a regular
        value closer than a hundredth of a step to a mark is replaced by the mark.
    fmt : str
        Format of the values in the slider's readout.
    unit : str
        The unit, for the caption ("s", "m").
    name : str, optional
        The quantity's name in the caption; default ``description``.
    clip : bool
        For marks and a start computed elsewhere (an answer that may fall outside a
        range the caller chose): drop the marks outside ``[low, high]`` and move ``start``
        into it, instead of raising.

    Raises
    ------
    ValueError
        If ``step`` is not positive, ``high`` is below ``low``, or (unless ``clip``) a
        mark or ``start`` lies outside ``[low, high]``.
    """
    step = check_positive("step", step)
    low = check_number("low", low)
    high = check_number("high", high, low=low)
    n = int(math.floor((high - low) / step * (1 + 1e-12))) + 1
    regular = low + step * np.arange(n)
    values = {round(float(v), 12): "" for v in regular}
    if clip:
        marks = {k: v for k, v in (marks or {}).items() if low <= v <= high}
        start = None if start is None else min(max(float(start), low), high)
    for label, mark in (marks or {}).items():
        mark = check_number(f"marks[{label!r}]", mark, low=low, high=high)
        near = [v for v in values if abs(v - mark) < step / 100 and not values[v]]
        for v in near:
            del values[v]
        values[float(mark)] = label
    ordered = sorted(values)
    labels = tuple(
        f"{format(v, fmt)} = {values[v]}" if values[v] else format(v, fmt) for v in ordered
    )
    first = low if start is None else check_number("start", start, low=low, high=high)
    where = int(np.argmin(np.abs(np.asarray(ordered) - first)))
    unit_text = f" {unit}" if unit else ""
    note = f"{name or description} every {step:g}{unit_text}"
    if marks:
        note += " and at " + ", ".join(marks)
    return Grid(description, tuple(ordered), labels, where, note)


def choice(
    description: str, options: Sequence[tuple[str, Any]], *, start: Any | None = None
) -> Grid:
    """A dropdown's grid: ``options`` as (label, value) pairs; ``start`` is a value."""
    if not options:
        raise ValueError(f"options must name at least one option; got {list(options)!r}")
    labels = tuple(str(label) for label, _ in options)
    values = tuple(value for _, value in options)
    first = values[0] if start is None else check_choice("start", start, values)
    return Grid(description, values, labels, values.index(first), "", kind="dropdown")


def render_png(fig: Figure, *, dpi: float = style.WIDGET_DPI, colours: int = 40) -> bytes:
    """``fig`` as a palette PNG (about a fifth of a full-colour PNG of a line figure),
    rendered at ``dpi``: the palette's own colours (:func:`style.named_colours`) kept
    exactly, the rest in ``colours`` colours (:func:`palette_png`).

    The same for the same new figure; a figure drawn before may come out a few pixels
    apart, since constrained layout moves the axes a little at every draw."""
    return palette_png(render_rgb(fig, dpi=dpi), colours=colours, keep=style.named_colours())


def render_rgb(fig: Figure, *, dpi: float = style.WIDGET_DPI):
    """``fig`` drawn at ``dpi``, as a PIL RGB image."""
    from PIL import Image

    fig.set_dpi(dpi)
    fig.canvas.draw()
    return Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).convert("RGB")


# Pillow's fast octree first splits every channel into four equal ranges, so all colours
# lighter than 192 in every channel share one cell with white, and with the octree's own
# palette a faint fill (the U-turn disc's 7 % lilac, 245 242 249) came out white. So
# every pixel drawn exactly in one of the palette's own colours (style.named_colours,
# white among them) keeps that colour as an entry of its own, and each octree cell's
# colour is the mean of its other pixels as drawn: white no longer outweighs the tint in
# its cell, and a thin line of a rare colour (arc 1's orange) keeps its colour too. At
# 40 cells the PNGs weigh what the octree's did at 64 (-8 to +1 %), with the pixels 2 to
# 5 times closer to the drawn ones on average (U-turn and coil-in states; session 17's
# notes).


def palette_png(image, *, colours: int = 40, keep: Sequence[tuple[int, int, int]] = ()) -> bytes:
    """The PIL RGB ``image`` as a palette PNG: each pixel drawn exactly in a colour of
    ``keep`` (8-bit RGB triples) keeps it; the others take ``colours`` colours, the cells
    of Pillow's fast octree, each the mean of its pixels as drawn (see the notes above;
    the mean is taken over every third pixel, the octree's own colour for a cell none of
    them falls in)."""
    from PIL import Image

    drawn = np.asarray(image)
    flat = drawn.reshape(-1, 3)
    code = (flat[:, 0].astype(np.int32) << 16) | (flat[:, 1].astype(np.int32) << 8) | flat[:, 2]
    slot = _kept_slots(tuple(keep))[code]  # 1 + the kept colour's place, 0: not kept
    used = np.flatnonzero(np.bincount(slot, minlength=len(keep) + 1)[1:])  # kept, drawn
    check_integer("colours", colours, low=1, high=256 - used.size)  # a PNG palette: 256
    cells = image.quantize(colours, method=Image.Quantize.FASTOCTREE)
    rank = np.zeros(len(keep) + 1, dtype=np.intp)
    rank[used + 1] = colours + np.arange(used.size)
    index = np.where(slot > 0, rank[slot], np.asarray(cells).reshape(-1))
    sample, seen = index[::3], flat[::3]
    count = np.bincount(sample, minlength=colours)[:colours]
    mean = np.stack(
        [np.bincount(sample, seen[:, c], minlength=colours)[:colours] for c in range(3)], 1
    )
    own = np.array(cells.getpalette()[: 3 * colours], dtype=float).reshape(-1, 3)
    own = np.vstack([own, np.zeros((colours - own.shape[0], 3))])  # fewer cells than asked
    means = np.where(count[:, None] > 0, mean / np.maximum(count, 1)[:, None], own)
    palette = np.vstack([np.rint(means), np.asarray(keep, dtype=float).reshape(-1, 3)[used]])
    out = Image.fromarray(index.reshape(drawn.shape[:2]).astype(np.uint8), "P")
    out.putpalette(palette.astype(np.uint8).reshape(-1).tolist())
    png = io.BytesIO()
    out.save(png, "PNG")
    return png.getvalue()


@functools.cache
def _kept_slots(keep: tuple[tuple[int, int, int], ...]) -> np.ndarray:
    """A table over every 24-bit colour code: 1 + the place of the colour in ``keep``, or 0
    (16 MB, made once a set of colours)."""
    table = np.zeros(1 << 24, dtype=np.uint8 if len(keep) < 255 else np.uint16)
    for k, (r, g, b) in enumerate(keep):
        if not table[(r << 16) | (g << 8) | b]:  # the first of repeated colours
            table[(r << 16) | (g << 8) | b] = k + 1
    return table


class Explorer:
    """An explorer: controls, then the figure and the text of the state they select.

    Attributes
    ----------
    widget : ipywidgets.VBox
        What a notebook shows (an ``Explorer`` displays as it).
    grids : dict of str to Grid
        Each control's grid, by the keyword its value is passed as.
    kwargs_widgets : tuple
        The controls (SelectionSlider or Dropdown), in order; their ``index`` selects the
        state.
    play : ipywidgets.Play or None
        The Play button, linked to the ``index`` of the control named ``play``.
    figure, text : callable
        The functions the states were made with (``figure(**values)`` draws a new one).
    links : tuple of ipywidgets.Link
        The links the page follows (``jslink``): each control's ``index`` to the
        ``selected_index`` of every stack at its level, and the Play's ``value`` to its
        control's ``index``.
    """

    def __init__(self, widget, grids, controls, stacks, states, play, links, figure, text):
        self.widget = widget
        self.figure, self.text = figure, text
        self.grids = grids
        self.kwargs_widgets = tuple(controls)
        self.play = play
        self.links = tuple(links)
        self._stacks = stacks  # level -> the Stack widgets at that depth
        self._states = states  # index tuple -> (png, text)

    def _ipython_display_(self) -> None:  # pragma: no cover - a notebook's display hook
        from IPython.display import display

        display(self.widget)

    @property
    def kwargs(self) -> dict[str, Any]:
        """The value of every control, by keyword."""
        return {
            name: g.values[c.index]
            for (name, g), c in zip(self.grids.items(), self.kwargs_widgets, strict=True)
        }

    @property
    def n_states(self) -> int:
        return len(self._states)

    def state(self, **values: Any) -> tuple[bytes, str]:
        """The PNG and the text kept for ``values`` (each the nearest grid value)."""
        key = tuple(g.index(values[name]) for name, g in self.grids.items())
        return self._states[key]

    def shown(self) -> tuple[bytes, str]:
        """The PNG and the text of the leaf the controls select: the one the stacks show.

        Walked by the controls' indices, not the stacks' own: in a kernel a stack's index
        is written both by its Python observer and by the page's link, and the page's
        messages can arrive after the kernel's own newer write (seen in JupyterLab under
        load), so a stack's index there can lag while the controls are right.
        """
        node = self._stacks[0][0]
        for control in self.kwargs_widgets:
            if not _is_stack(node):
                break
            node = node.children[control.index]
        image, readout = node.children
        return image.value, _readout_text(readout.value)

    def size_bytes(self) -> int:
        """The PNGs' and texts' bytes, what the page carries for this explorer."""
        return sum(len(png) + len(text.encode()) for png, text in self._states.values())


def _is_stack(node) -> bool:
    import ipywidgets as widgets

    return isinstance(node, widgets.Stack)


def _readout_html(text: str) -> str:
    return f'<pre class="dragon-readout">{html.escape(text)}</pre>' if text else ""


def _readout_text(value: str) -> str:
    if not value:
        return ""
    inner = value.removeprefix('<pre class="dragon-readout">').removesuffix("</pre>")
    return html.unescape(inner)


def explorer(
    figure: Callable[..., Figure],
    grids: Mapping[str, Grid],
    *,
    text: Callable[..., str] | None = None,
    play: str | None = None,
    interval_ms: int = 300,
    name: str = "explorer",
    dpi: float = style.WIDGET_DPI,
    key: object = None,
) -> Explorer:
    """The book's one explorer: a control for each grid, then the state they select.

    Parameters
    ----------
    figure : callable
        Called with one value of every grid by keyword; returns a matplotlib Figure,
        rendered once (:func:`render_png`) and closed.
    grids : mapping of str to Grid
        The keyword each control's value is passed as, in display order (:func:`grid`,
        :func:`choice`).
    text : callable, optional
        Called with the same keywords; its string is printed under the figure.
    play : str, optional
        The keyword of a slider to give a Play button (it steps through the grid).
    interval_ms : int
        The Play button's time per step, ms.
    name : str
        A name for the page (the widget's CSS class ``dragon-explorer-<name>``), which the
        browser tests use to find the widget.
    dpi : float
        Resolution of the rendered figures (``style.WIDGET_DPI``: 8.5 pt text is 12 px).
    key : object, optional
        Everything besides the values of the controls that ``figure`` and ``text``
        depend on (picklable), not the grids: the state for given values must be the same
        whatever grid they are on. With a key, and :data:`CACHE_ENV` naming a folder,
        each rendered state is kept there under a digest of the key, ``name``, ``dpi``,
        the source of ``dragon_lib``, the versions of matplotlib and Pillow and the
        state's values, and reused, by this explorer or another one on another grid; two
        processes rendering states of the same key share the work (a lock a state).

    Returns
    -------
    Explorer
        Its ``widget`` holds the controls, the nested stacks of states and a caption
        saying how each grid is spaced; ``state(**values)`` and ``shown()`` give the
        PNG and text kept and shown.

    Raises
    ------
    ValueError
        If ``play`` names no slider, or the grids make more than :data:`MAX_STATES`
        states.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt

    grids = dict(grids)
    if not grids:
        raise ValueError("grids must name at least one control; got none")
    sliders = [k for k, g in grids.items() if g.kind == "slider"]
    if play is not None:
        check_choice("play", play, sliders)
    check_integer("interval_ms", interval_ms, low=20)
    n_states = math.prod(len(g) for g in grids.values())
    if n_states > MAX_STATES:
        sizes = " x ".join(str(len(g)) for g in grids.values())
        raise ValueError(
            f"grids make {n_states} states ({sizes}); an explorer pre-renders at most "
            f"{MAX_STATES}: make a grid coarser"
        )

    names = list(grids)

    report = os.environ.get(legibility.REPORT_ENV)  # the book's build measures figures

    def render(values: dict[str, Any]) -> tuple[bytes, str, legibility.Legibility]:
        fig = figure(**values)
        png = render_png(fig, dpi=dpi)
        # kept with the state (3 % of its rendering), so a cached state is measured too
        measured = legibility.legibility(fig, png, dpi=dpi, column_px=legibility.WIDGET_PX)
        plt.close(fig)
        return png, text(**values) if text is not None else "", measured

    combos = {
        index: {k: grids[k].values[i] for k, i in zip(names, index, strict=True)}
        for index in itertools.product(*(range(len(g)) for g in grids.values()))
    }
    context = None if key is None else _digest((name, key, dpi, text is not None))
    rendered = _cached(context, combos, render)
    states = {index: (png, words) for index, (png, words, _) in rendered.items()}
    if report:
        for png, _, measured in rendered.values():
            legibility.record(report, png, measured, f"widget {name}")

    controls = [_control(g) for g in grids.values()]
    stacks: list[list] = [[] for _ in names]

    def build(prefix: tuple[int, ...]):
        level = len(prefix)
        if level == len(names):
            png, words = states[prefix]
            image = widgets.Image(value=png, format="png")  # its own size, or narrower
            image.add_class("dragon-state")
            return widgets.VBox([image, widgets.HTML(_readout_html(words))])
        children = [build((*prefix, i)) for i in range(len(grids[names[level]]))]
        stack = widgets.Stack(children, selected_index=grids[names[level]].start)
        stacks[level].append(stack)
        return stack

    root = build(())
    links = []
    for control, level in zip(controls, stacks, strict=True):
        for stack in level:
            links.append(widgets.jslink((control, "index"), (stack, "selected_index")))
            control.observe(_follow(stack), names="index")  # the same in Python

    player = None
    rows = []
    for keyword, control in zip(names, controls, strict=True):
        row = [control]
        if keyword == play:
            player = widgets.Play(
                value=control.index,
                min=0,
                max=len(grids[keyword]) - 1,
                step=1,
                interval=interval_ms,
                description="play",
                layout=widgets.Layout(width="auto", flex="0 0 auto"),
            )
            links.append(widgets.jslink((player, "value"), (control, "index")))
            player.observe(_follow(control, "index"), names="value")
            row = [player, control]
        rows.append(widgets.HBox(row, layout=widgets.Layout(flex_flow="row wrap")))
    notes = "; ".join(g.note for g in grids.values() if g.note)
    values = html.escape(json.dumps({k: list(g.values) for k, g in grids.items()}), quote=True)
    caption = widgets.HTML(
        f'<p class="dragon-grid-note" data-grids="{values}">{n_states} states computed when '
        f"the page was built{': ' + html.escape(notes) if notes else ''}.</p>"
    )
    box = widgets.VBox([*rows, root, caption], layout=widgets.Layout(max_width="100%"))
    box.add_class("dragon-explorer")
    box.add_class(f"dragon-explorer-{name}")
    return Explorer(box, grids, controls, stacks, states, player, links, figure, text)


def _digest(inputs: object) -> str | None:
    """A digest of ``inputs`` and of what renders them, or None if they do not pickle."""
    import matplotlib
    import PIL

    try:
        data = pickle.dumps(inputs, protocol=4)
    except (pickle.PicklingError, TypeError, AttributeError):
        return None
    h = hashlib.sha256(data)
    h.update(_source_digest().encode())
    h.update(f"{matplotlib.__version__} {PIL.__version__}".encode())
    return h.hexdigest()[:32]


@functools.cache
def _source_digest() -> str:
    """A digest of every source file of ``dragon_lib``: a change anywhere renews the cache."""
    h = hashlib.sha256()
    package = Path(__file__).resolve().parents[1]
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _cached(
    context: str | None,
    combos: Mapping[tuple[int, ...], dict[str, Any]],
    render: Callable[[dict[str, Any]], tuple],
) -> dict[tuple[int, ...], tuple]:
    """``render(values)`` for every state of ``combos``, each kept in the folder
    :data:`CACHE_ENV` names, under a digest of ``context`` and the state's values.

    A state is kept on its own, not with its grid: another grid through the same value
    (a lesson's coarser slider over a chapter's widget) reuses it. Each state has its
    own lock, so processes rendering states of the same ``context`` share the work and
    none renders a state twice: a process renders the states no other is rendering,
    then waits for the others' and reads them.
    """
    folder = os.environ.get(CACHE_ENV)
    if context is None or not folder:
        return {index: render(values) for index, values in combos.items()}
    directory = Path(folder) / context
    directory.mkdir(parents=True, exist_ok=True)
    paths = {}
    for index, values in combos.items():
        digest = hashlib.sha256(pickle.dumps(sorted(values.items()), protocol=4))
        paths[index] = directory / f"{digest.hexdigest()[:32]}.pickle"
    states = {index: _render_once(path, combos[index], render) for index, path in paths.items()}
    for index, state in states.items():  # rendered by another process: wait, then read
        if state is None:  # (or render it, if that process failed)
            states[index] = _render_once(paths[index], combos[index], render, wait=True)
    return states


def _render_once(path: Path, values, render, *, wait: bool = False) -> tuple | None:
    """The state kept at ``path``, else ``render(values)``, kept there, under the
    state's own lock; None, doing nothing, if another process holds that lock and
    ``wait`` is false."""
    if path.exists():  # kept: no lock needed (a state is written whole, then renamed)
        return _read_state(path)
    with open(path.with_suffix(".lock"), "w") as lock:
        if not _lock(lock, wait=wait):
            return None
        if path.exists():  # kept while this process waited
            return _read_state(path)
        state = render(values)
        partial = path.with_suffix(f".{os.getpid()}.tmp")
        with open(partial, "wb") as f:
            pickle.dump(state, f, protocol=4)
        os.replace(partial, path)
    return state


def _read_state(path: Path) -> tuple:
    with open(path, "rb") as f:
        return pickle.load(f)


def _lock(file, *, wait: bool = True) -> bool:
    """An exclusive lock on ``file`` until it is closed; without ``wait``, False at once
    if another process holds it. (No lock where fcntl is missing: True.)"""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no lock, at worst both render
        return True
    try:
        fcntl.flock(file.fileno(), fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
    except BlockingIOError:
        return False
    return True


def _control(g: Grid):
    import ipywidgets as widgets

    options = list(zip(g.labels, range(len(g)), strict=True))
    layout = widgets.Layout(width="100%", max_width=style.WIDGET_WIDTH)
    common = {
        "options": options,
        "index": g.start,
        "description": g.description,
        "style": {"description_width": "initial"},
        "layout": layout,
    }
    if g.kind == "dropdown":
        return widgets.Dropdown(**common)
    return widgets.SelectionSlider(continuous_update=True, **common)


def _follow(target, trait: str = "selected_index"):
    def update(change) -> None:
        setattr(target, trait, change["new"])

    return update
