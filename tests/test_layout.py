"""The layout is the architecture: the model never reaches up into viz, viz mirrors the
model, each rule and each contest value has one home, and the core install works alone."""

import ast
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import dragon_lib

PACKAGE = Path(dragon_lib.__file__).parent
MODEL = sorted(p for p in PACKAGE.glob("*.py") if p.name not in ("__init__.py", "__main__.py"))
VIZ = sorted(p for p in (PACKAGE / "viz").glob("*.py") if p.name != "__init__.py")
VIZ_ONLY = {"style", "widgets", "animation", "export", "legibility", "labels"}  # no model twin
DRAWING = {"matplotlib", "ipywidgets", "IPython", "PIL"}

BLOCK_DRAWING = f"""
import importlib.abc, sys
class _Blocked(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {sorted(DRAWING)!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}} (core install)", name=name)
        return None
sys.meta_path.insert(0, _Blocked())
"""


def _imports(path: Path) -> list[tuple[str, int]]:
    """Every module ``path`` imports, anywhere in it (functions too), absolute, with line."""
    found = []
    package = ["dragon_lib"] + (["viz"] if path.parent.name == "viz" else [])
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            found.append((module, node.lineno))
            if node.module is None:  # from . import x
                found += [(f"{module}.{alias.name}", node.lineno) for alias in node.names]
    return found


@pytest.mark.parametrize("path", [p for p in MODEL if p.stem != "cli"], ids=lambda p: p.stem)
def test_the_model_never_imports_drawing_or_viz(path):
    """(The command line is the front door, not the model: its parser reads the figure
    names from ``viz.export``, which imports only the model at import time, and only the
    ``figures`` command imports matplotlib; the core install tests below hold it to that.)"""
    bad = [
        f"{path.name}:{line} imports {name}"
        for name, line in _imports(path)
        if name.split(".")[0] in DRAWING or name.startswith("dragon_lib.viz")
    ]
    assert not bad, bad


@pytest.mark.parametrize("path", VIZ, ids=lambda p: p.stem)
def test_viz_draws_and_does_not_compute(path):
    """Root finders, optimisers and integrators belong to the model, tested there."""
    bad = [
        f"{path.name}:{line} imports {name}"
        for name, line in _imports(path)
        if name.split(".")[0] in ("scipy", "mpmath", "sympy")
    ]
    assert not bad, bad


def test_viz_mirrors_the_model_and_tests_mirror_viz():
    tests = Path(__file__).parent
    model_names = {p.stem for p in MODEL}
    for path in VIZ:
        if path.stem not in VIZ_ONLY:
            assert path.stem in model_names, f"viz/{path.name} has no model module of its name"
        assert (tests / "viz" / f"test_{path.stem}.py").is_file() or path.stem == "style", (
            f"viz/{path.name} has no tests/viz/test_{path.stem}.py"
        )


def test_every_parameter_check_lives_in_validation():
    """One rule, one message form: no module writes its own "finite and positive" check."""
    own = []
    for path in [*MODEL, *VIZ]:
        if path.name == "validation.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and node.name in (
                "check_positive",
                "_check_positive",
                "_finite",
                "check_start_turn",
                "_check_count",
            ):
                own.append(f"{path.name}:{node.lineno} defines {node.name}")
    assert not own, own


CONTEST_PARAMETERS = {
    "pitch",
    "pitch_m",
    "u_turn_pitch",
    "head_speed",
    "start_turn",
    "turn_radius",
    "turn_radius_m",
    "space_radius_m",
    "u_turn_radius_m",
    "ratio",
    "limit",
    "speed_limit",
    "limit_m_s",
}


def test_the_contests_parameters_are_typed_once():
    """A default of a contest parameter is one of dragon_lib.contest's constants (or a
    deliberate other value), never the contest's number typed again."""
    contest_values = {0.55, 1.7, 4.5, 16, 2.0, 1.0}
    typed = []
    for path in [*MODEL, *VIZ]:
        if path.name in ("contest.py", "paper.py"):  # paper: the seed paper's own values
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            args = node.args
            pairs = list(
                zip(args.args[len(args.args) - len(args.defaults) :], args.defaults, strict=True)
            )
            pairs += [
                (a, d)
                for a, d in zip(args.kwonlyargs, args.kw_defaults, strict=True)
                if d is not None
            ]
            for arg, default in pairs:
                if (
                    arg.arg in CONTEST_PARAMETERS
                    and isinstance(default, ast.Constant)
                    and default.value in contest_values
                ):
                    typed.append(
                        f"{path.name}:{node.lineno} {node.name}({arg.arg}={default.value})"
                    )
    assert not typed, typed


def _core_only(*argv: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``python -m dragon_lib ARGV`` with matplotlib, ipywidgets, IPython and PIL made
    unimportable, as in an install of the core dependencies only."""
    code = BLOCK_DRAWING + "import runpy\nsys.argv = ['dragon_lib', *sys.argv[1:]]\n"
    code += "runpy.run_module('dragon_lib', run_name='__main__', alter_sys=True)\n"
    return subprocess.run(
        [sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=300, cwd=cwd
    )


def test_every_model_module_imports_without_drawing_packages():
    modules = ", ".join(f"dragon_lib.{p.stem}" for p in MODEL if p.stem != "cli")
    code = BLOCK_DRAWING + f"import dragon_lib, {modules}\n"
    code += (
        "assert not any(m.split('.')[0] in " + repr(sorted(DRAWING)) + " for m in sys.modules)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.slow
def test_the_core_install_answers_and_exports(tmp_path):
    from dragon_lib.answers import answers

    proc = _core_only("answers", "--json")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout) == json.loads(json.dumps(answers()))
    proc = _core_only("export", str(tmp_path / "out"), "--duration", "3")
    assert proc.returncode == 0, proc.stderr
    written = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert written == ["result1.xlsx", "result2.xlsx", "result4.xlsx"]


@pytest.mark.slow
def test_the_core_install_says_what_figures_need(tmp_path):
    proc = _core_only("figures", str(tmp_path / "slides"))
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and "figures needs matplotlib" in lines[0], proc.stderr
    assert "pip install 'dragon_lib[viz]'" in lines[0]
    assert not (tmp_path / "slides").exists()


COLOUR_LITERAL = re.compile(
    r"""["']\#[0-9a-fA-F]{3,8}["']|["']tab:\w+["']|\bcm\.[a-z]\w*\(|colormaps\[["']"""
    r"""|\b(?:color|colour|mfc|mec|fc|ec|facecolor|edgecolor|cmap)\s*=\s*["'](?!none["'])[^"']+["']"""
    r"""|["'](?:color|fc|ec|mfc|mec|facecolor|edgecolor)["']\s*:\s*["'](?!none["'])[^"']+["']"""
)


@pytest.mark.parametrize("path", [p for p in VIZ if p.stem != "style"], ids=lambda p: p.stem)
def test_every_colour_comes_from_the_palette(path):
    """The same thing has the same colour in every chapter: colours are viz.style's roles."""
    found = [
        f"{path.name}:{n}: {line.strip()}"
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if COLOUR_LITERAL.search(line)
    ]
    assert not found, found


def test_the_chapters_code_fits_the_column():
    """Every code cell formatted by ruff at 76 characters, no line wider than the 77 a
    cell shows at 1280 px (``scripts/format_chapters.py`` formats them)."""
    run = subprocess.run(
        [sys.executable, str(PACKAGE.parent / "scripts" / "format_chapters.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]


def test_the_introduction_names_every_chapter_and_no_chapter_says_later_unlinked():
    """Chapter 1's table links every page of the table of contents; a reference to
    another chapter is a link, never "a later chapter"."""
    root = PACKAGE.parent
    pages = re.findall(r"file: book/(\w+)", (root / "_toc.yml").read_text())
    intro = (root / "book" / "01_introduction.md").read_text()
    missing = [p for p in pages if p != "01_introduction" and f"{{doc}}`{p}`" not in intro]
    assert pages and not missing, f"chapter 1 does not link {missing}"
    vague = [
        f"{md.name}: {m.group(0)!r}"
        for md in sorted((root / "book").glob("*.md"))
        for m in re.finditer(
            r"\b(a|the) (later|next|previous|earlier) chapter\b(?! <)",  # not a {doc} link's text
            md.read_text(),
        )
    ]
    assert not vague, vague


def test_chapters_link_each_other_by_document_not_by_file():
    """A link to another chapter is a {doc} role, never a link to its .md file: the test
    command builds the book from the executed notebooks (.ipynb), where a file link breaks."""
    root = PACKAGE.parent
    file_links = [
        f"{md.name}: {m.group(0)}"
        for md in sorted((root / "book").glob("*.md"))
        for m in re.finditer(r"\]\((?!https?:)[^)\s]*\.(?:md|ipynb)(?:#[^)]*)?\)", md.read_text())
    ]
    assert not file_links, file_links


def test_the_formatter_splits_long_strings_but_never_a_docstring():
    """``format_chapters.split_strings`` cuts a long string argument into adjacent
    literals; a long docstring line is left whole (cut, it became two literals joined by
    a quote character: the docstring's text broken)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "format_chapters", PACKAGE.parent / "scripts" / "format_chapters.py"
    )
    fmt = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fmt)
    words = " ".join(["word"] * 30)
    argument = f'    "{words}",\n'
    split = fmt.split_strings(argument)
    assert split.count("\n") > 1 and all(len(line) <= 76 for line in split.splitlines())
    assert "".join(eval(f"[{split}]")) == words  # the same string, in pieces
    docstring = f'    """{words}"""\n'
    assert fmt.split_strings(docstring) == docstring
    broken = re.compile(r'"""[^"\n]* "\n\s*"[^"\n]*"""')  # what the old cut left
    found = [
        md.name
        for md in sorted((PACKAGE.parent / "book").glob("*.md"))
        if broken.search(md.read_text())
    ]
    assert not found, f"docstrings cut into adjacent literals in {found}"


@pytest.mark.slow
def test_every_chapter_becomes_a_notebook_for_nbmake(tmp_path):
    """``scripts/chapters.py`` (the test command's first step) writes one notebook per
    chapter, in one process, with the chapter's cells as jupytext reads them; the cover,
    which has no code and no jupytext header, is left out."""
    import importlib.util

    import jupytext

    spec = importlib.util.spec_from_file_location(
        "chapters", PACKAGE.parent / "scripts" / "chapters.py"
    )
    chapters = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(chapters)
    book = PACKAGE.parent / "book"
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "stale.ipynb").write_text("{}")
    written = chapters.write_notebooks(tmp_path / "out")
    names = sorted(p.stem for p in written)
    expected = sorted(md.stem for md in book.glob("*.md") if md.stem != "index")
    assert names == expected and len(names) >= 17
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [f"{n}.ipynb" for n in names]
    for path in written:
        cells = jupytext.read(path)["cells"]
        source = jupytext.read(book / f"{path.stem}.md")["cells"]
        assert [(c["cell_type"], c["source"]) for c in cells] == [
            (c["cell_type"], c["source"]) for c in source
        ]
    assert "code" in {c["cell_type"] for c in jupytext.read(written[0])["cells"]}


def _run_copy(folder: Path, *args: str, cwd: Path | None = None):
    """``bash scripts/run ARGS`` from a copy of the script in ``folder``, with no `.venv`
    and an interpreter that does not exist: anything past the script's early checks would
    fail at set-up."""
    root = Path(__file__).parents[1]
    (folder / "scripts").mkdir(exist_ok=True)
    (folder / "scripts" / "run").write_text((root / "scripts" / "run").read_text())
    return subprocess.run(
        ["bash", str(folder / "scripts" / "run"), *args],
        capture_output=True,
        text=True,
        env={"PATH": "/usr/bin:/bin", "PYTHON": str(folder / "no-python")},
        timeout=30,
        cwd=cwd,
    )


@pytest.mark.parametrize("args", [[], ["bogus"]])
def test_the_run_script_says_its_usage_before_any_set_up(args, tmp_path):
    """`bash scripts/run` with no command or a wrong one prints its usage and exits 2 at
    once: it does not first create `.venv` (a minute and more). Run from a copy with no
    `.venv` and an interpreter that does not exist, set-up would fail instead."""
    root = Path(__file__).parents[1]
    for name in ("requirements.lock", "pyproject.toml"):
        (tmp_path / name).write_text((root / name).read_text())
    done = _run_copy(tmp_path, *args)
    assert done.returncode == 2, done.stderr
    assert done.stderr == (
        "usage: bash scripts/run {book|test|slow} [extra arguments for jupyter-book or pytest]\n"
    )
    assert done.stdout == ""
    assert not (tmp_path / ".venv").exists()


def test_ci_runs_the_test_command_then_the_slow_tests():
    """CI runs the README's test command, then the tests it leaves out: none is left out
    of both (`scripts/run slow` selects `-m slow`, the test command `-m "not slow"`)."""
    root = Path(__file__).parents[1]
    commands = [
        line.strip()
        for line in (root / ".ci" / "run").read_text().splitlines()
        if line.strip().startswith("bash scripts/run")
    ]
    assert commands == ["bash scripts/run test", "bash scripts/run slow"]
    run = (root / "scripts" / "run").read_text()
    assert run.count('-m "not slow"') == 2 and run.count("-m slow") == 2
    assert "bash scripts/run test" in (root / "README.md").read_text()


def test_the_slow_tests_need_the_book_the_test_command_built(tmp_path):
    """`bash scripts/run slow` where the test command has not built the book says so in
    one line and exits 2, before any set-up (it checks that book, it does not build one)."""
    done = _run_copy(tmp_path, "slow")
    assert done.returncode == 2, done.stderr
    assert done.stderr == (
        "scripts/run: slow: no book built by the test command here: "
        "run 'bash scripts/run test' first\n"
    )
    assert not (tmp_path / ".venv").exists()
    # a book built, then a chapter changed: that book is not the chapters' any more
    (tmp_path / "_build" / "html").mkdir(parents=True)
    (tmp_path / ".nbmake" / "book").mkdir(parents=True)
    (tmp_path / "book").mkdir()
    built = tmp_path / "_build" / "html" / "index.html"
    built.write_text("")
    for name in ("04_coiling_in.md", "05_collision.md"):  # (more than one: find stops at one)
        (tmp_path / "book" / name).write_text("")
    os.utime(built, (1e9, 1e9))
    done = _run_copy(tmp_path, "slow", cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr in (
        "scripts/run: slow: book/04_coiling_in.md changed after the test command built the "
        "book: run 'bash scripts/run test' again\n",
        "scripts/run: slow: book/05_collision.md changed after the test command built the "
        "book: run 'bash scripts/run test' again\n",
    )
    assert not (tmp_path / ".venv").exists()
