"""The clearance gate on paws with a known lift, and on the shipped walk the same clearance as the
stride kinematics of `neurodsl summary` measure (two implementations, one answer)."""

import numpy as np
import pytest
from conftest import ROOT

from neurodsl.tune.fitness import gate_terms
from neurodsl.tune.spec import ClearanceGate, GatesSpec


def _legs(lift: float):
    """Two hind paws stepping at 0.5 s: stance 0.3 s at z 0.01 m, swing 0.2 s with a sine of ``lift``."""
    t = np.arange(0.0, 6.0, 0.01)
    ph = (t % 0.5) / 0.5
    stance = ph < 0.6
    z = np.where(stance, 0.01, 0.01 + lift * np.sin(np.pi * (ph - 0.6) / 0.4))
    load = np.where(stance, 20.0, 0.0)
    return t, {"LH": load, "RH": load}, {"LH": z, "RH": z}


@pytest.mark.parametrize("lift, want", [(0.02, 1.0), (0.005, 0.25), (0.0, 0.0)])
def test_the_gate_measures_the_lift_in_swing(lift, want):
    t, loads, feet = _legs(lift)
    g = GatesSpec(clearance=ClearanceGate(min=0.02))
    out = gate_terms(t, {}, loads, 6.0, 0.5, g, 60.0, feet=feet)
    assert out["min_clearance_m"] == pytest.approx(lift, abs=5e-4)
    assert out["gate_clearance"] == pytest.approx(want, abs=0.03)


def test_the_shipped_walks_clearance_is_the_summarys():
    from neurodsl.analysis.kinematics import stride_kinematics
    from neurodsl.body.spec import load_body
    from neurodsl.couple.loop import ClosedLoop

    loop = ClosedLoop(ROOT / "networks" / "habu2019_cat.yaml", task="flat")
    loop.reset()
    res = loop.run(6.0, record_every=5)
    sens = {n: res.sensors[:, i].astype(float) for i, n in enumerate(res.sensor_names)}
    kin = stride_kinematics(res.t, sens, load_body().extension_signs(), loop.plant.mass * 9.81, transient=1.0)
    g = GatesSpec(clearance=ClearanceGate(min=0.02, legs=["LH", "RH"]))
    out = gate_terms(
        res.t,
        {},
        {leg: sens[f"{leg}.foot.load"] for leg in ("LH", "RH")},
        float(res.t[-1]),
        0.5,
        g,
        loop.plant.mass * 9.81,
        feet={leg: sens[f"{leg}.foot.z"] for leg in ("LH", "RH")},
    )
    summary = min(kin[leg]["clearance_m"] for leg in ("LH", "RH"))
    assert out["min_clearance_m"] == pytest.approx(summary, abs=0.002)
    assert 0.01 < summary < 0.05  # the stiff walk lifts its hind paws a few centimetres
