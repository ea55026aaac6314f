import re

import numpy as np
import pytest

from dragon_lib import CONTEST_DRAGON, Dragon


def test_contest_dragon_geometry():
    d = CONTEST_DRAGON
    assert d.n_benches == 223 and d.n_handles == 224
    assert d.lengths_m[0] == 3.41 and np.all(d.lengths_m[1:] == 2.20)
    np.testing.assert_allclose(d.spacings_m[0], 2.86, rtol=0, atol=1e-15)
    np.testing.assert_allclose(d.spacings_m[1:], 1.65, rtol=0, atol=1e-15)


def test_handle_labels():
    labels = CONTEST_DRAGON.handle_labels()
    assert len(labels) == 224
    assert labels[:2] == ["龙头", "第1节龙身"]
    assert labels[221] == "第221节龙身"
    assert labels[-2:] == ["龙尾", "龙尾（后）"]


def test_small_dragon():
    d = Dragon(n_benches=5, head_length_m=1.0, body_length_m=0.8, hole_offset_m=0.1)
    np.testing.assert_allclose(d.spacings_m, [0.8, 0.6, 0.6, 0.6, 0.6])
    assert d.handle_labels() == [
        "龙头",
        "第1节龙身",
        "第2节龙身",
        "第3节龙身",
        "龙尾",
        "龙尾（后）",
    ]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"n_benches": 1}, "n_benches = 1"),
        ({"n_benches": 2.5}, "n_benches = 2.5"),
        ({"head_length_m": -3.0}, "head_length_m = -3.0 m"),
        ({"body_length_m": float("nan")}, "body_length_m = nan m"),
        ({"width_m": 0}, "width_m = 0 m"),
        (
            {"body_length_m": 0.5},
            "body_length_m = 0.5 m is invalid; valid range: body_length_m > 2 * hole_offset_m = 0.55 m",
        ),
        ({"head_length_m": 0.55}, "head_length_m = 0.55 m"),
    ],
)
def test_bad_dragon_is_rejected(kwargs, message):
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        Dragon(**kwargs)


def test_handle_names_match_labels():
    names = CONTEST_DRAGON.handle_names()
    assert len(names) == len(CONTEST_DRAGON.handle_labels()) == 224
    assert names[:2] == ["head", "body 1"] and names[221] == "body 221"
    assert names[-2:] == ["tail", "tail (rear)"]


def test_prefix_is_the_front_of_the_dragon():
    dragon = Dragon(n_benches=10, head_length_m=3.0)
    front = dragon.prefix(4)
    assert front.n_benches == 4 and front.head_length_m == 3.0
    np.testing.assert_array_equal(front.spacings_m, dragon.spacings_m[:4])
    assert dragon.prefix(1).n_benches == 2 and dragon.prefix(50) == dragon


def test_handle_names():
    from dragon_lib.dragon import handle_name

    names = [handle_name(k) for k in (0, 1, 51, 221, 222, 223)]
    assert names == ["head", "body 1", "body 51", "body 221", "tail", "tail (rear)"]
    small = Dragon(n_benches=4)
    assert [handle_name(k, small) for k in range(5)] == [
        "head",
        "body 1",
        "body 2",
        "tail",
        "tail (rear)",
    ]


@pytest.mark.parametrize(
    "k, message",
    [
        (224, "k = 224 is invalid; valid range: integer 0 <= k <= 223"),
        (-1, "k = -1 is invalid; valid range: integer 0 <= k <= 223"),
        (1.0, "k = 1.0 is invalid"),
    ],
)
def test_handle_name_rejects_a_handle_the_dragon_does_not_have(k, message):
    from dragon_lib.dragon import handle_name

    with pytest.raises(ValueError, match="^" + re.escape(message)):
        handle_name(k)


def test_bench_names():
    assert [CONTEST_DRAGON.bench_name(k) for k in (0, 1, 221, 222)] == [
        "head bench",
        "body bench 1",
        "body bench 221",
        "tail bench",
    ]
    with pytest.raises(
        ValueError, match=r"^k = 223 is invalid; valid range: integer 0 <= k <= 222"
    ):
        CONTEST_DRAGON.bench_name(223)
