"""The paper's CPG on flat ground with the shipped (ground-stage) parameters of
networks/habu2019_cat.yaml: no fall and a mean forward speed of at least 0.4 m/s from three
initial conditions (perturbed posture and membrane potentials), as issue 5 asks — and the gait is
a walk: a lateral-sequence footfall order, one stance per CPG cycle in every leg, the PF layer's
phase order (sw -> td -> st -> lo) intact, a cycle period of 0.45-0.69 s (the paper's 0.46 s to the
cat's 0.69 s).  15 s each in the default run, the full 60 s in the slow one."""

import numpy as np
import pytest
from conftest import ROOT

SPEC = ROOT / "networks" / "habu2019_cat.yaml"
STARTS = [(0, 0.02, 1.0), (1, 0.02, 1.0), (2, 0.02, 1.0)]  # seed, posture noise (rad), neural noise (mV)
LEGS = ("LF", "RF", "LH", "RH")


@pytest.fixture(scope="module")
def loop():
    from neurodsl.couple.loop import ClosedLoop

    return ClosedLoop(SPEC, task="flat")


def _walk(loop, seed, noise, neural, duration):
    from neurodsl.analysis.gait import gait_summary

    loop.reset(seed=seed, noise=noise, neural_noise_mV=neural)
    r = loop.run(duration, record_every=10)
    names = ("torso.x", "torso.z", "torso.roll", "torso.pitch") + tuple(f"{g}.foot.load" for g in LEGS)
    s = gait_summary(r.t, {n: r.sensor(n) for n in names})
    k = r.t >= 1.0
    x, t = r.sensor("torso.x")[k], r.t[k]
    return s, (x[-1] - x[0]) / (t[-1] - t[0]), r


def _assert_walk(s, r):
    from neurodsl.analysis.loop import pf_phase_order, rg_rhythm

    assert s["gait"] == "lateral-sequence walk"
    lf = s["hildebrand_lags"]["LF"]
    assert 0.1 < lf < 0.4  # LF touches down a quarter cycle after LH (cats: ~0.25)
    assert 0.45 <= s["period_s"] <= 0.69
    for leg in LEGS:
        rr = rg_rhythm(r.t, r.outputs, r.names, leg, 2.0)
        po = pf_phase_order(r.t, r.outputs, r.names, leg, 2.0)
        assert po["fraction_in_order"] >= 0.95, (leg, po)
        # one stance per CPG cycle (the bound and the gallop had two per cycle in the forelegs)
        assert s["legs"][leg]["period_s"] == pytest.approx(rr["period_s"], rel=0.05), leg
        assert 0.4 <= s["legs"][leg]["duty_factor"] <= 0.7, leg


@pytest.mark.parametrize("start", STARTS)
def test_walks_15s_at_0_4_mps_without_falling(loop, start):
    s, v, r = _walk(loop, *start, 15.0)
    assert s["fall"]["time_s"] is None
    assert v >= 0.4
    z = r.sensor("torso.z")
    assert z.min() > 0.8 * z[0]  # upright: the torso stays within 20 % of its starting height
    assert np.degrees(np.abs(r.sensor("torso.roll"))).max() < 10.0
    _assert_walk(s, r)


@pytest.mark.slow
@pytest.mark.parametrize("start", STARTS)
def test_walks_60s_at_0_4_mps_without_falling(loop, start):
    s, v, r = _walk(loop, *start, 60.0)
    assert s["fall"]["time_s"] is None and v >= 0.4
    _assert_walk(s, r)


def test_variable_file_by_path_is_the_mapping():
    """ClosedLoop(variables=FILE) runs the file's values (here the bound that the walk replaced)."""
    from neurodsl.couple.loop import ClosedLoop
    from neurodsl.lang.varfile import load_variables

    f = ROOT / "networks" / "habu2019_cat.bound.yaml"
    runs = []
    for v in (f, str(f), load_variables(f)):
        lp = ClosedLoop(SPEC, task="flat", variables=v)
        lp.reset(seed=0, noise=0.02)
        runs.append(lp.run(2.0, record_every=10).sensor("torso.x"))
    assert np.array_equal(runs[0], runs[2]) and np.array_equal(runs[1], runs[2])
    lp = ClosedLoop(SPEC, task="flat")
    lp.set_variables(f)
    lp.reset(seed=0, noise=0.02)
    assert np.array_equal(lp.run(2.0, record_every=10).sensor("torso.x"), runs[2])


@pytest.mark.parametrize("start", [(None, 0.0, 0.0), (0, 0.02, 1.0)])
def test_the_cat_like_walk(start):
    """networks/habu2019_cat.catlike.yaml (docs/results/walking.md, "A more cat-like walk"): the same walk
    with a cycle near the cat's 0.64-0.69 s, at the paper's speed."""
    from neurodsl.couple.loop import ClosedLoop

    lp = ClosedLoop(SPEC, task="flat", variables=ROOT / "networks" / "habu2019_cat.catlike.yaml")
    s, v, r = _walk(lp, *start, 15.0)
    assert s["fall"]["time_s"] is None and v >= 0.55
    _assert_walk(s, r)
    assert 0.6 <= s["period_s"] <= 0.69
