"""Time-varying variables: a schedule makes a named variable follow a function of time during a run.

Three forms, each a mapping under the variable's name (in an experiment's ``schedule:``, a variable
file's ``schedule:``, or ``neurodsl run --ramp``)::

    d: {ramp: {start: 2 s, rate: 0.083 /s, to: 2.6}}          # from its value, linearly, until 'to'
    d: {ramp: {start: 2 s, end: 8 s, to: 2.4}}                 # or: reach 'to' at 'end'
    d: {steps: [{at: 5 s, value: 2.1}, {at: 10 s, value: 2.3}]}
    d: {points: [[0 s, 1.9], [5 s, 1.9], [15 s, 2.5]]}        # piecewise linear, held at the ends

A ramp starts from the variable's value at ``start`` (the spec's, a variable file's or ``--set``'s),
so a scheduled run is the constant run until then.  ``rate`` is per second (``0.083 /s``, or a bare
number), signed by the direction from the start value to ``to``.  :meth:`Schedule.value` is the
value at a time (s); :meth:`Schedule.breakpoints` lists where the function changes slope, which the
closed loop uses to update the variable only while it changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Union

import numpy as np
from pydantic import Field, ValidationError, model_validator

from ..core.errors import SpecError, did_you_mean
from ..core.units import TIME, magnitude_problem
from ..core.validation import StrictModel, quantity

__all__ = ["RampSpec", "StepSpec", "ScheduleSpec", "Schedule", "make_schedules", "parse_ramp_option"]

Seconds = quantity(TIME, "a time", "s", "2 s")


def _rate(x):
    """``0.083``, ``"0.083 /s"`` or ``"0.083/s"`` → 0.083 (per second)."""
    if isinstance(x, str):
        t = x.strip()
        for suffix in ("/ s", "/s", "per s", "1/s"):
            if t.endswith(suffix):
                t = t[: -len(suffix)].strip()
                break
        try:
            x = float(t)
        except ValueError:
            raise ValueError(f"a rate is a number per second, such as '0.083 /s', got '{x}'") from None
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or x <= 0:
        raise ValueError(f"a rate must be a positive number per second, got {x!r}")
    return float(x)


class RampSpec(StrictModel):
    start: Seconds = Field(ge=0, description="when the ramp starts (s)")
    to: float = Field(description="the value the ramp ends at (then held)")
    rate: Optional[Union[float, str]] = Field(
        None, description="change per second (with 'to'; or give 'end')"
    )
    end: Optional[Seconds] = Field(None, description="when 'to' is reached (instead of a rate)")

    @model_validator(mode="after")
    def _one_of(self):
        if (self.rate is None) == (self.end is None):
            raise ValueError("a ramp takes either 'rate' or 'end'")
        if self.rate is not None:
            self.rate = _rate(self.rate)
        if self.end is not None and self.end <= self.start:
            raise ValueError("ramp 'end' must come after 'start'")
        if magnitude_problem(self.to):
            raise ValueError(f"ramp 'to': {magnitude_problem(self.to)}")
        return self


class StepSpec(StrictModel):
    at: Seconds = Field(ge=0)
    value: float

    @model_validator(mode="after")
    def _finite(self):
        if magnitude_problem(self.value):
            raise ValueError(f"a step's value: {magnitude_problem(self.value)}")
        return self


class ScheduleSpec(StrictModel):
    """One variable's schedule: exactly one of ``ramp``, ``steps``, ``points``."""

    ramp: Optional[RampSpec] = None
    steps: Optional[list[StepSpec]] = Field(None, min_length=1)
    points: Optional[list[tuple[Seconds, float]]] = Field(None, min_length=1)

    @model_validator(mode="after")
    def _exactly_one(self):
        given = [k for k in ("ramp", "steps", "points") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "a schedule has exactly one of 'ramp', 'steps' or 'points'"
                + (f" (got {', '.join(given)})" if given else "")
            )
        if self.steps is not None and any(b.at <= a.at for a, b in zip(self.steps, self.steps[1:])):
            raise ValueError("steps must be in increasing order of 'at'")
        if self.points is not None:
            ts = [t for t, _ in self.points]
            if any(b < a for a, b in zip(ts, ts[1:])) or any(magnitude_problem(v) for _, v in self.points):
                raise ValueError(
                    "points must be [time, finite value] pairs in time order (values at most 1e9)"
                )
        return self


@dataclass(frozen=True)
class Schedule:
    """A variable as a piecewise-linear function of time: ``(times_s, values)``, held outside;
    equal consecutive times make a step."""

    variable: str
    times: tuple[float, ...]
    values: tuple[float, ...]

    def value(self, t: float) -> float:
        ts, vs = self.times, self.values
        if t < ts[0]:
            return vs[0]
        if t >= ts[-1]:
            return vs[-1]
        i = int(np.searchsorted(ts, t, side="right")) - 1  # last breakpoint at or before t
        t0, t1, v0, v1 = ts[i], ts[i + 1], vs[i], vs[i + 1]
        return v0 if t1 == t0 else v0 + (v1 - v0) * (t - t0) / (t1 - t0)

    @property
    def start(self) -> float:
        """The first time the value may differ from the constant run's."""
        return self.times[0]

    @property
    def end(self) -> float:
        return self.times[-1]

    def changing(self, t: float) -> bool:
        """Whether the value changes somewhere in [t, …) before the end."""
        return t < self.end

    def to_json(self) -> dict:
        return {"variable": self.variable, "times_s": list(self.times), "values": list(self.values)}


def _schedule(name: str, spec: ScheduleSpec, base: float) -> Schedule:
    if spec.ramp is not None:
        r = spec.ramp
        end = r.end if r.end is not None else r.start + abs(r.to - base) / r.rate
        return Schedule(name, (r.start, end), (base, r.to))
    if spec.steps is not None:
        ts, vs, v = [], [], base
        for s in spec.steps:
            ts += [s.at, s.at]
            vs += [v, s.value]
            v = s.value
        return Schedule(name, tuple(ts), tuple(vs))
    return Schedule(name, tuple(t for t, _ in spec.points), tuple(v for _, v in spec.points))


def make_schedules(specs: dict[str, ScheduleSpec], values: dict[str, float]) -> list[Schedule]:
    """Schedules from their specs, ramps starting at ``values`` (the run's variable values); an
    unknown variable is a :class:`SpecError` with a did-you-mean."""
    out = []
    for name, s in specs.items():
        if name not in values:
            raise SpecError(f"schedule: the network has no variable '{name}'" + did_you_mean(name, values))
        out.append(_schedule(name, s, float(values[name])))
    return out


def parse_ramp_option(text: str) -> tuple[str, ScheduleSpec]:
    """``--ramp NAME:START:END:TO`` → (name, schedule): from START to END (times: seconds, or with
    a unit — ``d:2:8:2.4`` and ``d:2s:8s:2.4`` are the same ramp) the variable goes linearly to TO,
    then holds it.  A rate in place of END says so by its unit: ``d:2s:0.083/s:2.6``."""
    parts = [p.strip() for p in text.split(":")]
    if len(parts) != 4 or not parts[0]:
        raise SpecError(
            f"--ramp expects NAME:START:END:TO (e.g. d:2:8:2.4, times in seconds or with a unit) or "
            f"NAME:START:RATE/s:TO (e.g. d:2:0.083/s:2.6), got '{text}'"
        )
    name, start, third, to = parts
    try:
        ramp = {"start": start, "to": float(to)}
        if third.replace(" ", "").endswith("/s"):
            ramp["rate"] = third
        else:
            ramp["end"] = third
        return name, ScheduleSpec(ramp=RampSpec(**ramp))
    except ValidationError as e:
        msg = e.errors()[0]["msg"].removeprefix("Value error, ")
        raise SpecError(f"--ramp {text}: {msg}") from None
    except (ValueError, TypeError) as e:
        raise SpecError(f"--ramp {text}: {e}") from None
