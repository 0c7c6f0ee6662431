"""The packed buffers have one owner: one table gives the scratch buffer's size and the kernels'
views of it, the section writes go through ``abi.Packed`` by name, and nothing else in the
package assigns the buffers."""

import ast
from pathlib import Path

import numpy as np
import pytest
from conftest import MARKIN

from neurodsl.compile import abi
from neurodsl.compile.kernels import WORK_VIEWS, generic_source

PKG = Path(abi.__file__).resolve().parents[1]


def test_the_scratch_layout_is_one_table():
    """work_size and unpack_work both come from abi.WORK_SECTIONS; the template holds no slice."""
    template = (PKG / "compile" / "kernels" / "runtime.py").read_text()
    body = template[template.index("def unpack_work(") : template.index("def _advance(")]
    assert WORK_VIEWS in body and "WK[" not in body
    emitted = generic_source()
    views = abi.work_views()
    for name, shape in abi.WORK_SECTIONS:
        assert f"    {name} = WK[o:o + {' * '.join(shape)}]" in views
    for slot, at in abi.SLOTS.items():  # the emitted text has the views with the slots as literals
        views = views.replace(f"SLOT.{slot}]", f"{at}]")
    assert views in emitted
    sizes = dict(N=3, K=2, S=5, nu=1, nf=4, nd=2)
    assert abi.work_size(**sizes) == 3 + 2 * 3 + 7 * 5 + 1 + 4 + 2


def test_writes_go_to_the_named_section_and_member():
    import neurodsl as nd

    cn = nd.compile_network(nd.load_network(MARKIN), [{}, {}])
    FB, IB, meta, tab_t, tab_v = cn.net_args
    W = FB[meta[abi.SLOTS["W_LO"]] : meta[abi.SLOTS["W_HI"]]].reshape(2, -1)
    cn.packed.write("W", (1, 3), 9.5)
    assert W[1, 3] == 9.5 and W[0, 3] != 9.5
    cn.packed.write("tab_v", (1, 0, 0), 4.25)
    assert cn.net_args[4][1, 0, 0] == 4.25
    cn.packed.write_ints("tab_hold", [0], 0)
    assert IB[meta[abi.SLOTS["TAB_HOLD_LO"]]] == 0
    new_t, new_v = np.full((tab_t.shape[0], 3), np.inf), np.zeros((2, tab_v.shape[1], 3))
    cn.packed.replace_tables(new_t, new_v)
    assert cn.net_args[3] is new_t and cn.net_args[4] is new_v and cn.net_args[0] is FB
    with pytest.raises(ValueError):
        cn.packed.write("nonesuch", (0, 0), 1.0)


def _assigned_attributes(tree) -> list[str]:
    out = []
    for n in ast.walk(tree):
        targets = (
            n.targets if isinstance(n, ast.Assign) else [n.target] if isinstance(n, ast.AugAssign) else []
        )
        for t in targets:
            while isinstance(t, ast.Subscript):
                t = t.value
            if isinstance(t, ast.Attribute):
                out.append(t.attr)
    return out


def test_only_the_owner_assigns_the_packed_buffers():
    """No module but compile/abi.py (Packed) and compile/compiled.py (which makes it) assigns the
    buffers, their parts or ``net_args``; the others read them or write through Packed."""
    owned = {"net_args", "packed", "FB", "IB", "tab_t", "tab_v", "args"}
    bad = []
    for f in PKG.rglob("*.py"):
        rel = f.relative_to(PKG).as_posix()
        if rel in ("compile/abi.py", "compile/compiled.py"):
            continue
        hit = owned & set(_assigned_attributes(ast.parse(f.read_text(encoding="utf-8"))))
        if hit:
            bad.append(f"{rel}: assigns {sorted(hit)}")
    assert not bad, "\n".join(bad)
