"""One run of an experiment, as a worker does it: the job (small, picklable), the closed loop, and
what the run found — its metrics, the course it took, whether it succeeded and why not.

A worker keeps one compiled network per network spec (:data:`_NETWORKS`) and builds the closed
loop of each job around it (0.1 s: the task's MJCF, no kernel compilation); per job it sets the
variables, resets to the job's start, runs with the job's schedules and contact watch, and reduces
the traces to a summary (:func:`neurodsl.analysis.loop.loop_summary` plus the course: drift, the
strip's footprints, the pendulum's hit).  Only the summary travels back; the traces are saved in
the job's run folder when it asks for one.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from ..analysis.gait import STANCE_LOAD_FRACTION
from ..analysis.loop import loop_summary
from ..analysis.naming import LEGS, body_weight
from ..body.spec import load_body
from ..body.task_options import task_options
from ..compile.network import compile_network
from ..couple.hooks import ContactWatch
from ..couple.loop import ClosedLoop
from ..integrate.results import LoopResult
from ..lang.resolve import load_network
from ..lang.schedule import ScheduleSpec, make_schedules
from .metrics import metric_values

__all__ = ["RunJob", "run_job", "course", "verdict"]

_NETWORKS: dict[str, Any] = {}


@dataclass(frozen=True)
class RunJob:
    id: str
    network: str
    variables: dict
    task: str
    options: dict
    seed: int
    posture_noise: float
    neural_noise: float
    duration: float
    record_every: int
    transient: float
    metrics: list
    success: dict
    schedules: list = field(default_factory=list)  # [(variable, ScheduleSpec as a dict)]
    method: Optional[str] = None
    substeps: Optional[int] = None
    keep: Optional[str] = None  # folder for the run's traces
    watch: Optional[tuple] = None  # pendulum: (t0, t1) of the contact watch


def _loop(job: RunJob):
    cn = _NETWORKS.get(job.network)
    if cn is None:
        cn = _NETWORKS[job.network] = compile_network(load_network(job.network))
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


def run_job(job: RunJob) -> dict:
    """Run one job; never raises for a failing run (its error is the result)."""
    t0 = time.perf_counter()
    try:
        res = _run(job)
    except Exception as e:  # a blow-up, a bad option: the run failed, the experiment goes on
        res = {"id": job.id, "error": f"{type(e).__name__}: {e}", "success": False, "why": "error"}
    res["wall_s"] = time.perf_counter() - t0
    return res


def _run(job: RunJob) -> dict:
    loop = _loop(job)
    loop.reset(seed=job.seed, noise=job.posture_noise, neural_noise_mV=job.neural_noise)
    hooks = []
    if job.watch is not None:
        hooks.append(_bob_watch(loop, *job.watch))
    specs = {name: ScheduleSpec(**s) for name, s in job.schedules}
    schedules = make_schedules(specs, loop.cn.variables[0]) if specs else None
    r = loop.run(job.duration, record_every=job.record_every, schedules=schedules, hooks=hooks)
    if job.keep:
        r.meta.update(
            seed=job.seed, noise_rad=job.posture_noise, neural_noise_mV=job.neural_noise, job=job.id
        )
        r.save(job.keep)
    return summarize(job, r)


def _bob_watch(loop, t0: float, t1: float):
    import mujoco

    m = loop.plant.model
    bob = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "bob")]
    cat = [
        g
        for g in range(m.ngeom)
        if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith("cat/")
    ]
    return ContactWatch(loop, bob, cat, t0, t1, label="hit")


def summarize(job: RunJob, r) -> dict:
    """The run's summary, course and verdict, with the job's metrics."""
    s = loop_summary(r.t, r.outputs, r.names, r.sensor_names, r.sensors, r.meta, transient=job.transient)
    s["course"] = course(r, job)
    s["hit"] = r.meta.get("hit")
    if "scheduled" in r.extras:
        names = [str(x) for x in r.extras["scheduled_names"]]
        if "d" in names:
            s["schedule"] = {"d_end": float(r.extras["scheduled"][-1, names.index("d")])}
    ok, why = verdict(s, job)
    return {
        "id": job.id,
        "success": ok,
        "why": why,
        "metrics": metric_values(s, job.metrics),
        "fall_time_s": s["fall"]["time_s"],
        "speed_mps": s.get("speed_mps"),
        "course": s["course"],
        "hit": s["hit"],
        "gait": s.get("gait"),
        "legs": s.get("legs"),
        "duration_s": float(r.t[-1] - r.t[0]) if len(r.t) else 0.0,
    }


def course(r, job: RunJob) -> dict:
    """Distance, lateral drift (m and fraction of the distance) after the transient, and for a strip
    whether the feet stayed where they belong."""
    t = r.t
    k = t >= t[0] + job.transient
    if k.sum() < 2:
        k = np.ones_like(t, bool)
    x, y = r.sensor("torso.x")[k], r.sensor("torso.y")[k]
    dx, dy = float(x[-1] - x[0]), float(y[-1] - y[0])
    out: dict = {"distance_m": dx, "drift_m": dy, "drift": abs(dy) / dx if dx > 0.05 else None}
    if job.task == "lateral_step":
        out.update(_on_strip(r, job.options))
    return out


def _on_strip(r, opts: dict) -> dict:
    """The feet of the strip's side in stance on the strip and the others on the ground, while the
    torso is over the strip: fractions of stance samples, and the time the cat spent over it."""
    p = task_options("lateral_step", opts)
    left = p["side"] == "left"
    thr = STANCE_LOAD_FRACTION * body_weight(r.meta)
    x0, x1 = p["start"], p["start"] + p["length"]
    on, off = [], []
    over = np.zeros(len(r.t), bool)
    for leg in LEGS:
        fx, fz = r.sensor(f"{leg}.foot.x"), r.sensor(f"{leg}.foot.z")
        stance = (r.sensor(f"{leg}.foot.load") > thr) & (fx > x0 + 0.05) & (fx < x1)
        raised = fz > p["height"] * 0.5 + _foot_radius(r)
        (on if (leg[0] == "L") == left else off).append((stance, raised))
        over |= stance

    def frac(pairs, want):
        if not any(st.any() for st, _ in pairs):
            return None
        return float(np.mean(np.concatenate([rz[st] == want for st, rz in pairs])))

    on_frac, off_frac = frac(on, True), frac(off, False)
    t_over = float(np.ptp(r.t[over])) if over.any() else 0.0
    ok = on_frac is not None and off_frac is not None and on_frac >= 0.9 and off_frac >= 0.9
    return {
        "on_strip_fraction": on_frac,
        "off_strip_fraction": off_frac,
        "time_over_strip_s": t_over,
        "on_strip": bool(ok),
    }


def _foot_radius(r) -> float:
    return float(load_body().legs["fore"].foot.radius)


def verdict(s: dict, job: RunJob) -> tuple[bool, str]:
    """(success, the first reason it failed) by the experiment's success criterion."""
    c = job.success
    if c.get("no_fall", True) and s["fall"]["time_s"] is not None:
        return False, f"fell at {s['fall']['time_s']:.2f} s ({s['fall']['cause']})"
    v = s.get("speed_mps")
    if c.get("min_speed") is not None and (v is None or v < c["min_speed"]):
        return False, f"too slow ({'—' if v is None else f'{v:.3f}'} m/s < {c['min_speed']:g})"
    drift = s["course"].get("drift")
    if c.get("max_drift") is not None and (drift is None or drift > c["max_drift"]):
        return False, f"drifted {'—' if drift is None else f'{100 * drift:.1f} %'} of the distance"
    if c.get("on_course", True):
        if job.task == "pendulum" and not s.get("hit"):
            return False, "the bob missed the cat"
        if job.task == "lateral_step" and not s["course"].get("on_strip"):
            return False, "the feet left the strip (or never reached it)"
    return True, "ok"


#: the sensors a reference run hands back for aiming
REFERENCE_SENSORS = tuple(f"{leg}.foot.{q}" for leg in LEGS for q in ("load", "x")) + tuple(
    f"torso.{q}" for q in ("x", "y", "z", "yaw")
)


def run_reference(job: RunJob):
    """A reference run for aiming: its times and the few sensors :mod:`.aim` reads (a LoopResult);
    an error text instead when it fails."""
    try:
        loop = _loop(job)
        loop.reset(seed=job.seed, noise=job.posture_noise, neural_noise_mV=job.neural_noise)
        r = loop.run(job.duration, record_every=job.record_every)
    except Exception as e:
        return f"{type(e).__name__}: {e}"
    idx = [r.sensor_names.index(n) for n in REFERENCE_SENSORS]
    return LoopResult(
        r.t,
        [],
        np.zeros((len(r.t), 0), np.float32),
        list(REFERENCE_SENSORS),
        np.asarray(r.sensors[:, idx], float),
        {"body_mass_kg": r.meta.get("body_mass_kg"), "fall": r.meta.get("stopped_on_fall")},
    )
