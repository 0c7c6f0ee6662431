"""The cat in a task, stepped with raw ``mujoco``: the plant of every closed-loop run and GA evaluation.

:class:`FastCat` builds the task's model (:mod:`neurodsl.body.tasks`), binds a
:class:`~neurodsl.body.core.CatCore` to it and implements the plant contract
(:class:`~neurodsl.body.plant.Plant`); no dm_control in the loop.  The order of one physics step
is :mod:`neurodsl.body.core`'s.

Usage::

    cat = FastCat()                  # flat ground, bodies/cat.yaml
    idx = cat.sensor_index(["LH.hip.angle", "LH.foot.load"])
    s = np.empty(cat.n_sensors)
    cat.reset()
    for k in range(1000):
        cat.set_excitation(u)        # 24 motoneuron outputs in [0, 1]
        cat.step()
        cat.read_sensors(s)          # fills s in place
        feedback = s[idx]
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..core.errors import SpecError, did_you_mean
from .core import CatCore, fill_sensors  # noqa: F401  (fill_sensors: the generated lock-step imports it from here)
from .plant import LockstepBinding
from .sensors import Where
from .spec import BodySpec, load_body
from .tasks import make_task

__all__ = ["FastCat"]


class FastCat:
    """The cat in a task, stepped with raw ``mujoco`` (no dm_control in the loop).

    ``FastCat(body=None, task="flat", **task_params)``; ``body`` is a :class:`BodySpec`, a path or
    ``None`` (``bodies/cat.yaml``); ``task`` one of :data:`neurodsl.body.tasks.TASKS`, with that
    task's parameters (and ``drop``, ``posture``).
    """

    def __init__(
        self, body: BodySpec | str | None = None, task: str = "flat", *, check_every: int = 1, **task_params
    ):
        self.spec = body if isinstance(body, BodySpec) else load_body(body)
        self.task = make_task(task, self.spec, **task_params)
        root = self.task.root_entity.mjcf_model
        self.model = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
        # keep a diverged state for the error report instead of MuJoCo's silent reset to qpos0
        self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
        self.data = mujoco.MjData(self.model)
        self.core = CatCore(self.spec, self.model, release_time=self.task.release_time)
        self.muscles = self.core.muscles
        self.layout = self.core.layout
        self.check_every = max(1, int(check_every))
        self._since_check = 0
        self._step2, self._step1 = mujoco.mj_step2, mujoco.mj_step1
        self.reset()

    # ------------------------------------------------------------------ info
    @property
    def name(self) -> str:
        """The body spec's name."""
        return str(self.spec.name)

    @property
    def dt(self) -> float:
        """Physics timestep, s."""
        return float(self.model.opt.timestep)

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return float(self.data.time)

    @property
    def mass(self) -> float:
        """Total mass of the cat, kg."""
        b = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "cat/torso")
        return float(self.model.body_subtreemass[b])

    @property
    def muscle_names(self) -> list[str]:
        return list(self.muscles.names)

    @property
    def joint_names(self) -> list[str]:
        return list(self.layout.joints)

    @property
    def sensor_names(self) -> list[str]:
        return list(self.layout.names)

    @property
    def n_muscles(self) -> int:
        return self.muscles.n

    @property
    def excitation(self) -> np.ndarray:
        """The muscles' excitation buffer (written in place by compiled couplers)."""
        return self.muscles.u

    @property
    def n_sensors(self) -> int:
        return self.layout.n

    def muscle_index(self, names, where: Where = None) -> np.ndarray:
        """Indices of muscle names (``"LH.IP"``) in the excitation vector (for ``motors``)."""
        return self.muscles.index(names, where)

    def sensor_index(self, names, where: Where = None) -> np.ndarray:
        """Indices of sensor names in the flat vector (cached; located did-you-mean errors)."""
        return self.layout.resolve(names, where)

    # ------------------------------------------------------------------ loop
    def reset(
        self,
        seed: int | None = None,
        posture: dict[str, float] | None = None,
        activation: float = 0.0,
        noise: float = 0.0,
    ) -> None:
        """Back to the task's start.  ``posture``: joint name → angle (rad) overrides;
        ``noise``: std (rad) of random joint-angle perturbations drawn with ``seed``."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        qpos, qvel = self.task.initial_state(m)
        if posture:
            for name, val in posture.items():
                k = self.layout.joints.index(name) if name in self.layout.joints else -1
                if k < 0:
                    raise SpecError(f"unknown joint '{name}'" + did_you_mean(name, self.layout.joints))
                qpos[self.core.joint_qpos[k]] = float(val)
        if noise:
            rng = np.random.default_rng(seed)
            qpos[self.core.joint_qpos] += rng.normal(0.0, noise, len(self.core.joint_qpos))
        d.qpos[:] = qpos
        d.qvel[:] = qvel
        d.eq_active[:] = m.eq_active0
        self.core.reset(d, activation)
        self._since_check = 0

    def get_state(self) -> np.ndarray:
        """A snapshot (time, qpos, qvel, act, solver warm start, eq_active, muscle activation and
        excitation, pendulum release) for :meth:`set_state`, e.g. to start every GA evaluation from
        a settled posture; replaying from it is bit-identical."""
        d = self.data
        return np.concatenate(
            [
                [d.time],
                d.qpos,
                d.qvel,
                d.act,
                d.qacc_warmstart,
                d.eq_active.astype(float),
                self.muscles.act,
                self.muscles.u,
                [float(self.core.released)],
            ]
        )

    def set_state(self, state: np.ndarray) -> None:
        m, d = self.model, self.data
        sizes = [1, m.nq, m.nv, m.na, m.nv, m.neq, self.n_muscles, self.n_muscles, 1]
        if len(state) != sum(sizes):
            raise ValueError(f"state has {len(state)} values, this model needs {sum(sizes)}")
        parts = np.split(np.asarray(state, dtype=float), np.cumsum(sizes)[:-1])
        d.time = parts[0][0]
        d.qpos[:], d.qvel[:], d.act[:] = parts[1], parts[2], parts[3]
        d.eq_active[:] = parts[5].astype(np.uint8)
        self.muscles.act[:], self.muscles.u[:] = parts[6], parts[7]
        self.core.released = bool(parts[8][0])
        mujoco.mj_forward(m, d)
        d.qacc_warmstart[:] = parts[4]  # after mj_forward, which overwrites it
        self._since_check = 0

    def set_excitation(self, u) -> None:
        """Motoneuron outputs (24, flat muscle order) → muscle excitation (clipped to [0, 1])."""
        self.muscles.u[:] = u

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps with the current excitation."""
        m, d, pre, s2, s1 = self.model, self.data, self.core.pre_step, self._step2, self._step1
        for _ in range(n):
            pre(d)
            s2(m, d)
            s1(m, d)
        self._since_check += n
        if self._since_check >= self.check_every:
            self.core.check(d, d.time - self._since_check * m.opt.timestep)
            self._since_check = 0

    def read_sensors(self, out: np.ndarray | None = None) -> np.ndarray:
        """Fill ``out`` (length :attr:`n_sensors`) with the flat sensor vector; returns it."""
        if out is None:
            out = np.empty(self.layout.n)
        return self.core.read_sensors(self.data, out)

    def lockstep_binding(self) -> LockstepBinding:
        """The body's side of the compiled lock-step (:meth:`CatCore.lockstep_binding`)."""
        return self.core.lockstep_binding(self.data)

    def run(self, excitation, n_steps: int, record: bool = False):
        """Constant (24,) or per-step (n_steps, 24) excitation; optionally the sensor history."""
        ex = np.asarray(excitation, dtype=float)
        hist = np.empty((n_steps, self.layout.n)) if record else None
        for k in range(n_steps):
            self.set_excitation(ex if ex.ndim == 1 else ex[k])
            self.step()
            if record:
                self.read_sensors(hist[k])
        return hist
