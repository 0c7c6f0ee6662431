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
from ..core.outputs import LOCK_NAME
from ..core.units import UnitError, in_unit

__all__ = [
    "parse_key_values",
    "parse_sets",
    "parse_opts",
    "echo_json",
    "quantity",
    "fresh_output",
    "FORCE_HELP",
    "seed",
    "workers",
    "seconds",
    "milliseconds",
    "count",
    "nonnegative",
    "MAX_DURATION_S",
    "MAX_NEURAL_NOISE_MV",
]

#: the largest membrane-potential perturbation (std, mV): the whole range a membrane spans
MAX_NEURAL_NOISE_MV = 100.0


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


FORCE_HELP = "write over what the output holds already (refused without it)"


def fresh_output(out: Path | None, force: bool, option: str = "--out", folder: bool = True) -> None:
    """The one overwrite policy of every writing command: an output that holds something already —
    a folder with files in it (its lock file aside), or a file — is refused unless ``--force``; a
    command that continues its own work (``--resume``) does not call this.  ``folder``: the output
    is a folder (a file there is refused, also with ``--force``), else a file (a folder is refused)."""
    if out is None:
        return
    out = Path(out)
    if folder and out.exists() and not out.is_dir():
        raise SpecError(
            f"{option} {out}: exists and is a file, not a directory; choose another output directory"
        )
    if not folder and out.is_dir():
        raise SpecError(f"{option} {out}: is a directory; give the name of the file to write")
    if force:
        return
    if out.is_dir():
        held = sorted(p.name for p in out.iterdir() if p.name != LOCK_NAME)
        if held:
            shown = ", ".join(held[:4]) + (f" and {len(held) - 4} more" if len(held) > 4 else "")
            raise SpecError(
                f"{option} {out}: holds {len(held)} file{'s' * (len(held) > 1)} already ({shown}); "
                "give --force to write over them, or choose another output"
            )
    elif out.exists():
        raise SpecError(f"{option} {out}: exists already; give --force to replace it, or choose another name")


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


def quantity(text, option: str, unit: str) -> float | None:
    """A command-line number in ``unit`` (the unit its help names) — bare (``2``) or with a unit of
    its own (``"2 s"``, ``"500 ms"``, ``"5 deg"``): :func:`neurodsl.core.units.in_unit`, the one
    parser of every option and spec field; finite."""
    if text is None:
        return None
    try:
        value = in_unit(str(text).strip(), unit, option)
    except UnitError as e:
        if "dimension" in str(e) or "unit '" in str(e):  # a unit of another kind, or a misspelt one
            raise SpecError(str(e) if str(e).startswith(option) else f"{option}: {e}") from None
        raise SpecError(
            f"{option}: expected a number in {unit} or with a unit (such as '2 {unit}'), got '{text}'"
        ) from None
    if not math.isfinite(value):
        raise SpecError(f"{option}: must be a finite number, got '{text}'")
    return value


def seconds(
    text, option: str = "--duration", maximum: float = MAX_DURATION_S, allow_zero: bool = False
) -> float | None:
    """A positive time in seconds: ``10``, ``"2 s"``, ``"500 ms"``, at most ``maximum``."""
    v = quantity(text, option, "s")
    if v is None:
        return None
    if v < 0 or (v == 0 and not allow_zero):
        raise SpecError(f"{option}: must be {'≥' if allow_zero else '>'} 0 s, got '{text}'")
    if v > maximum:
        raise SpecError(f"{option}: {v:g} s is more than the {maximum:g} s a run may take")
    return v


def milliseconds(text, option: str) -> float | None:
    """A positive time in ms: ``0.5``, ``"0.5 ms"``, ``"1e-4 s"``."""
    v = quantity(text, option, "ms")
    if v is not None and v <= 0:
        raise SpecError(f"{option}: must be > 0 ms, got '{text}'")
    return v


def count(value, option: str, minimum: int = 1, maximum: int | None = None) -> int | None:
    """A whole number from ``minimum`` to ``maximum``."""
    if value is None:
        return None
    if value < minimum or (maximum is not None and value > maximum):
        bound = f"{minimum} to {maximum:,}" if maximum is not None else f"≥ {minimum}"
        raise SpecError(f"{option}: must be {bound}, got {value}")
    return int(value)


#: the most worker processes a command starts
MAX_WORKERS = 1024
#: seeds are what numpy's SeedSequence takes: whole numbers from 0 to 2^63 - 1
MAX_SEED = 2**63 - 1


def seed(value, option: str = "--seed") -> int | None:
    """A random seed (a whole number ≥ 0)."""
    return count(value, option, 0, MAX_SEED)


def workers(value, option: str = "--workers") -> int | None:
    """A number of worker processes (1 to :data:`MAX_WORKERS`)."""
    return count(value, option, 1, MAX_WORKERS)


def nonnegative(text, option: str, unit: str = "", maximum: float | None = None) -> float:
    """A finite number ≥ 0 in ``unit`` (a noise amplitude, say; at most ``maximum``)."""
    v = quantity(text, option, unit) if unit else _plain_number(text, option)
    if v is None or v < 0 or (maximum is not None and v > maximum):
        rng = f"0 to {maximum:g}" if maximum is not None else "≥ 0"
        raise SpecError(f"{option}: must be a finite number {rng}{' ' + unit if unit else ''}, got {text}")
    return float(v)


def _plain_number(text, option: str) -> float | None:
    """A dimensionless command-line number (finite)."""
    if text is None:
        return None
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise SpecError(f"{option}: '{text}' is not a number") from None
    if not math.isfinite(v):
        raise SpecError(f"{option}: must be a finite number, got '{text}'")
    return v
