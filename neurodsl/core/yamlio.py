"""Safe YAML 1.2 loading that remembers where every value came from.

ruamel.yaml's round-trip loader builds only plain mappings, sequences and scalars (it never
constructs Python objects from tags), and records line/column for each node.  :func:`load_yaml`
turns that tree into plain ``dict``/``list``/scalars plus a :class:`SourceMap` from document
paths to ``(line, col)``, so later layers (pydantic, semantic checks) can report
``file.yaml:line:col: dotted.path: message`` without ever seeing ruamel types.

Limits keep a hostile or broken file from hanging or crashing a command; each is a located error:
:data:`MAX_BYTES` per file, :data:`MAX_DEPTH` levels of nesting, and :data:`MAX_NODES` values
after aliases are expanded (a "billion laughs" alias bomb is refused, not expanded).  Bytes that are
not UTF-8 and characters YAML does not allow (binary garbage) are reported at their line and column.
Only regular files are read, and no more than :data:`MAX_BYTES` of them (:mod:`neurodsl.core.files`:
``/dev/zero``, a FIFO or a ``/proc`` file that reports size 0 cannot exhaust memory or block).
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.reader import ReaderError

from .errors import Diagnostic, SpecError
from .files import read_text_regular

__all__ = [
    "SourceMap",
    "Document",
    "load_yaml",
    "load_yaml_text",
    "load_declared",
    "declares",
    "relocated",
    "MAX_BYTES",
    "MAX_DEPTH",
    "MAX_NODES",
]

#: largest spec file read (bytes); the shipped specs are below 40 kB
MAX_BYTES = 8 * 1024 * 1024
#: deepest nesting of mappings and sequences (the shipped specs: 6)
MAX_DEPTH = 64
#: most values in a document once aliases are expanded
MAX_NODES = 200_000


class _TooBig(Exception):
    def __init__(self, path: tuple, message: str):
        self.path, self.message = path, message


@dataclass
class SourceMap:
    """Maps a path inside a document (tuple of keys/indices) to a 1-based ``(line, col)``."""

    file: str
    positions: dict[tuple, tuple[int, int]] = field(default_factory=dict)
    key_positions: dict[tuple, tuple[int, int]] = field(default_factory=dict)

    def locate(self, path: tuple | list, key: bool = False) -> tuple[int, int]:
        """Position of ``path``; falls back to the nearest enclosing node that has one."""
        p = tuple(path)
        while True:
            if key and p in self.key_positions:
                return self.key_positions[p]
            if p in self.positions:
                return self.positions[p]
            if p in self.key_positions:
                return self.key_positions[p]
            if not p:
                return (1, 1)
            p = p[:-1]

    def diag(self, path, message: str, *, key: bool = False, severity: str = "error") -> Diagnostic:
        line, col = self.locate(path, key=key)
        return Diagnostic(message, self.file, line, col, tuple(path), severity)


@dataclass
class Document:
    """A loaded YAML file: plain data and where each piece of it sits."""

    data: Any
    source: SourceMap
    text: str = ""  # what was parsed (so that nothing reads the file twice)

    @property
    def file(self) -> str:
        return self.source.file


def _plain(node: Any, path: tuple, smap: SourceMap, budget: list | None = None) -> Any:
    """Plain data of a ruamel node; ``budget`` = [values left] bounds the expansion of aliases."""
    if budget is None:
        budget = [MAX_NODES]
    budget[0] -= 1
    if budget[0] < 0:
        raise _TooBig(path[:1], f"more than {MAX_NODES:,} values once aliases are expanded (an alias bomb?)")
    if len(path) > MAX_DEPTH:
        raise _TooBig(path, f"nested more than {MAX_DEPTH} levels deep")
    if isinstance(node, CommentedMap):
        out = {}
        for k, v in node.items():
            kp = path + (str(k),)
            try:
                kl, kc, vl, vc = node.lc.data[k]
                smap.key_positions[kp] = (kl + 1, kc + 1)
                smap.positions[kp] = (vl + 1, vc + 1)
            except (KeyError, AttributeError, ValueError, TypeError):
                pass
            if isinstance(v, (CommentedMap, CommentedSeq)) and kp not in smap.positions:
                smap.positions[kp] = (v.lc.line + 1, v.lc.col + 1)
            out[str(k) if not isinstance(k, (int, float, bool)) else k] = _plain(v, kp, smap, budget)
        return out
    if isinstance(node, CommentedSeq):
        out_l = []
        for i, v in enumerate(node):
            ip = path + (i,)
            try:
                line, col = node.lc.data[i]
                smap.positions[ip] = (line + 1, col + 1)
            except (KeyError, AttributeError, IndexError, TypeError):
                pass
            out_l.append(_plain(v, ip, smap, budget))
        return out_l
    # scalars: ruamel returns str subclasses / ScalarFloat etc.; normalise to builtins
    if isinstance(node, bool) or node is None:
        return node
    if isinstance(node, int):
        return int(node)
    if isinstance(node, float):
        return float(node)
    if isinstance(node, str):
        return str(node)
    # anything else (dates, tagged scalars) is passed as text: the schema will reject it clearly
    return str(node)


def _yaml() -> YAML:
    y = YAML(typ="rt")  # round-trip loader: safe (no object construction) and keeps positions
    y.allow_duplicate_keys = False
    return y


def _line_col(text: str, index: int) -> tuple[int, int]:
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def load_yaml_text(text: str, file: str = "<string>") -> Document:
    """Parse YAML text; syntax errors, and files over the limits, become a :class:`SpecError` with
    the file position."""
    smap = SourceMap(file)
    if len(text) > MAX_BYTES:
        raise SpecError(
            Diagnostic(f"the file is larger than {MAX_BYTES // (1024 * 1024)} MB: not read", file, 1, 1)
        )
    depth = _bracket_depth(text)
    if depth is not None:
        raise SpecError(
            Diagnostic(f"nested more than {MAX_DEPTH} levels deep: not read", file, *_line_col(text, depth))
        )
    try:
        raw = _yaml().load(io.StringIO(text))
    except ReaderError as e:
        where = _line_col(text, e.position) if isinstance(e.position, int) else (0, 0)
        raise SpecError(
            Diagnostic(
                f"not a text file YAML accepts: character {e.character!r} is not allowed (binary data?)",
                file,
                *where,
            )
        ) from None
    except RecursionError:
        raise SpecError(
            Diagnostic(f"nested too deeply to read (more than {MAX_DEPTH} levels allowed)", file, 1, 1)
        ) from None
    except MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (0, 0)
        msg = (e.problem or e.context or "invalid YAML").strip()
        if "duplicate key" in str(e).lower() or "found duplicate key" in msg:
            msg = "duplicate key: " + msg
        raise SpecError(Diagnostic(f"YAML syntax error: {_explain(msg)}", file, line, col)) from None
    except YAMLError as e:
        raise SpecError(Diagnostic(f"YAML error: {e}", file)) from None
    try:
        data = _plain(raw, (), smap) if raw is not None else {}
    except _TooBig as e:
        raise SpecError(smap.diag(e.path, e.message)) from None
    return Document(data, smap, text)


#: what the YAML parser's messages usually mean, in a spec file's terms
_HINTS = (
    (
        "expected <block end>, but found",
        "the indentation does not match the lines above: a key indented more "
        "or less than its siblings, or a missing ':' on the line before",
    ),
    (
        "mapping values are not allowed here",
        "a ':' where a value was expected: a missing space after a ':' "
        "earlier on the line, a missing ',' in {...}, or text to quote",
    ),
    ("could not find expected ':'", "a key without its ':' (or an unclosed quote)"),
    ("found character '\\t' that cannot start any token", "a tab: YAML indents with spaces only"),
    ("while scanning a quoted scalar", "a quote that is never closed"),
    ("found unexpected end of stream", "the file ends inside an unclosed quote or bracket"),
    ("expected ',' or ']'", "a list [...] that is not closed, or a missing ','"),
    ("expected ',' or '}'", "a mapping {...} that is not closed, or a missing ','"),
)


def _explain(msg: str) -> str:
    """The parser's message, with what it usually means in front when we know."""
    for raw, hint in _HINTS:
        if raw in msg:
            return f"{hint} (the parser: {msg})"
    return msg


def _bracket_depth(text: str) -> int | None:
    """Index where flow brackets (``[``, ``{``) first nest deeper than :data:`MAX_DEPTH`, else None —
    checked before parsing, whose recursion a deep flow collection would exhaust.  Brackets inside
    quotes and comments count too: a false alarm needs 64 of them open on purpose."""
    depth = 0
    for i, ch in enumerate(text):
        if ch in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                return i
        elif ch in "]}":
            depth = max(0, depth - 1)
    return None


def load_yaml(path: str | Path) -> Document:
    """Load a YAML file safely, keeping positions: a regular file of at most :data:`MAX_BYTES`
    (:func:`neurodsl.core.files.read_regular`); a missing file is a :class:`SpecError`."""
    text = read_text_regular(path, MAX_BYTES, "a spec")
    if text.startswith("\ufeff"):  # a UTF-8 byte-order mark
        text = text[1:]
    return load_yaml_text(text, str(path))


def declares(text: str, keys) -> bool:
    """Whether ``text`` has one of ``keys`` as a top-level key (a line ``key:`` at column 1, or a
    key of a top-level flow mapping) — checked before the text is parsed."""
    alt = "|".join(re.escape(k) for k in keys)
    return bool(re.search(rf"""(?:^|^\{{\s*|,\s*)["']?(?:{alt})["']?\s*:""", text, re.M))


def load_declared(path: str | Path, keys, what: str) -> Document:
    """:func:`load_yaml` of a file that must declare itself ``what`` by one of its top-level
    ``keys``; one that does not is refused without a word of its content (it may be any file a
    spec's path points at: a password file, say)."""
    text = read_text_regular(path, MAX_BYTES, "a spec")
    if text.startswith("\ufeff"):
        text = text[1:]
    if not declares(text, keys):
        shown = ", ".join(f"'{k}:'" for k in list(keys)[:3])
        raise SpecError(
            Diagnostic(
                f"not {what}: it has none of the top-level keys {what} has ({shown}, ...): not read",
                str(path),
            )
        )
    return load_yaml_text(text, str(path))


def relocated(err: SpecError, src: SourceMap, path: tuple) -> SpecError:
    """``err`` (of loading a file a document names at ``path``) with its problems about the file
    as a whole — no line: a device, a foreign file — located where the document names it."""
    out = [
        d if d.line else src.diag(path, f"{d.file}: {d.message}" if d.file else d.message)
        for d in err.diagnostics
    ]
    return SpecError(out)
