"""Checks of a resolved network as a whole, once every name is known: every number it holds is
finite and at most :data:`~neurodsl.core.units.MAX_MAGNITUDE` in canonical units at the spec's
variable values (a weight of ``.nan``, ``10**400`` or ``1e300`` is an error at its line, not a
simulation that blows up later), and a file that defines no population says so.
"""

from __future__ import annotations

import math

from ..core.errors import Collector, Diagnostic, did_you_mean
from ..core.units import magnitude_problem
from .network import ResolvedNetwork, Where
from .numeric import evaluate

__all__ = ["check_values", "report_dangling_names"]


def _finite(expr, env, where: Where | None, what: str, net: ResolvedNetwork, c: Collector) -> None:
    try:
        v = float(evaluate(expr, env))
    except (ZeroDivisionError, OverflowError, ValueError, TypeError, KeyError):
        v = math.nan
    problem = magnitude_problem(v)
    if problem is not None:
        msg = (
            f"{what} is not a finite number at the spec's values ({v})"
            if not math.isfinite(v)
            else f"{what} at the spec's values: {problem}"
        )
        c.add(where.diag(net.sources, msg) if where is not None else Diagnostic(msg))


def check_values(net: ResolvedNetwork) -> ResolvedNetwork:
    """``net`` if every weight, drive gain, parameter, initial value, feedback value and muscle
    value is finite at the spec's variable values; else a :class:`SpecError` locating each."""
    c = Collector()
    env = net.variable_values()  # a non-finite variable is reported there, located
    for s in net.synapses:
        _finite(
            s.weight,
            env,
            s.where.child("weight") if s.where else None,
            f"the weight of {s.source} -> {s.target}",
            net,
            c,
        )
    for d in net.drives.values():
        for tgt, gain, w in d.targets:
            _finite(gain, env, w, f"the gain of drive '{d.name}' onto {tgt}", net, c)
    for p in net.populations.values():
        for section, values in (("parameters", p.params), ("init", p.init)):
            for k, v in values.items():
                _finite(
                    v.expr, env, p.where.child(section, k) if p.where else None, f"{p.name}'s {k}", net, c
                )
    for f in net.feedback.values():
        for tgt, w, tw in f.targets:
            _finite(w, env, tw, f"the weight of feedback '{f.name}' onto {tgt}", net, c)
    for pat, param, expr, where in net.body_params:
        _finite(expr, env, where, f"muscle value {param} of '{pat}'", net, c)
    c.raise_if_errors()
    return net


def report_dangling_names(synapses, drives: dict, feedback: dict, attempted: set[str], scope) -> None:
    """Synapse, drive and feedback targets that name no population.

    The resolver reports them when other errors stop the load (the graph layer's check would run
    only once everything else is fixed); names whose definition failed, or that were reported
    already (``attempted``), do not count."""
    for syn in synapses:
        for part, name in (("source", syn.source), ("target", syn.target)):
            if name not in attempted:
                scope.report(
                    syn.where.child(part),
                    f"{part} '{name}' is not a population" + did_you_mean(name, attempted),
                )
    for what, items in (("drive", drives), ("feedback", feedback)):
        for item in items.values():
            for tgt, _, tw in item.targets:
                if tgt not in attempted:
                    scope.report(
                        tw, f"{what} target '{tgt}' is not a population" + did_you_mean(tgt, attempted)
                    )
