"""Commands on network specs: ``validate``, ``schema``, ``graph``, ``info``, ``models``."""

from __future__ import annotations

from pathlib import Path
from typing import List

import typer

from ..core.errors import SpecError
from ..core.paths import find_input
from .args import FORCE_HELP, echo_json, fresh_output
from .kinds import KINDS, body_override_text

_KIND_NAMES = ", ".join(KINDS)

__all__ = ["register"]


def validate(
    specs: List[Path] = typer.Argument(..., help=f"files of any kind: {_KIND_NAMES}"),
    strict: bool = typer.Option(False, help="treat warnings as errors"),
    kind: str = typer.Option(
        None, "--kind", help="check every file as this kind (default: recognised from its keys)"
    ),
) -> None:
    """Check files of any kind; print every problem as file:line:col: path: message."""
    from .kinds import check_file

    all_diags, warned = [], False
    for p in specs:
        try:
            k, summary, ws = check_file(p, kind)
        except SpecError as e:
            all_diags += e.diagnostics
            continue
        for w in ws:
            typer.echo(w.format(), err=True)
        warned |= bool(ws)
        typer.echo(f"{p}: {'ok' if not (strict and ws) else 'warnings'} ({k}: {summary})")
    if all_diags:
        raise SpecError(all_diags)
    if strict and warned:
        typer.echo("--strict: warnings count as errors", err=True)
        raise typer.Exit(1)


def schema(kind: str = typer.Argument("network", help=_KIND_NAMES)) -> None:
    """Print the JSON Schema of a kind of file (for editor completion and checking)."""
    from .kinds import json_schema

    echo_json(json_schema(kind))


def graph(
    specs: List[Path] = typer.Argument(
        ..., metavar="SPEC [SPEC_B]", help="a network spec (two for --view diff)"
    ),
    out: Path = typer.Option(
        ..., "-o", "--out", help=".svg, .png, .pdf, .dot or .html (the interactive page)"
    ),
    view: str = typer.Option(
        None,
        "--view",
        help="circuit, legs, coupling or diff (default: legs for a "
        "network of several circuit instances, else circuit; diff for two specs)",
    ),
    instance: str = typer.Option(
        None, "--instance", help="the circuit instance the circuit view shows (default: the first)"
    ),
    show_zero: bool = typer.Option(False, "--show-zero", help="draw zero-weight connections too"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """Draw the connectivity: one view as a figure, or every view in an interactive page (.html)."""
    from ..graph.build import build_graph
    from ..graph.draw import FORMATS, draw_graph
    from ..graph.views import check_view
    from ..lang.resolve import load_network

    if view is not None:
        check_view(view)
    if out.suffix.lower() not in FORMATS:
        raise SpecError(f"{out}: unknown graph format '{out.suffix or '(none)'}' (use {', '.join(FORMATS)})")
    if len(specs) > 2:
        raise SpecError(f"graph takes one network spec, or two for --view diff (got {len(specs)})")
    fresh_output(out, force, "-o", folder=False)
    if len(specs) == 2 and view not in (None, "diff"):
        raise SpecError(f"two specs are compared by --view diff, not --view {view}")
    if view == "diff" and len(specs) == 1 and out.suffix.lower() != ".html":
        raise SpecError(
            "--view diff needs two network specs: neurodsl graph A.yaml B.yaml --view diff -o FILE"
        )
    specs = [find_input(p, "network") for p in specs]
    nets = [load_network(p) for p in specs]
    graphs = [build_graph(n) for n in nets]
    other = graphs[1] if len(graphs) == 2 else None
    names = tuple(n.name if nets[0].name != nets[-1].name else str(p) for n, p in zip(nets, specs))
    draw_graph(
        graphs[0],
        out,
        view=view,
        instance=instance,
        show_zero=show_zero,
        other=other,
        names=names if other is not None else ("A", "B"),
    )
    typer.echo(f"wrote {out}")


def info(spec: Path, as_json: bool = typer.Option(False, "--json", help="machine-readable output")) -> None:
    """Counts per circuit instance: neurons, interneurons, synapses, free parameters."""
    from ..graph.counts import counts
    from ..lang.resolve import load_network

    spec = find_input(spec, "network")
    net = load_network(spec)
    c = counts(net)
    data = {
        "network": net.name,
        "file": str(spec),
        "counts": c,
        "models": sorted({p.model for p in net.populations.values()}),
        "variables": {k: v for k, v in net.variable_values().items()},
        "feedback_sensors": sorted(
            {i.sensor for f in net.feedback.values() for i in f.inputs if i.kind == "sensor"}
        ),
        "body_overrides": body_override_text(net),
    }
    if as_json:
        echo_json(data)
        return
    from rich import box
    from rich.console import Console
    from rich.table import Table

    # two-line headers and no vertical rules: the table fits 80 columns (wider terminals: their width)
    t = Table(title=f"{net.name} ({spec})", box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False)
    pf = _has_pf_part(net)  # the paper's PF-part count means something only where there is a PF part
    heads = ["circuit", "neurons", "inter-\nneurons", "synapses", "drive\nin", "feedback\nin", "free\nparams"]
    keys = ["neurons", "interneurons", "synapses", "drive_inputs", "feedback_inputs", "free_parameters"]
    if pf:
        heads, keys = heads + ["PF-part\nparams"], keys + ["pf_parameters"]
    rows = [[k, *(str(v.get(key, 0)) for key in keys)] for k, v in c.items()]
    for j, head in enumerate(heads):  # a column as wide as its longest word: words are never cut
        widest = max(len(w) for text in [head, *(r[j] for r in rows)] for w in text.split())
        t.add_column(head, min_width=widest, overflow="fold", justify="right" if j else "left")
    for r in rows:
        t.add_row(*r)
    con = Console()
    con.print(t)
    con.print(
        f"free parameters (named variables): {c['total']['free_parameters']}; "
        f"models: {', '.join(data['models'])}"
    )
    if data["body_overrides"]:
        con.print(data["body_overrides"])


def _has_pf_part(net) -> bool:
    """Whether any population of ``net`` belongs to a pattern-formation layer (role PF, given or guessed)."""
    from ..graph.build import infer_role

    return any(
        infer_role(n, p.role, net.models[p.model].is_interneuron()) == "PF"
        for n, p in net.populations.items()
    )


def models(as_json: bool = typer.Option(False, "--json")) -> None:
    """List the built-in neuron models."""
    from ..lang.loader import library_models

    lib = library_models()
    if as_json:
        echo_json(lib)
    else:
        for k, v in lib.items():
            typer.echo(f"{k}: {v[:100]}")


def register(app: typer.Typer) -> None:
    for command in (validate, schema, graph, info, models):
        app.command()(command)
