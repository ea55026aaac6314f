"""Plane vectors' dot products and lengths over their last axis, written out.

numpy's reductions over a last axis of two components (``np.sum(..., axis=-1)``,
``np.linalg.norm(..., axis=-1)``) cost several times the arithmetic they do; these do the
same arithmetic in the same order (the first component's term plus the second's), so
their results are bitwise the same for real ``(..., 2)`` arrays.
"""

from __future__ import annotations

import numpy as np

__all__ = ["dot", "norm"]


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.sum(a * b, axis=-1)`` for ``(..., 2)`` arrays (broadcast together)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def norm(v: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(v, axis=-1)`` for a real ``(..., 2)`` array."""
    x, y = v[..., 0], v[..., 1]
    return np.sqrt(x * x + y * y)
