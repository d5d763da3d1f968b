"""A Python class as a state space (issue #28 item 4), against the built-in equivalent.

The user's `sample(u)` maps uniform numbers drawn by cfree's seeded engine, so a Python
re-implementation of a built-in space that computes what it computes gets the same samples,
distances and interpolations, hence the same path bit for bit: R^2 (the maze's corridors for
a translating robot) against RealVector, SE(2) with OMPL's metric against
Compound([(RealVector, 1), (SO2, 0.5)], p=1). Then: every planner family runs on it, the
nearest-neighbour structures agree, cfree.Planner takes it, and bad methods (wrong shape,
NaN distance, an exception) stop the plan with an error naming the method."""

import math
import pathlib

import numpy as np
import pytest

import cfree

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"
MAZE = cfree.Scene.load(SCENES / "maze.toml")
TAU = 2.0 * math.pi


class Plane:
    """R^2 in a box, L2: the operations as cfree's RealVector computes them."""

    dim = 2

    def __init__(self, lo=(0.0, 0.0), hi=(1.0, 1.0)):
        self.lo, self.hi = np.array(lo, float), np.array(hi, float)
        self.bounds = (self.lo, self.hi)
        self.calls = 0

    def distance(self, a, b):
        self.calls += 1
        dx, dy = a[0] - b[0], a[1] - b[1]
        return math.sqrt(dx * dx + dy * dy)

    def interpolate(self, a, b, t):
        return a + t * (b - a)

    def sample(self, u):
        return self.lo + u * (self.hi - self.lo)


def _wrap(a):
    if -math.pi <= a < math.pi:
        return a
    w = (a + math.pi) % TAU - math.pi
    return w - TAU if w >= math.pi else w


def _angle(a, b):
    d = abs(a - b)
    d = d if d < TAU else d % TAU
    return min(d, TAU - d)


class OmplSE2:
    """SE(2) as OMPL measures it: |Δp| + 0.5·|Δθ| (a weighted sum), the largest component
    fraction for discrete checks (OMPL's compound rule), θ wrapped."""

    dim = 3
    bounds = ([0.0, 0.0, -math.pi], [1.0, 1.0, math.pi])
    max_extent = math.sqrt(2.0) + 0.5 * math.pi
    name = "OMPL SE(2)"

    def distance(self, a, b):
        dx, dy = a[0] - b[0], a[1] - b[1]
        return math.sqrt(dx * dx + dy * dy) + 0.5 * _angle(a[2], b[2])

    def extent_fraction(self, a, b):
        dx, dy = a[0] - b[0], a[1] - b[1]
        return max(0.0, math.sqrt(dx * dx + dy * dy) / math.sqrt(2.0), _angle(a[2], b[2]) / math.pi)

    def interpolate(self, a, b, t):
        d = _wrap(b[2] - a[2])
        d = math.pi if d == -math.pi else d
        xy = a[:2] + t * (b[:2] - a[:2])
        return np.array([xy[0], xy[1], _wrap(a[2] + t * d)])

    def sample(self, u):
        return np.array([u[0], u[1], -math.pi + TAU * u[2]])

    def enforce_bounds(self, q):
        return np.array([min(max(q[0], 0.0), 1.0), min(max(q[1], 0.0), 1.0), _wrap(q[2])])


def _maze_r2(q):
    return MAZE.is_valid([q[0], q[1], 0.0])


R2 = dict(start=[0.1, 0.1], goal=[0.3, 0.9], is_valid=_maze_r2)


def test_a_python_r2_gives_the_built_in_path_bit_for_bit():
    for planner, seed in [("rrtconnect", 1), ("rrt", 2), ("prm", 3)]:
        user = Plane()
        a = cfree.plan(space=cfree.RealVector([0, 0], [1, 1]), planner=planner, seed=seed, **R2)
        b = cfree.plan(space=user, planner=planner, seed=seed, **R2)
        assert a.solved and b.solved, planner
        np.testing.assert_array_equal(a.path, b.path)
        assert a.stats["iterations"] == b.stats["iterations"] and user.calls > 0
    # A quasi-random sequence drives the user's space through the same map.
    a = cfree.plan(space=cfree.RealVector([0, 0], [1, 1]), sampler="halton", seed=4, **R2)
    b = cfree.plan(space=Plane(), sampler="halton", seed=4, **R2)
    np.testing.assert_array_equal(a.path, b.path)


def test_a_python_se2_with_ompls_metric_matches_the_compound():
    ompl = cfree.Compound([(cfree.RealVector([0, 0], [1, 1]), 1.0), (cfree.SO2(), 0.5)], p=1)
    # The maze's first corridor (the full maze takes ~3,000 vertices: slow with Python distances).
    q = dict(start=MAZE.start, goal=[0.3, 0.9, 0.0], is_valid=MAZE.is_valid, planner="rrtconnect")
    for seed in range(4):
        a = cfree.plan(space=ompl, seed=seed, **q)
        b = cfree.plan(space=OmplSE2(), seed=seed, **q)
        assert a.solved and b.solved, seed
        np.testing.assert_array_equal(a.path, b.path)
        assert abs(a.length - b.length) <= 1e-12


def test_every_planner_family_and_nn_structure_runs_on_a_user_space():
    free = dict(start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=lambda q: not (0.45 <= q[0] <= 0.55 and q[1] < 0.7))
    base = cfree.plan(space=Plane(), seed=5, nn="linear", **free)
    for nn in ["kdtree", "gnat"]:
        r = cfree.plan(space=Plane(), seed=5, nn=nn, **free)
        np.testing.assert_array_equal(base.path, r.path)
    for planner in ["est", "lazyprm", "kpiece", "bitrrt", "lbkpiece", "fmt", "rrtstar", "informedrrtstar"]:
        limits = dict(max_iterations=300, samples=200) if planner == "fmt" else dict(max_iterations=300)
        if planner in ("est", "kpiece", "bitrrt", "lbkpiece"):
            limits = dict(max_iterations=5000)
        r = cfree.plan(space=Plane(), planner=planner, seed=1, nn="gnat", **limits, **free)
        assert r.solved, planner
        assert all(free["is_valid"](q) for q in r.path)
    # The informed planner keeps only samples that could shorten the path (rejection by the metric).
    r = cfree.plan(space=Plane(), planner="informedrrtstar", seed=2, max_iterations=300, **free)
    assert r.solved and r.length >= 0.8 - 1e-9


def test_planner_objects_and_valid_samplers_take_a_user_space():
    space = Plane()
    p = cfree.Planner(space, _maze_r2, "rrt", start=R2["start"], goal=R2["goal"], seed=7, max_iterations=300)
    r1 = p.solve()
    r2 = p.solve()  # continues the same tree
    assert r2.stats["vertices"] >= r1.stats["vertices"]
    for vs in ["obstacle", "gaussian", "bridge"]:
        r = cfree.plan(space=Plane(), planner="prm", valid_sampler=vs, seed=1, **R2)
        assert r.solved, vs


class _Bad(Plane):
    def __init__(self, what):
        super().__init__()
        self.what, self.n = what, 0

    def distance(self, a, b):
        self.n += 1
        if self.what == "nan" and self.n > 50:
            return float("nan")
        if self.what == "negative" and self.n > 50:
            return -1.0
        if self.what == "raise" and self.n > 50:
            raise RuntimeError("user distance broke")
        return super().distance(a, b)

    def sample(self, u):
        if self.what == "shape":
            return np.zeros(3)
        if self.what == "outside":
            return np.array([2.0, 0.5])
        return super().sample(u)

    def interpolate(self, a, b, t):
        if self.what == "interp":
            return [float("inf"), 0.0]
        return super().interpolate(a, b, t)


@pytest.mark.parametrize(
    "what, error, words",
    [
        ("nan", ValueError, ["space.distance", "NaN"]),
        ("negative", ValueError, ["space.distance", "-1"]),
        ("raise", RuntimeError, ["user distance broke"]),
        ("shape", ValueError, ["space.sample", "(3,)"]),
        ("outside", ValueError, ["space.sample", "outside"]),
        ("interp", ValueError, ["space.interpolate", "finite"]),
    ],
)
def test_a_bad_method_stops_the_plan_and_is_raised(what, error, words):
    for planner in ["rrtconnect", "prm"]:
        with pytest.raises(error) as e:
            cfree.plan(space=_Bad(what), planner=planner, seed=0, time_limit=5, **R2)
        assert all(w in str(e.value) for w in words), str(e.value)


def test_what_is_not_a_space_is_named():
    class NoSample:
        dim = 2

        def distance(self, a, b):
            return 0.0

        def interpolate(self, a, b, t):
            return a

    with pytest.raises(TypeError, match="no sample"):
        cfree.plan(space=NoSample(), **R2)

    # A subclass of cfree.Space would plan in no space: refused with the rule.
    class Sub(cfree.Space):
        def distance(self, a, b):
            return 0.0

    with pytest.raises(TypeError, match="plain class"):
        Sub()

    unbounded = Plane()
    unbounded.bounds = None
    with pytest.raises(ValueError, match="max_extent"):
        cfree.plan(space=unbounded, **R2)
    unbounded.max_extent = float("nan")
    with pytest.raises(ValueError, match="max_extent"):
        cfree.plan(space=unbounded, **R2)
    bad_dim = Plane()
    bad_dim.dim = 0
    with pytest.raises(ValueError, match="space.dim"):
        cfree.plan(space=bad_dim, **R2)
    # The start is checked against the user's bounds as against a built-in space's.
    with pytest.raises(ValueError, match="start"):
        cfree.plan(space=Plane(), start=[1.5, 0.1], goal=[0.3, 0.9], is_valid=_maze_r2)
