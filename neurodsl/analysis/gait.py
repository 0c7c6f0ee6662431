"""Gait analysis of a closed-loop run: footfalls, duty factor, Hildebrand phase lags, gait class.

Definitions (all documented thresholds are arguments):

* **Stance** of a leg: its foot's ground normal force above ``load_threshold`` (default 2 % of body
  weight).  In a task without ground contact (suspended) the stance proxy is the leg's RG-E burst
  (``stance_from="rg"``), so the same metrics describe stepping in the air.
* **Cycle**: touchdown to touchdown of the same leg; period = median cycle duration after the
  transient; duty factor = stance duration / period.
* **Hildebrand phase lag** of a leg: the time of its touchdown after the left-hind touchdown, as a
  fraction of the LH cycle (Hildebrand 1965).  LF's lag φ classifies symmetric gaits:
  pace φ ≈ 0, lateral-sequence walk 0 < φ < 0.5, trot φ ≈ 0.5, diagonal-sequence walk 0.5 < φ < 1.
  A gait is asymmetric when the left-right lag of a girdle is far from 0.5: bound when both girdles'
  left-right lags are ≈ 0, gallop otherwise.
* **Danner et al. (2017)'s Table 2** (:func:`table2_gait`, the paper's rule, for a CPG on its own):
  the phases of the flexor burst *onsets* of RH (left-right hind), LF (homolateral) and RF
  (diagonal) after LH's, in LH's cycle, and LH's extensor fraction of the cycle (the duty factor):
  walk — left-right in [0.25, 0.75], diagonal in (0.1, 0.4] or [0.6, 0.9), duty factor above 0.5;
  trot — left-right and homolateral in [0.25, 0.75], diagonal at most 0.1 or at least 0.9; gallop —
  homolateral in [0.25, 0.75], left-right in (0.025, 0.25] or [0.75, 0.975); bound — homolateral
  in [0.25, 0.75], left-right at most 0.025 or at least 0.975 (a later one wins where two hold;
  ``unclassified`` where none does).  :func:`cpg_gait` is the project's rule (touchdown lags).
* **Fall**: the body's one criterion (:class:`neurodsl.body.fall.FallCriterion`, also used by the
  closed loop's stop and the tuner): the torso height below ``fall_height_fraction`` of its height
  at 0.5 s, or |roll| or |pitch| above ``fall_angle_deg``, from 0.5 s on.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

import numpy as np

from ..body.fall import FallCriterion
from . import naming
from .naming import LEGS

__all__ = [
    "Footfalls",
    "footfalls",
    "classify_gait",
    "gait_summary",
    "cpg_gait",
    "table2_gait",
    "LEGS",
    "STANCE_LOAD_FRACTION",
]

#: a foot is in stance while it carries more than this fraction of the body weight
STANCE_LOAD_FRACTION = 0.02
#: the legs of a gait share one cycle: their mean periods within this ratio (:func:`cpg_gait`)
SAME_PERIOD = 1.1


@dataclass
class Footfalls:
    """Per leg: touchdown and lift-off times (s), complete stances only."""

    touchdown: dict[str, np.ndarray]
    liftoff: dict[str, np.ndarray]

    def stances(self, leg: str) -> list[tuple[float, float]]:
        return list(zip(self.touchdown[leg], self.liftoff[leg]))


def _intervals(t: np.ndarray, on: np.ndarray, min_dur: float) -> tuple[np.ndarray, np.ndarray]:
    d = np.diff(on.astype(np.int8))
    starts = np.nonzero(d == 1)[0] + 1
    ends = np.nonzero(d == -1)[0] + 1
    tds, los = [], []
    for s in starts:
        e = ends[ends > s]
        if e.size == 0:
            break
        if t[e[0]] - t[s] >= min_dur:
            tds.append(t[s])
            los.append(t[e[0]])
    # merge gaps shorter than min_dur (contact chatter)
    mt, ml = [], []
    for a, b in zip(tds, los):
        if ml and a - ml[-1] < min_dur:
            ml[-1] = b
        else:
            mt.append(a)
            ml.append(b)
    return np.array(mt), np.array(ml)


def footfalls(t: np.ndarray, stance: dict[str, np.ndarray], min_duration: float = 0.03) -> Footfalls:
    """Touchdowns and lift-offs from boolean stance traces (``t`` in s)."""
    td, lo = {}, {}
    for leg, on in stance.items():
        td[leg], lo[leg] = _intervals(np.asarray(t), np.asarray(on, bool), min_duration)
    return Footfalls(td, lo)


def _lag(ref: np.ndarray, other: np.ndarray) -> float | None:
    """Circular mean phase of ``other``'s events within ``ref``'s cycles."""
    if ref.size < 2 or other.size == 0:
        return None
    ph = []
    for a, b in zip(ref[:-1], ref[1:]):
        inside = other[(other >= a) & (other < b)]
        if inside.size:
            ph.append((inside[0] - a) / (b - a))
    if not ph:
        return None
    ang = np.angle(np.mean(np.exp(2j * np.pi * np.array(ph))))
    return float((ang / (2 * np.pi)) % 1.0)


def _near(x: float | None, c: float, tol: float) -> bool:
    if x is None:
        return False
    d = abs((x - c + 0.5) % 1.0 - 0.5)
    return d <= tol


def classify_gait(lags: dict[str, float | None], duty: float | None, tol: float = 0.1) -> str:
    """Gait class from Hildebrand lags (relative to LH) and the mean duty factor."""
    lf, rh, rf = lags.get("LF"), lags.get("RH"), lags.get("RF")
    if lf is None or rh is None or rf is None:
        return "none"
    lr_hind = rh  # RH relative to LH
    lr_fore = (rf - lf) % 1.0
    if not (_near(lr_hind, 0.5, 0.15) and _near(lr_fore, 0.5, 0.15)):
        if _near(lr_hind, 0.0, tol) and _near(lr_fore, 0.0, tol):
            return "bound"
        return "gallop"
    if _near(lf, 0.0, tol):
        return "pace"
    if _near(lf, 0.5, tol):
        return "trot"
    if 0.0 < lf < 0.5:
        return "lateral-sequence walk" if (duty or 0) > 0.5 else "lateral-sequence run"
    return "diagonal-sequence walk" if (duty or 0) > 0.5 else "diagonal-sequence run"


def gait_summary(
    t: np.ndarray,
    sensors: dict[str, np.ndarray],
    stance: dict[str, np.ndarray] | None = None,
    transient: float = 2.0,
    body_weight: float | None = None,
    load_threshold: float | None = None,
    fall_height_fraction: float = 0.6,
    fall_angle_deg: float = 45.0,
    window: float = 1.0,
) -> dict:
    """Metrics of a run.  ``sensors``: name → trace (the body's flat names); ``t`` in s.

    ``stance`` (leg → boolean trace) overrides the load-based stance detection, which takes a foot
    as in stance while its load exceeds ``load_threshold`` (N; default 2 % of ``body_weight``, N,
    whose default is the default cat's weight).
    """
    t = np.asarray(t, float)
    out: dict = {}
    if stance is None:
        if load_threshold is None:
            load_threshold = STANCE_LOAD_FRACTION * (
                body_weight if body_weight is not None else naming.body_weight()
            )
        stance = {leg: np.asarray(sensors[f"{leg}.foot.load"]) > load_threshold for leg in LEGS}
        out["stance_from"] = f"foot load > {load_threshold:.2f} N"
    else:
        out.setdefault("stance_from", "given")
    zero = np.zeros_like(t)
    roll = np.degrees(np.asarray(sensors.get("torso.roll", zero)))
    pitch = np.degrees(np.asarray(sensors.get("torso.pitch", zero)))
    out["fall"] = _fall(
        t, np.asarray(sensors.get("torso.z", zero)), roll, pitch, fall_height_fraction, fall_angle_deg
    )
    fall_t = out["fall"]["time_s"]
    t_end = fall_t if fall_t is not None else float(t[-1])
    if t[0] + transient >= t_end:  # a run that falls early is measured from 0.5 s to the fall
        transient = min(0.5, max(0.0, t_end - t[0]))
    keep = (t >= t[0] + transient) & (t <= t_end)
    out.update(_speed(t, np.asarray(sensors.get("torso.x", zero)), keep, window))
    out["roll_range_deg"] = [float(roll[keep].min()), float(roll[keep].max())] if keep.any() else None
    out["pitch_range_deg"] = [float(pitch[keep].min()), float(pitch[keep].max())] if keep.any() else None
    ff = footfalls(t[keep], {leg: np.asarray(stance[leg])[keep] for leg in LEGS})
    out["legs"] = {leg: _leg_metrics(ff, leg) for leg in LEGS}
    periods = [v["period_s"] for v in out["legs"].values() if v["period_s"]]
    out["period_s"] = float(np.median(periods)) if periods else None
    duties = [v["duty_factor"] for v in out["legs"].values() if v["duty_factor"] is not None]
    out["duty_factor"] = float(np.mean(duties)) if duties else None
    lags = {leg: (_lag(ff.touchdown["LH"], ff.touchdown[leg]) if leg != "LH" else 0.0) for leg in LEGS}
    out["hildebrand_lags"] = lags
    out["gait"] = classify_gait(lags, out["duty_factor"])
    # footfall and lift-off sequences within one LH cycle
    out["footfall_sequence"] = _sequence(sorted((tt, leg) for leg in LEGS for tt in ff.touchdown[leg]))
    out["liftoff_sequence"] = _sequence(sorted((tt, leg) for leg in LEGS for tt in ff.liftoff[leg]))
    return out


def _fall(t, z, roll_deg, pitch_deg, height_fraction: float, angle_deg: float) -> dict:
    """The body's one fall criterion (:class:`neurodsl.body.fall.FallCriterion`): the torso below
    ``height_fraction`` of its height at 0.5 s, or |roll| or |pitch| above ``angle_deg``."""
    crit = FallCriterion(height_fraction=height_fraction, angle=math.radians(angle_deg))
    f = crit.first_fall(t, z, np.radians(roll_deg), np.radians(pitch_deg))
    z0 = float(z[crit.reference_index(t)]) if len(t) else 0.0
    return {
        "time_s": None if f is None else f.time,
        "cause": None if f is None else f.cause,
        "torso_height_start_m": z0,
        "criteria": f"z < {height_fraction} z(0.5 s) or |roll|,|pitch| > {angle_deg} deg",
    }


def _speed(t, x, keep, window: float) -> dict:
    """Mean forward speed over the kept samples, and per ``window`` (m/s)."""
    if keep.sum() <= 2:
        return {"speed_mps": None, "speed_per_window_mps": []}
    tk = t[keep]
    dur = tk[-1] - tk[0]
    wins = []
    w0 = tk[0]
    while w0 + window <= tk[-1] + 1e-9:
        a, b = np.searchsorted(t, [w0, w0 + window])
        b = min(b, len(t) - 1)
        wins.append(float((x[b] - x[a]) / (t[b] - t[a])))
        w0 += window
    return {
        "speed_mps": float((x[keep][-1] - x[keep][0]) / dur) if dur > 0 else None,
        "speed_per_window_mps": wins,
    }


def _leg_metrics(ff: Footfalls, leg: str) -> dict:
    """Steps, period (median cycle), mean stance and swing, and duty factor per complete cycle."""
    td, lo = ff.touchdown[leg], ff.liftoff[leg]
    cyc = np.diff(td)
    st = lo - td
    sw = td[1:] - lo[:-1] if td.size > 1 else np.array([])  # lift-off to the next touchdown
    duty = (st[:-1] / cyc) if cyc.size else np.array([])
    return {
        "steps": int(td.size),
        "period_s": float(np.median(cyc)) if cyc.size else None,
        "stance_s": float(np.mean(st[:-1])) if cyc.size else None,
        "swing_s": float(np.mean(sw)) if sw.size else None,
        "duty_factor": float(np.mean(duty)) if duty.size else None,
    }


def _sequence(events: list[tuple[float, str]]) -> list[str]:
    """The most common cyclic order of four distinct legs in the event list, as a list."""
    seqs = Counter()
    for i in range(len(events) - 3):
        win = [leg for _, leg in events[i : i + 4]]
        if len(set(win)) == 4:
            k = win.index("LF")
            seqs[tuple(win[k:] + win[:k])] += 1
    return list(seqs.most_common(1)[0][0]) if seqs else []


def cpg_gait(flexor_bursts: dict) -> dict:
    """The gait of a four-limb CPG on its own, from each leg's flexor (RG-F) bursts (leg → bursts
    with ``onset``/``offset`` in ms): a leg's swing is its flexor burst, its touchdown the burst's
    end.  Hildebrand lags of the touchdowns re LH, the mean stance fraction (duty factor) and the
    class of :func:`classify_gait`; ``gait`` is ``"none"`` without a rhythm in every leg, or when the
    legs do not share one cycle (a mean period more than :data:`SAME_PERIOD` times another's: a leg
    stepping twice per cycle of the others)."""
    td = {leg: np.array([b.offset for b in flexor_bursts.get(leg, [])]) for leg in LEGS}
    duties, periods = [], []
    for leg in LEGS:
        b = flexor_bursts.get(leg, [])
        if len(b) >= 2:
            periods.append((b[-1].onset - b[0].onset) / (len(b) - 1))
            duties.append(1.0 - float(np.mean([x.duration for x in b])) / periods[-1])
    none = {"hildebrand_lags": {leg: None for leg in LEGS}, "duty_factor": None, "gait": "none"}
    if any(td[leg].size < 2 for leg in LEGS):
        return none
    if max(periods) > SAME_PERIOD * min(periods):  # a leg steps at another rate: no common cycle, no gait
        return {**none, "periods_ms": periods}
    lags = {leg: (_lag(td["LH"], td[leg]) if leg != "LH" else 0.0) for leg in LEGS}
    duty = float(np.mean(duties)) if duties else None
    return {"hildebrand_lags": lags, "duty_factor": duty, "gait": classify_gait(lags, duty)}


def _in(x: float, lo: float, hi: float) -> bool:
    return lo <= x <= hi


def table2_gait(flexor_bursts: dict) -> dict:
    """The gait of a four-limb CPG by Danner et al. (2017)'s Table 2 (the module doc), from each
    leg's flexor (RG-F) bursts (leg → bursts with ``onset``/``offset`` in ms): ``gait`` (``walk``,
    ``trot``, ``gallop``, ``bound``, ``unclassified``; ``none`` without a rhythm in every leg or a
    common cycle), the three phases and the duty factor."""
    on = {leg: np.array([b.onset for b in flexor_bursts.get(leg, [])]) for leg in LEGS}
    none = {"gait": "none", "phases": None, "duty_factor": None}
    if any(on[leg].size < 2 for leg in LEGS):
        return none
    periods = [float(np.mean(np.diff(on[leg]))) for leg in LEGS]
    if max(periods) > SAME_PERIOD * min(periods):
        return none
    phases = {
        k: _lag(on["LH"], on[leg])
        for k, leg in (("lr_hind", "RH"), ("homolateral", "LF"), ("diagonal", "RF"))
    }
    if any(v is None for v in phases.values()):
        return none
    lh = flexor_bursts["LH"]
    duty = 1.0 - float(np.mean([b.duration for b in lh[:-1]]) / np.mean(np.diff(on["LH"])))
    lr, hom, diag = phases["lr_hind"], phases["homolateral"], phases["diagonal"]
    lr_alt, hom_alt = _in(lr, 0.25, 0.75), _in(hom, 0.25, 0.75)
    gait = "unclassified"
    if duty > 0.5 and lr_alt and (0.1 < diag <= 0.4 or 0.6 <= diag < 0.9):
        gait = "walk"
    if lr_alt and hom_alt and (diag <= 0.1 or diag >= 0.9):
        gait = "trot"
    if hom_alt and (0.025 < lr <= 0.25 or 0.75 <= lr < 0.975):
        gait = "gallop"
    if hom_alt and (lr <= 0.025 or lr >= 0.975):
        gait = "bound"
    return {"gait": gait, "phases": phases, "duty_factor": duty}
