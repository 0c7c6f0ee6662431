"""A compiled network: its arrays, their layout and the kernels that run them
(:func:`neurodsl.compile.network.compile_network` makes one).

Every numeric array has a leading batch axis, so ``B`` parameter sets (GA candidates, sweep
points) run in one call.  Named variables are kept as expressions:
:meth:`CompiledNetwork.set_variables` re-evaluates weights, gains and parameters from new variable
values without recompiling.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..core import integrators
from ..core.errors import NumericError, did_you_mean
from ..lang.expr import Expr, Num, evaluate
from ..lang.model import ModelIR
from ..lang.resolve import ResolvedNetwork
from . import abi
from .loader import NetworkCode
from .noise import install_tables, sample_paths

__all__ = ["CompiledNetwork"]


@dataclass
class _Group:
    ir: ModelIR
    pops: list[str]  # population names, in internal order
    nstart: int
    soff: int
    poff: int


@dataclass
class CompiledNetwork:
    """Arrays, layout and kernels of one network.  See :mod:`neurodsl.compile.codegen` for the layout."""

    net: ResolvedNetwork
    groups: list[_Group]
    neuron_names: list[str]  # internal order
    index: dict[str, int]
    state_names: list[str]  # "pop.var", in y order
    channels: list[str]  # synapse types
    sensors: list[str]  # external feedback inputs, in ext order
    pathway_names: list[str]
    kernels: object  # the shared kernel module (advance, run, couple_step, rhs_member, outputs_member)
    code: NetworkCode  # the network's own functions, whose addresses the packed meta carries
    batch: int = 1
    #: the expressions re-evaluated by set_variables, by the array they fill: the float sections of
    #: the packed buffer (abi.FLOAT_SECTIONS: "P", "W", "DG", "FP", "FW"), the initial state "y0"
    #: and the tables' values "tab_v" (a list of expressions per table)
    exprs: dict[str, list] = field(default_factory=dict)
    arrays: dict = field(default_factory=dict)
    variables: list[dict[str, float]] = field(default_factory=list)
    noise: list = field(default_factory=list)  # lang.noise.Noise per noisy population, in table order
    noise_tables: list[int] = field(default_factory=list)  # their table rows
    #: the packed buffers (their one owner, abi.Packed; made by set_variables)
    packed: abi.Packed | None = field(default=None, repr=False)
    #: length of the kernels' scratch buffer (abi.work_size)
    work_size: int = 0

    @property
    def net_args(self) -> tuple:
        """The kernels' network arguments ``(FB, IB, meta, tab_t, tab_v)`` (read only: write through
        :attr:`packed`)."""
        return self.packed.args

    # ---------------------------------------------------------------------------- basics
    @property
    def n_neurons(self) -> int:
        return len(self.neuron_names)

    @property
    def n_state(self) -> int:
        return len(self.state_names)

    def state_index(self, pop: str, var: str = "V") -> int:
        key = f"{pop}.{var}"
        try:
            return self.state_names.index(key)
        except ValueError:
            raise KeyError(f"no state '{key}'" + did_you_mean(key, self.state_names)) from None

    # ---------------------------------------------------------------------------- variables
    def set_variables(
        self, values: Mapping[str, float] | Sequence[Mapping[str, float]] | None = None
    ) -> None:
        """Re-evaluate every array from variable values: one mapping, or one per batch member.

        Unspecified variables keep the spec's values.  The batch size follows the sequence length.
        """
        if values is None:
            values = [{}]
        elif isinstance(values, Mapping):
            values = [values]
        envs = [self.net.variable_values(v) for v in values]
        self.batch = len(envs)
        self.variables = envs
        B = self.batch
        A = self.arrays

        def ev(exprs: list[Expr]) -> np.ndarray:
            out = np.empty((B, len(exprs)))
            for j, e in enumerate(exprs):
                if isinstance(e, Num):
                    out[:, j] = e.value
                else:
                    for b in range(B):
                        out[b, j] = float(evaluate(e, envs[b]))
            return out

        for k in (*abi.FLOAT_SECTIONS, "y0"):
            A[k] = ev(self.exprs[k])
        kmax = A["tab_t"].shape[1]
        tab_v = np.zeros((B, len(self.exprs["tab_v"]), kmax))
        for j, row in enumerate(self.exprs["tab_v"]):
            tab_v[:, j, : len(row)] = ev(row)
        A["tab_v"] = tab_v
        bad = [
            (name, b) for b in range(B) for name, v in zip(self.state_names, A["y0"][b]) if not np.isfinite(v)
        ]
        bad += [
            (f"parameter {i}", b) for b in range(B) for i, v in enumerate(A["P"][b]) if not np.isfinite(v)
        ]
        if bad:
            raise NumericError(
                f"non-finite initial value or parameter: {bad[0][0]} (batch member {bad[0][1]})",
                time_ms=0.0,
                variable=bad[0][0],
            )
        self._pack()

    def _pack(self) -> None:
        """Pack the arrays into the three buffers the kernels take (:mod:`neurodsl.compile.abi`)."""
        A = self.arrays
        N, S = self.n_neurons, self.n_state
        K = max(1, len(self.channels))
        nu = len(A["u_tab"])
        nf = max(1, len(self.pathway_names))
        nd = max(1, len(A["drv_tab"]))
        self.packed = abi.Packed.pack(A, (N, K, S, nu, nf, nd), self.batch, A["layout"], self.code.addresses)
        self.work_size = abi.work_size(N, K, S, nu, nf, nd)

    # ---------------------------------------------------------------------------- noise
    def sample_noise(self, t0: float, dt: float, nsteps: int, seed: int, h: float) -> None:
        """Fill the noise tables for a run of ``nsteps`` steps of ``dt`` ms from ``t0`` (substep
        ``h``), from ``seed`` (:mod:`neurodsl.compile.noise`); nothing without noise."""
        if self.noise:
            install_tables(self, *sample_paths(self.noise, self.batch, t0, dt, nsteps, seed, h))

    def clear_noise(self) -> None:
        """Drop the sampled noise tables (their memory; the currents are 0 until sampled again)."""
        if self.noise:
            self._pack()

    def noise_record(self, seed: int) -> dict | None:
        """What ``run.json`` records of the noise (None without)."""
        return (
            {"seed": seed, "populations": {n.population: n.record() for n in self.noise}}
            if self.noise
            else None
        )

    def initial_state(self) -> np.ndarray:
        """Initial state, shape (batch, n_state) (a fresh copy)."""
        return self.arrays["y0"].copy()

    def make_work(self) -> np.ndarray:
        """Scratch buffer for the kernels (one per thread of use)."""
        return np.zeros(self.work_size)

    def zero_external(self) -> np.ndarray:
        return np.zeros((self.batch, max(1, len(self.sensors))))

    # ---------------------------------------------------------------------------- evaluation
    def rhs(
        self,
        t: float,
        y: np.ndarray,
        member: int = 0,
        ext: np.ndarray | None = None,
        work: np.ndarray | None = None,
    ) -> np.ndarray:
        """dy/dt of one batch member (for ``scipy.integrate.solve_ivp``)."""
        work = self.make_work() if work is None else work
        ext = self.zero_external() if ext is None else ext
        dydt = np.empty(self.n_state)
        self.kernels.rhs_member(
            float(t), np.ascontiguousarray(y, dtype=float), member, *self.net_args, ext, work, dydt
        )
        return dydt

    def outputs(self, y: np.ndarray, member: int = 0, t: float = 0.0) -> np.ndarray:
        """Output f of every neuron (internal order) for one state vector."""
        out = np.empty(self.n_neurons)
        FB, IB, meta = self.net_args[:3]
        self.kernels.outputs_member(float(t), np.ascontiguousarray(y, dtype=float), member, FB, IB, meta, out)
        return out

    def advance(
        self,
        Y: np.ndarray,
        t: float,
        h: float,
        substeps: int,
        method: str | int,
        ext: np.ndarray,
        work: np.ndarray,
        status: np.ndarray,
    ) -> None:
        """Advance every member by ``substeps`` steps of ``h`` ms in place; raise on non-finite state."""
        m = integrators.get(method).id if isinstance(method, str) else method
        if self.kernels.advance(Y, float(t), float(h), int(substeps), m, *self.net_args, ext, work, status):
            b = int(np.argmax(status >= 0))
            i = int(status[b])
            raise NumericError(
                f"state '{self.state_names[i]}' became non-finite near t = {t + h * substeps:.3f} ms"
                f" (batch member {b})",
                time_ms=t + h * substeps,
                variable=self.state_names[i],
            )
