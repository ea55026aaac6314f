"""The built book, for the tests that read it (its pages, figures, PDF, notebooks, search).

``HTML`` is the built HTML book (``DRAGON_BOOK_HTML``, default ``_build/html``). A test
that needs something absent, the built book or Chromium, calls :func:`absent`: it is
skipped with the reason, except under CI, which must check the book: there it fails.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = Path(os.environ.get("DRAGON_BOOK_HTML", ROOT / "_build" / "html"))


def absent(reason: str) -> None:
    """Skip for ``reason``; under CI, fail instead."""
    if os.environ.get("CI"):
        pytest.fail(
            f"{reason} (CI must check the built book: the test command builds it, and .ci/run "
            "installs Chromium, poppler-utils and fonts-noto-cjk)"
        )
    pytest.skip(reason)
