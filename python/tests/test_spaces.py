"""Spaces from Python: vectorised distances, wrap-around, quaternion sign, sampling bounds,
property tests of the metric axioms with hypothesis."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cfree

SPACES = [
    cfree.RealVector([0, 0, 0], [1, 2, 3]),
    cfree.RealVector([0, 0], [1, 1], p=1),
    cfree.RealVector([0, 0], [1, 1], p=float("inf")),
    cfree.SO2(),
    cfree.SO3(),
    cfree.SE2([0, 0], [1, 1]),
    cfree.SE3([0, 0, 0], [1, 1, 1], weights=(2.0, 0.5)),
    cfree.Compound([(cfree.SE2([0, 0], [1, 1]), 1.0), (cfree.SO2(), 2.0)], p=1),
]


@pytest.mark.parametrize("space", SPACES, ids=repr)
def test_vectorised_distance_equals_the_loop(space):
    a = space.sample(50, seed=1)
    b = space.sample(50, seed=2)
    d = space.distance(a, b)
    assert d.shape == (50,)
    np.testing.assert_array_equal(d, [space.distance(x, y) for x, y in zip(a, b)])
    one = space.distance(a[0], b)
    np.testing.assert_array_equal(one, [space.distance(a[0], y) for y in b])
    assert all(space.satisfies_bounds(q) for q in a)
    for sampler in ["random", "halton", "hammersley", "sobol"]:
        s = space.sample(20, sampler=sampler)
        assert s.shape == (20, space.dim) and space.satisfies_bounds(s)


def test_known_values():
    so2 = cfree.SO2()
    assert so2.distance([3.0], [-3.0]) == pytest.approx(2 * np.pi - 6)
    so3 = cfree.SO3()
    h = np.sqrt(0.5)
    assert so3.distance([0, 0, 0, 1], [0, 0, h, h]) == pytest.approx(np.pi / 2)
    assert so3.distance([0, 0, h, h], [0, 0, -h, -h]) == pytest.approx(0, abs=1e-12)
    se2 = cfree.SE2([0, 0], [1, 1])
    assert se2.distance([0, 0, 0], [0.3, 0.4, 1.0]) == pytest.approx(np.sqrt(0.25 + 0.25))
    mid = so2.interpolate([3.0], [-3.0], 0.5)
    assert abs(abs(mid[0]) - np.pi) < 1e-12
    assert np.allclose(cfree.SE3([0] * 3, [1] * 3).enforce_bounds([2, -1, 0.5, 0, 0, 0, 2]), [1, 0, 0.5, 0, 0, 0, 1])




@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32), st.integers(0, 2**32), st.integers(0, 2**32))
def test_metric_axioms(s1, s2, s3):
    for space in SPACES:
        a, b, c = (space.sample(1, seed=s)[0] for s in (s1, s2, s3))
        ab, bc, ac = space.distance(a, b), space.distance(b, c), space.distance(a, c)
        assert ab >= 0 and space.distance(a, a) <= 1e-12
        assert ab == pytest.approx(space.distance(b, a), abs=1e-12)
        assert ac <= ab + bc + 1e-9
        g = space.interpolate(a, b, 0.25)
        assert space.distance(a, g) == pytest.approx(0.25 * ab, abs=1e-9)


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match=r"bounds\[0\]"):
        cfree.RealVector([1], [0])
    with pytest.raises(ValueError, match="p"):
        cfree.RealVector([0], [1], p=0.5)
    with pytest.raises(ValueError, match="weight"):
        cfree.SE2([0, 0], [1, 1], weights=(-1, 1))
    r3 = cfree.RealVector([0] * 3, [1] * 3)
    with pytest.raises(ValueError, match=r"a: shape \[2\]"):
        r3.distance([0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="NaN"):
        r3.distance([0, np.nan, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="unit norm"):
        cfree.SO3().distance([0, 0, 0, 2], [0, 0, 0, 1])
    with pytest.raises(ValueError, match="sampler"):
        r3.sample(3, sampler="latin")
    with pytest.raises(TypeError, match="a"):
        r3.distance("abc", [0, 0, 0])
    with pytest.raises(ValueError, match="t"):
        r3.interpolate([0, 0, 0], [1, 1, 1], 1.5)
