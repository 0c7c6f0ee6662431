"""The cat bound to one compiled MuJoCo model: muscles, sensor read-out and checks, shared by both loops.

:class:`CatCore` caches the tendon / actuator / sensor addresses of one ``mujoco.MjModel``, owns
the :class:`~neurodsl.body.muscles.MuscleModel`, and runs the compiled kernels that apply the
muscles and fill the flat sensor vector.  :class:`~neurodsl.body.fastcat.FastCat` (raw ``mujoco``)
and the composer tasks (:mod:`neurodsl.body.tasks`, in ``before_substep``) use the same core, so
the two loops compute the same trajectory; the compiled lock-step of the closed loop gets what it
needs from :meth:`CatCore.lockstep_binding`.

One physics step (every loop; dm_control's "legacy step" order)::

    pre_step:  a ← activation(u);  F ← Brown(ten_length, ten_velocity, a);  ctrl ← −F
    mj_step2   (forces, contacts, integration → t + dt)
    mj_step1   (positions/velocities of the new state: tendon lengths, sensors)

so after a step positions, velocities and lengths describe the current time, while ``force``,
``activation`` and ``foot.load`` are those of the step just taken.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..core.errors import NumericError
from .builder import layout as body_layout
from .muscles import HAVE_NUMBA, PARAMETER_NAMES, MuscleModel
from .plant import LockstepBinding
from .sensors import SensorLayout, sensor_layout
from .spec import BodySpec

__all__ = ["CatCore", "fill_sensors"]

_WARN_NAMES = [n for n in mujoco.mjtWarning.__members__ if n != "mjNWARNING"]


def _fill_sensors_py(sd, off, nj, nm, nf, inv_L, force, act, out):
    """Flat sensor vector from ``sensordata`` (builder order) and the muscle state, in place."""
    k = 0
    # joint angles, joint velocities, tendon lengths, tendon velocities: contiguous
    for i in range(2 * nj + 2 * nm):
        out[k] = sd[off + i]
        k += 1
    for i in range(nm):
        out[k] = sd[off + 2 * nj + i] * inv_L[i]
        k += 1
    for i in range(nm):
        out[k] = force[i]
        k += 1
    for i in range(nm):
        out[k] = act[i]
        k += 1
    base = off + 2 * nj + 2 * nm
    for i in range(nf):
        out[k] = sd[base + i]
        k += 1
    base += nf
    out[k] = sd[base]
    out[k + 1] = sd[base + 1]
    out[k + 2] = sd[base + 2]
    w, x, y, z = sd[base + 3], sd[base + 4], sd[base + 5], sd[base + 6]
    out[k + 3] = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    s = 2.0 * (w * y - z * x)
    if s > 1.0:
        s = 1.0
    elif s < -1.0:
        s = -1.0
    out[k + 4] = math.asin(s)
    out[k + 5] = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    out[k + 6] = sd[base + 7]
    # foot positions (framepos ×nf after the torso's framepos, framequat, framelinvel)
    for i in range(3 * nf):
        out[k + 7 + i] = sd[base + 10 + i]


def _int_sum_py(a):
    t = 0
    for i in range(a.shape[0]):
        t += a[i]
    return t


if HAVE_NUMBA:
    import numba

    fill_sensors = numba.njit(cache=True, nogil=True)(_fill_sensors_py)
    _int_sum = numba.njit(cache=True, nogil=True)(_int_sum_py)
else:  # pragma: no cover
    fill_sensors = _fill_sensors_py
    _int_sum = _int_sum_py


def _contiguous(ids: list[int], what: str) -> int:
    if list(ids) != list(range(ids[0], ids[0] + len(ids))):
        raise ValueError(f"the cat's {what} are not contiguous in the compiled model")
    return ids[0]


class CatCore:
    """Muscles, sensors and checks bound to one compiled model of the cat (``cat/`` names)."""

    def __init__(
        self,
        spec: BodySpec,
        model: mujoco.MjModel,
        *,
        prefix: str = "cat/",
        release_time: float | None = None,
    ):
        self.spec = spec
        self.model = model
        self.layout: SensorLayout = sensor_layout(spec)
        bl = body_layout(spec)
        self.body_layout = bl
        obj = mujoco.mjtObj
        nid = lambda kind, name: mujoco.mj_name2id(model, kind, prefix + name)  # noqa: E731
        self.tendon0 = _contiguous([nid(obj.mjOBJ_TENDON, t) for t in bl.mj_tendons], "tendons")
        self.act0 = _contiguous([nid(obj.mjOBJ_ACTUATOR, t) for t in bl.mj_tendons], "actuators")
        s0 = nid(obj.mjOBJ_SENSOR, bl.mj_joints[0] + "_pos")
        self.sensor_adr = int(model.sensor_adr[s0])
        self.nj, self.nm, self.nf = len(bl.mj_joints), len(bl.mj_tendons), len(bl.mj_feet)
        self.n_sensors = self.layout.n
        self._vx = self.sensor_adr + 2 * self.nj + 2 * self.nm + self.nf + 7
        self.joint_qpos = np.array([model.jnt_qposadr[nid(obj.mjOBJ_JOINT, j)] for j in bl.mj_joints])
        self.joint_dof = np.array([model.jnt_dofadr[nid(obj.mjOBJ_JOINT, j)] for j in bl.mj_joints])
        self.muscles = MuscleModel(spec, model.opt.timestep)
        self._inv_L = self.muscles.inv_L_opt  # a view: parameter changes show up in lnorm
        self.release_time = release_time
        self._eq_hold = (
            mujoco.mj_name2id(model, obj.mjOBJ_EQUALITY, "pendulum_hold") if release_time is not None else -1
        )
        self._released = True
        self._data = None
        self._views = None
        self._binding: LockstepBinding | None = None
        self._warn_total = 0
        self._fsum = 0.0

    @property
    def released(self) -> bool:
        """True once the task's release event (the pendulum's hold) has happened, or without one."""
        return self._released

    @released.setter
    def released(self, value: bool) -> None:
        self._released = bool(value)

    # ------------------------------------------------------------------ binding
    def _bind(self, data: mujoco.MjData):
        t0, a0, nm = self.tendon0, self.act0, self.nm
        self._views = (
            data.ten_length[t0 : t0 + nm],
            data.ten_velocity[t0 : t0 + nm],
            data.ctrl[a0 : a0 + nm],
            self.model.actuator_biasprm,
        )
        self._data = data
        self._warnings = data.warning.number
        self._binding = None

    def lockstep_binding(self, data: mujoco.MjData) -> LockstepBinding:
        """What a compiled loop needs to do :meth:`pre_step`, ``mj_step2``, ``mj_step1``,
        :meth:`read_sensors` and the checks itself (see :mod:`neurodsl.couple.lockstep`): the model
        and data addresses, live views of ``sensordata``, tendon lengths/velocities, controls and
        actuator bias, the sensor layout, the muscle arrays, the warning counters and the release
        event.  Valid while ``data`` is the bound one (a :meth:`reset` binds it anew)."""
        if data is not self._data:
            self._bind(data)
        if self._binding is None:
            tl, tv, ctrl, bias = self._views
            mus = self.muscles
            self._binding = LockstepBinding(
                model_address=self.model._address,
                data_address=data._address,
                sensordata=data.sensordata,
                sensor_adr=self.sensor_adr,
                n_joints=self.nj,
                n_muscles=self.nm,
                n_feet=self.nf,
                inv_L_opt=self._inv_L,
                ten_length=tl,
                ten_velocity=tv,
                ctrl=ctrl,
                bias=bias,
                act0=self.act0,
                excitation=mus.u,
                activation=mus.act,
                params=mus.P,
                constants=mus.C,
                alpha_up=mus.alpha_up,
                alpha_down=mus.alpha_down,
                force=mus.force,
                warnings=self._warnings,
                eq_active=data.eq_active,
                eq_hold=self._eq_hold,
                release_time=math.inf if self.release_time is None else float(self.release_time),
                dt=float(self.model.opt.timestep),
                live=lambda: (self._warn_total, int(self._released), data.time),
                settle=self._settle_lockstep,
            )
        return self._binding

    def _settle_lockstep(self, released: bool, failed_force_sum: float | None) -> None:
        """After a compiled call: its release state; on a body failure its force sum, then the
        located error :meth:`check` raises for the step just taken."""
        self._released = bool(released)
        if failed_force_sum is not None:
            self._fsum = float(failed_force_sum)
            self.check(self._data, self._data.time - self.model.opt.timestep)

    def reset(self, data: mujoco.MjData, activation: float = 0.0) -> None:
        """After the state is set: muscle state, release event, forward kinematics."""
        self._bind(data)
        self.muscles.reset(activation)
        self._released = self.release_time is None
        if self._eq_hold >= 0:
            data.eq_active[self._eq_hold] = 1
        mujoco.mj_forward(self.model, data)
        self._warn_total = int(self._warnings.sum())
        self._fsum = 0.0

    # ------------------------------------------------------------------ per step
    def pre_step(self, data: mujoco.MjData) -> None:
        """Muscle forces from the current tendon state → actuator controls (call before mj_step2)."""
        if data is not self._data:
            self._bind(data)
        tl, tv, ctrl, bias = self._views
        self._fsum = self.muscles.step(tl, tv, ctrl, bias, self.act0)
        if not self._released and data.time >= self.release_time - 1e-12:
            data.eq_active[self._eq_hold] = 0
            self._released = True

    def read_sensors(self, data: mujoco.MjData, out: np.ndarray) -> np.ndarray:
        if data is not self._data:
            self._bind(data)
        fill_sensors(
            data.sensordata,
            self.sensor_adr,
            self.nj,
            self.nm,
            self.nf,
            self._inv_L,
            self.muscles.force,
            self.muscles.act,
            out,
        )
        return out

    def vx(self, data: mujoco.MjData) -> float:
        return float(data.sensordata[self._vx])

    def check(self, data: mujoco.MjData, since: float | None = None) -> None:
        """Raise :class:`NumericError` on a new MuJoCo warning or a non-finite state or force.

        ``since``: simulated time (s) of the previous check, to report the interval."""
        total = _int_sum(self._warnings)
        if total == self._warn_total and math.isfinite(self._fsum):
            return
        self._warn_total = total
        when = (
            f"between t = {since * 1e3:.1f} and {data.time * 1e3:.1f} ms"
            if since is not None and since < data.time - 1e-12
            else f"at t = {data.time * 1e3:.1f} ms"
        )
        var = self._bad_variable(data)
        names = [n for i, n in enumerate(_WARN_NAMES) if self._warnings[i]]
        what = f"MuJoCo warning {', '.join(names)}" if names else "non-finite muscle force"
        raise NumericError(
            f"{what} {when}: {var} is not finite or the simulation became unstable",
            time_ms=data.time * 1e3,
            variable=var,
        )

    def _joint_of(self, index: int, adr: np.ndarray, kind: str) -> str:
        j = int(np.searchsorted(adr, index, side="right") - 1)
        if self.model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            return f"torso (free joint, component {index - int(adr[j])})"
        name = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint {j}"
        return name.replace("cat/", "").replace("_", ".", 1) + f".{kind}"

    def _bad_variable(self, data: mujoco.MjData) -> str:
        """The quantity MuJoCo flagged first (from its warning info), else the first non-finite one."""
        m, w = self.model, data.warning
        P = self.muscles.P
        bad = np.argwhere(~np.isfinite(P))
        if bad.size:  # a muscle parameter (set at run time, e.g. by a tuner)
            row, i = (int(v) for v in bad[0])
            par = PARAMETER_NAMES[row]
            return f"{self.muscles.names[i]}.{par}"
        flagged = {n: i for i, n in enumerate(_WARN_NAMES) if self._warnings[i]}
        if "mjWARN_BADQPOS" in flagged:
            return self._joint_of(w[flagged["mjWARN_BADQPOS"]].lastinfo, m.jnt_qposadr, "angle")
        for n in ("mjWARN_BADQVEL", "mjWARN_BADQACC"):
            if n in flagged:
                kind = "velocity" if n.endswith("QVEL") else "acceleration"
                return self._joint_of(w[flagged[n]].lastinfo, m.jnt_dofadr, kind)
        if "mjWARN_BADCTRL" in flagged:
            a = w[flagged["mjWARN_BADCTRL"]].lastinfo - self.act0
            if 0 <= a < self.nm:
                return f"{self.muscles.names[a]}.force"
        for n, f in zip(self.muscles.names, self.muscles.force):
            if not math.isfinite(f):
                return f"{n}.force"
        if flagged:
            n = next(iter(flagged))
            return f"{n} (index {w[flagged[n]].lastinfo})"
        return "state"
