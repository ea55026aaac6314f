"""The figure of chapter "How far the answers can be trusted": each parameter's effect on
each answer, within a real dance's tolerances.

Everything drawn is computed by :mod:`dragon_lib.sensitivity`; this module only draws.
Used in chapter "How far the answers can be trusted" (``book/11_sensitivity.md``).
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..sensitivity import PARAMETERS, TOLERANCES, AnswerSensitivity
from . import style

__all__ = ["draw_effects", "plot_effects"]


def draw_effects(ax: Axes, a: AnswerSensitivity, tolerances: dict | None = None) -> Axes:
    """Horizontal bars: ``|derivative| * tolerance`` for each parameter of one answer (log
    scale, in the answer's unit), a dotted line at the answer's last printed decimal, and a
    mark on the parameters with a jump within their tolerance."""
    tol = TOLERANCES if tolerances is None else tolerances
    effects = [e for e in a.effects if e.derivative != 0]
    names = [PARAMETERS[e.parameter][1] for e in effects]
    size = np.array([abs(e.derivative) * tol[e.parameter] for e in effects])
    jumps = {p for p, _, _ in a.jumps_within(tol)}
    colours = [style.WARNING if e.parameter in jumps else style.CLEARANCE for e in effects]
    y = np.arange(len(effects))
    ax.barh(y, size, color=colours, height=0.6)
    ax.set_yticks(
        y,
        [
            n + (" (jumps)" if e.parameter in jumps else "")
            for n, e in zip(names, effects, strict=True)
        ],
        fontsize=style.SMALL_PT,
    )
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.axvline(10.0**-a.decimals, color=style.MARK, ls=":", lw=1.2)
    ax.set_xlim(10.0 ** (-a.decimals - 1), max(10 * size.max(initial=1e-6), 1e-2))
    title = f"Q{a.question}: {a.answer}"
    if a.question != 1:
        title += f" {a.value:.{a.decimals}f} {a.unit}"
    ax.set_title(title, fontsize=style.TEXT_PT, loc="left")
    ax.set_xlabel(f"change within the tolerance ({a.unit})", fontsize=style.SMALL_PT)
    return ax


def plot_effects(found: Sequence[AnswerSensitivity], tolerances: dict | None = None) -> Figure:
    """One panel per answer (:func:`draw_effects`), stacked, for the book's column.

    The dotted line in each panel is the answer's last printed decimal (1e-6): every bar to
    its right moves a printed digit; red bars mark a parameter within whose tolerance the
    answer jumps (another contact comes first).
    """
    heights = [0.24 * sum(e.derivative != 0 for e in a.effects) + 0.75 for a in found]
    fig, axes = plt.subplots(
        len(found),
        1,
        figsize=(style.WIDGET_IN, sum(heights)),
        layout="constrained",
        gridspec_kw={"height_ratios": heights},
    )
    for ax, a in zip(np.atleast_1d(axes), found, strict=True):
        draw_effects(ax, a, tolerances)
    return fig
