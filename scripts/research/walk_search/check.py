"""Check a parameter set of networks/habu2019_cat.yaml on flat ground from several starts (research script).

One line per start: fall time, mean forward speed after 1 s, gait class, period, duty factors,
Hildebrand lags, torso roll/pitch ranges, PF phase order (cycles in order / cycles, per leg).

    # the shipped walk, 60 s, the four starts of docs/results/walking.md's table (-1: unperturbed)
    python scripts/research/walk_search/check.py networks/habu2019_cat.yaml --duration 60 --seeds -1 0 1 2
    # ten more starts with 2.5x the noise
    python scripts/research/walk_search/check.py networks/habu2019_cat.yaml --duration 60 --noise 0.05 \
        --neural-noise 2 --seeds 3 4 5 6 7 8 9 10 11 12
    # another set: a variable file or a search's best.json
    python scripts/research/walk_search/check.py networks/habu2019_cat.yaml \
        --variables networks/habu2019_cat.bound.yaml
"""

import argparse
import json
import warnings

from neurodsl.analysis.gait import LEGS, gait_summary
from neurodsl.analysis.loop import pf_phase_order
from neurodsl.couple.loop import ClosedLoop


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("net")
    ap.add_argument("--variables", default=None, help="variable file (.yaml) or a search's best.json")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--noise", type=float, default=0.02, help="joint-angle noise of the start posture (rad)")
    ap.add_argument("--neural-noise", type=float, default=1.0, help="membrane-potential noise (mV)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[-1, 0, 1, 2], help="-1: the unperturbed start")
    a = ap.parse_args()
    warnings.filterwarnings("ignore")
    var = a.variables
    if var and var.endswith(".json"):
        var = json.load(open(var))["values"]
    loop = ClosedLoop(a.net, task="flat", variables=var)
    names = ["torso.x", "torso.z", "torso.pitch", "torso.roll"] + [f"{g}.foot.load" for g in LEGS]
    for sd in a.seeds:
        if sd < 0:
            loop.reset()
        else:
            loop.reset(seed=sd, noise=a.noise, neural_noise_mV=a.neural_noise)
        r = loop.run(a.duration, record_every=10)
        g = gait_summary(r.t, {k: r.sensor(k) for k in names})
        k = r.t >= 1.0
        x = r.sensor("torso.x")[k]
        v = (x[-1] - x[0]) / (r.t[k][-1] - r.t[k][0])
        pf = []
        for leg in LEGS:
            po = pf_phase_order(r.t, r.outputs, r.names, leg, 2.0) or {}
            pf.append(f"{po.get('cycles_in_order')}/{po.get('cycles')}")
        legs = g.get("legs", {})
        print(
            sd,
            f"fall {g['fall']['time_s']} v {v:.3f} m/s, gait {g['gait']}, T {g['period_s']} s, "
            f"duty {g['duty_factor']}",
            "| duty per leg",
            [
                round(legs[q]["duty_factor"], 2) if q in legs and legs[q].get("duty_factor") else None
                for q in LEGS
            ],
            "| lags",
            {q: (round(b, 2) if b is not None else None) for q, b in g["hildebrand_lags"].items()},
            "| roll",
            [round(c, 1) for c in g["roll_range_deg"]],
            "pitch",
            [round(c, 1) for c in g["pitch_range_deg"]],
            "| PF order",
            pf,
            flush=True,
        )


if __name__ == "__main__":
    main()
