"""Operations on expression trees: free symbols, substitution and simplification.

These are what the resolver and the model builder do with expressions between parsing and
compiling: find the names an expression uses, bind circuit parameters or inline terms by
substitution, and keep the trees small by folding constants.
"""

from __future__ import annotations

import math
from typing import Mapping

from .functions import MATH_FUNCTIONS
from .ir import Bin, BoolOp, Call, Cmp, Expr, IfElse, Num, Sym, Un, children
from .numeric import evaluate

__all__ = ["free_symbols", "substitute", "simplify", "overflowing_constant"]


def free_symbols(e: Expr) -> set[str]:
    """The names ``e`` refers to."""
    if isinstance(e, Sym):
        return {e.name}
    out: set[str] = set()
    for c in children(e):
        out |= free_symbols(c)
    return out


def substitute(e: Expr, mapping: Mapping[str, Expr]) -> Expr:
    """Replace symbols by expressions (used to bind circuit parameters and inline derived terms)."""
    if isinstance(e, Sym):
        return mapping.get(e.name, e)
    if isinstance(e, Num):
        return e
    if isinstance(e, Bin):
        return Bin(e.op, substitute(e.a, mapping), substitute(e.b, mapping))
    if isinstance(e, Cmp):
        return Cmp(e.op, substitute(e.a, mapping), substitute(e.b, mapping))
    if isinstance(e, Un):
        return Un(e.op, substitute(e.a, mapping))
    if isinstance(e, BoolOp):
        return BoolOp(e.op, tuple(substitute(a, mapping) for a in e.args))
    if isinstance(e, IfElse):
        return IfElse(substitute(e.cond, mapping), substitute(e.a, mapping), substitute(e.b, mapping))
    if isinstance(e, Call):
        return Call(e.fn, tuple(substitute(a, mapping) for a in e.args))
    raise TypeError(e)


_BIN_PY = {
    "+": lambda a, b: a + b,
    "-": lambda a, b: a - b,
    "*": lambda a, b: a * b,
    "/": lambda a, b: a / b,
    "**": lambda a, b: a**b,
    "%": lambda a, b: a % b,
}


def overflowing_constant(e: Expr) -> Expr | None:
    """The outermost part of ``e`` that uses no name and is not a finite number (``10**400``,
    ``exp(1000)``, ``1/0``), else None: an equation that holds one is wrong at every state."""
    if not free_symbols(e):
        try:
            v = float(evaluate(e, {}))
        except (ZeroDivisionError, OverflowError, ValueError, TypeError, KeyError):
            v = math.nan
        return None if math.isfinite(v) else e
    for c in children(e):
        bad = overflowing_constant(c)
        if bad is not None:
            return bad
    return None


def simplify(e: Expr) -> Expr:
    """Constant folding and the trivial identities (x*1, x+0, x*0, x**1); keeps the IR small."""
    if isinstance(e, (Num, Sym)):
        return e
    if isinstance(e, Bin):
        return _simplify_bin(e.op, simplify(e.a), simplify(e.b))
    if isinstance(e, Un):
        a = simplify(e.a)
        if e.op == "-":
            if isinstance(a, Num):
                return Num(-a.value)
            if isinstance(a, Un) and a.op == "-":
                return a.a
        return Un(e.op, a)
    if isinstance(e, Cmp):
        return Cmp(e.op, simplify(e.a), simplify(e.b))
    if isinstance(e, BoolOp):
        return BoolOp(e.op, tuple(simplify(x) for x in e.args))
    if isinstance(e, IfElse):
        c, a, b = simplify(e.cond), simplify(e.a), simplify(e.b)
        if a == b:
            return a
        return IfElse(c, a, b)
    if isinstance(e, Call):
        args = tuple(simplify(x) for x in e.args)
        fn = MATH_FUNCTIONS.get(e.fn)
        if fn is not None and all(isinstance(x, Num) for x in args):
            try:
                return Num(float(fn.scalar(*[x.value for x in args])))
            except (ValueError, OverflowError, ZeroDivisionError):
                pass
        return Call(e.fn, args)
    return e


def _simplify_bin(op: str, a: Expr, b: Expr) -> Expr:
    """``a op b`` of simplified operands: folded when both are numbers, identities removed."""
    if isinstance(a, Num) and isinstance(b, Num):
        try:
            r = _BIN_PY[op](a.value, b.value)
            if isinstance(r, complex):
                return Bin(op, a, b)  # not a real number: left for evaluation (gives nan)
            return Num(float(r))
        except (ZeroDivisionError, OverflowError, ValueError):
            return Bin(op, a, b)
    if op == "+":
        if isinstance(a, Num) and a.value == 0:
            return b
        if isinstance(b, Num) and b.value == 0:
            return a
    if op == "-":
        if isinstance(b, Num) and b.value == 0:
            return a
        if isinstance(a, Num) and a.value == 0:
            return simplify(Un("-", b))
    if op == "*":
        if (isinstance(a, Num) and a.value == 0) or (isinstance(b, Num) and b.value == 0):
            return Num(0.0)
        if isinstance(a, Num) and a.value == 1:
            return b
        if isinstance(b, Num) and b.value == 1:
            return a
    if op == "/" and isinstance(b, Num) and b.value == 1:
        return a
    if op == "/" and isinstance(a, Num) and a.value == 0:
        return Num(0.0)
    if op == "**" and isinstance(b, Num):
        if b.value == 1:
            return a
        if b.value == 0:
            return Num(1.0)
    return Bin(op, a, b)
