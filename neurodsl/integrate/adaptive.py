"""Adaptive runs: :func:`scipy.integrate.solve_ivp`, member by member, under a wall-time limit.

Every method — explicit (``RK45``, ``RK23``, ``DOP853``), implicit (``Radau``, ``BDF``) or switching
(``LSODA``) — evaluates the right-hand side many times per step, also to build its Jacobian by
finite differences; the limit is checked at each evaluation, and while the outputs are computed
afterwards, so it holds for every method, on a stiff network too (where LSODA ran without end).
The clock starts after a first evaluation (which may compile the shared kernels), and the state
is handed to the kernel as a contiguous float array (what ``BDF`` and ``Radau`` pass is not).  A
non-finite derivative stops the run at once, naming the state and the time.
"""

from __future__ import annotations

import time

import numpy as np

from ..compile.network import CompiledNetwork
from ..core.errors import NumericError
from .sampling import Sampling

__all__ = ["SOLVE_IVP_WALL_LIMIT_S", "run_solve_ivp"]

#: wall-time limit of an adaptive (solve_ivp) run, s: a blown-up or too stiff network is stopped
SOLVE_IVP_WALL_LIMIT_S = 300.0


class _Clock:
    """The run's deadline; :meth:`check` raises once it has passed."""

    def __init__(self, limit_s: float, method: str):
        self.limit_s, self.method = float(limit_s), method
        self.deadline = time.perf_counter() + self.limit_s

    def check(self, t: float, doing: str = "reached only") -> None:
        if time.perf_counter() > self.deadline:
            other = "LSODA or Radau" if self.method not in ("LSODA", "Radau") else "a fixed-step method"
            raise NumericError(
                f"solve_ivp ({self.method}) ran longer than {self.limit_s:g} s of wall time and "
                f"{doing} t = {t:.3f} ms: the network is too stiff for this method here (try {other}, "
                "or a longer wall-time limit)",
                time_ms=float(t),
            )


def _rhs(cn: CompiledNetwork, b: int, method: str):
    """The right-hand side of member ``b`` for solve_ivp: checked finite, and against the clock
    once it is set (``f.clock``)."""
    work, ext, dydt = cn.make_work(), cn.zero_external(), np.empty(cn.n_state)

    def f(t, y):
        cn.kernels.rhs_member(
            float(t), np.ascontiguousarray(y, dtype=float), b, *cn.net_args, ext, work, dydt
        )
        if not np.all(np.isfinite(dydt)):  # a blow-up: stop at once, naming the state and the time
            i = int(np.argmax(~np.isfinite(dydt)))
            raise NumericError(
                f"the derivative of '{cn.state_names[i]}' became non-finite at t = {t:.3f} ms "
                f"(solve_ivp {method})",
                time_ms=float(t),
                variable=cn.state_names[i],
            )
        if f.clock is not None:
            f.clock.check(t)
        return dydt.copy()

    f.clock = None
    return f


def run_solve_ivp(
    cn: CompiledNetwork,
    Y,
    t0,
    dt,
    nsteps,
    sampling: Sampling,
    method: str,
    rtol,
    atol,
    wall_limit_s: float = SOLVE_IVP_WALL_LIMIT_S,
):
    """Adaptive run, member by member, sampled on the recording grid; Y ends at the last state."""
    from scipy.integrate import solve_ivp

    t_eval = t0 + np.arange(0, nsteps + 1, sampling.every_steps) * dt
    B = cn.batch
    buf_s = np.zeros((B, len(t_eval), len(sampling.state_idx)))
    buf_o = np.zeros((B, len(t_eval), len(sampling.out_idx)))
    f0 = _rhs(cn, 0, method)
    f0(t_eval[0], Y[0])  # compiles what the first evaluation needs, before the clock starts
    clock = _Clock(wall_limit_s, method)
    for b in range(B):
        f = _rhs(cn, b, method)
        f.clock = clock
        sol = solve_ivp(
            f,
            (t_eval[0], t_eval[-1]),
            Y[b],
            method=method,
            t_eval=t_eval,
            rtol=rtol,
            atol=atol,
            max_step=max(dt, 1.0),
        )
        if not sol.success:
            raise NumericError(
                f"solve_ivp ({method}) failed: {sol.message}",
                time_ms=float(sol.t[-1]) if sol.t.size else None,
            )
        ys = sol.y.T
        bad = ~np.isfinite(ys)
        if bad.any():
            r, c = np.argwhere(bad)[0]
            raise NumericError(
                f"state '{cn.state_names[c]}' became non-finite at t = {t_eval[r]:.3f} ms",
                time_ms=float(t_eval[r]),
                variable=cn.state_names[c],
            )
        buf_s[b] = ys[:, sampling.state_idx]
        for r in range(len(t_eval)):
            if r % 1000 == 0:
                clock.check(t_eval[r], "had computed the outputs up to")
            buf_o[b, r] = cn.outputs(ys[r], b, t_eval[r])[sampling.out_idx]
        Y[b] = ys[-1]
    return t_eval, buf_o, buf_s
