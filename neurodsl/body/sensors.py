"""Flat, dotted sensor names and the flat sensor vector.

Names (what feedback pathways in network specs bind to)::

    <leg>.<joint>.angle | velocity              rad, rad/s (0 = standing posture; see docs/reference/body.md)
    <leg>.<muscle>.length | velocity            m, m/s (spatial-tendon path; + lengthening)
    <leg>.<muscle>.lnorm                        length / L_opt
    <leg>.<muscle>.force                        N, tension (≥ 0) applied in the last physics step
    <leg>.<muscle>.activation                   0..1, activation used in the last physics step
    <leg>.foot.load                             N, ground normal force on the foot (touch sensor)
    torso.x | y | z                             m, world position of the torso origin
    torso.roll | pitch | yaw                    rad (z-y-x Euler angles of the torso)
    torso.vx                                    m/s, world-frame forward velocity
    <leg>.foot.x | y | z                        m, world position of the foot's centre (where the leg
                                                steps: a terrain's footprints, a strip's verification)

with ``<leg>`` in ``LF RF LH RH``.  The flat vector is grouped by quantity, in this order: joint
angles, joint velocities, muscle lengths, muscle velocities, lnorm, force, activation (each in leg
then spec order), foot loads, torso, foot positions.  :func:`resolve_sensors` turns names into
indices once, with located, did-you-mean errors; the hot path then only indexes.
"""

from __future__ import annotations

from typing import Callable, Iterable, Sequence, Union

import numpy as np

from ..core.errors import Diagnostic, SpecError, did_you_mean
from .spec import LEGS, BodySpec, load_body

__all__ = [
    "JOINT_QUANTITIES",
    "MUSCLE_QUANTITIES",
    "FOOT_QUANTITIES",
    "TORSO_QUANTITIES",
    "FOOT_POSITION",
    "SensorLayout",
    "sensor_layout",
    "sensor_names",
    "resolve_sensors",
    "Where",
]

JOINT_QUANTITIES = ("angle", "velocity")
MUSCLE_QUANTITIES = ("length", "velocity", "lnorm", "force", "activation")
FOOT_QUANTITIES = ("load",)
TORSO_QUANTITIES = ("x", "y", "z", "roll", "pitch", "yaw", "vx")
FOOT_POSITION = ("x", "y", "z")

#: a location for error messages: a Diagnostic (its file/line/col/path are used), a tuple
#: ``(file, line, col, path)``, a callable ``(i, name) -> either``, or a sequence with one per name.
Where = Union[None, Diagnostic, tuple, Callable, Sequence]


class SensorLayout:
    """Names and offsets of the flat sensor vector of one body."""

    def __init__(self, joints: Sequence[str], muscles: Sequence[str], legs: Sequence[str] = LEGS):
        self.joints = list(joints)
        self.muscles = list(muscles)
        self.legs = list(legs)
        self.feet = [f"{leg}.foot" for leg in self.legs]
        names: list[str] = []
        self.blocks: dict[str, slice] = {}

        def block(key, items, q):
            start = len(names)
            names.extend(f"{it}.{q}" for it in items)
            self.blocks[key] = slice(start, len(names))

        for q in JOINT_QUANTITIES:
            block(f"joint.{q}", self.joints, q)
        for q in MUSCLE_QUANTITIES:
            block(f"muscle.{q}", self.muscles, q)
        block("foot.load", self.feet, "load")
        start = len(names)
        names.extend(f"torso.{q}" for q in TORSO_QUANTITIES)
        self.blocks["torso"] = slice(start, len(names))
        start = len(names)
        names.extend(f"{foot}.{q}" for foot in self.feet for q in FOOT_POSITION)
        self.blocks["foot.position"] = slice(start, len(names))
        self.names = names
        self.index = {n: i for i, n in enumerate(names)}
        self.n = len(names)
        self._cache: dict[tuple, np.ndarray] = {}
        self._leg_joints = {
            leg: [j.split(".", 1)[1] for j in self.joints if j.startswith(leg + ".")] for leg in self.legs
        }
        self._leg_muscles = {
            leg: [m.split(".", 1)[1] for m in self.muscles if m.startswith(leg + ".")] for leg in self.legs
        }

    # ------------------------------------------------------------------ name checking
    def explain(self, name: str) -> str:
        """Why ``name`` is not a sensor, with a did-you-mean."""
        parts = str(name).split(".")
        if parts[0] == "torso":
            q = ".".join(parts[1:])
            return (
                f"unknown torso quantity '{q}'"
                + did_you_mean(q, TORSO_QUANTITIES)
                + f" (torso has {', '.join(TORSO_QUANTITIES)})"
            )
        if parts[0] not in self.legs:
            guess = did_you_mean(str(name), self.names) or did_you_mean(parts[0], self.legs + ["torso"])
            return (
                f"unknown sensor '{name}'"
                + guess
                + " (sensor names are <leg>.<joint|muscle|foot>.<quantity> or torso.<quantity>)"
            )
        leg = parts[0]
        if len(parts) != 3:
            return f"'{name}' is not <leg>.<joint|muscle|foot>.<quantity>" + did_you_mean(
                str(name), self.names
            )
        _, part, q = parts
        joints, muscles = self._leg_joints[leg], self._leg_muscles[leg]
        if part == "foot":
            return f"unknown foot quantity '{q}'" + did_you_mean(q, FOOT_QUANTITIES) + " (feet have: load)"
        if part in joints:
            return (
                f"unknown joint quantity '{q}'"
                + did_you_mean(q, JOINT_QUANTITIES)
                + f" (joints have: {', '.join(JOINT_QUANTITIES)})"
            )
        if part in muscles:
            return (
                f"unknown muscle quantity '{q}'"
                + did_you_mean(q, MUSCLE_QUANTITIES)
                + f" (muscles have: {', '.join(MUSCLE_QUANTITIES)})"
            )
        kind = (
            "joint"
            if q in JOINT_QUANTITIES and q not in MUSCLE_QUANTITIES
            else ("muscle" if q in MUSCLE_QUANTITIES and q not in JOINT_QUANTITIES else "joint or muscle")
        )
        cands = joints if kind == "joint" else muscles if kind == "muscle" else joints + muscles + ["foot"]
        return (
            f"leg {leg} has no {kind} '{part}'"
            + did_you_mean(part, cands)
            + f" ({kind}s of {leg}: {', '.join(cands)})"
        )

    def resolve(self, names: Iterable[str], where: Where = None) -> np.ndarray:
        """Indices of ``names`` in the flat vector (cached); :class:`SpecError` for unknown ones."""
        names = tuple(names)
        hit = self._cache.get(names)
        if hit is not None:
            return hit
        diags = []
        idx = np.empty(len(names), dtype=np.intp)
        for i, n in enumerate(names):
            k = self.index.get(n)
            if k is None:
                diags.append(_locate(where, i, n, self.explain(n)))
                k = -1
            idx[i] = k
        if diags:
            raise SpecError(diags)
        idx.setflags(write=False)
        self._cache[names] = idx
        return idx


def _locate(where: Where, i: int, name: str, message: str) -> Diagnostic:
    """A Diagnostic carrying ``message`` at the location ``where`` gives for the i-th name."""
    w = where
    if callable(w):
        w = w(i, name)
    elif isinstance(w, list) or (isinstance(w, Sequence) and w and not isinstance(w, (str, tuple))):
        w = w[i] if i < len(w) else None
    elif isinstance(w, tuple) and w and isinstance(w[0], (tuple, Diagnostic)):
        w = w[i] if i < len(w) else None  # a tuple of locations, one per name
    if isinstance(w, Diagnostic):
        return Diagnostic(message, w.file, w.line, w.col, w.path)
    if isinstance(w, tuple) and w:
        file, line, col, path = (tuple(w) + (0, 0, ()))[:4]
        return Diagnostic(message, str(file), int(line or 0), int(col or 0), tuple(path or ()))
    return Diagnostic(message, "<sensors>")


_LAYOUTS: dict[int, tuple] = {}


def sensor_layout(spec: BodySpec) -> SensorLayout:
    """The (cached) :class:`SensorLayout` of a body spec."""
    hit = _LAYOUTS.get(id(spec))
    if hit is not None and hit[0] is spec:
        return hit[1]
    lay = SensorLayout(spec.joint_names(), spec.muscle_names())
    _LAYOUTS[id(spec)] = (spec, lay)
    return lay


def sensor_names(spec: BodySpec | None = None) -> list[str]:
    """Every sensor name of ``spec`` (default: the cat), in flat-vector order."""
    if spec is None:
        spec = load_body()
    return list(sensor_layout(spec).names)


def resolve_sensors(
    names: Iterable[str], spec: BodySpec | SensorLayout | None = None, where: Where = None
) -> np.ndarray:
    """Indices of sensor ``names`` in the flat vector; raises a located :class:`SpecError`.

    ``where`` places errors in the caller's file: a :class:`Diagnostic`, ``(file, line, col, path)``,
    a callable ``(i, name) -> location``, or one location per name.
    """
    if isinstance(spec, SensorLayout):
        lay = spec
    else:
        if spec is None:
            spec = load_body()
        lay = sensor_layout(spec)
    return lay.resolve(names, where)
