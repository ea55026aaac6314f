"""A small table type for the book, the command line and the tests (no pandas needed).

A :class:`Table` holds a title, column headers, row labels and float values; it prints
as aligned text, renders as HTML in a notebook and rounds the way the contest asks
(fixed decimals, never ``-0.000000``).

Used by chapter "Coiling in" (``book/04_coiling_in.md``) and the command line.
"""

from __future__ import annotations

import html
import unicodedata
from dataclasses import dataclass

import numpy as np

__all__ = ["Table", "TextTable", "rounded"]


def rounded(values: np.ndarray | float, digits: int = 6) -> np.ndarray:
    """Round to ``digits`` decimals, turning ``-0.0`` into ``0.0``.

    ``np.round(-3e-14, 6)`` is ``-0.0``, which prints as ``-0.000000``; adding ``0.0``
    maps it to ``+0.0`` (IEEE 754: ``-0.0 + 0.0 == +0.0``) and leaves every other
    value unchanged.
    """
    return np.round(np.asarray(values, dtype=float), digits) + 0.0


def _width(text: str) -> int:
    """Columns ``text`` takes in a terminal (CJK characters take two)."""
    return sum(2 if unicodedata.east_asian_width(c) in "WF" else 1 for c in text)


def _pad(text: str, width: int, right: bool = True) -> str:
    fill = " " * (width - _width(text))
    return fill + text if right else text + fill


@dataclass(frozen=True)
class Table:
    """A titled table of floats with row labels and column headers.

    Attributes
    ----------
    title : str
    columns : tuple of str
    rows : tuple of str
    values : numpy.ndarray, shape (len(rows), len(columns)); NaN shows as an empty cell
    digits : int or tuple of int
        Decimals shown: one number for every column, or one per column (a printed
        column keeps its printed precision beside a computed one).
    """

    title: str
    columns: tuple[str, ...]
    rows: tuple[str, ...]
    values: np.ndarray
    digits: int | tuple[int, ...] = 6

    def cells(self) -> list[list[str]]:
        """The values as formatted strings, rounded to each column's decimals."""
        digits = np.broadcast_to(np.asarray(self.digits, dtype=int), (len(self.columns),))
        values = np.asarray(self.values, dtype=float)
        return [
            [
                "" if np.isnan(v) else f"{rounded(v, int(n)):.{n}f}"
                for v, n in zip(row, digits, strict=True)
            ]
            for row in values
        ]

    def __str__(self) -> str:
        cells = self.cells()
        label_width = max(_width(r) for r in self.rows)
        widths = [
            max(_width(c), *(len(row[j]) for row in cells)) for j, c in enumerate(self.columns)
        ]

        def line(label: str, texts) -> str:
            padded = (_pad(v, w) for v, w in zip(texts, widths, strict=True))
            return _pad(label, label_width, right=False) + "  " + "  ".join(padded)

        lines = [self.title, line("", self.columns)]
        lines += [line(label, row) for label, row in zip(self.rows, cells, strict=True)]
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{html.escape(c)}</th>" for c in self.columns)
        body = "".join(
            f"<tr><th>{html.escape(label)}</th>" + "".join(f"<td>{v}</td>" for v in row) + "</tr>"
            for label, row in zip(self.rows, self.cells(), strict=True)
        )
        return (
            f'<table class="dragon-table"><caption>{html.escape(self.title)}</caption>'
            f"<thead><tr><th></th>{head}</tr></thead><tbody>{body}</tbody></table>"
        )


@dataclass(frozen=True)
class TextTable:
    """A titled table of ready-made strings (numbers already formatted by the caller).

    Attributes
    ----------
    title : str
    columns : tuple of str
    cells : tuple of tuple of str, one per row, one per column
    """

    title: str
    columns: tuple[str, ...]
    cells: tuple[tuple[str, ...], ...]

    def __post_init__(self) -> None:
        if any(len(row) != len(self.columns) for row in self.cells):
            raise ValueError(
                f"cells is invalid; valid range: rows of {len(self.columns)} cells, one per column"
            )

    def __str__(self) -> str:
        widths = [
            max(_width(c), *(_width(row[j]) for row in self.cells)) if self.cells else _width(c)
            for j, c in enumerate(self.columns)
        ]

        def line(texts) -> str:
            return "  ".join(_pad(t, w, right=False) for t, w in zip(texts, widths, strict=True))

        return "\n".join([self.title, line(self.columns), *(line(row) for row in self.cells)])

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{html.escape(c)}</th>" for c in self.columns)
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(v)}</td>" for v in row) + "</tr>"
            for row in self.cells
        )
        return (
            f'<table class="dragon-table"><caption>{html.escape(self.title)}</caption>'
            f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
        )
