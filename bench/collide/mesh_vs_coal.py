"""cfree's mesh–mesh clearance against coal 3.0.3 and python-fcl 0.7 on the queries certified
validation makes on an OMPL.app problem, side by side, with the ratio.

The Rust example `mesh_clearance` plans the problem (RRT-Connect, certified validation),
records every free state the validator asks a clearance for, times cfree's
`Scene::clearance` on them (with the validator's `enough`, and exact) and writes the meshes
and poses; this script asks coal and python-fcl (OBBRSS trees, their defaults) the exact
distance at the same poses, times it, and checks that the three answers agree. coal and
FCL are called from Python, so their figures include a binding call (~1–2 µs).

Run: target/py-venv/bin/python bench/collide/mesh_vs_coal.py PROBLEM.cfg [--seeds 2] [--time 5] [--n 2000]
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import coal
import fcl
import numpy as np


def rot(q):
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def compose(a, b):
    """Pose a ∘ b, each (R, t)."""
    return a[0] @ b[0], a[0] @ b[1] + a[1]


def pose(p):
    p = np.asarray(p, float)
    return rot(p[3:]), p[:3]


def coal_mesh(m):
    v, t = np.asarray(m["vertices"], float), np.asarray(m["triangles"], np.int64)
    b = coal.BVHModelOBBRSS()
    b.beginModel(len(t), len(v))
    b.addVertices(v)
    b.addTriangles(t)
    b.endModel()
    return b


def fcl_mesh(m):
    v, t = np.asarray(m["vertices"], float), np.asarray(m["triangles"], np.int32)
    b = fcl.BVHModel()
    b.beginModel(len(v), len(t))
    b.addSubModel(v, t)
    b.endModel()
    return b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cfg")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--time", type=float, default=5.0)
    ap.add_argument("--n", type=int, default=2000, help="queries timed (an even spread of those recorded)")
    ap.add_argument("--json", help="reuse the example's output instead of running it")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    path = a.json
    if path is None:
        path = os.path.join(tempfile.mkdtemp(), "q.json")
        cmd = ["cargo", "run", "--release", "-q", "-p", "cfree", "--example", "mesh_clearance", "--",
               a.cfg, path, str(a.seeds), str(a.time), str(a.n)]
        subprocess.run(cmd, cwd=root, check=True, stdout=sys.stderr)
    d = json.load(open(path))
    qs = d["queries"]
    robot = [(coal_mesh(m), fcl_mesh(m), pose(m["pose"])) for m in d["robot"]]
    world = [(coal_mesh(m), fcl_mesh(m), pose(m["pose"])) for m in d["world"]]
    poses = [pose(q["pose"]) for q in qs]
    part_poses = [[compose(p, rp) for (_, _, rp) in robot] for p in poses]
    wposes_coal = [coal.Transform3s(*wp) for (_, _, wp) in world]
    wposes_fcl = [fcl.Transform(*wp) for (_, _, wp) in world]
    creq = coal.DistanceRequest()
    freq = fcl.DistanceRequest()

    def run_coal():
        out = []
        for pp in part_poses:
            best = np.inf
            for (cm, _, _), p in zip(robot, pp):
                tp = coal.Transform3s(*p)
                for (wm, _, _), wt in zip(world, wposes_coal):
                    best = min(best, coal.distance(cm, tp, wm, wt, creq, coal.DistanceResult()))
            out.append(best)
        return out

    def run_fcl():
        out = []
        for pp in part_poses:
            best = np.inf
            for (_, fm, _), p in zip(robot, pp):
                oa = fcl.CollisionObject(fm, fcl.Transform(*p))
                for (_, wm, _), wt in zip(world, wposes_fcl):
                    ob = fcl.CollisionObject(wm, wt)
                    best = min(best, fcl.distance(oa, ob, freq, fcl.DistanceResult()))
            out.append(best)
        return out

    def timed(f):
        f()  # warm (coal fits nothing lazily, but caches warm up)
        t = time.perf_counter()
        r = f()
        return r, (time.perf_counter() - t) / len(qs) * 1e6

    dc, us_coal = timed(run_coal)
    df, us_fcl = timed(run_fcl)
    exact = np.array([q["exact"] for q in qs])
    bounded = np.array([q["bounded"] for q in qs])
    enough = np.array([q["enough"] for q in qs])
    dc, df = np.array(dc), np.array(df)
    scale = 1e-9 * (1 + np.abs(exact))
    bad_coal = int(np.sum(np.abs(dc - exact) > 1e-6 * (1 + exact)))
    bad_fcl = int(np.sum(np.abs(df - exact) > 1e-6 * (1 + exact)))
    # The bounded answer: exact below enough, ≥ enough otherwise.
    bad_bounded = int(np.sum(np.where(exact < enough, np.abs(bounded - exact) > scale, bounded < enough - scale)))
    below = float(np.mean(exact < enough))
    print(f"# {os.path.basename(a.cfg)}: {len(qs)} queries recorded by certified RRT-Connect "
          f"({a.seeds} seeds, {a.time} s), {below:.0%} with clearance below the validator's enough; "
          f"{platform.node()}, {platform.processor() or platform.machine()}")
    tris = sum(len(m["triangles"]) for m in d["robot"]), sum(len(m["triangles"]) for m in d["world"])
    print(f"robot {tris[0]} triangles, world {tris[1]}")
    print(f"cfree clearance(q, enough) {d['us_enough']:.1f} us | cfree exact {d['us_exact']:.1f} us | "
          f"coal distance {us_coal:.1f} us | python-fcl distance {us_fcl:.1f} us")
    print(f"ratio coal / cfree: {us_coal / d['us_enough']:.1f}x (with enough), {us_coal / d['us_exact']:.1f}x (exact); "
          f"fcl / cfree: {us_fcl / d['us_enough']:.1f}x, {us_fcl / d['us_exact']:.1f}x")
    print(f"answers: cfree exact vs coal {bad_coal} differ, vs fcl {bad_fcl} differ (rel 1e-6); "
          f"bounded contract broken {bad_bounded}")


if __name__ == "__main__":
    main()
