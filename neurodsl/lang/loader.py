"""Reading spec files: the built-in model library, a network file and its includes.

The loader turns files into validated :class:`~neurodsl.lang.schema.NetworkSpec` fragments and
keeps the source maps that every later diagnostic is located with.  What the fragments mean is
resolved afterwards (:mod:`neurodsl.lang.resolve`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Optional

from pydantic import ValidationError

from ..core.errors import Collector, Diagnostic, SpecError, did_you_mean
from ..core.validation import not_declared, pydantic_diagnostics
from ..core.yamlio import Document, SourceMap, load_declared, load_yaml
from .network import Where
from .schema import NetworkSpec

__all__ = [
    "Loader",
    "Section",
    "library_docs",
    "library_models",
    "map_include_files",
    "includers",
    "NETWORK_KEYS",
]

#: the top-level keys of a network file: a file with none of them is not read as one
NETWORK_KEYS = tuple(NetworkSpec.model_fields)


_LIBRARY_CACHE: dict[str, Any] = {}


def library_docs() -> list[tuple[Document, NetworkSpec]]:
    """The built-in model library (``neurodsl/lang/library/*.yaml``), read once per process."""
    if "docs" not in _LIBRARY_CACHE:
        out = []
        lib = resources.files("neurodsl.lang") / "library"
        for entry in sorted(lib.iterdir(), key=lambda p: p.name):
            if entry.name.endswith(".yaml"):
                with resources.as_file(entry) as path:
                    doc = load_yaml(path)
                    doc.source.file = f"<neurodsl>/library/{entry.name}"
                out.append((doc, NetworkSpec.model_validate(doc.data)))
        _LIBRARY_CACHE["docs"] = out
    return _LIBRARY_CACHE["docs"]


def library_models() -> dict[str, str]:
    """Name → description of every built-in neuron model."""
    out = {}
    for _, spec in library_docs():
        for n, m in spec.models.items():
            out[n] = (m.description or "").strip()
    return out


class Loader:
    """Reads a network file and its includes, collecting every problem instead of stopping.

    ``read`` returns the fragments in merge order (included files before the file including
    them), each a document and its validated spec; a document that fails validation is kept
    pruned of its bad entries (:meth:`_pruned`) so that the rest is still resolved and checked.
    """

    def __init__(self) -> None:
        self.c = Collector()
        self.sources: dict[str, SourceMap] = {}
        self.files: list[str] = []
        self.pruned_names: set[str] = set()  # entries dropped because their structure was invalid
        self.include_failed = False

    def _pruned(self, doc: Document, err) -> Optional[NetworkSpec]:
        """The document without the entries that failed validation, so that the rest can still be
        resolved and its problems reported in the same pass (their errors are already collected).

        Unknown keys are dropped; an entry with a wrong value is dropped whole (a population, a
        drive...), a list section with a bad item is dropped whole (so later items keep their
        positions).  Names dropped are remembered: references to them are not reported again."""
        data = copy.deepcopy(doc.data)
        for _ in range(8):
            for e in err.errors(include_url=False):
                loc = [x for x in e["loc"]]
                cur, path = data, []
                for part in loc:  # the part of loc that exists in the data
                    if isinstance(cur, dict) and part in cur:
                        path.append(part)
                        cur = cur[part]
                    elif isinstance(cur, list) and isinstance(part, int) and 0 <= part < len(cur):
                        path.append(part)
                        cur = cur[part]
                    else:
                        break
                if not path:
                    continue
                if isinstance(data.get(path[0]), list):
                    data[path[0]] = []  # a list section: drop it whole
                    continue
                if e["type"] == "extra_forbidden" and len(path) == len(
                    [x for x in loc if not (isinstance(x, str) and "[" in x)]
                ):
                    target_path = path  # the unknown key itself
                else:
                    target_path = path[:2] if len(path) >= 2 else path[:1]
                parent = data
                for part in target_path[:-1]:
                    parent = parent[part] if isinstance(parent, (dict, list)) else parent
                if isinstance(parent, dict) and target_path[-1] in parent:
                    if len(target_path) == 2 and target_path[0] in (
                        "populations",
                        "circuits",
                        "drives",
                        "feedback",
                        "models",
                        "variables",
                        "instances",
                    ):
                        self.pruned_names.add(str(target_path[1]))
                    del parent[target_path[-1]]
            try:
                return NetworkSpec.model_validate(data)
            except ValidationError as err2:
                err = err2
        return None

    # -- files and includes ------------------------------------------------------------------
    def read(
        self, path: Path, stack: tuple[Path, ...], where: Optional[Where], without: frozenset = frozenset()
    ) -> list[tuple[Document, NetworkSpec]]:
        """``path`` and its includes, included files first; ``without``: resolved paths of files
        ``path`` includes that are left out (an include entry's ``without``)."""
        rp = path.resolve()
        if rp in stack:
            chain = " -> ".join(str(p.name) for p in (*stack, rp))
            self.c.add(
                where.diag(self.sources, f"include cycle: {chain}")
                if where
                else Diagnostic(f"include cycle: {chain}", str(path))
            )
            return []
        try:
            # a file a spec names must declare itself; the one a command is given is parsed first
            doc = load_declared(path, NETWORK_KEYS, NetworkSpec.file_kind) if where else load_yaml(path)
        except SpecError as e:
            d = e.diagnostics[0]
            if where and "no such file" in d.message:
                self.c.add(where.diag(self.sources, f"included file not found: {path}"))
            elif where and not d.line:
                self.c.add(where.diag(self.sources, f"{path}: {d.message}"))  # about the file as a whole
            else:
                self.c.extend(e.diagnostics)
            return []
        self.sources[doc.file] = doc.source
        if str(path) not in self.files:
            self.files.append(str(path))
        if not isinstance(doc.data, dict):
            self.c.add(doc.source.diag((), "a network file must be a mapping at the top level"))
            return []
        if doc.data and not set(map(str, doc.data)) & set(NETWORK_KEYS):
            self.c.add(not_declared(doc.file, NetworkSpec))  # any file: not a word of it quoted
            return []
        try:
            spec = NetworkSpec.model_validate(doc.data)
        except ValidationError as err:
            self.c.extend(pydantic_diagnostics(err, doc, NetworkSpec))
            spec = self._pruned(doc, err)
            if spec is None:
                return []
        out: list[tuple[Document, NetworkSpec]] = []
        left_out = set()
        for i, inc in enumerate(spec.include):
            file, skip = (inc, []) if isinstance(inc, str) else (inc.file, inc.without)
            ip = path.parent / file
            if ip.resolve() in without:
                left_out.add(ip.resolve())
                continue
            got = self.read(
                ip,
                (*stack, rp),
                Where(doc.file, ("include", i)),
                frozenset((ip.parent / w).resolve() for w in skip),
            )
            if not got:
                self.include_failed = True  # names it defines would be reported as unknown: stop here
            out += got
        for w in sorted(without - left_out):
            self.c.add(
                where.child("without").diag(
                    self.sources,
                    f"{path.name} does not include {w} (so 'without' cannot leave it out)"
                    + did_you_mean(
                        w.name, [Path(x if isinstance(x, str) else x.file).name for x in spec.include]
                    ),
                )
            )
        out.append((doc, spec))
        return out


@dataclass
class Section:
    """One named section merged over all fragments: name → spec entry, and where each was written."""

    items: dict[str, Any] = field(default_factory=dict)
    where: dict[str, Where] = field(default_factory=dict)


def map_include_files(include, fn) -> object:
    """A spec's ``include`` (a file, or a list of files and ``{file, without}`` entries, as loaded
    YAML) with every entry's file replaced by ``fn(file)``, in place where it is a list or mapping
    (comments of a round-trip document are kept).  ``without`` names files relative to the included
    file, so it stays as it is."""
    if isinstance(include, str):
        return fn(include)
    for i, entry in enumerate(include):
        if isinstance(entry, str):
            include[i] = fn(entry)
        elif hasattr(entry, "keys") and isinstance(entry.get("file"), str):
            entry["file"] = fn(entry["file"])
    return include


def includers(path: str | Path, limit: int = 3) -> list[Path]:
    """Network files beside ``path`` or one folder up that include it (at most ``limit``, by
    name): where a part — a file that is not a network on its own, such as an interlimb coupling
    — is checked in context."""
    target = Path(path).resolve()
    out = []
    for folder in (target.parent, target.parent.parent):
        for cand in sorted(folder.glob("*.yaml")):
            if cand.resolve() == target or target.name not in cand.read_text(
                encoding="utf-8", errors="replace"
            ):
                continue
            try:
                inc = load_yaml(cand).data.get("include", [])
            except (SpecError, AttributeError):
                continue
            found = []
            map_include_files(inc if isinstance(inc, (list, str)) else [], lambda f: found.append(f) or f)
            if any((cand.parent / f).resolve() == target for f in found if isinstance(f, str)):
                out.append(cand)
                if len(out) >= limit:
                    return out
    return out
