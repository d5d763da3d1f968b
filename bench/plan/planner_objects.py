"""Multi-query PRM from Python: Q queries on one roadmap (cfree.Planner + clear_query) against
Q fresh cfree.plan calls, and against OMPL's PRM with clearQuery() (and OMPL's PRM cleared
each query), the same Python validity function for all.

    pip install ompl==2.0.1 && python bench/plan/planner_objects.py [--queries 20] [--reps 3]

World: the unit square with 12 fixed discs (radius 0.08) and a wall at x = 0.5 with a gap at
y in [0.78, 0.82]; queries are seeded random valid start/goal pairs on either side of the
wall. No simplification (OMPL's solve does none). Times are wall clock of the whole loop.
"""

import argparse
import statistics
import time

import numpy as np

import cfree

RNG = np.random.default_rng(0)
DISCS = RNG.uniform(0.1, 0.9, size=(12, 2))
DISCS = DISCS[np.abs(DISCS[:, 0] - 0.5) > 0.12]


def valid(q):
    x, y = q[0], q[1]
    if abs(x - 0.5) <= 0.03 and abs(y - 0.8) >= 0.02:
        return False
    for cx, cy in DISCS:
        if (x - cx) ** 2 + (y - cy) ** 2 < 0.08**2:
            return False
    return True


def queries(n, seed=1):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        s = [float(rng.uniform(0.02, 0.45)), float(rng.uniform(0.02, 0.98))]
        g = [float(rng.uniform(0.55, 0.98)), float(rng.uniform(0.02, 0.98))]
        if valid(s) and valid(g):
            out.append((s, g))
    return out


SPACE = cfree.RealVector([0.0, 0.0], [1.0, 1.0])


def cfree_planner(qs, seed):
    p = cfree.Planner(SPACE, valid, "prm", seed=seed, simplify=False, time_limit=30.0)
    solved = 0
    for s, g in qs:
        p.clear_query()
        p.set_start_goal(s, g)
        solved += p.solve().solved
    return solved, p.progress["vertices"]


def cfree_fresh(qs, seed):
    solved, verts = 0, []
    for s, g in qs:
        r = cfree.plan(space=SPACE, start=s, goal=g, is_valid=valid, planner="prm", seed=seed,
                       simplify=False, time_limit=30.0)
        solved += r.solved
        verts.append(r.stats["vertices"])
    return solved, int(statistics.mean(verts))


def ompl_run(qs, seed, keep):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed + 1)
    space = ob.RealVectorStateSpace(2)
    b = ob.RealVectorBounds(2)
    b.setLow(0.0)
    b.setHigh(1.0)
    space.setBounds(b)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda st: valid((st[0], st[1])))
    si.setStateValidityCheckingResolution(0.01)
    si.setup()
    planner = og.PRM(si)
    solved, verts = 0, []
    for i, (s, g) in enumerate(qs):
        st, gt = space.allocState(), space.allocState()
        st[0], st[1], gt[0], gt[1] = s[0], s[1], g[0], g[1]
        pdef = ob.ProblemDefinition(si)
        pdef.setStartAndGoalStates(st, gt)
        if keep:
            planner.clearQuery()
        else:
            planner.clear()
        planner.setProblemDefinition(pdef)
        if i == 0:
            planner.setup()
        planner.solve(30.0)
        solved += pdef.hasExactSolution()
        verts.append(planner.milestoneCount())
    return solved, verts[-1] if keep else int(statistics.mean(verts))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--queries", type=int, default=20)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--no-ompl", action="store_true")
    a = ap.parse_args()
    qs = queries(a.queries)
    runs = [("cfree.Planner prm, clear_query", cfree_planner), ("cfree.plan prm, fresh each", cfree_fresh)]
    if not a.no_ompl:
        runs += [("OMPL PRM, clearQuery", lambda q, s: ompl_run(q, s, True)),
                 ("OMPL PRM, clear each", lambda q, s: ompl_run(q, s, False))]
    print(f"| run | {a.queries} queries: median total ms over {a.reps} seeds | per query ms | solved | vertices (kept roadmap: at the end; fresh: mean) |")
    print("|---|---|---|---|---|")
    for name, f in runs:
        times, solved, verts = [], [], []
        for seed in range(a.reps):
            t = time.perf_counter()
            sv, v = f(qs, seed)
            times.append(time.perf_counter() - t)
            solved.append(sv)
            verts.append(v)
        med = statistics.median(times) * 1e3
        print(f"| {name} | {med:.1f} | {med / a.queries:.2f} | {min(solved)}/{a.queries} | {int(statistics.median(verts))} |")


if __name__ == "__main__":
    main()
