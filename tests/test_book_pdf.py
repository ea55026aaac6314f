"""The whole book as one PDF (``scripts/book_pdf.py``): complete, linked, and the HTML's.

The PDF is the build's, ``_build/bench-dragon-book.pdf``; where it is missing or older
than the built pages, their stylesheets and scripts, or the script that prints it, the
first test that needs it prints it again from ``_build/html`` (under a minute). It is
checked with poppler's tools: its pages, the
contest's five answers in its text (the library's numbers, as the chapters print them),
a contents whose every entry's heading is on the page it gives, links that all land on a
page of the PDF, every image the print shows, every font embedded, and the Chinese text
extractable. Without Chromium or the built book the tests are skipped, saying so; under
CI (``CI`` set) that is a failure, as in ``test_browser.py``.
"""

from __future__ import annotations

import fcntl
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from browser import find_chromium
from built import absent

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import book_pdf  # noqa: E402

HTML = book_pdf.HTML_DIR
PDF = HTML.parent / book_pdf.PDF_NAME
RECORD = HTML.parent / "pdf" / book_pdf.PDF_NAME.replace(".pdf", ".json")
PAGE_NAMES = [Path(page).name for page in book_pdf.toc_pages()]
CJK = re.compile(r"[\u3000-\u30ff\u4e00-\u9fff\uff00-\uffef]")


def _need_built_book() -> None:
    if not (HTML / "book" / "index.html").exists():
        absent(f"no built book in {HTML}: 'bash scripts/run book' builds it")


def _run(*command: str) -> str:
    return subprocess.run(command, capture_output=True, text=True, check=True).stdout


def _stale() -> bool:
    if not (PDF.exists() and RECORD.exists()):
        return True
    sources = [*(HTML / "book").glob("*.html"), *(HTML / "_static").glob("*.*")]
    sources.append(Path(book_pdf.__file__))
    return PDF.stat().st_mtime < max(path.stat().st_mtime for path in sources)


@pytest.fixture(scope="module")
def record() -> dict:
    """What ``build_pdf`` measured when it printed the PDF (printed now if stale)."""
    _need_built_book()
    if find_chromium() is None:
        absent("no Chromium installed (apt install chromium, or set DRAGON_CHROMIUM)")
    if shutil.which("pdftotext") is None:
        absent("no poppler-utils (apt install poppler-utils): the PDF cannot be read")
    RECORD.parent.mkdir(parents=True, exist_ok=True)
    with (RECORD.parent / ".lock").open("w") as lock:  # one printer among test workers
        fcntl.flock(lock, fcntl.LOCK_EX)
        if _stale():
            book_pdf.build_pdf(HTML)
    return json.loads(RECORD.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def pages(record) -> list[str]:
    """The PDF's text, a string a page."""
    return book_pdf.pdf_text(PDF)


def _articles() -> dict[str, str]:
    return {name: book_pdf.read_page(HTML / "book" / f"{name}.html").article for name in PAGE_NAMES}


def test_assembled_document_links_only_inside_itself():
    """Every link to a page of the book became a link to an id of the document, and every
    id a link names exists; each page of the table of contents has its anchor."""
    _need_built_book()
    document, entries = book_pdf.assemble()
    assert not re.findall(r'href="(?!https?:)[^"#]*\.html', document), "links to pages left"
    ids = set(re.findall(r'\sid="([^"]+)"', document))
    targets = set(re.findall(r'href="#([^"]+)"', document))
    assert targets - ids == set(), "links to ids the document does not have"
    assert set(PAGE_NAMES) <= ids, "a page of the book has no anchor"
    chapters = [e for e in entries if e[0] == 1]
    assert len(chapters) == sum(
        bool(re.search(r'<h1><span class="section-number">\d+\. </span>', article))
        for article in _articles().values()
    ), "every numbered chapter is in the contents"


@pytest.mark.slow
def test_page_count(record):
    count = book_pdf.pdf_pages(PDF)
    assert count == record["pages"]
    # a title, a contents, every page of the table of contents on its own sheets; and
    # not absurdly long (a runaway layout, an image per sheet)
    assert len(PAGE_NAMES) + 2 <= count <= 40 * len(PAGE_NAMES), count


@pytest.mark.slow
def test_contents_gives_each_headings_page(record, pages):
    entries = record["contents"]
    assert entries, "an empty contents"
    numbers = [entry["page"] for entry in entries]
    assert numbers == sorted(numbers) and numbers[0] > 2, numbers
    for entry in entries:
        first_word = entry["title"].split()[0]
        heading = re.compile(rf"^{re.escape(entry['number'])}\s+{re.escape(first_word)}", re.M)
        assert heading.search(pages[entry["page"] - 1]), (
            f"contents: '{entry['number']} {entry['title']}' is not on page {entry['page']}"
        )


@pytest.mark.slow
def test_the_five_answers_are_in_the_text(pages):
    """The library's answers, to the six decimals the chapters print, are in the PDF."""
    from dragon_lib.answers import answers

    a = answers()
    text = "\n".join(pages)
    q1 = a["q1"]
    expected = [
        f"{value:.6f}"  # question 1: every handle the contest tabulates, after the start
        for handle in q1["handles"]
        for key in ("x_m", "y_m", "speed_m_s")
        for t, value in zip(q1["times_s"], handle[key], strict=True)
        if t > 0
    ]
    expected += [
        f"{value:.6f}"
        for value in (
            a["stop_time_s"],
            a["min_pitch_m"],
            *a["u_turn_radii_m"],
            a["u_turn_length_m"],
            a["max_head_speed_m_s"],
        )
    ]
    missing = [number for number in expected if number not in text]
    assert missing == [], f"answers not in the PDF's text: {missing}"


@pytest.mark.slow
def test_no_unresolved_reference_and_no_controls(pages):
    text = "\n".join(pages)
    assert "??" not in text, "an unresolved reference"
    assert book_pdf.MARK.split("{")[0] not in text, "a marker of the first print was left"
    for control in ("Show code cell source", "Click to show", "Click to hide"):
        assert control not in text, f"a control on paper: {control!r}"


@pytest.mark.slow
def test_every_link_lands_on_a_page(record):
    """pdftohtml writes each link of the PDF: in the document (to a page) or to the web."""
    xml = _run("pdftohtml", "-xml", "-i", "-stdout", "-q", str(PDF))
    links = re.findall(r'<a href="([^"]*)"', xml)
    inside = [int(m.group(1)) for h in links if (m := re.fullmatch(r"[^#]*\.html#(\d+)", h))]
    outside = [h for h in links if not re.fullmatch(r"[^#]*\.html#\d+", h)]
    assert all(1 <= page <= record["pages"] for page in inside)
    assert len(inside) >= len(record["contents"]), "the contents' entries are links"
    assert all(h.startswith(("https://", "http://")) for h in outside), outside


@pytest.mark.slow
def test_every_image_is_printed(record):
    """The PDF holds every image the print showed: each figure of the built pages, each
    widget's current state, each animation's first frame."""
    rows = _run("pdfimages", "-list", str(PDF)).splitlines()[2:]
    images = [row for row in rows if row.split()[2] == "image"]  # not their alpha masks
    assert len(images) == record["images"]
    static = sum(article.count("<img") for article in _articles().values())
    assert record["images"] >= static + record["widgets"], (
        f"the print shows {record['images']} images, the built pages have {static} <img> "
        f"(figures, animations' frames) and {record['widgets']} widgets"
    )
    views = sum(a.count("application/vnd.jupyter.widget-view+json") for a in _articles().values())
    assert record["widgets"] == views, "every widget rendered"


@pytest.mark.slow
def test_every_font_is_embedded(record):
    lines = _run("pdffonts", str(PDF)).splitlines()
    header, rule, rows = lines[0], lines[1], lines[2:]
    spans = [m.span() for m in re.finditer(r"-+", rule)]
    emb = next(span for span in spans if header[span[0] : span[1]].strip() == "emb")
    assert rows, "no fonts"
    not_embedded = [row for row in rows if row[emb[0] : emb[1]].strip() != "yes"]
    assert not_embedded == [], not_embedded


@pytest.mark.slow
def test_chinese_text_is_printed(pages):
    """Every CJK character the built pages show is in the PDF's text (a CJK font must be
    installed for Chromium to draw them: Debian's fonts-noto-cjk)."""
    fonts = _run("fc-list", ":lang=zh")
    assert fonts.strip(), "no Chinese font installed: apt-get install fonts-noto-cjk"
    shown = set()
    for article in _articles().values():
        article = re.sub(
            r'<details class="admonition hide above-input">.*?</details>', "", article, flags=re.S
        )
        article = re.sub(r"<script.*?</script>", "", article, flags=re.S)
        shown |= set(CJK.findall(article))
    assert shown, "the book has Chinese text (the contest's names)"
    assert shown - set(CJK.findall("".join(pages))) == set()
