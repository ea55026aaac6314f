"""Bench rectangles and their signed clearance, against an independent polygon library
(shapely), on random and near-contact configurations; the broad phase against brute force;
the closest points that realise a clearance, and the configurations that picture the model."""

import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import brentq
from shapely.geometry import Point, Polygon

import dragon_lib
from dragon_lib import CONTEST_DRAGON, Dragon
from dragon_lib.collision import (
    EDGES,
    Boxes,
    adjacent_pair,
    bench_boxes,
    bench_outlines,
    bench_pairs,
    bench_rectangle,
    bounding_radius,
    box_separation,
    broad_phase_pair,
    candidate_pairs,
    clearance,
    closest_points,
    closing_pair,
    contact_features,
    min_separation,
    outlines,
    separation,
)

RNG = np.random.default_rng(20240906)


def _random_rectangles(n, rng=RNG, spread=1.5):
    front = rng.uniform(-spread, spread, (n, 2))
    rear = front + rng.normal(size=(n, 2))
    offset = rng.uniform(0.05, 0.4, n)[:, None]
    width = rng.uniform(0.1, 0.6, n)[:, None]
    return outlines(front, rear, offset, width)


def _shapely(corners):
    return [Polygon(c) for c in corners]


def test_outline_dimensions():
    m = dragon_lib.coil_in([0.0, 200.0])
    corners = bench_outlines(m.xy)
    long_side = np.linalg.norm(corners[..., 0, :] - corners[..., 3, :], axis=-1)
    short_side = np.linalg.norm(corners[..., 0, :] - corners[..., 1, :], axis=-1)
    lengths = np.broadcast_to(dragon_lib.CONTEST_DRAGON.lengths_m, long_side.shape)
    np.testing.assert_allclose(long_side, lengths, rtol=0, atol=1e-12)
    np.testing.assert_allclose(short_side, np.full(short_side.shape, 0.30), rtol=0, atol=1e-12)


def test_clearance_matches_shapely_on_random_pairs():
    a, b = _random_rectangles(3000), _random_rectangles(3000)
    c = clearance(a, b)
    pa, pb = _shapely(a), _shapely(b)
    apart = np.array([not p.intersects(q) for p, q in zip(pa, pb, strict=True)])
    assert 300 < apart.sum() < 2700  # both kinds are well represented
    np.testing.assert_array_equal(c > 0, apart)
    distance = np.array([p.distance(q) for p, q in zip(pa, pb, strict=True)])
    np.testing.assert_allclose(c[apart], distance[apart], rtol=0, atol=1e-12)
    # penetration depth: translating b by -c along the best axis must just separate them
    s = separation(a, b)
    np.testing.assert_array_equal(s > 0, apart)
    assert np.all(s[apart] <= c[apart] + 1e-15)
    np.testing.assert_allclose(s[~apart], c[~apart], rtol=0, atol=0)


@pytest.mark.slow
def test_clearance_matches_shapely_near_contact():
    """Slide one rectangle along the line of centres to the moment it just touches the
    other (the overlapping set of shifts is an interval: one root on the way out), then
    step 2e-9 m either way: shapely and the clearance must agree on the sign."""
    a, b = _random_rectangles(1000), _random_rectangles(1000)
    for ai, bi in zip(a, b, strict=True):
        direction = bi.mean(0) - ai.mean(0)
        centres_apart = np.linalg.norm(direction)
        direction /= centres_apart

        def gap(lam, ai=ai, bi=bi, direction=direction):
            return float(clearance(ai, bi + lam * direction))

        lam = brentq(gap, -centres_apart, 10.0, xtol=1e-15)  # centres coincide .. far apart
        assert abs(gap(lam)) < 1e-12
        for eps, overlapping in ((2e-9, False), (-2e-9, True)):
            moved = bi + (lam + eps) * direction
            assert Polygon(ai).intersects(Polygon(moved)) == overlapping
            assert (gap(lam + eps) > 0) == (not overlapping)
            assert abs(gap(lam + eps)) <= 2e-9 + 1e-15


def test_box_separation_equals_corner_separation():
    m = dragon_lib.coil_in([100.0, 412.0])
    corners = bench_outlines(m.xy)
    boxes = bench_boxes(m.xy)
    i, j = bench_pairs(223)
    sep_corners = separation(corners[:, i], corners[:, j])
    sep_boxes = box_separation(*(type(boxes)(*(f[:, idx] for f in boxes)) for idx in (i, j)))
    np.testing.assert_allclose(sep_boxes, sep_corners, rtol=0, atol=1e-13)


@given(st.floats(0.3, 1.2), st.floats(0.0, 0.9), st.floats(0.0, 0.5))
def test_broad_phase_keeps_every_close_pair(pitch, fraction, margin):
    """Against brute force over all non-adjacent pairs: nothing within the margin is lost."""
    dragon = dragon_lib.Dragon(n_benches=60)
    t = fraction * dragon_lib.centre_time(pitch)
    m = dragon_lib.coil_in([t, t + 3.0], pitch, dragon=dragon)
    boxes = bench_boxes(m.xy, dragon)
    k, i, j = candidate_pairs(boxes, margin)
    found = set(zip(k.tolist(), i.tolist(), j.tolist(), strict=True))
    corners = bench_outlines(m.xy, dragon)
    pi, pj = bench_pairs(dragon.n_benches)
    for moment in range(2):
        c = clearance(corners[moment, pi], corners[moment, pj])
        for a, b in zip(pi[c <= margin], pj[c <= margin], strict=True):
            assert (moment, a, b) in found
    value, bi, bj = min_separation(boxes, margin)
    for moment in range(2):
        brute = separation(corners[moment, pi], corners[moment, pj]).min()
        assert value[moment] == pytest.approx(min(brute, margin), abs=1e-13)


def test_contact_features_name_the_touching_corner_and_edge():
    # bench a along +x (front at x = 1); bench b above it, tilted, one corner dipping in
    a = outlines(np.array([1.0, 0.0]), np.array([-1.0, 0.0]), 0.25, 0.3)
    b = outlines(np.array([0.5, 1.6]), np.array([0.2, 0.2]), 0.25, 0.3)
    contact = contact_features(a, b, 0, 5)
    # b's rear end points down at a's left side (+y is a's left, travelling along +x)
    assert contact.edge_bench == 0 and contact.edge == "left side"
    assert contact.corner_bench == 5 and contact.corner.startswith("rear")
    contact = contact_features(b, a, 5, 0)
    assert contact.edge_bench == 0 and contact.edge == "left side"
    assert set(EDGES) == {"front end", "right side", "rear end", "left side"}


# --- closest_points -------------------------------------------------------------------------


def _rect(front, angle_deg, length=1.65):
    a = np.radians(angle_deg)
    front = np.asarray(front, float)
    rear = front - length * np.array([np.cos(a), np.sin(a)])
    return outlines(front, rear, 0.275, 0.30)


def _on_boundary(p, rect, tol=1e-9):
    """Distance from ``p`` to the boundary of ``rect`` is ~0."""
    d = np.inf
    for k in range(4):
        s0, s1 = rect[k], rect[(k + 1) % 4]
        t = np.clip(np.dot(p - s0, s1 - s0) / np.dot(s1 - s0, s1 - s0), 0, 1)
        d = min(d, np.linalg.norm(p - (s0 + t * (s1 - s0))))
    return d < tol


@given(
    x=st.floats(-3, 3),
    y=st.floats(0.6, 3),
    angle=st.floats(-180, 180),
)
def test_closest_points_realise_the_clearance_when_apart(x, y, angle):
    a = _rect((0.8, 0.0), 0.0)
    b = _rect((x, y), angle)
    c = float(clearance(a, b))
    if c <= 1e-9:
        return
    p, q = closest_points(a, b)
    assert np.linalg.norm(p - q) == pytest.approx(c, abs=1e-12)
    assert _on_boundary(p, a) and _on_boundary(q, b)


def test_closest_points_agree_with_shapely_when_apart():
    a, b = _random_rectangles(400), _random_rectangles(400)
    for ai, bi in zip(a, b, strict=True):
        pa, pb = Polygon(ai), Polygon(bi)
        if pa.intersects(pb):
            continue
        p, q = closest_points(ai, bi)
        assert np.linalg.norm(p - q) == pytest.approx(pa.distance(pb), abs=1e-12)


def test_closest_points_overlapping_draws_the_penetration_depth():
    a = _rect((1.65, 0.0), 0.0)
    # b's highest corner 4 cm inside a's right side (y = -0.15)
    b = _rect((1.0, -0.15 + 0.04 - 0.15), 0.0)  # parallel, shifted: overlap 4 cm
    c = float(clearance(a, b))
    assert c == pytest.approx(-0.04, abs=1e-12)
    p, q = closest_points(a, b)
    assert np.linalg.norm(p - q) == pytest.approx(0.04, abs=1e-12)
    # p on (or in) a, q on (or in) b
    assert Polygon(a).buffer(1e-12).contains(Point(p))
    assert Polygon(b).buffer(1e-12).contains(Point(q))


# --- the configurations that picture the model ----------------------------------------------


def test_bench_rectangle_is_a_bench_of_bench_outlines():
    m = dragon_lib.coil_in([300.0])
    corners = bench_outlines(m.xy[0])
    for k in (0, 1, 100, 222):
        np.testing.assert_array_equal(bench_rectangle(m.xy[0, k], m.xy[0, k + 1]), corners[k])


def test_bounding_radius_passes_through_every_corner():
    dragon = dragon_lib.CONTEST_DRAGON
    rho = bounding_radius(dragon)
    corners = bench_rectangle((1.65, 0.0), (0.0, 0.0), dragon)
    np.testing.assert_allclose(np.linalg.norm(corners - corners.mean(0), axis=1), rho, atol=1e-15)
    boxes = bench_boxes(dragon_lib.coil_in([0.0]).xy)
    assert np.hypot(boxes.half_length, boxes.half_width)[0, 1:] == pytest.approx(rho, abs=1e-12)


def test_adjacent_pair_shares_a_handle_and_overlaps():
    dragon = dragon_lib.CONTEST_DRAGON
    pair = adjacent_pair(dragon)
    np.testing.assert_array_equal(pair.handles[1], [0.0, 0.0])
    spacing = np.linalg.norm(np.diff(pair.handles, axis=0), axis=1)
    np.testing.assert_allclose(spacing, dragon.spacings_m[-1], atol=1e-15)
    assert float(clearance(pair.ahead, pair.behind)) < 0  # stacked round the shared handle
    long_side = np.linalg.norm(pair.behind[0] - pair.behind[3])
    assert long_side == pytest.approx(dragon.lengths_m[-1], abs=1e-12)


@given(st.floats(-0.29, 0.29))
def test_closing_pair_has_the_asked_clearance(gap):
    a, b = closing_pair(gap)
    assert float(clearance(a, b)) == pytest.approx(gap, abs=1e-12)
    apart = not Polygon(a).intersects(Polygon(b))
    if abs(gap) > 1e-9:
        assert apart == (gap > 0)
        if apart:
            assert Polygon(a).distance(Polygon(b)) == pytest.approx(gap, abs=1e-12)
    p, q = closest_points(a, b)
    assert np.linalg.norm(p - q) == pytest.approx(abs(gap), abs=1e-12)


def test_broad_phase_pair_is_left_out_by_the_broad_phase():
    margin = 0.1
    pair = broad_phase_pair(margin_m=margin)
    assert pair.gap_m == pytest.approx(4 * margin, abs=1e-12)
    assert float(clearance(pair.a, pair.b)) >= pair.gap_m  # each board inside its circle
    for corners, centre in ((pair.a, pair.centre_a), (pair.b, pair.centre_b)):
        assert np.linalg.norm(corners - centre, axis=1).max() <= pair.radius_m + 1e-12
    # three benches (a, one far away, b): candidate_pairs keeps none with this margin
    d = dragon_lib.CONTEST_DRAGON.spacings_m[-1]
    u = [(1.0, 0.0), (1.0, 0.0), (np.cos(np.radians(20)), np.sin(np.radians(20)))]
    boxes = Boxes(
        np.array([[pair.centre_a, (50.0, 50.0), pair.centre_b]]),
        np.array([u]),
        np.full((1, 3), 0.5 * d + 0.275),
        np.full((1, 3), 0.15),
    )
    assert candidate_pairs(boxes, margin)[0].size == 0
    assert candidate_pairs(boxes, 4.01 * margin)[0].size == 1  # a wider margin keeps it


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: closing_pair(0.3), "gap_m = 0.3 m is invalid; valid range: -0.3 < gap_m < 0.3"),
        (lambda: closing_pair(0.1, tilt_deg=90), "tilt_deg = 90 deg is invalid"),
        (
            lambda: broad_phase_pair(margin_m=0),
            "margin_m = 0 m is invalid; valid range: margin_m > 0",
        ),
        (lambda: adjacent_pair(turn_deg=float("nan")), "turn_deg = nan deg is invalid"),
        (
            lambda: min_separation(bench_boxes(dragon_lib.coil_in([0.0]).xy), -0.1),
            "margin_m = -0.1 m is invalid; valid range: margin_m >= 0 (finite)",
        ),
        (
            lambda: candidate_pairs(bench_boxes(dragon_lib.coil_in([0.0]).xy), float("inf")),
            "margin_m = inf m is invalid",
        ),
        (
            lambda: bench_outlines(np.zeros((3, 2))),
            "xy.shape = (3, 2) is invalid; valid range: (..., 224, 2), one point per handle",
        ),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        call()


# --- bench outlines: the rectangles every check and figure uses ---------------------------

TOL = 1e-12


@pytest.fixture(scope="module")
def coil_motion():
    return dragon_lib.coil_in(np.arange(0.0, 301.0, 60.0))


def random_chain(rng: np.random.Generator, dragon: Dragon, lead: tuple = ()) -> np.ndarray:
    """Handle centres at exactly the dragon's spacings, in random directions, shape lead + (n, 2)."""
    angle = rng.uniform(-np.pi, np.pi, lead + (dragon.n_benches,))
    steps = dragon.spacings_m[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    start = rng.uniform(-10, 10, lead + (1, 2))
    return np.concatenate([start, start - np.cumsum(steps, axis=-2)], axis=-2)


def check_rectangles(xy: np.ndarray, dragon: Dragon) -> None:
    corners = bench_outlines(xy, dragon)
    assert corners.shape == xy.shape[:-2] + (dragon.n_benches, 4, 2)
    c0, c1, c2, c3 = (corners[..., j, :] for j in range(4))
    side = lambda p, q: np.linalg.norm(q - p, axis=-1)  # noqa: E731
    length = np.broadcast_to(dragon.spacings_m + 2 * dragon.hole_offset_m, corners.shape[:-2])
    for p, q in ((c1, c2), (c3, c0)):  # the long sides
        np.testing.assert_allclose(side(p, q), length, rtol=0, atol=TOL)
    for p, q in ((c0, c1), (c2, c3)):  # the short sides (front and rear ends)
        np.testing.assert_allclose(side(p, q), dragon.width_m, rtol=0, atol=TOL)
    # right angles: a long side is perpendicular to a short side
    np.testing.assert_allclose(np.sum((c1 - c0) * (c2 - c1), axis=-1), 0.0, rtol=0, atol=TOL)
    # handle centres on the axis (midpoints of the ends), hole_offset in from each end
    front_mid, rear_mid = 0.5 * (c0 + c1), 0.5 * (c2 + c3)
    front, rear = xy[..., :-1, :], xy[..., 1:, :]
    axis = (front_mid - rear_mid) / side(rear_mid, front_mid)[..., None]
    for handle, end, sign in ((front, front_mid, 1.0), (rear, rear_mid, -1.0)):
        np.testing.assert_allclose(
            end, handle + sign * dragon.hole_offset_m * axis, rtol=0, atol=TOL
        )
        off_axis = (handle - rear_mid)[..., 0] * axis[..., 1] - (handle - rear_mid)[..., 1] * axis[
            ..., 0
        ]
        np.testing.assert_allclose(off_axis, 0.0, rtol=0, atol=TOL)
    np.testing.assert_allclose(side(front, front_mid), dragon.hole_offset_m, rtol=0, atol=TOL)
    np.testing.assert_allclose(side(rear, rear_mid), dragon.hole_offset_m, rtol=0, atol=TOL)


def test_outlines_are_the_contest_benches_on_a_random_chain():
    check_rectangles(random_chain(np.random.default_rng(1), CONTEST_DRAGON), CONTEST_DRAGON)


def test_outlines_vectorise_over_leading_axes(coil_motion):
    xy = random_chain(np.random.default_rng(2), CONTEST_DRAGON, lead=(3, 2))
    corners = bench_outlines(xy)
    check_rectangles(xy, CONTEST_DRAGON)
    np.testing.assert_array_equal(corners[2, 1], bench_outlines(xy[2, 1]))
    assert bench_outlines(coil_motion.xy).shape == (len(coil_motion.t), 223, 4, 2)


@given(
    n=st.integers(2, 12),
    body=st.floats(0.8, 4.0),
    head=st.floats(0.8, 4.0),
    width=st.floats(0.05, 0.6),
    offset=st.floats(0.05, 0.35),
    seed=st.integers(0, 2**32 - 1),
)
def test_outlines_for_random_dragons(n, body, head, width, offset, seed):
    dragon = Dragon(n, head_length_m=head, body_length_m=body, width_m=width, hole_offset_m=offset)
    check_rectangles(random_chain(np.random.default_rng(seed), dragon), dragon)


def test_outlines_on_the_coil_in_motion(coil_motion):
    """On the library's own motion the long side is the board length (the chain keeps spacing)."""
    corners = bench_outlines(coil_motion.xy)
    long_side = np.linalg.norm(corners[..., 2, :] - corners[..., 1, :], axis=-1)
    lengths = np.broadcast_to(CONTEST_DRAGON.lengths_m, long_side.shape)
    np.testing.assert_allclose(long_side, lengths, rtol=0, atol=1e-9)


def test_outlines_reject_a_wrong_handle_count():
    with pytest.raises(ValueError, match=r"\(\.\.\., 224, 2\)"):
        bench_outlines(np.zeros((223, 2)))
