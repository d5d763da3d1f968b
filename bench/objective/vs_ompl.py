"""RRT* under optimisation objectives, cfree against OMPL 2.0.1, on OMPL's OptimalPlanning
demo problem: the unit square R^2, a disc obstacle of radius 0.25 at (0.5, 0.5), start
(0, 0), goal (1, 1). Both planners check validity with the same Python function (the
demo's ValidityChecker: clearance > 0), at OMPL's default resolution (0.01 of the extent)
and RRT*'s default range (0.2 of the extent), goal bias 0.05.

1. Time to reach the demo's ThresholdPathLength (1.51; the optimum is ≈ 1.4953): RRT* with
   a path-length cost threshold stops at its first path that short. Median wall time and
   iterations over the seeds (OMPL: `RRTstar` with `setCostThreshold(1.51)`; cfree:
   `cfree.plan(..., planner="rrtstar", cost_threshold=1.51)`).
2. Cost against time (no threshold): OMPL's RRT* solve() called in slices of 20 ms (each
   call continues the same tree; the cost after each slice), cfree's `best_costs` from one
   run of the same total time. Medians over the seeds at each time; a PNG plot when
   matplotlib is installed.
3. Costs on the same paths: cfree's path length and state-cost integral (c ≡ 1) of cfree's
   returned paths against OMPL's `PathGeometric.cost` under `PathLengthOptimizationObjective`,
   `StateCostIntegralObjective(si, True)` and a `MultiOptimizationObjective` of both.
   (OMPL's Python bindings cannot override `stateCost`, so the clearance objective is
   compared to closed forms in the Rust tests instead.)

    pip install ompl==2.0.1 matplotlib && python bench/objective/vs_ompl.py [--seeds N] [--total S]
"""
import argparse
import math
import statistics
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import cfree

ou.setLogLevel(ou.LOG_NONE)
THRESHOLD = 1.51
START, GOAL = [0.0, 0.0], [1.0, 1.0]


def clearance(q):
    return math.hypot(q[0] - 0.5, q[1] - 0.5) - 0.25


def ompl_problem():
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: clearance((s[0], s[1])) > 0.0)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    s[0], s[1] = START
    g[0], g[1] = GOAL
    pdef.setStartAndGoalStates(s, g)
    return space, si, pdef


def ompl_threshold(seed, cls=og.RRTstar):
    ou.RNG.setSeed(seed + 1)
    space, si, pdef = ompl_problem()
    obj = ob.PathLengthOptimizationObjective(si)
    obj.setCostThreshold(ob.Cost(THRESHOLD))
    pdef.setOptimizationObjective(obj)
    pl = cls(si)
    pl.setProblemDefinition(pdef)
    pl.setup()
    t = time.perf_counter()
    pl.solve(10.0)
    t = time.perf_counter() - t
    return t, pl.numIterations(), pdef.getSolutionPath().length()


def cfree_threshold(seed, planner="rrtstar"):
    sp = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    t = time.perf_counter()
    r = cfree.plan(space=sp, start=START, goal=GOAL, is_valid=lambda q: clearance(q) > 0.0,
                   planner=planner, seed=seed, time_limit=10.0, simplify=False,
                   cost_threshold=THRESHOLD)
    t = time.perf_counter() - t
    return t, r.stats["iterations"], r.cost


SCENE = """
name = "optimal_planning_demo"
[space]
type = "rn"
lower = [0.0, 0.0]
upper = [1.0, 1.0]
[[obstacles]]
shape = "circle"
position = [0.5, 0.5]
radius = 0.25
[query]
start = [0.0, 0.0]
goal = [1.0, 1.0]
"""


def cfree_scene():
    import pathlib
    import tempfile
    path = pathlib.Path(tempfile.mkdtemp()) / "demo.toml"
    path.write_text(SCENE)
    return cfree.Scene.load(str(path))


def cfree_scene_threshold(seed, scene=[]):
    if not scene:
        scene.append(cfree_scene())
    t = time.perf_counter()
    r = cfree.plan(scene[0], planner="rrtstar", seed=seed, time_limit=10.0, simplify=False,
                   validation="discrete", cost_threshold=THRESHOLD)
    t = time.perf_counter() - t
    return t, r.stats["iterations"], r.cost


def ompl_curve(seed, total, step):
    ou.RNG.setSeed(seed + 1)
    space, si, pdef = ompl_problem()
    obj = ob.PathLengthOptimizationObjective(si)
    pdef.setOptimizationObjective(obj)
    pl = og.RRTstar(si)
    pl.setProblemDefinition(pdef)
    pl.setup()
    out, spent = [], 0.0
    while spent < total - 1e-9:
        t = time.perf_counter()
        pl.solve(step)
        spent += time.perf_counter() - t
        c = pdef.getSolutionPath().length() if pdef.hasExactSolution() else math.inf
        out.append((spent, c))
    return out


def cfree_curve(seed, total):
    sp = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    r = cfree.plan(space=sp, start=START, goal=GOAL, is_valid=lambda q: clearance(q) > 0.0,
                   planner="rrtstar", seed=seed, time_limit=total, max_iterations=10**9,
                   simplify=False)
    return [(t, c) for t, _, c in r.best_costs], r.stats["iterations"]


def at(curve, t):
    best = math.inf
    for ti, c in curve:
        if ti <= t:
            best = min(best, c)
    return best


def same_paths(seeds):
    rows = []
    space, si, _ = ompl_problem()
    length = ob.PathLengthOptimizationObjective(si)
    integral = ob.StateCostIntegralObjective(si, True)
    multi = ob.MultiOptimizationObjective(si)
    multi.addObjective(length, 1.0)
    multi.addObjective(integral, 0.5)
    sp = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    for seed in range(seeds):
        for name, obj, cf in [
            ("length", length, "length"),
            ("statecost c=1", integral, lambda q: 1.0),
            ("1·length + 0.5·statecost", multi, [("length", 1.0), (lambda q: 1.0, 0.5)]),
        ]:
            r = cfree.plan(space=sp, start=START, goal=GOAL, is_valid=lambda q: clearance(q) > 0.0,
                           planner="rrtstar", seed=seed, max_iterations=500, objective=cf)
            p = og.PathGeometric(si)
            st = space.allocState()
            for q in r.path:
                st[0], st[1] = float(q[0]), float(q[1])
                p.append(st)
            rows.append((name, seed, r.cost, p.cost(obj).value()))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--total", type=float, default=1.0)
    ap.add_argument("--step", type=float, default=0.02)
    ap.add_argument("--png", default="bench/results/objective-2026-12-18.png")
    a = ap.parse_args()

    print(f"== 1. time to the demo's path-length threshold {THRESHOLD} (median over {a.seeds} seeds)")
    for name, f in [("OMPL RRTstar", ompl_threshold), ("cfree rrtstar", cfree_threshold),
                    ("cfree, Rust checker", cfree_scene_threshold),
                    ("OMPL InformedRRTstar", lambda s: ompl_threshold(s, og.InformedRRTstar)),
                    ("cfree informedrrtstar", lambda s: cfree_threshold(s, "informedrrtstar"))]:
        runs = [f(s) for s in range(a.seeds)]
        ts, its, cs = zip(*runs)
        print(f"{name:22s} time {1e3 * statistics.median(ts):8.1f} ms (IQR {1e3 * np.percentile(ts, 25):.1f}–"
              f"{1e3 * np.percentile(ts, 75):.1f})  iterations {statistics.median(its):8.0f}  "
              f"cost {statistics.median(cs):.4f}  all ≤ {THRESHOLD}: {all(c <= THRESHOLD for c in cs)}")

    print(f"\n== 2. RRT* best cost against time (median over {a.seeds} seeds, {a.total} s each)")
    grid = [g for g in (0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0) if g <= a.total + 1e-9]
    oc = [ompl_curve(s, a.total, a.step) for s in range(a.seeds)]
    cc = [cfree_curve(s, a.total) for s in range(a.seeds)]
    print("time s    OMPL cost   cfree cost")
    for g in grid:
        o = statistics.median(at(c, g) for c in oc)
        c = statistics.median(at(c, g) for c, _ in cc)
        print(f"{g:6.2f}   {o:9.4f}   {c:9.4f}")
    print(f"cfree iterations in {a.total} s: median {statistics.median(i for _, i in cc):.0f}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        ts = np.linspace(0.005, a.total, 200)
        fig, ax = plt.subplots(figsize=(6, 4))
        for label, curves, color in [("OMPL RRTstar", oc, "tab:blue"), ("cfree rrtstar", [c for c, _ in cc], "tab:red")]:
            med = [statistics.median(at(c, t) for c in curves) for t in ts]
            ax.plot(ts, med, label=label, color=color)
        ax.axhline(THRESHOLD, ls="--", color="grey", lw=0.8, label=f"threshold {THRESHOLD}")
        ax.set_xscale("log")
        ax.set_ylim(1.50, 1.53)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("best path length (median)")
        ax.set_title("RRT* on OMPL's OptimalPlanning problem")
        ax.legend()
        fig.tight_layout()
        fig.savefig(a.png, dpi=110)
        print(f"plot: {a.png}")
    except ImportError:
        print("matplotlib not installed: no plot")

    print("\n== 3. costs of the same paths, cfree vs OMPL PathGeometric.cost")
    worst = 0.0
    for name, seed, c, o in same_paths(min(a.seeds, 5)):
        worst = max(worst, abs(c - o) / max(1.0, abs(o)))
        print(f"{name:26s} seed {seed}  cfree {c:.12f}  OMPL {o:.12f}")
    print(f"largest relative difference: {worst:.2e}")


if __name__ == "__main__":
    main()
