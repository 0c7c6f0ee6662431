"""A tuning run: generations of ask → evaluate (through an executor) → tell, checkpointed.

Output directory::

    tune.yaml           the tuning spec as given (text)
    checkpoint.npz      after every generation, written atomically (temp file + os.replace), plain
                        data only (:mod:`neurodsl.tune.checkpoint`): population and fitness of
                        the last finished generation, best so far, optimiser state, RNG state,
                        generation number, spec text, names and bounds, package versions
    history.json/.csv   best / mean / best-so-far / failures / wall time per generation
    best.yaml           the best variable values (``variables:`` mapping; fixed overrides included)
    best_terms.json     the best candidate's raw fitness terms per seed (gates included)
    failures.jsonl      one line per failed evaluation (generation, index, parameters, error)
    fitness.png         fitness per generation (:func:`neurodsl.plots.tuning.plot_tuning`)

:func:`resume_tuning` continues from ``checkpoint.npz``: the generation that was running when the
process died is evaluated again from the same population, so a resumed run gives the same result as
an uninterrupted one with the same seed.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np

from ..core.errors import SpecError
from ..core.outputs import claim, ensure_dir, write_atomic
from ..core.progress import Progress
from ..integrate.results import warn_other_physics
from ..plots.tuning import plot_tuning
from .apply import apply_to_spec, best_network
from .checkpoint import CHECKPOINT, load_checkpoint
from .evaluate import EvalJob, Outcome, evaluate_chunk, job_from_problem
from .executors import Executor, make_executor
from .generation import supported_job, walking
from .optim import Optimizer, make_optimizer, optimizer_class
from .problem import TuneProblem, load_tune_spec, load_tune_text
from .writers import _checkpoint, _log_failures, _trim_failures, _write_best_terms, _write_history, write_best

__all__ = [
    "TuneResult",
    "run_tuning",
    "resume_tuning",
    "load_checkpoint",
    "write_best",
    "apply_to_spec",
    "best_network",
    "evaluate_population",
    "CHECKPOINT",
    "RUN_FILES",
]

#: the files a tuning run writes into its folder (a fresh run there removes them first)
RUN_FILES = (
    "tune.yaml",
    CHECKPOINT,
    "history.json",
    "history.csv",
    "best.yaml",
    "best_terms.json",
    "failures.jsonl",
    "fitness.png",
)


@dataclass
class TuneResult:
    out_dir: Path
    names: list[str]
    best_x: np.ndarray
    best_fitness: float
    best_variables: dict[str, float]
    history: list[dict]
    generations: int
    files: list[Path] = field(default_factory=list)


def _chunks(idx: np.ndarray, workers: int, batched: bool) -> list[np.ndarray]:
    if len(idx) == 0:
        return []
    if batched:  # the network task: one batch per worker
        k = workers
    else:  # closed loop: small chunks for load balance, a few per worker
        k = min(len(idx), workers * 8)
    return [c for c in np.array_split(idx, k) if len(c)]


def evaluate_population(
    executor: Executor,
    job: EvalJob,
    X: np.ndarray,
    known: np.ndarray | None = None,
    on_progress: Callable[[int, int], None] | None = None,
) -> tuple[np.ndarray, list]:
    """Fitness of every row of ``X`` (rows with a known fitness are not evaluated again);
    ``on_progress(done, total)`` after each finished chunk."""
    known = np.full(len(X), np.nan) if known is None else np.asarray(known, float)
    need = np.nonzero(np.isnan(known))[0]
    batched = job.task.get("name") == "network"
    parts = _chunks(need, executor.workers, batched)
    done = [0]

    def tick(i):
        done[0] += len(parts[i])
        on_progress(done[0], len(need))

    def lost(a, exc):  # the worker running this chunk died: its candidates fail, the run goes on

        return [Outcome(math.nan, [], f"worker lost: {type(exc).__name__}: {exc}") for _ in range(len(a[1]))]

    results = executor.map(
        evaluate_chunk, [(job, X[p]) for p in parts], on_done=tick if on_progress else None, on_error=lost
    )
    f = known.copy()
    outcomes: list = [None] * len(X)
    for p, res in zip(parts, results):
        for i, o in zip(p, res):
            f[i] = o.fitness
            outcomes[i] = o
    return f, outcomes


def run_tuning(
    spec: str | Path | TuneProblem,
    out_dir: str | Path,
    *,
    workers: int | None = None,
    scheduler: Any = None,
    executor: Executor | None = None,
    generations: int | None = None,
    progress: bool = True,
    plot: bool = True,
    on_generation: Optional[Callable[[int, dict], None]] = None,
    seed: int | None = None,
    start: str | Path | None = None,
    fresh: bool = False,
) -> TuneResult:
    """Run a tuning spec from scratch into ``out_dir`` (which must not hold a run already, unless
    ``fresh``: then the files of the run there are removed first);
    ``seed``, ``start``: in place of the spec's optimiser seed and start values
    (:func:`~neurodsl.tune.problem.load_tune_spec`)."""
    problem = spec if isinstance(spec, TuneProblem) else load_tune_spec(spec, seed=seed, start=start)
    out = Path(out_dir)
    if fresh:  # start over: the files of an earlier run here go
        for name in RUN_FILES:
            (out / name).unlink(missing_ok=True)
    if (out / CHECKPOINT).exists():
        raise SpecError(
            f"{out}: already holds a tuning run; continue it with 'neurodsl tune --resume {out}' "
            "or choose another --out"
        )
    ensure_dir(out)
    write_atomic(out / "tune.yaml", problem.text.encode())
    opt = make_optimizer(problem)
    G = int(generations or problem.spec.optimizer.generations)
    return _loop(problem, opt, out, G, [], workers, scheduler, executor, progress, plot, on_generation)


def resume_tuning(
    out_dir: str | Path,
    *,
    generations: int | None = None,
    workers: int | None = None,
    scheduler: Any = None,
    executor: Executor | None = None,
    progress: bool = True,
    plot: bool = True,
    on_generation: Optional[Callable[[int, dict], None]] = None,
) -> TuneResult:
    """Continue the run in ``out_dir`` from its last finished generation (to ``generations`` in all)."""
    out = Path(out_dir)
    ck = load_checkpoint(out)
    warn_other_physics(ck.get("versions"), out / CHECKPOINT)  # the generations so far: other physics
    base = Path(ck["spec_base"])
    if not base.is_dir() and isinstance(ck.get("spec_base_rel"), str):  # written in another checkout
        base = (out / ck["spec_base_rel"]).resolve()
    problem = load_tune_text(ck["spec_text"], ck["spec_file"], base=base)
    if problem.names != ck["names"] or not (
        np.allclose(problem.lo, ck["lo"]) and np.allclose(problem.hi, ck["hi"])
    ):
        raise SpecError(
            f"{out}: the tuning parameters resolve differently now (was the network spec "
            f"{problem.network_path} changed?); cannot resume"
        )
    try:
        opt = optimizer_class(ck["optimizer"]).from_state(ck["optimizer_state"], ck["opt_arrays"])
    except (KeyError, ValueError, TypeError) as e:
        raise SpecError(
            f"{out / CHECKPOINT}: the optimiser state cannot be restored ({type(e).__name__}: {e})"
        ) from None
    G = int(generations or ck["target_generations"])
    return _loop(
        problem, opt, out, G, list(ck["history"]), workers, scheduler, executor, progress, plot, on_generation
    )


def _loop(
    problem: TuneProblem,
    opt: Optimizer,
    out: Path,
    G: int,
    history: list,
    workers,
    scheduler,
    executor,
    progress: bool,
    plot: bool,
    on_generation,
) -> TuneResult:
    with claim(out, "neurodsl tune"):  # one tuning process per directory
        _trim_failures(
            out / "failures.jsonl", opt.generation
        )  # a resumed run evaluates the cut generation again
        return _generations(
            problem, opt, out, G, history, workers, scheduler, executor, progress, plot, on_generation
        )


def _generations(
    problem: TuneProblem,
    opt: Optimizer,
    out: Path,
    G: int,
    history: list,
    workers,
    scheduler,
    executor,
    progress: bool,
    plot: bool,
    on_generation,
) -> TuneResult:
    job = job_from_problem(problem)
    own = executor is None
    ex = make_executor(workers, scheduler) if own else executor
    bar = Progress(("description", "count", "bar", "info", "elapsed"), enabled=progress)
    try:
        bar.init()
        bar.task("generations", G, completed=opt.generation, info=f"best {_fmt(opt.best_f)}")
        bar.task("evaluations", 1, completed=0, info=ex.description)
        while opt.generation < G:
            g = opt.generation
            w0 = time.perf_counter()
            job, support = supported_job(problem, job, opt, g)
            X = opt.ask()
            known = opt.known()
            bar.reset("evaluations", total=int(np.isnan(known).sum()))
            prog = (lambda k, n: bar.step("evaluations", k)) if progress else None
            f, outcomes = evaluate_population(ex, job, X, known, on_progress=prog)
            wall = time.perf_counter() - w0
            failed = _log_failures(out, problem, g, X, outcomes)
            opt.tell(X, f)
            ok = np.isfinite(f)
            row = {
                "generation": g,
                "best": float(np.max(f[ok])) if ok.any() else None,
                "mean": float(np.mean(f[ok])) if ok.any() else None,
                "best_so_far": opt.best_f if math.isfinite(opt.best_f) else None,
                "evaluated": int(np.isnan(known).sum()),
                "failed": len(failed),
                "wall_s": wall,
                **({} if support is None else {"support": support}),
                **walking(problem, outcomes),
            }
            history.append(row)
            _checkpoint(out, problem, opt, X, f, history, G)
            _write_history(out, history)
            if opt.best_x is not None:
                write_best(out, problem, opt.best_x, opt.best_f, g)
                _write_best_terms(out, outcomes, f, opt.best_f, g)
            bar.step(
                "generations",
                opt.generation,
                info=f"best {_fmt(row['best_so_far'])}  mean {_fmt(row['mean'])}  failed {len(failed)}",
            )
            if on_generation is not None:
                on_generation(g, row)
    finally:
        bar.close()
        if own:
            ex.close()
    return _result(out, problem, opt, history, plot)


def _result(out: Path, problem: TuneProblem, opt: Optimizer, history: list, plot: bool) -> TuneResult:
    """The finished run: its best values, its history and the files it wrote (the figure last)."""
    files = [out / CHECKPOINT, out / "history.json", out / "history.csv"]
    if (out / "best.yaml").exists():
        files.append(out / "best.yaml")
    if (out / "best_terms.json").exists():
        files.append(out / "best_terms.json")
    if plot:
        try:
            files += plot_tuning(out)
        except Exception:  # a figure must never cost the result
            pass
    best = opt.best_x if opt.best_x is not None else problem.x0
    return TuneResult(
        out,
        list(problem.names),
        np.array(best),
        float(opt.best_f),
        problem.as_variables(best),
        history,
        opt.generation,
        files,
    )


def _fmt(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.4g}"
