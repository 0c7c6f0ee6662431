"""The study's tuning on equal terms: every topology's stages, from the same start, with every seed.

A topology of a study may name ``stages``: tuning specs (``tunes/study/<topology>.<stage>.yaml``)
that :func:`run_stages` runs in order, each from the previous stage's best values (the first from
its spec's own start, the study's shared values), once per optimiser seed of the study, into
``OUT/tunes/<topology>/s<seed>/<stage>/``; ``side_stages`` run from the start too and are
reported, not continued (the motor-pattern stage against cat EMG).  A run found finished — its
checkpoint at its last generation, or a committed record whose ``history.csv`` has every
generation — is read back; an interrupted one is resumed; so the study resumes after a kill.

The record (:func:`stages_record`) holds, per stage, the candidates and per seed the best fitness
and its curve against the candidates of the whole chain, their mean and range over the seeds, the
number of candidates at which a candidate first walked the whole task unsupported (the tuner's
``walking`` count at support 0), and — for a motor-pattern stage — the fit of its best values per
muscle (:func:`motor_report`), the motoneuron phases the topology cannot produce.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from ..core.paths import record_path
from ..core.yamlio import load_yaml
from ..lang.varfile import load_variables
from ..tune.checkpoint import CHECKPOINT, load_checkpoint
from ..tune.motor import absolute_options, build_stage, fit_of
from ..tune.problem import load_tune_spec
from ..tune.records import load_history
from ..tune.run import resume_tuning, run_tuning

__all__ = [
    "stage_name",
    "stage_dir",
    "stage_generations",
    "run_stages",
    "stages_record",
    "best_values",
    "motor_report",
    "CANNOT_PRODUCE",
]

#: a muscle whose motor-pattern error stays above this is one the topology cannot produce
CANNOT_PRODUCE = 0.5


def stage_name(spec: Path) -> str:
    """``tunes/study/habu2019.motor_emg.yaml`` → ``motor_emg`` (the last dotted part of the stem)."""
    return Path(spec).name.removesuffix(".yaml").rsplit(".", 1)[-1]


def stage_dir(out: Path, topology: str, seed: int, spec: Path) -> Path:
    return Path(out) / "tunes" / topology / f"s{seed}" / stage_name(spec)


def _history(d: Path) -> list[dict]:
    p = d / "history.csv"
    return load_history(p) if p.exists() else []


def stage_generations(spec: Path) -> int:
    """The generations a stage's tuning spec plans."""
    return int(load_tune_spec(spec).spec.optimizer.generations)


def _finished(d: Path, spec: Path) -> bool:

    if (d / CHECKPOINT).is_file():
        ck = load_checkpoint(d)
        return int(ck["generation"]) >= int(ck["target_generations"])
    return (d / "best.yaml").is_file() and len(_history(d)) >= stage_generations(spec)


def _run(spec: Path, d: Path, seed: int, start: Optional[Path], workers, fresh: bool = False) -> None:
    """One stage's run: read back when finished, resumed when interrupted (``fresh``: run again)."""
    if fresh:
        run_tuning(spec, d, workers=workers, progress=False, plot=True, seed=seed, start=start, fresh=True)
        return
    if _finished(d, spec):
        return
    if (d / CHECKPOINT).is_file():
        resume_tuning(d, workers=workers, progress=False, plot=True)
    else:
        run_tuning(spec, d, workers=workers, progress=False, plot=True, seed=seed, start=start)


def run_stages(
    topology,
    out: Path,
    seeds: list[int],
    workers=None,
    tick: Optional[Callable[[str], None]] = None,
    fresh: bool = False,
) -> None:
    """Every stage of ``topology`` (a :class:`~neurodsl.compare.study_spec.Topology`) with every seed."""
    for seed in seeds:
        prev = None
        for spec in topology.stages:
            d = stage_dir(out, topology.name, seed, spec)
            if tick:
                tick(f"{topology.name} s{seed} {stage_name(spec)}")
            _run(spec, d, seed, None if prev is None else prev / "best.yaml", workers, fresh)
            prev = d
        for spec in topology.side_stages:
            if tick:
                tick(f"{topology.name} s{seed} {stage_name(spec)}")
            _run(spec, stage_dir(out, topology.name, seed, spec), seed, None, workers, fresh)


def _best_fitness(d: Path) -> Optional[float]:

    data = load_yaml(d / "best.yaml").data if (d / "best.yaml").is_file() else None
    f = data.get("fitness") if isinstance(data, dict) else None
    return float(f) if isinstance(f, (int, float)) else None


def best_values(topology, out: Path, seeds: list[int]) -> tuple[dict[str, float], Optional[int]]:
    """The values of the seed whose last chained stage reached the best fitness, and that seed."""
    if not topology.stages:
        return dict(topology.values), None
    last = topology.stages[-1]
    scored = [
        (f, s) for s in seeds if (f := _best_fitness(stage_dir(out, topology.name, s, last))) is not None
    ]
    if not scored:
        return {}, None
    f, s = max(scored)
    return load_variables(stage_dir(out, topology.name, s, last) / "best.yaml"), s


def _curve(rows: list[dict], seen: int) -> tuple[list, int, Optional[int]]:
    """(best-so-far against candidates, candidates after the stage, candidates at the first walk)."""
    curve, first = [], None
    for r in rows:
        seen += int(r["evaluated"])
        b = r.get("best_so_far")
        curve.append([seen, float(b) if b not in (None, "") else None])
        walked = int(r.get("walking") or 0) > 0 and float(r.get("support") or 0.0) == 0.0
        if first is None and walked:
            first = seen
    return curve, seen, first


def _spread(values: list) -> dict:
    v = [x for x in values if x is not None and math.isfinite(x)]
    if not v:
        return {"mean": None, "min": None, "max": None}
    return {"mean": float(np.mean(v)), "min": float(min(v)), "max": float(max(v))}


def stages_record(topology, out: Path, seeds: list[int]) -> dict:
    """The tuning part of the study record for ``topology`` (see the module doc)."""
    chain, side, first_walk = [], [], {s: None for s in seeds}
    seen = {s: 0 for s in seeds}
    for spec in topology.stages:
        rec = _stage(topology, out, seeds, spec, seen, first_walk)
        chain.append(rec)
    for spec in topology.side_stages:
        side.append(_stage(topology, out, seeds, spec, {s: 0 for s in seeds}, {s: None for s in seeds}))
    values, best_seed = best_values(topology, out, seeds)
    return {
        "seeds": list(seeds),
        "stages": chain,
        "side_stages": side,
        "best_seed": best_seed,
        "candidates": int(max(seen.values(), default=0)),
        "tuned_parameters": len(values),
        "first_walk_candidates": {str(s): first_walk[s] for s in seeds},
        "best_fitness": chain[-1]["best_fitness"]["max"] if chain else topology.fitness,
    }


def _stage(topology, out: Path, seeds: list[int], spec: Path, seen: dict, first_walk: dict) -> dict:
    per, planned = [], stage_generations(spec)
    for s in seeds:
        d = stage_dir(out, topology.name, s, spec)
        curve, seen[s], first = _curve(_history(d), seen[s])
        if first_walk.get(s) is None and first is not None:
            first_walk[s] = first
        per.append(
            {
                "seed": s,
                "dir": record_path(d),
                "generations": len(curve),
                "planned_generations": planned,
                "candidates": int(sum(int(r["evaluated"]) for r in _history(d))),
                "best_fitness": _best_fitness(d),
                "curve": curve,
            }
        )
    rec = {
        "name": stage_name(spec),
        "spec": record_path(spec),
        "per_seed": per,
        "candidates": per[0]["candidates"] if per else 0,
        "finished_seeds": sum(p["generations"] >= planned for p in per),
        "best_fitness": _spread([p["best_fitness"] for p in per]),
    }
    if _is_motor(spec):
        rec["motor"] = motor_report(spec, topology, out, seeds)
    return rec


def _is_motor(spec: Path) -> bool:

    return load_tune_spec(spec).spec.task.name == "motor_pattern"


def motor_report(spec: Path, topology, out: Path, seeds: list[int], keep_profiles: bool = False) -> dict:
    """The fit of each seed's best values of a motor-pattern stage, per muscle; the muscles no seed
    brings below :data:`CANNOT_PRODUCE` (the phases the topology cannot produce)."""

    pr = load_tune_spec(spec)
    t = pr.spec.task
    stage = build_stage(pr.network_path, pr.fixed, absolute_options(t.options, pr.base))
    fits = {}
    for s in seeds:
        d = stage_dir(out, topology.name, s, spec)
        if (d / "best.yaml").is_file():
            fits[s] = fit_of(
                stage,
                {**pr.fixed, **load_variables(d / "best.yaml")},
                t.duration,
                pr.spec.evaluation.seeds[0],
                pr.spec.evaluation.neural_noise,
                keep_profiles,
            )
    if not fits:
        return {}
    best = max(fits, key=lambda s: fits[s].fit)
    muscles = list(fits[best].per_muscle)
    lowest = {m: min(f.per_muscle[m] for f in fits.values()) for m in muscles}
    rep = {
        "target": stage.target.source,
        "fit": _spread([f.fit for f in fits.values()]),
        "best_seed": best,
        "per_muscle": {m: round(fits[best].per_muscle[m], 4) for m in muscles},
        "cannot_produce": sorted(m for m, e in lowest.items() if e > CANNOT_PRODUCE),
    }
    if keep_profiles:
        rep["profiles"] = {m: fits[best].profiles[m] for m in muscles if m in fits[best].profiles}
        rep["stage"] = stage
    return rep
