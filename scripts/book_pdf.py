"""The whole book as one PDF, printed from the built HTML by headless Chromium.

``python scripts/book_pdf.py`` (after the HTML build) reads the chapters from
``_build/html/book`` in the order of ``_toc.yml`` and joins them into one HTML document,
``_build/pdf/bench-dragon-book.html``: a title page (the cover page without its list), a
contents with page numbers, then every page of the table of contents, each starting a new
sheet. The pages are printed as they are: the numbers, figures, tables and formulas are
the ones the build computed, never typed again. Every link between chapters becomes a
link inside the document (``05_collision.html#the-answer`` -> ``#05_collision--the-answer``:
each page's ids get its name as a prefix, so that the chapters' "summary" and "exercises"
stay apart). The widgets render from their saved states and print their current figure,
with their controls left off; the animations print as the book's print styles show them.
Before printing, a table or a displayed formula wider than the sheet gets a smaller font
(nothing may be cut off: the build fails if something still is), and a link to a file of
the HTML book (a figure's full-size image) becomes plain text.

Chromium cannot number the contents' entries itself, so the document is printed twice in
the same tab: the first time with an invisible marker in every heading the contents lists
and "000" for its page; ``pdftotext`` says on which page each marker landed; the numbers
are filled in, the markers removed (they are positioned out of the flow, so nothing
moves) and the document printed again, which must give the same number of pages. What
was measured (the pages, the images shown, each entry's page) is kept beside the
assembled HTML, ``_build/pdf/bench-dragon-book.json``, for the tests.

The assembled HTML lives outside ``_build/html`` (its links to the book's files point into
``../html``), so the zip of ``_build/html`` stays as it is. The PDF goes beside the zip,
``_build/bench-dragon-book.pdf``. Chinese characters need a CJK font installed (Debian:
``fonts-noto-cjk``); Chromium embeds every font it uses.

The contest paper (the chapter ``book/14_paper``, in Chinese) is printed a second time on
its own, as a contest paper: ``_build/html/bench-dragon-paper.pdf``, inside the HTML book
(its page links to it) and added to the book's zip. Its print has the contest's layout:
the paper's title and 摘要 on the first sheet; the sections numbered 一、二、… and 1.1,
1.2, … (the book's own numbers, "14.3", are removed; 摘要, 参考文献 and 附录 have none);
A4 with 2.5 cm margins, serif CJK text, page numbers; no English note, no code cells
(the paper has only outputs: tables, figures and the appendix's code). What was measured
goes beside the assembled HTML, ``_build/pdf/bench-dragon-paper.json``.
"""

from __future__ import annotations

import argparse
import base64
import html
import json
import os
import re
import signal
import subprocess
import sys
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from browser import Browser, find_chromium  # noqa: E402  (the tests' Chromium driver)

HTML_DIR = Path(os.environ.get("DRAGON_BOOK_HTML", ROOT / "_build" / "html")).resolve()
WORK_DIR = HTML_DIR.parent / "pdf"  # the assembled HTML and what was measured in it
PDF_NAME = "bench-dragon-book.pdf"  # beside the zip: HTML_DIR.parent / PDF_NAME

WIDGET_STATE = re.compile(
    r'<script type="application/vnd.jupyter.widget-state\+json">.*?</script>', re.DOTALL
)
ARTICLE = re.compile(r'<article class="bd-article">(.*?)</article>', re.DOTALL)
# a heading the contents lists: "5." (a chapter) or "5.4." / "10.6." (a section)
HEADING = re.compile(
    r'<h([12])><span class="section-number">(\d+\.(?:\d+\.)?) </span>(.*?)'
    r'<a class="headerlink" href="#([^"]+)"',
    re.DOTALL,
)
MARK = "TOCMARK{}X"  # the first print's marker in the heading of contents entry {}

# Only for this document, on paper: every page of the book on a sheet of its own, a
# title page, the contents, and no controls (the theme hides a page's first h1 in print,
# because its own print view repeats it above; here nothing repeats it).
PDF_CSS = """
@page { size: A4; }
.pdf-title { break-after: page; text-align: center; padding-top: 30%; }
.pdf-title h1 { font-size: 2.6em; margin-bottom: 1em; }
.pdf-title .toctree-wrapper { display: none; }
.pdf-title p { max-width: 34em; margin-left: auto; margin-right: auto; }
.pdf-title .pdf-author { margin-top: 3em; font-size: 1.1em; }
.bd-main .bd-content, .bd-article-container, .bd-main .bd-content .bd-article-container .bd-article {
  max-width: none; margin: 0; padding: 0; }  /* the sheet's width: no sidebars here */
.pdf-chapter { break-before: page; }
.bd-main .bd-content .bd-article h1:first-of-type { display: block; }
.pdf-contents { break-after: page; }
.pdf-contents ol { list-style: none; padding-left: 0; margin: 0; }
.pdf-contents li { display: flex; align-items: baseline; gap: 0.4em; margin: 0.15em 0; }
.pdf-contents li.pdf-level-1 { font-weight: 600; margin-top: 0.7em; }
.pdf-contents li.pdf-level-2 { padding-left: 2.2em; font-size: 0.95em; }
.pdf-contents a { color: inherit; text-decoration: none; }
.pdf-contents .pdf-leader { flex: 1; border-bottom: 1px dotted #999; }
.pdf-contents .pdf-page { font-variant-numeric: tabular-nums; flex: none; width: 2.4em;
                          text-align: right; }  /* "000" and "241" take the same room */
.pdf-mark-host { position: relative; }
.pdf-mark { position: absolute; left: 0; top: 0; font-size: 2px; line-height: 1;
            color: #fefefe; white-space: nowrap; }
figure, .dragon-explorer, .animation, table, .math.notranslate { break-inside: avoid; }
/* (print rules the lead may move to dragon.css) a code cell's box moves with its code
   rather than staying behind empty; long lines wrap instead of running off the sheet */
.cell_input { break-inside: avoid; }
pre { white-space: pre-wrap; overflow-wrap: anywhere; }
h1, h2, h3, h4 { break-after: avoid; break-inside: avoid; }
.dragon-explorer .widget-hbox, .dragon-explorer .widget-play, .dragon-explorer .widget-slider,
.dragon-explorer .widget-dropdown, .dragon-explorer .widget-toggle-buttons,
.anim-controls, a.headerlink, details.hide:not([open]), button.toggle-button {
  display: none !important; }
figure img { max-height: 215mm; width: auto; }  /* a tall figure keeps its caption */
"""

# Resolves once every formula is typeset, every widget rendered, every font and image
# loaded; then gives the number of widgets saved and rendered.
READY = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  if (window.MathJax && MathJax.startup) await MathJax.startup.promise;
  const views = document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]').length;
  const start = Date.now();
  while (document.querySelectorAll('.dragon-explorer').length < views && Date.now() - start < 120000)
    await sleep(200);
  await document.fonts.ready;
  await Promise.all([...document.images].map(i => i.complete ? null
      : new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); })));
  await sleep(500);  // the widgets' own MathJax passes, the players' first frames
  return {views, widgets: document.querySelectorAll('.dragon-explorer').length};
})()
"""

# On the sheet's width (the window's, with the print styles): every table or displayed
# formula wider than the text gets a smaller font, so that none loses its last columns;
# then gives what still sticks out or is cut off by a box that would scroll on screen.
FIT = r"""
(() => {
  const width = document.querySelector('article.bd-article').clientWidth;
  const shown = e => e.getBoundingClientRect().width > 0;
  for (const e of document.querySelectorAll('article table, article mjx-container[display="true"]')) {
    const room = Math.min(width, e.clientWidth || width);
    for (let tries = 0; tries < 6 && e.scrollWidth > room + 1 && shown(e); tries++) {
      const size = parseFloat(getComputedStyle(e).fontSize);
      e.style.fontSize = (0.98 * size * room / e.scrollWidth).toFixed(2) + 'px';
    }
  }
  const right = document.querySelector('article.bd-article').getBoundingClientRect().right;
  const blocks = 'table, pre, img, figure, .dragon-explorer, .animation, .output, '
      + 'mjx-container[display="true"], .pst-scrollable-table-container';
  return [...document.querySelectorAll(blocks)].filter(e => shown(e)
      && (e.getBoundingClientRect().right > right + 3  // a widget's image has a 2 px margin
          || (e.scrollWidth > e.clientWidth + 1 && getComputedStyle(e).overflowX !== 'visible')))
    .map(e => `${e.closest('.pdf-chapter, .pdf-title, nav')?.id}: <${e.tagName.toLowerCase()} class="${e.className}"> ${e.textContent.slice(0, 60)}`);
})()
"""

# A link to a file of the HTML book (a figure's full-size image, say) leads nowhere from
# the PDF: it becomes plain text. Links inside the document and to the web stay.
UNLINK_FILES = """
[...document.querySelectorAll('a[href]')]
  .filter(a => !/^(#|https?:|mailto:)/.test(a.getAttribute('href')))
  .map(a => { a.removeAttribute('href'); return 1; }).length
"""

# The images the print shows (each figure, each widget's current state, each animation's
# first frame), and those that did not load.
IMAGES = """
(() => {
  const shown = [...document.images].filter(i => i.getBoundingClientRect().width > 0);
  return {shown: shown.filter(i => i.naturalWidth > 0).length,
          broken: shown.filter(i => !i.naturalWidth).map(i => i.src.slice(0, 80))};
})()
"""

# Writes the pages found for the contents' entries (a list, in order) and removes the markers.
FILL_PAGES = """
((pages) => {
  document.querySelectorAll('.pdf-contents .pdf-page').forEach((e, i) => { e.textContent = pages[i]; });
  document.querySelectorAll('.pdf-mark').forEach(e => e.remove());
  return document.querySelectorAll('.pdf-mark').length;
})(%s)
"""

# the text's width on the sheet, in CSS pixels (96 to the inch): A4 less the margins
TEXT_WIDTH_PX = round((210 / 25.4 - 2 * 0.65) * 96)
PRINT = {
    "paperWidth": 210 / 25.4,  # A4, in inches
    "paperHeight": 297 / 25.4,
    "marginTop": 0.7,
    "marginBottom": 0.7,
    "marginLeft": 0.65,  # TEXT_WIDTH_PX depends on these two
    "marginRight": 0.65,
    "printBackground": True,
    "displayHeaderFooter": True,
    "headerTemplate": "<span></span>",
    "footerTemplate": (
        '<div style="width:100%;text-align:center;font-size:9px;color:#555;">'
        '<span class="pageNumber"></span></div>'
    ),
    "generateTaggedPDF": True,
    "generateDocumentOutline": True,  # the headings as the PDF's bookmarks
    "transferMode": "ReturnAsStream",
}


@dataclass
class Page:
    """One page of the built book: its name ("05_collision"), head and article."""

    name: str
    head: str
    article: str


def toc_pages(root: Path = ROOT) -> list[str]:
    """The pages of ``_toc.yml`` in reading order ("book/index", "book/01_introduction", ...)."""
    toc = (root / "_toc.yml").read_text(encoding="utf-8")
    return re.findall(r"^(?:root|\s*- file):\s*(\S+)", toc, re.MULTILINE)


def read_page(path: Path) -> Page:
    """The head and the article of one built page."""
    text = path.read_text(encoding="utf-8")
    head = text[text.index("<head>") + len("<head>") : text.index("</head>")]
    found = ARTICLE.search(text)
    if found is None:
        raise ValueError(f"{path}: no <article class='bd-article'>")
    return Page(path.stem, head, found.group(1))


def local_ids(article: str, name: str, names: set[str]) -> str:
    """The article with its ids prefixed by ``name--`` and every link to a page of the
    book turned into a link inside the document. Ids that start with "_" are left alone:
    the animations' scripts look theirs up by name."""
    article = re.sub(r'(\sid=")([^"_][^"]*)"', rf'\g<1>{name}--\g<2>"', article)
    article = re.sub(r'href="#([^"_][^"]*)"', rf'href="#{name}--\g<1>"', article)

    def to_anchor(link: re.Match) -> str:
        page, fragment = link.group(1), link.group(2)
        if page not in names:
            return link.group(0)  # not a page of the book: left as it is (tests catch it)
        return f'href="#{page}--{fragment}"' if fragment else f'href="#{page}"'

    return re.sub(r'href="([\w-]+)\.html(?:#([^"]*))?"', to_anchor, article)


def scope_styles(article: str, name: str) -> str:
    """A page's own ``<style>`` (the handout's print layout) kept to that page: its rules
    nested in the page's wrapper, ``.bd-article`` read as the wrapper itself (an ``@page``
    rule cannot be nested and is dropped: the whole book has one page size)."""

    def scoped(style: re.Match) -> str:
        rules = style.group(2).replace(".bd-article", "&")
        return f'{style.group(1)}[id="{name}"] {{ {rules} }}{style.group(3)}'

    return re.sub(r"(<style[^>]*>)(.*?)(</style>)", scoped, article, flags=re.DOTALL)


def relocate(fragment: str, html_dir: Path, work_dir: Path) -> str:
    """Links to the book's files ("../_static/...", "../_images/...") from a page in
    ``html_dir/book``, rewritten for a document in ``work_dir``."""
    prefix = Path(os.path.relpath(html_dir, work_dir)).as_posix() + "/"
    return re.sub(r'((?:src|href)=")\.\./', lambda m: m.group(1) + prefix, fragment)


def shared_head(pages: list[Page]) -> str:
    """The head every chapter shares: the stylesheets and scripts of a page that loads the
    widget manager, less what belongs to one page (its title, its widgets' state, its
    neighbours, the search) and the theme's scripts, which drive the navigation bars
    (absent here). Fails if another page loads a file this one does not."""
    base = next((p for p in pages if "html-manager/embed-amd.js" in p.head), pages[0])
    files = re.compile(r'(?:src|href)="(\.\./_static/[^"?]+)')
    missing = {f for p in pages for f in files.findall(p.head)} - set(files.findall(base.head))
    if missing:
        raise ValueError(f"pages load files {base.name} does not: {sorted(missing)}")
    head = WIDGET_STATE.sub("", base.head)
    head = re.sub(r"<title>.*?</title>", "", head, flags=re.DOTALL)
    head = re.sub(r'<link rel="(?:index|search|next|prev)"[^>]*>', "", head)
    head = re.sub(r"<script>DOCUMENTATION_OPTIONS.pagename = [^<]*</script>", "", head)
    script = r'<script src="[^"]*(?:searchtools|language_data|searchindex|sphinx-book-theme)\.js[^"]*"></script>'
    head = re.sub(script, "", head)
    head = re.sub(r'<link rel="preload" as="script"[^>]*>', "", head)
    return head


def contents_entries(chapters: list[Page]) -> list[tuple[int, str, str, str]]:
    """(level, number, title HTML, id) of every chapter and section the contents lists."""
    entries = []
    for page in chapters:
        for _, number, title, ident in HEADING.findall(page.article):
            entries.append((number.count("."), number, title.strip(), ident))
    return entries


def mark_headings(article: str, idents: dict[str, int]) -> str:
    """Every heading the contents lists gets its invisible marker (for the first print)."""

    def mark(found: re.Match) -> str:
        index = idents.get(found.group(4))
        if index is None:
            return found.group(0)
        level = found.group(1)
        marker = f'<span class="pdf-mark">{MARK.format(index)}</span>'
        rest = found.group(0)[len(f"<h{level}>") :]
        return f'<h{level} class="pdf-mark-host">{marker}{rest}'

    return HEADING.sub(mark, article)


def assemble(
    html_dir: Path = HTML_DIR, work_dir: Path = WORK_DIR, root: Path = ROOT
) -> tuple[str, list[tuple[int, str, str, str]]]:
    """The whole book as one HTML document, for a file in ``work_dir``; and the contents'
    entries (level, number, title HTML, id)."""
    names = [Path(p).name for p in toc_pages(root)]
    pages = [read_page(html_dir / "book" / f"{name}.html") for name in names]
    cover, chapters = pages[0], pages[1:]
    known = set(names)
    for page in pages:
        page.article = scope_styles(local_ids(page.article, page.name, known), page.name)

    entries = contents_entries(chapters)
    idents = {ident: i for i, (_, _, _, ident) in enumerate(entries)}
    rows = "\n".join(
        f'<li class="pdf-level-{level}"><a href="#{ident}"><span class="pdf-number">'
        f'{number}</span> {title}</a><span class="pdf-leader"></span>'
        f'<span class="pdf-page">000</span></li>'
        for level, number, title, ident in entries
    )
    author = re.search(r"^author:\s*(.+)$", (root / "_config.yml").read_text(), re.MULTILINE)
    title_page = (
        f'<div class="pdf-title" id="{cover.name}">{cover.article}'
        + (f'<p class="pdf-author">{html.escape(author.group(1))}</p>' if author else "")
        + "</div>"
    )
    contents = f'<nav class="pdf-contents" id="contents"><h1>Contents</h1><ol>{rows}</ol></nav>'
    body = [title_page, contents]
    for page in chapters:
        article = mark_headings(page.article, idents)
        body.append(f'<div class="pdf-chapter" id="{page.name}">{article}</div>')
    states = "\n".join(m.group(0) for p in pages for m in WIDGET_STATE.finditer(p.head))
    title = re.sub(r"<[^>]+>", "", re.search(r"<h1>(.*?)<a", cover.article, re.DOTALL).group(1))
    document = f"""<!DOCTYPE html>
<html lang="en">
<head>
<title>{title.strip()}</title>
{shared_head(pages)}
{states}
<style>{PDF_CSS}</style>
</head>
<body data-default-mode="">
<main id="main-content" class="bd-main" role="main"><div class="bd-content">
<div class="bd-article-container"><article class="bd-article">
{"".join(body)}
</article></div></div></main>
</body>
</html>
"""
    return relocate(document, html_dir, work_dir), entries


def _browser(width_px: int) -> Browser:
    """Headless Chromium with a window as wide as the sheet's text."""
    executable = find_chromium()
    if executable is None:
        raise RuntimeError("no Chromium (apt install chromium, or set DRAGON_CHROMIUM)")
    return Browser(executable, width=width_px, height=1400)


def _ready_to_print(browser: Browser, document: Path):
    """Open ``document`` in a tab, wait for its formulas, widgets, fonts and images, switch
    to the print styles, fit what is wider than the sheet and unlink the book's files.
    Returns the tab, what READY found (widgets saved, rendered) and the images shown;
    fails on a script error, a failed request, a widget not rendered, something still too
    wide or an image that did not load."""
    tab = browser.page()
    tab.goto(document.as_uri(), timeout=180)
    ready = tab.evaluate(READY, timeout=240)
    if ready["widgets"] < ready["views"]:
        raise RuntimeError(f"widgets did not render: {ready}")
    if tab.exceptions() or tab.failed_requests():
        raise RuntimeError(f"{document}: {tab.exceptions()} {tab.failed_requests()}")
    tab.call("Emulation.setEmulatedMedia", {"media": "print"})
    too_wide = tab.evaluate(FIT)
    if too_wide:
        raise RuntimeError("wider than the sheet:\n" + "\n".join(too_wide))
    tab.evaluate(UNLINK_FILES)
    images = tab.evaluate(IMAGES)
    if images["broken"]:
        raise RuntimeError(f"images that did not load: {images['broken']}")
    return tab, ready, images


def _print(tab, path: Path, options: dict = PRINT) -> int:
    """Print the tab's document to ``path`` (streamed: the PDF is tens of MB); its pages."""
    handle = tab.call("Page.printToPDF", options, timeout=600)["stream"]
    with path.open("wb") as out:
        while True:
            chunk = tab.call("IO.read", {"handle": handle, "size": 1 << 20}, timeout=120)
            data = chunk["data"]
            out.write(base64.b64decode(data) if chunk.get("base64Encoded") else data.encode())
            if chunk.get("eof"):
                break
    tab.call("IO.close", {"handle": handle})
    return pdf_pages(path)


def pdf_pages(path: Path) -> int:
    """The number of pages of a PDF (pdfinfo)."""
    info = subprocess.run(["pdfinfo", str(path)], capture_output=True, text=True, check=True)
    return int(re.search(r"^Pages:\s+(\d+)", info.stdout, re.MULTILINE).group(1))


def pdf_text(path: Path) -> list[str]:
    """The text of every page of a PDF (pdftotext), page 1 first."""
    text = subprocess.run(
        ["pdftotext", "-enc", "UTF-8", str(path), "-"], capture_output=True, text=True, check=True
    ).stdout
    return text.split("\f")[:-1]


def marker_pages(pages: list[str], count: int) -> list[int]:
    """The page (from 1) on which each of ``count`` markers was printed."""
    found = {}
    for number, text in enumerate(pages, start=1):
        for index in re.findall(MARK.format(r"(\d+)"), text):
            found.setdefault(int(index), number)
    missing = [i for i in range(count) if i not in found]
    if missing:
        raise RuntimeError(f"contents entries {missing} were not found in the first print")
    return [found[i] for i in range(count)]


def heading_pages(pages: list[str], entries, guess: list[int]) -> list[int]:
    """The page (from 1) on which each contents entry's heading (its number, the first word
    of its title) is printed: on its guessed page if it is there, else on the nearest page
    after the contents that has it."""
    found = []
    for (_, number, title, _), page in zip(entries, guess, strict=True):
        word = html.unescape(re.sub(r"<[^>]+>", "", title)).split()[0]
        # the number at a line's start and the word on the page: pdftotext does not always
        # keep them together (a heading above a table: "14.6.\n\n符号说明")
        heading = re.compile(rf"^{re.escape(number)}\s", re.MULTILINE)
        # not on the contents' own sheets, which list every heading too
        near = sorted(range(min(guess), len(pages) + 1), key=lambda n: abs(n - page))
        where = next(
            (n for n in near if heading.search(pages[n - 1]) and word in pages[n - 1]), None
        )
        if where is None:
            raise RuntimeError(f"contents: the heading {number} {word} is on no page")
        found.append(where)
    return found


def build_pdf(html_dir: Path = HTML_DIR, target: Path | None = None) -> dict:
    """Assemble, print twice, write the PDF (``html_dir/../bench-dragon-book.pdf``) and,
    beside the assembled HTML, what was measured in it (``bench-dragon-book.json``: the
    pages, the images shown, the contents with their pages). Returns that record."""
    started = time.monotonic()
    work_dir = html_dir.parent / "pdf"
    work_dir.mkdir(parents=True, exist_ok=True)
    target = target or html_dir.parent / PDF_NAME
    document = work_dir / PDF_NAME.replace(".pdf", ".html")
    text, entries = assemble(html_dir, work_dir)
    document.write_text(text, encoding="utf-8")
    first = work_dir / "first-print.pdf"
    partial = target.with_suffix(".pdf.partial")
    with _browser(TEXT_WIDTH_PX) as browser:
        tab, ready, images = _ready_to_print(browser, document)
        pages = _print(tab, first)
        numbers = marker_pages(pdf_text(first), len(entries))
        tab.evaluate(FILL_PAGES % numbers)
        again = _print(tab, partial)
        # Chromium does not always lay a document out the same way twice: a heading near
        # a sheet's end (a Chinese one after a list) was seen on alternate sheets in
        # alternate prints of the same document. Each heading is looked for where the
        # contents says it is; if one is not there, the same document is printed again,
        # and only then the contents corrected, until a print agrees with its contents.
        for attempt in range(6):
            found = heading_pages(pdf_text(partial), entries, numbers)
            if found == numbers:
                break
            if attempt % 2:
                numbers = found
                tab.evaluate(FILL_PAGES % numbers)
            again = _print(tab, partial)
        else:
            raise RuntimeError("no print agreed with its contents in six prints")
    if again != pages:
        raise RuntimeError(f"the second print has {again} pages, the first {pages}")
    partial.replace(target)
    first.unlink()
    record = {
        "pdf": str(target),
        "html": str(document),
        "pages": pages,
        "images": images["shown"],
        "widgets": ready["widgets"],
        "contents": [
            {"number": number, "title": html.unescape(re.sub(r"<[^>]+>", "", title)), "page": page}
            for (_, number, title, _), page in zip(entries, numbers, strict=True)
        ],
        "bytes": target.stat().st_size,
        "seconds": round(time.monotonic() - started, 1),
    }
    document.with_suffix(".json").write_text(json.dumps(record, indent=1, ensure_ascii=False))
    return record


PAPER_PAGE = "14_paper"  # the chapter that is the contest paper
PAPER_PDF_NAME = "bench-dragon-paper.pdf"  # in the HTML book: html/bench-dragon-paper.pdf
BOOK_ZIP_NAME = "bench-dragon-book.zip"  # scripts/build_book.py's, beside the HTML book
PAPER_MARGIN_IN = 2.5 / 2.54  # the contest's margins: 2.5 cm all round
PAPER_TEXT_WIDTH_PX = round((210 / 25.4 - 2 * PAPER_MARGIN_IN) * 96)
# Unnumbered sections of a contest paper (the rest are 一、二、…, their sections 1.1, …)
PAPER_UNNUMBERED = ("paper-abstract", "paper-references", "paper-appendix")

PAPER_CSS = """
@page { size: A4; }
html { font-size: 12pt; }
body, .bd-article, p, li, td, th, caption {
  font-family: "Noto Serif CJK SC", "Noto Serif CJK", "Noto Serif", serif; }
.bd-article { line-height: 1.65; text-align: justify; }
.bd-main .bd-content, .bd-article-container, .bd-main .bd-content .bd-article-container .bd-article {
  max-width: none; margin: 0; padding: 0; }
.paper-note, a.headerlink, .cell_input, button.toggle-button, details.hide:not([open]),
.bd-main .bd-content .bd-article-container article.bd-article h1 { display: none !important; }
.paper-title p { text-align: center; font-size: 18pt; font-weight: 700; margin: 0 0 0.8em; }
section[id="paper-abstract"] { break-after: page; }
section[id="paper-abstract"] > h2 { text-align: center; }
h2 { font-size: 15pt; margin: 1.1em 0 0.5em; }
h3 { font-size: 13pt; margin: 0.9em 0 0.4em; }
h2, h3 { break-after: avoid; break-inside: avoid; font-weight: 700; }
.paper-caption p { text-align: center; font-size: 10.5pt; margin: 0.2em 0 1.2em; }
figure, img, table, .math.notranslate, .cell_output { break-inside: avoid; }
.cell:has(+ .paper-caption), .cell:has(+ .paper-caption) .cell_output { break-after: avoid; }
.paper-caption { break-before: avoid; }
.cell:has(pre), .cell:has(pre) .cell_output, .cell:has(pre) .output,
.cell:has(pre) div.highlight, .cell:has(pre) pre {
  break-inside: auto !important; overflow: visible !important; display: block !important; }
  /* the appendix's code flows over sheets (a box that scrolls cannot be broken) */
p:has(+ .cell) { break-after: avoid; }  /* "带符号距离 (4):" stays with its code */
table.dragon-table { margin: 0.6em auto; font-size: 10.5pt; }
table.dragon-table caption { caption-side: top; font-weight: 700; text-align: center; }
table { margin-left: auto; margin-right: auto; }
.cell_output { text-align: center; }
.bd-article .cell_output img { display: block !important; margin: 0 auto !important;
                               max-width: 88%; max-height: 150mm; }
pre { white-space: pre-wrap; overflow-wrap: anywhere; font-size: 7.5pt; line-height: 1.35;
      text-align: left; }
"""

PAPER_PRINT = {
    **PRINT,
    "marginTop": PAPER_MARGIN_IN,
    "marginBottom": PAPER_MARGIN_IN,
    "marginLeft": PAPER_MARGIN_IN,
    "marginRight": PAPER_MARGIN_IN,
    "footerTemplate": (
        '<div style="width:100%;text-align:center;font-size:10px;color:#333;">'
        '<span class="pageNumber"></span></div>'
    ),
}


def assemble_paper(html_dir: Path = HTML_DIR, work_dir: Path = WORK_DIR) -> str:
    """The contest paper's page as a document of its own, for a file in ``work_dir``: the
    book's section numbers removed, its numbered sections marked for the paper's own."""
    page = read_page(html_dir / "book" / f"{PAPER_PAGE}.html")
    article = re.sub(r'<span class="section-number">[^<]*</span>', "", page.article)
    article = re.sub(r'<a class="headerlink"[^>]*>.*?</a>', "", article, flags=re.DOTALL)
    article = number_paper_sections(article)
    title = re.search(r'<div class="paper-title[^"]*">\s*<p>(.*?)</p>', article, re.DOTALL)
    name = html.unescape(re.sub(r"<[^>]+>", "", title.group(1))).strip() if title else "Paper"
    document = f"""<!DOCTYPE html>
<html lang="zh-CN">
<head>
<title>{html.escape(name)}</title>
{shared_head([page])}
<style>{PAPER_CSS}</style>
</head>
<body data-default-mode="">
<main id="main-content" class="bd-main" role="main"><div class="bd-content">
<div class="bd-article-container"><article class="bd-article">
{article}
</article></div></div></main>
</body>
</html>
"""
    return relocate(document, html_dir, work_dir)


CHINESE_NUMERALS = "一二三四五六七八九十"
PAPER_HEADING = re.compile(
    r'<section id="([^"]+)"[^>]*>((?:\s*<span id="[^"]*"></span>)*)\s*<h([23])>'
)


def number_paper_sections(article: str) -> str:
    """The paper's sections numbered as a contest paper's: 一、二、… for each h2 (but
    :data:`PAPER_UNNUMBERED`), 1.1, 1.2, … for the h3 in them."""
    count = {"section": 0, "sub": 0, "numbered": False}

    def number(found: re.Match) -> str:
        ident, level = found.group(1), found.group(3)
        if level == "2":
            count["numbered"], count["sub"] = ident not in PAPER_UNNUMBERED, 0
            if not count["numbered"]:
                return found.group(0)
            count["section"] += 1
            if count["section"] > len(CHINESE_NUMERALS):
                raise ValueError(f"the paper has more than {len(CHINESE_NUMERALS)} sections")
            label = CHINESE_NUMERALS[count["section"] - 1] + "、"
        elif count["numbered"]:
            count["sub"] += 1
            label = f"{count['section']}.{count['sub']} "
        else:
            return found.group(0)
        return f'{found.group(0)}<span class="paper-number">{label}</span>'

    return PAPER_HEADING.sub(number, article)


def build_paper_pdf(html_dir: Path = HTML_DIR, target: Path | None = None) -> dict:
    """Print the contest paper (``html_dir/bench-dragon-paper.pdf``), add it to the book's
    zip, and keep what was measured beside the assembled HTML (``bench-dragon-paper.json``:
    its pages, images and headings). Returns that record."""
    started = time.monotonic()
    work_dir = html_dir.parent / "pdf"
    work_dir.mkdir(parents=True, exist_ok=True)
    target = target or html_dir / PAPER_PDF_NAME
    document = work_dir / PAPER_PDF_NAME.replace(".pdf", ".html")
    document.write_text(assemble_paper(html_dir, work_dir), encoding="utf-8")
    partial = target.with_suffix(".pdf.partial")
    with _browser(PAPER_TEXT_WIDTH_PX) as browser:
        tab, _, images = _ready_to_print(browser, document)
        headings = tab.evaluate(PAPER_HEADINGS)
        pages = _print(tab, partial, PAPER_PRINT)
    partial.replace(target)
    zipped = html_dir.parent / BOOK_ZIP_NAME
    if zipped.exists():
        add_to_zip(zipped, target, target.relative_to(html_dir).as_posix())
    record = {
        "pdf": str(target),
        "html": str(document),
        "pages": pages,
        "images": images["shown"],
        "headings": headings,
        "bytes": target.stat().st_size,
        "seconds": round(time.monotonic() - started, 1),
    }
    document.with_suffix(".json").write_text(json.dumps(record, indent=1, ensure_ascii=False))
    return record


# The paper's headings as the print shows them, in order.
PAPER_HEADINGS = r"""
[...document.querySelectorAll('article h2, article h3')].filter(h => h.offsetParent !== null)
  .map(h => ({level: h.tagName === 'H2' ? 1 : 2, text: h.textContent.trim()}))
"""


def add_to_zip(zipped: Path, path: Path, name: str) -> None:
    """``path`` into the zip as ``name`` (replacing an older copy: the zip is rewritten)."""
    with zipfile.ZipFile(zipped) as z:
        present = name in z.namelist()
    if not present:
        with zipfile.ZipFile(zipped, "a", compression=zipfile.ZIP_DEFLATED) as z:
            z.write(path, name)
        return
    partial = zipped.with_suffix(".zip.partial")
    with (
        zipfile.ZipFile(zipped) as old,
        zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=6) as new,
    ):
        for item in old.infolist():
            if item.filename != name:
                new.writestr(item, old.read(item.filename))
        new.write(path, name)
    partial.replace(zipped)


def main(argv: list[str] | None = None) -> int:
    # stopped (the test command stops a print it no longer needs): leave by SystemExit,
    # so that the open Browser closes its Chromium instead of leaving it running
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--html", type=Path, default=HTML_DIR, help="the built HTML book")
    parser.add_argument("--output", type=Path, default=None, help="the PDF to write")
    args = parser.parse_args(argv)
    if not (args.html / "book" / "index.html").exists():
        print(f"book_pdf.py: no built book in {args.html}: build the HTML first", file=sys.stderr)
        return 2
    made = build_pdf(args.html.resolve(), target=args.output)
    print(
        f"scripts/book_pdf.py: the book as one PDF: {made['pdf']} ({made['pages']} pages, "
        f"{made['bytes'] / 1e6:.0f} MB, {made['seconds']:.0f} s)"
    )
    paper = build_paper_pdf(args.html.resolve())
    print(
        f"scripts/book_pdf.py: the contest paper: {paper['pdf']} ({paper['pages']} pages, "
        f"{paper['seconds']:.0f} s)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
