"""``jupyter-book build``, with Sphinx reading (so executing) the chapters in parallel.

Jupyter Book 1's command line always builds with one process; Sphinx can read several
documents at once, and reading a chapter here means executing it, which is most of the
build. Same arguments as ``jupyter-book build``; ``DRAGON_BOOK_JOBS`` sets the number of
processes (default: the number of cores).
"""

import functools
import os
import sys

import jupyter_book.sphinx
from jupyter_book.cli.main import main

jobs = int(os.environ.get("DRAGON_BOOK_JOBS") or os.cpu_count() or 1)
jupyter_book.sphinx.build_sphinx = functools.partial(jupyter_book.sphinx.build_sphinx, jobs=jobs)
sys.exit(main(["build", *sys.argv[1:]]))
