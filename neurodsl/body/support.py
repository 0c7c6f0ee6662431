"""Body-weight support: the harness of cat treadmill studies, as part of the task's model.

A fraction ``s`` of the cat's weight is carried by a harness on its back: a constant force of
``s × mass × g``, vertical in the world frame, applied at a site on the torso :data:`HEIGHT` above
the whole cat's centre of mass in its standing posture.  Like a jacket hung from above it unloads
fore and hind legs alike, and because it pulls from above the centre of mass it rights the trunk
when the cat rolls or pitches (the restoring torque of a pendulum, ``s·m·g·HEIGHT·sin(tilt)``),
as a harness does; the cat is free to move forward and sideways.

It is a MuJoCo actuator (``harness``) with a site transmission whose reference frame is the world
(``refsite``), no gain and a constant bias, so its force does not depend on any control and MuJoCo
applies it at every step, in the compiled lock-step too.  With ``s = 0`` nothing is added: the
model, and so the run, is the unsupported one bit for bit (``tests/body/test_support.py``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from .builder import build_mjcf
from .spec import BodySpec

__all__ = ["add_harness", "HEIGHT"]

#: how far above the cat's centre of mass the harness pulls (m): on its back, above the trunk
HEIGHT = 0.08


def _standing_com(spec: BodySpec) -> np.ndarray:
    """The whole cat's centre of mass in the torso frame, in the standing posture (angles 0)."""
    root = build_mjcf(spec, model_name="cat")
    m = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "torso")
    R = np.array(d.xmat[b]).reshape(3, 3)
    return R.T @ (np.array(d.subtree_com[b]) - np.array(d.xpos[b]))


def add_harness(arena, cat, spec: BodySpec, fraction: float) -> float:
    """Add the harness for ``fraction`` of the weight to the task's model (nothing for 0); its
    force, N.  ``arena``, ``cat``: the task's arena and cat entity (dm_control ``composer``)."""
    if fraction == 0.0:
        return 0.0
    com = _standing_com(spec)
    torso = cat.mjcf_model.find("body", "torso")
    site = torso.add(
        "site",
        name="harness",
        pos=[float(com[0]), float(com[1]), float(com[2]) + HEIGHT],
        size=[0.008],
        rgba=[0.9, 0.6, 0.1, 1],
    )
    ref = arena.mjcf_model.worldbody.add(
        "site", name="harness_frame", pos=[0, 0, 0], size=[0.001], rgba=[0, 0, 0, 0]
    )
    force = fraction * float(spec.mass) * float(spec.physics.gravity)
    arena.mjcf_model.actuator.add(
        "general",
        name="harness",
        site=site,
        refsite=ref,
        gear=[0, 0, 1, 0, 0, 0],
        gainprm=[0],
        biastype="affine",
        biasprm=[force, 0, 0],
        ctrllimited=False,
    )
    return force
