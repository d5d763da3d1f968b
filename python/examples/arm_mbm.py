"""Plans a MotionBenchMaker problem for a robot arm (the Panda by default) from Python.

Loads the robot from its URDF, SRDF and sphere model (cfree.mbm.robot), reads one problem (a
MoveIt PlanningScene YAML and a MotionPlanRequest YAML) out of the data set's archive with
cfree.mbm.problems, plans it with
cfree.plan(robot=..., world=...), and re-checks the returned path with Robot.is_valid: on
states 1/32 rad apart (the planner's own spacing: every one is free) and 1/256 rad apart
(discrete validation can miss a contact grazed between checked states, more often on a
smoothed path: --no-simplify plans without smoothing). The data is ../shared/data/robots beside the repository (or
--data); without it the example says so and exits.

    python python/examples/arm_mbm.py [--robot panda|ur5|fetch] [--set box] [--index 1]
        [--planner rrtconnect] [--seed 0] [--no-simplify] [--data PATH]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import cfree

def dense(path, step=1.0 / 256):
    """The path's states at most `step` apart (L2), its waypoints included."""
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        out.append(a + np.linspace(0, 1, n + 1)[1:, None] * (b - a))
    return np.concatenate(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="panda", choices=sorted(cfree.mbm.GROUPS))
    ap.add_argument("--set", default="box")
    ap.add_argument("--index", type=int, default=1)
    ap.add_argument("--planner", default="rrtconnect")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--data", type=Path, default=None)
    ap.add_argument("--no-simplify", action="store_true")
    a = ap.parse_args(argv)
    data = a.data or cfree.mbm.find_data(Path(__file__).parent)
    if data is None or not (data / a.robot / "problems.tar.bz2").exists():
        print("arm_mbm: no robot data (../shared/data/robots); give --data to run this example")
        return 0
    robot = cfree.mbm.robot(a.robot, data)
    found = list(cfree.mbm.problems(robot, a.robot, data, sets=[a.set], indices=[a.index]))
    if not found:
        print(f"arm_mbm: no problem {a.index} in set {a.set}")
        return 1
    _, _, world, start, goal = found[0]
    print(f"{robot!r}; {world!r}")
    t = time.perf_counter()
    r = cfree.plan(
        robot=robot, world=world, start=start, goal=goal, planner=a.planner, seed=a.seed, range=cfree.mbm.RANGES[a.robot],
        simplify=not a.no_simplify,
    )  # fmt: skip
    dt = time.perf_counter() - t
    if not r.solved:
        print(f"not solved in {r.stats['time']:.3f} s ({r.stats['iterations']} iterations)")
        return 1
    free = bool(robot.is_valid(dense(r.path, 1.0 / 32), world).all())
    motions = list(zip(r.path[:-1], r.path[1:]))
    grazing = sum(not robot.is_valid(dense(np.stack(m)), world).all() for m in motions)
    print(
        f"{a.planner}: solved in {dt * 1e3:.2f} ms from Python ({r.stats['iterations']} iterations, "
        f"{r.stats['checks']} checks), {len(r.path)} waypoints, length {r.stats['length']:.3f} rad "
        f"(raw {r.stats['raw_length']:.3f})"
    )
    print(f"re-checked at 1/32 rad: all free: {free}; at 1/256 rad: {grazing} of {len(motions)} motions graze an obstacle")
    return 0 if free else 1


if __name__ == "__main__":
    sys.exit(main())
