"""Experiment specs (``protocols/*.yaml``): a protocol of the paper as data.

An experiment names a network (and value sets of it), a body task, a grid of conditions, the
repetitions that turn single runs into a rate (seeds, gait phases of a contact), how long each run
lasts, what counts as success and which metrics to report::

    neurodsl_experiment: 1
    name: pendulum_front
    description: a bob on a 0.5 m string hits the walking cat's front end
    paper: {claim: "survives a 2.0 kg frontal impact", value: 2.0, unit: kg, figure: "Fig. 15"}
    network: ../networks/habu2019_cat.yaml
    variants: {high Fp: {}, low Fp: {variables: ../networks/habu2019_cat.low_fp.yaml}}
    task: {name: pendulum, options: {side: front}}
    duration: 8 s
    conditions: {mass: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]}
    repeat: {seeds: [0, 1, 2], phases: 8, phase_leg: LF}
    success: {no_fall: true, min_speed: 0.1 m/s}
    metrics: [speed_mps, period_s, duty_factor, gait, drift]

Condition keys are task options (``angle``, ``mass``, ``height``…) or network variables (``d``,
``lam``…); every combination of their values is run, for every variant, seed and phase.  Bare
times are seconds, speeds m/s, angles rad, voltages mV.  Loaded like every neurodsl file: every
problem located as ``file.yaml:line:col: path: message`` with a did-you-mean
(:func:`load_experiment`).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal, Optional, Union

from pydantic import Field, StrictFloat, StrictInt

from ..analysis.naming import LEGS
from ..body.task_options import TASK_DEFAULTS, check_task_options
from ..core import integrators, paths
from ..core.errors import Collector, Diagnostic, SpecError, did_you_mean
from ..core.units import ANGLE, DIMENSIONLESS, LENGTH, TIME, VOLTAGE
from ..core.validation import StrictModel, quantity, validate_document, versioned
from ..core.yamlio import Document, load_yaml, relocated
from ..lang.resolve import load_network
from ..lang.schedule import ScheduleSpec
from ..lang.varfile import load_variables
from .metrics import METRICS
from .protocols import aimed_tasks

__all__ = [
    "ExperimentSpec",
    "Experiment",
    "load_experiment",
    "AIMED_TASKS",
    "shipped_dir",
    "shipped_experiments",
]

Seconds = quantity(TIME, "a time", "s", "8 s")
Speed = quantity(LENGTH / TIME, "a speed", "m/s", "0.1 m/s")
Angle = quantity(ANGLE, "an angle", "rad", "0.02 rad")
MilliVolt = quantity(VOLTAGE, "a voltage", "mV", "1 mV")
Fraction = quantity(DIMENSIONLESS, "a fraction", "", "0.02")
Scalar = Union[StrictInt, StrictFloat, str]

#: tasks whose perturbation is aimed at a phase of the gait cycle (``repeat.phases``): those whose
#: protocol aims (:mod:`.protocols`)
AIMED_TASKS = aimed_tasks()


class PaperResult(StrictModel):
    """The paper's result this experiment reproduces, and how ours is held against it:

    * ``largest``: the largest value of ``condition`` below which every condition passes (at
      least ``rate`` of its runs succeed, at that value and at every smaller one), against
      ``value`` (reproduced when ours is at least the paper's);
    * ``speed_range``: the mean speeds of the successful runs over the conditions, against
      ``value``..``value_max`` (reproduced when ours spans the paper's range and rises with the
      condition);
    * ``all``: at least ``rate`` of all runs succeed."""

    claim: str = Field(description="the result in words, e.g. 'climbs a 9 deg slope with high Fp'")
    measure: Literal["largest", "speed_range", "all"] = "all"
    value: Optional[float] = Field(
        None, description="the paper's number (the largest condition survived, ...)"
    )
    value_max: Optional[float] = Field(None, description="the upper end of the paper's range (speed_range)")
    unit: str = ""
    figure: Optional[str] = None
    condition: Optional[str] = Field(None, description="the condition the value is of (e.g. 'angle')")
    variant: Optional[str] = Field(None, description="the variant it is about (default: the first)")
    rate: float = Field(0.875, gt=0, le=1, description="the success rate that counts (7 of 8)")


class VariantSpec(StrictModel):
    variables: Union[str, dict[str, float], None] = Field(None, description="a variable file or values")
    description: str = ""


class TaskRef(StrictModel):
    name: str
    options: dict[str, Any] = Field(default_factory=dict)


class RepeatSpec(StrictModel):
    seeds: list[StrictInt] = Field(default_factory=lambda: [0], min_length=1, max_length=1000)
    posture_noise: Angle = Field(0.0, ge=0, le=0.5, description="std of the initial joint angles")
    neural_noise: MilliVolt = Field(0.0, ge=0, le=50, description="std of the initial membrane potentials")
    phases: int = Field(0, ge=0, le=64, description="contact phases over one gait cycle (pendulum, step)")
    phase_leg: Literal[LEGS] = Field("LF", description="whose gait cycle the phases are of")
    aim_after: Seconds = Field(3.0, gt=0, description="the aimed cycle is the first to start after this time")


class SuccessSpec(StrictModel):
    no_fall: bool = True
    min_speed: Optional[Speed] = Field(None, description="mean forward speed after the transient")
    max_drift: Optional[Fraction] = Field(
        None, gt=0, description="lateral drift as a fraction of the distance"
    )
    on_course: bool = Field(
        True, description="task-specific: the bob hit the cat; the left feet stayed on the strip"
    )


class ExperimentSpec(StrictModel):
    file_kind: ClassVar[str] = "an experiment file"
    neurodsl_experiment: versioned(("1",), "experiment file") = 1
    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    paper: Optional[PaperResult] = None
    network: str
    variables: Union[str, dict[str, float], None] = Field(None, description="values on top of the network's")
    variants: dict[str, VariantSpec] = Field(default_factory=dict, description="named value sets compared")
    task: TaskRef
    duration: Seconds = Field(gt=0, le=600)
    transient: Seconds = Field(2.0, ge=0, description="ignored by the metrics")
    conditions: dict[str, list[Scalar]] = Field(default_factory=dict)
    repeat: RepeatSpec = Field(default_factory=RepeatSpec)
    schedule: dict[str, ScheduleSpec] = Field(default_factory=dict)
    success: SuccessSpec = Field(default_factory=SuccessSpec)
    metrics: list[str] = Field(
        default_factory=lambda: ["speed_mps", "period_s", "duty_factor", "gait", "drift"]
    )
    keep_traces: Literal["first", "all", "none"] = Field(
        "first", description="run folders kept: the first repetition of every condition, all, or none"
    )
    record_every: int = Field(10, ge=1, le=1000, description="physics steps between recorded rows")
    method: Optional[str] = None
    substeps: Optional[StrictInt] = Field(None, ge=1)


@dataclass
class Experiment:
    """A loaded, checked experiment: its spec, where it lives and what it resolves to."""

    spec: ExperimentSpec
    file: str
    text: str
    network_path: str
    variants: dict[str, dict[str, float]]  # variant name -> variable values (files read)
    task_keys: list[str]  # condition keys that are task options
    variable_keys: list[str]  # condition keys that are network variables
    warnings: list[Diagnostic] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.spec.name

    def grid(self) -> list[dict[str, Any]]:
        """Every combination of the condition values (one empty condition without a grid)."""
        keys = list(self.spec.conditions)
        return [dict(zip(keys, vals)) for vals in itertools.product(*(self.spec.conditions[k] for k in keys))]

    @property
    def repetitions(self) -> int:
        r = self.spec.repeat
        return len(r.seeds) * max(1, r.phases)

    @property
    def n_runs(self) -> int:
        return len(self.variants) * len(self.grid()) * self.repetitions

    def describe(self) -> str:
        return (
            f"{len(self.variants)} variant(s) x {len(self.grid())} condition(s) x {self.repetitions} "
            f"repetition(s) = {self.n_runs} runs of {self.spec.duration:g} s on '{self.spec.task.name}'"
        )


def shipped_dir() -> Path:
    """The shipped experiment protocols: ``protocols/`` (:func:`neurodsl.core.paths.shipped_dir`)."""
    return paths.shipped_dir("experiment")


def shipped_experiments() -> dict[str, Path]:
    """name -> file of every shipped experiment."""
    return paths.shipped_names("experiment")


def load_experiment(
    path: str | Path, network: str | Path | None = None, variables: dict[str, float] | None = None
) -> Experiment:
    """Load and check an experiment spec; a :class:`SpecError` with every problem located.

    ``network`` (with ``variables``, its values) runs the experiment's protocol on another network:
    the file's own network, variables and variants are replaced (a topology comparison runs one
    protocol on every topology, each with its own tuned values; variants name values of one network)."""
    p = Path(path)
    doc = load_yaml(p)
    spec = validate_document(doc, ExperimentSpec)
    if network is not None:
        paper = spec.paper and spec.paper.model_copy(
            update={"variant": "tuned"} if spec.paper.variant else {}
        )
        spec = spec.model_copy(
            update={
                "network": str(Path(network).resolve()),
                "variables": dict(variables or {}),
                "variants": {"tuned": VariantSpec(description="the topology's tuned values")},
                "paper": paper,
            }
        )
    text = p.read_text(encoding="utf-8")
    if network is not None:  # what ran is not the file's network: say so where the text is kept
        text = (
            f"# run on {paths.record_path(network)} with {len(variables or {})} values of its own "
            "(a study: the network, variables and variants below are replaced)\n" + text
        )
    return _resolve(spec, doc, text, p.resolve().parent)


def _resolve(spec: ExperimentSpec, doc: Document, text: str, base: Path) -> Experiment:
    src, c = doc.source, Collector()
    net_path = (base / spec.network).resolve() if not Path(spec.network).is_absolute() else Path(spec.network)
    if not net_path.exists():
        raise SpecError(src.diag(("network",), f"no such network spec: {net_path}"))
    try:
        net = load_network(net_path)
    except SpecError as e:
        raise relocated(e, src, ("network",)) from None
    names = list(net.variables)
    common = _values(spec.variables, ("variables",), base, names, src, c)
    variants = {}
    for vname, v in (spec.variants or {"": VariantSpec()}).items():
        variants[vname] = {
            **common,
            **_values(v.variables, ("variants", vname, "variables"), base, names, src, c),
        }
    options = _check_task(spec, src, c)
    task_keys, variable_keys = [], []
    for k, vals in spec.conditions.items():
        if k in options:
            task_keys.append(k)
        elif k in net.variables:
            variable_keys.append(k)
            if any(isinstance(v, str) for v in vals):
                c.add(src.diag(("conditions", k), f"'{k}' is a network variable: its values must be numbers"))
        else:
            c.add(
                src.diag(
                    ("conditions", k),
                    f"'{k}' is neither an option of task '{spec.task.name}' nor a variable "
                    "of the network" + did_you_mean(k, sorted(options) + names),
                    key=True,
                )
            )
        if not vals:
            c.add(src.diag(("conditions", k), "give at least one value"))
    _check_rest(spec, net, src, c)
    c.raise_if_errors()
    return Experiment(spec, src.file, text, str(net_path), variants, task_keys, variable_keys, c.warnings)


def _values(v, where: tuple, base: Path, names: list[str], src, c: Collector) -> dict[str, float]:
    if v is None:
        return {}
    if isinstance(v, str):
        p = (base / v).resolve()
        try:
            vals = load_variables(p)
        except SpecError as e:
            c.extend(e.diagnostics)
            return {}
    else:
        vals = dict(v)
    for k, x in vals.items():
        if k not in names:
            c.add(src.diag(where, f"the network has no variable '{k}'" + did_you_mean(k, names)))
        elif not math.isfinite(x):
            c.add(src.diag(where + ((k,) if isinstance(v, dict) else ()), f"'{k}' must be a finite number"))
    return {k: float(x) for k, x in vals.items() if k in names}


def _check_task(spec: ExperimentSpec, src, c: Collector) -> set[str]:
    """The task's name and options (checked by the task's own option schema); its option names."""
    name = spec.task.name
    if name not in TASK_DEFAULTS:
        c.add(
            src.diag(
                ("task", "name"),
                f"unknown task '{name}'"
                + did_you_mean(name, TASK_DEFAULTS)
                + f" (tasks: {', '.join(TASK_DEFAULTS)})",
            )
        )
        return set()
    options = set(TASK_DEFAULTS[name])
    for problem, key in check_task_options(name, spec.task.options):
        c.add(src.diag(("task", "options") + ((key,) if key else ()), problem, key=key is not None))
    for k, vals in spec.conditions.items():
        if k in options:
            for i, v in enumerate(vals):
                for problem, _ in check_task_options(name, {**spec.task.options, k: v}):
                    c.add(src.diag(("conditions", k, i), problem))
    if spec.repeat.phases and name not in AIMED_TASKS:
        c.add(
            src.diag(
                ("repeat", "phases"),
                f"phases aim a perturbation at the gait cycle: task '{name}' has "
                f"none (tasks with one: {', '.join(AIMED_TASKS)})",
            )
        )
    return options


def _check_rest(spec: ExperimentSpec, net, src, c: Collector) -> None:
    for k in spec.schedule:
        if k not in net.variables:
            c.add(
                src.diag(
                    ("schedule", k),
                    f"the network has no variable '{k}'" + did_you_mean(k, net.variables),
                    key=True,
                )
            )
    for i, m in enumerate(spec.metrics):
        if m not in METRICS:
            c.add(
                src.diag(
                    ("metrics", i),
                    f"unknown metric '{m}'" + did_you_mean(m, METRICS) + f" (metrics: {', '.join(METRICS)})",
                )
            )
    if spec.method is not None:
        problem = integrators.check_method(spec.method, fixed_only=True)
        if problem:
            c.add(src.diag(("method",), problem))
    if spec.transient >= spec.duration:
        c.add(
            src.diag(
                ("transient",),
                f"the transient ({spec.transient:g} s) must be shorter than the run ({spec.duration:g} s)",
            )
        )
    p = spec.paper
    if p is not None and p.measure in ("largest", "speed_range") and (p.condition is None or p.value is None):
        c.add(
            src.diag(
                ("paper",), f"measure '{p.measure}' needs the 'condition' it is of and the paper's 'value'"
            )
        )
    if p is not None and p.measure == "speed_range" and p.value_max is None:
        c.add(
            src.diag(("paper",), "measure 'speed_range' needs 'value' and 'value_max' (the paper's speeds)")
        )
    if p is not None and p.condition is not None and p.condition not in spec.conditions:
        c.add(
            src.diag(
                ("paper", "condition"),
                f"'{p.condition}' is not a condition of this experiment"
                + did_you_mean(p.condition, spec.conditions),
            )
        )
    if p is not None and p.variant is not None and p.variant not in (spec.variants or {"": None}):
        c.add(
            src.diag(
                ("paper", "variant"), f"no variant '{p.variant}'" + did_you_mean(p.variant, spec.variants)
            )
        )
