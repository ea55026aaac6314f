"""The sympy derivations against independent numerics (quadrature, vectors, mpmath)."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from dragon_lib.symbolic import spiral_expressions, spiral_functions

from reference import point, unit_tangent

E = spiral_expressions()
F = spiral_functions()
thetas = st.floats(0.0, 300.0)
pitches = st.floats(0.05, 5.0)


def test_expressions_have_the_textbook_form():
    th, b = E.theta, E.b
    assert sp.simplify(E.ds_dtheta - b * sp.sqrt(1 + th**2)) == 0
    assert sp.simplify(E.s - b / 2 * (th * sp.sqrt(1 + th**2) + sp.asinh(th))) == 0
    assert sp.simplify(sp.diff(E.s, th) - E.ds_dtheta) == 0
    assert E.s.subs(th, 0) == 0


@given(thetas, pitches)
def test_arc_length_matches_quadrature(theta, pitch):
    b = pitch / (2 * math.pi)
    value, _ = quad(
        lambda u: b * math.hypot(u, 1.0), 0.0, theta, epsabs=1e-13, epsrel=1e-13, limit=200
    )
    assert F.s(theta, b) == pytest.approx(value, rel=1e-12, abs=1e-13)


@given(thetas, st.floats(1e-6, 2 * math.pi), pitches, st.floats(0.1, 5.0))
def test_chord_constraint_matches_vector_distance(theta1, delta, pitch, d):
    b = pitch / (2 * math.pi)
    chord = np.linalg.norm(point(theta1 + delta, b) - point(theta1, b))
    scale = (b * (theta1 + delta)) ** 2 + d * d
    assert F.F(theta1, delta, b, d) == pytest.approx(chord**2 - d * d, abs=1e-13 * scale)


@given(st.floats(0.0, 200.0), st.floats(1e-3, 3.0), pitches, st.floats(0.1, 5.0))
def test_derivative_of_constraint_matches_high_precision_difference(theta1, delta, pitch, d):
    b = pitch / (2 * math.pi)
    with mpmath.workdps(40):

        def g(x):
            return b**2 * (x**2 + 4 * theta1 * (theta1 + x) * mpmath.sin(x / 2) ** 2) - d**2

        expected = float(mpmath.diff(g, mpmath.mpf(delta)))
    value, slope = F.F_and_dF(theta1, delta, b, d)
    assert slope == pytest.approx(expected, rel=1e-12, abs=1e-13 * b * b * (1 + theta1) ** 2)
    assert value == pytest.approx(F.F(theta1, delta, b, d), rel=1e-15, abs=1e-15 * d * d)


@given(st.floats(1.0, 200.0), st.floats(1e-3, 3.0))
def test_speed_ratio_matches_rigid_bench_vectors(theta1, delta):
    """Equal velocity components along the bench, computed with plain vectors."""
    theta2 = theta1 + delta
    b = 1.0  # the ratio does not depend on b
    e = point(theta1, b) - point(theta2, b)
    e /= np.linalg.norm(e)
    ratio = float(unit_tangent(theta1) @ e) / float(unit_tangent(theta2) @ e)
    assert F.speed_ratio(theta1, theta2) == pytest.approx(ratio, rel=1e-10)


def test_lambdified_functions_evaluate_the_expressions():
    rng = np.random.default_rng(1)
    for _ in range(20):
        th1, delta, b, d = (
            rng.uniform(0, 100),
            rng.uniform(0, 3),
            rng.uniform(0.01, 1),
            rng.uniform(0.1, 3),
        )
        subs = {E.theta1: th1, E.delta: delta, E.b: b, E.d: d, E.theta: th1, E.theta2: th1 + delta}
        assert F.s(th1, b) == pytest.approx(float(E.s.evalf(30, subs=subs)), rel=1e-14)
        assert F.F(th1, delta, b, d) == pytest.approx(
            float(E.F.evalf(30, subs=subs)), rel=1e-11, abs=1e-12
        )
        assert F.speed_ratio(th1, th1 + delta) == pytest.approx(
            float(E.speed_ratio.evalf(30, subs=subs)), rel=1e-11
        )
