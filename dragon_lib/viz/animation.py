"""The one animation class of the book: a ``FuncAnimation`` with a chosen frame format.

Used by every animation of the book (coiling in, the final approach, the critical
passage, the U-turn).
"""

from __future__ import annotations

import base64
import io
import os
import re

import matplotlib as mpl
import matplotlib.pyplot as plt
import PIL.Image
from matplotlib.animation import FuncAnimation

from . import legibility

__all__ = ["CoilInAnimation", "closed_animation"]


class CoilInAnimation(FuncAnimation):
    """A ``FuncAnimation`` whose ``to_jshtml`` embeds frames in a chosen image format.

    Matplotlib embeds PNG frames by default; a frame of 223 anti-aliased benches is
    about 120 kB as PNG and 30 kB as JPEG, so 61 PNG frames would make a ~9 MB page.
    ``frame_format`` (``"jpeg"`` or ``"png"``) applies to :meth:`to_jshtml` and to the
    notebook's rich display; ``save`` is unchanged.
    """

    JPEG_QUALITY = 60
    """Quality of the JPEG frames ``to_jshtml`` embeds: a page's animation at 75 (PIL's
    default) made chapter 4 outgrow its 15 MB; at 60 the frames still read cleanly."""

    def __init__(self, *args, frame_format: str = "jpeg", **kwargs) -> None:
        self.frame_format = frame_format
        self._embedding = False
        super().__init__(*args, **kwargs)

    def save(self, filename, writer=None, *args, savefig_kwargs=None, **kwargs):
        """``FuncAnimation.save``, the figure laid out once: for its first frame.

        Every frame has the same axes; only what they show changes. So the frames after
        the first are drawn in its layout instead of each laying the figure out again
        (a constrained layout costs as much as drawing the frame)."""
        if self._embedding and self.frame_format == "jpeg":  # from to_jshtml
            savefig_kwargs = {
                "pil_kwargs": {"quality": self.JPEG_QUALITY},
                **(savefig_kwargs or {}),
            }
        fig, engine = self._fig, self._fig.get_layout_engine()
        canvas = fig.canvas

        def laid_out(event) -> None:
            canvas.mpl_disconnect(connection)
            fig.set_layout_engine("none")

        connection = canvas.mpl_connect("draw_event", laid_out) if engine is not None else None
        try:
            return super().save(filename, writer, *args, savefig_kwargs=savefig_kwargs, **kwargs)
        finally:
            if connection is not None:
                fig.canvas.mpl_disconnect(connection)
                fig.set_layout_engine(engine)

    def to_jshtml(self, fps=None, embed_frames=True, default_mode=None) -> str:
        self._embedding = True
        try:
            return self._jshtml(fps, embed_frames, default_mode)
        finally:
            self._embedding = False

    def _jshtml(self, fps, embed_frames, default_mode) -> str:
        report = os.environ.get(legibility.REPORT_ENV)  # the book's build measures figures
        if not report:
            with mpl.rc_context({"animation.frame_format": self.frame_format}):
                return super().to_jshtml(fps, embed_frames, default_mode)
        frames = []  # (dpi, legibility) of each frame, measured as it is drawn for saving

        def measured(event) -> None:
            fig = event.canvas.figure
            frames.append((fig.dpi, legibility.legibility(fig, width_px=1, dpi=fig.dpi)))

        connection = self._fig.canvas.mpl_connect("draw_event", measured)
        try:
            with mpl.rc_context({"animation.frame_format": self.frame_format}):
                page = super().to_jshtml(fps, embed_frames, default_mode)
        finally:
            self._fig.canvas.mpl_disconnect(connection)
        first = re.search(r'frames\[0\] = "data:image/\w+;base64,([^"]+)"', page)
        if first and frames:
            image = base64.b64decode(first.group(1))
            with PIL.Image.open(io.BytesIO(image)) as frame:
                width = frame.width  # as saved: the text scales with it
            shown = [
                legibility.as_shown(m, width, width / self._fig.get_figwidth() / dpi)
                for dpi, m in frames
            ]
            legibility.record(report, image, legibility.worst(shown), "animation")
        return page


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
