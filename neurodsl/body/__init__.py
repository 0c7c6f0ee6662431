"""The body layer: a declarative MuJoCo cat with 24 Brown-type muscles, its sensors and tasks.

Public entry points (see ``docs/body.md``):

* :func:`load_body` / :class:`BodySpec` — the declarative spec (``bodies/cat.yaml``);
* :func:`build_mjcf` — MJCF via ``dm_control.mjcf``;
* :class:`MuscleModel` — vectorised Brown-type muscles;
* :class:`FastCat` — the fast closed-loop API for the neural coupling;
* :func:`resolve_sensors` / :func:`sensor_names` — flat sensor names → indices;
* :func:`make_task` / :func:`make_env` — dm_control ``composer`` tasks (suspended, flat, slope, step,
  lateral_step, pendulum).
"""

from .spec import LEGS, BodySpec, default_body_path, load_body  # noqa: F401
from .builder import build_mjcf, layout  # noqa: F401

__all__ = ["LEGS", "BodySpec", "load_body", "default_body_path", "build_mjcf", "layout"]
