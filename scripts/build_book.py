"""``jupyter-book build``, with Sphinx reading (so executing) the chapters in parallel.

Jupyter Book 1's command line always builds with one process; Sphinx can read several
documents at once, and reading a chapter here means executing it, which is most of the
build. Same arguments as ``jupyter-book build``; ``DRAGON_BOOK_JOBS`` sets the number of
processes (default: the number of cores). The widgets' rendered states are kept in
``_build/widget-cache`` (``DRAGON_WIDGET_CACHE``, see ``dragon_lib.viz.widgets``): the
classroom page reuses the chapters' and the test command's second execution of the chapters
reuses the build's.

After an HTML build it writes the whole book as one zip, ``_build/bench-dragon-book.zip``,
with ``index.html`` at its top: unpacked into any folder (or a USB stick) it opens in a
browser with no Python, no kernel and no network.

Two options of its own, for the test command (``scripts/run test``), which executes each
chapter once, as a test, and builds the book from what that execution wrote:

- ``--figure-env`` prepares the folder where kernels record their figures
  (``dragon_lib.viz.legibility``) and prints the ``export`` lines that make the chapters'
  kernels (nbmake's) record there;
- ``--executed DIR`` builds from the executed notebooks in ``DIR`` (``nbmake
  --overwrite``'s), with execution off: a copy of the book's sources in ``_build/src``,
  each chapter replaced by its notebook, the rest linked; the figures are those the
  notebooks hold, measured when they were executed.
"""

import functools
import os
import shlex
import shutil
import sys
import zipfile
from pathlib import Path

root = Path(__file__).resolve().parents[1]
os.environ.setdefault("DRAGON_WIDGET_CACHE", str(root / "_build" / "widget-cache"))
jobs = int(os.environ.get("DRAGON_BOOK_JOBS") or os.cpu_count() or 1)
FIGURE_REPORT = root / "_build" / "figure-report"


def measure_figures(report: Path) -> dict[str, str]:
    """Make every kernel started from here record how legible each figure it shows is
    (``dragon_lib.viz.legibility``), in ``report``, emptied first: an IPython start-up file
    in a profile folder of the build's own (``IPYTHONDIR``). Returns the variables set."""

    shutil.rmtree(report, ignore_errors=True)
    startup = report.parent / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    (startup / "50-dragon-figures.py").write_text(
        "from dragon_lib.viz.legibility import record_book_figures\n\nrecord_book_figures()\n"
    )
    env = {"IPYTHONDIR": str(startup.parents[1]), "DRAGON_FIGURE_REPORT": str(report)}
    os.environ.update(env)
    return env


def executed_sources(notebooks: Path, target: Path) -> Path:
    """The book's sources in ``target``, each chapter (a MyST file with a jupytext header)
    replaced by its executed notebook from ``notebooks``, execution off in the config; the
    other pages copied, the extensions and static files linked. Raises if a chapter has no
    notebook, or the config's execution line is not where it is expected."""
    import re

    shutil.rmtree(target, ignore_errors=True)
    (target / "book").mkdir(parents=True)
    config = (root / "_config.yml").read_text()
    off, found = re.subn(r"(?m)^(\s*execute_notebooks:)\s*force\b", r'\1 "off"', config)
    if found != 1:
        raise SystemExit("scripts/build_book.py: _config.yml has no 'execute_notebooks: force'")
    # the pages' sources would be the executed notebooks, 47 MB: not copied (the page's
    # download menu offers the cleaned notebook, book/_ext/notebooks.py)
    off = off.replace("\n  config:\n", "\n  config:\n    html_copy_source: false\n", 1)
    if "html_copy_source: false" not in off:
        raise SystemExit("scripts/build_book.py: _config.yml has no 'sphinx: config:' block")
    (target / "_config.yml").write_text(off)
    shutil.copy2(root / "_toc.yml", target / "_toc.yml")
    for name in ("_ext", "_static"):
        (target / "book" / name).symlink_to(root / "book" / name)
    for page in sorted((root / "book").glob("*.md")):
        if page.read_text().startswith("---\njupytext:"):
            notebook = notebooks / f"{page.stem}.ipynb"
            if not notebook.exists():
                raise SystemExit(f"scripts/build_book.py: no executed notebook {notebook}")
            shutil.copy2(notebook, target / "book" / notebook.name)
        else:
            shutil.copy2(page, target / "book" / page.name)
    return target


def build(args: list[str]) -> int:
    """``jupyter-book build *args``, Sphinx reading with ``jobs`` processes; its status.
    (Jupyter Book is imported here, not at the top: ``--figure-env`` needs none of its
    2-3 s of imports.)"""
    import jupyter_book.sphinx
    from jupyter_book.cli.main import main

    jupyter_book.sphinx.build_sphinx = functools.partial(
        jupyter_book.sphinx.build_sphinx, jobs=jobs
    )
    try:
        main(["build", *args])
    except SystemExit as done:
        return done.code or 0
    return 0


ZIP_NAME = "bench-dragon-book.zip"


def write_zip(html: Path, target: Path) -> Path:
    """Every file under ``html``, at the same relative path, into the zip ``target``."""
    partial = target.with_suffix(".zip.partial")
    with zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=6) as z:
        for path in sorted(html.rglob("*")):
            if path.is_file():
                z.write(path, path.relative_to(html).as_posix())
    partial.replace(target)
    return target


if __name__ == "__main__":
    args = sys.argv[1:]
    if args == ["--figure-env"]:
        for key, value in measure_figures(FIGURE_REPORT).items():
            print(f"export {key}={shlex.quote(value)}")
        sys.exit(0)
    if "--executed" in args:
        k = args.index("--executed")
        notebooks = Path(args[k + 1]).resolve()
        args = [
            str(executed_sources(notebooks, root / "_build" / "src")),
            *args[:k],
            *args[k + 2 :],
        ]
        args += ["--path-output", str(root)]
        shutil.rmtree(root / "_build" / "html", ignore_errors=True)  # no page of another build
    elif "--builder" not in args:
        measure_figures(FIGURE_REPORT)
    status = build(args)
    html = root / "_build" / "html"
    if status == 0 and "--builder" not in args and (html / "index.html").exists():
        zipped = write_zip(html, root / "_build" / ZIP_NAME)
        print(
            f"scripts/build_book.py: the book as one zip: {zipped} ({zipped.stat().st_size / 1e6:.0f} MB)"
        )
    sys.exit(status)
