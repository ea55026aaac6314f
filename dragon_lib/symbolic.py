r"""Sympy derivations: the single source of truth for the spiral formulas.

The coil-in path is the Archimedean spiral :math:`r = b\theta`, :math:`b = p/(2\pi)`
for pitch :math:`p`, traced clockwise as :math:`\theta` decreases. This module derives,
with sympy, and turns into numpy functions with ``sympy.lambdify(..., cse=True)``:

* the arc-length element and the arc length from the centre,
  :math:`s(\theta) = \tfrac{b}{2}\left(\theta\sqrt{1+\theta^2} + \operatorname{asinh}\theta\right)`;
* the chord (handle-spacing) constraint between a handle at :math:`\theta_1` and the
  one behind it at :math:`\theta_2 = \theta_1 + \Delta`,
  :math:`F = b^2\left(\theta_1^2 + \theta_2^2 - 2\theta_1\theta_2\cos\Delta\right) - d^2 = 0`;
* the speed ratio across a rigid bench, by implicit differentiation of :math:`F` in time,
  :math:`v_2/v_1 = -\dfrac{\partial F/\partial\theta_1}{\partial F/\partial\theta_2}
  \dfrac{\sqrt{1+\theta_2^2}}{\sqrt{1+\theta_1^2}}`.

It also derives the U-turn's S-curve (:func:`s_curve_expressions`): two circular arcs,
the first of radius :math:`k` times the second, tangent to each other, to the coil-in
spiral at its point :math:`A` on the circle :math:`r = R` and to the coil-out spiral (the
coil-in spiral turned half a turn about the centre) at :math:`B = -A`.

The chapter "Deriving the formulas" (``book/03_formulas.md``) displays these very
expressions; the numeric code (``dragon_lib.chain``, ``dragon_lib.kinematics``) calls
the lambdified functions below, so book and code cannot drift apart. Two computations of
that chapter live here beside the formulas they examine: :func:`arc_length_newton` (the
Newton iterates inverting :math:`s(\theta)`) and :func:`cancellation_errors` (the rounding
error of the textbook and the stable form of the chord, against mpmath).

The derivations take about a second, and importing sympy a third of one. So the Python
source that ``lambdify`` writes for the numeric functions is kept on disk
(:func:`formula_cache_dir`), under a key made of this file's own source and the sympy
version: a process that finds it compiles the same source without importing sympy, and
one that does not (first use, another sympy, an edited derivation, an unreadable or
unwritable cache) derives again, silently. The tests compare the kept source with a fresh
derivation.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import inspect
import json
import linecache
import math
import os
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from .validation import check_integer, check_number, check_positive

__all__ = [
    "arc_length_newton",
    "cancellation_errors",
    "derived_sources",
    "formula_cache_dir",
    "s_curve_expressions",
    "s_curve_functions",
    "spiral_expressions",
    "spiral_functions",
]


@cache
def spiral_expressions() -> SimpleNamespace:
    """Derive the spiral's formulas symbolically.

    Returns
    -------
    types.SimpleNamespace
        Symbols ``theta, theta1, theta2, delta, b, d`` and expressions:
        ``x, y`` (position), ``ds_dtheta`` (arc-length element, m/rad), ``s`` (arc
        length from the centre, m), ``chord2`` (squared distance between two points of
        the spiral, m^2), ``F`` (chord constraint, m^2, in ``theta1, delta``),
        ``dF_ddelta``, ``F_inward`` (the constraint with the other handle at
        ``theta1 - delta``, inside) and ``dF_inward_ddelta``, ``dtheta2_dtheta1``
        (angular-rate ratio across a bench) and
        ``speed_ratio`` (speed of the rear handle over the front one), and
        ``speed_ratio_half``, the same in ``theta1, theta2`` and the symbols ``sigma,
        gamma``, the sine and cosine of half the angle step ``theta2 - theta1``.
    """
    import sympy as sp

    theta, theta1, theta2, delta = sp.symbols("theta theta_1 theta_2 Delta", nonnegative=True)
    b, d = sp.symbols("b d", positive=True)

    r = b * theta
    x, y = r * sp.cos(theta), r * sp.sin(theta)
    ds_dtheta = sp.simplify(sp.sqrt(sp.diff(x, theta) ** 2 + sp.diff(y, theta) ** 2))
    t = sp.Dummy("t", nonnegative=True)
    s = sp.simplify(sp.integrate(ds_dtheta.subs(theta, t), (t, 0, theta)))

    p1 = sp.Matrix([x, y]).subs(theta, theta1)
    p2 = sp.Matrix([x, y]).subs(theta, theta2)
    chord2 = sp.trigsimp(sp.expand((p2 - p1).dot(p2 - p1)))
    chord2 = sp.simplify(chord2)

    # Constraint in (theta1, delta), the handle behind at theta1 + delta. Rewritten with
    # 1 - cos(delta) = 2 sin^2(delta/2): no cancellation between theta1^2 + theta2^2 and
    # the cosine term, so full float precision for small delta. Checked equal below.
    F_raw = (chord2 - d**2).subs(theta2, theta1 + delta)
    F = b**2 * (delta**2 + 4 * theta1 * (theta1 + delta) * sp.sin(delta / 2) ** 2) - d**2
    if sp.simplify(F - F_raw) != 0:  # pragma: no cover - a derivation error
        raise AssertionError("stable form of the chord constraint differs")
    dF_ddelta = sp.diff(F, delta).subs(sp.sin(delta / 2) * sp.cos(delta / 2), sp.sin(delta) / 2)

    # d/dt F(theta1(t), theta2(t)) = 0  =>  theta2' / theta1' = -F_1 / F_2.
    # The same constraint seen from the outer handle (the coil-out spiral is travelled
    # outwards, so there the handle behind is the inner one, at theta1 - delta).
    F_inward = F.subs(theta1, theta1 - delta)
    dF_inward_ddelta = sp.diff(F_inward, delta).subs(
        sp.sin(delta / 2) * sp.cos(delta / 2), sp.sin(delta) / 2
    )

    G = chord2 - d**2
    dtheta2_dtheta1 = sp.simplify(-sp.diff(G, theta1) / sp.diff(G, theta2))
    speed_ratio = sp.simplify(
        dtheta2_dtheta1 * ds_dtheta.subs(theta, theta2) / ds_dtheta.subs(theta, theta1)
    )
    # The same ratio in the sine and cosine of half the angle step, sigma and gamma (the
    # chain solver has them at hand, so the speeds need no sine or cosine of their own):
    # cos(theta1 - theta2) = 1 - 2 sigma^2, sin(theta1 - theta2) = -2 sigma gamma.
    sigma, gamma = sp.symbols("sigma gamma", real=True)
    speed_ratio_half = speed_ratio.subs(
        {sp.cos(theta1 - theta2): 1 - 2 * sigma**2, sp.sin(theta1 - theta2): -2 * sigma * gamma}
    )
    half_angles = {sigma: sp.sin((theta2 - theta1) / 2), gamma: sp.cos((theta2 - theta1) / 2)}
    if speed_ratio_half.has(sp.sin, sp.cos) or (
        sp.simplify(speed_ratio_half.subs(half_angles) - speed_ratio) != 0
    ):  # pragma: no cover - a derivation error
        raise AssertionError("the half-angle form of the speed ratio differs")
    return SimpleNamespace(
        theta=theta,
        theta1=theta1,
        theta2=theta2,
        delta=delta,
        b=b,
        d=d,
        x=x,
        y=y,
        ds_dtheta=ds_dtheta,
        s=s,
        chord2=chord2,
        F=F,
        dF_ddelta=dF_ddelta,
        F_inward=F_inward,
        dF_inward_ddelta=dF_inward_ddelta,
        dtheta2_dtheta1=dtheta2_dtheta1,
        speed_ratio=speed_ratio,
        sigma=sigma,
        gamma=gamma,
        speed_ratio_half=speed_ratio_half,
    )


@cache
def spiral_functions() -> SimpleNamespace:
    """Numpy functions lambdified from :func:`spiral_expressions`.

    Returns
    -------
    types.SimpleNamespace
        ``s(theta, b)`` and ``ds_dtheta(theta, b)`` (m, m/rad);
        ``F(theta1, delta, b, d)`` and ``dF_ddelta(theta1, delta, b, d)`` (m^2), and
        ``F_and_dF`` returning both at once (sharing the sine and cosine);
        ``F_inward_and_dF`` the same with the other handle inside, at ``theta1 - delta``;
        ``speed_ratio(theta1, theta2)`` (dimensionless, > 0 on a monotone branch) and
        ``speed_ratio_half(theta1, theta2, sigma, gamma)``, the same given the sine and
        cosine of half of ``theta2 - theta1`` (no trigonometric call of its own).
        Compiled from the source kept on disk when it is there (see the module's notes).
    """
    return _functions("spiral")


def _spiral_lambdas() -> dict[str, tuple[tuple, object]]:
    e = spiral_expressions()
    spiral, chord = (e.theta, e.b), (e.theta1, e.delta, e.b, e.d)
    return {
        "s": (spiral, e.s),
        "ds_dtheta": (spiral, e.ds_dtheta),
        "F": (chord, e.F),
        "dF_ddelta": (chord, e.dF_ddelta),
        "F_and_dF": (chord, (e.F, e.dF_ddelta)),
        "F_inward_and_dF": (chord, (e.F_inward, e.dF_inward_ddelta)),
        "speed_ratio": ((e.theta1, e.theta2), e.speed_ratio),
        "speed_ratio_half": ((e.theta1, e.theta2, e.sigma, e.gamma), e.speed_ratio_half),
    }


@cache
def s_curve_expressions() -> SimpleNamespace:
    r"""Derive the U-turn's S-curve of two tangent arcs (question 4).

    The head meets the circle :math:`r = R` at :math:`A`, polar angle
    :math:`\theta_A = R/b`, moving inwards along :math:`-\hat T` (:math:`\hat T`: the unit
    tangent towards increasing :math:`\theta`). The coil-out spiral is the coil-in spiral
    turned by :math:`\pi`; the head leaves the disc at :math:`B = -A`, moving along
    :math:`-\hat T(\theta_A)` again (the half turn maps the inward tangent at :math:`A` to
    the outward one at :math:`B`). Arc 1 (radius :math:`r_1`) turns right from :math:`A`
    about :math:`C_1 = A + r_1 n` with :math:`n = J\hat T` (:math:`J` the quarter turn
    anticlockwise; :math:`n` points to the inside of the turn); arc 2 (radius
    :math:`r_2`) turns left into :math:`B` about :math:`C_2 = B - r_2 n`. Tangency of the
    arcs, :math:`|C_1 - C_2| = r_1 + r_2`, is linear in :math:`r_1 + r_2`:

    .. math:: |2A + (r_1 + r_2)\,n|^2 = (r_1 + r_2)^2 \iff
              r_1 + r_2 = -\frac{|A|^2}{A \cdot n} = \frac{R\sqrt{1+\theta_A^2}}{\theta_A},

    whatever the ratio :math:`k = r_1/r_2`. Both arcs turn through the same angle
    :math:`\varphi` (the head leaves in the direction it came), with
    :math:`\cos\varphi = (1-\theta_A^2)/(1+\theta_A^2)`, i.e.
    :math:`\varphi = 2\arctan\theta_A`; so the length :math:`(r_1 + r_2)\varphi` does not
    depend on :math:`k` either.

    Returns
    -------
    types.SimpleNamespace
        Symbols ``R, b, k, theta_A``; vectors ``A, T_hat, n``; expressions ``A_dot_n``,
        ``radius_sum`` (= r1 + r2, m), ``r1``, ``r2`` (m), ``cos_phi``, ``phi`` (rad, as
        ``2 atan(theta_A)``), ``length`` (m), ``dlength_dk`` (= 0), and ``tangency``
        (the tangency condition, zero for the derived radii).
    """
    import sympy as sp

    R, b, k = sp.symbols("R b k", positive=True)
    theta_a = R / b
    th = sp.Symbol("theta_A", positive=True)
    A = sp.Matrix([R * sp.cos(th), R * sp.sin(th)])
    T = sp.Matrix([sp.cos(th) - th * sp.sin(th), sp.sin(th) + th * sp.cos(th)])  # d/dtheta / b
    T_hat = T / sp.sqrt(sp.simplify(T.dot(T)))
    n = sp.Matrix([-T_hat[1], T_hat[0]])
    A_dot_n = sp.simplify(A.dot(n))
    radius_sum = sp.simplify(-A.dot(A) / A_dot_n)
    r1, r2 = sp.simplify(k * radius_sum / (1 + k)), sp.simplify(radius_sum / (1 + k))
    C1 = A + r1 * n
    C2 = -A - r2 * n
    gap = C1 - C2
    tangency = sp.simplify(sp.expand(gap.dot(gap) - (r1 + r2) ** 2))
    # the angle arc 1 turns: between C1 -> A (= -n) and C1 -> C2 (through the tangent point)
    cos_phi = sp.simplify((-n).dot(C2 - C1) / radius_sum)
    phi = 2 * sp.atan(th)
    if sp.simplify(sp.cos(phi) - cos_phi) != 0:  # pragma: no cover - a derivation error
        raise AssertionError("the turning angle of the S-curve is not 2 atan(theta_A)")
    length = sp.simplify((r1 + r2) * phi)
    return SimpleNamespace(
        R=R,
        b=b,
        k=k,
        theta_A=th,
        theta_A_of_R=theta_a,
        A=A,
        T_hat=T_hat,
        n=n,
        A_dot_n=A_dot_n,
        radius_sum=radius_sum,
        r1=r1,
        r2=r2,
        tangency=tangency,
        cos_phi=cos_phi,
        phi=phi,
        length=length,
        dlength_dk=sp.simplify(sp.diff(length, k)),
    )


@cache
def s_curve_functions() -> SimpleNamespace:
    """Numpy functions from :func:`s_curve_expressions`, of ``(theta_A, R, k)``:
    ``r1``, ``r2`` (m), ``phi`` (rad) and ``length`` (m). Compiled from the source kept
    on disk when it is there (see the module's notes)."""
    return _functions("s_curve")


def _s_curve_lambdas() -> dict[str, tuple[tuple, object]]:
    e = s_curve_expressions()
    args = (e.theta_A, e.R, e.k)
    return {name: (args, getattr(e, name)) for name in ("r1", "r2", "phi", "length")}


# --- the derived functions' source, kept on disk --------------------------------------------

_LAMBDAS = {"spiral": _spiral_lambdas, "s_curve": _s_curve_lambdas}
_FUNCTION_NAMES = {
    "spiral": (
        "s",
        "ds_dtheta",
        "F",
        "dF_ddelta",
        "F_and_dF",
        "F_inward_and_dF",
        "speed_ratio",
        "speed_ratio_half",
    ),
    "s_curve": ("r1", "r2", "phi", "length"),
}


def formula_cache_dir() -> Path:
    """Where the lambdified source is kept: ``$DRAGON_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/dragon_lib``, else ``~/.cache/dragon_lib``."""
    if os.environ.get("DRAGON_CACHE_DIR"):
        return Path(os.environ["DRAGON_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "dragon_lib"


def _cache_file(group: str) -> Path:
    """The file for ``group``'s functions: named by a digest of this module's source and
    the sympy version, so that another derivation or another sympy never reads it."""
    key = hashlib.sha256()
    key.update(Path(__file__).read_bytes())
    key.update(importlib.metadata.version("sympy").encode())
    return formula_cache_dir() / f"formulas-{group}-{key.hexdigest()[:24]}.json"


def derived_sources(group: str) -> dict[str, str]:
    """A fresh derivation (sympy) of ``group``'s functions (``"spiral"`` or ``"s_curve"``),
    as the Python source ``sympy.lambdify(..., modules="numpy", cse=True)`` writes."""
    import sympy as sp

    return {
        name: inspect.getsource(sp.lambdify(args, expr, modules="numpy", cse=True))
        for name, (args, expr) in _LAMBDAS[group]().items()
    }


def _kept_sources(group: str, path: Path) -> dict[str, str] | None:
    try:
        kept = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    names = set(_FUNCTION_NAMES[group])
    if (
        not isinstance(kept, dict)
        or set(kept) != names
        or not all(isinstance(v, str) for v in kept.values())
    ):
        return None
    return kept


def _keep(path: Path, sources: dict[str, str]) -> None:
    """Write ``sources`` to ``path`` atomically; a cache that cannot be written is skipped."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_name(f"{path.name}.{os.getpid()}.partial")
        partial.write_text(json.dumps(sources, indent=1, sort_keys=True), encoding="utf-8")
        partial.replace(path)
    except OSError:
        pass


@cache
def _numpy_namespace() -> dict[str, object]:
    """The names ``lambdify(modules="numpy")`` source calls: numpy's public ones."""
    return {name: getattr(np, name) for name in dir(np) if not name.startswith("_")}


def _compile(group: str, name: str, source: str) -> Callable:
    filename = f"<dragon_lib.symbolic {group}.{name}>"
    namespace = dict(_numpy_namespace())
    exec(compile(source, filename, "exec"), namespace)  # source written by sympy.lambdify
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)
    return namespace["_lambdifygenerated"]


def _functions(group: str) -> SimpleNamespace:
    """``group``'s numeric functions, from the kept source or a fresh derivation."""
    try:
        path = _cache_file(group)
    except (OSError, RuntimeError, importlib.metadata.PackageNotFoundError):
        path = None
    sources = None if path is None else _kept_sources(group, path)
    if sources is None:
        sources = derived_sources(group)
        if path is not None:
            _keep(path, sources)
    return SimpleNamespace(
        **{name: _compile(group, name, sources[name]) for name in _FUNCTION_NAMES[group]}
    )


def arc_length_newton(s_target_m: float, b: float, n_steps: int = 4) -> np.ndarray:
    """Newton's iterates for ``s(theta) = s_target`` started from ``sqrt(2 s_target / b)``.

    The start lies right of the root (``s(theta) >= b theta^2 / 2``) and ``s`` is
    increasing and convex, so the iterates decrease monotonically to the root.

    Parameters
    ----------
    s_target_m : float
        Arc length from the centre, m (> 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad (> 0).
    n_steps : int
        Newton steps (>= 0).

    Returns
    -------
    numpy.ndarray, shape (n_steps + 1,)
        The start and each iterate, rad.

    Notes
    -----
    Chapter "Deriving the formulas" (``book/03_formulas.md``), section "Where the head is
    at time t"; the library's solver is ``Spiral.theta_at``.
    """
    s_target_m = check_positive("s_target", s_target_m, "m")
    b = check_positive("b", b, "m/rad")
    n_steps = check_integer("n_steps", n_steps, low=0)
    f = spiral_functions()
    iterates = [math.sqrt(2.0 * s_target_m / b)]
    for _ in range(n_steps):
        th = iterates[-1]
        iterates.append(th - (float(f.s(th, b)) - s_target_m) / float(f.ds_dtheta(th, b)))
    return np.array(iterates)


def cancellation_errors(
    theta1: float, b: float, deltas: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Relative errors, in float64, of the squared chord in its naive and stable forms.

    Naive: ``b^2 (theta1^2 + theta2^2 - 2 theta1 theta2 cos(delta))``, ``theta2 =
    theta1 + delta``; stable: ``b^2 (delta^2 + 4 theta1 theta2 sin^2(delta / 2))``, the
    form :func:`spiral_expressions` derives (``F`` with ``d = 0``). The reference is the
    stable form evaluated by mpmath at 50 digits with the same (float64) inputs, so only
    the formula's own rounding is measured.

    Parameters
    ----------
    theta1 : float
        Polar angle of the handle ahead, rad (>= 0).
    b : float
        Spiral coefficient ``pitch / (2 pi)``, m/rad (> 0).
    deltas : sequence of float
        Angle steps, rad (each > 0).

    Returns
    -------
    naive, stable : numpy.ndarray
        Relative errors ``|value - exact| / exact`` of the two forms, one per ``delta``.

    Notes
    -----
    Chapter "Deriving the formulas" (``book/03_formulas.md``), section "Why rewrite it:
    cancellation".
    """
    theta1 = check_number("theta1", theta1, "rad", low=0.0)
    b = check_positive("b", b, "m/rad")
    deltas = np.asarray(deltas, dtype=float)
    for delta in deltas.flat:
        check_positive("delta", delta, "rad")
    theta2 = theta1 + deltas
    naive = b * b * (theta1**2 + theta2**2 - 2.0 * theta1 * theta2 * np.cos(deltas))
    stable = spiral_functions().F(theta1, deltas, b, 0.0)
    import mpmath

    with mpmath.workdps(50):
        exact = np.array(
            [
                float(
                    mpmath.mpf(b) ** 2
                    * (
                        mpmath.mpf(dl) ** 2
                        + 4
                        * mpmath.mpf(theta1)
                        * (mpmath.mpf(theta1) + mpmath.mpf(dl))
                        * mpmath.sin(mpmath.mpf(dl) / 2) ** 2
                    )
                )
                for dl in deltas
            ]
        )
    return np.abs(naive - exact) / exact, np.abs(stable - exact) / exact
