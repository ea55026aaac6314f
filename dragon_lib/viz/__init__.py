"""The book's figures, animations and widgets: the drawing floor above the model.

Each module mirrors the model module it draws (``viz.coiling`` draws
:mod:`dragon_lib.coiling`, ``viz.pitch`` draws :mod:`dragon_lib.pitch`, ...), plus
``style`` (one palette, one set of sizes), ``widgets`` (the one explorer helper every widget
is built with), ``animation`` (the one animation class) and ``export`` (the figures and
animations saved for slides). Figure functions only draw: every number they show comes from
a model function, computed and tested there. The model never imports this package, so
``import dragon_lib`` needs neither matplotlib nor ipywidgets; this package needs both
(``pip install "dragon_lib[viz]"``).

Use it as ``from dragon_lib import viz`` and then ``viz.coiling.plot_dragon_snapshots(...)``.
"""

import importlib

_MODULES = (
    "animation",
    "coiling",
    "collision",
    "dragon",
    "export",
    "head_speed",
    "limit_cycle",
    "paper",
    "pitch",
    "sensitivity",
    "stopping",
    "style",
    "symbolic",
    "uturn",
    "widgets",
)

__all__ = list(_MODULES)


def __getattr__(name: str):
    """``viz.pitch`` and the others are imported when first used (so that the command line
    can list the figures without importing matplotlib)."""
    if name in _MODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
