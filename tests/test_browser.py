"""The built book, opened in headless Chromium with the network off.

Every page of the table of contents is loaded from ``_build/html`` (``DRAGON_BOOK_HTML``
elsewhere) and must: make no request to the network and have no request fail; throw no
JavaScript exception; have every formula typeset by MathJax, with no TeX error; show
every widget the chapter's cells build in its initial state (its controls and its figure
or text); give every animation its player (frame, slider, buttons with icons); load every
image. Screenshots of each page's top and of its first widget and player go to
``_build/screenshots`` (``DRAGON_SCREENSHOTS``).

``bash scripts/run test`` builds the book first. Where no Chromium is installed the tests
are skipped, saying so; under CI (``CI`` set) a missing browser or book is a failure.
"""

from __future__ import annotations

import functools
import os
import re
import time
from pathlib import Path

import pytest
from browser import Browser, ProtocolError, find_chromium
from built import HTML, absent

ROOT = Path(__file__).resolve().parents[1]
SHOTS = Path(os.environ.get("DRAGON_SCREENSHOTS", ROOT / "_build" / "screenshots"))


def _toc_pages() -> list[str]:
    toc = (ROOT / "_toc.yml").read_text()
    return re.findall(r"^(?:root|\s*- file):\s*(\S+)", toc, re.MULTILINE)


PAGES = _toc_pages()
EXPLORER_CALL = re.compile(r"\w_explorer\(")  # a cell building a widget (viz.*.*_explorer)
ANIMATION_CALL = re.compile(r"\banimate_\w+\(")


def _widget_pages() -> list[str]:
    found = []
    for page in PAGES:
        source = next((ROOT / page).parent.glob(Path(page).name + ".*"), None)
        if source is not None and EXPLORER_CALL.search(source.read_text()):
            found.append(page)
    return found


WIDGET_PAGES = _widget_pages()  # the pages whose chapter builds a widget

# Waits until MathJax has typeset, the widgets have rendered, the fonts and images have
# loaded; then reports what the page shows.
INSPECT = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  if (window.MathJax && MathJax.startup) await MathJax.startup.promise;
  const viewScripts = document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]');
  const start = Date.now();
  while (document.querySelectorAll('.dragon-explorer').length < viewScripts.length
         && Date.now() - start < 30000) await sleep(100);
  await document.fonts.ready;
  await Promise.all([...document.images].map(i => i.complete ? null
      : new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); })));
  await sleep(300);  // the widgets' own MathJax passes, the players' first frame
  const shown = el => { const b = el.getBoundingClientRect(); return b.width > 0 && b.height > 0; };
  const maths = [...document.querySelectorAll('.math')];
  const widgets = [...document.querySelectorAll('.dragon-explorer')].map(w => ({
    labels: [...w.querySelectorAll('.widget-label, .widget-play')].map(l => l.textContent.trim()).filter(t => t),
    controls: w.querySelectorAll('.widget-slider, .widget-hslider, .widget-dropdown, .widget-play, .widget-toggle-buttons, .widget-radio').length,
    readouts: [...w.querySelectorAll('.widget-readout')].map(r => r.textContent.trim()),
    figures: [...w.querySelectorAll('img.dragon-state')].filter(i => i.naturalWidth > 0 && shown(i)).length,
    texts: [...w.querySelectorAll('pre.dragon-readout')].filter(p => shown(p) && p.textContent.trim()).length,
    shown: shown(w),
  }));
  const players = [...document.querySelectorAll('.animation')].map(a => ({
    frame: [...a.querySelectorAll('img')].some(i => i.naturalWidth > 0 && shown(i)),
    slider: a.querySelectorAll('input[type=range]').length,
    buttons: a.querySelectorAll('button').length,
    iconsShown: [...a.querySelectorAll('button')].filter(b => [...b.querySelectorAll('i, svg')].some(shown)).length,
  }));
  return {
    maths: maths.length,
    typeset: maths.filter(m => m.querySelector('mjx-container')).length,
    texErrors: document.querySelectorAll('mjx-merror').length,
    rawTex: maths.filter(m => !m.querySelector('mjx-container') && /\\[a-zA-Z]+/.test(m.textContent)).map(m => m.textContent.slice(0, 60)),
    viewScripts: viewScripts.length,
    widgetErrors: [...document.querySelectorAll('.jupyter-widgets')].filter(e => /Error displaying widget/.test(e.textContent)).length,
    widgets, players,
    brokenImages: [...document.images].filter(i => !i.naturalWidth).map(i => i.src),
  };
})()
"""


# the element scrolled to the top of the window, and its box in page coordinates
BOX = """(() => { const e = document.querySelector('%s'); if (!e) return null;
  e.scrollIntoView({block: 'start'});
  const b = e.getBoundingClientRect(); return [b.x + scrollX, b.y + scrollY, b.width, b.height]; })()"""


@pytest.fixture(scope="module")
def chromium():
    executable = find_chromium()
    if executable is None:
        absent(
            "no Chromium installed (apt install chromium, or set DRAGON_CHROMIUM): "
            "the book is not checked in a browser"
        )
    if not (HTML / "index.html").exists():
        absent(
            f"no built book in {HTML}: 'bash scripts/run book' builds it "
            "('bash scripts/run test' does so first)"
        )
    with Browser(executable, width=1280, height=1600) as browser:
        yield browser


def test_the_tabs_a_test_opens_are_closed(chromium):
    """What the ``browser`` fixture does after each test: no tab it opened stays open."""
    first, second = chromium.page(), chromium.page()
    first.close()
    first.close()  # twice is harmless
    chromium.close_pages()

    def still_open():  # a tab closes soon after the command returns, not at once
        targets = chromium.call("Target.getTargets")["targetInfos"]
        return {first.target, second.target} & {t["targetId"] for t in targets}

    deadline = time.monotonic() + 10
    while still_open() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not still_open()
    assert chromium.events(second.session) == []  # its events are forgotten too


def test_a_first_visit_logs_no_error():
    """A reader's first page, in a browser that has stored nothing for the book yet (the
    theme keeps the colour mode in localStorage after the first page): no error logged
    (the theme's "Got invalid theme mode" came with the mode it was given unset)."""
    executable = find_chromium()
    if executable is None or not (HTML / "index.html").exists():
        absent("needs Chromium and the built book")
    with Browser(executable, width=1280, height=1600) as fresh:
        tab = fresh.page()
        tab.goto((HTML / "book" / "01_introduction.html").as_uri())
        tab.evaluate(INSPECT, timeout=90)
        assert tab.evaluate("document.documentElement.dataset.mode") == "auto"
        assert tab.console_errors() == [] and tab.exceptions() == []


PAGE_BUDGET_BYTES = 15_000_000  # a page with everything it loads
BOOK_BUDGET_BYTES = 150_000_000  # the whole built book


@pytest.mark.parametrize("page", PAGES)
def test_page_renders_offline(browser, page):
    """The checks of the module's docstring, and the page's weight: with every file it
    loads once its widgets have rendered, at most 15 MB (counted by the browser: the bytes
    of every request the page made). Then, on a page with widgets, every control of every
    widget is moved (:func:`_every_widget_follows_its_controls`). One visit of the page
    does all three."""
    source = next((ROOT / page).parent.glob(Path(page).name + ".*"))
    html = HTML / (page + ".html")
    assert html.exists(), f"{page}: not in the built book ({html})"
    assert html.stat().st_mtime >= source.stat().st_mtime, (
        f"{html} is older than {source}: rebuild the book ('bash scripts/run book')"
    )
    text = source.read_text()

    tab = browser.page()
    tab.goto(html.as_uri())
    tab.evaluate(WIDGET_JS)
    seen = tab.evaluate(INSPECT, timeout=90)
    tab.evaluate(f"__dragon.ready({seen['viewScripts']})", timeout=90)
    loaded = sum(
        e["params"].get("encodedDataLength", 0)
        for e in browser.events(tab.session)
        if e["method"] == "Network.loadingFinished"
    )

    name = page.replace("/", "_")
    tab.screenshot(SHOTS / f"{name}.png")
    for selector, suffix in ((".dragon-explorer", "widget"), (".animation", "player")):
        box = tab.evaluate(BOX % selector)  # measured now: the layout settles as frames load
        if box:
            x, y, w, h = box
            clip = {"x": x, "y": y, "width": w, "height": min(h, 1500)}  # within the window
            tab.screenshot(SHOTS / f"{name}_{suffix}.png", clip=clip)

    assert tab.network_requests() == [], f"{page} asks the network for files"
    assert tab.failed_requests() == [], f"{page}: requests failed"
    assert tab.exceptions() == [], f"{page}: JavaScript exceptions"
    assert tab.console_errors() == [], f"{page}: errors logged"

    # the maths: every formula typeset, none an error
    assert seen["typeset"] == seen["maths"], f"{page}: formulas left as TeX: {seen['rawTex']}"
    assert seen["texErrors"] == 0, f"{page}: {seen['texErrors']} TeX errors"
    if "$" in text:
        assert seen["maths"] > 0, f"{page}: the source has maths but the page none"
    # a displayed equation as large as the text's formulas, unless it is too wide for that
    assert _settled(tab, "'equationsFitted' in document.documentElement.dataset", timeout=60)
    sizes = tab.evaluate(EQUATION_SIZES)
    if sizes is not None:
        assert sizes["wrong"] == [], f"{page}: displayed equations set smaller: {sizes}"

    # the widgets: every one saved in the page rendered, with controls and a figure/text
    if EXPLORER_CALL.search(text):
        assert seen["viewScripts"] >= 1, f"{page}: the chapter builds a widget but none was saved"
    assert len(seen["widgets"]) == seen["viewScripts"], f"{page}: widgets not rendered: {seen}"
    assert seen["widgetErrors"] == 0
    for widget in seen["widgets"]:
        assert widget["shown"] and widget["controls"] >= 1, (
            f"{page}: a widget has no controls: {widget}"
        )
        assert all(widget["readouts"]), f"{page}: a slider shows no value: {widget}"
        assert widget["figures"] + widget["texts"] >= 1, (
            f"{page}: a widget shows no initial output: {widget}"
        )

    # the animations: a player each, with its first frame, slider and buttons with icons
    if ANIMATION_CALL.search(text):
        assert seen["players"], f"{page}: the chapter animates but the page has no player"
    for player in seen["players"]:
        assert player["frame"] and player["slider"] == 1, f"{page}: {player}"
        assert player["buttons"] >= 9 and player["iconsShown"] == player["buttons"], (
            f"{page}: {player}"
        )

    assert seen["brokenImages"] == [], f"{page}: images did not load"
    assert 0 < loaded <= PAGE_BUDGET_BYTES, f"{page}: {loaded / 1e6:.1f} MB loaded"
    if page in WIDGET_PAGES:
        _every_widget_follows_its_controls(tab, page, seen["viewScripts"])


@pytest.mark.slow
def test_classroom_pages_gather_the_widgets(browser):
    """The two lesson pages have the sliders the teacher's guide names, each in its first
    view."""
    labels, widgets = [], []
    for name in ("10_lesson_1", "10_lesson_2"):
        page = HTML / "book" / f"{name}.html"
        assert page.exists(), f"no lesson page {page}"
        tab = browser.page()
        tab.goto(page.as_uri())
        seen = tab.evaluate(INSPECT, timeout=90)
        labels += [label for widget in seen["widgets"] for label in widget["labels"]]
        widgets += seen["widgets"]
    for wanted in ("t (s)", "pitch (m)", "head speed (m/s)", "ratio k", "entry radius R (m)"):
        assert any(label.startswith(wanted) for label in labels), f"no '{wanted}' slider: {labels}"
    assert all(w["figures"] >= 1 for w in widgets), widgets


# Presses each widget's Play button, waits, and reports the slider's value before and after.
PLAY = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const start = Date.now();
  while (!document.querySelector('.widget-play button') && Date.now() - start < 30000)
    await sleep(100);
  const out = [];
  for (const play of document.querySelectorAll('.widget-play')) {
    const box = play.closest('.dragon-explorer');
    const readout = () => box.querySelector('.noUi-handle').getAttribute('aria-valuenow');
    const icon = () => { const i = play.querySelector('button i');
                         return i ? i.className : null; };
    const before = readout(), iconBefore = icon();
    play.querySelector('button').click();
    await sleep(1500);
    const after = readout(), iconPlaying = icon();
    play.querySelectorAll('button')[1].click();  // stop
    await sleep(300);
    out.push({before, after, iconBefore, iconPlaying, iconStopped: icon()});
  }
  return out;
})()
"""


# Each shown displayed equation's size, against MathJax's own (which scales every formula
# to the text's x-height; an inline one shows it): the same, or, where the equation is too
# wide for the column at that size, smaller but at least 70 % of it (dragon-pages.js).
EQUATION_SIZES = r"""
(() => {
  const shown = m => m.getBoundingClientRect().width > 0;
  const shown_ = [...document.querySelectorAll('mjx-container[display="true"]')].filter(shown);
  const inline = [...document.querySelectorAll('article p mjx-container:not([display="true"])')]
    .filter(shown);
  if (!shown_.length || !inline.length) return null;
  const scale = m => parseFloat(getComputedStyle(m).fontSize)
    / parseFloat(getComputedStyle(m.parentElement).fontSize);
  const own = scale(inline[0]);
  const wrong = [];
  for (const m of shown_) {
    const now = scale(m);
    if (Math.abs(now - own) < 2e-3) continue;
    const set = m.style.fontSize;
    m.style.fontSize = m.dataset.mathjaxSize === undefined ? '' : m.dataset.mathjaxSize;
    const atOwn = scale(m), tooWide = m.scrollWidth > m.clientWidth + 1;
    m.style.fontSize = set;
    if (!(Math.abs(atOwn - own) < 2e-3 && tooWide && now < own && now >= 0.7 * own - 2e-3)) {
      wrong.push({tex: m.textContent.slice(0, 40), now, atOwn, own, tooWide});
    }
  }
  return {own, shown: shown_.length, wrong};
})()
"""


@pytest.mark.parametrize("page", ["book/04_coiling_in", "book/10_lesson_1"])
def test_play_buttons_play(browser, page):
    """A widget's Play steps its slider in the static page, with no exception, and its
    icon turns to pause while it plays (the theme's Font Awesome script must leave it)."""
    tab = browser.page()
    tab.goto((HTML / (page + ".html")).as_uri())
    played = tab.evaluate(PLAY, timeout=90)
    assert played, f"{page}: no Play button"
    assert tab.exceptions() == [], f"{page}: JavaScript exceptions when playing"
    for p in played:
        assert float(p["after"]) > float(p["before"]), f"{page}: Play did not move: {p}"
        assert p["iconBefore"] == "fa fa-play" and p["iconPlaying"] == "fa fa-pause", p
        assert p["iconStopped"] == "fa fa-play", p


# --- every widget, moved as a reader moves it -----------------------------------------------

# Helpers put in the page: each explorer's name, grids and controls, and the state shown.
WIDGET_JS = r"""
window.__dragon = (() => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const shown = el => { const b = el.getBoundingClientRect(); return b.width > 0 && b.height > 0; };
  const boxes = () => [...document.querySelectorAll('.dragon-explorer')];
  const controls = w => [...w.querySelectorAll('.widget-slider, .widget-dropdown')];
  const index = c => c.classList.contains('widget-dropdown')
      ? c.querySelector('select').selectedIndex
      : Number(c.querySelector('.noUi-handle').getAttribute('aria-valuenow'));
  async function ready(n) {
    const start = Date.now();
    while (boxes().length < n && Date.now() - start < 60000) await sleep(100);
    await sleep(300);
    return boxes().length;
  }
  function info(i) {
    const w = boxes()[i];
    const name = [...w.classList].find(c => c.startsWith('dragon-explorer-')).slice(16);
    const grids = JSON.parse(w.querySelector('p.dragon-grid-note').dataset.grids);
    const kinds = controls(w).map(c => c.classList.contains('widget-dropdown') ? 'dropdown' : 'slider');
    return {name, grids, kinds};
  }
  async function state(i) {
    await sleep(50);
    const w = boxes()[i];
    const img = [...w.querySelectorAll('img.dragon-state')].filter(shown);
    const pre = [...w.querySelectorAll('pre.dragon-readout')].filter(shown);
    let png = null;
    if (img.length === 1) {
      const bytes = new Uint8Array(await (await fetch(img[0].src)).arrayBuffer());
      let s = ''; for (const b of bytes) s += String.fromCharCode(b);
      png = btoa(s);
    }
    return {indices: controls(w).map(index), images: img.length, png,
            text: pre.length ? pre[0].textContent : '', texts: pre.length,
            width: img.length ? img[0].clientWidth : 0,
            naturalWidth: img.length ? img[0].naturalWidth : 0};
  }
  function handle(i, c) {  // a slider's handle, scrolled into view and focused: its centre
    const h = controls(boxes()[i])[c].querySelector('.noUi-handle');
    h.scrollIntoView({block: 'center'}); h.focus();
    const b = h.getBoundingClientRect();
    return [b.x + b.width / 2, b.y + b.height / 2];
  }
  function track(i, c) {
    const t = controls(boxes()[i])[c].querySelector('.noUi-target').getBoundingClientRect();
    return [t.x, t.width, t.y + t.height / 2];
  }
  function choose(i, c, k) {  // a menu's option, chosen as a reader does
    const select = controls(boxes()[i])[c].querySelector('select');
    select.selectedIndex = k;
    select.dispatchEvent(new Event('change', {bubbles: true}));
  }
  return {ready, info, state, handle, track, choose};
})();
"""


@functools.cache
def _contest_motions():
    """Question 1's motion and question 2's stop, computed once for every page checked."""
    import numpy as np

    import dragon_lib
    from dragon_lib.contest import Q1_TIMES_S

    return dragon_lib.coil_in(np.asarray(Q1_TIMES_S)), dragon_lib.collision_stop()


def _expected(name: str, values: dict) -> tuple[str | None, callable]:
    """The text the library prints and a function drawing the figure, for ``values``."""
    import numpy as np

    import dragon_lib
    from dragon_lib import viz
    from dragon_lib.coiling import key_handle_table
    from dragon_lib.head_speed import at_head_speed
    from dragon_lib.limit_cycle import LimitCycle
    from dragon_lib.pitch import clearance_curve
    from dragon_lib.stopping import motion_near, pair_clearance_text

    if name == "coil-in":
        t = values["t"]
        motion = _contest_motions()[0]
        k = int(np.argmin(np.abs(motion.t - t)))
        alone = dragon_lib.coil_in([0.0, t])  # the moment computed again, on its own
        return key_handle_table(alone, 1), lambda: viz.dragon.plot_dragon(motion, k)
    if name == "contact":
        stop = _contest_motions()[1]
        offset = values["offset"]
        near = motion_near(stop, [stop.t + offset])
        star = stop.contact_point if offset == 0.0 else None
        text = pair_clearance_text(near.xy[0], stop, float(near.t[0]))
        return text, lambda: viz.stopping.plot_contact(
            near, 0, pair=stop.benches, contact_point=star
        )
    if name == "pitch":
        p, r = values["pitch"], values["head_radius"]
        curve = clearance_curve(p, 4.5, 6.0, n=150)
        return None, lambda: viz.pitch.plot_pitch_state(p, r, curve=curve, stacked=True)
    if name == "u-turn":
        k, radius, t = values["ratio"], values["turn_radius"], values["t_s"]
        return None, lambda: viz.uturn.plot_u_turn_moment(k, radius, t)
    if name == "speed":
        s, v = values["head_s"], values["head_speed"]
        moment = at_head_speed(dragon_lib.u_turn([s], head_speed=1.0), v)
        top = float(moment.speed[0].max())
        again = dragon_lib.u_turn([s / v], head_speed=v).speed.max()  # computed at v
        assert abs(again - top) <= 1e-12 * top
        return f"at {top:.6f} m/s", lambda: viz.head_speed.plot_speed_state(
            moment, 0, limit_m_s=2.0, stacked=True
        )
    if name == "limit-cycle":
        model = LimitCycle(reading="inward").with_(lam=values["lam"], reading=values["reading"])
        b = values["b"]
        return viz.limit_cycle.trajectory_text(model, b), lambda: viz.limit_cycle.plot_trajectories(
            model, [b], width_in=viz.style.WIDGET_IN
        )
    raise AssertionError(f"no expected state for the explorer {name!r}")


def _check_state(page: str, info: dict, state: dict, *, image: bool) -> None:
    """The state the page shows is the one the library computes for the controls' values."""
    import base64

    import matplotlib.pyplot as plt

    from dragon_lib.viz.widgets import render_png

    values = {
        key: grid[i] for (key, grid), i in zip(info["grids"].items(), state["indices"], strict=True)
    }
    assert state["images"] == 1, f"{page} {info['name']} {values}: {state['images']} figures shown"
    text, figure = _expected(info["name"], values)
    if text is not None:
        assert state["texts"] == 1 and text in state["text"], (
            f"{page} {info['name']} at {values}: shows {state['text']!r}, the library {text!r}"
        )
    if image:
        fig = figure()
        png = render_png(fig)
        plt.close(fig)
        assert base64.b64decode(state["png"]) == png, (
            f"{page} {info['name']} at {values}: the figure shown is not the library's"
        )


def _key(tab, code: str, key_code: int) -> None:
    for kind in ("keyDown", "keyUp"):
        tab.call(
            "Input.dispatchKeyEvent",
            {"type": kind, "key": code, "code": code, "windowsVirtualKeyCode": key_code},
        )


def _drag(tab, start: list[float], end_x: float) -> None:
    x, y = start
    tab.call("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y})
    tab.call(
        "Input.dispatchMouseEvent",
        {"type": "mousePressed", "x": x, "y": y, "button": "left", "buttons": 1, "clickCount": 1},
    )
    for k in range(1, 9):
        xk = x + (end_x - x) * k / 8
        tab.call(
            "Input.dispatchMouseEvent",
            {"type": "mouseMoved", "x": xk, "y": y, "button": "left", "buttons": 1},
        )
    tab.call(
        "Input.dispatchMouseEvent",
        {
            "type": "mouseReleased",
            "x": end_x,
            "y": y,
            "button": "left",
            "buttons": 0,
            "clickCount": 1,
        },
    )


def _every_widget_follows_its_controls(tab, page: str, expected: int) -> None:
    """Each slider of each widget of the loaded ``page`` moved by keyboard and by drag,
    each menu changed: the page shows the state the library computes for the new values
    (text and figure), with no kernel, no exception and no network; at 1280 px every
    figure is shown at its own size (so its 8.5 pt text is 12 px)."""
    n = tab.evaluate(f"__dragon.ready({expected})", timeout=90)
    assert n >= 1, f"{page}: no explorer rendered"
    for i in range(n):
        info = tab.evaluate(f"__dragon.info({i})")
        state = tab.evaluate(f"__dragon.state({i})")
        _check_state(page, info, state, image=True)
        shown = {k: v for k, v in state.items() if k != "png"}
        assert state["width"] == state["naturalWidth"], f"{page}: {info['name']} scaled: {shown}"
        sizes = [len(g) for g in info["grids"].values()]
        for c, kind in enumerate(info["kinds"]):
            before = state["indices"]
            if kind == "dropdown":
                target = (before[c] + 1) % sizes[c]
                tab.evaluate(f"__dragon.choose({i}, {c}, {target})")
                state = tab.evaluate(f"__dragon.state({i})")
                assert state["indices"][c] == target, f"{page} {info['name']}: {state['indices']}"
                _check_state(page, info, state, image=True)
                continue
            # by keyboard: one step, right (or left at the end)
            step = 1 if before[c] < sizes[c] - 1 else -1
            tab.evaluate(f"__dragon.handle({i}, {c})")
            _key(tab, "ArrowRight" if step == 1 else "ArrowLeft", 39 if step == 1 else 37)
            state = tab.evaluate(f"__dragon.state({i})")
            moved = [*before]
            moved[c] += step
            assert state["indices"] == moved, f"{page} {info['name']} key: {state['indices']}"
            _check_state(page, info, state, image=True)
            # by drag: the handle to a tenth of the track from its far end
            x0, width, _ = tab.evaluate(f"__dragon.track({i}, {c})")
            at = tab.evaluate(f"__dragon.handle({i}, {c})")
            goal = x0 + width * (0.1 if state["indices"][c] >= (sizes[c] - 1) / 2 else 0.9)
            _drag(tab, at, goal)
            dragged = tab.evaluate(f"__dragon.state({i})")
            assert dragged["indices"][c] != state["indices"][c], f"{page} {info['name']} drag"
            assert dragged["indices"][:c] + dragged["indices"][c + 1 :] == (
                state["indices"][:c] + state["indices"][c + 1 :]
            )
            _check_state(page, info, dragged, image=False)
            state = dragged
    assert tab.exceptions() == [], f"{page}: JavaScript exceptions"
    assert tab.network_requests() == [] and tab.failed_requests() == []


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES)
def test_every_page_fits_a_phone(browser, page):
    """At a 390 px phone width (device emulation) no page is wider than the screen: an
    animation's player scales down with its frame, a displayed equation too wide even when
    set smaller scrolls inside its own box (its scroll hint's covers the colour it lies
    on, in the light and the dark theme: :data:`COVERS`), a line of the handout with no
    space breaks, a widget's controls wrap and its figures scale. Measured once the
    formulas are typeset and the widgets rendered (one visit of the page)."""
    assert (HTML / (page + ".html")).is_file(), f"no page {page}.html in {HTML}"
    tab = browser.page()
    tab.call(
        "Emulation.setDeviceMetricsOverride",
        {"width": 390, "height": 844, "deviceScaleFactor": 2, "mobile": True},
    )
    tab.goto((HTML / (page + ".html")).as_uri())
    tab.evaluate(WIDGET_JS)
    expected = tab.evaluate(INSPECT, timeout=90)["viewScripts"]
    tab.evaluate(f"__dragon.ready({expected})", timeout=90)
    # the typesetting and the equations' fitting (book/_static/dragon-pages.js says when)
    assert _settled(tab, "'equationsFitted' in document.documentElement.dataset", timeout=60)
    seen = tab.evaluate(
        """(() => {
      const right = e => Math.ceil(e.getBoundingClientRect().right);
      const eqs = [...document.querySelectorAll('mjx-container[display="true"]')];
      return {
        page: document.documentElement.scrollWidth,
        players: [...document.querySelectorAll('.animation, .animation img, .anim-buttons')]
          .map(right),
        equations: eqs.filter(m => right(m) > 390 ||
          (m.scrollWidth > m.clientWidth + 1 && getComputedStyle(m).overflowX !== 'auto')).length,
        // an inline formula wider than its line is cut off (it cannot break or scroll)
        inline: [...document.querySelectorAll('article mjx-container:not([display="true"])')]
          .filter(m => m.getBoundingClientRect().width > 0 &&
            right(m) > Math.ceil(m.closest('p, li, td, th, dd, div').getBoundingClientRect().right) + 1)
          .map(m => m.textContent.slice(0, 40)),
        widgets: [...document.querySelectorAll('.dragon-explorer')].map(right),
      };
    })()"""
    )
    box = tab.evaluate(BOX % ".dragon-explorer")
    if box:
        x, y, w, h = box
        tab.screenshot(
            SHOTS / f"{page.replace('/', '_')}_phone.png",
            clip={"x": 0, "y": y, "width": 390, "height": min(h, 844)},
        )
    assert seen["page"] <= 390, f"{page}: the page is {seen['page']} px wide on a 390 px phone"
    assert all(r <= 390 for r in seen["players"]), f"{page}: {seen}"
    assert seen["equations"] == 0, f"{page}: {seen}"
    assert seen["inline"] == [], f"{page}: inline formulas cut off at 390 px: {seen['inline']}"
    assert all(r <= 390 for r in seen["widgets"]), f"{page}: {seen}"
    if page in WIDGET_PAGES:
        assert seen["widgets"], f"{page}: the chapter builds a widget but none rendered"
    for theme in ("light", "dark"):  # the scroll hint's covers hide it where nothing is
        tab.evaluate(f"document.documentElement.dataset.theme = '{theme}'")
        wrong = tab.evaluate(COVERS)
        assert wrong == [], f"{page} ({theme}): covers not the colour behind: {wrong[:3]}"


# Every displayed equation's scroll hint (dragon.css): its covers, which hide the shadows
# where nothing is scrolled out of sight, in the colour the equation lies on (the boxes'
# backgrounds behind it composited, a translucent one over the next), within a level;
# else they would show as bands at both ends of every equation. [cover, colour, formula]
# of each that is not.
COVERS = r"""(() => {
  const probe = document.createElement('span');
  document.body.appendChild(probe);
  const numbers = c => {
    probe.style.color = '';
    probe.style.color = c;
    const text = getComputedStyle(probe).color;  // rgb(...) or color(srgb 0-1 ...)
    return text.match(/[\d.]+/g).map(Number).map(v => text.startsWith('color(') ? 255 * v : v);
  };
  const wrong = [];
  for (const m of document.querySelectorAll('mjx-container[display="true"]')) {
    if (!m.getBoundingClientRect().width) continue;
    const layers = [];
    for (let e = m.parentElement; e; e = e.parentElement) {
      const c = numbers(getComputedStyle(e).backgroundColor);
      if (c.length === 3) c.push(1);
      if (c[3] > 0) layers.push(c);
      if (c[3] === 1) break;
    }
    let under = [255, 255, 255];
    for (const [r, g, b, a] of layers.reverse()) {
      under = [r * a + under[0] * (1 - a), g * a + under[1] * (1 - a), b * a + under[2] * (1 - a)];
    }
    const cover = numbers(getComputedStyle(m).getPropertyValue('--dragon-cover').trim());
    if (cover.slice(0, 3).some((v, i) => Math.abs(v - under[i]) > 1)) {
      wrong.push([cover, under, m.textContent.slice(0, 30)]);
    }
  }
  probe.remove();
  return wrong;
})()"""


# --- budgets and the zip -------------------------------------------------------------------


@pytest.mark.slow  # it needs every file of the book, the PDFs too
def test_built_book_within_budget():
    if not (HTML / "index.html").exists():
        pytest.skip(f"no built book in {HTML}")
    total = sum(p.stat().st_size for p in HTML.rglob("*") if p.is_file())
    assert total <= BOOK_BUDGET_BYTES, f"the built book is {total / 1e6:.0f} MB"


ZIP = HTML.parent / "bench-dragon-book.zip"


@pytest.mark.slow
def test_the_zip_opens_from_any_folder(browser, tmp_path):
    """The build's zip holds the whole book with index.html at its top; unpacked into a
    folder elsewhere, its pages load everything from there and their widgets work."""
    import zipfile

    if not ZIP.exists():
        absent(f"no {ZIP}: 'bash scripts/run book' writes it")
    assert ZIP.stat().st_mtime >= (HTML / "index.html").stat().st_mtime, "the zip is stale"
    with zipfile.ZipFile(ZIP) as z:
        names = set(z.namelist())
        built = {p.relative_to(HTML).as_posix() for p in HTML.rglob("*") if p.is_file()}
        assert "index.html" in names and names == built
        z.extractall(tmp_path / "usb stick")
    copy = tmp_path / "usb stick"
    tab = browser.page()
    tab.goto((copy / "index.html").as_uri())
    # the top index.html redirects to the book's: let that finish before going on, or the
    # redirect may land after the next navigation has begun (a race seen once in CI)
    landed = _settled(tab, "location.pathname.endsWith('/book/index.html')")
    assert landed, "the zip's index.html does not lead to book/index.html"
    page = copy / "book" / "04_coiling_in.html"
    tab.goto(page.as_uri())
    tab.evaluate(WIDGET_JS)
    assert tab.evaluate("__dragon.ready(1)", timeout=90) >= 1
    before = tab.evaluate("__dragon.state(0)")
    tab.evaluate("__dragon.handle(0, 0)")
    _key(tab, "ArrowRight", 39)
    # the page may still be settling on a loaded machine: up to 5 s
    _wait_for(
        tab, f"__dragon.state(0).then(s => s.indices[0] !== {before['indices'][0]})", timeout=5
    )
    after = tab.evaluate("__dragon.state(0)")
    assert after["indices"] == [before["indices"][0] + 1] and after["text"] != before["text"], (
        f"before {before['indices']}, after {after['indices']}"
    )
    requested = [
        e["params"]["request"]["url"]
        for e in browser.events(tab.session)
        if e["method"] == "Network.requestWillBeSent"
    ]
    outside = [u for u in requested if u.startswith("file:") and str(copy.as_uri()) not in u]
    assert outside == [], f"the unpacked book loads files from elsewhere: {outside[:5]}"
    assert tab.exceptions() == [] and tab.network_requests() == []


@pytest.mark.slow
def test_the_handout_prints_on_one_a4_page(browser):
    """The student handout, printed from the browser on A4, is one page, without answers."""
    import base64
    import re as regex

    page = HTML / "book" / "10_handout.html"
    assert page.exists(), f"no handout in {HTML}"
    tab = browser.page()
    tab.goto(page.as_uri())
    tab.evaluate(INSPECT, timeout=90)
    pdf = tab.call(
        "Page.printToPDF",
        {"paperWidth": 8.27, "paperHeight": 11.69, "printBackground": False},
        timeout=120,
    )["data"]
    data = base64.b64decode(pdf)
    (SHOTS / "10_handout.pdf").parent.mkdir(parents=True, exist_ok=True)
    (SHOTS / "10_handout.pdf").write_bytes(data)
    pages = len(regex.findall(rb"/Type\s*/Page[^s]", data))
    assert pages == 1, f"the handout prints on {pages} A4 pages"
    text = tab.evaluate("document.querySelector('article').innerText")
    assert "What the class should find" not in text


PRINTED_JS = r"""
(() => {
  const shown = el => { const s = getComputedStyle(el); const b = el.getBoundingClientRect();
                        return s.display !== 'none' && s.visibility !== 'hidden' && b.width > 0; };
  const all = sel => [...document.querySelectorAll(sel)];
  const article = document.querySelector('article');
  const width = article.getBoundingClientRect().width;
  return {
    title: all('article h1').filter(shown).map(h => h.textContent.trim().replace(/#$/, '')),
    controls: all('.dragon-explorer .widget-slider, .dragon-explorer .widget-play, ' +
                  '.dragon-explorer .widget-dropdown, .anim-buttons, .anim-slider, ' +
                  'details.hide > summary, .bd-sidebar-primary').filter(shown).length,
    widgetFigures: all('.dragon-explorer img.dragon-state').filter(shown).length,
    explorers: all('.dragon-explorer').length,
    strips: all('.dragon-print-strip').filter(shown).map(s => s.querySelectorAll('img').length),
    animations: all("img[id^='_anim_img']").length,
    cut: all('article pre, article table').filter(shown)
         .filter(e => e.scrollWidth > e.clientWidth + 1 || e.getBoundingClientRect().right >
                      article.getBoundingClientRect().right + 1)
         .map(e => e.textContent.trim().slice(0, 60)),
    width,
  };
})()
"""


@pytest.mark.slow
@pytest.mark.parametrize("name", ["04_coiling_in", "05_collision"])
def test_a_chapter_prints_as_text_and_figures(browser, name):
    """Printed (the print stylesheet), a chapter keeps its numbered title; no slider, play
    button, player or code toggle is on paper; each widget shows its figure, each animation
    a strip of four frames; no code line or table is cut at the page's edge."""
    page = HTML / "book" / f"{name}.html"
    tab = browser.page()
    tab.goto(page.as_uri())
    tab.evaluate(WIDGET_JS)
    tab.evaluate("__dragon.ready(1)", timeout=90)
    tab.call("Emulation.setEmulatedMedia", {"media": "print"})
    tab.call(
        "Emulation.setDeviceMetricsOverride",
        {"width": 794, "height": 1123, "deviceScaleFactor": 1, "mobile": False},
    )  # A4 at 96 px per inch
    seen = tab.evaluate(PRINTED_JS)
    number = {"04_coiling_in": "4.", "05_collision": "5."}[name]
    assert seen["title"] and seen["title"][0].startswith(number), seen["title"]
    assert seen["controls"] == 0, seen
    assert seen["explorers"] >= 1 and seen["widgetFigures"] == seen["explorers"], seen
    assert seen["animations"] >= 1 and seen["strips"] == [4] * seen["animations"], seen
    assert seen["cut"] == [], seen["cut"]


# --- the same widget in JupyterLab, with a kernel ---------------------------------------------

LAB_NOTEBOOK = {
    "cells": [
        {
            "cell_type": "code",
            "execution_count": None,
            "metadata": {},
            "outputs": [],
            "source": [
                "import numpy as np\n",
                "import dragon_lib\n",
                "from dragon_lib import viz\n",
                "explorer = viz.coiling.coil_in_explorer(dragon_lib.coil_in(np.arange(301.0)))\n",
                "explorer",
            ],
        },
        {
            "cell_type": "code",
            "execution_count": None,
            "metadata": {},
            "outputs": [],
            "source": ["print('kernel:', explorer.kwargs, explorer.shown()[1].splitlines()[0])"],
        },
    ],
    "metadata": {
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
        "language_info": {"name": "python"},
    },
    "nbformat": 4,
    "nbformat_minor": 5,
}


@pytest.fixture
def jupyterlab(tmp_path):
    """A JupyterLab server on 127.0.0.1 serving one notebook with the coil-in explorer."""
    import json
    import socket
    import subprocess
    import sys
    import urllib.request

    (tmp_path / "live.ipynb").write_text(json.dumps(LAB_NOTEBOOK))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "jupyterlab",
            "--no-browser",
            f"--port={port}",
            "--ip=127.0.0.1",
            "--IdentityProvider.token=",
            "--ServerApp.password=",
            "--allow-root",
            f"--ServerApp.root_dir={tmp_path}",
            "--LabApp.news_url=None",
        ],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=open(tmp_path / "server.log", "wb"),  # noqa: SIM115 - closed with the process
        env={**os.environ, "JUPYTER_CONFIG_DIR": str(tmp_path / "config")},
    )
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(240):
            try:
                urllib.request.urlopen(f"{url}/api/status", timeout=1)
                break
            except OSError:
                if server.poll() is not None:
                    raise AssertionError((tmp_path / "server.log").read_text()) from None
                time.sleep(0.25)
        else:
            raise AssertionError("JupyterLab did not start within 60 s")
        yield f"{url}/lab/tree/live.ipynb"
    finally:
        server.terminate()
        server.wait(timeout=30)


def _wait_for(tab, expression: str, timeout: float = 90.0):
    """Poll ``expression`` in the page until it is truthy; return its value."""
    end = time.monotonic() + timeout
    while True:
        value = tab.evaluate(expression)
        if value or time.monotonic() > end:
            return value
        time.sleep(0.25)


def _settled(tab, expression: str, timeout: float = 30.0) -> bool:
    """Whether ``expression`` becomes true in a fully loaded document within ``timeout``,
    through navigations (an evaluation in a document being replaced is retried)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if tab.evaluate(f"document.readyState === 'complete' && ({expression})", timeout=5):
                return True
        except ProtocolError:
            pass
        time.sleep(0.25)
    return False


def _click(tab, selector_js: str) -> None:
    """A real mouse click at the centre of the element ``selector_js`` evaluates to."""
    x, y = tab.evaluate(
        f"(() => {{ const e = {selector_js}; e.scrollIntoView({{block: 'center'}});"
        " const r = e.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; })()"
    )
    for kind in ("mousePressed", "mouseReleased"):
        tab.call(
            "Input.dispatchMouseEvent",
            {"type": kind, "x": x, "y": y, "button": "left", "buttons": 1, "clickCount": 1},
        )


def _run_cell(tab, index: int) -> None:
    _click(tab, f"document.querySelectorAll('.jp-Notebook .jp-Cell .jp-InputPrompt')[{index}]")
    for kind in ("keyDown", "keyUp"):  # Shift+Enter
        tab.call(
            "Input.dispatchKeyEvent",
            {
                "type": kind,
                "key": "Enter",
                "code": "Enter",
                "windowsVirtualKeyCode": 13,
                "modifiers": 8,
            },
        )


@pytest.mark.slow
def test_a_widget_works_in_jupyterlab_with_its_kernel(jupyterlab, tmp_path):
    """In JupyterLab the explorer shows, its slider steps the figure and the table in the
    page, and the kernel sees the value the reader chose."""
    executable = find_chromium()
    if executable is None:
        absent("no Chromium installed: the JupyterLab widget is not checked")
    with Browser(executable, width=1280, height=1400, loopback=True) as lab:
        tab = lab.page()
        tab.goto(jupyterlab, timeout=120)
        assert _wait_for(
            tab,
            "document.querySelectorAll('.jp-Notebook .jp-Cell').length === 2 && "
            "document.body.innerText.includes('Idle')",
        ), "JupyterLab did not open the notebook with an idle kernel"
        _run_cell(tab, 0)
        box = "document.querySelector('.jp-OutputArea .dragon-explorer')"
        assert _wait_for(tab, f"!!{box}"), "the explorer did not appear"
        shown = (
            f"(() => {{ const e = {box}; const visible = [...e.querySelectorAll('img, pre')]"
            ".filter(n => n.offsetParent !== null);"
            " return {src: visible.filter(n => n.tagName === 'IMG').map(n => n.src),"
            " text: visible.filter(n => n.tagName === 'PRE').map(n => n.innerText.split('\\n')[0]),"
            " readout: e.querySelector('.widget-readout').innerText}; })()"
        )
        before = _wait_for(tab, f"{shown}.text.length ? {shown} : null")
        assert (
            before["text"] == ["t = 0 s"] and before["readout"] == "0" and len(before["src"]) == 1
        )
        tab.evaluate(f"{box}.querySelector('.ui-slider-handle, .noUi-handle').focus()")
        for _ in range(3):
            _key(tab, "ArrowRight", 39)
        after = _wait_for(tab, f"{shown}.readout === '30' ? {shown} : null", timeout=10)
        assert after, f"the slider did not step to 30 s: {tab.evaluate(shown)}"
        assert after["text"] == ["t = 30 s"] and after["src"] != before["src"]
        tab.screenshot(SHOTS / "jupyterlab_coil_in_explorer.png")
        output = (
            "document.querySelectorAll('.jp-Notebook .jp-Cell')[1]"
            ".querySelector('.jp-OutputArea-output')?.innerText"
        )
        for _ in range(2):  # under load a Shift+Enter can land before the cell takes focus
            _run_cell(tab, 1)
            said = _wait_for(tab, output, timeout=30)
            if said:
                break
        assert "kernel: {'t': 30.0} t = 30 s" in said, said
