"""``neurodsl compare``: registered on the main app by ``register(app)``.

    neurodsl compare networks/habu2019_cat.yaml networks/markin2016_cat.yaml --task suspended \
        --duration 10 --out runs/compare
    neurodsl compare networks/markin2016_cat.yaml networks/habu2019_cat.yaml --task flat --tune-budget 400 \
        --set w_Ia=0.3 --set w_load=1.0 --out runs/c2

Writes DIR/compare.md, compare.csv, compare.json and compare_*.png (see ``neurodsl.compare.run``).
"""

from __future__ import annotations

from pathlib import Path
from typing import List

import typer

from ..core.errors import SpecError
from ..core.paths import find_input
from .args import parse_sets

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command("compare")
    def compare_cmd(  # noqa: PLR0913
        specs: List[Path] = typer.Argument(None, help="network specs to compare (or --study)"),
        task: str = typer.Option(
            "suspended", "--task", "-t", help="suspended or flat (the limb always has its ground moment)"
        ),
        duration: float = typer.Option(10.0, "--duration", "-d", help="simulated seconds per spec"),
        tune_budget: int = typer.Option(
            0, "--tune-budget", help="GA evaluations per topology before comparing (0: none)"
        ),
        out: Path = typer.Option(None, "--out", "-o", help="directory for the tables and figures"),
        transient: float = typer.Option(2.0, "--transient", help="seconds ignored by the metrics"),
        workers: int = typer.Option(1, "--workers", "-j", help="worker processes for the tuning"),
        figures: bool = typer.Option(True, help="write the figures"),
        set_: List[str] = typer.Option(
            [], "--set", help="NAME=VALUE for every spec that has the variable (repeatable)"
        ),
        variables_file: Path = typer.Option(
            None, "--variables", help="variable file: its values for every spec that has the variable"
        ),
        study: Path = typer.Option(
            None, "--study", help="a study file: topologies, their tunings, experiments"
        ),
        resume: bool = typer.Option(False, "--resume", help="with --study: continue the study in --out"),
        study_page: Path = typer.Option(
            None, "--study-page", help="a study's --out: rewrite --page's block from it"
        ),
        page: Path = typer.Option(None, "--page", help="with --study-page: the docs page to update"),
        progress: bool = typer.Option(True, help="with --study: show a progress bar"),
        status: bool = typer.Option(
            False, "--status", help="with --study: write where its tuning stands (status.md), run nothing"
        ),
    ) -> None:
        """Compare CPG topologies on the same body, task and metrics (table + figures); with --study,
        the topology study: each topology with its tuned values through the same experiments."""
        from ..compare.run import compare

        if study_page is not None:
            return _study_page(study_page, page)
        if study is not None and status:
            return _study_status(study, out, figures)
        if study is not None:
            return _study(study, out, workers, resume, figures, progress)
        if not specs or out is None:
            raise SpecError("compare: give network specs and --out (or --study FILE --out DIR)")

        values = parse_sets(set_, variables_file)
        specs = [find_input(p, "network") for p in specs]
        res = compare(
            specs,
            task=task,
            duration=duration,
            tune_budget=tune_budget,
            out=out,
            transient=transient,
            workers=workers,
            figures=figures,
            variables=values,
        )
        typer.echo((out / "compare.md").read_text())
        typer.echo("wrote " + ", ".join(str(p) for p in res.files))


def _study_status(study: Path, out: Path | None, figures: bool) -> None:
    from ..compare.study_status import study_status

    if out is None:
        raise SpecError("compare --study --status: give --out DIR (the study's output)")
    study_status(find_input(study, "study"), out, figures=figures)
    typer.echo((out / "status.md").read_text())
    typer.echo(f"wrote {out / 'status.json'}, status.md" + (", the motor-pattern figures" if figures else ""))


def _study(study: Path, out: Path | None, workers: int, resume: bool, figures: bool, progress: bool) -> None:
    import sys

    from ..compare.study import run_study
    from ..compare.study_spec import load_study
    from ..core.progress import Progress

    if out is None:
        raise SpecError("compare --study: give --out DIR")
    st = load_study(find_input(study, "study"))
    typer.echo(f"study {st.spec.name}: {st.describe()}", err=True)
    shown = progress and sys.stderr.isatty()
    with Progress(("description", "bar", "count", "remaining"), enabled=shown) as bar:
        bar.task("study", None)

        def tick(k: int, n: int, label: str) -> None:
            bar.step("study", k, total=n, description=label)

        run_study(st, out, workers=workers, resume=resume, figures=figures, progress=tick if shown else None)
    typer.echo((out / "study.md").read_text())
    typer.echo(f"wrote {out / 'study.json'}, study.md, study.csv" + (", figures" if figures else ""))


def _study_page(d: Path, page: Path | None) -> None:
    import json

    from ..compare.study import STUDY_FILE, update_page
    from ..core.outputs import write_atomic

    if page is None:
        raise SpecError("compare --study-page: give --page docs/results/comparison.md")
    f = d / STUDY_FILE
    if not f.is_file():
        raise SpecError(f"{d}: no {STUDY_FILE} (run 'neurodsl compare --study FILE --out {d}' first)")
    try:
        text = update_page(page.read_text(encoding="utf-8"), json.loads(f.read_text(encoding="utf-8")))
    except ValueError as e:
        raise SpecError(f"{page}: {e}") from None
    write_atomic(page, text)
    typer.echo(f"updated {page} from {f}")
