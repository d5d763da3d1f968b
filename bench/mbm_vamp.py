"""MotionBenchMaker side by side: cfree (the `mbm` example) and VAMP on the same problems, in
one run.

    python bench/mbm_vamp.py --robot panda [--data ../shared/data/robots] [--seed 0]
        [--cfree PATH/TO/examples/mbm] [--limit N] [--out bench/results/mbm-DATE.md]
        [--rrtc default|plain|all|straight,domain,balance,equal]

Needs `vamp` (pip install ../shared/wheels/vamp_planner-0.6.4-*.whl), numpy and pyyaml, and
the cfree example built: `cargo build --release -p cfree --example mbm`.

VAMP runs with its defaults (`vamp.configure_robot_and_planner_with_kwargs(robot, "rrtc")`:
RRT-Connect, range from `vamp.constants.ROBOT_RRT_RANGES`, 1e6 iterations), its obstacles
built from the scene YAML as VAMP's own `problem_dict_to_vamp` builds them from its pickled
problems: boxes as cuboids, cylinders as capsules (VAMP has no cylinder), except in the `box`
set where VAMP over-approximates cylinders by boxes. Orientations go to VAMP as extrinsic
x-y-z Euler angles (checked against `vamp.sphere.validate`). VAMP's planning time is its own
`nanoseconds`; every VAMP path is simplified with its default settings and each simplified
motion re-checked with its `validate_motion`.
"""

import argparse
import csv
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

SETS = ["table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall", "bookshelf_thin", "cage"]


def quat_to_euler_xyz(q):
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return [roll, pitch, yaw]


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]


def quat_rotate(q, v):
    x, y, z, w = q
    p = quat_mul(quat_mul(q, [v[0], v[1], v[2], 0.0]), [-x, -y, -z, w])
    return p[:3]


def vamp_env(vamp, scene, set_name):
    env = vamp.Environment()
    for obj in scene["world"]["collision_objects"]:
        base = obj.get("pose") or {}
        bq = list(base.get("orientation", [0, 0, 0, 1]))
        n = math.sqrt(sum(c * c for c in bq)) or 1.0
        bq = [c / n for c in bq]
        bt = list(base.get("position", [0, 0, 0]))
        for prim, pose in zip(obj["primitives"], obj["primitive_poses"]):
            # Primitive poses are relative to the object's pose (MoveIt).
            r = quat_rotate(bq, pose["position"])
            pos = [r[0] + bt[0], r[1] + bt[1], r[2] + bt[2]]
            eul = quat_to_euler_xyz(quat_mul(bq, list(pose["orientation"])))
            d = prim["dimensions"]
            if prim["type"] == "box":
                env.add_cuboid(vamp.Cuboid(pos, eul, [d[0] / 2, d[1] / 2, d[2] / 2]))
            elif prim["type"] == "cylinder":
                length, radius = d[0], d[1]
                if set_name == "box":
                    env.add_cuboid(vamp.Cuboid(pos, eul, [radius, radius, length / 2]))
                else:
                    env.add_capsule(vamp.Cylinder(pos, eul, radius, length))
            elif prim["type"] == "sphere":
                env.add_sphere(vamp.Sphere(pos, d[0]))
    return env


def stats(times):
    times = sorted(times)
    if not times:
        return float("nan"), float("nan"), float("nan")
    p95 = times[round((len(times) - 1) * 0.95)]
    return statistics.median(times), statistics.fmean(times), p95


def run_vamp(args, problems):
    import vamp

    robot_module, planner, settings, simp = vamp.configure_robot_and_planner_with_kwargs(args.robot, "rrtc")
    names = robot_module.joint_names()
    rng = robot_module.xorshift()
    rows = []
    for set_name in SETS:
        for i in range(1, min(100, args.limit) + 1):
            d = problems / f"{set_name}_{args.robot}"
            scene = yaml.safe_load(open(d / f"scene{i:04d}.yaml"))
            req = yaml.safe_load(open(d / f"request{i:04d}.yaml"))
            js = req["start_state"]["joint_state"]
            start = [dict(zip(js["name"], js["position"]))[n] for n in names]
            goal_map = {c["joint_name"]: c["position"] for c in req["goal_constraints"][0]["joint_constraints"]}
            goal = [goal_map[n] for n in names]
            env = vamp_env(vamp, scene, set_name)
            valid = robot_module.validate(start, env) and robot_module.validate(goal, env)
            row = {"set": set_name, "index": i, "valid": valid, "solved": False}
            if valid:
                rng.reset()
                res = planner(start, goal, env, settings, rng)
                row["solved"] = bool(res.solved)
                row["time"] = res.nanoseconds * 1e-9
                if res.solved:
                    s = robot_module.simplify(res.path, env, simp, rng)
                    row["simplify_time"] = s.nanoseconds * 1e-9
                    path = s.path.numpy()
                    row["bad"] = any(
                        not robot_module.validate_motion(path[k], path[k + 1], env) for k in range(len(path) - 1)
                    )
            rows.append(row)
    return rows


def run_cfree(args, out_csv):
    cmd = [args.cfree, "--robot", args.robot, "--data", str(args.data), "--seed", str(args.seed), "--csv", str(out_csv)]
    if args.limit < 100:
        cmd += ["--limit", str(args.limit)]
    if args.rrtc:
        cmd += ["--rrtc", args.rrtc]
    t = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"cfree failed: {p.stderr}")
    rows = list(csv.DictReader(open(out_csv)))
    return rows, p.stdout, time.time() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="panda", choices=["panda", "ur5", "fetch"])
    ap.add_argument("--data", type=Path, default=Path("../shared/data/robots"))
    ap.add_argument("--seed", type=int, default=0)
    target = os.environ.get("CARGO_TARGET_DIR", "target")
    ap.add_argument("--cfree", default=str(Path(target) / "release" / "examples" / "mbm"))
    ap.add_argument("--limit", type=int, default=100, help="problems per set (default all 100)")
    ap.add_argument("--out", type=Path, help="append the table to this markdown file")
    ap.add_argument("--rrtc", help="cfree's RRT-Connect mechanisms (the example's --rrtc; default: the library's rule)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        subprocess.run(["tar", "xjf", str(args.data / args.robot / "problems.tar.bz2"), "-C", str(tmp)], check=True)
        crow, ctext, cwall = run_cfree(args, tmp / "cfree.csv")
        vrows = run_vamp(args, tmp / "problems")
    c_valid = sum(r["valid"] == "1" for r in crow)
    c_solved = [r for r in crow if r["solved"] == "1"]
    c_med, c_mean, c_p95 = stats([float(r["time_s"]) for r in c_solved])
    c_bad = sum(int(r["bad_motions"] or 0) > 0 for r in c_solved)
    v_valid = sum(r["valid"] for r in vrows)
    v_solved = [r for r in vrows if r["solved"]]
    v_med, v_mean, v_p95 = stats([r["time"] for r in v_solved])
    v_simp = statistics.median([r["simplify_time"] for r in v_solved]) if v_solved else float("nan")
    v_bad = sum(bool(r.get("bad")) for r in v_solved)
    both = {(r["set"], int(r["index"])) for r in c_solved}
    missed = [(r["set"], r["index"]) for r in v_solved if (r["set"], r["index"]) not in both]
    us = 1e6
    lines = [
        f"### {args.robot}: {len(vrows)} problems, RRT-Connect, sphere models, seed {args.seed}",
        "",
        "| | valid | solved | median | mean | p95 | paths with a colliding motion |",
        "|---|---|---|---|---|---|---|",
        f"| cfree | {c_valid} | {len(c_solved)} | {c_med * us:.1f} µs | {c_mean * us:.1f} µs | {c_p95 * us:.1f} µs "
        f"| {c_bad} (raw paths, re-checked every 1/1024 rad) |",
        f"| VAMP 0.6.4 | {v_valid} | {len(v_solved)} | {v_med * us:.1f} µs | {v_mean * us:.1f} µs | {v_p95 * us:.1f} µs "
        f"| {v_bad} (simplified paths, its own validate_motion; simplification median {v_simp * us:.1f} µs) |",
        f"| cfree / VAMP | | | {c_med / v_med:.1f}× | {c_mean / v_mean:.1f}× | {c_p95 / v_p95:.1f}× | |",
        "",
        f"Problems VAMP solves that cfree does not: {len(missed)} {missed[:10]}",
        "",
        "cfree's own summary:",
        "```",
        ctext.strip(),
        "```",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "a") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    sys.exit(main())
