"""Checkpoints of a tuning run: plain data that cannot execute code when read.

One file, ``checkpoint.npz``, written atomically (temp file, fsync, ``os.replace``) after every
generation.  It is a NumPy archive read with ``allow_pickle=False``: numeric arrays, and one
0-d string array ``meta`` holding JSON — the generation, the optimiser's name and plain-data state,
the RNG state as integers, names and bounds, the history, the spec text, package versions.  Nothing
in it names a Python object to build, so a tampered file can at worst be refused.

Every load is validated (:func:`load_checkpoint`): the archive is read member by member within
declared limits (:func:`neurodsl.core.npzsafe.read_npz`: at most :data:`MAX_BYTES`, a member's
header must fit its data, no object arrays), its content hash (the member ``digest``, written
beside the others since format 3) must match, then the format version, the keys and their types,
the array shapes against the number of parameters, the population inside the bounds and the best
and last fitness what the history says; any problem is a :class:`SpecError` naming the file and
what is wrong.  A checkpoint of format 2 (before the hash) is read, with ``unchecked`` set and a
warning.  The pickle checkpoints of format 1 (``checkpoint.pkl``) are not read any more: they could
run code.

An optimiser's state is what its :meth:`~neurodsl.tune.optim.Optimizer.state` returns — a JSON
mapping and a mapping of arrays (CMA-ES keeps the candidates and losses it was told, and is rebuilt
by replaying them; :mod:`neurodsl.tune.optim`).
"""

from __future__ import annotations

import io
import json
import math
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from ..core.errors import SpecError, SpecWarning
from ..core.npzsafe import DIGEST, content_hash, read_npz
from ..core.outputs import write_atomic

__all__ = [
    "CHECKPOINT",
    "FORMAT",
    "json_bytes",
    "save_checkpoint",
    "load_checkpoint",
    "check_optimizer_state",
    "MAX_POPULATION",
    "MAX_GENERATIONS",
]

CHECKPOINT = "checkpoint.npz"
FORMAT = 3
#: formats read: 3 holds its content hash; 2 (before it) is read without an integrity check
READS = (2, 3)
_OLD = "checkpoint.pkl"
#: the largest checkpoint read (bytes, also the most its members may declare in all): a CMA-ES run's
#: record of every candidate it was told is ~8 bytes x parameters x candidates (4 MB for 5,000 of 80)
MAX_BYTES = 256 * 1024 * 1024
#: most members of a checkpoint (the shipped optimisers write fewer than 20)
MAX_MEMBERS = 256

#: top-level keys of ``meta`` and their JSON types
_META_TYPES: dict[str, tuple] = {
    "format": (int,),
    "generation": (int,),
    "target_generations": (int,),
    "best_fitness": (float, int, type(None)),
    "optimizer": (str,),
    "optimizer_state": (dict,),
    "rng_state": (dict, type(None)),
    "seed": (int,),
    "names": (list,),
    "fixed": (dict,),
    "history": (list,),
    "spec_text": (str,),
    "spec_file": (str,),
    "spec_base": (str,),
    "network_path": (str,),
    "versions": (dict,),
    "written": (str,),
}
#: arrays every checkpoint holds (optimiser arrays are prefixed ``opt.``)
_ARRAYS = ("population", "fitness", "lo", "hi", "x0", "best_x")


def json_bytes(obj) -> bytes:
    """JSON of results with numpy scalars/arrays; non-finite numbers become null."""

    def default(o):
        if isinstance(o, np.integer):
            return int(o)
        if isinstance(o, np.floating):
            return None if not math.isfinite(o) else float(o)
        if isinstance(o, np.ndarray):
            return clean(o.tolist())
        return str(o)

    def clean(o):
        if isinstance(o, float) and not math.isfinite(o):
            return None
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        return o

    return json.dumps(clean(obj), indent=1, default=default).encode()


def save_checkpoint(
    out: Path, meta: dict, arrays: dict[str, np.ndarray], opt_arrays: dict[str, np.ndarray]
) -> Path:
    """Write ``checkpoint.npz`` in ``out`` from plain data (``meta`` must be JSON-able)."""
    meta = dict(meta, format=FORMAT, written=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    payload = {k: np.asarray(v, float) for k, v in arrays.items() if v is not None}
    payload.update({f"opt.{k}": np.asarray(v) for k, v in opt_arrays.items()})
    for k, v in payload.items():
        if v.dtype == object:
            raise TypeError(f"checkpoint array '{k}' is not numeric")
    payload["meta"] = np.array(json.dumps(meta, allow_nan=True, default=_plain))
    payload[DIGEST] = np.array(content_hash(payload))
    buf = io.BytesIO()
    np.savez(buf, **payload)
    p = Path(out) / CHECKPOINT
    write_atomic(p, buf.getvalue())
    return p


def _plain(o):
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.floating):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not plain data: {type(o).__name__}")


def load_checkpoint(out_dir: str | Path) -> dict[str, Any]:
    """The checkpoint of a tuning directory as a dict (meta keys, arrays, ``opt_arrays``);
    a :class:`SpecError` for a missing, foreign, corrupted or inconsistent file."""
    d = Path(out_dir)
    p = d / CHECKPOINT
    if not p.exists():
        if (d / _OLD).exists():
            raise SpecError(
                f"{d / _OLD}: a checkpoint of format 1 (pickle), which is no longer read because "
                "unpickling can run code; start a new run from its best.yaml (tuning spec "
                "'initial:' or the network's variables)"
            )
        raise SpecError(f"{d}: no {CHECKPOINT} here (not a tuning directory, or no generation finished yet)")
    files = read_npz(p, MAX_BYTES, MAX_MEMBERS, "neurodsl checkpoint")
    out = _validate(p, files)
    if out["unchecked"]:
        warnings.warn(
            f"{p}: written before checkpoints held a content hash (format 2): read without an "
            "integrity check",
            SpecWarning,
            stacklevel=2,
        )
    return out


def _consistent(meta: dict, files: dict, bad) -> None:
    """What the parts of a checkpoint say about each other: the population inside the bounds, the
    best fitness and the last generation's what the history says (a rewritten array or value is
    refused even in a checkpoint without a content hash)."""
    lo, hi, pop, fit = files["lo"], files["hi"], files["population"], files["fitness"]
    if not (np.all(np.isfinite(pop)) and np.all(pop >= lo) and np.all(pop <= hi)):
        bad("the population is not inside the parameters' bounds")
    if "best_x" in files and not (np.all(np.isfinite(files["best_x"])) and np.all(files["best_x"] >= lo)):
        bad("'best_x' is not inside the parameters' bounds")
    if np.any(np.isposinf(fit)):
        bad("the fitness holds infinite values")
    best = meta["best_fitness"]
    if best is not None and (math.isnan(best) or best == math.inf):
        bad(f"best fitness {best}")
    best = None if best is None or best == -math.inf else best  # -inf: nothing succeeded yet
    if meta["history"]:
        last = meta["history"][-1]
        if not isinstance(last, dict):
            bad("the history's rows are not mappings")
        ok = np.isfinite(fit)
        if last.get("best_so_far") != best:
            bad(f"best fitness {best} is not the history's ({last.get('best_so_far')})")
        if last.get("best") != (float(np.max(fit[ok])) if ok.any() else None):
            bad("the last generation's fitness is not the history's")


def _validate(p: Path, files: dict[str, np.ndarray]) -> dict[str, Any]:
    def bad(msg: str):
        raise SpecError(f"{p}: not a valid neurodsl checkpoint: {msg}")

    if "meta" not in files or files["meta"].dtype.kind != "U" or files["meta"].shape != ():
        bad("no 'meta' record")
    try:
        meta = json.loads(str(files["meta"]))
    except (ValueError, RecursionError) as e:
        bad(f"'meta' is not JSON ({e})")
    if not isinstance(meta, dict):
        bad("'meta' is not a mapping")
    if meta.get("format") not in READS or isinstance(meta.get("format"), bool):
        bad(f"format {meta.get('format')!r} (this version reads formats {', '.join(map(str, READS))})")
    if meta["format"] >= 3:
        if DIGEST not in files or files[DIGEST].dtype.kind != "U" or files[DIGEST].shape != ():
            bad("no content hash (the 'digest' member)")
        if str(files[DIGEST]) != content_hash(files):
            bad("its content does not match its hash: it was changed after it was written (or is damaged)")
    for k, types in _META_TYPES.items():
        if k not in meta:
            bad(f"'{k}' is missing")
        if not isinstance(meta[k], types) or isinstance(meta[k], bool):
            bad(f"'{k}' has the wrong type ({type(meta[k]).__name__})")
    names = meta["names"]
    if not all(isinstance(n, str) for n in names):
        bad("'names' must be strings")
    d = len(names)
    for k in _ARRAYS:
        if k == "best_x" and k not in files:
            continue
        if k not in files:
            bad(f"array '{k}' is missing")
        a = files[k]
        if a.dtype.kind != "f":
            bad(f"array '{k}' is not floating point")
    pop, fit = files["population"], files["fitness"]
    if pop.ndim != 2 or pop.shape[1] != d or fit.shape != (pop.shape[0],):
        bad(f"population {pop.shape} / fitness {fit.shape} do not fit {d} parameters")
    for k in ("lo", "hi", "x0") + (("best_x",) if "best_x" in files else ()):
        if files[k].shape != (d,):
            bad(f"array '{k}' has shape {files[k].shape}, expected ({d},)")
    if not (np.all(np.isfinite(files["lo"])) and np.all(files["lo"] < files["hi"])):
        bad("bounds are not finite and increasing")
    if meta["generation"] < 0 or meta["generation"] != len(meta["history"]):
        bad(f"generation {meta['generation']} does not match the history ({len(meta['history'])} rows)")
    _consistent(meta, files, bad)
    out = dict(meta)
    out["unchecked"] = meta["format"] < 3  # no content hash to check it against
    out.update({k: files[k] for k in _ARRAYS if k in files})
    out.setdefault("best_x", None)
    out["opt_arrays"] = {k[4:]: v for k, v in files.items() if k.startswith("opt.")}
    for k, v in out["opt_arrays"].items():
        if v.dtype.kind not in "fiub":
            bad(f"optimiser array '{k}' is not numeric")
    return out


#: the most candidates per generation an optimiser holds, and the most generations of a run (the
#: tuning spec's limits too): 10^5 closed-loop evaluations take days on a workstation
MAX_POPULATION = 100_000
MAX_GENERATIONS = 100_000


def check_optimizer_state(name: str, meta: dict, arrays: dict, scalars: dict, shapes: dict) -> None:
    """A :class:`ValueError` naming what is wrong with an optimiser's saved state: ``scalars``
    (key → type) present and of that type, ``shapes`` (array → shape, ``"n"``/``"d"`` for the
    population and the number of parameters) present with that shape and finite (NaN allowed in
    fitness arrays, named with a trailing ``?``)."""
    if not isinstance(meta, dict) or not isinstance(arrays, dict):
        raise ValueError(f"{name} state: not a mapping")
    for k, t in scalars.items():
        v = meta.get(k)
        ok = isinstance(v, t) if t is not float else isinstance(v, (int, float))
        if not ok or isinstance(v, bool):
            raise ValueError(f"{name} state: '{k}' is {'missing' if k not in meta else repr(v)}")
    n = meta.get("n")
    if not 1 <= n <= MAX_POPULATION:
        raise ValueError(f"{name} state: population {n} (1 to {MAX_POPULATION:,})")
    d = np.shape(arrays.get("lo"))[0] if np.ndim(arrays.get("lo")) == 1 else None
    for k, shape in shapes.items():
        nan_ok, k = k.endswith("?"), k.rstrip("?")
        if k not in arrays:
            raise ValueError(f"{name} state: array '{k}' is missing")
        a = np.asarray(arrays[k])
        want = tuple({"n": n, "d": d}.get(x, x) for x in shape)
        if (
            a.dtype.kind not in "fiu"
            or a.ndim != len(want)
            or any(w is not None and w != g for w, g in zip(want, a.shape))
        ):
            raise ValueError(f"{name} state: array '{k}' has shape {a.shape}, expected {want}")
        if not np.all(np.isfinite(a) | (np.isnan(a) if nan_ok else False)):
            raise ValueError(f"{name} state: array '{k}' holds non-finite values")
    if "generation" in meta and meta["generation"] < 0:
        raise ValueError(f"{name} state: generation {meta['generation']}")
