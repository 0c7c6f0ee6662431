"""The topology study: every topology, with its own tuned values, through the same experiments.

    neurodsl compare --study studies/topologies.yaml --out records/studies/topologies
    neurodsl compare --study-page records/studies/topologies --page docs/results/comparison.md

:func:`run_study` runs each experiment of the study (:mod:`neurodsl.experiments`) on each
topology (:mod:`.study_spec`), in ``OUT/experiments/<topology>/<experiment>/`` (resumable: a
finished experiment is read back, an interrupted one continued), then writes ``study.json``
(every number below, with the study file, the values each topology ran with and the package
versions), ``study.md`` and the figures ``study_fitness.png`` (best fitness against candidates
evaluated, stage by stage), ``study_success.png`` (success rates side by side) and
``study_activity.png`` (the first experiment's first run of each topology).

Per topology: neurons and parameters per leg (:func:`neurodsl.graph.counts.structure`: the
paper's way of counting the PF part and ours), the tuning (stages, candidates, best fitness per
stage, the number of tuned parameters), and per experiment and condition the successes out of the
runs; from the first experiment (the walk) also falls, mean speed, period, duty factor, the most
common gait and the fraction of cycles in the PF order.
"""

from __future__ import annotations

import json
import time
from collections import Counter
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from ..core.files import read_json_record
from ..core.outputs import claim, ensure_dir, write_atomic
from ..core.paths import record_path
from ..experiments import load_experiment, run_experiment
from ..experiments.report import load_results
from ..graph.counts import structure
from ..integrate.results import package_versions, warn_other_physics
from ..lang.resolve import load_network
from ..tune.records import load_history
from .motor_figures import motor_figures
from .study_figures import study_figures
from .study_spec import Study, Topology, load_study
from .study_tuning import best_values, run_stages, stages_record

__all__ = ["run_study", "study_doc", "study_markdown", "page_block", "update_page", "STUDY_FILE"]

STUDY_FILE = "study.json"


def run_study(
    study: Study | str | Path,
    out: str | Path,
    workers: int | None = None,
    resume: bool = False,
    figures: bool = True,
    progress: Optional[Callable[[int, int, str], None]] = None,
    fresh: bool = False,
) -> dict:
    """Run the study into ``out`` (see the module doc); its record (``study.json``).  ``fresh``: its
    stages and experiments run again, over what ``out`` holds."""
    st = study if isinstance(study, Study) else load_study(study)
    out = ensure_dir(out)
    with claim(out, "neurodsl compare --study"):
        if (out / STUDY_FILE).is_file():  # a study there, continued or run again
            doc = read_json_record(out / STUDY_FILE, "a study record")
            warn_other_physics(doc.get("versions") if isinstance(doc, dict) else None, out / STUDY_FILE)
        for t in st.topologies:  # the stages of every tuned topology, then its best seed's values run
            if t.stages or t.side_stages:
                run_stages(
                    t,
                    out,
                    st.spec.seeds,
                    workers=workers,
                    tick=None if progress is None else (lambda label: progress(0, 0, label)),
                    fresh=fresh,
                )
                t.values, _ = best_values(t, out, st.spec.seeds)
        plans = [
            (t, load_experiment(e, network=t.network, variables=t.values))
            for t in st.topologies
            for e in st.experiments
        ]
        total = sum(ex.n_runs for _, ex in plans)
        done_before = 0
        t0 = time.perf_counter()
        results: dict[str, dict[str, dict]] = {t.name: {} for t in st.topologies}
        for t, ex in plans:
            d = out / "experiments" / t.name / ex.name
            if not (resume and (d / "results.json").is_file()):  # a finished experiment is read back
                label = f"{t.name}: {ex.name}"
                run_experiment(
                    ex,
                    d,
                    workers=workers,
                    resume=resume and d.is_dir(),
                    figures=False,
                    fresh=fresh,
                    progress=None
                    if progress is None
                    else (lambda k, n, base=done_before, lab=label: progress(base + k, total, lab)),
                )
            done_before += ex.n_runs
            results[t.name][ex.name] = load_results(d / "results.json")
        doc = study_doc(st, results, time.perf_counter() - t0, out)
        if figures:
            doc["figures"] = [p.name for p in study_figures(doc, out) + motor_figures(st, out)]
        write_atomic(out / STUDY_FILE, json.dumps(doc, indent=1, default=float))
        write_atomic(out / "study.md", study_markdown(doc))
        write_atomic(out / "study.csv", _csv(doc))
    return doc


# ------------------------------------------------------------------------------- the record
def study_doc(
    st: Study, results: dict[str, dict[str, dict]], wall_s: float = 0.0, out: Path | None = None
) -> dict:
    """The study's record from its experiments' results (``results[topology][experiment]``) and
    its tunings (in ``out``)."""

    return {
        "study": st.spec.name,
        "description": st.spec.description,
        "file": st.file,
        "spec_text": st.text,
        "experiments": list(next(iter(results.values()), {})),
        "wall_s": wall_s,
        "experiments_wall_s": float(
            sum(r.get("wall_s") or 0.0 for res in results.values() for r in res.values())
        ),
        "versions": package_versions(),
        "seeds": list(st.spec.seeds),
        "topologies": [_topology_record(t, results[t.name], out, st.spec.seeds) for t in st.topologies],
    }


def _topology_record(t: Topology, res: dict[str, dict], out: Path | None = None, seeds=(1,)) -> dict:

    st = structure(load_network(t.network))
    keys = (
        "neurons_per_leg",
        "interneurons_per_leg",
        "synapses_per_leg",
        "free_parameters",
        "pf_parameters_per_leg",
        "pf_variables",
    )
    exps = {name: _experiment_record(r) for name, r in res.items()}
    first = next(iter(res.values()), None)
    return {
        "name": t.name,
        "label": t.label,
        "network": _rel(t.network),
        "structure": {k: st.get(k) for k in keys},
        "tuning": stages_record(t, out, list(seeds)) if t.stages else _tuning_record(t),
        "values": t.values,
        "experiments": exps,
        "walk": _walk_record(first) if first else None,
    }


def _rel(p: Path) -> str:
    """How the record names a file (:func:`neurodsl.core.paths.record_path`)."""
    return record_path(p)


def _tuning_record(t: Topology) -> dict:
    stages, seen = [], 0
    for d in t.tuning:
        rows = load_history(d / "history.csv")  # checked when the study was loaded
        evaluated = [r["evaluated"] for r in rows]
        best = [r["best_so_far"] for r in rows]
        known = [b for b in best if b is not None]
        stages.append(
            {
                "dir": _rel(d),
                "generations": len(rows),
                "candidates": int(sum(evaluated)),
                "best_fitness": max(known) if known else None,
                "curve": [[seen + int(c), b] for c, b in zip(np.cumsum(evaluated), best)],
            }
        )
        seen += int(sum(evaluated))
    return {
        "stages": stages,
        "candidates": seen,
        "tuned_parameters": len(t.values),
        "best_fitness": t.fitness,
    }


def _experiment_record(r: dict) -> dict:
    rows = [
        {
            "condition": row["condition"],
            "successes": row["successes"],
            "runs": row["runs"],
            "rate": row["rate"],
        }
        for row in r["table"]
    ]
    n = sum(x["runs"] for x in rows)
    return {"rows": rows, "successes": sum(x["successes"] for x in rows), "runs": n}


def _walk_record(r: dict) -> dict:
    """Falls, speed, period, duty, gait and PF order over the runs of the first experiment."""
    runs = r["runs"]
    m = [x.get("metrics") or {} for x in runs]

    def mean(key):
        v = [x[key] for x in m if isinstance(x.get(key), (int, float))]
        return float(np.mean(v)) if v else None

    falls = [x.get("fall_time_s") for x in runs if x.get("fall_time_s") is not None]
    gaits = Counter(x.get("gait") for x in runs if x.get("gait"))
    return {
        "runs": len(runs),
        "successes": sum(bool(x.get("success")) for x in runs),
        "falls": len(falls),
        "mean_fall_time_s": float(np.mean(falls)) if falls else None,
        "speed_mps": mean("speed_mps"),
        "period_s": mean("period_s"),
        "duty_factor": mean("duty_factor"),
        "pf_order": mean("pf_order"),
        "gait": gaits.most_common(1)[0][0] if gaits else None,
        "gaits": dict(gaits),
    }


# ------------------------------------------------------------------------------- tables
def _f(v, nd=2) -> str:
    if v is None:
        return "–"
    return f"{v:.{nd}f}" if isinstance(v, float) else str(v)


def study_markdown(doc: dict, level: int = 2) -> str:
    """The study's tables (also the block of ``docs/results/comparison.md``)."""
    h = "#" * level
    T = doc["topologies"]
    out = [
        f"{h} Structure and tuning",
        "",
        "| topology | neurons / leg | interneurons / leg | synapses / leg | PF-part parameters / leg | "
        "named variables | tuned | candidates | best fitness per stage |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for t in T:
        s, tu = t["structure"], t["tuning"]
        stages = " → ".join(_f(_best(x)) for x in tu["stages"]) or "untuned (the spec's values)"
        out.append(
            f"| {t['label']} | {s['neurons_per_leg']} | {s['interneurons_per_leg']} | "
            f"{s['synapses_per_leg']} "
            f"| {s['pf_parameters_per_leg']} | {s['free_parameters']} | {tu['tuned_parameters']} | "
            f"{tu['candidates']} | {stages} |"
        )
    out += _staged_tables(T, h)
    if doc["experiments"]:
        out += [
            "",
            f"{h} The walk ({doc['experiments'][0]})",
            "",
            "| topology | successes | falls | mean fall time (s) | speed (m/s) | period (s) | duty | gait | "
            "PF order |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for t in T:
            w = t["walk"]
            out.append(
                f"| {t['label']} | {w['successes']}/{w['runs']} | {w['falls']} | "
                f"{_f(w['mean_fall_time_s'])} | "
                f"{_f(w['speed_mps'], 3)} | {_f(w['period_s'], 3)} | {_f(w['duty_factor'])} | "
                f"{w['gait'] or '–'} | {_f(w['pf_order'])} |"
            )
        out += [
            "",
            f"{h} Experiments: successes / runs",
            "",
            "| experiment | " + " | ".join(t["label"] for t in T) + " |",
            "|---" * (len(T) + 1) + "|",
        ]
        for e in doc["experiments"]:
            cells = [f"{t['experiments'][e]['successes']}/{t['experiments'][e]['runs']}" for t in T]
            out.append(f"| {e} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def _best(stage: dict):
    """A stage's best fitness: a number (records), or over seeds the best of them (staged tuning)."""
    b = stage["best_fitness"]
    return b.get("max") if isinstance(b, dict) else b


def _spread_text(s: dict, nd: int = 2) -> str:
    if not s or s.get("mean") is None:
        return "–"
    return f"{s['mean']:.{nd}f} [{s['min']:.{nd}f}–{s['max']:.{nd}f}]"


def _staged_tables(T: list[dict], h: str) -> list[str]:
    """Per staged topology and stage: candidates, best fitness over seeds (mean [range]), motor fit
    and the muscles it cannot produce; the candidates at which it first walked unsupported."""
    staged = [t for t in T if t["tuning"].get("seeds")]
    if not staged:
        return []
    out = [
        "",
        f"{h} Tuning on equal terms: best fitness over the seeds, mean [min–max]",
        "",
        "| topology | stage | candidates per seed | best fitness | motor-pattern fit | "
        "cannot produce (error > 0.5) |",
        "|---|---|---|---|---|---|",
    ]
    for t in staged:
        tu = t["tuning"]
        for st in tu["stages"] + tu.get("side_stages", []):
            mo = st.get("motor") or {}
            cannot = ", ".join(mo.get("cannot_produce", [])) or ("none" if mo else "–")
            out.append(
                f"| {t['label']} | {st['name']} | {st['candidates']} | {_spread_text(st['best_fitness'])} | "
                f"{_spread_text(mo.get('fit', {})) if mo else '–'} | {cannot} |"
            )
    out += [
        "",
        f"{h} Candidates until the first candidate walks a whole training episode unsupported (per seed)",
        "",
        "| topology | " + " | ".join(f"seed {s}" for s in staged[0]["tuning"]["seeds"]) + " |",
        "|---" * (len(staged[0]["tuning"]["seeds"]) + 1) + "|",
    ]
    for t in staged:
        fw, chain = t["tuning"]["first_walk_candidates"], t["tuning"]["stages"]
        cells = [str(fw[str(s)]) if fw.get(str(s)) else _not_walked(chain, s) for s in t["tuning"]["seeds"]]
        out.append(f"| {t['label']} | " + " | ".join(cells) + " |")
    return out


def _not_walked(chain: list[dict], seed: int) -> str:
    """``never`` once the seed's last stage is finished, ``not yet`` while its chain is running."""
    last = next((p for p in chain[-1]["per_seed"] if p["seed"] == seed), None) if chain else None
    done = last is None or last["generations"] >= last.get("planned_generations", 0)
    return "never" if done else "not yet"


def _csv(doc: dict) -> str:
    lines = ["topology,experiment,condition,successes,runs,rate"]
    for t in doc["topologies"]:
        for e, r in t["experiments"].items():
            for row in r["rows"]:
                cond = ";".join(f"{k}={v}" for k, v in row["condition"].items()) or "base"
                lines.append(f"{t['name']},{e},{cond},{row['successes']},{row['runs']},{row['rate']:.4g}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------- the docs page
BEGIN, END = "<!-- study: begin (neurodsl compare --study-page) -->", "<!-- study: end -->"


def page_block(doc: dict) -> str:
    """The generated block of ``docs/results/comparison.md`` (markers included)."""
    return f"{BEGIN}\n{study_markdown(doc, level=3)}{END}"


def update_page(text: str, doc: dict, what: str | None = None) -> str:
    """``text`` with its study block replaced by the record's (the page must have the markers); a
    warning when the record (``what``) was made with other physics than the installed."""
    warn_other_physics(doc.get("versions"), what or f"the record of study {doc.get('study')}")
    a, b = text.find(BEGIN), text.find(END)
    if a < 0 or b < a:
        raise ValueError(f"the page has no study block (a line '{BEGIN}' ... '{END}')")
    return text[:a] + page_block(doc) + text[b + len(END) :]
