"""The figure functions of chapter "Deriving the formulas" (dragon_lib.viz.symbolic): each
draws the numbers of the model functions it shows (tested in tests/test_chain.py and
tests/test_symbolic.py)."""

import math

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from dragon_lib import CONTEST_DRAGON, Spiral, coil_in  # noqa: E402
from dragon_lib.chain import chord_roots  # noqa: E402
from dragon_lib.symbolic import arc_length_newton, cancellation_errors  # noqa: E402
from dragon_lib.viz import symbolic as fp  # noqa: E402

B = Spiral(0.55).b
THETA0 = 32 * math.pi
D_HEAD, D_BODY = CONTEST_DRAGON.spacings_m[:2]


def _line(ax, label):
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == label]
    return line


def test_newton_figure_iterates_decrease_to_the_root():
    s_target = 0.05
    fig = fp.plot_arc_length_newton(s_target, B, n_steps=4)
    assert isinstance(fig, Figure)
    iterates = np.asarray(_line(fig.axes[0], "Newton iterates").get_xdata())
    assert iterates.size == 5
    assert iterates[0] == pytest.approx(math.sqrt(2 * s_target / B))
    assert np.all(np.diff(iterates) <= 0)  # monotone from the right
    root = float(Spiral(0.55).theta_at(s_target))
    assert np.all(iterates >= root - 1e-15)
    assert iterates[-1] == pytest.approx(root, abs=1e-12)
    np.testing.assert_array_equal(iterates, arc_length_newton(s_target, B, 4))  # the model's


def test_single_panel_figures_draw_on_a_given_axes():
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3)
    assert fp.plot_arc_length_newton(0.05, B, ax=axes[0]) is fig
    assert fp.plot_cancellation(THETA0, B, [1e-4, 1e-2], ax=axes[1]) is fig
    assert fp.plot_constraint_branches([30.0], B, D_BODY, ax=axes[2]) is fig
    assert all(len(ax.get_lines()) >= 3 for ax in axes)
    plt.close(fig)


def test_chord_roots_figure_marks_the_roots_at_the_spacing():
    fig = fp.plot_chord_roots(THETA0, B, D_HEAD, turns=6)
    assert len(fig.axes) == 2
    ax = fig.axes[1]
    assert _line(ax, "spacing d").get_ydata()[0] == pytest.approx(D_HEAD)
    nearest = np.asarray(_line(ax, "nearest root").get_xdata())
    later = np.asarray(_line(ax, "later roots").get_xdata())
    roots = chord_roots(THETA0, B, D_HEAD, 12 * math.pi) / (2 * math.pi)
    np.testing.assert_allclose(np.concatenate([nearest, later]), roots)
    assert nearest.size == 1 and np.all(later > nearest[0])
    # the plotted distance curve crosses the spacing where the roots are
    dist = _line(ax, "distance")
    y = np.asarray(dist.get_ydata())
    crossings = np.count_nonzero(np.diff(np.sign(y - D_HEAD)) != 0)
    assert crossings == roots.size


def test_cancellation_figure_draws_the_errors():
    deltas = np.logspace(-8, 0, 9)
    naive, stable = cancellation_errors(THETA0, B, deltas)
    fig = fp.plot_cancellation(THETA0, B, deltas)
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    (naive_line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("naive")]
    (stable_line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("stable")]
    np.testing.assert_allclose(naive_line.get_ydata(), np.maximum(naive, 1e-18))
    np.testing.assert_allclose(stable_line.get_ydata(), np.maximum(stable, 1e-18))


def test_constraint_branches_one_curve_and_root_per_theta():
    thetas = [30.0, 10.0, 7.5, 5.0]
    fig = fp.plot_constraint_branches(thetas, B, D_BODY, turns=2)
    ax = fig.axes[0]
    curves = [ln for ln in ax.get_lines() if ln.get_label().startswith(r"$\theta_1")]
    assert len(curves) == len(thetas)
    for th, curve in zip(thetas, curves, strict=True):
        y = np.asarray(curve.get_ydata())
        x = np.asarray(curve.get_xdata())
        assert y[0] == pytest.approx(-1.0)  # F(0) = -d^2
        half = x <= 1.0
        assert np.all(np.diff(y[half]) > 0)  # increasing on [0, pi]
        f_pi_nonneg = B * (2 * th + math.pi) >= D_BODY
        assert (r"\geq 0" in curve.get_label()) == f_pi_nonneg


def test_speed_ratios_product_is_the_speed_over_the_head():
    motion = coil_in([0.0, 300.0])
    fig = fp.plot_speed_ratios(motion.theta, ["0 s", "300 s"])
    ax_ratio, ax_product = fig.axes
    for k, label in enumerate(["0 s", "300 s"]):
        product = np.asarray(_line(ax_product, label).get_ydata())
        np.testing.assert_allclose(product, motion.speed[k] / motion.speed[k, 0], rtol=1e-13)
        ratio = np.asarray(_line(ax_ratio, label).get_ydata())
        assert np.all((ratio > 0) & (ratio < 1))


def test_speed_ratios_needs_one_label_per_moment():
    with pytest.raises(ValueError, match="labels"):
        fp.plot_speed_ratios(coil_in([0.0, 1.0]).theta, ["only one"])
