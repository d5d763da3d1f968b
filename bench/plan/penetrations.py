#!/usr/bin/env python3
"""Re-checks narrow-passage paths with an exact oracle: each segment sampled every SPACING
(1e-4) of its length in (x, y) and every 1e-4 rad of its turn, the square robot of half side
0.05 tested against the walls and the unit square by separating axes (the same geometry as
bench/plan/ompl_narrow_passage.cpp and scenes/narrow_passage.toml). Input: a PATHS file (a path
a line, states "x,y,theta" separated by spaces). Prints how many paths penetrate and the
deepest penetration (how far the robot's corner reaches into an obstacle), so a discrete
checker's misses are measured, not assumed.

Usage: penetrations.py PATHS_FILE [LABEL]"""
import math
import sys

import numpy as np

H = 0.05
WALLS = [(0.45, 0.0, 0.55, 0.745), (0.45, 0.855, 0.55, 1.0)]
SPACING = 1e-4


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def states_on(a, b):
    d = math.hypot(b[0] - a[0], b[1] - a[1])
    turn = wrap(b[2] - a[2])
    n = max(1, int(max(d, abs(turn)) / SPACING) + 1)
    t = np.linspace(0.0, 1.0, n + 1)
    return np.stack([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * turn], axis=1)


def depth(q):
    """Per state: how deep the square reaches into the nearest obstacle along the world
    axes (> 0: collision; the bound walls and the unit square's sides included)."""
    x, y, th = q[:, 0], q[:, 1], q[:, 2]
    c, s = np.abs(np.cos(th)), np.abs(np.sin(th))
    e = H * (c + s)  # the square's half extent on the world axes
    out = np.maximum.reduce([e - x, x + e - 1.0, e - y, y + e - 1.0])  # outside the unit square
    for x0, y0, x1, y1 in WALLS:
        bx, by, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
        dx, dy = bx - x, by - y
        # Separating axes: world x, world y, the square's two axes. The overlap on the
        # best separating axis is the penetration depth (negative: separated).
        ov = [hx + e - np.abs(dx), hy + e - np.abs(dy)]
        cc, ss = np.cos(th), np.sin(th)
        for ax, ay in ((cc, ss), (-ss, cc)):
            rb = hx * np.abs(ax) + hy * np.abs(ay)
            ov.append(H + rb - np.abs(dx * ax + dy * ay))
        out = np.maximum(out, np.minimum.reduce(ov))
    return out


def main():
    path_file = sys.argv[1]
    label = sys.argv[2] if len(sys.argv) > 2 else path_file
    bad, total, deepest = 0, 0, 0.0
    for line in open(path_file):
        line = line.strip()
        if not line:
            continue
        total += 1
        states = [tuple(float(v) for v in p.split(",")) for p in line.split()]
        worst = max(depth(states_on(a, b)).max() for a, b in zip(states[:-1], states[1:]))
        if worst > 0:
            bad += 1
            deepest = max(deepest, worst)
    print(f"  {label}: {bad} of {total} paths penetrate an obstacle (deepest {deepest:.4f})")


if __name__ == "__main__":
    main()
