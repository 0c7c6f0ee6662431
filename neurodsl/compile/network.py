"""Compile a resolved network into arrays and a step function.

:func:`compile_network` groups populations by equation signature, lays out state and parameter
vectors, builds COO synapse arrays per synapse type (channel), drive and feedback tables, and
compiles the network's own functions (:mod:`neurodsl.compile.codegen`, LLVM: a fraction of a
second, cached) to run under the shared kernels (:mod:`neurodsl.compile.kernels`, compiled once).
Every numeric array has a leading batch axis, so ``B`` parameter sets (GA candidates, sweep
points) run in one call.

Named variables are kept as expressions: :meth:`CompiledNetwork.set_variables` re-evaluates
weights, gains and parameters from new variable values without recompiling.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..core.errors import SpecError, did_you_mean
from ..graph.build import build_graph
from ..lang.expr import Expr, Num, Sym, free_symbols
from ..lang.resolve import ResolvedNetwork
from .codegen import generate_module
from .compiled import CompiledNetwork, _Group
from .kernels import shared
from .loader import load_network_code

__all__ = ["CompiledNetwork", "compile_network"]


def compile_network(
    net: ResolvedNetwork,
    variables: Mapping[str, float] | Sequence[Mapping[str, float]] | None = None,
    check: bool = True,
) -> CompiledNetwork:
    """Compile ``net`` (checked through :func:`neurodsl.graph.build.build_graph` unless ``check=False``).

    ``variables``: values of named variables, one mapping or one per batch member.
    """
    if not net.populations:
        raise SpecError(
            f"{net.file}: the network has no populations, so there is nothing to simulate "
            "(a file of models or circuits is for 'include:')"
        )
    if check:
        build_graph(net)  # raises SpecError on dangling references or wrong synapse types
    c = _Compiler(net)
    c.groups()
    c.synapses()
    c.drives()
    c.noise()
    c.feedback()
    return c.finish(variables)


class _Compiler:
    """One :func:`compile_network` call, section by section, in the order the kernels number
    things: neurons group by group; channels (synapse types) in order of first use by synapses,
    drives, then feedback; tables for drives first, then for table-driven feedback inputs."""

    def __init__(self, net: ResolvedNetwork):
        self.net = net
        self.group_list: list[_Group] = []
        self.names: list[str] = []  # neurons, internal order
        self.index: dict[str, int] = {}
        self.state_names: list[str] = []
        self.channels: list[str] = []
        self.sensors: list[str] = []
        self.transforms: list[tuple[Expr, dict[str, tuple[str, int]]]] = []
        self.tab_t: list[list[float]] = []
        self.tab_v: list[list[Expr]] = []
        self.tab_hold: list[int] = []
        self.ints: dict[str, list[int]] = {
            k: []
            for k in (
                "syn_src",
                "syn_tgt",
                "syn_ch",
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
        }
        self.exprs: dict[str, list[Expr]] = {k: [] for k in ("P", "y0", "W", "DG", "FP", "FW")}

    def channel(self, synapse_type: str) -> int:
        """The channel of a synapse type (a new one on first use)."""
        if synapse_type not in self.channels:
            self.channels.append(synapse_type)
        return self.channels.index(synapse_type)

    def table(self, ts: list[float], vs: list[Expr], hold: bool) -> int:
        """A new piecewise table (zero-order hold or linear), its row."""
        self.tab_t.append(ts)
        self.tab_v.append(vs)
        self.tab_hold.append(1 if hold else 0)
        return len(self.tab_t) - 1

    def groups(self) -> None:
        """Populations grouped by equation signature (first-appearance order); per group, the state
        and the parameter vectors are variable-major (``j*n + i``)."""
        net = self.net
        by_sig: dict[str, _Group] = {}
        for name, pop in net.populations.items():
            ir = net.models[pop.model]
            if ir.signature not in by_sig:
                by_sig[ir.signature] = _Group(ir, [], 0, 0, 0)
            by_sig[ir.signature].pops.append(name)
        self.group_list = list(by_sig.values())
        ns = so = po = 0
        for g in self.group_list:
            g.nstart, g.soff, g.poff = ns, so, po
            self.names += g.pops
            for s in g.ir.state:
                for p in g.pops:
                    self.state_names.append(f"{p}.{s}")
                    pop = net.populations[p]
                    v = pop.init.get(s)
                    self.exprs["y0"].append(
                        v.expr if v is not None else Num(net.models[pop.model].state_init[s])
                    )
            for par in g.ir.params:
                for p in g.pops:
                    pop = net.populations[p]
                    v = pop.params.get(par)
                    self.exprs["P"].append(
                        v.expr if v is not None else Num(net.models[pop.model].param_defaults[par])
                    )
            ns += len(g.pops)
            so += len(g.pops) * len(g.ir.state)
            po += len(g.pops) * len(g.ir.params)
        self.index = {p: i for i, p in enumerate(self.names)}

    def synapses(self) -> None:
        """COO synapses sorted by type, then target."""
        syn = sorted(self.net.synapses, key=lambda s: (s.type, self.index[s.target]))
        self.ints["syn_src"] = [self.index[s.source] for s in syn]
        self.ints["syn_tgt"] = [self.index[s.target] for s in syn]
        self.ints["syn_ch"] = [self.channel(s.type) for s in syn]
        self.exprs["W"] = [s.weight for s in syn]

    def drives(self) -> None:
        """One table per drive (a ramp is linear, steps hold), and its gain per target."""
        for di, d in enumerate(self.net.drives.values()):
            sig = d.signal
            if sig.ramp is not None:
                t0, t1, to = sig.ramp
                j = self.table([t0, t1], [sig.value, to], hold=False)
            elif sig.steps:
                j = self.table(
                    [-1e300] + [t for t, _ in sig.steps], [sig.value] + [v for _, v in sig.steps], hold=True
                )
            else:
                j = self.table([0.0], [sig.value], hold=True)
            self.ints["drv_tab"].append(j)
            for tgt, gain, _ in d.targets:
                self.ints["dg_drv"].append(di)
                self.ints["dg_tgt"].append(self.index[tgt])
                self.ints["dg_ch"].append(self.channel(d.type_of(tgt)))
                self.exprs["DG"].append(gain)

    def noise(self) -> None:
        """One table per noisy population (filled when a run starts: :meth:`CompiledNetwork.sample_noise`),
        read like a drive of gain 1 by the model input the noise enters by."""
        self.noise_list = list(self.net.noise.values())
        self.noise_rows = [self.table([0.0], [Num(0.0)], hold=True) for _ in self.noise_list]
        for k, (n, j) in enumerate(zip(self.noise_list, self.noise_rows)):
            for key, v in (
                ("drv_tab", j),
                ("dg_drv", len(self.net.drives) + k),
                ("dg_tgt", self.index[n.population]),
                ("dg_ch", self.channel(n.channel)),
            ):
                self.ints[key].append(v)
            self.exprs["DG"].append(Num(1.0))

    def feedback(self) -> None:
        """Per pathway: its inputs (``u[j]``), its transform with constants and variables as ``FP``
        entries, and its weight per target."""
        for fi, f in enumerate(self.net.feedback.values()):
            refs = {inp.symbol: self.feedback_input(f, inp) for inp in f.inputs}
            for s in sorted(free_symbols(f.transform)):
                if s in refs or s == "t":
                    continue
                refs[s] = ("FP", len(self.exprs["FP"]))
                self.exprs["FP"].append(f.params[s] if s in f.params else Sym(s))
            self.transforms.append((f.transform, refs))
            for tgt, wt, _ in f.targets:
                self.ints["fbt_path"].append(fi)
                self.ints["fbt_tgt"].append(self.index[tgt])
                self.ints["fbt_ch"].append(self.channel(f.type))
                self.exprs["FW"].append(wt)

    def feedback_input(self, f, inp) -> tuple[str, int]:
        """Bind one feedback input: a sensor (``ext`` column), a constant or a recorded signal
        (a table, shifted by the pathway's delay); its reference in the transform code, ``("u", j)``."""
        j = len(self.ints["u_tab"])
        if inp.kind == "sensor":
            if inp.sensor not in self.sensors:
                self.sensors.append(inp.sensor)
            self.ints["u_ext"].append(self.sensors.index(inp.sensor))
            self.ints["u_tab"].append(-1)
        elif inp.kind == "constant":
            self.ints["u_ext"].append(-1)
            self.ints["u_tab"].append(self.table([0.0], [inp.value], hold=True))
        else:
            ts, vs = _read_recorded(self.net, inp)
            if f.delay_ms:
                ts = [t + f.delay_ms for t in ts]
            self.ints["u_ext"].append(-1)
            self.ints["u_tab"].append(self.table(ts, [Num(v) for v in vs], hold=False))
        return ("u", j)

    def finish(self, variables) -> CompiledNetwork:
        """Generate and compile the network's functions, then evaluate every array for ``variables``."""
        groups = self.group_list
        group_specs = [
            (
                g.ir,
                {
                    inp: self.channels.index(kind)
                    for inp, kind in g.ir.input_kinds.items()
                    if kind in self.channels
                },
            )
            for g in groups
        ]
        layout = tuple(int(x) for g in groups for x in (len(g.pops), g.nstart, g.soff, g.poff))
        code = load_network_code(generate_module(group_specs, self.transforms, layout))
        kmax = max((len(r) for r in self.tab_t), default=1)
        tab_t = np.full((max(1, len(self.tab_t)), kmax), np.inf)
        for j, r in enumerate(self.tab_t):
            tab_t[j, : len(r)] = r
        i64 = {k: np.array(v, dtype=np.int64) for k, v in self.ints.items()}
        arrays = {k: i64.pop(k) for k in ("syn_src", "syn_tgt", "syn_ch")}
        arrays.update(
            tab_t=tab_t,
            tab_n=np.array([len(r) for r in self.tab_t] or [1], dtype=np.int64),
            tab_hold=np.array(self.tab_hold or [1], dtype=np.int64),
            **i64,
            layout=layout,
        )
        cn = CompiledNetwork(
            net=self.net,
            groups=groups,
            neuron_names=self.names,
            index=self.index,
            state_names=self.state_names,
            channels=self.channels,
            sensors=self.sensors,
            pathway_names=list(self.net.feedback),
            kernels=shared(),
            code=code,
            exprs={**self.exprs, "tab_v": self.tab_v or [[Num(0.0)]]},
            arrays=arrays,
            noise=self.noise_list,
            noise_tables=self.noise_rows,
        )
        cn.set_variables(variables)
        return cn


def _read_recorded(net: ResolvedNetwork, inp) -> tuple[list[float], list[float]]:
    file, key, tkey = inp.recorded
    try:
        with np.load(file) as z:
            missing = [k for k in (key, tkey) if k not in z.files]
            if missing:
                raise SpecError(
                    inp.where.diag(
                        net.sources,
                        f"recorded file {file} has no array '{missing[0]}'"
                        + did_you_mean(missing[0], z.files),
                    )
                )
            t = np.asarray(z[tkey], dtype=float).ravel()
            v = np.asarray(z[key], dtype=float).ravel()
    except (OSError, ValueError) as e:
        raise SpecError(inp.where.diag(net.sources, f"cannot read recorded signal: {e}")) from None
    if t.shape != v.shape or t.size == 0 or np.any(np.diff(t) <= 0):
        raise SpecError(
            inp.where.diag(
                net.sources,
                "recorded signal needs equal-length time and value arrays, times strictly increasing (ms)",
            )
        )
    return list(t), list(v)
