"""The sympy derivations against independent numerics (quadrature, vectors, mpmath), the
two computations of chapter "Deriving the formulas" that live beside them (the Newton
iterates inverting the arc length, the cancellation errors of the chord), and the source of
the lambdified functions kept on disk (the same as a fresh derivation's, rebuilt when stale)."""

import json
import math
import os
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from dragon_lib import Spiral, symbolic
from dragon_lib.symbolic import (
    arc_length_newton,
    cancellation_errors,
    derived_sources,
    formula_cache_dir,
    s_curve_functions,
    spiral_expressions,
    spiral_functions,
)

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
    # quad over pieces of at most 1 rad: over [0, 290.8046875] in one go its adaptive
    # extrapolation settles 1e-6 m off while reporting 7e-10 (hypothesis found it)
    edges = np.linspace(0.0, theta, max(math.ceil(theta), 1) + 1)
    value = math.fsum(
        quad(lambda u: b * math.hypot(u, 1.0), lo, hi, epsabs=1e-13, epsrel=1e-13, limit=200)[0]
        for lo, hi in zip(edges[:-1], edges[1:], strict=True)
    )
    assert F.s(theta, b) == pytest.approx(value, rel=1e-12, abs=1e-13)


def test_arc_length_at_the_angle_one_quad_gets_wrong():
    """The example above, against mpmath's own quadrature at 30 digits."""
    theta, b = 290.8046875, 1.0 / (2 * math.pi)
    with mpmath.workdps(30):
        exact = float(mpmath.quad(lambda u: b * mpmath.sqrt(1 + u * u), [0, theta]))
    assert F.s(theta, b) == pytest.approx(exact, rel=1e-14)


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


@given(st.floats(1.0, 200.0), st.floats(1e-3, 3.0))
def test_the_half_angle_speed_ratio_is_the_speed_ratio(theta1, delta):
    """``speed_ratio_half``, given the sine and cosine of half the step, against
    ``speed_ratio`` (cosine and sine of the step): the same function (sympy checks it in
    the derivation) evaluated two ways, so within a few units of round-off of each
    other (each is a quotient of sums of a few rounded terms, within 1e-15 relative
    whenever the sums do not cancel, as they do not on a bench: the ratio is near 1)."""
    theta2 = theta1 + delta
    half = 0.5 * (theta2 - theta1)
    plain = F.speed_ratio(theta1, theta2)
    assert F.speed_ratio_half(theta1, theta2, math.sin(half), math.cos(half)) == pytest.approx(
        plain, rel=16 * np.finfo(float).eps
    )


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
        sine, cosine = math.sin(delta / 2), math.cos(delta / 2)
        subs.update({E.sigma: sine, E.gamma: cosine})
        assert F.speed_ratio_half(th1, th1 + delta, sine, cosine) == pytest.approx(
            float(E.speed_ratio_half.evalf(30, subs=subs)), rel=1e-11
        )


THETA0 = 32 * math.pi
B = Spiral(0.55).b


def test_cancellation_errors_naive_loses_digits_stable_does_not():
    deltas = np.logspace(-8, 0, 9)
    naive, stable = cancellation_errors(THETA0, B, deltas)
    eps = np.finfo(float).eps
    assert np.all(stable <= 4 * eps)
    assert naive[0] > 1e-3  # at delta = 1e-8 nearly every digit is gone
    assert naive[4] > 1e3 * eps  # at delta = 1e-4 more than 3 digits are lost
    assert naive[-1] <= 4 * eps


def test_cancellation_errors_check_their_parameters():
    with pytest.raises(ValueError, match="delta = 0.0 rad is invalid; valid range: delta > 0"):
        cancellation_errors(THETA0, B, [1e-3, 0.0])
    with pytest.raises(ValueError, match="b = -1 m/rad is invalid"):
        cancellation_errors(THETA0, -1, [1e-3])
    with pytest.raises(ValueError, match="theta1 = -1.0 rad is invalid"):
        cancellation_errors(-1.0, B, [1e-3])


@given(st.floats(1e-4, 500.0), pitches)
def test_arc_length_newton_decreases_to_the_root(s_target, pitch):
    b = pitch / (2 * math.pi)
    iterates = arc_length_newton(s_target, b, n_steps=8)
    assert iterates.shape == (9,)
    assert iterates[0] == math.sqrt(2 * s_target / b)
    assert np.all(np.diff(iterates) <= 1e-15 * iterates[:-1])  # monotone from the right
    root = float(Spiral(pitch).theta_at(s_target))
    assert np.all(iterates >= root * (1 - 1e-14))
    assert iterates[-1] == pytest.approx(root, rel=1e-13, abs=1e-13)


def test_arc_length_newton_checks_its_parameters():
    assert arc_length_newton(0.05, B, 0).shape == (1,)
    with pytest.raises(ValueError, match="s_target = 0 m is invalid; valid range: s_target > 0"):
        arc_length_newton(0, B)
    with pytest.raises(ValueError, match="n_steps = 1.5 is invalid"):
        arc_length_newton(0.05, B, 1.5)


# --- the lambdified source kept on disk -----------------------------------------------------


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """An empty formula cache, and the in-process caches cleared before and after."""
    monkeypatch.setenv("DRAGON_CACHE_DIR", str(tmp_path / "formulas"))
    spiral_functions.cache_clear()
    s_curve_functions.cache_clear()
    yield tmp_path / "formulas"
    spiral_functions.cache_clear()
    s_curve_functions.cache_clear()


def _values(functions, group):
    """Every function of ``group`` at fixed arguments, to compare bit for bit."""
    if group == "spiral":
        th, delta, b, d = np.linspace(0.5, 90.0, 7), np.linspace(0.01, 3.0, 7), 0.0875, 1.65
        return [
            functions.s(th, b),
            functions.ds_dtheta(th, b),
            functions.F(th, delta, b, d),
            functions.dF_ddelta(th, delta, b, d),
            *functions.F_and_dF(th, delta, b, d),
            *functions.F_inward_and_dF(th + 3.0, delta, b, d),
            functions.speed_ratio(th, th + delta),
        ]
    th, R, k = np.linspace(0.5, 60.0, 7), 4.5, np.linspace(1.0, 3.0, 7)
    return [f(th, R, k) for f in (functions.r1, functions.r2, functions.phi, functions.length)]


@pytest.mark.parametrize("group", ["spiral", "s_curve"])
def test_kept_source_is_a_fresh_derivation_and_evaluates_the_same(cache_dir, group):
    functions = {"spiral": spiral_functions, "s_curve": s_curve_functions}[group]
    first = functions()  # derives and keeps the source
    kept = list(cache_dir.glob(f"formulas-{group}-*.json"))
    assert len(kept) == 1
    sources = json.loads(kept[0].read_text())
    assert sources == derived_sources(group)  # sympy, from scratch, in this process
    functions.cache_clear()
    again = functions()  # compiled from the kept source
    for a, b in zip(_values(first, group), _values(again, group), strict=True):
        np.testing.assert_array_equal(a, b)
    # and the same numbers as sympy's own lambdify of the expressions
    expressions = symbolic._LAMBDAS[group]()
    for name, (args, expr) in expressions.items():
        own = sp.lambdify(args, expr, modules="numpy", cse=True)
        x = [np.linspace(0.5 + i, 20.0 + i, 5) for i in range(len(args))]
        np.testing.assert_array_equal(np.asarray(getattr(again, name)(*x)), np.asarray(own(*x)))


def test_a_stale_or_broken_cache_is_rebuilt_silently(cache_dir):
    spiral_functions()
    (path,) = cache_dir.glob("formulas-spiral-*.json")
    good = path.read_text()
    for broken in ("not json", json.dumps({"s": "def f(): pass"}), json.dumps([1, 2])):
        path.write_text(broken)
        spiral_functions.cache_clear()
        assert spiral_functions().s(1.0, 0.1) == pytest.approx(0.1 * 1.1477935746630116)
        assert path.read_text() == good  # written again from a fresh derivation
    # another derivation source or another sympy is another file name: never read
    other = path.with_name("formulas-spiral-000000000000000000000000.json")
    other.write_text(json.dumps({k: "raise SystemExit" for k in json.loads(good)}))
    spiral_functions.cache_clear()
    assert spiral_functions().ds_dtheta(0.0, 0.2) == pytest.approx(0.2)


def test_an_unwritable_cache_is_skipped(cache_dir):
    cache_dir.parent.joinpath("formulas").write_text("a file where the folder should be")
    assert formula_cache_dir() == cache_dir
    assert spiral_functions().F(1.0, 0.5, 0.1, 0.0) == pytest.approx(
        float(E.F.subs({E.theta1: 1.0, E.delta: 0.5, E.b: 0.1, E.d: 0.0}))
    )


@pytest.mark.slow
def test_a_warm_cache_spares_sympy(tmp_path):
    """With the source kept, importing dragon_lib and a first coil-in never import sympy."""
    env = {**os.environ, "DRAGON_CACHE_DIR": str(tmp_path)}
    code = (
        "import sys, dragon_lib; dragon_lib.coil_in([0.0, 100.0]); "
        "dragon_lib.UTurnPath().radii; print('sympy' in sys.modules)"
    )
    runs = [
        subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        for _ in range(2)
    ]
    assert [r.returncode for r in runs] == [0, 0], runs[0].stderr + runs[1].stderr
    assert [r.stdout.strip() for r in runs] == ["True", "False"]  # derived once, then kept
