"""The spec language's document structure, as pydantic v2 models (no numpy, no semantics).

These models check shape: which keys exist, their types, required fields.  Unknown keys are
errors (``extra="forbid"``).  Meaning — do names resolve, do dimensions agree, do equations
parse — is checked afterwards by :mod:`neurodsl.lang.resolve`, which has the source positions.

Numbers that may carry units are typed :data:`QuantityLike` (a number or a string such as
``"20 pF"``); values that may be expressions of named variables are :data:`ValueLike` (a number, a
quantity or an expression string such as ``"2 * w_rg"``).
"""

from __future__ import annotations

import re
from typing import Any, ClassVar, Literal, Optional, Union

from pydantic import Field, field_validator, model_validator

from ..core.anatomy import PHASES
from ..core.errors import did_you_mean
from ..core.validation import StrictModel, versioned
from .input_schema import (
    DriveSpec,
    DriveTargetSpec,
    FeedbackInputSpec,
    FeedbackSpec,
    RampSpec,
    RecordedSpec,
    SignalSpec,
    StepSpec,
)
from .model_schema import (
    InputSpec,
    NeuronModelSpec,
    Number,
    ParamSpec,
    QuantityLike,
    StateVarSpec,
    ValueLike,
)

__all__ = [
    "StrictModel",
    "StateVarSpec",
    "ParamSpec",
    "InputSpec",
    "NeuronModelSpec",
    "VariableSpec",
    "PopulationSpec",
    "SynapseSpec",
    "SignalSpec",
    "RampSpec",
    "StepSpec",
    "DriveSpec",
    "DriveTargetSpec",
    "RecordedSpec",
    "FeedbackInputSpec",
    "FeedbackSpec",
    "MonitorSpec",
    "CircuitSpec",
    "CircuitPartSpec",
    "InstanceSpec",
    "InitialSpec",
    "NetworkSpec",
    "SimulationSpec",
]

# ----------------------------------------------------------------------------- networks


class VariableSpec(StrictModel):
    """A named variable in long form (what sweeps and the GA change)."""

    value: ValueLike
    min: Optional[Number] = None
    max: Optional[Number] = None
    description: Optional[str] = None


class PopulationSpec(StrictModel):
    """One activity-based population (a single non-spiking unit standing for a population)."""

    model: str
    parameters: dict[str, ValueLike] = Field(default_factory=dict)
    init: dict[str, ValueLike] = Field(default_factory=dict, description="initial state overrides")
    role: Optional[str] = Field(None, description="layer for drawing: drive, RG, PF, In, Mn, ...")
    phase: Optional[str] = Field(
        None,
        description="the half-centre side (flexor, extensor) or the step phase "
        "(swing, touchdown, stance, liftoff) the population is active in; figures "
        "colour and order by it",
    )
    description: Optional[str] = None

    @field_validator("phase")
    @classmethod
    def _known_phase(cls, v):
        if v is not None and v not in PHASES:
            raise ValueError(
                f"unknown phase '{v}'" + did_you_mean(v, PHASES) + f" (one of: {', '.join(PHASES)})"
            )
        return v


_ARROW = re.compile(r"^\s*(?P<src>[^\s]+)\s*(?P<arrow>->|-\||-o)\s*(?P<tgt>[^\s]+)\s*$")


class SynapseSpec(StrictModel):
    """``source → target`` with a weight; ``type`` names the target model's input kind.

    Shorthand: a one-key mapping ``{"RG-F -> In-F": 0.41}`` (excitatory) or
    ``{"In-E -| RG-F": 2.2}`` (inhibitory; ``-o`` is accepted too).
    """

    @classmethod
    def __get_pydantic_json_schema__(cls, core_schema, handler):
        """The JSON Schema admits both forms, so editors accept the documented shorthand."""
        long_form = handler(core_schema)
        if "$ref" in long_form:
            long_form = handler.resolve_ref_schema(long_form)
        shorthand = {
            "type": "object",
            "minProperties": 1,
            "maxProperties": 1,
            "additionalProperties": False,
            "patternProperties": {r"^\S+\s*(->|-\||-o)\s*\S+$": {"type": ["number", "string"]}},
            "description": "shorthand: 'SOURCE -> TARGET: weight' (excitatory) or "
            "'SOURCE -| TARGET: weight' (inhibitory)",
        }
        return {"title": "SynapseSpec", "anyOf": [dict(long_form), shorthand]}

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, data):
        if isinstance(data, str):
            hint = (
                " — is the ':' before the weight missing?"
                if any(a in data for a in ("->", "-|", "-o"))
                else ""
            )
            raise ValueError(
                f"a synapse is 'SOURCE -> TARGET: weight' (or -| for inhibitory), or the long form "
                f"with source, target, weight and type; got the text '{data}'{hint}"
            )
        if isinstance(data, dict) and len(data) == 1:
            ((k, w),) = data.items()
            m = _ARROW.match(str(k))
            if m:
                kind = "excitatory" if m.group("arrow") == "->" else "inhibitory"
                return {"source": m.group("src"), "target": m.group("tgt"), "weight": w, "type": kind}
            if k not in cls.model_fields:
                raise ValueError(
                    f"'{k}' is not a synapse: write 'SOURCE -> TARGET: weight' "
                    "(excitatory), 'SOURCE -| TARGET: weight' (inhibitory), or the long "
                    "form with source, target, weight and type"
                )
        return data

    source: Union[str, list[str]]
    target: Union[str, list[str]]
    weight: ValueLike
    type: str = Field(description="excitatory, inhibitory, or another input kind of the target model")
    description: Optional[str] = None


class MonitorSpec(StrictModel):
    populations: Union[Literal["all"], list[str]] = "all"
    variables: list[str] = Field(default_factory=lambda: ["out"])
    every: QuantityLike = Field(1.0, description="sampling interval (ms or with unit)")


class CircuitPartSpec(StrictModel):
    """An optional part of a circuit: items that only the instances naming the part in their
    ``parts`` get (the forelimb-only neurons of a limb circuit).  Its items may refer to the
    circuit's own populations; the circuit's other items may not refer to the part's."""

    description: Optional[str] = None
    populations: dict[str, PopulationSpec] = Field(default_factory=dict)
    synapses: list[SynapseSpec] = Field(default_factory=list)
    drives: dict[str, DriveSpec] = Field(default_factory=dict)
    feedback: dict[str, FeedbackSpec] = Field(default_factory=dict)
    motors: dict[str, str] = Field(default_factory=dict)


class CircuitSpec(StrictModel):
    """A reusable sub-network, instantiated with a prefix and parameter bindings."""

    description: Optional[str] = None
    parameters: dict[str, Optional[ValueLike]] = Field(
        default_factory=dict,
        description="local symbols with default values; null: every instance must bind it",
    )
    populations: dict[str, PopulationSpec] = Field(default_factory=dict)
    synapses: list[SynapseSpec] = Field(default_factory=list)
    drives: dict[str, DriveSpec] = Field(default_factory=dict)
    feedback: dict[str, FeedbackSpec] = Field(default_factory=dict)
    motors: dict[str, str] = Field(
        default_factory=dict, description="population -> body muscle it excites (e.g. Mn1: '${leg}.IP')"
    )
    parts: dict[str, CircuitPartSpec] = Field(
        default_factory=dict, description="optional parts, made only for the instances that name them"
    )


class InstanceSpec(StrictModel):
    circuit: str
    prefix: Optional[str] = Field(None, description="name prefix; default '<instance>.'")
    parameters: dict[str, ValueLike] = Field(default_factory=dict)
    parts: list[str] = Field(
        default_factory=list, description="the circuit's optional parts this instance has"
    )


class InitialSpec(StrictModel):
    """Initial states as data: a state file and per-population overrides, applied over the
    populations' own ``init`` (file first, then ``populations``)."""

    file: Optional[str] = Field(
        None, description="state file (population -> state -> value), relative to this file"
    )
    populations: dict[str, dict[str, ValueLike]] = Field(
        default_factory=dict, description="population name or shell pattern ('*.RG-F') -> state -> value"
    )


class NoiseSpec(StrictModel):
    """A noise current into one population (or every population a pattern matches).

    ``kind: ou`` (default) is an Ornstein-Uhlenbeck process of stationary std ``sigma`` and time
    constant ``tau``; ``kind: white`` is white noise whose average over 1 ms has std ``sigma``.  It
    enters the population's model through its input of synapse type ``noise`` (or the input named
    by ``input``), like a synaptic input of that type."""

    kind: Literal["ou", "white"] = Field("ou", description="ou (Ornstein-Uhlenbeck) or white")
    sigma: QuantityLike = Field(description="std of the current, e.g. '0.5 pA' (white: of its 1 ms average)")
    tau: Optional[QuantityLike] = Field(None, description="correlation time of an OU noise, e.g. '10 ms'")
    input: Optional[str] = Field(
        None, description="the model input it enters by (default: the input of type noise)"
    )

    @model_validator(mode="after")
    def _tau_for_ou(self):
        if self.kind == "ou" and self.tau is None:
            raise ValueError(
                "an Ornstein-Uhlenbeck noise needs 'tau' (its correlation time, e.g. '10 ms'); "
                "for white noise write 'kind: white'"
            )
        if self.kind == "white" and self.tau is not None:
            raise ValueError("white noise has no 'tau' (write 'kind: ou' for a correlated noise)")
        return self


class BodyBindingSpec(StrictModel):
    """The body a network runs on, and muscle parameters set from named variables.

    ``muscles`` maps a muscle name or a shell pattern over the body's flat muscle names
    (``"*"``, ``"*.IP"``, ``"LH.*"``) to parameter values (numbers or expressions of variables);
    later entries override earlier ones.  Parameters: F_max (N), k_stiff, l_eq, lambda.
    """

    spec: Optional[str] = Field(
        None, description="body spec file, relative to this file (default: bodies/cat.yaml)"
    )
    muscles: dict[str, dict[Literal["F_max", "k_stiff", "l_eq", "lambda"], ValueLike]] = Field(
        default_factory=dict
    )
    muscle_model: dict[Literal["k1"], ValueLike] = Field(
        default_factory=dict,
        description="constants shared by all muscles, e.g. k1 (width of F_P's knee, l/L_opt)",
    )


class SimulationSpec(StrictModel):
    """Defaults for ``neurodsl simulate``."""

    duration: QuantityLike = "10 s"
    dt: QuantityLike = "1 ms"
    method: str = "rk4"
    substeps: int = Field(1, description="integrator steps per macro step (>= 1; checked with the rest)")
    seed: int = 0


#: the versions of the language this package reads (the ``neurodsl:`` key of a network file)
LANGUAGE_VERSIONS = ("1", "1.0")


class IncludeSpec(StrictModel):
    """An included file, without some of the files it includes itself (to swap a part: the
    interlimb coupling of a CPG, say)."""

    file: str
    without: list[str] = Field(
        default_factory=list,
        description="files the included file includes, left out (paths relative to the included file)",
    )


class NetworkSpec(StrictModel):
    """A network file.  Every section is optional; ``include`` merges other files."""

    file_kind: ClassVar[str] = "a neurodsl network file"

    neurodsl: versioned(LANGUAGE_VERSIONS, "language") = Field(None, description="language version, e.g. '1'")
    name: Optional[str] = None
    description: Optional[str] = None
    include: list[Union[str, IncludeSpec]] = Field(
        default_factory=list, description="files merged into this one: a path, or {file, without: [paths]}"
    )
    models: dict[str, NeuronModelSpec] = Field(default_factory=dict)
    variables: dict[str, Union[VariableSpec, ValueLike]] = Field(default_factory=dict)
    circuits: dict[str, CircuitSpec] = Field(default_factory=dict)
    instances: dict[str, InstanceSpec] = Field(default_factory=dict)
    populations: dict[str, PopulationSpec] = Field(default_factory=dict)
    synapses: list[SynapseSpec] = Field(default_factory=list)
    drives: dict[str, DriveSpec] = Field(default_factory=dict)
    feedback: dict[str, FeedbackSpec] = Field(default_factory=dict)
    motors: dict[str, str] = Field(
        default_factory=dict,
        description="population -> body muscle it excites (motoneuron output = excitation)",
    )
    monitors: list[MonitorSpec] = Field(default_factory=list)
    initial: Optional[InitialSpec] = Field(None, description="initial states: a state file and overrides")
    noise: dict[str, NoiseSpec] = Field(
        default_factory=dict, description="population name or shell pattern ('*.RG-F') -> noise current"
    )
    body: Optional[BodyBindingSpec] = None
    simulation: Optional[SimulationSpec] = None
    metadata: dict[str, Any] = Field(default_factory=dict, description="free-form (sources, notes)")

    @field_validator("include")
    @classmethod
    def _no_empty(cls, v):
        for p in v:
            if not (p if isinstance(p, str) else p.file).strip():
                raise ValueError("empty include path")
        return v
