"""Closed-loop benchmark (run on demand: ``pytest -m benchmark tests/benchmarks/bench_loop.py -s``).

In one process, per 1 ms physics step of the cat (bodies/cat.yaml) with the paper's CPG
(networks/habu2019_cat.yaml, 76 populations): bare ``mujoco.mj_step`` (the baseline); the body's
fast loop (physics + 24 muscles + sensor read-out); and the full closed loop (sensors -> network ->
muscles -> physics) with the spec's integrator (exponential midpoint, 2 substeps), RK4 (2
substeps) and exponential Euler (2 substeps), each compiled (neurodsl.couple.lockstep, the default) and
step by step from Python.  Prints the ratios and writes bench_loop.json.  Run it on a quiet
machine: other processes on the 2 cores distort the numbers 2-3x.
"""

import json
import time
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.benchmark


def _per_step(f, n):
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        f(n)
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def test_closed_loop_speed():
    import mujoco

    from neurodsl.couple.loop import ClosedLoop

    warnings.filterwarnings("ignore")
    rows = {}
    for task in ("suspended", "flat"):
        for method in ("exp_midpoint", "rk4", "exp_euler"):
            for compiled in (True, False):
                loop = ClosedLoop(
                    ROOT / "networks" / "habu2019_cat.yaml",
                    task=task,
                    method=method,
                    substeps=2,
                    compiled=compiled,
                )
                loop.reset()
                loop.step(200)
                tag = "compiled" if compiled else "python"
                rows[f"{task}_closed_loop_{method}_{tag}_us"] = _per_step(lambda n: loop.step(n), 2000)
        cat = loop.plant
        m, d = cat.model, cat.data

        def bare(n):
            for _ in range(n):
                mujoco.mj_step(m, d)

        rows[f"{task}_mj_step_us"] = _per_step(bare, 2000)
        rows[f"{task}_body_fastloop_us"] = _per_step(cat.step, 2000)
        for method in ("exp_midpoint", "rk4", "exp_euler"):
            for tag in ("compiled", "python"):
                cl = rows[f"{task}_closed_loop_{method}_{tag}_us"]
                rows[f"{task}_{method}_{tag}_speed_vs_bare"] = rows[f"{task}_mj_step_us"] / cl
                rows[f"{task}_{method}_{tag}_real_time_factor"] = 1000.0 / cl
    for k, v in rows.items():
        print(f"{k:>40}: {v:.3g}")
    (Path(__file__).parent / "bench_loop.json").write_text(json.dumps(rows, indent=2))
    assert all(v > 0 for v in rows.values())
