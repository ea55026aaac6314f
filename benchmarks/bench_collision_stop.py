"""Benchmark: the moment coiling in must stop (Q2) against a naive baseline.

Baseline: the approach of a typical contest solution: step time by a fixed 0.1 s from
0 s, test every non-adjacent pair of benches for overlap (a boolean separating-axis test,
vectorised over the pairs and over blocks of moments), and stop at the first step that
overlaps. Its answer is only as good as its step; ``dragon_lib.collision_stop`` roots a
continuous clearance to 1e-9 s or better.

Then the same call at every pitch from 0.45 to 0.75 m (every 0.025 m), each the best of
three, as a ratio to the 0.55 m time of the same run: above about 0.64 m the chain leaps
before any benches touch, and ``collision_stop`` returns that leap instead.

Run: ``.venv/bin/python benchmarks/bench_collision_stop.py``
"""

from __future__ import annotations

import time
import timeit

import numpy as np

import dragon_lib
from dragon_lib.collision import bench_outlines, bench_pairs, separation
from dragon_lib.stopping import collision_stop

STEP_S = 0.1


def naive_stop_time() -> float:
    i, j = bench_pairs(223)
    t_end = dragon_lib.centre_time()
    for start in np.arange(0.0, t_end, 100 * STEP_S):
        times = start + STEP_S * np.arange(100)
        times = times[times <= t_end]
        corners = bench_outlines(dragon_lib.coil_in(times).xy)
        for k, t in enumerate(times):
            if np.any(separation(corners[k, i], corners[k, j]) <= 0):  # boolean: overlap?
                return float(t)
    return t_end


def main() -> None:
    collision_stop()  # warm up: the sympy derivation happens once
    repeats = 5
    ours = min(timeit.repeat(collision_stop, number=1, repeat=repeats))
    exact = collision_stop().t
    start = time.perf_counter()
    naive = naive_stop_time()
    naive_s = time.perf_counter() - start
    print("collision_stop: the moment coiling in must stop (pitch 0.55 m)")
    print(
        f"  dragon_lib.collision_stop  {ours * 1e3:9.1f} ms  (best of {repeats}), t = {exact:.9f} s"
    )
    print(
        f"  naive {STEP_S} s steps, all pairs {naive_s * 1e3:9.1f} ms, first overlap at {naive:.1f} s"
    )
    print(
        f"  ratio                      {naive_s / ours:9.0f} x faster, and exact instead of to {STEP_S} s"
    )
    print("collision_stop at every pitch from 0.45 to 0.75 m (best of 3 each)")
    worst = (0.0, 0.0)
    for pitch in np.round(np.arange(0.45, 0.7501, 0.025), 3):
        found = collision_stop(float(pitch))
        took = min(timeit.repeat(lambda p=float(pitch): collision_stop(p), number=1, repeat=3))
        worst = max(worst, (took, float(pitch)))
        print(
            f"  {pitch:.3f} m  {took * 1e3:7.1f} ms  ({took / ours:4.2f} x the 0.55 m time)  "
            f"{found.outcome} at {found.t:.3f} s"
        )
    print(f"  slowest: {worst[0] * 1e3:.1f} ms at {worst[1]:.3f} m")


if __name__ == "__main__":
    main()
