"""The packed-buffer contract between the compiler and its kernels, written once.

A numba call costs ~0.2 µs per array argument, which dominated the closed loop's per-step cost,
so a compiled network hands its ~25 arrays to the kernels as three buffers (:func:`pack`, called
by :meth:`neurodsl.compile.compiled.CompiledNetwork._pack`), and every kernel takes views of them
(``unpack_net`` and ``unpack_work`` in ``kernels/runtime.py``):

* ``FB`` (float64): the float sections :data:`FLOAT_SECTIONS`, one after the other, each a
  C-contiguous ``(batch, n)`` block, so the views are C-contiguous 2-D arrays.
* ``IB`` (int64): the int sections :data:`INT_SECTIONS`, one after the other.
* ``meta`` (int64), by slot:

  - ``meta[FLOATS_AT:FLOATS_AT + 6]``: where each float section starts in ``FB``, then where the
    last one ends (cumulative offsets: section *i* is ``FB[meta[FLOATS_AT + i]:meta[FLOATS_AT + i + 1]]``);
  - ``meta[INTS_AT:INTS_AT + 15]``: the same for the int sections in ``IB``;
  - ``meta[SIZES_AT:BATCH_AT]``: the scratch sizes :data:`SIZES` that ``unpack_work`` slices by
    (the scratch buffer's layout is :data:`WORK_SECTIONS`, from which both :func:`work_size` and
    the text of ``unpack_work`` are made: :func:`work_views`);
  - ``meta[BATCH_AT]``: the batch size;
  - ``meta[FN_AT:FN_AT + 3]``: the addresses of the network's own functions (:data:`FUNCTIONS`,
    compiled per network from LLVM IR), which the shared kernels call
    (:mod:`neurodsl.compile.kernels.calls`) — valid only in the process that packed them;
  - ``meta[LAYOUT_AT:]``: the layout, :data:`LAYOUT_FIELDS` for each group (the network's
    functions have it written in as literals; kept here for readers and checks).

The kernel templates name these slots ``SLOT.<name>`` (see :data:`SLOTS`: ``P_LO``/``P_HI`` …
``FBT_CH_LO``/``FBT_CH_HI`` for the bounds of each section, ``N_AT`` … ``ND_AT`` for the sizes,
``SIZES_AT``, ``BATCH_AT``, ``FN_LO``/``FN_HI``, ``LAYOUT_AT``), and the generator writes them
into the kernels as integer literals (:func:`neurodsl.compile.kernels.generic_source`). Changing
the layout here changes the packer and the kernels together.

The buffers have one owner, :class:`Packed` (``CompiledNetwork.packed``): what changes values in
them after packing — a schedule's :class:`~neurodsl.compile.variables.VariableWriter`, the noise
sampler's tables (:func:`neurodsl.compile.noise.install_tables`) — goes through its named writes
(:meth:`Packed.write`, :meth:`Packed.write_ints`, :meth:`Packed.replace_tables`), never through
the arrays' positions.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType, SimpleNamespace

import numpy as np

__all__ = [
    "Packed",
    "WORK_SECTIONS",
    "work_views",
    "BATCH_AT",
    "FLOATS_AT",
    "FN_AT",
    "FUNCTIONS",
    "FLOAT_SECTIONS",
    "INTS_AT",
    "INT_SECTIONS",
    "LAYOUT_AT",
    "LAYOUT_FIELDS",
    "SIZES",
    "SIZES_AT",
    "SLOT",
    "SLOTS",
    "pack",
    "work_size",
]

#: float sections of ``FB``, in order (arrays of shape ``(batch, n)``)
FLOAT_SECTIONS = ("P", "W", "DG", "FP", "FW")
#: int sections of ``IB``, in order (1-D arrays, shared by the batch)
INT_SECTIONS = (
    "syn_src",
    "syn_tgt",
    "syn_ch",
    "tab_n",
    "tab_hold",
    "drv_tab",
    "dg_drv",
    "dg_tgt",
    "dg_ch",
    "u_tab",
    "u_ext",
    "fbt_path",
    "fbt_tgt",
    "fbt_ch",
)
#: scratch sizes: neurons, channels, states, feedback inputs, pathways, drives
SIZES = ("N", "K", "S", "nu", "nf", "nd")
#: the scratch buffer, in order: each view's name and its shape in :data:`SIZES` (a 2-D view for
#: two of them); :func:`work_size` and ``kernels/runtime.py``'s ``unpack_work`` (:func:`work_views`)
#: are made from it
WORK_SECTIONS = (
    ("out", ("N",)),
    ("G", ("K", "N")),
    ("dydt", ("S",)),
    ("lin", ("S",)),
    ("u", ("nu",)),
    ("fbv", ("nf",)),
    ("dv", ("nd",)),
    ("k1", ("S",)),
    ("k2", ("S",)),
    ("k3", ("S",)),
    ("k4", ("S",)),
    ("ys", ("S",)),
)
#: per group in the layout: neuron count, first neuron, state offset, parameter offset
LAYOUT_FIELDS = ("n", "nstart", "soff", "poff")
#: the network's own functions whose addresses ``meta`` holds, in order (neurodsl.compile.codegen)
FUNCTIONS = ("outputs", "derivs", "transforms")

FLOATS_AT = 0
INTS_AT = FLOATS_AT + len(FLOAT_SECTIONS) + 1  # 6
SIZES_AT = INTS_AT + len(INT_SECTIONS) + 1  # 21
BATCH_AT = SIZES_AT + len(SIZES)  # 27
FN_AT = BATCH_AT + 1  # 28
LAYOUT_AT = FN_AT + len(FUNCTIONS)  # 31


def _slots() -> dict[str, int]:
    slots: dict[str, int] = {}
    for at, sections in ((FLOATS_AT, FLOAT_SECTIONS), (INTS_AT, INT_SECTIONS)):
        for i, name in enumerate(sections):
            slots[f"{name.upper()}_LO"] = at + i
            slots[f"{name.upper()}_HI"] = at + i + 1
    for i, name in enumerate(SIZES):
        slots[f"{name.upper()}_AT"] = SIZES_AT + i
    slots.update(
        SIZES_AT=SIZES_AT, BATCH_AT=BATCH_AT, FN_LO=FN_AT, FN_HI=FN_AT + len(FUNCTIONS), LAYOUT_AT=LAYOUT_AT
    )
    return slots


#: every named slot of ``meta`` → its index, as the kernel templates spell it after ``SLOT.``
SLOTS: Mapping[str, int] = MappingProxyType(_slots())
#: the same as attributes (``SLOT.P_LO``), so that the template files are valid Python
SLOT = SimpleNamespace(**SLOTS)


def work_size(N: int, K: int, S: int, nu: int, nf: int, nd: int) -> int:
    """Length of the scratch buffer ``unpack_work`` slices (:data:`WORK_SECTIONS`)."""
    sizes = dict(zip(SIZES, (N, K, S, nu, nf, nd)))
    return sum(int(np.prod([sizes[d] for d in shape])) for _, shape in WORK_SECTIONS)


def work_views(indent: str = "    ") -> str:
    """The body of ``unpack_work`` (after its docstring) as the kernel template's text: the sizes
    read from ``meta``, then one view per :data:`WORK_SECTIONS` entry, one after the other."""
    lines = [f"{d} = meta[SLOT.{d.upper()}_AT]" for d in SIZES] + ["o = 0"]
    last = len(WORK_SECTIONS) - 1
    for i, (name, shape) in enumerate(WORK_SECTIONS):
        size = " * ".join(shape)
        view = f"WK[o:o + {size}]" + (f".reshape(({', '.join(shape)}))" if len(shape) > 1 else "")
        lines.append(f"{name} = {view}")
        if i < last:
            lines.append(f"o += {size}")
    lines.append(f"return ({', '.join(name for name, _ in WORK_SECTIONS)})")
    return "".join(f"{indent}{ln}\n" for ln in lines)


def pack(
    arrays: Mapping[str, np.ndarray],
    sizes: Sequence[int],
    batch: int,
    layout: Sequence[int],
    functions: Sequence[int],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(FB, IB, meta)`` from the named sections in ``arrays``, the :data:`SIZES`, the layout and
    the addresses of the network's :data:`FUNCTIONS`."""
    if len(sizes) != len(SIZES) or len(layout) % len(LAYOUT_FIELDS):
        raise ValueError(f"pack needs {len(SIZES)} sizes and {len(LAYOUT_FIELDS)} layout entries per group")
    if len(functions) != len(FUNCTIONS) or not all(int(a) > 0 for a in functions):
        raise ValueError(f"pack needs the addresses of the network's {', '.join(FUNCTIONS)}")
    floats = [arrays[k] for k in FLOAT_SECTIONS]
    # section-major: each section a C-contiguous (batch, n) block, one after the other
    foffs = np.cumsum([0] + [batch * f.shape[1] for f in floats])
    FB = np.zeros(max(1, int(foffs[-1])))
    for f, a in zip(floats, foffs[:-1]):
        FB[a : a + f.size] = np.ascontiguousarray(f).ravel()
    ints = [arrays[k] for k in INT_SECTIONS]
    ioffs = np.cumsum([0] + [len(x) for x in ints])
    IB = np.zeros(max(1, int(ioffs[-1])), dtype=np.int64)
    for x, a in zip(ints, ioffs[:-1]):
        IB[a : a + len(x)] = x
    meta = np.array(
        list(foffs) + list(ioffs) + list(sizes) + [batch] + [int(a) for a in functions] + list(layout),
        dtype=np.int64,
    )
    assert meta.shape[0] == LAYOUT_AT + len(layout)
    return FB, IB, meta


class Packed:
    """The packed buffers of a compiled network and their one owner: the kernels' arguments
    (:attr:`args`: ``FB, IB, meta, tab_t, tab_v``), named writes into them, and the tables'
    replacement.  Made by :meth:`pack`; the arrays themselves stay where they are (writers and the
    compiled lock-step hold them), only :meth:`replace_tables` puts new tables in place."""

    __slots__ = ("FB", "IB", "meta", "tab_t", "tab_v", "args")

    def __init__(self, FB, IB, meta, tab_t, tab_v):
        self.FB, self.IB, self.meta = FB, IB, meta
        self.tab_t, self.tab_v = tab_t, tab_v
        self.args = (FB, IB, meta, tab_t, tab_v)

    @classmethod
    def pack(cls, arrays, sizes, batch, layout, functions) -> "Packed":
        """The buffers of :func:`pack`, with the tables ``arrays["tab_t"]``, ``arrays["tab_v"]``."""
        FB, IB, meta = pack(arrays, sizes, batch, layout, functions)
        return cls(FB, IB, meta, np.ascontiguousarray(arrays["tab_t"]), np.ascontiguousarray(arrays["tab_v"]))

    def offset(self, section: str) -> int:
        """Where a float section (:data:`FLOAT_SECTIONS`) starts in ``FB``."""
        return int(self.meta[FLOATS_AT + FLOAT_SECTIONS.index(section)])

    def write(self, section: str, index: tuple, value: float) -> None:
        """One value: ``section`` a float section (``index`` = (member, entry)) or ``"tab_v"``
        (``index`` = (member, table, point))."""
        if section == "tab_v":
            self.tab_v[index] = value
            return
        b, j = index
        n = (int(self.meta[FLOATS_AT + FLOAT_SECTIONS.index(section) + 1]) - self.offset(section)) // int(
            self.meta[BATCH_AT]
        )
        self.FB[self.offset(section) + b * n + j] = value

    def write_ints(self, section: str, rows, values) -> None:
        """Entries ``rows`` of an int section (:data:`INT_SECTIONS`), in place."""
        at = int(self.meta[INTS_AT + INT_SECTIONS.index(section)])
        self.IB[at + np.asarray(rows, dtype=np.int64)] = values

    def replace_tables(self, tab_t: np.ndarray, tab_v: np.ndarray) -> None:
        """New tables (longer ones: the noise paths); ``FB``, ``IB`` and ``meta`` are kept."""
        self.tab_t, self.tab_v = tab_t, tab_v
        self.args = (self.FB, self.IB, self.meta, tab_t, tab_v)
