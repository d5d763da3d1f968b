"""Robot arms from Python: cfree.plan(robot=, world=, start=, goal=) on MotionBenchMaker
problems (one per set for the Panda, one for the UR5 and the Fetch), every planner's path
re-checked by Robot.is_valid on states 1/256 rad apart (8× finer than the planner checks);
simplified paths re-checked at the planner's own 1/32 rad (smoothing draws the path against
the obstacles: between states 1/32 rad apart it may graze one, which discrete validation
cannot see); several goals; same seed, same path; cfree.Planner; named errors. Robot.is_valid (the 8-lane checker) against the scalar
f64 checker on thousands of random configurations of the three robots, and on odd numpy
layouts. Needs the robot data in ../shared/data/robots (skipped without it)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import cfree

SETS = cfree.mbm.SETS
GROUPS = cfree.mbm.GROUPS
RANGE = cfree.mbm.RANGES  # VAMP's RRT-Connect ranges
DATA = cfree.mbm.find_data(Path(__file__).parent)
pytestmark = pytest.mark.skipif(DATA is None, reason="no shared/data/robots beside the repository")


def load_robot(name):
    return cfree.mbm.robot(name, DATA)


@pytest.fixture(scope="module")
def problems():
    """A loader of problem 0001 of a set (a fresh robot each call, its held joints set by
    the problem's request; cfree.mbm keeps the archives' text after the first read)."""

    def get(name, s):
        robot = load_robot(name)
        (p,) = cfree.mbm.problems(robot, name, DATA, sets=[s], indices=[1])
        return robot, p.world, p.start, p.goal

    return get


def dense(path, step=1.0 / 256):
    """The path's states at most `step` (L2) apart, its waypoints included."""
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        out.append(a + np.linspace(0, 1, n + 1)[1:, None] * (b - a))
    return np.concatenate(out)


FINE = 1.0 / 256
STEP = 1.0 / 32  # the planner's largest gap between checked states on a motion


def assert_free_path(robot, world, r, start, goal, step=FINE):
    assert r.solved, r.stats
    p = r.path
    assert p.dtype == np.float64 and p.ndim == 2 and p.shape[1] == robot.dim and len(p) >= 2
    np.testing.assert_array_equal(p[0], start)
    np.testing.assert_array_equal(p[-1], goal)
    assert (p >= robot.lower).all() and (p <= robot.upper).all()
    states = dense(p, step)
    assert robot.is_valid(states, world).all(), f"a returned motion collides at states {step} rad apart"


@pytest.mark.parametrize("s", SETS)
def test_panda_plans_one_problem_per_set(problems, s):
    robot, world, start, goal = problems("panda", s)
    kw = dict(robot=robot, world=world, start=start, goal=goal, seed=1, range=1.0, time_limit=5)
    raw = cfree.plan(simplify=False, **kw)
    assert_free_path(robot, world, raw, start, goal)
    assert raw.stats["planner"] == "rrtconnect" and raw.stats["validation"] == "discrete"
    r = cfree.plan(**kw)  # simplified by default
    assert_free_path(robot, world, r, start, goal, STEP)
    assert r.stats["length"] <= r.stats["raw_length"] + 1e-12
    assert r.stats["raw_length"] == raw.stats["length"]


@pytest.mark.parametrize("name,s", [("ur5", "bookshelf_tall"), ("fetch", "table_pick"), ("ur5", "cage")])
def test_ur5_and_fetch_plan(problems, name, s):
    robot, world, start, goal = problems(name, s)
    if not (robot.is_valid(start, world) and robot.is_valid(goal, world)):
        pytest.skip(f"{name} {s} 0001: start or goal in collision under the sphere model")
    kw = dict(robot=robot, world=world, start=start, goal=goal, seed=0, range=RANGE[name], time_limit=5)
    assert_free_path(robot, world, cfree.plan(simplify=False, **kw), start, goal)
    assert_free_path(robot, world, cfree.plan(**kw), start, goal, STEP)


PLANNERS = [
    "rrt", "est", "prm", "lazyprm", "rrtstar", "prmstar", "kpiece", "bitrrt", "lbkpiece",
    "informedrrtstar", "fmt", "bitstar", "aorrtc",
]  # fmt: skip


@pytest.mark.parametrize("planner", PLANNERS)
def test_every_planner_plans_for_an_arm(problems, planner):
    # A table problem (the fast rrtconnect is the other tests'); optimising planners stop at
    # their first solution through a cost threshold no path misses.
    # fmt: batches of 300 samples (its default 1000 takes seconds on a 7-joint arm).
    robot, world, start, goal = problems("panda", "table_pick")
    r = cfree.plan(
        robot=robot, world=world, start=start, goal=goal, planner=planner, seed=2, time_limit=2,
        cost_threshold=1e9, simplify=False, samples=300 if planner == "fmt" else None,
    )  # fmt: skip
    assert_free_path(robot, world, r, start, goal)
    assert r.stats["planner"] == planner


def test_same_seed_same_path_and_planner_object(problems):
    robot, world, start, goal = problems("panda", "bookshelf_small")
    kw = dict(robot=robot, world=world, start=start, goal=goal, range=1.0, simplify=False)
    a = cfree.plan(seed=7, **kw)
    b = cfree.plan(seed=7, **kw)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.stats["iterations"] == b.stats["iterations"]
    c = cfree.plan(seed=8, **kw)
    assert not np.array_equal(a.path, c.path)
    # A Planner's first solve is plan's.
    p = cfree.Planner(planner="rrtconnect", seed=7, **kw)
    np.testing.assert_array_equal(p.solve().path, a.path)
    assert "robot" not in p.settings() and p.settings()["seed"] == 7
    # A roadmap kept across solves: the second continues the first's.
    prm = cfree.Planner(planner="prm", seed=3, **kw)
    r1 = prm.solve()
    n1 = prm.progress["vertices"]
    r2 = prm.solve()
    assert r1.solved and r2.solved and prm.progress["vertices"] >= n1 and prm.progress["solves"] == 2
    for r in (r1, r2):
        assert_free_path(robot, world, r, start, goal)


def test_several_goals_skip_those_in_collision(problems):
    robot, world, start, goal = problems("panda", "box")
    # A goal in collision (the arm folded into itself) first: skipped; the path ends at a free one.
    bad = np.array([0.0, 1.7, 0.0, -0.07, 0.0, 0.0, 0.0])
    assert not robot.is_valid(bad, world)
    r = cfree.plan(robot=robot, world=world, start=start, goal=np.stack([bad, goal]), seed=0, range=1.0)
    assert_free_path(robot, world, r, start, goal, STEP)


def test_without_world_self_collision_only(problems):
    robot, _, start, goal = problems("panda", "cage")
    r = cfree.plan(robot=robot, start=start, goal=goal, seed=0)
    assert_free_path(robot, None, r, start, goal, STEP)
    r2 = cfree.plan(robot=robot, world=None, start=start, goal=goal, seed=0)
    np.testing.assert_array_equal(r.path, r2.path)


def test_bad_input_names_the_field(problems):
    robot, world, start, goal = problems("panda", "box")
    kw = dict(robot=robot, world=world, start=start, goal=goal)

    def raises(exc, match, **over):
        with pytest.raises(exc, match=match):
            cfree.plan(**{**kw, **over})

    raises(ValueError, "start", start=start[:6])
    raises(ValueError, "goal", goal=np.append(goal, 0.0))
    raises(ValueError, "start", start=np.where(np.arange(7) == 2, np.nan, start))
    raises(ValueError, "goal", goal=np.where(np.arange(7) == 0, np.inf, goal))
    raises(ValueError, "start.*outside the bounds", start=np.where(np.arange(7) == 0, robot.upper[0] + 0.1, start))
    bad = np.array([0.0, 1.7, 0.0, -0.07, 0.0, 0.0, 0.0])
    raises(ValueError, "start.*collision", start=bad)
    raises(ValueError, "goal.*collision", goal=bad)
    raises(ValueError, "goal.*every goal state is in collision", goal=np.stack([bad, bad]))
    raises(TypeError, "world: must be a cfree.Environment", world="box.yaml")
    raises(TypeError, "robot: must be a cfree.Robot", robot=object())
    raises(ValueError, "is_valid: not with robot", is_valid=lambda q: True)
    raises(ValueError, "space: not with robot", space=cfree.RealVector([0] * 7, [1] * 7))
    raises(ValueError, "validation", validation="exact")
    raises(ValueError, "start: required", start=None)
    raises(ValueError, "range", range=-1.0)
    raises(ValueError, "planner", planner="nope")
    with pytest.raises(ValueError, match="world: give it with robot"):
        cfree.plan(world=world, space=cfree.RealVector([0] * 7, [1] * 7), start=start, goal=goal)


@pytest.mark.parametrize("name", list(GROUPS))
def test_is_valid_lanes_equal_the_f64_checker(problems, name):
    # Random configurations over the limits (a third free, many within a sphere's width of
    # contact), and states along the straight start→goal line, which grazes the obstacles.
    robot, world, start, goal = problems(name, "bookshelf_small")
    rng = np.random.default_rng(5)
    qs = robot.lower + (robot.upper - robot.lower) * rng.random((3000, robot.dim))
    line = start + np.linspace(0, 1, 1001)[:, None] * (goal - start)
    for w in (world, None):
        for x in (qs, line):
            got = robot.is_valid(x, w)
            np.testing.assert_array_equal(got, robot._is_valid_f64(x, w))
            assert 0 < got.sum() < len(x) or x is line
    one = [robot.is_valid(q, world) for q in qs[:50]]
    assert one == list(robot._is_valid_f64(qs[:50], world))
    assert all(type(v) is bool for v in one)


def test_is_valid_reads_every_layout(problems):
    robot, world, _, _ = problems("panda", "table_pick")
    rng = np.random.default_rng(9)
    a = robot.lower + (robot.upper - robot.lower) * rng.random((101, 7))
    expect = robot.is_valid(a, world)
    big = np.zeros((202, 7))
    big[::2] = a
    wide = np.zeros((101, 21))
    wide[:, ::3] = a
    for x in (np.asfortranarray(a), big[::2], wide[:, ::3], a.tolist(), a[::-1][::-1]):
        np.testing.assert_array_equal(robot.is_valid(x, world), expect)
    f32 = a.astype(np.float32)
    np.testing.assert_array_equal(robot.is_valid(f32, world), robot.is_valid(f32.astype(np.float64), world))
    ints = rng.integers(-2, 3, size=(40, 7))
    np.testing.assert_array_equal(robot.is_valid(ints, world), robot._is_valid_f64(ints.astype(float), world))
    empty = robot.is_valid(np.zeros((0, 7)), world)
    assert empty.shape == (0,) and empty.dtype == np.bool_
    odd = a[:12].copy()
    odd[3, 2], odd[7, 0], odd[9, 6] = np.nan, np.inf, -np.inf
    got = robot.is_valid(odd, world)
    assert not got[[3, 7, 9]].any()
    np.testing.assert_array_equal(np.delete(got, [3, 7, 9]), np.delete(expect[:12], [3, 7, 9]))
    assert robot.is_valid(np.full(7, np.nan), world) is False
    for bad in (np.zeros(6), np.zeros((3, 6)), np.zeros((2, 3, 7))):
        with pytest.raises(ValueError, match="q: shape"):
            robot.is_valid(bad, world)
    with pytest.raises(TypeError, match="q"):
        robot.is_valid(np.zeros(7, complex), world)
    with pytest.raises(TypeError):
        robot.is_valid(a, "world")


def test_example_arm_mbm(capsys, tmp_path):
    path = Path(__file__).resolve().parents[1] / "examples" / "arm_mbm.py"
    spec = importlib.util.spec_from_file_location("arm_mbm", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main(["--set", "bookshelf_tall", "--no-simplify"]) == 0
    out = capsys.readouterr().out
    assert "rrtconnect: solved" in out and "all free: True; at 1/256 rad: 0 of" in out
    assert mod.main(["--data", str(tmp_path)]) == 0
    assert "no robot data" in capsys.readouterr().out
