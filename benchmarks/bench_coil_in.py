"""Benchmark: the full Q1 table (301 moments x 224 handles) against a naive baseline.

Baseline: what a typical contest solution does, one scalar root find per handle with
``scipy.optimize.fsolve`` (the head from the arc-length equation, each follower from the
chord equation started a small step behind the handle ahead), and each speed from the
rigid-bench condition, handle by handle in Python.

Run: ``.venv/bin/python benchmarks/bench_coil_in.py``
"""

from __future__ import annotations

import math
import time
import timeit

import numpy as np
from scipy.optimize import fsolve

import dragon_lib

PITCH = 0.55
B = PITCH / (2 * math.pi)
THETA0 = 32 * math.pi
TIMES = np.arange(301.0)


def arc(theta: float) -> float:
    return B / 2 * (theta * math.sqrt(1 + theta * theta) + math.asinh(theta))


def naive_table() -> tuple[np.ndarray, np.ndarray]:
    spacings = dragon_lib.CONTEST_DRAGON.spacings_m
    xy = np.empty((TIMES.size, 224, 2))
    speed = np.empty((TIMES.size, 224))
    s0 = arc(THETA0)
    for k, t in enumerate(TIMES):
        theta = [fsolve(lambda th, t=t: arc(th[0]) - (s0 - t), [THETA0], xtol=1e-12)[0]]
        for d in spacings:
            th1 = theta[-1]

            def chord(th2, th1=th1, d=d):
                x = B * th2[0]
                return (x * x + (B * th1) ** 2 - 2 * x * B * th1 * math.cos(th2[0] - th1)) - d * d

            theta.append(fsolve(chord, [th1 + 0.1], xtol=1e-12)[0])
        theta = np.array(theta)
        r = B * theta
        xy[k] = np.stack([r * np.cos(theta), r * np.sin(theta)], -1)
        v = [1.0]
        for i in range(223):
            t1, t2 = theta[i], theta[i + 1]
            e = xy[k, i] - xy[k, i + 1]
            tan1 = np.array([math.cos(t1) - t1 * math.sin(t1), math.sin(t1) + t1 * math.cos(t1)])
            tan2 = np.array([math.cos(t2) - t2 * math.sin(t2), math.sin(t2) + t2 * math.cos(t2)])
            tan1 /= np.linalg.norm(tan1)
            tan2 /= np.linalg.norm(tan2)
            v.append(v[-1] * abs((tan1 @ e) / (tan2 @ e)))
        speed[k] = v
    return xy, speed


def main() -> None:
    dragon_lib.coil_in(TIMES)  # warm up: sympy derivation and lambdify happen once
    repeats = 20
    ours = min(timeit.repeat(lambda: dragon_lib.coil_in(TIMES), number=1, repeat=repeats))
    start = time.perf_counter()
    xy, speed = naive_table()
    naive = time.perf_counter() - start
    m = dragon_lib.coil_in(TIMES)
    print("coil_in, full Q1 table: 301 moments x 224 handles (positions and speeds)")
    print(f"  dragon_lib.coil_in   {ours * 1e3:9.2f} ms  (best of {repeats})")
    print(f"  naive fsolve loop    {naive * 1e3:9.2f} ms")
    print(f"  ratio                {naive / ours:9.0f} x faster")
    print(
        f"  largest difference   {np.abs(m.xy - xy).max():.2e} m, "
        f"{np.abs(m.speed - speed).max():.2e} m/s"
    )


if __name__ == "__main__":
    main()
