"""Neuron models as data → checked intermediate representation (:class:`ModelIR`).

A model spec (YAML) names its state variables, parameters, inputs, derived quantities, ODEs and
output.  :func:`build_model` resolves ``extends`` chains, parses every expression with the
whitelisted grammar, orders derived quantities by dependency (cycles are errors), checks that each
state has exactly one equation, that every symbol is declared (with a did-you-mean), and that
dimensions agree (``dV/dt`` must be a voltage per time, arguments of ``exp`` dimensionless...).

The IR is pure Python; :mod:`neurodsl.compile.codegen` turns it into kernels.  Two models with the same
equations (e.g. RG, PF and Mn variants that differ only in parameter defaults) share one
:attr:`ModelIR.signature`, so they are integrated as one vectorised group.
"""

from __future__ import annotations

from typing import Callable

from ..core.errors import Diagnostic, did_you_mean
from ..core.units import (
    DIMENSIONLESS,
    TIME,
    Dim,
    UnitError,
    dim_name,
    magnitude_problem,
    parse_quantity,
    parse_unit,
)
from .algebra import free_symbols, overflowing_constant
from .calculus import diff
from .dims import infer_dim
from .expr import parse_equation, parse_expr
from .ir import Expr, ExprError, Un, to_text
from .model_ir import ModelIR

__all__ = ["ModelIR", "build_model", "RESERVED"]

RESERVED = {"t", "dt"}


def _merge_chain(name: str, models: dict, where: Callable, diags: list, seen=()) -> dict | None:
    spec = models[name]
    if spec.extends is None:
        return {
            "description": spec.description or "",
            "state": dict(spec.state),
            "parameters": dict(spec.parameters),
            "inputs": dict(spec.inputs),
            "derived": dict(spec.derived),
            "equations": list(spec.equations),
            "output": spec.output,
            "tags": list(spec.tags),
        }
    base = spec.extends
    if base in seen or base == name:
        diags.append(where(("extends",), f"'extends' makes a cycle: {' -> '.join((*seen, name, base))}"))
        return None
    if base not in models:
        diags.append(where(("extends",), f"unknown base model '{base}'" + did_you_mean(base, models)))
        return None
    merged = _merge_chain(base, models, where, diags, (*seen, name))
    if merged is None:
        return None
    merged = {
        k: (dict(v) if isinstance(v, dict) else list(v) if isinstance(v, list) else v)
        for k, v in merged.items()
    }
    if spec.description:
        merged["description"] = spec.description
    merged["state"].update(spec.state)
    merged["parameters"].update(spec.parameters)
    merged["inputs"].update(spec.inputs)
    merged["derived"].update(spec.derived)
    if spec.equations:
        # equations replace by state name
        eqs = {}
        for e in merged["equations"]:
            try:
                eqs[parse_equation(e)[0]] = e
            except ExprError:
                pass
        for e in spec.equations:
            try:
                eqs[parse_equation(e)[0]] = e
            except ExprError:
                eqs[f"?{len(eqs)}"] = e
        merged["equations"] = list(eqs.values())
    if spec.output:
        merged["output"] = spec.output
    for t in spec.tags:
        if t not in merged["tags"]:
            merged["tags"].append(t)
    return merged


def build_model(
    name: str, models: dict, where: Callable[[tuple, str], Diagnostic]
) -> tuple[ModelIR | None, list[Diagnostic]]:
    """Build the IR of ``models[name]`` (a dict of :class:`NeuronModelSpec`).

    ``where(path, message)`` makes a located diagnostic for a path inside this model's spec.
    Returns the IR (or ``None``) and every problem found.
    """
    diags: list[Diagnostic] = []
    m = _merge_chain(name, models, where, diags)
    if m is None:
        return None, diags
    b = _ModelBuilder(lambda path, msg: diags.append(where(path, msg)))
    b.state(m["state"])
    b.params(m["parameters"])
    b.inputs(m["inputs"])
    b.derived(m["derived"])
    if any("cycle" in d.message for d in diags):
        return None, diags  # dimensions of cyclic definitions cannot be inferred
    b.derived_dims()
    b.equations(m["equations"])
    out_expr = b.output(m["output"])
    if diags:
        return None, diags
    # exponential Euler: B_x = -∂f/∂x, derived names held constant (frozen-conductance linearisation)
    dmap = {n: b.parsed[n] for n in b.order}
    lin = {s: diff(Un("-", b.rhs[s]), s, derived=dmap, frozen=True) for s in b.state_names}
    ir = ModelIR(
        name=name,
        description=m["description"],
        state=b.state_names,
        state_init=b.state_init,
        state_dims=b.state_dims,
        params=b.param_names,
        param_defaults=b.defaults,
        param_dims=b.pdims,
        inputs=b.input_names,
        input_kinds=b.kinds,
        derived=[(n, b.parsed[n]) for n in b.order],
        rhs=b.rhs,
        output=out_expr,
        tags=m["tags"],
        linear_coeff=lin,
        input_dims=dict(b.idims),
    )
    return ir, diags


class _ModelBuilder:
    """The checks of one merged model spec, section by section; ``err(path, message)`` reports.

    Each method reads one section and fills the tables the later sections are checked against:
    declared names and their dimensions, derived terms in dependency order, the right-hand sides.
    """

    def __init__(self, err: Callable[[tuple, str], None]) -> None:
        self.err = err
        self.state_names: list[str] = []
        self.state_init: dict[str, float] = {}
        self.state_dims: dict[str, Dim] = {}
        self.bad_dims: set[str] = set()  # declared names whose unit failed: no dimension checks against them
        self.param_names: list[str] = []
        self.defaults: dict[str, float] = {}
        self.pdims: dict[str, Dim] = {}
        self.input_names: list[str] = []
        self.kinds: dict[str, str] = {}
        self.idims: dict[str, Dim] = {}
        self.dims: dict[str, Dim] = {}
        self.parsed: dict[str, Expr] = {}
        self.order: list[str] = []
        self.all_names: set[str] = set()
        self.tainted: set[str] = set()  # names whose dimension is unknown because a unit failed (reported)
        self.rhs: dict[str, Expr] = {}

    def state(self, section: dict) -> None:
        """State variables: a valid name, an initial value whose unit fixes the dimension."""
        for s, v in section.items():
            if not s.isidentifier() or s.startswith("__") or s in RESERVED:
                self.err(("state", s), f"'{s}' is not a valid state variable name")
                continue
            init, unit = (v.init, v.unit) if hasattr(v, "init") else (v, None)
            try:
                q = parse_quantity(init)
                if unit:
                    scale, d = parse_unit(unit)
                    if q.dim is not None and q.dim != d:
                        raise UnitError(
                            f"init has dimension {dim_name(q.dim)} but unit '{unit}' is a {dim_name(d)}"
                        )
                else:
                    d = q.dim or DIMENSIONLESS
                self.state_names.append(s)
                self.state_init[s] = q.value
                self.state_dims[s] = d
            except UnitError as e:
                self.err(("state", s), str(e))
                # keep the name declared (its error is reported): its equation and uses are not errors too
                self.state_names.append(s)
                self.state_init[s] = 0.0
                self.state_dims[s] = DIMENSIONLESS
                self.bad_dims.add(s)

    def params(self, section: dict) -> None:
        """Parameters: a valid name not taken by a state, a default value with its unit."""
        for p, v in section.items():
            if not p.isidentifier() or p.startswith("__") or p in RESERVED:
                self.err(("parameters", p), f"'{p}' is not a valid parameter name")
                continue
            if p in self.state_init:
                self.err(("parameters", p), f"'{p}' is both a state variable and a parameter")
                continue
            val, unit = (v.value, v.unit) if hasattr(v, "value") else (v, None)
            try:
                q = parse_quantity(val)
                d = q.dim or DIMENSIONLESS
                if unit:
                    scale, ud = parse_unit(unit)
                    if q.dim is None:
                        q = type(q)(q.value * scale, ud)
                        d = ud
                    elif q.dim != ud:
                        raise UnitError(
                            f"value has dimension {dim_name(q.dim)} but unit '{unit}' is a {dim_name(ud)}"
                        )
                problem = magnitude_problem(q.value)
                if problem is not None:
                    self.err(("parameters", p), problem)  # kept, so that its uses are not unknown names
                self.param_names.append(p)
                self.defaults[p] = q.value
                self.pdims[p] = d
            except UnitError as e:
                self.err(("parameters", p), str(e))

    def inputs(self, section: dict) -> None:
        """Inputs: one per synapse type, in canonical units, a name of their own."""
        for i, kspec in section.items():
            kind = kspec if isinstance(kspec, str) else kspec.type
            idim = DIMENSIONLESS
            if not isinstance(kspec, str) and kspec.unit:
                try:
                    scale, idim = parse_unit(kspec.unit)
                    if scale != 1.0:
                        raise UnitError(f"input units must be canonical (e.g. nS, pA), not '{kspec.unit}'")
                except UnitError as e:
                    self.err(("inputs", i), str(e))
                    continue
            if not i.isidentifier() or i.startswith("__"):
                self.err(("inputs", i), f"'{i}' is not a valid input name")
                continue
            if i in self.state_init or i in self.defaults:
                self.err(("inputs", i), f"'{i}' is already a state variable or parameter")
                continue
            if kind in self.kinds.values():
                self.err(("inputs", i), f"two inputs take synapse type '{kind}'")
                continue
            self.input_names.append(i)
            self.kinds[i] = kind
            self.idims[i] = idim

    def derived(self, section: dict) -> None:
        """Derived terms: parsed, then ordered by their dependencies (a cycle is reported)."""
        known = set(self.state_names) | set(self.param_names) | set(self.input_names) | {"t"}
        self.dims = {**self.state_dims, **self.pdims, **self.idims, "t": TIME}
        for dn, text in section.items():
            if not dn.isidentifier() or dn.startswith("__") or dn in RESERVED:
                self.err(("derived", dn), f"'{dn}' is not a valid name")
                continue
            if dn in known:
                self.err(("derived", dn), f"'{dn}' is already a state variable, parameter or input")
                continue
            try:
                self.parsed[dn] = parse_expr(text)
            except ExprError as e:
                self.err(("derived", dn), str(e))
        self.all_names = known | set(self.parsed)
        mark: dict[str, int] = {}

        def visit(n: str, stack: tuple) -> None:
            if mark.get(n) == 2:
                return
            if mark.get(n) == 1:
                self.err(
                    ("derived", n),
                    "derived quantities depend on each other in a cycle: " + " -> ".join((*stack, n)),
                )
                mark[n] = 2
                return
            mark[n] = 1
            for s in sorted(free_symbols(self.parsed[n])):
                if s in self.parsed:
                    visit(s, (*stack, n))
            mark[n] = 2
            self.order.append(n)

        for dn in self.parsed:
            visit(dn, ())

    def check_symbols(self, e: Expr, path: tuple) -> bool:
        """Every name in ``e`` is declared (reported with a did-you-mean otherwise)."""
        ok = True
        for s in sorted(free_symbols(e)):
            if s.startswith("__"):
                self.err(path, f"dunder names are not allowed: '{s}'")
                ok = False
            elif s not in self.all_names:
                self.err(path, f"unknown name '{s}'" + did_you_mean(s, self.all_names))
                ok = False
        return ok

    def check_constants(self, e: Expr, path: tuple) -> None:
        """No part of ``e`` without names is infinite or not a number (``10**400``, ``exp(1000)``)."""
        bad = overflowing_constant(e)
        if bad is not None:
            self.err(path, f"'{to_text(bad)}' is not a finite number: the expression is wrong at every state")

    def derived_dims(self) -> None:
        """The dimension of each derived term, in dependency order."""
        self.tainted = set(self.bad_dims)
        for dn in self.order:
            e = self.parsed[dn]
            if free_symbols(e) & self.tainted:
                self.check_symbols(e, ("derived", dn))
                self.tainted.add(dn)
                self.dims[dn] = DIMENSIONLESS
            elif self.check_symbols(e, ("derived", dn)):
                self.check_constants(e, ("derived", dn))
                try:
                    self.dims[dn] = _fixdim(infer_dim(e, self.dims))
                except ExprError as ex:
                    self.err(("derived", dn), str(ex))
                    self.dims[dn] = DIMENSIONLESS
            else:
                self.dims[dn] = DIMENSIONLESS

    def equations(self, section: list) -> None:
        """One equation per state, its names declared, ``dX/dt`` a dimension of X per time."""
        equation_failed = False
        for i, text in enumerate(section):
            try:
                var, e = parse_equation(text)
            except ExprError as ex:
                self.err(("equations", i), str(ex))
                equation_failed = True
                continue
            if var not in self.state_init:
                self.err(
                    ("equations", i),
                    f"equation for '{var}', which is not a state variable"
                    + did_you_mean(var, self.state_names),
                )
                continue
            if var in self.rhs:
                self.err(("equations", i), f"two equations for d{var}/dt")
                continue
            if not self.check_symbols(e, ("equations", i)):
                equation_failed = True  # reported; the state does have an equation
                continue
            if var in self.tainted or free_symbols(e) & self.tainted:
                self.rhs[var] = e
                continue
            self._check_rate_dim(var, e, i)
            self.check_constants(e, ("equations", i))
            self.rhs[var] = e
        for s in self.state_names:
            if s not in self.rhs and not equation_failed:  # a broken equation may be the missing one
                self.err(("state", s), f"state variable '{s}' has no equation 'd{s}/dt = ...'")

    def _check_rate_dim(self, var: str, e: Expr, i: int) -> None:
        try:
            d = infer_dim(e, self.dims)
            want = self.state_dims[var] / TIME
            if not hasattr(d, "exps"):
                pass  # bare number: fine
            elif d != want:
                self.err(
                    ("equations", i),
                    f"d{var}/dt must be a {dim_name(want)}, but the right-hand side is a {dim_name(d)}",
                )
        except ExprError as ex:
            self.err(("equations", i), str(ex))

    def output(self, text) -> Expr | None:
        """The output expression (the activity synapses see), its names and dimensions checked."""
        if text is None:
            self.err(("output",), "a model needs an 'output' expression (the activity seen by synapses)")
            return None
        out_expr: Expr | None = None
        try:
            out_expr = parse_expr(text)
            if self.check_symbols(out_expr, ("output",)) and not free_symbols(out_expr) & self.tainted:
                self.check_constants(out_expr, ("output",))
                infer_dim(out_expr, self.dims)
        except ExprError as ex:
            self.err(("output",), str(ex))
        return out_expr


def _fixdim(d):
    return d if hasattr(d, "exps") else DIMENSIONLESS
