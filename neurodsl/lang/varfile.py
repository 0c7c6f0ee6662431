"""Variable files: a set of values for a network's named variables, kept beside the network.

A network spec holds one value per variable; a study often has several sets (the paper's CPG has
the suspended stage's and the ground stage's).  A variable file is YAML, either a ``variables:``
mapping (the ``best.yaml`` a tuning run writes, with its ``fitness`` and ``generation``) or a bare
mapping of name to number::

    # networks/habu2019_cat.suspended.yaml
    variables:
      w_Ia: 0.0
      w_load: 0.0

Use it with ``neurodsl run SPEC --variables FILE`` (``--set NAME=VALUE`` still overrides single
values) or ``ClosedLoop(spec, variables=load_variables(FILE))``.  Every value must be a finite
number; problems are located (``file.yaml:line:col: variables.w_Ia: ...``).  Unknown names are
reported by the network with a did-you-mean when the values are applied.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, ClassVar, Optional, Union

from pydantic import AfterValidator, Field, StrictFloat, StrictInt

from ..core.errors import Collector, SpecError
from ..core.units import MAX_MAGNITUDE, magnitude_problem
from ..core.validation import StrictModel, not_declared, validate_document
from ..core.yamlio import Document, load_yaml

__all__ = ["VariableFile", "load_variables", "load_variables_document", "is_variable_file"]

Number = Union[StrictInt, StrictFloat]
#: what a variable's name looks like (a key of the bare form of a variable file)
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*$")


def _finite(x: float) -> float:
    if not math.isfinite(x):
        raise ValueError(f"must be a finite number, got {x}")
    if abs(x) > MAX_MAGNITUDE:
        raise ValueError(magnitude_problem(x))
    return x


FiniteNumber = Annotated[Number, AfterValidator(_finite)]


class VariableFile(StrictModel):
    """A variable file in its ``variables:`` form (also what ``neurodsl tune`` writes as best.yaml)."""

    file_kind: ClassVar[str] = "a variable file"

    description: Optional[str] = None
    variables: dict[str, FiniteNumber] = Field(description="variable name -> value (a finite number)")
    fitness: Optional[Number] = Field(
        None, description="written by neurodsl tune: the fitness of these values"
    )
    generation: Optional[StrictInt] = Field(
        None, description="written by neurodsl tune: the generation they are from"
    )
    network: Optional[str] = Field(
        None,
        description="written by neurodsl tune: the network spec these values are "
        "for, as records name files (neurodsl.core.paths.record_path)",
    )


def is_variable_file(data) -> bool:
    """Whether a loaded document looks like a variable file (either form)."""
    if not isinstance(data, dict) or not data:
        return False
    if "variables" in data:
        return set(data) <= set(VariableFile.model_fields)
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data.values())


def load_variables_document(doc: Document) -> dict[str, float]:
    """Name → value from a loaded variable file; a located :class:`SpecError` for any bad entry."""
    data = doc.data
    if isinstance(data, dict) and "variables" in data:
        return {k: float(v) for k, v in validate_document(doc, VariableFile).variables.items()}
    if not isinstance(data, dict) or not data:
        raise SpecError(
            doc.source.diag(
                (),
                "a variable file is a mapping of variable names to numbers (or has a 'variables:' mapping)",
            )
        )
    if not all(_NAME.match(str(k)) for k in data):  # not names: any file (not a word of it quoted)
        raise SpecError(not_declared(doc.file, VariableFile))
    c = Collector()
    out = {}
    for k, v in data.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            c.add(doc.source.diag((k,), f"expected a finite number, got {v!r}"))
            continue
        if abs(v) > MAX_MAGNITUDE:
            c.add(doc.source.diag((k,), magnitude_problem(v)))
            continue
        out[str(k)] = float(v)
    c.raise_if_errors()
    return out


def load_variables(path: str | Path) -> dict[str, float]:
    """Name → value from a variable file (or a tuning directory: its ``best.yaml``)."""
    p = Path(path)
    if p.is_dir():
        p = p / "best.yaml"
    if not p.exists():
        raise SpecError(f"{p}: no such variable file")
    return load_variables_document(load_yaml(p))
