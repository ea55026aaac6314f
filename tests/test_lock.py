"""requirements.lock pins every package the set-up installs, with hashes, and agrees with
the requirements by role (requirements.txt -> requirements/*.txt) and with the library's
own dependencies (pyproject.toml)."""

from __future__ import annotations

import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements.lock"
ROLES = ("core", "viz", "book", "tests", "lab")


def _name(text: str) -> str:
    return re.sub(r"[-_.]+", "-", text).lower()


def _pins(path: Path) -> dict[str, str]:
    """name -> version of every ``name==version`` line of a requirements file."""
    pins = {}
    for line in path.read_text().splitlines():
        m = re.match(r"^([A-Za-z0-9._-]+)==([^\s;#\\]+)", line)
        if m:
            pins[_name(m.group(1))] = m.group(2)
    return pins


def _locked() -> dict[str, list[tuple[str, str, list[str]]]]:
    """name -> [(version, environment marker, hashes)] of requirements.lock."""
    entries: dict[str, list] = {}
    for block in re.split(r"\n(?=[A-Za-z0-9])", LOCK.read_text()):
        m = re.match(r"^([A-Za-z0-9._-]+)==([^\s;\\]+)\s*(?:;\s*([^\\\n]+?))?\s*\\?\n", block)
        if m:
            hashes = re.findall(r"--hash=sha256:([0-9a-f]{64})", block)
            entries.setdefault(_name(m.group(1)), []).append(
                (m.group(2), (m.group(3) or "").strip(), hashes)
            )
    return entries


def test_requirements_txt_is_the_roles():
    lines = [ln for ln in (ROOT / "requirements.txt").read_text().splitlines() if ln.strip()]
    included = [ln.split()[1] for ln in lines if ln.startswith("-r ")]
    assert included == [f"requirements/{role}.txt" for role in ROLES]
    assert all(ln.startswith(("#", "-r ")) for ln in lines), "pins live in requirements/"


def test_every_locked_package_is_pinned_with_hashes():
    locked = _locked()
    assert len(locked) > 100, "the lock holds the transitive packages too"
    for name, versions in locked.items():
        for version, _, hashes in versions:
            assert hashes, f"{name}=={version} has no hash"


def test_every_direct_requirement_is_locked_at_its_version():
    locked = _locked()
    for role in ROLES:
        for name, version in _pins(ROOT / "requirements" / f"{role}.txt").items():
            assert name in locked, f"{name} ({role}) is not in requirements.lock"
            assert version in [v for v, _, _ in locked[name]], (
                f"requirements/{role}.txt pins {name}=={version}, the lock has "
                f"{[v for v, _, _ in locked[name]]}: renew the lock (see requirements.txt)"
            )


def test_the_core_and_viz_roles_satisfy_the_librarys_dependencies():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    core = _pins(ROOT / "requirements" / "core.txt")
    viz = _pins(ROOT / "requirements" / "viz.txt")
    for spec, pins in [(d, core) for d in project["dependencies"]] + [
        (d, viz) for d in project["optional-dependencies"]["viz"]
    ]:
        name = _name(re.match(r"[A-Za-z0-9._-]+", spec).group(0))
        assert name in pins, f"pyproject.toml needs {spec}; its role file does not pin it"


def test_the_environment_is_the_lock():
    """The packages installed here are the locked ones (scripts/run installs the lock)."""
    if not sys.prefix.startswith(str(ROOT)):
        pytest.skip(f"not the project's own environment ({sys.prefix})")
    from packaging.markers import Marker

    wrong = []
    for name, versions in _locked().items():
        wanted = [v for v, marker, _ in versions if not marker or Marker(marker).evaluate()]
        if not wanted:
            continue  # another platform's package (pywinpty, appnope, ...)
        try:
            found = metadata.version(name)
        except metadata.PackageNotFoundError:
            wrong.append(f"{name}: not installed (locked {wanted})")
            continue
        if found not in wanted:
            wrong.append(f"{name}: {found} installed, {wanted} locked")
    assert not wrong, "; ".join(wrong)
