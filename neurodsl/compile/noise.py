"""Noise currents sampled for a run: each noisy population's current as a table the kernels read.

A network's noise (:mod:`neurodsl.lang.noise`) compiles to one table per noisy population,
entering its model input like a drive of gain 1.  When a fixed-step run starts, the table is
filled with a path sampled from the run's seed on the run's step grid ``t_k = t0 + k dt``:

* **Ornstein-Uhlenbeck** (σ, τ): sampled exactly at the grid points, from the stationary law
  (η_0 ~ N(0, σ²)) and ``η_{k+1} = η_k e^{-dt/τ} + σ sqrt(1 - e^{-2 dt/τ}) ξ_k`` with ξ_k ~ N(0, 1):
  no discretisation error at any dt.  Between grid points the table is linear, so every stage of
  every method (rk4 at the step's end included) reads the path's value at its own time.
* **white** (σ): a current held constant over each step, of std σ·sqrt(1 ms / dt): its average
  over any whole number of steps has the std of white noise of intensity σ² ms (σ is the std of
  the 1 ms average).  Held values jump at the step boundaries, where rk4's last stage would read
  the next step's value, so white noise is refused for rk4 (:func:`check_noise_method`).

Adaptive methods (``solve_ivp:*``) assume a smooth right-hand side and are refused.  Streams:
``numpy.random.default_rng(seed)`` draws one array (batch member, population, step), so a run is
bit-identical for a seed and independent between batch members and seeds.
"""

from __future__ import annotations

import math

import numpy as np

from ..lang.noise import check_noise_method

__all__ = [
    "check_noise_method",
    "sample_paths",
    "install_tables",
    "NoiseStream",
    "WHITE_REFERENCE_MS",
    "MAX_SAMPLES",
]

#: white noise's sigma is the std of its average over this time (ms)
WHITE_REFERENCE_MS = 1.0
#: the most samples a run's noise tables may hold (batch x populations x steps): 2 GB of float64
MAX_SAMPLES = 250_000_000


def sample_paths(noise: list, batch: int, t0: float, dt: float, nsteps: int, seed: int, h: float) -> tuple:
    """Time rows and values of the noise tables of one run: ``(tab_t (P, K), tab_v (B, P, K), hold (P,))``
    for the ``P`` noisy populations, ``K = nsteps + 1`` grid points (ms, canonical units); ``dt`` the
    step (the grid), ``h`` the integrator's substep in it."""
    P, K = len(noise), nsteps + 1
    if batch * P * K > MAX_SAMPLES:
        raise ValueError(
            f"the noise of {P} populations over {nsteps} steps and {batch} batch members needs "
            f"{batch * P * K:,} samples (at most {MAX_SAMPLES:,}): run shorter pieces or a larger dt"
        )
    rng = np.random.default_rng(seed)
    tab_v = _chunk(noise, rng.standard_normal((batch, P, K)), dt, None)
    return _times(noise, t0, dt, 0, K, h), tab_v, _hold(noise)


def _hold(noise: list) -> np.ndarray:
    return np.array([n.kind == "white" for n in noise], dtype=np.int64)


def _times(noise: list, t0: float, dt: float, k0: int, K: int, h: float) -> np.ndarray:
    """Table times of grid points ``k0 .. k0 + K - 1`` (OU: the grid; white: held from t_k, so its
    breakpoints a quarter substep early: a stage at t_k, reached a little early by rounding, sees
    step k's value, and step k-1's last stage, at t_k - h/2 at the latest (midpoint), still its own)."""
    grid = t0 + dt * np.arange(k0, k0 + K)
    out = np.empty((len(noise), K))
    for p, n in enumerate(noise):
        out[p] = grid if n.kind == "ou" else grid - 0.25 * h
        if n.kind == "white" and k0 == 0:
            out[p, 0] = t0
    return out


def _chunk(noise: list, xi: np.ndarray, dt: float, last: np.ndarray | None) -> np.ndarray:
    """Noise values (batch, P, K) from standard normals ``xi``; ``last`` (batch, P): the values at the
    grid point before (an OU continues from it exactly; None: drawn from the stationary law)."""
    out = np.empty_like(xi)
    for p, n in enumerate(noise):
        if n.kind == "ou":
            out[:, p] = _ou(xi[:, p], n.sigma, n.tau_ms, dt, None if last is None else last[:, p])
        else:
            out[:, p] = n.sigma * math.sqrt(WHITE_REFERENCE_MS / dt) * xi[:, p]
    return out


def _ou(xi: np.ndarray, sigma: float, tau: float, dt: float, last: np.ndarray | None = None) -> np.ndarray:
    """Exact OU samples on a grid of step ``dt`` from standard normals ``xi`` (batch, K), after the
    values ``last`` (batch,) one step before, or from the stationary law."""
    from scipy.signal import lfilter

    a = math.exp(-dt / tau)
    x = sigma * math.sqrt(-math.expm1(-2.0 * dt / tau)) * xi
    if last is None:
        x[:, 0] = sigma * xi[:, 0]  # the stationary law at the first point
        return lfilter([1.0], [1.0, -a], x, axis=-1)  # out_k = a out_{k-1} + x_k
    y, _ = lfilter([1.0], [1.0, -a], x, axis=-1, zi=(a * np.asarray(last, float))[:, None])
    return y


class NoiseStream:
    """A closed loop's noise currents, sampled ahead of the run in chunks of :attr:`CHUNK` steps
    from one generator (the OU continued exactly from chunk to chunk), so that a run is the same
    however its steps are called.  :meth:`ensure` extends the path to a time and installs it in the
    network's tables (:func:`install_tables`)."""

    CHUNK = 4096

    def __init__(self, cn, seed: int, dt: float, h: float):
        self.cn, self.seed, self.dt, self.h = cn, int(seed), float(dt), float(h)
        self.rng = np.random.default_rng(self.seed)
        P = len(cn.noise)
        self.t = np.empty((P, 0))
        self.v = np.empty((1, P, 0))
        self._installed = None  # the table array the path was last put into

    def ensure(self, t_end_ms: float) -> None:
        """Sample (and install) the path up to at least ``t_end_ms`` and one grid point beyond."""
        need = int(math.ceil(t_end_ms / self.dt)) + 2
        if self.v.shape[2] >= need and self.cn.packed.tab_v is self._installed:
            return  # (new variables repack the network's tables: then the path goes in again)
        noise, P = self.cn.noise, len(self.cn.noise)
        while self.v.shape[2] < need:
            k0 = self.v.shape[2]
            if P * (k0 + self.CHUNK) > MAX_SAMPLES:
                raise ValueError(
                    f"the noise of {P} populations past {k0 * self.dt / 1000:.0f} s needs more than "
                    f"{MAX_SAMPLES:,} samples: run shorter pieces or a larger dt"
                )
            xi = self.rng.standard_normal((1, P, self.CHUNK))
            v = _chunk(noise, xi, self.dt, self.v[:, :, -1] if k0 else None)
            self.t = np.concatenate([self.t, _times(noise, 0.0, self.dt, k0, self.CHUNK, self.h)], axis=1)
            self.v = np.concatenate([self.v, v], axis=2)
        install_tables(self.cn, self.t, self.v, _hold(noise))
        self._installed = self.cn.packed.tab_v


def install_tables(cn, t: np.ndarray, v: np.ndarray, hold: np.ndarray) -> None:
    """Put noise paths (``t`` (P, K), ``v`` (batch, P, K)) into ``cn``'s noise tables in place of the
    ones it has: the other tables copied as they are now (values a schedule has written included),
    the packed buffers kept (their table lengths and hold flags written in place), so that what
    holds them (a schedule's writer, the lock-step) stays valid."""
    packed = cn.packed
    T, V = packed.tab_t, packed.tab_v
    rows = np.asarray(cn.noise_tables, dtype=np.int64)
    kmax = max(T.shape[1], t.shape[1])
    tab_t = np.full((T.shape[0], kmax), np.inf)
    tab_t[:, : T.shape[1]] = T
    tab_t[rows, : t.shape[1]] = t
    tab_v = np.zeros((V.shape[0], V.shape[1], kmax))
    tab_v[:, :, : V.shape[2]] = V
    tab_v[:, rows, : t.shape[1]] = v
    packed.write_ints("tab_n", rows, t.shape[1])
    packed.write_ints("tab_hold", rows, hold)
    packed.replace_tables(tab_t, tab_v)
