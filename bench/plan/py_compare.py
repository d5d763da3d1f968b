"""cfree.plan vs OMPL 2.0.1's Python bindings on the narrow-passage scene, the same Python
validity callable on both sides (an exact 2D SAT of the rotated square against the walls),
RRT-Connect, 20 seeds, medians. Also cfree.plan on the Scene (Rust checker) vs the command
line's figure.

    pip install ompl==2.0.1 && python bench/plan/py_compare.py [--batch] [--seeds N]

--seeds N (default 20): RRT-Connect's iteration counts on this scene are heavy-tailed (a few
hundred to 60k+), so a 20-seed median moves by up to 2x between seed sets; 100 gives a ratio
that holds from run to run.
"""
import math
import pathlib
import statistics
import subprocess
import sys
import time

import cfree

ROOT = pathlib.Path(__file__).resolve().parents[2]
WALLS = [(0.45, 0.0, 0.55, 0.745), (0.45, 0.855, 0.55, 1.0)]
H = 0.05


def hits(x, y, t, b):
    c, s = math.cos(t), math.sin(t)
    ex = H * (abs(c) + abs(s))
    bx, by, hx, hy = (b[0] + b[2]) / 2, (b[1] + b[3]) / 2, (b[2] - b[0]) / 2, (b[3] - b[1]) / 2
    dx, dy = bx - x, by - y
    if abs(dx) > hx + ex or abs(dy) > hy + ex:
        return False
    for ax, ay in ((c, s), (-s, c)):
        if abs(dx * ax + dy * ay) > H + hx * abs(ax) + hy * abs(ay):
            return False
    return True


def valid_xyt(x, y, t):
    e = H * (abs(math.cos(t)) + abs(math.sin(t)))
    if x - e < 0 or x + e > 1 or y - e < 0 or y + e > 1:
        return False
    return not any(hits(x, y, t, b) for b in WALLS)


def valid_rows(q):
    """valid_xyt on the rows of an (n, 3) array, with numpy (for cfree's batch=True)."""
    import numpy as np

    x, y, t = q[:, 0], q[:, 1], q[:, 2]
    c, s = np.cos(t), np.sin(t)
    e = H * (np.abs(c) + np.abs(s))
    ok = (x - e >= 0) & (x + e <= 1) & (y - e >= 0) & (y + e <= 1)
    for b in WALLS:
        bx, by, hx, hy = (b[0] + b[2]) / 2, (b[1] + b[3]) / 2, (b[2] - b[0]) / 2, (b[3] - b[1]) / 2
        dx, dy = bx - x, by - y
        hit = (np.abs(dx) <= hx + e) & (np.abs(dy) <= hy + e)
        for ax, ay in ((c, s), (-s, c)):
            hit &= np.abs(dx * ax + dy * ay) <= H + hx * np.abs(ax) + hy * np.abs(ay)
        ok &= ~hit
    return ok


def cfree_batch_side(seeds):
    space = cfree.SE2([0, 0], [1, 1])
    times = []
    for seed in seeds:
        t0 = time.perf_counter()
        r = cfree.plan(space=space, start=[0.1, 0.5, 0.0], goal=[0.9, 0.5, 0.0], is_valid=valid_rows,
                       batch=True, planner="rrtconnect", seed=seed, simplify=False, time_limit=30.0)
        times.append(time.perf_counter() - t0)
        assert r.solved
    return statistics.median(times)


def cfree_run(seed, adaptor):
    """One cfree.plan run: (seconds, checker calls). `adaptor` reads the state: `q.tolist()`
    (three Python floats in one call, as OMPL's side reads s.getX() etc.) or indexing the
    array (numpy scalars: slower arithmetic)."""
    space = cfree.SE2([0, 0], [1, 1])
    n = [0]

    def is_valid(q):
        n[0] += 1
        return valid_xyt(*adaptor(q))

    t0 = time.perf_counter()
    r = cfree.plan(space=space, start=[0.1, 0.5, 0.0], goal=[0.9, 0.5, 0.0], is_valid=is_valid,
                   planner="rrtconnect", seed=seed, simplify=False, time_limit=30.0)
    t = time.perf_counter() - t0
    assert r.solved
    return t, n[0]


def ompl_run(seed):
    """One OMPL run through its Python bindings, the same checker: (seconds, calls)."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    if True:
        ou.RNG.setSeed(seed + 1)
        n = [0]

        def is_valid(s):
            n[0] += 1
            return valid_xyt(s.getX(), s.getY(), s.getYaw())

        space = ob.SE2StateSpace()
        b = ob.RealVectorBounds(2)
        b.setLow(0.0)
        b.setHigh(1.0)
        space.setBounds(b)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(is_valid)
        ss.getSpaceInformation().setStateValidityCheckingResolution(0.01)
        start, goal = space.allocState(), space.allocState()
        start.setX(0.1); start.setY(0.5); start.setYaw(0.0)  # noqa: E702
        goal.setX(0.9); goal.setY(0.5); goal.setYaw(0.0)  # noqa: E702
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        t0 = time.perf_counter()
        res = ss.solve(30.0)
        t = time.perf_counter() - t0
        assert res
    return t, n[0]


def main():
    n_seeds = int(sys.argv[sys.argv.index("--seeds") + 1]) if "--seeds" in sys.argv else 20
    seeds = range(n_seeds)
    print(f"# cfree.plan vs OMPL Python bindings — {time.strftime('%Y-%m-%d')}, narrow passage, RRT-Connect, "
          f"{n_seeds} seeds")
    # The sides alternate seed by seed, so a slow spell of this shared machine hits both.
    rows = {"tolist": [], "index": [], "ompl": []}
    try:
        ompl_run(0)
    except Exception as e:  # noqa: BLE001
        print(f"OMPL bindings not usable here: {e}")
        rows.pop("ompl")
    for seed in seeds:
        rows["tolist"].append(cfree_run(seed, lambda q: q.tolist()))
        rows["index"].append(cfree_run(seed, lambda q: (q[0], q[1], q[2])))
        if "ompl" in rows:
            rows["ompl"].append(ompl_run(seed))
    med = {k: (statistics.median(t for t, _ in v), statistics.median(n for _, n in v)) for k, v in rows.items()}
    c, cc = med["tolist"]
    print(f"cfree.plan, Python is_valid(q) reading q.tolist(): median {c * 1e3:.1f} ms, {cc:.0f} calls")
    ci = med["index"][0]
    print(f"cfree.plan, the same reading q[0], q[1], q[2] (numpy scalars): median {ci * 1e3:.1f} ms")
    if "ompl" in med:
        o, oc = med["ompl"]
        print(f"OMPL 2.0.1 Python bindings, same is_valid reading s.getX(), s.getY(), s.getYaw(): "
              f"median {o * 1e3:.1f} ms, {oc:.0f} calls")
        print(f"ratio OMPL / cfree: {o / c:.2f}x (q.tolist()), {o / ci:.2f}x (indexing); "
              f"per call OMPL {o / oc * 1e6:.2f} us, cfree {c / cc * 1e6:.2f} us")
    if "--batch" in sys.argv:
        cb = cfree_batch_side(seeds)
        print(f"cfree.plan, the same checker on (n, 3) rows with numpy, batch=True: median {cb * 1e3:.1f} ms")
    scene = cfree.Scene.load(ROOT / "scenes" / "narrow_passage.toml")
    ts = []
    for seed in seeds:
        r = cfree.plan(scene, seed=seed, simplify=False)
        ts.append(r.time)
    py = statistics.median(ts)
    cli = []
    exe = ROOT / "target" / "release" / "cfree"
    if exe.exists():
        import json, tempfile
        for seed in seeds:
            with tempfile.NamedTemporaryFile(suffix=".json") as f:
                subprocess.run([str(exe), "plan", str(ROOT / "scenes/narrow_passage.toml"), "--seed", str(seed),
                                "--no-simplify", "--json", f.name], check=True, capture_output=True)
                cli.append(json.load(open(f.name))["time_s"])
        print(f"cfree.plan(Scene): median {py * 1e3:.2f} ms; cfree plan (CLI): median {statistics.median(cli) * 1e3:.2f} ms; "
              f"ratio {py / statistics.median(cli):.2f}")
    else:
        print(f"cfree.plan(Scene): median {py * 1e3:.2f} ms (build the CLI for its figure)")


if __name__ == "__main__":
    sys.exit(main())
