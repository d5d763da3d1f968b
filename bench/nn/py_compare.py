"""scipy cKDTree and pykdtree on the R^n datasets nn-compare dumps: batch build, 10k nearest,
10k k-nearest(10), and one query per Python call. Prints markdown rows (µs per query).
Run through bench/nn/run.sh (needs `pip install numpy scipy pykdtree pynanoflann`, and cfree
installed in the same interpreter for its rows)."""
import sys
import time

import numpy as np


def load(dirname, key):
    d, n, nq, r = open(f"{dirname}/{key}.meta").read().split()
    d, n, nq = int(d), int(n), int(nq)
    pts = np.fromfile(f"{dirname}/{key}.points", dtype="<f8").reshape(n, d)
    qs = np.fromfile(f"{dirname}/{key}.queries", dtype="<f8").reshape(nq, d)
    return pts, qs, float(r)


def timed(f):
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def main():
    dirname = sys.argv[1]
    for key in sys.argv[2:]:
        space, n = key.split("-")
        if not space.startswith("r"):
            continue
        pts, qs, r = load(dirname, key)
        nq = len(qs)
        rows = []
        from scipy.spatial import cKDTree

        tb, tree = timed(lambda: cKDTree(pts))
        t1, _ = timed(lambda: tree.query(qs, k=1))
        t10, _ = timed(lambda: tree.query(qs, k=10))
        tr, _ = timed(lambda: tree.query_ball_point(qs, r))
        one = qs[:2000]
        to, _ = timed(lambda: [tree.query(q, k=1) for q in one])
        rows.append(("scipy cKDTree (batch)", tb * 1e3, t1 / nq * 1e6, t10 / nq * 1e6, tr / nq * 1e6, to / len(one) * 1e6))
        try:
            from pykdtree.kdtree import KDTree

            tb, tree = timed(lambda: KDTree(pts))
            t1, _ = timed(lambda: tree.query(qs, k=1))
            t10, _ = timed(lambda: tree.query(qs, k=10))
            to, _ = timed(lambda: [tree.query(q[None, :], k=1) for q in one])
            rows.append(("pykdtree (batch)", tb * 1e3, t1 / nq * 1e6, t10 / nq * 1e6, float("nan"), to / len(one) * 1e6))
        except ImportError:
            pass
        try:
            import pynanoflann

            t = pynanoflann.KDTree(n_neighbors=1, metric="L2", leaf_size=20)
            tb, _ = timed(lambda: t.fit(pts))
            t1, _ = timed(lambda: t.kneighbors(qs, n_neighbors=1))
            t10, _ = timed(lambda: t.kneighbors(qs, n_neighbors=10))
            to, _ = timed(lambda: [t.kneighbors(q[None, :], n_neighbors=1) for q in one])
            rows.append(("pynanoflann (batch)", tb * 1e3, t1 / nq * 1e6, t10 / nq * 1e6, float("nan"), to / len(one) * 1e6))
        except ImportError:
            pass
        try:
            import cfree

            rv = cfree.RealVector([0.0] * pts.shape[1], [1.0] * pts.shape[1])
            tree = cfree.KDTree(rv)
            tb, _ = timed(lambda: tree.add(pts))
            t1, _ = timed(lambda: tree.nearest(qs))
            t10, _ = timed(lambda: tree.knn(qs, 10))
            tr, _ = timed(lambda: tree.radius(qs, r))
            to, _ = timed(lambda: [tree.nearest(q) for q in one])
            rows.append(("cfree.KDTree (Python)", tb * 1e3, t1 / nq * 1e6, t10 / nq * 1e6, tr / nq * 1e6, to / len(one) * 1e6))
        except ImportError:
            pass
        for name, b, a, k, rad, o in rows:
            print(f"| {space} | {n} | {name} | — | — | {b:.2f} | {a:.2f} | {k:.2f} | {rad:.2f} | one query per call: {o:.2f} µs |")


if __name__ == "__main__":
    main()
