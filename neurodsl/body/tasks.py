"""The paper's six tasks as dm_control ``composer`` Tasks (each a standard ``dm_env`` environment).

=================  =========================================================================
task               what (parameters, defaults)
=================  =========================================================================
``suspended``      torso fixed in the air, legs swing free (``height`` 0.55 m)
``flat``           flat ground
``slope``          flat ground, then an uphill ramp (``angle`` 5 deg, ``start`` 0.5 m)
``step``           a box obstacle (``height`` 30 mm, ``width`` 500 mm, ``depth`` 600 mm,
                   ``start`` 0.5 m: its near edge, ahead of the torso origin)
``lateral_step``   a raised strip under the left feet (``height`` 10 mm, ``start`` 1.5 m,
                   ``length`` 20 m, ``side`` left|right)
``pendulum``       a bob (``mass`` 1.0 kg, radius 40 mm) on a 0.5 m massless string (a tendon
                   that may go slack), held with the string horizontal until ``release_time``
                   (1.0 s), hits the ``side`` front|right at
                   its lowest point ``at`` (default: just in front of the head / right of the
                   trunk of the standing cat)
=================  =========================================================================

Every task: the cat starts in its standing posture (joint angles 0, or ``posture``), dropped from
``drop`` (30 mm) above standing height; action = 24 muscle excitations in [0, 1] (flat-vector
order, :attr:`CatTask.muscle_names`); observation ``sensors`` = the flat sensor vector
(:mod:`neurodsl.body.sensors`); reward = forward velocity of the torso; no termination (use the
environment's ``time_limit``).  Each physics step the task computes the muscle forces from the
current tendon lengths and velocities and sets the tendon actuators (``before_substep``), exactly as
:class:`neurodsl.body.fastcat.FastCat` does — both give the same trajectory.

A task is a row of :data:`TASK_DEFAULTS` (its parameters and their defaults: the one list of task
names) and, if it has terrain, a builder in :data:`TERRAINS` (``builder(arena, params, spec)``
adds its geoms to the arena).  A new terrain is one function and two table entries.
"""

from __future__ import annotations

import math

import numpy as np
from dm_control import composer
from dm_control.composer.observation import observable
from dm_env import specs

from ..core.errors import SpecError, did_you_mean
from .builder import WORLD_CONAFFINITY, WORLD_CONTYPE, build_mjcf
from .core import CatCore
from .spec import BodySpec, load_body
from .support import add_harness
from .task_options import TASK_DEFAULTS, drop_m, task_options

__all__ = [
    "TASKS",
    "CatEntity",
    "CatArena",
    "CatTask",
    "make_task",
    "make_env",
    "TASK_DEFAULTS",
    "TERRAINS",
    "pendulum_target",
    "STRING_LENGTH",
]

TASKS = tuple(TASK_DEFAULTS)
STRING_LENGTH = 0.5
#: world geoms' friction; MuJoCo takes the larger of the two geoms', so the feet's own friction
#: (0.9 in the cat spec) is what a foot contact gets
WORLD_FRICTION = [0.5, 0.005, 0.0001]


class CatEntity(composer.Entity):
    """The cat built from a body spec (MJCF model name ``cat``: elements are ``cat/...``)."""

    def _build(self, spec: BodySpec):
        self.spec = spec
        self._mjcf_root = build_mjcf(spec, model_name="cat")

    @property
    def mjcf_model(self):
        return self._mjcf_root


class CatArena(composer.Arena):
    """Ground plane, lights, sky; terrain features are added by the task."""

    def _build(self, name="arena", physics=None):
        super()._build(name=name)
        r = self._mjcf_root
        r.compiler.angle = "radian"
        if physics is not None:
            r.option.timestep = physics.timestep_s
            r.option.integrator = physics.integrator
            r.option.gravity = [0, 0, -physics.gravity]
            r.option.iterations = physics.iterations
        r.visual.map.znear = 0.002
        r.visual.map.zfar = 30.0
        r.visual.headlight.ambient = [0.4, 0.4, 0.4]
        r.visual.headlight.diffuse = [0.6, 0.6, 0.6]
        r.asset.add(
            "texture",
            name="grid",
            type="2d",
            builtin="checker",
            width=512,
            height=512,
            rgb1=[0.78, 0.80, 0.82],
            rgb2=[0.62, 0.65, 0.68],
        )
        r.asset.add("material", name="grid", texture="grid", texrepeat=[40, 40], reflectance=0.0)
        r.asset.add(
            "texture",
            name="sky",
            type="skybox",
            builtin="gradient",
            rgb1=[0.55, 0.7, 0.9],
            rgb2=[1, 1, 1],
            width=256,
            height=256,
        )
        self.floor = r.worldbody.add(
            "geom",
            name="floor",
            type="plane",
            size=[20, 20, 0.1],
            material="grid",
            contype=WORLD_CONTYPE,
            conaffinity=WORLD_CONAFFINITY,
            friction=WORLD_FRICTION,
        )
        r.worldbody.add(
            "light",
            name="sun",
            pos=[0, 0, 3],
            dir=[0, 0, -1],
            directional=True,
            diffuse=[0.5, 0.5, 0.5],
            castshadow=False,
        )

    def add_box(self, name, center, half, euler=None, rgba=(0.55, 0.5, 0.45, 1)):
        kw = dict(
            name=name,
            type="box",
            pos=[float(c) for c in center],
            size=[float(h) for h in half],
            rgba=rgba,
            contype=WORLD_CONTYPE,
            conaffinity=WORLD_CONAFFINITY,
            friction=WORLD_FRICTION,
        )
        if euler is not None:
            kw["euler"] = [float(e) for e in euler]
        return self._mjcf_root.worldbody.add("geom", **kw)


class CatTask(composer.Task):
    """One of :data:`TASKS` for a body spec; see the module docstring for the parameters."""

    def __init__(
        self,
        kind: str = "flat",
        body: BodySpec | str | None = None,
        *,
        drop: float = 0.03,
        posture: dict[str, float] | None = None,
        control_timestep: float | None = None,
        **params,
    ):
        params = task_options(kind, {**params, "drop": drop, "posture": posture})  # names, types, ranges
        self.kind = kind
        self.params = params
        self.spec = body if isinstance(body, BodySpec) else load_body(body)
        self.drop = drop_m(drop)
        self.posture = dict(posture or {})
        self._arena = CatArena(physics=self.spec.physics)
        self._cat = CatEntity(self.spec)
        if kind == "suspended":
            frame = self._arena.attach(self._cat)
            frame.pos = [0, 0, float(self.params["height"])]
        else:
            self._arena.add_free_entity(self._cat)
        terrain = TERRAINS.get(kind)
        if terrain is not None:
            terrain(self._arena, self.params, self.spec)
        self.support_force = add_harness(self._arena, self._cat, self.spec, self.support)
        dt = self.spec.physics.timestep_s
        self.set_timesteps(control_timestep=control_timestep or dt, physics_timestep=dt)
        self._core = None
        self._sensors_obs = observable.Generic(self._observe_sensors)
        self._sensors_obs.enabled = True

    # ------------------------------------------------------------------ composer API
    @property
    def root_entity(self):
        return self._arena

    @property
    def cat(self) -> CatEntity:
        return self._cat

    @property
    def muscle_names(self) -> list[str]:
        return self.spec.muscle_names()

    def action_spec(self, physics):
        n = len(self.spec.muscle_names())
        return specs.BoundedArray((n,), np.float64, np.zeros(n), np.ones(n), name="excitation")

    @property
    def task_observables(self):
        return {"sensors": self._sensors_obs}

    def core(self, physics):
        ptr = physics.model.ptr
        if self._core is None or self._core.model is not ptr:
            self._core = CatCore(self.spec, ptr, release_time=self.release_time)
        return self._core

    @property
    def support(self) -> float:
        """The fraction of the body weight the harness carries (0: none; suspended: none)."""
        return float(self.params.get("support", 0.0))

    @property
    def release_time(self) -> float | None:
        return float(self.params["release_time"]) if self.kind == "pendulum" else None

    def initial_state(self, model) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) of the task's start, for a compiled ``mujoco.MjModel`` of this task."""
        import mujoco

        qpos = model.qpos0.copy()
        qvel = np.zeros(model.nv)
        if self.kind != "suspended":
            jid = _free_joint(model)
            a = model.jnt_qposadr[jid]
            qpos[a : a + 7] = [0, 0, self.spec.torso.height + self.drop, 1, 0, 0, 0]
        for name, val in self.posture.items():
            j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "cat/" + name.replace(".", "_"))
            if j < 0:
                raise SpecError(
                    f"posture: unknown joint '{name}'" + did_you_mean(name, self.spec.joint_names())
                )
            qpos[model.jnt_qposadr[j]] = float(val)
        return qpos, qvel

    def initialize_episode(self, physics, random_state):
        m, d = physics.model.ptr, physics.data.ptr
        qpos, qvel = self.initial_state(m)
        d.qpos[:] = qpos
        d.qvel[:] = qvel
        d.eq_active[:] = m.eq_active0
        self.core(physics).reset(d)

    def before_step(self, physics, action, random_state):
        self.core(physics).muscles.set_excitation(action)

    def before_substep(self, physics, action, random_state):
        self.core(physics).pre_step(physics.data.ptr)

    def _observe_sensors(self, physics):
        core = self.core(physics)
        return core.read_sensors(physics.data.ptr, np.empty(core.n_sensors))

    def get_reward(self, physics):
        return self.core(physics).vx(physics.data.ptr)


# ---------------------------------------------------------------------------------------- terrains
def _slope(arena: CatArena, p: dict, spec: BodySpec) -> None:
    """An uphill ramp whose top face passes through (``start``, 0) and rises with +x at ``angle``."""
    ang = math.radians(float(p["angle"]))
    hl, ht, x0 = float(p["length"]) / 2, 0.1, float(p["start"])
    cx = x0 - (-hl * math.cos(ang) - ht * math.sin(ang))
    cz = 0.0 - (-hl * math.sin(ang) + ht * math.cos(ang))
    arena.add_box("ramp", [cx, 0, cz], [hl, 1.0, ht], euler=[0, -ang, 0])


def _step(arena: CatArena, p: dict, spec: BodySpec) -> None:
    """A box obstacle whose near edge is at ``start``."""
    h, w, dpt, x0 = (float(p[k]) for k in ("height", "width", "depth", "start"))
    arena.add_box("step", [x0 + dpt / 2, 0, h / 2], [dpt / 2, w / 2, h / 2])


def _lateral_step(arena: CatArena, p: dict, spec: BodySpec) -> None:
    """A raised strip under the feet of one ``side``, from ``start`` for ``length``, its inner edge at
    ``inner`` (towards the other side), ``width`` wide."""
    h, x0, ln, w = float(p["height"]), float(p["start"]), float(p["length"]), float(p["width"])
    sgn = 1.0 if p["side"] == "left" else -1.0
    arena.add_box("strip", [x0 + ln / 2, sgn * (float(p["inner"]) + w / 2), h / 2], [ln / 2, w / 2, h / 2])


def pendulum_target(p: dict, spec: BodySpec) -> list[float]:
    """Where the bob hits at its lowest point: ``at``, or just in front of the head / right of the
    trunk of the standing cat."""
    side, r, h0 = p["side"], float(p["radius"]), spec.torso.height
    if p["at"] is not None:
        try:
            at = [float(v) for v in p["at"]] if not isinstance(p["at"], str) else []
        except (TypeError, ValueError):
            at = []
        if len(at) != 3 or not all(math.isfinite(v) for v in at):
            raise SpecError(f"pendulum 'at' must be three numbers [x, y, z] (m), not {p['at']!r}")
        return at
    if side == "front":
        front = max(_geom_extent_x(g) for g in spec.torso.geoms)
        return [front + r + 0.005, 0.0, h0 + 0.06]
    half = max(_geom_extent_y(g) for g in spec.torso.geoms)
    return [0.0, -(half + r + 0.005), h0 + 0.02]


def _pendulum(arena: CatArena, p: dict, spec: BodySpec) -> None:
    """A bob on a massless string, held with the string horizontal until the release event."""
    side = p["side"]
    if side not in ("front", "right"):
        raise SpecError(f"pendulum side must be 'front' or 'right', not '{side}'")
    r = float(p["radius"])
    at = pendulum_target(p, spec)
    pivot = [at[0], at[1], at[2] + STRING_LENGTH]
    # released with the string horizontal, on the side it swings in from
    start = (
        [pivot[0] + STRING_LENGTH, pivot[1], pivot[2]]
        if side == "front"
        else [pivot[0], pivot[1] - STRING_LENGTH, pivot[2]]
    )
    root = arena.mjcf_model
    root.worldbody.add("site", name="pendulum_pivot", pos=pivot, size=[0.006], rgba=[0.2, 0.2, 0.2, 1])
    b = root.worldbody.add("body", name="pendulum", pos=start)
    b.add("freejoint", name="pendulum_free")
    b.add(
        "geom",
        name="bob",
        type="sphere",
        size=[r],
        mass=float(p["mass"]),
        contype=WORLD_CONTYPE,
        conaffinity=WORLD_CONAFFINITY,
        rgba=[0.3, 0.3, 0.8, 1],
    )
    b.add("site", name="pendulum_bob", pos=[0, 0, 0], size=[0.004])
    # a massless string: a spatial tendon that can go slack but not stretch beyond 0.5 m
    string = root.tendon.add(
        "spatial",
        name="string",
        limited=True,
        range=[0, STRING_LENGTH],
        width=0.0015,
        rgba=[0.15, 0.15, 0.15, 1],
    )
    string.add("site", site="pendulum_pivot")
    string.add("site", site="pendulum_bob")
    # held where it starts until release_time (CatCore switches this off)
    # anchored at the bob (world coordinates: body2 is the world); with the default anchor, the
    # world origin, the weld held the bob only when it hung over the origin
    root.equality.add("weld", name="pendulum_hold", body1="pendulum", anchor=start)


#: task name → terrain builder ``(arena, params, spec)``; tasks without one (flat, suspended) have none
TERRAINS = {"slope": _slope, "step": _step, "lateral_step": _lateral_step, "pendulum": _pendulum}
assert set(TERRAINS) <= set(TASK_DEFAULTS)


def _free_joint(model) -> int:
    """The free joint that carries the cat (on the torso's attachment frame)."""
    import mujoco

    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "cat/torso")
    b = torso
    while b > 0:
        if model.body_jntnum[b] and model.jnt_type[model.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE:
            return int(model.body_jntadr[b])
        b = int(model.body_parentid[b])
    raise ValueError("the cat has no free joint")


def _geom_extent_x(g) -> float:
    if g.fromto is not None:
        return max(g.fromto[0], g.fromto[3]) + g.size[0]
    return (g.pos or [0, 0, 0])[0] + g.size[0]


def _geom_extent_y(g) -> float:
    if g.fromto is not None:
        return max(abs(g.fromto[1]), abs(g.fromto[4])) + g.size[0]
    return abs((g.pos or [0, 0, 0])[1]) + (g.size[1] if g.type == "box" and len(g.size) > 1 else g.size[0])


def make_task(kind: str = "flat", body: BodySpec | str | None = None, **params) -> CatTask:
    """A :class:`CatTask` (``params``: the task's parameters, ``drop``, ``posture``,
    ``control_timestep``)."""
    return CatTask(kind, body, **params)


def make_env(
    kind: str = "flat",
    body: BodySpec | str | None = None,
    *,
    time_limit: float = float("inf"),
    seed: int | None = None,
    **params,
) -> composer.Environment:
    """A ``composer.Environment`` (a ``dm_env.Environment``) for one task."""
    task = make_task(kind, body, **params)
    return composer.Environment(
        task, time_limit=time_limit, random_state=seed, strip_singleton_obs_buffer_dim=True
    )
