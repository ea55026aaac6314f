"""Pytest, for every test including the chapters under nbmake: the kernel wait fix, the
widget cache, and a second start for a chapter's kernel that died before any cell ran.

See ``book/_ext/kernel_poll.py``: without it a widget cell sometimes waits for its whole
timeout before its (already sent) reply is read. The chapters' widgets reuse the states
the book's build rendered (``_build/widget-cache``; see ``dragon_lib.viz.widgets``).
"""

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "book" / "_ext"))
import kernel_poll  # noqa: E402

kernel_poll.apply()
os.environ.setdefault("DRAGON_WIDGET_CACHE", str(Path(__file__).parent / "_build" / "widget-cache"))


# A chapter's kernel that dies before it answers, before any cell ran, is started once more.
# jupyter_client picks a kernel's five TCP ports by binding port 0 and closing it, then
# starts the kernel, which binds them: in between, the kernel starting beside it (nbmake's
# other worker) can take one ("ZMQError: Address already in use"; seen once in dozens of
# runs here, at the two workers' simultaneous first start; jupyter/jupyter_client#154).
# No cell has run then, so a second start cannot hide a failure of the chapter; a kernel
# that cannot start at all dies again and fails the test.
KERNEL_DIED = "Kernel died before replying to kernel_info"


def _kernel_never_started(error: BaseException) -> bool:
    return isinstance(error, RuntimeError) and KERNEL_DIED in str(error)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    try:
        return (yield)
    except Exception as error:
        if item.__class__.__name__ != "NotebookItem" or not _kernel_never_started(error):
            raise
        print(f"\nconftest: {item.nodeid}: {KERNEL_DIED}; started once more", file=sys.stderr)
        return item.runtest()
