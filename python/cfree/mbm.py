"""MotionBenchMaker problems: a MoveIt PlanningScene YAML and a MotionPlanRequest YAML."""

from ._cfree import mbm_load as _mbm_load

__all__ = ["load"]


def load(scene, request, robot):
    """Reads one problem for ``robot`` (a :class:`cfree.Robot`).

    Returns ``(world, start, goal)``: the scene's obstacles as a :class:`cfree.Environment`
    (boxes, exact cylinders, spheres) and the request's start and goal in the order of
    ``robot.joint_names``. The request's start state also sets the robot's joints outside
    the planning group (the fingers). Errors name the file and the joint or field.
    """
    return _mbm_load(str(scene), str(request), robot)
