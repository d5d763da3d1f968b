"""cfree.kino from Python: systems and integrators, simulators with save/restore, control-based
RRT / EST, replay, Rapier contacts, the simulator protocol (a Python class and MuJoCo)."""

import numpy as np
import pytest

import cfree
import cfree.kino as kino


def car():
    return kino.Car([0.0, 0.0], [10.0, 10.0], speed=(0.0, 1.0), max_steer=0.6, wheelbase=0.5)


def free(x):
    return not ((3.0 < x[0] < 3.5 and x[1] < 6.0) or (6.5 < x[0] < 7.0 and x[1] > 4.0))


def test_integrators_converge_at_their_order():
    # Unicycle on a circle, v = ω = 1: after π s at (0, 2); Euler is first order, RK4 fourth.
    u = kino.Unicycle([-5.0, -5.0], [5.0, 5.0], speed=(-1.0, 1.0), turn_rate=1.0)
    for method, order in [("euler", 1), ("midpoint", 2), ("rk4", 4)]:
        errs = []
        for h in [0.02, 0.01]:
            x = u.integrate([0.0, 0.0, 0.0], [1.0, 1.0], np.pi, h=h, integrator=method)[-1]
            errs.append(np.hypot(x[0], x[1] - 2.0))
        assert abs(np.log2(errs[0] / errs[1]) - order) < 0.2, (method, errs)


def test_systems_have_spaces_controls_and_derivatives():
    c = car()
    assert c.name == "car" and c.state_space.dim == 3
    assert c.control_lower == [0.0, -0.6] and c.control_upper == [1.0, 0.6]
    dx = c.derivative([1.0, 1.0, 0.0], [1.0, 0.3])
    assert np.allclose(dx, [1.0, 0.0, np.tan(0.3) / 0.5])
    assert kino.SecondOrderCar([0, 0], [10, 10]).state_space.dim == 5
    assert kino.DoubleIntegrator([0, 0, 0], [1, 1, 1]).state_space.dim == 6
    assert kino.Pendulum().state_space.dim == 2
    with pytest.raises(ValueError, match="control"):
        c.derivative([1.0, 1.0, 0.0], [2.0, 0.0])
    with pytest.raises(ValueError, match="max steer"):
        kino.Car([0, 0], [1, 1], max_steer=3.0)
    with pytest.raises(ValueError, match="integrator"):
        c.integrate([1.0, 1.0, 0.0], [1.0, 0.0], 1.0, integrator="leapfrog")


def test_ode_simulator_restores_bit_for_bit_and_rejects_bad_input():
    sim = kino.OdeSimulator(car(), [1.0, 1.0, 0.0], integrator="rk4", h=0.02)
    s = sim.save()
    sim.apply([1.0, 0.2])
    sim.step(1.0)
    a = sim.state()
    sim.restore(s)
    sim.apply([1.0, 0.2])
    sim.step(1.0)
    assert sim.state() == a
    with pytest.raises(ValueError, match="control"):
        sim.apply([1.0, 1.0])
    with pytest.raises(ValueError, match="time step"):
        sim.step(-0.1)
    with pytest.raises(ValueError):
        sim.restore([np.nan, 0.0, 0.0])


@pytest.mark.parametrize("planner", ["rrt", "est"])
def test_control_planners_solve_the_car_and_replay(planner):
    sim = kino.OdeSimulator(car(), [1.0, 1.0, 0.0])
    r = kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5, goal_coords=[0, 1], is_valid=free,
                  planner=planner, seed=3)
    assert r.solved and r.planner == planner
    assert np.hypot(*(r.states[-1][:2] - [9.0, 9.0])) <= 0.5
    assert all(free(x) for x in r.trajectory)
    assert r.controls.shape == (len(r.durations), 2) and r.states.shape == (len(r.durations) + 1, 3)
    assert np.array_equal(kino.replay(sim, r), r.states[1:])
    again = kino.plan(kino.OdeSimulator(car(), [1.0, 1.0, 0.0]), [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5,
                      goal_coords=[0, 1], is_valid=free, planner=planner, seed=3)
    assert np.array_equal(again.states, r.states), "same seed, same plan"
    assert r.tree["states"].shape[0] == r.stats["vertices"] and r.tree["parents"][0] == -1


def test_planner_errors_are_clear():
    sim = kino.OdeSimulator(car(), [1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="kinodynamic planner"):
        kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5, planner="kpiece")
    with pytest.raises(ValueError, match="goal tolerance"):
        kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.0)
    with pytest.raises(ValueError, match="simulator state"):
        kino.plan(sim, [2.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5)
    with pytest.raises(TypeError, match="callable"):
        kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5, is_valid=3)

    def boom(x):
        raise RuntimeError("checker broke")

    with pytest.raises(RuntimeError, match="checker broke"):
        kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5, is_valid=boom)


def test_rapier_push_box_plans_replays_and_reports_contacts():
    sim = kino.RapierSim.push_box([2.0, 5.0], [4.0, 5.0])
    start = sim.state()
    goal = list(start)
    goal[3:5] = [7.0, 7.0]
    r = kino.plan(sim, start, goal, 0.5, goal_coords=[3, 4], step=0.25, max_steps=4, goal_bias=0.2, seed=2,
                  max_iterations=3000)
    assert r.solved
    assert np.array_equal(kino.replay(sim, r), r.states[1:])
    sim = kino.RapierSim.push_box([2.0, 5.0], [4.0, 5.0])
    sim.apply([1.5, 0.0])
    sim.step(1.0)  # pushing the box
    kinds = {c["kind"] for c in sim.contacts(0.01)}
    assert kinds and kinds <= {"separating", "resting", "colliding"}
    with pytest.raises(ValueError, match="control"):
        sim.apply([5.0, 0.0])


def test_rapier_3d_push_box_plans_and_replays():
    sim = kino.RapierSim3D.push_box([2.0, 5.0], [4.0, 5.0])
    start = sim.state()
    goal = list(start)
    goal[3:5] = [5.5, 6.0]
    r = kino.plan(sim, start, goal, 0.5, goal_coords=[3, 4], step=0.25, max_steps=4, goal_bias=0.2, seed=2)
    assert r.solved
    assert np.array_equal(kino.replay(sim, r), r.states[1:])
    assert abs(r.states[-1][5] - 0.4) < 0.05, "the box stays on the floor"


class PointMass:
    """A 1-D point mass in pure Python, x'' = u, Euler at 0.01 s: the simulator protocol."""

    def __init__(self):
        self.x = np.zeros(2)
        self.u = 0.0
        self.calls = 0

    def save(self):
        return self.x.copy()

    def restore(self, s):
        self.x = np.array(s)

    def apply(self, u):
        self.u = float(u[0])

    def step(self, dt):
        self.calls += 1
        for _ in range(int(round(dt / 0.01))):
            self.x = self.x + 0.01 * np.array([self.x[1], self.u])

    def state(self):
        return self.x


def test_a_python_class_is_a_simulator():
    sim = PointMass()
    space = cfree.RealVector([-5.0, -3.0], [5.0, 3.0])
    r = kino.plan(sim, [0.0, 0.0], [3.0, 0.0], 0.2, space=space, control_bounds=([-1.0], [1.0]), seed=1)
    assert r.solved and sim.calls > 0
    assert np.allclose(kino.replay(sim, r), r.states[1:], atol=0, rtol=0)
    with pytest.raises(ValueError, match="space"):
        kino.plan(sim, [0.0, 0.0], [3.0, 0.0], 0.2, control_bounds=([-1.0], [1.0]))
    with pytest.raises(TypeError, match="save"):
        kino.plan(object(), [0.0, 0.0], [3.0, 0.0], 0.2, space=space, control_bounds=([-1.0], [1.0]))

    class Broken(PointMass):
        def step(self, dt):
            raise RuntimeError("physics exploded")

    with pytest.raises(RuntimeError, match="physics exploded"):
        kino.plan(Broken(), [0.0, 0.0], [3.0, 0.0], 0.2, space=space, control_bounds=([-1.0], [1.0]))


def test_mujoco_adapter_plans_a_swing_up_that_replays():
    mujoco = pytest.importorskip("mujoco")
    from cfree.mujoco import MujocoSimulator

    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).parents[1] / "examples" / "mujoco_pendulum.py"
    spec = importlib.util.spec_from_file_location("mujoco_pendulum", path)
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    model = mujoco.MjModel.from_xml_string(ex.XML)
    sim = MujocoSimulator(model, observe=lambda m, d: [ex.wrap(d.qpos[0]), d.qvel[0]])
    saved = sim.save()
    sim.apply([1.0])
    sim.step(0.5)
    a = sim.state()
    sim.restore(saved)
    sim.apply([1.0])
    sim.step(0.5)
    assert np.array_equal(sim.state(), a), "mj_setState restores bit for bit"
    sim.restore(saved)
    space = cfree.Compound([(cfree.SO2(), 1.0), (cfree.RealVector([-10.0], [10.0]), 0.3)])
    r = kino.plan(sim, sim.state(), [np.pi, 0.0], 0.3, space=space, control_bounds=([-1.5], [1.5]),
                  step=0.1, max_steps=5, controls=2, seed=1)
    assert r.solved
    assert np.array_equal(kino.replay(sim, r), r.states[1:])
    with pytest.raises(ValueError, match="controls"):
        sim.apply([1.0, 2.0])


def test_ctrl_c_stops_a_kinodynamic_plan():
    import _thread
    import threading
    import time

    import signal

    sim = kino.OdeSimulator(car(), [1.0, 1.0, 0.0])
    # Python's own SIGINT handler: `interrupt_main` does nothing under one another library
    # left installed.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    t0 = time.perf_counter()
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        # An unreachable goal (only x < 5 is valid): runs for 60 s unless stopped.
        kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.01, goal_coords=[0, 1],
                  is_valid=lambda x: x[0] < 5.0, time_limit=60.0, max_iterations=10**9)
    timer.join()
    assert time.perf_counter() - t0 < 20.0


def sst_plan(sim=None, **kw):
    sim = sim or kino.OdeSimulator(car(), [1.0, 1.0, 0.0])
    opts = dict(goal_coords=[0, 1], is_valid=free, planner="sst", seed=2, controls=1,
                max_iterations=8000, time_limit=60.0)
    opts.update(kw)
    return kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5, **opts)


def test_sst_solves_the_car_improves_its_cost_and_repropagates():
    sim = kino.OdeSimulator(car(), [1.0, 1.0, 0.0])
    r = sst_plan(sim)
    assert r.solved and r.planner == "sst" and "sst" in kino.PLANNERS
    assert r.cost == pytest.approx(r.duration) and r.best_costs[-1][2] == r.cost
    costs = [c for (_, _, c) in r.best_costs]
    assert all(b < a for a, b in zip(costs, costs[1:])), costs
    # Re-propagate the controls from the start, checking every step.
    check = kino.OdeSimulator(car(), [1.0, 1.0, 0.0])
    for u, d in zip(r.controls, r.durations):
        check.apply(u)
        for _ in range(round(d / 0.1)):
            check.step(0.1)
            assert free(check.state())
    assert np.hypot(check.state()[0] - 9.0, check.state()[1] - 9.0) <= 0.5
    assert np.array_equal(kino.replay(sim, r), r.states[1:])
    # Same seed, same answer; more iterations, no worse.
    again = sst_plan()
    assert np.array_equal(again.states, r.states)
    assert [c[1:] for c in again.best_costs] == [c[1:] for c in r.best_costs]
    longer = sst_plan(max_iterations=16000)
    assert longer.cost <= r.cost
    # The length objective: the summed state distances.
    space = car().state_space
    r = sst_plan(objective="length")
    assert r.cost == pytest.approx(sum(space.distance(a, b) for a, b in zip(r.states, r.states[1:])))


def test_sst_stops_at_the_threshold_and_the_time_limit():
    r = sst_plan(cost_threshold=1e9, max_iterations=50000)
    assert r.solved and r.threshold_met and len(r.best_costs) == 1
    r = sst_plan(time_limit=0.2, max_iterations=10**9)
    assert r.time < 0.2 + 2.0


def test_sst_options_are_validated_by_name():
    with pytest.raises(ValueError, match="selection radius.*-1"):
        sst_plan(selection_radius=-1.0)
    with pytest.raises(ValueError, match="pruning radius.*nan|pruning radius.*NaN"):
        sst_plan(pruning_radius=float("nan"))
    with pytest.raises(ValueError, match="selection radius.*sst option|selection radius.*SST option"):
        sst_plan(planner="rrt", selection_radius=0.3)
    with pytest.raises(ValueError, match="restore"):
        sst_plan(restore=False)
    with pytest.raises(ValueError, match="contact tolerance"):
        sst_plan(contact_tolerance=1e-3)
    with pytest.raises(ValueError, match="range"):
        sst_plan(range=1.0)
    with pytest.raises(ValueError, match="objective.*clearance"):
        sst_plan(objective="clearance")
    coarse = sst_plan(pruning_radius=0.5, selection_radius=1.0, max_iterations=4000)
    fine = sst_plan(max_iterations=4000)
    assert coarse.stats["vertices"] < fine.stats["vertices"]
