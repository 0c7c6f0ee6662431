"""Reading XML safely: lxml without entities, DTDs or the network, of regular files only and never
past a limit in bytes read (:func:`neurodsl.core.files.read_regular`: a device, a FIFO, a directory
is refused before it is read)."""

from __future__ import annotations

from pathlib import Path

from lxml import etree

from ...core.errors import SpecError
from ...core.files import read_regular

__all__ = ["parse_xml", "XMLReadError", "MAX_BYTES"]

MAX_BYTES = 64 * 1024 * 1024


class XMLReadError(ValueError):
    """A file that is not well-formed, too large, or uses what the reader refuses (entities, DTDs)."""

    def __init__(self, message: str, line: int = 0):
        self.line = line
        super().__init__(message)


def parse_xml(path: str | Path) -> etree._Element:
    """The root element of ``path``: no entity resolution, no DTD loading, no network access."""
    p = Path(path)
    try:
        data = read_regular(p, MAX_BYTES, "a NeuroML/LEMS document")
    except SpecError as e:
        raise XMLReadError(e.diagnostics[0].message) from None
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise XMLReadError(f"{p.name}: document type declarations and entities are not read")
    try:
        return etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        raise XMLReadError(f"{p.name}: not well-formed XML: {e.msg}", e.lineno or 0) from None
