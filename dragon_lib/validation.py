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
from collections.abc import Callable, Sequence
from numbers import Integral, Real

__all__ = [
    "MAX_TURNS",
    "check_choice",
    "check_integer",
    "check_number",
    "check_positive",
    "check_start_turn",
    "check_with",
    "invalid",
]

MAX_TURNS = 1000
"""Farthest turn a handle may be on. Polar angles are floats: beyond about a thousand
turns their rounding (``eps * theta``) moves a handle by more than 1e-9 m."""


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
    parts = []
    if low is not None and high is not None:
        parts.append(
            f"{low:g} {'<' if low_open else '<='} {name} {'<' if high_open else '<='} {high:g}"
        )
    elif low is not None:
        parts.append(f"{name} {'>' if low_open else '>='} {low:g}")
    elif high is not None:
        parts.append(f"{name} {'<' if high_open else '<='} {high:g}")
    valid = f"{parts[0]} (finite)" if parts else f"{name} finite"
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
