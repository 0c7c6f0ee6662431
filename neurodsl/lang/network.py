"""The resolved network: what the language hands to the graph, the compiler and the closed loop.

Plain Python data: names, :class:`~neurodsl.lang.ir.Expr` values over the named variables, and
where each item was written (:class:`Where`, for located diagnostics long after loading).
:func:`neurodsl.lang.resolve.load_network` builds it; nothing here reads files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Optional

from ..core.errors import Diagnostic, SpecError, did_you_mean
from ..core.units import Dim, magnitude_problem
from ..core.yamlio import SourceMap
from .algebra import free_symbols
from .ir import Expr
from .model import ModelIR
from .numeric import evaluate
from .schema import SimulationSpec

__all__ = [
    "Where",
    "Value",
    "Variable",
    "Population",
    "Synapse",
    "Signal",
    "Drive",
    "FeedbackInput",
    "Feedback",
    "Monitor",
    "BodyBinding",
    "MUSCLE_MODEL",
    "ResolvedNetwork",
    "variable_order",
]


@dataclass(frozen=True)
class Where:
    """Where an item was written: a file and the path inside it."""

    file: str
    path: tuple

    def child(self, *parts) -> Where:
        """The place of a part of this item (``where.child("targets", name)``)."""
        return Where(self.file, self.path + parts)

    def diag(
        self, sources: dict[str, SourceMap], message: str, severity: str = "error", key: bool = False
    ) -> Diagnostic:
        sm = sources.get(self.file)
        if sm is None:
            return Diagnostic(message, self.file, 0, 0, self.path, severity)
        return sm.diag(self.path, message, key=key, severity=severity)


@dataclass
class Value:
    """A parsed value: an expression over named variables, and its dimension if it was stated.

    A circuit parameter's value also knows where it was bound (``bound_at``: the instance's
    binding, or the circuit's default) and what binding it is (``bound_as``), so that a problem
    with its use inside the circuit is reported where the value was written."""

    expr: Expr
    dim: Optional[Dim] = None
    bound_at: Optional[Where] = None
    bound_as: Optional[str] = None


@dataclass
class Variable:
    """A named variable of the network: the values that ``--set``, variable files and tuning change."""

    name: str
    expr: Expr
    min: Optional[float] = None
    max: Optional[float] = None
    description: Optional[str] = None
    where: Optional[Where] = None
    dim: Optional[Dim] = None  # when the value was written with a unit


@dataclass
class Population:
    name: str
    model: str
    params: dict[str, Value]
    init: dict[str, Value]
    role: Optional[str]
    instance: Optional[str]
    where: Where
    description: Optional[str] = None
    phase: Optional[str] = None  # flexor/extensor side or step phase (core.anatomy.PHASES)


@dataclass
class Synapse:
    source: str
    target: str
    weight: Expr
    type: str
    where: Where
    instance: Optional[str] = None


@dataclass
class Signal:
    """value(t): ``value`` before ``ramp``/``steps``; ramp linear from (start, value) to (end, to)."""

    value: Expr
    ramp: Optional[tuple[float, float, Expr]] = None  # start ms, end ms, final value
    steps: list[tuple[float, Expr]] = field(default_factory=list)


@dataclass
class Drive:
    """A time signal sent to populations, each with a gain; ``type`` is the synapse type its
    targets take it by, unless ``types`` names another for a target (one drive, declared once,
    may excite some populations and inhibit others)."""

    name: str
    signal: Signal
    type: str
    targets: list[tuple[str, Expr, Where]]
    where: Where
    types: dict[str, str] = field(default_factory=dict)  # target -> synapse type, where not ``type``

    def type_of(self, target: str) -> str:
        """The synapse type by which ``target`` takes this drive."""
        return self.types.get(target, self.type)


@dataclass
class FeedbackInput:
    symbol: str
    kind: str  # sensor | constant | recorded
    sensor: Optional[str] = None
    value: Optional[Expr] = None
    recorded: Optional[tuple[str, str, str]] = None  # file, key, time key
    scale: float = 1.0  # multiplies the sensor value into canonical units
    where: Optional[Where] = None


@dataclass
class Feedback:
    name: str
    inputs: list[FeedbackInput]
    transform: Expr
    params: dict[str, Expr]
    targets: list[tuple[str, Expr, Where]]
    type: str
    delay_ms: float
    where: Where
    instance: Optional[str] = None


@dataclass
class Monitor:
    populations: list[str] | str
    variables: list[str]
    every_ms: float
    where: Where


#: the pattern of a :class:`BodyBinding` that sets a constant shared by all muscles (``body.muscle_model``)
MUSCLE_MODEL = "<model>"


class BodyBinding(NamedTuple):
    """A muscle parameter set from the network's variables (the spec's ``body`` section).

    ``pattern`` is a muscle name or shell pattern over the body's muscle names (``"*.IP"``), or
    :data:`MUSCLE_MODEL` for a constant of the muscle model (``k1``).  A named tuple, so that
    ``for pattern, param, expr, where in net.body_params`` keeps working.
    """

    pattern: str
    param: str
    expr: Expr
    where: Where

    @property
    def is_model_constant(self) -> bool:
        return self.pattern == MUSCLE_MODEL


@dataclass
class ResolvedNetwork:
    """A whole network, names resolved, values as expressions over :attr:`variables`."""

    name: str
    description: str
    file: str
    variables: dict[str, Variable]
    models: dict[str, ModelIR]
    populations: dict[str, Population]
    synapses: list[Synapse]
    drives: dict[str, Drive]
    feedback: dict[str, Feedback]
    monitors: list[Monitor]
    simulation: SimulationSpec
    instances: dict[str, str]  # instance -> circuit
    motors: dict[str, tuple[str, Where]]  # population -> (muscle name, where written)
    sources: dict[str, SourceMap]
    files: list[str]
    metadata: dict[str, Any]
    warnings: list[Diagnostic] = field(default_factory=list)
    body_spec: Optional[str] = None  # body file named by the spec (resolved path)
    body_params: list[BodyBinding] = field(default_factory=list)
    noise: dict[str, Any] = field(default_factory=dict)  # population -> lang.noise.Noise

    def variable_values(self, overrides: dict[str, float] | None = None) -> dict[str, float]:
        """Numeric value of every named variable (in dependency order), with ``overrides``; a name
        the network does not have is a :class:`SpecError` (with its did-you-mean)."""
        overrides = dict(overrides or {})
        unknown = [k for k in overrides if k not in self.variables]
        if unknown:
            raise SpecError(f"unknown variable '{unknown[0]}'" + did_you_mean(unknown[0], self.variables))
        env: dict[str, float] = {}
        for name in variable_order(self.variables):
            env[name] = (
                float(overrides[name])
                if name in overrides
                else float(evaluate(self.variables[name].expr, env))
            )
            problem = magnitude_problem(env[name])
            if problem is not None:
                v = self.variables[name]
                given = " (the value given for it)" if name in overrides else ""
                msg = (
                    f"variable '{name}'{given} evaluates to {env[name]} (not a finite number)"
                    if not math.isfinite(env[name])
                    else f"variable '{name}'{given}: {problem}"
                )
                raise SpecError(v.where.diag(self.sources, msg) if v.where and not given else msg)
        return env


def variable_order(variables: dict[str, Variable]) -> list[str]:
    """The variables' names, each after the variables its value refers to."""
    order, mark = [], {}

    def visit(n):
        if mark.get(n):
            return
        mark[n] = 1
        for s in sorted(free_symbols(variables[n].expr)):
            if s in variables and not mark.get(s):
                visit(s)
        order.append(n)

    for n in variables:
        visit(n)
    return order
