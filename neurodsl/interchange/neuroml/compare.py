"""The second-simulator check: a network exported, run in pyLEMS, compared with neurodsl's traces.

:func:`compare_with_pylems` exports a network, runs the export in pyLEMS (:mod:`.pylems`) and
neurodsl's fixed-step ``euler`` at the same step (pyLEMS integrates with forward Euler), and
measures the RMS difference of every membrane potential over the run.  For scale it also gives
the RMS difference between neurodsl's ``euler`` and its ``rk4`` at the same step (the error of
the method itself).  :func:`table` is the Markdown table ``docs/reference/neuroml.md`` shows, made from the
committed record (``records/neuroml/pylems.json``) and checked against the page by a test.
"""

from __future__ import annotations

import dataclasses
import json
import tempfile
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np

from ...integrate.simulate import simulate
from ...lang.network import Monitor, ResolvedNetwork, Where
from ...lang.resolve import load_network
from .export import export_network

__all__ = ["compare_with_pylems", "table", "membrane_traces"]


def membrane_traces(net: ResolvedNetwork, duration_ms: float, dt_ms: float, method: str) -> np.ndarray:
    """neurodsl's V of every population (mV, rows: time 0, dt, …), one step per ``dt_ms``."""
    every = Monitor("all", ["V"], dt_ms, Where(net.file, ("monitors",)))
    run = dataclasses.replace(net, monitors=[every], noise={})
    res = simulate(run, duration=duration_ms, dt=dt_ms, method=method, substeps=1)
    return np.stack([res.trace(p, "V") for p in net.populations], axis=1)


def compare_with_pylems(
    spec: str | Path, duration_ms: float = 10_000.0, dt_ms: float = 0.1, schedule: str = "pylems"
) -> dict:
    """The record of one network: RMS of every membrane potential, pyLEMS vs neurodsl (``euler``);
    ``schedule``: how pyLEMS's components are stepped (:data:`~.pylems.SCHEDULES`)."""

    from .pylems import run_pylems

    net = load_network(spec)
    exp = export_network(net, duration_ms=duration_ms, dt_ms=dt_ms)
    t0 = time.perf_counter()
    nd = membrane_traces(net, duration_ms, dt_ms, "euler")
    wall_nd = time.perf_counter() - t0
    rk4 = membrane_traces(net, duration_ms, dt_ms, "rk4")
    with tempfile.TemporaryDirectory() as d:
        exp.write(d)
        t0 = time.perf_counter()
        _, rec = run_pylems(Path(d) / exp.simulation, schedule=schedule)
        wall_pl = time.perf_counter() - t0
    n = nd.shape[0] - 1
    # pyLEMS records a step's result at the time the step began: its row k is the state at (k+1) dt
    pl = np.stack(
        [rec[f"{exp.population_ids[p]}/0/{exp.cell_ids[p]}/V"][:n] * 1e3 for p in net.populations], axis=1
    )
    rms = np.sqrt(np.mean((pl - nd[1:]) ** 2, axis=0))
    rms_method = np.sqrt(np.mean((rk4 - nd) ** 2, axis=0))
    worst = int(np.argmax(rms))
    return {
        "network": net.name,
        "spec": str(spec),
        "populations": len(net.populations),
        "duration_ms": duration_ms,
        "dt_ms": dt_ms,
        "method": "euler",
        "schedule": schedule,
        "steps": n,
        "rms_max_mV": float(rms.max()),
        "rms_median_mV": float(np.median(rms)),
        "worst_population": list(net.populations)[worst],
        "rms_euler_vs_rk4_max_mV": float(rms_method.max()),
        "omitted": [f"{o.part}: {o.name}" for o in exp.omitted if o.part in ("feedback", "noise")],
        "wall_pylems_s": round(wall_pl, 1),
        "wall_neurodsl_s": round(wall_nd, 2),
        "versions": {"pylems": version("PyLEMS"), "neurodsl": version("neurodsl")},
    }


def table(records: list[dict]) -> str:
    """The Markdown table of the comparison records (what ``docs/reference/neuroml.md`` shows)."""
    rows = [
        "| network | populations | run | step, method | pyLEMS order | RMS V, max (mV) | "
        "RMS V, median (mV) | worst | neurodsl euler vs rk4, max (mV) | pyLEMS wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in records:
        rows.append(
            f"| `{r['network']}` | {r['populations']} | {r['duration_ms'] / 1000:g} s | {r['dt_ms']:g} ms, "
            f"{r['method']} | {r.get('schedule', 'pylems')} | {r['rms_max_mV']:.3g} | "
            f"{r['rms_median_mV']:.3g} | `{r['worst_population']}` | {r['rms_euler_vs_rk4_max_mV']:.3g} | "
            f"{r['wall_pylems_s']:g} |"
        )
    return "\n".join(rows)


RECORDS = (
    "records/neuroml/pylems_synchronous.json",
    "records/neuroml/pylems.json",
    "records/neuroml/pylems_fine.json",
)
PAGE_MARKS = ("<!-- neuroml-table -->", "<!-- /neuroml-table -->")


def page_table(root: str | Path) -> str:
    """The table of every committed record (the coarse step first, then the finer one)."""

    records = []
    for rel in RECORDS:
        p = Path(root) / rel
        if p.exists():
            records += json.loads(p.read_text())["records"]
    return table(records)


def write_page(root: str | Path, page: str = "docs/reference/neuroml.md") -> None:
    """Put :func:`page_table` between the page's markers."""
    p = Path(root) / page
    text = p.read_text()
    a, b = text.index(PAGE_MARKS[0]) + len(PAGE_MARKS[0]), text.index(PAGE_MARKS[1])
    p.write_text(text[:a] + "\n" + page_table(root) + "\n" + text[b:])
