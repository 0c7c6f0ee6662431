"""Run an exported network in pyLEMS (the optional ``neuroml`` extra) and read its traces.

pyLEMS 0.6.9 integrates a LEMS model with forward Euler (``x += dt * dx/dt``), one component
after another in the order of the model tree, and it has no ``Tunnel``: the structure NeuroML's
``continuousConnectionInstanceW`` is defined by (``Networks.xml``), which makes the pre- and
post-synaptic components of a graded connection at its two cells and makes each the other's
``peer``.  pyLEMS refuses such a model ("Tunnel is not yet supported").  :func:`run_pylems`
therefore hands pyLEMS the network without its ``continuousProjection``\\ s and then does, for
each connection, what the Tunnel says, with pyLEMS's own calls (the ones it uses for the
receivers of event connections): ``build_runnable`` of the two components at their cells,
``add_attachment`` and ``add_child`` (so they are stepped with the cell), ``peer`` and the
connection's ``weight`` set.  pyLEMS also refuses ``InstanceRequirement`` (the declaration that a
component has a ``peer``), so its working copy of the types goes without those declarations.  Every
number is then computed by pyLEMS.

Because pyLEMS steps one cell after another, a post-synaptic component reads its peer's output
as computed at the peer's own step: one or two steps old, depending on the order of the cells —
an O(dt) difference from neurodsl's synchronous Euler, which the comparison measures.  (At the
start, pyLEMS computes the derived variables before ``OnStart`` has set the initial state, and a
pre-synaptic component before its cell; after pyLEMS's start-up the runner computes every derived
variable again, three passes down the tree, so the first step reads the initial outputs, as
neurodsl's does.)
"""

from __future__ import annotations

import contextlib
import io
import shutil
import tempfile
from pathlib import Path

import numpy as np
from lxml import etree

from .xmlsafe import parse_xml

__all__ = ["run_pylems", "core_types_dir"]


def core_types_dir() -> str:
    """The NeuroML2 core LEMS definitions (extracted from pyNeuroML's bundled jNeuroML jar, no Java)."""
    from pyneuroml.utils import extract_lems_definition_files

    with contextlib.redirect_stdout(io.StringIO()):
        return extract_lems_definition_files()


def _split_network(sim_file: Path, work: Path) -> list[dict]:
    """Copy the export into ``work`` with the network's continuous projections taken out; return them."""
    nml_ns = "{http://www.neuroml.org/schema/neuroml2}"
    conns = []
    for f in sim_file.parent.iterdir():
        if f.suffix not in (".xml", ".nml"):
            continue
        root = parse_xml(f)
        if f.suffix != ".nml":
            for req in list(root.iter("InstanceRequirement")):  # pyLEMS refuses them; the peers are set below
                req.getparent().remove(req)
            (work / f.name).write_bytes(etree.tostring(root))
            continue
        for net in root.iter(nml_ns + "network"):
            for proj in list(net.iter(nml_ns + "continuousProjection")):
                for c in proj:
                    if c.tag == nml_ns + "continuousConnectionInstanceW":
                        conns.append(
                            {
                                "pre": c.get("preCell"),
                                "post": c.get("postCell"),
                                "weight": float(c.get("weight")),
                                "pre_component": c.get("preComponent"),
                                "post_component": c.get("postComponent"),
                            }
                        )
                net.remove(proj)
        (work / f.name).write_bytes(etree.tostring(root))
    return conns


def _connect(builder, resolved, network_runnable, conns: list[dict]) -> list:
    """The Tunnel of each continuous connection, by pyLEMS's own calls (see the module doc);
    returns the pre-synaptic components."""
    pres = []
    for c in conns:
        pre_cell = network_runnable.resolve_path(c["pre"][3:])
        post_cell = network_runnable.resolve_path(c["post"][3:])
        pre = builder.build_runnable(resolved.fat_components[c["pre_component"]], pre_cell)
        post = builder.build_runnable(resolved.fat_components[c["post_component"]], post_cell)
        for cell, comp in ((pre_cell, pre), (post_cell, post)):
            cell.add_attachment(comp)
            cell.add_child(comp.id, comp)
        pre.peer, post.peer = post, pre
        post.weight = post.weight_shadow = c["weight"]
        pres.append(pre)
    return pres


#: how pyLEMS's runnables are stepped: its own depth-first order, or every derived variable from the
#: same state and then every state (:func:`_run_synchronous`)
SCHEDULES = ("pylems", "synchronous")


def run_pylems(
    sim_file: str | Path, quantities: list[str] | None = None, schedule: str = "pylems"
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Run the LEMS simulation file of an export; (time in ms, quantity path -> values in SI).
    ``schedule``: one of :data:`SCHEDULES` (see :func:`_run_synchronous`)."""
    if schedule not in SCHEDULES:
        raise ValueError(f"unknown schedule '{schedule}' (schedules: {', '.join(SCHEDULES)})")
    from lems.model.model import Model
    from lems.sim.build import SimulationBuilder

    sim_file = Path(sim_file)
    work = Path(tempfile.mkdtemp(prefix="neurodsl_pylems_"))
    core = core_types_dir()
    try:
        conns = _split_network(sim_file, work)
        with contextlib.redirect_stdout(io.StringIO()):
            model = Model(include_includes=True)
            model.add_include_directory(core)
            model.import_from_file(str(work / sim_file.name))
            resolved = model.resolve()
            builder = SimulationBuilder(resolved)
            sim = builder.build()
            net_runnable = _network_runnable(sim)
            _connect(builder, resolved, net_runnable, conns)
            sim.init_run()
            _settle(sim)
            if schedule == "synchronous":
                _run_synchronous(sim)
            else:
                while sim.step():
                    pass
        return _recordings(sim)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        shutil.rmtree(Path(core).parent, ignore_errors=True)


def _recordings(sim) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    out, t = {}, None
    queue = list(sim.runnables.values())
    while queue:
        r = queue.pop(0)
        queue += list(r.children.values()) + list(r.array)
        for rec in r.recorded_variables:
            if rec.full_path in out:
                continue
            vals = np.array([v for _, v in rec.values])
            out[rec.full_path] = vals
            if t is None:
                t = np.array([x for x, _ in rec.values]) * 1e3
    return t, out


def _walk(sim):
    queue = list(sim.runnables.values())
    while queue:
        r = queue.pop(0)
        yield r
        queue = list(r.uchildren.values()) + list(r.array) + queue


def _settle(sim, passes: int = 3) -> None:
    """The derived variables at the start, from the initial states (see the module doc)."""
    for _ in range(passes):
        for r in _walk(sim):
            if getattr(r, "update_derived_variables", None):
                r.update_derived_variables(r)
                r.update_shadow_variables()


def _run_synchronous(sim, passes: int = 4) -> None:
    """Forward Euler with every input computed from one state, as neurodsl's Euler does: per step,
    pyLEMS's derived variables of every runnable (``passes`` times over the tree, so that a cell's
    output reaches a connection, its peer and the receiving cell's input in one step), then pyLEMS's
    state update of every runnable, then its recordings.  Every value is computed by the code
    pyLEMS generated from the exported LEMS; only the order of the calls is not pyLEMS's own
    (depth-first: each cell is updated before the next one reads it).  Rate models only: a
    runnable with regimes or event handlers is refused."""
    rs = list(_walk(sim))
    for r in rs:
        if (
            r.current_regime
            or getattr(r, "run_preprocessing_event_handlers", None)
            or getattr(r, "run_postprocessing_event_handlers", None)
        ):
            raise ValueError(f"{r.id}: the synchronous schedule steps rate models without regimes or events")
    dt, total = rs[0].time_step, rs[0].time_total
    derived = [r for r in rs if getattr(r, "update_derived_variables", None)]
    states = [r for r in rs if getattr(r, "update_state_variables", None)]
    for _ in range(int(round(total / dt))):
        for _ in range(passes):
            for r in derived:
                r.update_derived_variables(r)
                r.update_shadow_variables()
        for r in states:
            r.update_state_variables(r, dt)
            r.update_shadow_variables()
        for r in rs:
            r.record_variables()
            r.time_completed += dt


def _network_runnable(sim):
    """The runnable of the simulated network (the target of the Simulation element)."""
    for r in sim.runnables.values():
        if r.component.type in ("network", "networkWithTemperature"):
            return r
        for child in r.children.values():
            if child.component.type in ("network", "networkWithTemperature"):
                return child
    raise ValueError("the LEMS model has no network to connect")
