"""Pytest, for every test including the chapters under nbmake: the kernel wait fix, and
the widget cache.

See ``book/_ext/kernel_poll.py``: without it a widget cell sometimes waits for its whole
timeout before its (already sent) reply is read. The chapters' widgets reuse the states
the book's build rendered (``_build/widget-cache``; see ``dragon_lib.viz.widgets``).
"""

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "book" / "_ext"))
import kernel_poll  # noqa: E402

kernel_poll.apply()
os.environ.setdefault("DRAGON_WIDGET_CACHE", str(Path(__file__).parent / "_build" / "widget-cache"))
