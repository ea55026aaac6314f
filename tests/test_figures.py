"""Every figure of the built book is legible where it is shown.

The build records, for every figure a chapter displays, every state a widget renders and
every animation, how legible it is as shown (``dragon_lib.viz.legibility``: the smallest
text in CSS pixels in a 1280 px window, and the labels drawn over each other), keyed by
the SHA-256 of its image. Here every image of every built page is found in those records:
a figure shown in the book and never measured fails, and so does one with text under
11 px or overlapping labels.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import re
from pathlib import Path

import pytest
from built import HTML, absent

from dragon_lib.viz import legibility

ROOT = Path(__file__).resolve().parents[1]
REPORT = Path(os.environ.get(legibility.REPORT_ENV, ROOT / "_build" / "figure-report"))
PAGES = sorted((HTML / "book").glob("*.html")) if (HTML / "book").exists() else []


def _images(page: Path) -> list[tuple[str, str]]:
    """(what, SHA-256) of every image the page shows: cell outputs' PNG files, widget
    states (base64 in the page's widget state) and animations (their first frame)."""
    text = page.read_text(encoding="utf-8")
    found = []
    for src in re.findall(r'<img[^>]+src="(\.\./_images/[0-9a-f]{64}\.png)"', text):
        data = (page.parent / src).read_bytes()
        found.append((src.rsplit("/", 1)[1][:12], hashlib.sha256(data).hexdigest()))
    for state in re.findall(
        r'<script type="application/vnd.jupyter.widget-state\+json">(.*?)</script>', text, re.S
    ):
        for model_id, model in json.loads(state)["state"].items():
            if model["model_name"] != "ImageModel":
                continue
            for buffer in model.get("buffers", []):
                data = base64.b64decode(buffer["data"])
                found.append((f"widget {model_id[:8]}", hashlib.sha256(data).hexdigest()))
    for frame in re.findall(r'frames\[0\] = "data:image/\w+;base64,([^"]+)"', text):
        data = base64.b64decode(frame)
        found.append(("animation", hashlib.sha256(data).hexdigest()))
    return found


@pytest.mark.parametrize("page", PAGES, ids=[p.stem for p in PAGES])
def test_every_figure_is_legible_where_it_is_shown(page):
    if not REPORT.exists():
        absent(f"no {REPORT}: 'bash scripts/run book' records the figures")
    records = legibility.records(REPORT)
    problems = []
    for what, digest in _images(page):
        if digest not in records:
            problems.append(f"{what}: never measured")
            continue
        where, measured = records[digest]
        if not measured.ok:
            problems.append(f"{what} ({where}): {measured.describe()}")
    assert not problems, f"{len(problems)} figures:\n" + "\n".join(sorted(set(problems)))


def test_the_book_has_figures_to_check():
    if not PAGES:
        absent(f"no built book in {HTML}")
    counts = {p.stem: len(_images(p)) for p in PAGES}
    assert sum(counts.values()) > 100 and counts["04_coiling_in"] > 5, counts
