"""Fuzzing the public API with hypothesis (issue #22): spaces' distance and interpolate,
nearest neighbours' add / knn / remove, shapes and World.is_free, and the planners' callback
results, on arrays of every layout and dtype (C, Fortran, strided, 0-d, empty, int, float32,
object). Each call must give the answer of the C-ordered float64 input (or of a numpy
reference), or raise ValueError / TypeError; never crash or answer something else.

Cost: a few seconds with the default profile (`max_examples` small, for CI); set
HYPOTHESIS_PROFILE=long for a longer run (thousands of examples per test).
"""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import cfree

settings.register_profile(
    "ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "long", max_examples=3000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

LAYOUTS = ["c", "fortran", "row-strided", "col-strided", "reversed", "list", "int", "float32", "object"]


def lay_out(a, layout):
    """The values of the float64 array `a` in `layout`; returns (array-like, exact) where
    `exact` says whether the values are unchanged (int and float32 round them)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    if layout == "c":
        return a, True
    if layout == "fortran":
        return np.asfortranarray(a), True
    if layout == "row-strided" and a.ndim >= 1:
        big = np.zeros((a.shape[0] * 2,) + a.shape[1:])
        big[::2] = a
        return big[::2], True
    if layout == "col-strided" and a.ndim == 2:
        wide = np.zeros((a.shape[0], a.shape[1] * 3))
        wide[:, ::3] = a
        return wide[:, ::3], True
    if layout == "reversed" and a.ndim >= 1:
        return np.ascontiguousarray(a[::-1])[::-1], True
    if layout == "list":
        return a.tolist(), True
    if layout == "int":
        return np.round(a).astype(np.int64), False
    if layout == "float32":
        return a.astype(np.float32), False
    if layout == "object":
        return a.astype(object), True
    return a, True


def as_f64(x):
    return np.asarray(x, dtype=np.float64)


finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
anyfloat = st.one_of(finite, st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -0.0]))

SPACES = [
    lambda: cfree.RealVector([0, 0, 0], [1, 1, 1]),
    lambda: cfree.SO2(),
    lambda: cfree.SE2([0, 0], [1, 1]),
]


def rows_of(dim, max_rows=6, elements=finite):
    return st.integers(0, max_rows).flatmap(
        lambda n: st.lists(st.lists(elements, min_size=dim, max_size=dim), min_size=n, max_size=n)
    )


def np_distance(space, a, b):
    """Row by row through the one-configuration call (the reference for batches)."""
    return np.array([space.distance(np.ascontiguousarray(x), np.ascontiguousarray(y)) for x, y in zip(a, b)])


@given(
    which=st.integers(0, len(SPACES) - 1),
    data=st.data(),
    layout=st.sampled_from(LAYOUTS),
)
def test_distance_and_interpolate_match_the_c_order_answer(which, data, layout):
    space = SPACES[which]()
    d = space.dim
    a = np.array(data.draw(rows_of(d, elements=anyfloat)), dtype=np.float64).reshape(-1, d)
    b = np.array(data.draw(rows_of(d, elements=anyfloat)), dtype=np.float64).reshape(-1, d)
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    la, exact = lay_out(a, layout)
    if layout == "list" and n == 0:
        # [] has lost the (0, d) shape: it is no configuration and no rows of d.
        with pytest.raises(ValueError, match="does not fit dimension"):
            space.distance(la, b)
        return
    ref_a = as_f64(la) if not exact else a
    try:
        want = space.distance(np.ascontiguousarray(ref_a), b)
    except (ValueError, TypeError):
        want = None
    try:
        got = space.distance(la, b)
    except (ValueError, TypeError) as e:
        assert want is None, f"{layout}: raised {e!r} where C order answered"
        return
    assert want is not None, f"{layout}: answered where C order raised"
    np.testing.assert_array_equal(np.asarray(got), np.asarray(want))
    if n and np.isfinite(a).all() and np.isfinite(b).all():
        np.testing.assert_allclose(np.atleast_1d(got), np_distance(space, ref_a, b), rtol=1e-12, atol=1e-12)
    t = data.draw(st.floats(0, 1))
    for x, y in zip(ref_a, b):
        try:
            m = space.interpolate(x, y, t)
        except (ValueError, TypeError):
            continue
        assert np.asarray(m).shape == (d,)


@given(
    kind=st.sampled_from(["linear", "kdtree", "gnat"]),
    pts=rows_of(3, max_rows=30),
    layout=st.sampled_from(LAYOUTS),
    ids=st.lists(st.integers(-3, 40), max_size=6),
    k=st.integers(0, 8),
)
def test_nearest_neighbours_answer_like_a_scan_or_raise(kind, pts, layout, ids, k):
    space = cfree.RealVector([-10] * 3, [10] * 3)
    tree = {"linear": cfree.Linear, "kdtree": cfree.KDTree, "gnat": cfree.GNAT}[kind](space)
    p = np.array(pts, dtype=np.float64).reshape(-1, 3)
    lp, _ = lay_out(p, layout)
    ref = as_f64(lp).reshape(-1, 3)
    try:
        got = tree.add(lp)
    except (ValueError, TypeError):
        assert len(tree) == 0, "a failed add inserts nothing"
        return
    assert len(tree) == len(ref)
    assert list(np.atleast_1d(got)) == list(range(len(ref)))
    # remove: all of the ids or, on an error, none of them.
    before = len(tree)
    try:
        tree.remove(ids)
    except (ValueError, TypeError):
        assert len(tree) == before, "a failed remove removes nothing"
        ids = []
    alive = [i for i in range(len(ref)) if i not in set(ids)]
    assert len(tree) == len(alive)
    q = np.zeros(3)
    try:
        dist, idx = tree.knn(q, k)
    except (ValueError, TypeError):
        assert k < 1 or not alive
        return
    assert k >= 1
    want = sorted((float(np.linalg.norm(ref[i] - q)), i) for i in alive)[:k]
    np.testing.assert_allclose(np.asarray(dist), [w[0] for w in want], rtol=1e-12, atol=1e-12)
    assert set(np.asarray(idx).tolist()) <= set(alive)


def test_remove_with_one_bad_id_removes_nothing():
    for cls in (cfree.Linear, cfree.KDTree, cfree.GNAT):
        tree = cls(cfree.RealVector([0, 0], [1, 1]))
        tree.add(np.random.default_rng(0).random((20, 2)))
        with pytest.raises(ValueError, match="ids"):
            tree.remove([0, 10**9])
        assert len(tree) == 20 and tree.point(0) is not None
        with pytest.raises(ValueError, match="twice"):
            tree.remove([1, 1])
        assert len(tree) == 20
        tree.remove([0, 1])
        assert len(tree) == 18


ODD = [
    np.zeros(()),
    np.zeros((0,)),
    np.zeros((0, 3)),
    np.zeros((2, 0)),
    np.zeros((1, 1, 3)),
    np.array(["a", "b", "c"]),
    np.array([None, 1, 2], dtype=object),
    np.array([1 + 2j, 0, 0]),
    "abc",
    None,
    [[1, 2], [3]],
]


@pytest.mark.parametrize("i", range(len(ODD)))
def test_odd_arrays_are_values_or_errors(i):
    x = ODD[i]
    space = cfree.RealVector([0, 0, 0], [1, 1, 1])
    tree = cfree.KDTree(space)
    for call in (
        lambda: space.distance(x, np.zeros(3)),
        lambda: space.interpolate(x, np.zeros(3), 0.5),
        lambda: tree.add(x),
        lambda: tree.nearest(x),
        lambda: cfree.World([(cfree.Sphere(0.1), (0, 0, 0))]).is_free([(cfree.Sphere(0.1), (0, 0, 0))], x),
    ):
        try:
            call()
        except (ValueError, TypeError):
            pass
    assert len(tree) in (0, 1)


@given(poses=rows_of(7, max_rows=5), layout=st.sampled_from(LAYOUTS), r=st.floats(0.01, 1))
def test_world_is_free_matches_the_c_order_answer(poses, layout, r):
    world = cfree.World([(cfree.Box([0.5, 0.5, 0.5]), (0, 0, 0, 0, 0, 0, 1))])
    robot = [(cfree.Sphere(r), (0, 0, 0, 0, 0, 0, 1))]
    p = np.array(poses, dtype=np.float64).reshape(-1, 7)
    p[:, 3:] = [0, 0, 0, 1]  # unit quaternions; positions are arbitrary
    lp, exact = lay_out(p, layout)
    if layout == "list" and len(p) == 0:
        # [] has lost the (0, 7) shape: it is neither a pose nor rows of poses.
        with pytest.raises(ValueError, match="poses: shape"):
            world.is_free(robot, lp)
        return
    ref = as_f64(lp).reshape(-1, 7) if not exact else p
    try:
        want = world.is_free(robot, np.ascontiguousarray(ref))
    except (ValueError, TypeError):
        want = None
    try:
        got = world.is_free(robot, lp)
    except (ValueError, TypeError):
        assert want is None, f"{layout}: raised where C order answered"
        return
    if want is None:
        return
    np.testing.assert_array_equal(np.asarray(got), np.asarray(want))
    # Reference: a sphere at position x is free iff its distance to the box exceeds r.
    for x, free in zip(ref, np.atleast_1d(got)):
        gap = np.linalg.norm(np.maximum(np.abs(x[:3]) - 0.5, 0))
        if abs(gap - r) > 1e-9:
            assert bool(free) == (gap > r)


@given(answer=st.sampled_from([None, "", "yes", math.nan, 0, 1, [], "no", 1.0]))
def test_callback_results_must_be_bools(answer):
    space = cfree.RealVector([0, 0], [1, 1])
    with pytest.raises(TypeError, match="bool"):
        cfree.plan(space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: answer, time_limit=1.0)


def test_numpy_bools_are_accepted_as_callback_results():
    space = cfree.RealVector([0, 0], [1, 1])
    r = cfree.plan(space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: np.bool_(True), seed=1)
    assert r.solved
    r = cfree.plan(
        space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: np.ones(len(q), bool), batch=True
    )
    assert r.solved
    with pytest.raises(TypeError, match="bool"):
        cfree.plan(space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: np.ones(len(q)), batch=True)
