"""Static analysis of a body: muscle lengths and moment arms over joint ranges, standing torques.

Used by the tests (moment-arm signs, length ranges), by ``neurodsl body`` and by the design notes
in ``docs/reference/body.md`` (how the cat's F_max and L_opt were chosen).  Works on a fixed-torso model, so
only the 12 leg joints move.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .builder import build_mjcf, layout
from .spec import BodySpec

__all__ = ["Kinematics", "kinematics"]


@dataclass
class Kinematics:
    """A fixed-torso compiled model of a body with helpers; joint vectors are in flat order."""

    spec: BodySpec
    model: mujoco.MjModel
    data: mujoco.MjData
    qadr: np.ndarray

    @property
    def joints(self) -> list[str]:
        return self.spec.joint_names()

    @property
    def muscles(self) -> list[str]:
        return self.spec.muscle_names()

    def lengths(self, q: np.ndarray | None = None) -> np.ndarray:
        """Path length (m) of every muscle at joint angles ``q`` (12,; default standing)."""
        d = self.data
        d.qpos[:] = 0.0
        if q is not None:
            d.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)
        mujoco.mj_tendon(self.model, d)
        return d.ten_length.copy()

    def moment_arms(self, q: np.ndarray | None = None, h: float = 1e-6) -> np.ndarray:
        """``R[m, j] = dL_m/dq_j`` (m/rad) by central differences; muscle force F (tension)
        gives joint torque ``−F·R[m, j]``."""
        q0 = np.zeros(len(self.qadr)) if q is None else np.asarray(q, dtype=float)
        R = np.zeros((len(self.muscles), len(q0)))
        for j in range(len(q0)):
            qp, qm = q0.copy(), q0.copy()
            qp[j] += h
            qm[j] -= h
            R[:, j] = (self.lengths(qp) - self.lengths(qm)) / (2 * h)
        return R

    def crossed(self) -> dict[str, dict[str, str]]:
        """muscle → {joint (flat name): 'flex' | 'extend'} as declared in the spec."""
        out = {}
        for name in self.muscles:
            leg = name.split(".")[0]
            out[name] = {f"{leg}.{j}": a for j, a in self.spec.muscle(name).acts.items()}
        return out

    def joint_spec(self, joint: str):
        leg, jn = joint.split(".")
        return next(s for s in self.spec.leg(leg).segments if s.joint == jn)

    def expected_sign(self, muscle: str, joint: str) -> int:
        """Sign of dL/dq for the declared action: shortening must flex or extend as declared."""
        act = self.crossed()[muscle][joint]
        ext = self.joint_spec(joint).extension_sign
        # shortening (dL < 0) along dq = ext_sign extends; so an extensor has dL/dq = -ext_sign
        return -ext if act == "extend" else ext


def kinematics(spec: BodySpec) -> Kinematics:
    root = build_mjcf(spec, free=False)
    m = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    d = mujoco.MjData(m)
    qadr = np.array(
        [m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)] for j in layout(spec).mj_joints]
    )
    return Kinematics(spec, m, d, qadr)
