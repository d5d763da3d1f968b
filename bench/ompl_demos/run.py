"""OMPL's three Python demos side by side: the cfree ports in python/examples/ against OMPL
2.0.1's Python bindings running the same demo, on the *same* Python validity function, the
same time limits and several seeds; medians and OMPL / cfree ratios.

- point2d (demos/Point2DPlanning.py): the port's generated maze, RRT-Connect (and
  LBKPIECE1, what OMPL's SimpleSetup picks for this demo), ten solves
  per run (OMPL: planner.clear() + solve() ten times; cfree: ten cfree.plan with seeds
  seed·10 + i), then the best path simplified (simplifySolution, simplifyMax,
  smoothBSpline on both sides). Reported: time per solve, time of the ten solves, length
  of the best raw path and after simplification.
- rigid (demos/RigidBodyPlanning.py): SE(2) in OMPL's metric, valid where x < 0.6,
  RRT-Connect, simplifySolution. Time of one solve, length after simplification.
- optimal (demos/OptimalPlanning.py): each objective × planner for the run time; the cost
  cfree reports, and the cost OMPL's own objective gives cfree's path (the same path
  measured by OMPL: the two must agree), OMPL's cost of its own path; for
  ThresholdPathLength the time to stop.

Times are wall-clock seconds around each solve. The machine is shared (two cores, other
work running): read the ratios, not the absolute times.

    python bench/ompl_demos/run.py [--seeds 5] [--demos point2d,rigid,optimal] [--time 1.0]
        [--planners RRTstar,InformedRRTstar,BITstar,FMTstar,AORRTC] [--objectives ...]
"""

import argparse
import contextlib
import io
import pathlib
import statistics
import sys
import time

import numpy as np

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import cfree

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python" / "examples"))
import ompl_optimal  # noqa: E402
import ompl_point2d  # noqa: E402
import ompl_rigid_body  # noqa: E402

ou.setLogLevel(ou.LOG_NONE)


class Counter:
    """A validity function that counts its calls (the same wrapper on both sides)."""

    def __init__(self, f):
        self.f, self.n = f, 0

    def __call__(self, q):
        self.n += 1
        return self.f(q)


def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else float("nan")


def num(v):
    return f"{v:,.0f}" if v >= 1000 else f"{v:.4g}"


def ratio(a, b):
    return f"{a / b:.2f}×" if b and b == b and a == a else "-"


# ---------------------------------------------------------------- point2d

def ompl_side_point2d(image, start, goal, seed, solves, limit, planner):
    env = ompl_point2d.Plane2DEnvironment(image)  # the port's validity function, reused
    h, w = image.shape[:2]
    space = ob.RealVectorStateSpace()
    space.addDimension(0.0, float(w))
    space.addDimension(0.0, float(h))
    ss = og.SimpleSetup(space)
    count = Counter(env.is_valid)
    ss.setStateValidityChecker(count)
    space.setup()
    ss.getSpaceInformation().setStateValidityCheckingResolution(1.0 / space.getMaximumExtent())
    ss.setPlanner({"rrtconnect": og.RRTConnect, "lbkpiece": og.LBKPIECE1}[planner](ss.getSpaceInformation()))
    s, g = space.allocState(), space.allocState()
    s[0], s[1], g[0], g[1] = start[0], start[1], goal[0], goal[1]
    ss.setStartAndGoalStates(s, g)
    ou.RNG.setSeed(seed + 1)
    times = []
    t_all = time.perf_counter()
    for _ in range(solves):
        ss.getPlanner().clear()
        t0 = time.perf_counter()
        ss.solve(limit)
        times.append(time.perf_counter() - t0)
    total = time.perf_counter() - t_all
    checks = count.n / solves
    if not ss.haveSolutionPath():
        return None
    raw = ss.getSolutionPath().length()
    ss.simplifySolution()
    p = ss.getSolutionPath()
    ps = og.PathSimplifier(ss.getSpaceInformation())
    ps.simplifyMax(p)
    ps.smoothBSpline(p)
    return {"solve": statistics.median(times), "ten": total, "raw": raw, "simplified": p.length(),
            "checks": checks,
            "solutions": ss.getProblemDefinition().getSolutionCount()}


def cfree_side_point2d(image, start, goal, seed, solves, limit, planner):
    env = ompl_point2d.Plane2DEnvironment(image)
    times, best = [], None
    count = Counter(env.is_valid)
    t_all = time.perf_counter()
    for i in range(solves):
        t0 = time.perf_counter()
        r = cfree.plan(space=env.space, start=start, goal=goal, is_valid=count,
                       planner=planner, seed=seed * solves + i, time_limit=limit,
                       resolution=env.resolution, simplify=False)
        times.append(time.perf_counter() - t0)
        if r.solved and (best is None or r.length < best.length):
            best = r
    total = time.perf_counter() - t_all
    checks = count.n / solves
    if best is None:
        return None
    p = cfree.Path(best.path, space=env.space, is_valid=env.is_valid, resolution=env.resolution,
                   seed=seed)
    p.simplify_max()  # simplifySolution()
    p.simplify_max()
    p.smooth_bspline()
    return {"solve": statistics.median(times), "ten": total, "raw": best.length, "checks": checks,
            "simplified": p.length(), "solutions": solves}


def bench_point2d(a):
    image, start, goal = ompl_point2d.make_maze()
    for planner in a.point2d_planners.split(","):
        rows = {"ompl": [], "cfree": []}
        for seed in range(a.seeds):
            rows["ompl"].append(ompl_side_point2d(image, start, goal, seed, 10, a.time, planner))
            rows["cfree"].append(cfree_side_point2d(image, start, goal, seed, 10, a.time, planner))
        print(f"\n### Point2DPlanning (maze {image.shape[1]}×{image.shape[0]} px, {planner}, ten solves, "
              f"{a.seeds} seeds)\n")
        print("| measure | OMPL | cfree | OMPL / cfree |")
        print("|---|---|---|---|")
        for key, label in [("solve", "time per solve, s"), ("ten", "time of the ten solves, s"),
                           ("checks", "validity checks per solve (mean of the ten)"),
                           ("raw", "best raw path length, px"),
                           ("simplified", "length after simplification, px")]:
            o = med(r[key] if r else None for r in rows["ompl"])
            c = med(r[key] if r else None for r in rows["cfree"])
            print(f"| {label} | {num(o)} | {num(c)} | {ratio(o, c)} |")
        solved = {k: sum(r is not None for r in v) for k, v in rows.items()}
        print(f"| runs with a solution | {solved['ompl']}/{a.seeds} | {solved['cfree']}/{a.seeds} | |", flush=True)


# ---------------------------------------------------------------- rigid

def ompl_rigid(start, goal, seed, limit):
    space = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    b.setLow(-1)
    b.setHigh(1)
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: ompl_rigid_body.is_state_valid([s.getX(), s.getY(), s.getYaw()]))
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    st, gl = space.allocState(), space.allocState()
    for s, q in ((st, start), (gl, goal)):
        s.setX(q[0])
        s.setY(q[1])
        s.setYaw(q[2])
    ss.setStartAndGoalStates(st, gl)
    ou.RNG.setSeed(seed + 1)
    t0 = time.perf_counter()
    ok = ss.solve(limit)
    t = time.perf_counter() - t0
    if not ok:
        return None
    ss.simplifySolution()
    return {"time": t, "length": ss.getSolutionPath().length()}


def cfree_rigid(space, start, goal, seed, limit):
    # The same checker as OMPL's side: a Python call on a 3-list per state.
    check = lambda q: ompl_rigid_body.is_state_valid([q[0], q[1], q[2]])  # noqa: E731
    t0 = time.perf_counter()
    r = cfree.plan(space=space, start=start, goal=goal, is_valid=check, planner="rrtconnect",
                   seed=seed, time_limit=limit, simplify=False)
    t = time.perf_counter() - t0
    if not r.solved:
        return None
    p = cfree.Path(r.path, space=space, is_valid=check, seed=seed)
    p.simplify_max()  # simplifySolution()
    return {"time": t, "length": p.length()}


def bench_rigid(a):
    space = ompl_rigid_body.make_space("se2")
    rows = {"ompl": [], "cfree": []}
    for seed in range(a.seeds):
        start, goal = ompl_rigid_body.start_and_goal(space, seed)
        rows["ompl"].append(ompl_rigid(start, goal, seed, a.time))
        rows["cfree"].append(cfree_rigid(space, start, goal, seed, a.time))
    print(f"\n### RigidBodyPlanning (SE(2), OMPL's metric, RRT-Connect, {a.seeds} seeds)\n")
    print("| measure | OMPL | cfree | OMPL / cfree |")
    print("|---|---|---|---|")
    for key, label in [("time", "time of one solve, s"), ("length", "length after simplifySolution")]:
        o = med(r[key] if r else None for r in rows["ompl"])
        c = med(r[key] if r else None for r in rows["cfree"])
        print(f"| {label} | {num(o)} | {num(c)} | {ratio(o, c)} |")


# ---------------------------------------------------------------- optimal

OMPL_PLANNERS = {"RRTstar": og.RRTstar, "InformedRRTstar": og.InformedRRTstar, "BITstar": og.BITstar,
                 "FMTstar": og.FMT, "AORRTC": getattr(og, "AORRTC", None), "PRMstar": og.PRMstar}


class OmplChecker(ob.StateValidityChecker):
    def __init__(self, si, checker):
        super().__init__(si)
        self.checker = checker

    def isValid(self, state):
        return self.checker.is_valid(state)

    def clearance(self, state):
        return self.checker.clearance(state)


class ClearanceObjective(ob.StateCostIntegralObjective):
    """The demo's ClearanceObjective: the integral of 1 / (clearance + min float)."""

    def __init__(self, si, checker):
        super().__init__(si, True)
        self.checker = checker

    def stateCost(self, s):
        return ob.Cost(1 / (self.checker.clearance(s) + sys.float_info.min))


def ompl_objective(si, name, checker):
    if name == "PathLength":
        return ob.PathLengthOptimizationObjective(si)
    if name == "ThresholdPathLength":
        obj = ob.PathLengthOptimizationObjective(si)
        obj.setCostThreshold(ob.Cost(1.51))
        return obj
    if name == "PathClearance":
        return ClearanceObjective(si, checker)
    opt = ob.MultiOptimizationObjective(si)
    opt.addObjective(ob.PathLengthOptimizationObjective(si), 5.0)
    opt.addObjective(ClearanceObjective(si, checker), 1.0)
    return opt


def ompl_setup(objective):
    checker = ompl_optimal.ValidityChecker()  # the port's checker, reused
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    vc = OmplChecker(si, checker)
    si.setStateValidityChecker(vc)
    si.setup()
    obj = ompl_objective(si, objective, checker)
    return space, si, vc, obj


def ompl_optimal_run(planner, objective, seed, limit):
    space, si, vc, obj = ompl_setup(objective)
    start, goal = space.allocState(), space.allocState()
    start[0], start[1], goal[0], goal[1] = 0.0, 0.0, 1.0, 1.0
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    pdef.setOptimizationObjective(obj)
    ou.RNG.setSeed(seed + 1)
    p = OMPL_PLANNERS[planner](si)
    p.setProblemDefinition(pdef)
    p.setup()
    t0 = time.perf_counter()
    solved = p.solve(limit)
    t = time.perf_counter() - t0
    if not solved or not pdef.hasExactSolution():
        return None
    path = pdef.getSolutionPath()
    states = [(path.getState(i)[0], path.getState(i)[1]) for i in range(path.getStateCount())]
    return {"time": t, "length": path.length(), "cost": path.cost(obj).value(),
            "demo_cost": demo_cost(states, objective)}


def demo_cost(states, objective):
    """The demo's objective on a path, as OMPL's C++ evaluates it: length, or the
    StateCostIntegralObjective(si, True) of 1 / (clearance + min float) (each motion cut
    into ceil(d / (0.01 · max extent)) pieces, trapezoids), or 5 · length + that. OMPL
    2.0.1's Python bindings never call a Python `stateCost` override (a StateCostIntegral
    objective made in Python costs 1 per unit length: OMPL's planner optimises length under
    PathClearance), so both sides' paths are measured here, the same way."""
    checker = ompl_optimal.ValidityChecker()
    pts = [np.asarray([float(q[0]), float(q[1])]) for q in states]
    length = sum(float(np.linalg.norm(b - a)) for a, b in zip(pts[:-1], pts[1:]))
    if objective in ("PathLength", "ThresholdPathLength"):
        return length
    cost = lambda q: 1.0 / (checker.clearance(q) + sys.float_info.min)  # noqa: E731
    step = 0.01 * np.sqrt(2.0)
    integral = 0.0
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        sub = [a + (j / n) * (b - a) for j in range(n)] + [b]
        integral += sum(0.5 * (cost(p) + cost(q)) * float(np.linalg.norm(q - p)) for p, q in zip(sub[:-1], sub[1:]))
    return integral if objective == "PathClearance" else 5.0 * length + integral


def cfree_optimal_run(planner, objective, seed, limit):
    with contextlib.redirect_stdout(io.StringIO()):  # the demo's own line
        t0 = time.perf_counter()
        r = ompl_optimal.plan(limit, planner, objective, seed=seed)
        t = time.perf_counter() - t0
    if r is None or not r.solved:
        return None
    return {"time": t, "length": r.length, "cost": r.cost, "demo_cost": demo_cost(r.path, objective)}


def bench_optimal(a):
    print(f"\n### OptimalPlanning (run time {a.time} s, {a.seeds} seeds; 'demo cost' = the demo's "
          "objective on each side's path, measured the same way; 'OMPL says' = OMPL's own "
          "path.cost(obj), 'cfree says' = result.cost)\n")
    print("| objective | planner | OMPL time s | cfree time s | OMPL demo cost | cfree demo cost | "
          "OMPL / cfree demo cost | OMPL says | cfree says | solved OMPL / cfree |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for objective in a.objectives.split(","):
        for planner in a.planners.split(","):
            if OMPL_PLANNERS.get(planner) is None:
                print(f"| {objective} | {planner} | (not in OMPL's bindings) | | | | | | |")
                continue
            o, c = [], []
            for seed in range(a.seeds):
                o.append(ompl_optimal_run(planner, objective, seed, a.time))
                c.append(cfree_optimal_run(planner, objective, seed, a.time))
            m = {k: med(r[k] if r else None for r in o) for k in ("time", "cost", "demo_cost")}
            n = {k: med(r[k] if r else None for r in c) for k in ("time", "cost", "demo_cost")}
            so, sc = sum(r is not None for r in o), sum(r is not None for r in c)
            print(f"| {objective} | {planner} | {m['time']:.4f} | {n['time']:.4f} | {m['demo_cost']:.4f} | "
                  f"{n['demo_cost']:.4f} | {ratio(m['demo_cost'], n['demo_cost'])} | {m['cost']:.4f} | "
                  f"{n['cost']:.4f} | {so}/{a.seeds} / {sc}/{a.seeds} |", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--time", type=float, default=1.0)
    ap.add_argument("--demos", default="point2d,rigid,optimal")
    ap.add_argument("--point2d-planners", default="rrtconnect,lbkpiece",
                    help="RRT-Connect (the issue's figures) and LBKPIECE1 (OMPL's default here)")
    ap.add_argument("--planners", default="RRTstar,InformedRRTstar,BITstar,FMTstar,AORRTC")
    ap.add_argument("--objectives", default="PathLength,ThresholdPathLength,PathClearance,"
                    "WeightedLengthAndClearanceCombo")
    a = ap.parse_args()
    for d in a.demos.split(","):
        {"point2d": bench_point2d, "rigid": bench_rigid, "optimal": bench_optimal}[d](a)


if __name__ == "__main__":
    main()
