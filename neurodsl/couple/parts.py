"""What a :class:`~neurodsl.couple.loop.ClosedLoop` is built from: the variables' values, the
compiled network, the plant, the number of neural steps per physics step."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from ..body.plant import missing_members
from ..compile.network import CompiledNetwork, compile_network
from ..core.errors import SpecError
from ..lang.resolve import ResolvedNetwork, load_network
from ..lang.varfile import load_variables

__all__ = ["variable_values", "compiled_network", "make_plant", "neural_substeps"]


def variable_values(values):
    """A variable file's values (``str``/``Path``), or the mapping as given."""
    if isinstance(values, (str, Path)):
        return load_variables(values)
    return values


def compiled_network(
    network: Any, variables: Mapping[str, float] | None, method: str | None = None
) -> CompiledNetwork:
    """The network compiled with ``variables`` (a path, a ResolvedNetwork or a CompiledNetwork); a
    compiled network is set to ``variables`` (an empty mapping: the spec's values) unless it is None.
    ``method``: the integrator the run uses in place of the file's (:func:`load_network`)."""
    if isinstance(network, CompiledNetwork):
        if variables is not None:
            network.set_variables(variables)
        return network
    net = network if isinstance(network, ResolvedNetwork) else load_network(network, method=method)
    return compile_network(net, variables)


def make_plant(body: Any, task: str, net: ResolvedNetwork, task_params: dict):
    """The plant: ``body`` itself when it is one, else the cat (body spec: ``body``, the network's
    ``body.spec`` or ``bodies/cat.yaml``) in ``task``."""
    if body is not None and hasattr(body, "step") and hasattr(body, "read_sensors"):
        missing = missing_members(body)
        if missing:
            raise SpecError(
                f"the plant {type(body).__name__} lacks {', '.join(missing)} of the plant "
                "contract (neurodsl.body.plant.Plant)"
            )
        if task_params:
            raise SpecError("task options go to the plant's constructor when a plant object is given")
        return body
    from ..body.fastcat import FastCat

    if body is None and net.body_spec:
        body = net.body_spec
    return FastCat(body, task, **task_params)


def neural_substeps(substeps: int, dt_ms: float, neural_dt_ms: float | None) -> int:
    """Neural steps per physics step: ``substeps``, or the ratio of the physics step to
    ``neural_dt_ms`` (which must divide it)."""
    if neural_dt_ms is not None:
        ratio = dt_ms / float(neural_dt_ms)
        if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            raise SpecError(
                f"neural step {neural_dt_ms} ms does not divide the physics step {dt_ms} ms "
                "into a whole number of substeps"
            )
        substeps = int(round(ratio))
    if substeps < 1:
        raise SpecError("substeps must be ≥ 1")
    return int(substeps)
