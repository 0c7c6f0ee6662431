"""The contracts that were once kept by hand, each written once and held here (the others are held
beside their subject: the muscle parameter names in tests/body/test_muscles.py, the task help in
tests/cli/test_run_cli.py, the packed buffers in tests/compile/test_abi.py)."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "neurodsl"


def _string_constants(value: str) -> list[str]:
    """The modules of the package holding the string literal ``value`` (docstrings aside)."""
    out = []
    for f in PKG.rglob("*.py"):
        tree = ast.parse(f.read_text(encoding="utf-8"))
        docs = {
            id(n.body[0].value)
            for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))
            and n.body
            and isinstance(n.body[0], ast.Expr)
            and isinstance(n.body[0].value, ast.Constant)
        }
        if any(
            isinstance(n, ast.Constant) and n.value == value and id(n) not in docs for n in ast.walk(tree)
        ):
            out.append(f.relative_to(PKG).as_posix())
    return out


def test_the_muscle_model_sentinel_is_defined_once():
    """``"<model>"`` (a body binding that sets a muscle model constant) is lang/network.py's
    MUSCLE_MODEL; everything else asks ``BodyBinding.is_model_constant``."""
    from neurodsl.lang.network import MUSCLE_MODEL

    assert MUSCLE_MODEL == "<model>"
    assert _string_constants("<model>") == ["lang/network.py"]
