"""The paper's tables beside the computed values (dragon_lib.review)."""

import numpy as np
import pytest

import dragon_lib
from dragon_lib import paper
from dragon_lib.review import (
    PAPER_HANDLES,
    paper_points,
    paper_readings_table,
    paper_table1,
    paper_table2,
    paper_table3,
    paper_table3_rows,
)


def test_table1_pairs_printed_with_computed_speeds():
    table = paper_table1()
    motion = dragon_lib.coil_in(paper.PAPER_TIMES_S)
    assert table.columns[:2] == ("0 s paper", "0 s computed")
    assert table.rows == (
        "head (m/s)",
        "body 1 (m/s)",
        "body 101 (m/s)",
        "body 201 (m/s)",
        "tail (m/s)",
    )
    np.testing.assert_array_equal(table.values[1, 0::2], [1.00, 1.13, 1.26, 1.33])
    np.testing.assert_array_equal(table.values[4, 1::2], motion.speed[:, 223])
    # the paper's followers outrun the head; the computed ones never do
    assert np.all(table.values[1:, 1::2] < 1.0) and table.values[1, 6] > 1.3


def test_table2_pairs_printed_with_computed_positions():
    table = paper_table2()
    motion = dragon_lib.coil_in(paper.PAPER_TIMES_S)
    assert table.rows[0] == "head x (m)" and table.rows[-1] == "tail y (m)"
    np.testing.assert_array_equal(table.values[0, 0::2], [8.8, 4.802, -6.026, -10.521])
    np.testing.assert_array_equal(table.values[5, 1::2], motion.xy[:, PAPER_HANDLES["body 201"], 1])
    assert table.cells()[0][0] == "8.800" and table.cells()[0][1] == "8.800000"


def test_table3_rows():
    names, values = paper_table3_rows()
    assert names[0] == "head" and values.shape == (5, 3)
    assert values[0].tolist() == [-10.529, 5.306, 1.0]


def test_paper_points_are_the_printed_reading_and_computed_positions():
    points = paper_points(300.0)
    assert points.names == ("head", "body 101", "body 201", "tail")
    assert points.t_s == 300.0 and points.start_radius_m == paper.R0_M
    np.testing.assert_array_equal(points.printed[0], [-10.521, 5.310])
    np.testing.assert_array_equal(points.printed[3], paper.PAPER_TABLE2_POSITIONS["tail"][3])
    np.testing.assert_array_equal(
        points.reconstructed[3], paper.reconstructed_positions(300.0, 221)
    )
    motion = dragon_lib.coil_in([300.0])
    np.testing.assert_array_equal(points.motion.xy, motion.xy)
    np.testing.assert_array_equal(points.computed, motion.xy[0, [0, 101, 201, 223]])
    # the reading lands within a centimetre of every printed point, the computed dragon not
    assert np.hypot(*(points.reconstructed - points.printed).T).max() < 0.01
    assert np.hypot(*(points.computed - points.printed).T).min() > 1.0


def test_paper_points_only_at_the_printed_moments():
    with pytest.raises(ValueError, match=r"^t_s = 60.0 is invalid; valid: one of"):
        paper_points(60.0)
    with pytest.raises(ValueError, match=r"^name = 'body 1' is invalid; valid: one of"):
        paper_readings_table(300.0, "body 1")


@pytest.fixture(scope="module")
def stop(contest_stop):
    return contest_stop


def test_paper_table3_layout_and_values(stop):
    table = paper_table3()
    assert table.rows == ("head", "body 1", "body 101", "body 201", "tail")
    assert table.columns == (
        "x (m) paper",
        "x (m) computed",
        "y (m) paper",
        "y (m) computed",
        "v (m/s) paper",
        "v (m/s) computed",
    )
    printed = np.array([paper.PAPER_TABLE3[n] for n in table.rows])
    np.testing.assert_array_equal(table.values[:, 0::2], printed)
    computed = np.array(
        [[*stop.xy[PAPER_HANDLES[n]], stop.speed[PAPER_HANDLES[n]]] for n in table.rows]
    )
    np.testing.assert_array_equal(table.values[:, 1::2], computed)
    assert PAPER_HANDLES["tail"] == 223  # the tail's rear handle
    cells = table.cells()
    assert cells[0][:2] == ["-10.529", "1.209931"]
    assert cells[1][4:] == ["0.023", "0.991551"]
    assert "412.473838" in table.title
    # the printed followers crawl at 0.02-0.19 m/s; the computed ones move at ~0.97 m/s
    assert np.all(table.values[1:, 4] < 0.2) and np.all(table.values[1:, 5] > 0.97)
