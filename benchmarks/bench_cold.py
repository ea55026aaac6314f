"""Benchmark: a fresh process. Import, the whole answer, and each question's first call.

What issue 15 asks of a cold start, each beside its baseline in the same run:

* ``import dragon_lib`` against ``import numpy, scipy.optimize`` (the floor: the library
  cannot import faster than what it needs);
* ``python -m dragon_lib answers --json`` (all five questions, printed) against the sum
  of the five questions' warm times in one process (what is left is the start-up);
* each question's first call in a fresh process against its second call there (the warm
  time): the difference is what a first call pays (the formula cache read, lazy imports).

Every process is started three times; the best time is kept. The formula cache
(``~/.cache/dragon_lib``) is as the machine has it: run the library once before, or the
first process also derives the formulas with sympy (about a second, once).

Run: ``.venv/bin/python benchmarks/bench_cold.py``
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

QUESTIONS = {
    "Q1 table": "dragon_lib.coil_in(np.arange(301.0))",
    "Q2 stop": "dragon_lib.collision_stop(0.55)",
    "Q3 pitch": "dragon_lib.min_pitch()",
    "Q4 table": "dragon_lib.u_turn(np.arange(-100.0, 101.0))",
    "Q5 speed": "dragon_lib.max_head_speed()",
}

FIRST_AND_WARM = """
import json, time
import numpy as np
import dragon_lib
a = time.perf_counter(); {call}; b = time.perf_counter(); {call}; c = time.perf_counter()
print(json.dumps([b - a, c - b]))
"""


def wall(args: list[str], repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
    return best


def first_and_warm(call: str, repeat: int = 3) -> tuple[float, float]:
    runs = []
    for _ in range(repeat):
        out = subprocess.run(
            [sys.executable, "-c", FIRST_AND_WARM.format(call=call)],
            check=True,
            capture_output=True,
            text=True,
        )
        runs.append(json.loads(out.stdout.splitlines()[-1]))
    return min(r[0] for r in runs), min(r[1] for r in runs)


def main() -> None:
    py = sys.executable
    subprocess.run([py, "-m", "dragon_lib", "answers", "--json"], check=True, capture_output=True)
    floor = wall([py, "-c", "import numpy, scipy.optimize"])
    library = wall([py, "-c", "import dragon_lib"])
    print("import (a fresh process, best of 3)")
    print(f"  import numpy, scipy.optimize  {floor:7.3f} s")
    print(f"  import dragon_lib             {library:7.3f} s   (+{library - floor:.3f} s)")
    print("each question: first call in a fresh process, then the same call again")
    warm_sum = 0.0
    for name, call in QUESTIONS.items():
        first, warm = first_and_warm(call)
        warm_sum += warm
        print(
            f"  {name:9s} first {first:7.3f} s   warm {warm:7.3f} s"
            f"   first - warm {first - warm:+.3f} s"
        )
    answers = wall([py, "-m", "dragon_lib", "answers", "--json"])
    print("python -m dragon_lib answers --json (a fresh process)")
    print(f"  the command                   {answers:7.3f} s")
    print(f"  its five questions, warm      {warm_sum:7.3f} s  (+ import {library:.3f} s)")
    print(f"  ratio                         {answers / (warm_sum + library):7.2f}")


if __name__ == "__main__":
    main()
