"""The declarative body spec (``bodies/*.yaml``) as pydantic v2 models, plus its semantic checks.

Shape is checked by pydantic (unknown keys are errors, with a did-you-mean); meaning (do the sites a
muscle runs through exist, does a muscle cross the joints it claims to act on) by
:func:`check_body`, which reports ``file.yaml:line:col: dotted.path: message`` through the
document's source map.  No numpy here.

Quantities may carry units (:mod:`neurodsl.core.units`): lengths ``"96.9 mm"`` (bare number: m), masses
``"148 g"`` (bare: kg), forces ``"250 N"``, angles ``"30 deg"`` (bare: rad), the physics timestep
``"1 ms"`` (bare: ms, neurodsl's canonical time).

Geometry conventions (see ``docs/reference/body.md``): x forward, y left, z up.  Every leg joint is a hinge
about +y.  A positive joint angle turns the distal segment "backwards" (its distal end moves from
below the joint towards -x); the joint's ``extension_sign`` says whether that is extension (+1) or
flexion (-1).  Joint angle 0 is the standing posture given by the segments' ``pitch``.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal, Optional

from pydantic import Field

from ..core.anatomy import LEGS  # the leg names, written once below every layer (flat-vector order)
from ..core.errors import Collector, Diagnostic, did_you_mean
from ..core.paths import shipped_dir
from ..core.units import ANGLE, FORCE, LENGTH, MASS, TIME
from ..core.validation import StrictModel, quantity, validate_document
from ..core.yamlio import Document, load_yaml

__all__ = [
    "LEGS",
    "LEG_SIDES",
    "BodySpec",
    "LegSpec",
    "SegmentSpec",
    "MuscleSpec",
    "SiteSpec",
    "FootSpec",
    "GeomSpec",
    "TorsoSpec",
    "PhysicsSpec",
    "MuscleModelSpec",
    "load_body",
    "load_body_document",
    "check_body",
    "default_body_path",
]

#: leg -> (leg type key in ``legs:``, side sign: +1 left (+y), -1 right)
LEG_SIDES = {"LF": ("fore", 1), "RF": ("fore", -1), "LH": ("hind", 1), "RH": ("hind", -1)}


Length = quantity(LENGTH, "length", unit="m", example="96.9 mm")
Mass = quantity(MASS, "mass", unit="kg", example="6.0 kg")
Force = quantity(FORCE, "force", unit="N", example="20 N")
Angle = quantity(ANGLE, "angle", unit="rad", example="30 deg")
TimeMs = quantity(TIME, "time", unit="ms", example="1 ms")


class PhysicsSpec(StrictModel):
    timestep: TimeMs = Field(1.0, description="physics step (bare number: ms)")
    integrator: Literal["implicitfast", "Euler", "implicit"] = "implicitfast"
    gravity: float = Field(9.81, description="m/s^2, pointing -z")
    iterations: int = Field(20, ge=1, description="constraint solver iterations")

    @property
    def timestep_s(self) -> float:
        return self.timestep * 1e-3


class GeomSpec(StrictModel):
    """A torso geom.  Positions are torso-frame metres (origin between the hips, x forward)."""

    name: str
    type: Literal["capsule", "sphere", "ellipsoid", "box"]
    fromto: Optional[list[Length]] = Field(None, min_length=6, max_length=6)
    pos: Optional[list[Length]] = Field(None, min_length=3, max_length=3)
    size: list[Length] = Field(min_length=1, max_length=3)
    mass: Mass = Field(gt=0)
    rgba: Optional[list[float]] = Field(None, min_length=4, max_length=4)


class TorsoSpec(StrictModel):
    """Head, trunk and tail: one rigid body.  Its origin lies midway between the hip joints."""

    geoms: list[GeomSpec] = Field(min_length=1)
    height: Length = Field(description="initial height of the torso origin above the ground")


class SegmentSpec(StrictModel):
    name: str
    joint: str = Field(description="the hinge at the proximal end of this segment")
    length: Length = Field(gt=0, description="source length (3.2 kg cat); multiplied by length_scale")
    mass: Mass = Field(gt=0)
    radius: Length = Field(gt=0, description="capsule radius (visual and collision)")
    pitch: Angle = Field(description="standing direction, angle from straight down; + = distal end forward")
    range: list[Angle] = Field(min_length=2, max_length=2, description="joint range relative to standing")
    extension_sign: Literal[1, -1] = Field(description="+1 if a positive angle extends the joint")
    damping: float = Field(0.01, ge=0, description="joint damping, N·m·s/rad")
    armature: float = Field(0.0, ge=0, description="joint armature, kg·m^2")


class FootSpec(StrictModel):
    radius: Length = Field(gt=0)
    mass: Mass = Field(0.005, gt=0, description="part of the last segment's mass")
    friction: float = Field(0.9, gt=0, description="sliding friction coefficient")


class SiteSpec(StrictModel):
    """An attachment or via point.  On a segment: ``along`` is the fraction of the segment length
    from its proximal joint (may be <0 or >1 for a lever such as the calcaneus), ``out`` the offset
    perpendicular to it, + anterior.  On ``torso``: ``at`` = [dx, dz] from the leg's proximal joint."""

    segment: str
    along: Optional[float] = None
    out: Length = 0.0
    at: Optional[list[Length]] = Field(None, min_length=2, max_length=2)


Action = Literal["flex", "extend"]


class MuscleSpec(StrictModel):
    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")
    description: str = ""
    path: list[str] = Field(min_length=2, description="site names, origin first")
    acts: dict[str, Action] = Field(description="joint -> 'flex' | 'extend': what shortening does")
    F_max: Force = Field(gt=0)
    L_opt: Length = Field(gt=0, description="optimal length (F_L = 1) of the whole path")
    k_stiff: float = Field(ge=0, description="passive stiffness gain of F_P (units of F_max)")
    l_eq: float = Field(gt=0, description="equilibrium length of F_P, in units of L_opt")
    lam: float = Field(1.0, ge=0, alias="lambda", description="output gain λ of the active force")


class LegSpec(StrictModel):
    """One leg type (fore or hind); the left leg is built at +y, the right one mirrored."""

    attach: list[Length] = Field(
        min_length=3, max_length=3, description="[x, |y|, z] of the proximal joint in the torso frame"
    )
    segments: list[SegmentSpec] = Field(min_length=1)
    foot: FootSpec
    sites: dict[str, SiteSpec]
    muscles: list[MuscleSpec] = Field(min_length=1)


class MuscleModelSpec(StrictModel):
    """Shared Brown-type constants (feline soleus, Brown et al. 1996; see muscles.py)."""

    beta: float = 2.30
    omega: float = 1.26
    rho: float = 1.62
    V_max: float = Field(-7.39, lt=0, description="max shortening velocity, L_opt/s (negative)")
    c_v0: float = -3.21
    c_v1: float = 4.17
    b_v: float = 0.62
    a_v0: float = -3.12
    a_v1: float = 4.21
    a_v2: float = -2.67
    k1: float = Field(0.01, gt=0, description="softness of the passive element F_P (l/L_opt units)")
    tau_act: TimeMs = Field(0.0, ge=0, description="activation time constant (0: instantaneous)")
    tau_deact: TimeMs = Field(0.0, ge=0, description="deactivation time constant (0: instantaneous)")


class BodySpec(StrictModel):
    file_kind: ClassVar[str] = "a body spec"
    name: str
    description: str = ""
    total_mass: Mass = Field(gt=0, description="expected total mass; checked to 1 %")
    length_scale: float = Field(1.0, gt=0, description="multiplies every segment length")
    physics: PhysicsSpec = PhysicsSpec()
    muscle_model: MuscleModelSpec = MuscleModelSpec()
    torso: TorsoSpec
    legs: dict[Literal["fore", "hind"], LegSpec]

    # ------------------------------------------------------------------ derived, no numpy
    @property
    def mass(self) -> float:
        m = sum(g.mass for g in self.torso.geoms)
        for leg in LEGS:
            m += sum(s.mass for s in self.legs[LEG_SIDES[leg][0]].segments)
        return m

    def leg(self, leg: str) -> LegSpec:
        return self.legs[LEG_SIDES[leg][0]]

    def joint_names(self) -> list[str]:
        """``LF.scapula``, ... in flat-vector order."""
        return [f"{leg}.{s.joint}" for leg in LEGS for s in self.leg(leg).segments]

    def extension_signs(self) -> dict[str, int]:
        """Joint (``knee``) -> +1 if a positive angle extends it, -1 if it flexes it."""
        return {s.joint: int(s.extension_sign) for leg in LEGS for s in self.leg(leg).segments}

    def muscle_names(self) -> list[str]:
        """``LF.BRC``, ... in flat-vector order (24 for the cat)."""
        return [f"{leg}.{m.name}" for leg in LEGS for m in self.leg(leg).muscles]

    def muscle(self, full_name: str) -> MuscleSpec:
        leg, name = full_name.split(".", 1)
        return next(m for m in self.leg(leg).muscles if m.name == name)


def check_body(spec: BodySpec, doc: Document | None = None) -> list:
    """Semantic checks; returns warnings, raises :class:`SpecError` with every error found."""
    col = Collector()

    def diag(path, msg, severity="error"):
        if doc is not None:
            col.add(doc.source.diag(path, msg, severity=severity))
        else:
            col.add(Diagnostic(msg, path=tuple(path), severity=severity))

    if set(spec.legs) != {"fore", "hind"}:
        missing = sorted({"fore", "hind"} - set(spec.legs))
        diag(("legs",), f"both leg types 'fore' and 'hind' are needed; missing {', '.join(missing)}")
        col.raise_if_errors()
    for lt, leg in spec.legs.items():
        base = ("legs", lt)
        segs = [s.name for s in leg.segments]
        joints = [s.joint for s in leg.segments]
        for kind, names in (("segment", segs), ("joint", joints)):
            seen = set()
            for i, n in enumerate(names):
                if n in seen:
                    diag(
                        base + ("segments", i, "name" if kind == "segment" else "joint"),
                        f"duplicate {kind} name '{n}'",
                    )
                seen.add(n)
        for i, s in enumerate(leg.segments):
            if not s.range[0] < 0 < s.range[1]:
                diag(
                    base + ("segments", i, "range"),
                    "range must contain 0 (the standing posture) strictly inside [lo, hi]",
                )
        for sname, site in leg.sites.items():
            p = base + ("sites", sname)
            if site.segment != "torso" and site.segment not in segs:
                diag(
                    p + ("segment",),
                    f"unknown segment '{site.segment}'" + did_you_mean(site.segment, segs + ["torso"]),
                )
            elif site.segment == "torso":
                if site.at is None:
                    diag(p, "a torso site needs 'at: [dx, dz]'")
            elif site.along is None:
                diag(p, "a segment site needs 'along' (fraction of the segment length)")
        mseen = set()
        for i, m in enumerate(leg.muscles):
            p = base + ("muscles", i)
            if m.name in mseen:
                diag(p + ("name",), f"duplicate muscle name '{m.name}'")
            mseen.add(m.name)
            for j, s in enumerate(m.path):
                if s not in leg.sites:
                    diag(p + ("path", j), f"unknown site '{s}'" + did_you_mean(s, leg.sites))
            for jn in m.acts:
                if jn not in joints:
                    diag(p + ("acts", jn), f"unknown joint '{jn}'" + did_you_mean(jn, joints))
            if col.has_errors:
                continue
            # the joints a path crosses: between the proximal- and distal-most segment it touches
            order = {"torso": -1, **{n: k for k, n in enumerate(segs)}}
            idx = [order[leg.sites[s].segment] for s in m.path]
            lo, hi = min(idx), max(idx)
            crossed = [joints[k] for k in range(lo + 1, hi + 1)]
            if sorted(crossed) != sorted(m.acts):
                diag(
                    p + ("acts",),
                    f"the path crosses {crossed or 'no joint'} but 'acts' names "
                    f"{sorted(m.acts)}; list exactly the joints crossed",
                )
    if spec.total_mass > 0 and abs(spec.mass - spec.total_mass) > 0.01 * spec.total_mass:
        diag(
            ("total_mass",),
            f"segments and torso weigh {spec.mass:.4g} kg, not the declared "
            f"{spec.total_mass:.4g} kg (more than 1 % apart)",
        )
    col.raise_if_errors()
    return col.warnings


def load_body_document(doc: Document) -> BodySpec:
    spec = validate_document(doc, BodySpec)
    check_body(spec, doc)
    return spec


def default_body_path() -> Path:
    """The shipped cat, ``bodies/cat.yaml`` (:func:`neurodsl.core.paths.shipped_dir`)."""
    return shipped_dir("body") / "cat.yaml"


_CACHE: dict = {}


def load_body(path: str | Path | None = None) -> BodySpec:
    """Load and check a body spec (default: the Nyanko cat).  Raises :class:`SpecError`.

    The result is cached per file and modification time and shared: ``spec.model_copy(deep=True)``
    before changing it."""
    p = Path(path) if path is not None else default_body_path()
    try:
        key = (str(p.resolve()), p.stat().st_mtime_ns)
    except OSError:
        key = None
    if key is not None and key in _CACHE:
        return _CACHE[key]
    spec = load_body_document(load_yaml(p))
    if key is not None:
        _CACHE[key] = spec
    return spec
