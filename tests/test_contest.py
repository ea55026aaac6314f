"""Answer workbooks against the contest's templates, and the summary tables."""

import numpy as np
import openpyxl
import pytest

import dragon_lib
from dragon_lib.answers import write_answer_files
from dragon_lib.contest import SUMMARY_TIMES_S, position_table, speed_table, write_motion_workbook
from dragon_lib.stopping import collision_stop
from dragon_lib.tables import rounded


def _layout(path):
    book = openpyxl.load_workbook(path, read_only=True)
    layout = {}
    for sheet in book.worksheets:
        rows = list(sheet.iter_rows(values_only=True))
        layout[sheet.title] = ([c for c in rows[0]], [r[0] for r in rows[1:]])
    return layout


@pytest.fixture(scope="module")
def result1(tmp_path_factory):
    out = tmp_path_factory.mktemp("export")
    paths, _ = write_answer_files(out)
    assert [p.name for p in paths] == ["result1.xlsx", "result2.xlsx", "result4.xlsx"]
    return out / "result1.xlsx"


@pytest.mark.slow
def test_result1_has_the_templates_layout(result1, contest_dir):
    ours, template = _layout(result1), _layout(contest_dir / "result1-template.xlsx")
    assert list(ours) == list(template) == ["位置", "速度"]
    for sheet in template:
        assert ours[sheet][0] == template[sheet][0]  # header row: None, '0 s', ..., '300 s'
        assert ours[sheet][1] == template[sheet][1]  # row labels
    assert len(template["位置"][1]) == 448 and len(template["速度"][1]) == 224


@pytest.mark.slow
def test_result1_values_are_the_rounded_motion(result1):
    motion = dragon_lib.coil_in(np.arange(301.0))
    book = openpyxl.load_workbook(result1, read_only=True)
    pos = np.array([r[1:] for r in book["位置"].iter_rows(min_row=2, values_only=True)], float)
    speed = np.array([r[1:] for r in book["速度"].iter_rows(min_row=2, values_only=True)], float)
    expected_pos = rounded(motion.xy, 6).transpose(1, 2, 0).reshape(448, 301)
    np.testing.assert_array_equal(pos, expected_pos)
    np.testing.assert_array_equal(speed, rounded(motion.speed, 6).T)
    assert pos[1, 0] == 0.0 and not np.signbit(pos[1, 0])  # head y at 0 s: not -0.0
    assert not np.any(np.signbit(pos) & (pos == 0))
    cell = openpyxl.load_workbook(result1)["位置"]["B2"]
    assert cell.number_format == "0.000000" and cell.value == 8.8


@pytest.mark.slow
def test_result2_has_the_templates_layout_and_the_stop_state(result1, contest_dir):
    result2 = result1.parent / "result2.xlsx"
    ours, template = _layout(result2), _layout(contest_dir / "result2-template.xlsx")
    assert list(ours) == list(template) == ["Sheet1"]
    assert ours["Sheet1"] == template["Sheet1"]  # header and the 224 row labels
    stop = collision_stop()
    rows = openpyxl.load_workbook(result2, read_only=True)["Sheet1"].iter_rows(
        min_row=2, values_only=True
    )
    values = np.array([r[1:] for r in rows], float)
    np.testing.assert_array_equal(values, rounded(np.column_stack([stop.xy, stop.speed]), 6))


@pytest.mark.slow
def test_result4_has_the_templates_layout_and_the_u_turn(result1, contest_dir):
    result4 = result1.parent / "result4.xlsx"
    ours, template = _layout(result4), _layout(contest_dir / "result4-template.xlsx")
    assert list(ours) == list(template) == ["位置", "速度"]
    for sheet in template:
        assert ours[sheet] == template[sheet]  # header '-100 s' ... '100 s' and row labels
    assert template["位置"][0][1] == "-100 s" and template["位置"][0][-1] == "100 s"
    motion = dragon_lib.u_turn(np.arange(-100.0, 101.0))
    book = openpyxl.load_workbook(result4, read_only=True)
    pos = np.array([r[1:] for r in book["位置"].iter_rows(min_row=2, values_only=True)], float)
    speed = np.array([r[1:] for r in book["速度"].iter_rows(min_row=2, values_only=True)], float)
    np.testing.assert_array_equal(pos, rounded(motion.xy, 6).transpose(1, 2, 0).reshape(448, 201))
    np.testing.assert_array_equal(speed, rounded(motion.speed, 6).T)


@pytest.mark.slow
def test_digits_option(tmp_path):
    write_answer_files(tmp_path, digits=9, duration_s=3)
    sheet = openpyxl.load_workbook(tmp_path / "result1.xlsx")["速度"]
    expected = rounded(dragon_lib.coil_in(np.arange(4.0)).speed, 9).T
    got = np.array([[c.value for c in row[1:]] for row in sheet.iter_rows(min_row=2)], float)
    np.testing.assert_array_equal(got, expected)
    assert sheet["B3"].number_format == "0.000000000"


def test_failed_save_leaves_no_file(tmp_path, monkeypatch):
    motion = dragon_lib.coil_in([0.0, 1.0])

    def broken_save(self, filename):
        with open(filename, "wb") as f:
            f.write(b"half a file")
        raise OSError("disk full")

    monkeypatch.setattr(openpyxl.Workbook, "save", broken_save)
    with pytest.raises(OSError, match="disk full"):
        write_motion_workbook(motion, tmp_path / "result1.xlsx")
    assert list(tmp_path.iterdir()) == []


def test_rounding_never_gives_negative_zero():
    values = rounded(np.array([-3.4e-14, -4e-7, 4e-7, -0.0, -1.2345675]), 6)
    assert not np.any(np.signbit(values[:4]))
    assert values[4] == -1.234568 or values[4] == -1.234567  # round-half-even of a binary float


def test_summary_tables_hold_the_motion():
    motion = dragon_lib.coil_in(SUMMARY_TIMES_S)
    pos, spd = position_table(motion), speed_table(motion)
    assert pos.columns == ("0 s", "60 s", "120 s", "180 s", "240 s", "300 s")
    assert pos.rows[:2] == ("head x (m)", "head y (m)") and pos.rows[-1] == "tail (rear) y (m)"
    np.testing.assert_array_equal(pos.values[2], motion.xy[:, 1, 0])  # body 1 x
    np.testing.assert_array_equal(spd.values[-1], motion.speed[:, 223])
    zh = speed_table(motion, language="zh")
    assert zh.rows[0] == "龙头 (m/s)" and zh.rows[-1] == "龙尾（后） (m/s)"
    assert "-0.000000" not in str(pos)
    assert "<table" in pos._repr_html_()


def test_text_table_prints_and_renders_its_cells():
    from dragon_lib.tables import TextTable

    t = TextTable("T", ("a", "bb"), (("x<y", "1"), ("长", "22")))
    assert str(t).splitlines() == ["T", "a    bb", "x<y  1 ", "长   22"]  # 长 takes two columns
    html = t._repr_html_()
    assert "<td>x&lt;y</td>" in html and "<caption>T</caption>" in html and html.count("<tr>") == 3
    with pytest.raises(ValueError, match="cells is invalid; valid range: rows of 2 cells"):
        TextTable("T", ("a", "b"), (("only one",),))
