"""Parameter tuning: the paper's real-coded GA with BLX-α and CMA-ES over named variables of a
network spec, evaluated in the closed loop (or standalone), locally or on a Dask cluster,
checkpointed every generation as plain data.

    from neurodsl.tune import load_tune_spec, run_tuning, resume_tuning
    res = run_tuning("tunes/habu_flat.yaml", "runs/tune1", workers=2)
    res = resume_tuning("runs/tune1", generations=40)

CLI: ``neurodsl tune TUNESPEC --out DIR [--workers N] [--scheduler ADDRESS] [--generations N]`` and
``neurodsl tune --resume DIR``.  See ``docs/guide/tuning.md``.  The optimisers' operators (BLX-α, the
roulette wheel) live in :mod:`neurodsl.tune.optim`.
"""

from ..plots.tuning import plot_tuning
from .checkpoint import load_checkpoint
from .evaluate import EvalJob, Outcome, evaluate_chunk, job_from_problem
from .executors import DaskExecutor, Executor, ProcessExecutor, SerialExecutor, make_executor
from .optim import CMAES, GA, Optimizer, make_optimizer
from .problem import TuneProblem, load_tune_data, load_tune_spec, load_tune_text
from .run import TuneResult, apply_to_spec, resume_tuning, run_tuning
from .spec import TuneSpec

__all__ = [
    "TuneSpec",
    "TuneProblem",
    "load_tune_spec",
    "load_tune_text",
    "load_tune_data",
    "run_tuning",
    "resume_tuning",
    "TuneResult",
    "load_checkpoint",
    "apply_to_spec",
    "plot_tuning",
    "Optimizer",
    "GA",
    "CMAES",
    "make_optimizer",
    "Executor",
    "SerialExecutor",
    "ProcessExecutor",
    "DaskExecutor",
    "make_executor",
    "EvalJob",
    "Outcome",
    "evaluate_chunk",
    "job_from_problem",
]
