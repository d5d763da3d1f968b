"""Swing a MuJoCo pendulum up with cfree's control-based RRT through the simulator protocol.

    pip install mujoco .
    python python/examples/mujoco_pendulum.py [--png swing.png]

The motor (|τ| ≤ 1.5 N·m) is weaker than gravity's torque at the horizontal (2.45 N·m), so
the plan must pump energy by swinging back and forth. Every tree node stores MuJoCo's full
integration state (mj_getState), and the found controls replay to the same states.
"""

import argparse

import mujoco
import numpy as np

import cfree
import cfree.kino as kino
from cfree.mujoco import MujocoSimulator

XML = """
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <body name="pole" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.05"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.04" mass="1"/>
    </body>
  </worldbody>
  <actuator><motor joint="hinge" ctrlrange="-1.5 1.5" ctrllimited="true"/></actuator>
</mujoco>
"""


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--png", help="draw the phase portrait of the tree and the solution")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    model = mujoco.MjModel.from_xml_string(XML)
    sim = MujocoSimulator(model, observe=lambda m, d: [wrap(d.qpos[0]), d.qvel[0]])
    space = cfree.Compound([(cfree.SO2(), 1.0), (cfree.RealVector([-10.0], [10.0]), 0.3)])
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    r = kino.plan(sim, sim.state(), [np.pi, 0.0], 0.3, space=space, control_bounds=(lo, hi),
                  step=0.1, max_steps=5, controls=2, seed=a.seed, max_iterations=20000)
    print(f"MuJoCo pendulum swing-up: solved={r.solved} in {r.time * 1e3:.1f} ms, {len(r.durations)} controls, "
          f"{r.duration:.2f} s of motion, {r.stats['vertices']} vertices, {r.stats['steps']} steps")
    replayed = kino.replay(sim, r)
    print(f"replay from the saved start: max deviation {np.abs(replayed - r.states[1:]).max():.3g}")
    if a.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = r.tree
        fig, ax = plt.subplots(figsize=(6, 5))
        for i, p in enumerate(t["parents"]):
            if p >= 0:
                a0, a1 = t["states"][p], t["states"][i]
                if abs(a1[0] - a0[0]) < np.pi:
                    ax.plot([a0[0], a1[0]], [a0[1], a1[1]], color="#9bb8e0", lw=0.5)
        s = r.trajectory
        ax.plot(s[:, 0], s[:, 1], ".", color="red", ms=2)
        ax.set_xlabel("θ (rad)")
        ax.set_ylabel("ω (rad/s)")
        ax.set_title("MuJoCo pendulum: RRT tree and swing-up")
        fig.savefig(a.png, dpi=120)


if __name__ == "__main__":
    main()
