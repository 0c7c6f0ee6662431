"""Running an experiment: reference runs, aiming, every run in parallel, saved as each finishes.

:func:`run_experiment` plans the runs (:mod:`.plan`), runs the reference runs that aim the
perturbations and aims them (:mod:`.aim`), then runs everything on the tuner's executors (a local
process pool by default, a Dask cluster with ``scheduler``).  Every finished run is appended at once
to ``runs.jsonl`` in the output folder (one JSON line, flushed and synced), so a killed experiment
loses no finished run: ``resume=True`` reads the file (a line cut short by the kill is dropped)
and runs only what is missing.  At the end ``results.json``, ``results.csv``, ``report.md`` and the
figures are written (:mod:`.report`, :mod:`.figures`), each file whole.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..body.spec import load_body
from ..body.task_options import task_options
from ..core.errors import SpecError
from ..core.outputs import claim, ensure_dir, write_atomic
from ..tune import executors
from . import aim
from .plan import Planned, plan, reference_jobs
from .report import write_results
from .runs import run_job, run_reference
from .spec import Experiment, load_experiment

__all__ = ["ExperimentResult", "run_experiment", "RUNS_FILE"]

RUNS_FILE = "runs.jsonl"
#: the contact watch spans this much before and after the aimed hit (s)
WATCH_MARGIN_S = 0.35


@dataclass
class ExperimentResult:
    experiment: Experiment
    out_dir: Path
    runs: list[dict]
    planned: list[Planned]
    files: list[Path] = field(default_factory=list)
    wall_s: float = 0.0


def _done(out: Path) -> dict[str, dict]:
    """Finished runs of an interrupted experiment (a cut-off last line is dropped)."""
    p = out / RUNS_FILE
    done = {}
    if p.exists():
        for ln in p.read_text(encoding="utf-8", errors="replace").splitlines():
            try:
                rec = json.loads(ln)
            except ValueError:
                continue
            if isinstance(rec, dict) and isinstance(rec.get("id"), str):
                done[rec["id"]] = rec
    return done


def _append(out: Path, rec: dict) -> None:
    with open(out / RUNS_FILE, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(rec, default=_plain) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _plain(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def _aim(ex: Experiment, runs: list[Planned], refs: dict[str, Any]) -> list[Planned]:
    """Fill in each aimed run's task options from its reference run (or mark it failed)."""
    from ..body.tasks import STRING_LENGTH, pendulum_target

    body = load_body()
    out = []
    rep = ex.spec.repeat
    for p in runs:
        if p.reference is None:
            out.append(p)
            continue
        ref = refs.get(p.reference)
        try:
            if isinstance(ref, str) or ref is None:
                raise ValueError(f"reference run failed: {ref}")
            cyc = aim.aimed_cycle(ref, rep.phase_leg, rep.aim_after)
            t = cyc.at(p.phase)
            opts = task_options(p.job.task, p.job.options)
            if p.job.task == "pendulum":
                target = pendulum_target({**opts, "at": None}, body)
                new = aim.pendulum_aim(ref, t, opts["side"], target, body.torso.height, STRING_LENGTH)
                job = replace(
                    p.job, options={**p.job.options, **new}, watch=(t - WATCH_MARGIN_S, t + WATCH_MARGIN_S)
                )
            else:
                job = replace(p.job, options={**p.job.options, **aim.step_aim(ref, t, rep.phase_leg)})
            out.append(replace(p, job=job))
        except ValueError as e:
            out.append(replace(p, job=replace(p.job, task="<unaimed>", options={"error": str(e)})))
    return out


def run_experiment(
    spec: str | Path | Experiment,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: Any = None,
    resume: bool = False,
    figures: bool = True,
    progress: Callable[[int, int], None] | None = None,
    fresh: bool = False,
) -> ExperimentResult:
    """Run every run of an experiment into ``out`` (see the module doc); ``fresh``: an experiment
    there starts over (its runs are forgotten)."""
    ex = spec if isinstance(spec, Experiment) else load_experiment(spec)
    out = ensure_dir(out)
    with claim(out, f"experiment {ex.name}"):
        if fresh and not resume:
            (out / RUNS_FILE).unlink(missing_ok=True)
        done = _done(out) if resume else {}
        if not resume and (out / RUNS_FILE).exists():
            raise SpecError(
                f"{out}: holds an experiment already; continue it with --resume or choose another --out"
            )
        write_atomic(out / "experiment.yaml", ex.text)
        t0 = time.perf_counter()
        runs = plan(ex, out)
        with executors.make_executor(workers, scheduler) as exe:
            runs = _aim(ex, runs, _references(ex, runs, exe, out, done))
            results = _run_all(runs, exe, out, done, progress)
        res = ExperimentResult(ex, out, results, runs, wall_s=time.perf_counter() - t0)

        res.files = write_results(res, figures=figures)
    return res


def _references(ex, runs, exe, out: Path, done: dict) -> dict:
    refs = reference_jobs(ex, runs)
    if not refs:
        return {}
    jobs = list(refs.values())
    got = exe.map(run_reference, [(j,) for j in jobs])
    return {j.id: r for j, r in zip(jobs, got)}


def _run_all(runs: list[Planned], exe, out: Path, done: dict, progress) -> list[dict]:
    todo = [p for p in runs if p.job.id not in done]
    results = dict(done)
    n_total = len(runs)
    if progress is not None:
        progress(len(results), n_total)
    unaimed = [p for p in todo if p.job.task == "<unaimed>"]
    for p in unaimed:
        rec = {"id": p.job.id, "success": False, "why": "not aimed", "error": p.job.options.get("error")}
        results[p.job.id] = rec
        _append(out, rec)
    jobs = [p.job for p in todo if p.job.task != "<unaimed>"]

    def got(i: int, rec: dict) -> None:
        results[rec["id"]] = rec
        _append(out, rec)
        if progress is not None:
            progress(len(results), n_total)

    def lost(args: tuple, exc: BaseException) -> dict:
        return {
            "id": args[0].id,
            "success": False,
            "why": "error",
            "error": f"worker lost: {type(exc).__name__}: {exc}",
        }

    exe.map(run_job, [(j,) for j in jobs], on_result=got, on_error=lost)
    return [results[p.job.id] for p in runs]
