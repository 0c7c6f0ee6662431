"""The body-weight support (a treadmill harness): at 0 the run is the unsupported one bit for bit; at a
fraction s the feet carry (1 - s) of the weight, fore and hind alike; it is an option of every
ground task and refused where it makes no sense."""

import numpy as np
import pytest

from neurodsl.body.fastcat import FastCat
from neurodsl.core.errors import SpecError

LOADS = ["LF.foot.load", "RF.foot.load", "LH.foot.load", "RH.foot.load"]


def _stand(cat: FastCat, steps: int = 1500) -> np.ndarray:
    """Mean foot loads of the passive cat over the last second of ``steps`` ms."""
    cat.reset()
    idx = cat.sensor_index(LOADS)
    out = []
    for k in range(steps):
        cat.step()
        if k >= steps - 1000:
            out.append(cat.read_sensors()[idx])
    return np.mean(out, axis=0)


def test_no_support_is_the_unsupported_task_bit_for_bit():
    a, b = FastCat(task="flat"), FastCat(task="flat", support=0.0)
    assert a.model.nu == b.model.nu == 24  # no harness actuator
    for c in (a, b):
        c.reset(seed=2, noise=0.02)
    for _ in range(300):
        a.step()
        b.step()
    assert np.array_equal(a.get_state(), b.get_state())


def test_the_harness_rights_a_tilted_trunk():
    """Pulling from above the centre of mass, the harness turns a rolled trunk back (a pendulum):
    the passive cat started rolled by 25 deg at 60 % support rolls back; its force is 60 % of the weight."""
    cat = FastCat(task="flat", support=0.6, drop=0.1)
    assert cat.model.nu == 25 and cat.task.support_force == pytest.approx(0.6 * cat.mass * 9.81, rel=1e-6)
    import mujoco

    cat.reset()
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, np.array([1.0, 0.0, 0.0]), np.radians(25))
    cat.data.qpos[3:7] = q
    mujoco.mj_forward(cat.model, cat.data)
    i = cat.sensor_index(["torso.roll"])[0]
    cat.step(300)  # 0.3 s: before the paws reach the ground
    assert abs(np.degrees(cat.read_sensors()[i])) < 25.0


@pytest.mark.parametrize("s", [0.3, 0.6])
def test_the_feet_carry_what_the_harness_does_not(s):
    free = _stand(FastCat(task="flat"))
    held = _stand(FastCat(task="flat", support=s))
    w = FastCat(task="flat").mass * 9.81
    assert free.sum() == pytest.approx(w, rel=0.03)  # standing: the feet carry the weight
    assert held.sum() == pytest.approx((1 - s) * free.sum(), rel=0.06)
    ratio = lambda L: L[:2].sum() / L[2:].sum()  # noqa: E731
    assert ratio(held) == pytest.approx(ratio(free), rel=0.25)  # fore and hind unloaded alike


def test_support_is_an_option_of_every_ground_task_only():
    for task in ("flat", "slope", "step", "lateral_step", "pendulum"):
        assert FastCat(task=task, support=0.2).task.support == 0.2
    with pytest.raises(SpecError, match="task 'suspended' has no option 'support'"):
        FastCat(task="suspended", support=0.2)
    with pytest.raises(SpecError, match="option 'support'.*less than or equal to 0.9"):
        FastCat(task="flat", support=0.95)
