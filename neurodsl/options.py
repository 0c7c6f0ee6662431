"""``KEY=VALUE`` options of the command line (``neurodsl run --opt``, ``neurodsl-body render -p``).

A value is read as JSON when it parses (``9``, ``true``, ``[1.2, 0, 0.4]``, ``"front"``), as a list
of numbers when it is comma-separated numbers (``at=1.2,0,0.4``), and as a string otherwise
(``side=right``).
"""

from __future__ import annotations

import json

from .errors import SpecError

__all__ = ["parse_key_values"]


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
        out[k.strip()] = _value(v.strip())
    return out
