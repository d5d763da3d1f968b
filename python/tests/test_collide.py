"""Collision primitives from Python: closed forms, pose formats, bad input."""

import math

import numpy as np
import pytest

import cfree


def pose_matrix(q, t):
    x, y, z, w = q
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, t
    return m


def test_sphere_pairs_match_the_closed_form():
    rng = np.random.default_rng(0)
    a, b = cfree.Sphere(0.3), cfree.Sphere(0.5)
    for _ in range(500):
        ta, tb = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
        gap = np.linalg.norm(ta - tb) - 0.8
        pa, pb = (ta, [0, 0, 0, 1]), (tb, [0, 0, 0, 1])
        assert cfree.distance(a, pa, b, pb) == pytest.approx(max(gap, 0.0), abs=1e-12)
        if abs(gap) > 1e-9:
            assert cfree.intersects(a, pa, b, pb) == (gap < 0)


def test_pose_formats_agree():
    rng = np.random.default_rng(1)
    box, cap = cfree.Box((0.4, 0.2, 0.3)), cfree.Capsule(0.5, 0.1)
    ident = (np.zeros(3), [0, 0, 0, 1])
    hits = 0
    for _ in range(200):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        t = rng.uniform(-1, 1, 3)
        poses = (np.concatenate([t, q]), pose_matrix(q, t), (t, q))
        hit = {cfree.intersects(box, ident, cap, p) for p in poses}
        dist = [cfree.distance(box, ident, cap, p) for p in poses]
        assert len(hit) == 1
        assert max(dist) - min(dist) < 1e-9
        hits += hit.pop()
    assert 20 < hits < 180


def test_capsule_axis_is_z():
    cap, dot = cfree.Capsule(1.0, 0.1), cfree.Sphere(0.0)
    ident = ([0, 0, 0], [0, 0, 0, 1])
    assert cfree.intersects(cap, ident, dot, ([0, 0, 1.05], [0, 0, 0, 1]))
    assert not cfree.intersects(cap, ident, dot, ([0, 1.05, 0], [0, 0, 0, 1]))


def test_bad_input_names_the_argument():
    s = cfree.Sphere(1.0)
    ok = ([0, 0, 0], [0, 0, 0, 1])
    with pytest.raises(ValueError, match="radius"):
        cfree.Sphere(-1)
    with pytest.raises(ValueError, match="half_extents"):
        cfree.Box((1, float("nan"), 1))
    with pytest.raises(ValueError, match="pose_b"):
        cfree.intersects(s, ok, s, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="unit norm"):
        cfree.intersects(s, ok, s, ([0, 0, 0], [0, 0, 0, 2]))
    with pytest.raises(ValueError, match="not a rotation"):
        cfree.intersects(s, ok, s, np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ValueError, match="not finite"):
        m = np.eye(4)
        m[0, 3] = np.nan
        cfree.distance(s, m, s, ok)
    b = cfree.Box((1, 1, 1))
    assert cfree.distance(b, ok, b, ([3.5, 0, 0], [0, 0, 0, 1])) == pytest.approx(1.5, abs=1e-12)


def test_world_is_free_vectorised_matches_pairwise_intersects():
    rng = np.random.default_rng(3)
    obstacles = []
    for i in range(20):
        shape = [cfree.Sphere(0.3), cfree.Box((0.3, 0.2, 0.4)), cfree.Capsule(0.3, 0.1)][i % 3]
        q = rng.normal(size=4)
        obstacles.append((shape, (rng.uniform(-2, 2, 3), q / np.linalg.norm(q))))
    world = cfree.World(obstacles)
    assert len(world) == 20
    robot = [(cfree.Box((0.2, 0.1, 0.1)), ([0, 0, 0], [0, 0, 0, 1])), (cfree.Sphere(0.1), ([0.3, 0, 0], [0, 0, 0, 1]))]
    qs = rng.normal(size=(300, 4))
    qs /= np.linalg.norm(qs, axis=1, keepdims=True)
    poses = np.hstack([rng.uniform(-2, 2, (300, 3)), qs])
    free = world.is_free(robot, poses)
    assert free.shape == (300,) and free.dtype == bool
    for p, f in zip(poses[:60], free[:60]):
        assert world.is_free(robot, p) == f
        # The robot's first part sits at the body frame, so it alone collides at least as often.
        brute = not any(cfree.intersects(robot[0][0], p, s, op) for s, op in obstacles)
        assert f <= brute
    planar = world.is_free(robot, np.array([[0.0, 0.0, 0.1], [5.0, 5.0, 0.0]]))
    assert planar.shape == (2,) and planar[1]
    aabb_tests, narrow = world.counters
    assert aabb_tests > narrow > 0
    with pytest.raises(ValueError, match=r"poses\[0\]"):
        world.is_free(robot, np.array([[0, 0, 0, 0, 0, 0, 2.0]]))
    with pytest.raises(ValueError, match="poses"):
        world.is_free(robot, np.zeros(5))
    with pytest.raises(TypeError, match="obstacles"):
        cfree.World([1, 2, 3])


def test_cylinder_axis_is_z_and_matches_its_closed_form():
    cyl = cfree.Cylinder(0.5, 0.2)
    eye = np.eye(4)
    dot = cfree.Sphere(0.0)
    at = lambda x, y, z: ([x, y, z], [0, 0, 0, 1])  # noqa: E731
    assert cfree.intersects(cyl, eye, dot, at(0.0, 0.19, 0.49))
    assert not cfree.intersects(cyl, eye, dot, at(0.0, 0.0, 0.51))
    assert not cfree.intersects(cyl, eye, dot, at(0.21, 0.0, 0.0))
    # Distance from a point beside the rim, above the top disc: a closed form.
    rng = np.random.default_rng(3)
    for _ in range(200):
        x, z = rng.uniform(0.25, 2.0), rng.uniform(0.55, 2.0)
        want = math.hypot(x - 0.2, z - 0.5)
        assert cfree.distance(cyl, eye, dot, at(x, 0.0, z)) == pytest.approx(want, rel=1e-9, abs=1e-12)
    with pytest.raises(ValueError, match="cylinder"):
        cfree.Cylinder(-1.0, 0.2)


def test_convex_hulls_and_polygons():
    # The hull of a cube's corners (plus an interior point) is the box.
    corners = np.array([[x, y, z] for x in (-0.2, 0.2) for y in (-0.1, 0.1) for z in (-0.3, 0.3)] + [[0, 0, 0]])
    hull, box = cfree.ConvexHull(corners), cfree.Box((0.2, 0.1, 0.3))
    sq = cfree.Prism([[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]], half_height=0.3)
    rng = np.random.default_rng(2)
    ball = cfree.Sphere(0.1)
    for _ in range(300):
        pose = [*rng.uniform(-0.6, 0.6, 3), 0, 0, 0, 1]
        want = cfree.distance(box, np.eye(4), ball, pose)
        # GJK against a curved shape: within 1e-10 of the closed form.
        assert cfree.distance(hull, np.eye(4), ball, pose) == pytest.approx(want, abs=1e-10)
        assert cfree.distance(sq, np.eye(4), ball, pose) == pytest.approx(want, abs=1e-10)
        assert cfree.intersects(hull, np.eye(4), ball, pose) == cfree.intersects(box, np.eye(4), ball, pose)
    for bad, msg in [(lambda: cfree.ConvexHull(np.zeros((0, 3))), "at least one"),
                     (lambda: cfree.ConvexHull([[0, 0]]), "points"),
                     (lambda: cfree.ConvexHull([[0, 0, np.nan]]), "finite"),
                     (lambda: cfree.Prism([[0, 0], [1, 0]]), "at least 3")]:
        with pytest.raises(ValueError, match=msg):
            bad()

