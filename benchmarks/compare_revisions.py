"""Benchmark: this working tree's ``dragon_lib`` against another revision's, in one process.

This machine's speed varies by up to two times from hour to hour (README, "Performance"),
so two runs of a benchmark an hour apart cannot tell whether a change made the library
faster. This script loads the library of git revision ``REV`` (default ``HEAD``) beside
the working tree's, as the package ``dragon_rev`` (``git archive`` into a temporary
folder), and times each question with both, alternating, four rounds of best-of repeats;
it prints the best of each and their ratio (below 1: the working tree is faster). Both
answers are compared too, so a faster wrong answer shows.

Run: ``.venv/bin/python benchmarks/compare_revisions.py [REV] [Q1 Q2 Q3 Q4 Q5]``
(all five by default: about a minute). Comparing ``HEAD`` with itself first shows how far
apart two identical versions come out on the machine as it is (another process busy on a
core moves them by 10 to 20 %).
"""

from __future__ import annotations

import argparse
import importlib
import io
import subprocess
import sys
import tarfile
import tempfile
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TIMES = np.arange(301.0)
QUESTIONS = {  # name: (the call, the answer compared and what it is, repeats)
    "Q1": (lambda lib: lib.coil_in(TIMES), lambda m: m.speed, "handle speeds, m/s", 30),
    "Q2": (lambda lib: lib.collision_stop(), lambda r: r.t, "stop time, s", 5),
    "Q3": (lambda lib: lib.min_pitch(), lambda r: r.pitch_m, "pitch, m", 5),
    "Q4": (lambda lib: lib.u_turn(np.arange(-100.0, 101.0)), lambda m: m.speed, "speeds, m/s", 30),
    "Q5": (lambda lib: lib.max_head_speed(), lambda r: r.speed_m_s, "head speed, m/s", 5),
}


def load_revision(rev: str, folder: Path):
    """``dragon_lib`` as it is at ``rev``, imported as the package ``dragon_rev``."""
    done = subprocess.run(
        ["git", "-C", str(ROOT), "archive", "--format=tar", rev, "dragon_lib"],
        capture_output=True,
    )
    if done.returncode != 0:
        raise SystemExit(
            f"compare_revisions.py: no revision {rev!r}: {done.stderr.decode().strip()}"
        )
    archive = done.stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    (folder / "dragon_lib").rename(folder / "dragon_rev")
    sys.path.insert(0, str(folder))
    return importlib.import_module("dragon_rev")


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(
        description="Time this tree's dragon_lib against revision REV's (default HEAD), "
        "in one process; the questions named (default all five), in any order."
    )
    parser.add_argument("words", nargs="*", metavar="REV | Q1..Q5")
    words = parser.parse_args(argv).words
    names = [w for w in words if w in QUESTIONS] or list(QUESTIONS)
    revs = [w for w in words if w not in QUESTIONS]
    if len(revs) > 1:
        parser.error(f"one revision at most, got {revs} (questions are Q1 to Q5)")
    rev = revs[0] if revs else "HEAD"
    import dragon_lib as here

    with tempfile.TemporaryDirectory() as folder:
        there = load_revision(rev, Path(folder))
        print(f"dragon_lib: working tree ({here.__file__}) against {rev}, one process")
        print("  (ratio = tree / rev: below 1, the tree is faster)")
        for name in names:
            run, answer, what, repeat = QUESTIONS[name]
            best = {"tree": [], rev: []}
            results = {lab: run(lib) for lab, lib in (("tree", here), (rev, there))}
            for _ in range(4):  # alternating: both see the same machine
                for lab, lib in (("tree", here), (rev, there)):
                    timed = timeit.repeat(lambda r=run, m=lib: r(m), number=1, repeat=repeat)
                    best[lab].append(min(timed))
            ours, theirs = min(best["tree"]), min(best[rev])
            diff = float(np.max(np.abs(np.asarray(answer(results["tree"])) - answer(results[rev]))))
            print(
                f"  {name}: tree {ours * 1e3:9.2f} ms, {rev} {theirs * 1e3:9.2f} ms, "
                f"ratio {ours / theirs:.3f}; {what} differ by {diff:.1e}"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
