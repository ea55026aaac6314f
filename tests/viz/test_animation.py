"""The one animation class: frames embedded in the chosen format, the figure closed."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402

from dragon_lib.viz.animation import CoilInAnimation, closed_animation  # noqa: E402


def _counting():
    fig, ax = plt.subplots(figsize=(1, 1), dpi=40)
    (line,) = ax.plot([0, 1], [0, 0])
    drawn = []

    def draw(i):
        drawn.append(i)
        line.set_ydata([0, i])
        return (line,)

    return fig, draw, drawn


@pytest.mark.parametrize(("frame_format", "mime"), [("jpeg", "image/jpeg"), ("png", "image/png")])
def test_closed_animation_embeds_every_frame_in_its_format(frame_format, mime):
    fig, draw, drawn = _counting()
    anim = closed_animation(fig, draw, [0, 2, 1], 100, frame_format)
    assert isinstance(anim, CoilInAnimation) and isinstance(anim, FuncAnimation)
    assert anim.frame_format == frame_format
    assert not plt.fignum_exists(fig.number)  # closed: a notebook shows only the player
    html = anim.to_jshtml()
    assert html.count(f"data:{mime};base64") == 3
    assert drawn[-3:] == [0, 2, 1]
