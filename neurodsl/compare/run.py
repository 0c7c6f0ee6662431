"""Compare CPG topologies on the same body, task and metrics (issue 6).

    from neurodsl.compare.run import compare
    res = compare(["networks/habu2019_cat.yaml", "networks/markin2016_cat.yaml"], task="suspended",
                  duration=10.0, out="runs/compare")
    res.rows        # one dict per spec, keys = COLUMNS

CLI: ``neurodsl compare SPEC... --task suspended|flat [--duration S] [--tune-budget N] --out DIR``
(``neurodsl.cli.compare``).  Writes ``compare.md``, ``compare.csv``, ``compare.json`` and figures
``compare_activity.png``, ``compare_counts.png``, ``compare_joints.png`` (and ``compare_limb.png``
when a spec runs on the single-joint limb) to DIR, and every run's traces
under ``DIR/runs/<spec>``.

Body: a spec whose ``motors`` drive only ``flexor`` and ``extensor`` runs on the Markin 2010
single-joint limb (:class:`neurodsl.body.limb.MarkinLimb`, which always has its ground-reaction moment in
stance, whatever the task); every other spec on the cat of its ``body`` section in the given task.

Columns (:data:`COLUMNS`):

* structure (from the spec, :func:`neurodsl.graph.counts.structure`): neurons and interneurons
  per leg (circuit instance; the whole network when it has no instances), synapses per leg and in
  all, free parameters (named variables of the spec), PF-part parameters per leg
  (``neurodsl.graph.build.counts``: every weight onto a PF neuron or onto a PF neuron's own
  interneuron, every drive gain onto a PF neuron and every parameter override of a PF neuron;
  PF → Mn weights not counted) and the number of distinct named variables those PF-part values use;
* rhythm (on flat ground only before a fall): period (RG-F burst onsets; for the limb the reference's
  ω sign events), stance and swing
  durations (suspended cat: RG-E above RG-F; flat: foot load; limb: ω > 0), duty factor, the order
  of the PF bursts in the RG-F cycle with their mean onset phases and the fraction of cycles in that
  order (:func:`neurodsl.analysis.loop.pf_sequence`);
* body: gait (Hildebrand lags), forward speed, time to fall, joint-angle ranges (ptp after the
  transient and before a fall — from 0.5 s if the fall comes earlier —, mean over legs of a
  joint), real-time factor of the closed loop (after a warm-up that compiles every kernel).

With ``tune_budget=N`` every cat spec is first tuned by the GA of :mod:`neurodsl.tune` with the same
budget (population P = clip(⌈√N⌉, 4, 300), ⌊N/P⌋ generations, every variable with ``min``/``max``,
the paper's fitness — locomotion time on flat ground); the comparison then runs with the best
variables.  The suspended task has no tuning fitness and the limb is not a tuning task: those specs
run untuned and the table says so.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from ..analysis.reduce import reduce_limb, reduce_run
from ..body.limb import MarkinLimb
from ..core.errors import SpecError, did_you_mean
from ..core.outputs import claim
from ..couple.loop import ClosedLoop
from ..graph.counts import structure
from ..lang.resolve import load_network
from ..tune import run_tuning
from ..tune.problem import load_tune_data
from .figures import plot_comparison, plot_tuning_histories
from .tables import COLUMNS, order_text, write_tables

__all__ = ["compare", "ComparisonResult", "LIMB_MUSCLES", "uses_limb"]

LIMB_MUSCLES = {"flexor", "extensor"}


@dataclass
class ComparisonResult:
    rows: list[dict]
    details: list[dict] = field(default_factory=list)
    out_dir: Path | None = None
    files: list[Path] = field(default_factory=list)


def uses_limb(net) -> bool:
    """Does the spec drive the single-joint limb (motors name only ``flexor``/``extensor``)?"""
    muscles = {m for m, _ in net.motors.values()}
    return bool(muscles) and muscles <= LIMB_MUSCLES


# ----------------------------------------------------------------------------------- runs
def _tune(
    spec_path: Path, budget: int, duration: float, out: Path, workers: int | None, fixed: dict | None = None
) -> dict:
    """The GA of the comparison's budget on flat ground (population ⌈√N⌉ within 4..300)."""
    P = int(min(300, max(4, math.ceil(math.sqrt(budget)))))
    G = max(1, budget // P)
    data = {
        "neurodsl_tune": 1,
        "description": f"compare --tune-budget {budget}",
        "network": str(spec_path.resolve()),
        "variables": dict(fixed or {}),
        "parameters": {"*": "spec"},
        "initial": {
            "distribution": "gaussian",
            "spread": 0.1,
            "relative_to": "range",
            "include_current": True,
        },
        "optimizer": {
            "method": "ga",
            "population": P,
            "generations": G,
            "seed": 0,
            "elites": 2,
            "alpha": 0.5,
            "locus_rate": 0.3,
            "pair_rate": 1.0,
        },
        "task": {"name": "flat", "duration": float(duration), "record_every": 10, "stop_on_fall": True},
        "evaluation": {"seeds": [0], "posture_noise": 0.0, "neural_noise": 0.0},
        "fitness": {"locomotion_time": {"weight": 1}},
    }
    problem = load_tune_data(data, file=f"<compare tune of {spec_path.name}>", base=spec_path.parent)
    res = run_tuning(problem, out, workers=workers, progress=False, plot=False)
    return {
        "variables": res.best_variables,
        "fitness": res.best_fitness,
        "population": P,
        "generations": G,
        "evaluations": P * G,
        "parameters": len(res.names),
        "dir": str(out),
    }


def _run_one(
    spec_path: Path,
    task: str,
    duration: float,
    transient: float,
    variables: dict | None,
    run_dir: Path | None,
) -> tuple[dict, Any]:
    net = load_network(spec_path)
    st = structure(net)
    limb = uses_limb(net)
    if limb:
        loop = ClosedLoop(net, body=MarkinLimb(), variables=variables)
        body = "single-joint limb"
    else:
        loop = ClosedLoop(net, task=task, variables=variables)
        body = Path(str(net.body_spec or "bodies/cat.yaml")).name
    loop.run(0.02)  # warm-up: compile every kernel outside the timed run
    loop.reset()
    r = loop.run(duration)
    if run_dir is not None:
        r.save(run_dir)
    row: dict = {c: None for c in COLUMNS}
    row.update(
        {
            k: st[k]
            for k in (
                "neurons_per_leg",
                "interneurons_per_leg",
                "synapses_per_leg",
                "synapses_total",
                "free_parameters",
                "pf_parameters_per_leg",
                "pf_variables",
            )
        }
    )
    row.update(
        spec=spec_path.stem,
        body=body,
        task="limb (stance: ω > 0)" if limb else task,
        real_time_factor=r.meta.get("real_time_factor"),
    )
    detail: dict = {
        "spec": str(spec_path),
        "structure": {k: v for k, v in st.items() if k != "counts"},
        "counts": st["counts"],
    }
    if limb:
        _limb_metrics(r, transient, row, detail)
    else:
        _cat_metrics(r, transient, row, detail)
    return row, (r, detail)


def _limb_metrics(r, transient: float, row: dict, detail: dict) -> None:
    """The single-joint limb's columns (stance: ω > 0) into ``row``, and its details."""
    m = reduce_limb(r, transient)
    row.update(_metric_columns(m), gait="single limb", speed_mps=None, time_to_fall_s=None)
    row["joint_range_deg"] = m.joint_range_deg or None
    detail.update(limb=m.limb, pf_sequence=m.pf_sequence, joint_min_max_rad=m.joint_extremes_rad)


def _cat_metrics(r, transient: float, row: dict, detail: dict) -> None:
    """The cat's columns into ``row`` (after the transient, before a fall), and its summary."""
    m = reduce_run(r, transient)
    s = m.summary
    row.update(
        _metric_columns(m),
        gait=s.get("gait"),
        speed_mps=s.get("speed_mps"),
        time_to_fall_s=m.fall_time_s,
    )
    summary = {k: v for k, v in s.items() if k != "cpg"}
    if m.fall_time_s is not None:
        summary["cpg_before_fall"] = True
    detail.update(summary=summary, pf_sequence=m.pf_sequences)


def _metric_columns(m) -> dict:
    """The columns every body has, from the run's reduction (:class:`~.analysis.reduce.RunMetrics`)."""
    return {
        "period_s": m.rg_period_s,
        "period_cv": m.rg_period_cv,
        "stance_s": m.stance_s,
        "swing_s": m.swing_s,
        "duty_factor": m.duty_factor,
        "joint_range_deg": m.joint_range_deg,
        "phase_order": order_text(m.pf_sequence),
        "phase_order_fraction": m.pf_sequence_fraction,
    }


def compare(
    specs: Sequence[str | Path],
    task: str = "suspended",
    duration: float = 10.0,
    tune_budget: int = 0,
    out: str | Path | None = None,
    transient: float = 2.0,
    workers: int | None = 1,
    figures: bool = True,
    variables: dict[str, float] | None = None,
    variables_for: dict[str, dict[str, float]] | None = None,
) -> ComparisonResult:
    """Run every spec on its body in ``task`` and tabulate :data:`COLUMNS` (see the module doc).

    ``variables``: values set in every spec that has a variable of that name (e.g. the feedback
    gains ``w_Ia``, ``w_load`` of both cat specs); fixed, not tuned, with ``tune_budget``.  A name
    that no spec has is an error.  ``variables_for``: values for one spec only, by the stem of its
    file name (``{"habu2019_cat": {...}}``), over ``variables``; each must be a variable of it."""
    if task not in ("suspended", "flat"):
        raise SpecError(f"compare: unknown task '{task}' (choose suspended or flat)")
    if not specs:
        raise SpecError("compare: give at least one network spec")
    transient = min(transient, duration / 3.0)  # short runs keep two thirds for the metrics
    out_dir = Path(out) if out is not None else None
    values = (dict(variables or {}), dict(variables_for or {}))
    if out_dir is None:
        return _compare(specs, task, duration, tune_budget, None, transient, workers, figures, values)

    with claim(out_dir, "neurodsl compare"):  # one comparison per directory
        return _compare(specs, task, duration, tune_budget, out_dir, transient, workers, figures, values)


def _checked_values(specs, nets, given: dict, scoped: dict) -> list[dict]:
    """Each spec's fixed values: those of ``given`` it has, then its own of ``scoped`` (by stem)."""
    known = set().union(*(set(n.variables) for n in nets))
    bad = [k for k in given if k not in known]
    if bad:
        raise SpecError(f"compare: no spec has a variable '{bad[0]}'" + did_you_mean(bad[0], sorted(known)))
    stems = [Path(sp).stem for sp in specs]
    for stem in scoped:
        if stem not in stems:
            raise SpecError(
                f"compare: --variables {stem}=...: no spec named {stem} (the specs: {', '.join(stems)})"
                + did_you_mean(stem, stems)
            )
    out = []
    for stem, net in zip(stems, nets):
        own = scoped.get(stem, {})
        bad = [k for k in own if k not in net.variables]
        if bad:
            raise SpecError(
                f"compare: --variables {stem}=...: {stem} has no variable '{bad[0]}'"
                + did_you_mean(bad[0], sorted(net.variables))
            )
        out.append({**{k: float(v) for k, v in given.items() if k in net.variables}, **own})
    return out


def _compare(
    specs, task, duration, tune_budget, out_dir, transient, workers, figures, values
) -> ComparisonResult:
    rows, details, runs = [], [], []

    nets = [load_network(Path(sp)) for sp in specs]
    given, scoped = values
    for sp, net, fixed in zip(specs, nets, _checked_values(specs, nets, given, scoped)):
        path = Path(sp)
        variables, tuned = (dict(fixed) or None), "no"
        if tune_budget:
            if uses_limb(net):
                tuned = "no (the limb is not a tuning task)"
            else:
                tdir = (out_dir or Path(".")) / "tune" / path.stem
                info = _tune(path, int(tune_budget), duration, tdir, workers, fixed)
                variables = {**fixed, **info["variables"]}
                tuned = (
                    f"GA {info['evaluations']} evals ({info['population']}×{info['generations']}), "
                    f"{info['parameters']} params, best t = {info['fitness']:.2f} s"
                )
        t0 = time.perf_counter()
        row, (r, detail) = _run_one(
            path,
            task,
            duration,
            transient,
            variables,
            out_dir / "runs" / path.stem if out_dir is not None else None,
        )
        row["tuned"] = tuned
        detail["wall_s"] = time.perf_counter() - t0
        if fixed:
            detail["set_variables"] = fixed
        if tune_budget and variables:
            detail["tuned_variables"] = {k: v for k, v in variables.items() if k not in fixed}
        rows.append(row)
        details.append(detail)
        runs.append(r)
    res = ComparisonResult(rows, details, out_dir)
    if out_dir is not None:
        res.files += write_tables(
            rows,
            details,
            out_dir,
            task=task,
            duration=duration,
            tune_budget=tune_budget,
            variables=given,
            variables_for={k: len(v) for k, v in scoped.items()},
        )
        if figures:
            res.files += plot_comparison(rows, runs, out_dir, transient=transient)
            if tune_budget and (out_dir / "tune").is_dir():
                res.files += [plot_tuning_histories(out_dir / "tune", out_dir / "compare_tuning.png")]
    return res
