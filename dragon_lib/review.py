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

from typing import NamedTuple

import numpy as np

from . import paper
from .coiling import Motion, coil_in
from .stopping import collision_stop
from .tables import Table
from .validation import check_choice

__all__ = [
    "PAPER_HANDLES",
    "PaperPoints",
    "paper_points",
    "paper_readings_table",
    "paper_table1",
    "paper_table2",
    "paper_table3",
    "paper_table3_rows",
]

PAPER_HANDLES = {"head": 0, "body 1": 1, "body 101": 101, "body 201": 201, "tail": 223}
"""Handle index of each row the paper prints (its "tail": the tail's rear handle)."""


class PaperPoints(NamedTuple):
    """The paper's printed positions at one moment beside the reading and the computed ones.

    Attributes
    ----------
    t_s : float
        The moment, s (one of ``paper.PAPER_TIMES_S``).
    names : tuple of str
        The rows of the paper's "Table 2": head, body 101, body 201, tail.
    printed : numpy.ndarray, shape (len(names), 2)
        The positions the paper prints, m.
    reconstructed : numpy.ndarray, shape (len(names), 2)
        Where the reading that fits the printed tables puts them, m
        (:func:`dragon_lib.paper.reconstructed_positions`, the paper's "tail" as body 221).
    computed : numpy.ndarray, shape (len(names), 2)
        Where ``dragon_lib.coil_in`` puts the same handles, m (the paper's "tail": the
        tail's rear handle, see :data:`PAPER_HANDLES`).
    motion : Motion
        The computed dragon at ``t_s`` (one moment).
    start_radius_m : float
        Radius of the circle the head starts on, m (``paper.R0_M``, 8.8 m).
    """

    t_s: float
    names: tuple[str, ...]
    printed: np.ndarray
    reconstructed: np.ndarray
    computed: np.ndarray
    motion: Motion
    start_radius_m: float


def paper_points(t_s: float = 300.0) -> PaperPoints:
    """The paper's printed positions at ``t_s``, the reading's and the computed ones, m.

    Parameters
    ----------
    t_s : float
        One of the moments the paper prints, s: 0, 120, 240 or 300.

    Returns
    -------
    PaperPoints
        ``names``, ``printed``, ``reconstructed`` and ``computed`` positions (m) of the
        rows of the paper's "Table 2", the computed ``motion`` and the start radius.

    Raises
    ------
    ValueError
        If ``t_s`` is not one of ``paper.PAPER_TIMES_S``.

    Notes
    -----
    Drawn in chapter "Coiling in" (``book/04_coiling_in.md``), figure ``fig-q1-paper-300``.
    """
    times = list(paper.PAPER_TIMES_S)
    t_s = check_choice("t_s", t_s, times)
    k = times.index(t_s)
    names = tuple(paper.PAPER_TABLE2_POSITIONS)
    motion = coil_in([t_s])
    printed = np.array([paper.PAPER_TABLE2_POSITIONS[n][k] for n in names])
    reconstructed = np.array(
        [paper.reconstructed_positions(t_s, paper.PAPER_ROW_INDEX[n]) for n in names]
    )
    computed = motion.xy[0, [PAPER_HANDLES[n] for n in names]]
    return PaperPoints(
        float(t_s), names, printed, reconstructed, computed, motion, float(paper.R0_M)
    )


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


def paper_table3() -> Table:
    """The paper's "Table 3" (the state when coiling in must stop), printed beside computed.

    Rows as printed: head, body 1, body 101, body 201, tail (compared with the tail's
    rear handle, as in :func:`paper_table1`). Columns: x (m), y (m) and speed v (m/s),
    each printed value (at the paper's three decimals) beside the value at the moment
    :func:`dragon_lib.stopping.collision_stop` finds for the contest's dragon (at six
    decimals). Explained in chapter "When coiling in must stop"
    (``book/05_collision.md``).
    """
    stop = collision_stop()
    names, printed = paper_table3_rows()
    values = np.empty((len(names), 6))
    for i, name in enumerate(names):
        k = PAPER_HANDLES[name]
        values[i, 0::2] = printed[i]
        values[i, 1::2] = (*stop.xy[k], stop.speed[k])
    return Table(
        f'The paper\'s "Table 3" ("Speed And Location Information") beside the state '
        f"when coiling in must stop, t = {stop.t:.6f} s",
        tuple(
            f"{q} {kind}" for q in ("x (m)", "y (m)", "v (m/s)") for kind in ("paper", "computed")
        ),
        tuple(names),
        values,
        digits=(3, 6) * 3,
    )


def _readings(t_s: float, name: str) -> dict[str, np.ndarray]:
    """Where each reading of the paper's equations puts handle ``name`` at ``t_s``, m."""
    n = paper.PAPER_ROW_INDEX[name]
    out = {}
    for sqrt_time, label in ((True, "s = v*sqrt(t), eq (3)"), (False, "s = v*t")):
        if n == 0:
            theta = paper.paper_head_theta(t_s, sqrt_time=sqrt_time)
            out[f"{label} + eq (4)"] = paper.paper_positions(paper.B_M * theta, theta)
        r, theta = paper.paper_handle_polar(t_s, n, sqrt_time=sqrt_time)
        out[f"{label} + eqs (10)-(13)"] = paper.paper_positions(r, theta)
    out["reconstructed reading"] = paper.reconstructed_positions(t_s, n)
    out["computed (dragon_lib)"] = coil_in([t_s]).xy[0, PAPER_HANDLES[name]]
    return out


def paper_readings_table(t_s: float = 300.0, name: str = "head") -> Table:
    """Handle ``name`` at ``t_s`` as each reading of the paper's equations places it.

    Rows: eq (3) literally (``s = v sqrt(t)``) or as ``s = v t``, each with eq (4) (the
    head only) and with eqs (10)-(13); the reading that fits the printed tables
    (:func:`dragon_lib.paper.reconstructed_positions`); the printed value; the correct
    value. Columns: x, y, radius and distance from the printed point, m. A reading with
    no real solution (eq (4) once ``s > b theta0^2 / 4``) shows empty cells.
    """
    times = list(paper.PAPER_TIMES_S)
    t_s = check_choice("t_s", t_s, times)
    name = check_choice("name", name, tuple(paper.PAPER_TABLE2_POSITIONS))
    printed = np.array(paper.PAPER_TABLE2_POSITIONS[name][times.index(t_s)])
    rows = _readings(t_s, name)
    rows = {
        **dict(list(rows.items())[:-1]),
        "printed in the paper": printed,
        **dict(list(rows.items())[-1:]),
    }
    values = np.array(
        [[*xy, np.hypot(*xy), np.hypot(*(xy - printed))] for xy in map(np.asarray, rows.values())]
    )
    return Table(
        f"The paper's equations, evaluated as written: {name} at {t_s:g} s",
        ("x (m)", "y (m)", "radius (m)", "from printed (m)"),
        tuple(rows),
        values,
        digits=3,
    )
