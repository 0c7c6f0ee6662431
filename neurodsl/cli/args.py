"""``KEY=VALUE`` options of the command line (``neurodsl run --opt``, ``neurodsl-body render -p``).

A value is read as JSON when it parses (``9``, ``true``, ``[1.2, 0, 0.4]``, ``"front"``), as a list
of numbers when it is comma-separated numbers (``at=1.2,0,0.4``), and as a string otherwise
(``side=right``).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import List, Optional

import typer

from ..core.errors import SpecError
from ..core.integrators import MAX_DURATION_S  # the longest run a command accepts

__all__ = [
    "parse_key_values",
    "parse_sets",
    "parse_opts",
    "echo_json",
    "seconds",
    "milliseconds",
    "count",
    "nonnegative",
    "MAX_DURATION_S",
]


def echo_json(obj) -> None:
    typer.echo(json.dumps(obj, indent=2, default=str))


def _value(text: str):
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        pass
    try:  # numbers JSON does not take: .5, 5., +3
        return float(text)
    except ValueError:
        pass
    if "," in text:
        try:
            return [float(p) for p in text.split(",")]
        except ValueError:
            pass
    return text.strip()


def parse_key_values(items, option: str = "--opt") -> dict:
    """``["angle=9", "at=1,0,0.4"]`` → ``{"angle": 9, "at": [1.0, 0.0, 0.4]}``."""
    out = {}
    for it in items or []:
        if "=" not in it:
            raise SpecError(f"{option} expects KEY=VALUE, got '{it}'")
        k, v = it.split("=", 1)
        if not k.strip():
            raise SpecError(f"{option} expects KEY=VALUE, got '{it}'")
        val = _value(v.strip())
        nums = val if isinstance(val, list) else [val]
        if any(isinstance(x, float) and not math.isfinite(x) for x in nums):
            raise SpecError(f"{option} {k.strip()}: must be finite, got '{v.strip()}'")
        out[k.strip()] = val
    return out


def parse_sets(sets: Optional[List[str]], variables_file: Optional[Path] = None) -> dict:
    """Values from ``--variables FILE`` (if given), then ``--set NAME=VALUE`` on top."""
    from ..lang.varfile import load_variables

    out = load_variables(variables_file) if variables_file is not None else {}
    for s in sets or []:
        if "=" not in s:
            raise SpecError(f"--set expects NAME=VALUE, got '{s}'")
        k, v = s.split("=", 1)
        try:
            out[k.strip()] = float(v)
        except ValueError:
            raise SpecError(f"--set {k}: '{v}' is not a number") from None
        if not math.isfinite(out[k.strip()]):
            raise SpecError(f"--set {k}: must be a finite number, got '{v}'")
    return out


def parse_opts(opts: Optional[List[str]]) -> dict:
    return parse_key_values(opts, "--opt")


def _quantity(text, option: str, dim, scale: float, unit: str) -> float:
    """A command-line number in ``unit`` (bare) or with its own unit ("2 s", "500 ms")."""
    from ..core.units import UnitError, parse_quantity

    if text is None:
        return None
    try:
        q = parse_quantity(str(text).strip())
        value = q.value if q.dim is None else q.to(dim, option) * scale
    except UnitError as e:
        raise SpecError(f"{option}: {e}") from None
    if not math.isfinite(value):
        raise SpecError(f"{option}: must be a finite number, got '{text}'")
    return value


def seconds(
    text, option: str = "--duration", maximum: float = MAX_DURATION_S, allow_zero: bool = False
) -> float | None:
    """A positive time in seconds: ``10``, ``"2 s"``, ``"500 ms"``, at most ``maximum``."""
    from ..core.units import TIME

    v = _quantity(text, option, TIME, 1e-3, "s")
    if v is None:
        return None
    if v < 0 or (v == 0 and not allow_zero):
        raise SpecError(f"{option}: must be {'≥' if allow_zero else '>'} 0 s, got '{text}'")
    if v > maximum:
        raise SpecError(f"{option}: {v:g} s is more than the {maximum:g} s a run may take")
    return v


def milliseconds(text, option: str) -> float | None:
    """A positive time in ms: ``0.5``, ``"0.5 ms"``, ``"1e-4 s"``."""
    from ..core.units import TIME

    v = _quantity(text, option, TIME, 1.0, "ms")
    if v is not None and v <= 0:
        raise SpecError(f"{option}: must be > 0 ms, got '{text}'")
    return v


def count(value, option: str, minimum: int = 1) -> int | None:
    """A whole number ≥ ``minimum``."""
    if value is None:
        return None
    if value < minimum:
        raise SpecError(f"{option}: must be ≥ {minimum}, got {value}")
    return int(value)


def nonnegative(value, option: str, unit: str = "") -> float:
    """A finite number ≥ 0 (a noise amplitude, say)."""
    if value is None or not math.isfinite(value) or value < 0:
        raise SpecError(f"{option}: must be a finite number ≥ 0{' ' + unit if unit else ''}, got {value}")
    return float(value)
