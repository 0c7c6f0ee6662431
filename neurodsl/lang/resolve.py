"""From spec files to one resolved network: includes, library, circuits, names, units, expressions.

:func:`load_network` reads a network file, merges its ``include`` files and the built-in model
library, builds every neuron model's IR, instantiates circuits (prefixing names, binding circuit
parameters, substituting ``${param}`` in names), parses every value (numbers, quantities with
units, expressions of named variables) and reports *all* problems as located diagnostics.

The work is done by a :class:`Resolver`, one method per section of the spec (the items' in
:mod:`.items`, monitors, motors, body and simulation in :mod:`.bindings`), called in the order the
sections depend on each other.  The result, :class:`ResolvedNetwork`
(:mod:`neurodsl.lang.network`), is still plain Python: names, expressions over the named
variables, and where each item came from.  Reference checks between items (dangling names,
synapse types a target cannot take) are the graph layer's job (:mod:`neurodsl.graph.build`); the
dangling names are reported here too when other errors stop the load, so that one pass shows all.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from ..core.yamlio import Document
from .bindings import BindingSections
from .checks import check_values, report_dangling_names
from .circuits import check_unused_circuits, expand_instance
from .drives import merge_targets
from .initial import apply_initial
from .items import ItemSections
from .loader import Loader, Section, library_docs, library_models
from .model import ModelIR, build_model
from .network import (
    BodyBinding,
    Drive,
    Feedback,
    FeedbackInput,
    Monitor,
    Population,
    ResolvedNetwork,
    Signal,
    Synapse,
    Value,
    Variable,
    Where,
)
from .noise import resolve_noise
from .schema import (
    MonitorSpec,
    NetworkSpec,
    SimulationSpec,
    SynapseSpec,
    VariableSpec,
)
from .values import Scope, check_variable_cycles, parse_value

__all__ = [
    "Where",
    "Value",
    "Variable",
    "Population",
    "Synapse",
    "Signal",
    "Drive",
    "FeedbackInput",
    "Feedback",
    "Monitor",
    "BodyBinding",
    "ResolvedNetwork",
    "Resolver",
    "load_network",
    "library_models",
]

#: the sections merged by name over the library, the included files and the file itself
_NAMED_SECTIONS = ("models", "variables", "circuits", "instances", "populations", "drives", "feedback")


def load_network(
    path: str | Path, extra_models: Optional[dict] = None, method: Optional[str] = None
) -> ResolvedNetwork:
    """Load, merge, resolve and check a network file; raise :class:`SpecError` with every problem.
    ``method``: the integrator a run will use in place of the file's (its noise is checked against
    that one: white noise in a file whose own method is ``rk4`` runs with ``method="euler"``)."""
    r = Resolver(path, extra_models)
    r.method_override = method
    r.merge()
    r.build_models()
    r.parse_variables()
    r.add_top_level()
    r.expand_instances()
    r.apply_initial()
    r.apply_noise()
    r.parse_monitors()
    r.bind_motors()
    r.bind_body()
    r.check_simulation()
    return check_values(r.result())


class Resolver(ItemSections, BindingSections):
    """The resolution of one network file, section by section.

    Problems go to one collector (``self.c``); each method reports what it finds and goes on, so
    that one load reports every problem.  ``self.scope`` is what values may refer to (the named
    variables and their dimensions), one per load.
    """

    def __init__(self, path: str | Path, extra_models: Optional[dict] = None) -> None:
        self.path = Path(path)
        self.extra_models = extra_models
        self.method_override: Optional[str] = None  # the integrator a run uses in place of the file's
        self.loader = Loader()
        self.c, self.sources = self.loader.c, self.loader.sources
        self.scope = Scope(self.sources, self.c)
        self.fragments: list[tuple[Document, NetworkSpec]] = self.loader.read(self.path, (), None)
        if not self.fragments or self.loader.include_failed:
            self.c.raise_if_errors()
        self.main_doc, self.main_spec = self.fragments[-1]
        self.raw: dict[str, Section] = {s: Section() for s in _NAMED_SECTIONS}
        self.library_names: set[str] = set()  # models of the built-in library (a file may redefine them)
        self.synapse_specs: list[tuple[SynapseSpec, Where]] = []
        self.monitor_specs: list[tuple[MonitorSpec, Where]] = []
        self.motor_specs: list[tuple[str, str, Where]] = []  # population, muscle, where
        self.models: dict[str, ModelIR] = {}
        self.variables: dict[str, Variable] = {}
        self.populations: dict[str, Population] = {}
        self.synapses: list[Synapse] = []
        self.drives: dict[str, Drive] = {}
        self.feedback: dict[str, Feedback] = {}
        self.pending_targets: dict[str, list] = {}  # top-level drive -> targets added by instances
        self.attempted: set[str] = set()  # every population name written, even one whose definition failed
        self.instances: dict[str, str] = {}  # instance -> circuit
        self.monitors: list[Monitor] = []
        self.motors: dict[str, tuple[str, Where]] = {}
        self.body_spec: Optional[str] = None
        self.body_params: list[BodyBinding] = []
        self.simulation = SimulationSpec()
        self.noise: dict = {}  # population -> Noise

    # -- merging ---------------------------------------------------------------------------------

    def merge(self) -> None:
        """Library models first, then the included files, then this file; duplicates reported."""
        models = self.raw["models"]
        for doc, spec in library_docs():
            self.sources[doc.file] = doc.source
            for n, m in spec.models.items():
                models.items[n] = m
                models.where[n] = Where(doc.file, ("models", n))
        self.library_names = set(models.items)
        for doc, spec in self.fragments:
            for section in _NAMED_SECTIONS:
                self._merge_section(section, doc, getattr(spec, section))
            self.synapse_specs += [(s, Where(doc.file, ("synapses", i))) for i, s in enumerate(spec.synapses)]
            self.monitor_specs += [(m, Where(doc.file, ("monitors", i))) for i, m in enumerate(spec.monitors)]
            self.motor_specs += [(p, m, Where(doc.file, ("motors", p))) for p, m in spec.motors.items()]
        if self.extra_models:
            models.items.update(self.extra_models)

    def _merge_section(self, section: str, doc: Document, items: dict) -> None:
        target = self.raw[section]
        for n, item in items.items():
            w = Where(doc.file, (section, n))
            if n in target.items and not (
                section == "models"
                and n in self.library_names
                and target.where[n].file.startswith("<neurodsl>")
            ):
                noun = section[:-1] if section.endswith("s") else section
                self.scope.report(
                    w, f"duplicate {noun} '{n}' (first defined at {self._at(target.where[n])})", key=True
                )
                continue
            target.items[n] = item
            target.where[n] = w

    def _at(self, where: Where) -> str:
        """``file:line:col`` of an earlier definition, for 'first defined at' messages."""
        pl = self.sources[where.file].locate(where.path) if where.file in self.sources else (0, 0)
        return f"{where.file}:{pl[0]}:{pl[1]}"

    # -- models and variables --------------------------------------------------------------------

    def build_models(self) -> None:
        """The IR of every model (library, included, own), each problem located in its spec."""
        specs = self.raw["models"]
        for n in specs.items:
            w = specs.where.get(n, Where(str(self.path), ("models", n)))
            ir, ds = build_model(
                n,
                specs.items,
                lambda p, msg, w=w: (
                    w.diag(self.sources, msg) if not p else w.child(*p).diag(self.sources, msg)
                ),
            )
            self.c.extend(ds)
            if ir is not None:
                self.models[n] = ir

    def parse_variables(self) -> None:
        """The named variables, their units kept in the scope, cycles among them reported."""
        raw = self.raw["variables"]
        self.scope.names = set(raw.items)
        for n, value in raw.items.items():
            w = raw.where[n]
            if not n.isidentifier() or n.startswith("__"):
                self.scope.report(w, f"'{n}' is not a valid variable name (letters, digits, _)", key=True)
                continue
            vs = value if isinstance(value, VariableSpec) else VariableSpec(value=value)
            vw = w.child("value") if isinstance(value, VariableSpec) else w
            v = parse_value(vs.value, vw, self.scope.without(n), what=f"variable '{n}'")
            if v is not None:
                self.variables[n] = Variable(n, v.expr, vs.min, vs.max, vs.description, w, v.dim)
                if v.dim is not None:
                    self.scope.dims[n] = v.dim
        check_variable_cycles(self.variables, self.scope)

    # -- instances, initial states, noise --------------------------------------------------------

    def expand_instances(self) -> None:
        """Every circuit instance's items, then the targets instances add to top-level drives,
        then the check of the circuits no instance uses."""
        raw = self.raw["instances"]
        for iname, inst in raw.items.items():
            if expand_instance(iname, inst, raw.where[iname], self.raw["circuits"], self.scope, self, raw):
                self.instances[iname] = inst.circuit
        for dn, tg in self.pending_targets.items():
            if dn in self.drives:
                merge_targets(self.drives[dn], tg, self.scope)
        check_unused_circuits(self.raw["circuits"], raw, self.raw["models"].items, self.models, self.scope)

    def apply_initial(self) -> None:
        """The ``initial`` sections (state file, overrides), included files' first (:mod:`.initial`)."""
        for doc, spec in self.fragments:
            if spec.initial is not None:
                apply_initial(
                    spec.initial, Where(doc.file, ("initial",)), self.populations, self.models, self.scope
                )

    def apply_noise(self) -> None:
        """The ``noise`` sections, included files' first (:mod:`neurodsl.lang.noise`)."""
        self.noise = resolve_noise(
            [(sp.noise, Where(d.file, ("noise",))) for d, sp in self.fragments if sp.noise],
            self.populations,
            self.models,
            self.scope,
        )

    # -- the result ------------------------------------------------------------------------------

    def result(self) -> ResolvedNetwork:
        """The resolved network, or :class:`SpecError` with every problem found."""
        # the dangling names too (the graph layer's check would run only once all else is fixed)
        if self.c.has_errors:
            report_dangling_names(
                self.synapses,
                self.drives,
                self.feedback,
                self.attempted | self.loader.pruned_names | self.scope.reported,
                self.scope,
            )
        self.c.raise_if_errors()
        spec = self.main_spec
        return ResolvedNetwork(
            name=spec.name or self.path.stem,
            description=spec.description or "",
            file=str(self.path),
            variables=self.variables,
            models=self.models,
            populations=self.populations,
            synapses=self.synapses,
            drives=self.drives,
            feedback=self.feedback,
            monitors=self.monitors,
            simulation=self.simulation,
            instances=self.instances,
            motors=self.motors,
            body_spec=self.body_spec,
            body_params=self.body_params,
            sources=self.sources,
            files=self.loader.files,
            metadata=dict(spec.metadata),
            warnings=self.c.warnings,
            noise=self.noise,
        )
