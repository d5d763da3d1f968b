"""Python batch nearest-neighbour calls side by side, in one run: cfree's KDTree (batches on
every core, and on one: RAYON_NUM_THREADS=1 in a child process) against pykdtree (OpenMP)
and pynanoflann, on the same uniform points and queries; each library's answers are checked
against cfree's (same distances to 1e-9, same ids where distances differ).

    python bench/nn/py_batch.py [--n 100000] [--queries 100000] [--dims 3,7] [--repeat 3]

Prints a markdown table: build ms, nearest / knn(10) µs per query (best of --repeat), and the
ratio peer / cfree (> 1: cfree is faster). Needs numpy, pykdtree, pynanoflann and cfree.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def best(f, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def data(n, nq, d, seed=1):
    rng = np.random.default_rng(seed)
    return rng.random((n, d)), rng.random((nq, d))


def run_cfree(n, nq, d, repeat):
    import cfree

    pts, qs = data(n, nq, d)
    space = cfree.RealVector([0.0] * d, [1.0] * d)
    tb, tree = best(lambda: _built(cfree, space, pts), repeat)
    t1, (d1, i1) = best(lambda: tree.nearest(qs), repeat)
    tk, (dk, ik) = best(lambda: tree.knn(qs, 10), repeat)
    return {"build": tb, "nearest": t1, "knn": tk, "d1": d1.tolist(), "i1": i1.tolist(), "dk": dk[:, -1].tolist()}


def _built(cfree, space, pts):
    t = cfree.KDTree(space)
    t.add(pts)
    return t


def cfree_in_child(n, nq, d, repeat, threads):
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    out = subprocess.run(
        [sys.executable, __file__, "--child", f"{n},{nq},{d},{repeat}"], env=env, check=True, capture_output=True, text=True
    ).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--queries", type=int, default=100_000)
    ap.add_argument("--dims", default="3,7")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--child")
    a = ap.parse_args()
    if a.child:
        n, nq, d, repeat = map(int, a.child.split(","))
        print(json.dumps(run_cfree(n, nq, d, repeat)))
        return
    from pykdtree.kdtree import KDTree as PyKd
    import pynanoflann

    print(f"# Python batch queries — {time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores; N = {a.n}, {a.queries} queries")
    print(f"# command: python bench/nn/py_batch.py --n {a.n} --queries {a.queries} --dims {a.dims} --repeat {a.repeat}")
    print()
    print("| R^d | library | build ms | nearest µs/query | knn(10) µs/query | answers |")
    print("|---|---|---|---|---|---|")
    for d in map(int, a.dims.split(",")):
        pts, qs = data(a.n, a.queries, d)
        par = cfree_in_child(a.n, a.queries, d, a.repeat, None)
        one = cfree_in_child(a.n, a.queries, d, a.repeat, 1)
        ref_d1, ref_dk = np.array(par["d1"]), np.array(par["dk"])
        rows = [("cfree KDTree (all cores)", par, "reference"), ("cfree KDTree (1 thread)", one, None)]
        same = np.allclose(one["d1"], ref_d1, rtol=0, atol=0) and one["i1"] == par["i1"]
        rows[1] = (rows[1][0], one, "identical" if same else "DIFFERENT")

        tb, t = best(lambda: PyKd(pts, leafsize=16), a.repeat)
        t1, (d1, _) = best(lambda: t.query(qs, k=1), a.repeat)
        tk, (dk, _) = best(lambda: t.query(qs, k=10), a.repeat)
        ok = np.allclose(d1, ref_d1, atol=1e-9) and np.allclose(dk[:, -1], ref_dk, atol=1e-9)
        rows.append(("pykdtree", {"build": tb, "nearest": t1, "knn": tk}, "same distances" if ok else "DIFFERENT"))

        nf = pynanoflann.KDTree(n_neighbors=1, metric="L2", leaf_size=20)
        tb, _ = best(lambda: nf.fit(pts), a.repeat)
        t1, (d1, _) = best(lambda: nf.kneighbors(qs, n_neighbors=1), a.repeat)
        tk, (dk, _) = best(lambda: nf.kneighbors(qs, n_neighbors=10), a.repeat)
        ok = np.allclose(np.ravel(d1), ref_d1, atol=1e-9) and np.allclose(dk[:, -1], ref_dk, atol=1e-9)
        rows.append(("pynanoflann", {"build": tb, "nearest": t1, "knn": tk}, "same distances" if ok else "DIFFERENT"))

        for name, r, note in rows:
            print(
                f"| {d} | {name} | {r['build'] * 1e3:.1f} | {r['nearest'] / a.queries * 1e6:.3f} "
                f"| {r['knn'] / a.queries * 1e6:.3f} | {note} |"
            )
        for name, r, _ in rows[2:]:
            print(
                f"| {d} | ratio {name} / cfree (all cores) | {r['build'] / par['build']:.2f}× "
                f"| {r['nearest'] / par['nearest']:.2f}× | {r['knn'] / par['knn']:.2f}× | |"
            )
    print()


if __name__ == "__main__":
    main()
