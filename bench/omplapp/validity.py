"""Does cfree's reading of an OMPL.app problem give the same validity as OMPL.app's (Assimp +
FCL, re-implemented by bench/omplapp/ompl_cfg.cpp)? Samples N poses (default 4000) in the
scene's space, half of them uniform and half near the start/goal path's straight line (where
the free/blocked boundary is), checks each with `cfree.Scene.is_valid` and with
`POSES=FILE ompl_cfg PROBLEM.cfg`, and prints the agreement and the first disagreements.

Usage: python bench/omplapp/validity.py OMPL_CFG_BINARY PROBLEM.cfg [N]
Cost: N validity checks on each side, plus the meshes loaded once each."""

import subprocess
import sys
import tempfile

import numpy as np

import cfree


def main():
    binary, cfg = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 4000
    scene = cfree.Scene.load(cfg)
    uniform = scene.space.sample(n - n // 2, seed=7)
    # Near the segment from start to goal: positions on it plus noise of 5% of the extent,
    # orientations uniform.
    near = scene.space.sample(n // 2, seed=8)
    d = len(scene.start)
    k = 3 if d == 7 else 2
    rng = np.random.default_rng(9)
    t = rng.random(len(near))[:, None]
    a, b = np.array(scene.start[:k]), np.array(scene.goal[:k])
    near[:, :k] = a + t * (b - a) + rng.normal(0.0, 0.05 * scene.space.max_extent, (len(near), k))
    poses = scene.space.enforce_bounds(np.vstack([uniform, near]))
    mine = np.asarray(scene.is_valid(poses), dtype=bool)
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        for q in poses:
            f.write(" ".join(f"{x:.17g}" for x in q) + "\n")
        path = f.name
    out = subprocess.run([binary, cfg], env={"POSES": path}, capture_output=True, text=True, check=True).stdout
    theirs = np.array([int(x) for x in out.split()], dtype=bool)
    assert len(theirs) == len(mine), (len(theirs), len(mine))
    same = int((mine == theirs).sum())
    print(f"{cfg}: {same}/{len(mine)} poses agree ({int(mine.sum())} free for cfree, {int(theirs.sum())} for FCL)")
    for i in np.flatnonzero(mine != theirs)[:5]:
        print(f"  differ at {poses[i].tolist()}: cfree {bool(mine[i])}, FCL {bool(theirs[i])}")


if __name__ == "__main__":
    main()
