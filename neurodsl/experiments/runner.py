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

from ..core.errors import SpecError
from ..core.files import read_json_record
from ..core.outputs import claim, ensure_dir, write_atomic
from ..integrate.results import warn_other_physics
from ..tune import executors
from . import aim
from .job import ReferenceRun, RunResult
from .plan import Planned, plan, reference_jobs
from .protocols import protocol
from .report import write_results
from .runs import run_job, run_reference
from .spec import Experiment, load_experiment

__all__ = ["ExperimentResult", "run_experiment", "RUNS_FILE"]

RUNS_FILE = "runs.jsonl"


@dataclass
class ExperimentResult:
    experiment: Experiment
    out_dir: Path
    runs: list[RunResult]  # in the order of planned
    planned: list[Planned]
    files: list[Path] = field(default_factory=list)
    wall_s: float = 0.0


def _done(out: Path) -> dict[str, RunResult]:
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
                done[rec["id"]] = RunResult.from_record(rec)
    return done


def _append(out: Path, res: RunResult) -> None:
    with open(out / RUNS_FILE, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(res.record(), default=_plain) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _plain(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def _aim(ex: Experiment, runs: list[Planned], refs: dict[str, ReferenceRun]) -> list[Planned]:
    """Each aimed run's job aimed by its task's protocol from its reference run (or why it cannot be)."""
    out = []
    rep = ex.spec.repeat
    for p in runs:
        if p.reference is None:
            out.append(p)
            continue
        ref = refs.get(p.reference)
        try:
            if ref is None or not ref.ok:
                raise ValueError(f"reference run failed: {None if ref is None else ref.error}")
            t = aim.aimed_cycle(ref.result, rep.phase_leg, rep.aim_after).at(p.phase)
            out.append(replace(p, job=protocol(p.job.task).aim(p.job, ref.result, t, rep.phase_leg)))
        except ValueError as e:
            out.append(replace(p, error=str(e)))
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
        _other_physics(out)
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


def _other_physics(out: Path) -> None:
    """A warning when ``out`` holds a record made with other physics (continued or replaced)."""
    rec = out / "results.json"
    if rec.is_file():
        try:
            doc = read_json_record(rec, "an experiment's results")
        except SpecError:
            return  # a record that cannot be read names no versions; it is replaced
        warn_other_physics(doc.get("versions") if isinstance(doc, dict) else None, rec)


def _references(ex, runs, exe, out: Path, done: dict) -> dict[str, ReferenceRun]:
    refs = reference_jobs(ex, runs)
    if not refs:
        return {}
    jobs = list(refs.values())
    got = exe.map(run_reference, [(j,) for j in jobs])
    return {j.id: r for j, r in zip(jobs, got)}


def _run_all(runs: list[Planned], exe, out: Path, done: dict, progress) -> list[RunResult]:
    todo = [p for p in runs if p.job.id not in done]
    results: dict[str, RunResult] = dict(done)
    n_total = len(runs)
    if progress is not None:
        progress(len(results), n_total)
    for p in todo:
        if p.error is not None:
            res = RunResult.failure(p.job.id, "unaimed", "not aimed", p.error)
            results[p.job.id] = res
            _append(out, res)
    jobs = [p.job for p in todo if p.error is None]

    def got(i: int, res: RunResult) -> None:
        results[res.id] = res
        _append(out, res)
        if progress is not None:
            progress(len(results), n_total)

    def lost(args: tuple, exc: BaseException) -> RunResult:
        return RunResult.failure(args[0].id, "error", "error", f"worker lost: {type(exc).__name__}: {exc}")

    exe.map(run_job, [(j,) for j in jobs], on_result=got, on_error=lost)
    return [results[p.job.id] for p in runs]
