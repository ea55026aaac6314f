"""Benchmark: the chain solver's two ways, on the coil-in spiral and on the U-turn path.

``spiral_chain`` solves the whole chain at once (Newton's method on all handles and all
moments together: the Jacobian is bidiagonal, so each step is a cumulative product and
a cumulative sum), in blocks (128 moments of the contest's chain); many moments are
solved at nodes of the head's angle first, the others started from the nodes' cubic
(one Newton step each). ``path_chain`` solves the whole chain for fewer than
``chain._WHOLE_ROWS`` (1024) moments, handle by handle for more, where numpy's overhead
per call no longer counts. The baseline is the
handle-by-handle loop they fall back to (all moments at once, one handle after the
other: 223 rounds of numpy calls, the library's only solver until issue 15), without the
library's final check of every spacing. Both run here on the same head positions,
from one moment (a root finder's call) to a whole scan; the largest difference between
their answers is printed, so a fast wrong answer shows.

Run: ``.venv/bin/python benchmarks/bench_chain.py``
"""

from __future__ import annotations

import math
import timeit

import numpy as np

import dragon_lib
from dragon_lib import chain

SPACINGS = dragon_lib.CONTEST_DRAGON.spacings_m


def spiral_handle_by_handle(theta_head, b):
    """The safeguarded solver, handle by handle (what rows failing the fast pass get),
    and the positions: what spiral_chain returns, without its check."""
    theta = np.empty((theta_head.size, SPACINGS.size + 1))
    theta[:, 0] = theta_head
    for i, d in enumerate(SPACINGS):
        theta[:, i + 1] = theta[:, i] + chain._safeguarded_root(theta[:, i], b, d)
    return theta, chain._positions(theta, b)


def best(f, repeat: int) -> float:
    return min(timeit.repeat(f, number=1, repeat=repeat))


def main() -> None:
    spiral = dragon_lib.Spiral(0.55)
    start = spiral.arc_length(32 * math.pi)
    print("spiral_chain (contest Q1/Q2 spiral, 224 handles)")
    print(f"  {'moments':>8} {'library':>12} {'handle loop':>12} {'ratio':>7}  difference")
    for n in (1, 10, 301, 1000, 4000):
        theta_head = spiral.theta_at(start - np.linspace(0.0, 410.0, n))
        repeat = 20 if n < 1000 else 3
        ours = best(lambda th=theta_head: chain.spiral_chain(th, spiral.b, SPACINGS), repeat)
        base = best(lambda th=theta_head: spiral_handle_by_handle(th, spiral.b), repeat)
        got = chain.spiral_chain(theta_head, spiral.b, SPACINGS)[0]
        diff = np.abs(got - spiral_handle_by_handle(theta_head, spiral.b)[0]).max()
        print(
            f"  {n:>8} {ours * 1e3:>9.2f} ms {base * 1e3:>9.2f} ms {base / ours:>6.1f}x"
            f"  {diff:.1e} rad"
        )
    path = dragon_lib.UTurnPath()
    print("path_chain (contest Q4/Q5 U-turn path, 224 handles)")
    print(f"  {'moments':>8} {'library':>12} {'handle loop':>12} {'ratio':>7}  difference")
    for n in (1, 10, 201, 1000, 4900):
        q_head = path.q_at(np.linspace(-100.0, 390.0, n))
        repeat = 20 if n < 1000 else 3
        ours = best(lambda q=q_head: chain.path_chain(q, path, SPACINGS), repeat)
        base = best(lambda q=q_head: chain._path_chain_handles(q, path, SPACINGS), repeat)
        got = chain.path_chain(q_head, path, SPACINGS)[0]
        diff = np.abs(got - chain._path_chain_handles(q_head, path, SPACINGS)[0]).max()
        print(
            f"  {n:>8} {ours * 1e3:>9.2f} ms {base * 1e3:>9.2f} ms {base / ours:>6.1f}x"
            f"  {diff:.1e} rad"
        )


if __name__ == "__main__":
    main()
