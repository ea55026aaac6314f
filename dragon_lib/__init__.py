"""dragon_lib: the bench-dragon path problem (2024 CUMCM Problem A), computed exactly.

One function per question, re-exported here:

* :func:`coil_in` (Q1): every handle's position and speed while coiling in;
* :func:`collision_stop` (Q2): the latest moment coiling in can go on without collision;
* :func:`min_pitch` (Q3): the smallest pitch with which the head reaches the U-turn disc;
* :func:`u_turn` (Q4): every handle through the S-shaped U-turn;
* :func:`max_head_speed` (Q5): the largest head speed with every handle at or below 2 m/s;

and :func:`dragon_lib.answers.solve`, all five at once, as data.

The map: two floors.

**The model** (this package's flat modules; numpy, scipy, sympy, and openpyxl for the
answer files) computes:

=================  ==========================================================================
``dragon``         the dragon as data (benches, boards, holes, spacings)
``symbolic``       the sympy derivations, the single source of every formula
``paths``          the spiral and the U-turn's path, by arc length
``chain``          every handle from the one ahead (nearest root of the chain constraint)
``kinematics``     speeds from the rigid-bench condition
``collision``      bench rectangles, the signed clearance, the broad phase
``coiling``        Q1 (:func:`coil_in`)
``stopping``       Q2 (:func:`collision_stop`)
``pitch``          Q3 (:func:`min_pitch`, :func:`path_clearance`)
``uturn``          Q4 (:func:`u_turn`, :func:`u_turn_clearance`, where the chain leaps)
``head_speed``     Q5 (:func:`max_head_speed`)
``answers``        the five answers as data, and the contest's answer files
``sensitivity``    how each answer moves with each parameter, its near misses and jumps
``contest``        the contest's parameters (named constants, the defaults everywhere),
                   its tables and its workbooks
``validation``     every parameter check, one message form (name, value, valid range)
``paper``,         the seed paper's model, method and tables, reproduced as published
``review``,
``limit_cycle``
``tables``         fixed-width and HTML tables of rounded numbers
``cli``            ``python -m dragon_lib``: parses and prints, nothing else
=================  ==========================================================================

**The drawing floor**, :mod:`dragon_lib.viz` (``pip install "dragon_lib[viz]"``: matplotlib and
ipywidgets), draws: one module per model module it draws (``viz.coiling``, ``viz.stopping``,
``viz.pitch``, ``viz.uturn``, ...), plus ``viz.style`` (one palette), ``viz.widgets`` (the one
explorer helper) and ``viz.export`` (the figures as files). The model never imports it:
``import dragon_lib`` needs neither matplotlib nor ipywidgets.

The chapters of *The Bench Dragon* book import this package; so do the tests and the
command line (``python -m dragon_lib --help``).
"""

from ._memory import keep_freed_memory
from .coiling import MAX_TURNS, Leap, Motion, centre_time, coil_in, first_leap
from .dragon import CONTEST_DRAGON, Dragon
from .head_speed import HeadSpeed, max_head_speed
from .paths import Spiral, UTurnPath
from .pitch import MinPitch, PathClearance, min_pitch, path_clearance
from .stopping import CollisionStop, collision_stop
from .uturn import UTurnClearance, u_turn, u_turn_clearance

_MALLOC_TUNED = keep_freed_memory()  # no page faults a warm call (see dragon_lib._memory)

__all__ = [
    "CONTEST_DRAGON",
    "MAX_TURNS",
    "CollisionStop",
    "Dragon",
    "HeadSpeed",
    "Leap",
    "MinPitch",
    "Motion",
    "PathClearance",
    "Spiral",
    "UTurnClearance",
    "UTurnPath",
    "centre_time",
    "coil_in",
    "collision_stop",
    "first_leap",
    "max_head_speed",
    "min_pitch",
    "path_clearance",
    "u_turn",
    "u_turn_clearance",
]
__version__ = "0.1.0"
