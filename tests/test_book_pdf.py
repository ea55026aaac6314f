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


def _printed(pdf: Path, record: Path, pages: list[Path], build) -> dict:
    """What ``build`` measured when it printed ``pdf`` (``record``), printed now if either
    is missing or older than the built ``pages``, their stylesheets and scripts, or the
    script that prints them."""
    _need_built_book()
    if find_chromium() is None:
        absent("no Chromium installed (apt install chromium, or set DRAGON_CHROMIUM)")
    if shutil.which("pdftotext") is None:
        absent("no poppler-utils (apt install poppler-utils): the PDF cannot be read")
    record.parent.mkdir(parents=True, exist_ok=True)
    with (record.parent / ".lock").open("w") as lock:  # one printer among test workers
        fcntl.flock(lock, fcntl.LOCK_EX)
        sources = [*pages, *(HTML / "_static").glob("*.*"), Path(book_pdf.__file__)]
        if not (pdf.exists() and record.exists()) or pdf.stat().st_mtime < max(
            path.stat().st_mtime for path in sources
        ):
            build(HTML)
    return json.loads(record.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def record() -> dict:
    """What ``build_pdf`` measured when it printed the PDF (printed now if stale)."""
    return _printed(PDF, RECORD, list((HTML / "book").glob("*.html")), book_pdf.build_pdf)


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
        heading = re.compile(rf"^{re.escape(entry['number'])}\s", re.M)  # as heading_pages
        page = pages[entry["page"] - 1]
        assert heading.search(page) and first_word in page, (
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


def test_every_widget_on_paper_says_where_it_works(record, pages):
    """Each widget printed (its starting state; its controls hidden) carries the print
    stylesheet's note that its controls work in the HTML pages, and keeps the line under
    it that says which states those hold (the chapters' text points to it): once a
    widget."""
    text = re.sub(r"\s+", " ", " ".join(pages)).replace("\u2019", "'")
    note = "On paper: the widget's starting state. Its controls work in the book's HTML pages, with no kernel."
    assert record["widgets"] > 0 and text.count(note) == record["widgets"]
    grids = re.findall(r"\d+ states computed when the page was built", text)
    assert len(grids) == record["widgets"], grids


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


# --- the contest paper (book/14_paper, printed on its own by build_paper_pdf) ----------

PAPER_PDF = HTML / book_pdf.PAPER_PDF_NAME
PAPER_RECORD = HTML.parent / "pdf" / book_pdf.PAPER_PDF_NAME.replace(".pdf", ".json")
PAPER_SECTIONS = [
    "摘要",
    "一、问题重述",
    "二、问题分析",
    "三、模型假设",
    "四、符号说明",
    "五、模型的建立与求解",
    "六、模型的检验",
    "七、灵敏度分析",
    "八、模型的评价与推广",
    "参考文献",
    "附录",
]


@pytest.fixture(scope="module")
def paper_record() -> dict:
    """What ``build_paper_pdf`` measured (the paper printed now if stale)."""
    page = HTML / "book" / f"{book_pdf.PAPER_PAGE}.html"
    return _printed(PAPER_PDF, PAPER_RECORD, [page], book_pdf.build_paper_pdf)


@pytest.fixture(scope="module")
def paper_pages(paper_record) -> list[str]:
    return book_pdf.pdf_text(PAPER_PDF)


def _six(value: float) -> str:
    from dragon_lib.tables import rounded

    return f"{rounded(value):.6f}"


def test_paper_sections_are_numbered_as_a_contest_papers():
    """一、二、… for the sections, 1.1, … inside them; 摘要, 参考文献, 附录 unnumbered."""
    article = "".join(
        f'<section id="{ident}"><span id="x"></span><h{level}>{title}</h{level}>'
        for ident, level, title in [
            ("paper-abstract", 2, "摘要"),
            ("a", 2, "问题重述"),
            ("a1", 3, "背景"),
            ("a2", 3, "问题"),
            ("b", 2, "分析"),
            ("b1", 3, "一"),
            ("paper-references", 2, "参考文献"),
            ("r1", 3, "not numbered"),
        ]
    )
    numbered = book_pdf.number_paper_sections(article)
    labels = re.findall(r'<span class="paper-number">([^<]*)</span>([^<]*)', numbered)
    assert labels == [
        ("一、", "问题重述"),
        ("1.1 ", "背景"),
        ("1.2 ", "问题"),
        ("二、", "分析"),
        ("2.1 ", "一"),
    ]


@pytest.mark.slow
def test_the_paper_opens_with_its_abstract_and_every_answer(paper_pages):
    """Sheet 1: the title, 摘要 with the five answers (the library's), 关键词; and nothing
    of the body, which starts on sheet 2."""
    from dragon_lib.answers import answers

    a = answers()
    first = paper_pages[0]
    assert "板凳龙" in first and "摘要" in first and "关键词" in first
    assert "问题重述" not in first and "一、问题重述" in paper_pages[1]
    for value in (
        a["stop_time_s"],
        a["min_pitch_m"],
        a["q3"]["proved_pitch_m"],
        a["q3"]["boundary_only_pitch_m"],
        *a["u_turn_radii_m"],
        a["u_turn_length_m"],
        a["max_head_speed_m_s"],
    ):
        assert _six(value) in first, f"{_six(value)} is not in the 摘要"


@pytest.mark.slow
def test_the_paper_has_a_contest_papers_sections_and_length(paper_record, paper_pages):
    headings = paper_record["headings"]
    assert [h["text"] for h in headings if h["level"] == 1] == PAPER_SECTIONS
    subsections = [h["text"] for h in headings if h["level"] == 2]
    for q, chinese in enumerate("一二三四五", start=1):
        assert any(s.startswith(f"5.{q} 问题{chinese}") for s in subsections), subsections
    text = "\n".join(paper_pages)
    for section in PAPER_SECTIONS:
        assert section in text
    # the book's numbers ("14.2. 问题重述") are gone
    assert not re.search(r"\b14\.\d+\.\s", text), "the book's section numbers are in the paper"
    assert "The contest paper" not in text and "Show code cell" not in text
    assert 12 <= paper_record["pages"] == book_pdf.pdf_pages(PAPER_PDF) <= 30


@pytest.mark.slow
def test_the_papers_tables_hold_the_librarys_numbers(paper_pages):
    """表1-表5 as the statement asks, every value the library's, to six decimals."""
    from dragon_lib.answers import answers

    a = answers()
    text = "\n".join(paper_pages)
    for n in range(1, 8):
        assert f"表{n}" in text
    expected = [
        _six(value)
        for q in ("q1", "q4")
        for handle in a[q]["handles"]
        for key in ("x_m", "y_m", "speed_m_s")
        for value in handle[key]
    ]
    expected += [_six(h[k]) for h in a["q2"]["handles"] for k in ("x_m", "y_m", "speed_m_s")]
    missing = [number for number in expected if number not in text]
    assert missing == [], f"table values not in the paper: {missing}"
    for label in ("龙头 x (m)", "第 51 节龙身 y (m)", "龙尾（后） (m/s)"):
        assert label.replace(" ", "") in text.replace(" ", "")


@pytest.mark.slow
def test_the_papers_figures_fonts_and_chinese(paper_record, paper_pages):
    rows = _run("pdfimages", "-list", str(PAPER_PDF)).splitlines()[2:]
    images = [row for row in rows if row.split()[2] == "image"]
    assert len(images) == paper_record["images"] == 6
    for n in range(1, 7):
        assert f"图{n}" in "\n".join(paper_pages)
    # every font embedded (Chromium embeds the CJK fonts' glyphs as Type 3 fonts), and
    # the Chinese text extractable from them
    fonts = _run("pdffonts", str(PAPER_PDF)).splitlines()[2:]
    assert fonts and all(" yes " in row for row in fonts), fonts
    assert len(CJK.findall(paper_pages[0])) > 500, "the 摘要 is in Chinese"


@pytest.mark.slow
def test_the_book_links_the_paper_and_its_zip_holds_it(paper_record):
    import zipfile

    page = (HTML / "book" / f"{book_pdf.PAPER_PAGE}.html").read_text(encoding="utf-8")
    assert f'href="../{book_pdf.PAPER_PDF_NAME}"' in page and PAPER_PDF.exists()
    zipped = HTML.parent / book_pdf.BOOK_ZIP_NAME
    if zipped.exists():
        with zipfile.ZipFile(zipped) as z:
            assert z.getinfo(book_pdf.PAPER_PDF_NAME).file_size == PAPER_PDF.stat().st_size


def test_heading_pages_finds_each_heading_nearest_its_guess():
    """The contents' check after the last print: a heading that moved to the sheet before
    (or after) the one the markers gave is found there; one on no sheet is an error."""
    pages = ["1. Intro\ntext", "2. The problem\n2.1. Data", "more\n2.2. Ques", "2.2. Questions"]
    entries = [
        (1, "1.", "Intro", "a"),
        (1, "2.", "The <em>problem</em>", "b"),
        (2, "2.2.", "Questions", "c"),
    ]
    assert book_pdf.heading_pages(pages, entries, [1, 3, 3]) == [1, 2, 4]
    with pytest.raises(RuntimeError, match="the heading 3. Missing is on no page"):
        book_pdf.heading_pages(pages, [(1, "3.", "Missing", "d")], [1])


def test_the_zip_the_paper_joins_is_the_one_the_build_writes():
    """book_pdf names the book's zip without importing build_book (which loads Jupyter
    Book): the two names must agree, or the paper would go into a zip nobody reads."""
    source = (ROOT / "scripts" / "build_book.py").read_text(encoding="utf-8")
    (name,) = re.findall(r'^ZIP_NAME = "([^"]+)"', source, re.MULTILINE)
    assert book_pdf.BOOK_ZIP_NAME == name
