"""One reduction of a run (analysis/reduce.py), read alike by the comparison and the experiments:
its window ends at a fall, its fields are what both report, and the limb has its own."""

import copy

import numpy as np
import pytest
from conftest import ROOT

from neurodsl.analysis.reduce import metrics_window, reduce_limb, reduce_run


@pytest.fixture(scope="module")
def walk():
    from neurodsl.couple.loop import ClosedLoop

    loop = ClosedLoop(ROOT / "networks" / "habu2019_cat.yaml", task="flat")
    loop.reset()
    return loop.run(4.0, record_every=5)


def test_the_window_ends_at_a_fall():
    t = np.arange(0, 5, 0.01)
    assert metrics_window(t, 2.0, None)[:2] == (2.0, pytest.approx(4.99))
    tr, t_end, e = metrics_window(t, 2.0, 3.0)
    assert (tr, t_end) == (2.0, 3.0) and t[e - 1] == pytest.approx(3.0)
    assert metrics_window(t, 2.0, 1.2)[0] == 0.5  # a fall before the transient's end: from 0.5 s


def test_a_walk_reduced(walk):
    m = reduce_run(walk, 1.0)
    assert m.fall_time_s is None and m.t_end == pytest.approx(walk.t[-1])
    assert set(m.pf_sequences) == {"LF", "RF", "LH", "RH"} and m.pf_sequence is m.pf_sequences["LH"]
    assert 0.3 < m.rg_period_s < 1.0 and m.rg_period_cv < 0.2
    assert m.stance_s > 0 and m.swing_s > 0 and 0 < m.duty_factor < 1
    assert set(m.joint_range_deg) >= {"hip", "knee", "ankle"}
    assert m.rhythm["LH"]["period_s"] == m.summary["cpg"]["LH"]["rhythm"]["period_s"]


def test_after_a_fall_the_rhythm_and_ranges_are_measured_before_it(walk):
    fallen = copy.deepcopy(walk)
    z = fallen.sensor_names.index("torso.z")
    fallen.sensors[fallen.t > 2.5, z] = 0.01  # the torso on the ground from 2.5 s
    m = reduce_run(fallen, 1.0)
    assert m.fall_time_s == pytest.approx(2.5, abs=0.01) and m.t_end == m.fall_time_s
    assert m.rhythm["LH"]["cycles"] < reduce_run(walk, 1.0).rhythm["LH"]["cycles"]
    assert m.summary["cpg"]["LH"]["rhythm"]["cycles"] == reduce_run(walk, 1.0).rhythm["LH"]["cycles"]


def test_the_comparison_and_the_experiments_read_the_same_reduction(walk):
    from neurodsl.compare.run import _metric_columns
    from neurodsl.experiments.metrics import metric_values

    m = reduce_run(walk, 1.0)
    row = _metric_columns(m)
    got = metric_values(
        m, {"course": {}, "hit": None, "schedule": {}}, ["rg_period_s", "pf_sequence", "stance_s"]
    )
    assert got["rg_period_s"] == row["period_s"] and got["pf_sequence"] == row["phase_order_fraction"]
    assert got["stance_s"] == {leg: v["stance_s"] for leg, v in m.summary["legs"].items()}


def test_the_limb_reduced():
    from neurodsl.body.limb import MarkinLimb
    from neurodsl.couple.loop import ClosedLoop

    loop = ClosedLoop(ROOT / "networks" / "markin2010_limb.yaml", body=MarkinLimb())
    loop.reset()
    m = reduce_limb(loop.run(6.0), 2.0)
    assert m.limb["cycles"] >= 3 and m.rg_period_s == m.limb["period_s"] and m.duty_factor == m.limb["duty"]
    assert set(m.joint_range_deg) == {"joint"} and m.joint_extremes_rad[0] < m.joint_extremes_rad[1]
    assert set(m.pf_sequences) == {""}
