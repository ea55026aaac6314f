"""The seed paper's printed positions drawn beside the computed dragon.

Used in chapter "Coiling in" (``book/04_coiling_in.md``).
"""

from __future__ import annotations

import numpy as np

from .. import paper
from ..coiling import coil_in
from ..review import PAPER_HANDLES

__all__ = ["plot_paper_positions"]


def plot_paper_positions(t_s: float = 300.0):
    """The paper's printed handles at ``t_s`` beside the computed dragon and the reading.

    The computed dragon is drawn whole; the printed points (head, bodies 101 and 201,
    tail) are marked, with the reconstructed reading's points and the circle of radius
    8.8 m on which the head starts. Returns a matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    from .dragon import plot_dragon

    motion = coil_in([t_s])
    fig, ax = plt.subplots(figsize=(7.0, 7.0), layout="constrained")
    plot_dragon(motion, 0, ax=ax, highlight=(), legend=False)
    times = list(paper.PAPER_TIMES_S)
    k = times.index(t_s)
    names = list(paper.PAPER_TABLE2_POSITIONS)
    printed = np.array([paper.PAPER_TABLE2_POSITIONS[n][k] for n in names])
    fitted = np.array([paper.reconstructed_positions(t_s, paper.PAPER_ROW_INDEX[n]) for n in names])
    computed = motion.xy[0, [PAPER_HANDLES[n] for n in names]]
    circle = np.linspace(0, 2 * np.pi, 400)
    r0 = paper.R0_M
    ax.plot(
        r0 * np.cos(circle),
        r0 * np.sin(circle),
        "--",
        color="tab:purple",
        lw=1.6,
        zorder=6,
        label=f"start circle, r = {r0:.1f} m",
    )
    style = {"zorder": 7}
    box = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85}
    ax.plot(*computed.T, "o", ms=9, mfc="none", mec="tab:blue", mew=2, label="computed", **style)
    ax.plot(*printed.T, "X", ms=10, color="tab:red", label="printed in the paper", **style)
    ax.plot(*fitted.T, "+", ms=12, color="k", mew=1.5, label="reconstructed reading", **style)
    for name, p, q in zip(names, printed, computed, strict=True):
        for point, colour, dy in ((p, "tab:red", 8), (q, "tab:blue", -16)):
            ax.annotate(
                name,
                point,
                xytext=(8, dy),
                textcoords="offset points",
                color=colour,
                bbox=box,
                zorder=8,
            )
    extent = 1.1 * max(np.abs(printed).max(), np.abs(motion.xy).max())
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_title(f"The paper's printed positions at {t_s:g} s beside the computed dragon")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.08), ncols=2, frameon=False)
    return fig
