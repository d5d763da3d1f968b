"""OMPL's demos/RigidBodyPlanning.py ported to cfree: a rigid body in SE(2) (or SE(3),
as OMPL's C++ RigidBodyPlanning.cpp) with bounds [-1, 1], valid where x < 0.6.

OMPL's demo plans twice: with SimpleSetup (default planner, one second, simplifySolution,
print the path) and "the hard way" (SpaceInformation, ProblemDefinition, RRTConnect,
printSettings, print the problem, solve, print the path). The start and goal are sampled
uniformly, then their x set to 0.5 and -0.5.

OMPL's SE2StateSpace measures |Δ(x, y)| + 0.5·|Δθ| (a weighted sum); cfree.SE2 measures
√(|Δ(x, y)|² + 0.25·Δθ²). The port plans in OMPL's metric with
``cfree.Compound([(cfree.RealVector(lo, hi), 1.0), (cfree.SO2(), 0.5)], p=1)`` (states
[x, y, θ]), so ranges and resolutions mean what they mean in OMPL; ``--space se3`` uses
``Compound([(RealVector, 1), (SO3, 0.5)], p=1)``, OMPL's SE3StateSpace (cfree's SO(3)
distance is the rotation angle, OMPL's half of it). ``--cfree-metric`` plans in cfree.SE2 /
cfree.SE3 instead.

    python python/examples/ompl_rigid_body.py [--space se2|se3] [--time 1.0] [--seed 0]
"""

import argparse

import numpy as np

import cfree


def is_state_valid(state):
    # OMPL: return state.getX() < 0.6
    return bool(state[0] < 0.6)


def make_space(kind="se2", cfree_metric=False):
    """OMPL's SE2StateSpace / SE3StateSpace with bounds [-1, 1] on the position."""
    n = 2 if kind == "se2" else 3
    lo, hi = [-1.0] * n, [1.0] * n
    if cfree_metric:
        return cfree.SE2(lo, hi) if n == 2 else cfree.SE3(lo, hi)
    rot = cfree.SO2() if n == 2 else cfree.SO3()
    return cfree.Compound([(cfree.RealVector(lo, hi), 1.0), (rot, 0.5)], p=1.0)


def start_and_goal(space, seed):
    # OMPL: sampler.sampleUniform(start); start.setX(0.5); the same for the goal at -0.5.
    start, goal = space.sample(2, seed=seed)
    start[0], goal[0] = 0.5, -0.5
    return start, goal


def print_path(states, dim_pos):
    print("Geometric path with %d states" % len(states))
    for q in states:
        pos = " ".join("%g" % v for v in q[:dim_pos])
        rot = " ".join("%g" % v for v in q[dim_pos:])
        print("Compound state [\nRealVectorState [%s]\n%s [%s]\n]" %
              (pos, "SO2State" if len(q) - dim_pos == 1 else "SO3State", rot))


def plan_with_simple_setup(kind="se2", time_limit=1.0, seed=0, cfree_metric=False):
    space = make_space(kind, cfree_metric)
    start, goal = start_and_goal(space, seed)
    # OMPL: ss.solve(1.0) with the default planner; cfree's default is RRT-Connect.
    r = cfree.plan(space=space, start=start, goal=goal, is_valid=is_state_valid,
                   time_limit=time_limit, seed=seed, simplify=False)
    if r.solved:
        path = cfree.Path(r.path, space=space, is_valid=is_state_valid, seed=seed)
        path.simplify_max()  # ss.simplifySolution(): simplifyMax when given no duration
        print_path(path.states, 2 if kind == "se2" else 3)
        return r, path
    return r, None


def plan_the_hard_way(kind="se2", time_limit=1.0, seed=0, cfree_metric=False):
    space = make_space(kind, cfree_metric)
    start, goal = start_and_goal(space, seed + 1)
    # OMPL: SpaceInformation + ProblemDefinition + og.RRTConnect(si), planner.setup().
    planner = cfree.Planner(space, is_state_valid, "RRTConnect", start=start, goal=goal,
                            seed=seed, simplify=False)
    # si.printSettings(): every setting with its value, defaults filled in.
    for key, value in planner.settings().items():
        print("%s: %s" % (key, value))
    # print(pdef)
    print("Start states:\n%s\nGoal state:\n%s" % (np.round(start, 6), np.round(goal, 6)))
    r = planner.solve(time_limit)
    if r.solved:
        print("Found solution:")
        print_path(r.path, 2 if kind == "se2" else 3)
    else:
        print("No solution found")
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--space", choices=["se2", "se3"], default="se2")
    ap.add_argument("--time", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cfree-metric", action="store_true")
    a = ap.parse_args(argv)
    first = plan_with_simple_setup(a.space, a.time, a.seed, a.cfree_metric)
    print("")
    second = plan_the_hard_way(a.space, a.time, a.seed, a.cfree_metric)
    return first, second


if __name__ == "__main__":
    main()
