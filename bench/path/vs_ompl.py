"""Path simplification: cfree's default (`cfree.plan(..., simplify=True)`, i.e.
`Path.simplify_max`) against OMPL 2.0.1's `PathSimplifier.simplifyMax` (what
`SimpleSetup.simplifySolution()` runs) on the *same raw paths*: for each shipped geometric
scene and seed, cfree's RRT-Connect path before simplification is handed to both
simplifiers. Both check validity with the scene's own checker (cfree.Scene.is_valid); OMPL
validates discretely at the scene's resolution, cfree certifies every motion (the scene
default). Lengths are given in both metrics (cfree's SE(2)/SE(3) distance
sqrt(|dp|^2 + 0.25 angle^2), OMPL's |dp| + 0.5 |dθ| for SE(2), |dp| + quaternion angle for
SE(3)), medians over the seeds.

    pip install ompl==2.0.1 && python bench/path/vs_ompl.py [--seeds N] [--scenes a,b]
"""
import argparse
import pathlib
import statistics
import time
import tomllib

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import cfree

ou.setLogLevel(ou.LOG_NONE)

ROOT = pathlib.Path(__file__).resolve().parents[2]


def ompl_setup(scene, toml):
    sp = scene.space
    name = repr(sp)
    if "SE(2)" in name:
        space = ob.SE2StateSpace()
        dim = 3
    else:
        space = ob.SE3StateSpace()
        dim = 7
    b = ob.RealVectorBounds(2 if dim == 3 else 3)
    bl, bh = toml["space"]["lower"], toml["space"]["upper"]
    for i in range(2 if dim == 3 else 3):
        b.setLow(i, float(bl[i]))
        b.setHigh(i, float(bh[i]))
    space.setBounds(b)
    si = ob.SpaceInformation(space)

    def to_list(s):
        if dim == 3:
            return [s.getX(), s.getY(), s.getYaw()]
        r = s.rotation()
        return [s.getX(), s.getY(), s.getZ(), r.x, r.y, r.z, r.w]

    si.setStateValidityChecker(lambda s: bool(scene.is_valid(to_list(s))))
    si.setStateValidityCheckingResolution(scene.planner["resolution"])
    si.setup()

    def path_of(states):
        p = og.PathGeometric(si)
        st = space.allocState()
        for q in states:
            if dim == 3:
                st.setX(q[0]); st.setY(q[1]); st.setYaw(q[2])  # noqa: E702
            else:
                st.setXYZ(q[0], q[1], q[2])
                r = st.rotation()
                r.x, r.y, r.z, r.w = q[3], q[4], q[5], q[6]
            p.append(st)
        return p

    def states_of(p):
        return np.array([to_list(p.getState(i)) for i in range(p.getStateCount())])

    return si, path_of, states_of


def cfree_length(scene, states):
    sp = scene.space
    return float(sum(sp.distance(states[i - 1], states[i]) for i in range(1, len(states))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--scenes", default="maze,narrow_passage,bug_trap,rigid_3d,mesh_ring")
    a = ap.parse_args()
    print("| scene | raw | cfree simplify=True | cfree Path.simplify_max | OMPL simplifyMax | cfree / OMPL | same, seeds where OMPL's path certifies | (OMPL metric) raw, cfree, OMPL | cfree ms | OMPL ms | OMPL paths valid under certified re-check |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in a.scenes.split(","):
        file = ROOT / "scenes" / f"{name}.toml"
        scene = cfree.Scene.load(str(file))
        si, path_of, states_of = ompl_setup(scene, tomllib.loads(file.read_text()))
        rows = []
        for seed in range(a.seeds):
            raw = cfree.plan(scene, seed=seed, simplify=False, time_limit=30)
            if not raw.solved:
                continue
            t0 = time.perf_counter()
            simp = cfree.plan(scene, seed=seed, simplify=True, time_limit=30)
            t_plan_simpl = time.perf_counter() - t0
            t0 = time.perf_counter()
            cfree.plan(scene, seed=seed, simplify=False, time_limit=30)
            t_plan = time.perf_counter() - t0
            p = cfree.Path(raw.path, scene, seed=seed)
            p.simplify_max()
            ou.RNG.setSeed(seed + 1)
            op = path_of(raw.path)
            ps = og.PathSimplifier(si)
            t0 = time.perf_counter()
            ps.simplifyMax(op)
            t_ompl = time.perf_counter() - t0
            ostates = states_of(op)
            ok = cfree.Path(ostates, scene).check()
            rows.append(dict(
                raw=raw.length, plan=simp.length, path=p.length(), ompl=cfree_length(scene, ostates),
                raw_o=path_of(raw.path).length(), plan_o=path_of(simp.path).length(), ompl_o=op.length(),
                t_c=max(t_plan_simpl - t_plan, 0.0), t_o=t_ompl, ok=ok,
            ))
        m = lambda k: statistics.median(r[k] for r in rows)
        ratio = statistics.median(r["plan"] / r["ompl"] for r in rows)
        fair = [r["plan"] / r["ompl"] for r in rows if r["ok"]]
        fair = f"{statistics.median(fair):.3f}" if fair else "-"
        print(f"| {name} ({len(rows)} seeds) | {m('raw'):.4f} | {m('plan'):.4f} | {m('path'):.4f} | {m('ompl'):.4f} | "
              f"{ratio:.3f} | {fair} | {m('raw_o'):.4f}, {m('plan_o'):.4f}, {m('ompl_o'):.4f} | {1e3 * m('t_c'):.1f} | "
              f"{1e3 * m('t_o'):.1f} | {sum(r['ok'] for r in rows)}/{len(rows)} |", flush=True)


if __name__ == "__main__":
    main()
