"""The one explorer helper: grids with their marks, one rendered state per combination,
the stacks following the controls (in Python and through the page's links), the cache."""

import io
import itertools

import matplotlib

matplotlib.use("Agg")

import ipywidgets as widgets  # noqa: E402
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from drawn import assert_drawn_whole  # noqa: E402
from PIL import Image  # noqa: E402

from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz import widgets as vw
from dragon_lib.viz.widgets import choice, explorer, grid, render_png  # noqa: E402

# --- grids ----------------------------------------------------------------------------------


def test_grid_is_regular_with_its_marks_inserted():
    g = grid("p (m)", 0.40, 0.50, 0.02, start=0.44, marks={"p*": 0.450337}, fmt=".3f", unit="m")
    np.testing.assert_array_equal(g.values, [0.40, 0.42, 0.44, 0.450337, 0.46, 0.48, 0.50])
    assert g.labels[3] == "0.450 = p*" and g.labels[0] == "0.400"
    assert g.values[g.start] == 0.44 and g.index(0.449) == 3
    assert g.note == "p (m) every 0.02 m and at p*"
    assert g.kind == "slider" and len(g) == 7


def test_a_mark_replaces_the_regular_value_it_falls_on():
    g = grid("t (s)", -2.0, 1.0, 0.5, marks={"t*": 1e-9}, start=0.0)
    assert len(g) == 7 and g.values[4] == 1e-9 and g.labels[4].endswith("= t*")
    assert g.start == 4


def test_grid_keeps_its_last_value_against_round_off():
    g = grid("x", 0.0, 0.3, 0.1)
    assert len(g) == 4 and g.values[-1] == pytest.approx(0.3, abs=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"step": 0.0}, r"^step = 0.0 is invalid"),
        ({"high": -1.0}, r"^high = -1.0 is invalid"),
        ({"marks": {"p*": 2.0}}, r"^marks\['p\*'\] = 2.0 is invalid"),
        ({"start": 5.0}, r"^start = 5.0 is invalid"),
    ],
)
def test_grid_rejects_bad_input(kwargs, message):
    args = {"low": 0.0, "high": 1.0, "step": 0.25} | kwargs
    with pytest.raises(ValueError, match=message):
        grid("x", **args)


def test_choice_is_a_dropdown_of_named_values():
    g = choice("reading", [("inward", "in"), ("as printed", "out")], start="out")
    assert g.values == ("in", "out") and g.labels == ("inward", "as printed")
    assert g.start == 1 and g.kind == "dropdown" and g.index("in") == 0
    with pytest.raises(ValueError, match="^start = 'x' is invalid"):
        choice("reading", [("inward", "in")], start="x")
    with pytest.raises(ValueError, match="^options must name at least one"):
        choice("reading", [])


# --- rendering ------------------------------------------------------------------------------


def _figure(a, b="x"):
    fig, ax = plt.subplots(figsize=(2.0, 1.5))
    ax.set_title(f"{a} {b}", fontsize=style.SMALL_PT)
    return fig


def test_render_png_is_a_deterministic_palette_image_at_the_widget_dpi():
    fig = _figure(1)
    png = render_png(fig)
    assert png == render_png(fig)
    image = Image.open(io.BytesIO(png))
    assert image.mode == "P" and image.size == (round(2.0 * 104), round(1.5 * 104))
    assert style.WIDGET_DPI == 104 and style.SMALL_PT * style.WIDGET_DPI / 72 >= 12
    assert style.WIDGET_IN * style.WIDGET_DPI <= 684  # a widget's width at 1280 px
    plt.close(fig)


def _faint_disc_figure():
    """A figure like the U-turn's: a disc filled at 7 % of the disc colour, its rim,
    the palette's curves and some text on white."""
    from matplotlib.patches import Circle

    fig, ax = plt.subplots(figsize=(3.0, 3.0))
    ax.add_patch(Circle((0, 0), 1.0, fc=style.DISC, alpha=0.07, ec="none"))
    ax.add_patch(Circle((0, 0), 1.0, fill=False, ec=style.DISC, ls="--", lw=1.0))
    x = np.linspace(-1.2, 1.2, 200)
    for k, colour in enumerate([style.HEAD, style.BODY, style.CURVE]):
        ax.plot(x, 0.3 * np.sin(3 * x + k), color=colour, lw=1.2)
    for k, colour in enumerate(style.ARCS):  # thin lines of rare colours
        ax.plot(x[:40], 0.9 - 0.1 * k + 0.05 * x[:40], color=colour, lw=1.6)
    ax.set(xlim=(-1.3, 1.3), ylim=(-1.3, 1.3), aspect="equal", title="a faint disc")
    return fig


def test_the_palette_keeps_faint_fills_and_the_drawn_colours():
    """The palette image against the figure as drawn: the disc's faint fill (7 % of the
    disc colour over white, each channel above 192: in white's octree cell) within 3
    levels nearly everywhere it is drawn (a few pixels where a curve crosses it share a
    colour with the curve's rim: within 8), not turned white; every pixel drawn in one of the palette's own
    colours exactly that colour (thin lines of arc 1's orange and arc 2's magenta too);
    every pixel within 1 level on average. Pillow's fast octree with its own palette
    fails the fill (13 levels off), the named colours (1 to 2 off) and the mean (about 3
    levels); without the kept colours, the cells' means fail the named colours."""
    fig = _faint_disc_figure()
    drawn = vw.render_rgb(fig)
    plt.close(fig)
    a = np.asarray(drawn).astype(int)
    fill = np.asarray(mcolors.to_rgb(style.DISC)) * 255 * 0.07 + 255 * 0.93
    inside = np.all(np.abs(a - fill) <= 1.0, axis=-1)
    assert inside.sum() > 10_000 and np.all(fill > 192)  # there, and in white's octree cell
    png = vw.palette_png(drawn, keep=style.named_colours())
    shown = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    for colour in [style.HEAD, style.BODY, style.CURVE, style.DISC, *style.ARCS]:
        rgb = np.rint(np.asarray(mcolors.to_rgb(colour)) * 255)
        drawn_in = np.all(a == rgb, axis=-1)
        assert drawn_in.sum() >= 20 and np.all(shown[drawn_in] == rgb), colour
    off = np.abs(shown[inside] - a[inside]).max(axis=-1)
    assert np.mean(off <= 3) >= 0.995 and off.max() <= 8  # turned white: 13 levels off
    assert np.abs(shown - a).mean() <= 1.0
    # a PNG palette holds 256 colours: the kept ones drawn (white among them) and
    # the octree's cells
    kept = len(set(map(tuple, a.reshape(-1, 3).tolist())) & set(style.named_colours()))
    for wrong in (250, 0, 2.5):
        with pytest.raises(
            ValueError, match=rf"^colours = {wrong} .*1 <= colours <= {256 - kept}$"
        ):
            vw.palette_png(drawn, colours=wrong, keep=style.named_colours())
    vw.palette_png(drawn, colours=256 - kept, keep=style.named_colours())  # the most


# --- the explorer ---------------------------------------------------------------------------


def _recording():
    calls = []

    def figure(**values):
        calls.append(values)
        return _figure(**values)

    def text(**values):
        return f"a = {values['a']:g}, b = {values['b']}"

    return calls, figure, text


def test_every_combination_is_rendered_once_and_closed():
    calls, figure, text = _recording()
    a = grid("a", 0.0, 1.0, 0.5, start=0.5)
    b = choice("b", [("ex", "x"), ("why", "y")])
    view = explorer(figure, {"a": a, "b": b}, text=text)
    expected = [{"a": va, "b": vb} for va, vb in itertools.product(a.values, b.values)]
    assert calls == expected and view.n_states == 6
    assert plt.get_fignums() == []
    assert view.kwargs == {"a": 0.5, "b": "x"}
    png, words = view.shown()
    assert words == "a = 0.5, b = x" and png == render_png(_figure(0.5, "x"))
    assert view.state(a=1.0, b="y")[1] == "a = 1, b = y"
    plt.close("all")


def test_the_stacks_follow_the_controls_and_the_page_links_them():
    _, figure, text = _recording()
    a = grid("a", 0.0, 1.0, 0.5)
    b = choice("b", [("ex", "x"), ("why", "y")])
    view = explorer(figure, {"a": a, "b": b}, text=text, play="a")
    slider, menu = view.kwargs_widgets
    assert isinstance(slider, widgets.SelectionSlider) and isinstance(menu, widgets.Dropdown)
    assert [label for label, _ in slider.options] == ["0.00", "0.50", "1.00"]
    slider.index, menu.index = 2, 1
    assert view.kwargs == {"a": 1.0, "b": "y"} and view.shown() == view.state(a=1.0, b="y")
    outer, inner = view._stacks
    assert outer[0].selected_index == 2 and all(s.selected_index == 1 for s in inner)
    view.play.value = 1  # the Play drives the slider
    assert slider.index == 1 and view.shown()[1] == "a = 0.5, b = y"
    assert outer[0].selected_index == 1
    # in the page, the links do what the observers do here: one per stack, one for Play
    pairs = {(link.source[0], link.source[1], link.target[1]) for link in view.links}
    assert len(outer) == 1 and len(inner) == 3 and len(view.links) == 1 + 3 + 1
    assert all((slider, "index", "selected_index") in pairs for _ in outer)
    assert (view.play, "value", "index") in pairs and (menu, "index", "selected_index") in pairs
    links_to = {id(link.target[0]) for link in view.links}
    assert {id(s) for s in outer + inner} <= links_to
    assert (view.play.min, view.play.max) == (0, 2)
    caption = view.widget.children[-1].value
    assert "6 states computed when the page was built: a every 0.5." in caption
    assert "dragon-explorer" in view.widget._dom_classes
    plt.close("all")


def test_explorer_rejects_bad_input():
    _, figure, _ = _recording()
    a = grid("a", 0.0, 1.0, 0.5)
    b = choice("b", [("ex", "x")])
    with pytest.raises(ValueError, match=r"^play = 'b' is invalid; valid: one of \('a',\)"):
        explorer(figure, {"a": a, "b": b}, play="b")
    with pytest.raises(ValueError, match="^grids must name at least one control"):
        explorer(figure, {})
    big = grid("c", 0.0, 1.0, 0.001)
    with pytest.raises(ValueError, match=r"^grids make 1001 states \(1001\); .* at most 400"):
        explorer(figure, {"a": big})
    assert vw.MAX_STATES == 400


def test_the_cache_renders_once_and_a_new_key_renders_again(tmp_path, monkeypatch):
    monkeypatch.setenv(vw.CACHE_ENV, str(tmp_path))
    calls, figure, text = _recording()
    grids = {"a": grid("a", 0.0, 1.0, 0.5), "b": choice("b", [("ex", "x")])}
    first = explorer(figure, grids, text=text, key=("k", 1))
    assert len(calls) == 3 and len(list(tmp_path.glob("*/*.pickle"))) == 3  # one a state
    again = explorer(figure, grids, text=text, key=("k", 1))
    assert len(calls) == 3 and again._states == first._states  # from the cache
    explorer(figure, grids, text=text, key=("k", 2))
    assert len(calls) == 6 and len(list(tmp_path.glob("*/*.pickle"))) == 6
    explorer(figure, grids, text=text)  # no key: never cached
    assert len(calls) == 9
    monkeypatch.delenv(vw.CACHE_ENV)
    explorer(figure, grids, text=text, key=("k", 1))  # no folder: rendered
    assert len(calls) == 12
    plt.close("all")


def test_another_grid_reuses_the_states_it_shares(tmp_path, monkeypatch):
    """A lesson's coarser slider over a chapter's widget renders only its new values."""
    monkeypatch.setenv(vw.CACHE_ENV, str(tmp_path))
    calls, figure, text = _recording()
    fine = {"a": grid("a", 0.0, 1.0, 0.25, marks={"star": 0.4}), "b": choice("b", [("ex", "x")])}
    chapter = explorer(figure, fine, text=text, key="same")
    assert len(calls) == 6
    coarse = {"a": grid("a", 0.0, 1.5, 0.5), "b": choice("b", [("ex", "x")])}  # 1.5 is new
    lesson = explorer(figure, coarse, text=text, key="same")
    assert len(calls) == 7 and calls[-1] == {"a": 1.5, "b": "x"}
    for a in (0.0, 0.5, 1.0):
        assert lesson.state(a=a, b="x") == chapter.state(a=a, b="x")
    plt.close("all")


def _render_slowly(folder, log) -> None:
    """In a process of its own: an explorer of six slow states under one key, each
    rendering written to ``log`` with the process's id."""
    import os
    import time

    os.environ[vw.CACHE_ENV] = str(folder)

    def figure(a):
        with open(log, "a") as f:
            f.write(f"{os.getpid()} {a}\n")
        time.sleep(0.3)
        return _figure(a=a, b="x")

    explorer(figure, {"a": grid("a", 0.0, 1.0, 0.2)}, key="shared")


@pytest.mark.slow
def test_two_processes_share_the_states_of_one_key(tmp_path):
    """A chapter and its lesson (or a test) building the same widget at once: each state
    is rendered once, by one of them, and both render (a lock a state, not one for all:
    one lock made the second wait for all of the first's states)."""
    import multiprocessing

    context = multiprocessing.get_context("fork")
    log = tmp_path / "rendered.log"
    processes = [context.Process(target=_render_slowly, args=(tmp_path, log)) for _ in "ab"]
    for process in processes:
        process.start()
    for process in processes:
        process.join(60)
        assert process.exitcode == 0
    rendered = [line.split() for line in log.read_text().splitlines()]
    assert sorted(float(a) for _, a in rendered) == [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    assert len({pid for pid, _ in rendered}) == 2, rendered
    assert len(list(tmp_path.glob("*/*.pickle"))) == 6


def test_the_cache_key_covers_the_library_source(tmp_path, monkeypatch):
    monkeypatch.setenv(vw.CACHE_ENV, str(tmp_path))
    grids = {"a": grid("a", 0.0, 1.0, 0.5)}
    before = vw._digest(("n", 1, grids, 104, True))
    monkeypatch.setattr(vw, "_source_digest", lambda: "another source")
    assert vw._digest(("n", 1, grids, 104, True)) != before
    assert vw._digest((lambda: 0,)) is None  # not picklable: not cached


# --- the explorers' figures fit the column, their text >= 12 px ------------------------------


def _widget_figures():
    import dragon_lib
    from dragon_lib import viz

    stop = dragon_lib.collision_stop()
    m = dragon_lib.coil_in([0.0, 100.0])
    turn = dragon_lib.u_turn([14.0], head_speed=1.0)
    model = viz.limit_cycle.LimitCycle(reading="inward")
    yield "coil-in", viz.dragon.plot_dragon(m, 1)
    yield "contact", viz.stopping.plot_contact(stop.motion, -1, pair=stop.benches)
    yield "pitch", viz.pitch.plot_pitch_state(0.45, 4.6, stacked=True)
    yield "u-turn", viz.uturn.plot_u_turn_moment(2.0, 4.5, 10.0)
    yield "speed", viz.head_speed.plot_speed_state(turn, 0, limit_m_s=2.0, stacked=True)
    yield "limit-cycle", viz.limit_cycle.plot_trajectories(model, [0.05], width_in=style.WIDGET_IN)


@pytest.mark.slow
def test_every_explorer_figure_fits_the_column_with_readable_text():
    """The figures the six explorers render (the same functions they call): at most
    ``style.WIDGET_IN`` wide, so shown at their own size in a 1280 px window, no text
    smaller than ``style.SMALL_PT`` (12.3 px at ``style.WIDGET_DPI``), and nothing cut
    off: a widget shows the whole figure, not a crop round what was drawn (the U-turn's
    cut its title's first line)."""
    from matplotlib.text import Text

    for name, fig in _widget_figures():
        width_in = fig.get_size_inches()[0]
        assert width_in <= style.WIDGET_IN, f"{name}: {width_in} in wide"
        render_png(fig)  # as the widget draws it
        assert_drawn_whole(fig, name)
        sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_text() and t.get_visible()]
        assert min(sizes) >= style.SMALL_PT, f"{name}: text of {min(sizes)} pt"
        plt.close(fig)


def test_clip_drops_marks_outside_and_moves_the_start_in():
    g = grid("s", 10.0, 14.0, 2.0, start=14.48, marks={"fastest": 14.48, "in": 11.0}, clip=True)
    assert g.values == (10.0, 11.0, 12.0, 14.0) and g.values[g.start] == 14.0
    with pytest.raises(ValueError, match=r"^marks\['fastest'\] = 14.48 is invalid"):
        grid("s", 10.0, 14.0, 2.0, marks={"fastest": 14.48})
