"""docs/coming-from-ompl.md: its Python blocks run, every cfree name and keyword it mentions
exists, its defaults and stats keys are what the package says, its planner names parse; the
three OMPL demos ported in python/examples/ run (short limits) and do what they claim."""

import importlib
import importlib.util
import inspect
import math
import pathlib
import re

import numpy as np
import pytest

import cfree

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "coming-from-ompl.md"
TEXT = PAGE.read_text()
EXAMPLES = ROOT / "python" / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# ------------------------------------------------------------------ the page


def test_page_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", TEXT, flags=re.S)
    assert len(blocks) >= 4
    for code in blocks:
        exec(compile(code, str(PAGE), "exec"), {})


def test_every_cfree_name_on_the_page_exists():
    names = set(re.findall(r"\bcfree\.([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)", TEXT))
    assert len(names) > 50
    for name in sorted(names):
        obj = cfree
        parts = name.split(".")
        for i, part in enumerate(parts):
            if not hasattr(obj, part) and inspect.ismodule(obj):  # a submodule: cfree.bench
                importlib.import_module(".".join(["cfree", *parts[:i + 1]]))
            assert hasattr(obj, part), f"cfree.{name}: the page names it, the package has no {part}"
            obj = getattr(obj, part)


def keywords():
    """Every `name=` the page writes inside backticks."""
    spans = re.findall(r"`([^`\n]+)`", TEXT)
    return {k for s in spans for k in re.findall(r"(?<![\w.])([a-z_]\w*)=(?!=)", s)}


def test_every_keyword_on_the_page_is_taken():
    taken = set()
    for f in [cfree.plan, cfree.Planner.set_start_goal, cfree.Path.interpolate, cfree.Path.simplify,
              cfree.RealVector, cfree.SE2, cfree.Compound, cfree.Space.sample, cfree.kino.plan]:
        taken |= set(inspect.signature(f).parameters)
    taken |= set(inspect.signature(cfree.Path).parameters)
    missing = keywords() - taken
    assert not missing, f"the page writes keywords no cfree function takes: {sorted(missing)}"
    assert {"resolution", "range", "goal_sampler", "cost_threshold", "on_solution"} <= keywords()


def test_ompls_se2_and_se3_distances_are_the_pages_compounds():
    """The page's spelling of OMPL's SE(2) and SE(3) metrics gives OMPL's distances."""
    ob = pytest.importorskip("ompl.base")
    for n in (2, 3):
        space = ob.SE2StateSpace() if n == 2 else ob.SE3StateSpace()
        bounds = ob.RealVectorBounds(n)
        bounds.setLow(-1)
        bounds.setHigh(1)
        space.setBounds(bounds)
        rot = cfree.SO2() if n == 2 else cfree.SO3()
        ours = cfree.Compound([(cfree.RealVector([-1.0] * n, [1.0] * n), 1.0), (rot, 0.5)], p=1)
        pairs = ours.sample(40, seed=n)
        for qa, qb in zip(pairs[0::2], pairs[1::2]):
            a, b = space.allocState(), space.allocState()
            for s, q in ((a, qa), (b, qb)):
                if n == 2:
                    s.setX(q[0])
                    s.setY(q[1])
                    s.setYaw(q[2])
                else:
                    s.setXYZ(*q[:3])
                    r = s.rotation()
                    r.x, r.y, r.z, r.w = q[3:]
            assert ours.distance(qa, qb) == pytest.approx(space.distance(a, b), rel=1e-12, abs=1e-12)


def test_stats_keys_are_the_pages():
    listed = re.search(r"### `stats`\n\n(.*?)\n\n", TEXT, flags=re.S).group(1)
    keys = set(re.findall(r"`(\w+)`", listed)) - {"stats", "goal_distance"}
    space = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    r = cfree.plan(space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: True)
    assert set(r.stats) == keys
    g = cfree.plan(space=space, start=[0.1, 0.1], goal=lambda q: bool(q[0] > 0.8), is_valid=lambda q: True,
                   planner="rrt", goal_distance=lambda q: max(0.8 - float(q[0]), 0.0))
    assert set(g.stats) == keys | {"goal_distance"}


def test_defaults_are_the_pages():
    p = cfree.Planner(cfree.RealVector([0.0], [1.0]), lambda q: True, start=[0.0], goal=[1.0])
    s = p.settings()
    assert s["planner"] == "rrtconnect" and s["time_limit"] == 10.0 and s["max_iterations"] == 200_000
    assert s["resolution"] == 0.01 and s["goal_bias"] == 0.05 and s["simplify"] is True
    assert s["seed"] == 0 and s["range"] == 0.0 and s["k"] == 0 and s["validation"] == "discrete"
    assert s["nn"] == "kdtree" and s["rng"] == "pcg64" and s["objective"] == "length"
    row = lambda name: re.search(rf"^\| {name} \| (.*?) \|", TEXT, flags=re.M).group(1)  # noqa: E731
    assert "rrtconnect" in row("planner") and "10 s" in row("time limit")
    assert "200,000" in row("iteration limit") and "0.01" in row("resolution")
    assert "0.05" in row("goal bias") and "`simplify=True`" in row("simplification")


def test_planner_names_on_the_page_parse_and_solve():
    table = TEXT.split("### Planners")[1].split("### Defaults")[0]
    ours = {n for line in table.splitlines() if line.startswith("| `og.") for n in re.findall(r'`"(\w+)"`', line)}
    ompl = set(re.findall(r'`"([\w*]+)"`', table.split("| OMPL |")[0]))
    assert {"rrtconnect", "fmt", "bitstar", "aorrtc", "kpiece"} <= ours and "PRM*" in ompl
    space = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    for name in sorted(ours | ompl):
        r = cfree.plan(space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: True,
                       planner=name, max_iterations=300, time_limit=2.0, seed=1)
        assert r.solved, name
    with pytest.raises(ValueError, match="planner"):
        cfree.plan(space=space, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: True, planner="SORRTstar")


def test_the_page_links_each_demo():
    for name in ["ompl_point2d", "ompl_rigid_body", "ompl_optimal"]:
        assert f"(../python/examples/{name}.py)" in TEXT
        assert (EXAMPLES / f"{name}.py").is_file()


# ------------------------------------------------------------------ the demos


def test_point2d_demo(tmp_path, capsys):
    demo = load("ompl_point2d")
    out = tmp_path / "result_demo.ppm"
    env = demo.main(["--solves", "2", "--time", "5", "--out", str(out)])
    assert "Found 2 solutions" in capsys.readouterr().out
    image, start, goal = demo.make_maze()
    free = (image > 127).all(axis=2)
    # Re-checked on the maze as it was (the demo draws the path into its image in red, as
    # OMPL's does, and red pixels are not free).
    fresh = demo.Plane2DEnvironment(image)
    path = cfree.Path(env.path.states, space=fresh.space, is_valid=fresh.is_valid, resolution=fresh.resolution)
    assert path.length() <= env.raw_length and path.check()
    states = path.states
    assert np.allclose(states[0], start) and np.allclose(states[-1], goal)
    # Never through a wall (walls are 16 px thick): every point along the path, a pixel
    # apart, has a free pixel within one pixel.
    padded = np.pad(free, 1)
    for a, b in zip(states[:-1], states[1:]):
        for t in np.linspace(0.0, 1.0, int(np.ceil(np.linalg.norm(b - a))) + 1):
            x, y = (a + t * (b - a)).astype(int)
            assert padded[y:y + 3, x:x + 3].any(), (a, b, t)
    # The image: the demo's header and the path drawn in red, on free pixels only.
    data = out.read_bytes()
    h, w = image.shape[:2]
    header = b"P6\n%d %d\n255\n" % (w, h)
    assert data.startswith(header)
    pixels = np.frombuffer(data[len(header):], dtype=np.uint8).reshape(h, w, 3)
    red = (pixels == [255, 0, 0]).all(axis=2)
    assert red.sum() > path.length() / 2 and not (red & ~free).any()


@pytest.mark.parametrize("space", ["se2", "se3"])
def test_rigid_body_demo(space, capsys):
    demo = load("ompl_rigid_body")
    (simple, path), hard = demo.main(["--space", space, "--time", "2", "--seed", "3"])
    text = capsys.readouterr().out
    assert simple.solved and hard.solved and "Found solution:" in text
    assert "planner: rrtconnect" in text.lower()  # settings() as OMPL's printSettings
    assert path.length() <= simple.raw_length + 1e-12
    for states in (path.states, hard.path):
        assert (states[:, 0] < 0.6).all()  # the half-plane x < 0.6 is convex: segments stay in it
        assert states[0, 0] == 0.5 and states[-1, 0] == -0.5
    dim = 3 if space == "se2" else 7
    assert hard.path.shape[1] == dim and f"Geometric path with {len(path)} states" in text


def off_disc(path, step=0.002):
    """Every point of the path outside the disc, checked every `step`; and the least
    clearance."""
    least = math.inf
    for a, b in zip(path[:-1], path[1:]):
        for t in np.linspace(0.0, 1.0, int(np.ceil(np.linalg.norm(b - a) / step)) + 1):
            q = a + t * (b - a)
            least = min(least, math.hypot(q[0] - 0.5, q[1] - 0.5) - 0.25)
    return least


def test_optimal_demo_objectives(capsys):
    demo = load("ompl_optimal")
    limit = dict(max_iterations=3000)
    length = demo.plan(0.5, "RRTstar", "PathLength", **limit)
    assert length.solved and length.cost == pytest.approx(length.length)
    # 0.01 is the validity resolution of the unit square: corners may be clipped by less.
    assert off_disc(length.path) > -0.01
    assert math.sqrt(2) < length.length < 1.7  # the optimum goes round the disc: 1.504
    # ThresholdPathLength: stops at the first path of length ≤ 1.51, before the limit.
    th = demo.plan(10.0, "RRTstar", "ThresholdPathLength", max_iterations=200_000)
    assert th.solved and th.cost <= 1.51 and th.stats["threshold_met"]
    assert th.stats["iterations"] < 200_000 and th.time < 10.0
    clear = demo.plan(0.5, "RRTstar", "PathClearance", **limit)
    assert clear.solved and off_disc(clear.path) > -0.01 and 0 < clear.cost < math.inf
    combo = demo.plan(0.5, "RRTstar", "WeightedLengthAndClearanceCombo", **limit)
    assert combo.solved and combo.cost > 5.0 * combo.length
    out = capsys.readouterr().out
    assert out.count("rrtstar found solution of path length") == 4
    assert demo.plan(0.5, "SORRTstar", "PathLength") is None


@pytest.mark.parametrize("planner", ["InformedRRTstar", "BITstar", "FMTstar", "AORRTC", "PRMstar"])
def test_optimal_demo_planners(planner):
    demo = load("ompl_optimal")
    r = demo.plan(1.0, planner, "PathLength", max_iterations=500)
    assert r.solved and off_disc(r.path) > -0.01 and r.cost == pytest.approx(r.length)
    assert r.path[0].tolist() == [0.0, 0.0] and r.path[-1].tolist() == [1.0, 1.0]


def ompl_state_cost_integral(path, cost, fraction=0.01):
    """OMPL's StateCostIntegralObjective(si, enableMotionCostInterpolation=True).motionCost
    summed over the path (src/ompl/base/objectives/src/StateCostIntegralObjective.cpp):
    each motion cut into ceil(d / (fraction · max extent)) pieces, trapezoids of the state
    costs. (OMPL 2.0.1's Python bindings do not call a Python stateCost override, so the
    demo's objective is evaluated here as OMPL's C++ evaluates it.)"""
    step = fraction * math.sqrt(2.0)  # the unit square's maximum extent
    total = 0.0
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, math.ceil(np.linalg.norm(b - a) / step))
        pts = [a + (j / n) * (b - a) for j in range(n)] + [b]
        total += sum(0.5 * (cost(p) + cost(q)) * np.linalg.norm(q - p) for p, q in zip(pts[:-1], pts[1:]))
    return total


def test_optimal_demo_clearance_cost_is_ompls():
    """The ported clearance objectives give a path the cost OMPL's demo objectives do."""
    import sys

    demo = load("ompl_optimal")
    checker = demo.ValidityChecker()
    cost = lambda q: 1.0 / (checker.clearance(q) + sys.float_info.min)  # noqa: E731
    r = demo.plan(0.3, "RRTstar", "PathClearance", max_iterations=500)
    assert r.cost == pytest.approx(ompl_state_cost_integral(r.path, cost), rel=1e-9)
    r = demo.plan(0.3, "RRTstar", "WeightedLengthAndClearanceCombo", max_iterations=500)
    assert r.cost == pytest.approx(5.0 * r.length + ompl_state_cost_integral(r.path, cost), rel=1e-9)
