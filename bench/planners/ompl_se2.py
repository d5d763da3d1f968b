"""OMPL's side of the SE(2) scene comparisons (`vs_ompl.py`, `optimal_vs_ompl.py`): a
shipped cfree scene as an OMPL SimpleSetup (SE2StateSpace over the scene's bounds, the
scene's own validity function and resolution, its start and goal, the path-length objective
with `threshold`, OMPL's RNG seeded with seed + 1), with the planner set up."""

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou


def setup(scene, toml, planner_class, seed, threshold):
    """The SimpleSetup, ready to `solve`."""
    space = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    lo, hi = toml["space"]["lower"], toml["space"]["upper"]
    for i in range(2):
        b.setLow(i, float(lo[i]))
        b.setHigh(i, float(hi[i]))
    space.setBounds(b)
    si = ob.SpaceInformation(space)
    is_valid = scene.is_valid
    si.setStateValidityChecker(lambda s: bool(is_valid([s.getX(), s.getY(), s.getYaw()])))
    si.setStateValidityCheckingResolution(float(scene.planner["resolution"]))
    si.setup()
    ss = og.SimpleSetup(si)
    st, gl = space.allocState(), space.allocState()
    for s, q in ((st, scene.start), (gl, scene.goal)):
        s.setX(q[0])
        s.setY(q[1])
        s.setYaw(q[2])
    ss.setStartAndGoalStates(st, gl)
    obj = ob.PathLengthOptimizationObjective(si)
    if threshold is not None:
        obj.setCostThreshold(ob.Cost(threshold))
    ss.setOptimizationObjective(obj)
    ou.RNG.setSeed(seed + 1)
    ss.setPlanner(planner_class(si))
    ss.setup()
    return ss
