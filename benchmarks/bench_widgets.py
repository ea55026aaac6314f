"""Benchmark: the widgets' pre-rendered states, and a slider step in the built page.

1. Rendering. The dragon every 5 s (61 states) drawn once each, then written as
   ``dragon_lib.viz.widgets.render_png`` writes it (40 colours and the palette's own) and
   as the baseline, a full-colour PNG of the same pixels: time to write and bytes, as
   ratios, and how far the palette's colours are from the drawn ones (99.9th percentile
   and the share of pixels more than 48 of 255 off), so a small wrong image shows.
2. A step in the page. In the built book (``_build/html``, ``bash scripts/run book``), in
   headless Chromium: the time from a key press on a slider's handle to the frame that
   shows the new state, for 20 steps of the chapter 4 widget. The baseline: the same
   number of frames with nothing pressed (what one frame costs on this machine).

Run: ``.venv/bin/python benchmarks/bench_widgets.py`` (part 2 needs Chromium).
"""

from __future__ import annotations

import io
import statistics
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

import dragon_lib  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz.dragon import plot_dragon  # noqa: E402
from dragon_lib.viz.widgets import palette_png, render_rgb  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def full_colour_png(image) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, "PNG")
    return buffer.getvalue()


def rendering() -> None:
    motion = dragon_lib.coil_in(np.arange(301.0))
    ours = baseline = drawing = 0.0
    ours_bytes = baseline_bytes = 0
    off, p999 = [], []
    for k in range(0, 301, 5):
        fig = plot_dragon(motion, k)
        start = time.perf_counter()
        image = render_rgb(fig)
        drawing += time.perf_counter() - start
        plt.close(fig)
        start = time.perf_counter()
        png = palette_png(image, keep=style.named_colours())
        ours += time.perf_counter() - start
        start = time.perf_counter()
        full = full_colour_png(image)
        baseline += time.perf_counter() - start
        ours_bytes += len(png)
        baseline_bytes += len(full)
        a = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)
        d = np.abs(a - np.asarray(image, dtype=int)).max(axis=2)
        off.append(float((d > 48).mean()))
        p999.append(float(np.percentile(d, 99.9)))
    side = round(style.PLAN_IN * style.WIDGET_DPI)
    print(f"61 states of the coil-in explorer (the whole dragon, {side} x {side} px):")
    print(f"  drawing (matplotlib Agg, both):  {drawing:6.2f} s")
    print(f"  palette PNG (ours):   {ours:6.2f} s, {ours_bytes / 1e6:5.2f} MB")
    print(f"  full-colour PNG:      {baseline:6.2f} s, {baseline_bytes / 1e6:5.2f} MB")
    print(
        f"  ratio (baseline/ours): time {baseline / ours:.2f}, bytes {baseline_bytes / ours_bytes:.2f}"
    )
    print(
        f"  palette colours off the drawn ones: 99.9th percentile {max(p999):.0f} of 255,"
        f" pixels more than 48 off: {100 * max(off):.3f} % (worst state)"
    )


STEP = r"""
(async (steps) => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const frame = () => new Promise(r => requestAnimationFrame(() => r(performance.now())));
  const start = Date.now();
  while (!document.querySelector('.dragon-explorer .noUi-handle') && Date.now() - start < 60000)
    await sleep(100);
  await sleep(500);
  const box = document.querySelector('.dragon-explorer');
  const handle = box.querySelector('.noUi-handle');
  handle.scrollIntoView({block: 'center'});
  const shown = () => [...box.querySelectorAll('img.dragon-state')].find(
      i => i.getBoundingClientRect().width > 0);
  const out = {step: [], idle: []};
  for (let k = 0; k < steps; k++) {
    const before = shown();
    const t0 = performance.now();
    handle.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
    let t = t0;
    while (shown() === before && t - t0 < 2000) t = await frame();
    out.step.push(t - t0);
    const i0 = performance.now();
    out.idle.push(await frame() - i0);
    await sleep(50);
  }
  return out;
})(%d)
"""


def page_step(steps: int = 20) -> None:
    sys.path.insert(0, str(ROOT / "tests"))
    from browser import Browser, find_chromium

    page = ROOT / "_build" / "html" / "book" / "04_coiling_in.html"
    executable = find_chromium()
    if executable is None or not page.exists():
        print("step in the page: skipped (needs Chromium and the built book)")
        return
    with Browser(executable, width=1280, height=1200) as browser:
        tab = browser.page()
        tab.goto(page.as_uri())
        times = tab.evaluate(STEP % steps, timeout=120)
    step, idle = times["step"], times["idle"]
    print(f"a slider step in chapter 4, {steps} steps, in headless Chromium:")
    print(
        f"  key press to the new state shown: median {statistics.median(step):.1f} ms,"
        f" largest {max(step):.1f} ms"
    )
    print(f"  one idle frame (baseline):        median {statistics.median(idle):.1f} ms")
    print(f"  ratio (step / frame): {statistics.median(step) / statistics.median(idle):.2f}")


if __name__ == "__main__":
    rendering()
    page_step()
