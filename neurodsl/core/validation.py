"""Bridge from pydantic validation errors to located diagnostics.

:func:`validate_document` validates a :class:`~neurodsl.core.yamlio.Document` against a pydantic model
and reports each error as ``file:line:col: dotted.path: message`` (with a did-you-mean for
unknown keys).  Used by every spec kind (network, body, tuning), so they all speak alike.
"""

from __future__ import annotations

import math
import typing
from typing import Annotated, Any, ClassVar, TypeVar, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    StrictInt,
    ValidationError,
    WithJsonSchema,
)

from .errors import Diagnostic, SpecError, did_you_mean
from .units import Dim, UnitError, dim_name, in_unit, parse_quantity, parse_unit
from .yamlio import Document

__all__ = [
    "validate_document",
    "pydantic_diagnostics",
    "StrictModel",
    "quantity",
    "not_declared",
    "versioned",
]


class StrictModel(BaseModel):
    """The base of every spec model: unknown keys are errors (with a did-you-mean)."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)
    #: what a file of this model is called in messages (the models of whole files set it)
    file_kind: ClassVar[str] = "a neurodsl file of this kind"


def versioned(versions: tuple[str, ...], what: str):
    """The type of a file's version field (``neurodsl: 1``, ``neurodsl_tune: 1``, ...): a number or
    text that is one of ``versions``; anything else (``lots``, ``2``, ``true``, ``null``, a list) is
    an error naming the versions this release reads."""

    def check(v):
        ok = isinstance(v, (int, float, str)) and not isinstance(v, bool) and str(v).strip() in versions
        if not ok:
            raise ValueError(
                f"unknown {what} version {v!r} (this neurodsl reads version {', '.join(versions)})"
            )
        return v

    schema = {"anyOf": [{"type": "integer"}, {"type": "string"}], "description": f"{what} version"}
    return Annotated[Union[StrictInt, float, str], BeforeValidator(check), WithJsonSchema(schema)]


def quantity(dim: Dim, what: str, unit: str = "", example: str = ""):
    """A float field that takes a bare number (in the field's ``unit``) or a quantity string such
    as ``"0.5 s"``, converted to ``unit`` (:func:`neurodsl.core.units.in_unit`, the parser every
    option shares; no ``unit``: canonical units).  Booleans and non-finite values are refused.  Its
    JSON Schema says "a number or a string", so editors accept the unit strings the loader accepts."""
    if unit and parse_unit(unit)[1] != dim:
        raise ValueError(f"unit '{unit}' is not a {dim_name(dim)}")  # pragma: no cover - a typo here

    def conv(x):
        if x is None:
            return x
        try:
            v = in_unit(x, unit, what) if unit else parse_quantity(x).to(dim, what)
        except UnitError as e:
            raise ValueError(str(e)) from None
        if not math.isfinite(v):
            raise ValueError(f"{what} must be finite, got {x!r}")
        return v

    hint = (
        f"{what}: a number{f' ({unit})' if unit else ''} or a quantity with a unit"
        f"{f' such as {example!r}' if example else ''}"
    )
    schema = {
        "anyOf": [{"type": "number"}, {"type": "string", "pattern": r"^\s*[-+]?[0-9.]"}],
        "description": hint,
    }
    return Annotated[float, BeforeValidator(conv), WithJsonSchema(schema)]


M = TypeVar("M", bound=BaseModel)


def _allowed_keys(model: type[BaseModel], data: Any, loc: tuple) -> list[str]:
    """Field names allowed at the parent of ``loc``, walking the model's annotations by the path."""

    def models_in(tp: Any) -> list:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            return [tp]
        out = []
        for a in typing.get_args(tp) or ():
            out += models_in(a)
        return out

    def containers(tp: Any) -> list:
        """Element annotations of list[...] / dict[str, ...] inside tp."""
        origin = typing.get_origin(tp)
        args = typing.get_args(tp)
        if origin in (list, tuple):
            return [args[0]] if args else []
        if origin is dict:
            return [args[1]] if len(args) == 2 else []
        out = []
        for a in args:
            out += containers(a)
        return out

    cur: list = [model]  # candidate annotations at this level
    for part in loc[:-1]:
        nxt: list = []
        for tp in cur:
            for m in models_in(tp):
                if not isinstance(part, int) and part in m.model_fields:
                    nxt.append(m.model_fields[part].annotation)
            for el in containers(tp):
                nxt.append(el)
        cur = nxt
        if not cur:
            return []
    names: list[str] = []
    for tp in cur:
        for m in models_in(tp):
            names += [f.alias or n for n, f in m.model_fields.items()]
    return names


def _clean_loc(loc: tuple, data: Any, keep_last: bool) -> tuple:
    """Drop pydantic's union-branch tags (``'int'``, ``'function-after[...]'``) from a loc."""
    out: list = []
    cur = data
    for i, part in enumerate(loc):
        if isinstance(part, int):
            if isinstance(cur, list) and 0 <= part < len(cur):
                out.append(part)
                cur = cur[part]
            continue
        if isinstance(cur, dict) and part in cur:
            out.append(part)
            cur = cur[part]
            continue
        if keep_last and i == len(loc) - 1:
            out.append(part)  # a missing field: keep it so the message names it
    return tuple(out)


#: pydantic's error types that say a value is not of one scalar type (one branch of a union)
_SCALAR_TYPES = {
    "int_type",
    "float_type",
    "string_type",
    "int_parsing",
    "float_parsing",
    "bool_type",
    "literal_error",
    "int_from_float",
}


def pydantic_diagnostics(
    err: ValidationError, doc: Document, model: type[BaseModel], prefix: tuple = ()
) -> list[Diagnostic]:
    diags: list[Diagnostic] = []
    seen = set()
    errs = [
        (e, _clean_loc(tuple(e["loc"]), _get(doc.data, prefix), e["type"] in ("missing", "extra_forbidden")))
        for e in err.errors(include_url=False)
    ]
    for e, loc in _merge_type_errors(_drop_union_noise(errs)):
        d = _diagnostic(e, loc, doc, model, prefix)
        k = (d.path, d.message)
        if k not in seen:
            seen.add(k)
            diags.append(d)
    return diags


def _drop_union_noise(errs: list) -> list:
    """A value that failed every branch of a union: keep the errors of the branch that matches its
    shape (a mapping -> the model's errors), drop "should be a valid number/string" noise."""
    locs = [loc for _, loc in errs]
    kept = []
    for e, loc in errs:
        if e["type"] in _SCALAR_TYPES and any(o != loc and o[: len(loc)] == loc for o in locs):
            continue
        if (
            e["type"] in ("dict_type", "model_type", "model_attributes_type")
            and sum(1 for o in locs if o[: len(loc)] == loc) > 1
        ):
            continue
        kept.append((e, loc))
    return kept


def _merge_type_errors(kept: list) -> list:
    """Several type errors at one place (every branch of a union failed): say it once."""
    by_loc: dict = {}
    for e, loc in kept:
        by_loc.setdefault(loc, []).append(e)
    merged = []
    for e, loc in kept:
        group = by_loc[loc]
        typeish = [
            g
            for g in group
            if g["type"] in _SCALAR_TYPES | {"dict_type", "model_type", "model_attributes_type", "list_type"}
        ]
        if typeish and len(typeish) < len(group) and e in typeish:
            continue  # a specific error (e.g. from the model branch) explains this value: keep only it
        if len(typeish) > 1:
            if typeish[0] is e:
                got = type(e.get("input")).__name__
                got = {"str": "text", "dict": "a mapping", "list": "a list", "NoneType": "nothing"}.get(
                    got, got
                )
                takes_text = any(g["type"] in ("string_type",) for g in group)
                what = "a number, a quantity such as '20 pF' or an expression" if takes_text else "a number"
                e = dict(e, type="union_type", msg=f"expected {what}, got {got}")
                merged.append((e, loc))
            elif e not in typeish:
                merged.append((e, loc))
            continue
        merged.append((e, loc))
    return merged


def _diagnostic(e: dict, loc: tuple, doc: Document, model: type[BaseModel], prefix: tuple) -> Diagnostic:
    """One pydantic error as a located diagnostic."""
    path = prefix + loc
    typ = e["type"]
    if typ == "extra_forbidden":
        key = loc[-1] if loc else "?"
        allowed = _allowed_keys(model, doc.data, loc)
        msg = f"unknown key '{key}'" + did_you_mean(str(key), allowed)
        if allowed and not did_you_mean(str(key), allowed):
            msg += f" (allowed: {', '.join(sorted(allowed))})"
        return doc.source.diag(path, msg, key=True)
    if typ == "missing":
        field = loc[-1] if loc else "?"
        d = doc.source.diag(path[:-1], f"missing required key '{field}'")
        return Diagnostic(d.message, d.file, d.line, d.col, tuple(path), d.severity)
    msg = e["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if msg.startswith("Assertion failed, "):
        msg = msg[len("Assertion failed, ") :]
    return doc.source.diag(path, msg)


def _get(data: Any, path: tuple) -> Any:
    cur = data
    for p in path:
        cur = cur[p]
    return cur


def not_declared(file: str, model: type[BaseModel]) -> Diagnostic:
    """The refusal of a file none of whose top-level keys is one of ``model``'s: it may be any file
    (a path in a spec pointed at a password file, say), so not a word of it is quoted."""
    what = getattr(model, "file_kind", "a neurodsl file of this kind")
    shown = ", ".join(f"'{k}:'" for k in list(model.model_fields)[:3])
    return Diagnostic(f"not {what}: none of its top-level keys is one it has ({shown}, ...): not read", file)


def validate_document(doc: Document, model: type[M], prefix: tuple = ()) -> M:
    """Validate ``doc.data`` (or the sub-tree at ``prefix``) as ``model``; raise located errors."""
    data = _get(doc.data, prefix)
    if not isinstance(data, dict):
        raise SpecError(doc.source.diag(prefix, f"expected a mapping, got {type(data).__name__}"))
    if not prefix and data and not set(map(str, data)) & set(model.model_fields):
        raise SpecError(not_declared(doc.file, model))
    try:
        return model.model_validate(data)
    except ValidationError as err:
        raise SpecError(pydantic_diagnostics(err, doc, model, prefix)) from None
