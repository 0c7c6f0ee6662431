"""The compiled closed loop (neurodsl.couple.lockstep) against the step-by-step Python path.

Both run the same kernels in the same order, so the trajectories must be identical bit for bit —
with feedback, with per-sensor delays, through the pendulum's release event — and failures must
be reported the same way."""

import copy
import math

import numpy as np
import pytest
from conftest import ROOT

import neurodsl as nd
from neurodsl.core.errors import NumericError, SpecError
from neurodsl.couple import lockstep
from neurodsl.couple.loop import ClosedLoop

SPEC = ROOT / "networks" / "habu2019_cat.yaml"
FEEDBACK_ON = {"w_Ia": 0.5, "w_load": 1.0}

pytestmark = pytest.mark.skipif(not lockstep.available(), reason="no compiled closed loop here")


@pytest.fixture(scope="module")
def cn():
    return nd.compile_network(nd.load_network(SPEC))


def _pair(network, **kw):
    a = ClosedLoop(
        copy.deepcopy(network) if not isinstance(network, nd.CompiledNetwork) else network,
        compiled=False,
        **kw,
    )
    b = ClosedLoop(network, compiled=True, **kw)
    assert not a.compiled and b.compiled
    return a, b


def _same_run(a, b, duration, record_every=7, **reset):
    ra, rb = [], []
    for loop, out in ((a, ra), (b, rb)):
        loop.reset(**reset)
        r = loop.run(duration, record_every=record_every)
        out += [r.sensors, r.outputs, loop.Y.copy(), loop.plant.data.qpos.copy(), loop.t_ms]
    for x, y in zip(ra, rb):
        assert np.array_equal(x, y)
    return ra


@pytest.mark.parametrize("task,variables", [("suspended", None), ("flat", FEEDBACK_ON)])
def test_compiled_loop_is_the_python_loop_bit_for_bit(cn, task, variables):
    a, b = _pair(cn, task=task, variables=variables)
    sens, outs, *_ = _same_run(a, b, 1.5, seed=3, noise=0.03, neural_noise_mV=1.0)
    assert np.ptp(outs, axis=0).max() > 0.3  # the network did something (outputs span 0 to ~0.46)
    if task == "flat":  # the body moved and the feedback pathways saw it
        assert np.ptp(sens[:, a.plant.sensor_names.index("LH.foot.load")]) > 0.1


def test_per_sensor_delays_bit_for_bit():
    net = nd.load_network(SPEC)
    legs = sorted({f.instance for f in net.feedback.values()})
    for f in net.feedback.values():  # whole physics steps, different per leg (a sensor has one delay)
        f.delay_ms = 5.0 + 10.0 * (legs.index(f.instance) % 3)
    a, b = _pair(net, task="flat", variables=FEEDBACK_ON)
    assert a.max_delay == 25
    _same_run(a, b, 1.0, record_every=5, seed=1, noise=0.02)


def test_pendulum_release_event(cn):
    a, b = _pair(cn, task="pendulum", release_time=0.3)
    _same_run(a, b, 0.6, record_every=10)
    for loop in (a, b):
        assert loop.plant.core._released
        assert loop.plant.data.eq_active[loop.plant.core._eq_hold] == 0


def test_chunking_does_not_change_the_trajectory(cn):
    """step(1) x n, step(n) and run() in chunks: the same state."""
    a, b = _pair(cn, task="flat", variables=FEEDBACK_ON)
    a.reset(seed=2, noise=0.02)
    b.reset(seed=2, noise=0.02)
    for _ in range(300):
        b.step(1)
    a.step(300)
    assert np.array_equal(a.Y, b.Y) and np.array_equal(a.plant.data.qpos, b.plant.data.qpos)
    assert a.t_ms == b.t_ms == pytest.approx(300.0)


def _error(loop, spoil):
    loop.reset()
    loop.step(20)
    spoil(loop)
    with pytest.raises(NumericError) as e:
        loop.step(50)
    return str(e.value), e.value.variable, e.value.time_ms


def test_network_blow_up_reported_the_same_way(cn):
    a, b = _pair(cn, task="suspended")

    def spoil(loop):
        loop.Y[0, 5] = math.nan

    ea, eb = _error(a, spoil), _error(b, spoil)
    assert ea == eb
    assert ea[1] == cn.state_names[5] and ea[2] == pytest.approx(20.0)


def test_body_blow_up_reported_the_same_way(cn):
    a, b = _pair(cn, task="flat")

    def spoil(loop):
        loop.plant.muscles.F_max[3] = math.nan  # LF.BRA

    ea, eb = _error(a, spoil), _error(b, spoil)
    assert ea == eb and ea[1] == "LF.BRA.F_max"
    a.plant.muscles.F_max[3] = b.plant.muscles.F_max[3] = 10.0

    def kick(loop):
        loop.plant.data.qvel[13] = math.inf

    ea, eb = _error(a, kick), _error(b, kick)
    assert ea == eb and "between t = 20.0 and 21.0 ms" in ea[0]


def test_required_but_impossible_is_a_spec_error():
    from neurodsl.body.limb import MarkinLimb

    with pytest.raises(SpecError, match="not the cat"):
        ClosedLoop(ROOT / "networks" / "markin2010_limb.yaml", body=MarkinLimb(), compiled=True)
    assert not ClosedLoop(ROOT / "networks" / "markin2010_limb.yaml", body=MarkinLimb()).compiled


def test_stop_on_fall_and_frames_the_same(cn):
    """run() with a fall stop and a frame callback: same rows, same stop, same frames."""
    a, b = _pair(cn, task="flat")
    got = []
    for loop in (a, b):
        loop.reset()
        z0 = loop.plant.read_sensors()[loop.plant.sensor_names.index("torso.z")]
        frames = []
        r = loop.run(
            3.0,
            record_every=4,
            stop_on_fall=True,
            fall_height=0.97 * z0,
            frame=lambda d: frames.append(d.qpos.copy()),
            frame_every=50,
        )
        got.append((r.t, r.sensors, r.outputs, r.meta["stopped_on_fall"], np.array(frames)))
    for x, y in zip(*got):
        assert np.array_equal(x, y)
    assert got[0][3] and got[0][0][-1] < 3.0  # it did stop early
    assert len(got[0][4]) == int(got[0][0][-1] * 1000) // 50


def test_the_lockstep_arguments_are_packed_by_the_slot_tables():
    """The template's signature is LI, LF and ARRAYS; every slot it names is in INT_SLOTS or
    FLOAT_SLOTS and every slot is read or written by it; the generated text has them as literals."""
    import re

    text = lockstep.TEMPLATE.read_text()
    sig = re.search(r"def lockstep\((.*?)\):", text, re.S).group(1)
    assert [p.strip() for p in sig.split(",")] == ["LI", "LF", *lockstep.ARRAYS]
    used = set(re.findall(r"\[(INT|FLOAT)\.(\w+)\]", text))
    assert used == {("INT", n) for n in lockstep.INT_SLOTS} | {("FLOAT", n) for n in lockstep.FLOAT_SLOTS}
    src = lockstep.source("some_kernels")
    assert "INT." not in src.split('"""', 2)[2].replace("INT_", "") and "[FLOAT." not in src
    assert f"LI[{lockstep.INT_SLOTS.index('code')}], LI[" in src
