"""The comparison's tables: the columns and their meaning, ``compare.md``, ``.csv`` and ``.json``."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from ..core.outputs import write_atomic

__all__ = ["COLUMNS", "DESCRIPTIONS", "write_tables", "order_text", "fmt"]

COLUMNS = [
    "spec",
    "body",
    "task",
    "tuned",
    "neurons_per_leg",
    "interneurons_per_leg",
    "synapses_per_leg",
    "synapses_total",
    "free_parameters",
    "pf_parameters_per_leg",
    "pf_variables",
    "period_s",
    "period_cv",
    "stance_s",
    "swing_s",
    "duty_factor",
    "phase_order",
    "phase_order_fraction",
    "gait",
    "speed_mps",
    "time_to_fall_s",
    "joint_range_deg",
    "real_time_factor",
]

DESCRIPTIONS = {
    "spec": "network spec",
    "body": "body it runs on",
    "task": "task",
    "tuned": "GA budget used (evaluations) or why not",
    "neurons_per_leg": "neurons (NaP/K cells: RG, PF, Mn) per leg",
    "interneurons_per_leg": "leak-only interneurons per leg",
    "synapses_per_leg": "synapses within a leg",
    "synapses_total": "all synapses",
    "free_parameters": "named variables of the spec",
    "pf_parameters_per_leg": "PF-part parameters per leg (graph.counts)",
    "pf_variables": "distinct named variables in the PF part",
    "period_s": "rhythm period (s)",
    "period_cv": "period coefficient of variation",
    "stance_s": "stance duration (s)",
    "swing_s": "swing duration (s)",
    "duty_factor": "stance / period",
    "phase_order": "PF bursts in the RG-F cycle (mean onset phase)",
    "phase_order_fraction": "cycles in that order",
    "gait": "gait",
    "speed_mps": "forward speed (m/s)",
    "time_to_fall_s": "time to fall (s; none = did not fall)",
    "joint_range_deg": "joint-angle ranges (deg)",
    "real_time_factor": "simulated / wall time",
}


def order_text(seq: dict | None) -> str:
    if not seq:
        return "—"
    return " → ".join(f"{p} ({seq['mean_phase'][p]:.2f})" for p in seq["order"])


def fmt(v, col: str = "") -> str:
    if v is None:
        return "—"
    if isinstance(v, dict):
        return ", ".join(f"{k} {x:.0f}" for k, x in v.items())
    if isinstance(v, float):
        if col in ("period_cv",):
            return f"{v:.4f}"
        if col in ("real_time_factor",):
            return f"{v:.1f}"
        return f"{v:.3f}"
    return str(v)


def write_tables(rows: list[dict], details: list[dict], out: Path, **meta) -> list[Path]:
    md = out / "compare.md"
    lines = [
        f"# Topology comparison ({meta.get('task')}, {meta.get('duration')} s"
        + (f", GA budget {meta['tune_budget']}" if meta.get("tune_budget") else "")
        + (
            ", " + ", ".join(f"{k} = {v:g}" for k, v in meta["variables"].items())
            if meta.get("variables")
            else ""
        )
        + "".join(f"; {k}: {n} values of its own" for k, n in (meta.get("variables_for") or {}).items())
        + ")",
        "",
        "| metric | " + " | ".join(r["spec"] for r in rows) + " |",
        "|---|" + "---|" * len(rows),
    ]
    for c in COLUMNS[1:]:
        lines.append(
            f"| {DESCRIPTIONS[c]} | " + " | ".join(fmt(r[c], c).replace("|", "/") for r in rows) + " |"
        )
    write_atomic(md, "\n".join(lines) + "\n")
    cs = out / "compare.csv"
    f = io.StringIO(newline="")
    w = csv.writer(f)
    w.writerow(COLUMNS)
    for r in rows:
        w.writerow(
            [
                (
                    ";".join(f"{k}={x:.1f}" for k, x in r[c].items())
                    if isinstance(r[c], dict)
                    else ("" if r[c] is None else r[c])
                )
                for c in COLUMNS
            ]
        )
    write_atomic(cs, f.getvalue())
    js = out / "compare.json"

    def clean(o):
        if isinstance(o, dict):
            return {str(k): clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, (np.floating, np.integer)):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, float) and not math.isfinite(o):
            return None
        return o

    write_atomic(
        js,
        json.dumps(
            clean(
                {
                    "meta": meta,
                    "columns": COLUMNS,
                    "descriptions": DESCRIPTIONS,
                    "rows": rows,
                    "details": details,
                }
            ),
            indent=1,
            default=str,
        ),
    )
    return [md, cs, js]
