"""A resolved network out to NeuroML2/LEMS: three documents and the list of what was left out.

:func:`export_network` writes, from the loader's resolved network (values evaluated at the
network's variables, equations from the models' IR):

* ``NAME.lems.xml`` (LEMS) — a component type per neuron model and the types of graded
  connections and drive signals (:mod:`.celltypes`), the units they need, and the components:
  one per model with its default values, one per population whose values differ;
* ``NAME.net.nml`` (NeuroML2, valid against the schema) — the network: a population of one cell
  per neurodsl population (its neurodsl name, role and phase kept as ``<property>``), a population
  per drive (a cell whose output is the signal), a ``continuousProjection`` per synapse and per
  drive target, in the spec's order, with its weight;
* ``LEMS_NAME.xml`` — the simulation: duration, step, and an output file with every state
  variable and output.

What a standalone network on its own cannot be given to another simulator is left out and
listed (:attr:`NeuroMLExport.omitted`): feedback pathways (bound to body sensors, or to recorded
files), noise currents, motors and the body section.  A pathway that would not read 0 in a
standalone run says what it would have added.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

from lxml import etree

from ...core.errors import SpecError
from ...core.outputs import claim, write_atomic
from ...core.units import TIME, Dim, parse_quantity
from ...lang.network import ResolvedNetwork
from ...lang.numeric import evaluate
from .celltypes import input_type, model_type, output_type, signal_type
from .ids import (
    CELL_TYPE,
    INIT,
    OUTPUT_COMPONENT,
    OUTPUT_TYPE,
    SIGNAL_CONSTANT,
    SIGNAL_RAMP,
    SIGNAL_STEPS,
    TAG,
    input_component,
    safe_id,
    unique_ids,
)
from .lemsexpr import LemsExportError
from .omit import Omission, omissions
from .units import is_standard, lems_dimension, lems_unit, quantity_text, si_exponents, unit_power

__all__ = ["Omission", "NeuroMLExport", "export_network", "NML_NS", "SCHEMA_VERSION"]

NML_NS = "http://www.neuroml.org/schema/neuroml2"
XSI = "http://www.w3.org/2001/XMLSchema-instance"
SCHEMA_VERSION = "v2.3.1"
E, SE = etree.Element, etree.SubElement


@dataclass
class NeuroMLExport:
    name: str
    files: dict[str, bytes]
    omitted: list[Omission]
    population_ids: dict[str, str]  # neurodsl population -> NeuroML population id
    cell_ids: dict[str, str]  # neurodsl population -> the component its population instantiates
    simulation: str = ""  # the LEMS simulation file's name
    record: dict = field(default_factory=dict)

    def write(self, out_dir: str | Path) -> list[Path]:
        """Write every file (and ``NAME.export.json``) into ``out_dir``, held for this process while
        it writes (:func:`~neurodsl.core.outputs.claim`), each file whole."""
        with claim(out_dir, "neurodsl export") as d:
            paths = [write_atomic(d / fname, data) for fname, data in self.files.items()]
            rec = write_atomic(
                d / f"{self.name}.export.json",
                json.dumps({**self.record, "omitted": [asdict(o) for o in self.omitted]}, indent=1) + "\n",
            )
        return [*paths, rec]


def export_network(
    net: ResolvedNetwork,
    variables: dict | None = None,
    duration_ms: float | None = None,
    dt_ms: float | None = None,
) -> NeuroMLExport:
    """The NeuroML2/LEMS documents of ``net`` (at its variables, with ``variables`` overriding)."""
    env = net.variable_values(variables)
    name = safe_id(net.name)
    try:
        return _Exporter(net, env, name).build(duration_ms, dt_ms)
    except LemsExportError as e:
        raise SpecError(f"{net.file}: cannot export to NeuroML: {e}") from None


class _Exporter:
    def __init__(self, net: ResolvedNetwork, env: dict, name: str):
        self.net, self.env, self.name = net, env, name
        self.models = list(dict.fromkeys(p.model for p in net.populations.values()))
        self.model_ids = unique_ids(self.models)
        taken = set(self.model_ids.values())
        self.pop_ids = unique_ids(list(net.populations), taken)
        taken |= set(self.pop_ids.values())
        self.drive_ids = unique_ids([f"drive_{d}" for d in net.drives], taken)
        self.cell_ids: dict[str, str] = {}
        self.dims: set[Dim] = set()

    def build(self, duration_ms, dt_ms) -> NeuroMLExport:
        lems = self._lems()
        nml = self._network()
        sim_name = f"LEMS_{self.name}.xml"
        duration = float(duration_ms if duration_ms is not None else _ms(self.net.simulation.duration))
        dt = float(dt_ms if dt_ms is not None else _ms(self.net.simulation.dt) / self.net.simulation.substeps)
        sim = self._simulation(duration, dt)
        files = {
            f"{self.name}.lems.xml": _bytes(lems),
            f"{self.name}.net.nml": _bytes(nml),
            sim_name: _bytes(sim),
        }
        omitted = self._omitted()
        record = {
            "network": self.net.name,
            "spec": str(self.net.file),
            "files": list(files),
            "simulation": sim_name,
            "duration_ms": duration,
            "dt_ms": dt,
            "method": "euler",
            "populations": self.pop_ids,
            "cells": self.cell_ids,
            "variables": self.env,
        }
        return NeuroMLExport(self.name, files, omitted, self.pop_ids, self.cell_ids, sim_name, record)

    # -- the LEMS file: types and components ------------------------------------------------

    def _lems(self) -> etree._Element:
        root = E("Lems", description=f"neurodsl export of {self.net.name}: component types and components")
        types = []
        for m in self.models:
            ct, used = model_type(self.net.models[m], CELL_TYPE + self.model_ids[m])
            types.append(ct)
            self.dims |= used
        synapse_types = list(
            dict.fromkeys(k for m in self.models for k in self.net.models[m].input_kinds.values())
        )
        types += [output_type(), *(input_type(k) for k in synapse_types)]
        types += self._signal_types()
        self._declare_dims(root)
        root.extend(types)
        for m in self.models:
            SE(
                root,
                "Component",
                id=self.model_ids[m],
                type=CELL_TYPE + self.model_ids[m],
                **self._values(m, self.net.models[m].param_defaults, self.net.models[m].state_init),
            )
        for pname, pop in self.net.populations.items():
            params = {k: float(evaluate(v.expr, self.env)) for k, v in pop.params.items()}
            init = {k: float(evaluate(v.expr, self.env)) for k, v in pop.init.items()}
            ir = self.net.models[pop.model]
            if all(_same(params[k], ir.param_defaults[k]) for k in params) and all(
                _same(init[k], ir.state_init[k]) for k in init
            ):
                self.cell_ids[pname] = self.model_ids[pop.model]
                continue
            cid = self.cell_ids[pname] = f"{self.pop_ids[pname]}_cell"
            SE(
                root,
                "Component",
                id=cid,
                type=CELL_TYPE + self.model_ids[pop.model],
                **self._values(pop.model, {**ir.param_defaults, **params}, {**ir.state_init, **init}),
            )
        SE(root, "Component", id=OUTPUT_COMPONENT, type=OUTPUT_TYPE)
        for k in synapse_types:
            SE(root, "Component", id=input_component(k), type=f"nd_input_{safe_id(k)}")
        for dname, drive in self.net.drives.items():
            SE(
                root,
                "Component",
                id=self.drive_ids[f"drive_{dname}"] + "_signal",
                **self._signal(drive.signal),
            )
        return root

    def _values(self, model: str, params: dict, init: dict) -> dict[str, str]:
        ir = self.net.models[model]
        out = {p: quantity_text(float(params[p]), ir.param_dims[p]) for p in ir.params}
        out.update({INIT + s: quantity_text(float(init[s]), ir.state_dims[s]) for s in ir.state})
        return out

    def _signal_types(self) -> list:
        kinds = []
        for d in self.net.drives.values():
            s = d.signal
            kinds.append(("ramp", 0) if s.ramp else ("steps", len(s.steps)) if s.steps else ("constant", 0))
        return [signal_type(k, n) for k, n in dict.fromkeys(kinds)]

    def _signal(self, sig) -> dict[str, str]:
        v = lambda e: repr(float(evaluate(e, self.env))).replace("e+", "e")  # noqa: E731
        attrs = {"value": v(sig.value)}
        if sig.ramp:
            t0, t1, to = sig.ramp
            return {"type": SIGNAL_RAMP, **attrs, "start": _ms_text(t0), "end": _ms_text(t1), "to": v(to)}
        if sig.steps:
            for k, (t, val) in enumerate(sig.steps, start=1):
                attrs[f"at{k}"], attrs[f"value{k}"] = _ms_text(t), v(val)
            return {"type": f"{SIGNAL_STEPS}{len(sig.steps)}", **attrs}
        return {"type": SIGNAL_CONSTANT, **attrs}

    def _declare_dims(self, root: etree._Element) -> None:
        """Dimension and Unit elements for the dimensions NeuroML's core does not name."""
        for d in sorted((d for d in self.dims if not is_standard(d)), key=lambda d: lems_dimension(d)):
            si = si_exponents(d)
            SE(root, "Dimension", name=lems_dimension(d), **{k: str(e) for k, e in zip("mltiknj", si) if e})
            SE(root, "Unit", symbol=lems_unit(d), dimension=lems_dimension(d), power=str(unit_power(d)))

    # -- the NeuroML network -------------------------------------------------------------------

    def _network(self) -> etree._Element:
        root = E(f"{{{NML_NS}}}neuroml", nsmap={None: NML_NS, "xsi": XSI}, id=self.name)
        root.set(
            f"{{{XSI}}}schemaLocation",
            f"{NML_NS} https://raw.github.com/NeuroML/NeuroML2/development/"
            f"Schemas/NeuroML2/NeuroML_{SCHEMA_VERSION}.xsd",
        )
        SE(root, "notes").text = (
            f"Exported by neurodsl from {Path(self.net.file).name} ({self.net.name}). "
            f"{' '.join((self.net.description or '').split())}"
        )
        net = SE(root, "network", id="net")
        for pname, pop in self.net.populations.items():
            props = {
                "name": pname,
                "model": pop.model,
                "role": pop.role,
                "phase": pop.phase,
                "description": pop.description,
            }
            _population(net, self.pop_ids[pname], self.cell_ids[pname], props)
        for dname in self.net.drives:
            did = self.drive_ids[f"drive_{dname}"]
            _population(net, did, did + "_signal", {"name": dname, "kind": "drive"})
        for k, s in enumerate(self.net.synapses):
            self._projection(
                net,
                f"syn_{k}",
                self.pop_ids[s.source],
                self.cell_ids[s.source],
                s.target,
                s.type,
                float(evaluate(s.weight, self.env)),
            )
        for dname, drive in self.net.drives.items():
            did = self.drive_ids[f"drive_{dname}"]
            for k, (target, gain, _) in enumerate(drive.targets):
                self._projection(
                    net,
                    f"{did}__{k}",
                    did,
                    did + "_signal",
                    target,
                    drive.type_of(target),
                    float(evaluate(gain, self.env)),
                )
        return root

    def _projection(self, net, pid, pre_pop, pre_cell, target, syn_type, weight) -> None:
        post = self.pop_ids[target]
        proj = SE(
            net, "continuousProjection", id=pid, presynapticPopulation=pre_pop, postsynapticPopulation=post
        )
        SE(
            proj,
            "continuousConnectionInstanceW",
            id="0",
            preCell=f"../{pre_pop}/0/{pre_cell}",
            postCell=f"../{post}/0/{self.cell_ids[target]}",
            preComponent=OUTPUT_COMPONENT,
            postComponent=input_component(syn_type),
            weight=repr(weight).replace("e+", "e"),
        )

    # -- the simulation ------------------------------------------------------------------------

    def _simulation(self, duration: float, dt: float) -> etree._Element:
        root = E("Lems")
        SE(root, "Target", component="sim")
        for f in (
            "Cells.xml",
            "Networks.xml",
            "Simulation.xml",
            f"{self.name}.lems.xml",
            f"{self.name}.net.nml",
        ):
            SE(root, "Include", file=f)
        sim = SE(root, "Simulation", id="sim", length=_ms_text(duration), step=_ms_text(dt), target="net")
        out = SE(sim, "OutputFile", id="traces", fileName=f"{self.name}.traces.dat")
        for pname, pop in self.net.populations.items():
            pid, cid = self.pop_ids[pname], self.cell_ids[pname]
            for s in [*self.net.models[pop.model].state, "out"]:
                SE(out, "OutputColumn", id=f"{pid}__{s}", quantity=f"{pid}/0/{cid}/{s}")
        return root

    def _omitted(self) -> list[Omission]:
        return omissions(self.net, self.env)


def _population(net, pid: str, component: str, props: dict) -> None:
    pop = SE(net, "population", id=pid, component=component, size="1", type="populationList")
    for key, value in props.items():
        if value:
            SE(pop, "property", tag=TAG[key], value=str(value))
    inst = SE(pop, "instance", id="0")
    SE(inst, "location", x="0", y="0", z="0")


def _same(a: float, b: float) -> bool:
    return repr(float(a)) == repr(float(b))


def _ms(text) -> float:

    return parse_quantity(text).to(TIME, "time")


def _ms_text(v: float) -> str:
    return repr(float(v)).replace("e+", "e") + "ms"


def _bytes(root: etree._Element) -> bytes:
    return etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="UTF-8")
