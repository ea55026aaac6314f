"""Measurement, family (b): the coil-in explorer as a static page drawn by Bokeh, no kernel.

The library computes every number (``coil_in``, ``bench_outlines``, ``path_points``,
``key_handle_table``); the page ships them (float32) and BokehJS, inlined in the page,
draws them. A slider over t = 0..300 s (and a Play toggle) switches the plan view of the
dragon and the key-handle table with a few lines of ``CustomJS``. Compared with the
kernel widget ``dragon_lib.viz.coiling.coil_in_explorer``.

Bokeh is NOT a project dependency (not in requirements.txt); run this in a separate venv:

    python3.11 -m venv /tmp/vb
    /tmp/vb/bin/pip install bokeh numpy scipy sympy openpyxl matplotlib
    PYTHONPATH=/work/main /tmp/vb/bin/python benchmarks/widget_family_b.py

Writes /tmp/family_b.html (the page), /tmp/family_b.png (headless Chromium, 1280 x 900,
t = 150 s) and /tmp/family_a_ref.png (matplotlib's ``plot_dragon(motion, 150)``), and
prints build time, page weight (BokehJS vs data), lines of code of the widget-specific
part and the time one slider step takes to redraw in headless Chromium.
"""

from __future__ import annotations

import json
import re
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import dragon_lib
from dragon_lib.coiling import key_handle_table, path_points
from dragon_lib.collision import bench_outlines
from dragon_lib.contest import KEY_HANDLES
from dragon_lib.dragon import handle_name
from dragon_lib.viz import style
from dragon_lib.viz.dragon import _extent, _outward

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from browser import Browser, find_chromium  # noqa: E402  (tests/browser.py, stdlib only)

HTML = Path("/tmp/family_b.html")
PNG = Path("/tmp/family_b.png")
REF_PNG = Path("/tmp/family_a_ref.png")
FRAME_PX = 500  # side of the square plot frame, px
LABEL_PX = 26  # how far a handle's label sits outward from it, px (matplotlib: 22 pt)
SHOW_T = 150


# --- widget-specific part (counted as the widget's lines of code) --------------- BEGIN
def build_page(motion) -> str:
    """The standalone HTML page (BokehJS inline) of the explorer over ``motion``."""
    from bokeh.embed import file_html
    from bokeh.layouts import column, row
    from bokeh.models import ColumnDataSource, CustomJS, Legend, LegendItem, PreText, Slider, Toggle
    from bokeh.plotting import figure
    from bokeh.resources import INLINE

    t = np.asarray(motion.t)
    assert np.all(np.diff(t) == 1) and t[0] == round(t[0]), "slider index = t - t[0]"
    dragon, f32 = motion.dragon, (lambda a: np.ascontiguousarray(a, dtype=np.float32).ravel())
    corners = bench_outlines(motion.xy, dragon)  # (n_t, n_benches, 4, 2), from the library
    keys = [k for k in KEY_HANDLES if k < dragon.n_handles]
    e = _extent(motion)
    out = np.apply_along_axis(_outward, -1, motion.xy[:, keys])  # label direction, per frame
    lab = motion.xy[:, keys] + out * LABEL_PX * (2 * e / FRAME_PX)  # label centres, m
    data = dict(
        bx=f32(corners[..., 0]),
        by=f32(corners[..., 1]),
        hx=f32(motion.xy[..., 0]),
        hy=f32(motion.xy[..., 1]),
        kx=f32(motion.xy[:, keys, 0]),
        ky=f32(motion.xy[:, keys, 1]),
        lx=f32(lab[..., 0]),
        ly=f32(lab[..., 1]),
        tables=[key_handle_table(motion, i) for i in range(len(t))],
        titles=[f"t = {ti:g} s" for ti in t],
    )
    i0 = int(np.argmin(np.abs(t - SHOW_T)))
    p = figure(
        title=data["titles"][i0],
        frame_width=FRAME_PX,
        frame_height=FRAME_PX,
        x_range=(-e, e),
        y_range=(-e, e),
        x_axis_label="x (m)",
        y_axis_label="y (m)",
        toolbar_location=None,
    )
    p.grid.visible = False  # matplotlib's look: no grid, black frame, upright labels
    p.outline_line_color, p.axis.minor_tick_line_color = "black", None
    p.title.update(align="center", text_font_style="normal", text_font_size="12pt")
    for axis in p.axis:
        axis.update(
            axis_label_text_font_style="normal",
            axis_label_text_font_size="10pt",
            major_label_text_font_size="10pt",
        )
    spiral = path_points(motion).astype(np.float32)
    p.line(spiral[:, 0], spiral[:, 1], color="#bfbfbf", line_width=0.6)
    colours = [style.HEAD] + [style.BODY] * (dragon.n_benches - 1)
    benches = ColumnDataSource(
        dict(xs=list(corners[i0, ..., 0]), ys=list(corners[i0, ..., 1]), c=colours)
    )
    rb = p.patches(
        "xs", "ys", source=benches, fill_color="c", line_color=style.EDGE, line_width=0.5
    )
    handles = ColumnDataSource(dict(x=motion.xy[i0, :, 0], y=motion.xy[i0, :, 1]))
    p.scatter("x", "y", source=handles, size=2.5, color="black")
    ks = ColumnDataSource(
        dict(
            x=motion.xy[i0, keys, 0],
            y=motion.xy[i0, keys, 1],
            lx=lab[i0, :, 0],
            ly=lab[i0, :, 1],
            name=[handle_name(k, dragon) for k in keys],
        )
    )
    p.segment("x", "y", "lx", "ly", source=ks, color="#404040", line_width=0.7)
    rk = p.scatter("x", "y", source=ks, size=7, fill_color="white", line_color="black")
    p.text(
        "lx",
        "ly",
        text="name",
        source=ks,
        text_font_size="9pt",
        anchor="center",
        background_fill_color="white",
        background_fill_alpha=0.85,
        padding=2,
        border_line_color="#8c8c8c",
        border_radius=3,
    )  # rounded boxed labels
    p.add_layout(
        Legend(
            items=[
                LegendItem(label="head bench", renderers=[rb], index=0),
                LegendItem(label="body and tail benches", renderers=[rb], index=1),
                LegendItem(label="labelled handles", renderers=[rk]),
            ],
            orientation="horizontal",
            border_line_alpha=0,
            margin=0,
            padding=4,
        ),
        "below",
    )
    pre = PreText(text=data["tables"][i0], width=FRAME_PX + 60)
    slider = Slider(
        start=t[0], end=t[-1], step=1, value=t[i0], title="t (s)", width=520, name="t_slider"
    )
    slider.js_on_change(
        "value",
        CustomJS(
            args=dict(
                benches=benches,
                handles=handles,
                ks=ks,
                p=p,
                pre=pre,
                nb=dragon.n_benches,
                nh=dragon.n_handles,
                n=len(keys),
                **data,
            ),
            code="""
        const i = Math.round(cb_obj.value - cb_obj.start);  // plain views (no NDArray subclass)
        const f = (a, w, o = i * w) => new Float32Array(a.buffer, a.byteOffset + 4 * o, w);
        const quad = (a) => Array.from({length: nb}, (_, b) => f(a, 4, 4 * (i * nb + b)));
        benches.data = {...benches.data, xs: quad(bx), ys: quad(by)};
        handles.data = {x: f(hx, nh), y: f(hy, nh)};
        ks.data = {...ks.data, x: f(kx, n), y: f(ky, n), lx: f(lx, n), ly: f(ly, n)};
        p.title.text = titles[i]; pre.text = tables[i];""",
        ),
    )
    play = Toggle(label="▶ Play", width=90, active=False)
    play.js_on_change(
        "active",
        CustomJS(
            args=dict(s=slider),
            code="""
        if (!cb_obj.active) { clearInterval(window._dragon_play); cb_obj.label = "▶ Play"; return; }
        cb_obj.label = "❚❚ Pause"; if (s.value >= s.end) s.value = s.start;
        window._dragon_play = setInterval(() => {
          if (s.value >= s.end) cb_obj.active = false; else s.value = s.value + s.step; }, 250);""",
        ),
    )
    layout = column(row(play, slider), p, pre)
    return file_html(layout, INLINE, title="Coiling in: time explorer (Bokeh, static)")


# --- widget-specific part ------------------------------------------------------- END


def widget_loc() -> int:
    """Non-blank, non-comment lines between the BEGIN and END markers of this file."""
    text = Path(__file__).read_text().split("BEGIN\n", 1)[1].split("# --- widget-specific", 1)[0]
    return sum(1 for ln in text.splitlines() if ln.strip() and not ln.strip().startswith("#"))


def page_weight(html: str) -> dict[str, int]:
    """Bytes of the page: total, inline BokehJS, the shipped per-frame data (the slider
    callback's array and string arguments, as Bokeh encodes them: gzip + base64 for arrays),
    the rest of the document JSON (models, the first frame, the spiral), other HTML."""
    total = len(html.encode())
    js = sum(
        len(m.group(1).encode())
        for m in re.finditer(r"<script>(.*?)</script>", html, re.S)
        if "/* BEGIN bokeh" in m.group(1)[:200]
    )
    doc_text = re.search(r'<script type="application/json"[^>]*>(.*?)</script>', html, re.S)[1]
    shipped = {"bx", "by", "hx", "hy", "kx", "ky", "lx", "ly", "tables", "titles"}
    data = 0

    def walk(node) -> None:
        nonlocal data
        if isinstance(node, dict):
            if node.get("name") == "CustomJS":
                for key, value in node["attributes"]["args"]["entries"]:
                    if key in shipped:
                        data += len(json.dumps(value, separators=(",", ":")).encode())
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(json.loads(doc_text))
    doc = len(doc_text.encode())
    return {
        "total": total,
        "bokehjs": js,
        "frame_data": data,
        "document_rest": doc - data,
        "other": total - js - doc,
    }


def data_bytes(motion) -> dict[str, int]:
    """Raw sizes of what is shipped (before base64 and JSON), bytes."""
    n_t, n_h, n_b = len(motion.t), motion.dragon.n_handles, motion.dragon.n_benches
    tables = sum(len(key_handle_table(motion, i).encode()) for i in range(n_t))
    return {
        "corners_f32": n_t * n_b * 8 * 4,
        "handles_f32": n_t * n_h * 2 * 4,
        "key_handles_f32": n_t * len(KEY_HANDLES) * 4 * 4,
        "tables_utf8": tables,
    }


STEP_JS = """
(async () => {
  const doc = Bokeh.documents[0], s = doc.get_model_by_name('t_slider');
  const frame = () => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0)));
  // the figure's view; wrap its _actual_paint (BokehJS 3.9 internals) to time each paint's end
  const pv = [...Bokeh.index.all_views()].find(v => ['Figure', 'Plot'].includes(v.model.type));
  const how = pv && (pv._actual_paint ? '_actual_paint' : pv.paint ? 'paint' : null);
  let paints = 0, last = 0;
  if (how) { const orig = pv[how].bind(pv); pv[how] = (...a) => { const r = orig(...a); paints++; last = performance.now(); return r; }; }
  const sync = [], total = [], painted = [];
  for (let k = 0; k < 3; k++) { s.value = 0; await frame(); }
  for (let step = 1; step <= 300; step++) {
    const p0 = paints, t0 = performance.now();
    s.value = step;                                   // CustomJS runs synchronously here
    const t1 = performance.now();
    await frame();                                    // next animation frame, after Bokeh's paint
    const t2 = performance.now();
    sync.push(t1 - t0); total.push(t2 - t0); painted.push(paints > p0 ? last - t0 : NaN);
  }
  return {sync, total, painted, hooked: how, paints};
})()
"""


def measure(html_path: Path) -> dict:
    exe = find_chromium() or "/usr/bin/chromium"
    with Browser(exe, width=1280, height=900) as browser:
        page = browser.page()
        page.call(
            "Emulation.setDeviceMetricsOverride",  # a 1280 x 900 viewport exactly
            {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False},
        )
        t0 = time.perf_counter()
        page.goto(html_path.as_uri())
        page.evaluate(
            "new Promise(r => { const w = () => (window.Bokeh && Bokeh.documents.length"
            " && document.querySelector('.bk-Column, div[data-root-id]')) ? "
            "requestAnimationFrame(() => setTimeout(r, 50)) : setTimeout(w, 10); w(); })"
        )
        load_s = time.perf_counter() - t0
        page.screenshot(PNG)  # at t = SHOW_T, as built
        steps = page.evaluate(STEP_JS, timeout=300)
        # back to SHOW_T through the slider, and check the page says the library's table
        shown = page.evaluate(
            f"(async () => {{ const s = Bokeh.documents[0].get_model_by_name('t_slider');"
            f" s.value = {SHOW_T}; await new Promise(r => requestAnimationFrame(() => setTimeout(r, 50)));"
            f" return Bokeh.documents[0].all_models ? [...Bokeh.documents[0].all_models]"
            f".filter(m => m.type === 'PreText' || (m.constructor && m.constructor.name === 'PreText'))"
            f".map(m => m.text)[0] : null; }})()"
        )
        page.screenshot(Path("/tmp/family_b_after_steps.png"))
        problems = {
            "failed": page.failed_requests(),
            "network": page.network_requests(),
            "exceptions": page.exceptions(),
            "console_errors": page.console_errors(),
        }
    return {"load_s": load_s, "steps": steps, "shown_table": shown, **problems}


def reference_png(motion) -> None:
    """matplotlib's plan view. Run after ``measure``: once a figure has been saved,
    matplotlib holds two font files open (fds 3 and 4 here) and tests/browser.py's
    ``Browser`` then fails to start Chromium (BrokenPipeError; Chromium: "Remote debugging
    pipe file descriptors are not open"). Seen here, not explained; a bug for browser.py."""
    import matplotlib

    matplotlib.use("Agg")
    from dragon_lib.viz.dragon import plot_dragon

    plot_dragon(motion, SHOW_T).savefig(REF_PNG, dpi=100)


def summary(xs: list[float]) -> str:
    xs = [x for x in xs if x is not None and x == x]
    if len(xs) < 2:
        return f"n/a ({len(xs)} values)"
    q = statistics.quantiles(xs, n=20)
    return f"median {statistics.median(xs):.1f} ms, p95 {q[-1]:.1f} ms, max {max(xs):.1f} ms"


def main() -> None:
    t0 = time.perf_counter()
    motion = dragon_lib.coil_in(np.arange(301.0))
    t_motion = time.perf_counter() - t0
    t0 = time.perf_counter()
    html = build_page(motion)
    t_build = time.perf_counter() - t0
    HTML.write_text(html, encoding="utf-8")
    weight, raw = page_weight(html), data_bytes(motion)
    m = measure(HTML)  # before any matplotlib figure: see reference_png
    reference_png(motion)
    s = m["steps"]
    print(f"coil_in(0..300 s)            {t_motion:8.2f} s   (the library, not the widget)")
    print(f"page build (build_page)      {t_build:8.2f} s")
    print(f"page weight total            {weight['total']:10,d} B")
    print(f"  inline BokehJS             {weight['bokehjs']:10,d} B")
    print(f"  per-frame data (CustomJS)  {weight['frame_data']:10,d} B")
    print(
        f"  rest of document JSON      {weight['document_rest']:10,d} B  (models, frame 0, spiral)"
    )
    print(f"  other HTML                 {weight['other']:10,d} B")
    print(f"  (raw, before gzip+base64)  {sum(raw.values()):10,d} B  {json.dumps(raw)}")
    print(f"widget-specific LOC          {widget_loc():8d}")
    print(f"page load to first draw      {m['load_s']:8.2f} s  (headless Chromium)")
    print(f"slider step, CustomJS only   {summary(s['sync'])}")
    print(f"slider step, to next frame   {summary(s['total'])}")
    print(
        f"slider step, to paint end    {summary(s['painted'])}"
        f"  (hooked: {s['hooked']}, paints: {s['paints']})"
    )
    print(
        f"table at t={SHOW_T} matches library: "
        f"{m['shown_table'] == key_handle_table(motion, SHOW_T)}"
    )
    for key in ("failed", "network", "exceptions", "console_errors"):
        print(f"{key:<15} {m[key]}")


if __name__ == "__main__":
    main()
