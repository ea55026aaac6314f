"""The dragon as data: bench count, board lengths, hole offset and width.

A bench of board length ``L`` has two holes whose centres lie ``hole_offset`` from
the nearest end of the board, so the distance between its two handle centres is

    d = L - 2 * hole_offset,

286 cm on the contest's head bench (341 cm board) and 165 cm on every other bench
(220 cm board).  The chain has ``n_benches + 1`` handles: the front handle of every
bench, plus the tail's rear handle.

Explained in chapter "The problem" (``book/02_problem.md``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .validation import check_integer, check_positive, invalid

__all__ = ["CONTEST_DRAGON", "Dragon", "handle_name"]


@dataclass(frozen=True)
class Dragon:
    """A bench dragon: a head bench, ``n_benches - 2`` body benches and a tail bench.

    Parameters
    ----------
    n_benches : int
        Number of benches, head and tail included (>= 2). Contest: 223.
    head_length_m : float
        Board length of the head bench, m. Contest: 3.41.
    body_length_m : float
        Board length of every body bench and of the tail bench, m. Contest: 2.20.
    width_m : float
        Board width, m. Contest: 0.30.
    hole_offset_m : float
        Distance from a hole centre to the nearest end of its board, m. Contest: 0.275.

    Raises
    ------
    ValueError
        If a length is not a positive finite number, if there are fewer than two
        benches, or if a board is not longer than its two hole offsets.
    """

    n_benches: int = 223
    head_length_m: float = 3.41
    body_length_m: float = 2.20
    width_m: float = 0.30
    hole_offset_m: float = 0.275

    def __post_init__(self) -> None:
        check_integer("n_benches", self.n_benches, low=2)
        for name in ("head_length_m", "body_length_m", "width_m", "hole_offset_m"):
            check_positive(name, getattr(self, name), "m")
        for name in ("head_length_m", "body_length_m"):
            length = getattr(self, name)
            if length <= 2 * self.hole_offset_m:
                raise invalid(
                    name,
                    length,
                    f"{name} > 2 * hole_offset_m = {2 * self.hole_offset_m!r} m "
                    "(a board must be longer than its two hole offsets)",
                    "m",
                )

    @property
    def n_handles(self) -> int:
        """Number of handles: one front handle per bench plus the tail's rear handle."""
        return self.n_benches + 1

    @property
    def lengths_m(self) -> np.ndarray:
        """Board length of every bench, head first, m, shape ``(n_benches,)``."""
        lengths = np.full(self.n_benches, float(self.body_length_m))
        lengths[0] = self.head_length_m
        return lengths

    @property
    def spacings_m(self) -> np.ndarray:
        """Handle-to-handle distance on every bench, head first, m, shape ``(n_benches,)``.

        Bench ``i`` joins handle ``i`` (its front handle) to handle ``i + 1``.
        """
        return self.lengths_m - 2 * self.hole_offset_m

    def prefix(self, n_benches: int) -> Dragon:
        """The first ``n_benches`` benches (at least 2, at most all): the same boards, so
        their handles move exactly like the first ``n_benches + 1`` handles of this dragon."""
        return replace(self, n_benches=max(2, min(int(n_benches), self.n_benches)))

    def handle_names(self) -> list[str]:
        """English names of the handles: ``head``, ``body 1``, ..., ``tail``, ``tail (rear)``."""
        body = [f"body {k}" for k in range(1, self.n_benches - 1)]
        return ["head", *body, "tail", "tail (rear)"]

    def bench_name(self, k: int) -> str:
        """English name of bench ``k`` (it joins handles ``k`` and ``k + 1``)."""
        check_integer("k", k, low=0, high=self.n_benches - 1)
        if k == 0:
            return "head bench"
        return "tail bench" if k == self.n_benches - 1 else f"body bench {k}"

    def handle_labels(self) -> list[str]:
        """Contest names of the handles, e.g. ``龙头``, ``第1节龙身``, ``龙尾``, ``龙尾（后）``."""
        body = [f"第{k}节龙身" for k in range(1, self.n_benches - 1)]
        return ["龙头", *body, "龙尾", "龙尾（后）"]


CONTEST_DRAGON = Dragon()
"""The contest's dragon: 223 benches, head 341 cm, others 220 cm, 30 cm wide, holes 27.5 cm in."""


def handle_name(k: int, dragon: Dragon = CONTEST_DRAGON) -> str:
    """English name of handle ``k`` of ``dragon``: ``head``, ``body k``, ``tail`` or ``tail (rear)``.

    Parameters
    ----------
    k : int
        Handle index, 0 (the head's front handle) to ``dragon.n_handles - 1`` (the tail's
        rear handle).
    dragon : Dragon
        The dragon (default: the contest's).

    Returns
    -------
    str
        The name the figures label the handle with, ``dragon.handle_names()[k]``.

    Raises
    ------
    ValueError
        If ``k`` is not an integer in ``0 .. dragon.n_handles - 1``.

    Notes
    -----
    The numbering is explained in chapter "The problem" (``book/02_problem.md``).
    """
    return dragon.handle_names()[check_integer("k", k, low=0, high=dragon.n_handles - 1)]
