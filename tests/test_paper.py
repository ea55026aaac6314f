"""Pins what the seed paper's Q1 equations produce, and how far that is from its tables.

Findings are documented in notes/paper_q1_forensics.md.
"""

from __future__ import annotations

import numpy as np
import pytest

import dragon_lib.paper as paper

T = np.array(paper.PAPER_TIMES_S)
B, TH0 = paper.B_M, paper.THETA0_RAD
HALF_DIGIT = 0.0005 + 1e-9  # printed positions have 3 decimals
HALF_CENT = 0.005 + 1e-9  # printed speeds have 2 decimals


def table2(row: str) -> np.ndarray:
    return np.array(paper.PAPER_TABLE2_POSITIONS[row])


def spiral_offset(xy: np.ndarray) -> np.ndarray:
    """Signed radial distance, m, of points from the spiral r = b*theta (nearest turn)."""
    r = np.hypot(xy[..., 0], xy[..., 1])
    phi = np.mod(np.arctan2(xy[..., 1], xy[..., 0]), 2 * np.pi)
    return r - B * (phi + 2 * np.pi * np.round((r / B - phi) / (2 * np.pi)))


# ---------------------------------------------------------------- initial radius r0
def test_r0_printed_is_not_b_theta0():
    assert paper.R0_M == pytest.approx(8.8, abs=1e-12)  # 16 * 0.55 m
    assert abs(paper.PAPER_R0_CM - 100 * paper.R0_M) == pytest.approx(17.65, abs=1e-9)


def test_r0_printed_is_rounded_b_times_theta0_with_two_digits_swapped():
    rounded = round(paper.PAPER_B_CM * TH0, 2)  # eq (7)'s b = 8.75 cm/rad
    assert rounded == 879.65
    swapped = "879.65"[0] + "879.65"[2] + "879.65"[1] + "879.65"[3:]  # swap 2nd, 3rd digits
    assert swapped == f"{paper.PAPER_R0_CM:.2f}"


def test_no_simple_b_theta_reading_gives_897_65():
    for b_cm in (8.75, 100 * B, 8.7535):
        for theta in (TH0, 32 * 3.14, 32 * 3.1416, 16 * np.pi, 2 * np.pi * 16.5):
            assert abs(b_cm * theta - 897.65) > 0.5


# ---------------------------------------------------------------- eq (3) and eq (4)
def test_eq3_literal_gives_sqrt_t():
    assert paper.paper_head_arc_length(300.0) == pytest.approx(np.sqrt(300), rel=1e-15)
    assert paper.paper_head_arc_length(300.0) == pytest.approx(17.3205, abs=1e-4)
    assert paper.paper_head_arc_length(300.0, sqrt_time=False) == 300.0


def test_eq4_exact_root_satisfies_eq4():
    for sqrt_time in (True, False):
        t = np.array([0.0, 60.0, 120.0, 200.0])
        th = paper.paper_head_theta(t, sqrt_time=sqrt_time)
        s = paper.paper_head_arc_length(t, sqrt_time=sqrt_time)
        np.testing.assert_allclose(th, TH0 - s / (B * th), rtol=0, atol=1e-12)


def test_eq4_literal_head_barely_moves_in_five_minutes():
    r = B * paper.paper_head_theta(T)
    np.testing.assert_allclose(r, [8.8, 8.6897, 8.6431, 8.6242], atol=5e-5)


def test_eq4_has_no_real_root_after_221_m():
    assert paper.paper_eq4_max_arc_length() == pytest.approx(221.168, abs=1e-3)
    th = paper.paper_head_theta(T, sqrt_time=False)
    assert th[1] == pytest.approx(84.2617, abs=1e-4)  # r = 7.376 m at 120 s
    assert np.isnan(th[2]) and np.isnan(th[3])  # no solution at 240 s and 300 s


def test_consistent_units_do_not_matter_mixed_units_do():
    m = paper.paper_head_theta(T, v=1.0, b=B)
    cm = paper.paper_head_theta(T, v=100.0, b=100 * B)
    np.testing.assert_allclose(m, cm, rtol=1e-14)
    mixed = paper.paper_head_theta(T, v=1.0, b=100 * B)  # v in m/s, b in cm/rad
    assert abs(mixed[-1] - TH0) < 0.02  # the head hardly leaves its start


# ---------------------------------------------------------------- eqs (10)-(13)
def test_eq10_uses_board_lengths():
    np.testing.assert_allclose(
        paper.paper_body_offsets([0, 1, 2, 101, 201, 223]),
        [0, 3.41, 5.61, 223.41, 443.41, 491.81],
        atol=1e-12,
    )
    assert paper.paper_body_offsets(223) == pytest.approx(4.9181e2)  # eq (8): 49181 cm


def test_eq12_13_make_radius_fall_one_for_one_with_arc_length():
    t, n = np.meshgrid(T, [0, 1, 101, 201, 223])
    r, _ = paper.paper_handle_polar(t, n, sqrt_time=False)
    s_i = paper.paper_head_arc_length(t, sqrt_time=False) - paper.paper_body_offsets(n)
    np.testing.assert_allclose(r, paper.R0_M - s_i, atol=1e-9)


def test_eq12_head_radius_at_300_s():
    r_sqrt, _ = paper.paper_handle_polar(300.0, 0)
    r_lin, _ = paper.paper_handle_polar(300.0, 0, sqrt_time=False)
    assert r_sqrt == pytest.approx(8.8 - np.sqrt(300), abs=1e-12)  # -8.52 m
    assert r_lin == pytest.approx(-291.2, abs=1e-9)


def test_eq12_puts_bodies_far_outside_at_t0():
    r, _ = paper.paper_handle_polar(0.0, np.array([101, 201, 223]))
    np.testing.assert_allclose(r, [232.21, 452.21, 500.61], atol=1e-9)
    printed = np.hypot(*table2("body 101")[0])
    assert printed == pytest.approx(6.595, abs=1e-3)


def test_no_literal_reading_reproduces_table2():
    for sqrt_time in (True, False):
        for v, b in ((1.0, B), (1.0, 100 * B)):
            for clockwise in (False, True):
                r, th = paper.paper_handle_polar(T, 101, v=v, b=b, sqrt_time=sqrt_time)
                xy = paper.paper_positions(B * th, th, clockwise=clockwise)
                assert np.abs(xy - table2("body 101")).max() > 1.0


# ---------------------------------------------------------------- eqs (14)-(15)
def test_eq14_radial_speed_is_a_constant_0_159():
    assert paper.paper_speeds(0.0, 0.0) == pytest.approx(1 / (2 * np.pi), rel=1e-15)


def test_eq14_15_on_eq12_head_give_100_m_per_s():
    r, th = paper.paper_handle_polar(0.0, 0, sqrt_time=False)
    speed = paper.paper_speeds(r, -1.0 / B)  # d(theta)/dt = -v/b from eq (12)
    assert speed == pytest.approx(np.hypot(1 / (2 * np.pi), TH0), rel=1e-12)  # 100.5 m/s


def test_eq14_15_on_eq4_head_is_not_1():
    th = paper.paper_head_theta(0.0, sqrt_time=False)
    w = -1.0 / (B * (2 * th - TH0))  # implicit derivative of eq (4), s = v*t
    assert paper.paper_speeds(B * th, w) == pytest.approx(1.0126, abs=1e-4)


# ---------------------------------------------------------------- the reconstructed reading
def test_printed_points_are_off_the_spiral_by_up_to_9_mm():
    pts = np.concatenate([table2(k) for k in paper.PAPER_TABLE2_POSITIONS])
    off = np.abs(spiral_offset(pts))
    assert off.max() == pytest.approx(0.00855, abs=1e-4)
    assert np.sum(off > 0.001) == 10  # rounding alone allows < 0.7 mm


def test_reconstructed_reading_within_9_mm_of_table2_but_not_to_printed_digits():
    worst, matched = 0.0, 0
    for row in paper.PAPER_TABLE2_POSITIONS:
        err = np.abs(paper.reconstructed_positions(T, paper.PAPER_ROW_INDEX[row]) - table2(row))
        if row == "head":
            err = err[1:]  # 8.8 (1 decimal) and the unexplained y = 0.003 at 0 s
        worst, matched = max(worst, err.max()), matched + np.sum(err <= HALF_DIGIT)
    assert 0.008 < worst < 0.009
    assert matched == 4  # of 30 three-decimal numbers


def test_reconstructed_head_moves_out_counter_clockwise():
    xy = paper.reconstructed_positions(T, 0)
    np.testing.assert_allclose(np.hypot(*xy.T), np.hypot(*table2("head").T), atol=0.003)
    assert np.hypot(*xy[-1]) == pytest.approx(11.784, abs=1e-3)  # > 8.8 m start


@pytest.mark.parametrize("row", ["body 101", "body 201", "tail"])
def test_offsets_are_2_20_n_m_not_eq10(row):
    n = paper.PAPER_ROW_INDEX[row]

    def worst(offset_m: float) -> float:  # theta_head - offset / r_head(t)
        theta = paper.reconstructed_theta(T, 1, board=offset_m)
        return np.abs(paper.paper_positions(B * theta, theta) - table2(row)).max()

    assert worst(2.20 * n) < 0.009
    assert worst(float(paper.paper_body_offsets(n))) > 0.5  # eq (10): 1.21 m further
    assert min(worst(2.20 * (n - 1)), worst(2.20 * (n + 1))) > 1.0
    assert worst(1.65 * n + 1.21) > 10.0  # the hole spacings 2.86, 1.65 m


def test_tail_row_is_n_221():
    errs = {
        n: np.abs(paper.reconstructed_positions(T, n) - table2("tail")).max()
        for n in (220, 221, 222, 223)
    }
    assert min(errs, key=errs.get) == 221 and errs[221] < 0.007 and errs[223] > 1.0


def test_table3_positions_are_the_300_s_state_again():
    for row, (x, y, _) in paper.PAPER_TABLE3.items():
        xy = paper.reconstructed_positions(300.0, paper.PAPER_ROW_INDEX[row])
        assert np.abs(xy - (x, y)).max() < 0.005
        if row in paper.PAPER_TABLE2_POSITIONS:
            assert np.abs(table2(row)[-1] - (x, y)).max() <= 0.008 + 1e-9


def test_reconstructed_speeds_are_close_to_table1_but_systematically_high():
    resid = np.array(
        [
            paper.reconstructed_speeds(T, paper.PAPER_ROW_INDEX[row])
            - np.array(paper.PAPER_TABLE1_SPEEDS[row])
            for row in ("body 1", "body 101", "body 201", "tail")
        ]
    )
    assert resid.max() == pytest.approx(0.0126, abs=1e-4)
    assert resid.min() > -1e-4  # never below the printed value
    assert np.sum(np.abs(resid) <= HALF_CENT) == 4  # of 16 two-decimal numbers


def test_reconstructed_head_speed_is_not_the_printed_1():
    v = paper.reconstructed_speeds(T, 0)
    np.testing.assert_allclose(v, [1.0000, 1.1357, 1.2713, 1.3391], atol=1e-4)


def test_eq14_literal_speeds_are_further_from_table1():
    for row in ("body 1", "body 101", "body 201", "tail"):
        n = paper.PAPER_ROW_INDEX[row]
        th = paper.reconstructed_theta(T, n)
        w = (paper.reconstructed_speeds(T, n)) / np.hypot(B * th, B)
        resid = paper.paper_speeds(B * th, w) - np.array(paper.PAPER_TABLE1_SPEEDS[row])
        assert resid.min() > 0.012


def test_reconstructed_speed_matches_finite_difference():
    t, n, h = np.array([1.0, 150.0, 299.0]), 137, 1e-4
    fd = np.linalg.norm(
        paper.reconstructed_positions(t + h, n) - paper.reconstructed_positions(t - h, n), axis=-1
    ) / (2 * h)
    np.testing.assert_allclose(paper.reconstructed_speeds(t, n), fd, rtol=1e-7)


# ---------------------------------------------------------------- input validation
@pytest.mark.parametrize("func", [paper.paper_head_arc_length, paper.paper_head_theta])
def test_negative_time_raises(func):
    with pytest.raises(ValueError, match=r"t_s = -1.0 s is invalid; valid range: t_s >= 0"):
        func(np.array([0.0, -1.0]))


def test_bad_index_and_radial_mode_raise():
    with pytest.raises(ValueError, match="n = 1.5"):
        paper.paper_body_offsets(1.5)
    with pytest.raises(ValueError, match="n = -1"):
        paper.reconstructed_theta(0.0, -1)
    with pytest.raises(ValueError, match="radial = 'x'"):
        paper.paper_speeds(1.0, 1.0, radial="x")


def test_correct_model_head_is_inside_at_300_s_paper_head_outside():
    def arc(th):  # exact arc length of r = b*theta from the centre, m
        return B / 2 * (th * np.sqrt(1 + th * th) + np.arcsinh(th))

    lo, hi = 0.0, TH0
    for _ in range(200):  # bisection for arc(TH0) - arc(theta) = 300 m
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if arc(TH0) - arc(mid) > 300.0 else (lo, mid)
    assert B * lo == pytest.approx(4.992315, abs=1e-6)  # the correct head radius
    assert np.hypot(*table2("head")[-1]) == pytest.approx(11.785, abs=1e-3)
