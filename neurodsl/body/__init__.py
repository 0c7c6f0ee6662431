"""The body layer: a declarative MuJoCo cat with 24 Brown-type muscles, its sensors and tasks.

Public entry points (see ``docs/reference/body.md``, ``docs/reference/tasks.md``):

* :func:`load_body` / :class:`BodySpec` — the declarative spec (``bodies/cat.yaml``);
* :func:`build_mjcf` — MJCF via ``dm_control.mjcf``;
* :class:`MuscleModel` — vectorised Brown-type muscles;
* :class:`FastCat` — the cat as a plant for the neural coupling (raw ``mujoco``), on a
  :class:`CatCore`;
* :class:`Plant` / :class:`LockstepBinding` — the body contract the coupling relies on
  (:mod:`neurodsl.body.plant`); :class:`MarkinLimb` is another plant;
* :class:`FallCriterion` — when the torso has fallen (:mod:`neurodsl.body.fall`);
* :func:`resolve_sensors` / :func:`sensor_names` — flat sensor names → indices;
* :func:`make_task` / :func:`make_env` — dm_control ``composer`` tasks (suspended, flat, slope, step,
  lateral_step, pendulum); :data:`TASKS`.

Submodules load lazily, so ``import neurodsl.body`` (and the CLI) stay cheap.  This is also the one
place that picks MuJoCo's OpenGL backend: without a display, ``MUJOCO_GL`` defaults to ``egl``
(headless rendering; see ``scripts/setup_headless.sh``).  MuJoCo reads it when it is first
imported, and every module of the package that imports MuJoCo is in ``neurodsl.body``, so this
runs first.
"""

from __future__ import annotations

import importlib
import os

if "MUJOCO_GL" not in os.environ and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
    os.environ["MUJOCO_GL"] = "egl"
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

_EXPORTS = {
    "LEGS": "spec",
    "BodySpec": "spec",
    "load_body": "spec",
    "default_body_path": "spec",
    "build_mjcf": "builder",
    "layout": "builder",
    "MuscleModel": "muscles",
    "FastCat": "fastcat",
    "CatCore": "core",
    "Plant": "plant",
    "LockstepBinding": "plant",
    "MarkinLimb": "limb",
    "FallCriterion": "fall",
    "resolve_sensors": "sensors",
    "sensor_names": "sensors",
    "sensor_layout": "sensors",
    "SensorLayout": "sensors",
    "make_task": "tasks",
    "make_env": "tasks",
    "TASKS": "tasks",
    "CatTask": "tasks",
    "render_run": "render",
    "snapshot": "render",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    mod = _EXPORTS.get(name)
    if mod is None:
        raise AttributeError(f"module 'neurodsl.body' has no attribute '{name}'")
    value = getattr(importlib.import_module(f".{mod}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals()) + __all__)
