"""Exploratory CMA-ES search for walking parameters of networks/habu2019_cat.yaml (flat ground).

This is the research script that produced the first walking parameter set; the product tool is
``neurodsl tune`` (docs/tuning.md).  Fitness: the paper's continuous locomotion time at
>= 0.05 m/s (0.5 s windows), plus 0.1 x survival time and distance travelled as shaping terms.
Checkpoints the best parameters to OUT/best.json after every generation (atomically).

    python scripts/explore_walk.py OUT [--generations N] [--workers 2] [--duration 10]
"""

import argparse
import json
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "networks" / "habu2019_cat.yaml"
_LOOP = None


def names_and_bounds(net):
    keep = []
    for n, v in net.variables.items():
        if n.startswith(("f_", "h_", "ks_", "leq_")) or n in ("w_Ia", "w_load", "lam", "w_inab", "k1"):
            # the rhythm generator's parameters (d, drive gains, tau_h, alpha, beta) stay as tuned in
            # the suspended stage, as in the paper's procedure
            lo = v.min if v.min is not None else 0.0
            hi = v.max if v.max is not None else 4.0
            if n == "w_load":
                hi = 1.5
            keep.append((n, lo, hi))
    return keep


def fitness_of(res, window=0.5):
    from neurodsl.analysis.gait import gait_summary

    sens = {k: res.sensor(k) for k in ("torso.x", "torso.z", "torso.roll", "torso.pitch")}
    sens.update({f"{leg}.foot.load": res.sensor(f"{leg}.foot.load") for leg in ("LF", "RF", "LH", "RH")})
    fall = gait_summary(res.t, sens)["fall"]["time_s"]
    k = res.t <= (fall if fall is not None else res.t[-1])
    t = res.t[k]
    x = sens["torso.x"][k]
    fell = fall is not None
    n = int(round(window / (t[1] - t[0]))) if len(t) > 1 else 1
    loco = 0.0
    best = 0.0
    for i in range(0, len(t) - n, n):
        v = (x[i + n] - x[i]) / (t[i + n] - t[i])
        if v >= 0.05:
            loco += window
            best = max(best, loco)
        else:
            loco = 0.0
    dist = float(x[-1] - x[0])
    # the CPG must keep oscillating: scale by the fraction of expected RG-F bursts (period ~0.65 s)
    from neurodsl.analysis.rhythm import bursts

    dur = float(t[-1] - t[0])
    expect = max(1.0, dur / 0.65 - 1.0)
    got = np.mean([len(bursts(res.t[k] * 1000.0, res.output(f"{leg}.RG-F")[k])) for leg in ("LF", "RF", "LH", "RH")])
    rhythm = min(1.0, got / expect)
    return (best + 0.5 * max(0.0, min(dist, 10.0))) * rhythm, {"rhythm": round(float(rhythm), 2),"loco_s": best, "survived_s": float(t[-1]),
                                                                     "distance_m": dist, "fell": fell}


def evaluate(args):
    global _LOOP
    values, duration, seed = args
    warnings.filterwarnings("ignore")
    from neurodsl.coupling import ClosedLoop
    from neurodsl.errors import NumericError

    if _LOOP is None:
        _LOOP = ClosedLoop(SPEC, task="flat")
    try:
        _LOOP.set_variables(values)
        _LOOP.reset(seed=seed)
        z0 = None
        res = _LOOP.run(duration, record_every=10, stop_on_fall=True, fall_height=0.06)
        return fitness_of(res)
    except (NumericError, Exception) as e:  # a failed evaluation gets the worst fitness
        return -1.0, {"error": str(e)[:200]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--generations", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--popsize", type=int, default=16)
    ap.add_argument("--sigma", type=float, default=0.15)
    ap.add_argument("--start", default=None, help="JSON of variable values to start from")
    a = ap.parse_args()
    import cma
    import multiprocessing as mp

    import neurodsl as nd

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    net = nd.load_network(SPEC)
    vb = names_and_bounds(net)
    vals = net.variable_values()
    if a.start:
        vals.update(json.loads(Path(a.start).read_text())["values"])
    lo = np.array([b[1] for b in vb])
    hi = np.array([b[2] for b in vb])
    x0 = np.clip((np.array([vals[b[0]] for b in vb]) - lo) / (hi - lo), 0, 1)
    es = cma.CMAEvolutionStrategy(x0, a.sigma, {"bounds": [0, 1], "popsize": a.popsize, "seed": 1, "verbose": -9})
    best = (-np.inf, None, None)
    ctx = mp.get_context("fork")
    with ctx.Pool(a.workers) as pool:
        for g in range(a.generations):
            X = es.ask()
            cand = [{b[0]: float(lo[i] + x[i] * (hi[i] - lo[i])) for i, b in enumerate(vb)} for x in X]
            t0 = time.time()
            res = pool.map(evaluate, [(c, a.duration, 0) for c in cand])
            fit = [r[0] for r in res]
            es.tell(X, [-f for f in fit])
            i = int(np.argmax(fit))
            if fit[i] > best[0]:
                best = (fit[i], cand[i], res[i][1])
                tmp = out / "best.tmp"
                tmp.write_text(json.dumps({"generation": g, "fitness": fit[i], "info": res[i][1],
                                           "values": cand[i]}, indent=1))
                os.replace(tmp, out / "best.json")
            print(f"gen {g}: best {max(fit):.2f} mean {np.mean(fit):.2f} overall {best[0]:.2f} {best[2]} "
                  f"({time.time() - t0:.1f} s)", flush=True)


if __name__ == "__main__":
    main()
