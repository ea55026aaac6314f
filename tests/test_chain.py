"""The roots of the chain constraint (dragon_lib.chain.chord_roots, spiral_chord) against
plain vectors and the chain solver."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dragon_lib import CONTEST_DRAGON, Spiral
from dragon_lib.chain import chord_roots, spiral_chain, spiral_chord

B = Spiral(0.55).b
THETA0 = 32 * math.pi
D_HEAD, D_BODY = CONTEST_DRAGON.spacings_m[:2]


def _chord(theta1, theta2, b):
    p1 = b * theta1 * np.array([math.cos(theta1), math.sin(theta1)])
    p2 = b * theta2 * np.array([math.cos(theta2), math.sin(theta2)])
    return float(np.linalg.norm(p2 - p1))


def test_chord_roots_are_at_the_spacing_and_the_first_is_the_chains():
    roots = chord_roots(THETA0, B, D_HEAD, 12 * math.pi)
    assert np.all(np.diff(roots) > 0) and roots[0] > 0
    for delta in roots:
        assert _chord(THETA0, THETA0 + delta, B) == pytest.approx(D_HEAD, abs=1e-12)
    # one nearest root plus two near each of the first floor(d / p) turns
    assert roots.size == 1 + 2 * int(D_HEAD // 0.55)
    chain_step = spiral_chain(np.array([THETA0]), B, np.array([D_HEAD]))[0][0, 1] - THETA0
    assert roots[0] == pytest.approx(chain_step, abs=1e-12)


@given(st.floats(0.0, 150.0), st.floats(0.1, 3.0), st.floats(0.2, 2.0))
def test_nearest_root_matches_the_chain_solver(theta1, d, pitch):
    b = Spiral(pitch).b
    # by r2 - r1 >= d, i.e. delta >= d / b, the point is surely farther than d
    roots = chord_roots(theta1, b, d, d / b + 2 * math.pi)
    chain_step = spiral_chain(np.array([theta1]), b, np.array([d]))[0][0, 1] - theta1
    assert roots.size >= 1
    assert roots[0] == pytest.approx(chain_step, abs=1e-9)


@given(st.floats(0.0, 200.0), st.floats(0.0, 4 * math.pi), st.floats(0.05, 5.0))
def test_spiral_chord_is_the_vector_distance(theta1, delta, pitch):
    b = Spiral(pitch).b
    expected = _chord(theta1, theta1 + delta, b)
    scale = b * (theta1 + delta) + 1.0
    assert float(spiral_chord(theta1, np.array(delta), b)) == pytest.approx(
        expected, abs=1e-12 * scale
    )


def test_spiral_chord_broadcasts_and_starts_at_zero():
    delta = np.linspace(0.0, 2 * math.pi, 5)
    chord = spiral_chord(THETA0, delta, B)
    assert chord.shape == (5,) and chord[0] == 0.0
    # after one turn the point is on the same ray, one pitch further out
    assert chord[-1] == pytest.approx(0.55, rel=1e-12)


def test_near_the_centre_the_first_root_is_beyond_half_a_turn():
    theta1 = 1.0  # r = 0.09 m: a body bench spans more than half a turn
    assert B * (2 * theta1 + math.pi) < D_BODY  # F(pi) < 0
    roots = chord_roots(theta1, B, D_BODY, 8 * math.pi)
    assert roots[0] > math.pi
    chain_step = spiral_chain(np.array([theta1]), B, np.array([D_BODY]))[0][0, 1] - theta1
    assert roots[0] == pytest.approx(chain_step, abs=1e-9)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((-1.0, B, D_HEAD, 1.0), "theta1 = -1.0 rad is invalid; valid range: theta1 >= 0"),
        ((1.0, 0.0, D_HEAD, 1.0), "b = 0.0 m/rad is invalid; valid range: b > 0"),
        ((1.0, B, math.nan, 1.0), "d = nan m is invalid"),
        ((1.0, B, D_HEAD, -2.0), "delta_max = -2.0 rad is invalid"),
    ],
)
def test_chord_roots_checks_its_parameters(args, message):
    with pytest.raises(ValueError, match=message):
        chord_roots(*args)
    if args[1] <= 0:
        with pytest.raises(ValueError, match=message):
            spiral_chord(args[0], np.array([0.1]), args[1])
