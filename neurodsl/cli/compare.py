"""``neurodsl compare``: registered on the main app by ``register(app)``.

    neurodsl compare networks/habu2019_cat.yaml networks/markin2016_cat.yaml --task suspended \
        --duration 10 --out runs/compare
    neurodsl compare networks/markin2016_cat.yaml networks/habu2019_cat.yaml --task flat --tune-budget 400 \
        --set w_Ia=0.3 --set w_load=1.0 --out runs/c2
    neurodsl compare networks/markin2010_limb.yaml networks/habu2019_cat.yaml \
        --variables habu2019_cat=networks/habu2019_cat.suspended.yaml --out runs/c3

Writes DIR/compare.md, compare.csv, compare.json and compare_*.png (see ``neurodsl.compare.run``).
"""

from __future__ import annotations

from pathlib import Path
from typing import List

import typer

from ..core.errors import SpecError, did_you_mean
from ..core.paths import find_input
from .args import FORCE_HELP, count, fresh_output, parse_sets, seconds
from .args import workers as workers_arg

__all__ = ["register"]

#: the largest --tune-budget (GA evaluations per topology): a study's whole budget is 8,000
MAX_TUNE_BUDGET = 1_000_000


def register(app: typer.Typer) -> None:
    @app.command("compare")
    def compare_cmd(  # noqa: PLR0913
        specs: List[Path] = typer.Argument(None, help="network specs to compare (or --study)"),
        task: str = typer.Option(
            "suspended", "--task", "-t", help="suspended or flat (the limb always has its ground moment)"
        ),
        duration: str = typer.Option(
            "10", "--duration", "-d", help="simulated time per spec: seconds, or with a unit"
        ),
        tune_budget: int = typer.Option(
            0, "--tune-budget", help="GA evaluations per topology before comparing (0: none)"
        ),
        out: Path = typer.Option(None, "--out", "-o", help="directory for the tables and figures"),
        transient: str = typer.Option(
            None,
            "--transient",
            help="time ignored by the metrics: seconds, or with a unit (default: 2 s, at most a third "
            "of the run)",
        ),
        workers: int = typer.Option(1, "--workers", "-j", help="worker processes for the tuning"),
        figures: bool = typer.Option(True, help="write the figures"),
        set_: List[str] = typer.Option(
            [], "--set", help="NAME=VALUE for every spec that has the variable (repeatable)"
        ),
        variables_files: List[str] = typer.Option(
            [],
            "--variables",
            help="FILE: a variable file's values for every spec that has the variable; SPEC=FILE: for "
            "that spec only (the stem of its file name; repeatable)",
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
        force: bool = typer.Option(
            False, "--force", help=FORCE_HELP + "; with --study, its stages and experiments run again"
        ),
    ) -> None:
        """Compare CPG topologies on the same body, task and metrics (table + figures); with --study,
        the topology study: each topology with its tuned values through the same experiments."""
        if study_page is not None:
            return _study_page(study_page, page)
        if study is not None and status:
            return _study_status(study, out, figures)
        if study is not None:
            return _study(study, out, workers, resume, figures, progress, force)
        if not specs or out is None:
            raise SpecError("compare: give network specs and --out (or --study FILE --out DIR)")
        fresh_output(out, force)
        _side_by_side(
            specs, task, duration, tune_budget, out, transient, workers, figures, set_, variables_files
        )


def _study_status(study: Path, out: Path | None, figures: bool) -> None:
    from ..compare.study_status import study_status

    if out is None:
        raise SpecError("compare --study --status: give --out DIR (the study's output)")
    study_status(find_input(study, "study"), out, figures=figures)
    typer.echo((out / "status.md").read_text())
    typer.echo(f"wrote {out / 'status.json'}, status.md" + (", the motor-pattern figures" if figures else ""))


def _side_by_side(specs, task, duration, tune_budget, out, transient, workers, figures, sets, files) -> None:
    """``neurodsl compare SPEC... --out DIR``: the specs on one task, one table."""
    from ..compare.run import compare

    duration, transient = seconds(duration), seconds(transient, "--transient", allow_zero=True)
    if transient is None:
        transient = min(2.0, duration / 3.0)
    elif transient >= duration:
        raise SpecError(
            f"--transient: {transient:g} s is not shorter than --duration ({duration:g} s): nothing "
            "would be left to compare"
        )
    tune_budget = count(tune_budget, "--tune-budget", 0, MAX_TUNE_BUDGET)
    workers = workers_arg(workers)
    specs = [find_input(p, "network") for p in specs]
    shared, scoped = _variable_files(files, [Path(p).stem for p in specs])
    res = compare(
        specs,
        task=task,
        duration=duration,
        tune_budget=tune_budget,
        out=out,
        transient=transient,
        workers=workers,
        figures=figures,
        variables={**shared, **parse_sets(sets)},
        variables_for=scoped,
    )
    typer.echo((out / "compare.md").read_text())
    typer.echo("wrote " + ", ".join(str(p) for p in res.files))


def _variable_files(items: list[str], stems: list[str]) -> tuple[dict, dict]:
    """``--variables FILE`` (every spec) and ``--variables SPEC=FILE`` (one spec, by stem)."""
    from ..lang.varfile import load_variables

    shared, scoped = {}, {}
    for item in items:
        name, sep, path = item.partition("=")
        if sep and name in stems:
            scoped.setdefault(name, {}).update(load_variables(Path(path)))
        elif sep and not Path(item).exists():
            raise SpecError(
                f"--variables {item}: no spec named '{name}' (the specs: {', '.join(stems)})"
                + did_you_mean(name, stems)
            )
        else:
            shared.update(load_variables(Path(item)))
    return shared, scoped


def _study(
    study: Path, out: Path | None, workers: int, resume: bool, figures: bool, progress: bool, force: bool
) -> None:
    import sys

    from ..compare.study import run_study
    from ..compare.study_spec import load_study
    from ..core.progress import Progress

    if out is None:
        raise SpecError("compare --study: give --out DIR")
    if not resume:
        fresh_output(out, force)
    workers = workers_arg(workers)
    st = load_study(find_input(study, "study"))
    typer.echo(f"study {st.spec.name}: {st.describe()}", err=True)
    shown = progress and sys.stderr.isatty()
    with Progress(("description", "bar", "count", "remaining"), enabled=shown) as bar:
        bar.task("study", None)

        def tick(k: int, n: int, label: str) -> None:
            bar.step("study", k, total=n, description=label)

        run_study(
            st,
            out,
            workers=workers,
            resume=resume,
            figures=figures,
            progress=tick if shown else None,
            fresh=force,
        )
    typer.echo((out / "study.md").read_text())
    typer.echo(f"wrote {out / 'study.json'}, study.md, study.csv" + (", figures" if figures else ""))


def _study_page(d: Path, page: Path | None) -> None:
    """The page's study block from ``d/study.json``, and its status block (where the page has one and
    ``d`` has ``status.json``, from ``compare --study ... --status``)."""
    from ..compare.study import STUDY_FILE, update_page
    from ..compare.study_status import BEGIN, STATUS_FILE, update_status_block
    from ..core.files import MAX_PAGE_BYTES, read_json_record, read_text_regular
    from ..core.outputs import write_atomic

    if page is None:
        raise SpecError("compare --study-page: give --page docs/results/comparison.md")
    if not (d / STUDY_FILE).is_file():
        raise SpecError(f"{d}: no {STUDY_FILE} (run 'neurodsl compare --study FILE --out {d}' first)")
    text = read_text_regular(page, MAX_PAGE_BYTES, "a docs page")
    jobs = [(STUDY_FILE, "", lambda t, r, f: update_page(t, r, str(f)))]
    if BEGIN in text and (d / STATUS_FILE).is_file():  # a running study's status, where it has one
        jobs.append((STATUS_FILE, " --status", lambda t, r, f: update_status_block(t, r)))
    used = []
    for name, how, update in jobs:
        f = d / name
        if not f.is_file():
            raise SpecError(f"{d}: no {name} (run 'neurodsl compare --study FILE --out {d}{how}' first)")
        record = read_json_record(f, "a study record")
        try:
            text = update(text, record, f)
        except (ValueError, KeyError, TypeError) as e:
            raise SpecError(f"{page}: {e}") from None
        used.append(str(f))
    write_atomic(page, text)
    typer.echo(f"updated {page} from {' and '.join(used)}")
