"""cfree against coal 3.0.3 and python-fcl 0.7 from Python, in one run, on the same poses.

Every library is called once per query from Python (the call a Python planner makes), so
each figure includes its binding's per-call cost. Pairs: box–box, sphere–sphere,
capsule–capsule and cylinder–cylinder detection; box–box distance; a bumpy torus of 1,000
triangles against one of 10,000 at random poses (detection and distance; coal and FCL use
their default OBBRSS trees); building the 10k-triangle hierarchy.

Run: target/py-venv/bin/pip install -r bench/collide/requirements.txt && \
     target/py-venv/bin/python bench/collide/vs_coal.py [--n 2000] [--rounds 3]
"""

import argparse
import platform
import time

import coal
import fcl
import numpy as np

import cfree


def poses(rng, n, spread=1.0):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    t = rng.uniform(-spread, spread, (n, 3))
    return t, q


def rot(q):
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


class Coal:
    name = "coal"

    def __init__(self):
        self.req = coal.CollisionRequest()
        self.dreq = coal.DistanceRequest()

    def shape(self, kind, dims):
        if kind == "box":
            return coal.Box(*(2 * np.asarray(dims)))
        if kind == "sphere":
            return coal.Sphere(dims)
        if kind == "capsule":
            return coal.Capsule(dims[1], 2 * dims[0])
        if kind == "cylinder":
            return coal.Cylinder(dims[1], 2 * dims[0])
        v, t = dims
        m = coal.BVHModelOBBRSS()
        m.beginModel(len(t), len(v))
        m.addVertices(v)
        m.addTriangles(t.astype(np.int64))
        m.endModel()
        return m

    def pose(self, t, q):
        return coal.Transform3s(rot(q), t)

    def collide(self, a, pa, b, pb):
        res = coal.CollisionResult()
        return coal.collide(a, pa, b, pb, self.req, res) > 0

    def distance(self, a, pa, b, pb):
        res = coal.DistanceResult()
        return coal.distance(a, pa, b, pb, self.dreq, res)


class Fcl:
    name = "python-fcl"

    def __init__(self):
        self.req = fcl.CollisionRequest()
        self.dreq = fcl.DistanceRequest()

    def shape(self, kind, dims):
        if kind == "box":
            return fcl.Box(*(2 * np.asarray(dims)))
        if kind == "sphere":
            return fcl.Sphere(dims)
        if kind == "capsule":
            return fcl.Capsule(dims[1], 2 * dims[0])
        if kind == "cylinder":
            return fcl.Cylinder(dims[1], 2 * dims[0])
        v, t = dims
        m = fcl.BVHModel()
        m.beginModel(len(v), len(t))
        m.addSubModel(v, t)
        m.endModel()
        return m

    def pose(self, t, q):
        return (t, q)

    def obj(self, g, p):
        t, q = p
        return fcl.CollisionObject(g, fcl.Transform(np.array([q[3], q[0], q[1], q[2]]), t))

    def prepare(self, a, b, pa, pb):
        # FCL queries objects: make them once per pose (not timed, as for the others).
        return [(self.obj(a, x), self.obj(b, y)) for x, y in zip(pa, pb)]

    def collide(self, oa, ob):
        return fcl.collide(oa, ob, self.req, fcl.CollisionResult()) > 0

    def distance(self, oa, ob):
        return fcl.distance(oa, ob, self.dreq, fcl.DistanceResult())


class Cfree:
    name = "cfree"

    def shape(self, kind, dims):
        if kind == "box":
            return cfree.Box(tuple(dims))
        if kind == "sphere":
            return cfree.Sphere(dims)
        if kind == "capsule":
            return cfree.Capsule(dims[0], dims[1])
        if kind == "cylinder":
            return cfree.Cylinder(dims[0], dims[1])
        v, t = dims
        return cfree.Mesh(v, t)

    def pose(self, t, q):
        return np.concatenate([t, q])


def timed(f, rounds):
    best = float("inf")
    out = None
    for _ in range(rounds):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(2026)
    n = args.n
    ta, qa = poses(rng, n)
    tb, qb = poses(rng, n)
    small = cfree.Mesh.torus(0.5, 0.15, 25, 20, 0.3)  # 1,000 triangles
    big = cfree.Mesh.torus(0.8, 0.25, 100, 50, 0.3)  # 10,000 triangles
    meshes = {
        "small": (small.vertices, small.triangles),
        "big": (big.vertices, big.triangles),
    }
    cases = [
        ("box-box", ("box", (0.3, 0.2, 0.4)), ("box", (0.25, 0.35, 0.2)), n),
        ("sphere-sphere", ("sphere", 0.4), ("sphere", 0.5), n),
        ("capsule-capsule", ("capsule", (0.3, 0.15)), ("capsule", (0.4, 0.1)), n),
        ("cylinder-cylinder", ("cylinder", (0.3, 0.2)), ("cylinder", (0.4, 0.15)), n),
        ("torus1k-torus10k", ("mesh", meshes["small"]), ("mesh", meshes["big"]), min(n, 1024)),
    ]
    libs = [Cfree(), Coal(), Fcl()]
    print(f"# cfree vs coal {coal.__version__} vs python-fcl, one Python call per query")
    print(f"# {platform.processor() or platform.machine()}, {platform.python_version()}, n={n}, best of {args.rounds}")
    print(f"{'query':34} {'cfree':>12} {'coal':>12} {'python-fcl':>12} {'vs coal':>8} {'vs fcl':>8}  agree")
    queries = [(c, "intersects") for c in cases] + [
        (cases[0], "distance"),
        (cases[4], "distance"),
    ]
    for (label, (ka, da), (kb, db), m), q in queries:
        rates, answers = {}, {}
        m = m if q == "intersects" or ka != "mesh" else min(m, 256)  # mesh distances are slow
        for lib in libs:
            a, b = lib.shape(ka, da), lib.shape(kb, db)
            pa = [lib.pose(ta[i], qa[i]) for i in range(m)]
            pb = [lib.pose(tb[i], qb[i]) for i in range(m)]
            if lib.name == "cfree":
                f = cfree.intersects if q == "intersects" else cfree.distance
                run = lambda: [f(a, pa[i], b, pb[i]) for i in range(m)]  # noqa: E731
            elif lib.name == "coal":
                f = lib.collide if q == "intersects" else lib.distance
                run = lambda: [f(a, pa[i], b, pb[i]) for i in range(m)]  # noqa: E731
            else:
                objs = lib.prepare(a, b, pa, pb)
                f = lib.collide if q == "intersects" else lib.distance
                run = lambda: [f(x, y) for x, y in objs]  # noqa: E731
            secs, out = timed(run, args.rounds)
            rates[lib.name] = len(out) / secs
            answers[lib.name] = np.asarray(out, dtype=float)
        ref = answers["cfree"]
        agree = []
        for other in ("coal", "python-fcl"):
            o = answers[other][: len(ref)]
            if q == "intersects":
                agree.append(f"{np.mean(o == ref[: len(o)]) * 100:.1f}%")
            else:
                sep = ref[: len(o)] > 1e-6
                err = np.max(np.abs(o[sep] - ref[: len(o)][sep])) if sep.any() else 0.0
                agree.append(f"max|Δ|={err:.1e}")
        print(
            f"{label + ' ' + q:34} {rates['cfree']:>10.0f}/s {rates['coal']:>10.0f}/s {rates['python-fcl']:>10.0f}/s"
            f" {rates['cfree'] / rates['coal']:>7.2f}× {rates['cfree'] / rates['python-fcl']:>7.2f}×  {' '.join(agree)}"
        )
    # Building the 10k-triangle hierarchy.
    v, t = meshes["big"]
    build = {
        "cfree": lambda: cfree.Mesh(v, t),
        "coal": lambda: Coal().shape("mesh", (v, t)),
        "python-fcl": lambda: Fcl().shape("mesh", (v, t)),
    }
    secs = {k: timed(f, args.rounds)[0] for k, f in build.items()}
    print(
        f"{'build 10k-triangle BVH':34} {secs['cfree'] * 1e3:>10.2f}ms {secs['coal'] * 1e3:>10.2f}ms"
        f" {secs['python-fcl'] * 1e3:>10.2f}ms {secs['coal'] / secs['cfree']:>7.2f}× {secs['python-fcl'] / secs['cfree']:>7.2f}×"
    )


if __name__ == "__main__":
    main()
