"""Optimisation objectives from Python: names, callables and weighted sums are honoured or
refused by name, a cost threshold stops RRT* early (counted in iterations), the clearance
objective keeps a path away from the obstacle, best costs are reported, and costs equal
OMPL's PathGeometric.cost on the same paths where OMPL's bindings can compute them (the
test skips without `ompl`). Every plan is bounded by iterations (milliseconds)."""
import math

import numpy as np
import pytest

import cfree

SQUARE = cfree.RealVector([0.0, 0.0], [1.0, 1.0])


def clearance(q):
    return math.hypot(q[0] - 0.5, q[1] - 0.5) - 0.2


def free(q):
    return clearance(q) > 0.0


def run(**kw):
    base = dict(space=SQUARE, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=free, planner="rrtstar",
                seed=3, max_iterations=1500, time_limit=60.0)
    base.update(kw)
    return cfree.plan(**base)


def min_clearance(path):
    worst = math.inf
    for a, b in zip(path[:-1], path[1:]):
        for t in np.linspace(0, 1, 50):
            worst = min(worst, clearance(a + t * (b - a)))
    return worst


def test_threshold_stops_rrt_star_early_and_best_costs_improve():
    r = run(start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: True, cost_threshold=1.25,
            max_iterations=100_000)
    s = r.stats
    assert r.solved and s["threshold_met"] and s["iterations"] < 100_000
    assert r.cost <= 1.25 and s["cost"] == r.cost
    costs = [c for _, _, c in r.best_costs]
    assert costs == sorted(costs, reverse=True) and costs[-1] <= 1.25
    full = run(start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=lambda q: True, max_iterations=2000)
    assert full.stats["iterations"] == 2000 and not full.stats["threshold_met"]


def test_clearance_objective_keeps_away_from_the_disc():
    length = run()
    for obj in ["clearance", "maxminclearance", [("length", 1.0), ("clearance", 0.05)]]:
        r = run(objective=obj, clearance=clearance, validation="discrete")
        assert r.solved
        assert min_clearance(r.path) > min_clearance(length.path) + 0.01, obj
    # Without a clearance the objective is refused by name.
    with pytest.raises(ValueError, match="objective"):
        run(objective="clearance")


def test_callables_state_cost_and_errors():
    # A cost high below y = 0.5: the path stays above.
    cost = lambda q: 10.0 if q[1] < 0.5 else 1.0  # noqa: E731
    for kw in [dict(objective=cost), dict(objective="statecost", state_cost=cost)]:
        r = run(**kw)
        assert r.solved and all(q[1] >= 0.45 for q in r.path), kw
    r = run(objective="work", state_cost=lambda q: q[1])
    assert r.solved and r.cost > 0
    with pytest.raises(ValueError, match="statecost"):
        run(objective="statecost")
    with pytest.raises(ValueError, match="objective"):
        run(objective="speed")
    with pytest.raises(TypeError, match="objective"):
        run(objective=3)
    with pytest.raises(ZeroDivisionError):
        run(objective=lambda q: 1 / 0)
    with pytest.raises(ValueError, match="maxminclearance"):
        run(objective=[("maxminclearance", 1.0)], clearance=clearance, validation="discrete")


def test_first_solution_planners_report_the_cost():
    r = run(planner="rrtconnect", objective="clearance", clearance=clearance, validation="discrete",
            cost_threshold=1e9)
    assert r.solved and r.stats["threshold_met"] and len(r.best_costs) == 1


def test_same_seed_same_path():
    a = run(objective="clearance", clearance=clearance, validation="discrete", max_iterations=500)
    b = run(objective="clearance", clearance=clearance, validation="discrete", max_iterations=500)
    assert np.array_equal(a.path, b.path) and a.cost == b.cost


def test_scene_clearance_objective():
    scene = cfree.Scene.load(str(__import__("pathlib").Path(__file__).parents[2] / "scenes/maze.toml"))
    r = cfree.plan(scene, planner="rrtstar", objective="maxminclearance", cost_threshold=0.0,
                   max_iterations=200_000, time_limit=30)
    assert r.solved and r.stats["threshold_met"] and r.cost >= 0.0


def test_costs_equal_ompl_on_the_same_paths():
    ob = pytest.importorskip("ompl.base")
    og = pytest.importorskip("ompl.geometric")
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: free((s[0], s[1])))
    si.setup()
    length = ob.PathLengthOptimizationObjective(si)
    integral = ob.StateCostIntegralObjective(si, True)  # OMPL's state cost 1
    multi = ob.MultiOptimizationObjective(si)
    multi.addObjective(length, 2.0)
    multi.addObjective(integral, 0.5)
    for obj, ours in [(length, "length"), (integral, lambda q: 1.0),
                      (multi, [("length", 2.0), (lambda q: 1.0, 0.5)])]:
        r = run(objective=ours, max_iterations=400)
        p = og.PathGeometric(si)
        st = space.allocState()
        for q in r.path:
            st[0], st[1] = float(q[0]), float(q[1])
            p.append(st)
        assert r.cost == pytest.approx(p.cost(obj).value(), rel=1e-12)


def test_omplapp_cfg_objective_and_threshold(tmp_path):
    from test_omplapp import write_window_problem

    cfg = write_window_problem(tmp_path)
    text = cfg.read_text().replace(
        "[benchmark]\n", "objective = max_min_clearance\nobjective.threshold = 0.0\n[benchmark]\n")
    cfg.write_text(text)
    scene = cfree.Scene.load(cfg)
    assert scene.planner["objective"] == "maxminclearance" and scene.planner["cost_threshold"] == 0.0
    r = cfree.plan(scene, planner="rrtstar", seed=1, max_iterations=50_000)
    assert r.solved and r.stats["threshold_met"] and r.cost >= 0.0
    cfg.write_text(text.replace("max_min_clearance", "smoothness"))
    with pytest.raises(ValueError, match="problem.objective"):
        cfree.Scene.load(cfg)
