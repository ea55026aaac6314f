"""Pytest, for every test including the chapters under nbmake: the kernel wait fix.

See ``book/_ext/kernel_poll.py``: without it a widget cell sometimes waits for its whole
timeout before its (already sent) reply is read.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "book" / "_ext"))
import kernel_poll  # noqa: E402

kernel_poll.apply()
