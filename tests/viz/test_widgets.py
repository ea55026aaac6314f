"""The one explorer helper: each control's value reaches the figure and the text."""

import matplotlib

matplotlib.use("Agg")

import ipywidgets as widgets  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dragon_lib.viz.widgets import explorer, float_slider, play_for, time_slider  # noqa: E402


def _recording():
    calls = {"figure": [], "text": []}

    def figure(**values):
        calls["figure"].append(values)
        fig, ax = plt.subplots()
        ax.set_title(repr(values))
        return fig

    def text(**values):
        calls["text"].append(values)
        return f"a = {values['a']:g}"

    return calls, figure, text


def test_every_control_reaches_the_figure_and_the_text():
    calls, figure, text = _recording()
    a = float_slider("a", 0.5, 0.0, 1.0, 0.25)
    b = widgets.Dropdown(options=["x", "y"], value="x")
    view = explorer(figure, {"a": a, "b": b}, text=text)
    assert list(view.kwargs_widgets) == [a, b]
    assert calls["figure"] == [{"a": 0.5, "b": "x"}] == calls["text"]  # the first view
    a.value = 0.75
    b.value = "y"
    assert calls["figure"][-2:] == [{"a": 0.75, "b": "x"}, {"a": 0.75, "b": "y"}]
    assert calls["text"] == calls["figure"]
    assert plt.get_fignums() == []  # each figure shown once, then closed


def test_float_slider_spans_its_grid_and_redraws_on_release():
    s = float_slider("pitch (m)", 0.45, 0.3, 0.6, 0.005, readout_format=".3f")
    assert (s.min, s.max, s.step, s.value) == (0.3, 0.6, 0.005, 0.45)
    assert s.readout_format == ".3f" and s.continuous_update is False


def test_time_slider_plays_whole_seconds_and_slides_other_times():
    slider, play = time_slider(np.arange(0.0, 301.0, 5.0), "t (s)")
    assert isinstance(slider, widgets.IntSlider) and isinstance(play, widgets.Play)
    assert (slider.min, slider.max, slider.step) == (0, 300, 5)
    assert (play.min, play.max, play.step) == (0, 300, 5)
    slider, play = time_slider(np.array([0.0, 0.4, 0.8, 1.2]), "t (s)")
    assert isinstance(slider, widgets.FloatSlider) and play is None
    assert slider.step == 0.4 and slider.max == 1.2


def test_a_play_button_sits_beside_the_first_control():
    calls, figure, _ = _recording()
    slider = widgets.IntSlider(value=0, min=0, max=10, step=2)
    play = play_for(slider)
    view = explorer(figure, {"a": slider}, play=play)
    row = view.children[0]
    assert isinstance(row, widgets.HBox) and list(row.children) == [play, slider]
    assert (play.min, play.max, play.step) == (0, 10, 2)
