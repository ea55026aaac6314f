"""The private APIs the build patches or leans on are the ones the patches were written for.

``book/_ext`` and ``scripts/build_book.py`` replace or call internals of jupyter_client,
Sphinx, Jupyter Book, myst-nb and sphinx-book-theme (each named below, with the patch
that depends on it). An upgrade may keep a package's public API and change one of these:
the build would still run, and a patch could silently stop doing its job. So the source
of each internal is held here by its digest. When an upgrade changes one, this test fails
and names it: read the new source against the patch, adapt the patch if needed, and put
the new digest here (the failure prints it).
"""

from __future__ import annotations

import hashlib
import inspect
from importlib import import_module

import pytest

# (module, attribute path, digest of its source, the patch that relies on it)
PINNED = [
    (
        "jupyter_client.channels",
        "AsyncZMQSocketChannel.get_msg",
        "book/_ext/kernel_poll.py replaces it (it polls self.socket, reads self._recv)",
    ),
    (
        "jupyter_client.channels",
        "AsyncZMQSocketChannel._recv",
        "book/_ext/kernel_poll.py calls it",
    ),
    (
        "sphinx.builders",
        "make_chunks",
        "book/_ext/parallel_read.py replaces it (same signature: docnames, nproc, maxbatch)",
    ),
    (
        "sphinx.util.parallel",
        "ParallelTasks._join_one",
        "book/_ext/parallel_read.py orders its chunks for it (dict.popitem: last in, first out)",
    ),
    (
        "jupyter_book.sphinx",
        "build_sphinx",
        "scripts/build_book.py passes it jobs= (Jupyter Book's CLI always uses one)",
    ),
    (
        "myst_nb.core.variables",
        "format_plain_text",
        "book/_ext/notebooks.py formats the glued numbers with it",
    ),
    (
        "myst_nb.core.render",
        "strip_latex_delimiters",
        "book/_ext/notebooks.py uses it for glued maths",
    ),
    (
        "sphinx_book_theme.header_buttons",
        "add_header_buttons",
        "book/_ext/notebooks.py adds its .ipynb to the download group this builds",
    ),
]

DIGESTS = {
    "jupyter_client.channels:AsyncZMQSocketChannel.get_msg": "0ff12e085ef43731",
    "jupyter_client.channels:AsyncZMQSocketChannel._recv": "2709bff6f8bc2e8d",
    "sphinx.builders:make_chunks": "cb625d4a9acb206b",
    "sphinx.util.parallel:ParallelTasks._join_one": "36413acbc106278a",
    "jupyter_book.sphinx:build_sphinx": "969e068aa35f679f",
    "myst_nb.core.variables:format_plain_text": "acfb5c2ca8faa49f",
    "myst_nb.core.render:strip_latex_delimiters": "0e99f45a8d5caf00",
    "sphinx_book_theme.header_buttons:add_header_buttons": "03e8266739168813",
}


def _source_digest(module: str, path: str) -> str:
    target = import_module(module)
    for name in path.split("."):
        owner, target = target, getattr(target, name)
    if getattr(target, "__module__", "") == "kernel_poll":  # ours, installed by conftest.py
        target = owner._original_get_msg
    return hashlib.sha256(inspect.getsource(target).encode()).hexdigest()[:16]


@pytest.mark.parametrize("module, path, why", PINNED, ids=[f"{m}:{p}" for m, p, _ in PINNED])
def test_a_patched_internal_is_unchanged(module, path, why):
    key = f"{module}:{path}"
    found = _source_digest(module, path)
    assert found == DIGESTS[key], (
        f"{key} changed with an upgrade (digest {found}); {why}: check that the patch still "
        f"fits the new source, then set DIGESTS[{key!r}] = {found!r}"
    )


def test_every_pinned_internal_has_a_digest_and_nothing_else_does():
    assert set(DIGESTS) == {f"{m}:{p}" for m, p, _ in PINNED}
