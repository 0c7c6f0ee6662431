"""The body contract (neurodsl.body.plant), the fall criterion (neurodsl.body.fall), the muscle
parameter API the coupling uses, and the task registry."""

import math

import numpy as np
import pytest

from neurodsl.body.fall import FallCriterion
from neurodsl.body.fastcat import FastCat
from neurodsl.body.limb import MarkinLimb
from neurodsl.body.muscles import CONSTANT_NAMES, PARAMETER_NAMES
from neurodsl.body.plant import LockstepBinding, Plant, missing_members
from neurodsl.core.errors import SpecError


@pytest.fixture(scope="module", params=["cat", "limb"])
def plant(request):
    return FastCat() if request.param == "cat" else MarkinLimb()


def test_both_bodies_are_plants(plant):
    assert isinstance(plant, Plant) and missing_members(plant) == []
    assert not isinstance(object(), Plant) and "step" in missing_members(object())


def test_the_plant_contract_behaves(plant):
    """What the closed loop relies on: names, one step of dt, the live excitation buffer, sensor
    read-out in place, reset, and a state snapshot that replays bit for bit."""
    assert len(plant.sensor_names) == plant.n_sensors and len(plant.excitation) == len(plant.muscle_names)
    assert isinstance(plant.name, str) and plant.mass > 0 and plant.dt > 0
    idx = plant.sensor_index(plant.sensor_names[:2])
    assert list(idx) == [0, 1]
    with pytest.raises(SpecError):
        plant.sensor_index(["no.such.sensor"])
    plant.reset()
    assert plant.time == 0.0
    u = np.linspace(0.1, 0.6, len(plant.muscle_names))
    plant.set_excitation(u)
    assert np.array_equal(plant.excitation, u)  # the buffer compiled couplers write
    plant.step(5)
    assert plant.time == pytest.approx(5 * plant.dt)
    s = np.empty(plant.n_sensors)
    assert plant.read_sensors(s) is s and np.isfinite(s).all()
    state = plant.get_state()
    plant.step(20)
    a = plant.read_sensors().copy()
    plant.set_state(state)
    plant.step(20)
    assert np.array_equal(plant.read_sensors(), a)


def test_the_cat_publishes_its_lockstep_binding():
    """The binding names what the generated lock-step packs of the body (its slot tables and its
    body arrays, neurodsl.couple.lockstep); live views, the release event handed back by settle."""
    cat = FastCat(task="pendulum", release_time=0.2)
    b = cat.lockstep_binding()
    assert isinstance(b, LockstepBinding) and b is cat.lockstep_binding()  # cached while bound
    assert b.params is cat.muscles.P and b.force is cat.muscles.force and b.excitation is cat.muscles.u
    assert b.sensordata.base is not None and b.n_muscles == len(cat.muscle_names)
    assert b.release_time == 0.2 and b.dt == cat.dt
    warn_total, released, t = b.live()
    assert released == 0 and t == cat.time
    b.settle(True, None)  # what the compiled call hands back
    assert cat.core.released and cat.lockstep_binding().live()[1] == 1
    cat.reset()
    assert not cat.core.released and cat.lockstep_binding() is not b  # a reset binds anew
    assert FastCat().lockstep_binding().release_time == math.inf
    assert not hasattr(MarkinLimb(), "lockstep_binding")


def test_muscle_parameters_by_public_name():
    cat = FastCat()
    m = cat.muscles
    assert m.P.shape[0] == len(PARAMETER_NAMES) and m.C.shape == (len(CONSTANT_NAMES),)
    saved = m.save_params()
    assert list(m.match("*.IP")) == [m.names.index(f"{leg}.IP") for leg in ("LH", "RH")]
    assert m.match("XX.*").size == 0
    m.set_params("LH.*", F_max=11.0, L_opt=0.05, **{"lambda": 0.5})
    i = m.names.index("LH.IP")
    assert m.F_max[i] == 11.0 and m.L_opt[i] == pytest.approx(0.05) and m.lam[i] == 0.5
    m.set_constant("k1", 0.02)
    assert m.C[CONSTANT_NAMES.index("k1")] == 0.02
    with pytest.raises(SpecError, match="unknown muscle model constant 'k2'"):
        m.set_constant("k2", 1.0)
    P = m.P
    m.restore_params(saved)
    assert m.P is P and np.array_equal(m.P, saved[0]) and np.array_equal(m.C, saved[1])


def test_fall_criterion():
    t = np.arange(0, 3.0, 0.01)
    z = np.full_like(t, 0.3)
    z[:20] = 0.1  # the drop: before the reference sample at 0.5 s, no fall
    zero = np.zeros_like(t)
    c = FallCriterion()
    assert c.reference_index(t) == 50 and c.first_fall(t, z, zero, zero) is None
    z2 = z.copy()
    z2[200:] = 0.1
    f = c.first_fall(t, z2, zero, zero)
    assert f.index == 200 and f.time == pytest.approx(2.0) and f.cause == "torso too low (collapse)"
    assert f.reference_height == 0.3
    roll = zero.copy()
    roll[150:] = 1.0
    assert c.first_fall(t, z, roll, zero).cause == "rolled over"
    assert FallCriterion(angle=None).first_fall(t, z, roll, zero) is None
    # an absolute floor needs no reference and is what the compiled loop can test
    below = FallCriterion.below(0.2)
    assert below.absolute_floor == 0.2 and not below.needs_reference and c.absolute_floor is None
    assert below.fallen(0.19) and not below.fallen(0.21, roll=3.0)
    assert FallCriterion(0.6, min_height=0.25).floor(0.3) == 0.25
    assert FallCriterion(0.6).floor(0.5) == pytest.approx(0.3)


def test_every_terrain_is_a_task():
    from neurodsl.body.tasks import TASK_DEFAULTS, TASKS, TERRAINS

    assert set(TERRAINS) <= set(TASK_DEFAULTS) and TASKS == tuple(TASK_DEFAULTS)
