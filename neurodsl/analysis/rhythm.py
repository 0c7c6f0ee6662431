"""Rhythm metrics of burst-like activity: bursts, period, burst duration, duty cycle, phase lag.

A *burst* of a population is a maximal interval where its output exceeds a threshold.  The
threshold (:class:`Threshold`) is either **relative** — a fraction of the trace's range above its
minimum, after the transient; the default is half of it (``50%``), which finds bursts whatever the
output's scale — or **absolute**, a fixed output level, as the field measures rhythms (Danner et al.
2017 take output > 0.1).  Cycle period is the mean interval between successive burst onsets; duty
cycle is burst duration / period; the phase lag of B relative to A is the circular mean of
``((onset_B - onset_A) / period) mod 1`` over A's cycles.

**What counts as a rhythm.**  In :func:`rhythm_summary` a burst counts only if it rises at least
``min_amplitude`` (default :data:`MIN_AMPLITUDE`, in output units) above the trough before it, and
a population's bursts count only if they go on to the end of the window (the last onset no further
from the end than two periods): an oscillation dying out towards a fixed point — ringing — crosses
a relative threshold many times but is not a rhythm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.units import magnitude_problem

__all__ = [
    "Burst",
    "Threshold",
    "bursts",
    "phase_lag",
    "rhythm_summary",
    "rhythm_analysis",
    "sustained",
    "MIN_AMPLITUDE",
]

#: the smallest rise of a burst above the trough before it that :func:`rhythm_summary` counts
#: (output units: the library's neurons have outputs between 0 and 1)
MIN_AMPLITUDE = 0.05


@dataclass(frozen=True)
class Threshold:
    """A burst threshold: ``value`` is a fraction of each trace's range (``relative``) or an
    output level.  ``Threshold.parse("50%")`` is relative, ``Threshold.parse("0.1")`` absolute."""

    value: float = 0.5
    relative: bool = True

    @classmethod
    def parse(cls, text: str | float | None) -> "Threshold":
        """``"50%"`` (relative to the range), ``"0.1"`` (absolute output level); None → the default."""
        if text is None:
            return cls()
        if isinstance(text, (int, float)):
            return cls(float(text), relative=False)
        t = str(text).strip()
        try:
            if t.endswith("%"):
                v = float(t[:-1]) / 100.0
                if not 0.0 < v < 1.0:
                    raise ValueError
                return cls(v, relative=True)
            v = float(t)
        except ValueError:
            raise ValueError(
                f"a burst threshold is a percentage of the range ('50%', between 0 and 100) or an "
                f"output level ('0.1'); got '{text}'"
            ) from None
        if magnitude_problem(v) is not None:
            raise ValueError(f"the burst threshold: {magnitude_problem(v)}, got '{text}'")
        return cls(v, relative=False)

    def level(self, x: np.ndarray) -> float:
        """The output level that separates bursts from the rest in trace ``x``."""
        if not self.relative:
            return self.value
        return _threshold(x, self.value)

    def __str__(self) -> str:
        return f"{self.value * 100:g}% of the range" if self.relative else f"output > {self.value:g}"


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


def bursts(
    t: np.ndarray,
    x: np.ndarray,
    threshold: float | None = None,
    frac: float = 0.5,
    min_duration: float = 10.0,
    min_amplitude: float = 0.0,
) -> list[Burst]:
    """Complete bursts (onset and offset both inside the trace) of signal ``x`` sampled at ``t`` (ms).

    ``threshold`` is an output level; without one, ``frac`` of the trace's range above its minimum.
    A burst shorter than ``min_duration`` (ms), or rising less than ``min_amplitude`` above the
    lowest value since the previous burst's offset, is left out."""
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
    last_off = 0

    def cross(i):  # the threshold crossing, interpolated between samples
        x0, x1 = x[i - 1], x[i]
        return t[i - 1] + (thr - x0) / (x1 - x0) * (t[i] - t[i - 1]) if x1 != x0 else t[i]

    for o in ons:
        later = offs[offs > o]
        if later.size == 0:
            break
        b = Burst(cross(o), cross(later[0]))
        rise = float(np.max(x[o : later[0]]) - np.min(x[last_off:o])) if min_amplitude > 0 else np.inf
        last_off = later[0]
        if b.duration >= min_duration and rise >= min_amplitude:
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


def rhythm_summary(
    t: np.ndarray,
    outputs: np.ndarray,
    names: list[str],
    transient: float = 2000.0,
    reference: str | None = None,
    frac: float = 0.5,
    threshold: Threshold | None = None,
    min_amplitude: float = MIN_AMPLITUDE,
) -> dict:
    """Per population: period, burst duration, duty cycle, cycles, and phase lag to ``reference``.

    ``transient`` (ms) is discarded first.  Bursts are found with ``threshold`` (default: ``frac``
    of each trace's range) and must rise ``min_amplitude`` and go on to the end of the window (see
    the module doc); populations without such a rhythm get ``None`` values.
    """
    return rhythm_analysis(t, outputs, names, transient, reference, frac, threshold, min_amplitude)[0]


def rhythm_analysis(
    t: np.ndarray,
    outputs: np.ndarray,
    names: list[str],
    transient: float = 2000.0,
    reference: str | None = None,
    frac: float = 0.5,
    threshold: Threshold | None = None,
    min_amplitude: float = MIN_AMPLITUDE,
) -> tuple[dict, dict[str, list[Burst]]]:
    """:func:`rhythm_summary` and the bursts it counted, population → bursts (for phase lags and gaits)."""
    threshold = threshold or Threshold(frac, relative=True)
    t = np.asarray(t)
    keep = t >= t[0] + transient
    if keep.sum() < 10:
        keep = np.ones_like(t, dtype=bool)
    tt = t[keep]
    res: dict = {
        "transient_ms": transient,
        "threshold": str(threshold),
        "min_amplitude": min_amplitude,
        "populations": {},
    }
    bs: dict[str, list[Burst]] = {}
    for j, n in enumerate(names):
        x = outputs[keep, j]
        b = sustained(
            bursts(tt, x, threshold=threshold.level(x) if x.size else None, min_amplitude=min_amplitude),
            float(tt[-1]) if tt.size else 0.0,
        )
        bs[n] = b
        res["populations"][n] = _population_metrics(b, x)
    ref = reference or next((n for n in names if bs[n] and len(bs[n]) >= 2), None)
    if ref is not None:
        period = res["populations"][ref]["period_ms"]
        res["reference"] = ref
        res["period_ms"] = period
        for n in names:
            res["populations"][n]["phase_lag"] = phase_lag(bs[ref], bs[n], period) if period else None
    return res, bs


def sustained(b: list[Burst], t_end: float) -> list[Burst]:
    """``b`` if its bursts go on to ``t_end`` (the last onset within two mean periods of it), else []."""
    if len(b) < 2:
        return b
    period = (b[-1].onset - b[0].onset) / (len(b) - 1)
    return b if t_end - b[-1].onset <= 2.0 * period + b[-1].duration else []


def _population_metrics(b: list[Burst], x: np.ndarray) -> dict:
    onsets = np.array([q.onset for q in b])
    period = float(np.mean(np.diff(onsets))) if len(onsets) >= 2 else None
    dur = float(np.mean([q.duration for q in b])) if b else None
    return {
        "cycles": len(b),
        "period_ms": period,
        "period_cv": float(np.std(np.diff(onsets)) / np.mean(np.diff(onsets))) if len(onsets) >= 3 else None,
        "burst_duration_ms": dur,
        "interburst_ms": (period - dur) if (period and dur) else None,
        "duty_cycle": (dur / period) if (period and dur) else None,
        "peak_output": float(np.max(x)) if x.size else None,
        "amplitude": float(np.ptp(x)) if x.size else None,
    }
