"""dragon_lib: the bench-dragon path problem (2024 CUMCM Problem A), computed exactly.

The chapters of *The Bench Dragon* book import this package; so do the tests and the
command line (``python -m dragon_lib --help``).
"""

from .coiling import Motion, centre_time, coil_in
from .dragon import CONTEST_DRAGON, Dragon
from .paths import Spiral

__all__ = ["CONTEST_DRAGON", "Dragon", "Motion", "Spiral", "centre_time", "coil_in"]
__version__ = "0.1.0"
