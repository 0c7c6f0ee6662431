"""Which named variables a compiled network depends on, and changing a few of them fast.

:func:`reached_variables` is the set of variables that reach the compiled arrays (parameters,
initial states, weights, drive gains and tables, feedback parameters and weights), directly or
through the variables defined from them — a variable outside it changes nothing when set.

:class:`VariableWriter` updates the packed buffers in place for new values of a few variables
(e.g. a schedule of the descending drive ``d`` during a closed-loop run): it re-evaluates only the
entries whose expressions depend on them, so an update costs microseconds, where
:meth:`~neurodsl.compile.compiled.CompiledNetwork.set_variables` re-evaluates every array.
"""

from __future__ import annotations

from typing import Mapping

from ..lang.expr import Num, evaluate, free_symbols
from . import abi

__all__ = ["reached_variables", "dependents", "closure", "VariableWriter"]


def _sections(cn):
    """(float section of the packed buffer or None, expressions) of every evaluated array except
    the tables (``cn.exprs`` is keyed by the buffer's section names)."""
    return [(k, cn.exprs[k]) for k in abi.FLOAT_SECTIONS] + [(None, cn.exprs["y0"])]


def dependents(net, names) -> set[str]:
    """``names`` and every variable whose definition uses one of them (transitively)."""
    out = set(names)
    changed = True
    while changed:
        changed = False
        for n, v in net.variables.items():
            if n not in out and free_symbols(v.expr) & out:
                out.add(n)
                changed = True
    return out


def closure(net, names: set[str]) -> set[str]:
    """``names`` and every variable their definitions use (transitively)."""
    out, todo = set(), list(names)
    while todo:
        n = todo.pop()
        if n in out or n not in net.variables:
            continue
        out.add(n)
        todo.extend(free_symbols(net.variables[n].expr))
    return out


def reached_variables(cn) -> set[str]:
    """The variables that some compiled array depends on (see the module doc)."""
    used: set[str] = set()
    for _, exprs in _sections(cn):
        for e in exprs:
            used |= free_symbols(e)
    for row in cn.exprs["tab_v"]:
        for e in row:
            used |= free_symbols(e)
    return closure(cn.net, {s for s in used if s in cn.net.variables})


class VariableWriter:
    """Write new values of ``names`` into ``cn``'s packed buffers in place (batch member 0).

    ``base`` are the values the network was set with (the overrides given to ``set_variables``);
    each call re-derives the variables defined from ``names`` and re-evaluates only the buffer
    entries that depend on them."""

    def __init__(self, cn, names, base: Mapping[str, float] | None = None):
        if cn.batch != 1:
            raise ValueError("a VariableWriter changes one parameter set (batch of 1)")
        self.cn = cn
        self.base = dict(base or {})
        affected = dependents(cn.net, names)
        self.entries = []  # (the packed buffer's section, index in it, expression)
        for sec, exprs in _sections(cn):
            if sec is None:
                continue  # initial states: a schedule changes the run, not where it starts
            for j, e in enumerate(exprs):
                if not isinstance(e, Num) and free_symbols(e) & affected:
                    self.entries.append((sec, (0, j), e))
        for j, row in enumerate(cn.exprs["tab_v"]):
            for k, e in enumerate(row):
                if not isinstance(e, Num) and free_symbols(e) & affected:
                    self.entries.append(("tab_v", (0, j, k), e))
        self.names = list(names)

    def __call__(self, values: Mapping[str, float]) -> dict[str, float]:
        """Set ``values`` (of some of :attr:`names`); returns the network's variable values now."""
        env = self.cn.net.variable_values({**self.base, **values})
        self.base.update(values)
        write = self.cn.packed.write  # the tables now: the noise sampler may have replaced them
        for section, i, e in self.entries:
            write(section, i, float(evaluate(e, env)))
        self.cn.variables[0] = env
        return env
