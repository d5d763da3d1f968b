"""Meshes, contacts and closest points from Python, with python-fcl as the oracle."""

from pathlib import Path

import fcl
import numpy as np
import pytest

import cfree

RING = Path(__file__).resolve().parents[2] / "scenes" / "meshes" / "ring.obj"


def box_mesh(h):
    """A closed box of half extents h as 8 vertices and 12 outward triangles."""
    v = np.array([[sx * h[0], sy * h[1], sz * h[2]] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    t = np.array(
        [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    )
    return v, t


def random_pose(rng, spread):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return rng.uniform(-spread, spread, 3), q


def fcl_object(shape_kind, dims, pose):
    t, q = pose
    tf = fcl.Transform(np.array([q[3], q[0], q[1], q[2]]), np.asarray(t))  # fcl: (w, x, y, z)
    if shape_kind == "box":
        g = fcl.Box(*(2 * np.asarray(dims)))
    elif shape_kind == "sphere":
        g = fcl.Sphere(dims)
    else:
        v, tri = dims
        g = fcl.BVHModel()
        g.beginModel(len(v), len(tri))
        g.addSubModel(v, tri)
        g.endModel()
    return fcl.CollisionObject(g, tf)


def test_mesh_box_answers_like_the_box_and_like_fcl():
    rng = np.random.default_rng(7)
    h = (0.4, 0.25, 0.3)
    v, t = box_mesh(h)
    mesh, box = cfree.Mesh(v, t, solid=True), cfree.Box(h)
    assert len(mesh) == 12 and mesh.solid and mesh.vertices.shape == (8, 3) and mesh.triangles.shape == (12, 3)
    other = cfree.Box((0.2, 0.3, 0.1))
    hits = 0
    for _ in range(300):
        pa, pb = random_pose(rng, 0.6), random_pose(rng, 0.6)
        d_box = cfree.distance(box, pa, other, pb)
        d_mesh = cfree.distance(mesh, pa, other, pb)
        assert d_mesh == pytest.approx(d_box, abs=1e-9)
        req, res = fcl.DistanceRequest(), fcl.DistanceResult()
        d_fcl = fcl.distance(fcl_object("mesh", (v, t), pa), fcl_object("box", (0.2, 0.3, 0.1), pb), req, res)
        if d_box > 1e-6:
            assert d_fcl == pytest.approx(d_box, rel=1e-6, abs=1e-6)
            assert not cfree.intersects(mesh, pa, other, pb)
        elif d_box == 0.0:
            assert cfree.intersects(mesh, pa, other, pb)
            hits += 1
    assert 30 < hits < 270


def test_contacts_agree_with_fcl_depths():
    rng = np.random.default_rng(8)
    checked = 0
    for _ in range(400):
        ka, kb = rng.integers(0, 2, 2)
        da = 0.1 + rng.uniform(0, 0.4, 3) if ka == 0 else 0.1 + rng.uniform(0, 0.4)
        db = 0.1 + rng.uniform(0, 0.4, 3) if kb == 0 else 0.1 + rng.uniform(0, 0.4)
        sa = cfree.Box(tuple(da)) if ka == 0 else cfree.Sphere(da)
        sb = cfree.Box(tuple(db)) if kb == 0 else cfree.Sphere(db)
        pa, pb = random_pose(rng, 0.4), random_pose(rng, 0.4)
        c = cfree.contact(sa, pa, sb, pb)
        req = fcl.CollisionRequest(enable_contact=True, num_max_contacts=8)
        res = fcl.CollisionResult()
        n = fcl.collide(
            fcl_object("box" if ka == 0 else "sphere", da, pa),
            fcl_object("box" if kb == 0 else "sphere", db, pb),
            req,
            res,
        )
        d = cfree.distance(sa, pa, sb, pb)
        if d > 1e-6:
            assert c is None and n == 0
            continue
        if n == 0 or c is None:
            continue
        depth = max(k.penetration_depth for k in res.contacts)
        if depth < 1e-6:
            continue
        if ka == 1 or kb == 1:
            # With a sphere FCL's depth is the least translation; box–box contacts carry the
            # per-point depths of ODE's clipping instead, so there the definition is the oracle.
            assert c.depth == pytest.approx(depth, rel=1e-6, abs=1e-9), (ka, kb)
        t, q = pb
        if c.depth > 1e-4:
            assert cfree.intersects(sa, pa, sb, (np.asarray(t) + c.normal * (c.depth - 1e-6), q))
        assert np.linalg.norm(c.normal) == pytest.approx(1.0)
        # Moving B by a little more than depth · normal separates the pair.
        assert not cfree.intersects(sa, pa, sb, (np.asarray(t) + c.normal * (c.depth + 1e-6), q))
        assert np.allclose(c.point, (c.point_a + c.point_b) / 2) and c.features == (0, 0)
        checked += 1
    assert checked > 100


def test_mesh_contacts_name_triangles_and_closest_points_lie_on_shapes():
    v, t = box_mesh((0.5, 0.5, 0.5))
    mesh = cfree.Mesh(v, t)
    ball = cfree.Sphere(0.2)
    ident = ([0, 0, 0], [0, 0, 0, 1])
    # A ball over the +z face, pressing 0.05 in: contacts only on the top face's triangles.
    cs = cfree.contacts(mesh, ident, ball, ([0.1, 0.1, 0.65], [0, 0, 0, 1]))
    top = {i for i, tri in enumerate(t) if (v[tri][:, 2] > 0).all()}
    assert {c.features[0] for c in cs} <= top and len(cs) >= 1
    deepest = cfree.contact(mesh, ident, ball, ([0.1, 0.1, 0.65], [0, 0, 0, 1]))
    assert deepest.depth == pytest.approx(0.05, abs=1e-12)
    assert np.allclose(deepest.normal, [0, 0, 1], atol=1e-12)
    assert cfree.contacts(mesh, ident, ball, ([0.1, 0.1, 0.65], [0, 0, 0, 1]), max=1)[0].depth > 0
    cp = cfree.closest_points(mesh, ident, ball, ([0.1, 0.1, 1.0], [0, 0, 0, 1]))
    assert cp.distance == pytest.approx(0.3, abs=1e-12)
    assert np.allclose(cp.point_a, [0.1, 0.1, 0.5]) and np.allclose(cp.point_b, [0.1, 0.1, 0.8])
    assert cp.features[0] in top
    tri = cfree.Triangle([0, 0, 0], [1, 0, 0], [0, 1, 0])
    assert cfree.intersects(tri, ident, ball, ([0.2, 0.2, 0.1], [0, 0, 0, 1]))
    assert cfree.distance(tri, ident, ball, ([0.2, 0.2, 0.5], [0, 0, 0, 1])) == pytest.approx(0.3)
    assert "depth" in repr(deepest) and "distance" in repr(cp)


def test_mesh_files_and_bad_mesh_input(tmp_path):
    ring = cfree.Mesh.load(RING)
    assert len(ring) > 100 and not ring.solid
    big = cfree.Mesh.load(RING, scale=2.0, solid=True)
    assert np.allclose(big.vertices, 2 * ring.vertices) and big.solid
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(ValueError, match=r"bad\.obj.*line 3"):
        cfree.Mesh.load(bad)
    with pytest.raises(ValueError, match="no_such"):
        cfree.Mesh.load(tmp_path / "no_such.stl")
    with pytest.raises(ValueError, match="scale"):
        cfree.Mesh.load(RING, scale=-1)
    v, t = box_mesh((1, 1, 1))
    with pytest.raises(ValueError, match=r"triangles\[0\].*index 8"):
        cfree.Mesh(v, [[0, 1, 8]])
    with pytest.raises(ValueError, match=r"triangles: shape"):
        cfree.Mesh(v, [0, 1, 2])
    with pytest.raises(ValueError, match="vertex 0"):
        cfree.Mesh(np.full((3, 3), np.nan), [[0, 1, 2]])
    with pytest.raises(ValueError, match="triangle"):
        cfree.Mesh(v, np.zeros((0, 3), dtype=int))
    with pytest.raises(ValueError, match="pose_a"):
        cfree.contact(cfree.Mesh(v, t), np.full(7, np.nan), cfree.Sphere(1), ([0, 0, 0], [0, 0, 0, 1]))
