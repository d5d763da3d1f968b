"""Nearest neighbours from Python against scipy's cKDTree (boxsize for SO(2) wrap) and the
linear scan, property tests with hypothesis, and bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

import cfree
from cfree._cfree import _bench

R3 = cfree.RealVector([0] * 3, [1] * 3)


@pytest.mark.parametrize("cls", [cfree.KDTree, cfree.GNAT, cfree.Linear])
def test_matches_scipy_ckdtree_in_r3(cls):
    pts = R3.sample(2000, seed=1)
    qs = R3.sample(200, seed=2)
    t = cls(R3)
    ids = t.add(pts)
    np.testing.assert_array_equal(ids, np.arange(2000))
    ref = cKDTree(pts)
    d, i = t.nearest(qs)
    rd, ri = ref.query(qs, k=1)
    np.testing.assert_allclose(d, rd, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(i, ri)
    dk, ik = t.knn(qs, 10)
    rdk, rik = ref.query(qs, k=10)
    assert dk.shape == (200, 10)
    np.testing.assert_allclose(dk, rdk, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(ik, rik)
    r = float(np.median(rdk[:, 4]))
    for q in qs[:20]:
        rdist, rid = t.radius(q, r)
        want = sorted(ref.query_ball_point(q, r), key=lambda j: (np.linalg.norm(pts[j] - q), j))
        np.testing.assert_array_equal(rid, want)
    dist, idx = t.nearest(qs[0])
    assert isinstance(dist, float) and isinstance(idx, int) and idx == ri[0]
    assert len(t) == t.len() == 2000


def test_so2_wrap_matches_ckdtree_with_boxsize():
    so2 = cfree.SO2()
    pts = so2.sample(500, seed=3)
    qs = so2.sample(100, seed=4)
    t = cfree.KDTree(so2)
    t.add(pts)
    ref = cKDTree(pts + np.pi, boxsize=2 * np.pi)
    d, i = t.nearest(qs)
    rd, ri = ref.query(qs + np.pi, k=1)
    np.testing.assert_allclose(d, rd, atol=1e-12)
    np.testing.assert_array_equal(i, ri)


@settings(max_examples=25, deadline=None)
@given(
    st.sampled_from(["r3", "so3", "se2", "se3"]),
    st.integers(1, 300),
    st.integers(0, 10_000),
    st.integers(1, 12),
)
def test_all_structures_agree_with_the_linear_scan(name, n, seed, k):
    space = {
        "r3": R3,
        "so3": cfree.SO3(),
        "se2": cfree.SE2([0, 0], [1, 1]),
        "se3": cfree.SE3([0] * 3, [1] * 3),
    }[name]
    pts = space.sample(n, seed=seed)
    qs = space.sample(20, seed=seed + 1)
    lin = cfree.Linear(space)
    lin.add(pts)
    for t in (cfree.KDTree(space), cfree.GNAT(space, degree=4, leaf_size=5)):
        for q in pts:
            t.add(q)
        for v in range(0, n, 7):
            t.remove(v)
        ref = cfree.Linear(space)
        ref.add(pts)
        ref.remove(list(range(0, n, 7)))
        if len(ref) == 0:
            continue
        np.testing.assert_array_equal(t.knn(qs, k)[1], ref.knn(qs, k)[1])
        np.testing.assert_array_equal(t.nearest(qs)[0], ref.nearest(qs)[0])


def test_bad_input_is_rejected_and_the_tree_still_answers():
    t = cfree.KDTree(cfree.SE3([0] * 3, [1] * 3))
    pts = t.space.sample(100, seed=5)
    t.add(pts)
    with pytest.raises(ValueError, match="shape"):
        t.add(np.zeros(6))
    with pytest.raises(ValueError, match="NaN"):
        t.add([0.5, np.nan, 0.5, 0, 0, 0, 1])
    with pytest.raises(ValueError, match="unit norm"):
        t.nearest([0.5, 0.5, 0.5, 0, 0, 0, 1.5])
    with pytest.raises(ValueError, match="k"):
        t.knn(pts[0], 0)
    with pytest.raises(ValueError, match="radius"):
        t.radius(pts[0], -1.0)
    with pytest.raises(ValueError, match="12345"):
        t.remove(12345)
    with pytest.raises(ValueError, match="negative"):
        t.remove(-1)
    with pytest.raises(ValueError, match="degree"):
        cfree.GNAT(R3, degree=13)
    with pytest.raises(ValueError, match="empty"):
        cfree.KDTree(R3).nearest([0.5, 0.5, 0.5])
    with pytest.raises(ValueError, match="leaf_size"):
        cfree.KDTree(R3, leaf_size=0)
    # A leaf size given or left to the tree (its own choice for the space): the same nearest point.
    se2 = cfree.SE2([0, 0], [1, 1])
    q = se2.sample(500, seed=3)
    a, b = cfree.KDTree(se2), cfree.KDTree(se2, leaf_size=4)
    a.add(q)
    b.add(q)
    assert a.nearest(q[9] + 1e-3)[1] == b.nearest(q[9] + 1e-3)[1]
    assert len(t) == 100
    d, i = t.nearest(pts[7])
    assert i == 7 and d == 0.0


def test_python_metric_in_gnat_and_linear():
    def l1(a, b):
        return float(np.abs(a - b).sum())

    pts = R3.sample(300, seed=8)
    qs = R3.sample(20, seed=9)
    ref = cfree.Linear(cfree.RealVector([0] * 3, [1] * 3, p=1))
    ref.add(pts)
    for t in (cfree.GNAT(l1, dim=3), cfree.Linear(l1, dim=3)):
        t.add(pts)
        np.testing.assert_array_equal(t.knn(qs, 5)[1], ref.knn(qs, 5)[1])
        np.testing.assert_allclose(t.nearest(qs)[0], ref.nearest(qs)[0], atol=1e-12)
        assert t.space is None and len(t) == 300
    with pytest.raises(TypeError, match="KDTree needs a cfree space"):
        cfree.KDTree(l1)
    with pytest.raises(ValueError, match="dim"):
        cfree.GNAT(l1)
    with pytest.raises(TypeError, match="callable"):
        cfree.GNAT(42, dim=3)


def test_exception_in_python_metric_propagates_and_the_structure_survives():
    calls = {"n": 0, "fail": False}

    def metric(a, b):
        calls["n"] += 1
        if calls["fail"]:
            raise RuntimeError("metric exploded")
        return float(np.linalg.norm(a - b))

    g = cfree.GNAT(metric, dim=3, degree=4, leaf_size=5)
    pts = R3.sample(100, seed=10)
    g.add(pts)
    calls["fail"] = True
    with pytest.raises(RuntimeError, match="metric exploded"):
        g.nearest(pts[0])
    with pytest.raises(RuntimeError, match="metric exploded"):
        g.add(pts[1])
    calls["fail"] = False
    assert len(g) == 100
    d, i = g.nearest(pts[3])
    assert i == 3 and d == 0.0

    def negative(a, b):
        return -1.0

    bad = cfree.Linear(negative, dim=3)
    bad.add(pts[:3])
    with pytest.raises(ValueError, match="must be ≥ 0"):
        bad.nearest(pts[0])


def test_time_radius_helper_times_the_same_queries():
    # The benchmark hooks behind bench/nn/py_radius.py (a private submodule, not methods of the
    # public classes): a duration, and the same input checks.
    rng = np.random.default_rng(3)
    tree = cfree.KDTree(cfree.RealVector([0, 0, 0], [1, 1, 1]))
    tree.add(rng.random((500, 3)))
    qs = rng.random((50, 3))
    for into in (False, True):
        t = _bench.time_radius(tree, qs, 0.1, into=into)
        assert isinstance(t, float) and 0.0 < t < 10.0
        with pytest.raises(ValueError, match="r"):
            _bench.time_radius(tree, qs, float("nan"), into=into)
    assert 0.0 < _bench.time_knn(tree, qs, 5) < 10.0 and 0.0 < _bench.time_nearest(tree, qs) < 10.0
    assert not any(n.startswith("_time") for n in dir(tree))
    with pytest.raises(ValueError, match="k"):
        _bench.time_knn(tree, qs, 0)
    with pytest.raises(ValueError, match="q"):
        _bench.time_nearest(tree, np.full((2, 3), np.nan))
    with pytest.raises(ValueError, match="q"):
        _bench.time_radius(tree, np.full((2, 3), np.nan), 0.1)
    with pytest.raises(ValueError, match="r"):
        _bench.time_radius(tree, qs, -1.0)


@pytest.mark.parametrize("cls", [cfree.KDTree, cfree.GNAT, cfree.Linear])
def test_radius_flat_form_matches_the_lists(cls):
    rng = np.random.default_rng(4)
    tree = cls(R3)
    tree.add(rng.random((800, 3)))
    qs = rng.random((60, 3))
    ds, ids = tree.radius(qs, 0.12)
    fd, fi, off = tree.radius(qs, 0.12, flat=True)
    assert off.dtype == np.int64 and len(off) == len(qs) + 1 and off[0] == 0 and off[-1] == len(fi)
    for i in range(len(qs)):
        assert np.array_equal(fd[off[i]:off[i + 1]], ds[i]) and np.array_equal(fi[off[i]:off[i + 1]], ids[i])
    # One configuration: one row; no neighbours: empty arrays and offsets [0, 0].
    d1, i1, o1 = tree.radius(qs[0], 0.12, flat=True)
    assert np.array_equal(i1, ids[0]) and list(o1) == [0, len(ids[0])]
    e = tree.radius(np.array([[5.0, 5.0, 5.0]]), 0.1, flat=True)
    assert len(e[0]) == 0 and list(e[2]) == [0, 0]
    with pytest.raises(ValueError, match="r"):
        tree.radius(qs, float("nan"), flat=True)


@pytest.mark.parametrize("cls", [cfree.KDTree, cfree.GNAT, cfree.Linear])
def test_large_batches_on_every_core_answer_as_one_query_at_a_time(cls):
    """Batches of 512 rows or more run on several threads; the answers are the single
    queries', in order, and a bad row gives the first bad row's error."""
    rng = np.random.default_rng(5)
    space = cfree.SE2([0, 0], [1, 1])
    tree = cls(space)
    tree.add(space.sample(3000, seed=3))
    qs = space.sample(1500, seed=4)
    d1, i1 = tree.nearest(qs)
    dk, ik = tree.knn(qs, 4)
    rd, ri = tree.radius(qs, 0.05)
    fd, fi, off = tree.radius(qs, 0.05, flat=True)
    for j in rng.choice(len(qs), 120, replace=False):
        d, i = tree.nearest(qs[j])
        assert (d1[j], i1[j]) == (d, i)
        kd, ki = tree.knn(qs[j], 4)
        assert np.array_equal(dk[j], kd) and np.array_equal(ik[j], ki)
        sd, si = tree.radius(qs[j], 0.05)
        assert np.array_equal(rd[j], sd) and np.array_equal(ri[j], si)
        assert np.array_equal(fd[off[j]:off[j + 1]], sd) and np.array_equal(fi[off[j]:off[j + 1]], si)
    assert off[-1] == len(fi) == sum(len(r) for r in ri)
    bad = qs.copy()
    bad[700, 2] = np.nan
    bad[1400, 0] = np.inf
    with pytest.raises(ValueError) as first:
        tree.nearest(bad)
    with pytest.raises(ValueError) as alone:
        tree.nearest(bad[700])
    assert str(alone.value).split(": ", 1)[1] in str(first.value)
    with pytest.raises(ValueError):
        tree.radius(bad, 0.05, flat=True)
