"""The paper's CPG on flat ground with the shipped (ground-stage) parameters of
networks/habu2019_cat.yaml: no fall and a mean forward speed of at least 0.4 m/s from three
initial conditions (perturbed posture and membrane potentials), as issue 5 asks — 15 s each in
the default run, the full 60 s in the slow one."""

import numpy as np
import pytest

from conftest import ROOT

SPEC = ROOT / "networks" / "habu2019_cat.yaml"
STARTS = [(0, 0.02, 1.0), (1, 0.02, 1.0), (2, 0.02, 1.0)]  # seed, posture noise (rad), neural noise (mV)


@pytest.fixture(scope="module")
def loop():
    from neurodsl.coupling import ClosedLoop

    return ClosedLoop(SPEC, task="flat")


def _walk(loop, seed, noise, neural, duration):
    from neurodsl.analysis.gait import gait_summary

    loop.reset(seed=seed, noise=noise, neural_noise_mV=neural)
    r = loop.run(duration, record_every=10)
    names = ("torso.x", "torso.z", "torso.roll", "torso.pitch") + tuple(f"{g}.foot.load" for g in ("LF", "RF", "LH", "RH"))
    s = gait_summary(r.t, {n: r.sensor(n) for n in names})
    k = r.t >= 1.0
    x, t = r.sensor("torso.x")[k], r.t[k]
    return s, (x[-1] - x[0]) / (t[-1] - t[0]), r


@pytest.mark.parametrize("start", STARTS)
def test_walks_15s_at_0_4_mps_without_falling(loop, start):
    s, v, r = _walk(loop, *start, 15.0)
    assert s["fall"]["time_s"] is None
    assert v >= 0.4
    z = r.sensor("torso.z")
    assert z.min() > 0.8 * z[0]  # upright: the torso stays within 20 % of its starting height
    assert np.degrees(np.abs(r.sensor("torso.roll"))).max() < 10.0


@pytest.mark.slow
@pytest.mark.parametrize("start", STARTS)
def test_walks_60s_at_0_4_mps_without_falling(loop, start):
    s, v, _ = _walk(loop, *start, 60.0)
    assert s["fall"]["time_s"] is None and v >= 0.4
