"""The metrics an experiment can report, one record each: a name, what it is, and how it is read off
a run's reduction — its summary (:func:`neurodsl.analysis.loop.loop_summary`) with the experiment's
own findings (the course: drift, whether the feet stayed on the strip; where the pendulum hit; the
scheduled values at the end), and the :class:`~neurodsl.analysis.reduce.RunMetrics` record
(``read(s, m)``).

A metric that a run cannot give (no complete cycle, a fall before the transient ended) is None.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

__all__ = ["Metric", "METRICS", "metric_values"]


@dataclass(frozen=True)
class Metric:
    name: str
    doc: str
    unit: str
    read: Callable[[dict, Any], Any]  # (summary with the findings, RunMetrics) -> value


def _leg(s: dict, key: str) -> dict:
    return {leg: v.get(key) for leg, v in s.get("legs", {}).items()}


def _range(s: dict, joints: tuple[str, ...]) -> float | None:
    jr = s.get("joint_range_deg") or {}
    vals = [jr[j][1] - jr[j][0] for j in joints if j in jr]
    return float(min(vals)) if vals else None


def _pf_order(s: dict) -> float | None:
    fr = [
        c["pf_phase_order"]["fraction_in_order"]
        for c in s.get("cpg", {}).values()
        if c.get("pf_phase_order") and c["pf_phase_order"].get("fraction_in_order") is not None
    ]
    return float(min(fr)) if fr else None


_ALL = [
    Metric("fell", "whether the cat fell", "", lambda s, m: s["fall"]["time_s"] is not None),
    Metric("fall_time_s", "time of the fall (None: did not fall)", "s", lambda s, m: s["fall"]["time_s"]),
    Metric(
        "speed_mps",
        "mean forward speed after the transient (to the fall)",
        "m/s",
        lambda s, m: s.get("speed_mps"),
    ),
    Metric("period_s", "gait cycle (median touchdown to touchdown)", "s", lambda s, m: s.get("period_s")),
    Metric("duty_factor", "stance / cycle, mean over the legs", "", lambda s, m: s.get("duty_factor")),
    Metric("gait", "gait class from the Hildebrand lags", "", lambda s, m: s.get("gait")),
    Metric(
        "lf_lag",
        "LF touchdown lag re LH (Hildebrand)",
        "cycle",
        lambda s, m: s.get("hildebrand_lags", {}).get("LF"),
    ),
    Metric(
        "drift",
        "lateral drift of the torso as a fraction of the distance walked",
        "",
        lambda s, m: (s.get("course") or {}).get("drift"),
    ),
    Metric("drift_m", "lateral drift of the torso", "m", lambda s, m: (s.get("course") or {}).get("drift_m")),
    Metric(
        "distance_m",
        "forward distance of the torso",
        "m",
        lambda s, m: (s.get("course") or {}).get("distance_m"),
    ),
    Metric(
        "roll_max_deg",
        "largest |roll| after the transient",
        "deg",
        lambda s, m: max(abs(x) for x in s["roll_range_deg"]) if s.get("roll_range_deg") else None,
    ),
    Metric("stance_s", "stance duration per leg", "s", lambda s, m: _leg(s, "stance_s")),
    Metric("swing_s", "swing duration per leg", "s", lambda s, m: _leg(s, "swing_s")),
    Metric(
        "hind_knee_ankle_rom_deg",
        "smallest range of motion of the hind knees and ankles",
        "deg",
        lambda s, m: _range(s, ("LH.knee", "RH.knee", "LH.ankle", "RH.ankle")),
    ),
    Metric(
        "pf_order",
        "fraction of RG-F cycles with the paper's four PF phases in order (worst leg)",
        "",
        lambda s, m: _pf_order(s),
    ),
    Metric(
        "pf_sequence",
        "fraction of RG-F cycles with the PF bursts in their order, before a fall (worst leg; any PF part)",
        "",
        lambda s, m: m.pf_sequence_fraction,
    ),
    Metric(
        "rg_period_s",
        "the RG-F rhythm's period before a fall (mean over the legs)",
        "s",
        lambda s, m: m.rg_period_s,
    ),
    Metric("swing_s_mean", "swing duration, mean over the legs", "s", lambda s, m: m.swing_s),
    Metric("hit", "where and when the perturbation met the cat", "", lambda s, m: s.get("hit")),
    Metric(
        "on_strip",
        "whether the left feet stayed on the strip",
        "",
        lambda s, m: (s.get("course") or {}).get("on_strip"),
    ),
    Metric(
        "d_end",
        "the descending drive at the end of the run",
        "",
        lambda s, m: (s.get("schedule") or {}).get("d_end"),
    ),
]
METRICS: dict[str, Metric] = {m.name: m for m in _ALL}


def metric_values(m, findings: dict, names: list[str]) -> dict[str, Any]:
    """The named metrics of one run's reduction ``m`` (:class:`~neurodsl.analysis.reduce.RunMetrics`)
    and its ``findings`` (course, hit, schedule); None where a run cannot give one."""
    s = {**m.summary, **findings}
    out = {}
    for n in names:
        try:
            v = METRICS[n].read(s, m)
        except (KeyError, TypeError, ValueError):
            v = None
        if isinstance(v, (np.floating, np.integer)):
            v = v.item()
        out[n] = v
    return out
