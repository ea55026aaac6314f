"""The book's MyST chapters as notebooks, for nbmake: ``python scripts/chapters.py DIR``.

Every ``book/*.md`` with a ``jupytext:`` header (the cover has none: no code) is written to
``DIR/<name>.ipynb``, ``DIR`` emptied first. One process for all of them: the ``jupytext``
command converts one file a process, 2 s each here, mostly its imports (38 s for the book).
``DIR`` must not have ``_build`` in its path (nbmake skips such folders).
"""

import shutil
import sys
from pathlib import Path

import jupytext

ROOT = Path(__file__).resolve().parents[1]


def chapters(book: Path = ROOT / "book") -> list[Path]:
    """The chapters: the book's ``.md`` files whose front matter has a jupytext header."""
    found = []
    for md in sorted(book.glob("*.md")):
        text = md.read_text(encoding="utf-8")
        front = text.split("\n---", 1)[0] if text.startswith("---\n") else ""
        if any(line.startswith("jupytext:") for line in front.splitlines()):
            found.append(md)
    return found


def write_notebooks(target: Path, book: Path = ROOT / "book") -> list[Path]:
    """Each chapter as ``target/<name>.ipynb`` (``target`` emptied first); their paths."""
    shutil.rmtree(target, ignore_errors=True)
    target.mkdir(parents=True)
    written = []
    for md in chapters(book):
        path = target / f"{md.stem}.ipynb"
        jupytext.write(jupytext.read(md), path, fmt="ipynb")
        written.append(path)
    return written


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python scripts/chapters.py DIR")
    write_notebooks(Path(sys.argv[1]))
