"""dragon_lib.validation: one rule and one message form for every parameter."""

import numpy as np
import pytest

from dragon_lib.validation import (
    MAX_PITCH_M,
    check_array,
    check_choice,
    check_choices,
    check_integer,
    check_number,
    check_output_files,
    check_pitch,
    check_positive,
    check_start_turn,
)


@pytest.mark.parametrize("value", [1, 0.5, np.float64(2.5), np.int64(3), 1e-300])
def test_a_positive_real_is_returned_as_a_float(value):
    out = check_positive("pitch", value, "m")
    assert out == float(value) and type(out) is float


@pytest.mark.parametrize(
    "value, shown",
    [
        (0, "0"),
        (-0.55, "-0.55"),
        (float("nan"), "nan"),
        (float("inf"), "inf"),
        (np.float64(-1.0), "-1.0"),  # a numpy scalar is shown as its number
        (True, "True"),  # a bool is not a number here
        ("0.55", "'0.55'"),  # nor is a string
        (None, "None"),
    ],
)
def test_a_bad_value_is_named_shown_as_passed_with_its_range(value, shown):
    with pytest.raises(ValueError) as error:
        check_positive("pitch", value, "m")
    assert str(error.value) == f"pitch = {shown} m is invalid; valid range: pitch > 0 (finite)"


def test_ranges_open_and_closed():
    assert check_number("x", 0.0, low=0.0) == 0.0
    with pytest.raises(ValueError, match=r"^x = 0.0 is invalid; valid range: x > 0 \(finite\)$"):
        check_number("x", 0.0, low=0.0, low_open=True)
    assert check_number("k", 1, low=0, high=1) == 1.0
    with pytest.raises(ValueError, match=r"valid range: 0 <= k < 1 \(finite\)$"):
        check_number("k", 1, low=0, high=1, high_open=True)
    assert check_start_turn(1000) == 1000.0
    with pytest.raises(ValueError, match=r"^start_turn = 1000.5 turns is invalid"):
        check_start_turn(1000.5)
    assert check_pitch(MAX_PITCH_M) == MAX_PITCH_M
    with pytest.raises(ValueError, match=r"^pitch = 1e\+50 m is invalid; valid range: 0 < pitch"):
        check_pitch(1e50)


def test_integers_choices_and_arrays():
    assert check_integer("digits", np.int64(6), low=0, high=15) == 6
    for bad in (2.0, True, 16, -1):
        with pytest.raises(ValueError, match=r"valid range: integer 0 <= digits <= 15$"):
            check_integer("digits", bad, low=0, high=15)
    assert check_choice("reading", "inward", ("published", "inward")) == "inward"
    with pytest.raises(ValueError, match=r"^rule = 'x' is invalid; valid: one of"):
        check_choice("rule", "x", ("published", "corrected"))
    assert check_choices("formats", "png", ("png", "svg")) == ["png"]
    with pytest.raises(ValueError, match=r"^formats = \['pdf'\] is invalid; valid: one or more"):
        check_choices("formats", ["pdf"], ("png", "svg"))
    with pytest.raises(ValueError, match="one or more"):
        check_choices("formats", [], ("png", "svg"))
    t = check_array("times", [0, 1, 2], "s", "t <= 2 s", lambda t: t <= 2, ndim=1)
    assert t.dtype == float and t.tolist() == [0.0, 1.0, 2.0]
    assert check_array("times", 3.0, "s", "finite", ndim=1).shape == (1,)
    with pytest.raises(ValueError, match=r"^times = 5.0 s is invalid; valid range: t <= 2 s$"):
        check_array("times", [0, 5, 9], "s", "t <= 2 s", lambda t: t <= 2)
    with pytest.raises(ValueError, match=r"^times = nan s is invalid"):
        check_array("times", [0, np.nan], "s", "t <= 2 s", lambda t: t <= 2)
    with pytest.raises(ValueError, match=r"^times.shape = \(1, 2\) is invalid; valid range: \(\)"):
        check_array("times", [[0, 1]], "s", "finite", ndim=1)


def test_output_files_are_checked_before_anything_is_written(tmp_path):
    check_output_files(tmp_path, ["a.xlsx", "b.xlsx"])  # absent files are fine
    (tmp_path / "b.xlsx").mkdir()
    with pytest.raises(ValueError, match=r"^output file = '.*b.xlsx' cannot be written: Is a dir"):
        check_output_files(tmp_path, ["a.xlsx", "b.xlsx"])
    assert not (tmp_path / "a.xlsx").exists()
