"""What a network records, drives and runs with, as the :class:`~neurodsl.lang.resolve.Resolver`
checks it: monitors, motor outputs bound to muscles, the body file and its muscle parameters, the
simulation defaults."""

from __future__ import annotations

from pathlib import Path

from ..core import integrators
from ..core.errors import did_you_mean
from ..core.paths import find_beside
from .network import (
    MUSCLE_MODEL,
    BodyBinding,
    Monitor,
    Where,
)
from .noise import check_noise_method
from .values import parse_value, time_ms

__all__ = ["BindingSections"]


class BindingSections:
    """The :class:`~neurodsl.lang.resolve.Resolver`'s methods for monitors, motors, body and
    simulation (its state set by its ``__init__``)."""

    def parse_monitors(self) -> None:
        """What to record and how often."""
        for m, w in self.monitor_specs:
            every = time_ms(m.every, w.child("every"), self.scope)
            if every is not None:
                if every <= 0:
                    self.scope.report(w.child("every"), "monitor interval must be positive")
                self.monitors.append(Monitor(m.populations, list(m.variables), every or 1.0, w))

    def bind_motors(self) -> None:
        """Population -> muscle: a known population, one muscle each, each muscle driven once."""
        used_muscles: dict[str, str] = {}
        for pop, mus, mw in self.motor_specs:
            if pop not in self.populations:
                self.scope.report(
                    mw,
                    f"motor output from unknown population '{pop}'" + did_you_mean(pop, self.populations),
                    key=True,
                )
                continue
            if pop in self.motors:
                self.scope.report(
                    mw, f"population '{pop}' already drives muscle '{self.motors[pop][0]}'", key=True
                )
                continue
            if mus in used_muscles:
                self.scope.report(mw, f"muscle '{mus}' is already driven by '{used_muscles[mus]}'")
                continue
            self.motors[pop] = (mus, mw)
            used_muscles[mus] = pop

    def bind_body(self) -> None:
        """The body file named by the spec, and muscle parameters set from variables."""
        for doc, spec in self.fragments:
            if spec.body is None:
                continue
            if spec.body.spec:
                self.body_spec = str(find_beside(Path(doc.file).parent, spec.body.spec, "body"))
            items = [
                (MUSCLE_MODEL, pn, pv, ("muscle_model", pn), "muscle model constant")
                for pn, pv in spec.body.muscle_model.items()
            ]
            items += [
                (pat, pn, pv, ("muscles", pat, pn), "muscle parameter")
                for pat, params in spec.body.muscles.items()
                for pn, pv in params.items()
            ]
            for target, pn, pv, path, what in items:
                bw = Where(doc.file, ("body", *path))
                v = parse_value(pv, bw, self.scope, f"{what} '{pn}'")
                if v is not None:
                    self.body_params.append(BodyBinding(target, pn, v.expr, bw))

    def check_simulation(self) -> None:
        """The simulation defaults of this file: a known method that can take the network's noise
        (unless a run names its own: ``method_override``, checked by the run), positive times,
        substeps >= 1, a run of a sensible length."""
        sim = self.main_spec.simulation
        noise = [] if self.method_override else list(self.noise.values())
        if sim is None:
            problem = check_noise_method(self.simulation.method, noise)
            if problem is not None:  # the default method: where the noise is written
                n = next((n for n in noise if n.kind == "white"), noise[0])
                self.scope.report(n.where, f"with the default method {self.simulation.method}: {problem}")
            return
        self.simulation = sim
        sw = Where(self.main_doc.file, ("simulation",))
        problem = integrators.check_method(sim.method) or check_noise_method(sim.method, noise)
        if problem is not None:
            self.scope.report(sw.child("method"), problem)
        ms = {}
        for key in ("duration", "dt"):
            v = ms[key] = time_ms(getattr(sim, key), sw.child(key), self.scope, what=key)
            if v is not None and v <= 0:
                self.scope.report(sw.child(key), f"{key} must be positive")
                ms[key] = None
        if sim.substeps < 1:
            self.scope.report(sw.child("substeps"), "substeps must be greater than or equal to 1")
        elif ms["duration"] is not None and ms["dt"] is not None:
            problem = integrators.run_length_problem(ms["duration"], ms["dt"], sim.substeps)
            if problem is not None:
                self.scope.report(sw, problem)
