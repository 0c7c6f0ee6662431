"""Standalone simulation: one entry point composing a network, an integrator and a sampling.

``simulate(spec, duration="10 s", dt="1 ms", method="rk4", substeps=4)`` runs a network on its
own (no body).  Methods:

* the fixed-step kernels of :mod:`neurodsl.core.integrators` (``rk4``, ``exp_midpoint``,
  ``exp_euler``, ``euler``; the ones used in lock-step with physics): ``dt`` is the macro step
  (recording grid), ``substeps`` the number of integrator steps in it.
* ``solve_ivp:<METHOD>`` — :func:`scipy.integrate.solve_ivp` (``RK45``, ``LSODA``, ``Radau``,
  ``BDF``, ``DOP853``...) with ``rtol``/``atol``, sampled on the same grid.

What is recorded and how often is a :class:`~neurodsl.integrate.sampling.Sampling` built from the
spec's monitors.  Results (:class:`~neurodsl.integrate.results.SimulationResult`) hold the time
grid (ms), every population's output and the monitored state variables, and are saved as
``traces.npz`` + ``run.json`` (resolved spec, seed, variables, package versions) by
:meth:`SimulationResult.save`.
"""

from __future__ import annotations

import time as _time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..compile.network import CompiledNetwork, compile_network
from ..compile.noise import check_noise_method
from ..core import integrators
from ..core.errors import NumericError, SpecError
from ..core.units import TIME, UnitError, parse_quantity
from ..lang.resolve import ResolvedNetwork, load_network
from .adaptive import SOLVE_IVP_WALL_LIMIT_S, run_solve_ivp
from .results import SimulationResult, package_versions, resolved_spec
from .sampling import Sampling

__all__ = ["Sampling", "SimulationResult", "as_ms", "simulate"]
# couple/loop.py imports package_versions and resolved_spec from here (their home: .results)


def as_ms(x: Any, what: str = "time", default_unit_s: bool = False) -> float:
    """A time as ms: numbers are ms (or s when ``default_unit_s``), strings may carry units."""
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        return float(x) * (1000.0 if default_unit_s else 1.0)
    try:
        return parse_quantity(x).to(TIME, what)
    except UnitError as e:
        raise SpecError(f"{what}: {e}") from None


def simulate(
    spec: str | Path | ResolvedNetwork | CompiledNetwork,
    duration: Any = None,
    dt: Any = None,
    method: str | None = None,
    substeps: int | None = None,
    variables: Mapping[str, float] | list | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    seed: int | None = None,
    initial_state: np.ndarray | None = None,
    t0: float = 0.0,
    wall_limit_s: float = SOLVE_IVP_WALL_LIMIT_S,
) -> SimulationResult:
    """Simulate a network on its own.  Durations/steps are ms or strings with units ("10 s").

    Defaults come from the spec's ``simulation`` section.  ``variables`` overrides named variables
    (a list of mappings runs a batch).  A non-finite state raises :class:`NumericError` naming the
    variable and the time.  The network's noise currents are sampled from ``seed`` (the spec's
    ``simulation.seed`` by default; :mod:`neurodsl.compile.noise`).  A ``solve_ivp:`` run stops
    after ``wall_limit_s`` seconds of computing, whatever its method (:mod:`.adaptive`).
    """
    if isinstance(spec, CompiledNetwork):
        cn = spec
        if variables is not None:
            cn.set_variables(variables)
    else:
        net = spec if isinstance(spec, ResolvedNetwork) else load_network(spec, method=method)
        cn = compile_network(net, variables)
    net = cn.net
    sim = net.simulation
    duration_ms = as_ms(duration if duration is not None else sim.duration, "duration")
    dt_ms = as_ms(dt if dt is not None else sim.dt, "dt")
    method = method or sim.method
    substeps = int(substeps or sim.substeps)
    seed = sim.seed if seed is None else seed
    if dt_ms <= 0 or duration_ms <= 0:
        raise SpecError("duration and dt must be positive")
    problem = integrators.run_length_problem(duration_ms, dt_ms, substeps)
    if problem is not None:
        raise SpecError(problem)
    nsteps = int(round(duration_ms / dt_ms))
    sampling = Sampling.from_monitors(cn, dt_ms)
    Y = (
        cn.initial_state()
        if initial_state is None
        else np.array(np.broadcast_to(initial_state, (cn.batch, cn.n_state)))
    )
    wall0 = _time.perf_counter()
    t, outs, states = _integrate(
        cn, Y, t0, dt_ms, nsteps, substeps, method, seed, sampling, rtol, atol, wall_limit_s
    )
    wall = _time.perf_counter() - wall0
    meta = _meta(cn, duration_ms, dt_ms, method, substeps, seed, wall)
    if cn.batch == 1:
        outs, states = outs[0], states[0]
    return SimulationResult(
        t,
        list(net.populations),
        outs,
        sampling.state_labels,
        states,
        meta,
        final_state=Y,
        state_names=list(cn.state_names),
    )


def _integrate(
    cn: CompiledNetwork, Y, t0, dt_ms, nsteps, substeps, method, seed, sampling, rtol, atol, wall_limit_s
):
    """The run itself: the fixed-step kernel (with the network's noise sampled for it) or solve_ivp."""
    problem = integrators.check_method(method) or check_noise_method(method, cn.noise)
    if problem is not None:
        raise SpecError(problem)
    if method in integrators.INTEGRATORS:
        try:
            cn.sample_noise(t0, dt_ms, nsteps, int(seed), dt_ms / substeps)
        except ValueError as e:
            raise SpecError(str(e)) from None
        try:
            t, outs, states = _run_fixed(
                cn, Y, t0, dt_ms, nsteps, substeps, integrators.get(method).id, sampling
            )
        finally:
            cn.clear_noise()
    else:
        t, outs, states = run_solve_ivp(
            cn,
            Y,
            t0,
            dt_ms,
            nsteps,
            sampling,
            method.split(":", 1)[1] if ":" in method else "LSODA",
            rtol,
            atol,
            wall_limit_s,
        )
    return t, outs, states


def _meta(cn: CompiledNetwork, duration_ms, dt_ms, method, substeps, seed, wall) -> dict:
    """The run's provenance (``run.json``)."""
    net = cn.net
    meta = {
        "kind": "simulate",
        "spec": str(net.file),
        "network": net.name,
        "duration_ms": duration_ms,
        "dt_ms": dt_ms,
        "method": method,
        "substeps": substeps,
        "seed": seed,
        "batch": cn.batch,
        "wall_time_s": wall,
        "variables": cn.variables if cn.batch > 1 else cn.variables[0],
        "resolved_spec": resolved_spec(net, cn.variables[0]),
        "versions": package_versions(),
        "created": _time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    if cn.noise:
        meta["noise"] = cn.noise_record(int(seed))
    return meta


def _run_fixed(cn: CompiledNetwork, Y, t0, dt, nsteps, substeps, method, sampling: Sampling):
    """Fixed-step run in one kernel call (every member, recording included); Y is advanced in place."""
    h = dt / substeps
    nrec = sampling.rows(nsteps)
    B = cn.batch
    buf_s = np.zeros((B, nrec, len(sampling.state_idx)))
    buf_o = np.zeros((B, nrec, len(sampling.out_idx)))
    status = np.full(B, -1, dtype=np.int64)
    fail = np.full(B, -1, dtype=np.int64)
    cn.kernels.run(
        Y,
        float(t0),
        float(h),
        int(substeps),
        int(method),
        int(nsteps),
        int(sampling.every_steps),
        sampling.state_idx,
        sampling.out_idx,
        buf_s,
        buf_o,
        *cn.net_args,
        cn.zero_external(),
        cn.make_work(),
        status,
        fail,
    )
    for b in range(B):
        if status[b] >= 0:
            tm = t0 + fail[b] * dt
            raise NumericError(
                f"state '{cn.state_names[status[b]]}' became non-finite at t = {tm:.3f} ms "
                f"(batch member {b}); try a smaller dt or more substeps",
                time_ms=tm,
                variable=cn.state_names[status[b]],
            )
    t = t0 + np.arange(nrec) * dt * sampling.every_steps
    return t, buf_o, buf_s
