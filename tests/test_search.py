"""Search that finds a word's section (``book/_ext/section_search.py`` and
``book/_static/section-search.js``).

The extension's text extraction is checked on a small document; the built book's index
(``_build/html/_static/section-index.js``, ``DRAGON_BOOK_HTML`` elsewhere) against the
built pages: small, an entry for every section with an anchor its page has; and its search
page in headless Chromium, opened from a ``file://`` URL: a word of one section only, found
from the index, leads to that section. Without a built book (or a browser) the tests are
skipped, saying so; under CI (``CI`` set) that is a failure.
"""

from __future__ import annotations

import html
import re
import sys
import time
import urllib.parse
from pathlib import Path

import pytest
from browser import Browser, find_chromium
from built import HTML, absent
from docutils import nodes
from docutils.core import publish_doctree

ROOT = Path(__file__).resolve().parents[1]
INDEX = HTML / "_static" / "section-index.js"
sys.path.insert(0, str(ROOT / "book" / "_ext"))
import section_search  # noqa: E402

INDEX_BUDGET_BYTES = 1_000_000


def _chapter_pages() -> list[str]:
    toc = (ROOT / "_toc.yml").read_text()
    return re.findall(r"^\s*- file:\s*(\S+)", toc, re.MULTILINE)


@pytest.fixture(scope="module")
def index() -> dict:
    if not (HTML / "index.html").exists():
        absent(f"no built book in {HTML}: 'bash scripts/run book' builds it")
    if not INDEX.exists():
        absent(f"no {INDEX}: the book was built without section_search; rebuild it")
    return section_search.parse(INDEX.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def chromium(index):
    executable = find_chromium()
    if executable is None:
        absent("no Chromium installed (apt install chromium, or set DRAGON_CHROMIUM)")
    with Browser(executable, width=1280, height=1200) as browser:
        yield browser


# --- the text of a section ------------------------------------------------------------

DOCUMENT = r"""
The chapter
===========

Opening words.

Section A
---------

Alpha text with ``a literal``.

.. container:: cell

   .. container:: cell_input

      ::

         codeword_in_a_cell = 1

   .. container:: cell_output

      ::

         outputword

.. math::

   \displayedonly = 1

.. raw:: html

   <div>rawword</div>

.. a comment: commentword

Sub A1
~~~~~~

Sub text.

Deep
^^^^

Deep text, part of Sub A1.

::

   a code block in the prose, longer than the characters kept of it: 0123456789 0123456789 0123456789 0123456789 0123456789 0123456789 0123456789

Section B
---------

- one item
- another item
"""


def _doctree() -> nodes.document:
    return publish_doctree(
        DOCUMENT, settings_overrides={"doctitle_xform": False, "report_level": 5}
    )


def test_section_entries_hold_each_sections_own_text():
    """Each section down to h3 is an entry, numbered as the HTML numbers it, with its own
    text (its subsections' text is theirs, a deeper section's is its parent's), without
    code cells, displayed maths, raw HTML and comments, whitespace collapsed."""
    secnumbers = {"": (5,), "#section-a": (5, 1), "#sub-a1": (5, 1, 1), "#section-b": (5, 2)}
    entries = section_search.section_entries(_doctree(), secnumbers)
    assert [(e["anchor"], e["title"], e["level"]) for e in entries] == [
        ("the-chapter", "5. The chapter", 1),
        ("section-a", "5.1. Section A", 2),
        ("sub-a1", "5.1.1. Sub A1", 3),
        ("section-b", "5.2. Section B", 2),
    ]
    text = {e["anchor"]: e["text"] for e in entries}
    assert text["the-chapter"] == "Opening words."
    assert text["section-a"] == "Alpha text with a literal."
    assert text["sub-a1"].startswith("Sub text. Deep Deep text, part of Sub A1. a code block")
    assert text["sub-a1"].endswith(" …")
    kept = text["sub-a1"].split("Sub A1. ", 1)[1]
    assert len(kept) == section_search.CODE_CHARS + len(" …")
    assert text["section-b"] == "one item another item"
    everything = " ".join(text.values())
    for left_out in ("codeword", "outputword", "displayedonly", "rawword", "commentword"):
        assert left_out not in everything
    assert "  " not in everything and "\n" not in everything


def test_unnumbered_sections_keep_their_plain_titles():
    entries = section_search.section_entries(_doctree(), {})
    assert [e["title"] for e in entries] == ["The chapter", "Section A", "Sub A1", "Section B"]


def test_the_index_script_round_trips():
    pages = [
        ("a.html", [{"anchor": "a", "title": "1. A", "text": "板凳龙 \u2028 text"}]),
        ("b.html", []),  # a page without sections is left out
    ]
    script = section_search.render(pages)
    assert script.count("\n") == 2 and "\u2028" not in script and "板凳龙" in script
    assert section_search.parse(script) == {
        "pages": [["a.html", "1. A"]],
        "sections": [[0, "a", "1. A", "板凳龙 \u2028 text"]],
    }


# --- the built book's index -----------------------------------------------------------

H2 = re.compile(
    r"<section\b[^>]*\sid=\"(?P<id>[^\"]+)\"[^>]*>(?:\s*<span id=\"[^\"]*\"></span>)*"
    r"\s*<h2>(?P<title>.*?)</h2>",
    re.DOTALL,
)


def _plain(fragment: str) -> str:
    fragment = re.sub(r"<a class=\"headerlink\".*?</a>", "", fragment, flags=re.DOTALL)
    text = html.unescape(re.sub(r"<[^>]+>", "", fragment))
    return re.sub(r"\s+", " ", text.replace("\\(", "").replace("\\)", "")).strip()


def test_the_index_is_small_and_covers_every_section(index):
    """The index is under 1 MB; every h2 section of every chapter has an entry with its
    numbered title as the page shows it, and every entry's anchor is in its page."""
    size = INDEX.stat().st_size
    assert size < INDEX_BUDGET_BYTES, f"section-index.js is {size / 1e6:.2f} MB"
    entries = {}
    for page, anchor, title, text in index["sections"]:
        entries[(index["pages"][page][0], anchor)] = (title, text)
    pages = {url for url, _ in index["pages"]}
    sections = 0
    for chapter in _chapter_pages():
        url = chapter + ".html"
        assert url in pages, f"{url}: not in the index"
        page = (HTML / url).read_text(encoding="utf-8")
        shown = [(m["id"], _plain(m["title"])) for m in H2.finditer(page)]
        sections += len(shown)
        for anchor, title in shown:
            assert (url, anchor) in entries, f"{url}#{anchor} ({title}): not in the index"
            assert entries[(url, anchor)][0] == title, f"{url}#{anchor}"
            assert re.match(r"\d+(\.\d+)+\. ", title), f"{url}#{anchor}: not numbered: {title}"
    assert sections >= 100, f"only {sections} h2 sections found in the chapters' pages"
    for url, anchor in entries:
        page = (HTML / url).read_text(encoding="utf-8")
        assert f'id="{anchor}"' in page, f"{url}: no anchor {anchor}"
    texts = " ".join(text for _, text in entries.values())
    assert "import dragon_lib" not in texts, "a code cell's source is in the index"


def test_only_the_search_page_loads_the_search_script(index):
    assert "_static/section-search.js" in (HTML / "search.html").read_text(encoding="utf-8")
    chapter = HTML / (_chapter_pages()[0] + ".html")
    assert "section-search.js" not in chapter.read_text(encoding="utf-8")


# --- the search page, in a browser ----------------------------------------------------


HAN = re.compile(r"[\u3400-\u9fff]")


def _sections_with(index: dict, word: str) -> list[int]:
    """The sections the search page finds for one word: in the title or the text, in any
    case, at the start of a word (after anything but a letter or a digit), or anywhere for
    a word in Chinese."""
    start = "" if HAN.match(word) else r"(?<![^\W_])"
    pattern = re.compile(start + re.escape(word), re.IGNORECASE)
    return [
        i
        for i, (_, _, title, text) in enumerate(index["sections"])
        if pattern.search(title) or pattern.search(text)
    ]


def _word_of_one_section(index: dict) -> tuple[str, int]:
    """A word in the text of one numbered chapter section only, not in its title, and no
    other section's word begins with it; and that section."""
    chapters = {p + ".html" for p in _chapter_pages()}
    counts: dict[str, int] = {}
    for _, _, title, text in index["sections"]:
        for word in set(re.findall(r"\b[a-z]{7,}\b", (title + " " + text).lower())):
            counts[word] = counts.get(word, 0) + 1
    for word in sorted(w for w, n in counts.items() if n == 1):
        found = _sections_with(index, word)
        if len(found) != 1:
            continue
        page, _, title, _ = index["sections"][found[0]]
        numbered = re.match(r"\d+(\.\d+)+\. ", title)
        if index["pages"][page][0] in chapters and numbered and word not in title.lower():
            return word, found[0]
    raise AssertionError("no word is in one section only")


RESULTS = """(() => [...document.querySelectorAll('#dragon-section-results li')].map(li => ({
  href: li.querySelector('a').getAttribute('href'),
  title: li.querySelector('a').textContent,
  marks: [...li.querySelectorAll('mark')].map(m => m.textContent.toLowerCase()),
  snippet: (li.querySelector('.dragon-section-snippet') || {}).textContent || ''})))()"""


def _search(tab, query: str) -> list[dict]:
    tab.goto((HTML / "search.html").as_uri() + "?q=" + urllib.parse.quote(query))
    end = time.monotonic() + 20
    while not tab.evaluate("!!document.querySelector('.dragon-section-summary')"):
        assert time.monotonic() < end, f"{query!r}: no section results within 20 s"
        time.sleep(0.1)
    return tab.evaluate(RESULTS)


def _own_errors(tab) -> list[str]:
    """Exceptions from the section search (Sphinx's own search, fetching its results'
    pages for their summaries, fails from file:// URLs: that is what this replaces)."""
    return [e for e in tab.exceptions() if "section-search" in (e or "")]


def test_a_word_of_one_section_leads_to_that_section(browser, index):
    """From file://, search.html?q=<a word only one section's text has> shows that section
    first, linked to its anchor, with the word marked in the snippet; on a 390 px phone
    the results fit the screen."""
    word, found = _word_of_one_section(index)
    page, anchor, title, _ = index["sections"][found]
    tab = browser.page()
    results = _search(tab, word)
    assert results, f"{word!r}: no section results"
    first = results[0]
    target = (HTML / index["pages"][page][0]).as_uri() + "#" + anchor
    assert first["href"] == target and first["title"] == title, (word, first)
    assert word in first["marks"] and word in first["snippet"].lower()
    assert len(results) == 1, f"{word!r} is in one section, found {len(results)}"
    assert _own_errors(tab) == [] and tab.network_requests() == []

    tab.call(
        "Emulation.setDeviceMetricsOverride",
        {"width": 390, "height": 844, "deviceScaleFactor": 2, "mobile": True},
    )
    _search(tab, "pitch clearance")
    width = tab.evaluate("document.documentElement.scrollWidth")
    assert width <= 390, f"the search page is {width} px wide on a 390 px phone"


def test_chinese_words_and_every_word_of_a_query(browser, index):
    """A word in Chinese matches inside a run of Chinese characters; a query of several
    words finds the sections with all of them, those with a word in the title first."""
    text = " ".join(s[3] for s in index["sections"])
    han = sorted(set(re.findall(r"[\u4e00-\u9fff]{2,}", text)), key=len)
    assert han, "the book has Chinese words"
    tab = browser.page()
    word = han[-1]
    results = _search(tab, word[1:])  # the end of a longer run: a substring
    assert len(results) == len(_sections_with(index, word[1:])) >= 1
    assert all(word[1:] in r["snippet"] + r["title"] for r in results)

    words = ["seed", "table"]
    expected = set(_sections_with(index, words[0])) & set(_sections_with(index, words[1]))
    _search(tab, " ".join(words).upper())
    tab.evaluate("document.querySelector('.dragon-section-more')?.click()")  # all of them
    results = tab.evaluate(RESULTS)
    assert len(results) == len(expected) >= 1
    in_title = [any(w in r["title"].lower() for w in words) for r in results]
    assert in_title == sorted(in_title, reverse=True), "title hits are not first"
    assert _own_errors(tab) == []
