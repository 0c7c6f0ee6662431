"""The couple layer's seams: the plant contract at the door, body parameters through the muscle
model's own API, and the one recording loop with its fall test and the caller's stop test."""

import numpy as np
import pytest
from conftest import ROOT

import neurodsl as nd
from neurodsl.body.fall import FallCriterion
from neurodsl.body.muscles import CONSTANT_NAMES
from neurodsl.core.errors import SpecError
from neurodsl.couple.loop import ClosedLoop

SPEC = ROOT / "networks" / "habu2019_cat.yaml"
K1 = CONSTANT_NAMES.index("k1")


@pytest.fixture(scope="module")
def cn():
    return nd.compile_network(nd.load_network(SPEC))


def test_a_plant_must_keep_the_whole_contract():
    class Half:  # steps and reads, but names no muscles or sensors
        def step(self, n=1):
            pass

        def read_sensors(self, out=None):
            return out

    with pytest.raises(SpecError, match=r"the plant Half lacks .*muscle_names.* of the plant contract"):
        ClosedLoop(ROOT / "networks" / "markin2010_limb.yaml", body=Half())


def test_body_parameters_follow_the_variables(cn):
    loop = ClosedLoop(cn, task="flat", compiled=False)
    m = loop.plant.muscles
    ip, bra = m.names.index("LH.IP"), m.names.index("LF.BRA")
    v = dict(cn.variables[0])
    assert m.k_stiff[ip] == v["ks_IP"] and m.lam[ip] == v["lam_IP"] and m.C[K1] == v["k1"]
    bra_before = m.k_stiff[bra]
    loop.set_variables({"ks_IP": 0.1, "k1": 0.02})
    assert m.k_stiff[ip] == 0.1 and m.k_stiff[m.names.index("RH.IP")] == 0.1 and m.C[K1] == 0.02
    assert m.k_stiff[bra] == bra_before
    loop.set_variables({"ks_IP": v["ks_IP"], "k1": v["k1"]})
    assert m.k_stiff[ip] == v["ks_IP"] and m.C[K1] == v["k1"]


@pytest.mark.parametrize("compiled", [True, False])
def test_record_stops_at_a_fall_and_at_the_callers_test(cn, compiled):
    from neurodsl.couple import lockstep

    if compiled and not lockstep.available():
        pytest.skip("no compiled closed loop here")
    loop = ClosedLoop(cn, task="flat", compiled=compiled)
    assert loop.compiled == compiled
    loop.reset()
    # a floor above the standing height, relative to the torso height at 0.5 s: a fall right there
    rec = loop.record(2000, 10, fall=FallCriterion(height_fraction=0.999, angle=None), check_every=10)
    assert rec.fallen and not rec.stopped
    assert rec.rows % 10 == 0 and rec.t[rec.rows - 1] >= 0.5 and rec.t[rec.rows - 1] < 0.7
    assert rec.steps == (rec.rows - 1) * 10 and loop.t_ms == pytest.approx(rec.steps)
    loop.reset()
    seen = []
    rec = loop.record(
        1000,
        5,
        pops=["LH.RG-F"],
        dtype=np.float64,
        check_every=4,
        until=lambda r: seen.append(r.rows) or r.rows >= 40,
    )
    assert rec.stopped and rec.rows == 40 and seen == [4, 8, 12, 16, 20, 24, 28, 32, 36, 40]
    assert rec.outputs.dtype == np.float64 and rec.outputs.shape[1] == 1
    loop.reset()
    run = loop.run(0.195, record_every=5)  # the same loop, as run() records it (float32)
    assert len(run.t) == 40 and np.array_equal(run.output("LH.RG-F"), rec.outputs[:40, 0].astype(np.float32))
