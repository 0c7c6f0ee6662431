"""A tuning spec resolved against its network: the parameters to tune with their bounds and start
values, the fixed overrides, and every check that needs the network or the body (task names and
options, gate populations, joints), each problem located as ``file.yaml:line:col: path: message``.
"""

from __future__ import annotations

import fnmatch
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..core.errors import Collector, Diagnostic, SpecError, did_you_mean
from ..core.validation import validate_document
from ..core.yamlio import Document, load_yaml, load_yaml_text, relocated
from ..lang.resolve import load_network
from ..lang.varfile import load_variables
from .checks import check_fitness, check_tasks
from .motor import MOTOR_TASK, check_motor_task
from .spec import (
    NETWORK_TASK,
    FitnessSpec,
    MotorPatternTerm,
    ParamSpec,
    TuneSpec,
    _has_terms,
    parse_bound,
    with_default_terms,
)

__all__ = ["TuneProblem", "load_tune_spec", "load_tune_text", "load_tune_data"]


@dataclass
class TuneProblem:
    """A loaded tuning spec, resolved against its network: everything a run needs."""

    spec: TuneSpec
    file: str
    text: str
    network_path: str
    names: list[str]
    lo: np.ndarray
    hi: np.ndarray
    x0: np.ndarray
    fixed: dict[str, float]
    warnings: list[Diagnostic] = field(default_factory=list)
    base: str = "."  # folder the spec's relative paths resolve against

    @property
    def dim(self) -> int:
        return len(self.names)

    @property
    def fitness(self) -> FitnessSpec:

        f = self.spec.fitness
        if self.spec.task.name == NETWORK_TASK and not _has_terms(f):
            raise SpecError(f"{self.file}: fitness: the 'network' task needs a fitness term (period)")
        if self.spec.task.name == MOTOR_TASK and not _has_terms(f):
            return FitnessSpec(motor_pattern=MotorPatternTerm())
        return with_default_terms(f)

    def as_variables(self, x: np.ndarray) -> dict[str, float]:
        out = dict(self.fixed)
        out.update({n: float(v) for n, v in zip(self.names, x)})
        return out


def load_tune_spec(path: str | Path, seed: int | None = None, start: str | Path | None = None) -> TuneProblem:
    """Load and check a tuning spec file (raises :class:`SpecError` with every problem located);
    ``seed`` replaces its optimiser seed and ``start`` (a variable file, e.g. an earlier stage's
    best.yaml) its ``initial.values`` — how a study runs one stage spec from several seeds and from
    the stage before it.  The run then records the spec with these in place."""
    p = Path(path)
    doc = load_yaml(p)
    if seed is None and start is None:
        return _resolve(doc, p.read_text(encoding="utf-8"), p.resolve().parent)
    spec = validate_document(doc, TuneSpec)  # the file's own errors, located in the file
    data = spec.model_dump(mode="json", exclude_unset=True)
    if seed is not None:
        data.setdefault("optimizer", {})["seed"] = int(seed)
    rel = None
    if start is not None:  # relative to the spec's folder, as its own paths are: records stay portable
        rel = Path(os.path.relpath(Path(start).resolve(), p.resolve().parent)).as_posix()
        data.setdefault("initial", {})["values"] = rel
    text = (
        f"# {p.name} with"
        + (f" optimizer.seed {seed}" if seed is not None else "")
        + (f" initial.values {rel}" if rel is not None else "")
        + "\n"
        + json.dumps(data, indent=1)
    )
    return load_tune_text(text, str(p), base=p.resolve().parent)


def load_tune_text(text: str, file: str = "<tune>", base: str | Path | None = None) -> TuneProblem:
    """Same from text; relative network paths resolve against ``base`` (default: the file's folder)."""
    doc = load_yaml_text(text, file)
    return _resolve(doc, text, Path(base) if base is not None else Path(file).resolve().parent)


def load_tune_data(data: dict, file: str = "<tune>", base: str | Path | None = None) -> TuneProblem:
    """A tuning spec given as data (the mapping a tuning file holds), e.g. built by another tool; its
    text (kept for the checkpoint and ``--resume``) is the data as JSON, which is YAML too."""
    return load_tune_text(json.dumps(data, indent=1), file, base)


def _resolve(doc: Document, text: str, base: Path) -> TuneProblem:
    """The spec checked section by section against its network; every problem at once."""
    spec = validate_document(doc, TuneSpec)
    src = doc.source
    c = Collector()
    net_path, net = _network(spec, src, base)
    check_tasks(spec, net, src, c)
    fixed = _fixed(spec, net, src, c)
    start = _start_values(spec, net, base, src, c)
    try:
        current = net.variable_values({**start, **fixed}) if not c.has_errors else net.variable_values({})
    except SpecError as e:  # pragma: no cover - reported above
        raise SpecError(str(e)) from None
    chosen = _choose(_parameter_entries(spec, src, c), net, fixed, current, src, c)
    check_fitness(spec, net, src, c)
    check_motor_task(spec, base, doc, c)
    if not chosen and not c.has_errors:
        c.add(
            src.diag(
                ("parameters",),
                "no parameter to tune (patterns and 'all' take only variables that declare both min and max)",
            )
        )
    c.raise_if_errors()
    # held at the start file's values
    fixed = {**{k: v for k, v in start.items() if k not in chosen}, **fixed}
    names = [n for n in net.variables if n in chosen]
    lo, hi, x0 = (np.array([chosen[n][k] for n in names]) for k in range(3))
    return TuneProblem(spec, src.file, text, str(net_path), names, lo, hi, x0, fixed, c.warnings, str(base))


def _network(spec: TuneSpec, src, base: Path):
    net_path = Path(spec.network)
    if not net_path.is_absolute():
        net_path = (base / net_path).resolve()
    if not net_path.exists():
        raise SpecError(src.diag(("network",), f"no such network spec: {net_path}"))
    try:
        return net_path, load_network(net_path)
    except SpecError as e:
        raise relocated(e, src, ("network",)) from None


def _start_values(spec: TuneSpec, net, base: Path, src, c: Collector) -> dict[str, float]:
    """``initial.values``: the variable file the run starts from (its values of the network's variables)."""
    if spec.initial.values is None:
        return {}
    p = Path(spec.initial.values)
    p = p if p.is_absolute() else (base / p).resolve()
    try:
        vals = load_variables(p)
    except SpecError as e:
        c.add(src.diag(("initial", "values"), f"cannot read the start values: {e.format()}"))
        return {}
    unknown = [k for k in vals if k not in net.variables]
    for k in unknown[:3]:
        c.add(
            src.diag(
                ("initial", "values"),
                f"{p.name}: the network has no variable '{k}'" + did_you_mean(k, net.variables),
            )
        )
    return {k: v for k, v in vals.items() if k in net.variables}


def _fixed(spec: TuneSpec, net, src, c: Collector) -> dict[str, float]:
    """The fixed overrides (``variables:``) that name a variable of the network."""
    for k in spec.variables:
        if k not in net.variables:
            c.add(
                src.diag(
                    ("variables", k),
                    f"the network has no variable '{k}'" + did_you_mean(k, net.variables),
                    key=True,
                )
            )
    return {k: v for k, v in spec.variables.items() if k in net.variables}


def _parameter_entries(spec: TuneSpec, src, c: Collector) -> list[tuple[tuple, str, Any]]:
    """``parameters:`` as (path, name or pattern, bound) entries."""
    P = spec.parameters
    if isinstance(P, str):
        if P == "all":
            return [(("parameters",), "*", "spec")]
        c.add(
            src.diag(
                ("parameters",),
                f"parameters: expected 'all', a list of variable names or a "
                f"mapping name -> bounds, got '{P}'",
            )
        )
        return []
    if isinstance(P, list):
        return [(("parameters", i), n, "spec") for i, n in enumerate(P)]
    return [(("parameters", n), n, b) for n, b in P.items()]


def _choose(entries, net, fixed, current, src, c: Collector) -> dict[str, tuple]:
    """Name → (lo, hi, start, path) of every tuned variable; an explicit entry wins over a pattern."""
    names_all = list(net.variables)
    chosen: dict[str, tuple[float, float, float, tuple]] = {}
    glob_of: dict[str, bool] = {}
    for path, pat, bound in entries:
        is_glob = any(ch in pat for ch in "*?[")
        matches = [n for n in names_all if fnmatch.fnmatchcase(n, pat)] if is_glob else [pat]
        if not is_glob and pat not in net.variables:
            c.add(
                src.diag(
                    path,
                    f"the network has no variable '{pat}'" + did_you_mean(pat, names_all),
                    key=not isinstance(path[-1], int),
                )
            )
            continue
        if is_glob and not matches:
            c.add(
                src.diag(
                    path,
                    f"no variable of the network matches '{pat}'" + did_you_mean(pat, names_all),
                    key=isinstance(path[-1], str) and path != ("parameters",),
                )
            )
            continue
        for n in matches:
            if n in fixed:
                if not is_glob:
                    c.add(src.diag(path, f"'{n}' is both fixed (variables) and tuned", key=True))
                continue
            if is_glob and glob_of.get(n) is False:
                continue
            r = _bounds(n, bound, net.variables[n], current[n], path, src, c, quiet=is_glob)
            if r is not None:
                chosen[n] = (*r, path)
                glob_of[n] = is_glob
    return chosen


def _bounds(name, bound, var, value, path, src, c: Collector, quiet: bool):
    """(lo, hi, start) of one parameter, or None (reported, or skipped when ``quiet``)."""
    init = None
    bpath = path
    if isinstance(bound, ParamSpec):
        init = bound.init
        bound = bound.bounds
        bpath = path + ("bounds",)
    if isinstance(bound, list):
        if len(bound) != 2:
            c.add(src.diag(bpath, f"bounds of '{name}': expected [lo, hi], got {len(bound)} numbers"))
            return None
        lo, hi = float(bound[0]), float(bound[1])
    elif bound == "spec":
        if var.min is None or var.max is None:
            if not quiet:
                c.add(
                    src.diag(
                        bpath,
                        f"variable '{name}' declares no min/max in the network; give bounds "
                        f"([lo, hi] or ±x %)",
                    )
                )
            return None
        lo, hi = float(var.min), float(var.max)
    else:
        rel = parse_bound(str(bound))
        if rel is None:
            c.add(
                src.diag(
                    bpath,
                    f"bounds of '{name}': expected [lo, hi], 'spec' or a relative range such as "
                    f"'±20 %', got '{bound}'",
                )
            )
            return None
        if value == 0:
            c.add(src.diag(bpath, f"'{name}' is 0: a relative range around it is empty; give [lo, hi]"))
            return None
        a, b = value * (1 - rel), value * (1 + rel)
        lo, hi = min(a, b), max(a, b)
        if var.min is not None:
            lo = max(lo, float(var.min))
        if var.max is not None:
            hi = min(hi, float(var.max))
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo >= hi:
        c.add(src.diag(bpath, f"bounds of '{name}' are empty: [{lo:g}, {hi:g}]"))
        return None
    start = value if init is None else float(init)
    if not lo <= start <= hi:
        where = path + ("init",) if init is not None else bpath
        c.add(
            src.diag(where, f"start value of '{name}' ({start:g}) lies outside its bounds [{lo:g}, {hi:g}]")
        )
        return None
    return lo, hi, start
