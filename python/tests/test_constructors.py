"""Every shape constructor takes its vector arguments as a list, a tuple or a numpy array (any
numeric dtype) and builds the same shape; repr names the Python class (cfree.Box, not the core's
Cuboid) with the shape's dimensions."""

import numpy as np
import pytest

import cfree

HULL = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
SQUARE = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
TRIS = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]


def forms(v):
    """The same numbers as a list, a tuple, a float64, an int or float32 array when exact."""
    out = [list(v), tuple(v), np.asarray(v, dtype=np.float64)]
    if all(float(x) == int(x) for x in np.ravel(v)):
        out.append(np.asarray(v, dtype=np.int64))
    out.append(np.asarray(v, dtype=np.float32))
    return out


# (class, arguments with one vector-like argument given by `f`, expected repr)
SHAPES_3D = [
    (cfree.Box, lambda f: (f([0.5, 0.5, 0.5]),), "cfree.Box([0.5, 0.5, 0.5])"),
    (cfree.Triangle, lambda f: (f([0, 0, 0]), f([1, 0, 0]), f([0, 1, 0])), "cfree.Triangle(<3 vertices, 1 triangle>)"),
    (cfree.ConvexHull, lambda f: (f(HULL),), "cfree.ConvexHull(<4 vertices>)"),
    (cfree.Prism, lambda f: (f(SQUARE), 0.5), "cfree.Prism(<8 vertices>)"),
    (cfree.Mesh, lambda f: (f(HULL), TRIS), "cfree.Mesh(<4 vertices, 4 triangles>)"),
]
SHAPES_2D = [
    (cfree.Rectangle, lambda f: (f([0.5, 0.25]),), "cfree.Rectangle([0.5, 0.25])"),
    (cfree.Segment2D, lambda f: (f([0, 0]), f([1, 0])), "cfree.Segment2D([0.0, 0.0], [1.0, 0.0])"),
    (cfree.Polygon, lambda f: (f(SQUARE),), "cfree.Polygon(<4 vertices>)"),
]


def as_form(i):
    return lambda v: forms(v)[i] if i < len(forms(v)) else forms(v)[-1]


@pytest.mark.parametrize("cls,args,text", SHAPES_3D, ids=[c.__name__ for c, _, _ in SHAPES_3D])
@pytest.mark.parametrize("form", range(5))
def test_3d_constructors_take_any_sequence(cls, args, text, form):
    ref = cls(*args(list))
    s = cls(*args(as_form(form)))
    assert repr(s) == repr(ref) == text
    probe = cfree.Sphere(0.1)
    for pose in ([2, 0.3, 0.1], [0.2, 2, -0.4], [0.1, 0.2, 0.3]):
        p = (pose, [0, 0, 0, 1])
        assert cfree.distance(s, ([0, 0, 0], [0, 0, 0, 1]), probe, p) == cfree.distance(
            ref, ([0, 0, 0], [0, 0, 0, 1]), probe, p
        )


@pytest.mark.parametrize("cls,args,text", SHAPES_2D, ids=[c.__name__ for c, _, _ in SHAPES_2D])
@pytest.mark.parametrize("form", range(5))
def test_2d_constructors_take_any_sequence(cls, args, text, form):
    ref = cls(*args(list))
    s = cls(*args(as_form(form)))
    assert repr(s) == repr(ref) == text
    np.testing.assert_array_equal(s.outline(), ref.outline())


def test_issue_example_box_from_a_list():
    b = cfree.Box([0.5, 0.5, 0.5])
    assert repr(b) == "cfree.Box([0.5, 0.5, 0.5])"
    assert repr(cfree.Box((1, 2, 3))) == "cfree.Box([1.0, 2.0, 3.0])"
    assert cfree.intersects(b, np.eye(4), cfree.Sphere(0.1), ([0.55, 0, 0], [0, 0, 0, 1]))
    with pytest.raises((TypeError, ValueError)):
        cfree.Box([0.5, 0.5])


def test_scalar_shapes_repr():
    assert repr(cfree.Sphere(0.5)) == "cfree.Sphere(0.5)"
    assert repr(cfree.Capsule(1.0, 0.25)) == "cfree.Capsule(1.0, 0.25)"
    assert repr(cfree.Cylinder(1.0, 0.25)) == "cfree.Cylinder(1.0, 0.25)"
    assert repr(cfree.Circle(2)) == "cfree.Circle(2.0)"
    assert repr(cfree.Capsule2D(1.0, 0.5)) == "cfree.Capsule2D(1.0, 0.5)"
    assert repr(cfree.Mesh.icosphere(1.0, 0, solid=True)) == "cfree.Mesh(<12 vertices, 20 triangles, solid>)"


@pytest.mark.parametrize("form", range(4))
def test_space_vectors_take_any_sequence(form):
    f = as_form(form)
    a, b = [0.1, 0.2, 0.3], [0.9, 0.4, -1.0]
    ref = cfree.SE2([0, 0], [1, 1], weights=(1.0, 0.25))
    s = cfree.SE2(f([0, 0]), f([1, 1]), weights=f([1.0, 0.25]))
    assert s.distance(a, b) == ref.distance(a, b)
    ref3 = cfree.SE3([0, 0, 0], [1, 1, 1], weights=(1.0, 0.5))
    s3 = cfree.SE3(f([0, 0, 0]), f([1, 1, 1]), weights=f([1.0, 0.5]))
    q, r = [0.1, 0.2, 0.3, 0, 0, 0, 1], [0.5, 0.5, 0.5, 0, 0, 1, 0]
    assert s3.distance(q, r) == ref3.distance(q, r)
    assert cfree.RealVector(f([0, 0]), f([1, 1])).distance([0, 0], [1, 1]) == pytest.approx(2**0.5)
