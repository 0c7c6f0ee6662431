"""Commands that take networks out to other formats and back: ``export``, ``import``."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import typer

from ..core.errors import SpecError
from ..core.paths import find_input
from .args import FORCE_HELP, fresh_output, milliseconds, parse_sets, seconds

__all__ = ["register"]

FORMATS = ("neuroml",)


def export(
    spec: Path = typer.Argument(..., help="a network spec"),
    to: str = typer.Option(
        ..., "--to", help="the format: neuroml (NeuroML2 network + LEMS types and simulation)"
    ),
    out: Path = typer.Option(..., "-o", "--out", help="the directory to write into"),
    duration: str = typer.Option(
        None, "--duration", help="the LEMS simulation's length (default: the spec's)"
    ),
    dt: str = typer.Option(
        None, "--dt", help="the LEMS simulation's (forward Euler) step (default: the spec's dt / substeps)"
    ),
    set_: list[str] = typer.Option([], "--set", help="NAME=VALUE: a variable's value for the export"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """Write a network as NeuroML2/LEMS; list what cannot be expressed (body feedback, noise, motors)."""
    from ..interchange.neuroml.export import export_network
    from ..lang.resolve import load_network

    if to not in FORMATS:
        raise SpecError(f"--to: unknown format '{to}' (known: {', '.join(FORMATS)})")
    fresh_output(out, force, "-o")
    duration_s = seconds(duration, "--duration")
    net = load_network(find_input(spec, "network"))
    exp = export_network(
        net,
        parse_sets(set_) if set_ else None,
        None if duration_s is None else duration_s * 1000.0,
        milliseconds(dt, "--dt"),
    )
    for p in exp.write(out):
        typer.echo(f"wrote {p}")
    if exp.omitted:
        typer.echo(f"left out ({len(exp.omitted)}):", err=True)
        for o in exp.omitted:
            typer.echo(f"  {o.part} {o.name}: {o.reason}", err=True)
    else:
        typer.echo("nothing left out", err=True)


def import_(
    document: Path = typer.Argument(..., help="a LEMS simulation file (LEMS_NAME.xml) of a rate network"),
    out: Path = typer.Option(..., "-o", "--out", help="the neurodsl spec to write (.yaml)"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """Read a NeuroML2/LEMS rate network (as neurodsl exports them) back into a neurodsl spec."""
    import io

    from ruamel.yaml import YAML

    from ..core.outputs import ensure_dir, write_atomic
    from ..interchange.neuroml.importer import import_document
    from ..lang.resolve import load_network

    if not document.exists():
        raise SpecError(f"{document}: no such file")
    fresh_output(out, force, "-o", folder=False)
    spec = import_document(document)
    ensure_dir(out.parent if str(out.parent) else Path("."))
    y = YAML()
    y.default_flow_style = False
    buf = io.StringIO()
    buf.write(f"# neurodsl spec imported from {document.name}\n")
    y.dump(spec, buf)
    check = out.with_name(f".{out.stem}.import{os.getpid()}{out.suffix}")
    try:  # what is written must load: checked beside it, then put in place (a file replaced stays if not)
        write_atomic(check, buf.getvalue())
        try:
            load_network(check)
        except SpecError as e:  # located in the file that was to be written
            raise SpecError(
                [
                    dataclasses.replace(d, file=str(out) if d.file == str(check) else d.file)
                    for d in e.diagnostics
                ]
            ) from None
        os.replace(check, out)
    finally:
        check.unlink(missing_ok=True)
    typer.echo(f"wrote {out} ({len(spec.get('populations', {}))} populations)")


def register(app: typer.Typer) -> None:
    app.command("export")(export)
    app.command("import")(import_)
