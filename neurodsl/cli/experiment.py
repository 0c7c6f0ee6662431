"""``neurodsl experiment``: the shipped experiments and running one (registered by ``register(app)``).

neurodsl experiment list
neurodsl experiment run slope --out runs/slope [--workers 2] [--scheduler tcp://host:8786] [--resume]
neurodsl experiment docs records/experiments/* -o docs/results/experiments.md --force
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

from ..core.errors import SpecError, did_you_mean
from .args import FORCE_HELP, fresh_output
from .args import workers as workers_arg

__all__ = ["register", "shipped", "resolve"]


def shipped() -> dict[str, Path]:
    from ..experiments.spec import shipped_experiments

    return shipped_experiments()


def resolve(name_or_file: str) -> Path:
    """A shipped experiment's name, or a file."""
    p = Path(name_or_file)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.exists():
            raise SpecError(f"{p}: no such experiment file")
        return p
    names = shipped()
    if name_or_file not in names:
        raise SpecError(
            f"no shipped experiment '{name_or_file}'"
            + did_you_mean(name_or_file, names)
            + f" (shipped: {', '.join(names)}; or give a file)"
        )
    return names[name_or_file]


def register(app: typer.Typer) -> None:
    sub = typer.Typer(
        help="The paper's experiments: list the shipped ones, run one, write the docs page.",
        no_args_is_help=True,
    )
    app.add_typer(sub, name="experiment")
    sub.command("list")(list_cmd)
    sub.command("run")(run_cmd)
    sub.command("docs")(docs_cmd)


def list_cmd() -> None:
    """The shipped experiments, one line each (name, runs, what the paper found)."""
    from ..experiments import load_experiment

    for name, p in shipped().items():
        ex = load_experiment(p)
        paper = ex.spec.paper.claim if ex.spec.paper else ex.spec.description.split(".")[0]
        typer.echo(f"{name:<16} {ex.n_runs:>4} runs x {ex.spec.duration:g} s  {paper}")


def run_cmd(
    experiment: str = typer.Argument(..., help="a shipped experiment's name or an experiment file"),
    out: Path = typer.Option(..., "--out", "-o", help="folder for the results"),
    workers: Optional[int] = typer.Option(
        None, "--workers", "-j", help="local worker processes (default: all cores)"
    ),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="dask.distributed scheduler address"),
    resume: bool = typer.Option(False, "--resume", help="continue an interrupted experiment in --out"),
    figures: bool = typer.Option(True, help="draw the figures"),
    progress: bool = typer.Option(True, help="show a progress bar"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP + "; an experiment there starts over"),
) -> None:
    """Run every condition, repetition and phase of an experiment; write results and a report."""
    from ..experiments import load_experiment, run_experiment

    if not resume:
        fresh_output(out, force)
    ex = load_experiment(resolve(experiment))
    with _bar(progress and sys.stderr.isatty(), ex.n_runs, ex.name) as update:
        res = run_experiment(
            ex,
            out,
            workers=workers_arg(workers),
            scheduler=scheduler,
            resume=resume,
            figures=figures,
            progress=update,
            fresh=force and not resume,
        )
    typer.echo((out / "report.md").read_text())
    ok = sum(r.success for r in res.runs)
    typer.echo(
        f"{ok}/{len(res.runs)} runs succeeded in {res.wall_s:.0f} s; wrote "
        + ", ".join(str(p) for p in res.files[:3])
        + (f" and {len(res.files) - 3} figures" if len(res.files) > 3 else "")
    )


def docs_cmd(
    results: List[Path] = typer.Argument(..., help="experiment result folders (with results.json)"),
    out: Path = typer.Option(..., "--out", "-o", help="the Markdown page to write"),
    summary_in: List[Path] = typer.Option(
        [],
        "--summary-in",
        help="also update the generated summary block of these pages (e.g. docs/results/walking.md)",
    ),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """The experiments page of the docs, from committed results (every number from them)."""
    from ..core.outputs import write_atomic
    from ..experiments.docs import experiments_page, terrain_block, update_block

    fresh_output(out, force, folder=False)
    write_atomic(out, experiments_page(results, out.parent))
    for page in summary_in:
        try:
            write_atomic(page, update_block(page.read_text(encoding="utf-8"), terrain_block(results)))
        except ValueError as e:
            raise SpecError(f"{page}: {e}") from None
    typer.echo(
        f"wrote {out} from {len(results)} experiments"
        + (f"; updated {', '.join(map(str, summary_in))}" if summary_in else "")
    )


def _bar(enabled: bool, total: int, label: str):
    """The experiment's progress: runs done of ``total``; yields ``update(done, n)`` (None: no bar)."""
    import contextlib

    from ..core.progress import Progress

    @contextlib.contextmanager
    def bar():
        with Progress(("description", "count", "bar", "elapsed"), enabled=enabled) as p:
            p.task("runs", total, description=label)
            yield (lambda done, n: p.step("runs", done, total=n)) if enabled else None

    return bar()
