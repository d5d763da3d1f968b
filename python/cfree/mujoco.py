"""A MuJoCo model behind cfree's simulator protocol (``pip install mujoco``).

``MujocoSimulator(model, data=None, observe=None)``: ``save``/``restore`` use
``mj_getState``/``mj_setState`` with the full integration state (time, qpos, qvel, act,
warm-start accelerations, controls, mocap, plugin state — ``mjSTATE_INTEGRATION``), so a
restored simulation continues bit for bit; ``apply(u)`` writes ``data.ctrl``; ``step(dt)``
takes round(dt / timestep) ``mj_step`` calls (at least one); ``state()`` returns
``observe(model, data)`` or, by default, ``qpos`` then ``qvel``.

    import mujoco, cfree
    from cfree.mujoco import MujocoSimulator
    m = mujoco.MjModel.from_xml_string(XML)
    sim = MujocoSimulator(m)
    r = cfree.kino.plan(sim, sim.state(), goal, 0.1, space=cfree.RealVector(lo, hi),
                        control_bounds=(m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1]))
"""

import numpy as np

try:
    import mujoco
except ImportError as e:  # pragma: no cover - exercised only without mujoco
    raise ImportError("cfree.mujoco needs MuJoCo: pip install mujoco") from e


class MujocoSimulator:
    """The simulator protocol (save, restore, apply, step, state) over an MjModel."""

    def __init__(self, model, data=None, observe=None):
        self.model = model
        self.data = data if data is not None else mujoco.MjData(model)
        self.observe = observe
        self._spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self._size = mujoco.mj_stateSize(model, self._spec)
        mujoco.mj_forward(self.model, self.data)

    def save(self):
        s = np.empty(self._size)
        mujoco.mj_getState(self.model, self.data, s, self._spec)
        return s

    def restore(self, saved):
        saved = np.asarray(saved, dtype=np.float64)
        if saved.shape != (self._size,):
            raise ValueError(f"saved: expected {self._size} values, got shape {saved.shape}")
        mujoco.mj_setState(self.model, self.data, saved, self._spec)

    def apply(self, u):
        u = np.asarray(u, dtype=np.float64)
        if u.shape != (self.model.nu,):
            raise ValueError(f"u: expected {self.model.nu} controls, got shape {u.shape}")
        self.data.ctrl[:] = u

    def step(self, dt):
        if not (dt > 0 and np.isfinite(dt)):
            raise ValueError(f"dt: must be finite and > 0 (got {dt})")
        for _ in range(max(1, int(round(dt / self.model.opt.timestep)))):
            mujoco.mj_step(self.model, self.data)

    def state(self):
        if self.observe is not None:
            return np.asarray(self.observe(self.model, self.data), dtype=np.float64)
        return np.concatenate([self.data.qpos, self.data.qvel])
