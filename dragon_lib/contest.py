"""The contest: its parameters, its summary tables and its answer workbooks.

* Parameters (the statement's numbers, one named constant each): the default of every
  library function that takes them, so the contest's values are typed once, here.

* Summary tables (the statement's 表1 and 表2): positions and speeds of the head's
  front handle, the front handles of body benches 1, 51, 101, 151 and 201, and the
  tail's rear handle, at chosen moments.
* ``result1.xlsx``: sheet ``位置`` with an x row and a y row per handle and sheet
  ``速度`` with one row per handle, one column per second, in the layout of the
  contest's template (附件1).
* ``result2.xlsx``: one moment, a row per handle with x, y and speed (附件2).

Values are rounded to 6 decimals and ``-0.0`` is never written. Files are written to a
temporary name and renamed, so a failure leaves no partial file behind.

Explained in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .tables import Table, rounded
from .validation import check_integer, check_output_dir

if TYPE_CHECKING:  # pragma: no cover
    from .coiling import Motion
    from .dragon import Dragon

__all__ = [
    "HEAD_SPEED_M_S",
    "HOLE_DIAMETER_M",
    "KEY_HANDLES",
    "MAX_HANDLE_SPEED_M_S",
    "PITCH_M",
    "Q1_TIMES_S",
    "Q4_TIMES_S",
    "RATIO",
    "START_TURN",
    "SUMMARY_TIMES_S",
    "TURN_RADIUS_M",
    "U_TURN_PITCH_M",
    "U_TURN_TIMES_S",
    "key_handle_names",
    "position_table",
    "speed_table",
    "position_labels",
    "speed_labels",
    "write_motion_workbook",
    "write_state_workbook",
    "check_digits",
    "write_atomically",
]

# --- the contest's parameters (the dragon's own are the defaults of dragon.Dragon)
HOLE_DIAMETER_M = 0.055
"""Diameter of a bench's handle holes, m (孔径 5.5 cm); only drawn: a handle is a point."""
PITCH_M = 0.55
"""Pitch of the coil-in spiral in questions 1 and 2, m (螺距 55 cm)."""
HEAD_SPEED_M_S = 1.0
"""Speed of the head's front handle along its path, m/s (questions 1, 2 and 4)."""
START_TURN = 16
"""The head starts on the 16th turn of the spiral, on the positive x axis (第16圈 A 点)."""
TURN_RADIUS_M = 4.5
"""Radius of the U-turn disc, m (调头空间, diameter 9 m; questions 3 to 5)."""
U_TURN_PITCH_M = 1.7
"""Pitch of the coil-in and coil-out spirals in questions 4 and 5, m (螺距 1.7 m)."""
RATIO = 2.0
"""Radius of the S-curve's first arc over its second's (前一段圆弧半径是后一段的 2 倍)."""
MAX_HANDLE_SPEED_M_S = 2.0
"""The largest speed any handle may have in question 5, m/s."""
Q1_TIMES_S = tuple(float(t) for t in range(0, 301))
"""The moments of question 1's answer file (result1.xlsx), s: every second, 0 to 300 s."""
Q4_TIMES_S = tuple(float(t) for t in range(-100, 101))
"""The moments of question 4's answer file (result4.xlsx), s: every second, -100 to 100 s."""
SUMMARY_TIMES_S = (0.0, 60.0, 120.0, 180.0, 240.0, 300.0)
"""The moments of the statement's 表1 and 表2 (question 1), s."""
U_TURN_TIMES_S = (-100.0, -50.0, 0.0, 50.0, 100.0)
"""The moments of the statement's 表4 and 表5 (question 4), s."""

KEY_HANDLES = (0, 1, 51, 101, 151, 201, 223)
"""Handles in the contest's summary tables: head, body 1, 51, 101, 151, 201, tail (rear)."""


def key_handle_names(dragon: Dragon, language: str = "en") -> list[str]:
    """Names of :data:`KEY_HANDLES` in English (``"en"``) or as in the contest (``"zh"``)."""
    return _names(dragon, KEY_HANDLES, language)


def _time_columns(t: np.ndarray) -> tuple[str, ...]:
    return tuple(f"{v:g} s" for v in t)


def position_table(
    motion: Motion, handles: Sequence[int] = KEY_HANDLES, language: str = "en", digits: int = 6
) -> Table:
    """Positions of ``handles`` at every moment of ``motion`` (contest Table 1 layout)."""
    names = _names(motion.dragon, handles, language)
    rows = tuple(f"{n} {axis} (m)" for n in names for axis in "xy")
    values = motion.xy[:, list(handles), :].transpose(1, 2, 0).reshape(len(rows), -1)
    return Table("Positions (m)", _time_columns(motion.t), rows, values, digits)


def speed_table(
    motion: Motion, handles: Sequence[int] = KEY_HANDLES, language: str = "en", digits: int = 6
) -> Table:
    """Speeds of ``handles`` at every moment of ``motion`` (contest Table 2 layout)."""
    names = _names(motion.dragon, handles, language)
    rows = tuple(f"{n} (m/s)" for n in names)
    values = motion.speed[:, list(handles)].T
    return Table("Speeds (m/s)", _time_columns(motion.t), rows, values, digits)


def _names(dragon: Dragon, handles: Sequence[int], language: str) -> list[str]:
    """Names of ``handles`` in English (``"en"``) or as in the contest (``"zh"``)."""
    if language not in ("en", "zh"):
        raise ValueError(f"language = {language!r} is invalid; valid: 'en' or 'zh'")
    names = dragon.handle_names() if language == "en" else dragon.handle_labels()
    return [names[i] for i in handles]


# --- the answer workbooks --------------------------------------------------------------


def position_labels(dragon: Dragon) -> list[str]:
    """Row labels of sheet 位置: ``龙头x (m)``, ``龙头y (m)``, …, ``龙尾（后）y (m)``."""
    return [f"{label}{axis} (m)" for label in dragon.handle_labels() for axis in "xy"]


def speed_labels(dragon: Dragon) -> list[str]:
    """Row labels of sheet 速度, spaced as in the template (one or two spaces)."""
    labels = dragon.handle_labels()
    return [
        f"{label} (m/s)" if label in ("龙头", "龙尾（后）") else f"{label}  (m/s)"
        for label in labels
    ]


def check_digits(digits: int) -> int:
    """Validate the number of decimals written (0 to 15)."""
    return check_integer("digits", digits, low=0, high=15)


def _number_format(digits: int) -> str:
    return "0" if digits == 0 else "0." + "0" * digits


def write_motion_workbook(motion: Motion, path: str | os.PathLike, digits: int = 6) -> Path:
    """Write ``motion`` as a contest answer workbook (layout of ``result1.xlsx``).

    Parameters
    ----------
    motion : Motion
        The handles' positions and speeds; one column per moment, headed ``"{t} s"``.
    path : path-like
        The ``.xlsx`` file to write (its directory must be writable).
    digits : int
        Decimals kept (default 6, as the contest asks).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from openpyxl import Workbook

    digits = check_digits(digits)
    path = Path(path)
    check_output_dir(path.parent)
    header = [None, *(f"{v:g} s" for v in motion.t)]
    fmt = _number_format(digits)

    workbook = Workbook()
    positions = workbook.active
    positions.title = "位置"
    xy = rounded(motion.xy, digits)  # (n_t, n_handles, 2)
    rows = xy.transpose(1, 2, 0).reshape(-1, motion.t.size)
    _fill(positions, header, position_labels(motion.dragon), rows, fmt)
    speeds = workbook.create_sheet("速度")
    _fill(speeds, header, speed_labels(motion.dragon), rounded(motion.speed, digits).T, fmt)
    write_atomically(path, workbook.save)
    return path


def write_state_workbook(
    xy: np.ndarray, speed: np.ndarray, dragon: Dragon, path: str | os.PathLike, digits: int = 6
) -> Path:
    """Write one moment of the dragon in the layout of ``result2.xlsx`` (附件2).

    Sheet ``Sheet1``: header ``None, 横坐标x (m), 纵坐标y (m), 速度 (m/s)``; one row per
    handle, labelled ``龙头``, ``第1节龙身``, ..., ``龙尾``, ``龙尾（后）``.

    Parameters
    ----------
    xy : numpy.ndarray, shape (n_handles, 2)
        Handle positions, m.
    speed : numpy.ndarray, shape (n_handles,)
        Handle speeds, m/s.
    dragon : Dragon
    path : path-like
        The ``.xlsx`` file to write.
    digits : int
        Decimals kept (default 6).
    """
    from openpyxl import Workbook

    digits = check_digits(digits)
    path = Path(path)
    check_output_dir(path.parent)
    workbook = Workbook()
    sheet = workbook.active
    sheet.title = "Sheet1"
    rows = rounded(np.column_stack([xy, speed]), digits)
    header = [None, "横坐标x (m)", "纵坐标y (m)", "速度 (m/s)"]
    _fill(sheet, header, dragon.handle_labels(), rows, _number_format(digits))
    write_atomically(path, workbook.save)
    return path


def _fill(sheet, header, labels, rows: np.ndarray, fmt: str) -> None:
    sheet.append(header)
    for label, row in zip(labels, rows.tolist(), strict=True):
        sheet.append([label, *row])
    for row in sheet.iter_rows(min_row=2, min_col=2):
        for cell in row:
            cell.number_format = fmt


def write_atomically(path: Path, save: Callable[..., Any], **options) -> None:
    """``save(tmp, **options)`` to a temporary file beside ``path``, then rename it into
    place: a failed write leaves no partial file. The temporary file has ``path``'s
    suffix (some writers go by it) and, once renamed, the usual permissions."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it private; use the usual mode
        save(tmp, **options)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
