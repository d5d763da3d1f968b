"""Robot arms: forward kinematics exact against Pinocchio (1e-12) on random configurations of
the Panda, UR5 and Fetch; validity and MotionBenchMaker loading from Python. Needs the robot
data in ../shared/data/robots (skipped without it) and, for the oracle, `pin`."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

import cfree


DATA = cfree.mbm.find_data(Path(__file__).parent)
needs_data = pytest.mark.skipif(DATA is None, reason="no shared/data/robots beside the repository")
ROBOTS = [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")]


def load(name, group=None, srdf=True):
    d = DATA / name
    return cfree.Robot.from_urdf(
        d / f"{name}.urdf",
        srdf=(d / f"{name}.srdf") if srdf else None,
        group=group,
        spheres=d / f"{name}_spherized.urdf",
    )


@needs_data
@pytest.mark.parametrize("name", [r for r, _ in ROBOTS])
def test_fk_matches_pinocchio(name):
    pin = pytest.importorskip("pinocchio")
    robot = load(name, srdf=False)  # every joint variable
    model = pin.buildModelFromUrdf(str(DATA / name / f"{name}.urdf"))
    data = model.createData()
    rng = np.random.default_rng(12)
    lo, hi = robot.lower, robot.upper
    qs = lo + (hi - lo) * rng.random((200, robot.dim))
    poses = robot.fk(qs)
    assert poses.shape == (200, len(robot.link_names), 4, 4)
    frames = [model.getFrameId(n) for n in robot.link_names]
    assert all(f < model.nframes for f in frames)
    for q, ours in zip(qs, poses):
        qp = pin.neutral(model)
        for jn, v in zip(robot.joint_names, q):
            qp[model.joints[model.getJointId(jn)].idx_q] = v
        pin.framesForwardKinematics(model, data, qp)
        for f, p in zip(frames, ours):
            np.testing.assert_allclose(p, data.oMf[f].homogeneous, rtol=0, atol=1e-12)
    one = robot.fk(qs[0])
    assert one.shape == (len(robot.link_names), 4, 4)
    np.testing.assert_array_equal(one, poses[0])


@needs_data
@pytest.mark.parametrize("name,group", ROBOTS)
def test_groups_and_validity(name, group):
    robot = load(name, group)
    assert robot.dim == {"panda": 7, "ur5": 6, "fetch": 8}[name]
    rng = np.random.default_rng(3)
    qs = robot.lower + (robot.upper - robot.lower) * rng.random((300, robot.dim))
    batch = robot.is_valid(qs)
    assert batch.dtype == np.bool_ and batch.shape == (300,)
    assert [robot.is_valid(q) for q in qs[:20]] == list(batch[:20])
    assert 0 < batch.sum() < 300  # random arm poses are sometimes in self-collision


@needs_data
def test_bad_input_raises_named_errors():
    with pytest.raises(ValueError, match="nowhere.urdf"):
        cfree.Robot.from_urdf("/nowhere.urdf")
    with pytest.raises(ValueError, match="no_group"):
        load("panda", "no_group")
    robot = load("panda", "panda_arm")
    with pytest.raises(ValueError, match="shape"):
        robot.fk(np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        robot.fk(np.full(7, np.nan))
    assert robot.is_valid(np.full(7, np.nan)) is False


@needs_data
@pytest.mark.parametrize("name", [r for r, _ in ROBOTS])
def test_mbm_problems_reads_every_problem(name):
    robot = cfree.mbm.robot(name, DATA)
    assert robot.name in (name, "ur5_robotiq85") and robot.dim == (8 if name == "fetch" else 6 if name == "ur5" else 7)
    got = list(cfree.mbm.problems(robot, data=DATA))
    assert len(got) == 700 and [p.set for p in got[::100]] == list(cfree.mbm.SETS)
    assert [p.index for p in got[:3]] == [1, 2, 3] and got[-1].index == 100
    for p in got[::50]:
        assert p.start.shape == p.goal.shape == (robot.dim,) and len(p.world) > 0
    # By name, one set, some numbers: the same problems as the full read's.
    some = list(cfree.mbm.problems(name, data=DATA, sets=["cage"], indices=[2, 7]))
    assert [(p.set, p.index) for p in some] == [("cage", 2), ("cage", 7)]
    full = {(p.set, p.index): p for p in got}
    for p in some:
        assert np.array_equal(p.start, full[("cage", p.index)].start)
        assert np.array_equal(p.goal, full[("cage", p.index)].goal)
    with pytest.raises(ValueError, match="sets: 'shelf'"):
        next(cfree.mbm.problems(robot, data=DATA, sets=["shelf"]))
    with pytest.raises(ValueError, match="robot: 'kuka'"):
        cfree.mbm.robot("kuka", DATA)


def test_find_data_reads_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("CFREE_ROBOT_DATA", str(tmp_path))
    assert cfree.mbm.find_data() is None  # no panda/panda.urdf there
    (tmp_path / "panda").mkdir()
    (tmp_path / "panda" / "panda.urdf").write_text("<robot name='panda'/>")
    assert cfree.mbm.find_data() == tmp_path
    with pytest.raises(FileNotFoundError, match="problems.tar.bz2"):
        next(cfree.mbm.problems("panda"))


@needs_data
def test_mbm_load(tmp_path):
    subprocess.run(["tar", "xjf", str(DATA / "panda" / "problems.tar.bz2"), "-C", str(tmp_path)], check=True)
    robot = load("panda", "panda_arm")
    d = tmp_path / "problems" / "box_panda"
    world, start, goal = cfree.mbm.load(d / "scene0001.yaml", d / "request0001.yaml", robot)
    assert len(world) > 0 and start.shape == (7,) and goal.shape == (7,)
    assert robot.is_valid(start, world) and robot.is_valid(goal, world)
    # The straight line from start to goal passes through the box's walls.
    line = start + np.linspace(0, 1, 200)[:, None] * (goal - start)
    assert not robot.is_valid(line, world).all()
    with pytest.raises(ValueError, match="scene9999"):
        cfree.mbm.load(d / "scene9999.yaml", d / "request0001.yaml", robot)
