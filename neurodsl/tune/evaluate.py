"""Evaluating candidates: the function every executor maps, and the per-process cache behind it.

:func:`evaluate_chunk` ``(job, X) -> list[Outcome]`` evaluates the rows of ``X`` (parameter vectors
in the order of ``job.names``).  Each worker process builds the compiled model once — a
:class:`~neurodsl.couple.loop.ClosedLoop` for a body task, a
:class:`~neurodsl.compile.compiled.CompiledNetwork` for the ``network`` task — keeps it in a
worker's model cache keyed by the job (:data:`neurodsl.couple.cache.WORKER_MODELS`, shared with the
experiments' workers), and per candidate only calls ``set_variables`` and ``reset``.
Compilation takes seconds; an evaluation should not.

* body tasks (``flat``, ``slope``...): one closed-loop run per seed of ``evaluation.seeds``
  (posture noise and neural noise drawn from that seed), stopped at a fall, then the same for each
  task of ``evaluation.also`` (its own closed loop, built once per worker); the per-run fitness is
  aggregated over all runs by ``mean`` (default) or ``min``.
* ``network`` task: the whole chunk runs as one batch of the compiled network
  (:func:`neurodsl.integrate.simulate` with a list of variable sets); a batch that blows up is re-run member
  by member so only the failing candidates fail.

A candidate whose evaluation raises (``NumericError``, any exception) gets ``fitness = NaN`` (the
worst) and its error text; it never stops the run.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import asdict, dataclass, field
from typing import Optional

import numpy as np

from ..analysis.naming import LEGS, G
from ..body.fall import FallCriterion
from ..compile.network import compile_network
from ..core.errors import NumericError
from ..couple.cache import WORKER_MODELS
from ..couple.loop import ClosedLoop
from ..integrate.simulate import simulate
from ..lang.resolve import load_network
from .fitness import combine, gate_populations, gate_terms, loop_terms, period_error
from .motor import MOTOR_TASK, absolute_options, build_stage, evaluate_motor
from .spec import EvaluationSpec, FitnessSpec, TaskSpec, with_default_terms

__all__ = ["EvalJob", "Outcome", "evaluate_chunk", "job_from_problem"]


@dataclass
class EvalJob:
    """What a worker needs to evaluate candidates (small and picklable)."""

    network_path: str
    names: list[str]
    fixed: dict[str, float]
    task: dict
    evaluation: dict
    fitness: dict

    @property
    def key(self) -> str:
        return hashlib.sha1(json.dumps(asdict(self), sort_keys=True, default=str).encode()).hexdigest()


@dataclass
class Outcome:
    fitness: float  # NaN: failed
    terms: list = field(default_factory=list)  # per seed (body) or one dict (network)
    error: Optional[str] = None
    wall_s: float = 0.0
    cpu_s: float = 0.0  # CPU time of this process for the evaluation (wall_s minus waiting for a core)


def job_from_problem(problem) -> EvalJob:
    task = problem.spec.task.model_dump()
    if task["name"] == MOTOR_TASK:  # its files, as the worker finds them
        task["options"] = absolute_options(task["options"], problem.base)
    return EvalJob(
        problem.network_path,
        list(problem.names),
        dict(problem.fixed),
        task,
        problem.spec.evaluation.model_dump(),
        problem.fitness.model_dump(),
    )


def _models(job: EvalJob):
    return TaskSpec(**job.task), EvaluationSpec(**job.evaluation), FitnessSpec(**job.fitness)


def _cached(job: EvalJob, also: int | None = None):
    """The job's compiled model (``also``: the closed loop of ``evaluation.also[also]``), built once
    per worker (:data:`neurodsl.couple.cache.WORKER_MODELS`)."""
    task, ev, _ = _models(job)
    if also is not None:
        extra = ev.also[also]
        return WORKER_MODELS.get(
            ("tune", job.key, "also", also),
            lambda: ClosedLoop(
                job.network_path,
                task=extra.name,
                variables=job.fixed,
                method=task.method,
                substeps=task.substeps,
                **extra.options,
            ),
        )

    def build():
        if task.name == MOTOR_TASK:
            return build_stage(job.network_path, job.fixed, task.options)
        if task.name == "network":
            return compile_network(load_network(job.network_path), job.fixed)
        return ClosedLoop(
            job.network_path,
            task=task.name,
            variables=job.fixed,
            method=task.method,
            substeps=task.substeps,
            **task.options,
        )

    return WORKER_MODELS.get(("tune", job.key), build)


def evaluate_chunk(job: EvalJob, X) -> list[Outcome]:
    """Evaluate each row of ``X``; never raises for a bad candidate."""
    X = np.atleast_2d(np.asarray(X, float))
    task, ev, fit = _models(job)
    try:
        model = _cached(job)
    except Exception as e:  # building failed: every candidate fails, with the reason
        msg = f"building the model failed: {type(e).__name__}: {e}"
        return [Outcome(math.nan, [], msg) for _ in range(len(X))]
    if task.name == "network":
        return _eval_network(model, job, X, task, fit)
    if task.name == MOTOR_TASK:
        return [
            Outcome(*o)
            for o in evaluate_motor(
                model,
                [_vars(job, x) for x in X],
                task.duration,
                ev.seeds,
                ev.neural_noise,
                task.method,
                task.substeps,
                ev.aggregate,
                fit.motor_pattern.weight,
            )
        ]
    out = []
    for x in X:
        c0 = time.process_time()
        o = _eval_loop(model, job, x, task, ev, fit)
        o.cpu_s = time.process_time() - c0
        out.append(o)
    return out


def _vars(job: EvalJob, x) -> dict[str, float]:
    v = dict(job.fixed)
    v.update({n: float(a) for n, a in zip(job.names, x)})
    return v


def _runs(job: EvalJob, loop, task, ev, fit) -> list[tuple]:
    """(closed loop, task name, seeds, variable overrides, task, fitness) of every run kind."""
    runs = [(loop, task.name, ev.seeds, {}, task, fit)]
    for i, extra in enumerate(ev.also):
        t = task if extra.duration is None else task.model_copy(update={"duration": extra.duration})
        f = fit if extra.fitness is None else with_default_terms(extra.fitness)
        runs.append((_cached(job, i), extra.name, extra.seeds or ev.seeds, dict(extra.variables), t, f))
    return runs


def _eval_loop(loop, job, x, task, ev, fit) -> Outcome:
    w0 = time.perf_counter()
    try:
        values = _vars(job, x)
        per_seed = []
        for lp, name, seeds, over, t, f in _runs(job, loop, task, ev, fit):
            lp.set_variables({**values, **over})
            for seed in seeds:
                lp.reset(seed=seed, noise=ev.posture_noise, neural_noise_mV=ev.neural_noise)
                terms = run_loop_terms(lp, t, f)
                terms["fitness"] = combine(terms, f)
                terms["seed"] = seed
                terms["task"] = name
                support = float(getattr(getattr(lp.plant, "task", None), "support", 0.0))
                if support:
                    terms["support"] = support
                if over:
                    terms["variables"] = over
                per_seed.append(terms)
        vals = [d["fitness"] for d in per_seed]
        f = float(np.mean(vals) if ev.aggregate == "mean" else np.min(vals))
        if not math.isfinite(f):
            return Outcome(math.nan, per_seed, "non-finite fitness", time.perf_counter() - w0)
        return Outcome(f, per_seed, None, time.perf_counter() - w0)
    except Exception as e:
        return Outcome(math.nan, [], f"{type(e).__name__}: {e}", time.perf_counter() - w0)


def run_loop_terms(loop, task, fit, early_stop: bool = True) -> dict:
    """One closed-loop run from the current (reset) state, sampled every ``task.record_every`` physics
    steps, stopped at a fall when ``task.stop_on_fall``; returns the fitness terms.

    The run is :meth:`ClosedLoop.record <neurodsl.couple.loop.ClosedLoop.record>` (float64 rows of
    every sensor and of the populations the gates read); the fall is the task's
    :class:`~neurodsl.body.fall.FallCriterion`, tested every 0.1 s.  With ``early_stop`` and the
    fitness made of ``locomotion_time`` in ``mode: from_start`` alone, the run also stops at the
    first too-slow window (checked every 0.1 s): the fitness is settled there, and is the same as
    that of the full run."""
    names = loop.plant.sensor_names
    cols = [names.index(n) for n in ("torso.x", "torso.z", "torso.roll", "torso.pitch", "torso.y")]
    every = int(task.record_every)
    nrec = int(round(task.duration * 1000.0 / loop.dt_ms)) // every + 1
    dt_rec = every * loop.dt_ms / 1000.0
    ts = np.arange(nrec) * every * loop.dt_ms / 1000.0
    gates = getattr(fit, "gates", None)
    gpops = gate_populations(gates) if gates is not None else []
    joints = list(gates.range.joints) if gates is not None and gates.range is not None else []
    cols += [names.index(f"{j}.angle") for j in joints]
    feet = list(gates.clearance.legs) if gates is not None and gates.clearance is not None else []
    cols += [names.index(f"{leg}.foot.z") for leg in feet]
    fall = (
        FallCriterion(task.fall_height_fraction, task.fall_height, task.fall_angle)
        if task.stop_on_fall
        else None
    )
    rec = loop.record(
        (nrec - 1) * every,
        every,
        pops=gpops,
        dtype=np.float64,
        fall=fall,
        check_every=max(1, int(round(0.1 / dt_rec))),
        until=_too_slow(fit, ts, cols[0], dt_rec) if early_stop else None,
    )
    r = rec.rows
    S = rec.sensors[:r]
    b = S[:, cols]
    power = None
    if fit.cost_of_transport is not None:  # Σ |F·v| over the muscles, from the second row on
        mus = loop.plant.muscle_names
        fcols = [names.index(f"{m}.force") for m in mus]
        vcols = [names.index(f"{m}.velocity") for m in mus]
        power = np.zeros(r)
        power[1:] = np.abs(S[1:, fcols] * S[1:, vcols]).sum(axis=1)
    mass = loop.plant.mass
    terms = loop_terms(ts[:r], b[:, 0], b[:, 1], b[:, 2], b[:, 3], fit, task, power, mass=mass)
    if gates is not None:  # the gates read CPG outputs and foot loads as well
        legs = [leg for leg in LEGS if f"{leg}.foot.load" in names]
        loads = S[:, [names.index(f"{leg}.foot.load") for leg in legs]]
        G_out = rec.outputs[:r]
        terms.update(
            gate_terms(
                ts[:r],
                {p: G_out[:, i] for i, p in enumerate(gpops)},
                {leg: loads[:, i] for i, leg in enumerate(legs)},
                terms["t_end_s"],
                terms["speed_mps"],
                gates,
                mass * G,
                x=b[:, 0],
                y=b[:, 4],
                angles={j: b[:, 5 + i] for i, j in enumerate(joints)},
                feet={leg: b[:, 5 + len(joints) + i] for i, leg in enumerate(feet)},
                settle=fit.locomotion_time.settle if fit.locomotion_time is not None else 0.5,
            )
        )
    return terms


def _too_slow(fit, ts: np.ndarray, x_col: int, dt_rec: float):
    """The early stop of a fitness of ``locomotion_time`` in ``mode: from_start`` alone: once a
    window is too slow the fitness is settled.  ``until(recording)`` for ClosedLoop.record, or None
    when the fitness is not of that kind."""
    loco = fit.locomotion_time
    only_loco = loco is not None and all(
        getattr(fit, k) is None for k in type(fit).model_fields if k != "locomotion_time"
    )
    if not (only_loco and loco.mode == "from_start"):
        return None
    lag = max(1, int(round(loco.window / dt_rec)))

    def too_slow(rec) -> bool:
        r = rec.rows
        if r - 1 - lag < 0 or ts[r - 1] < loco.settle + loco.window - 1e-9:
            return False
        x = rec.sensors[:, x_col]
        return bool((x[r - 1] - x[r - 1 - lag]) / (ts[r - 1] - ts[r - 1 - lag]) < loco.min_speed)

    return too_slow


def _eval_network(cn, job, X, task, fit) -> list[Outcome]:
    w0 = time.perf_counter()
    per = fit.period

    def outcomes(res, members) -> list[Outcome]:
        out = []
        for b in members:
            try:
                terms = {
                    "period": period_error(res.t, res.output(per.population, b), per.target, per.transient)
                }
                f = combine(terms, fit)
                out.append(
                    Outcome(f, [terms], None, 0.0)
                    if math.isfinite(f)
                    else Outcome(math.nan, [terms], "non-finite fitness")
                )
            except Exception as e:
                out.append(Outcome(math.nan, [], f"{type(e).__name__}: {e}"))
        return out

    dur = f"{task.duration} s"
    kw = {"method": task.method, "substeps": task.substeps}
    try:
        res = simulate(cn, duration=dur, variables=[_vars(job, x) for x in X], **kw)
        outs = outcomes(res, range(len(X)))
    except Exception:
        outs = []
        for x in X:  # isolate the failing members
            try:
                res = simulate(cn, duration=dur, variables=[_vars(job, x)], **kw)
                outs += outcomes(res, [0])
            except NumericError as e:
                outs.append(Outcome(math.nan, [], f"NumericError: {e}"))
            except Exception as e:
                outs.append(Outcome(math.nan, [], f"{type(e).__name__}: {e}"))
    wall = (time.perf_counter() - w0) / max(1, len(X))
    for o in outs:
        o.wall_s = wall
    return outs
