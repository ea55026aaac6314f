"""Benchmark: the smallest pitch for the 9 m U-turn disc (Q3) against a naive baseline.

Baseline: the approach of a typical contest solution: bisect the pitch on [0.30, 0.60] m,
and call a pitch feasible if, with the head stepped by a fixed 0.2 m of its path from the
start (turn 16) to the disc, no non-adjacent pair of benches overlaps (a boolean
separating-axis test of all 24,753 pairs, vectorised over pairs and blocks of moments).
Ten halvings give the pitch to 3e-4 m, and a contact shorter than a step can slip
through. ``dragon_lib.min_pitch`` decides feasibility over the whole path with a
rate bound between samples (itself sampled, with a 25 % margin) and roots a continuous
separation to about 1e-12 m.

Run: ``.venv/bin/python benchmarks/bench_min_pitch.py``
"""

from __future__ import annotations

import math
import time
import timeit

import numpy as np

import dragon_lib
from dragon_lib.chain import spiral_chain
from dragon_lib.collision import bench_boxes, bench_pairs, box_separation, select_boxes
from dragon_lib.pitch import min_pitch

STEP_M = 0.2
HALVINGS = 10
DRAGON = dragon_lib.CONTEST_DRAGON


def naive_feasible(pitch: float, radius: float = 4.5, block: int = 16) -> bool:
    spiral = dragon_lib.Spiral(pitch)
    s_end = float(spiral.arc_length(radius / spiral.b))
    s = np.arange(float(spiral.arc_length(2 * math.pi * 16)), s_end, -STEP_M)
    s = np.append(s, s_end)
    i, j = bench_pairs(DRAGON.n_benches)
    for start in range(0, s.size, block):
        _, xy = spiral_chain(spiral.theta_at(s[start : start + block]), spiral.b, DRAGON.spacings_m)
        boxes = bench_boxes(xy, DRAGON)
        sep = box_separation(
            select_boxes(boxes, (slice(None), i)), select_boxes(boxes, (slice(None), j))
        )
        if np.any(sep <= 0):  # boolean: does any pair overlap?
            return False
    return True


def naive_min_pitch(lo: float = 0.30, hi: float = 0.60) -> float:
    for _ in range(HALVINGS):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if naive_feasible(mid) else (mid, hi)
    return hi


def main() -> None:
    min_pitch()  # warm up: the sympy derivation happens once
    repeats = 3
    ours = min(timeit.repeat(min_pitch, number=1, repeat=repeats))
    exact = min_pitch().pitch_m
    start = time.perf_counter()
    naive = naive_min_pitch()
    naive_s = time.perf_counter() - start
    print("min_pitch: the smallest pitch for the 9 m U-turn disc")
    print(f"  dragon_lib.min_pitch       {ours:9.2f} s  (best of {repeats}), p = {exact:.12f} m")
    print(
        f"  naive: {HALVINGS} halvings, {STEP_M} m steps, all pairs {naive_s:9.2f} s, "
        f"p = {naive:.6f} m (off by {naive - exact:+.1e} m)"
    )
    print(
        f"  ratio                      {naive_s / ours:9.1f} x faster, and to 1e-12 m instead of 3e-4 m"
    )


if __name__ == "__main__":
    main()
