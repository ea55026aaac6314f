"""Search that finds a word's section, also in a book opened from the file system.

Sphinx's search page links a result to a whole chapter, and makes each result's summary
by fetching the result's page: a browser refuses that for a ``file://`` URL, so a book
read from a folder or a USB stick shows result titles only. This Sphinx extension writes,
at the end of an HTML build, ``_static/section-index.js``: every section of every page
(its title and each section down to ``DEPTH``, h3), with

- the page's URL and the section's anchor, the numbered title as the HTML shows it
  ("5.3. The first contact", from ``env.toc_secnumbers``) and the chapter's numbered title;
- the section's own text, read from the resolved doctree (the ``doctree-resolved``
  event: cross-references and glued numbers as the page shows them), without its
  subsections' text (they are entries of their own; a section deeper than ``DEPTH`` is
  part of its parent's text), with whitespace collapsed, and without code cells (their
  source and outputs), raw HTML, displayed maths or images; a code block in the prose is
  kept up to ``CODE_CHARS`` characters.

It is a script (``window.dragonSectionIndex = {...}``), not JSON, so that the search page
can load it with a ``<script>`` tag from ``file://``. The search page alone gets
``_static/section-search.js`` and ``section-search.css`` (in ``book/_static``): on
``search.html?q=...`` the script loads the index and lists, above Sphinx's own results,
the sections that contain every word of the query, linked to their anchors, each with a
snippet around its first hit.

A build that writes only some pages keeps the other pages' entries from the index the
previous build wrote (their doctrees are not resolved again).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from docutils import nodes

INDEX = "section-index.js"  # under _static
VARIABLE = "dragonSectionIndex"
DEPTH = 3  # h1 (the chapter's title), h2 and h3 are entries; deeper sections fold into them
CODE_CHARS = 120  # of a code block in the prose (code cells are left out)
SCRIPT = "section-search.js"  # book/_static
STYLE = "section-search.css"  # book/_static
_SPACE = re.compile(r"\s+")
_SKIPPED_CLASSES = {"cell", "cell_input", "cell_output"}  # myst-nb's code cells
_SKIPPED_NAMES = {"toctree", "index", "only", "pending_xref_condition"}
_FOUND: dict[str, list[dict]] = {}  # docname -> entries, of the pages this build wrote


def _skipped(node: nodes.Node) -> bool:
    """Whether ``node`` and all it holds are left out of a section's text."""
    if isinstance(
        node,
        nodes.comment
        | nodes.raw
        | nodes.system_message
        | nodes.substitution_definition
        | nodes.image
        | nodes.math_block,
    ):
        return True
    if isinstance(node, nodes.Element):
        if _SKIPPED_CLASSES.intersection(node.get("classes", ())):
            return True
        return type(node).__name__ in _SKIPPED_NAMES
    return False


def _titled(section: nodes.section) -> bool:
    """A heading's section (sphinx-exercise wraps an exercise's content in an untitled
    one: that is text of the section around it)."""
    return bool(section.children) and isinstance(section[0], nodes.title)


def _text(node: nodes.Node, parts: list[str], sections: list[nodes.section], depth: int) -> None:
    """Append the text of ``node`` to ``parts``; subsections that are entries of their own
    go to ``sections`` instead."""
    if isinstance(node, nodes.Text):
        parts.append(node.astext())
        return
    if _skipped(node):
        return
    if isinstance(node, nodes.section) and depth < DEPTH and _titled(node):
        sections.append(node)
        return
    if isinstance(node, nodes.literal_block):
        code = _SPACE.sub(" ", node.astext()).strip()
        parts.append(f" {code[:CODE_CHARS]}{' …' if len(code) > CODE_CHARS else ''} ")
        return
    block = not isinstance(node, nodes.Inline)
    if block:
        parts.append(" ")  # paragraphs, list items, table cells: words apart
    for child in node.children:
        _text(child, parts, sections, depth)
    if block:
        parts.append(" ")


def section_entries(
    doctree: nodes.document, secnumbers: dict[str, tuple[int, ...]], suffix: str = ". "
) -> list[dict]:
    """Every section of a page down to ``DEPTH``, in page order, as a dictionary:
    ``anchor`` (its first id), ``title`` (numbered as the HTML shows it, with ``suffix``
    after the number), ``level`` (1 for the page's title) and ``text`` (its own text,
    whitespace collapsed).

    ``secnumbers`` are the page's section numbers (``env.toc_secnumbers[docname]``: ``""``
    for the page's title, ``"#<id>"`` for a section).
    """
    entries: list[dict] = []

    def visit(section: nodes.section, level: int) -> None:
        anchor = section["ids"][0] if section["ids"] else ""
        titled = _titled(section)
        heading = section[0].astext() if titled else ""
        number = secnumbers.get("" if not entries else "#" + anchor)  # "": the page's title
        if number:
            heading = ".".join(map(str, number)) + suffix + heading
        parts: list[str] = []
        subsections: list[nodes.section] = []
        for child in section.children[1:] if titled else section.children:
            _text(child, parts, subsections, level)
        text = _SPACE.sub(" ", "".join(parts)).strip()
        title = _SPACE.sub(" ", heading).strip()
        entries.append({"anchor": anchor, "title": title, "level": level, "text": text})
        for subsection in subsections:
            visit(subsection, level + 1)

    for top in doctree.children:
        if isinstance(top, nodes.section):
            visit(top, 1)
    return entries


def page_order(env) -> list[str]:
    """The pages in the order of the table of contents, then any others by name."""
    order: list[str] = []
    seen: set[str] = set()

    def walk(docname: str) -> None:
        if docname in seen or docname not in env.all_docs:
            return
        seen.add(docname)
        order.append(docname)
        for child in env.toctree_includes.get(docname, ()):
            walk(child)

    walk(env.config.root_doc)
    order += sorted(set(env.all_docs) - seen)
    return order


def render(pages: list[tuple[str, list[dict]]]) -> str:
    """The index script for ``(url, entries)`` pairs, in order.

    ``pages`` becomes ``[[url, chapter title], ...]`` and ``sections`` ``[[page, anchor,
    title, text], ...]`` (``page`` an index into ``pages``): arrays, not objects, and
    JSON with no spaces or ``\\u`` escapes (Chinese text is 3 bytes a character, not 6).
    """
    data: dict[str, list] = {"pages": [], "sections": []}
    for url, entries in pages:
        if not entries:
            continue
        data["pages"].append([url, entries[0]["title"]])
        number = len(data["pages"]) - 1
        for entry in entries:
            data["sections"].append([number, entry["anchor"], entry["title"], entry["text"]])
    payload = json.dumps(data, ensure_ascii=False, separators=(",", ":"))
    payload = payload.replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")
    return (
        "// Every section of the book, for the search page (book/_ext/section_search.py).\n"
        f"window.{VARIABLE} = {payload};\n"
    )


def parse(script: str) -> dict:
    """The data of an index script (for a partial build and for the tests)."""
    start = script.index("=", script.index(f"window.{VARIABLE}")) + 1
    return json.loads(script[start:].strip().rstrip(";"))


# --- Sphinx ---------------------------------------------------------------------------


def _html(app) -> bool:
    return app.builder.name in ("html", "dirhtml")


def _doctree_resolved(app, doctree, docname) -> None:
    if not _html(app):
        return
    _FOUND[docname] = section_entries(
        doctree, app.env.toc_secnumbers.get(docname, {}), app.config.html_secnumber_suffix
    )


def _page_context(app, pagename, templatename, context, doctree) -> None:
    if pagename == "search" and _html(app):  # this page alone
        app.add_css_file(STYLE)
        app.add_js_file(SCRIPT, defer="defer")


def _earlier(target: Path) -> dict[str, list[dict]]:
    """The entries of the index an earlier build wrote, by page URL (none if unreadable)."""
    try:
        data = parse(target.read_text(encoding="utf-8"))
        return {
            url: [
                {"anchor": anchor, "title": title, "text": text}
                for page, anchor, title, text in data["sections"]
                if page == number
            ]
            for number, (url, _) in enumerate(data["pages"])
        }
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def _build_finished(app, exception) -> None:
    if exception is not None or not _html(app):
        return
    from sphinx.util import logging

    env = app.env
    target = Path(app.outdir) / "_static" / INDEX
    # a build that wrote only some pages: the others' entries as the last build wrote them
    earlier = _earlier(target) if set(_FOUND) != set(env.all_docs) else {}
    pages = []
    for docname in page_order(env):
        url = app.builder.get_target_uri(docname)
        entries = _FOUND.get(docname, earlier.get(url))
        if entries:
            pages.append((url, entries))
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(render(pages), encoding="utf-8")
    logging.getLogger(__name__).info(
        f"section_search: _static/{INDEX}, {sum(len(e) for _, e in pages)} sections of "
        f"{len(pages)} pages, {target.stat().st_size / 1e3:.0f} kB"
    )


def _builder_inited(app) -> None:
    _FOUND.clear()  # a second build in the same process starts afresh


def setup(app):
    app.connect("builder-inited", _builder_inited)
    app.connect("doctree-resolved", _doctree_resolved)
    app.connect("html-page-context", _page_context)
    app.connect("build-finished", _build_finished)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
