"""Let Sphinx read (so execute) the chapters in parallel (``scripts/build_book.py``).

Two extensions that Jupyter Book loads do not say whether they are safe for parallel
reading, so Sphinx warns and reads serially. Both are safe, and this extension says so:

- ``sphinx_multitoc_numbering`` only replaces ``TocTreeCollector.assign_section_numbers``,
  which runs after reading, in the main process;
- ``sphinx_jupyterbook_latex`` adds node types and transforms for the LaTeX builder.

Neither keeps state of its own in the build environment.
"""

SAFE = ("sphinx_multitoc_numbering", "sphinx_jupyterbook_latex")


def _declare_safe(app, config) -> None:
    for name in SAFE:
        extension = app.extensions.get(name)
        if extension is not None and extension.parallel_read_safe is None:
            extension.parallel_read_safe = True


def setup(app):
    app.connect("config-inited", _declare_safe)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
