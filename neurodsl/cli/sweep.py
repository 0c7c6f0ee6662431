"""``neurodsl sweep``: a network run at several values of one variable, for rhythm and gait work.

Per value: the period and frequency of the reference rhythm, the phase lags of the named rhythm
populations to it, and for a four-limb network (``LH.RG-F`` … ``RF.RG-F``) the gait.  With
``--carry-state`` each value starts where the previous one ended (up, down, or up then down: the
hysteresis protocol of Danner et al. 2017); ``--out`` keeps sweep.json, sweep.png and the traces of
every value (a run directory each, with its final state).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import List, Optional

import typer

from ..analysis.rhythm import MIN_AMPLITUDE
from ..core import integrators
from ..core.errors import SpecError, did_you_mean
from ..core.paths import find_input
from .args import (
    FORCE_HELP,
    MAX_NEURAL_NOISE_MV,
    count,
    echo_json,
    fresh_output,
    milliseconds,
    nonnegative,
    parse_sets,
    seconds,
)
from .args import seed as seed_arg

__all__ = ["register", "parse_values"]

#: the most values one sweep takes
MAX_VALUES = 10000


def parse_values(text: str) -> list[float]:
    """``'1.2,1.4,1.6'`` or ``'start:stop:n'`` (n evenly spaced values, ends included)."""
    import numpy as np

    try:
        if ":" in text:
            a, b, n = text.split(":")
            if int(n) < 1 or int(n) > MAX_VALUES:
                raise SpecError(f"--values: '{text}' asks for {n} values; give 1 to {MAX_VALUES}")
            vals = [float(x) for x in np.linspace(float(a), float(b), int(n))]
        else:
            vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise SpecError(f"--values: cannot read '{text}' (use '1.2,1.4' or '1.0:2.0:6')") from None
    if not vals or len(vals) > MAX_VALUES or not all(math.isfinite(v) for v in vals):
        raise SpecError(f"--values: '{text}' gives {len(vals)} values; give 1 to {MAX_VALUES} finite numbers")
    return vals


def _options(
    net,
    variable,
    values,
    duration,
    transient,
    dt,
    method,
    carry_state,
    threshold,
    min_amplitude,
    rhythm,
    reference,
):
    """The checked options of a sweep: every problem says which option it is about."""
    from ..analysis.rhythm import Threshold
    from ..integrate.sweep import CARRY

    if variable not in net.variables:
        raise SpecError(f"--variable: no variable '{variable}'" + did_you_mean(variable, net.variables))
    vals = parse_values(values)
    duration = seconds(duration)
    transient = seconds(transient, "--transient", allow_zero=True)
    if transient >= duration:
        raise SpecError(
            f"--transient: {transient:g} s is not shorter than --duration {duration:g} s: nothing "
            "would be left to analyse"
        )
    dt = milliseconds(dt, "--dt")
    if dt is not None and dt > duration * 1000.0:
        raise SpecError(f"--dt: {dt:g} ms is longer than a value's run ({duration:g} s)")
    if method is not None and (why := integrators.check_method(method)) is not None:
        raise SpecError(f"--method: {why}")
    if carry_state is not None and carry_state not in CARRY:
        raise SpecError(
            f"--carry-state: '{carry_state}' is not one of {', '.join(CARRY)}"
            + did_you_mean(carry_state, CARRY)
        )
    try:
        thr = Threshold.parse(threshold)
    except ValueError as e:
        raise SpecError(f"--threshold: {e}") from None
    min_amplitude = nonnegative(min_amplitude, "--min-amplitude")
    pops = ([reference] if reference else []) + [p for p in (rhythm or []) if p != reference]
    for p in pops:
        if p not in net.populations:
            raise SpecError(f"--rhythm/--reference: no population '{p}'" + did_you_mean(p, net.populations))
    return vals, duration, transient, dt, thr, min_amplitude, pops or None


def sweep(
    spec: Path,
    variable: str = typer.Option(..., help="named variable to sweep"),
    values: str = typer.Option(..., help="comma list '1.2,1.4,1.6' or range 'start:stop:n'"),
    duration: str = typer.Option("10", help="time per value: seconds, or with a unit"),
    transient: str = typer.Option("2", help="time discarded at the start of each value before the analysis"),
    carry_state: str = typer.Option(
        None,
        "--carry-state",
        help="each value starts from the previous "
        "value's final state: up (ascending), down, or both (up then down)",
    ),
    rhythm: Optional[List[str]] = typer.Option(
        None,
        "--rhythm",
        help="a rhythm population whose phase lag "
        "is reported (repeatable; the first is the reference; "
        "default: the four RG-F of a four-limb network)",
    ),
    reference: str = typer.Option(None, help="population defining the cycle (the first --rhythm)"),
    threshold: str = typer.Option(
        "50%",
        help="burst threshold: a percentage of each trace's range "
        "('50%', the default) or an output level ('0.1')",
    ),
    min_amplitude: float = typer.Option(
        MIN_AMPLITUDE, "--min-amplitude", help="smallest rise of a burst that counts (output units)"
    ),
    dt: str = typer.Option(None, help="macro step: ms, or with a unit (default: the spec's)"),
    method: str = typer.Option(None, help=integrators.methods_help()),
    substeps: int = typer.Option(None, help="integrator steps per macro step"),
    set_: Optional[List[str]] = typer.Option(
        None, "--set", help="hold another variable at a value: NAME=VALUE"
    ),
    variables_file: Path = typer.Option(None, "--variables", help="variable file for the other variables"),
    neural_noise: str = typer.Option(
        "0",
        help="std of a perturbation of the membrane potentials at the start of each value "
        "(breaks exact symmetries): mV, or with a unit",
    ),
    seed: int = typer.Option(0, help="seed of the --neural-noise perturbations"),
    out: Path = typer.Option(None, "--out", "-o", help="write sweep.json, sweep.png and each value's traces"),
    traces: bool = typer.Option(True, help="with --out, keep each value's run directory under values/"),
    as_json: bool = typer.Option(False, "--json"),
    progress: bool = typer.Option(True, help="show a progress bar"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """Run the network at several values of one variable; per value: frequency, phase lags, gait."""
    from ..lang.resolve import load_network

    fresh_output(out, force)
    spec = find_input(spec, "network")
    net = load_network(spec)
    checked = _options(
        net,
        variable,
        values,
        duration,
        transient,
        dt,
        method,
        carry_state,
        threshold,
        min_amplitude,
        rhythm,
        reference,
    )
    vals = checked[0]
    cn, fixed = _compile(net, variable, set_, variables_file)
    neural_noise = nonnegative(neural_noise, "--neural-noise", "mV", maximum=MAX_NEURAL_NOISE_MV)
    seed = seed_arg(seed)
    run_kw, row_kw, about = _settings(checked, fixed, carry_state, method, substeps, neural_noise, seed)
    rows = _run(
        cn, spec, variable, vals, run_kw, row_kw, out, traces, progress and sys.stderr.isatty(), about
    )
    _report(rows, variable, as_json)


def _compile(net, variable, set_, variables_file):
    """The network compiled with the other variables held (``--set``, ``--variables``), and those."""
    from ..compile.network import compile_network

    fixed = parse_sets(set_, variables_file)
    if variable in fixed:
        raise SpecError(f"--set/--variables: '{variable}' is the swept variable")
    unknown = [k for k in fixed if k not in net.variables]
    if unknown:
        raise SpecError(
            f"--set/--variables: unknown variable '{unknown[0]}'" + did_you_mean(unknown[0], net.variables)
        )
    return compile_network(net, fixed or None), fixed


def _settings(checked, fixed, carry_state, method, substeps, neural_noise, seed):
    """What :func:`_run` passes to each run, to each row's analysis, and writes into sweep.json;
    ``checked`` is what :func:`_options` returns."""
    _vals, duration, transient, dt, thr, min_amplitude, pops = checked
    run_kw = dict(
        duration_ms=duration * 1000.0,
        carry=carry_state,
        fixed=fixed,
        dt=dt,
        method=method,
        substeps=count(substeps, "--substeps"),
        neural_noise=neural_noise,
        seed=seed,
    )
    row_kw = dict(rhythm=pops, transient_ms=transient * 1000.0, threshold=thr, min_amplitude=min_amplitude)
    about = {
        "duration_s": duration,
        "transient_s": transient,
        "threshold": str(thr),
        "min_amplitude": min_amplitude,
        "set": fixed,
        "neural_noise_mV": neural_noise,
        "seed": seed,
    }
    return run_kw, row_kw, about


def _report(rows, variable, as_json) -> None:
    """The table of the rows and the gait transitions between them (or the rows as JSON)."""
    if as_json:
        echo_json(rows)
        return
    for r in rows:
        typer.echo(format_row(r, variable))
    from ..analysis.sweep import gait_transitions

    for key, rule in (("gait", ""), ("gait_table2", " (Danner et al. 2017, Table 2)")):
        for tr in gait_transitions(rows, variable, key):
            a, b = tr["between"]
            typer.echo(
                f"{tr['direction'] or 'gait'}{rule}: {tr['from']} -> {tr['to']} "
                f"between {variable} = {a:.4g} and {b:.4g}"
            )


def _run(cn, spec, variable, vals, run_kw, row_kw, out, traces, show, about) -> list[dict]:
    """The sweep's runs, each analysed (and saved) as it finishes; sweep.json and sweep.png at the end."""
    import contextlib

    from ..analysis.sweep import sweep_row
    from ..core.outputs import claim, write_atomic
    from ..integrate.sweep import run_sweep, sweep_order

    rows: list[dict] = []
    metas: list[dict] = []  # each value's provenance (resolved spec, seed, versions, variables)
    n = len(sweep_order(vals, run_kw["carry"]))
    with contextlib.ExitStack() as stack:
        d = stack.enter_context(claim(out, "neurodsl sweep")) if out else None
        bar = (
            stack.enter_context(typer.progressbar(length=n, label="sweep", file=sys.stderr)) if show else None
        )

        def done(p):
            r = p.result
            rows.append(sweep_row(r.t, r.outputs, r.names, variable, p.value, p.direction, **row_kw))
            metas.append(r.meta)
            if d is not None and traces:
                r.save(
                    d
                    / "values"
                    / f"{p.index:03d}{'-' + p.direction if p.direction else ''}-{variable}={p.value:.6g}"
                )
            if bar is not None:
                bar.update(1)

        run_sweep(cn, variable, vals, on_point=done, **run_kw)
        if d is not None:
            from ..analysis.sweep import gait_transitions

            doc = {
                "spec": str(spec),
                "variable": variable,
                "carry_state": run_kw["carry"],
                **about,
                "transitions": gait_transitions(rows, variable),
                "transitions_table2": gait_transitions(rows, variable, "gait_table2"),
                "rows": rows,
                "run": {**metas[0], "variables": [m["variables"] for m in metas]},
            }
            write_atomic(d / "sweep.json", json.dumps(doc, indent=2, default=str))
            from ..plots.sweep import plot_sweep

            plot_sweep(rows, variable, d / "sweep.png")
    return rows


def format_row(r: dict, variable: str) -> str:
    """One line of the sweep's table."""
    f = lambda v, fmt=".3g": "—" if v is None else format(v, fmt)  # noqa: E731
    parts = [
        f"{r['direction']:>4}" if r["direction"] else "",
        f"{variable}={r[variable]:.4g}",
        f"{f(r['frequency_hz'], '.3f')} Hz",
        f"period {f(r['period_ms'], '.1f')} ms",
    ]
    if "gait" in r:
        parts.append(f"{r['gait']} (duty {f(r['duty_factor'], '.2f')})")
    if r.get("lags"):
        parts.append("lags " + ", ".join(f"{k} {f(v, '.2f')}" for k, v in r["lags"].items()))
    bursts = {k[: -len(".burst_ms")]: v for k, v in r.items() if k.endswith(".burst_ms")}
    if bursts and "gait" not in r:  # a four-limb network's line has its gait instead
        parts.append("bursts " + ", ".join(f"{k} {f(v, '.1f')} ms" for k, v in bursts.items()))
    return "  ".join(p for p in parts if p)


def register(app: typer.Typer) -> None:
    app.command()(sweep)
