"""Keep freed memory for the next call (glibc's malloc only): no page faults per call.

A call of the library allocates and frees many arrays of a few hundred kB (a block of
moments times the chain's 224 handles). By default glibc's malloc gives the top of its
heap back to the system as soon as a few hundred kB are free there, and serves large
arrays by fresh ``mmap``s, so every call touches new pages again. On this project's
machine a page fault costs about 3 microseconds: the Q1 table (301 moments) took about
3400 of them a call, some 10 of its 25 ms; Q3 took about 26000.

:func:`keep_freed_memory`, called once when ``dragon_lib`` is imported, asks the
allocator to keep 64 MiB free at the top of its heap (``M_TOP_PAD``) and to serve arrays
of up to 32 MiB from the heap (``M_MMAP_THRESHOLD``): then a warm call faults no page.
The price is that the process keeps up to about that much memory it has freed (about
30 MB more resident after the five questions). It changes nothing but the allocator's
bookkeeping: no result depends on it. Set the environment variable ``DRAGON_MALLOC`` to
``system`` before the import to leave the allocator as it is.
"""

from __future__ import annotations

import ctypes
import os
import platform

_M_TOP_PAD = -2  # glibc's <malloc.h>
_M_MMAP_THRESHOLD = -3
TOP_PAD_BYTES = 64 << 20
MMAP_THRESHOLD_BYTES = 32 << 20  # glibc's largest (HEAP_MAX / 2 on 64-bit systems)


def keep_freed_memory() -> bool:
    """Tune glibc's malloc as the module says; True if it did (glibc, and not opted out
    by ``DRAGON_MALLOC=system``), False otherwise (any other C library: nothing done)."""
    if os.environ.get("DRAGON_MALLOC", "") == "system" or platform.libc_ver()[0] != "glibc":
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # pragma: no cover - glibc always has it
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return bool(
        mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES) and mallopt(_M_TOP_PAD, TOP_PAD_BYTES)
    )
