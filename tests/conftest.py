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
