r"""How each of the five answers moves with the model's parameters, and where it jumps.

For an answer :math:`A(x)` and a parameter :math:`x` (a board's width, the hole offset, the
head's and the body's board lengths, the pitch, the head's speed, the start turn, the
disc's radius, the arcs' ratio), :func:`sensitivity` gives

* the **derivative** :math:`dA/dx` where the answer is smooth. Each answer is fixed by one
  feature, so the derivative comes from the implicit function theorem on that feature
  alone, by central differences of cheap one-moment computations:

  - Q2's stop time :math:`t^*` is a root of the touching pair's clearance
    :math:`c(t, x)`: :math:`dt^*/dx = -c_x / c_t`;
  - Q3's pitch :math:`p^*` is a root of the critical pair's valley
    :math:`G(p, x) = \min_r s(r; p, x)`: :math:`dp^*/dx = -G_x / G_p` (the valley's
    position drops out: it is a minimum);
  - Q5's speed is :math:`v^* = v_{\max} / P` with :math:`P` the peak ratio of the fastest
    handle at the fastest moment: :math:`dv^*/dx = -v_{\max} P_x / P^2` (likewise);
  - Q1's table (every key handle at 0, 60, ..., 300 s) and Q4's S-curve length are
    differentiated directly (the largest change of any table entry is reported for Q1).

* the **near misses** behind each answer: the other contacts that come closest (Q2: other
  pairs' closest approaches before the stop; Q3: the other valleys along the path, and the
  clearance at the disc's edge), or the other moments a handle comes near the peak (Q5),
  each with its margin;
* the **nearest jumps**: the parameter values, on either side, at which a near miss
  becomes the answer's feature (a first-order estimate from the near miss's margin and
  its own derivative, refined by Newton's method on its valley), where the answer jumps
  (Q2: to the earlier contact) or bends (Q3: from the disc's edge).

From stated tolerances of a real dance (:data:`TOLERANCES`), :meth:`AnswerSensitivity.spread`
says how far each answer can move, and :meth:`AnswerSensitivity.trusted_decimals` how many of
its printed decimals survive.

Explained in chapter "How far the answers can be trusted" (``book/11_sensitivity.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .coiling import coil_in
from .collision import (
    bench_boxes,
    bench_outlines,
    box_separation,
    candidate_pairs,
    clearance,
    select_boxes,
)
from .contest import (
    HEAD_SPEED_M_S,
    KEY_HANDLES,
    MAX_HANDLE_SPEED_M_S,
    PITCH_M,
    RATIO,
    START_TURN,
    SUMMARY_TIMES_S,
    TURN_RADIUS_M,
    U_TURN_PITCH_M,
)
from .dragon import CONTEST_DRAGON, Dragon
from .head_speed import HeadSpeed, max_head_speed
from .paths import UTurnPath
from .pitch import MinPitch, _Tracked, clearance_along_path, min_pitch, motion_at_radius
from .stopping import CollisionStop, collision_stop
from .uturn import u_turn
from .validation import invalid

__all__ = [
    "PARAMETERS",
    "TOLERANCES",
    "AnswerSensitivity",
    "Effect",
    "NearMiss",
    "Settings",
    "sensitivity",
]

PARAMETERS = {
    # name: (unit, what it is)
    "width_m": ("m", "board width"),
    "hole_offset_m": ("m", "hole offset from a board's end"),
    "head_length_m": ("m", "head bench's board length"),
    "body_length_m": ("m", "body bench's board length"),
    "pitch_m": ("m", "pitch of the spiral(s)"),
    "head_speed_m_s": ("m/s", "head's speed"),
    "start_turn": ("turns", "turn the head starts on"),
    "turn_radius_m": ("m", "U-turn disc's radius"),
    "ratio": ("", "first arc's radius over the second's"),
}
"""The parameters, with their units and a phrase for a table."""

TOLERANCES = {
    "width_m": 0.001,
    "hole_offset_m": 0.001,
    "head_length_m": 0.002,
    "body_length_m": 0.002,
    "pitch_m": 0.005,
    "head_speed_m_s": 0.01,
    "start_turn": 0.01,
    "turn_radius_m": 0.01,
    "ratio": 0.01,
}
"""What a real dance could hold each parameter to (an assumption, stated in the book):
boards cut and drilled to 1-2 mm, a spiral painted to 5 mm, a head walking within 1 cm/s
of its pace, a start and a disc marked to about 1 cm, an arc ratio to 1 %."""

_BOARDS = ("hole_offset_m", "head_length_m", "body_length_m")  # the board's width: see Q2, Q3
_COIL_IN = ("pitch_m", "head_speed_m_s", "start_turn")
_QUESTION_PARAMETERS = {  # the parameters each answer depends on (Q1 and Q5: not the width)
    1: (*_BOARDS, *_COIL_IN),
    2: ("width_m", *_BOARDS, *_COIL_IN),
    3: ("width_m", *_BOARDS, "start_turn", "turn_radius_m"),
    4: ("pitch_m", "turn_radius_m", "ratio"),
    5: (*_BOARDS, "pitch_m", "turn_radius_m", "ratio"),
}


@dataclass(frozen=True)
class Settings:
    """Every parameter of the five questions (the contest's by default)."""

    dragon: Dragon = CONTEST_DRAGON
    pitch_m: float = PITCH_M
    head_speed_m_s: float = HEAD_SPEED_M_S
    start_turn: float = START_TURN
    turn_radius_m: float = TURN_RADIUS_M
    u_turn_pitch_m: float = U_TURN_PITCH_M
    ratio: float = RATIO
    speed_limit_m_s: float = MAX_HANDLE_SPEED_M_S

    def coil_in(self, times, dragon: Dragon | None = None):
        """:func:`dragon_lib.coil_in` at ``times`` with these settings (``dragon``: a prefix
        of theirs, for speed)."""
        return coil_in(
            times,
            self.pitch_m,
            dragon=self.dragon if dragon is None else dragon,
            head_speed=self.head_speed_m_s,
            start_turn=self.start_turn,
        )

    def get(self, name: str, question: int) -> float:
        if name in ("width_m", "hole_offset_m", "head_length_m", "body_length_m"):
            return float(getattr(self.dragon, name))
        if name == "pitch_m" and question in (4, 5):
            return self.u_turn_pitch_m
        return float(getattr(self, name))

    def with_(self, name: str, value: float, question: int) -> Settings:
        """These settings with parameter ``name`` set to ``value``."""
        if name in ("width_m", "hole_offset_m", "head_length_m", "body_length_m"):
            return replace(self, dragon=replace(self.dragon, **{name: value}))
        if name == "pitch_m" and question in (4, 5):
            return replace(self, u_turn_pitch_m=value)
        return replace(self, **{name: value})


@dataclass(frozen=True)
class NearMiss:
    """A contact (or peak) that comes close to deciding the answer instead.

    ``what``: the pair of benches (Q2, Q3) or the handle (Q5); ``where``: when (Q2, s) or
    where (Q3: the head's radius, m; Q5: the head's arc length, m); ``margin``: how far from
    it it is (a clearance, m; for Q5 the peak ratio less this one's).
    """

    what: tuple[int, ...]
    where: float
    margin: float

    @property
    def label(self) -> str:
        """``"benches 0, 11"`` or ``"handle 206"``."""
        kind = "benches" if len(self.what) == 2 else "handle"
        return f"{kind} {', '.join(map(str, self.what))}"


@dataclass(frozen=True)
class Effect:
    """One parameter's effect on one answer.

    Attributes
    ----------
    parameter : str
        A key of :data:`PARAMETERS`.
    value : float
        Its value in the settings.
    derivative : float
        ``d answer / d parameter`` (the answer's unit per the parameter's).
    jumps : tuple of (float, NearMiss)
        The nearest parameter values below and above ``value``, within ten tolerances
        (:data:`TOLERANCES`), at which one of the three closest near misses becomes the
        answer's feature, with that near miss; empty if none. Other changes further away
        (or of a contact that is not among the near misses) are not sought.
    """

    parameter: str
    value: float
    derivative: float
    jumps: tuple[tuple[float, NearMiss], ...] = ()

    @property
    def unit(self) -> str:
        return PARAMETERS[self.parameter][0]


@dataclass(frozen=True)
class AnswerSensitivity:
    """How one answer depends on the parameters (see the module doc)."""

    question: int
    answer: str
    value: float
    unit: str
    decimals: int  # decimals the contest's answer prints
    effects: tuple[Effect, ...]
    near_misses: tuple[NearMiss, ...]

    def spread(self, tolerances: dict | None = None) -> float:
        """How far the answer can move with every parameter within its tolerance, to first
        order (the sum of ``|derivative| * tolerance``), in the answer's unit."""
        tol = TOLERANCES if tolerances is None else tolerances
        return float(sum(abs(e.derivative) * tol[e.parameter] for e in self.effects))

    def jumps_within(self, tolerances: dict | None = None) -> list[tuple[str, float, NearMiss]]:
        """The jumps that lie within the tolerances: ``(parameter, value, near miss)``."""
        tol = TOLERANCES if tolerances is None else tolerances
        return [
            (e.parameter, x, miss)
            for e in self.effects
            for x, miss in e.jumps
            if abs(x - e.value) <= tol[e.parameter]
        ]

    def to_json(self) -> dict:
        """Plain floats, lists and strings (what ``sensitivity --json`` prints)."""

        def miss(n: NearMiss) -> dict:
            return {"what": list(n.what), "where": n.where, "margin": n.margin}

        return {
            "question": self.question,
            "answer": self.answer,
            "value": self.value,
            "unit": self.unit,
            "spread": self.spread(),
            "trusted_decimals": self.trusted_decimals(),
            "effects": [
                {
                    "parameter": e.parameter,
                    "value": e.value,
                    "unit": e.unit,
                    "derivative": e.derivative,
                    "tolerance": TOLERANCES[e.parameter],
                    "jumps": [{"at": x, "near_miss": miss(n)} for x, n in e.jumps],
                }
                for e in self.effects
            ],
            "near_misses": [miss(n) for n in self.near_misses],
        }

    def trusted_decimals(self, tolerances: dict | None = None) -> int:
        """How many decimals of the answer a real dance could trust: those above the
        spread (never more than the answer prints; 0 if a jump lies within tolerance)."""
        if self.jumps_within(tolerances):
            return 0
        spread = self.spread(tolerances)
        if spread == 0:
            return self.decimals
        return int(max(0, min(self.decimals, math.floor(-math.log10(2 * spread)))))


# ------------------------------------------------------------------------- helpers


def _step(value: float) -> float:
    return 1e-6 * max(1.0, abs(value))


def _derivative(f, x: float) -> float:
    """Central difference of ``f`` at ``x``, step 1e-6 (relative above 1)."""
    h = _step(x)
    return (f(x + h) - f(x - h)) / (2 * h)


def _pair_clearance_at(settings: Settings, t: float, pair: tuple[int, int]) -> float:
    """The exact clearance of ``pair`` at time ``t`` of the coil-in with ``settings``."""
    i, j = pair
    dragon = settings.dragon.prefix(j + 1)
    m = settings.coil_in([t], dragon)
    corners = bench_outlines(m.xy[0], dragon)
    return float(clearance(corners[i], corners[j]))


def _valley(f, where: float, width: float) -> tuple[float, float]:
    """Bounded Brent minimum of ``f`` in ``where +- width``: ``(argmin, min)``."""
    res = minimize_scalar(
        f, bounds=(where - width, where + width), method="bounded", options={"xatol": 1e-10}
    )
    return float(res.x), float(res.fun)


_JUMP_SPAN = 10  # jumps are sought within this many tolerances of the parameter's value


def _jumps(name: str, x0: float, near, margin) -> tuple[tuple[float, NearMiss], ...]:
    """For the three closest near misses, the parameter value at which the margin
    ``margin(miss, x)`` reaches zero (a first-order step from its derivative, then secant
    steps), the nearest below and the nearest above ``x0``, within ``_JUMP_SPAN``
    tolerances of it."""
    span = _JUMP_SPAN * TOLERANCES[name]
    found = {}
    for miss in near[:3]:
        try:
            slope = _derivative(lambda v, miss=miss: margin(miss, v), x0)
            xa, ma = x0, miss.margin
            xb = x0 - ma / slope if slope else math.nan
            for _ in range(8):
                if not math.isfinite(xb) or abs(xb - x0) > span:
                    xb = math.nan
                    break
                mb = margin(miss, xb)
                if abs(mb) < 1e-11:
                    break
                xa, ma, xb = xb, mb, xb - mb * (xb - xa) / (mb - ma)
            else:
                xb = math.nan
        except ValueError:  # a parameter left its valid range on the way
            xb = math.nan
        if math.isfinite(xb):
            side = "below" if xb < x0 else "above"
            if side not in found or abs(xb - x0) < abs(found[side][0] - x0):
                found[side] = (float(xb), miss)
    return tuple(found[s] for s in ("below", "above") if s in found)


# ---------------------------------------------------------------------- the questions


def _q1(settings: Settings, names) -> AnswerSensitivity:
    def table(s: Settings) -> np.ndarray:
        return s.coil_in(SUMMARY_TIMES_S).xy[:, list(KEY_HANDLES)]

    effects = []
    for name in names:
        x0 = settings.get(name, 1)
        h = _step(x0)
        change = (
            table(settings.with_(name, x0 + h, 1)) - table(settings.with_(name, x0 - h, 1))
        ) / (2 * h)
        effects.append(Effect(name, x0, float(np.linalg.norm(change, axis=-1).max())))
    return AnswerSensitivity(
        1, "largest change of a table position", 0.0, "m", 6, tuple(effects), ()
    )


def _q2_near_misses(settings: Settings, stop: CollisionStop, keep: int = 5) -> tuple[NearMiss, ...]:
    """Other pairs' closest approaches before the stop, polished (exact clearance)."""
    t = np.arange(0.0, stop.t - 0.5, 0.5)
    boxes = bench_boxes(settings.coil_in(t).xy, settings.dragon)
    k, i, j = candidate_pairs(boxes, 0.03)
    a = select_boxes(boxes, (k, i))
    b = select_boxes(boxes, (k, j))
    sep = box_separation(a, b)
    nb = settings.dragon.n_benches
    key = i * nb + j
    order = np.lexsort((sep, key))  # by pair, then by separation
    first = order[np.r_[True, np.diff(key[order]) != 0]]  # each pair's closest sample
    best = {(int(i[f]), int(j[f])): (float(t[k[f]]), float(sep[f])) for f in first}
    misses = []
    for pair, (tk, _) in sorted(best.items(), key=lambda kv: kv[1][1])[: 3 * keep]:
        lo_t = max(0.0, tk - 0.5)
        res = minimize_scalar(
            lambda tt, pair=pair: _pair_clearance_at(settings, tt, pair),
            bounds=(lo_t, min(tk + 0.5, stop.t - 1e-6)),
            method="bounded",
            options={"xatol": 1e-9},
        )
        if pair == tuple(stop.benches) and res.x > stop.t - 0.6:
            continue  # the final approach of the touching pair itself
        misses.append(NearMiss(pair, float(res.x), float(res.fun)))
    misses.sort(key=lambda n: n.margin)
    return tuple(misses[:keep])


def _q2(settings: Settings, names, stop: CollisionStop | None = None) -> AnswerSensitivity:
    if stop is None:
        stop = collision_stop(
            settings.pitch_m,
            dragon=settings.dragon,
            head_speed=settings.head_speed_m_s,
            start_turn=settings.start_turn,
        )
    if not stop.collides:
        raise invalid("settings", stop.outcome, "settings with which two benches touch (Q2)", "")
    pair, t0 = tuple(stop.benches), stop.t
    c_t = _derivative(lambda t: _pair_clearance_at(settings, t, pair), t0)
    near = _q2_near_misses(settings, stop)

    effects = []
    for name in names:
        x0 = settings.get(name, 2)
        c_x = _derivative(
            lambda v, name=name: _pair_clearance_at(settings.with_(name, v, 2), t0, pair), x0
        )
        rate = -c_x / c_t  # every moment of the coil-in shifts about as the stop does

        def margin(miss: NearMiss, x: float, name=name, x0=x0, rate=rate) -> float:
            s = settings.with_(name, x, 2)
            centre = miss.where + rate * (x - x0)
            return _valley(lambda tt: _pair_clearance_at(s, tt, miss.what), centre, 0.5)[1]

        effects.append(Effect(name, x0, rate, _jumps(name, x0, near, margin)))
    return AnswerSensitivity(2, "stop time", t0, "s", 6, tuple(effects), near)


def _q3_near_misses(settings: Settings, answer: MinPitch, keep: int = 5) -> tuple[NearMiss, ...]:
    """The other valleys of the clearance along the path at the answer's pitch, and the
    value at the disc's edge (pair of the closest two benches there)."""
    p = answer.pitch_m
    r = np.linspace(settings.turn_radius_m, settings.turn_radius_m + 2.0, 1001)
    value, i, j = clearance_along_path(p, r, dragon=settings.dragon, margin_m=0.03)
    misses = [NearMiss((int(i[0]), int(j[0])), float(r[0]), float(value[0]))]  # the disc's edge
    dips = np.flatnonzero((value[1:-1] < value[:-2]) & (value[1:-1] <= value[2:])) + 1
    crit = tuple(answer.critical.benches)
    for k in dips:
        pair = (int(i[k]), int(j[k]))
        if pair == crit and abs(r[k] - answer.critical.head_radius_m) < 0.01:
            continue
        misses.append(NearMiss(pair, float(r[k]), float(value[k])))
    edge, rest = misses[0], sorted(misses[1:], key=lambda n: n.margin)
    return (edge, *rest[: keep - 1])


def _q3_valley(settings: Settings, pitch: float, miss: NearMiss, edge: bool) -> float:
    """A near miss's margin at ``pitch``: at the disc's edge, the smallest separation of
    any pair with the head there; else the separation of its pair, smallest near its
    valley."""
    if edge:
        radius = [settings.turn_radius_m]
        return float(
            clearance_along_path(pitch, radius, dragon=settings.dragon, margin_m=0.05)[0][0]
        )
    i, j = miss.what
    xy = motion_at_radius(pitch, miss.where, dragon=settings.dragon.prefix(j + 1)).xy[0]
    front = float(np.hypot(*xy[i]))  # the pair's front handle, with the head at the valley
    return _Tracked((i, j), front, settings.turn_radius_m, settings.dragon)(pitch)


def _q3_disc_bends(settings: Settings, answer: MinPitch, edge: NearMiss):
    """Where the answer starts to move with the disc's radius ``R`` (it is flat in between):
    above, where the disc reaches the critical contact's radius (the valley is cut off);
    below, the largest radius under ``R`` at which some pair touches with the head there at
    the answer's pitch (from there the disc's edge decides)."""
    p, radius = answer.pitch_m, settings.turn_radius_m
    crit = answer.critical
    above = (float(crit.head_radius_m), NearMiss(tuple(crit.benches), crit.head_radius_m, 0.0))
    r = np.linspace(radius, 0.9 * radius, 501)
    value, i, j = clearance_along_path(p, r, dragon=settings.dragon, margin_m=0.03)
    hit = np.flatnonzero(value <= 0)
    if hit.size == 0:
        return (above,)
    k = int(hit[0])

    def at(x: float) -> float:
        return float(clearance_along_path(p, [x], dragon=settings.dragon, margin_m=0.03)[0][0])

    r_touch = float(brentq(at, r[k], r[k - 1], xtol=1e-12))
    below = (r_touch, NearMiss((int(i[k]), int(j[k])), r_touch, edge.margin))
    return (below, above)


def _q3(settings: Settings, names, answer: MinPitch | None = None) -> AnswerSensitivity:
    if answer is None:
        answer = min_pitch(
            settings.turn_radius_m, dragon=settings.dragon, start_turn=settings.start_turn
        )
    p0 = answer.pitch_m

    def g(s: Settings, p: float) -> float:
        return _Tracked.of(answer.critical, s.turn_radius_m, s.dragon)(p)

    g_p = _derivative(lambda p: g(settings, p), p0)
    near = _q3_near_misses(settings, answer)

    def answer_pitch(s: Settings) -> float:
        """The root of the critical pair's valley with settings ``s`` (two Newton steps)."""
        p = p0
        for _ in range(2):
            p -= g(s, p) / g_p
        return p

    effects = []
    for name in names:
        x0 = settings.get(name, 3)
        if name == "start_turn":  # the valley lies far inside the start: no effect
            effects.append(Effect(name, x0, 0.0))
            continue
        if name == "turn_radius_m":  # the disc only cuts the path short: flat, then bends
            effects.append(Effect(name, x0, 0.0, _q3_disc_bends(settings, answer, near[0])))
            continue
        g_x = _derivative(lambda v, name=name: g(settings.with_(name, v, 3), p0), x0)

        def margin(miss: NearMiss, x: float, name=name) -> float:
            # the near miss at the answer's own pitch for these settings: when it reaches
            # zero there, the critical pair changes (or the edge of the disc decides)
            s = settings.with_(name, x, 3)
            return _q3_valley(s, answer_pitch(s), miss, miss is near[0])

        effects.append(Effect(name, x0, -g_x / g_p, _jumps(name, x0, near, margin)))
    return AnswerSensitivity(3, "smallest pitch", p0, "m", 6, tuple(effects), near)


def _q4(settings: Settings, names) -> AnswerSensitivity:
    def length(s: Settings) -> float:
        return UTurnPath(
            pitch_m=s.u_turn_pitch_m, turn_radius_m=s.turn_radius_m, ratio=s.ratio
        ).length

    effects = tuple(
        Effect(
            n,
            settings.get(n, 4),
            _derivative(lambda v, n=n: length(settings.with_(n, v, 4)), settings.get(n, 4)),
        )
        for n in names
    )
    return AnswerSensitivity(4, "S-curve length", length(settings), "m", 6, effects, ())


def _q5(settings: Settings, names, answer: HeadSpeed | None = None) -> AnswerSensitivity:
    if answer is None:
        answer = max_head_speed(
            settings.speed_limit_m_s,
            settings.u_turn_pitch_m,
            ratio=settings.ratio,
            turn_radius=settings.turn_radius_m,
            dragon=settings.dragon,
        )
    s_star, handles = answer.head_arc_m, answer.handles

    def peak(s: Settings) -> float:
        m = u_turn(
            [s_star], s.u_turn_pitch_m, ratio=s.ratio, turn_radius=s.turn_radius_m, dragon=s.dragon
        )
        return float(m.speed[0, list(handles)].max())

    p0 = peak(settings)
    arc, ratio, which = answer.scan
    tops = np.flatnonzero((ratio[1:-1] > ratio[:-2]) & (ratio[1:-1] >= ratio[2:])) + 1
    near = sorted(
        (
            NearMiss((int(which[k]),), float(arc[k]), float(answer.peak_ratio - ratio[k]))
            for k in tops
            if abs(arc[k] - s_star) > 0.5
        ),
        key=lambda n: n.margin,
    )[:3]
    effects = tuple(
        Effect(
            n,
            settings.get(n, 5),
            -settings.speed_limit_m_s
            / p0**2
            * _derivative(lambda v, n=n: peak(settings.with_(n, v, 5)), settings.get(n, 5)),
        )
        for n in names
    )
    return AnswerSensitivity(
        5, "largest head speed", answer.speed_m_s, "m/s", 6, effects, tuple(near)
    )


def sensitivity(
    questions=(1, 2, 3, 4, 5), settings: Settings | None = None, *, solved=None
) -> tuple[AnswerSensitivity, ...]:
    """How each answer depends on each parameter (see the module doc).

    Parameters
    ----------
    questions : sequence of int
        Which questions (1 to 5).
    settings : Settings, optional
        The parameters (default: the contest's).
    solved : dragon_lib.answers.Answers, optional
        Answers already computed with these settings (saves recomputing them).

    Returns
    -------
    tuple of AnswerSensitivity
        One per question, in the order asked.
    """
    settings = Settings() if settings is None else settings
    out = []
    for q in questions:
        if q not in _QUESTION_PARAMETERS:
            raise invalid("questions", q, "integers from 1 to 5", "")
        names = _QUESTION_PARAMETERS[q]
        if q == 1:
            out.append(_q1(settings, names))
        elif q == 2:
            out.append(_q2(settings, names, solved.stop if solved is not None else None))
        elif q == 3:
            out.append(_q3(settings, names, solved.q3 if solved is not None else None))
        elif q == 4:
            out.append(_q4(settings, names))
        else:
            out.append(_q5(settings, names, solved.q5 if solved is not None else None))
    return tuple(out)
