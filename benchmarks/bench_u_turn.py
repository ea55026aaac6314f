"""Benchmarks: the Q4 table (-100 ... 100 s, 224 handles) and the Q5 head speed, each
against a naive baseline in the same run.

Q4 baseline: what a typical contest solution does: for each moment, each handle found by
``scipy.optimize.fsolve`` on the chord equation in the path's arc length (a scalar path
function that picks the piece: coil-in spiral, arc 1, arc 2, coil-out spiral, with the
spirals' arc length inverted by another ``fsolve``), and each speed from the rigid-bench
condition, handle by handle in Python.

Q5 baseline: step the head along the path in fixed 0.01 m steps from -100 m until the tail
has left the S-curve, take every handle's speed ratio there (the library's vectorised
chain, so the baseline is not slowed by a slow chain), and keep the largest: no
refinement, so the answer is only as good as the step.

Run: ``.venv/bin/python benchmarks/bench_u_turn.py``
"""

from __future__ import annotations

import math
import time
import timeit

import numpy as np
from scipy.optimize import fsolve

import dragon_lib
from dragon_lib.uturn import _state

TIMES = np.arange(-100.0, 101.0)
PATH = dragon_lib.UTurnPath()
B = PATH.spiral.b
THETA_A = PATH.theta_a
R1, R2 = PATH.radii
L1, L2 = PATH.arc_lengths
PTS = PATH.points


def _arc(theta: float) -> float:
    return B / 2 * (theta * math.sqrt(1 + theta * theta) + math.asinh(theta))


def _theta_at(sigma: float) -> float:
    return fsolve(lambda th: _arc(th[0]) - sigma, [math.sqrt(2 * sigma / B)], xtol=1e-12)[0]


def point_and_tangent(s: float) -> tuple[np.ndarray, np.ndarray]:
    """The path at head arc length s, scalar, piece by piece."""
    if s <= 0:
        th = _theta_at(_arc(THETA_A) - s)
        p = B * th * np.array([math.cos(th), math.sin(th)])
        t = -np.array([math.cos(th) - th * math.sin(th), math.sin(th) + th * math.cos(th)])
    elif s <= L1:
        a = math.atan2(*(PTS["A"] - PTS["C1"])[::-1]) - s / R1
        p = PTS["C1"] + R1 * np.array([math.cos(a), math.sin(a)])
        t = np.array([math.sin(a), -math.cos(a)])
    elif s <= L1 + L2:
        a = math.atan2(*(PTS["T"] - PTS["C2"])[::-1]) + (s - L1) / R2
        p = PTS["C2"] + R2 * np.array([math.cos(a), math.sin(a)])
        t = np.array([-math.sin(a), math.cos(a)])
    else:
        th = _theta_at(_arc(THETA_A) + s - L1 - L2)
        p = -B * th * np.array([math.cos(th), math.sin(th)])
        t = -np.array([math.cos(th) - th * math.sin(th), math.sin(th) + th * math.cos(th)])
    return p, t / np.linalg.norm(t)


def naive_table() -> tuple[np.ndarray, np.ndarray]:
    spacings = dragon_lib.CONTEST_DRAGON.spacings_m
    xy = np.empty((TIMES.size, 224, 2))
    speed = np.empty((TIMES.size, 224))
    for k, t in enumerate(TIMES):
        s, (p, tan) = [t], point_and_tangent(t)
        pts, tans = [p], [tan]
        for d in spacings:
            ahead = pts[-1]

            def chord(x, ahead=ahead, d=d):
                return np.linalg.norm(point_and_tangent(x[0])[0] - ahead) - d

            s.append(fsolve(chord, [s[-1] - d], xtol=1e-12)[0])
            p, tan = point_and_tangent(s[-1])
            pts.append(p)
            tans.append(tan)
        xy[k] = pts
        v = [1.0]
        for i in range(223):
            e = xy[k, i] - xy[k, i + 1]
            v.append(v[-1] * abs((tans[i] @ e) / (tans[i + 1] @ e)))
        speed[k] = v
    return xy, speed


def naive_peak(step: float = 0.01) -> float:
    end_q = 2 * PATH.turn_angle
    best, s0 = 0.0, -100.0
    while True:
        s = s0 + step * np.arange(2048)
        q, _, rates = _state(PATH, s, dragon_lib.CONTEST_DRAGON, 1.0)
        out = np.flatnonzero(q[:, -1] >= end_q)
        n = int(out[0]) + 1 if out.size else s.size
        best = max(best, float(np.abs(rates[:n]).max()))
        if out.size:
            return best
        s0 = s[-1] + step


def main() -> None:
    dragon_lib.u_turn(TIMES)  # warm up: sympy derivations and lambdify happen once
    repeats = 20
    ours = min(timeit.repeat(lambda: dragon_lib.u_turn(TIMES), number=1, repeat=repeats))
    start = time.perf_counter()
    xy, speed = naive_table()
    naive = time.perf_counter() - start
    m = dragon_lib.u_turn(TIMES)
    print("u_turn, the Q4 table: 201 moments x 224 handles (positions and speeds)")
    print(f"  dragon_lib.u_turn    {ours * 1e3:9.2f} ms  (best of {repeats})")
    print(f"  naive fsolve loop    {naive * 1e3:9.2f} ms")
    print(f"  ratio                {naive / ours:9.0f} x faster")
    print(
        f"  largest difference   {np.abs(m.xy - xy).max():.2e} m, "
        f"{np.abs(m.speed - speed).max():.2e} m/s"
    )
    repeats = 5
    ours = min(timeit.repeat(dragon_lib.max_head_speed, number=1, repeat=repeats))
    exact = dragon_lib.max_head_speed()
    start = time.perf_counter()
    naive_ratio = naive_peak()
    naive = time.perf_counter() - start
    print("max_head_speed, Q5: the largest head speed with every handle at most 2 m/s")
    print(
        f"  dragon_lib.max_head_speed {ours:7.2f} s  (best of {repeats}), "
        f"{exact.speed_m_s:.12f} m/s"
    )
    print(
        f"  naive 0.01 m steps        {naive:7.2f} s, {2 / naive_ratio:.12f} m/s "
        f"(off by {2 / naive_ratio - exact.speed_m_s:+.1e} m/s)"
    )
    print(f"  ratio                     {naive / ours:7.1f} x faster")


if __name__ == "__main__":
    main()
