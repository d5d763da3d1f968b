"""Batch radius, knn(10) and nearest queries from Python on 100k uniform points of the unit cube
(R^3), 10k queries, r chosen for ~10 neighbours; best and median of 9 rounds (µs a query).
Each round also times the same radius queries inside the Rust core (`cfree._cfree._bench.time_radius`:
the same search and sorted results, no Python objects), so the ratio of the batch call to
the Rust figure comes from one process, rounds interleaved; and the flat (CSR) form, set
against both Rust figures (one Vec per row, and `within_radius_into`'s one shared buffer);
knn and nearest batches against the Rust core's figure for the same queries likewise.

    target/py-venv/bin/python bench/nn/py_radius.py
"""
import statistics
import time

import numpy as np

import cfree
from cfree._cfree import _bench


def main():
    rng = np.random.default_rng(1)
    pts, qs = rng.random((100_000, 3)), rng.random((10_000, 3))
    tree = cfree.KDTree(cfree.RealVector([0, 0, 0], [1, 1, 1]))
    tree.add(pts)
    r = 0.0297
    ts, tk, tr, tf, ti, rk, tn, rn = [], [], [], [], [], [], [], []
    for _ in range(9):
        tr.append(_bench.time_radius(tree, qs, r) / len(qs) * 1e6)
        t0 = time.perf_counter()
        _, ids = tree.radius(qs, r)
        ts.append((time.perf_counter() - t0) / len(qs) * 1e6)
        t0 = time.perf_counter()
        tree.radius(qs, r, flat=True)
        tf.append((time.perf_counter() - t0) / len(qs) * 1e6)
        ti.append(_bench.time_radius(tree, qs, r, into=True) / len(qs) * 1e6)
        t0 = time.perf_counter()
        tree.knn(qs, 10)
        tk.append((time.perf_counter() - t0) / len(qs) * 1e6)
        rk.append(_bench.time_knn(tree, qs, 10) / len(qs) * 1e6)
        t0 = time.perf_counter()
        tree.nearest(qs)
        tn.append((time.perf_counter() - t0) / len(qs) * 1e6)
        rn.append(_bench.time_nearest(tree, qs) / len(qs) * 1e6)
    print(f"radius batch: best {min(ts):.2f} us, median {statistics.median(ts):.2f} us a query "
          f"({np.mean([len(x) for x in ids]):.1f} neighbours); knn(10) batch: best {min(tk):.2f} us, "
          f"median {statistics.median(tk):.2f} us")
    print(f"radius in the Rust core, same queries: best {min(tr):.2f} us, median {statistics.median(tr):.2f} us; "
          f"Python batch / Rust: {min(ts) / min(tr):.2f}x (best), "
          f"{statistics.median(ts) / statistics.median(tr):.2f}x (median)")
    print(f"radius batch, flat=True (distances, ids, offsets): best {min(tf):.2f} us, median "
          f"{statistics.median(tf):.2f} us; / Rust: {min(tf) / min(tr):.2f}x (best), "
          f"{statistics.median(tf) / statistics.median(tr):.2f}x (median)")
    print(f"knn(10) batch / Rust k_nearest: {min(tk) / min(rk):.2f}x (best), "
          f"{statistics.median(tk) / statistics.median(rk):.2f}x (median); nearest batch: best {min(tn):.2f} us, "
          f"median {statistics.median(tn):.2f} us, / Rust nearest: {min(tn) / min(rn):.2f}x (best), "
          f"{statistics.median(tn) / statistics.median(rn):.2f}x (median)")
    print(f"radius in the Rust core into one buffer (within_radius_into, what flat=True calls): best "
          f"{min(ti):.2f} us, median {statistics.median(ti):.2f} us; flat=True / that: {min(tf) / min(ti):.2f}x (best), "
          f"{statistics.median(tf) / statistics.median(ti):.2f}x (median)")


if __name__ == "__main__":
    main()
