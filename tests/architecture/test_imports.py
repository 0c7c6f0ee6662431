"""Imports sit at the top of their module: what a module needs is read in one place, and a missing
or circular import fails when the module is loaded, not in the middle of a run.

Three kinds of import may sit inside a function instead:

* a heavy dependency, imported where it is used so that loading and checking a spec (and
  ``import neurodsl``) does not pay for it: a package of :data:`HEAVY`, or a module of neurodsl
  that imports one at its top (itself or through the top-level imports of the modules it
  imports) — the MuJoCo cat, the figures, the Dask executor;
* anything in the package's two faces, ``neurodsl/cli/`` and ``neurodsl/__init__.py``: each
  command imports what it needs when it runs, and ``neurodsl.ClosedLoop`` is loaded when first
  asked for, so that the CLI and ``import neurodsl`` start fast;
* an import that breaks a genuine circle, marked ``# circular: <why>`` on its line.
"""

import ast
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "neurodsl"

#: third-party packages (and subpackages) imported only where they are used: ``import neurodsl``
#: does not load them (the last test holds this), and only some paths need them — the closed loop
#: (mujoco, dm_control), figures and videos (matplotlib, PIL, imageio, OpenGL), the tuner's optimiser and
#: cluster (cma, dask, distributed), progress bars (rich), the connectivity layout (igraph), adaptive
#: solvers and filters (scipy.integrate, scipy.signal), the tests' tools (playwright, jsonschema,
#: lxml), the optional NeuroML extra (lems, pyneuroml, neuroml)
HEAVY = (
    "mujoco",
    "dm_control",
    "matplotlib",
    "PIL",
    "imageio",
    "imageio_ffmpeg",
    "OpenGL",
    "cma",
    "dask",
    "distributed",
    "rich",
    "igraph",
    "scipy.integrate",
    "scipy.signal",
    "playwright",
    "jsonschema",
    "lxml",
    "lems",
    "pyneuroml",
    "neuroml",
)
#: template files read as text by the generators, not imported as modules
TEMPLATES = ("compile/kernels/runtime.py", "compile/kernels/steps.py", "couple/kernels/lockstep.py")
CIRCULAR = "# circular:"


def _module(f: Path) -> str:
    parts = list(f.relative_to(PKG.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _files() -> dict[str, Path]:
    return {_module(f): f for f in PKG.rglob("*.py") if f.relative_to(PKG).as_posix() not in TEMPLATES}


def _targets(node: ast.stmt, mod: str, is_pkg: bool) -> list[str]:
    """What an import statement names, absolute: ``from .m import x`` names ``pkg.m.x`` (a module,
    or a name :func:`_own` folds onto its module)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    pkg = mod if is_pkg else mod.rsplit(".", 1)[0]
    if node.level:
        base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    return [f"{target}.{a.name}" for a in node.names]


def _imports(f: Path, mod: str) -> tuple[list[str], list[tuple[int, str, str]]]:
    """The modules imported at the top of ``f`` (anywhere outside a function), and the imports
    inside functions as (line, target, source line)."""
    text = f.read_text(encoding="utf-8")
    lines = text.splitlines()
    top: list[str] = []
    inner: list[tuple[int, str, str]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                for t in _targets(child, mod, f.name == "__init__.py"):
                    if in_function:
                        inner.append((child.lineno, t, lines[child.lineno - 1]))
                    else:
                        top.append(t)
            visit(
                child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            )

    visit(ast.parse(text), False)
    return top, inner


@lru_cache(maxsize=None)
def _tables():
    files = _files()
    top, inner = {}, {}
    for mod, f in files.items():
        top[mod], inner[mod] = _imports(f, mod)
    return files, top, inner


def _own(target: str, files: dict) -> str | None:
    """The module of neurodsl an import target is (a name imported from a module folds onto it)."""
    while target and target not in files:
        if "." not in target:
            return None
        target = target.rsplit(".", 1)[0]
    return target or None


def _is_heavy(target: str) -> bool:
    return any(target == h or target.startswith(h + ".") for h in HEAVY)


def _heavy_modules() -> set[str]:
    """The modules of neurodsl whose loading loads a :data:`HEAVY` package."""
    files, top, _ = _tables()
    heavy: set[str] = set()
    changed = True
    while changed:
        changed = False
        for mod in files:
            if mod in heavy:
                continue
            for t in top[mod]:
                own = _own(t, files) if t.startswith("neurodsl") else None
                # loading a module loads its packages' __init__ first
                parents = [own.rsplit(".", k)[0] for k in range(1, own.count("."))] if own else []
                if (
                    (own is None and _is_heavy(t))
                    or (own is not None and own in heavy)
                    or any(p in heavy for p in parents)
                ):
                    heavy.add(mod)
                    changed = True
                    break
    return heavy


def _allowed(mod: str, target: str, line: str, heavy: set[str], files: dict) -> bool:
    if mod == "neurodsl" or mod.startswith("neurodsl.cli"):
        return True
    if CIRCULAR in line:
        return True
    if not target.startswith("neurodsl"):
        return _is_heavy(target)
    return _own(target, files) in heavy


def test_imports_sit_at_the_top_of_their_module():
    files, _, inner = _tables()
    heavy = _heavy_modules()
    bad = [
        f"{files[mod].relative_to(PKG)}:{ln}: {line.strip()}"
        for mod in sorted(inner)
        for ln, target, line in inner[mod]
        if not _allowed(mod, target, line, heavy, files)
    ]
    assert not bad, "move these imports to the top of their module:\n" + "\n".join(bad)


def test_a_circular_mark_says_why():
    files, _, inner = _tables()
    bare = [
        f"{files[mod].relative_to(PKG)}:{ln}"
        for mod in inner
        for ln, _, line in inner[mod]
        if CIRCULAR in line and not line.split(CIRCULAR, 1)[1].strip()
    ]
    assert not bare, "say why after '# circular:'\n" + "\n".join(bare)


def test_the_lazy_imports_keep_the_heavy_packages_out_of_import_neurodsl():
    """What the exception is for: ``import neurodsl`` (the language, the compiler, standalone
    runs) loads none of the heavy packages."""
    code = "import sys, neurodsl; print(' '.join(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = {m for m in out.stdout.split() if _is_heavy(m)}
    assert not loaded, f"import neurodsl loads {sorted(loaded)}"
