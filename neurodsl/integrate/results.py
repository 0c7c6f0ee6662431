"""Results of runs and the run directory they are saved as.

A run directory holds ``traces.npz`` (the arrays) and ``run.json`` (the sidecar: what ran, with
the resolved spec, variables, seed and package versions, so a run can be traced and repeated).
Both result types use it:

* :class:`SimulationResult` — a standalone run (:func:`neurodsl.integrate.simulate.simulate`):
  population outputs and monitored states, time in **ms**, possibly a batch;
* :class:`LoopResult` — a closed-loop run (:class:`neurodsl.couple.loop.ClosedLoop`): population
  outputs and the body's sensors, time in **s** (stored as ms in ``traces.npz`` like every run).
"""

from __future__ import annotations

import io
import json
import os
import platform
import warnings
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import numpy as np

from ..core.errors import SpecError, SpecWarning, did_you_mean
from ..core.outputs import claim, new_run_id, write_atomic
from ..lang.expr import to_text
from ..lang.initial import STATE_FILE, state_file_text
from ..lang.resolve import ResolvedNetwork

__all__ = [
    "LoopResult",
    "SimulationResult",
    "package_versions",
    "resolved_spec",
    "save_run",
    "PHYSICS",
    "other_physics",
    "warn_other_physics",
]


@dataclass
class SimulationResult:
    """Traces of a standalone run; ``outputs``/``states`` have a batch axis when the run had one."""

    t: np.ndarray  # ms
    names: list[str]  # populations (user order)
    outputs: np.ndarray  # (batch, T, N) or (T, N) for batch 1
    state_labels: list[str]
    states: np.ndarray  # (batch, T, S')
    meta: dict = field(default_factory=dict)
    final_state: np.ndarray | None = None  # (batch, n_state): where the run ended, every state variable
    state_names: list[str] = field(default_factory=list)  # "pop.var" of final_state's columns

    def output(self, pop: str, member: int = 0) -> np.ndarray:
        o = self.outputs if self.outputs.ndim == 3 else self.outputs[None]
        return o[member, :, self.names.index(pop)]

    def trace(self, pop: str, var: str = "V", member: int = 0) -> np.ndarray:
        if var == "out":
            return self.output(pop, member)
        s = self.states if self.states.ndim == 3 else self.states[None]
        key = f"{pop}.{var}"
        if key not in self.state_labels:
            raise KeyError(f"'{key}' was not recorded" + did_you_mean(key, self.state_labels))
        return s[member, :, self.state_labels.index(key)]

    def save(self, out_dir: str | Path) -> Path:
        """The run directory; with ``state.yaml``, the final state (a state file another run can
        start from: ``initial: {file: ...}``), when the run was one member."""
        files = {}
        if self.final_state is not None and len(self.final_state) == 1 and self.state_names:
            files[STATE_FILE] = state_file_text(
                self.state_names,
                self.final_state[0],
                _relative(self.meta.get("spec"), out_dir),
                float(self.t[-1]) if len(self.t) else None,
                f"final state of a run of {self.meta.get('network', 'a network')}",
            )
        return save_run(
            out_dir,
            self.meta,
            files=files,
            t=self.t,
            outputs=self.outputs,
            states=self.states,
            names=np.array(self.names),
            state_labels=np.array(self.state_labels),
        )

    @classmethod
    def load(cls, out_dir: str | Path) -> SimulationResult:
        d = Path(out_dir)
        with open_traces(d) as z:
            try:
                res = cls(
                    z["t"],
                    [str(x) for x in z["names"]],
                    z["outputs"],
                    [str(x) for x in z["state_labels"]],
                    z["states"],
                )
            except KeyError as e:
                raise SpecError(f"{d}/traces.npz: not the traces of a neurodsl run (no {e})") from None
            rid = z["run_id"] if "run_id" in z.files else None
        res.meta = _read_meta(d)
        check_pair(d, rid, res.meta)
        return res


@dataclass
class LoopResult:
    """Traces of a closed-loop run (time in s)."""

    t: np.ndarray
    names: list[str]  # populations
    outputs: np.ndarray  # (T, N) float32
    sensor_names: list[str]
    sensors: np.ndarray  # (T, S) float32
    meta: dict = field(default_factory=dict)
    extras: dict = field(
        default_factory=dict
    )  # further traces: e.g. scheduled variables (T, k) and their names

    def sensor(self, name: str) -> np.ndarray:
        if name not in self.sensor_names:
            raise KeyError(f"no sensor '{name}'" + did_you_mean(name, self.sensor_names))
        return self.sensors[:, self.sensor_names.index(name)]

    def output(self, pop: str) -> np.ndarray:
        if pop not in self.names:
            raise KeyError(f"no population '{pop}'" + did_you_mean(pop, self.names))
        return self.outputs[:, self.names.index(pop)]

    def save(self, out_dir: str | Path) -> Path:
        return save_run(
            out_dir,
            self.meta,
            t=self.t * 1000.0,
            outputs=self.outputs,
            names=np.array(self.names),
            states=np.zeros((len(self.t), 0)),
            state_labels=np.array([], dtype=str),
            sensors=self.sensors,
            sensor_names=np.array(self.sensor_names),
            **self.extras,
        )

    @classmethod
    def load(cls, out_dir: str | Path) -> LoopResult:
        d = Path(out_dir)
        z = open_traces(d)
        with z:
            if "sensors" not in z.files:
                raise SpecError(f"{d}: not a closed-loop run (no sensor traces)")
            r = cls(
                z["t"] / 1000.0,
                [str(x) for x in z["names"]],
                z["outputs"],
                [str(x) for x in z["sensor_names"]],
                z["sensors"],
            )
            r.extras = {k: z[k] for k in z.files if k in ("scheduled", "scheduled_names")}
            rid = z["run_id"] if "run_id" in z.files else None
        r.meta = _read_meta(d)
        check_pair(d, rid, r.meta)
        return r


def _relative(spec: str | None, out_dir: str | Path) -> str:
    """The spec file's path as seen from the run directory (what a state file names as its network)."""
    if not spec:
        return ""
    try:
        return os.path.relpath(Path(spec).resolve(), Path(out_dir).resolve())
    except ValueError:  # another drive (Windows)
        return str(Path(spec).resolve())


def save_run(out_dir: str | Path, meta: dict, files: dict[str, str] | None = None, **arrays) -> Path:
    """A run directory: ``traces.npz`` (the arrays) and ``run.json`` (the sidecar), each written
    whole (:func:`neurodsl.core.outputs.write_atomic`) while this process holds the directory
    (:func:`~neurodsl.core.outputs.claim`), both carrying the same ``run_id``; ``files`` (name →
    text) are written beside them."""
    run_id = meta.get("run_id") or new_run_id()
    meta["run_id"] = run_id
    buf = io.BytesIO()
    np.savez_compressed(buf, run_id=np.array(run_id), **arrays)
    text = json.dumps(meta, indent=2, default=_jsonable)
    with claim(out_dir, "saving a run") as d:
        write_atomic(d / "traces.npz", buf.getvalue())
        write_atomic(d / "run.json", text)
        for name, body in (files or {}).items():
            write_atomic(d / name, body)
    return Path(out_dir)


def open_traces(d: Path):
    """``traces.npz`` of a run directory, read without pickles; a clear error when it is missing or broken."""
    p = d / "traces.npz"
    if not p.exists():
        raise SpecError(f"{d}: not a run directory (no traces.npz)")
    try:
        return np.load(p, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
        raise SpecError(f"{p}: not readable traces ({type(e).__name__}: {e})") from None


def _read_meta(d: Path) -> dict:
    p = d / "run.json"
    if not p.exists():
        return {}
    try:
        meta = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise SpecError(f"{p}: not readable ({type(e).__name__}: {e})") from None
    if not isinstance(meta, dict):
        raise SpecError(f"{p}: not a run sidecar (a JSON object)")
    return meta


def check_pair(d: Path, traces_id, meta: dict) -> None:
    """``traces.npz`` and ``run.json`` of ``d`` must come from the same run (their ``run_id``)."""
    rid = meta.get("run_id")
    if traces_id is not None and rid is not None and str(traces_id) != str(rid):
        raise SpecError(
            f"{d}: traces.npz (run {traces_id}) and run.json (run {rid}) are from different runs; "
            "an interrupted or concurrent write — run again"
        )


def _jsonable(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def package_versions() -> dict[str, str]:
    """Versions of Python and of the packages a run depends on (those installed), for the sidecar."""
    out = {"python": platform.python_version()}
    for p in (
        "neurodsl",
        "numpy",
        "scipy",
        "numba",
        "networkx",
        "pydantic",
        "ruamel.yaml",
        "mujoco",
        "dm-control",
    ):
        try:
            out[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            pass
    return out


#: the packages whose version moves a run's numbers (a physics engine's minor release moves contacts)
PHYSICS = ("mujoco", "dm-control")
_WARNED: set[str] = set()  # the records warned about by this process (each once)


def other_physics(versions: Mapping | None, what: str) -> str | None:
    """Why the installed physics is not the one ``versions`` (a record's) names, or None: the
    packages of :data:`PHYSICS` whose versions differ (one the record does not name is not held
    against it)."""
    if not isinstance(versions, Mapping):
        return None
    now = package_versions()
    differ = [p for p in PHYSICS if versions.get(p) is not None and str(versions[p]) != now.get(p)]
    if not differ:
        return None
    was = ", ".join(f"{p} {versions[p]}" for p in differ)
    have = ", ".join(f"{p} {now.get(p, 'not installed')}" for p in differ)
    return (
        f"{what} was made with {was}; installed: {have} — its numbers may not be reproduced "
        "(requirements/lock.txt pins the versions the records were made with)"
    )


def warn_other_physics(versions: Mapping | None, what: str) -> bool:
    """A ``warning: ...`` (:class:`~neurodsl.core.errors.SpecWarning`) when :func:`other_physics`
    finds a difference, once per record and process; whether there is one."""
    why = other_physics(versions, str(what))
    if why is not None and str(what) not in _WARNED:
        _WARNED.add(str(what))
        warnings.warn(SpecWarning(why), stacklevel=2)
    return why is not None


def resolved_spec(net: ResolvedNetwork, variables: Mapping[str, float]) -> dict:
    """A plain-data dump of the resolved network (what actually ran), for the sidecar."""
    return {
        "name": net.name,
        "file": net.file,
        "files": net.files,
        "variables": dict(variables),
        "populations": {
            n: {
                "model": p.model,
                "parameters": {k: to_text(v.expr) for k, v in p.params.items()},
                "init": {k: to_text(v.expr) for k, v in p.init.items()},
                "instance": p.instance,
                "role": p.role,
                "phase": p.phase,
            }
            for n, p in net.populations.items()
        },
        "motors": {p: m for p, (m, _) in net.motors.items()},
        "synapses": [
            {"source": s.source, "target": s.target, "type": s.type, "weight": to_text(s.weight)}
            for s in net.synapses
        ],
        "drives": {
            n: {
                "type": d.type,
                "value": to_text(d.signal.value),
                "ramp": None
                if d.signal.ramp is None
                else [d.signal.ramp[0], d.signal.ramp[1], to_text(d.signal.ramp[2])],
                "steps": [[t, to_text(v)] for t, v in d.signal.steps],
                "targets": {t: to_text(g) for t, g, _ in d.targets},
                "target_types": dict(d.types),
            }
            for n, d in net.drives.items()
        },
        "feedback": {
            n: {
                "type": f.type,
                "transform": to_text(f.transform),
                "delay_ms": f.delay_ms,
                "inputs": {i.symbol: (i.sensor if i.kind == "sensor" else i.kind) for i in f.inputs},
                "targets": {t: to_text(w) for t, w, _ in f.targets},
            }
            for n, f in net.feedback.items()
        },
        "models": {
            n: m.signature
            for n, m in net.models.items()
            if any(p.model == n for p in net.populations.values())
        },
    }
