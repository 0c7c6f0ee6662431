"""What an experiment found, written down: ``results.json`` (every run, its verdict, the summary
table and the comparison with the paper), ``results.csv`` (a row per run), ``report.md`` (a table
per variant with success counts such as ``7/8``, beside the paper's result) and the figures.

:func:`summary_table` and :func:`paper_verdict` are the numbers; :func:`report_markdown` renders
them, and the same function renders ``docs/results/experiments.md`` from committed ``results.json`` files
(:func:`docs_page`), so no number on that page is typed by hand.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections import Counter
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..core.outputs import record_json, write_atomic
from ..core.paths import record_path
from ..integrate.results import package_versions, warn_other_physics
from .figures import experiment_figures

__all__ = [
    "write_results",
    "summary_table",
    "paper_verdict",
    "largest_passing",
    "verdict_of",
    "report_markdown",
    "docs_page",
    "load_results",
]


def _rows(res) -> list[dict]:
    """Each run with what it is a run of."""
    out = []
    for p, r in zip(res.planned, res.runs):
        out.append(
            {
                "id": p.job.id,
                "variant": p.variant,
                "condition": p.condition,
                "seed": p.seed,
                "phase": p.phase,
                "options": {} if p.error is not None else dict(p.job.options),  # unaimed: none applied
                **r.record(),
            }
        )
    return out


def summary_table(runs: list[dict]) -> list[dict]:
    """One row per (variant, condition): successes / runs, mean speed and cycle of the successful
    runs, the commonest gait, the commonest reason of failure."""
    groups: dict[tuple, list[dict]] = {}
    for r in runs:
        groups.setdefault((r["variant"], json.dumps(r["condition"], sort_keys=True)), []).append(r)
    table = []
    for (variant, cond), rs in groups.items():
        ok = [r for r in rs if r.get("success")]
        speeds = [r["speed_mps"] for r in ok if r.get("speed_mps") is not None]
        periods = [(r.get("metrics") or {}).get("period_s") for r in ok]
        periods = [p for p in periods if p is not None]
        gaits = Counter(r.get("gait") for r in ok if r.get("gait"))
        why = Counter(r.get("why", "").split(" at ")[0] for r in rs if not r.get("success"))
        table.append(
            {
                "variant": variant,
                "condition": json.loads(cond),
                "successes": len(ok),
                "runs": len(rs),
                "rate": len(ok) / len(rs),
                "speed_mps": float(np.mean(speeds)) if speeds else None,
                "speed_min_mps": float(min(speeds)) if speeds else None,
                "speed_max_mps": float(max(speeds)) if speeds else None,
                "period_s": float(np.mean(periods)) if periods else None,
                "gait": gaits.most_common(1)[0][0] if gaits else None,
                "failure": why.most_common(1)[0][0] if why else None,
            }
        )
    return table


def largest_passing(rows: list[dict], key: str, rate: float):
    """The largest value of condition ``key`` below which every condition passes: going up the
    values, the last one before the first whose rows do not all reach ``rate`` (None when the
    smallest fails).  A failure at 1.0 kg ends the count there, even if 1.5 kg passes again."""
    best = None
    for v in sorted({t["condition"][key] for t in rows}):
        if not all(t["rate"] >= rate for t in rows if t["condition"][key] == v):
            break
        best = v
    return best


def verdict_of(doc: dict) -> dict | None:
    """The paper's result against a record's table, by the rule of this code (:func:`paper_verdict`;
    a record keeps the verdict it was written with, the docs are made with this one)."""
    paper = (doc.get("experiment") or {}).get("paper")
    return paper_verdict(paper, doc["table"]) if paper else doc.get("paper_verdict")


def paper_verdict(spec: dict, table: list[dict]) -> dict | None:
    """The paper's result against ours (``spec``: the experiment's ``paper`` mapping)."""
    if not spec:
        return None
    variants = list(dict.fromkeys(t["variant"] for t in table))
    variant = spec.get("variant") or variants[0]
    rows = [t for t in table if t["variant"] == variant]
    measure, rate = spec.get("measure", "all"), spec.get("rate", 0.875)
    out = {
        "variant": variant,
        "measure": measure,
        "paper": spec.get("value"),
        "unit": spec.get("unit", ""),
        "claim": spec.get("claim"),
    }
    if measure == "all":
        n_ok, n = sum(t["successes"] for t in rows), sum(t["runs"] for t in rows)
        out.update(ours=f"{n_ok}/{n}", reproduced=n > 0 and n_ok / n >= rate)
    elif measure == "largest":
        key = spec["condition"]
        best = largest_passing(rows, key, rate)
        at_paper = [t for t in rows if t["condition"][key] == spec["value"]]
        out.update(
            ours=best,
            reproduced=best is not None and best >= spec["value"],
            at_paper_value=f"{at_paper[0]['successes']}/{at_paper[0]['runs']}" if at_paper else None,
        )
    else:  # speed_range
        key = spec["condition"]
        have = [t for t in rows if t["speed_mps"] is not None]
        by_value: dict = {}
        for t in have:  # other conditions (lam, k_stiff) averaged: does the speed rise with this one?
            by_value.setdefault(t["condition"][key], []).append(t["speed_mps"])
        speeds = [float(np.mean(by_value[v])) for v in sorted(by_value)]
        lo = min((t["speed_min_mps"] for t in have), default=None)
        hi = max((t["speed_max_mps"] for t in have), default=None)
        rising = len(speeds) >= 2 and all(b > a for a, b in zip(speeds, speeds[1:]))
        out.update(
            ours=[lo, hi],
            paper=[spec.get("value"), spec.get("value_max")],
            rising=rising,
            reproduced=lo is not None and rising and lo <= spec["value"] and hi >= spec["value_max"],
        )
    return out


def _fmt(v, nd=3) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.{nd}g}"
    if isinstance(v, dict):
        return ", ".join(f"{k} = {_fmt(x)}" for k, x in v.items()) or "—"
    if isinstance(v, list):
        return "–".join(_fmt(x) for x in v)
    return str(v)


def _support_text(ex: dict) -> str:
    """How much of the body weight the runs' harness carried (task option or condition 'support')."""
    s = (ex.get("options") or {}).get("support")
    if "support" in (ex.get("conditions") or {}):
        return ", the body-weight support a condition (a harness; only unsupported runs are walks)"
    return f", {100 * s:g} % of the body weight supported by a harness (not a walk on its own)" if s else ""


def report_markdown(doc: dict, level: int = 1, figure_dir: str | None = None) -> str:
    """The report of one experiment (``doc``: its results.json) as Markdown."""
    h = "#" * level
    ex, table, pv = doc["experiment"], doc["table"], verdict_of(doc)
    lines = [
        f"{h} {ex['name']}",
        "",
        ex.get("description", "").strip(),
        "",
        f"{doc['n_runs']} runs of {ex['duration_s']:g} s on task '{ex['task']}' "
        f"({ex['repetitions']} per condition: seeds {ex['seeds']}"
        + (f", {ex['phases']} phases of {ex['phase_leg']}'s cycle" if ex.get("phases") else "")
        + ")"
        + _support_text(ex)
        + ".",
    ]
    if pv:
        verdict = "**reproduced**" if pv["reproduced"] else "**not reproduced**"
        extra = ""
        if pv["measure"] == "largest":
            rate = Fraction((ex.get("paper") or {}).get("rate", 0.875)).limit_denominator(100)
            extra = (
                f" (the largest {ex.get('paper_condition') or 'condition'} up to which every condition "
                f"succeeds in at least {rate} of its runs)"
            )
            if pv.get("at_paper_value"):
                extra += f"; at the paper's {_fmt(pv['paper'])} {pv['unit']}: {pv['at_paper_value']}"
        if pv["measure"] == "speed_range":
            extra = f"; speed {'rises' if pv['rising'] else 'does not rise'} with {ex['paper_condition']}"
        lines += [
            "",
            f"Paper: {pv['claim']} ({_fmt(pv['paper'])} {pv['unit']}).  "
            f"Here ({pv['variant'] or 'the spec'}): "
            f"{_fmt(pv['ours'])} {pv['unit'] if pv['measure'] != 'all' else 'runs succeed'}"
            f"{extra} — {verdict}.",
        ]
    lines += [
        "",
        "| variant | condition | success | speed (m/s) | cycle (s) | gait | commonest failure |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in table:
        lines.append(
            f"| {t['variant'] or '—'} | {_fmt(t['condition'])} | {t['successes']}/{t['runs']} | "
            f"{_fmt(t['speed_mps'])} | {_fmt(t['period_s'])} | {t['gait'] or '—'} | {t['failure'] or '—'} |"
        )
    for f in doc.get("figures", []):
        lines += ["", f"![{Path(f).stem}]({(figure_dir + '/' if figure_dir else '') + Path(f).name})"]
    return "\n".join(lines).replace("\n\n\n", "\n\n") + "\n"


def _doc(res) -> dict:
    ex, sp = res.experiment, res.experiment.spec
    runs = _rows(res)
    table = summary_table(runs)
    paper = sp.paper.model_dump() if sp.paper else None
    return {
        "experiment": {
            "name": ex.name,
            "description": sp.description,
            "file": record_path(ex.file, res.out_dir),
            "network": record_path(ex.network_path, res.out_dir),
            "task": sp.task.name,
            "options": sp.task.options,
            "duration_s": sp.duration,
            "seeds": list(sp.repeat.seeds),
            "phases": sp.repeat.phases,
            "phase_leg": sp.repeat.phase_leg,
            "repetitions": ex.repetitions,
            "variants": list(ex.variants),
            "conditions": sp.conditions,
            "success": sp.success.model_dump(),
            "paper": paper,
            "paper_condition": paper.get("condition") if paper else None,
        },
        "n_runs": len(runs),
        "wall_s": res.wall_s,
        "table": table,
        "paper_verdict": paper_verdict(paper, table),
        "runs": runs,
        "spec_text": ex.text,
        "versions": _versions(),
    }


def _versions() -> dict:
    return package_versions()


def write_results(res, figures: bool = True) -> list[Path]:
    """results.json, results.csv, report.md (and the figures) of a finished experiment."""
    out = res.out_dir
    doc = _doc(res)
    files = []
    if figures:
        doc["figures"] = [str(p.relative_to(out)) for p in experiment_figures(res, doc)]
        files += [out / f for f in doc["figures"]]
    write_atomic(out / "results.json", record_json(doc))
    write_atomic(out / "results.csv", _csv(doc["runs"]))
    write_atomic(out / "report.md", report_markdown(doc))
    return [out / "results.json", out / "results.csv", out / "report.md"] + files


def _csv(runs: list[dict]) -> str:
    keys = sorted({k for r in runs for k in (r.get("metrics") or {})})
    conds = sorted({k for r in runs for k in r["condition"]})
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(
        ["id", "variant", *conds, "seed", "phase", "success", "why", "fall_time_s", "speed_mps", *keys]
    )
    for r in runs:
        m = r.get("metrics") or {}
        w.writerow(
            [
                r["id"],
                r["variant"],
                *[r["condition"].get(k, "") for k in conds],
                r["seed"],
                "" if r["phase"] is None else r["phase"],
                r.get("success"),
                r.get("why"),
                r.get("fall_time_s"),
                r.get("speed_mps"),
                *[json.dumps(m.get(k)) if isinstance(m.get(k), (dict, list)) else m.get(k) for k in keys],
            ]
        )
    return buf.getvalue()


def load_results(path: str | Path) -> dict:
    """An experiment's ``results.json`` (a folder or the file), with a warning when it was made
    with other physics than the installed (the docs made from it would not be reproduced)."""
    p = Path(path)
    p = p / "results.json" if p.is_dir() else p
    doc = json.loads(p.read_text(encoding="utf-8"))
    warn_other_physics(doc.get("versions"), p)
    return doc


def summary_rows(docs: list[tuple[Path, dict]], link: str = "#") -> list[str]:
    """The experiments' verdicts as a Markdown table (a row per experiment, linked to its section)."""
    rows = ["| experiment | the paper | paper | here | reproduced |", "|---|---|---|---|---|"]
    for _, doc in docs:
        pv = verdict_of(doc) or {}
        name = doc["experiment"]["name"]
        rows.append(
            f"| [{name}]({link}{name}) | {pv.get('claim', '—')} | {_fmt(pv.get('paper'))} "
            f"{pv.get('unit', '')} | {_fmt(pv.get('ours'))} | "
            f"{'yes' if pv.get('reproduced') else 'no' if pv else '—'} |"
        )
    return rows


def docs_page(result_dirs: list[Path], title: str, intro: str, figure_root: Path | None = None) -> str:
    """``docs/results/experiments.md`` from committed experiment results: every number comes from them."""
    parts = [f"# {title}", "", intro.strip(), ""]
    docs = [(d, load_results(d)) for d in result_dirs]
    parts += summary_rows(docs) + [""]
    for d, doc in docs:
        rel = None
        if figure_root is not None:
            rel = os.path.relpath(d, figure_root)
        parts.append(report_markdown(doc, level=2, figure_dir=rel))
    return "\n".join(parts)
