"""cfree's RRT* and Informed RRT* against OMPL 2.0.1's (Python bindings), side by side in one
run, seed by seed interleaved (OMPL, then cfree on the same seed).

1. OMPL's OptimalPlanning demo problem: the unit square, a disc of radius 0.25 at (0.5, 0.5),
   start (0, 0), goal (1, 1), path length, OMPL's default resolution and range. Both sides
   call the *same* Python validity function (counted). (a) Time, iterations and validity
   checks until the demo's cost threshold 1.51 (the optimum ≈ 1.5045). (b) The cost after a
   fixed time without a threshold.
2. The shipped SE(2) narrow passage (scenes/narrow_passage.toml) in OMPL's SE(2) (cfree:
   `Compound([(RealVector, 1), (SO2, 0.5)], p=1)`, the same metric), path length, the cost
   after a fixed time: OMPL and cfree with the scene's checker called from Python, and cfree
   on the Scene itself (its Rust checker; OMPL's side has no Rust-speed checker here, so that
   column is what a cfree user gets, not a like-for-like ratio).

Medians over the seeds; unsolved runs count as cost ∞ (shown as the number solved).

    pip install ompl==2.0.1 && python bench/planners/optimal_vs_ompl.py [--seeds N]
        [--demo-time S] [--scene-time S] [--planners rrtstar,informedrrtstar] [--no-scene]
"""
import argparse
import math
import pathlib
import statistics
import time
import tomllib

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import cfree
import ompl_se2

ou.setLogLevel(ou.LOG_NONE)
ROOT = pathlib.Path(__file__).resolve().parents[2]
OMPL = {"rrtstar": og.RRTstar, "informedrrtstar": og.InformedRRTstar}
THRESHOLD = 1.51


class Counted:
    def __init__(self, f):
        self.f, self.n = f, 0

    def __call__(self, q):
        self.n += 1
        return self.f(q)


def disc_free(q):
    return math.hypot(q[0] - 0.5, q[1] - 0.5) > 0.25


def ompl_demo(planner, seed, limit, threshold):
    ou.RNG.setSeed(seed + 1)
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    check = Counted(disc_free)
    si.setStateValidityChecker(lambda s: check((s[0], s[1])))
    si.setup()
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    s[0], s[1] = 0.0, 0.0
    g[0], g[1] = 1.0, 1.0
    pdef.setStartAndGoalStates(s, g)
    obj = ob.PathLengthOptimizationObjective(si)
    obj.setCostThreshold(ob.Cost(threshold if threshold else 0.0))
    pdef.setOptimizationObjective(obj)
    pl = OMPL[planner](si)
    pl.setProblemDefinition(pdef)
    pl.setup()
    t = time.perf_counter()
    pl.solve(limit)
    t = time.perf_counter() - t
    ok = pdef.hasExactSolution()
    cost = pdef.getSolutionPath().length() if ok else math.inf
    return t, pl.numIterations(), check.n, cost


def cfree_demo(planner, seed, limit, threshold):
    check = Counted(disc_free)
    sp = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    t = time.perf_counter()
    r = cfree.plan(space=sp, start=[0.0, 0.0], goal=[1.0, 1.0], is_valid=check, planner=planner,
                   seed=seed, time_limit=limit, simplify=False, cost_threshold=threshold)
    t = time.perf_counter() - t
    return t, r.stats["iterations"], check.n, (r.cost if r.solved else math.inf)


def ompl_scene(scene, toml, planner, seed, limit):
    ss = ompl_se2.setup(scene, toml, OMPL[planner], seed, 0.0)
    ss.solve(limit)
    ok = bool(ss.haveExactSolutionPath())
    return ss.getSolutionPath().length() if ok else math.inf


def cfree_scene(scene, toml, planner, seed, limit, native):
    if native:
        r = cfree.plan(scene, planner=planner, seed=seed, time_limit=limit, simplify=False,
                       validation="discrete")
    else:
        lo, hi = toml["space"]["lower"], toml["space"]["upper"]
        space = cfree.Compound([(cfree.RealVector(lo, hi), 1.0), (cfree.SO2(), 0.5)], p=1.0)
        is_valid = scene.is_valid
        r = cfree.plan(space=space, start=scene.start, goal=scene.goal,
                       is_valid=lambda q: bool(is_valid(q)), planner=planner, seed=seed,
                       time_limit=limit, simplify=False, resolution=float(scene.planner["resolution"]))
    return r.cost if r.solved else math.inf


def med(v):
    return statistics.median(v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--demo-time", type=float, default=0.1)
    ap.add_argument("--scene-time", type=float, default=2.0)
    ap.add_argument("--planners", default="rrtstar,informedrrtstar")
    ap.add_argument("--no-scene", action="store_true")
    a = ap.parse_args()
    planners = a.planners.split(",")
    print(f"## Demo problem, threshold {THRESHOLD} ({a.seeds} seeds)\n")
    print("| planner | OMPL ms | cfree ms | OMPL / cfree time | OMPL iterations | cfree iterations | "
          "OMPL checks | cfree checks | OMPL cost | cfree cost |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for planner in planners:
        o, c = [], []
        for seed in range(a.seeds):
            o.append(ompl_demo(planner, seed, 10.0, THRESHOLD))
            c.append(cfree_demo(planner, seed, 10.0, THRESHOLD))
        m = [[med(r[i] for r in runs) for i in range(4)] for runs in (o, c)]
        print(f"| {planner} | {m[0][0] * 1e3:.1f} | {m[1][0] * 1e3:.1f} | {m[0][0] / m[1][0]:.2f}× | "
              f"{m[0][1]:.0f} | {m[1][1]:.0f} | {m[0][2]:.0f} | {m[1][2]:.0f} | {m[0][3]:.4f} | "
              f"{m[1][3]:.4f} |", flush=True)
    print(f"\n## Demo problem, cost after {a.demo_time} s, no threshold ({a.seeds} seeds)\n")
    print("| planner | OMPL cost | cfree cost | OMPL iterations | cfree iterations |")
    print("|---|---|---|---|---|")
    for planner in planners:
        o, c = [], []
        for seed in range(a.seeds):
            o.append(ompl_demo(planner, seed, a.demo_time, None))
            c.append(cfree_demo(planner, seed, a.demo_time, None))
        print(f"| {planner} | {med(r[3] for r in o):.4f} | {med(r[3] for r in c):.4f} | "
              f"{med(r[1] for r in o):.0f} | {med(r[1] for r in c):.0f} |", flush=True)
    if a.no_scene:
        return
    file = ROOT / "scenes" / "narrow_passage.toml"
    scene = cfree.Scene.load(str(file))
    toml = tomllib.loads(file.read_text())
    print(f"\n## narrow_passage (SE(2)), cost after {a.scene_time} s ({a.seeds} seeds; solved in brackets)\n")
    print("| planner | OMPL, Python checker | cfree, same Python checker | cfree on the Scene (Rust checker) |")
    print("|---|---|---|---|")
    for planner in planners:
        runs = {"ompl": [], "py": [], "native": []}
        for seed in range(a.seeds):
            runs["ompl"].append(ompl_scene(scene, toml, planner, seed, a.scene_time))
            runs["py"].append(cfree_scene(scene, toml, planner, seed, a.scene_time, False))
            runs["native"].append(cfree_scene(scene, toml, planner, seed, a.scene_time, True))
        cell = lambda k: f"{med(runs[k]):.3f} ({sum(math.isfinite(x) for x in runs[k])}/{a.seeds})"  # noqa: E731
        print(f"| {planner} | {cell('ompl')} | {cell('py')} | {cell('native')} |", flush=True)


if __name__ == "__main__":
    main()
