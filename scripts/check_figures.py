"""Execute chapters with their figures measured, and list every figure that is not legible.

    python scripts/check_figures.py [--keep DIR] book/09_head_speed.md [book/04_coiling_in.md ...]

Each chapter runs in a fresh kernel as the book's build runs it (a temporary folder, the
build's widget cache), recording every figure, widget state and animation it shows
(``dragon_lib.viz.legibility``); then each figure whose smallest text is under 11 px as
shown in a 1280 px window, or whose labels overlap, is listed with the cell that drew it.
The quick loop for fixing a chapter's figures; ``tests/test_figures.py`` checks the
whole built book the same way. ``--keep DIR`` also writes each chapter's figures there
as PNG files (``<chapter>-<n>.png``, in the order of the chapter), to look at.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

root = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(root / "scripts"))

from build_book import measure_figures  # noqa: E402

from dragon_lib.viz import legibility  # noqa: E402


def keep_figures(notebook: Path, folder: Path) -> None:
    """Write every PNG output of the executed ``notebook`` into ``folder``."""
    import base64

    folder.mkdir(parents=True, exist_ok=True)
    cells = json.loads(notebook.read_text())["cells"]
    outputs = [o for c in cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    for n, output in enumerate(outputs, 1):
        png = base64.b64decode(output["data"]["image/png"])
        (folder / f"{notebook.stem}-{n}.png").write_bytes(png)


def check(chapter: Path, work: Path, keep: Path | None = None) -> int:
    """Run ``chapter`` (a MyST .md) with its figures measured; print the problems."""
    report = work / "report" / chapter.stem
    measure_figures(report)
    notebook = work / f"{chapter.stem}.ipynb"
    bin_ = Path(sys.executable).parent
    subprocess.run(
        [bin_ / "jupytext", "--quiet", "--to", "ipynb", "--output", notebook, chapter], check=True
    )
    run = subprocess.run(
        [bin_ / "jupyter", "nbconvert", "--to", "notebook", "--execute", "--inplace", notebook],
        cwd=chapter.parent,
        capture_output=True,
        text=True,
    )
    if run.returncode:
        print(f"{chapter}: the chapter failed\n{run.stderr[-3000:]}")
        return 1
    if keep is not None:
        keep_figures(notebook, keep)
    seen = legibility.records(report)
    bad = [(where, m) for where, m in seen.values() if not m.ok]
    print(f"{chapter}: {len(seen)} figures measured, {len(bad)} not legible")
    kinds: dict[tuple, int] = {}
    for where, m in bad:
        overlaps = "; ".join(f"{a!r} / {b!r}" for a, b in m.overlaps[:4])
        key = (where, m.width_px, round(m.smallest_px, 1), m.smallest, overlaps)
        kinds[key] = kinds.get(key, 0) + 1
    for (where, width, px, text, overlaps), n in sorted(kinds.items()):
        print(f"  {n:3d} x {where}: {width} px wide, smallest {px} px ({text!r}) {overlaps}")
    return 1 if bad else 0


if __name__ == "__main__":
    os.environ.setdefault("DRAGON_WIDGET_CACHE", str(root / "_build" / "widget-cache"))
    args = sys.argv[1:]
    keep = None
    if args[:1] == ["--keep"]:
        keep, args = Path(args[1]).resolve(), args[2:]
    with tempfile.TemporaryDirectory() as folder:
        status = [check(Path(c).resolve(), Path(folder), keep) for c in args]
    sys.exit(max(status, default=0))
