"""The options of each task, as pydantic models: their defaults, units and sensible ranges, written once.

A task's options are checked here wherever they are given — ``neurodsl run --opt``, a tuning
spec's ``task.options`` / ``evaluation.also``, an experiment's ``task`` and ``conditions``, and
:func:`neurodsl.body.tasks.make_task` — so ``drop=-1``, ``side=middle``, a pendulum of 0 kg or a
NaN angle are refused with a message saying what is allowed, before anything is built.

Lengths are metres, masses kilograms, times seconds, the slope angle degrees.
"""

from __future__ import annotations

import math
from typing import Any, Literal, Optional

from pydantic import ConfigDict, Field, ValidationError, field_validator

from ..core.errors import SpecError, did_you_mean
from ..core.units import ANGLE, LENGTH, MASS, TIME, UnitError, in_unit
from ..core.validation import StrictModel, quantity

__all__ = [
    "TASK_OPTIONS",
    "TASK_DEFAULTS",
    "COMMON_OPTIONS",
    "check_task_options",
    "task_options",
    "MAX_SUPPORT",
    "drop_m",
]


#: an option's value: a bare number in the unit its description names, or a quantity with a unit
#: ("10 mm", "5 deg", "1.5 kg", "500 ms"; :func:`neurodsl.core.units.in_unit`)
Meters = quantity(LENGTH, "a length", "m", "10 mm")
Degrees = quantity(ANGLE, "an angle", "deg", "5 deg")
Kilograms = quantity(MASS, "a mass", "kg", "1.5 kg")
Seconds = quantity(TIME, "a time", "s", "500 ms")

#: the most of the body weight a harness may carry (a cat that carries nothing does not walk)
MAX_SUPPORT = 0.9


class _Options(StrictModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class Suspended(_Options):
    height: Meters = Field(0.55, gt=0.1, le=2.0, description="torso height above the ground (m)")


class _Ground(_Options):
    """Options every task on the ground has: the body-weight support (:meth:`CatTask.apply_support
    <neurodsl.body.tasks.CatTask.apply_support>`)."""

    support: float = Field(
        0.0,
        ge=0.0,
        le=MAX_SUPPORT,
        description="fraction of the body weight carried by a vertical force on the torso "
        "(a treadmill harness; 0: unsupported, the only way a walk counts)",
    )


class Flat(_Ground):
    pass


class Slope(_Ground):
    angle: Degrees = Field(5.0, ge=-30.0, le=30.0, description="ramp angle (deg; + uphill)")
    start: Meters = Field(0.5, ge=0.0, le=50.0, description="where the ramp starts, ahead of the torso (m)")
    length: Meters = Field(10.0, gt=0.0, le=100.0, description="ramp length along its surface (m)")


class Step(_Ground):
    height: Meters = Field(0.03, gt=0.0, le=0.3, description="step height (m)")
    width: Meters = Field(0.5, gt=0.0, le=5.0, description="across the path (m)")
    depth: Meters = Field(0.6, gt=0.0, le=50.0, description="along the path (m)")
    start: Meters = Field(0.5, ge=0.0, le=50.0, description="its near edge, ahead of the torso origin (m)")


class LateralStep(_Ground):
    height: Meters = Field(0.01, gt=0.0, le=0.1, description="strip height (m)")
    start: Meters = Field(1.5, ge=0.0, le=50.0, description="where the strip starts (m)")
    length: Meters = Field(20.0, gt=0.0, le=500.0, description="strip length (m)")
    side: Literal["left", "right"] = Field("left", description="the side of the body the strip is under")
    inner: Meters = Field(
        0.0, ge=-0.3, le=0.3, description="y of the strip's inner edge, towards the other side (m)"
    )
    width: Meters = Field(0.5, gt=0.0, le=2.0, description="strip width (m)")


class Pendulum(_Ground):
    mass: Kilograms = Field(1.0, gt=0.0, le=20.0, description="bob mass (kg)")
    side: Literal["front", "right"] = Field("front", description="where the bob hits the cat")
    release_time: Seconds = Field(1.0, ge=0.0, le=600.0, description="when the bob is let go (s)")
    at: Optional[list[float]] = Field(
        None,
        description="[x, y, z] of the bob's lowest point (m; default: just in front "
        "of the head / right of the trunk of the standing cat)",
    )
    radius: Meters = Field(0.04, gt=0.005, le=0.2, description="bob radius (m)")

    @field_validator("at", mode="before")
    @classmethod
    def _three_numbers(cls, v):
        if v is None:
            return v

        ok = (
            not isinstance(v, str)
            and hasattr(v, "__len__")
            and len(v) == 3
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
        )
        if not ok:
            raise ValueError("pendulum 'at' must be three numbers [x, y, z] (m)")
        return v


#: task name -> its options' model: the one list of task names
TASK_OPTIONS: dict[str, type[_Options]] = {
    "suspended": Suspended,
    "flat": Flat,
    "slope": Slope,
    "step": Step,
    "lateral_step": LateralStep,
    "pendulum": Pendulum,
}
#: task name -> option -> default
TASK_DEFAULTS: dict[str, dict[str, Any]] = {
    k: {n: f.default for n, f in m.model_fields.items()} for k, m in TASK_OPTIONS.items()
}
#: options every task takes (the start: how far the cat is dropped, its joint angles)
COMMON_OPTIONS = ("drop", "posture")


def drop_m(drop) -> float:
    """The common option ``drop`` in m (a bare number, or a length such as '10 mm')."""
    return in_unit(drop, "m", "drop")


def _common_errors(options: dict) -> list[tuple[str, str | None]]:
    """The options every task takes: ``drop`` (0 to 0.3 m) and ``posture`` (joint -> angle, rad)."""
    out = []
    drop = options.get("drop")
    try:
        ok = drop is None or (not isinstance(drop, bool) and 0 <= drop_m(drop) <= 0.3)
    except (UnitError, TypeError):
        ok = False
    if not ok:
        out.append(
            (f"'drop' is how far above its standing height the cat starts, 0 to 0.3 m, not {drop!r}", "drop")
        )
    posture = options.get("posture")
    if posture is not None and not (
        isinstance(posture, dict)
        and all(
            isinstance(k, str)
            and isinstance(v, (int, float))
            and not isinstance(v, bool)
            and abs(v) <= math.pi
            for k, v in posture.items()
        )
    ):
        out.append(
            (
                "'posture' is a mapping of joint names to angles in rad (at most pi), such as "
                f'{{"LH.hip": 0.1}}, not {posture!r}',
                "posture",
            )
        )
    return out


def _errors(name: str, options: dict) -> list[tuple[str, str | None]]:
    if name not in TASK_OPTIONS:
        return [
            (
                f"unknown task '{name}'"
                + did_you_mean(name, TASK_OPTIONS)
                + f" (tasks: {', '.join(TASK_OPTIONS)})",
                None,
            )
        ]
    model = TASK_OPTIONS[name]
    out = []
    own = {k: v for k, v in options.items() if k not in COMMON_OPTIONS}
    out += _common_errors(options)
    try:
        model(**own)
    except ValidationError as e:
        allowed = list(model.model_fields) + list(COMMON_OPTIONS)
        for err in e.errors():
            key = str(err["loc"][0]) if err["loc"] else None
            if err["type"] == "extra_forbidden":
                out.append(
                    (
                        f"task '{name}' has no option '{key}'"
                        + did_you_mean(key, allowed)
                        + f" (options: {', '.join(sorted(allowed))})",
                        key,
                    )
                )
            else:
                msg = err["msg"].removeprefix("Value error, ")
                out.append((f"task '{name}' option '{key}': {msg}, got {err.get('input')!r}", key))
    return out


def check_task_options(name: str, options: dict) -> list[tuple[str, str | None]]:
    """Every problem of ``options`` for task ``name``: (message, the option it is about, or None)."""
    return _errors(name, dict(options or {}))


def task_options(name: str, options: dict) -> dict[str, Any]:
    """The task's options with their defaults filled in; a :class:`SpecError` with every problem."""
    problems = check_task_options(name, options)
    if problems:
        raise SpecError("\n".join(m for m, _ in problems))
    own = {k: v for k, v in dict(options or {}).items() if k not in COMMON_OPTIONS}
    return TASK_OPTIONS[name](**own).model_dump()
