"""Classroom widget for question 2: step through the moments before the first contact.

The slider redraws :func:`dragon_lib.collision_plots.plot_contact`, the function of the
chapter's static figure, and prints the clearance of the pair that touches (the signed
distance of ``dragon_lib.collision.clearance``, m). ``ipywidgets`` and IPython are
imported inside the function, so ``import dragon_lib`` stays light.

Used in chapter "When coiling in must stop" (``book/05_collision.md``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .coiling import coil_in
from .collision import bench_outlines, clearance
from .collision_plots import plot_contact
from .stopping import CollisionStop

if TYPE_CHECKING:  # pragma: no cover
    import ipywidgets

__all__ = ["contact_explorer", "pair_clearance_text"]


def pair_clearance_text(xy: np.ndarray, stop: CollisionStop, t_s: float) -> str:
    """One line: the clearance of ``stop.benches`` for handle positions ``xy`` at ``t_s``.

    Parameters
    ----------
    xy : numpy.ndarray, shape (n_handles, 2)
        Handle positions, m.
    stop : CollisionStop
        Supplies the pair and the dragon.
    t_s : float
        The moment, s (printed, with its offset from ``stop.t``).
    """
    i, j = stop.benches
    corners = bench_outlines(xy, stop.motion.dragon)
    c = float(clearance(corners[i], corners[j]))
    name = stop.motion.dragon.bench_name
    state = "apart" if c > 1e-9 else ("touching" if c > -1e-9 else "OVERLAPPING")
    return (
        f"t = {t_s:.6f} s (t - t* = {t_s - stop.t:+.3f} s): clearance of {name(i)} and "
        f"{name(j)} = {c:+.6f} m ({state})"
    )


def contact_explorer(
    stop: CollisionStop,
    *,
    before_s: float = 20.0,
    after_s: float = 1.0,
    step_s: float = 0.1,
    head_speed: float = 1.0,
    start_turn: float = 16,
) -> ipywidgets.interactive:
    """A slider over ``[stop.t - before_s, stop.t + after_s]`` that redraws the contact view.

    Parameters
    ----------
    stop : CollisionStop
        The first contact (``.collides`` True), e.g. ``collision_stop()``.
    before_s, after_s : float
        How far the slider reaches before and after the contact, s.
    step_s : float
        Slider step, s; ``t - t* = 0`` is one of its values.
    head_speed, start_turn
        As passed to :func:`dragon_lib.stopping.collision_stop` (pitch and dragon are
        taken from ``stop.motion``).

    Returns
    -------
    ipywidgets.interactive
        A FloatSlider "t - t* (s)" (``.kwargs_widgets[0]``, starting at 0), then
        :func:`dragon_lib.collision_plots.plot_contact` at that moment (the window
        following the pair) and :func:`pair_clearance_text`. The moments are
        computed once, at construction; the redraw runs once at construction.

    Notes
    -----
    Used in chapter "When coiling in must stop" (``book/05_collision.md``), after the
    static figure of the same function.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    if not stop.collides:
        raise ValueError("stop.collides is False; valid: a CollisionStop with a contact")
    n_before, n_after = round(before_s / step_s), round(after_s / step_s)
    offsets = step_s * np.arange(-n_before, n_after + 1)
    offsets[n_before] = 0.0
    motion = coil_in(
        stop.t + offsets,
        stop.motion.spiral.pitch_m,
        dragon=stop.motion.dragon,
        head_speed=head_speed,
        start_turn=start_turn,
    )
    slider = widgets.FloatSlider(
        value=0.0,
        min=float(offsets[0]),
        max=float(offsets[-1]),
        step=float(step_s),
        description="t − t* (s)",
        readout_format=".1f",
        continuous_update=False,
        style={"description_width": "initial"},
        layout=widgets.Layout(width="560px"),
    )

    def show(offset: float) -> None:
        k = int(np.argmin(np.abs(offsets - offset)))
        touching = k == n_before
        fig = plot_contact(
            motion,
            k,
            pair=stop.benches,
            contact_point=stop.contact_point if touching else None,
        )
        display(fig)
        plt.close(fig)  # displayed once, by the widget's output area
        print(pair_clearance_text(motion.xy[k], stop, float(motion.t[k])))

    return widgets.interactive(show, offset=slider)
