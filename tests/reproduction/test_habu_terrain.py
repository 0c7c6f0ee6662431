"""The shipped walk of networks/habu2019_cat.yaml on the paper's terrains and perturbations, with the
flat-ground parameters unchanged (as in the paper): what docs/results/walking.md, "The walking cat on the
paper's terrains", reports — an upslope of 5°, a 10 mm step, a 10 mm lateral step, a 1 kg pendulum
hitting the front and a 0.3 kg one hitting the right side are survived — and, to show the limits
are real, a 30 mm step and a 9° slope are not."""

import numpy as np
import pytest
from conftest import ROOT

SPEC = ROOT / "networks" / "habu2019_cat.yaml"
HIT_T = 1.42  # the bob, released at 1.0 s, reaches the bottom of its swing 0.42 s later


def _run(task, duration=15.0, **opts):
    from neurodsl.analysis.gait import gait_summary
    from neurodsl.couple.loop import ClosedLoop

    lp = ClosedLoop(SPEC, task=task, **opts)
    lp.reset()
    r = lp.run(duration, record_every=10)
    names = ("torso.x", "torso.z", "torso.roll", "torso.pitch") + tuple(
        f"{g}.foot.load" for g in ("LF", "RF", "LH", "RH")
    )
    return gait_summary(r.t, {n: r.sensor(n) for n in names}), r


@pytest.fixture(scope="module")
def flat():
    return _run("flat")


@pytest.mark.parametrize(
    "task, opts", [("slope", {"angle": 5.0}), ("step", {"height": 0.01}), ("lateral_step", {"height": 0.01})]
)
def test_walks_over(task, opts):
    s, r = _run(task, **opts)
    assert s["fall"]["time_s"] is None, s["fall"]
    x = r.sensor("torso.x")
    assert x[-1] > 2.0  # well past the ramp's foot / over the step (0.5-1.1 m) / along the strip
    assert s["gait"] == "lateral-sequence walk"


@pytest.mark.parametrize("side, mass", [("front", 1.0), ("right", 0.3)])
def test_survives_the_pendulum(flat, side, mass):
    # aimed where the walking cat is at the bottom of the swing: 5 mm in front of its head, or 5 mm
    # right of its trunk (the task's default offsets from the standing cat, moved with the torso)
    x = float(np.interp(HIT_T, flat[1].t, flat[1].sensor("torso.x")))
    at = [0.36 + x, 0.0, 0.3611] if side == "front" else [x, -0.105, 0.3211]
    s, r = _run("pendulum", side=side, mass=mass, at=at)
    assert s["fall"]["time_s"] is None, s["fall"]
    # it did hit: the forward velocity is the unperturbed walk's until the bob arrives (the held bob
    # changes nothing), and departs from it right after
    f = flat[1]
    dv = np.abs(r.sensor("torso.vx") - f.sensor("torso.vx"))
    assert dv[r.t < 1.0].max() == 0.0
    assert dv[(r.t > 1.3) & (r.t < 2.5)].max() > 0.1


@pytest.mark.parametrize("task, opts", [("slope", {"angle": 9.0}), ("step", {"height": 0.03})])
def test_the_limits_are_real(task, opts):
    s, _ = _run(task, **opts)
    assert s["fall"]["time_s"] is not None
