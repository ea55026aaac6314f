"""Let Sphinx read (so execute) the chapters in parallel (``scripts/build_book.py``).

Two extensions that Jupyter Book loads do not say whether they are safe for parallel
reading, so Sphinx warns and reads serially. Both are safe, and this extension says so:

- ``sphinx_multitoc_numbering`` only replaces ``TocTreeCollector.assign_section_numbers``,
  which runs after reading, in the main process;
- ``sphinx_jupyterbook_latex`` adds node types and transforms for the LaTeX builder.

Neither keeps state of its own in the build environment.

It also hands the processes one document at a time, the longest first. Sphinx cuts the
sorted documents into one run of chapters a process ([01-05] and [06-10] on two cores),
so one process could idle for a minute while the other still executes; with one document
a task, each process takes the next chapter when it is free. The lesson pages come last:
they show the chapters' widgets, which the chapters have by then rendered into the widget
cache (``DRAGON_WIDGET_CACHE``, set by ``scripts/build_book.py``).
"""

from pathlib import Path

import sphinx.builders

SAFE = ("sphinx_multitoc_numbering", "sphinx_jupyterbook_latex")


def _execution_order() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The chapters to execute first and last (``execution_order.txt``, beside this file,
    which ``scripts/run`` reads too), as docnames."""
    names = [
        line.strip()
        for line in (Path(__file__).with_name("execution_order.txt")).read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    rest = names.index("...")
    return tuple(f"book/{n}" for n in names[:rest]), tuple(f"book/{n}" for n in names[rest + 1 :])


FIRST, LAST = _execution_order()


def one_at_a_time(docnames, nproc, maxbatch=10):
    """Chunks of one document each, to be executed ``FIRST`` in order, the others, then
    ``LAST``.

    Sphinx starts the first ``nproc`` tasks as they are added and the waiting ones last in,
    first out (``ParallelTasks._join_one`` takes ``dict.popitem()``), so the waiting part
    of the list is handed over reversed.
    """

    def rank(name: str) -> tuple[int, int, str]:
        if name in FIRST:
            return (0, FIRST.index(name), name)
        return (2 if name in LAST else 1, 0, name)

    ordered = sorted(docnames, key=rank)
    return [[name] for name in ordered[:nproc] + ordered[nproc:][::-1]]


def _declare_safe(app, config) -> None:
    for name in SAFE:
        extension = app.extensions.get(name)
        if extension is not None and extension.parallel_read_safe is None:
            extension.parallel_read_safe = True


def setup(app):
    sphinx.builders.make_chunks = one_at_a_time
    app.connect("config-inited", _declare_safe)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
