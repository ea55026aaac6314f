"""Bench rectangles and their signed clearance, against an independent polygon library
(shapely), on random and near-contact configurations; the broad phase against brute force."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import brentq
from shapely.geometry import Polygon

import dragon_lib
from dragon_lib.collision import (
    EDGES,
    bench_boxes,
    bench_outlines,
    bench_pairs,
    box_separation,
    candidate_pairs,
    clearance,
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
