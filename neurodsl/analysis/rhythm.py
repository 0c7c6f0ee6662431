"""Rhythm metrics of burst-like activity: bursts, period, burst duration, duty cycle, phase lag.

A *burst* of a population is a maximal interval where its output exceeds a threshold (by default
half of the trace's range above its minimum, after the transient).  Cycle period is the mean
interval between successive burst onsets; duty cycle is burst duration / period; the phase lag of
B relative to A is the mean of ``((onset_B - onset_A) / period) mod 1`` over A's cycles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Burst", "bursts", "phase_lag", "rhythm_summary"]


@dataclass(frozen=True)
class Burst:
    onset: float  # ms
    offset: float  # ms

    @property
    def duration(self) -> float:
        return self.offset - self.onset


def _threshold(x: np.ndarray, frac: float) -> float:
    lo, hi = float(np.min(x)), float(np.max(x))
    return lo + frac * (hi - lo)


def bursts(t: np.ndarray, x: np.ndarray, threshold: float | None = None, frac: float = 0.5,
           min_duration: float = 10.0) -> list[Burst]:
    """Complete bursts (onset and offset both inside the trace) of signal ``x`` sampled at ``t`` (ms)."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    if x.size < 3 or np.ptp(x) < 1e-9:
        return []
    thr = _threshold(x, frac) if threshold is None else threshold
    above = x > thr
    d = np.diff(above.astype(int))
    ons = np.nonzero(d == 1)[0] + 1
    offs = np.nonzero(d == -1)[0] + 1
    out = []
    for o in ons:
        later = offs[offs > o]
        if later.size == 0:
            break
        # interpolate crossing times
        def cross(i):
            x0, x1 = x[i - 1], x[i]
            return t[i - 1] + (thr - x0) / (x1 - x0) * (t[i] - t[i - 1]) if x1 != x0 else t[i]

        b = Burst(cross(o), cross(later[0]))
        if b.duration >= min_duration:
            out.append(b)
    return out


def phase_lag(a: list[Burst], b: list[Burst], period: float) -> float | None:
    """Mean phase of B's onsets after A's onsets, in [0, 1) (circular mean)."""
    if not a or not b or not period:
        return None
    ob = np.array([x.onset for x in b])
    phases = []
    for x in a:
        later = ob[ob >= x.onset]
        if later.size:
            phases.append(((later[0] - x.onset) / period) % 1.0)
    if not phases:
        return None
    ang = np.angle(np.mean(np.exp(2j * np.pi * np.array(phases))))
    return float((ang / (2 * np.pi)) % 1.0)


def rhythm_summary(t: np.ndarray, outputs: np.ndarray, names: list[str], transient: float = 2000.0,
                   reference: str | None = None, frac: float = 0.5) -> dict:
    """Per population: period, burst duration, duty cycle, cycles, and phase lag to ``reference``.

    ``transient`` (ms) is discarded first.  Populations that do not burst get ``None`` values.
    """
    t = np.asarray(t)
    keep = t >= t[0] + transient
    if keep.sum() < 10:
        keep = np.ones_like(t, dtype=bool)
    tt = t[keep]
    res: dict = {"transient_ms": transient, "populations": {}}
    bs: dict[str, list[Burst]] = {}
    for j, n in enumerate(names):
        x = outputs[keep, j]
        b = bursts(tt, x, frac=frac)
        bs[n] = b
        onsets = np.array([q.onset for q in b])
        period = float(np.mean(np.diff(onsets))) if len(onsets) >= 2 else None
        dur = float(np.mean([q.duration for q in b])) if b else None
        res["populations"][n] = {
            "cycles": len(b),
            "period_ms": period,
            "period_cv": float(np.std(np.diff(onsets)) / np.mean(np.diff(onsets))) if len(onsets) >= 3 else None,
            "burst_duration_ms": dur,
            "interburst_ms": (period - dur) if (period and dur) else None,
            "duty_cycle": (dur / period) if (period and dur) else None,
            "peak_output": float(np.max(x)) if x.size else None,
        }
    ref = reference or next((n for n in names if bs[n] and len(bs[n]) >= 2), None)
    if ref is not None:
        period = res["populations"][ref]["period_ms"]
        res["reference"] = ref
        res["period_ms"] = period
        for n in names:
            res["populations"][n]["phase_lag"] = phase_lag(bs[ref], bs[n], period) if period else None
    return res
