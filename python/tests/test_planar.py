"""Planar (2D) shapes from Python: python-fcl (prisms one unit tall) and an exact
point-in-polygon / edge-distance oracle (matplotlib's Path) check the answers."""

import math

import fcl
import numpy as np
import pytest
from matplotlib.path import Path

import cfree


def fcl_prism(kind, dims, pose):
    x, y, th = pose
    q = np.array([np.cos(th / 2), 0.0, 0.0, np.sin(th / 2)])  # fcl: (w, x, y, z)
    g = fcl.Box(2 * dims[0], 2 * dims[1], 1.0) if kind == "rect" else fcl.Cylinder(dims, 1.0)
    return fcl.CollisionObject(g, fcl.Transform(q, np.array([x, y, 0.0])))


def test_rectangles_and_circles_agree_with_fcl():
    rng = np.random.default_rng(4)
    checked = hits = 0
    for _ in range(1500):
        ka, kb = rng.choice(["rect", "circle"], 2)
        da = rng.uniform(0.1, 0.6, 2) if ka == "rect" else rng.uniform(0.1, 0.6)
        db = rng.uniform(0.1, 0.6, 2) if kb == "rect" else rng.uniform(0.1, 0.6)
        pa = [*rng.uniform(-0.8, 0.8, 2), rng.uniform(-3, 3)]
        pb = [*rng.uniform(-0.8, 0.8, 2), rng.uniform(-3, 3)]
        a = cfree.Rectangle(tuple(da)) if ka == "rect" else cfree.Circle(da)
        b = cfree.Rectangle(tuple(db)) if kb == "rect" else cfree.Circle(db)
        fa, fb = fcl_prism(ka, da, pa), fcl_prism(kb, db, pb)
        res = fcl.DistanceResult()
        d_fcl = fcl.distance(fa, fb, fcl.DistanceRequest(), res)
        d = cfree.distance(a, pa, b, pb)
        hit = cfree.intersects(a, pa, b, pb)
        # FCL's GJK on cylinders is off by up to ~1e-4, so pairs with a circle are checked
        # against the closed form (centre to rectangle, minus the radius), boxes against FCL.
        if "circle" in (ka, kb):
            (pc, rc), (pr, dr) = ((pa, da), (pb, db)) if ka == "circle" else ((pb, db), (pa, da))
            if kb == ka:
                exact = max(np.hypot(pa[0] - pb[0], pa[1] - pb[1]) - da - db, 0.0)
            else:
                c, s = np.cos(pr[2]), np.sin(pr[2])
                dx, dy = pc[0] - pr[0], pc[1] - pr[1]
                local = np.array([c * dx + s * dy, -s * dx + c * dy])
                exact = max(np.linalg.norm(np.maximum(np.abs(local) - dr, 0.0)) - rc, 0.0)
            assert d == pytest.approx(exact, abs=1e-12) and hit == (exact == 0.0 or d == 0.0)
            assert (d_fcl > 1e-3) <= (exact > 0)
        elif d_fcl > 1e-7:
            assert not hit and d == pytest.approx(d_fcl, abs=1e-9), (ka, kb, d, d_fcl)
        else:
            assert fcl.collide(fa, fb, fcl.CollisionRequest(), fcl.CollisionResult()) > 0
            assert hit and d == 0.0
        hits += hit
        checked += 1
    assert 300 < hits < checked - 300


def star(rng, n, size):
    t = (np.arange(n) + 0.8 * rng.uniform(size=n)) / n * 2 * np.pi
    r = size * rng.uniform(0.3, 1.0, n)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def segment_distance(p, a, b):
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return np.linalg.norm(p - (a + t * ab))


def test_non_convex_polygons_against_point_in_polygon():
    rng = np.random.default_rng(8)
    for _ in range(20):
        v = star(rng, int(rng.integers(5, 30)), 1.0)
        poly = cfree.Polygon(v)
        path = Path(v)
        r = rng.uniform(0.0, 0.2)
        circle = cfree.Circle(r)
        for c in rng.uniform(-1.2, 1.2, (200, 2)):
            edge = min(segment_distance(c, v[i], v[(i + 1) % len(v)]) for i in range(len(v)))
            inside = path.contains_point(c)
            want = 0.0 if inside else max(edge - r, 0.0)
            got = cfree.distance(poly, (0, 0, 0), circle, (c[0], c[1], 0.0))
            if inside or edge > r + 1e-9 or edge < r - 1e-9:
                assert got == pytest.approx(want, abs=1e-12), (c, inside, edge)
                assert cfree.intersects(poly, (0, 0, 0), circle, (*c, 0.0)) == (inside or edge <= r)


def test_planar_world_is_vectorised_and_equals_the_pair_tests():
    rng = np.random.default_rng(1)
    obstacles = [(cfree.Rectangle((0.05, 0.4)), (0.5, 0.3, 0.0)), (cfree.Circle(0.1), (0.2, 0.8, 0.0)),
                 (cfree.Polygon([[0, 0], [0.3, 0], [0.3, 0.3], [0.15, 0.1], [0, 0.3]]), (0.7, 0.6, 0.4))]
    obstacles += [(cfree.Circle(0.02), tuple(rng.uniform(0, 1, 2)) + (0.0,)) for _ in range(20)]
    world = cfree.World(obstacles)
    assert world.planar and len(world) == 23
    robot = [(cfree.Rectangle((0.05, 0.05)), (0, 0, 0)), (cfree.Capsule2D(0.05, 0.01), (0.05, 0, 0.3))]
    poses = np.column_stack([rng.uniform(0, 1, (3000, 2)), rng.uniform(-3, 3, 3000)])
    free = world.is_free(robot, poses)
    assert free.dtype == np.bool_ and free.shape == (3000,)
    for q, f in zip(poses[:500], free[:500]):
        base = np.array([[np.cos(q[2]), -np.sin(q[2]), q[0]], [np.sin(q[2]), np.cos(q[2]), q[1]], [0, 0, 1]])
        hit = False
        for s, local in robot:
            lx, ly, lt = local
            m = base @ np.array([[np.cos(lt), -np.sin(lt), lx], [np.sin(lt), np.cos(lt), ly], [0, 0, 1]])
            hit |= any(cfree.intersects(s, m, o, p) for o, p in obstacles)
        assert f == (not hit)
    assert world.is_free(robot, poses[0]) == free[0]
    assert 200 < free.sum() < 2900
    with pytest.raises(ValueError, match=r"poses\[1\]"):
        world.is_free(robot, [[0.5, 0.5, 0.0], [np.nan, 0.0, 0.0]])
    with pytest.raises(ValueError, match="x, y"):
        world.is_free(robot, np.zeros((2, 7)))


def test_planar_contacts_and_closest_points():
    c = cfree.Circle(0.5)
    k = cfree.contact(c, (0, 0, 0), c, (0.6, 0.0, 1.0))
    assert k.depth == pytest.approx(0.4) and np.allclose(k.normal, [1, 0]) and k.point.shape == (2,)
    assert np.allclose(k.point_a - k.point_b, k.depth * k.normal)
    assert cfree.contact(c, (0, 0, 0), c, (1.1, 0.0, 0.0)) is None
    cp = cfree.closest_points(cfree.Rectangle((0.5, 0.5)), (0, 0, 0), c, (2.0, 0.0, 0.0))
    assert cp.distance == pytest.approx(1.0) and np.allclose(cp.point_a, [0.5, 0.0]) and np.allclose(cp.point_b, [1.5, 0.0])
    # A 3×3 matrix pose equals the (x, y, θ) triple.
    th = 0.7
    m = np.array([[np.cos(th), -np.sin(th), 0.3], [np.sin(th), np.cos(th), -0.2], [0, 0, 1]])
    r = cfree.Rectangle((0.4, 0.1))
    assert cfree.distance(r, m, c, (1.0, 0.5, 0.0)) == pytest.approx(cfree.distance(r, (0.3, -0.2, th), c, (1.0, 0.5, 0.0)))
    u = cfree.Polygon([[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]])
    assert not u.convex and len(u.vertices) == 8
    ks = cfree.contacts(u, (0, 0, 0), cfree.Circle(0.3), (1.5, 1.1, 0.0))
    assert ks and all(np.allclose(k.normal, [0, 1]) for k in ks)
    assert cfree.Polygon([[0, 0], [1, 0], [1, 1], [0, 1]]).convex


def test_bad_planar_input_names_the_problem():
    with pytest.raises(ValueError, match="edges 0"):
        cfree.Polygon([[0, 0], [2, 2], [2, 0], [0, 1]])
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        cfree.Polygon(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="radius"):
        cfree.Circle(-1.0)
    with pytest.raises(ValueError, match="half_extents"):
        cfree.Rectangle((1.0, np.nan))
    with pytest.raises(TypeError, match="both must be 3D or both 2D"):
        cfree.intersects(cfree.Circle(1.0), (0, 0, 0), cfree.Sphere(1.0), np.eye(4))
    with pytest.raises(TypeError, match="expected a cfree shape"):
        cfree.distance("circle", (0, 0, 0), cfree.Circle(1.0), (0, 0, 0))
    with pytest.raises(ValueError, match="pose_b"):
        cfree.intersects(cfree.Circle(1.0), (0, 0, 0), cfree.Circle(1.0), (0, np.inf, 0))
    with pytest.raises(ValueError, match="pose_a.*planar pose"):
        cfree.intersects(cfree.Circle(1.0), np.eye(4), cfree.Circle(1.0), (0, 0, 0))
    with pytest.raises(ValueError, match="rigid"):
        cfree.intersects(cfree.Circle(1.0), 2 * np.eye(3), cfree.Circle(1.0), (0, 0, 0))
    with pytest.raises(TypeError, match="2D shape, pose"):
        cfree.World([(cfree.Circle(1.0), (0, 0, 0)), (cfree.Sphere(1.0), np.eye(4))])


def test_outlines_and_plots_of_2d_shapes(tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import cfree.plot

    sq = cfree.Rectangle((0.5, 0.25))
    out = sq.outline((1.0, 2.0, math.pi / 2))
    # The corners, turned a quarter: x extent 0.25, y extent 0.5 about (1, 2).
    assert out.shape == (4, 2)
    assert np.allclose(np.sort(out[:, 0]), [0.75, 0.75, 1.25, 1.25])
    assert np.allclose(np.sort(out[:, 1]), [1.5, 1.5, 2.5, 2.5])
    circle = cfree.Circle(0.3).outline(segments=16)
    assert circle.shape == (16, 2) and np.allclose(np.hypot(circle[:, 0], circle[:, 1]), 0.3)
    cap = cfree.Capsule2D(0.5, 0.1).outline()
    d_axis = np.maximum(np.abs(cap[:, 0]) - 0.5, 0.0)
    assert np.allclose(np.hypot(d_axis, cap[:, 1]), 0.1)
    star = [(0, 0), (2, 0), (2, 2), (1, 0.5), (0, 2)]
    assert np.allclose(cfree.Polygon(star).outline(), star)
    with pytest.raises(ValueError, match="pose"):
        sq.outline((0.0, float("nan"), 0.0))

    obstacles = [(sq, (1.0, 2.0, 0.3)), (cfree.Polygon(star), (3.0, 0.0, 0.0)),
                 (cfree.Circle(0.2), (0.0, 0.0, 0.0)), (cfree.Segment2D((0, 0), (1, 1)), (0, 3, 0))]
    ax = cfree.plot.shapes(obstacles)
    assert len(ax.patches) == 3 and len(ax.lines) == 1
    robot = [(cfree.Rectangle((0.1, 0.05)), (0.0, 0.0, 0.0))]
    cfree.plot.shapes(robot, ax, pose=(2.0, 2.0, 1.0), facecolor="tab:green")
    placed = ax.patches[-1].get_xy()[:-1]
    expect = cfree.Rectangle((0.1, 0.05)).outline((2.0, 2.0, 1.0))
    assert np.allclose(placed, expect)
    with pytest.raises(TypeError, match="parts\\[0\\]"):
        cfree.plot.shapes([(cfree.Sphere(1.0), np.eye(4))])
    ax.figure.savefig(tmp_path / "shapes.png")

    pts = cfree.halton(64, 2)
    ax2 = cfree.plot.samples(pts)
    center, r, exact = cfree.largest_empty_ball(pts)
    circles = [p for p in ax2.patches if isinstance(p, mpl.patches.Circle)]
    assert len(circles) == 1 and circles[0].get_radius() == pytest.approx(r)
    assert f"{r:.4f}" in ax2.get_title()
    with pytest.raises(ValueError, match="pts"):
        cfree.plot.samples(np.zeros((4, 3)))
