"""One nearest-neighbour query per Python call: cfree.KDTree against pynanoflann on 100k
uniform points of the unit cube (R^3), 2,000 queries a round, 15 rounds alternating the two,
best and median round (µs per call). The query rows are split into a list first, so the
loop's own cost is the same for both. Batch nearest over the same rows for reference.

    target/py-venv/bin/python bench/nn/py_one_query.py      (pip install pynanoflann for its row)
"""
import statistics
import time

import numpy as np

import cfree


def main():
    rng = np.random.default_rng(1)
    pts, qs = rng.random((100_000, 3)), rng.random((2000, 3))
    tree = cfree.KDTree(cfree.RealVector([0, 0, 0], [1, 1, 1]))
    tree.add(pts)
    sides = {"cfree.KDTree.nearest(q)": lambda q: tree.nearest(q)}
    try:
        import pynanoflann

        nf = pynanoflann.KDTree(n_neighbors=1)
        nf.fit(pts)
        sides["pynanoflann kneighbors(q[None])"] = lambda q: nf.kneighbors(q[None, :], n_neighbors=1)
    except ImportError:
        print("pynanoflann not installed: cfree only")
    rows = list(qs)
    times = {k: [] for k in sides}
    batch = []
    for _ in range(15):
        for name, f in sides.items():
            t0 = time.perf_counter()
            for q in rows:
                f(q)
            times[name].append((time.perf_counter() - t0) / len(rows) * 1e6)
        t0 = time.perf_counter()
        tree.nearest(qs)
        batch.append((time.perf_counter() - t0) / len(rows) * 1e6)
    print(f"# one query per call, R^3, 100k points, 2,000 queries x 15 rounds — {time.strftime('%Y-%m-%d')}")
    for name, t in times.items():
        print(f"{name}: best {min(t):.2f} us, median {statistics.median(t):.2f} us per call")
    print(f"cfree.KDTree.nearest(all rows) batch: best {min(batch):.2f} us, median {statistics.median(batch):.2f} us per query")
    if len(times) == 2:
        (c, o) = times.values()
        print(f"ratio pynanoflann / cfree: {min(o) / min(c):.2f}x (best), {statistics.median(o) / statistics.median(c):.2f}x (median)")


if __name__ == "__main__":
    main()
