"""Writes the Dubins / Reeds–Shepp oracle fixture from OMPL's Python bindings.

    pip install ompl==2.0.1 && python scripts/oracles/car_paths_ompl.py > crates/cfree/tests/data/car_paths_ompl.csv

Columns: the two poses, the radius, OMPL's Dubins and Reeds–Shepp distances, and the state
halfway along each path (OMPL's interpolate at t = 0.5). Random pairs plus near-degenerate
ones: coincident poses, pure rotations, collinear poses, goals on the start's turning
circles, poses a tiny distance apart, and headings near ±π.
"""
import math
import random

from ompl import base as ob


def space(cls, r):
    s = cls(r)
    b = ob.RealVectorBounds(2)
    b.setLow(-100)
    b.setHigh(100)
    s.setBounds(b)
    return s


def state(s, q):
    st = s.allocState()
    st.setX(q[0])
    st.setY(q[1])
    st.setYaw(q[2])
    return st


def cases(rng):
    out = []
    for _ in range(3000):
        r = rng.choice([0.2, 0.5, 1.0, 2.0])
        a = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi))
        b = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi))
        out.append((a, b, r))
    for _ in range(150):
        r = rng.choice([0.5, 1.0])
        a = (rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi))
        th = a[2]
        # coincident, pure rotation, tiny offsets
        out.append((a, a, r))
        out.append((a, (a[0], a[1], rng.uniform(-math.pi, math.pi)), r))
        e = 10 ** rng.uniform(-9, -3)
        out.append((a, (a[0] + e, a[1] - e, th + e), r))
        # collinear: straight ahead, straight behind, facing back
        d = rng.uniform(0.01, 4)
        ahead = (a[0] + d * math.cos(th), a[1] + d * math.sin(th))
        behind = (a[0] - d * math.cos(th), a[1] - d * math.sin(th))
        out.append((a, (*ahead, th), r))
        out.append((a, (*behind, th), r))
        out.append((a, (*ahead, th + math.pi), r))
        # on the left / right turning circle, tangent heading
        for side in (1, -1):
            cx = a[0] - side * r * math.sin(th)
            cy = a[1] + side * r * math.cos(th)
            phi = rng.uniform(0, 2 * math.pi)
            bx = cx + side * r * math.sin(th + side * phi)
            by = cy - side * r * math.cos(th + side * phi)
            out.append((a, (bx, by, th + side * phi), r))
        # headings at ±π
        out.append(((a[0], a[1], math.pi), (a[0] + d, a[1], -math.pi + 1e-12), r))
    return out


def main():
    rng = random.Random(20261213)
    print("ax,ay,at,bx,by,bt,radius,dubins,rs,dmx,dmy,dmt,rmx,rmy,rmt")
    spaces = {}
    for a, b, r in cases(rng):
        if r not in spaces:
            spaces[r] = (space(ob.DubinsStateSpace, r), space(ob.ReedsSheppStateSpace, r))
        row = [*a, *b, r]
        mids = []
        for s in spaces[r]:
            sa, sb, sm = state(s, a), state(s, b), s.allocState()
            row.append(s.distance(sa, sb))
            s.interpolate(sa, sb, 0.5, sm)
            mids += [sm.getX(), sm.getY(), sm.getYaw()]
        print(",".join(repr(float(v)) for v in row + mids))


if __name__ == "__main__":
    main()
