"""The motor-pattern stage of tuning: the network alone, its feedback played back from a walk.

The paper tuned its CPG in stages: suspended, then by hand "the connections between the PF neurons
and motoneurons to roughly reproduce the synergistic patterns of muscle activity in each of the four
sequential phases", and only then the GA on the ground.  This task is that middle stage as a tool:
the candidate network runs open loop on a :class:`~neurodsl.couple.replay.ReplayPlant` (the sensor
streams of a recorded closed-loop run: what the body sensed while it walked), and its motoneuron
outputs are scored against a target motor pattern by
:func:`~neurodsl.analysis.motor_pattern.pattern_fit` (burst onsets and offsets as phases of the
step cycle, normalised amplitudes; cycles from the replayed run's footfalls).  No physics: a
worker's share of a generation runs as one batch of the compiled network
(:func:`~neurodsl.couple.replay.replay_batch`).

A tuning spec's task::

    task:
      name: motor_pattern
      duration: 4 s
      options:
        replay: {network: ../../networks/habu2019_cat.yaml, task: flat, duration: 5 s}
        # (recorded by each worker)
        # or replay: ../../runs/walk64  (a run directory of 'neurodsl run --float64')
        target: replay            # the replayed run's own pattern; or a target file
                                  # (neurodsl_target) or a run directory
        transient: 1 s            # cycles before this are not scored
    fitness: {motor_pattern: {weight: 1}}

Paths are relative to the tuning spec.  Every candidate is run from each seed of
``evaluation.seeds`` (initial membrane potentials perturbed by ``evaluation.neural_noise``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Optional, Union

import numpy as np
from pydantic import Field, ValidationError

from ..analysis.motor_pattern import DEFAULT_THRESHOLD, MotorPattern, cycle_starts, pattern_fit, run_pattern
from ..analysis.naming import LEGS, G
from ..compile.network import compile_network
from ..core.errors import SpecError
from ..core.files import check_regular
from ..core.integrators import MAX_DURATION_S
from ..core.validation import StrictModel, pydantic_diagnostics
from ..core.yamlio import load_declared
from ..couple.loop import ClosedLoop
from ..couple.replay import ReplayPlant, record_replay, replay_batch
from ..integrate.results import LoopResult
from ..lang.loader import NETWORK_KEYS
from ..lang.resolve import load_network
from ..lang.schema import NetworkSpec
from .spec import Angle, FitnessSpec, Fraction, MilliVolt, Seconds
from .targets import load_target

__all__ = [
    "MOTOR_TASK",
    "MotorTaskOptions",
    "ReplayRun",
    "MotorStage",
    "build_stage",
    "evaluate_motor",
    "absolute_options",
    "fit_of",
    "check_motor_task",
]

MOTOR_TASK = "motor_pattern"


class ReplayRun(StrictModel):
    """A closed-loop run to record and replay (each worker records it once, every step, float64)."""

    network: str = Field(description="the network spec that walks (relative to the tuning spec)")
    variables: Optional[str] = Field(None, description="a variable file for it")
    task: str = "flat"
    options: dict[str, Any] = Field(default_factory=dict, description="the task's options")
    duration: Seconds = Field(6.0, gt=0, le=MAX_DURATION_S)
    seed: int = 0
    posture_noise: Angle = Field(0.0, ge=0)
    neural_noise: MilliVolt = Field(0.0, ge=0)


class MotorTaskOptions(StrictModel):
    replay: Union[str, ReplayRun] = Field(
        description="a run directory (recorded with --float64) or a run to record"
    )
    target: str = Field(
        "replay",
        description="'replay' (the replayed run's own motor pattern), a target file "
        "(neurodsl_target) or a run directory",
    )
    transient: Seconds = Field(1.0, ge=0, description="cycles starting before this are not scored")
    threshold: Fraction = Field(
        DEFAULT_THRESHOLD, gt=0, lt=1, description="burst level, fraction of each motoneuron's largest output"
    )
    cycle_start: Literal["touchdown", "liftoff"] = Field(
        "touchdown", description="phase 0 of a run target's cycles"
    )
    every: int = Field(5, ge=1, description="physics steps between recorded outputs")


def absolute_options(options: dict, base: str | Path) -> dict:
    """The task's options with their paths made absolute (relative to the tuning spec's folder)."""
    o = MotorTaskOptions(**options).model_dump()
    b = Path(base)

    def ab(p: Optional[str]) -> Optional[str]:
        return None if p is None else str((b / p).resolve()) if not Path(p).is_absolute() else p

    if isinstance(o["replay"], dict):
        o["replay"]["network"] = ab(o["replay"]["network"])
        o["replay"]["variables"] = ab(o["replay"]["variables"])
    else:
        o["replay"] = ab(o["replay"])
    if o["target"] != "replay":
        o["target"] = ab(o["target"])
    return o


@dataclass
class MotorStage:
    """What a worker builds once: the compiled candidate network, the replay, the cycles, the target."""

    cn: Any
    plant: Any
    starts: dict[str, np.ndarray]  # leg -> cycle events of the replayed run (s)
    target: MotorPattern
    pops: list[str]  # the motoneuron population driving each target muscle
    muscles: list[str]
    options: MotorTaskOptions
    undriven: list[str]  # target muscles no motoneuron of the network drives (each scored as an error of 1)


def _replay_result(r):
    """The replayed run as a LoopResult: read from its directory, or recorded now."""

    if isinstance(r, str):
        return LoopResult.load(r)
    loop = ClosedLoop(r.network, task=r.task, variables=r.variables, **r.options)
    return record_replay(loop, r.duration, seed=r.seed, noise=r.posture_noise, neural_noise_mV=r.neural_noise)


def _muscle_outputs(res) -> dict[str, np.ndarray]:
    """muscle -> the output of the motoneuron that drove it in a recorded run."""
    motors = (res.meta.get("resolved_spec") or {}).get("motors") or {}
    return {m: res.output(p) for p, m in motors.items() if p in res.names}


def _loads(res) -> dict[str, np.ndarray]:
    return {leg: res.sensor(f"{leg}.foot.load") for leg in LEGS}


def _target(o: MotorTaskOptions, res, muscles: list[str]) -> MotorPattern:
    """The target pattern: of the replayed run, of another run, or of a target file."""

    if o.target == "replay" or Path(o.target).is_dir():
        src = res if o.target == "replay" else LoopResult.load(o.target)
        st = cycle_starts(src.t, _loads(src), float(src.meta.get("body_mass_kg") or 6.0) * G, o.cycle_start)
        t_from = o.transient
        st = {k: v[v >= t_from] for k, v in st.items()}
        return run_pattern(src.t, _muscle_outputs(src), st, o.threshold, o.cycle_start, "run")
    return load_target(o.target, muscles)


def build_stage(network_path: str, fixed: dict, options: dict) -> MotorStage:
    """The stage of a tuning job (``options``: :func:`absolute_options`)."""

    o = MotorTaskOptions(**options)
    res = _replay_result(o.replay)
    plant = ReplayPlant.from_result(res)
    net = load_network(network_path)
    cn = compile_network(net, fixed)
    target = _target(o, res, plant.muscle_names)
    weight = float(res.meta.get("body_mass_kg") or plant.mass) * G
    starts = {leg: cycle_starts(res.t, _loads(res), weight, target.event(leg))[leg] for leg in LEGS}
    pop_of = {m: p for p, (m, _) in net.motors.items()}
    muscles = [m for m in target.muscles if m in pop_of]
    missing = [m for m in target.muscles if m not in pop_of]
    if not muscles:
        raise SpecError(
            f"{network_path}: no motoneuron of the network drives a muscle of the target "
            f"({', '.join(target.muscles[:4])} ...)"
        )
    return MotorStage(cn, plant, starts, target, [pop_of[m] for m in muscles], muscles, o, missing)


def _replay(
    stage: MotorStage,
    values: list[dict],
    duration: float,
    seed: int,
    neural_noise: float,
    method: Optional[str] = None,
    substeps: Optional[int] = None,
):
    """The batch ``values`` on the stage's replay, its motoneurons recorded every ``options.every`` steps."""
    return replay_batch(
        stage.cn,
        stage.plant,
        duration,
        stage.pops,
        every=stage.options.every,
        method=method,
        substeps=substeps,
        variables=values,
        seed=seed,
        neural_noise_mV=neural_noise,
    )


def fit_of(
    stage: MotorStage,
    values: dict,
    duration: float,
    seed: int = 0,
    neural_noise: float = 0.0,
    keep_profiles: bool = False,
):
    """The :class:`~neurodsl.analysis.motor_pattern.PatternFit` of one parameter set on the stage
    (with the cycle-averaged motoneuron profiles if ``keep_profiles``: what a figure shows)."""

    rb = _replay(stage, [values], duration, seed, neural_noise)
    if rb.failed[0]:
        raise SpecError(f"the network state '{rb.why.get(0)}' became non-finite on the replay")
    outs = {m: rb.outputs[0, :, j] for j, m in enumerate(stage.muscles)}
    return pattern_fit(
        rb.t,
        outs,
        stage.starts,
        stage.target,
        stage.options.threshold,
        stage.options.transient,
        keep_profiles=keep_profiles,
    )


def _fits(stage: MotorStage, rb, members) -> list[dict]:
    out = []
    for b in members:
        if rb.failed[b]:
            out.append({"error": f"network state '{rb.why.get(int(b))}' became non-finite"})
            continue
        outs = {m: rb.outputs[b, :, j] for j, m in enumerate(stage.muscles)}
        f = pattern_fit(
            rb.t, outs, stage.starts, stage.target, stage.options.threshold, stage.options.transient
        )
        out.append(
            {"motor_pattern": f.fit, "cycles": f.cycles, "worst": [[m, round(e, 4)] for m, e in f.worst(4)]}
        )
    return out


def evaluate_motor(
    stage: MotorStage,
    values: list[dict],
    duration: float,
    seeds: list[int],
    neural_noise: float,
    method: Optional[str],
    substeps: Optional[int],
    aggregate: str,
    weight: float,
) -> list:
    """Per candidate of a batch (``values``): ``(fitness, terms per seed, error or None, wall s, CPU s)``,
    what :class:`neurodsl.tune.evaluate.Outcome` holds."""

    w0, c0 = time.perf_counter(), time.process_time()
    per: list[list[dict]] = [[] for _ in values]
    try:
        for seed in seeds:
            rb = _replay(stage, values, duration, seed, neural_noise, method, substeps)
            for i, terms in enumerate(_fits(stage, rb, range(len(values)))):
                terms["seed"] = seed
                per[i].append(terms)
    except Exception as e:  # the whole batch failed to run (not one candidate's blow-up)
        return [(math.nan, [], f"{type(e).__name__}: {e}", 0.0, 0.0) for _ in values]
    wall, cpu = (time.perf_counter() - w0) / len(values), (time.process_time() - c0) / len(values)
    outs = []
    for terms in per:
        bad = [t["error"] for t in terms if "error" in t]
        if bad:
            outs.append((math.nan, terms, bad[0], wall, cpu))
            continue
        vals = [weight * t["motor_pattern"] for t in terms]
        for t, v in zip(terms, vals):
            t["fitness"] = v
        f = float(np.mean(vals) if aggregate == "mean" else np.min(vals))
        outs.append((f, terms, None, wall, cpu))
    return outs


def _named_path_problem(p: Path, network: bool) -> str | None:
    """What is wrong with a path the motor task's options name: it must be a run directory or a
    regular file (a device or a FIFO is not opened), and the replay's network a network file (one
    that does not declare itself one is refused without a word of it quoted)."""
    if not p.exists():
        return f"no such file or run directory: {p}"
    if p.is_dir() and not network:
        return None
    try:
        if network:
            load_declared(p, NETWORK_KEYS, NetworkSpec.file_kind)
        else:
            check_regular(p, "a file the tuning spec names")
    except SpecError as e:
        return f"{p}: {e.diagnostics[0].message}"
    return None


def check_motor_task(spec, base: Path, doc, c) -> None:
    """The motor-pattern task: its options (paths relative to the spec, which must exist), its
    fitness (the motor_pattern term only) and no 'also' tasks; a body task must not ask for the term."""

    src = doc.source
    fit, is_motor = spec.fitness, spec.task.name == MOTOR_TASK
    if not is_motor:
        if fit is not None and fit.motor_pattern is not None:
            c.add(
                src.diag(
                    ("fitness", "motor_pattern"),
                    f"the motor_pattern term needs the '{MOTOR_TASK}' task",
                    key=True,
                )
            )
        return
    at = ("task", "options")
    try:
        o = absolute_options(spec.task.options, base)
    except ValidationError as e:
        c.extend(pydantic_diagnostics(e, doc, MotorTaskOptions, prefix=at))
        return
    rp = o["replay"]
    paths = [("replay",), rp] if isinstance(rp, str) else [("replay", "network"), rp["network"]]
    checks = [paths] + (
        [[("replay", "variables"), rp["variables"]]] if isinstance(rp, dict) and rp["variables"] else []
    )
    checks += [[("target",), o["target"]]] if o["target"] != "replay" else []
    for path, p in checks:
        problem = _named_path_problem(Path(p), network=path == ("replay", "network"))
        if problem is not None:
            c.add(src.diag(at + path, problem))
    if fit is not None:
        for k in FitnessSpec.model_fields:
            if k != "motor_pattern" and getattr(fit, k) is not None:
                c.add(
                    src.diag(
                        ("fitness", k),
                        f"the '{MOTOR_TASK}' task is scored by the motor_pattern term only "
                        "(there is no body to walk)",
                        key=True,
                    )
                )
    if spec.evaluation.also:
        c.add(
            src.diag(
                ("evaluation", "also"), f"'also' takes body tasks, not the '{MOTOR_TASK}' task", key=True
            )
        )
