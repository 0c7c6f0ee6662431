"""Binding a compiled network to a plant by name: motors, sensors with their delays, body parameters.

* **motors**: the spec's ``motors`` (population → muscle) as one network output index per muscle of
  the plant's flat order (−1: the muscle is not driven);
* **sensors**: the compiled network has one external input slot per sensor name
  (``CompiledNetwork.sensors``); each is read from the plant's flat sensor vector, scaled to the
  spec's canonical units and delayed by the pathway's ``delay`` in whole physics steps;
* **body parameters**: the spec's ``body.muscles`` / ``body.muscle_model`` values, expressions of
  the network's variables, written into the plant's muscle model through its own API
  (:meth:`~neurodsl.body.muscles.MuscleModel.set_params`, ``set_constant``), again after every
  change of the variables.

Every problem is reported at the spec's file and line, all of them at once where possible.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass

import numpy as np

from ..core.errors import Diagnostic, SpecError, did_you_mean
from ..lang.expr import evaluate
from ..lang.network import BodyBinding

__all__ = ["SensorBinding", "bind_io", "BodyParams", "body_overrides"]


@dataclass
class SensorBinding:
    """The network's sensor inputs, in the order of its external slots (``cn.sensors``)."""

    index: np.ndarray  # into the plant's flat sensor vector
    scale: np.ndarray  # to the spec's canonical units
    delay: np.ndarray  # whole physics steps

    @property
    def max_delay(self) -> int:
        return int(self.delay.max()) if len(self.delay) else 0


def _motors(net, cn, muscles: list[str], diags: list[Diagnostic]) -> np.ndarray:
    """One network output index per muscle of the plant (−1: not driven); unknown muscles → diags."""
    mn_index = np.full(len(muscles), -1, dtype=np.int64)
    for pop, (mus, where) in net.motors.items():
        if mus not in muscles:
            diags.append(where.diag(net.sources, f"body has no muscle '{mus}'" + did_you_mean(mus, muscles)))
            continue
        mn_index[muscles.index(mus)] = cn.index[pop]
    return mn_index


def _sensor_uses(net, cn, dt_ms: float, diags: list[Diagnostic]) -> tuple[list[tuple[str, float, int]], list]:
    """Every (sensor, scale, delay in steps) the feedback pathways read, with where each is first
    read; a sensor read with two scales or delays is ambiguous (one ext slot per name) → diags."""
    uses: list[tuple[str, float, int]] = []
    wheres: list[Diagnostic] = []
    for f in net.feedback.values():
        delay_steps = int(round(f.delay_ms / dt_ms))
        for inp in f.inputs:
            if inp.kind != "sensor":
                continue
            key = (inp.sensor, inp.scale, delay_steps)
            if key not in uses:
                uses.append(key)
                wheres.append(inp.where.diag(net.sources, "") if inp.where else Diagnostic(""))
    for s_name in cn.sensors:
        same = [c for c in uses if c[0] == s_name]
        if len({(c[1], c[2]) for c in same}) > 1:
            diags.append(
                Diagnostic(
                    f"sensor '{s_name}' is read with different units or delays by "
                    "different pathways; use one unit and delay per sensor"
                )
            )
    return uses, wheres


def bind_io(net, cn, plant, dt_ms: float) -> tuple[np.ndarray, SensorBinding]:
    """Motors and sensors of ``net`` (compiled as ``cn``) on ``plant``: (motor index per muscle,
    sensor binding).  Unknown muscles and ambiguous sensors are reported together, then unknown
    sensor names (located by the plant's :meth:`sensor_index`)."""
    diags: list[Diagnostic] = []
    mn_index = _motors(net, cn, plant.muscle_names, diags)
    uses, wheres = _sensor_uses(net, cn, dt_ms, diags)
    if diags:
        raise SpecError(diags)
    names = list(cn.sensors)
    where_of = {c[0]: w for c, w in zip(uses, wheres)}
    spec_of = {c[0]: c for c in uses}
    index = (
        plant.sensor_index(names, [where_of.get(n) for n in names]) if names else np.zeros(0, dtype=np.intp)
    )
    return mn_index, SensorBinding(
        index,
        np.array([spec_of[n][1] for n in names], dtype=float),
        np.array([spec_of[n][2] for n in names], dtype=np.int64),
    )


class BodyParams:
    """The spec's muscle parameters (``body.muscles``: pattern → parameter → value) and muscle model
    constants (``body.muscle_model``), bound to a plant's muscle model.

    Patterns are checked once, here (located errors); :meth:`apply` evaluates the values with the
    network's current variables and writes them with the muscle model's own
    :meth:`~neurodsl.body.muscles.MuscleModel.set_params` / ``set_constant``, starting each time
    from the parameters the plant had when it was bound.
    """

    def __init__(self, net, plant):
        self.entries: list[BodyBinding] = []  # the spec's, in order (later ones override earlier)
        self._saved = None
        if not net.body_params:
            return
        muscles = getattr(plant, "muscles", None)
        if not hasattr(muscles, "set_params"):
            raise SpecError(
                f"the network sets muscle parameters (body.muscles), but the plant "
                f"{type(plant).__name__} has no adjustable muscle model"
            )
        names = list(plant.muscle_names)
        diags = []
        for b in net.body_params:
            pat, where = b.pattern, b.where
            if not b.is_model_constant and muscles.match(pat).size == 0:
                diags.append(
                    where.diag(
                        net.sources,
                        f"no muscle of the body matches '{pat}'"
                        + did_you_mean(pat, names + sorted({n.split(".", 1)[-1] for n in names}))
                        + " (patterns match flat names such as 'LH.IP'; use '*.IP' for all legs)",
                    )
                )
                continue
            self.entries.append(b)
        if diags:
            raise SpecError(diags)
        self.muscles = muscles
        self._saved = muscles.save_params()

    def shadowed(self) -> list[tuple[int, list[int]]]:
        """Entries whose value reaches no muscle: (entry, the later entries that overwrite it for
        every muscle it matches) — e.g. ``"*": {lambda: lam}`` before a ``"*.X": {lambda: lam_X}``
        for every muscle X."""
        out = []
        for i, b in enumerate(self.entries):
            if b.is_model_constant:
                continue
            left = set(self.muscles.match(b.pattern).tolist())
            over = []
            for j in range(i + 1, len(self.entries)):
                b2 = self.entries[j]
                if not b2.is_model_constant and b2.param == b.param:
                    hit = left & set(self.muscles.match(b2.pattern).tolist())
                    if hit:
                        over.append(j)
                        left -= hit
            if not left:
                out.append((i, over))
        return out

    def used_expressions(self) -> list:
        """The value expressions that reach the muscle model (entries not overwritten everywhere)."""
        dead = {i for i, _ in self.shadowed()}
        return [b.expr for i, b in enumerate(self.entries) if i not in dead]

    def apply(self, variables: dict[str, float]) -> None:
        """Evaluate every value with ``variables`` and write it into the muscle model (in place)."""
        if not self.entries:
            return

        self.muscles.restore_params(self._saved)
        for b in self.entries:
            value = float(evaluate(b.expr, variables))
            if b.is_model_constant:
                self.muscles.set_constant(b.param, value)  # shared by all muscles
            else:
                self.muscles.set_params(b.pattern, **{b.param: value})


def body_overrides(net, muscle_names) -> dict[str, int]:
    """Of the body file's per-muscle values, those the network's ``body.muscles`` replaces:
    parameter → how many of ``muscle_names`` it sets (all of them: the body file's values of that
    parameter are not used), plus the muscle model constants it sets (``body.muscle_model``) → 0."""
    names = list(muscle_names)
    covered: dict[str, set[str]] = {}
    for b in net.body_params:
        if b.is_model_constant:
            covered.setdefault(b.param, set())
        else:
            covered.setdefault(b.param, set()).update(fnmatch.filter(names, b.pattern))
    return {param: len(hit) for param, hit in covered.items()}
