"""cfree — fast, trustworthy sampling-based motion planning (Rust core, numpy in and out).

Spaces: RealVector, SO2, SO3, SE2, SE3, Compound.
Sampling: halton, hammersley, sobol, Rng, dispersion, largest_empty_ball, discrepancy.
Nearest neighbours: Linear, KDTree, GNAT.
Collision (3D): Sphere, Capsule (axis z), Cylinder (axis z), Box, ConvexHull, Prism (a
polygon extruded along z), Triangle, Mesh (arrays or Mesh.load(path) for STL/OBJ,
solid=True for closed meshes) — poses as 4×4 matrices, 7-vectors [x, y, z, qx, qy, qz, qw]
or (position, quaternion).
Collision (2D): Circle, Rectangle, Polygon (simple, convex or not), Capsule2D (axis x),
Segment2D — poses as (x, y, θ) or 3×3 matrices.
Both: intersects, distance, contact / contacts (→ Contact: points, normal from A to B,
depth, features = triangle ids), closest_points (→ ClosestPoints); World(obstacles) with
is_free(robot, poses) vectorised over (n, 7) SE(3) or (n, 3) SE(2) poses.
Car paths: Dubins, ReedsShepp (spaces); dubins, reeds_shepp → CarPath.
Planning: Scene.load(path); plan(scene, planner=..., ...) or plan(space=..., start=...,
goal=..., is_valid=callable) → PlanResult. Drawing: cfree.plot (needs matplotlib).
Robot arms: Robot.from_urdf(path, srdf=None, group=None, spheres=None) with batched fk(q)
(n, links, 4, 4) and is_valid(q, world); cfree.mbm.load(scene, request, robot) → (world,
start, goal) for MotionBenchMaker problems; plan(robot=..., world=..., start=..., goal=...)
plans in the arm's joint space (Planner(robot=..., world=...) too).
Kinodynamics: cfree.kino (systems, integrators, OdeSimulator, RapierSim, the simulator
protocol, control-based RRT / EST, replay); cfree.mujoco.MujocoSimulator (needs mujoco).

Every configuration argument takes one configuration (shape (dim,)) or the rows of an
(n, dim) array; bad input raises ValueError/TypeError naming the argument and the value.
"""

from ._cfree import (  # noqa: F401
    CarPath,
    Path,
    Dubins,
    PlanResult,
    Planner,
    ReedsShepp,
    Scene,
    dubins,
    plan,
    reeds_shepp,
    GNAT,
    Box,
    Capsule,
    Cylinder,
    ConvexHull,
    ClosestPoints,
    Contact,
    Mesh,
    Polygon,
    Prism,
    Triangle,
    Shape2D,
    Circle,
    Rectangle,
    Capsule2D,
    Segment2D,
    closest_points,
    contact,
    contacts,
    Shape,
    Sphere,
    World,
    Robot,
    Environment,
    distance,
    intersects,
    SE2,
    SE3,
    SO2,
    SO3,
    Compound,
    KDTree,
    Linear,
    RealVector,
    Rng,
    Space,
    __version__,
    discrepancy,
    dispersion,
    halton,
    hammersley,
    largest_empty_ball,
    sobol,
)

__all__ = [
    "Path",
    "Space",
    "RealVector",
    "SO2",
    "SO3",
    "SE2",
    "SE3",
    "Compound",
    "Rng",
    "halton",
    "hammersley",
    "sobol",
    "dispersion",
    "largest_empty_ball",
    "discrepancy",
    "Linear",
    "KDTree",
    "GNAT",
    "Shape",
    "Sphere",
    "Capsule",
    "Box",
    "Cylinder",
    "ConvexHull",
    "Prism",
    "Triangle",
    "Shape2D",
    "Circle",
    "Rectangle",
    "Polygon",
    "Capsule2D",
    "Segment2D",
    "Mesh",
    "intersects",
    "distance",
    "contact",
    "contacts",
    "closest_points",
    "Contact",
    "ClosestPoints",
    "World",
    "Dubins",
    "ReedsShepp",
    "CarPath",
    "dubins",
    "reeds_shepp",
    "Scene",
    "plan",
    "PlanResult",
    "Planner",
    "Robot",
    "Environment",
]

from . import kino  # noqa: E402,F401
from . import mbm  # noqa: E402,F401
