"""dragon_lib._memory: glibc's malloc keeps freed memory, so a warm call faults no page,
and no result changes with it."""

import json
import os
import platform
import subprocess
import sys

import pytest

pytestmark = pytest.mark.skipif(
    platform.libc_ver()[0] != "glibc", reason="the tuning is glibc's malloc only"
)

_PROBE = """
import hashlib, json, resource
import numpy as np
import dragon_lib
t = np.arange(301.0)
for _ in range(3):  # warm: the formulas loaded, the heap grown
    dragon_lib.coil_in(t)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(5):
    m = dragon_lib.coil_in(t)
faults = (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before) / 5
digest = hashlib.sha256(m.xy.tobytes() + m.speed.tobytes()).hexdigest()
print(json.dumps([dragon_lib._MALLOC_TUNED, faults, digest]))
"""


def _probe(malloc: str | None):
    env = {k: v for k, v in os.environ.items() if k != "DRAGON_MALLOC"}
    if malloc is not None:
        env["DRAGON_MALLOC"] = malloc
    out = subprocess.run(
        [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=True
    ).stdout
    return json.loads(out)


@pytest.mark.slow
def test_a_warm_call_faults_no_page_and_the_results_are_the_same():
    """The Q1 table (301 moments): with the tuning (the default) a warm call faults
    few pages; with ``DRAGON_MALLOC=system`` the allocator is left alone and the
    same call faults several times as many (about 2000-2400 here since session 18's
    nodes made the call allocate less, once 987 beside the other slow tests; about 3400
    before), with bitwise the same positions and speeds."""
    tuned, tuned_faults, tuned_digest = _probe(None)
    plain, plain_faults, plain_digest = _probe("system")
    assert tuned is True and plain is False
    # what is left (about 150 here) is Python's own arenas, mapped apart from malloc
    assert tuned_faults < 300 and plain_faults > 4 * tuned_faults
    assert tuned_digest == plain_digest
