"""Shared test configuration: hypothesis profiles and the path to the contest files."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))  # for tests/reference.py

settings.register_profile(
    "default", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("ci", parent=settings.get_profile("default"), derandomize=True)
settings.register_profile("thorough", parent=settings.get_profile("default"), max_examples=2000)
# CI is reproducible; `pytest --hypothesis-profile=thorough` searches far wider.
settings.load_profile("ci" if os.environ.get("CI") else "default")

# The contest's templates live beside the repository, in ../shared (CI has them there
# too); DRAGON_SHARED points elsewhere, e.g. for a clone in another folder.
SHARED = Path(os.environ.get("DRAGON_SHARED", Path(__file__).resolve().parents[2] / "shared"))


@pytest.fixture(autouse=True)
def _close_figures():
    """Close every matplotlib figure a test opened (only if pyplot is in use)."""
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")


@pytest.fixture(scope="session")
def contest_dir() -> Path:
    """The contest's reference files (``../shared/contest``), beside the repository."""
    path = SHARED / "contest"
    if not path.is_dir():
        message = (
            f"the contest's templates are missing: {path} (they are expected in ../shared "
            "beside the repository; set DRAGON_SHARED to the folder that holds contest/)"
        )
        if os.environ.get("CI"):
            pytest.fail(message)  # CI always has them: their absence is an error there
        pytest.skip(message)
    return path


@pytest.fixture
def browser(chromium):
    """The module's Chromium (its own ``chromium`` fixture: ``tests/test_browser.py``,
    ``tests/test_search.py``); the tabs a test opened are closed after it. An open tab
    keeps its page's timers and compositor running."""
    yield chromium
    chromium.close_pages()


# --- the contest's answers, computed once per test process --------------------------------
# Many modules read the same answer (Q2's stop, Q3's smallest pitch, Q5's peak, the
# sensitivities): one computation per process instead of one per module. Their arrays are
# made read-only, so a test that writes into a shared answer fails instead of changing it
# for the tests after it.


def _read_only(value, seen=None):
    import dataclasses

    import numpy as np

    seen = set() if seen is None else seen
    if id(value) in seen:
        return value
    seen.add(id(value))
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for field in dataclasses.fields(value):
            _read_only(getattr(value, field.name), seen)
    elif isinstance(value, (tuple, list)):
        for item in value:
            _read_only(item, seen)
    elif isinstance(value, dict):
        for item in value.values():
            _read_only(item, seen)
    return value


@pytest.fixture(scope="session")
def contest_stop():
    """``dragon_lib.collision_stop()``: Q2 at the contest's values."""
    import dragon_lib

    return _read_only(dragon_lib.collision_stop())


@pytest.fixture(scope="session")
def contest_min_pitch():
    """``dragon_lib.min_pitch()``: Q3 at the contest's values."""
    import dragon_lib

    return _read_only(dragon_lib.min_pitch())


@pytest.fixture(scope="session")
def contest_head_speed():
    """``dragon_lib.max_head_speed()``: Q5 at the contest's values."""
    import dragon_lib

    return _read_only(dragon_lib.max_head_speed())


@pytest.fixture(scope="session")
def contest_sensitivity():
    """``dragon_lib.sensitivity.sensitivity()``, by question."""
    from dragon_lib.sensitivity import sensitivity

    return _read_only({a.question: a for a in sensitivity()})
