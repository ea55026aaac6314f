"""The chapters as downloadable notebooks (``book/_ext/notebooks.py``).

The conversion is checked twice: on small MyST texts with made-up references (no build
needed), and on every executed notebook of the last build (``_build/jupyter_execute``,
``DRAGON_BOOK_BUILD`` elsewhere), cleaned as the build cleans it: a valid notebook, no MyST
syntax left, the numbers and cross-references the HTML page shows, the chapter's own code
cells with their executed outputs, a picture in every widget output, and a link in the
page's download menu. One slow test runs a cleaned chapter with nothing but the installed
library, in a folder outside the repository. Without a built book these tests are skipped
(under CI they fail), as the browser tests are.
"""

from __future__ import annotations

import ast
import base64
import html
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import jupytext
import nbformat
import pytest
from built import absent

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "book" / "_ext"))
import notebooks as nbx  # noqa: E402

BUILD = Path(os.environ.get("DRAGON_BOOK_BUILD", ROOT / "_build"))
EXECUTED = BUILD / "jupyter_execute"
HTML = BUILD / "html"


def _has_code(md: Path) -> bool:
    text = md.read_text(encoding="utf-8")
    return text.startswith("---\njupytext:") and "```{code-cell}" in text


CHAPTERS = sorted(f"book/{md.stem}" for md in (ROOT / "book").glob("*.md") if _has_code(md))
WITHOUT_CODE = sorted(f"book/{md.stem}" for md in (ROOT / "book").glob("*.md") if not _has_code(md))
MYST = re.compile(r"\{glue|\{(?:numref|ref|eq|math|doc)\}|:::|```\{|^\s*\([\w-]+\)=\s*$", re.M)


# --- the conversion, on small texts ----------------------------------------------------


@pytest.fixture
def refs():
    return nbx.References(
        fignumbers={
            "book/a": {
                "figure": {"fig-x": (4, 2)},
                "displaymath": {"equation-eq-x": (4, 1)},
                "exercise": {"ex-x": (4, 3)},
            }
        },
        secnumbers={"book/a": {"": (4,), "#the-part": (4, 1)}, "book/b": {"": (5,)}},
        titles={"book/a": "Chapter A", "book/b": "Chapter B"},
        labels={
            "fig-x": ("book/a", "fig-x", "A caption."),
            "sec-x": ("book/a", "the-part", "The part"),
            "ex-x": ("book/a", "ex-x", "Exercise"),
        },
        anonlabels={"fig-x": ("book/a", "fig-x"), "ex-x": ("book/a", "ex-x")},
        equations={"eq-x": ("book/a", 1)},
        exercises={"ex-x": ("book/a", "Try it")},
        numfig_format={"figure": "Fig. %s", "section": "Section %s", "exercise": "Exercise %s"},
        project="The Book",
    )


GLUE = {
    ("book/a", "v"): {"data": {"text/plain": "3.14159"}},
    ("book/a", "n"): {"data": {"text/plain": "42.0"}},
    ("book/a", "md"): {"data": {"text/markdown": "1, 51 and 101", "text/plain": "<Markdown>"}},
    ("book/a", "tex"): {"data": {"text/latex": r"$\displaystyle x = 1$", "text/plain": "x"}},
    ("book/b", "w"): {"data": {"text/plain": "'two'"}},
}


def _clean(text: str, refs, docname="book/a") -> str:
    markdown, _, problems = nbx.clean_markdown(
        text, docname, refs, lambda doc, key: GLUE.get((doc, key))
    )
    assert problems == []
    return markdown


def test_roles_become_the_text_the_page_shows(refs):
    text = (
        "At {glue:text}`v:.2f` m and {glue:text}`n:.0f` benches, {glue:md}`md`, see "
        "{numref}`fig-x`, {eq}`eq-x`, {ref}`ex-x`, {ref}`the part <sec-x>`, {ref}`sec-x`, "
        "{doc}`b`, {doc}`the next one <b>`, {glue:text}`../book/b::w` and {math}`y^2`."
    )
    assert _clean(text, refs) == (
        "At 3.14 m and 42 benches, 1, 51 and 101, see Fig. 4.2, (4.1), Exercise 4.3, "
        "the part, The part, *5. Chapter B*, the next one, two and $y^2$."
    )


def test_inline_code_and_code_blocks_stay_as_they_are(refs):
    text = "Write `{glue:text}` as in ``{eq}`x` ``:\n\n```python\nglue('v', 1)\n\n\nx = 1\n```"
    assert _clean(text, refs) == text


def test_a_value_at_a_line_start_does_not_start_a_list(refs):
    assert _clean("benches\n{glue:text}`n:.0f`. Then", refs) == "benches\n42\\. Then"


def test_maths_get_the_books_number_as_a_tag(refs):
    text = "Here\n\n```{math}\n:label: eq-x\na = b \\\\\nc = d\n```\n\n$$e = f$$ (eq-x)"
    assert _clean(text, refs) == (
        "Here\n\n$$\\begin{split}a = b \\\\ c = d\\end{split} \\tag{4.1}$$\n\n$$e = f \\tag{4.1}$$"
    )
    assert _clean("```{glue:math} tex\n:label: eq-x\n```", refs) == (
        "$$\\displaystyle x = 1 \\tag{4.1}$$"
    )
    assert (
        _clean("```{math}\na = 1 % one line, so no TeX comment\n+ b\n```", refs) == "$$a = 1 + b$$"
    )


def test_a_number_opening_the_next_paragraph_is_not_a_label(refs):
    """MyST's label follows the closing $$ on its line; "(2)" on a later line is text."""
    text = "$$\na = b \\tag{2}\n$$\n\n(2) has two roots."
    assert _clean(text, refs) == "$$\na = b \\tag{2}\n$$\n\n(2) has two roots."


def test_a_div_keeps_its_content_and_drops_its_class(refs):
    assert _clean(":::{div} paper-caption\n图1 The *dragon*\n:::", refs) == "图1 The *dragon*"


def test_boxes_become_block_quotes_with_their_content(refs):
    text = (
        "````{exercise} Try it\n:label: ex-x\n\nDo {glue:text}`v:.1f`.\n\n```python\nx\n```\n"
        "````\n\n```{solution-start} ex-x\n:class: dropdown\n```\n\nAnswer.\n\n"
        "```{solution-end}\n```\n\n:::{admonition} What to find\n:class: dropdown\n1. "
        "This.\n:::\n\n```{note}\nMind $x$.\n```"
    )
    assert _clean(text, refs) == (
        "> **Exercise 4.3 (Try it)**\n>\n> Do 3.1.\n>\n> ```python\n> x\n> ```\n\n"
        "**Solution to Exercise 4.3 (Try it)**\n\nAnswer.\n\n"
        "> **What to find**\n>\n> 1. This.\n\n> **Note**\n>\n> Mind $x$."
    )


def test_headings_are_numbered_targets_and_comments_dropped(refs):
    text = "# Chapter A\n\n(sec-x)=\n## The part\n% a comment\nText, [see B](b.md)."
    assert _clean(text, refs) == "# 4. Chapter A\n\n## 4.1. The part\nText, see B."


def test_what_cannot_be_converted_is_reported(refs):
    _, _, problems = nbx.clean_markdown(
        "{glue:text}`missing` {numref}`nowhere`\n\n```{unknown}\nx\n```", "book/a", refs
    )
    assert len(problems) == 3


def test_a_notebook_gets_its_how_to_cell_stand_in_captions_and_widget_picture(refs):
    png = base64.b64encode(b"\x89PNG\r\n\x1a\n-state-1").decode()
    state = {
        "box": {"model_name": "VBoxModel", "state": {"children": ["IPY_MODEL_stack"]}},
        "stack": {
            "model_name": "StackModel",
            "state": {"children": ["IPY_MODEL_i0", "IPY_MODEL_i1"], "selected_index": 1},
        },
        "i0": {"model_name": "ImageModel", "state": {"format": "png"}, "buffers": []},
        "i1": {
            "model_name": "ImageModel",
            "state": {"format": "png"},
            "buffers": [{"path": ["value"], "encoding": "base64", "data": png}],
        },
    }
    code = nbformat.v4.new_code_cell("from myst_nb import glue\nfrom dragon_lib import viz")
    figure = nbformat.v4.new_code_cell("fig = viz.plot()")
    figure.metadata = {
        "tags": ["hide-input"],
        "mystnb": {"figure": {"caption": "The {glue:text}`v:.1f` m.", "name": "fig-x"}},
    }
    widget = nbformat.v4.new_code_cell("viz.explorer()")
    widget.outputs = [
        nbformat.v4.new_output(
            "display_data",
            data={nbx.WIDGET_VIEW: {"model_id": "box"}, "text/plain": "VBox(...)"},
        )
    ]
    notebook = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_markdown_cell("# Chapter A"), code, figure, widget],
        metadata={"jupytext": {}, "widgets": {nbx.WIDGET_STATE: {"state": state}}},
    )
    cleaned, problems = nbx.clean_notebook(
        notebook, "book/a", refs, lambda doc, key: GLUE.get((doc, key))
    )
    assert problems == [] and "jupytext" not in cleaned.metadata
    kinds = [c.metadata.get(nbx.ADDED, {}).get("added") for c in cleaned.cells]
    assert kinds == ["how-to-run", "glue-stand-in", None, None, None, "caption", None]
    assert 'pip install "path/to/the/repository[viz]"' in cleaned.cells[0].source
    assert cleaned.cells[5].source == "**Fig. 4.2** The 3.1 m."
    assert cleaned.cells[4].metadata["jupyter"] == {"source_hidden": True}
    assert cleaned.cells[6].outputs[0].data["image/png"] == png


def test_the_stand_in_gives_a_glue_without_myst_nb(monkeypatch):
    monkeypatch.setitem(sys.modules, "myst_nb", None)  # import myst_nb: ImportError
    exec(compile(nbx.GLUE_STANDIN, "stand-in", "exec"), {})
    from myst_nb import glue

    assert glue("x", 1.0, display=False) is None


# --- the chapters, as the last build cleans them -------------------------------------


@pytest.fixture(scope="module")
def refs_of_build():
    if not (BUILD / ".doctrees" / "environment.pickle").exists() or not EXECUTED.is_dir():
        absent(
            f"no built book in {BUILD}: 'bash scripts/run book' builds it "
            "('bash scripts/run test' does so first)"
        )
    return nbx.load_references(BUILD / ".doctrees")


_CLEANED: dict[str, tuple] = {}


@pytest.fixture
def cleaned(refs_of_build):
    """docname -> (the cleaned notebook, the problems met, the executed notebook)."""

    def get(docname: str):
        if docname not in _CLEANED:
            executed = EXECUTED / (docname + ".ipynb")
            if not executed.exists():
                absent(f"{docname}: no executed notebook in {EXECUTED}")
            notebook, problems = nbx.convert(executed, docname, refs_of_build, EXECUTED)
            _CLEANED[docname] = (notebook, problems, nbformat.read(executed, as_version=4))
        return _CLEANED[docname]

    return get


def _markdown(notebook) -> str:
    return "\n".join(c.source for c in notebook.cells if c.cell_type == "markdown")


def _own(notebook) -> list:
    """The cells the chapter has (not those the cleaning adds)."""
    return [c for c in notebook.cells if nbx.ADDED not in c.metadata]


@pytest.mark.parametrize("docname", CHAPTERS)
def test_cleaned_chapter_is_a_valid_notebook(cleaned, docname):
    notebook, problems, _ = cleaned(docname)
    assert problems == []
    nbformat.validate(notebook)
    assert notebook.nbformat == 4
    assert "jupytext" not in notebook.metadata and "source_map" not in notebook.metadata
    assert notebook.metadata["kernelspec"]["name"] == "python3"


@pytest.mark.parametrize("docname", CHAPTERS)
def test_cleaned_chapter_has_no_myst_syntax(cleaned, docname):
    notebook, _, _ = cleaned(docname)
    for cell in notebook.cells:
        if cell.cell_type != "markdown":
            continue
        assert not MYST.findall(cell.source), cell.source
        # Jupyter finds the maths before it reads the markdown: inside a block quote, maths
        # over two lines would carry the quote's ">" marks
        for line in cell.source.split("\n"):
            if line.lstrip().startswith(">"):
                dollars = re.findall(r"(?<!\\)\$", line.replace("$$", ""))
                assert len(dollars) % 2 == 0 and line.count("$$") % 2 == 0, line


@pytest.mark.parametrize("docname", CHAPTERS)
def test_cleaned_chapter_shows_the_pages_numbers(cleaned, docname):
    page = HTML / (docname + ".html")
    if not page.exists():
        absent(f"no built page {page}")
    notebook, _, _ = cleaned(docname)
    markdown = _markdown(notebook)
    text = page.read_text(encoding="utf-8")
    glued = re.findall(r'<span class="pasted-text">(.*?)</span>', text)
    numrefs = re.findall(r'<span class="std std-numref">(.*?)</span>', text)
    equations = re.findall(r'href="[^"]*#equation-[^"]*">(\([\d.]+\))</a>', text)
    if docname in ("book/04_coiling_in", "book/06_min_pitch", "book/10_lesson_2"):
        assert glued, f"{page} shows no glued values: has the page changed?"
    for shown in glued + numrefs + equations:
        shown = html.unescape(re.sub(r"<[^>]+>", "", shown))
        assert shown in markdown, f"{docname}: the page shows {shown!r}, the notebook does not"
    numbers = re.findall(r'<span class="eqno">\(([\d.]+)\)', text)
    for number in numbers:
        assert f"\\tag{{{number}}}" in markdown, f"{docname}: equation ({number}) untagged"


@pytest.mark.parametrize("docname", CHAPTERS)
def test_cleaned_chapter_has_the_chapters_code_and_executed_outputs(cleaned, docname):
    source = ROOT / (docname + ".md")
    notebook, _, executed = cleaned(docname)
    chapter = [c.source for c in jupytext.read(source).cells if c.cell_type == "code"]
    code = [c for c in _own(notebook) if c.cell_type == "code"]
    stale = (EXECUTED / (docname + ".ipynb")).stat().st_mtime < source.stat().st_mtime
    assert [c.source for c in code] == chapter, (
        f"{docname}: the code cells differ from {source}"
        + (" (the build is older than it: rebuild the book)" if stale else "")
    )
    ran = [c for c in executed.cells if c.cell_type == "code"]
    for mine, theirs in zip(code, ran, strict=True):
        outputs = json.loads(json.dumps(mine.outputs))
        for output in outputs:  # a widget's picture of its state is the one addition
            if nbx.WIDGET_VIEW in output.get("data", {}):
                assert base64.b64decode(output["data"].pop("image/png"))[:4] == b"\x89PNG"
        assert outputs == json.loads(json.dumps(theirs.outputs))
        assert mine.get("execution_count") == theirs.get("execution_count")


@pytest.mark.parametrize("docname", CHAPTERS)
def test_widget_pictures_are_states_of_the_saved_widget(cleaned, docname):
    notebook, _, _ = cleaned(docname)
    state = notebook.metadata.get("widgets", {}).get(nbx.WIDGET_STATE, {}).get("state", {})
    images = {
        buffer["data"]
        for model in state.values()
        if model.get("model_name") == "ImageModel"
        for buffer in model.get("buffers", [])
    }
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            if nbx.WIDGET_VIEW in output.get("data", {}):
                assert output["data"]["image/png"] in images


def test_the_chapters_import_only_the_library_and_what_it_installs():
    """Nothing from the repository's other folders (the book's, the tests'): a chapter
    downloaded alone runs with the library (and its ``viz`` extra) installed."""
    allowed = {"dragon_lib", "numpy", "scipy", "sympy", "matplotlib", "ipywidgets", "IPython"}
    allowed |= {"myst_nb"}  # the cleaned notebook's first code cell stands in for it
    for docname in CHAPTERS:
        for cell in jupytext.read(ROOT / (docname + ".md")).cells:
            if cell.cell_type != "code":
                continue
            source = "\n".join(
                "" if line.lstrip().startswith(("%", "!")) else line
                for line in cell.source.split("\n")
            )
            for node in ast.walk(ast.parse(source)):
                if isinstance(node, ast.Import):
                    names = [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom):
                    assert node.level == 0, f"{docname}: a relative import"
                    names = [node.module]
                else:
                    continue
                for name in names:
                    top = name.split(".")[0]
                    assert top in allowed or top in sys.stdlib_module_names, (
                        f"{docname} imports {name}"
                    )


@pytest.mark.parametrize("docname", CHAPTERS)
def test_page_offers_its_notebook_for_download(cleaned, docname):
    """Needs a build with the extension (``bash scripts/run book``)."""
    page = HTML / (docname + ".html")
    if not page.exists():
        absent(f"no built page {page}")
    text = page.read_text(encoding="utf-8")
    menu = re.search(r'<div class="dropdown dropdown-download-buttons">.*?</ul>', text, re.S)
    assert menu, f"{page}: no download menu"
    link = "../" * docname.count("/") + f"{nbx.FOLDER}/{docname}.ipynb"
    assert f'href="{link}"' in menu[0], (
        f"{page}: no {link} in the download menu (rebuild the book: bash scripts/run book)"
    )
    written = nbformat.read(HTML / nbx.FOLDER / (docname + ".ipynb"), as_version=4)
    notebook, _, _ = cleaned(docname)
    assert [c.source for c in written.cells] == [c.source for c in notebook.cells]


@pytest.mark.parametrize("docname", WITHOUT_CODE)
def test_pages_without_code_offer_no_notebook(docname):
    page = HTML / (docname + ".html")
    if not page.exists():
        absent(f"no built page {page}")
    assert "btn-download-notebook-button" not in page.read_text(encoding="utf-8")


BLOCK_MYST_NB = """\
# Makes myst_nb (and the book's build tools) unimportable in this test's kernel.
import sys


class _Hidden:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {"myst_nb", "jupyter_book", "sphinx", "jupytext"}:
            raise ModuleNotFoundError(f"No module named {name!r} (hidden by the test)")
        return None


sys.meta_path.insert(0, _Hidden())
"""


@pytest.mark.slow
def test_a_cleaned_chapter_runs_with_only_the_installed_library(cleaned, tmp_path):
    """Chapter 1 (no widgets: the kernel-poll fix of ``book/_ext`` is not loaded here),
    executed by ``jupyter nbconvert`` in a temporary folder, with myst-nb hidden from the
    kernel and a fresh formula cache: it runs, and prints the numbers the book printed."""
    docname = "book/01_introduction"
    notebook, _, executed = cleaned(docname)
    assert not tmp_path.is_relative_to(ROOT)
    (tmp_path / "hide").mkdir()
    (tmp_path / "hide" / "sitecustomize.py").write_text(BLOCK_MYST_NB)
    probe = nbformat.v4.new_code_cell(
        'import myst_nb\nprint(getattr(myst_nb, "__file__", "stand-in"))'
    )
    probe.metadata[nbx.ADDED] = {"added": "probe"}
    notebook = nbformat.from_dict({**notebook, "cells": [*notebook.cells, probe]})
    nbformat.write(notebook, tmp_path / "chapter.ipynb")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("DRAGON_", "PYTHON"))}
    env |= {"PYTHONPATH": str(tmp_path / "hide"), "DRAGON_CACHE_DIR": str(tmp_path / "cache")}
    jupyter = Path(sys.executable).parent / "jupyter"
    done = subprocess.run(
        [str(jupyter), "nbconvert", "--to", "notebook", "--execute", "chapter.ipynb"]
        + ["--output", "ran.ipynb", "--ExecutePreprocessor.timeout=300"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    ran = nbformat.read(tmp_path / "ran.ipynb", as_version=4)
    assert ran.cells[-1].outputs[0]["text"] == "stand-in\n"  # myst_nb was hidden

    def printed(nb):  # not the listings of the library's own modules and docstrings
        return [
            "".join(o.get("text", "") for o in c.outputs if o.output_type == "stream")
            for c in _own(nb)
            if c.cell_type == "code" and not re.search(r"\bhelp\(|pkgutil", c.source)
        ]

    assert printed(ran) == printed(executed)
    errors = [o for c in ran.cells for o in c.get("outputs", []) if o.output_type == "error"]
    assert errors == []
