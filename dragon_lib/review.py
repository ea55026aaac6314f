"""The seed paper's printed tables beside the computed ones, in the paper's own layout.

The paper prints, at 0, 120, 240 and 300 s, speeds (its "Table 1", titled "Location
information") and positions (its "Table 2", titled "Speed information") of the head,
body benches 1, 101, 201 and the tail. Here each printed column stands beside the value
``dragon_lib.coil_in`` computes, at the paper's own precision for the printed column and
at six decimals for the computed one. The paper's "tail" is compared with the tail's
rear handle, the handle the contest asks for.

Explained in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

import numpy as np

from . import paper
from .coiling import coil_in
from .tables import Table

__all__ = ["PAPER_HANDLES", "paper_table1", "paper_table2", "paper_table3_rows"]

PAPER_HANDLES = {"head": 0, "body 1": 1, "body 101": 101, "body 201": 201, "tail": 223}
"""Handle index of each row the paper prints (its "tail": the tail's rear handle)."""


def _columns(times) -> tuple[str, ...]:
    return tuple(f"{t:g} s {kind}" for t in times for kind in ("paper", "computed"))


def paper_table1() -> Table:
    """The paper's "Table 1" (speeds, m/s), printed beside computed, in its layout."""
    times = paper.PAPER_TIMES_S
    motion = coil_in(times)
    rows = tuple(paper.PAPER_TABLE1_SPEEDS)
    values = np.empty((len(rows), 2 * len(times)))
    for i, name in enumerate(rows):
        values[i, 0::2] = paper.PAPER_TABLE1_SPEEDS[name]
        values[i, 1::2] = motion.speed[:, PAPER_HANDLES[name]]
    return Table(
        'The paper\'s "Table 1" ("Location information"): speeds (m/s)',
        _columns(times),
        tuple(f"{r} (m/s)" for r in rows),
        values,
        digits=(2, 6) * len(times),
    )


def paper_table2() -> Table:
    """The paper's "Table 2" (positions, m), printed beside computed, in its layout."""
    times = paper.PAPER_TIMES_S
    motion = coil_in(times)
    names = tuple(paper.PAPER_TABLE2_POSITIONS)
    rows = tuple(f"{n} {axis} (m)" for n in names for axis in "xy")
    values = np.empty((len(rows), 2 * len(times)))
    for i, name in enumerate(names):
        printed = np.array(paper.PAPER_TABLE2_POSITIONS[name])  # (time, xy)
        computed = motion.xy[:, PAPER_HANDLES[name]]
        for axis in range(2):
            values[2 * i + axis, 0::2] = printed[:, axis]
            values[2 * i + axis, 1::2] = computed[:, axis]
    return Table(
        'The paper\'s "Table 2" ("Speed information"): positions (m)',
        _columns(times),
        rows,
        values,
        digits=(3, 6) * len(times),
    )


def paper_table3_rows() -> tuple[tuple[str, ...], np.ndarray]:
    """Row names and printed values ``(x m, y m, v m/s)`` of the paper's "Table 3"."""
    names = tuple(paper.PAPER_TABLE3)
    return names, np.array([paper.PAPER_TABLE3[n] for n in names])
