"""Reading a tuning run's records — ``history.csv`` and ``best.yaml`` — checked, with located errors.

What reads a finished tuning (a study's ``tuning:`` records, its resumed stages, the comparison's
figures) reads it here, so that a header-only, cut or garbage ``history.csv`` is refused when the
record is named (``neurodsl validate``, the start of ``compare --study``), not hours later while a
record is written.  A history has the columns :func:`neurodsl.tune.writers._write_history` writes,
one row per generation from 0 in order, each number where it belongs: the generation and the
counts whole and ≥ 0 (at most :data:`~neurodsl.tune.checkpoint.MAX_POPULATION` candidates), the
fitness columns finite or empty, the wall time finite and ≥ 0.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Optional

from ..core.errors import Collector, Diagnostic, SpecError
from ..core.files import read_text_regular
from ..core.yamlio import load_yaml
from ..lang.varfile import load_variables_document
from .checkpoint import MAX_POPULATION

__all__ = ["HISTORY_COLUMNS", "load_history", "load_record", "MAX_HISTORY_BYTES"]

#: the columns of every history (``support`` and ``walking`` too when a support schedule ran)
HISTORY_COLUMNS = ("generation", "best", "mean", "best_so_far", "evaluated", "failed", "wall_s")
#: the largest history read: 100,000 generations of a hundred bytes
MAX_HISTORY_BYTES = 16 * 1024 * 1024
_COUNTS = ("generation", "evaluated", "failed", "walking")
_FITNESS = ("best", "mean", "best_so_far")


def _number(text: str, col: str) -> Optional[float | int]:
    """A cell's value (None for an empty fitness cell); ValueError says what is wrong with it."""
    t = text.strip()
    if col in _FITNESS and t in ("", "nan", "None"):
        return None
    try:
        v = float(t)
    except ValueError:
        raise ValueError(f"expected a number, got '{t}'") from None
    if col in _COUNTS:
        if not (math.isfinite(v) and v == int(v) and 0 <= v <= 10 * MAX_POPULATION):
            raise ValueError(f"expected a whole number ≥ 0, got '{t}'")
        return int(v)
    if not math.isfinite(v) or (col in ("wall_s", "support") and v < 0):
        raise ValueError(
            f"expected a finite number{' ≥ 0' if col in ('wall_s', 'support') else ''}, got '{t}'"
        )
    return v


def load_history(path: str | Path) -> list[dict]:
    """The rows of a ``history.csv``, typed; a :class:`SpecError` locating every problem."""
    p = Path(path)
    text = read_text_regular(p, MAX_HISTORY_BYTES, "a tuning history")
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as e:
        raise SpecError(Diagnostic(f"not a CSV table: {e}", str(p), 1, 1)) from None
    if not rows or not rows[0]:
        raise SpecError(Diagnostic("empty: no header, no generation", str(p), 1, 1))
    head = [h.strip() for h in rows[0]]
    missing = [c for c in HISTORY_COLUMNS if c not in head]
    if missing:
        raise SpecError(
            Diagnostic(
                f"not a tuning history: the header lacks {', '.join(map(repr, missing))} "
                f"(a history's columns: {', '.join(HISTORY_COLUMNS)})",
                str(p),
                1,
                1,
            )
        )
    c, out = Collector(), []
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(head):
            c.add(Diagnostic(f"{len(row)} cells, the header has {len(head)}", str(p), line, 1))
            continue
        rec = {}
        for i, (col, cell) in enumerate(zip(head, row)):
            try:
                rec[col] = _number(cell, col) if col in HISTORY_COLUMNS + ("support", "walking") else cell
            except ValueError as e:
                c.add(Diagnostic(str(e), str(p), line, i + 1, (col,)))
        if "generation" in rec and rec["generation"] != len(out):
            c.add(Diagnostic(f"generation {rec['generation']} where {len(out)} was due", str(p), line, 1))
        out.append(rec)
    c.raise_if_errors()
    return out


def load_record(d: str | Path) -> tuple[dict[str, float], Optional[float], list[dict]]:
    """(values, best fitness, history rows) of a finished tuning folder: ``best.yaml`` a variable
    file with a finite ``fitness``, ``history.csv`` a history with at least one generation; every
    problem at once."""
    d = Path(d)
    c, values, fitness, rows = Collector(), {}, None, []
    try:
        doc = load_yaml(d / "best.yaml")
        values = load_variables_document(doc)
        f = doc.data.get("fitness") if isinstance(doc.data, dict) else None
        if f is not None:
            if isinstance(f, bool) or not isinstance(f, (int, float)) or not math.isfinite(f):
                c.add(doc.source.diag(("fitness",), f"expected a finite number, got {f!r}"))
            else:
                fitness = float(f)
    except SpecError as e:
        c.extend(e.diagnostics)
    try:
        rows = load_history(d / "history.csv")
        if not rows:
            c.add(Diagnostic("no generation: not a finished tuning run", str(d / "history.csv"), 1, 1))
    except SpecError as e:
        c.extend(e.diagnostics)
    c.raise_if_errors()
    return values, fitness, rows
