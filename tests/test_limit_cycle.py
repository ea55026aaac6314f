"""The seed paper's limit-cycle model (eqs. 20-26): the ODE, the bisection as printed and
corrected, the sympy derivation that eq. (25) is not the derivative of eq. (22), and what
the chapter's figures show (the corrected pitch and its sweeps, the final radius against b,
the bisection table, where a spiral ends)."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from dragon_lib.limit_cycle import (
    ALPHA_CHECKED_MAX,
    BOUNDARY_TOL_M,
    LimitCycle,
    bisect_b,
    bisection_table,
    corrected_pitch,
    final_radius_curve,
    implicit_derivative,
    pitch_sweep,
    plain_pitch,
    trajectory_end,
)

MODEL = LimitCycle()
INWARD = MODEL.with_(reading="inward")


def test_trajectory_matches_an_independent_integrator():
    for reading in ("published", "inward"):
        model = LimitCycle(lam=0.05, alpha=2.0, reading=reading)
        theta, r = model.trajectory(0.06, n=401)
        sign = 1 if reading == "published" else -1
        ref = solve_ivp(
            lambda t, y, sign=sign: sign * (0.06 - 0.05 / np.cosh(2.0 * (y - 4.5)) ** 2),
            (0, 40 * math.pi),
            [10.0],
            t_eval=theta,
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
        )
        np.testing.assert_allclose(r, ref.y[0], atol=1e-7)


def test_published_reading_coils_out():
    """dr/dtheta = b - lambda sech^2 with r0 = 10 > rc: r grows for every b > lambda."""
    model = LimitCycle()
    for b in (0.06, 0.1, 1.0):
        theta, r = model.trajectory(b)
        assert np.all(np.diff(r) > 0)
        assert r[-1] == pytest.approx(10 + b * 40 * math.pi, rel=1e-6)  # the control is ~0 there


def test_published_bisection_only_moves_down():
    result = bisect_b(LimitCycle(), b_low=0.01, b_high=0.5, rule="published")
    highs = [h for _, h, _, _ in result.history]
    lows = {lo for lo, _, _, _ in result.history}
    assert lows == {0.01} and all(np.diff(highs) < 0)
    assert result.b == pytest.approx(0.01, abs=1e-8)  # it returns its own starting b_low


def test_corrected_inward_bisection_hits_rc_and_depends_on_lambda():
    values = []
    for lam in (0.0, 0.05, 0.1):
        result = bisect_b(LimitCycle(lam=lam, alpha=0.5, reading="inward"), rule="corrected")
        assert result.converged and result.final_radius_m == pytest.approx(4.5, abs=1e-6)
        values.append(result.pitch_m)
    # without the control term it is the plain spiral from 10 m to 4.5 m in 20 turns
    assert values[0] == pytest.approx(5.5 / 20, abs=1e-7)
    assert values[0] < values[1] < values[2]  # the answer is whatever lambda makes it


def test_stall_radius_is_a_fixed_point():
    model = LimitCycle(lam=0.1, alpha=2.0, reading="inward")
    r_star = model.stall_radius(0.05)
    assert model.rate(r_star, 0.05) == pytest.approx(0, abs=1e-14)
    assert math.isnan(model.stall_radius(0.2))
    _, r = model.trajectory(0.05, n=4001)
    assert r.min() > r_star - 1e-9  # the inward spiral never gets inside the stall radius


@pytest.mark.slow
def test_eq25_is_not_the_derivative_of_eq22():
    e = implicit_derivative()
    theta, b, lam, alpha, rc = sp.symbols("theta b lambda alpha r_c", real=True)
    x = sp.Symbol("x")
    diff = e["difference"].subs(sp.Function("r")(theta), x)
    value = diff.subs({b: 0.05, lam: 0.05, alpha: 2, rc: 4.5, x: 4.6})
    assert abs(float(value)) > 1e-3
    # the implicit derivative is b / (1 + lambda alpha sech^2)
    expected = b / (1 + lam * alpha * sp.sech(alpha * (x - rc)) ** 2)
    got = e["dr_dtheta_from_eq22"].subs(sp.Function("r")(theta), x)
    assert float((got - expected).subs({b: 0.05, lam: 0.07, alpha: 2, rc: 4.5, x: 4.3})) == (
        pytest.approx(0, abs=1e-15)
    )


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"lam": -1}, "lam"),
        ({"alpha": 0}, "alpha"),
        ({"r0": float("nan")}, "r0"),
        ({"theta_max": -1}, "theta_max"),
        ({"reading": "sideways"}, "reading"),
    ],
)
def test_bad_parameters(kwargs, word):
    with pytest.raises(ValueError, match=rf"^{word} = .* is invalid; valid"):
        LimitCycle(**kwargs)


def test_messages_name_the_value_and_the_range():
    with pytest.raises(ValueError, match=r"^lam = -1 m/rad is invalid; valid range: lam >= 0"):
        LimitCycle(lam=-1)
    with pytest.raises(ValueError, match=r"valid range: 0 < theta_max <= 2000 pi \(finite\)"):
        LimitCycle(theta_max=4000 * math.pi)
    with pytest.raises(ValueError, match="r0 = '10' m is invalid"):
        LimitCycle(r0="10")  # a string is not a number
    with pytest.raises(ValueError, match="n = 1 is invalid; valid range: integer n >= 2"):
        MODEL.trajectory(0.05, n=1)
    with pytest.raises(ValueError, match="b = inf m/rad is invalid"):
        MODEL.trajectory(math.inf)
    with pytest.raises(ValueError, match="max_iter = 0 is invalid"):
        bisect_b(max_iter=0)


def test_bad_bisection_input():
    with pytest.raises(ValueError, match="b_high"):
        bisect_b(b_low=0.2, b_high=0.1)
    with pytest.raises(ValueError, match="rule"):
        bisect_b(rule="random")
    with pytest.raises(ValueError, match="tol"):
        bisect_b(tol=0)


def test_sharp_control_terms_are_not_stepped_over():
    """A large alpha makes the control band thin; the integrator must not stride over it.
    Reference: the separable ODE integrated exactly, theta(r) = int dr / |rate|."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    model = LimitCycle(lam=0.1, alpha=5.0, reading="inward")
    r_star = model.stall_radius(0.065)  # b < lambda: it stalls just outside the disc
    assert r_star < model.final_radius(0.065) < r_star + 1e-6
    b = 0.102  # b > lambda: it squeezes through the band, slowly

    def angle_to(r):
        return quad(
            lambda x: 1.0 / abs(float(model.rate(x, b))), r, 10.0, limit=500, points=[model.rc]
        )[0]

    expected = brentq(lambda r: angle_to(r) - model.theta_max, 0.01, 9.99, xtol=1e-13)
    assert model.final_radius(b) == pytest.approx(expected, abs=1e-7)
    with_b = bisect_b(LimitCycle(lam=0.07, alpha=5.0, reading="inward"), rule="corrected")
    assert with_b.final_radius_m == pytest.approx(4.5, abs=1e-6)


# --- what the chapter's figures and tables show ---------------------------------------------


def test_corrected_pitch_is_the_inward_corrected_bisection():
    direct = bisect_b(INWARD, rule="corrected")
    via = corrected_pitch(MODEL)  # the published model: its reading is replaced
    assert via.b == direct.b and via.pitch_m == pytest.approx(2 * math.pi * direct.b)
    # without the control term: the plain spiral from 10 m to 4.5 m in 20 turns
    assert corrected_pitch(MODEL, lam=0.0).pitch_m == pytest.approx(5.5 / 20, abs=1e-8)


def test_pitch_sweep_follows_lambda_and_the_setup():
    pitch = pitch_sweep(MODEL, "lam", [0.0, 0.05, 0.1], tol=1e-7)
    assert pitch[0] == pytest.approx(0.275, abs=1e-6)
    assert np.all(np.diff(pitch) > 0) and pitch[2] > 2 * math.pi * 0.1  # just past 2 pi lam
    by_r0 = pitch_sweep(MODEL.with_(lam=0.0), "r0", [8.0, 12.0], tol=1e-9)
    np.testing.assert_allclose(by_r0, 2 * math.pi * (np.array([8.0, 12.0]) - 4.5) / (40 * math.pi))


def test_bisection_table_holds_the_history():
    result = bisect_b(MODEL, rule="published")
    table = bisection_table(result, rows=5)
    assert table.rows == tuple(f"step {k}" for k in range(1, 6))
    np.testing.assert_array_equal(table.values, np.array(result.history[:5]))
    assert "0.125000" in str(table)  # b_mid of step 2 (bracket [0, 0.25])


def test_pitch_sweep_names_a_parameter():
    with pytest.raises(ValueError, match="name = 'pitch' is invalid"):
        pitch_sweep(MODEL, "pitch", [0.5])


def test_plain_pitch_is_the_bisection_without_control():
    assert plain_pitch(MODEL) == pytest.approx(2 * math.pi * 5.5 / (40 * math.pi), rel=1e-15)
    for changes in ({"r0": 8.0}, {"theta_max": 20 * math.pi}, {"rc": 3.0}):
        expected = corrected_pitch(MODEL, lam=0.0, **changes).pitch_m
        assert plain_pitch(MODEL, **changes) == pytest.approx(expected, abs=1e-7)
    assert plain_pitch(INWARD.with_(lam=0.1)) == plain_pitch(MODEL)  # lam does not enter


def test_final_radius_curve_is_the_inward_end_point_for_each_b():
    bs = [0.02, 0.05, 0.08]
    curve = final_radius_curve(MODEL.with_(alpha=1.0), bs)  # the published model: made inward
    m = INWARD.with_(alpha=1.0)
    np.testing.assert_array_equal(curve.b, bs)
    np.testing.assert_array_equal(curve.final_radius_m, [m.final_radius(b) for b in bs])
    assert curve.stall_radius_m[0] == m.stall_radius(0.02)  # b < lambda: it stalls
    assert np.isnan(curve.stall_radius_m[2])  # b > lambda: it passes
    np.testing.assert_allclose(curve.plain_radius_m, 10 - np.array(bs) * 40 * math.pi)


def test_trajectory_end_reports_end_and_stall():
    end = trajectory_end(INWARD, 0.03)
    assert end.final_radius_m == INWARD.final_radius(0.03) and end.where == "outside"
    assert end.stall_radius_m == INWARD.stall_radius(0.03)
    assert end.pitch_m == pytest.approx(2 * math.pi * 0.03) and end.rc_m == 4.5
    through = trajectory_end(INWARD, 0.08)
    assert through.where == "inside" and math.isnan(through.stall_radius_m)
    assert math.isnan(trajectory_end(MODEL, 0.03).stall_radius_m)  # as printed: no stall
    b_star = corrected_pitch(MODEL).b
    on = trajectory_end(INWARD, b_star)
    assert on.where == "boundary" and abs(on.final_radius_m - 4.5) < BOUNDARY_TOL_M


def test_alpha_checked_max_is_where_odeint_was_checked():
    """At the largest alpha the chapter uses, odeint agrees with the separable quadrature."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    m = INWARD.with_(alpha=ALPHA_CHECKED_MAX, lam=0.05)
    b = 0.06  # b > lambda: it passes through the control band

    def angle_to(r):
        return quad(lambda x: 1.0 / abs(float(m.rate(x, b))), r, 10.0, limit=500, points=[m.rc])[0]

    expected = brentq(lambda r: angle_to(r) - m.theta_max, 0.01, 9.99, xtol=1e-13)
    assert m.final_radius(b) == pytest.approx(expected, abs=1e-6)


def test_bisection_table_rows_must_be_a_positive_count():
    result = bisect_b(MODEL, rule="published")
    assert len(bisection_table(result).rows) == len(result.history)
    with pytest.raises(ValueError, match="rows = 0 is invalid"):
        bisection_table(result, rows=0)


@pytest.mark.parametrize("reading", ["published", "inward"])
def test_the_integrator_s_rate_is_rate(reading):
    """odeint's one-number right-hand side (math) against the vectorised rate (numpy).

    The same operations in the same order; only ``exp`` differs: glibc's ``math.exp`` and
    numpy's (SIMD on some CPUs) may round apart by an ulp. That relative ``eps`` in ``e``
    gives at most ``eps`` in sech (its relative derivative in ``e`` is below 1 in size),
    ``2 eps`` in sech**2, and with the two computations' own roundings (a few half-ulps
    each) at most ``6 eps`` of ``lam sech**2`` plus ``eps`` of the result, here bounded by
    ``8 eps (lam sech**2 + |b|)``. (Seen: 1.3 eps of ``lam sech**2`` on an AMD EPYC, where
    ``b - lam sech**2`` cancels; an equal-to-``rtol`` test failed there.) A wrong formula is
    off by a term, many orders above the bound.
    """
    model = LimitCycle(reading=reading)
    r = np.linspace(model.rc - 3.0, model.rc + 3.0, 601)
    b = 0.07
    scalar = model._scalar_rate(b)
    got = np.array([scalar(np.array([x]), 0.0) for x in r])
    sech2 = np.cosh(model.alpha * (r - model.rc)) ** -2.0
    bound = 8 * np.finfo(float).eps * (model.lam * sech2 + abs(b))
    assert np.all(np.abs(got - model.rate(r, b)) <= bound)
    assert np.all(np.abs(got) > 1e3 * bound)  # the bound is far below the values
