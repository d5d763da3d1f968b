"""PRM with OMPL's valid-state samplers on the narrow passage: cfree's `valid_sampler=` against
OMPL 2.0.1's own samplers (its Python bindings expose the uniform and obstacle-based ones;
cfree's Gaussian and bridge-test samplers are run alone). Both check validity with the
scene's own checker (cfree.Scene.is_valid, called from Python by OMPL), OMPL validating
motions discretely at the scene's resolution and cfree discretely too (`validation=
"discrete"`, the same checks). Success rate and median time to the first solution over the
seeds, with a time limit per run.

    pip install ompl==2.0.1 && python bench/samplers/vs_ompl.py [--seeds N] [--time-limit S]
"""
import argparse
import pathlib
import statistics
import time

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import cfree

ou.setLogLevel(ou.LOG_NONE)
ROOT = pathlib.Path(__file__).resolve().parents[2]


def ompl_run(scene, sampler, seed, limit):
    ou.RNG.setSeed(seed + 1)
    space = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    b.setLow(0.0)
    b.setHigh(1.0)
    space.setBounds(b)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: bool(scene.is_valid([s.getX(), s.getY(), s.getYaw()])))
    si.setStateValidityCheckingResolution(scene.planner["resolution"])
    if sampler == "obstacle":
        si.setValidStateSamplerAllocator(lambda si_: ob.ObstacleBasedValidStateSampler(si_))
    else:
        si.setValidStateSamplerAllocator(lambda si_: ob.UniformValidStateSampler(si_))
    si.setup()
    pdef = ob.ProblemDefinition(si)
    start, goal = space.allocState(), space.allocState()
    for st, q in ((start, scene.start), (goal, scene.goal)):
        st.setX(q[0])
        st.setY(q[1])
        st.setYaw(q[2])
    pdef.setStartAndGoalStates(start, goal)
    planner = og.PRM(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    t = time.perf_counter()
    status = planner.solve(limit)
    dt = time.perf_counter() - t
    solved = bool(status) and pdef.hasExactSolution()
    return solved, dt


def cfree_run(scene, sampler, seed, limit):
    t = time.perf_counter()
    r = cfree.plan(
        scene, planner="prm", valid_sampler=sampler, seed=seed, time_limit=limit, validation="discrete",
        simplify=False, max_iterations=10**7,
    )
    return r.solved, time.perf_counter() - t


def summary(runs):
    ok = [t for s, t in runs if s]
    med = statistics.median(ok) * 1e3 if ok else float("nan")
    return f"{len(ok)}/{len(runs)} solved, median {med:.1f} ms"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=10.0)
    a = ap.parse_args()
    scene = cfree.Scene.load(ROOT / "scenes" / "narrow_passage.toml")
    print(f"narrow passage, PRM, {a.seeds} seeds, time limit {a.time_limit} s")
    for sampler in ["uniform", "obstacle"]:
        o = [ompl_run(scene, sampler, s, a.time_limit) for s in range(a.seeds)]
        print(f"OMPL  {sampler:9s}: {summary(o)}")
    for sampler in ["uniform", "obstacle", "gaussian", "bridge"]:
        c = [cfree_run(scene, sampler, s, a.time_limit) for s in range(a.seeds)]
        print(f"cfree {sampler:9s}: {summary(c)}")


if __name__ == "__main__":
    main()
