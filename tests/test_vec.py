"""dragon_lib._vec: the written-out dot products and lengths are numpy's, bit for bit."""

import numpy as np
import pytest

from dragon_lib._vec import dot, norm


@pytest.mark.parametrize("shape", [(2,), (7, 2), (3, 224, 2), (5, 4, 3, 2)])
def test_bitwise_numpy(shape):
    rng = np.random.default_rng(sum(shape))
    a = rng.normal(size=shape) * 10.0 ** rng.integers(-8, 9, size=shape)
    b = rng.normal(size=shape)
    assert np.array_equal(norm(a), np.linalg.norm(a, axis=-1))
    assert np.array_equal(dot(a, b), np.sum(a * b, axis=-1))
    one = b[..., :1, :] if b.ndim > 1 else b  # broadcast against a
    assert np.array_equal(dot(a, one), np.sum(a * one, axis=-1))


def test_special_values_as_numpy():
    v = np.array([[0.0, 0.0], [np.inf, 1.0], [np.nan, 1.0], [-3.0, 4.0], [1e-200, 1e-200]])
    assert np.array_equal(norm(v), np.linalg.norm(v, axis=-1), equal_nan=True)
