"""One reduction of a closed-loop run: what the comparison, the experiments and the study read of it.

:func:`reduce_run` turns a run (a :class:`~neurodsl.integrate.results.LoopResult`, or anything
with its ``t``, ``outputs``, ``names``, ``sensor_names``, ``sensors``, ``meta`` and ``sensor()``)
into a :class:`RunMetrics` once:

* ``summary``: :func:`~neurodsl.analysis.loop.loop_summary` (the gait, speed, fall, per-leg stance
  and swing, duty factor, joint-angle extremes, the CPG's rhythm and the paper's PF order per leg,
  the stride kinematics), after the transient;
* the **window before a fall**: every metric below is measured after the transient and before a
  fall (from 0.5 s when the cat falls earlier than the transient's end);
* ``rhythm``: each leg's RG-F rhythm in the window; ``rg_period_s`` / ``rg_period_cv`` the mean
  period over the legs and the largest cv;
* ``stance_s`` / ``swing_s``: means over the legs;
* ``joint_range_deg``: each joint's range (peak to peak), the mean over the legs of a joint;
* ``pf_sequences``: per leg, the order of whatever PF populations burst and the fraction of RG-F
  cycles in that order (:func:`~neurodsl.analysis.loop.pf_sequence`: any PF part, not only the
  paper's four); ``pf_sequence_fraction`` the worst leg's.

:func:`reduce_limb` is the same for the Markin single-joint limb (stance: ω > 0).  The record
names each quantity once, with its definition: the experiments' ``period_s`` (the gait cycle from
touchdowns) and the comparison's (the RG-F rhythm) are two fields, not one name for two things.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .limb import limb_phases
from .loop import loop_summary, pf_sequence, rg_rhythm
from .naming import LEGS

__all__ = ["RunMetrics", "reduce_run", "reduce_limb", "metrics_window"]


@dataclass
class RunMetrics:
    """A run reduced (see the module doc); None where the run cannot give a value."""

    summary: dict  # loop_summary's, of the whole run after the transient
    t_end: float  # the end of the window: the fall, else the run's last time (s)
    transient: float  # the window's start after the run's first time (s)
    rg_period_s: float | None = None
    rg_period_cv: float | None = None
    stance_s: float | None = None
    swing_s: float | None = None
    duty_factor: float | None = None
    joint_range_deg: dict[str, float] = field(default_factory=dict)
    pf_sequences: dict[str, dict | None] = field(default_factory=dict)  # leg ("" for the limb) -> sequence
    rhythm: dict[str, dict] = field(default_factory=dict)  # leg -> its RG-F rhythm in the window
    limb: dict | None = None  # the limb's phases (reduce_limb)
    joint_extremes_rad: list[float] | None = None  # the limb's joint angle, min and max

    @property
    def fall_time_s(self) -> float | None:
        return (self.summary.get("fall") or {}).get("time_s")

    @property
    def pf_sequence(self) -> dict | None:
        """The sequence shown for the run: LH's, else the first leg that has one."""
        seqs = self.pf_sequences
        return seqs.get("LH") or next((v for v in seqs.values() if v), None)

    @property
    def pf_sequence_fraction(self) -> float | None:
        """The fraction of cycles in order, of the worst leg."""
        fr = [
            v["fraction_in_order"]
            for v in self.pf_sequences.values()
            if v and v["fraction_in_order"] is not None
        ]
        return float(min(fr)) if fr else None


def metrics_window(t: np.ndarray, transient: float, fall: float | None) -> tuple[float, float, int]:
    """``(transient, t_end, e)``: the window after the transient and before a fall (from 0.5 s when
    the fall comes before the transient ends), and the rows ``[:e]`` up to its end."""
    t_end = fall if fall is not None else t[-1]
    tr = transient if t[0] + transient < t_end else min(0.5, t_end - t[0])
    return tr, float(t_end), int(np.searchsorted(t, t_end, side="right"))


def reduce_run(r, transient: float = 2.0) -> RunMetrics:
    """The run of a cat (or any body with the paper's legs) reduced (see the module doc)."""
    s = loop_summary(r.t, r.outputs, r.names, r.sensor_names, r.sensors, r.meta, transient=transient)
    fall = s.get("fall", {}).get("time_s")
    tr, t_end, e = metrics_window(r.t, transient, fall)
    if fall is None:
        rhythm = {leg: s["cpg"][leg]["rhythm"] for leg in LEGS}
    else:
        rhythm = {leg: rg_rhythm(r.t[:e], r.outputs[:e], r.names, leg, tr) for leg in LEGS}
    per = [rhythm[leg].get("period_s") for leg in LEGS]
    cvs = [rhythm[leg].get("period_cv") for leg in LEGS]
    per = [p for p in per if p]
    cvs = [c for c in cvs if c is not None]
    legs = s.get("legs", {})
    stance = [v["stance_s"] for v in legs.values() if v.get("stance_s")]
    swing = [v["swing_s"] for v in legs.values() if v.get("swing_s")]
    seqs = {leg: pf_sequence(r.t[:e], r.outputs[:e], r.names, f"{leg}.", tr) for leg in LEGS}
    kk = (r.t >= r.t[0] + tr) & (r.t <= t_end)
    jr: dict[str, list[float]] = {}
    for j in sorted({x.rsplit(".", 1)[0] for x in r.sensor_names if x.endswith(".angle")}):
        if kk.sum() > 1:
            jr.setdefault(j.split(".", 1)[-1], []).append(
                float(np.degrees(np.ptp(r.sensor(j + ".angle")[kk])))
            )
    return RunMetrics(
        summary=s,
        t_end=t_end,
        transient=tr,
        rhythm=rhythm,
        rg_period_s=float(np.mean(per)) if per else None,
        rg_period_cv=float(np.max(cvs)) if cvs else None,
        stance_s=float(np.mean(stance)) if stance else None,
        swing_s=float(np.mean(swing)) if swing else None,
        duty_factor=s.get("duty_factor"),
        joint_range_deg={j: float(np.mean(v)) for j, v in jr.items()},
        pf_sequences=seqs,
    )


def reduce_limb(r, transient: float = 2.0) -> RunMetrics:
    """The Markin single-joint limb's run reduced: its phases (stance while ω > 0), the joint's
    range and the PF sequence of the one CPG."""
    ph = limb_phases(r.t, r.sensor("joint.velocity"), transient=transient)
    q = r.sensor("joint.angle")[r.t >= r.t[0] + transient]
    return RunMetrics(
        summary={"fall": {"time_s": None}},
        t_end=float(r.t[-1]),
        transient=transient,
        rg_period_s=ph["period_s"],
        rg_period_cv=ph.get("period_cv"),
        stance_s=ph["stance_s"],
        swing_s=ph["swing_s"],
        duty_factor=ph["duty"],
        joint_range_deg={"joint": float(np.degrees(np.ptp(q)))} if q.size else {},
        pf_sequences={"": pf_sequence(r.t, r.outputs, r.names, "", transient)},
        limb=ph,
        joint_extremes_rad=[float(q.min()), float(q.max())] if q.size else None,
    )
