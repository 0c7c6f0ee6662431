"""Where a running study stands, without running anything.

    neurodsl compare --study studies/topologies.yaml --out records/studies/topologies --status

The study's tuning takes days on a small machine (every topology's stages, each with every
optimiser seed).  :func:`study_status` reads what is in ``OUT/tunes/`` — finished stages, the live
one's records, stages not started — and writes ``status.json`` (the study record's tuning part:
per topology and stage, per seed the generations done of those planned, the candidates, the best
fitness so far and its curve; the motor-pattern fits and the muscles a topology cannot produce;
the candidates at which it first walked unsupported), ``status.md`` (the same tables as the
study's, with a column saying how far each stage got) and the Fig. 9-like motor-pattern figures.
It never writes the study's own ``study.json``: that waits for the experiments.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..core.outputs import ensure_dir, write_atomic
from .motor_figures import motor_figures
from .study import study_doc, study_markdown
from .study_spec import Study, load_study

__all__ = ["study_status", "status_markdown", "STATUS_FILE", "progress_text", "update_status_block"]

STATUS_FILE = "status.json"


def study_status(study: Study | str | Path, out: str | Path, figures: bool = True) -> dict:
    """The study's tuning so far from ``out`` (see the module doc); writes its status files there."""
    st = study if isinstance(study, Study) else load_study(study)
    out = ensure_dir(Path(out))
    doc = study_doc(st, {t.name: {} for t in st.topologies}, 0.0, out)
    doc["status"] = True
    if figures:
        doc["figures"] = [p.name for p in motor_figures(st, out)]
    write_atomic(out / STATUS_FILE, json.dumps(doc, separators=(",", ":"), default=float) + "\n")
    write_atomic(out / "status.md", status_markdown(doc))
    return doc


def _stages(rec: dict) -> list[dict]:
    tu = rec["tuning"]
    return list(tu.get("stages", [])) + list(tu.get("side_stages", [])) if tu.get("seeds") else []


def progress_text(stage: dict) -> str:
    """``3/3 seeds done`` or ``1/3 seeds done; seed 2: 40/84 generations; seed 3: not started``."""
    per = stage["per_seed"]
    parts = [f"{stage.get('finished_seeds', 0)}/{len(per)} seeds done"]
    for p in per:
        g, n = p["generations"], p.get("planned_generations", p["generations"])
        if g < n:
            parts.append(f"seed {p['seed']}: " + (f"{g}/{n} generations" if g else "not started"))
    return "; ".join(parts)


def status_markdown(doc: dict, level: int = 2) -> str:
    """The study's tuning tables so far, and a table of how far each stage got."""
    lines = [
        f"{'#' * level} Study '{doc['study']}': the tuning so far (no experiments yet)",
        "",
        "| topology | stage | progress |",
        "|---|---|---|",
    ]
    for t in doc["topologies"]:
        for stage in _stages(t):
            lines.append(f"| {t['label']} | {stage['name']} | {progress_text(stage)} |")
    body = study_markdown(doc, level=level + 1)
    return "\n".join(lines) + "\n\n" + body


BEGIN, END = "<!-- study-status: begin (neurodsl compare --study-page) -->", "<!-- study-status: end -->"


def update_status_block(text: str, doc: dict) -> str:
    """``text`` with its status block replaced by the status record's (the page must have the markers)."""
    a, b = text.find(BEGIN), text.find(END)
    if a < 0 or b < a:
        raise ValueError(f"the page has no study status block (a line '{BEGIN}' ... '{END}')")
    return text[:a] + f"{BEGIN}\n{status_markdown(doc, level=3)}{END}" + text[b + len(END) :]
