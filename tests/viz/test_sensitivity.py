"""The figure of chapter "How far the answers can be trusted" (dragon_lib.viz.sensitivity):
it draws the effects dragon_lib.sensitivity computes."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dragon_lib.sensitivity import TOLERANCES, sensitivity  # noqa: E402
from dragon_lib.viz import sensitivity as vs  # noqa: E402
from dragon_lib.viz import style  # noqa: E402


@pytest.fixture(scope="module")
def found():
    return sensitivity([2, 4])


@pytest.mark.slow
def test_bars_are_the_effects_within_the_tolerances(found):
    fig = vs.plot_effects(found)
    assert len(fig.axes) == 2
    for ax, a in zip(fig.axes, found, strict=True):
        effects = [e for e in a.effects if e.derivative != 0]
        widths = [p.get_width() for p in ax.patches]
        assert np.allclose(widths, [abs(e.derivative) * TOLERANCES[e.parameter] for e in effects])
        jumps = {p for p, _, _ in a.jumps_within()}
        for patch, e in zip(ax.patches, effects, strict=True):
            red = matplotlib.colors.to_hex(patch.get_facecolor()) == style.WARNING
            assert red == (e.parameter in jumps)
        labels = [t.get_text() for t in ax.get_yticklabels()]
        assert sum(label.endswith("(jumps)") for label in labels) == len(jumps)
        (line,) = ax.get_lines()
        assert line.get_xdata()[0] == 10.0**-a.decimals
    assert fig.axes[0].get_title(loc="left") == "Q2: stop time 412.473838 s"
    plt.close(fig)
