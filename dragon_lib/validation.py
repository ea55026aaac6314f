"""Every parameter check of the library, with one message form.

A bad argument raises a :class:`ValueError` that names the parameter, shows its value and
states the valid range, in one form everywhere::

    pitch = -0.5 m is invalid; valid range: pitch > 0 (finite)

The rules are the same wherever a parameter is checked: a number is a real number (a
Python or numpy integer or float, not a bool, not a string), finite, and inside its range;
a count is an integer. Every check returns the value converted (``float`` or ``int``), so a
caller writes ``pitch = check_positive("pitch", pitch, "m")`` once and uses the result.

The model modules, the figures and the command line all call these; none writes its own.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from numbers import Integral, Real
from pathlib import Path

import numpy as np

__all__ = [
    "MAX_PITCH_M",
    "MAX_TURNS",
    "check_array",
    "check_choice",
    "check_choices",
    "check_output_dir",
    "check_output_dir_early",
    "check_output_files",
    "check_pitch",
    "check_integer",
    "check_number",
    "check_positive",
    "check_start_turn",
    "check_with",
    "invalid",
    "unwritable_file",
]

MAX_TURNS = 1000
"""Farthest turn a handle may be on. Polar angles are floats: beyond about a thousand
turns their rounding (``eps * theta``) moves a handle by more than 1e-9 m."""


MAX_PITCH_M = 100.0
"""Largest spiral pitch, m. Far beyond any dance (the contest's are 0.55 and 1.7 m); much
larger pitches put the chain so far out that float rounding of the polar angle moves a
handle by more than 1e-9 m (at 1e6 m the spacings are off by 1e-7 m; at 1e50, by metres)."""


def _shown(value: object, unit: str) -> str:
    """``value`` as printed in a message: numpy scalars as the plain number, then the unit."""
    if hasattr(value, "item") and getattr(value, "shape", None) == ():
        value = value.item()  # np.float64(0.5) -> 0.5
    return f"{value!r} {unit}".rstrip()


def invalid(name: str, value: object, valid: str, unit: str = "") -> ValueError:
    """The library's one error form: ``"<name> = <value> <unit> is invalid; valid range: <valid>"``.

    Returned, not raised, so that the caller's ``raise`` shows where the check failed.
    """
    return ValueError(f"{name} = {_shown(value, unit)} is invalid; valid range: {valid}")


def _real(name: str, value: object, valid: str, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise invalid(name, value, valid, unit)
    number = float(value)
    if not math.isfinite(number):
        raise invalid(name, value, valid, unit)
    return number


def check_number(
    name: str,
    value: object,
    unit: str = "",
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """``value`` as a float if it is a finite real number in the range; else a ValueError.

    Parameters
    ----------
    name, unit : str
        How the parameter and its unit are printed in the message.
    value : object
        What the caller passed.
    low, high : float, optional
        The range's ends (None: unbounded on that side).
    low_open, high_open : bool
        Whether an end is excluded (``low < value`` rather than ``low <= value``).

    Returns
    -------
    float
        The value.

    Raises
    ------
    ValueError
        Naming ``name``, the value and the range, e.g. ``"ratio = 0 is invalid; valid
        range: ratio > 0 (finite)"``.
    """
    below, above = ("<" if low_open else "<="), ("<" if high_open else "<=")
    if low is not None and high is not None:
        valid = f"{low:g} {below} {name} {above} {high:g} (finite)"
    elif low is not None:
        valid = f"{name} {'>' if low_open else '>='} {low:g} (finite)"
    elif high is not None:
        valid = f"{name} {above} {high:g} (finite)"
    else:
        valid = f"{name} finite"
    number = _real(name, value, valid, unit)
    if low is not None and (number < low or (low_open and number == low)):
        raise invalid(name, value, valid, unit)
    if high is not None and (number > high or (high_open and number == high)):
        raise invalid(name, value, valid, unit)
    return number


def check_positive(name: str, value: object, unit: str = "") -> float:
    """``value`` as a float if it is a finite real number > 0; else a ValueError.

    The message: ``"<name> = <value> <unit> is invalid; valid range: <name> > 0 (finite)"``.
    """
    return check_number(name, value, unit, low=0.0, low_open=True)


def check_pitch(value: object, name: str = "pitch") -> float:
    """A spiral pitch, m, as a float if in ``(0, MAX_PITCH_M]``; else a ValueError."""
    return check_number(name, value, "m", low=0.0, high=MAX_PITCH_M, low_open=True)


def check_integer(name: str, value: object, *, low: int, high: int | None = None) -> int:
    """``value`` as an int if it is an integer (not a bool) in ``[low, high]``; else a ValueError."""
    valid = f"integer {name} >= {low}" if high is None else f"integer {low} <= {name} <= {high}"
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise invalid(name, value, valid)
    if value < low or (high is not None and value > high):
        raise invalid(name, value, valid)
    return int(value)


def check_start_turn(start_turn: object) -> float:
    """``start_turn`` as a float if in ``(0, MAX_TURNS]``; else a ValueError saying so."""
    return check_number("start_turn", start_turn, "turns", low=0.0, high=MAX_TURNS, low_open=True)


def check_choice(name: str, value: object, choices: Sequence[object]) -> object:
    """``value`` if it is one of ``choices``; else a ValueError listing them."""
    if value not in choices:
        raise ValueError(f"{name} = {value!r} is invalid; valid: one of {tuple(choices)}")
    return value


def check_with(
    name: str, value: object, valid: str, ok: Callable[[float], bool], unit: str = ""
) -> float:
    """``value`` as a float if finite and ``ok(value)``; else a ValueError stating ``valid``."""
    number = _real(name, value, valid, unit)
    if not ok(number):
        raise invalid(name, value, valid, unit)
    return number


def check_array(
    name: str,
    values: object,
    unit: str,
    valid: str,
    ok: Callable[[np.ndarray], np.ndarray] | None = None,
    *,
    ndim: int | None = None,
) -> np.ndarray:
    """``values`` as a float array if every element is finite and ``ok``; else a ValueError.

    The message names the first bad element: ``"times = nan s is invalid; valid range:
    t <= 442.59 s"``; a wrong number of dimensions (``ndim``, with 0-d arrays taken as 1-d)
    gives ``"times.shape = (1, 2) is invalid; valid range: () or (n,) ..."``.
    """
    array = np.asarray(values, dtype=float)
    if ndim is not None:
        array = np.atleast_1d(array)
        if array.ndim != ndim:
            shape = "() or (n,): a scalar or a 1-d array" if ndim == 1 else f"{ndim} dimensions"
            raise invalid(f"{name}.shape", array.shape, shape)
    bad = ~np.isfinite(array)
    if ok is not None:
        bad |= ~np.asarray(ok(np.where(bad, 0.0, array)), dtype=bool)
    if bad.any():
        raise invalid(name, float(array[bad].flat[0]), valid, unit)
    return array


def check_choices(name: str, values: object, choices: Sequence[object]) -> list:
    """``values`` (one or a sequence) as a list if each is one of ``choices``; else a ValueError."""
    chosen = [values] if isinstance(values, str) else list(values)  # type: ignore[call-overload]
    if not chosen or any(v not in choices for v in chosen):
        raise ValueError(
            f"{name} = {chosen!r} is invalid; valid: one or more of {', '.join(map(str, choices))}"
        )
    return chosen


# --------------------------------------------------------------------- output paths


def check_output_dir(directory: str | os.PathLike) -> Path:
    """Create ``directory`` if needed and make sure files can be written in it."""
    path = Path(directory)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ValueError(
            f"output directory = '{path}' is invalid: {error.strerror}; "
            "valid: a directory that exists or can be created, and is writable"
        ) from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ValueError(
            f"output directory = '{path}' is invalid: not writable; "
            "valid: a directory that exists or can be created, and is writable"
        )
    return path


def check_output_dir_early(directory: str | os.PathLike) -> None:
    """Fail now, creating nothing, if ``check_output_dir(directory)`` would fail later.

    The directory is created only once there is something to write; this finds the
    usual failures (a path under a file, an unwritable parent) before the long steps,
    with ``check_output_dir``'s own message: in each case its ``mkdir`` fails at once.
    """
    path = Path(directory)
    existing = path
    try:
        while not existing.exists() and existing.parent != existing:
            existing = existing.parent
        usable = existing.is_dir() and os.access(existing, os.W_OK | os.X_OK)
    except OSError:  # e.g. a parent that cannot be searched: mkdir fails too
        usable = False
    if existing == path or not usable:
        check_output_dir(path)  # creates nothing: the path exists, or mkdir fails


def check_output_files(directory: str | os.PathLike, names: Sequence[str]) -> None:
    """Fail now, writing nothing, if one of the files ``directory/name`` could not be
    written: a directory in its place, or an existing file that is not writable."""
    for name in names:
        path = Path(directory) / name
        if path.is_dir():
            raise unwritable_file(path, IsADirectoryError(21, "Is a directory"))
        if path.exists() and not os.access(path, os.W_OK):
            raise unwritable_file(path, PermissionError(13, "Permission denied"))


def unwritable_file(path: str | os.PathLike, error: OSError) -> ValueError:
    """The one-line error for an output file that cannot be written (``error`` the cause)."""
    return ValueError(
        f"output file = '{Path(path)}' cannot be written: {error.strerror or error}; "
        "valid: a writable file path (not a directory)"
    )
