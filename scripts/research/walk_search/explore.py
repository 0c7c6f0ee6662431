"""CMA-ES walking search for networks/habu2019_cat.yaml on flat ground (research script, sessions 2-3).

What produced the spec's ground-stage values (the walk), networks/habu2019_cat.bound.yaml and
networks/habu2019_cat.walk.yaml (the slow walk); docs/results/walking.md, "The walking cat", explains the
fitness and the gates.

    # the bound: rhythm free, no period gate, three starts per candidate, 15 s
    python scripts/research/walk_search/explore.py networks/habu2019_cat.yaml runs/search_bound \
        --start scripts/research/walk_search/start_bound.json --seeds 0 1 2 --duration 15 --no-period-gate
    # the walk: period gate (0.45-0.8 s) and PF-order gate, two starts, 10 s
    python scripts/research/walk_search/explore.py networks/habu2019_cat.yaml runs/search_walk \
        --start scripts/research/walk_search/start_walk.json --seeds 0 1 --duration 10

    # session 2's last, unfinished search: single steps, four starts (see docs/results/walking.md)
    python scripts/research/walk_search/explore.py networks/habu2019_cat.yaml runs/search_steps \
        --start scripts/research/walk_search/start_stepgate.json --seeds -1 0 1 2 --duration 10 --step-gate
    # the shipped walk (session 3): single steps and a speed gate, small steps (start_fast.json came from
    # the same gates at --sigma 0.05 --seed 5 from start_gallop.json, best of 10 generations)
    python scripts/research/walk_search/explore.py networks/habu2019_cat.yaml runs/search_fast \
        --start scripts/research/walk_search/start_fast.json --seeds -1 0 1 2 --duration 10 \
        --step-gate --step-power 4 --dist-weight 3 --speed-target 0.45 --sigma 0.02 --seed 7

Check a result from more starts with scripts/research/walk_search/check.py.

Writes OUT/best.json (atomically) after every improvement; one line per generation on stdout.
The session's runs went through several restarts (from the previous best, other CMA seeds and
step sizes), so these commands retrace the method, not the exact sequence of generations.
"""

import argparse
import json
import os
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

SPEC = None
SEEDS = [0, 1]
PERIOD_GATE = True
STEP_GATE = False
STEP_POWER = 2.0
DIST_WEIGHT = 1.0
SPEED_TARGET = 0.0
_LOOPS = {}
TERRAINS = []  # [(task, {option: value})], each run once from the unperturbed start
TERRAIN_SPEED = 0.2
LEGS = ("LF", "RF", "LH", "RH")


def names_and_bounds(net, wload_max):
    keep = []
    for n, v in net.variables.items():
        if n.startswith(("f_", "h_", "ks_", "leq_", "lam_")) or n in (
            "w_Ia",
            "w_load",
            "w_inab",
            "k1",
            "d",
            "alpha",
            "beta",
            "tau_rg",
            "c_rgf",
            "c_rge",
            "w_rg_in",
            "w_in_rg",
        ):
            lo = v.min if v.min is not None else 0.0
            hi = v.max if v.max is not None else 4.0
            if n == "w_load":
                hi = wload_max
            if n == "w_inab":
                hi = 3.0
            if n == "d":
                lo, hi = 1.6, 2.6
            if n in ("alpha", "beta"):
                lo, hi = 0.0, 1.0
            keep.append((n, lo, hi))
    return keep


def evaluate(args):
    values, duration, seeds, zmin, ang = args
    outs = [evaluate_one((values, duration, sd, zmin, ang)) for sd in seeds]
    outs += [evaluate_one((values, duration, -1, zmin, ang), task) for task in TERRAINS]
    fs = [o[0] for o in outs]
    f = 0.5 * (float(np.mean(fs)) + float(np.min(fs)))
    return f, {"per_seed": [round(x, 2) for x in fs], "worst": outs[int(np.argmin(fs))][1]}


def parse_terrain(s):
    """'slope:angle=9' -> ('slope', {'angle': 9.0})"""
    name, _, rest = s.partition(":")
    opts = {}
    for kv in filter(None, rest.split(",")):
        k, v = kv.split("=")
        opts[k] = float(v)
    return name, opts


def evaluate_one(args, task=("flat", {})):
    values, duration, seed, zmin, ang = args
    warnings.filterwarnings("ignore")
    from neurodsl.couple.loop import ClosedLoop

    key = (task[0], tuple(sorted(task[1].items())))
    if key not in _LOOPS:
        _LOOPS[key] = ClosedLoop(SPEC, task=task[0], **task[1])
    loop = _LOOPS[key]
    try:
        loop.set_variables(values)
        if seed < 0:  # the unperturbed start
            loop.reset()
        else:
            loop.reset(seed=seed, noise=0.02, neural_noise_mV=1.0)
        res = loop.run(duration, record_every=10, stop_on_fall=True, fall_height=zmin)
        t = res.t
        x = res.sensor("torso.x")
        z = res.sensor("torso.z")
        p = res.sensor("torso.pitch")
        r = res.sensor("torso.roll")
        bad = (z < zmin) | (np.abs(p) > ang) | (np.abs(r) > ang)
        bad[t < 0.3] = False
        iend = int(np.argmax(bad)) if bad.any() else len(t) - 1
        tend = float(t[iend])
        # locomotion: longest stretch of 0.5 s windows at >= 0.05 m/s, after 0.5 s
        lag = 50
        loco = best = 0.0
        for i in range(50, iend - lag + 1, lag):
            v = (x[i + lag] - x[i]) / (t[i + lag] - t[i])
            if v >= 0.05:
                loco += 0.5
                best = max(best, loco)
            else:
                loco = 0.0
        i0 = min(50, iend)
        dist = float(x[iend] - x[i0])
        from neurodsl.analysis.loop import pf_phase_order, rg_rhythm

        k = t <= tend
        outs = res.outputs[k]
        per, order, got = [], [], []
        for leg in LEGS:
            rr = rg_rhythm(t[k], outs, res.names, leg, 1.0)
            got.append(rr.get("cycles", 0))
            per.append(rr.get("period_s") or 10.0)
            po = pf_phase_order(t[k], outs, res.names, leg, 1.0)
            order.append((po or {}).get("fraction_in_order") or 0.0)
        T = float(np.mean(per))
        step_gate = 1.0
        if STEP_GATE:  # one stance per CPG cycle: penalise double steps (stance onsets from the foot load)
            steps = []
            for leg, c in zip(LEGS, got):
                st = res.sensor(f"{leg}.foot.load")[k] > 1.18
                on = int(np.sum(st[1:] & ~st[:-1] & (t[k][1:] >= 1.0)))
                steps.append(min(1.0, 1.15 * max(c, 1) / max(on, 1)))
            step_gate = float(np.mean(steps))
        pf = (T / 0.45 if T < 0.45 else (0.8 / T if T > 0.8 else 1.0)) if PERIOD_GATE else 1.0
        exp = max(1.0, (tend - 1.0) / min(T, 0.8) - 1.0)
        rhythm = min(1.0, min(got) / exp) * min(1.0, pf) ** 4 * step_gate**STEP_POWER
        if PERIOD_GATE:
            rhythm *= 0.3 + 0.7 * float(np.mean(order))
        target = SPEED_TARGET if task[0] == "flat" else min(SPEED_TARGET, TERRAIN_SPEED)
        if target > 0:  # mean speed over the time up, squared shortfall below the target
            rhythm *= min(1.0, max(0.0, dist) / max(tend - 0.5, 1.0) / target) ** 2
        f = (best + DIST_WEIGHT * max(0.0, dist) + 0.05 * tend) * rhythm
        return f, {
            "loco": best,
            "dist": round(dist, 3),
            "tend": tend,
            "rhythm": round(rhythm, 2),
            "T": round(T, 3),
            "pf": round(float(np.mean(order)), 2),
            "steps": round(step_gate, 2),
        }
    except Exception as e:
        return -1.0, {"error": str(e)[:200]}


def main():
    global SPEC
    ap = argparse.ArgumentParser()
    ap.add_argument("net")
    ap.add_argument("out")
    ap.add_argument("--start", default=None)
    ap.add_argument("--generations", type=int, default=1000)
    ap.add_argument("--popsize", type=int, default=16)
    ap.add_argument("--sigma", type=float, default=0.1)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--wload", type=float, default=0.5)
    ap.add_argument("--zmin", type=float, default=0.24)
    ap.add_argument("--angle", type=float, default=20.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--seeds", type=int, nargs="+", default=[0, 1], help="starts per candidate (-1: unperturbed)"
    )
    ap.add_argument(
        "--no-period-gate", action="store_true", help="no period and PF-order gates (the bound's search)"
    )
    ap.add_argument("--step-gate", action="store_true", help="penalise more than one stance per CPG cycle")
    ap.add_argument("--step-power", type=float, default=2.0, help="exponent of the step gate in the fitness")
    ap.add_argument(
        "--dist-weight",
        type=float,
        default=1.0,
        help="weight of the distance (m) against locomotion time (s)",
    )
    ap.add_argument(
        "--speed-target", type=float, default=0.0, help="m/s; below it the fitness is scaled by (v/target)^2"
    )
    ap.add_argument(
        "--terrain",
        nargs="*",
        default=[],
        help="extra tasks, each run once from the unperturbed start, e.g. slope:angle=9 step:height=0.03",
    )
    ap.add_argument(
        "--terrain-speed-target", type=float, default=0.2, help="m/s; the speed target on the extra tasks"
    )
    a = ap.parse_args()
    global TERRAINS, TERRAIN_SPEED
    TERRAINS = [parse_terrain(t) for t in a.terrain]
    TERRAIN_SPEED = a.terrain_speed_target
    global SEEDS, PERIOD_GATE, STEP_GATE, STEP_POWER, DIST_WEIGHT, SPEED_TARGET
    SPEED_TARGET = a.speed_target
    STEP_GATE = a.step_gate
    STEP_POWER = a.step_power
    DIST_WEIGHT = a.dist_weight
    SPEC = a.net
    SEEDS = list(a.seeds)
    PERIOD_GATE = not a.no_period_gate
    import cma

    import neurodsl as nd

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    net = nd.load_network(SPEC)
    vb = names_and_bounds(net, a.wload)
    vals = net.variable_values()
    if a.start:
        d = yaml.safe_load(open(a.start)) if a.start.endswith("yaml") else json.load(open(a.start))
        vals.update(d.get("variables", d.get("values", {})))
    lo = np.array([b[1] for b in vb])
    hi = np.array([b[2] for b in vb])
    x0 = np.clip((np.array([vals[b[0]] for b in vb]) - lo) / (hi - lo), 0, 1)
    es = cma.CMAEvolutionStrategy(
        x0, a.sigma, {"bounds": [0, 1], "popsize": a.popsize, "seed": a.seed, "verbose": -9}
    )
    best = (-np.inf, None, None)
    ang = np.radians(a.angle)
    pool = None
    if a.workers > 1:
        import multiprocessing as mp

        pool = mp.get_context("fork").Pool(a.workers)
    for g in range(a.generations):
        X = es.ask()
        cand = [{b[0]: float(lo[i] + x[i] * (hi[i] - lo[i])) for i, b in enumerate(vb)} for x in X]
        t0 = time.time()
        jobs = [(c, a.duration, SEEDS, a.zmin, ang) for c in cand]
        res = pool.map(evaluate, jobs) if pool else [evaluate(j) for j in jobs]
        fit = [r[0] for r in res]
        es.tell(X, [-f for f in fit])
        i = int(np.argmax(fit))
        if fit[i] > best[0]:
            best = (fit[i], cand[i], res[i][1])
            tmp = out / "best.tmp"
            tmp.write_text(
                json.dumps(
                    {"generation": g, "fitness": fit[i], "info": res[i][1], "values": cand[i]}, indent=1
                )
            )
            os.replace(tmp, out / "best.json")
        print(
            f"gen {g}: best {max(fit):.2f} med {np.median(fit):.2f} overall {best[0]:.2f} {best[2]} "
            f"({time.time() - t0:.1f} s)",
            flush=True,
        )


if __name__ == "__main__":
    main()
