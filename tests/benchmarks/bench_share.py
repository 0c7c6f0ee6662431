"""Where a closed-loop step goes (on demand: ``pytest -m benchmark tests/benchmarks/bench_share.py -s``).

The paper's CPG (``networks/habu2019_cat.yaml``, the spec's exponential midpoint x2) on the cat,
compiled lock-step (:mod:`neurodsl.couple.lockstep`), per 1 ms physics step, in one process and
from the same state, each part timed inside a compiled loop (no Python per step):

* **physics**: ``mujoco.mj_step(m, d, n)`` (MuJoCo's own loop; the lock-step calls the same
  ``mj_step2`` + ``mj_step1``) — the limit the closed loop can approach;
* **network**: the network's two substeps and its outputs (the shared ``run`` kernel, no
  recording), what the lock-step's ``couple_step`` computes;
* **muscles + sensors**: the body's kernels (``muscle_step``, ``fill_sensors``) in a numba loop;
* **glue**: the rest of a lock-step step (sensor scaling, motoneuron outputs to excitations, the
  release of the holding constraint, warning and NaN checks, the loop).

Rounds alternate the parts (median of 7 rounds of 2000 steps, and the spread); writes
``bench_share.json``.
"""

import json
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.benchmark


def _body_kernels():
    from numba import njit

    from neurodsl.body.fastcat import fill_sensors
    from neurodsl.body.muscles import muscle_step

    @njit(cache=False, _nrt=False)
    def body_only(
        n, sd, sadr, nj, nm, nf, inv_L, tl, tv, ctrl, bias, act0, u, act, P, C, a_up, a_down, force, sens
    ):
        s = 0.0
        for _ in range(n):
            fill_sensors(sd, sadr, nj, nm, nf, inv_L, force, act, sens)
            s += muscle_step(tl, tv, u, act, P, C, a_up, a_down, force, ctrl, bias, act0)
        return s

    return body_only


def _parts(task: str, n: int = 2000) -> dict[str, list[float]]:
    import mujoco

    from neurodsl.couple.loop import ClosedLoop

    loop = ClosedLoop(ROOT / "networks" / "habu2019_cat.yaml", task=task)
    loop.reset()
    loop.step(300)
    cn, cat = loop.cn, loop.plant
    m, d = cat.model, cat.data
    d2 = mujoco.MjData(m)
    body = cat.lockstep_binding()
    b = body
    ka = (b.sensordata, b.sensor_adr, b.n_joints, b.n_muscles, b.n_feet, b.inv_L_opt)
    ka += (b.ten_length, b.ten_velocity, b.ctrl, b.bias, b.act0)
    body_only = _body_kernels()
    sens = np.empty(cat.n_sensors)
    act = body.activation.copy()
    force = body.force.copy()
    u = np.full(len(body.excitation), 0.1)
    rs, ro = np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    bs, bo = np.zeros((1, 1, 0)), np.zeros((1, 1, 0))
    Y = loop.Y.copy()
    work, st, fs = cn.make_work(), np.full(1, -1), np.full(1, -1)
    ext = loop.ext.copy()

    def network():
        Y[:] = loop.Y
        cn.kernels.run(
            Y,
            loop.t_ms,
            loop.h,
            loop.substeps,
            loop.method,
            n,
            n + 1,
            rs,
            ro,
            bs,
            bo,
            *cn.net_args,
            ext,
            work,
            st,
            fs,
        )

    def physics():
        mujoco.mj_copyData(d2, m, d)
        mujoco.mj_step(m, d2, n)

    def muscles_sensors():
        body_only(n, *ka, u, act, body.params, body.constants, body.alpha_up, body.alpha_down, force, sens)

    def closed_loop():
        loop.step(n)

    parts = {
        "closed_loop": closed_loop,
        "physics": physics,
        "network": network,
        "muscles_sensors": muscles_sensors,
    }
    for f in parts.values():
        f()
    times: dict[str, list[float]] = {k: [] for k in parts}
    for r in range(7):
        order = list(parts.items())
        for name, f in order if r % 2 == 0 else order[::-1]:
            t0 = time.perf_counter()
            f()
            times[name].append((time.perf_counter() - t0) / n * 1e6)
    return times


def test_closed_loop_share():
    warnings.filterwarnings("ignore")
    rows = {}
    for task in ("suspended", "flat"):
        t = _parts(task)
        med = {k: float(np.median(v)) for k, v in t.items()}
        total = med["closed_loop"]
        glue = total - med["physics"] - med["network"] - med["muscles_sensors"]
        for k, v in med.items():
            rows[f"{task}_{k}_us"] = v
            rows[f"{task}_{k}_spread_us"] = float(np.max(t[k]) - np.min(t[k]))
        rows[f"{task}_glue_us"] = glue
        for k in ("physics", "network", "muscles_sensors"):
            rows[f"{task}_{k}_share"] = med[k] / total
        rows[f"{task}_glue_share"] = glue / total
        rows[f"{task}_speed_vs_bare_physics"] = med["physics"] / total
    rows["load_average"] = __import__("os").getloadavg()[0]
    for k, v in rows.items():
        print(f"{k:>36}: {v:.3g}")
    (Path(__file__).parent / "bench_share.json").write_text(json.dumps(rows, indent=2))
    assert all(rows[f"{task}_closed_loop_us"] > 0 for task in ("suspended", "flat"))
