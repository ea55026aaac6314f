"""dragon_lib.viz.legibility: text sizes as shown, and overlapping labels."""

import hashlib
import io
import json

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from dragon_lib.viz import legibility as L


def _png(fig, dpi=100):
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=dpi, bbox_inches="tight")
    return out.getvalue()


def test_text_shrinks_with_a_figure_wider_than_the_column():
    fig, ax = plt.subplots(figsize=(13, 3))
    ax.set_axis_off()
    ax.text(0.0, 0.5, "left", fontsize=9)
    ax.text(1.0, 0.5, "right", fontsize=12)
    png = _png(fig)
    width = L.png_width(png)
    measured = L.legibility(fig, png)
    assert width > L.COLUMN_PX and measured.width_px == width
    assert measured.shown_px == L.COLUMN_PX
    assert measured.smallest == "left"
    assert measured.smallest_px == pytest.approx(9 * 100 / 72 * L.COLUMN_PX / width, rel=1e-12)
    assert not measured.ok  # 9 pt at 13 in: about 6 px
    plt.close(fig)


def test_a_figure_inside_the_column_is_shown_at_its_own_size():
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.set_title("title", fontsize=8)
    measured = L.legibility(fig)
    assert measured.shown_px == measured.width_px < L.COLUMN_PX
    assert measured.smallest_px == pytest.approx(8 * 100 / 72) and measured.ok  # 11.1 px
    retina = L.legibility(fig, _png(fig, dpi=200), dpi=200, shown_scale=0.5)
    assert retina.smallest_px == pytest.approx(8 * 100 / 72, rel=1e-12)
    plt.close(fig)


def test_labels_drawn_over_each_other_are_found_and_apart_ones_are_not():
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.text(0.5, 0.5, "one label", fontsize=10)
    ax.text(0.52, 0.51, "another", fontsize=10)
    ax.text(0.05, 0.9, "far away", fontsize=10)
    assert L.legibility(fig).overlaps == (("one label", "another"),)
    plt.close(fig)


def test_an_annotation_counts_its_letters_not_its_arrow():
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.annotate("label", (0.9, 0.9), (0.1, 0.1), arrowprops={"arrowstyle": "-"})
    ax.text(0.5, 0.5, "on the arrow")
    assert L.legibility(fig).overlaps == ()
    plt.close(fig)


def test_tick_labels_outside_the_view_are_not_drawn_so_not_counted():
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot([0, 10], [0, 10])
    ax.set_xticks([-20, 0, 5, 10, 30])
    ax.set_xlim(0, 10)  # after: set_xticks widens the view to its ticks
    fig.canvas.draw()
    labels = {t.get_text() for t in ax.get_xticklabels()}
    assert {"−20", "30"} <= labels  # kept by matplotlib
    measured = L.legibility(fig)
    assert measured.ok, measured.describe()
    # and a drawn tick label is counted: one far smaller than the rest
    ax.tick_params(axis="x", labelsize=4)
    assert L.legibility(fig).smallest in {"0", "5", "10"}
    plt.close(fig)


def test_a_closed_figure_is_measured_with_a_renderer_of_its_own():
    fig, ax = plt.subplots(figsize=(4, 4), dpi=72)
    ax.set_title("frame", fontsize=9)
    plt.close(fig)
    measured = L.legibility(fig, width_px=1)
    assert measured.smallest_px == pytest.approx(9.0)
    frame = L.as_shown(measured, 288, dpi_ratio=96 / 72)
    assert frame.smallest_px == pytest.approx(12.0) and frame.shown_px == 288
    wide = L.as_shown(measured, 2 * L.COLUMN_PX)
    assert wide.smallest_px == pytest.approx(4.5)


def test_worst_takes_the_smallest_text_and_every_overlap():
    a = L.Legibility(600, 600, 12.0, "a", ())
    b = L.Legibility(600, 600, 10.0, "b", (("x", "y"),))
    c = L.Legibility(600, 600, 14.0, "c", (("x", "y"), ("u", "v")))
    w = L.worst([a, b, c])
    assert w.smallest == "b" and w.overlaps == (("x", "y"), ("u", "v")) and not w.ok


def test_a_record_is_keyed_by_the_images_digest(tmp_path):
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.set_title("recorded")
    png = _png(fig)
    measured = L.legibility(fig, png)
    L.record(tmp_path, png, measured, "cell")
    L.record(tmp_path, png, L.Legibility(1, 1, 1.0, "later", ()), "again")  # the first kept
    assert L.records(tmp_path) == {hashlib.sha256(png).hexdigest(): ("cell", measured)}
    (path,) = tmp_path.glob("*.jsonl")
    entry = json.loads(path.read_text().splitlines()[0])
    assert entry["sha256"] == hashlib.sha256(png).hexdigest() and entry["where"] == "cell"
    assert entry["smallest"] == "0.0" or entry["smallest_px"] > 0
    plt.close(fig)


def test_png_width_refuses_what_is_not_a_png():
    with pytest.raises(ValueError, match="png"):
        L.png_width(b"GIF89a" + bytes(30))
    assert L.png_width(_png(plt.figure(figsize=(2, 1)))) > 0
    plt.close("all")


def test_recording_is_off_outside_a_kernel_or_without_a_folder(monkeypatch):
    monkeypatch.delenv(L.REPORT_ENV, raising=False)
    assert L.record_book_figures() is False
    monkeypatch.setenv(L.REPORT_ENV, "/tmp/unused")
    assert L.record_book_figures() is False  # no IPython shell here


def test_a_kernel_records_every_figure_it_shows(tmp_path, monkeypatch):
    """In an IPython shell with the inline backend's PNG formatter, each figure displayed
    is recorded under the digest of the PNG the formatter returns."""
    from IPython.core.interactiveshell import InteractiveShell
    from IPython.core.pylabtools import select_figure_formats

    monkeypatch.setenv(L.REPORT_ENV, str(tmp_path))
    shell = InteractiveShell.instance()
    try:
        select_figure_formats(shell, {"png"})
        assert L.record_book_figures()
        shell.events.trigger("pre_run_cell", None)
        fig, ax = plt.subplots(figsize=(13, 3))
        ax.set_title("too wide", fontsize=9)
        data = shell.display_formatter.formatters["image/png"](fig)
        png = data[0] if isinstance(data, tuple) else data
        png = png if isinstance(png, bytes) else __import__("base64").b64decode(png)
        entries = [
            json.loads(line)
            for p in tmp_path.glob("*.jsonl")
            for line in p.read_text().splitlines()
        ]
        assert [e["sha256"] for e in entries] == [hashlib.sha256(png).hexdigest()]
        assert entries[0]["smallest_px"] < L.MIN_TEXT_PX
        plt.close(fig)
    finally:
        InteractiveShell.clear_instance()


def test_the_figures_of_the_palette_sizes_fit_the_column():
    """A figure of the column's width at 100 dpi, with the smallest type of the style,
    is shown at its own size with text of at least 11 px."""
    from dragon_lib.viz import style

    fig, ax = plt.subplots(figsize=(style.COLUMN_IN, 3), layout="constrained")
    ax.plot(np.arange(10))
    ax.set_xlabel("x", fontsize=style.SMALL_PT)
    ax.tick_params(labelsize=style.SMALL_PT)
    measured = L.legibility(fig)
    assert measured.width_px <= L.COLUMN_PX and measured.ok, measured.describe()
    plt.close(fig)
