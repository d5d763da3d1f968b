"""MotionBenchMaker problems: a MoveIt PlanningScene YAML and a MotionPlanRequest YAML.

:func:`load` reads one problem from its two files. For the robots of the MotionBenchMaker
data set (a folder per robot holding ``<name>.urdf``, ``<name>.srdf``,
``<name>_spherized.urdf`` and ``problems.tar.bz2``), :func:`robot` loads the arm with the
planning group VAMP plans for, and :func:`problems` reads problems straight out of the
archive (no unpacking on disk). :func:`find_data` finds the data folder.
"""

import functools
import os
import tarfile
from pathlib import Path
from typing import Iterator, NamedTuple

from ._cfree import mbm_load as _mbm_load
from ._cfree import mbm_load_text as _mbm_load_text

__all__ = ["GROUPS", "RANGES", "SETS", "Problem", "find_data", "load", "problems", "robot"]

#: The problem sets of MotionBenchMaker, in the order VAMP's evaluation runs them.
SETS = ("table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall", "bookshelf_thin", "cage")
#: The planning group of each robot (its SRDF's name for the arm VAMP plans for).
GROUPS = {"panda": "panda_arm", "ur5": "manipulator", "fetch": "arm_with_torso"}
#: VAMP's RRT-Connect range for each robot (radians, L2 in joint space).
RANGES = {"panda": 1.0, "ur5": 1.5, "fetch": 1.0}


class Problem(NamedTuple):
    """One MotionBenchMaker problem, loaded for a robot."""

    set: str
    index: int
    world: object
    start: object
    goal: object


def load(scene, request, robot):
    """Reads one problem for ``robot`` (a :class:`cfree.Robot`).

    Returns ``(world, start, goal)``: the scene's obstacles as a :class:`cfree.Environment`
    (boxes, exact cylinders, spheres) and the request's start and goal in the order of
    ``robot.joint_names``. The request's start state also sets the robot's joints outside
    the planning group (the fingers). Errors name the file and the joint or field.
    """
    return _mbm_load(str(scene), str(request), robot)


def find_data(start=None):
    """The MotionBenchMaker robot data folder, or ``None``.

    Looked for in this order: ``$CFREE_ROBOT_DATA``; then ``shared/data/robots`` in
    ``start`` (default: the working directory) or any folder above it; then the same above
    this package. A folder counts when it holds ``panda/panda.urdf``.
    """
    env = os.environ.get("CFREE_ROBOT_DATA")
    if env:
        return Path(env) if (Path(env) / "panda" / "panda.urdf").exists() else None
    here = Path(start) if start is not None else Path.cwd()
    for base in (here.resolve(), Path(__file__).resolve()):
        for up in (base, *base.parents):
            d = up / "shared" / "data" / "robots"
            if (d / "panda" / "panda.urdf").exists():
                return d
    return None


def _folder(name, data):
    if name not in GROUPS:
        raise ValueError(f"robot: {name!r} is not a MotionBenchMaker robot (one of {', '.join(GROUPS)})")
    base = Path(data) if data is not None else find_data()
    if base is None:
        raise FileNotFoundError("robot data: no shared/data/robots found; set CFREE_ROBOT_DATA or pass data=")
    return base / name


#: The data set's robot name for each URDF's ``<robot name>`` that differs from it.
_URDF_NAMES = {"ur5_robotiq85": "ur5"}


def robot(name, data=None):
    """The MotionBenchMaker robot ``name`` (``"panda"``, ``"ur5"`` or ``"fetch"``) as a
    :class:`cfree.Robot`: its URDF, SRDF, sphere model and the planning group of
    :data:`GROUPS`. ``data`` is the data folder (default: :func:`find_data`)."""
    return _robot(name, data)


def _robot(name, data):
    from . import Robot

    d = _folder(name, data)
    return Robot.from_urdf(
        d / f"{name}.urdf", srdf=d / f"{name}.srdf", group=GROUPS[name], spheres=d / f"{name}_spherized.urdf"
    )


@functools.lru_cache(maxsize=3)
def _archive(path, _mtime, name):
    """Every problem file's text in a robot's archive, by (set, number, kind): read once
    (sequentially, the archive is bzip2) and kept for the next call."""
    texts = {}
    with tarfile.open(path, "r:bz2") as tar:
        for member in tar:
            parts = member.name.split("/")
            if len(parts) != 3 or not member.isfile() or not parts[2].endswith(".yaml"):
                continue
            folder, stem = parts[1], parts[2][:-5]
            if not folder.endswith("_" + name):
                continue
            kind, number = stem.rstrip("0123456789"), stem[len(stem.rstrip("0123456789")) :]
            if kind in ("scene", "request") and number:
                texts[(folder[: -len(name) - 1], int(number), kind)] = (member.name, tar.extractfile(member).read().decode())
    return texts


def problems(robot, name=None, data=None, sets=None, indices=None) -> Iterator[Problem]:
    """The problems of a MotionBenchMaker robot, read out of its ``problems.tar.bz2``.

    ``robot`` is a :class:`cfree.Robot` (its held joints are set from each request's start,
    as :func:`load` does) or a robot name, then loaded with :func:`robot`; ``name`` is the
    data set's name for it when ``robot`` is a Robot (default: from ``robot.name``).
    ``sets`` limits the sets (default :data:`SETS`), ``indices`` the problem numbers
    (1-based, as the files are named). Yields :class:`Problem` in set order, then number.
    The archive is read once (about 0.6 s a robot) and its text kept for later calls.
    """
    if isinstance(robot, str):
        name = robot
    elif name is None:
        name = _URDF_NAMES.get(robot.name, robot.name)
    chosen = tuple(sets) if sets is not None else SETS
    unknown = [s for s in chosen if s not in SETS]
    if unknown:
        raise ValueError(f"sets: {unknown[0]!r} is not a MotionBenchMaker set (one of {', '.join(SETS)})")
    wanted = None if indices is None else {int(i) for i in indices}
    archive = _folder(name, data) / "problems.tar.bz2"
    if not archive.exists():
        raise FileNotFoundError(f"problems: {archive} does not exist")
    if isinstance(robot, str):
        robot = _robot(name, data)
    texts = {
        k: v
        for k, v in _archive(str(archive.resolve()), archive.stat().st_mtime_ns, name).items()
        if k[0] in chosen and (wanted is None or k[1] in wanted)
    }
    keys = sorted({(s, i) for s, i, _ in texts}, key=lambda k: (chosen.index(k[0]), k[1]))
    for s, i in keys:
        if (s, i, "scene") not in texts or (s, i, "request") not in texts:
            raise ValueError(f"{archive}: problem {s} {i} lacks its scene or request file")
        (sn, st), (rn, rt) = texts[(s, i, "scene")], texts[(s, i, "request")]
        world, start, goal = _mbm_load_text(st, rt, robot, f"{archive}:{sn}", f"{archive}:{rn}")
        yield Problem(s, i, world, start, goal)
