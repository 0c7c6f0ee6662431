"""Initial states as data: state files, and the top-level ``initial`` section of a network.

A network's starting point is part of a published model (Danner et al. 2017 list 64 numbers).
Written into each population's ``init`` inside a circuit, it becomes per-instance bindings — about
35 numbers per limb.  Instead, a network may say::

    initial:
      file: danner2017_quadruped.state.yaml   # population -> state -> value, relative to this file
      populations:                            # overrides, applied after the file
        LH.RG-F: {V: -52 mV}
        "*.In-F": {V: -60 mV}                 # a shell pattern over population names

A **state file** is YAML with a ``state:`` mapping (``LH.RG-F: {V: -55.92, h: 0.4376}``; numbers
in canonical units, or quantities such as ``-55.92 mV``).  ``neurodsl simulate`` writes one beside
the traces, ``state.yaml``: the final state, which another run can start from.  The order is: the
model's defaults, the population's ``init``, the state file, then ``initial.populations``.  Every
name and value is checked — an unknown population (did-you-mean), a state its model does not have,
a wrong dimension — and located in the file that wrote it.
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import ClassVar, Optional, Union

import numpy as np
from pydantic import Field, StrictFloat, StrictInt
from ruamel.yaml import YAML

from ..core.errors import Collector, SpecError, did_you_mean
from ..core.outputs import write_atomic
from ..core.units import UnitError, dim_name, magnitude_problem, parse_quantity
from ..core.validation import StrictModel, validate_document
from ..core.yamlio import load_yaml
from .ir import Num
from .network import Population, Value, Where
from .schema import InitialSpec
from .values import Scope, finite_quantity, matching_populations, parse_value

__all__ = [
    "StateFile",
    "is_state_file",
    "load_state_file",
    "apply_initial",
    "check_state_values",
    "state_mapping",
    "state_file_text",
    "write_state_file",
    "STATE_FILE",
]

#: the state file a run directory holds: the run's final state (``neurodsl simulate``)
STATE_FILE = "state.yaml"


class StateFile(StrictModel):
    """A state file: population -> state variable -> value (``neurodsl simulate`` writes ``state.yaml``)."""

    file_kind: ClassVar[str] = "a state file"

    description: Optional[str] = None
    network: Optional[str] = Field(None, description="the network the state is of (a name or a path)")
    time_ms: Optional[Union[StrictInt, StrictFloat]] = Field(
        None, description="the time the state was taken at, ms"
    )
    state: dict[str, dict[str, Union[StrictInt, StrictFloat, str]]] = Field(
        description="population -> state variable -> value (canonical number, or a quantity such as '-60 mV')"
    )


def is_state_file(data) -> bool:
    """Whether a loaded document looks like a state file."""
    return isinstance(data, dict) and "state" in data and set(data) <= set(StateFile.model_fields)


def load_state_file(path: str | Path) -> tuple[StateFile, object]:
    """A checked state file and its document (for locating problems); a located error otherwise."""
    p = Path(path)
    doc = load_yaml(p)
    return validate_document(doc, StateFile), doc


def check_state_values(sf: StateFile, doc) -> None:
    """Every value of a state file is a finite number or quantity (located errors otherwise) — what
    can be checked without its network."""
    c = Collector()
    for name, states in sf.state.items():
        for var, raw in states.items():
            try:
                q = parse_quantity(raw)
            except UnitError as e:
                c.add(doc.source.diag(("state", name, var), str(e)))
                continue
            if not math.isfinite(q.value):
                c.add(doc.source.diag(("state", name, var), f"initial value must be finite, got {raw!r}"))
            elif magnitude_problem(q.value):
                c.add(doc.source.diag(("state", name, var), f"initial value: {magnitude_problem(q.value)}"))
    c.raise_if_errors()


def apply_initial(
    spec: InitialSpec, w: Where, populations: dict[str, Population], models: dict, scope: Scope
) -> None:
    """Apply one file's ``initial`` section to the populations: its state file, then its overrides."""
    if spec.file is not None:
        _apply_file(Path(w.file).parent / spec.file, w.child("file"), populations, models, scope)
    for key, states in spec.populations.items():
        kw = w.child("populations", key)
        names = matching_populations(key, populations, kw, scope, "initial state for")
        if not names:
            continue
        for var, raw in states.items():
            vw = kw.child(var)
            v = parse_value(raw, vw, scope, f"initial value of '{var}'")
            for name in names:
                _set(populations[name], var, v, vw, models, scope)


def _apply_file(path: Path, w: Where, populations: dict[str, Population], models: dict, scope: Scope) -> None:
    """The values of one state file, each located in that file."""
    try:
        sf, doc = load_state_file(path)
    except SpecError as e:
        d = e.diagnostics[0]
        if "no such" in d.message:
            scope.report(w, f"state file not found: {path}")
        elif not d.line:  # about the file as a whole (a device, not a state file): where it is named
            scope.report(w, f"{path}: {d.message}")
        else:
            scope.collector.extend(e.diagnostics)
        return
    scope.sources[doc.file] = doc.source
    fw = Where(doc.file, ("state",))
    for name, states in sf.state.items():
        pw = fw.child(name)
        if name not in populations:
            scope.report(
                pw,
                f"state file: no population '{name}' in the network" + did_you_mean(name, populations),
                key=True,
            )
            continue
        for var, raw in states.items():
            vw = pw.child(var)
            _set(populations[name], var, _quantity(raw, vw, scope), vw, models, scope)


def _quantity(raw, w: Where, scope: Scope) -> Optional[Value]:
    """A number or a quantity (a state file holds values, not expressions)."""
    q = finite_quantity(
        raw, w, scope, "initial value", " (a state file holds numbers or quantities such as '-60 mV')"
    )
    return None if q is None else Value(Num(q.value), q.dim)


def _set(pop: Population, var: str, v: Optional[Value], w: Where, models: dict, scope: Scope) -> None:
    """Set one initial value of ``pop`` (``v`` None: already reported): a state of its model, of the
    right dimension."""
    dims = models[pop.model].state_dims
    if var not in dims:
        scope.report(
            w,
            f"{pop.name} (model '{pop.model}') has no state variable '{var}'" + did_you_mean(var, dims),
            key=True,
        )
        return
    if v is None:
        return
    if v.dim is not None and v.dim != dims[var]:
        scope.report(w, f"state '{var}' of {pop.name} is a {dim_name(dims[var])}, got a {dim_name(v.dim)}")
        return
    pop.init[var] = v


def state_mapping(state_names: list[str], y: np.ndarray) -> dict[str, dict[str, float]]:
    """``["LH.RG-F.V", ...]`` and a state vector → ``{"LH.RG-F": {"V": ...}}`` (population names
    may contain dots; a state variable's name does not)."""
    out: dict[str, dict[str, float]] = {}
    for name, v in zip(state_names, np.asarray(y, float)):
        pop, var = name.rsplit(".", 1)
        out.setdefault(pop, {})[var] = float(v)
    return out


def state_file_text(
    state_names: list[str],
    y: np.ndarray,
    network: str = "",
    time_ms: float | None = None,
    description: str = "",
) -> str:
    """The text of a state file (the form :func:`load_state_file` reads and ``initial.file`` takes)."""
    doc = {"description": description or "state of a neurodsl run", "network": network}
    if time_ms is not None:
        doc["time_ms"] = float(time_ms)
    doc["state"] = state_mapping(state_names, y)  # full precision: a run started from it continues exactly
    yaml = YAML()
    yaml.default_flow_style = None
    yaml.width = 4096
    buf = io.StringIO()
    yaml.dump(doc, buf)
    return buf.getvalue()


def write_state_file(
    path: str | Path,
    state_names: list[str],
    y: np.ndarray,
    network: str = "",
    time_ms: float | None = None,
    description: str = "",
) -> Path:
    """Write a state file whole (:func:`state_file_text`)."""
    return write_atomic(path, state_file_text(state_names, y, network, time_ms, description))
