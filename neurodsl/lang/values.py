"""Values in a network spec: numbers, quantities, expressions of named variables, times, signals.

Every value a spec writes goes through :func:`parse_value` with the :class:`Scope` of the load it
belongs to: the names it may use, the dimensions of the variables written with a unit, the circuit
parameters bound in the instance being expanded, and where problems are reported.  Nothing here is
module state, so two networks loaded at once (two threads, or a load inside a load) cannot mix
their variables' units.
"""

from __future__ import annotations

import fnmatch
import math
import re
from dataclasses import dataclass, field, replace
from typing import Any, Optional

from ..core.errors import Collector, did_you_mean
from ..core.units import MAX_MAGNITUDE, TIME, Dim, UnitError, magnitude_problem, parse_quantity, parse_unit
from ..core.yamlio import SourceMap
from .algebra import free_symbols, substitute
from .dims import FLEX, infer_dim
from .expr import parse_expr
from .ir import Expr, ExprError, Num, Sym
from .network import Signal, Value, Variable, Where
from .schema import SignalSpec

__all__ = [
    "Scope",
    "CircuitContext",
    "parse_value",
    "unknown_name",
    "time_ms",
    "template",
    "fill_template",
    "parse_signal",
    "check_variable_cycles",
    "is_name_only",
    "matching_populations",
    "finite_quantity",
]


@dataclass(frozen=True)
class CircuitContext:
    """The circuit instance whose values are being parsed, for messages that say what to fix.

    ``declared``: the circuit's parameters; ``bound``: the names any instance of the circuit binds
    (declared or not); ``missing``: required parameters this instance does not bind (reported at
    the instance, so their uses inside the circuit are not reported again)."""

    instance: str
    circuit: str
    declared: frozenset = frozenset()
    bound: frozenset = frozenset()
    missing: frozenset = frozenset()


@dataclass
class Scope:
    """What a value may refer to while one network is resolved, and where its problems go.

    ``names`` are the named variables a value may use; ``dims`` the dimension of each variable
    written with a unit (filled as the variables are parsed, shared by every scope derived from
    this one); ``params`` the circuit parameters of the instance being expanded, substituted into
    the values written inside the circuit, and ``circuit`` that instance; ``reported`` the
    population names already reported as missing (shared), so that one mistake is said once.
    """

    sources: dict[str, SourceMap]
    collector: Collector
    names: set[str] = field(default_factory=set)
    dims: dict[str, Dim] = field(default_factory=dict)
    params: dict[str, Value] = field(default_factory=dict)
    circuit: Optional[CircuitContext] = None
    reported: set[str] = field(default_factory=set)

    def report(self, where: Where, message: str, severity: str = "error", key: bool = False) -> None:
        """Collect a problem located at ``where``."""
        self.collector.add(where.diag(self.sources, message, severity=severity, key=key))

    def with_params(self, params: dict[str, Value], circuit: Optional[CircuitContext] = None) -> Scope:
        """This scope inside a circuit instance whose parameters are ``params``."""
        return replace(self, params=params, circuit=circuit)

    def without(self, name: str) -> Scope:
        """This scope without the variable ``name`` (a variable's value cannot use itself)."""
        return replace(self, names=self.names - {name})


_UNIT_IN_EXPR = re.compile(r"(\d|\))\s+([A-Za-zµ][A-Za-z0-9µ/^*]*)")
_NUMBER_THEN_WORD = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s+[A-Za-zµ%]")

_UNIT_HINT = (
    "expressions cannot contain units: give the quantity its own variable (e.g. variables: "
    "{C0: 10 pF}) and use its name, or write the number in canonical units (ms, mV, pF, nS, pA)"
)


def _units_inside(raw: str, allowed) -> bool:
    """True when an expression string contains 'number unit' pieces such as '10 pF'."""
    for m in _UNIT_IN_EXPR.finditer(raw):
        tok = re.split(r"[\s*/^]", m.group(2))[0]
        if tok and tok not in allowed:
            try:
                parse_unit(tok)
                return True
            except UnitError:
                pass
    return False


def parse_value(raw: Any, where: Where, scope: Scope, what: str = "value") -> Optional[Value]:
    """Number, quantity ('20 pF') or expression over the scope's names; circuit parameters substituted.

    Problems are reported to the scope (and ``None`` returned); ``what`` names the value in them.
    """
    if isinstance(raw, bool):
        scope.report(where, f"expected a number or an expression, got {raw!r}")
        return None
    if isinstance(raw, (int, float)):
        try:
            return Value(Num(float(raw)))
        except OverflowError:
            scope.report(where, "number too large for a double-precision float")
            return None
    if isinstance(raw, str):
        return _parse_text(raw, where, scope, what)
    scope.report(
        where, f"expected a number, a quantity such as '20 pF' or an expression, got {type(raw).__name__}"
    )
    return None


def _parse_text(raw: str, where: Where, scope: Scope, what: str) -> Optional[Value]:
    known = set(scope.names) | set(scope.params)
    try:
        q = parse_quantity(raw)
        return Value(Num(q.value), q.dim)
    except UnitError as ue:
        number_like = _NUMBER_THEN_WORD.match(raw) or (
            re.match(r"^\s*[-+]?(\d|\.\d)", raw) and not re.search(r"[*/+()]|\s-", raw.strip()[1:])
        )
        if number_like:
            names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", raw))
            # '1.6 nS * k': a unit inside an expression
            scope.report(where, _UNIT_HINT if names & known else str(ue))
            return None
    try:
        e = parse_expr(raw)
    except ExprError as ex:
        scope.report(where, _UNIT_HINT if _units_inside(raw, known) else str(ex))
        return None
    bad = False
    for s in sorted(free_symbols(e)):
        if s not in scope.names and s not in scope.params:
            bad = True
            if scope.circuit is None or s not in scope.circuit.missing:  # else: said at the instance
                scope.report(where, unknown_name(s, what, scope, known))
    if bad:
        return None
    return _bind(e, where, scope)


def unknown_name(s: str, what: str, scope: Scope, known) -> str:
    """The message for a name that is neither a variable nor a circuit parameter: inside a circuit
    whose instances bind the name although the circuit does not declare it, the fix is to declare
    it (not a similar name)."""
    ctx = scope.circuit
    if ctx is not None and s in ctx.bound and s not in ctx.declared:
        return (
            f"unknown name '{s}' in {what}: circuit '{ctx.circuit}' does not declare the parameter "
            f"'{s}' that its instances bind; add it to circuits.{ctx.circuit}.parameters "
            "(with a default, or null if every instance must bind it)"
        )
    if ctx is not None:  # say where names come from inside a circuit: the fix may be to declare one
        return (
            f"unknown name '{s}' in {what} (neither a variable of the network nor a parameter of circuit "
            f"'{ctx.circuit}')" + did_you_mean(s, known)
        )
    return f"unknown name '{s}' in {what}" + did_you_mean(s, known)


def _bind(e: Expr, where: Where, scope: Scope) -> Optional[Value]:
    """The circuit parameters substituted into ``e``, and its dimension when its variables have one."""
    syms = free_symbols(e)
    if scope.params:
        if len(syms) == 1 and isinstance(e, Sym) and next(iter(syms)) in scope.params:
            return scope.params[next(iter(syms))]
        e = substitute(e, {k: v.expr for k, v in scope.params.items() if k in syms})
    if isinstance(e, Sym) and e.name in scope.dims:
        return Value(e, scope.dims[e.name])  # a named variable written with a unit keeps its dimension
    if syms and all(x in scope.dims for x in syms):
        # an expression of unit-carrying variables has a dimension too ('2 * t2' is a time)
        try:
            d = infer_dim(e, scope.dims)
        except ExprError as ex:
            scope.report(where, str(ex))
            return None
        return Value(e, None if d is FLEX else d)
    return Value(e)


def time_ms(raw: Any, where: Where, scope: Scope, what: str = "time") -> Optional[float]:
    """A time in milliseconds (a number is already in ms); problems reported to the scope."""
    try:
        q = parse_quantity(raw)
        return q.to(TIME, what)
    except UnitError as e:
        scope.report(where, str(e))
        return None


_TEMPLATE = re.compile(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}")


def fill_template(text: str, binds: dict[str, str]) -> str:
    """``text`` with each ``${name}`` of ``binds`` replaced; unknown ones are left as they are."""
    return _TEMPLATE.sub(lambda m: binds.get(m.group(1), m.group(0)), text)


def template(text: str, binds: dict[str, str], where: Where, scope: Scope) -> str:
    """``text`` with ``${name}`` replaced by the circuit parameter's text; unknown names reported."""

    def rep(m):
        k = m.group(1)
        if k not in binds:
            if scope.circuit is None or k not in scope.circuit.missing:  # else: said at the instance
                scope.report(where, f"unknown circuit parameter '${{{k}}}'" + did_you_mean(k, binds))
            return m.group(0)
        return binds[k]

    return _TEMPLATE.sub(rep, text)


def is_name_only(s: str) -> bool:
    """True for a bare word such as ``L`` or ``hip-left`` (a text circuit parameter)."""
    return bool(re.match(r"^[A-Za-z_][A-Za-z0-9_\-]*$", s.strip()))


def parse_signal(raw, w: Where, scope: Scope) -> Optional[Signal]:
    """A drive's signal: a value, or a value with a ramp or with steps in increasing time."""
    if not isinstance(raw, SignalSpec):
        v = parse_value(raw, w, scope, "drive signal")
        return Signal(v.expr) if v else None
    v = parse_value(raw.value, w.child("value"), scope, "signal value")
    if v is None:
        return None
    sig = Signal(v.expr)
    if raw.ramp is not None:
        rw = w.child("ramp")
        t0 = time_ms(raw.ramp.start, rw.child("start"), scope)
        t1 = time_ms(raw.ramp.end, rw.child("end"), scope)
        to = parse_value(raw.ramp.to, rw.child("to"), scope, "ramp end value")
        if t0 is None or t1 is None or to is None:
            return None
        if t1 <= t0:
            scope.report(rw.child("end"), "ramp 'end' must come after 'start'")
            return None
        sig.ramp = (t0, t1, to.expr)
    last = -float("inf")
    for i, st in enumerate(raw.steps):
        sw = w.child("steps", i)
        t = time_ms(st.at, sw.child("at"), scope)
        val = parse_value(st.value, sw.child("value"), scope, "step value")
        if t is None or val is None:
            return None
        if t <= last:
            scope.report(sw.child("at"), "steps must be in increasing time order")
            return None
        last = t
        sig.steps.append((t, val.expr))
    return sig


def check_variable_cycles(variables: dict[str, Variable], scope: Scope) -> None:
    """Report variables whose values depend on each other in a cycle (one report per cycle)."""
    mark: dict[str, int] = {}

    def visit(n, stack):
        if mark.get(n) == 2:
            return False
        if mark.get(n) == 1:
            scope.report(
                variables[n].where, "variables depend on each other in a cycle: " + " -> ".join((*stack, n))
            )
            return True
        mark[n] = 1
        for s in sorted(free_symbols(variables[n].expr)):
            if s in variables and visit(s, (*stack, n)):
                mark[n] = 2
                return True
        mark[n] = 2
        return False

    for n in list(variables):
        visit(n, ())


def matching_populations(key: str, populations, w: Where, scope: Scope, what: str) -> list[str]:
    """The populations a name or a shell pattern (``*.RG-F``) names; none is reported at ``w`` as
    "``what`` 'key': ..." with a did-you-mean for a name."""
    pattern = any(c in key for c in "*?[")
    names = (
        [n for n in populations if fnmatch.fnmatchcase(n, key)] if pattern else [key] * (key in populations)
    )
    if not names:
        scope.report(
            w,
            f"{what} '{key}': "
            + (
                "the pattern matches no population"
                if pattern
                else "no such population" + did_you_mean(key, populations)
            ),
            key=True,
        )
    return names


def finite_quantity(raw, w: Where, scope: Scope, what: str, hint: str = ""):
    """A number or a quantity (no expression), finite: a :class:`~neurodsl.core.units.Quantity`,
    or None (reported at ``w``)."""
    try:
        q = parse_quantity(raw)
    except UnitError as e:
        scope.report(w, f"{e}{hint}")
        return None
    if not math.isfinite(q.value):
        scope.report(w, f"{what} must be finite, got {raw!r}")
        return None
    if abs(q.value) > MAX_MAGNITUDE:
        scope.report(w, f"{what}: {magnitude_problem(q.value)}")
        return None
    return q
