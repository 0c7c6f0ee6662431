"""Motor-pattern stage vs closed-loop evaluation (on demand:
``pytest -m benchmark tests/benchmarks/bench_motor.py -s``).

In one process and one core, with the paper's CPG (networks/habu2019_cat.yaml) and the stage specs
of the topology study (tunes/study/habu2019.motor.yaml, .free.yaml): candidates per second of the
motor-pattern task (a batch of 25 candidates, 5 s each on the replayed walk, one seed: a worker's
share of a generation of 50) and of the closed-loop ground task (10 s on flat ground from 2 seeds,
the gated walk's fitness, stopped at a fall — timed on the shipped values, which do not fall, so the
closed-loop figure is its slowest case).  Writes bench_motor.json; docs/design/performance.md reports the
ratio.  Other processes on the 2 cores slow both sides alike; the ratio is the figure to read.
"""

import json
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.benchmark


def _best_of(f, n=3) -> float:
    best = float("inf")
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def test_motor_pattern_stage_speed():
    from neurodsl.tune.evaluate import evaluate_chunk, job_from_problem
    from neurodsl.tune.problem import load_tune_spec

    rows = {}
    motor = load_tune_spec(ROOT / "tunes" / "study" / "habu2019.motor.yaml")
    job = job_from_problem(motor)
    X = [motor.x0] * 25
    evaluate_chunk(job, X[:1])  # build the stage (record the replay, compile) once
    wall = _best_of(lambda: evaluate_chunk(job, X))
    rows["motor_batch"] = 25
    rows["motor_duration_s"] = float(motor.spec.task.duration)
    rows["motor_candidates_per_s"] = 25 / wall
    free = load_tune_spec(ROOT / "tunes" / "study" / "habu2019.free.yaml")
    gjob = job_from_problem(free)
    from neurodsl.couple.cache import WORKER_MODELS

    WORKER_MODELS.clear()
    gjob.fixed = {}  # the shipped values: a walk that lasts the whole 10 s (the slowest candidate)
    gjob.names = []
    evaluate_chunk(gjob, [[]])
    wall_g = _best_of(lambda: evaluate_chunk(gjob, [[]]), n=2)
    rows["closed_loop_seeds"] = len(free.spec.evaluation.seeds)
    rows["closed_loop_duration_s"] = float(free.spec.task.duration)
    rows["closed_loop_candidates_per_s"] = 1.0 / wall_g
    rows["ratio_motor_vs_closed_loop"] = rows["motor_candidates_per_s"] / rows["closed_loop_candidates_per_s"]
    for k, v in rows.items():
        print(f"{k:34s} {v:.4g}")
    (Path(__file__).with_name("bench_motor.json")).write_text(json.dumps(rows, indent=1) + "\n")
    assert rows["motor_candidates_per_s"] > rows["closed_loop_candidates_per_s"]
