"""The GA's operators (Habu et al. 2019, "Parameter tuning"; :mod:`neurodsl.tune.optim`): each
generation's own random stream, roulette selection, BLX-α crossover and the initial population."""

from __future__ import annotations

from typing import Optional

import numpy as np

__all__ = ["generation_rng", "roulette_probabilities", "blx_alpha", "initial_population"]


def generation_rng(seed: int, generation: int) -> np.random.Generator:
    """The random stream of one generation (child ``generation`` of the run's SeedSequence)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(generation,))))


def roulette_probabilities(f: np.ndarray) -> np.ndarray:
    """Selection probabilities of a roulette wheel on fitness ``f`` (NaN = failed, the worst)."""
    f = np.asarray(f, float)
    ok = np.isfinite(f)
    if not ok.any():
        return np.full(len(f), 1.0 / len(f))
    fmin = f[ok].min()
    g = np.where(ok, f, fmin)
    w = g - fmin if fmin < 0 else g
    s = w.sum()
    if not np.isfinite(s) or s <= 0:
        return np.full(len(f), 1.0 / len(f))
    return w / s


def blx_alpha(
    p1: np.ndarray,
    p2: np.ndarray,
    alpha: float,
    locus_rate: float,
    rng: np.random.Generator,
    lo: Optional[np.ndarray] = None,
    hi: Optional[np.ndarray] = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two children of parents ``p1``, ``p2``: crossed loci by BLX-α, the rest inherited.

    Returns ``(child1, child2, crossed_mask)``; children are clipped to ``[lo, hi]`` when given."""
    p1, p2 = np.asarray(p1, float), np.asarray(p2, float)
    d = p1.size
    cross = rng.random(d) < locus_rate
    a, b = np.minimum(p1, p2), np.maximum(p1, p2)
    span = b - a
    low, high = a - alpha * span, b + alpha * span
    u1, u2 = rng.random(d), rng.random(d)
    c1 = np.where(cross, low + u1 * (high - low), p1)
    c2 = np.where(cross, low + u2 * (high - low), p2)
    if lo is not None:
        c1, c2 = np.clip(c1, lo, hi), np.clip(c2, lo, hi)
    return c1, c2, cross


def initial_population(
    lo,
    hi,
    x0,
    n: int,
    rng: np.random.Generator,
    distribution: str = "gaussian",
    spread: float = 0.1,
    relative_to: str = "range",
    include_current: bool = True,
) -> np.ndarray:
    lo, hi, x0 = (np.asarray(v, float) for v in (lo, hi, x0))
    scale = spread * ((hi - lo) if relative_to == "range" else np.abs(x0))
    if distribution == "gaussian":
        X = x0 + rng.normal(size=(n, x0.size)) * scale
    else:
        X = x0 + rng.uniform(-1.0, 1.0, size=(n, x0.size)) * scale
    X = np.clip(X, lo, hi)
    if include_current and n:
        X[0] = x0
    return X
