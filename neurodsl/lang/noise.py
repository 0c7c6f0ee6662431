"""Noise currents as data: the top-level ``noise`` section of a network.

Danner et al. (2017) give every neuron an Ornstein-Uhlenbeck current (τ = 10 ms); a network
says so once, by population name or shell pattern::

    noise:
      "*": {sigma: 0.5 pA, tau: 10 ms}        # OU: stationary std sigma, correlation time tau
      LF.RG-F: {kind: white, sigma: 1 pA}     # white: std of its 1 ms average; later entries win

A noise enters a population through an input of its model, like a synaptic input: the model's
input of synapse type ``noise`` (the built-in Danner models declare ``I_noise: {type: noise,
unit: pA}``), or the input named by ``input:``.  ``sigma`` must have that input's dimension.
The process is sampled when a run starts, from the run's seed (:mod:`neurodsl.compile.noise`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from ..core import integrators
from ..core.errors import did_you_mean
from ..core.units import TIME, dim_name
from .network import Population, Where
from .schema import NoiseSpec
from .values import Scope, finite_quantity, matching_populations

__all__ = ["Noise", "NOISE_TYPE", "resolve_noise"]

#: the synapse type a model's noise input takes by default
NOISE_TYPE = "noise"


@dataclass
class Noise:
    """The noise current of one population: process, std (canonical units of the input), τ (ms)."""

    population: str
    kind: str  # "ou" or "white"
    sigma: float
    tau_ms: Optional[float]  # None for white noise
    channel: str  # the synapse type of the model input it enters by
    dimension: str  # the input's dimension (its name), for the record
    where: Where

    def record(self) -> dict:
        """What ``run.json`` records of it."""
        return {"kind": self.kind, "sigma": self.sigma, "dimension": self.dimension, "tau_ms": self.tau_ms}


def resolve_noise(
    entries: list[tuple[dict[str, NoiseSpec], Where]],
    populations: dict[str, Population],
    models: dict,
    scope: Scope,
) -> dict[str, Noise]:
    """Population -> its noise, from every file's ``noise`` section in order (later entries win)."""
    out: dict[str, Noise] = {}
    for section, w in entries:
        for key, spec in section.items():
            kw = w.child(key)
            names = matching_populations(key, populations, kw, scope, "noise for")
            for name in names:
                n = _one(name, spec, kw, populations[name], models, scope)
                if n is None:
                    break  # the same problem for every match: reported once
                out[name] = n
    return out


def _one(
    name: str, spec: NoiseSpec, w: Where, pop: Population, models: dict, scope: Scope
) -> Optional[Noise]:
    ir = models[pop.model]
    symbol = _input(name, spec, w, ir, scope)
    if symbol is None:
        return None
    idim = ir.input_dims.get(symbol)
    sigma = _quantity(spec.sigma, w.child("sigma"), "sigma", scope)
    if sigma is None:
        return None
    if sigma[1] is not None and sigma[1] != idim:  # a bare number is in the input's canonical unit
        scope.report(
            w.child("sigma"),
            f"sigma of the noise into {name} is a {dim_name(sigma[1])}, but input "
            f"'{symbol}' of model '{pop.model}' takes a {dim_name(idim)}",
        )
        return None
    if sigma[0] < 0:
        scope.report(w.child("sigma"), f"sigma must be >= 0, got {spec.sigma!r}")
        return None
    tau = None
    if spec.kind == "ou":
        q = _quantity(spec.tau, w.child("tau"), "tau", scope)
        if q is None:
            return None
        if q[1] not in (None, TIME) or q[0] <= 0:  # a bare number is ms
            scope.report(w.child("tau"), f"tau must be a positive time such as '10 ms', got {spec.tau!r}")
            return None
        tau = q[0]
    return Noise(name, spec.kind, sigma[0], tau, ir.input_kinds[symbol], dim_name(idim), w)


def _input(name: str, spec: NoiseSpec, w: Where, ir, scope: Scope) -> Optional[str]:
    """The model input the noise enters by."""
    if spec.input is not None:
        if spec.input not in ir.inputs:
            scope.report(
                w.child("input"),
                f"model '{ir.name}' of {name} has no input '{spec.input}'"
                + did_you_mean(spec.input, ir.inputs),
            )
            return None
        return spec.input
    sym = ir.kinds.get(NOISE_TYPE)
    if sym is None:
        scope.report(
            w,
            f"model '{ir.name}' of {name} has no input of type '{NOISE_TYPE}' for the noise current: "
            f"declare one (inputs: {{I_noise: {{type: {NOISE_TYPE}, unit: pA}}}}) and add I_noise to its "
            "equation, or name another input with 'input:'",
            key=True,
        )
    return sym


def _quantity(raw, w: Where, what: str, scope: Scope):
    q = finite_quantity(raw, w, scope, what)
    return None if q is None else (q.value, q.dim)


def check_noise_method(method: str, noise: list) -> str | None:
    """Why ``method`` cannot integrate ``noise`` (None: it can)."""
    if not noise:
        return None
    if method not in integrators.INTEGRATORS:
        return (
            f"method '{method}' cannot take the network's noise currents: an adaptive solver assumes "
            f"a smooth right-hand side; use a fixed-step method ({', '.join(integrators.INTEGRATORS)})"
        )
    white = [n.population for n in noise if n.kind == "white"]
    if method == "rk4" and white:
        return (
            f"method 'rk4' cannot take the white noise into {white[0]}: it is held over each step and "
            "rk4's last stage reads the next step's value; use exp_euler, exp_midpoint or euler "
            "(or an OU noise)"
        )
    return None
