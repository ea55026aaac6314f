"""dragon_lib: the bench-dragon path problem (2024 CUMCM Problem A), computed exactly.

One function per question answered so far:

* :func:`coil_in` (Q1): every handle's position and speed while coiling in;
* :func:`collision_stop` (Q2): the latest moment coiling in can go on without collision;
* :func:`min_pitch` (Q3): the smallest pitch with which the head reaches the U-turn disc.

The chapters of *The Bench Dragon* book import this package; so do the tests and the
command line (``python -m dragon_lib --help``).
"""

from .coiling import MAX_TURNS, Motion, centre_time, coil_in
from .dragon import CONTEST_DRAGON, Dragon
from .paths import Spiral
from .pitch import MinPitch, PathClearance, min_pitch, path_clearance
from .stopping import CollisionStop, collision_stop

__all__ = [
    "CONTEST_DRAGON",
    "MAX_TURNS",
    "CollisionStop",
    "Dragon",
    "MinPitch",
    "Motion",
    "PathClearance",
    "Spiral",
    "centre_time",
    "coil_in",
    "collision_stop",
    "min_pitch",
    "path_clearance",
]
__version__ = "0.1.0"
