"""The paper's experiments as data: protocols in YAML (``protocols/*.yaml``), run as rates over
gait phases and seeds, reported beside the paper's numbers (``neurodsl experiment``,
``docs/results/experiments.md``)."""

from .job import RunJob, RunResult
from .protocols import PROTOCOLS, Protocol
from .runner import ExperimentResult, run_experiment
from .spec import Experiment, ExperimentSpec, load_experiment, shipped_experiments

__all__ = [
    "ExperimentSpec",
    "Experiment",
    "load_experiment",
    "run_experiment",
    "ExperimentResult",
    "shipped_experiments",
    "RunJob",
    "RunResult",
    "Protocol",
    "PROTOCOLS",
]
