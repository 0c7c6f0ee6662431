"""A tuning run's result applied: the network its ``best.yaml`` is for, and a copy of a network
spec with the tuned values written in."""

from __future__ import annotations

import io
import os
from pathlib import Path

from ruamel.yaml import YAML

from ..core.errors import SpecError, did_you_mean
from ..core.files import read_text_regular
from ..core.outputs import ensure_dir, write_atomic
from ..core.paths import resolve_record_path
from ..core.validation import not_declared
from ..core.yamlio import MAX_BYTES, load_yaml, load_yaml_text
from ..lang.loader import NETWORK_KEYS, map_include_files
from ..lang.schema import NetworkSpec
from ..lang.varfile import load_variables
from .checkpoint import CHECKPOINT, load_checkpoint
from .records import load_record

__all__ = ["apply_to_spec", "best_network"]


def _values(values) -> dict[str, float]:
    """The values to write: a tuning folder's (its records checked as one finished run's:
    :func:`~neurodsl.tune.records.load_record`), a variable file's, or a mapping."""
    if isinstance(values, (str, Path)) and Path(values).is_dir():
        return load_record(values)[0]
    if isinstance(values, (str, Path)):
        return load_variables(values)
    return {str(k): float(v) for k, v in dict(values).items()}


def best_network(run_dir: str | Path) -> Path:
    """The network spec a tuning directory's ``best.yaml`` is for (its ``network:``, a record path;
    for runs before it was written, the checkpoint's); a :class:`SpecError` if neither says."""
    d = Path(run_dir)
    best = d / "best.yaml" if d.is_dir() else d
    if not best.is_file():
        raise SpecError(f"{d}: no best.yaml (not a finished tuning directory)")
    data = load_yaml(best).data
    name = data.get("network") if isinstance(data, dict) else None
    if name is None and (best.parent / CHECKPOINT).is_file():
        name = load_checkpoint(best.parent)["network_path"]
    if not name:
        raise SpecError(f"{best}: does not name its network; give it with --network SPEC")
    p = resolve_record_path(str(name), best.parent)
    if not p.is_file():
        raise SpecError(f"{best}: its network {name} is not here ({p}); give it with --network SPEC")
    return p


def apply_to_spec(spec: str | Path, values, out: str | Path) -> Path:
    """Write a copy of network ``spec`` to ``out`` with ``values`` (a mapping, a ``best.yaml`` or a
    tuning directory) as its variables' values; comments are kept, relative ``include`` and
    ``body.spec`` paths are rewritten for the new location.  Returns ``out``."""
    src, dst = Path(spec), Path(out)
    vals = _values(values)
    # a network file, read as every spec is (a regular file within the size limit, checked by the
    # safe loader: a device, a FIFO, a password file are refused), then round-tripped for the copy
    text = read_text_regular(src, MAX_BYTES, "a network spec")
    checked = load_yaml_text(text, str(src)).data
    if not isinstance(checked, dict) or not set(map(str, checked)) & set(NETWORK_KEYS):
        raise SpecError(not_declared(str(src), NetworkSpec))
    y = YAML(typ="rt")
    y.preserve_quotes = True
    y.width = 4096  # keep the file's lines as they are (ruamel wraps at 80 by default)
    doc = y.load(text)
    var = doc.get("variables") or {}
    missing = [k for k in vals if k not in var]
    if missing:
        raise SpecError(
            f"{src}: no variable '{missing[0]}' in this file's own 'variables'"
            + did_you_mean(missing[0], list(var))
            + " (a variable of an included file cannot be overridden in a copy: run the spec with "
            "'--variables BEST.yaml' instead)"
        )
    for k, v in vals.items():
        if hasattr(var[k], "keys"):
            var[k]["value"] = float(v)
        else:
            var[k] = float(v)

    def rel(p: str) -> str:
        if os.path.isabs(p):
            return p
        return os.path.relpath((src.resolve().parent / p).resolve(), dst.resolve().parent)

    if doc.get("include") is not None:
        doc["include"] = map_include_files(doc["include"], rel)
    body = doc.get("body")
    if body is not None and hasattr(body, "keys") and body.get("spec"):
        body["spec"] = rel(body["spec"])
    ensure_dir(dst.parent)
    buf = io.StringIO()
    y.dump(doc, buf)
    write_atomic(dst, buf.getvalue().encode())
    return dst
