"""Bridge from pydantic validation errors to located diagnostics.

:func:`validate_document` validates a :class:`~neurodsl.yamlio.Document` against a pydantic model
and reports each error as ``file:line:col: dotted.path: message`` (with a did-you-mean for
unknown keys).  Used by every spec kind (network, body, tuning), so they all speak alike.
"""

from __future__ import annotations

from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from .errors import Diagnostic, SpecError, did_you_mean
from .yamlio import Document

__all__ = ["validate_document", "pydantic_diagnostics"]

M = TypeVar("M", bound=BaseModel)


def _allowed_keys(model: type[BaseModel], data: Any, loc: tuple) -> list[str]:
    """Field names (and aliases) allowed at the parent of ``loc``, walking the model by the path."""
    cur: Any = model
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        if isinstance(cur, type) and issubclass(cur, BaseModel):
            f = cur.model_fields.get(part)
            if f is None:
                # maybe a dict value (name → model)
                return []
            cur = _inner_model(f.annotation)
        else:
            return []
    if isinstance(cur, type) and issubclass(cur, BaseModel):
        names = []
        for n, f in cur.model_fields.items():
            names.append(f.alias or n)
        return names
    return []


def _inner_model(tp: Any) -> Any:
    """The BaseModel class inside ``Optional[X]``, ``list[X]``, ``dict[str, X]`` annotations."""
    import typing

    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return tp
    for a in typing.get_args(tp) or ():
        m = _inner_model(a)
        if m is not None:
            return m
    return None


def _clean_loc(loc: tuple, data: Any) -> tuple:
    """Drop pydantic's union-branch tags (``'function-after[...]'``, model names) from a loc."""
    out: list = []
    cur = data
    for part in loc:
        if isinstance(part, int):
            if isinstance(cur, list) and 0 <= part < len(cur):
                out.append(part)
                cur = cur[part]
            continue
        if isinstance(cur, dict) and part in cur:
            out.append(part)
            cur = cur[part]
            continue
        # not a real key in the data: a union/tag label or a missing field name
        if isinstance(cur, dict) and not any(ch in part for ch in "[]()") and part[:1].islower():
            out.append(part)  # a missing field: keep it so the message names it
            cur = None
    return tuple(out)


def pydantic_diagnostics(err: ValidationError, doc: Document, model: type[BaseModel],
                         prefix: tuple = ()) -> list[Diagnostic]:
    diags: list[Diagnostic] = []
    seen = set()
    for e in err.errors(include_url=False):
        loc = _clean_loc(tuple(e["loc"]), _get(doc.data, prefix))
        path = prefix + loc
        typ = e["type"]
        if typ == "extra_forbidden":
            key = loc[-1] if loc else "?"
            allowed = _allowed_keys(model, doc.data, loc)
            msg = f"unknown key '{key}'" + did_you_mean(str(key), allowed)
            if allowed and not did_you_mean(str(key), allowed):
                msg += f" (allowed: {', '.join(sorted(allowed))})"
            d = doc.source.diag(path, msg, key=True)
        elif typ == "missing":
            field = loc[-1] if loc else "?"
            d = doc.source.diag(path[:-1], f"missing required key '{field}'")
            d = Diagnostic(d.message, d.file, d.line, d.col, tuple(path), d.severity)
        else:
            msg = e["msg"]
            if msg.startswith("Value error, "):
                msg = msg[len("Value error, "):]
            if msg.startswith("Assertion failed, "):
                msg = msg[len("Assertion failed, "):]
            d = doc.source.diag(path, msg)
        k = (d.path, d.message)
        if k not in seen:
            seen.add(k)
            diags.append(d)
    return diags


def _get(data: Any, path: tuple) -> Any:
    cur = data
    for p in path:
        cur = cur[p]
    return cur


def validate_document(doc: Document, model: type[M], prefix: tuple = ()) -> M:
    """Validate ``doc.data`` (or the sub-tree at ``prefix``) as ``model``; raise located errors."""
    data = _get(doc.data, prefix)
    if not isinstance(data, dict):
        raise SpecError(doc.source.diag(prefix, f"expected a mapping, got {type(data).__name__}"))
    try:
        return model.model_validate(data)
    except ValidationError as err:
        raise SpecError(pydantic_diagnostics(err, doc, model, prefix)) from None
