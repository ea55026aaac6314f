"""Does collision_stop's scan step change the answer? Compare 1 s and 2 s with 0.1 s.

Run: .venv/bin/python notes/scan_step_check.py   (a few minutes; output in scan_step_check.txt)
"""

import numpy as np

from dragon_lib.stopping import collision_stop


def stop_time(pitch: float, step: float):
    try:
        result = collision_stop(pitch, scan_step_s=step)
    except ValueError:
        return "start"  # benches overlap already at 0 s
    return result.t if result.collides else None


grid = np.round(np.arange(0.41, 0.75, 0.0125), 4).tolist()
pitches = sorted(set(grid + [0.425, 0.475, 0.4875, 0.5, 0.6, 0.6125]))
bad = {1.0: 0, 2.0: 0}
for p in pitches:
    ref = stop_time(p, 0.1)
    row = [p, ref]
    for step in (1.0, 2.0):
        v = stop_time(p, step)
        same = v == ref or (isinstance(v, float) and isinstance(ref, float) and abs(v - ref) < 1e-9)
        bad[step] += not same
        row.append("ok" if same else f"BAD {v}")
    print(*row, flush=True)
print("bad", bad)
