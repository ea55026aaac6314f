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

import os
import re
from pathlib import Path

import pytest
from browser import Browser, find_chromium

ROOT = Path(__file__).resolve().parents[1]
HTML = Path(os.environ.get("DRAGON_BOOK_HTML", ROOT / "_build" / "html"))
SHOTS = Path(os.environ.get("DRAGON_SCREENSHOTS", ROOT / "_build" / "screenshots"))


def _toc_pages() -> list[str]:
    toc = (ROOT / "_toc.yml").read_text()
    return re.findall(r"^(?:root|\s*- file):\s*(\S+)", toc, re.MULTILINE)


PAGES = _toc_pages()
EXPLORER_CALL = re.compile(r"\bexplorer\(")  # a cell building a widget
ANIMATION_CALL = re.compile(r"\banimate_\w+\(")

# Waits until MathJax has typeset, the widgets have rendered, the fonts and images have
# loaded; then reports what the page shows.
INSPECT = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  if (window.MathJax && MathJax.startup) await MathJax.startup.promise;
  const viewScripts = document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]');
  const start = Date.now();
  while (document.querySelectorAll('.widget-interact').length < viewScripts.length
         && Date.now() - start < 30000) await sleep(100);
  await document.fonts.ready;
  await Promise.all([...document.images].map(i => i.complete ? null
      : new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); })));
  await sleep(300);  // the widgets' own MathJax passes, the players' first frame
  const shown = el => { const b = el.getBoundingClientRect(); return b.width > 0 && b.height > 0; };
  const maths = [...document.querySelectorAll('.math')];
  const widgets = [...document.querySelectorAll('.widget-interact')].map(w => ({
    labels: [...w.querySelectorAll('.widget-label, .widget-play')].map(l => l.textContent.trim()).filter(t => t),
    controls: w.querySelectorAll('.widget-slider, .widget-hslider, .widget-dropdown, .widget-play, .widget-toggle-buttons, .widget-radio').length,
    readouts: [...w.querySelectorAll('.widget-readout')].map(r => r.textContent.trim()),
    figures: [...w.querySelectorAll('.widget-output img')].filter(i => i.naturalWidth > 0 && shown(i)).length,
    texts: [...w.querySelectorAll('.widget-output pre')].filter(p => p.textContent.trim()).length,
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


def _absent(reason: str):
    if os.environ.get("CI"):
        pytest.fail(f"{reason} (CI must check the book in a browser: .ci/run installs chromium)")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser():
    executable = find_chromium()
    if executable is None:
        _absent(
            "no Chromium installed (apt install chromium, or set DRAGON_CHROMIUM): "
            "the book is not checked in a browser"
        )
    if not (HTML / "index.html").exists():
        _absent(
            f"no built book in {HTML}: 'bash scripts/run book' builds it "
            "('bash scripts/run test' does so first)"
        )
    with Browser(executable, width=1280, height=1600) as chromium:
        yield chromium


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES)
def test_page_renders_offline(browser, page):
    source = next((ROOT / page).parent.glob(Path(page).name + ".*"))
    html = HTML / (page + ".html")
    assert html.exists(), f"{page}: not in the built book ({html})"
    assert html.stat().st_mtime >= source.stat().st_mtime, (
        f"{html} is older than {source}: rebuild the book ('bash scripts/run book')"
    )
    text = source.read_text()

    tab = browser.page()
    tab.goto(html.as_uri())
    seen = tab.evaluate(INSPECT, timeout=90)

    name = page.replace("/", "_")
    tab.screenshot(SHOTS / f"{name}.png")
    for selector, suffix in ((".widget-interact", "widget"), (".animation", "player")):
        box = tab.evaluate(BOX % selector)  # measured now: the layout settles as frames load
        if box:
            x, y, w, h = box
            clip = {"x": x, "y": y, "width": w, "height": min(h, 1500)}  # within the window
            tab.screenshot(SHOTS / f"{name}_{suffix}.png", clip=clip)

    assert tab.network_requests() == [], f"{page} asks the network for files"
    assert tab.failed_requests() == [], f"{page}: requests failed"
    assert tab.exceptions() == [], f"{page}: JavaScript exceptions"

    # the maths: every formula typeset, none an error
    assert seen["typeset"] == seen["maths"], f"{page}: formulas left as TeX: {seen['rawTex']}"
    assert seen["texErrors"] == 0, f"{page}: {seen['texErrors']} TeX errors"
    if "$" in text:
        assert seen["maths"] > 0, f"{page}: the source has maths but the page none"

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


@pytest.mark.slow
def test_classroom_page_gathers_the_widgets(browser):
    """The classroom page has the sliders the teacher's guide names, each in its first view."""
    page = HTML / "book" / "10_classroom.html"
    assert page.exists(), f"no classroom page in {HTML}"
    tab = browser.page()
    tab.goto(page.as_uri())
    seen = tab.evaluate(INSPECT, timeout=90)
    labels = [label for widget in seen["widgets"] for label in widget["labels"]]
    for wanted in ("t (s)", "pitch (m)", "head speed (m/s)", "ratio k", "entry radius R (m)"):
        assert any(label.startswith(wanted) for label in labels), f"no '{wanted}' slider: {labels}"
    assert all(w["figures"] >= 1 for w in seen["widgets"]), seen["widgets"]


# Presses each widget's Play button, waits, and reports the slider's value before and after.
PLAY = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const start = Date.now();
  while (!document.querySelector('.widget-play button') && Date.now() - start < 30000)
    await sleep(100);
  const out = [];
  for (const play of document.querySelectorAll('.widget-play')) {
    const box = play.closest('.widget-interact') || play.parentElement.parentElement;
    const readout = () => box.querySelector('.widget-readout').textContent.trim();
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


@pytest.mark.slow
@pytest.mark.parametrize("page", ["book/04_coiling_in", "book/10_classroom"])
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
