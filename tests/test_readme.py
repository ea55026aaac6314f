"""The README's answers table says what the library computes (to the digits it prints)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import dragon_lib
from dragon_lib.answers import answers

README = Path(__file__).resolve().parents[1] / "README.md"


def _row(question: str) -> str:
    table = README.read_text(encoding="utf-8").split("## The answers", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in table.splitlines() if line.startswith(f"| {question} ")]
    assert len(rows) == 1, f"README: one row for {question} in 'The answers'"
    return rows[0]


def _bold(row: str) -> list[str]:
    return re.findall(r"\*\*([0-9.]+) (?:s|m|m/s)\*\*", row)


def _same(printed: str, value: float) -> None:
    decimals = len(printed.split(".")[1])
    assert printed == f"{value:.{decimals}f}", (
        f"README prints {printed}, the library gives {value!r}"
    )


@pytest.mark.slow
def test_readme_answers_table_matches_the_library():
    a = answers()
    (stop,) = _bold(_row("Q2"))
    _same(stop, a["stop_time_s"])
    contact = a["q2"]["contact"]
    assert contact["corner_bench"] == 0, "the README says the head bench's corner touches"
    assert f"{contact['corner']} corner touches body bench {contact['edge_bench']}" in _row("Q2")
    (pitch,) = _bold(_row("Q3"))
    _same(pitch, a["min_pitch_m"])
    q3 = _row("Q3")
    contact = a["q3"]["contact"]
    assert contact["corner_bench"] == 0
    assert f"{contact['corner']} corner touches body bench {contact['edge_bench']}" in q3
    assert f"{a['q3']['head_radius_m']:.4f} m from the centre" in q3
    assert f"{a['q3']['boundary_only_pitch_m']:.6f} m" in q3
    r1, r2, length = _bold(_row("Q4"))
    _same(r1, a["u_turn_radii_m"][0])
    _same(r2, a["u_turn_radii_m"][1])
    _same(length, a["u_turn_length_m"])
    (speed,) = _bold(_row("Q5"))
    _same(speed, a["max_head_speed_m_s"])
    handles = a["q5"]["handles"]
    assert f"body benches {handles[0]} to {handles[-1]}" in _row("Q5")


def test_readme_map_names_every_room():
    """ "What is where" lists every module of the model and of viz, so the map stays true."""
    section = README.read_text(encoding="utf-8").split("## What is where", 1)[1]
    section = section.split("\n## ", 1)[0]
    package = Path(dragon_lib.__file__).parent
    for folder in (package, package / "viz"):
        for path in folder.glob("*.py"):
            if path.stem.startswith("_"):
                continue
            assert f"`{path.stem}`" in section, f"README's map does not name {path}"
    # and the package docstring draws the same map
    for path in package.glob("*.py"):
        if not path.stem.startswith("_"):
            assert f"``{path.stem}``" in dragon_lib.__doc__, f"dragon_lib's docstring: {path.stem}"


def test_readme_leap_moment_is_the_librarys():
    text = README.read_text(encoding="utf-8")
    leap = dragon_lib.first_leap()
    assert f"(at the contest's pitch {leap.t:.3f} s, after the contact)" in text
    assert dragon_lib.collision_stop(0.625).outcome == "contact"  # the last contact, 12.5 mm
    assert dragon_lib.collision_stop(0.6375).outcome == "leap"  # apart: the first leap
    assert "(from a pitch of about 64 cm)" in text
