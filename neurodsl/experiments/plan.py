"""From an experiment to its runs: every variant × condition × seed × phase as a :class:`RunJob`,
with a stable id, and the reference runs that aim the perturbations (:mod:`.aim`).

Ids read as paths, ``<variant>/<condition>/s<seed>[/p<phase>]`` (``high_Fp/mass=2.0/s1/p3``), so a
run's folder says what it is; they are stable, which is what makes an interrupted experiment
resumable.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from typing import Any

from .job import RunJob
from .protocols import protocol
from .spec import Experiment

__all__ = ["Planned", "plan", "reference_jobs", "REF_EXTRA_S"]

#: how far past the aimed cycle's start the reference run goes (s): two cycles and a margin
REF_EXTRA_S = 2.5


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.=+-]+", "_", str(text)).strip("_") or "run"


def _condition_name(cond: dict[str, Any]) -> str:
    return ",".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in cond.items()) or "base"


@dataclass(frozen=True)
class Planned:
    """One run of the experiment: its job, and what it is a run of."""

    job: RunJob
    variant: str
    condition: dict
    seed: int
    phase: float | None  # of the aimed gait cycle (None: not aimed)
    reference: str | None  # the id of the reference run it is aimed by
    error: str | None = None  # why it could not be aimed (then it is not run)


def plan(ex: Experiment, out=None) -> list[Planned]:
    """Every run of ``ex`` (aim options still to be filled in from the reference runs)."""
    sp, rep = ex.spec, ex.spec.repeat
    phases = [i / rep.phases for i in range(rep.phases)] if rep.phases else [None]
    out_runs = []
    for vname, values in ex.variants.items():
        for ci, cond in enumerate(ex.grid()):
            for seed in rep.seeds:
                for pi, phase in enumerate(phases):
                    parts = [_slug(vname or "spec"), _slug(_condition_name(cond)), f"s{seed}"]
                    if phase is not None:
                        parts.append(f"p{pi}")
                    jid = "/".join(parts)
                    keep = sp.keep_traces == "all" or (
                        sp.keep_traces == "first" and seed == rep.seeds[0] and pi == 0
                    )
                    job = _job(
                        ex,
                        jid,
                        values,
                        cond,
                        seed,
                        keep_dir=str(out / "runs" / jid) if keep and out else None,
                    )
                    ref = None if phase is None else _ref_id(vname, cond, ex, seed)
                    out_runs.append(Planned(job, vname, cond, seed, phase, ref))
    return out_runs


def _job(ex: Experiment, jid: str, values: dict, cond: dict, seed: int, keep_dir: str | None) -> RunJob:
    sp = ex.spec
    variables = {**values, **{k: float(cond[k]) for k in ex.variable_keys}}
    options = {**sp.task.options, **{k: cond[k] for k in ex.task_keys}}
    return RunJob(
        id=jid,
        network=ex.network_path,
        variables=variables,
        task=sp.task.name,
        options=options,
        seed=int(seed),
        posture_noise=float(sp.repeat.posture_noise),
        neural_noise=float(sp.repeat.neural_noise),
        duration=float(sp.duration),
        record_every=int(sp.record_every),
        transient=float(sp.transient),
        metrics=list(sp.metrics),
        success=sp.success,
        schedules=[(k, s.model_dump(exclude_none=True)) for k, s in sp.schedule.items()],
        method=sp.method,
        substeps=sp.substeps,
        keep=keep_dir,
    )


def _ref_id(vname: str, cond: dict, ex: Experiment, seed: int) -> str:
    var_cond = {k: cond[k] for k in ex.variable_keys}
    return "ref/" + "/".join([_slug(vname or "spec"), _slug(_condition_name(var_cond)), f"s{seed}"])


def reference_jobs(ex: Experiment, runs: list[Planned]) -> dict[str, RunJob]:
    """The reference run of each aimed run (one per variant, variable condition and seed): the same
    start on the task the protocol aims from (flat ground), long enough to hold the aimed cycle."""
    refs: dict[str, RunJob] = {}
    for p in runs:
        if p.reference is None or p.reference in refs:
            continue
        refs[p.reference] = replace(
            p.job,
            id=p.reference,
            task=protocol(p.job.task).reference_task,
            options={},
            keep=None,
            watch=None,
            duration=float(ex.spec.repeat.aim_after) + REF_EXTRA_S,
            record_every=min(5, p.job.record_every),
            metrics=[],
            schedules=p.job.schedules,
        )
    return refs
