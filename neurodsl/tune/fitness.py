"""Fitness of one evaluation, from the traces of a run (maximised).

``fitness = w_t·t  +  w_s·t_up  −  w_v·|v̄ − v*|  −  w_r·mean|roll|  −  w_c·CoT  −  w_p·|T − T*|/T*``

with every weight ≥ 0 and only the terms the tuning spec names:

* **locomotion_time** ``t`` (s) — the paper's fitness: the continuous locomotion duration at a
  forward speed ≥ ``min_speed`` (0.05 m/s).  Speed is measured in sliding windows of ``window``
  (0.5 s) of ``torso.x``: ``v(t) = (x(t) − x(t − window)) / window``, sampled every record step.
  Windows ending before ``settle + window`` are ignored (the cat starts from standstill and is
  dropped).  A maximal run of consecutive windows at ≥ ``min_speed`` ending at ``t_b`` and starting
  with the window ending at ``t_a`` covers ``[t_a − window, t_b]``: its duration is
  ``t_b − t_a + window``.  ``mode: longest`` takes the longest such stretch before the fall (or the end);
  ``mode: from_start`` only the one starting with the first window considered (the paper's counter
  that stops when the cat slows down).  A fall ends locomotion: the torso below
  ``fall_height_fraction`` of its height at 0.5 s (or below ``fall_height``, m), or |roll| or |pitch|
  above ``fall_angle``.
* **survival** ``t_up`` (s): the time until the fall (or the whole run) — a signal while every
  candidate still falls before it could walk (then ``t`` = 0 for all and roulette is uniform).
* **target_speed** ``|v̄ − v*|`` (m/s), ``v̄`` = mean forward speed from ``settle`` to the fall/end.
* **roll** mean |torso roll| (rad) over the same interval.
* **cost_of_transport** ``Σ_muscles ∫ F·|dL/dt| dt / (m g Δx)`` (dimensionless; F and dL/dt
  sampled every record step, Δx the forward distance, ≥ 1 mm).
* **period** (``network`` task) ``|T − T*| / T*``, T the mean interval between burst onsets of
  ``population`` after ``transient``; no rhythm (fewer than 3 bursts) counts as an error of 1.

**Gates** (``fitness.gates``, body tasks) multiply the sum, which is then taken as ≥ 0 (so only the
additive terms — locomotion_time, survival, distance — may be combined with them).  Each is a
factor in [0, 1] that is 1 when the run does what a walk should (:func:`gate_terms`):
``rhythm`` (the CPG keeps bursting in every leg), ``period`` (its cycle within [min, max]),
``phase_order`` (PF phases sw → td → st → lo), ``single_stance`` (one stance per CPG cycle) and
``speed`` (mean speed up to a target).  They are what made the walking search of docs/results/walking.md work:
without them a search rewards a silent CPG on a cat tipping forward, a bound or a gallop.
"""

from __future__ import annotations

import numpy as np

from ..analysis.gait import footfalls
from ..analysis.loop import pf_phase_order
from ..analysis.naming import PF_ORDER, RG_F, G, body_mass, leg_pop
from ..analysis.rhythm import bursts
from ..body.fall import FallCriterion
from .spec import SingleStanceGate

__all__ = [
    "fall_time",
    "locomotion_time",
    "loop_terms",
    "combine",
    "period_error",
    "gate_terms",
    "gate_populations",
]


def fall_time(
    t,
    z,
    roll,
    pitch,
    height_fraction: float = 0.6,
    angle: float = np.radians(45.0),
    min_height: float | None = None,
) -> float | None:
    """First time the torso is below ``height_fraction`` × its height at 0.5 s (or below
    ``min_height``, m, when given), or |roll|/|pitch| > angle: :class:`~neurodsl.body.fall.FallCriterion`."""
    fall = FallCriterion(height_fraction, min_height, angle).first_fall(t, z, roll, pitch)
    return None if fall is None else fall.time


def locomotion_time(
    t,
    x,
    t_end: float,
    min_speed: float = 0.05,
    window: float = 0.5,
    settle: float = 0.5,
    mode: str = "longest",
) -> float:
    """Continuous locomotion time (s) at ≥ ``min_speed`` in sliding windows (see the module doc)."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    if t.size < 2:
        return 0.0
    dt = float(np.median(np.diff(t)))
    lag = max(1, int(round(window / dt)))
    if lag >= len(t):
        return 0.0
    te = t[lag:]
    v = (x[lag:] - x[:-lag]) / (te - t[:-lag])
    consider = (te >= t[0] + settle + window - 1e-9) & (te <= t_end + 1e-9)
    ok = (v >= min_speed) & consider
    idx = np.nonzero(consider)[0]
    if idx.size == 0:
        return 0.0
    best = 0.0
    i = idx[0]
    last = idx[-1]
    while i <= last:
        if ok[i]:
            j = i
            while j + 1 <= last and ok[j + 1]:
                j += 1
            best = max(best, te[j] - te[i] + window)
            if mode == "from_start":
                return float(min(best, t_end - t[0]))
            i = j + 1
        else:
            if mode == "from_start":
                return 0.0
            i += 1
    return float(min(best, t_end - t[0]))


def loop_terms(t, x, z, roll, pitch, fitness, task, power=None, mass: float | None = None) -> dict:
    """Every fitness term of a closed-loop run (raw values, before weights)."""
    ft = fall_time(t, z, roll, pitch, task.fall_height_fraction, task.fall_angle, task.fall_height)
    t_end = ft if ft is not None else float(t[-1])
    terms: dict = {"fall_time_s": ft, "t_end_s": t_end, "t_start_s": float(t[0])}
    loco = fitness.locomotion_time
    settle = loco.settle if loco is not None else 0.5
    if loco is not None:
        terms["locomotion_time"] = locomotion_time(
            t, x, t_end, loco.min_speed, loco.window, loco.settle, loco.mode
        )
    k = (t >= t[0] + settle) & (t <= t_end + 1e-12)
    if k.sum() >= 2:
        tk, xk = t[k], x[k]
        v_mean = float((xk[-1] - xk[0]) / (tk[-1] - tk[0]))
        dist = float(xk[-1] - xk[0])
    else:
        v_mean, dist = 0.0, 0.0
    terms["speed_mps"] = v_mean
    terms["distance_m"] = dist
    if fitness.target_speed is not None:
        terms["target_speed"] = abs(v_mean - fitness.target_speed.target)
    if fitness.roll is not None:
        terms["roll"] = float(np.mean(np.abs(roll[k]))) if k.any() else float(np.pi)
    if fitness.cost_of_transport is not None:
        kk = t <= t_end + 1e-12
        work = float(np.trapezoid(power[kk], t[kk])) if power is not None and kk.sum() >= 2 else 0.0
        terms["cost_of_transport"] = work / (
            (mass if mass is not None else body_mass()) * G * max(dist, 1e-3)
        )
    return terms


def period_error(t_ms, out, target_s: float, transient_s: float) -> float:
    t_ms = np.asarray(t_ms, float)
    k = t_ms >= t_ms[0] + transient_s * 1000.0
    on = np.array([b.onset for b in bursts(t_ms[k], np.asarray(out)[k])]) / 1000.0
    if on.size < 3:
        return 1.0
    return float(abs(np.mean(np.diff(on)) - target_s) / target_s)


def gate_populations(gates) -> list[str]:
    """The network populations whose traces :func:`gate_terms` needs."""
    rh = gates.rhythm_spec
    names = []
    if gates.needs_bursts:
        names += [rh.population.replace("{leg}", leg) for leg in rh.legs]
    if (
        gates.phase_order is not None
    ):  # PF order is judged within RG-F's cycles, whatever the rhythm population
        names += [leg_pop(leg, p) for leg in rh.legs for p in (RG_F,) + PF_ORDER]
    return list(dict.fromkeys(names))


class _Run:
    """One run's traces up to its end (the fall or the last sample), with the rhythm and the
    footfalls computed once for all gates that need them."""

    def __init__(self, t, traces, loads, t_end, speed, gates, body_weight, x, y, angles, settle, feet=None):
        t = np.asarray(t, float)
        self.k = t <= t_end + 1e-12
        self.t, self.tt, self.t_end = t, t[self.k], t_end
        self.traces, self.loads, self.speed, self.gates = traces, loads, speed, gates
        self.body_weight, self.x, self.y, self.angles, self.settle = body_weight, x, y, angles, settle
        self.feet = feet or {}
        self.rh = gates.rhythm_spec
        self.cycles, self.T = self._rhythm() if gates.needs_bursts else ({}, None)
        self._ff = None

    def _rhythm(self):
        tt, rh = self.tt, self.rh
        kk = tt >= tt[0] + rh.transient
        cycles, periods = {}, []
        for leg in rh.legs:
            tr = np.asarray(self.traces[rh.population.replace("{leg}", leg)], float)[self.k]
            on = (
                np.array([b.onset for b in bursts(tt[kk] * 1000.0, tr[kk])]) / 1000.0
                if kk.sum() > 2
                else np.zeros(0)
            )
            cycles[leg] = int(on.size)
            if on.size >= 3:
                periods.append(float(np.mean(np.diff(on))))
        return cycles, (float(np.mean(periods)) if len(periods) == len(rh.legs) else None)

    @property
    def stance_settings(self):
        return self.gates.single_stance if self.gates.single_stance is not None else SingleStanceGate()

    @property
    def footfalls(self):
        if self._ff is None:
            ss = self.stance_settings
            thr = ss.load_threshold * self.body_weight
            self._ff = footfalls(
                self.tt,
                {leg: np.asarray(v, float)[self.k] > thr for leg, v in self.loads.items()},
                ss.min_duration,
            )
        return self._ff

    def after_transient(self, times: np.ndarray) -> np.ndarray:
        return times[times >= self.tt[0] + self.rh.transient]


def _gate_rhythm(r: _Run, g) -> dict:
    expected = max(
        1.0, (r.t_end - r.rh.transient) / min(r.T if r.T is not None else np.inf, r.rh.max_period) - 1.0
    )
    return {"gate_rhythm": min(1.0, min(r.cycles.values()) / expected)}


def _gate_period(r: _Run, g) -> dict:
    if r.T is None:
        return {"gate_period": 0.0}
    return {"gate_period": (r.T / g.min if r.T < g.min else (g.max / r.T if r.T > g.max else 1.0)) ** g.power}


def _gate_phase_order(r: _Run, g) -> dict:
    names = list(r.traces)
    arr = np.column_stack([np.asarray(r.traces[n], float)[r.k] for n in names])
    fr = [
        (pf_phase_order(r.tt, arr, names, leg, r.rh.transient) or {}).get("fraction_in_order") or 0.0
        for leg in r.rh.legs
    ]
    return {"gate_phase_order": g.floor + (1.0 - g.floor) * float(np.mean(fr))}


def _gate_single_stance(r: _Run, g) -> dict:
    ff, per_leg = r.footfalls, []
    for leg in r.rh.legs:
        n = int(r.after_transient(ff.touchdown[leg]).size) if leg in ff.touchdown else 0
        c = r.cycles.get(leg, 0)
        if n == 0 or c == 0:  # no stance (a foot that never lands or never lifts), or no rhythm
            per_leg.append(0.0 if (n or c) else 1.0)
        else:  # more stances than cycles (double steps) or fewer (a dragged foot)
            per_leg.append(min(1.0, g.tolerance * c / n, g.tolerance * n / c))
    return {"gate_single_stance": float(np.mean(per_leg)) ** g.power}


def _gate_speed(r: _Run, g) -> dict:
    v = max(0.0, r.speed)
    score = min(1.0, v / g.target)
    if g.max is not None and v > g.max:
        score = g.max / v
    return {"gate_speed": score**g.power}


def _gate_duty(r: _Run, g) -> dict:
    ff, duties = r.footfalls, []
    for leg in r.rh.legs:
        td, lo = ff.touchdown.get(leg, np.zeros(0)), ff.liftoff.get(leg, np.zeros(0))
        keep = td >= r.tt[0] + r.rh.transient
        td, lo = td[keep], lo[keep]
        if td.size >= 2:
            duties.append(float(np.mean((lo[:-1] - td[:-1]) / np.diff(td))))
    D = float(np.mean(duties)) if len(duties) == len(r.rh.legs) else 0.0
    return {"duty_factor": D, "gate_duty": min(1.0, D / g.min) ** g.power}


def _gate_straight(r: _Run, g) -> dict:
    ks = (r.t >= r.t[0] + r.settle) & r.k
    drift = np.inf
    if ks.sum() >= 2:
        xs, ys = np.asarray(r.x, float)[ks], np.asarray(r.y, float)[ks]
        dx, dy = float(xs[-1] - xs[0]), abs(float(ys[-1] - ys[0]))
        drift = dy / dx if dx > 1e-3 else np.inf
    return {
        "drift": float(drift),
        "gate_straight": (min(1.0, g.max_drift / drift) if drift > 0 else 1.0) ** g.power,
    }


def _gate_range(r: _Run, g) -> dict:
    kr = (r.t >= r.t[0] + r.rh.transient) & r.k
    rng = [float(np.ptp(np.asarray(r.angles[j], float)[kr])) if kr.sum() >= 2 else 0.0 for j in g.joints]
    return {"min_range_rad": min(rng), "gate_range": min(1.0, min(rng) / g.min) ** g.power}


def _gate_clearance(r: _Run, g) -> dict:
    ff, got = r.footfalls, []
    for leg in g.legs:
        td, lo = ff.touchdown.get(leg, np.zeros(0)), ff.liftoff.get(leg, np.zeros(0))
        z = np.asarray(r.feet[leg], float)
        keep = td >= r.tt[0] + r.rh.transient
        td, lo = td[keep], lo[keep]
        per = []
        for a, b, c in zip(td[:-1], lo[:-1], td[1:]):
            st, sw = (r.t >= a) & (r.t < b), (r.t >= b) & (r.t < c)
            if st.any() and sw.any():
                per.append(float(z[sw].max() - np.median(z[st])))
        got.append(float(np.median(per)) if per else 0.0)
    c = min(got)
    return {"min_clearance_m": c, "gate_clearance": min(1.0, max(0.0, c) / g.min) ** g.power}


#: gate name (a field of ``GatesSpec``) → its function; a new gate is a spec model and one entry here
GATE_FUNCTIONS = {
    "rhythm": _gate_rhythm,
    "period": _gate_period,
    "phase_order": _gate_phase_order,
    "single_stance": _gate_single_stance,
    "speed": _gate_speed,
    "duty": _gate_duty,
    "straight": _gate_straight,
    "range": _gate_range,
    "clearance": _gate_clearance,
}


def gate_terms(
    t,
    traces: dict,
    loads: dict,
    t_end: float,
    speed: float,
    gates,
    body_weight: float,
    x=None,
    y=None,
    angles: dict | None = None,
    settle: float = 0.5,
    feet: dict | None = None,
) -> dict:
    """The gates of one closed-loop run: ``gate_<name>`` per gate in the spec, their product
    ``gates``, and ``cpg_period_s`` (mean burst period over the legs; None without a rhythm).

    ``t`` in s; ``traces``: population → output trace (:func:`gate_populations`); ``loads``: leg →
    foot normal force (N); ``x``, ``y``: torso position (m; the ``straight`` gate); ``angles``:
    joint → angle trace (rad; the ``range`` gate); ``feet``: leg → paw height (m; the ``clearance``
    gate); only samples up to ``t_end`` (the fall or the end) count."""
    run = _Run(t, traces, loads, t_end, speed, gates, body_weight, x, y, angles, settle, feet)
    out: dict = {"cpg_period_s": run.T}
    for name in type(gates).model_fields:  # the spec's order: the product is taken in it
        g = getattr(gates, name)
        if g is not None:
            out.update(GATE_FUNCTIONS[name](run, g))
    prod = 1.0
    for key, v in out.items():
        if key.startswith("gate_"):
            prod *= v
    out["gates"] = float(prod)
    return out


def combine(terms: dict, fitness) -> float:
    """The weighted fitness from raw terms (times the gates, if any)."""
    f = 0.0
    if fitness.locomotion_time is not None:
        f += fitness.locomotion_time.weight * terms["locomotion_time"]
    if fitness.survival is not None:
        f += fitness.survival.weight * (terms["t_end_s"] - terms.get("t_start_s", 0.0))
    if fitness.target_speed is not None:
        f -= fitness.target_speed.weight * terms["target_speed"]
    if fitness.distance is not None:
        f += fitness.distance.weight * terms["distance_m"]
    if fitness.roll is not None:
        f -= fitness.roll.weight * terms["roll"]
    if fitness.cost_of_transport is not None:
        f -= fitness.cost_of_transport.weight * terms["cost_of_transport"]
    if fitness.period is not None:
        f -= fitness.period.weight * terms["period"]
    if getattr(fitness, "motor_pattern", None) is not None:
        f += fitness.motor_pattern.weight * terms["motor_pattern"]
    if getattr(fitness, "gates", None) is not None:
        f = max(0.0, f) * terms["gates"]
    return float(f)
