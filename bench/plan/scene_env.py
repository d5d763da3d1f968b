"""Prints shell assignments (BOXES, HALF, START, GOAL) that make bench/plan/ompl_narrow_passage.cpp
plan on another SE(2) scene of boxes in the unit square with a square robot (the maze):
`eval "$(python3 bench/plan/scene_env.py scenes/maze.toml)"`. The cfree side reads the scene
itself (SCENE=scenes/maze.toml for the narrow_passage example)."""
import shlex
import sys
import tomllib

scene = tomllib.load(open(sys.argv[1], "rb"))
assert scene["space"]["type"] == "se2", "an SE(2) scene"
(robot,) = scene["robot"]
h = robot["half_extents"]
assert robot["shape"] == "box" and h[0] == h[1], "a square robot"
# Boxes outside the unit square are the scene's walls around it: the C++ checker keeps the
# robot inside the square itself.
boxes = [o for o in scene["obstacles"] if o["shape"] == "box" and min(o["min"]) >= 0.0 and max(o["max"]) <= 1.0]
print("export BOXES=" + shlex.quote(";".join(",".join(repr(v) for v in o["min"][:2] + o["max"][:2]) for o in boxes)))
print(f"export HALF={h[0]!r}")
print("export START=" + ",".join(repr(v) for v in scene["query"]["start"]))
print("export GOAL=" + ",".join(repr(v) for v in scene["query"]["goal"]))
