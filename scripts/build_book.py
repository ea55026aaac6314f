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
"""

import functools
import os
import sys
import zipfile
from pathlib import Path

import jupyter_book.sphinx
from jupyter_book.cli.main import main

root = Path(__file__).resolve().parents[1]
os.environ.setdefault("DRAGON_WIDGET_CACHE", str(root / "_build" / "widget-cache"))
jobs = int(os.environ.get("DRAGON_BOOK_JOBS") or os.cpu_count() or 1)
FIGURE_REPORT = root / "_build" / "figure-report"


def measure_figures(report: Path) -> None:
    """Make every kernel of the build record how legible each figure it shows is
    (``dragon_lib.viz.legibility``), in ``report``, emptied first: an IPython start-up file
    in a profile folder of the build's own (``IPYTHONDIR``)."""
    import shutil

    shutil.rmtree(report, ignore_errors=True)
    startup = report.parent / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    (startup / "50-dragon-figures.py").write_text(
        "from dragon_lib.viz.legibility import record_book_figures\n\nrecord_book_figures()\n"
    )
    os.environ["IPYTHONDIR"] = str(startup.parents[1])
    os.environ["DRAGON_FIGURE_REPORT"] = str(report)


jupyter_book.sphinx.build_sphinx = functools.partial(jupyter_book.sphinx.build_sphinx, jobs=jobs)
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
    if "--builder" not in args:
        measure_figures(FIGURE_REPORT)
    try:
        main(["build", *args])
        status = 0
    except SystemExit as done:
        status = done.code or 0
    html = root / "_build" / "html"
    if status == 0 and "--builder" not in args and (html / "index.html").exists():
        zipped = write_zip(html, root / "_build" / ZIP_NAME)
        print(
            f"scripts/build_book.py: the book as one zip: {zipped} ({zipped.stat().st_size / 1e6:.0f} MB)"
        )
    sys.exit(status)
