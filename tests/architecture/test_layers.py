"""The package's layers, held against its imports: each folder imports only the folders below it
(``docs/design/architecture.md``), the language and the bodies do not know each other, and no module
imports itself round a circle — function-level imports included.  And its pieces fit on a screen:
no module much longer than 400 lines, no function longer than 80 lines or of more than
:data:`MAX_STATEMENTS` statements (every statement in its body, nested ones included, counted with
``ast``; the kernel templates, whose shape the generator fixes, only by lines), so that a long
function cannot pass by being packed."""

import ast
from collections import defaultdict
from pathlib import Path

import networkx as nx
import pytest

PKG = Path(__file__).resolve().parents[2] / "neurodsl"

#: folder -> its floor; a folder may import only folders on lower floors (lang and body share one)
FLOORS = {
    "core": 0,
    "lang": 1,
    "body": 1,
    "graph": 2,
    "compile": 3,
    "integrate": 4,
    "couple": 5,
    "interchange": 5,
    "analysis": 6,
    "plots": 7,
    "tune": 8,
    "experiments": 9,
    "compare": 10,
    "cli": 11,
}
#: template files read as text by the generators, not imported as modules
TEMPLATES = ("compile/kernels/runtime.py", "compile/kernels/steps.py", "couple/kernels/lockstep.py")
#: the most statements a function may hold (the longest, lang/expr.py:_translate, has 59)
MAX_STATEMENTS = 60


def _module(f: Path) -> str:
    parts = list(f.relative_to(PKG.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports() -> dict[str, set[str]]:
    out: dict[str, set[str]] = defaultdict(set)
    for f in PKG.rglob("*.py"):
        if f.relative_to(PKG).as_posix() in TEMPLATES:
            continue
        mod = _module(f)
        pkg = mod if f.name == "__init__.py" else mod.rsplit(".", 1)[0]
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                if not target.startswith("neurodsl"):
                    continue
                if node.module is None:  # from . import x: x is a module
                    out[mod].update(f"{target}.{a.name}" for a in node.names)
                else:
                    out[mod].add(target)
            elif isinstance(node, ast.Import):
                out[mod].update(a.name for a in node.names if a.name.startswith("neurodsl"))
    return out


def _folder(mod: str) -> str | None:
    parts = mod.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and parts[1] in FLOORS) else None


def test_every_folder_has_a_floor():
    folders = {p.name for p in PKG.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert folders == set(FLOORS), "a new folder needs its floor in FLOORS and in docs/design/architecture.md"


def test_no_import_goes_up_or_sideways():
    bad = []
    for mod, targets in _imports().items():
        a = _folder(mod)
        if a is None:
            continue  # neurodsl/__init__.py and __main__ face the user: they may import anything
        for t in targets:
            b = _folder(t)
            if b is None or b == a:
                continue
            if FLOORS[b] >= FLOORS[a]:
                bad.append(f"{mod} -> {t} ({a} floor {FLOORS[a]}, {b} floor {FLOORS[b]})")
    assert not bad, "\n".join(sorted(bad))


def test_no_import_circles():
    G = nx.DiGraph()
    for mod, targets in _imports().items():
        for t in targets:
            G.add_edge(mod, t)
    # 'from .x import name' names a module or a package's attribute: fold unknown names onto their module
    known = {_module(f) for f in PKG.rglob("*.py")}
    H = nx.DiGraph()
    for a, b in G.edges:
        while b not in known and "." in b:
            b = b.rsplit(".", 1)[0]
        if a != b:
            H.add_edge(a, b)
    cycles = list(nx.simple_cycles(H))
    assert not cycles, cycles[:5]


@pytest.mark.parametrize("limit, kind", [(80, "function"), (400, "module")])
def test_functions_and_modules_fit_on_a_screen(limit, kind):
    long = []
    for f in PKG.rglob("*.py"):
        text = f.read_text(encoding="utf-8")
        if kind == "module":
            n = len(text.splitlines())
            if n > limit + 10:  # ~400
                long.append(f"{f.relative_to(PKG)}: {n} lines")
            continue
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > limit:
                    long.append(f"{f.relative_to(PKG)}:{node.lineno} {node.name}: {n} lines")
    assert not long, "\n".join(long)


def _statements(fn: ast.AST) -> int:
    """The statements in a function's body, nested ones included (its docstring is one)."""
    return sum(isinstance(n, ast.stmt) for n in ast.walk(fn)) - 1


def test_functions_are_not_packed():
    dense = []
    for f in PKG.rglob("*.py"):
        if f.relative_to(PKG).as_posix() in TEMPLATES:
            continue
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = _statements(node)
                if n > MAX_STATEMENTS:
                    dense.append(f"{f.relative_to(PKG)}:{node.lineno} {node.name}: {n} statements")
    assert not dense, "\n".join(dense)
