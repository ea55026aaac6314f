"""The one animation class of the book: a ``FuncAnimation`` with a chosen frame format.

Used by every animation of the book (coiling in, the final approach, the critical
passage, the U-turn).
"""

from __future__ import annotations

import matplotlib as mpl
import matplotlib.pyplot as plt
from matplotlib.animation import FuncAnimation

__all__ = ["CoilInAnimation", "closed_animation"]


class CoilInAnimation(FuncAnimation):
    """A ``FuncAnimation`` whose ``to_jshtml`` embeds frames in a chosen image format.

    Matplotlib embeds PNG frames by default; a frame of 223 anti-aliased benches is
    about 120 kB as PNG and 30 kB as JPEG, so 61 PNG frames would make a ~9 MB page.
    ``frame_format`` (``"jpeg"`` or ``"png"``) applies to :meth:`to_jshtml` and to the
    notebook's rich display; ``save`` is unchanged.
    """

    def __init__(self, *args, frame_format: str = "jpeg", **kwargs) -> None:
        self.frame_format = frame_format
        super().__init__(*args, **kwargs)

    def to_jshtml(self, fps=None, embed_frames=True, default_mode=None) -> str:
        with mpl.rc_context({"animation.frame_format": self.frame_format}):
            return super().to_jshtml(fps, embed_frames, default_mode)


def closed_animation(fig, draw, frames, interval_ms: int, frame_format: str) -> CoilInAnimation:
    """The animation of ``fig`` redrawn by ``draw(frame)`` over ``frames``, with the figure
    closed (so a notebook shows only the player): the common end of every animation here."""
    anim = CoilInAnimation(
        fig,
        draw,
        frames=frames,
        interval=interval_ms,
        blit=False,
        cache_frame_data=False,
        frame_format=frame_format,
    )
    plt.close(fig)
    return anim
