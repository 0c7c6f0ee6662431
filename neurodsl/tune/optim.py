"""Optimisers behind one ask/tell interface (maximisation): the paper's real-coded GA and CMA-ES.

Both are deterministic for a seed: generation ``g`` draws from its own child stream
``numpy.random.SeedSequence(seed, spawn_key=(g,))``, so a run resumed from a checkpoint draws exactly
what an uninterrupted run would have.  ``state()`` is a snapshot in plain data — a JSON-able mapping
and a mapping of numeric arrays (:mod:`neurodsl.tune.checkpoint`) — and ``from_state`` restores it:
the GA from its population, CMA-ES by replaying the candidates and losses it was told.

Interface::

    opt = GA(lo, hi, x0, population=300, seed=1)
    while opt.generation < G:
        X = opt.ask()                 # (n, d) candidates of this generation
        known = opt.known()           # fitness already known for some rows (elites), NaN otherwise
        f = evaluate(X[isnan(known)]) ...
        opt.tell(X, f)                # NaN = failed evaluation (the worst fitness)

GA (Habu et al. 2019, "Parameter tuning"; equations.md §7):

* initial population of ``population`` individuals near ``x0``: Gaussian (std) or uniform
  (half-width) of ``spread`` × each parameter's range (or × |x0|), clipped to the bounds; the first
  individual is ``x0`` itself when ``include_current``;
* ``elites`` best individuals copied unchanged (their fitness carried over, not re-evaluated);
* the rest bred in pairs: two parents drawn by roulette wheel on the shifted fitness, crossed with
  probability ``pair_rate`` (1.0: every pair); each gene crossed with probability ``locus_rate``
  (BLX-α: each child's gene uniform on ``[lo − αI, hi + αI]``, ``I = |x¹ − x²|``), otherwise child 1
  inherits parent 1's gene and child 2 parent 2's; children clipped to the bounds.
* roulette: ``p_i ∝ f_i − min f`` when some fitness is negative, ``∝ f_i`` otherwise (the paper's
  fitness, a time, is ≥ 0); failed evaluations count as the minimum; all-equal → uniform.
"""

from __future__ import annotations

import abc
import copy
import math
from typing import Optional

import numpy as np

from .checkpoint import check_optimizer_state
from .operators import blx_alpha, generation_rng, initial_population, roulette_probabilities

__all__ = [
    "Optimizer",
    "GA",
    "CMAES",
    "blx_alpha",
    "roulette_probabilities",
    "make_optimizer",
    "initial_population",
    "generation_rng",
]


class Optimizer(abc.ABC):
    """ask/tell over a box ``[lo, hi]``; maximises."""

    name = "optimizer"
    generation: int
    best_x: Optional[np.ndarray]
    best_f: float

    @abc.abstractmethod
    def ask(self) -> np.ndarray:  # pragma: no cover - interface
        """The candidates of the current generation (rows), in the box."""

    def known(self) -> np.ndarray:
        """Fitness already known for the rows of :meth:`ask` (NaN where it must be evaluated)."""
        return np.full(len(self.ask()), np.nan)

    @abc.abstractmethod
    def tell(self, X: np.ndarray, f: np.ndarray) -> None:  # pragma: no cover - interface
        """Their fitnesses (NaN: failed); advances to the next generation."""

    def forget(self) -> None:
        """Forget the best so far (the fitness has changed: a support schedule lowered the harness)."""
        self.best_x, self.best_f = None, -np.inf

    def _track_best(self, X, f) -> None:
        f = np.asarray(f, float)
        if np.isfinite(f).any():
            i = int(np.nanargmax(np.where(np.isfinite(f), f, -np.inf)))
            if self.best_x is None or f[i] > self.best_f:
                self.best_x, self.best_f = np.array(X[i], float), float(f[i])

    def state(self) -> tuple[dict, dict[str, np.ndarray]]:
        """(plain scalars, arrays) of the optimiser: everything :meth:`from_state` needs."""
        meta, arrays = {}, {}
        for k, v in self.__dict__.items():
            if isinstance(v, np.ndarray):
                arrays[k] = v.copy()
            elif v is None or isinstance(v, (bool, int, float, str, dict)):
                meta[k] = copy.deepcopy(v)
        return meta, arrays

    @classmethod
    def from_state(cls, meta: dict, arrays: dict):
        obj = cls.__new__(cls)
        obj.__dict__.update(copy.deepcopy(meta))
        obj.__dict__.update({k: np.array(v) for k, v in arrays.items()})
        return obj


class GA(Optimizer):
    """The paper's real-coded GA with BLX-α (see the module docstring)."""

    name = "ga"

    def __init__(
        self,
        lo,
        hi,
        x0,
        population: int = 300,
        seed: int = 0,
        elites: int = 2,
        alpha: float = 0.5,
        locus_rate: float = 0.3,
        pair_rate: float = 1.0,
        distribution: str = "gaussian",
        spread: float = 0.1,
        relative_to: str = "range",
        include_current: bool = True,
    ):
        self.lo, self.hi = np.asarray(lo, float), np.asarray(hi, float)
        self.x0 = np.asarray(x0, float)
        self.n, self.seed = int(population), int(seed)
        self.elites = min(int(elites), self.n)
        self.alpha, self.locus_rate, self.pair_rate = float(alpha), float(locus_rate), float(pair_rate)
        self.generation = 0
        self.best_x, self.best_f = None, -np.inf
        rng = generation_rng(self.seed, 0)
        self.X = initial_population(
            self.lo, self.hi, self.x0, self.n, rng, distribution, spread, relative_to, include_current
        )
        self.F_known = np.full(self.n, np.nan)
        self.rng_state = rng.bit_generator.state

    _SCALARS = {"n": int, "seed": int, "elites": int, "alpha": float, "locus_rate": float}
    _SCALARS.update({"pair_rate": float, "generation": int, "best_f": float})

    @classmethod
    def from_state(cls, meta: dict, arrays: dict):
        """The GA of a checkpoint, its state checked first (a :class:`ValueError` says what is wrong)."""
        shapes = {"lo": ("d",), "hi": ("d",), "x0": ("d",), "X": ("n", "d"), "F_known?": ("n",)}
        check_optimizer_state("GA", meta, arrays, cls._SCALARS, shapes)
        if not (
            0 <= meta["elites"] <= meta["n"] and 0 <= meta["locus_rate"] <= 1 and 0 <= meta["pair_rate"] <= 1
        ):
            raise ValueError("GA state: elites, locus_rate or pair_rate out of range")
        if not (math.isfinite(meta["alpha"]) and meta["alpha"] >= 0):
            raise ValueError(f"GA state: alpha {meta['alpha']}")
        X, lo, hi = (np.asarray(arrays[k], float) for k in ("X", "lo", "hi"))
        if not (np.all(lo < hi) and np.all(X >= lo) and np.all(X <= hi)):
            raise ValueError("GA state: the population is not inside the bounds")
        return super().from_state(meta, arrays)

    def ask(self) -> np.ndarray:
        return self.X.copy()

    def known(self) -> np.ndarray:
        return self.F_known.copy()

    def forget(self) -> None:
        """The best so far and the elites' fitness, to be evaluated again under the new fitness."""
        super().forget()
        self.F_known[:] = np.nan

    def tell(self, X: np.ndarray, f: np.ndarray) -> None:
        X, f = np.asarray(X, float), np.asarray(f, float)
        self._track_best(X, f)
        self.X, self.F_known = self.breed(X, f, generation_rng(self.seed, self.generation + 1))
        self.generation += 1

    def breed(self, X: np.ndarray, f: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """The next population (and the fitness known for it: the elites') from ``X`` with ``f``."""
        n, d = self.n, X.shape[1]
        order = np.argsort(np.where(np.isfinite(f), f, -np.inf), kind="stable")[::-1]
        new = np.empty((n, d))
        known = np.full(n, np.nan)
        k = self.elites
        new[:k] = X[order[:k]]
        known[:k] = f[order[:k]]
        p = roulette_probabilities(f)
        while k < n:
            i, j = rng.choice(len(X), size=2, p=p)
            if rng.random() < self.pair_rate:
                c1, c2, _ = blx_alpha(X[i], X[j], self.alpha, self.locus_rate, rng, self.lo, self.hi)
            else:
                c1, c2 = X[i].copy(), X[j].copy()
            new[k] = c1
            k += 1
            if k < n:
                new[k] = c2
                k += 1
        self.rng_state = rng.bit_generator.state
        return new, known


class _Randn:
    """CMA-ES's normal sampler bound to the current generation's stream (picklable)."""

    def __init__(self):
        self.rng = np.random.default_rng(0)

    def __call__(self, *shape):
        return self.rng.standard_normal(shape)


class CMAES(Optimizer):
    """CMA-ES (``cma`` package) on the box mapped to [0, 1]^d; maximises the fitness."""

    name = "cmaes"

    def __init__(self, lo, hi, x0, population: int = 20, seed: int = 0, sigma0: float = 0.2, **_ignored):
        import cma

        self.lo, self.hi = np.asarray(lo, float), np.asarray(hi, float)
        self.n, self.seed = int(population), int(seed)
        self.generation = 0
        self.best_x, self.best_f = None, -np.inf
        self._randn = _Randn()
        z0 = (np.asarray(x0, float) - self.lo) / (self.hi - self.lo)
        opts = {
            "popsize": self.n,
            "bounds": [0.0, 1.0],
            "seed": self.seed + 1,
            "verbose": -9,
            "randn": self._randn,
            "verb_log": 0,
            "verb_disp": 0,
        }
        self._es = cma.CMAEvolutionStrategy(list(z0), float(sigma0), opts)
        self._pending = None
        self.rng_state = None
        self.x0, self.sigma0 = np.asarray(x0, float), float(sigma0)
        d = len(self.lo)
        self.tells_z, self.tells_loss = np.zeros((0, self.n, d)), np.zeros((0, self.n))

    def _z_to_x(self, Z):
        return self.lo + np.asarray(Z) * (self.hi - self.lo)

    def ask(self) -> np.ndarray:
        if self._pending is None:
            rng = generation_rng(self.seed, self.generation)
            self._randn.rng = rng
            self._pending = np.array(self._es.ask(), float)
            self.rng_state = rng.bit_generator.state
        return np.clip(self._z_to_x(self._pending), self.lo, self.hi)

    def tell(self, X: np.ndarray, f: np.ndarray) -> None:
        if self._pending is None:
            self.ask()
        f = np.asarray(f, float)
        self._track_best(X, f)
        worst = np.nanmin(f[np.isfinite(f)]) if np.isfinite(f).any() else 0.0
        loss = -np.where(np.isfinite(f), f, worst - 1.0)
        self._es.tell(list(self._pending), list(loss))
        self.tells_z = np.concatenate([self.tells_z, self._pending[None]])
        self.tells_loss = np.concatenate([self.tells_loss, np.asarray(loss, float)[None]])
        self._pending = None
        self.generation += 1

    def state(self) -> tuple[dict, dict[str, np.ndarray]]:
        """The constructor's arguments, the best so far and every (candidates, losses) told: the
        ``cma`` object itself is rebuilt by replaying them (:meth:`from_state`)."""
        meta = {
            "n": self.n,
            "seed": self.seed,
            "sigma0": self.sigma0,
            "generation": self.generation,
            "best_f": self.best_f,
            "rng_state": self.rng_state,
        }
        arrays = {
            "lo": self.lo,
            "hi": self.hi,
            "x0": self.x0,
            "tells_z": self.tells_z,
            "tells_loss": self.tells_loss,
        }
        if self.best_x is not None:
            arrays["best_x"] = self.best_x
        return meta, {k: np.array(v) for k, v in arrays.items()}

    @classmethod
    def from_state(cls, meta: dict, arrays: dict):
        """A fresh CMA-ES from the same seed, told the same losses: the same state, bit for bit
        (each generation's candidates are checked against the recorded ones)."""
        shapes = {
            "lo": ("d",),
            "hi": ("d",),
            "x0": ("d",),
            "tells_z": (None, "n", "d"),
            "tells_loss?": (None, "n"),
        }
        check_optimizer_state(
            "CMA-ES", meta, arrays, {"n": int, "seed": int, "sigma0": float, "generation": int}, shapes
        )
        if not (math.isfinite(meta["sigma0"]) and meta["sigma0"] > 0) or not np.all(
            arrays["lo"] < arrays["hi"]
        ):
            raise ValueError("CMA-ES state: sigma0 or the bounds out of range")
        obj = cls(
            arrays["lo"],
            arrays["hi"],
            arrays["x0"],
            population=int(meta["n"]),
            seed=int(meta["seed"]),
            sigma0=float(meta["sigma0"]),
        )
        Z, L = np.asarray(arrays["tells_z"], float), np.asarray(arrays["tells_loss"], float)
        if Z.shape[0] != int(meta["generation"]) or L.shape != Z.shape[:2]:
            raise ValueError(
                f"CMA-ES state: {Z.shape[0]} recorded generations for generation {meta['generation']}"
            )
        for z, loss in zip(Z, L):
            obj.ask()
            if obj._pending.shape != z.shape or not np.array_equal(obj._pending, z):
                raise ValueError(
                    f"CMA-ES replay diverged at generation {obj.generation} (another version of "
                    "the cma package?)"
                )
            obj._es.tell(list(obj._pending), list(loss))
            obj._pending = None
            obj.generation += 1
        obj.tells_z, obj.tells_loss = Z.copy(), L.copy()
        obj.best_f = float(meta.get("best_f", -math.inf))
        obj.best_x = np.array(arrays["best_x"], float) if "best_x" in arrays else None
        obj.rng_state = meta.get("rng_state")
        return obj


def _ga(problem) -> GA:
    o, ini = problem.spec.optimizer, problem.spec.initial
    return GA(
        problem.lo,
        problem.hi,
        problem.x0,
        population=o.population,
        seed=o.seed,
        elites=o.elites,
        alpha=o.alpha,
        locus_rate=o.locus_rate,
        pair_rate=o.pair_rate,
        distribution=ini.distribution,
        spread=ini.spread,
        relative_to=ini.relative_to,
        include_current=ini.include_current,
    )


def _cmaes(problem) -> CMAES:
    o = problem.spec.optimizer
    return CMAES(problem.lo, problem.hi, problem.x0, population=o.population, seed=o.seed, sigma0=o.sigma0)


#: the optimisers a tuning spec can name (``optimizer.method``): name -> (class, build from a problem)
OPTIMIZERS: dict[str, tuple[type, "callable"]] = {"ga": (GA, _ga), "cmaes": (CMAES, _cmaes)}


def make_optimizer(problem) -> Optimizer:
    """The optimiser a :class:`~neurodsl.tune.problem.TuneProblem` asks for."""
    return OPTIMIZERS[problem.spec.optimizer.method][1](problem)


def optimizer_class(name: str) -> type:
    return OPTIMIZERS[name][0]
