"""OMPL's demos/Point2DPlanning.py ported to cfree: a point in a maze image.

OMPL's demo loads a PPM floor plan, plans in R^2 over the image's pixels (a state is valid
when its pixel is white), solves ten times (clearing the planner each time: every solution
is kept), simplifies the best one (``simplifySolution``, which is ``simplifyMax``, then
``simplifyMax`` and ``smoothBSpline``), draws it in red and saves the image. This port makes its own maze (a
seeded depth-first maze, no data file) and does the same with cfree's names:

    OMPL                                           cfree
    RealVectorStateSpace + addDimension(0, W)...   cfree.RealVector([0, 0], [W, H])
    setStateValidityChecker(isStateValid)          is_valid=env.is_valid
    setStateValidityCheckingResolution(1/extent)   resolution=1 / space.max_extent
    planner.clear(); ss.solve()  (x10)             cfree.plan(..., seed=i)  (x10)
    simplifySolution() / simplifyMax / smoothBSpline  Path.simplify_max / simplify_max / smooth_bspline
    PathGeometric.interpolate()                    Path.interpolate()

    python python/examples/ompl_point2d.py [--solves 10] [--time 1.0] [--planner rrtconnect]
        [--out result_demo.ppm]
"""

import argparse
import random

import numpy as np

import cfree


def make_maze(cells_x=12, cells_y=8, cell=16, seed=1):
    """A perfect maze (randomised depth-first search) as an (H, W, 3) uint8 image: white
    corridors `cell` pixels wide, black walls `cell` pixels thick. Returns (image, start,
    goal): the centres of the top-left and the bottom-right cells as (x, y) pixels."""
    rng = random.Random(seed)
    grid = np.zeros((2 * cells_y + 1, 2 * cells_x + 1), dtype=bool)  # True = free
    seen = {(0, 0)}
    stack = [(0, 0)]
    grid[1, 1] = True
    while stack:
        cx, cy = stack[-1]
        nexts = [(cx + dx, cy + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                 if 0 <= cx + dx < cells_x and 0 <= cy + dy < cells_y and (cx + dx, cy + dy) not in seen]
        if not nexts:
            stack.pop()
            continue
        nx, ny = rng.choice(nexts)
        grid[cy + ny + 1, cx + nx + 1] = True  # the wall between the two cells
        grid[2 * ny + 1, 2 * nx + 1] = True
        seen.add((nx, ny))
        stack.append((nx, ny))
    pixels = np.kron(grid, np.ones((cell, cell), dtype=bool))
    image = np.where(pixels[:, :, None], 255, 0).astype(np.uint8).repeat(3, axis=2)
    centre = lambda i: (2 * i + 1) * cell + cell / 2  # noqa: E731
    return image, [centre(0), centre(0)], [centre(cells_x - 1), centre(cells_y - 1)]


def save_ppm(image, filename):
    """A binary PPM (P6), what OMPL's ou.PPM.saveFile writes."""
    h, w = image.shape[:2]
    with open(filename, "wb") as f:
        f.write(b"P6\n%d %d\n255\n" % (w, h))
        f.write(np.ascontiguousarray(image, dtype=np.uint8).tobytes())


class Plane2DEnvironment:
    def __init__(self, image):
        self.image = image
        h, w = image.shape[:2]
        # OMPL: RealVectorStateSpace with addDimension(0, width), addDimension(0, height).
        self.space = cfree.RealVector([0.0, 0.0], [float(w), float(h)])
        self.max_width = w - 1
        self.max_height = h - 1
        # OMPL: setStateValidityCheckingResolution(1.0 / space.getMaximumExtent()): the
        # resolution is a fraction of the extent, so this checks every pixel along a motion.
        self.resolution = 1.0 / self.space.max_extent
        self.path = None
        self.solutions = 0

    def is_valid(self, state):
        w = min(int(state[0]), self.max_width)
        h = min(int(state[1]), self.max_height)
        c = self.image[h, w]
        return bool(c[0] > 127 and c[1] > 127 and c[2] > 127)

    def plan(self, start, goal, solves=10, time_limit=1.0, planner="rrtconnect", seed=0):
        # OMPL clears the planner and solves ten times; every solution goes into the problem
        # definition and the best is kept. A cfree.Planner's clear() restarts its seeded
        # search (the next solve equals a fresh planner's: the same path again), so each
        # solve here is a cfree.plan with its own seed, as OMPL's running random stream
        # gives each solve another path.
        best = None
        self.solutions = 0
        for i in range(solves):
            r = cfree.plan(space=self.space, start=start, goal=goal, is_valid=self.is_valid,
                           planner=planner, seed=seed + i, time_limit=time_limit,
                           resolution=self.resolution, simplify=False)
            if r.solved:
                self.solutions += 1
                if best is None or r.length < best.length:
                    best = r
        print("Found %d solutions" % self.solutions)
        if best is None:
            return False
        path = cfree.Path(best.path, space=self.space, is_valid=self.is_valid,
                          resolution=self.resolution, seed=seed)
        self.raw_length = path.length()
        path.simplify_max()    # ss.simplifySolution(): simplifyMax when given no duration
        path.simplify_max()    # ps.simplifyMax(p)
        path.smooth_bspline()  # ps.smoothBSpline(p)
        self.path = path
        return True

    def record_solution(self):
        if self.path is None:
            return
        p = self.path.copy()
        p.interpolate()  # OMPL: p.interpolate(), states one validity step apart
        for x, y in p.states:
            w = min(self.max_width, int(x))
            h = min(self.max_height, int(y))
            self.image[h, w] = (255, 0, 0)

    def save(self, filename):
        save_ppm(self.image, filename)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--solves", type=int, default=10)
    ap.add_argument("--time", type=float, default=1.0, help="time limit of each solve, s")
    ap.add_argument("--planner", default="rrtconnect")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="result_demo.ppm", help="'' to write no image")
    a = ap.parse_args(argv)
    image, start, goal = make_maze()
    env = Plane2DEnvironment(image)
    if env.plan(start, goal, a.solves, a.time, a.planner, a.seed):
        env.record_solution()
        if a.out:
            env.save(a.out)
    return env


if __name__ == "__main__":
    main()
