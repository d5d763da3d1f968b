"""cfree's KPIECE1, BiTRRT, LBKPIECE1, FMT*, BIT* and AORRTC against OMPL 2.0.1's (Python
bindings) on the shipped SE(2) scenes (the maze, the narrow passage), N seeds each, first
solutions, no simplification. The anytime planners (BIT*, AORRTC) stop at their first
solution on both sides: a cost threshold no path misses (OMPL: `setCostThreshold(1e300)`
and an `exactSolnPlannerTerminationCondition`, which OMPL's AORRTC needs; cfree:
`cost_threshold=1e300`); FMT* runs its first batch of 1000 samples and adds batches
until it has a path on both sides (OMPL's extended FMT*, on by default).

Both sides plan in OMPL's SE(2) (cfree: `Compound([(RealVector(lo, hi), 1), (SO2(), 0.5)],
p=1)`, the same weighted-sum metric and extent, so the default ranges agree) with the *same*
Python validity callable (the scene's checker, `Scene.is_valid`, called from Python on each
side), discrete validation at the scene's resolution, default planner settings (OMPL's
BiTRRT with a path-length objective, which cfree's BiTRRT implements). A second cfree column
plans on the Scene itself (its Rust checker, no Python per check, still discrete
validation): what `cfree.plan(scene, planner=...)` costs a user. Times are wall-clock
seconds around one solve (OMPL: `getLastPlanComputationTime`), medians over the seeds
(unsolved runs count at the time limit); success = exact solutions within the limit.

    pip install ompl==2.0.1 && python bench/planners/vs_ompl.py [--seeds N] [--time-limit S]
        [--scenes maze,narrow_passage] [--planners kpiece,bitrrt,lbkpiece,rrtconnect,fmt,bitstar,aorrtc]
"""
import argparse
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
# OMPL 2.0.1's Python bindings have no BiTRRT (og.BiTRRT is missing): its OMPL column is
# empty here; bench/plan/run.sh kpiece bitrrt compares both with OMPL 1.5.2's C++ instead.
OMPL = {"kpiece": og.KPIECE1, "bitrrt": getattr(og, "BiTRRT", None), "lbkpiece": og.LBKPIECE1,
        "rrtconnect": og.RRTConnect, "fmt": og.FMT, "bitstar": og.BITstar,
        "aorrtc": getattr(og, "AORRTC", None)}
# Planners that optimise until a limit: stopped at their first solution on both sides.
ANYTIME = {"bitstar", "aorrtc"}
FIRST = 1e300


def ompl_run(scene, toml, planner, seed, limit):
    if OMPL[planner] is None:
        return None
    ss = ompl_se2.setup(scene, toml, OMPL[planner], seed, FIRST if planner in ANYTIME else None)
    stop = limit
    if planner in ANYTIME:
        # OMPL 2.0.1's AORRTC runs to the time limit whatever the cost threshold: stop both
        # anytime planners at their first exact solution by the termination condition.
        stop = ob.plannerOrTerminationCondition(ob.timedPlannerTerminationCondition(limit),
                                                ob.exactSolnPlannerTerminationCondition(ss.getProblemDefinition()))
    t0 = time.perf_counter()
    ss.solve(stop)
    wall = time.perf_counter() - t0
    ok = bool(ss.haveExactSolutionPath())
    return ok, (wall if ok else limit)


def cfree_run(scene, toml, planner, seed, limit, native):
    extra = {"cost_threshold": FIRST} if planner in ANYTIME else {}
    if native:
        t0 = time.perf_counter()
        r = cfree.plan(scene, planner=planner, seed=seed, time_limit=limit, simplify=False,
                       validation="discrete", **extra)
    else:
        lo, hi = toml["space"]["lower"], toml["space"]["upper"]
        space = cfree.Compound([(cfree.RealVector(lo, hi), 1.0), (cfree.SO2(), 0.5)], p=1.0)
        is_valid = scene.is_valid
        t0 = time.perf_counter()
        r = cfree.plan(space=space, start=scene.start, goal=scene.goal,
                       is_valid=lambda q: bool(is_valid(q)), planner=planner, seed=seed,
                       time_limit=limit, simplify=False, resolution=float(scene.planner["resolution"]),
                       **extra)
    wall = time.perf_counter() - t0
    return r.solved, (wall if r.solved else limit)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--scenes", default="maze,narrow_passage")
    ap.add_argument("--planners", default="kpiece,bitrrt")
    a = ap.parse_args()
    print("| scene | planner | OMPL median s (solved) | cfree, same Python checker | OMPL / cfree | "
          "cfree on the Scene (Rust checker) | OMPL / cfree Scene |")
    print("|---|---|---|---|---|---|---|")
    for name in a.scenes.split(","):
        file = ROOT / "scenes" / f"{name}.toml"
        scene = cfree.Scene.load(str(file))
        toml = tomllib.loads(file.read_text())
        for planner in a.planners.split(","):
            runs = {"ompl": [], "py": [], "native": []}
            for seed in range(a.seeds):
                runs["ompl"].append(ompl_run(scene, toml, planner, seed, a.time_limit))
                runs["py"].append(cfree_run(scene, toml, planner, seed, a.time_limit, False))
                runs["native"].append(cfree_run(scene, toml, planner, seed, a.time_limit, True))
            runs = {k: v for k, v in runs.items() if None not in v}
            med = {k: statistics.median(t for _, t in v) for k, v in runs.items()}
            ok = {k: sum(s for s, _ in v) for k, v in runs.items()}
            cell = lambda k: f"{med[k]:.4f} ({ok[k]}/{a.seeds})" if k in med else "-"  # noqa: E731
            ratio = lambda k: f"{med['ompl'] / med[k]:.1f}×" if "ompl" in med and med[k] > 0 else "-"  # noqa: E731
            print(f"| {name} | {planner} | {cell('ompl')} | {cell('py')} | {ratio('py')} | "
                  f"{cell('native')} | {ratio('native')} |", flush=True)


if __name__ == "__main__":
    main()
