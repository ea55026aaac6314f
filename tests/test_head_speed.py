"""Question 5: the largest head speed, against a denser scan and the motion it allows."""

import pytest

from dragon_lib.head_speed import max_head_speed
from dragon_lib.paths import UTurnPath
from dragon_lib.uturn import tail_exit_arc_m, u_turn


def test_peak_head_speed_against_a_ten_times_denser_scan():
    result = max_head_speed()
    dense = max_head_speed(scan_step_m=0.01)
    assert result.peak_ratio == pytest.approx(dense.peak_ratio, rel=1e-12)
    assert result.peak_ratio >= dense.scan[1].max()  # no sample of the dense scan is higher
    assert result.speed_m_s == pytest.approx(2.0 / result.peak_ratio, rel=1e-15)
    # at that head speed the fastest handle moves at exactly the limit
    m = u_turn([result.t_s], head_speed=result.speed_m_s)
    assert m.speed.max() == pytest.approx(2.0, rel=1e-9)
    assert result.handles[0] == result.handle and len(result.handles) >= 1
    assert result.window_m[1] >= tail_exit_arc_m(UTurnPath())
