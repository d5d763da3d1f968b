"""RRT-Rope shortening: cfree's `Path.rope_shortcut` against OMPL 2.0.1's
`PathSimplifier.ropeShortcutPath` on the *same raw paths* (cfree RRT-Connect, no
simplification), the same absolute delta (0.01 of the space's extent) and tolerance (0.1),
both checking validity with the scene's own checker (OMPL discretely at the scene's resolution,
cfree certified, the scene default). Lengths in cfree's metric; "valid" is a certified re-check
of the result by cfree. Medians over the seeds.

    pip install ompl==2.0.1 && python bench/path/rope_vs_ompl.py [--seeds N] [--scenes a,b]
"""
import argparse
import statistics
import time
import tomllib

from ompl import geometric as og
from ompl import util as ou

import cfree
from vs_ompl import ROOT, cfree_length, ompl_setup

ou.setLogLevel(ou.LOG_NONE)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--scenes", default="maze,narrow_passage,bug_trap")
    a = ap.parse_args()
    print("| scene | raw | cfree rope | OMPL rope | cfree / OMPL | cfree ms | OMPL ms | valid cfree, OMPL |")
    print("|---|---|---|---|---|---|---|---|")
    for name in a.scenes.split(","):
        file = ROOT / "scenes" / f"{name}.toml"
        scene = cfree.Scene.load(str(file))
        si, path_of, states_of = ompl_setup(scene, tomllib.loads(file.read_text()))
        delta = 0.01 * si.getStateSpace().getMaximumExtent()
        rows = []
        for seed in range(a.seeds):
            raw = cfree.plan(scene, seed=seed, simplify=False, time_limit=30)
            if not raw.solved:
                continue
            p = cfree.Path(raw.path, scene)
            t0 = time.perf_counter()
            p.rope_shortcut(delta=delta)
            t_c = time.perf_counter() - t0
            op = path_of(raw.path)
            t0 = time.perf_counter()
            og.PathSimplifier(si).ropeShortcutPath(op, delta, 0.1)
            t_o = time.perf_counter() - t0
            ostates = states_of(op)
            rows.append(dict(raw=raw.length, c=p.length(), o=cfree_length(scene, ostates), t_c=t_c, t_o=t_o,
                             ok_c=cfree.Path(p.states, scene).check(), ok_o=cfree.Path(ostates, scene).check()))
        m = lambda k: statistics.median(r[k] for r in rows)
        ratio = statistics.median(r["c"] / r["o"] for r in rows)
        print(f"| {name} ({len(rows)} seeds) | {m('raw'):.4f} | {m('c'):.4f} | {m('o'):.4f} | {ratio:.3f} | "
              f"{1e3 * m('t_c'):.1f} | {1e3 * m('t_o'):.1f} | {sum(r['ok_c'] for r in rows)}/{len(rows)}, "
              f"{sum(r['ok_o'] for r in rows)}/{len(rows)} |", flush=True)


if __name__ == "__main__":
    main()
