"""dragon_lib: the bench-dragon path problem (2024 CUMCM Problem A), computed exactly.

One function per question answered so far:

* :func:`coil_in` (Q1): every handle's position and speed while coiling in;
* :func:`collision_stop` (Q2): the latest moment coiling in can go on without collision;
* :func:`min_pitch` (Q3): the smallest pitch with which the head reaches the U-turn disc;
* :func:`u_turn` (Q4): every handle through the S-shaped U-turn;
* :func:`max_head_speed` (Q5): the largest head speed with every handle at or below 2 m/s.

The chapters of *The Bench Dragon* book import this package; so do the tests and the
command line (``python -m dragon_lib --help``).
"""

from .coiling import MAX_TURNS, Motion, centre_time, coil_in
from .dragon import CONTEST_DRAGON, Dragon
from .head_speed import HeadSpeed, max_head_speed
from .paths import Spiral, UTurnPath
from .pitch import MinPitch, PathClearance, min_pitch, path_clearance
from .stopping import CollisionStop, collision_stop
from .uturn import UTurnClearance, u_turn, u_turn_clearance

__all__ = [
    "CONTEST_DRAGON",
    "MAX_TURNS",
    "CollisionStop",
    "Dragon",
    "HeadSpeed",
    "MinPitch",
    "Motion",
    "PathClearance",
    "Spiral",
    "UTurnClearance",
    "UTurnPath",
    "centre_time",
    "coil_in",
    "collision_stop",
    "max_head_speed",
    "min_pitch",
    "path_clearance",
    "u_turn",
    "u_turn_clearance",
]
__version__ = "0.1.0"
