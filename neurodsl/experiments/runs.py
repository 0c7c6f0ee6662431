"""One run of an experiment, as a worker does it: the closed loop of the job, run, reduced and
judged — its metrics, the course it took, whether it succeeded and why not.

A worker keeps one compiled network per network spec (in the worker's model cache,
:data:`neurodsl.couple.cache.WORKER_MODELS`) and builds the closed loop of each job around it
(0.1 s: the task's MJCF, no kernel compilation); per job it sets the variables, resets to the job's
start, runs with the job's schedules and what the task's protocol watches
(:mod:`.protocols`), and reduces the traces once (:func:`neurodsl.analysis.reduce.reduce_run`,
plus the course: drift and what the protocol adds).  Only the :class:`~.job.RunResult` travels
back; the traces are saved in the job's run folder when it asks for one.
"""

from __future__ import annotations

import time

import numpy as np

from ..analysis.naming import LEGS
from ..analysis.reduce import reduce_run
from ..compile.network import compile_network
from ..couple.cache import WORKER_MODELS
from ..couple.loop import ClosedLoop
from ..integrate.results import LoopResult
from ..lang.resolve import load_network
from ..lang.schedule import ScheduleSpec, make_schedules
from .job import ReferenceRun, RunJob, RunResult
from .metrics import metric_values
from .protocols import protocol

__all__ = ["RunJob", "run_job", "run_reference", "course", "verdict", "summarize"]


def _loop(job: RunJob):
    cn = WORKER_MODELS.get(("network", job.network), lambda: compile_network(load_network(job.network)))
    # the worker's compiled network is shared by its jobs: each job sets all its values (the spec's
    # where it names none), so no job inherits another's
    return ClosedLoop(
        cn,
        task=job.task,
        method=job.method,
        substeps=job.substeps,
        variables=dict(job.variables),
        **job.options,
    )


def run_job(job: RunJob) -> RunResult:
    """Run one job; never raises for a failing run (its error is the result)."""
    t0 = time.perf_counter()
    try:
        res = _run(job)
    except Exception as e:  # a blow-up, a bad option: the run failed, the experiment goes on
        res = RunResult.failure(job.id, "error", "error", f"{type(e).__name__}: {e}")
    res.wall_s = time.perf_counter() - t0
    return res


def _run(job: RunJob) -> RunResult:
    loop = _loop(job)
    loop.reset(seed=job.seed, noise=job.posture_noise, neural_noise_mV=job.neural_noise)
    p = protocol(job.task)
    hooks = p.hooks(loop, job) if p.hooks is not None else []
    specs = {name: ScheduleSpec(**s) for name, s in job.schedules}
    schedules = make_schedules(specs, loop.cn.variables[0]) if specs else None
    r = loop.run(job.duration, record_every=job.record_every, schedules=schedules, hooks=hooks)
    if job.keep:
        r.meta.update(
            seed=job.seed, noise_rad=job.posture_noise, neural_noise_mV=job.neural_noise, job=job.id
        )
        r.save(job.keep)
    return summarize(job, r)


def summarize(job: RunJob, r) -> RunResult:
    """The run reduced (:func:`~neurodsl.analysis.reduce.reduce_run`), its course and verdict, with
    the job's metrics."""
    m = reduce_run(r, job.transient)
    s = m.summary
    findings = {"course": course(r, job), "hit": r.meta.get("hit"), "schedule": _schedule_end(r)}
    ok, why = verdict(s, findings, job)
    return RunResult(
        job.id,
        "ok" if ok else "failed",
        why,
        metrics=metric_values(m, findings, job.metrics),
        fall_time_s=m.fall_time_s,
        speed_mps=s.get("speed_mps"),
        course=findings["course"],
        hit=findings["hit"],
        gait=s.get("gait"),
        legs=s.get("legs"),
        duration_s=float(r.t[-1] - r.t[0]) if len(r.t) else 0.0,
    )


def _schedule_end(r) -> dict:
    """Each scheduled variable's value at the end of the run (``<name>_end``)."""
    if "scheduled" not in r.extras:
        return {}
    names = [str(x) for x in r.extras["scheduled_names"]]
    return {f"{n}_end": float(r.extras["scheduled"][-1, i]) for i, n in enumerate(names)}


def course(r, job: RunJob) -> dict:
    """Distance, lateral drift (m and fraction of the distance) after the transient, and what the
    task's protocol adds (the strip's footprints)."""
    t = r.t
    k = t >= t[0] + job.transient
    if k.sum() < 2:
        k = np.ones_like(t, bool)
    x, y = r.sensor("torso.x")[k], r.sensor("torso.y")[k]
    dx, dy = float(x[-1] - x[0]), float(y[-1] - y[0])
    out: dict = {"distance_m": dx, "drift_m": dy, "drift": abs(dy) / dx if dx > 0.05 else None}
    p = protocol(job.task)
    if p.course is not None:
        out.update(p.course(r, job.options))
    return out


def verdict(s: dict, findings: dict, job: RunJob) -> tuple[bool, str]:
    """(success, the first reason it failed) by the experiment's success criterion (a
    :class:`~neurodsl.experiments.spec.SuccessSpec`) and the task's protocol."""
    c = job.success
    if c.no_fall and s["fall"]["time_s"] is not None:
        return False, f"fell at {s['fall']['time_s']:.2f} s ({s['fall']['cause']})"
    v = s.get("speed_mps")
    if c.min_speed is not None and (v is None or v < c.min_speed):
        return False, f"too slow ({'—' if v is None else f'{v:.3f}'} m/s < {c.min_speed:g})"
    drift = findings["course"].get("drift")
    if c.max_drift is not None and (drift is None or drift > c.max_drift):
        return False, f"drifted {'—' if drift is None else f'{100 * drift:.1f} %'} of the distance"
    p = protocol(job.task)
    if c.on_course and p.on_course is not None:
        why = p.on_course(findings["course"], findings["hit"])
        if why is not None:
            return False, why
    return True, "ok"


#: the sensors a reference run hands back for aiming
REFERENCE_SENSORS = tuple(f"{leg}.foot.{q}" for leg in LEGS for q in ("load", "x")) + tuple(
    f"torso.{q}" for q in ("x", "y", "z", "yaw")
)


def run_reference(job: RunJob) -> ReferenceRun:
    """A reference run for aiming: its times and the few sensors :mod:`.aim` reads, or its error."""
    try:
        loop = _loop(job)
        loop.reset(seed=job.seed, noise=job.posture_noise, neural_noise_mV=job.neural_noise)
        r = loop.run(job.duration, record_every=job.record_every)
    except Exception as e:
        return ReferenceRun(job.id, error=f"{type(e).__name__}: {e}")
    idx = [r.sensor_names.index(n) for n in REFERENCE_SENSORS]
    return ReferenceRun(
        job.id,
        LoopResult(
            r.t,
            [],
            np.zeros((len(r.t), 0), np.float32),
            list(REFERENCE_SENSORS),
            np.asarray(r.sensors[:, idx], float),
            {"body_mass_kg": r.meta.get("body_mass_kg"), "fall": r.meta.get("stopped_on_fall")},
        ),
    )
