"""A NeuroML2/LEMS rate network back to a neurodsl spec (``neurodsl import``).

Reads the LEMS simulation file and the local files it includes (XML read safely, :mod:`.xmlsafe`;
NeuroML's own core files are known and skipped), and writes the network as neurodsl YAML:

* each cell ``ComponentType`` as a model: parameters and states with their dimensions (defaults
  from the model's component), inputs from the sums over ``ndin_K`` attachments, derived
  quantities, equations and the output from the LEMS expressions (:func:`.lemsexpr.parse_lems`,
  a whitelisted parser; the exporter's ``ndx_*`` conditionals back into the calls they came from);
* each population with its neurodsl name, role and phase (the ``neurodsl:*`` properties) and the
  values in which its component differs from its model's defaults;
* each ``continuousProjection`` from a cell as a synapse, each from a drive's signal cell as a
  target of that drive, in the document's order.

The reading follows neurodsl's export conventions (``docs/reference/neuroml.md``, "Import"); a document
written otherwise is refused with a located message, never guessed at.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from ...core.errors import Diagnostic, SpecError
from .importmodel import fail as _fail
from .importnet import build_spec
from .units import STANDARD_DIMS, UnitLookupError
from .xmlsafe import XMLReadError, parse_xml

__all__ = ["import_document", "CORE_FILES"]

CORE_FILES = {
    "Cells.xml",
    "Networks.xml",
    "Simulation.xml",
    "Synapses.xml",
    "Inputs.xml",
    "Channels.xml",
    "NeuroMLCoreDimensions.xml",
    "NeuroMLCoreCompTypes.xml",
    "NeuroML2CoreTypes.xml",
    "PyNN.xml",
}
_NML = "{http://www.neuroml.org/schema/neuroml2}"
_MAX_FILES = 64


@dataclass
class _Doc:
    types: dict = field(default_factory=dict)  # name -> (element, file)
    components: dict = field(default_factory=dict)  # id -> (element, file)
    units: dict = field(default_factory=dict)  # symbol -> (si, power, scale)
    network: tuple | None = None
    simulation: tuple | None = None


def _read(path: Path, doc: _Doc, seen: set) -> None:
    if path.name in seen:
        return
    if len(seen) >= _MAX_FILES:
        raise SpecError(f"{path}: more than {_MAX_FILES} included files")
    seen.add(path.name)
    try:
        root = parse_xml(path)
    except (XMLReadError, OSError) as e:
        raise SpecError(Diagnostic(str(e), str(path), getattr(e, "line", 0))) from None
    for el in root:
        if not isinstance(el.tag, str):
            continue
        tag = etree.QName(el).localname
        if tag == "Include" or tag == "include":
            name = el.get("file") or el.get("href") or ""
            target = (path.parent / name).resolve()
            if Path(name).name in CORE_FILES and not target.exists():
                continue
            if "://" in name or not target.is_relative_to(path.parent.resolve()):
                raise _fail(path, el, f"only files beside the document are read, not '{name}'")
            _read(target, doc, seen)
        elif tag == "ComponentType":
            doc.types[el.get("name")] = (el, path)
        elif tag == "Component":
            doc.components[el.get("id")] = (el, path)
        elif tag == "Unit":
            doc.units[el.get("symbol")] = (
                _si_of(doc, el.get("dimension")),
                int(el.get("power", "0")),
                float(el.get("scale", "1")),
            )
        elif tag == "Dimension":
            doc.units["__dim__" + el.get("name")] = (tuple(int(el.get(k, "0")) for k in "mltiknj"), 0, 1.0)
        elif tag == "network":
            doc.network = (el, path)
        elif tag == "Simulation":
            doc.simulation = (el, path)


def _si_of(doc: _Doc, dimension: str) -> tuple:
    for si, (name, _, _) in STANDARD_DIMS.items():
        if name == dimension:
            return si
    if "__dim__" + dimension in doc.units:
        return doc.units["__dim__" + dimension][0]
    raise UnitLookupError(f"unknown dimension '{dimension}'")


def _units(doc: _Doc) -> dict:
    units = {sym: (si, power, 1.0) for si, (_, sym, power) in STANDARD_DIMS.items() if sym}
    units.update(
        {
            "s": ((0, 0, 1, 0, 0, 0, 0), 0, 1.0),
            "V": ((1, 2, -3, -1, 0, 0, 0), 0, 1.0),
            "nA": ((0, 0, 0, 1, 0, 0, 0), -9, 1.0),
            "uS": ((-1, -2, 3, 2, 0, 0, 0), -6, 1.0),
        }
    )
    units.update({k: v for k, v in doc.units.items() if not k.startswith("__dim__")})
    return units


def import_document(path: str | Path) -> dict:
    """The neurodsl spec (plain data, ready for YAML) of a LEMS simulation file of a rate network."""
    path = Path(path)
    doc = _Doc()
    _read(path, doc, set())
    if doc.network is None:
        raise SpecError(Diagnostic("no <network> in the document or the files it includes", str(path)))
    return build_spec(doc, _units(doc), path)
