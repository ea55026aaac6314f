"""The paper's tables beside the computed values (dragon_lib.review)."""

import numpy as np

import dragon_lib
from dragon_lib import paper
from dragon_lib.review import PAPER_HANDLES, paper_table1, paper_table2, paper_table3_rows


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
