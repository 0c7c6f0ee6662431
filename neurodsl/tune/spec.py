"""The tuning spec (``tunes/*.yaml``): which variables to tune, within what bounds, on which task,
with which fitness and optimiser.  Loaded like every other neurodsl file: pydantic for the shape,
then semantic checks; every problem is reported as ``file.yaml:line:col: dotted.path: message``,
with a did-you-mean for an unknown variable name.

A spec::

    network: ../networks/habu2019_cat.yaml      # relative to this file
    variables: {w_load: 1.0}                     # fixed overrides (not tuned)
    parameters:                                  # name (or glob) -> bounds
      "*": spec                                  # every variable with min and max in the network
      d: [1.8, 2.4]                              # absolute [lo, hi]
      lam: ±20 %                                 # relative to the current value (∩ the spec's min/max)
      k_stiff: {bounds: spec, init: 0.08}        # another start value
    initial: {distribution: gaussian, spread: 10 %, relative_to: range, include_current: true}
    optimizer: {method: ga, population: 300, generations: 50, seed: 1, elites: 2, alpha: 0.5,
                locus_rate: 0.3, pair_rate: 1.0}
    task: {name: flat, options: {}, duration: 10 s}
    evaluation: {seeds: [0, 1, 2], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
    fitness:
      locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s}
      target_speed: {weight: 2, target: 0.5 m/s}

``parameters`` may also be ``all`` (every variable that declares both ``min`` and ``max``) or a list
of names (each with the spec's min/max).  Bare durations are seconds, bare speeds m/s, bare angles
rad, bare voltages mV.  Loading and the checks against the network: :mod:`neurodsl.tune.problem`.
"""

from __future__ import annotations

import math
import re
from typing import Any, ClassVar, Literal, Optional, Union

from pydantic import Field, field_validator

from ..analysis.naming import LEGS
from ..body.task_options import MAX_SUPPORT
from ..core.errors import did_you_mean
from ..core.units import ANGLE, DIMENSIONLESS, LENGTH, TIME, VOLTAGE
from ..core.validation import StrictModel, quantity, versioned
from .checkpoint import MAX_GENERATIONS, MAX_POPULATION
from .optim import OPTIMIZERS

__all__ = [
    "TuneSpec",
    "FitnessSpec",
    "GatesSpec",
    "TaskSpec",
    "EvaluationSpec",
    "AlsoTask",
    "OptimizerSpec",
    "parse_bound",
    "with_default_terms",
    "NETWORK_TASK",
    "ADDITIVE_TERMS",
]

NETWORK_TASK = "network"


Seconds = quantity(TIME, "a time", "s", "0.5 s")
Speed = quantity(LENGTH / TIME, "a speed", "m/s", "0.55 m/s")
Angle = quantity(ANGLE, "an angle", "rad", "20 deg")
MilliVolt = quantity(VOLTAGE, "a voltage", "mV", "1 mV")
Fraction = quantity(DIMENSIONLESS, "a fraction", "", "0.3")
Meters = quantity(LENGTH, "a length", "m", "24 cm")


class ParamSpec(StrictModel):
    bounds: Union[str, list[float]] = "spec"
    init: Optional[float] = None


BoundLike = Union[str, list[float], ParamSpec]


class InitialSpec(StrictModel):
    """Initial population around the current values (the paper: 'randomly generated near' them)."""

    distribution: Literal["gaussian", "uniform"] = "gaussian"
    spread: Fraction = Field(0.1, ge=0, description="std (gaussian) or half-width (uniform)")
    relative_to: Literal["range", "value"] = "range"
    include_current: bool = True
    values: Optional[str] = Field(
        None,
        description="a variable file (e.g. an earlier run's best.yaml, relative to "
        "this file): the tuned variables start at its values, the "
        "others are held at them",
    )


class OptimizerSpec(StrictModel):
    """The optimiser and its settings; ``method`` names one of :data:`neurodsl.tune.optim.OPTIMIZERS`."""

    method: str = Field("ga", description="an optimiser of neurodsl.tune.optim.OPTIMIZERS: ga or cmaes")
    population: int = Field(300, ge=2, le=MAX_POPULATION)
    generations: int = Field(50, ge=1, le=MAX_GENERATIONS)
    seed: int = 0
    elites: int = Field(2, ge=0)
    alpha: float = Field(0.5, ge=0, description="BLX-alpha: children in [lo - a I, hi + a I]")
    locus_rate: Fraction = Field(0.3, ge=0, le=1, description="probability that a gene is crossed")
    pair_rate: Fraction = Field(1.0, ge=0, le=1, description="probability that a pair is crossed")
    sigma0: Fraction = Field(0.2, gt=0, description="CMA-ES initial step, fraction of each range")

    @field_validator("method")
    @classmethod
    def _known(cls, v: str) -> str:
        if v not in OPTIMIZERS:
            raise ValueError(
                f"unknown optimiser '{v}'"
                + did_you_mean(v, OPTIMIZERS)
                + f" (optimisers: {', '.join(OPTIMIZERS)})"
            )
        return v


class TaskSpec(StrictModel):
    name: str = "flat"
    options: dict[str, Any] = Field(default_factory=dict)
    duration: Seconds = Field(10.0, gt=0)
    record_every: int = Field(10, ge=1, description="physics steps between samples of the traces")
    fall_height_fraction: float = Field(0.6, gt=0, lt=1)
    fall_height: Optional[Meters] = Field(
        None, gt=0, description="absolute torso height (m) below which the cat has fallen"
    )
    fall_angle: Angle = Field(math.radians(45.0), gt=0)
    stop_on_fall: bool = True
    method: Optional[str] = Field(None, description="neural integrator (default: the network spec's)")
    substeps: Optional[int] = Field(
        None, ge=1, description="neural steps per physics step (default: the spec's)"
    )
    support_schedule: Optional[list[tuple[int, float]]] = Field(
        None,
        description="[generation, fraction] pairs: the body-weight support from that generation on, in place "
        "of options.support (lowered as the search goes, e.g. [[0, 0.6], [20, 0.3], [40, 0.1], "
        "[60, 0.0]]); the first pair at generation 0, generations increasing",
    )

    @field_validator("support_schedule")
    @classmethod
    def _schedule(cls, v):
        if v is None:
            return v

        gens = [g for g, _ in v]
        if not v or gens[0] != 0 or any(b <= a for a, b in zip(gens, gens[1:])):
            raise ValueError("the schedule starts at generation 0 and its generations increase")
        bad = [f for _, f in v if not (math.isfinite(f) and 0.0 <= f <= MAX_SUPPORT)]
        if bad:
            raise ValueError(
                f"a support is a fraction of the body weight from 0 to {MAX_SUPPORT}, not {bad[0]}"
            )
        return v

    def support_at(self, generation: int) -> Optional[float]:
        """The support of a generation by :attr:`support_schedule` (None without one)."""
        if self.support_schedule is None:
            return None
        return float([f for g, f in self.support_schedule if g <= generation][-1])


class AlsoTask(StrictModel):
    """A further body task every candidate is run on (terrain, perturbation), with the main task's
    duration, sampling and fall criteria; ``seeds`` default to ``evaluation.seeds``."""

    name: str
    options: dict[str, Any] = Field(default_factory=dict)
    seeds: Optional[list[int]] = Field(None, min_length=1)
    variables: dict[str, float] = Field(
        default_factory=dict,
        description="network variables set over the candidate's values for these runs "
        "(e.g. another descending drive d)",
    )
    duration: Optional[Seconds] = Field(None, gt=0, description="run length (default: the main task's)")
    fitness: Optional["FitnessSpec"] = Field(
        None, description="the fitness of these runs (default: the main one)"
    )


class EvaluationSpec(StrictModel):
    seeds: list[int] = Field(default_factory=lambda: [0], min_length=1)
    posture_noise: Angle = Field(0.0, ge=0, description="std of joint-angle perturbations")
    neural_noise: MilliVolt = Field(0.0, ge=0, description="std of initial membrane potentials")
    aggregate: Literal["mean", "min"] = "mean"
    also: list[AlsoTask] = Field(
        default_factory=list, description="further tasks; every run counts in the aggregate"
    )


class LocomotionTerm(StrictModel):
    weight: float = Field(1.0, ge=0)
    min_speed: Speed = 0.05
    window: Seconds = Field(0.5, gt=0)
    settle: Seconds = Field(0.5, ge=0, description="windows ending before settle + window are ignored")
    mode: Literal["longest", "from_start"] = "longest"


class SurvivalTerm(StrictModel):
    weight: float = Field(1.0, ge=0)


class TargetSpeedTerm(StrictModel):
    weight: float = Field(1.0, ge=0)
    target: Speed


class DistanceTerm(StrictModel):
    weight: float = Field(1.0, ge=0)


class RollTerm(StrictModel):
    weight: float = Field(1.0, ge=0)


class CotTerm(StrictModel):
    weight: float = Field(1.0, ge=0)


class MotorPatternTerm(StrictModel):
    """The fit of the motoneuron outputs to the target motor pattern, in [0, 1]
    (:func:`neurodsl.analysis.motor_pattern.pattern_fit`; the ``motor_pattern`` task)."""

    weight: float = Field(1.0, ge=0)


class PeriodTerm(StrictModel):
    weight: float = Field(1.0, ge=0)
    population: str = "RG-F"
    target: Seconds = Field(gt=0)
    transient: Seconds = Field(1.0, ge=0)


class RhythmGate(StrictModel):
    """Fraction of the expected bursts of ``population`` (``{leg}`` is replaced by each leg) in the
    leg with the fewest: (t_up − transient) / min(T, max_period) − 1 bursts are expected."""

    population: str = "{leg}.RG-F"
    legs: list[str] = Field(default_factory=lambda: list(LEGS), min_length=1)
    transient: Seconds = Field(1.0, ge=0)
    max_period: Seconds = Field(0.8, gt=0, description="a slower rhythm is expected to burst at this period")


class PeriodGate(StrictModel):
    """1 for a mean burst period of the rhythm gate's population in [min, max], else (T/min)^power
    or (max/T)^power."""

    min: Seconds = Field(gt=0)
    max: Seconds = Field(gt=0)
    power: float = Field(4.0, ge=0)


class PhaseOrderGate(StrictModel):
    """floor + (1 − floor) × the fraction of ``{leg}.RG-F`` cycles in which the PF neurons
    (``{leg}.PFsw``, PFtd, PFst, PFlo) burst in the order sw → td → st → lo
    (:func:`neurodsl.analysis.loop.pf_phase_order`)."""

    floor: Fraction = Field(0.3, ge=0, le=1)


class SingleStanceGate(StrictModel):
    """(mean over the legs of min(1, tolerance × cycles / stances, tolerance × stances / cycles))^power:
    one stance per CPG cycle (a leg without stances, or without bursts, scores 0); stances from the
    foot load as in the gait analysis (gaps shorter than ``min_duration`` merged)."""

    power: float = Field(4.0, ge=0)
    tolerance: float = Field(1.15, ge=1.0)
    load_threshold: float = Field(0.02, gt=0, lt=1, description="fraction of body weight")
    min_duration: Seconds = Field(0.03, ge=0)


class SpeedGate(StrictModel):
    """min(1, v̄ / target)^power, v̄ the mean forward speed from ``settle`` to the fall or the end;
    with ``max``, also (max / v̄)^power above it (a speed band, e.g. for a low drive)."""

    target: Speed = Field(gt=0)
    max: Optional[Speed] = Field(None, gt=0, description="speeds above this are scored down too")
    power: float = Field(2.0, ge=0)


class DutyGate(StrictModel):
    """min(1, D / min)^power, D the mean duty factor over the legs (stance / cycle, footfalls from
    the foot load after the rhythm gate's transient; 0 without complete cycles)."""

    min: Fraction = Field(gt=0, le=1)
    power: float = Field(2.0, ge=0)


class StraightGate(StrictModel):
    """min(1, max_drift / drift)^power, drift = |Δy| / Δx of the torso from ``settle`` to the end
    (the lateral drift as a fraction of the distance walked)."""

    max_drift: Fraction = Field(0.02, gt=0)
    power: float = Field(1.0, ge=0)


class RangeGate(StrictModel):
    """min(1, R / min)^power, R the smallest range of motion (max − min of the joint angle after the
    rhythm gate's transient) over ``joints`` (sensor stems such as ``LH.knee``)."""

    joints: list[str] = Field(min_length=1)
    min: Angle = Field(gt=0)
    power: float = Field(1.0, ge=0)


class ClearanceGate(StrictModel):
    """min(1, c / min)^power, c the smallest over ``legs`` of the median paw clearance in swing: a
    swing's highest paw point above the paw's median height in the stance before it (``{leg}.foot.z``;
    stances from the foot load as in the single-stance gate); a leg without a complete stride: 0."""

    legs: list[str] = Field(default_factory=lambda: ["LH", "RH"], min_length=1)
    min: Meters = Field(gt=0)
    power: float = Field(1.0, ge=0)


class GatesSpec(StrictModel):
    rhythm: Optional[RhythmGate] = None
    period: Optional[PeriodGate] = None
    phase_order: Optional[PhaseOrderGate] = None
    single_stance: Optional[SingleStanceGate] = None
    speed: Optional[SpeedGate] = None
    duty: Optional[DutyGate] = None
    straight: Optional[StraightGate] = None
    range: Optional[RangeGate] = None
    clearance: Optional[ClearanceGate] = None

    @property
    def rhythm_spec(self) -> RhythmGate:
        """The rhythm gate's settings (its defaults when it is not asked for)."""
        return self.rhythm or RhythmGate()

    @property
    def needs_bursts(self) -> bool:
        """Whether some gate counts the rhythm population's bursts."""
        return any(
            g is not None for g in (self.rhythm, self.period, self.phase_order, self.single_stance, self.duty)
        )


class FitnessSpec(StrictModel):
    locomotion_time: Optional[LocomotionTerm] = None
    survival: Optional[SurvivalTerm] = None
    target_speed: Optional[TargetSpeedTerm] = None
    distance: Optional[DistanceTerm] = None
    roll: Optional[RollTerm] = None
    cost_of_transport: Optional[CotTerm] = None
    period: Optional[PeriodTerm] = None
    motor_pattern: Optional[MotorPatternTerm] = None
    gates: Optional[GatesSpec] = Field(
        None, description="factors in [0, 1] that multiply the sum of the terms"
    )


AlsoTask.model_rebuild()
EvaluationSpec.model_rebuild()

#: the terms that only add to the fitness (gates may multiply only these)
ADDITIVE_TERMS = ("locomotion_time", "survival", "distance")


class TuneSpec(StrictModel):
    file_kind: ClassVar[str] = "a tuning spec"
    neurodsl_tune: versioned(("1",), "tuning spec") = Field(None, description="tuning spec version")
    description: Optional[str] = None
    network: str
    variables: dict[str, float] = Field(default_factory=dict)
    parameters: Union[str, list[str], dict[str, BoundLike]]
    initial: InitialSpec = Field(default_factory=InitialSpec)
    optimizer: OptimizerSpec = Field(default_factory=OptimizerSpec)
    task: TaskSpec = Field(default_factory=TaskSpec)
    evaluation: EvaluationSpec = Field(default_factory=EvaluationSpec)
    fitness: Optional[FitnessSpec] = None


_REL = re.compile(r"^\s*(?:±|\+/?-|\+-)?\s*([0-9]*\.?[0-9]+)\s*%\s*$")


def parse_bound(text: str) -> Optional[float]:
    """``"±20 %"``, ``"+-20%"``, ``"20 %"`` → 0.2; anything else → None."""
    m = _REL.match(text)
    return float(m.group(1)) / 100.0 if m else None


def _has_terms(f: Optional[FitnessSpec]) -> bool:
    return f is not None and any(getattr(f, k) is not None for k in FitnessSpec.model_fields if k != "gates")


def with_default_terms(f: Optional[FitnessSpec]) -> FitnessSpec:
    """``f``, or — when it names no term — the paper's locomotion time with ``f``'s gates."""
    if _has_terms(f):
        return f
    return FitnessSpec(locomotion_time=LocomotionTerm(), gates=f.gates if f is not None else None)
