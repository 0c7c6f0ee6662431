"""Target files (``neurodsl_target: 1``): a motor pattern as published cat EMG timing, as data.

A motor-pattern target gives, per leg type (``fore``: LF and RF; ``hind``: LH and RH), where the
step cycle starts (``touchdown`` or ``liftoff``) and, per muscle of the body, its bursts as phases
of that cycle with a relative amplitude::

    neurodsl_target: 1
    kind: motor_pattern
    name: cat_emg_walk
    legs:
      hind:
        cycle_start: touchdown
        muscles:
          IP: {bursts: [{onset: 0.55, offset: 0.95, amplitude: 1.0}], source: yakovenko2002}
          VA: {bursts: [{onset: 0.93, offset: 0.45}]}
          GA: {bursts: []}                      # silent
          TA: {bursts: [{onset: null, offset: null}], why: "not recorded"}  # no data: not compared
    sources: {yakovenko2002: "Yakovenko S, ... (2002) J Neurophysiol 87:1542"}

Every problem is located (``file.yaml:line:col: path: message``).  :func:`load_target` gives the
:class:`~neurodsl.analysis.motor_pattern.MotorPattern` over the flat muscle names (``LH.IP``, ...)
that :func:`~neurodsl.analysis.motor_pattern.pattern_fit` compares a network with.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Optional, Union

from pydantic import ConfigDict, Field, RootModel, StrictFloat, StrictInt

from ..analysis.motor_pattern import BurstPhase, MotorPattern
from ..core.errors import Collector
from ..core.validation import StrictModel, validate_document, versioned
from ..core.yamlio import load_yaml

__all__ = [
    "TargetSpec",
    "KinematicsSpec",
    "TargetFile",
    "load_target",
    "load_kinematics",
    "target_model",
    "LEG_TYPES",
    "TARGET_VERSIONS",
]

TARGET_VERSIONS = ("1",)
#: leg type -> the legs it stands for
LEG_TYPES = {"fore": ("LF", "RF"), "hind": ("LH", "RH")}

Number = Union[StrictInt, StrictFloat]


class BurstSpec(StrictModel):
    onset: Optional[Number] = Field(
        ge=0,
        le=1,
        description="burst onset, fraction of the cycle from its start "
        "(null, with offset: no data for the muscle)",
    )
    offset: Optional[Number] = Field(
        ge=0,
        le=1,
        description="burst offset, fraction of the cycle (below onset: the burst spans the cycle start)",
    )
    amplitude: Optional[Number] = Field(1.0, ge=0, le=1, description="relative to the strongest burst")
    peak: Optional[Number] = Field(
        None, ge=0, le=1, description="phase of the burst's maximum (documentation)"
    )
    peak_between: Optional[list[Number]] = Field(
        None, description="phases bracketing the maximum (documentation)"
    )


class MuscleTarget(StrictModel):
    """A muscle's bursts (``[]``: silent; bursts with a null onset: no data, not compared), and where
    they come from."""

    bursts: list[BurstSpec] = Field(description="the bursts in the cycle")
    recorded_as: Optional[str] = Field(None, description="the real muscle the timing was recorded from")
    why: Optional[str] = Field(None, description="why there is no data (with the nearest evidence)")
    source: Optional[str] = Field(None, description="a key of 'sources'")
    where: Optional[str] = Field(None, description="table, figure or data file of the source")
    confidence: Optional[str] = Field(None, description="how the numbers were obtained (confidence_levels)")
    n_cycles: Optional[int] = None
    note: Optional[str] = None
    use: Optional[str] = None

    @property
    def has_data(self) -> bool:
        return not any(b.onset is None or b.offset is None for b in self.bursts)


class LegTarget(StrictModel):
    cycle_start: Literal["touchdown", "liftoff"] = "touchdown"
    muscles: dict[str, MuscleTarget] = Field(min_length=1)
    stance_fraction: Optional[Number] = Field(
        None, gt=0, lt=1, description="duty factor of the sources' cycles"
    )
    swing_fraction: Optional[Number] = None
    liftoff_phase: Optional[Number] = None
    period_s: Optional[Number] = None
    period_why: Optional[str] = None
    speed_m_s: Optional[Any] = None
    speed_why: Optional[str] = None
    locomotion: Optional[str] = None
    n_cycles: Optional[int] = None
    n_cats: Optional[int] = None
    source: Optional[str] = None
    where: Optional[str] = None
    confidence: Optional[str] = None
    other_recorded: dict[str, Any] = Field(
        default_factory=dict, description="recorded muscles the body lacks (documentation, not compared)"
    )
    note: Optional[str] = None


class TargetSpec(StrictModel):
    """A motor-pattern target file (see the module doc); further keys document where it comes from."""

    file_kind: ClassVar[str] = "a target file"

    neurodsl_target: versioned(TARGET_VERSIONS, "target file") = Field(1, description="target file version")
    kind: Literal["motor_pattern"]
    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    legs: dict[Literal["fore", "hind"], LegTarget] = Field(min_length=1)
    sources: dict[str, str] = Field(default_factory=dict)
    amplitude: Literal["muscle", "leg"] = Field(
        "muscle",
        description="what amplitudes are relative to: each "
        "muscle's strongest burst (EMG normalised "
        "per muscle) or the leg's",
    )
    method: Optional[dict[str, Any]] = None
    confidence_levels: Optional[dict[str, str]] = None
    phase_convention: Optional[str] = None
    not_obtained: Optional[list[dict[str, Any]]] = None
    notes: Optional[Any] = None


class KinematicsLeg(StrictModel):
    """The numbers of a leg type that the kinematic fitness terms and ``neurodsl summary`` read; the
    leg's further keys (events, phases, per-cat values, ...) document the source."""

    model_config = ConfigDict(extra="allow")

    cycle_start: Literal["touchdown", "liftoff"] = "touchdown"
    joint_range_deg: dict[str, Number] = Field(min_length=1)
    stance_fraction: Number = Field(gt=0, lt=1)
    period_s: Optional[Number] = Field(None, gt=0)
    speed_m_s: Optional[Number] = Field(None, gt=0)
    stride_length_m: Optional[Number] = Field(None, gt=0)
    source: Optional[str] = None


class KinematicsSpec(StrictModel):
    """A kinematics target file (``kind: kinematics``): per leg type, joint ranges and gait timing."""

    file_kind: ClassVar[str] = "a target file"

    model_config = ConfigDict(extra="allow")

    neurodsl_target: versioned(TARGET_VERSIONS, "target file") = Field(1, description="target file version")
    kind: Literal["kinematics"]
    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    legs: dict[Literal["fore", "hind"], KinematicsLeg] = Field(min_length=1)
    sources: dict[str, str] = Field(default_factory=dict)


class TargetFile(RootModel[Annotated[Union[TargetSpec, KinematicsSpec], Field(discriminator="kind")]]):
    """Any target file: a motor pattern or kinematics, told apart by ``kind`` (the file kind's schema)."""


def target_model(data) -> type:
    """The model of a target document by its ``kind``."""
    return KinematicsSpec if isinstance(data, dict) and data.get("kind") == "kinematics" else TargetSpec


def load_kinematics(path: str | Path) -> KinematicsSpec:
    """A kinematics target file, checked (located errors)."""
    doc = load_yaml(Path(path))
    spec = validate_document(doc, KinematicsSpec)
    _check_sources(spec.legs.items(), spec.sources, doc.source, Collector()).raise_if_errors()
    return spec


def _check_sources(legs, sources: dict, src, c: Collector) -> Collector:
    for lt, leg in legs:
        if leg.source is not None and leg.source not in sources:
            c.add(src.diag(("legs", lt, "source"), f"no source '{leg.source}' in 'sources'"))
    return c


def load_target(path: str | Path, muscles: list[str] | None = None) -> MotorPattern:
    """The motor pattern of a target file over flat muscle names (muscles without data left out);
    ``muscles`` (the body's flat names), when given, must contain every muscle the file names."""
    doc = load_yaml(Path(path))
    spec = validate_document(doc, TargetSpec)
    src, c = doc.source, Collector()
    bursts: dict[str, list[BurstPhase]] = {}
    starts: dict[str, str] = {}
    for lt, leg_spec in spec.legs.items():
        for name, m in leg_spec.muscles.items():
            where = ("legs", lt, "muscles", name)
            if m.source is not None and m.source not in spec.sources:
                c.add(src.diag(where + ("source",), f"no source '{m.source}' in 'sources'"))
            for leg in LEG_TYPES[lt]:
                flat = f"{leg}.{name}"
                if muscles is not None and flat not in muscles:
                    c.add(src.diag(where, f"the body has no muscle '{flat}'", key=True))
                    break
                if not m.has_data:
                    continue  # no data: not compared
                bursts[flat] = [
                    BurstPhase(
                        float(b.onset) % 1.0,
                        float(b.offset) % 1.0,
                        1.0 if b.amplitude is None else float(b.amplitude),
                    )
                    for b in m.bursts
                ]
                starts[leg] = leg_spec.cycle_start
            for i, b in enumerate(m.bursts if m.has_data else []):
                if math.isclose(float(b.onset) % 1.0, float(b.offset) % 1.0):
                    c.add(
                        src.diag(where + ("bursts", i), "a burst needs onset and offset at different phases")
                    )
    _check_sources(spec.legs.items(), spec.sources, src, c).raise_if_errors()
    return MotorPattern(bursts, starts, spec.name, spec.amplitude)
