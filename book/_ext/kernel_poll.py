"""Work around a missed wake-up when Jupyter executes a notebook (the book's build, nbmake).

``jupyter_client``'s asynchronous channels wait for a kernel message with one
``zmq.asyncio`` ``poll(timeout)``. When a cell sends many messages on iopub (a widget
cell: a dozen ``comm_open`` messages, captured output), the wait on the shell channel
sometimes misses the moment its reply arrives and returns only when the whole cell
timeout has passed: the reply is then there and the cell "succeeds", a minute late
(3 runs in 5 here, with pyzmq 26 and 27, ipykernel 6.29 and 7.x). A blocking client sees
the reply at once, so the kernel is not at fault.

The patch polls in slices of at most 0.1 s until the same deadline: a missed wake-up
then costs 0.1 s. Messages, order and timeouts are unchanged. It is loaded by the book's
build (``_config.yml``: ``sphinx.local_extensions``) and by the tests (``conftest.py``).
"""

from __future__ import annotations

import time
from queue import Empty

from jupyter_client.channels import AsyncZMQSocketChannel

SLICE_S = 0.1


async def _get_msg(self, timeout: float | None = None) -> dict:
    """``AsyncZMQSocketChannel.get_msg``, polling in slices of ``SLICE_S`` seconds."""
    deadline = None if timeout is None else time.monotonic() + timeout
    while True:
        wait_s = (
            SLICE_S if deadline is None else max(0.0, min(SLICE_S, deadline - time.monotonic()))
        )
        if await self.socket.poll(int(wait_s * 1000)):
            return await self._recv()
        if deadline is not None and time.monotonic() >= deadline:
            raise Empty


_get_msg._sliced = True


def apply() -> None:
    """Install the sliced wait (idempotent); the replaced method stays on the class as
    ``_original_get_msg`` (tests/test_pinned_internals.py holds its source)."""
    if not getattr(AsyncZMQSocketChannel.get_msg, "_sliced", False):  # not ours yet
        AsyncZMQSocketChannel._original_get_msg = AsyncZMQSocketChannel.get_msg
    AsyncZMQSocketChannel.get_msg = _get_msg


def setup(app):  # Sphinx extension entry point
    apply()
    return {"parallel_read_safe": True, "parallel_write_safe": True}
