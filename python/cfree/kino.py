"""Kinodynamic planning: systems ẋ = f(x, u), integrators, simulators that restart from saved
states, control-based RRT and EST, and SST (Stable Sparse RRT: anytime, asymptotically
near-optimal in the trajectory's duration or length).

Systems: Unicycle, Car, SecondOrderCar, DoubleIntegrator, Pendulum (each → System, with
``state_space``, ``control_lower``/``control_upper``, ``derivative(x, u)`` and
``integrate(x, u, duration, h, integrator)``; integrators "euler", "midpoint", "rk4").
Simulators: OdeSimulator(system, start, integrator, h); RapierSim.push_box(robot, box) and
RapierSim.hill(x) (Rapier 2D, with ``contacts(tol)``); RapierSim3D.push_box(robot, box)
(Rapier 3D); or any object of yours with the
simulator protocol below, e.g. ``cfree.mujoco.MujocoSimulator``.

The simulator protocol (what ``plan`` calls, exactly the lecture's loop: restore x_near,
apply u, simulate Δt, read x)::

    save() -> object          # a snapshot to restart from, bit for bit
    restore(saved) -> None
    apply(u: ndarray) -> None # hold control u for the following steps
    step(dt: float) -> None   # advance dt seconds
    state() -> sequence       # the state the planner measures (len = space.dim)

plan(simulator, start, goal, goal_tolerance, ...) → KinoResult with ``states``, ``controls``,
``durations``, ``trajectory``, ``cost``, ``best_costs``, ``stats``, ``tree``;
replay(simulator, result) runs the controls again from the saved start.

``planner="sst"`` keeps improving until ``time_limit`` / ``max_iterations`` or until the cost
(``objective="duration"``, the default, or ``"length"``, OMPL's path length over the tree's
states) is ≤ ``cost_threshold``; ``selection_radius`` (default 0.2) and ``pruning_radius``
(0.1) are OMPL's δ_BN and δ_s. RRT and EST return their first trajectory.
"""

from ._cfree import (  # noqa: F401
    KinoResult,
    OdeSimulator,
    RapierSim,
    RapierSim3D,
    RapierState,
    RapierState3D,
    System,
)
from ._cfree import car as Car  # noqa: F401
from ._cfree import double_integrator as DoubleIntegrator  # noqa: F401
from ._cfree import pendulum as Pendulum  # noqa: F401
from ._cfree import kino_plan as plan  # noqa: F401
from ._cfree import kino_replay as replay  # noqa: F401
from ._cfree import second_order_car as SecondOrderCar  # noqa: F401
from ._cfree import unicycle as Unicycle  # noqa: F401

INTEGRATORS = ("euler", "midpoint", "rk4")
PLANNERS = ("rrt", "est", "sst")
OBJECTIVES = ("duration", "length")

__all__ = [
    "Car",
    "DoubleIntegrator",
    "INTEGRATORS",
    "OBJECTIVES",
    "KinoResult",
    "OdeSimulator",
    "PLANNERS",
    "Pendulum",
    "RapierSim",
    "RapierSim3D",
    "RapierState",
    "RapierState3D",
    "SecondOrderCar",
    "System",
    "Unicycle",
    "plan",
    "replay",
]
