"""``neurodsl tune``: registered on the main app by ``register(app)``.

neurodsl tune tunes/habu_flat.yaml --out runs/tune1 [--workers 2] [--scheduler tcp://host:8786]
              [--generations 40]
neurodsl tune --resume runs/tune1 [--generations 60]      # continue after a kill
neurodsl tune --apply runs/tune1 --to networks/habu_tuned.yaml   # best values into a spec copy
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Optional

import typer

from ..core.paths import find_input
from ..tune.checkpoint import MAX_GENERATIONS
from .args import FORCE_HELP, count, fresh_output
from .args import seed as seed_arg
from .args import workers as workers_arg

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command("tune")
    def tune_cmd(
        tunespec: Optional[Path] = typer.Argument(None, help="tuning spec, e.g. tunes/habu_flat.yaml"),
        out: Optional[Path] = typer.Option(None, "--out", "-o", help="tuning directory to write"),
        resume: Optional[Path] = typer.Option(None, "--resume", help="continue the run in this directory"),
        workers: Optional[int] = typer.Option(
            None, "--workers", "-j", help="local worker processes (default: all cores)"
        ),
        scheduler: Optional[str] = typer.Option(
            None, "--scheduler", help="dask.distributed scheduler address"
        ),
        generations: Optional[int] = typer.Option(
            None, "--generations", "-g", help="generations in all (default: the spec's)"
        ),
        apply: Optional[Path] = typer.Option(
            None, "--apply", help="tuning directory whose best values to write ..."
        ),
        to: Optional[Path] = typer.Option(None, "--to", help="... into this copy of its network spec"),
        network: Optional[Path] = typer.Option(
            None, "--network", help="with --apply: the network spec (default: the one best.yaml names)"
        ),
        progress: bool = typer.Option(True, help="show a progress bar"),
        dry_run: bool = typer.Option(
            False, "--dry-run", help="check the spec and list the parameters; run nothing"
        ),
        seed: Optional[int] = typer.Option(None, "--seed", help="optimiser seed, in place of the spec's"),
        start: Optional[Path] = typer.Option(
            None,
            "--start",
            help="start values (a variable file or an earlier run's best.yaml), in place of the spec's",
        ),
        force: bool = typer.Option(False, "--force", help=FORCE_HELP + "; a run there starts over"),
    ) -> None:
        """Tune named variables of a network with the paper's GA (or CMA-ES); checkpointed, resumable."""
        from ..core.errors import SpecError
        from ..tune.run import resume_tuning, run_tuning

        if apply is not None:
            return _apply(apply, to, network, force)
        if dry_run:
            if tunespec is None:
                raise SpecError("--dry-run needs a tuning spec")
            _describe(tunespec)
            return
        show = progress and sys.stderr.isatty()
        generations = count(generations, "--generations", 1, MAX_GENERATIONS)
        workers, seed = workers_arg(workers), seed_arg(seed)
        if resume is not None:
            if tunespec is not None:
                raise SpecError("give either a tuning spec (with --out) or --resume DIR, not both")
            res = resume_tuning(
                resume, generations=generations, workers=workers, scheduler=scheduler, progress=show
            )
        else:
            if tunespec is None or out is None:
                raise SpecError("usage: neurodsl tune TUNESPEC --out DIR  (or: neurodsl tune --resume DIR)")
            fresh_output(out, force)
            res = run_tuning(
                find_input(tunespec, "tuning"),
                out,
                workers=workers,
                scheduler=scheduler,
                generations=generations,
                progress=show,
                seed=seed,
                start=None if start is None else find_input(start),
                fresh=force,
            )
        _report(res)


def _apply(apply: Path, to: Optional[Path], network: Optional[Path], force: bool) -> None:
    """``tune --apply DIR --to COPY``: a copy of the network spec with the run's best values."""
    from ..core.errors import SpecError
    from ..tune.run import apply_to_spec, best_network

    if to is None:
        raise SpecError("--apply needs --to FILE (the copy of the network spec to write)")
    fresh_output(to, force, "--to", folder=False)
    spec = find_input(network, "network") if network is not None else best_network(apply)
    p = apply_to_spec(spec, apply, to)
    typer.echo(f"wrote {p} with the best values of {apply} (network {spec})")


def _report(res) -> None:
    """The last line of a tuning run (exit 3 when no candidate was evaluated)."""
    h = res.history[-1] if res.history else {}
    if not math.isfinite(res.best_fitness):
        typer.echo(
            f"{res.generations} generations, and no candidate was evaluated successfully: no best.yaml "
            f"was written (the errors are in {res.out_dir}/failures.jsonl)",
            err=True,
        )
        raise typer.Exit(3)
    mean = "-" if h.get("mean") is None else f"{h['mean']:.4g}"
    typer.echo(
        f"{res.generations} generations; best fitness {res.best_fitness:.4g} "
        f"(last generation: mean {mean}, {h.get('failed', 0)} failed); wrote {res.out_dir}/best.yaml"
    )


def _describe(path: Path) -> None:
    from rich.console import Console
    from rich.table import Table

    from ..tune.problem import load_tune_spec

    p = load_tune_spec(find_input(path, "tuning"))
    o, t = p.spec.optimizer, p.spec.task
    con = Console(soft_wrap=True)
    con.print(
        f"{path}: {p.dim} parameters of {p.network_path}", soft_wrap=True
    )  # never wrapped: paths stay whole
    tab = Table()
    for col in ("parameter", "lo", "hi", "start"):
        tab.add_column(col, justify="left" if col == "parameter" else "right")
    for n, lo, hi, x in zip(p.names, p.lo, p.hi, p.x0):
        tab.add_row(n, f"{lo:g}", f"{hi:g}", f"{x:g}")
    con.print(tab)
    if p.fixed:
        con.print("fixed: " + ", ".join(f"{k} = {v:g}" for k, v in p.fixed.items()))
    terms = [k for k, v in p.fitness.model_dump().items() if v is not None]
    ev = p.spec.evaluation
    also = "".join(f" + {a.name}{a.options or ''} x {len(a.seeds or ev.seeds)}" for a in ev.also)
    con.print(
        f"optimizer {o.method}: population {o.population}, generations {o.generations}, seed {o.seed}; "
        f"task {t.name}, {t.duration:g} s x {len(ev.seeds)} initial conditions{also}; "
        f"fitness: {', '.join(terms)}"
    )
