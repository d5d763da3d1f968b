"""Every array the binding reads is interpreted by its shape and strides, not its memory order.

Each case computes an answer from a C-ordered float64 array and then from the same values laid
out differently (Fortran order, a strided view, a reversed view, int and float32 dtypes, a
list): the answers must be identical.
"""

import numpy as np
import pytest

import cfree


def layouts(a):
    """The same values as `a` in several layouts (dtypes: see the integer and float32 test)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    big = np.zeros((a.shape[0] * 2,) + a.shape[1:]) if a.ndim >= 1 else None
    out = [
        ("fortran", np.asfortranarray(a)),
        ("list", a.tolist()),
    ]
    if big is not None:
        big[::2] = a
        out.append(("row-strided", big[::2]))
    if a.ndim == 2:
        wide = np.zeros((a.shape[0], a.shape[1] * 3))
        wide[:, ::3] = a
        out.append(("column-strided", wide[:, ::3]))
        out.append(("transposed-copy", np.ascontiguousarray(a.T).T))
    return out


def rows():
    return np.arange(12.0).reshape(4, 3) / 12


def test_issue_example_distance_fortran():
    rv = cfree.RealVector([0] * 3, [1] * 3)
    a = rows()
    expect = rv.distance(a, np.zeros((4, 3)))
    got = rv.distance(np.asfortranarray(a), np.zeros((4, 3)))
    np.testing.assert_array_equal(got, expect)
    np.testing.assert_allclose(expect, np.linalg.norm(a, axis=1), rtol=1e-15)


@pytest.mark.parametrize("space", [cfree.RealVector([0] * 3, [1] * 3), cfree.SE2([0, 0], [1, 1])])
def test_space_calls_read_by_shape(space):
    a = rows()
    b = a[::-1].copy()
    d = space.distance(a, b)
    interp = [space.interpolate(a[i], b[i], 0.3) for i in range(4)]
    for name, x in layouts(a):
        np.testing.assert_array_equal(space.distance(x, b), d, err_msg=name)
        np.testing.assert_array_equal(space.distance(b, x), space.distance(b, a), err_msg=name)
        for i in range(4):
            np.testing.assert_array_equal(space.interpolate(np.asarray(x)[i], b[i], 0.3), interp[i], err_msg=name)


def test_integer_and_float32_arrays_are_converted():
    rv = cfree.RealVector([0] * 3, [10] * 3)
    a = np.arange(12).reshape(4, 3)
    expect = rv.distance(a.astype(np.float64), np.zeros((4, 3)))
    np.testing.assert_array_equal(rv.distance(a, np.zeros((4, 3))), expect)
    np.testing.assert_array_equal(rv.distance(np.asfortranarray(a), np.zeros((4, 3))), expect)
    f32 = (a / 4).astype(np.float32)
    np.testing.assert_array_equal(
        rv.distance(np.asfortranarray(f32), np.zeros((4, 3))), rv.distance(f32.astype(np.float64), np.zeros((4, 3)))
    )


@pytest.mark.parametrize("cls", [cfree.Linear, cfree.KDTree, cfree.GNAT])
def test_nearest_neighbours_read_by_shape(cls):
    space = cfree.RealVector([0] * 3, [1] * 3)
    pts = space.sample(200, seed=3)
    queries = space.sample(20, seed=4)
    ref = cls(space)
    ref.add(pts)
    d0, i0 = ref.knn(queries, 5)
    n0 = ref.nearest(queries)
    for name, x in layouts(pts):
        t = cls(space)
        ids = t.add(x)
        np.testing.assert_array_equal(ids, np.arange(200), err_msg=name)
        for j in range(0, 200, 37):
            np.testing.assert_array_equal(t.point(j), pts[j], err_msg=name)
        for qname, qx in layouts(queries):
            d, i = t.knn(qx, 5)
            np.testing.assert_array_equal(i, i0, err_msg=f"{name}/{qname}")
            np.testing.assert_array_equal(d, d0, err_msg=f"{name}/{qname}")
            n = t.nearest(qx)
            np.testing.assert_array_equal(n[1], n0[1], err_msg=f"{name}/{qname}")


def test_single_query_fast_path_rejects_strided_memory_order():
    space = cfree.RealVector([0] * 3, [1] * 3)
    t = cfree.KDTree(space)
    t.add(space.sample(50, seed=1))
    q = np.array([0.1, 0.9, 0.4])
    expect = t.nearest(q)
    wide = np.zeros(9)
    wide[::3] = q
    assert t.nearest(wide[::3]) == expect
    assert t.nearest(q[::-1][::-1]) == expect


def test_scene_validity_reads_by_shape():
    import pathlib

    scene = cfree.Scene.load(pathlib.Path(__file__).resolve().parents[2] / "scenes" / "narrow_passage.toml")
    qs = scene.space.sample(64, seed=5)
    expect = scene.is_valid(qs)
    assert expect.any() and not expect.all()
    for name, x in layouts(qs):
        np.testing.assert_array_equal(scene.is_valid(x), expect, err_msg=name)


def test_mesh_vertices_read_by_shape():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 2, 0], [0, 0, 3]], dtype=np.float64)
    t = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    ref = cfree.Mesh(v, t)
    for name, x in layouts(v):
        m = cfree.Mesh(x, np.asfortranarray(t))
        np.testing.assert_array_equal(m.vertices, ref.vertices, err_msg=name)
        np.testing.assert_array_equal(m.triangles, ref.triangles, err_msg=name)


def test_world_is_free_reads_poses_by_shape():
    world = cfree.World([(cfree.Box((0.2, 0.2, 0.2)), np.eye(4))])
    robot = [(cfree.Sphere(0.05), np.eye(4))]
    poses = np.zeros((6, 7))
    poses[:, 6] = 1.0
    poses[:, 0] = np.linspace(-0.5, 0.5, 6)
    expect = world.is_free(robot, poses)
    assert expect.any() and not expect.all()
    for name, x in layouts(poses):
        np.testing.assert_array_equal(world.is_free(robot, x), expect, err_msg=name)


def test_pose_matrix_read_by_shape_and_last_row_checked():
    m = np.eye(4)
    m[:3, 3] = [0.3, 0.0, 0.0]
    a, b = cfree.Sphere(0.1), cfree.Sphere(0.1)
    d = cfree.distance(a, m, b, np.eye(4))
    assert d == pytest.approx(0.1)
    assert cfree.distance(a, np.asfortranarray(m), b, np.eye(4)) == d
    bad = m.copy()
    bad[3] = [0.0, 0.0, 1.0, 1.0]
    with pytest.raises(ValueError, match="last row"):
        cfree.distance(a, bad, b, np.eye(4))
    # The transpose of a translation is not a pose: its last row holds the translation.
    with pytest.raises(ValueError, match="last row"):
        cfree.distance(a, np.ascontiguousarray(m.T), b, np.eye(4))


def test_planar_pose_matrix_read_by_shape():
    c, s = np.cos(0.3), np.sin(0.3)
    m = np.array([[c, -s, 0.4], [s, c, 0.1], [0, 0, 1.0]])
    a, b = cfree.Rectangle((0.1, 0.05)), cfree.Circle(0.05)
    d = cfree.distance(a, m, b, (0.0, 0.0, 0.0))
    assert cfree.distance(a, np.asfortranarray(m), b, (0.0, 0.0, 0.0)) == d
    assert d == pytest.approx(cfree.distance(a, (0.4, 0.1, 0.3), b, (0.0, 0.0, 0.0)), abs=1e-12)


def test_complex_arrays_are_refused_not_truncated():
    # numpy would cast to float64 by dropping the imaginary part (a warning): a silently
    # different configuration.
    space = cfree.RealVector([0, 0, 0], [1, 1, 1])
    z = np.array([0.5 + 0.25j, 0.0, 0.0])
    with pytest.raises(TypeError, match="complex"):
        space.distance(z, np.zeros(3))
    tree = cfree.KDTree(space)
    with pytest.raises(TypeError, match="complex"):
        tree.add(np.array([[0.1 + 1j, 0.2, 0.3]]))
    assert len(tree) == 0
    identity = (0, 0, 0, 0, 0, 0, 1)
    world = cfree.World([(cfree.Sphere(0.1), identity)])
    with pytest.raises(TypeError, match="complex"):
        world.is_free([(cfree.Sphere(0.1), identity)], np.array([1.0 + 0j, 0.0, 0.0]))
