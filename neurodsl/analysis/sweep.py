"""Rhythm against a swept variable: one row per value — the reference rhythm's period and
frequency, the phase lags of the named rhythm populations to the reference, and for a four-limb
network (``LF.RG-F`` … ``RH.RG-F``) the gait by the project's rule (``gait``:
:func:`neurodsl.analysis.gait.cpg_gait`) and by Danner et al. (2017)'s Table 2 (``gait_table2``:
:func:`~neurodsl.analysis.gait.table2_gait`); the burst durations of the rhythm, pattern-formation
and motor populations."""

from __future__ import annotations

from .gait import cpg_gait, table2_gait
from .naming import LEGS, rg_f
from .rhythm import MIN_AMPLITUDE, Threshold, phase_lag, rhythm_analysis

__all__ = ["sweep_rows", "sweep_row", "four_limb_rhythm", "gait_stretches", "gait_transitions"]


def four_limb_rhythm(names: list[str]) -> list[str] | None:
    """The four legs' flexor half-centres (LH first, the Hildebrand reference) when the network has
    them all, else None."""
    pops = [rg_f(leg) for leg in ("LH", "RH", "LF", "RF")]
    return pops if all(p in names for p in pops) else None


def sweep_row(
    t,
    outputs,
    names: list[str],
    variable: str,
    value: float,
    direction: str = "",
    rhythm: list[str] | None = None,
    transient_ms: float = 2000.0,
    threshold: Threshold | None = None,
    min_amplitude: float = MIN_AMPLITUDE,
) -> dict:
    """The row of one value: period, frequency, phase lags of ``rhythm`` (the first is the
    reference; default: the four RG-F of a four-limb network, else the first rhythmic population)
    and, for a four-limb network, the gait."""
    rhythm = rhythm or four_limb_rhythm(names)
    ref = rhythm[0] if rhythm else None
    s, bs = rhythm_analysis(
        t,
        outputs,
        names,
        transient=transient_ms,
        reference=ref,
        threshold=threshold,
        min_amplitude=min_amplitude,
    )
    period = s.get("period_ms") if s.get("reference") and bs.get(s["reference"]) else None
    row = {
        "direction": direction,
        variable: float(value),
        "period_ms": period,
        "frequency_hz": 1000.0 / period if period else None,
        "reference": s.get("reference"),
    }
    if rhythm:
        row["lags"] = {p: (phase_lag(bs[ref], bs[p], period) if period else None) for p in rhythm[1:]}
    legs = four_limb_rhythm(names)
    if legs:
        flexors = {leg: bs[rg_f(leg)] for leg in LEGS}
        g = cpg_gait(flexors)
        row.update(gait=g["gait"], duty_factor=g["duty_factor"], hildebrand_lags=g["hildebrand_lags"])
        row["gait_table2"] = table2_gait(flexors)["gait"]
    for n in names:
        pop = s["populations"][n]
        if pop["cycles"] and n.split(".")[-1].startswith(("RG", "Mn", "PF")):
            row[f"{n}.burst_ms"] = pop["burst_duration_ms"]
    return row


def sweep_rows(res, variable: str, values, reference: str | None = None, **kw) -> list[dict]:
    """Rows of a batched run ``res`` (one batch member per value of ``variable``)."""
    rhythm = [reference] if reference else None
    return [
        sweep_row(res.t, res.outputs[b], res.names, variable, v, rhythm=rhythm, **kw)
        for b, v in enumerate(values)
    ]


def gait_stretches(rows: list[dict], variable: str) -> list[dict]:
    """The rows of a sweep as stretches of one gait, in the order run: direction, gait, the first
    and last value, the frequency range (Hz) and the number of values."""
    out: list[dict] = []
    for r in rows:
        g, f = r.get("gait", "none"), r.get("frequency_hz")
        last = out[-1] if out else None
        if last and last["direction"] == r["direction"] and last["gait"] == g:
            last["to"] = r[variable]
            last["values"] += 1
            if f is not None:
                last["hz"] = [min(last["hz"][0], f), max(last["hz"][1], f)] if last["hz"] else [f, f]
        else:
            out.append(
                {
                    "direction": r["direction"],
                    "gait": g,
                    "from": r[variable],
                    "to": r[variable],
                    "hz": [f, f] if f is not None else None,
                    "values": 1,
                }
            )
    return out


def gait_transitions(rows: list[dict], variable: str, key: str = "gait") -> list[dict]:
    """Where the gait changes between two successive values of one direction: the gaits and the
    two values it changes between (a hysteresis shows as a transition up and its reverse down at
    different values).  ``key``: ``gait`` (the project's rule) or ``gait_table2`` (the paper's)."""
    out = []
    for a, b in zip(rows, rows[1:]):
        if a["direction"] == b["direction"] and key in a and a[key] != b[key]:
            out.append(
                {
                    "direction": a["direction"],
                    "from": a[key],
                    "to": b[key],
                    "between": [a[variable], b[variable]],
                }
            )
    return out
