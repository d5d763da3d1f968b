"""Arm planning from Python vs from Rust, side by side in one run: cfree.plan(robot=, world=)
against the `mbm` example (crates/cfree/examples/mbm.rs) on the same MotionBenchMaker
problems with the same settings (RRT-Connect, seed, VAMP's range, 1e6 iterations, motions
checked every 1/32 rad, not simplified unless --simplify).

    python bench/arm_python.py --robot panda [--limit 20] [--sets box,cage] [--seed 0]
        [--simplify] [--repeat 3] [--data ../shared/data/robots] [--mbm target/release/examples/mbm]

Needs the example built (`cargo build --release -p cfree --example mbm`; default path
$CARGO_TARGET_DIR/release/examples/mbm) and the cfree package built in the Python running
this. Python's time is the wall time of the `cfree.plan` call (argument conversion, the
checker's construction, planning, the final re-check, the result object); Rust's is the
example's (the checker's construction, planning, the final re-check). Both plan the same
path (same options, same seed): the script counts the problems whose iterations and
waypoint counts agree. Each problem is planned `--repeat` times on each side (the example
run that many times) and its least time kept: on a loaded machine the least is the run the
other processes did not interrupt. Prints median, mean and p95 per robot and their ratio.
"""

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import cfree

SETS = ["table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall", "bookshelf_thin", "cage"]
GROUPS = {"panda": "panda_arm", "ur5": "manipulator", "fetch": "arm_with_torso"}
RANGE = {"panda": 1.0, "ur5": 1.5, "fetch": 1.0}


def pct(xs, p):
    xs = sorted(xs)
    return xs[round((len(xs) - 1) * p)] if xs else float("nan")


def summary(xs):
    return statistics.median(xs), statistics.fmean(xs), pct(xs, 0.95)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="panda", choices=sorted(GROUPS))
    ap.add_argument("--data", type=Path, default=Path("../shared/data/robots"))
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("--sets", default=",".join(SETS))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--simplify", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    target = os.environ.get("CARGO_TARGET_DIR", "target")
    ap.add_argument("--mbm", type=Path, default=Path(target) / "release" / "examples" / "mbm")
    a = ap.parse_args()
    sets = a.sets.split(",")
    d = a.data / a.robot
    if not a.mbm.exists():
        sys.exit(f"arm_python: {a.mbm} not found (cargo build --release -p cfree --example mbm)")

    # Rust: the example, its CSV.
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "rust.csv"
        cmd = [str(a.mbm), "--robot", a.robot, "--data", str(a.data), "--seed", str(a.seed), "--limit", str(a.limit)]
        cmd += ["--sets", ",".join(sets), "--csv", str(out)] + (["--simplify"] if a.simplify else [])
        print("rust:", " ".join(cmd), f"(x{a.repeat})", flush=True)
        rust = {}
        for k in range(a.repeat):
            text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()
            if k == 0:
                print(text)
            for r in csv.DictReader(out.open()):
                key = (r["set"], int(r["index"]))
                if key not in rust or (r["time_s"] and float(r["time_s"]) < float(rust[key]["time_s"])):
                    rust[key] = r

        # Python: the same problems.
        subprocess.run(["tar", "xjf", str(d / "problems.tar.bz2"), "-C", tmp], check=True)
        robot = cfree.Robot.from_urdf(
            d / f"{a.robot}.urdf", srdf=d / f"{a.robot}.srdf", group=GROUPS[a.robot],
            spheres=d / f"{a.robot}_spherized.urdf",
        )  # fmt: skip
        py_t, rs_t, core_t, same, solved, bad, total = [], [], [], 0, 0, 0, 0
        for s in sets:
            for i in range(1, min(100, a.limit) + 1):
                f = Path(tmp) / "problems" / f"{s}_{a.robot}"
                world, start, goal = cfree.mbm.load(f / f"scene{i:04d}.yaml", f / f"request{i:04d}.yaml", robot)
                if not (robot.is_valid(start, world) and robot.is_valid(goal, world)):
                    continue
                total += 1
                dt, core = float("inf"), float("inf")
                for _ in range(a.repeat):
                    t = time.perf_counter()
                    r = cfree.plan(
                        robot=robot, world=world, start=start, goal=goal, seed=a.seed, range=RANGE[a.robot],
                        max_iterations=1_000_000, time_limit=60.0, simplify=a.simplify,
                    )  # fmt: skip
                    dt = min(dt, time.perf_counter() - t)
                    core = min(core, r.stats["time"])
                rr = rust.get((s, i))
                if not r.solved or rr is None or rr["solved"] != "1":
                    continue
                solved += 1
                py_t.append(dt)
                core_t.append(core)
                rs_t.append(float(rr["time_s"]))
                same += int(rr["iterations"]) == r.stats["iterations"] and int(rr["waypoints"]) == len(r.path)
                bad += not robot.is_valid(r.path, world).all()
    (pm, pmean, p95), (rm, rmean, r95), (cm, _, _) = summary(py_t), summary(rs_t), summary(core_t)
    print(f"cfree {a.robot} rrtconnect seed {a.seed}{' simplified' if a.simplify else ''}: "
          f"{solved} solved by both of {total} valid; same path (iterations, waypoints) {same} of {solved}; "
          f"python paths with an invalid waypoint {bad}")  # fmt: skip
    print(f"python cfree.plan wall: median {pm * 1e6:.1f} us, mean {pmean * 1e6:.1f} us, p95 {p95 * 1e6:.1f} us")
    print(f"python stats['time'] (core): median {cm * 1e6:.1f} us")
    print(f"rust mbm example:       median {rm * 1e6:.1f} us, mean {rmean * 1e6:.1f} us, p95 {r95 * 1e6:.1f} us")
    ratios = [p / q for p, q in zip(py_t, rs_t)]
    print(f"ratio python / rust: of medians {pm / rm:.2f}, of means {pmean / rmean:.2f}, "
          f"median per problem {statistics.median(ratios):.2f}; overhead of medians {(pm - rm) * 1e6:.1f} us")  # fmt: skip


if __name__ == "__main__":
    main()
