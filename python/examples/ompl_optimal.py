"""OMPL's demos/OptimalPlanning.py ported to cfree: optimal planning in [0, 1]² around a
disc of radius 0.25 at (0.5, 0.5), from (0, 0) to (1, 1).

OMPL's objectives and their cfree spelling:

    OMPL (the demo's -o)                       cfree.plan(...)
    PathLength                                 objective="length" (the default)
    ThresholdPathLength (setCostThreshold 1.51) objective="length", cost_threshold=1.51
    PathClearance (StateCostIntegralObjective  objective="clearance", clearance=checker.clearance
      of 1 / (clearance + min float))
    WeightedLengthAndClearanceCombo            objective=[("length", 5.0), ("clearance", 1.0)]
      (MultiOptimizationObjective 5·length + 1·clearance)

and its planners (the demo's -p) by OMPL's names, which cfree.plan accepts as they are:
AORRTC, BITstar, FMTstar, InformedRRTstar, PRMstar, RRTstar. BFMTstar and SORRTstar have no
cfree counterpart (the port says so and stops).

    python python/examples/ompl_optimal.py [-t 1.0] [-p RRTstar] [-o PathLength] [-f path.txt]
"""

import argparse
import math
import sys

import numpy as np

import cfree

PLANNERS = ["AORRTC", "BFMTstar", "BITstar", "FMTstar", "InformedRRTstar", "PRMstar", "RRTstar", "SORRTstar"]
MISSING = {"BFMTstar", "SORRTstar"}
OBJECTIVES = ["PathClearance", "PathLength", "ThresholdPathLength", "WeightedLengthAndClearanceCombo"]


class ValidityChecker:
    """OMPL's ValidityChecker: valid where the clearance from the disc is positive."""

    def is_valid(self, state):
        return bool(self.clearance(state) > 0.0)

    def clearance(self, state):
        x, y = state[0], state[1]
        return math.sqrt((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)) - 0.25


def objective_options(objective_type, checker):
    """The cfree.plan options of one of the demo's objectives."""
    o = objective_type.lower()
    if o == "pathlength":
        return {"objective": "length"}
    if o == "thresholdpathlength":
        return {"objective": "length", "cost_threshold": 1.51}
    # The clearance objectives need a clearance; with validation="discrete" it serves the
    # objective only (motions are checked by is_valid, as OMPL's are).
    if o == "pathclearance":
        return {"objective": "clearance", "clearance": checker.clearance, "validation": "discrete"}
    if o == "weightedlengthandclearancecombo":
        return {"objective": [("length", 5.0), ("clearance", 1.0)], "clearance": checker.clearance,
                "validation": "discrete"}
    raise ValueError("Optimization-objective is not implemented in allocation function.")


def plan(run_time, planner_type, objective_type, fname=None, seed=0, **extra):
    """Solves the demo's problem; prints what OMPL's demo prints and returns the result."""
    if planner_type in MISSING:
        print("%s: cfree has no counterpart of this planner" % planner_type, file=sys.stderr)
        return None
    space = cfree.RealVector([0.0, 0.0], [1.0, 1.0])
    checker = ValidityChecker()
    r = cfree.plan(space=space, start=[0.0, 0.0], goal=[1.0, 1.0], is_valid=checker.is_valid,
                   planner=planner_type, time_limit=run_time, seed=seed, simplify=False,
                   **objective_options(objective_type, checker), **extra)
    if r.solved:
        print("{0} found solution of path length {1:.4f} with an optimization "
              "objective value of {2:.4f}".format(r.stats["planner"], r.length, r.cost))
        if fname:
            np.savetxt(fname, r.path)  # pdef.getSolutionPath().printAsMatrix()
    else:
        print("No solution found.")
    return r


def main(argv=None):
    parser = argparse.ArgumentParser(description="Optimal motion planning demo program.")
    parser.add_argument("-t", "--runtime", type=float, default=1.0)
    parser.add_argument("-p", "--planner", default="RRTstar", choices=PLANNERS)
    parser.add_argument("-o", "--objective", default="PathLength", choices=OBJECTIVES)
    parser.add_argument("-f", "--file", default=None)
    parser.add_argument("-s", "--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.runtime <= 0:
        parser.error("argument -t/--runtime: %r (choose a positive number greater than 0)" % args.runtime)
    return plan(args.runtime, args.planner, args.objective, args.file, args.seed)


if __name__ == "__main__":
    main()
