"""The body contract: what the closed loop (:mod:`neurodsl.couple`) may use of a plant.

A *plant* is anything that turns muscle excitations into motion and sensor read-outs at a fixed
physics step: the MuJoCo cat (:class:`~neurodsl.body.fastcat.FastCat`) and the Markin single-joint
limb (:class:`~neurodsl.body.limb.MarkinLimb`) are two.  :class:`Plant` writes down the part of
their interface that :class:`~neurodsl.couple.loop.ClosedLoop` relies on, so a new body knows what
to provide and the coupler never reaches into a body's private state.

Optional capabilities, used when present:

* ``muscles`` with ``set_params`` / ``set_constant`` / ``save_params`` / ``restore_params`` (a
  :class:`~neurodsl.body.muscles.MuscleModel`): the network spec's ``body.muscles`` values;
* ``lockstep_binding()`` returning a :class:`LockstepBinding`: the plant can run inside the
  compiled lock-step (:mod:`neurodsl.couple.lockstep`), which needs MuJoCo and the cat's sensor
  layout;
* ``data`` (a ``mujoco.MjData``): what a frame callback of ``ClosedLoop.run`` is handed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np

__all__ = ["Plant", "LockstepBinding", "missing_members"]


@runtime_checkable
class Plant(Protocol):
    """A body driven by muscle excitations, stepped at a fixed rate, read out as a flat vector.

    One physics step is ``set_excitation(u)`` (or writing :attr:`excitation` in place), ``step()``,
    then ``read_sensors(out)`` describes the new state.  Sensor and muscle names are the flat
    names a network spec binds to (``LH.hip.angle``, ``LH.IP``; ``joint.angle``, ``flexor``).
    """

    @property
    def name(self) -> str:
        """The body's name, as run.json records it."""

    @property
    def dt(self) -> float:
        """Physics step, s."""

    @property
    def time(self) -> float:
        """Simulated time, s."""

    @property
    def mass(self) -> float:
        """Total mass, kg (run.json's ``body_mass_kg``; body weight in the gait analysis)."""

    @property
    def muscle_names(self) -> list[str]:
        """Flat muscle names, in the order of :attr:`excitation`."""

    @property
    def sensor_names(self) -> list[str]:
        """Flat sensor names, in the order of :meth:`read_sensors`."""

    @property
    def n_sensors(self) -> int:
        """Length of the sensor vector."""

    @property
    def excitation(self) -> np.ndarray:
        """The live excitation buffer (one value per muscle): compiled couplers write it in place."""

    def sensor_index(self, names, where=None) -> np.ndarray:
        """Indices of sensor names in the flat vector; unknown names are a located SpecError."""

    def set_excitation(self, u) -> None:
        """Muscle excitations in flat order (clipped to [0, 1] by the muscles)."""

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps with the current excitation (raises NumericError on blow-up)."""

    def read_sensors(self, out: np.ndarray | None = None) -> np.ndarray:
        """Fill ``out`` (length :attr:`n_sensors`) with the sensor vector of the current state."""

    def reset(self, seed: int | None = None, posture: dict | None = None, noise: float = 0.0) -> None:
        """Back to the start; ``posture`` joint angle overrides, ``noise`` random joint perturbation."""

    def get_state(self) -> np.ndarray:
        """A snapshot for :meth:`set_state`; replaying from it is bit-identical."""

    def set_state(self, state: np.ndarray) -> None:
        """Restore a :meth:`get_state` snapshot."""


def missing_members(obj: Any) -> list[str]:
    """The members of :class:`Plant` that ``obj`` lacks (empty: it is a plant)."""
    return [m for m in vars(Plant) if not m.startswith("_") and not hasattr(obj, m)]


@dataclass(frozen=True)
class LockstepBinding:
    """Everything the compiled lock-step (:mod:`neurodsl.couple.lockstep`) needs from a body,
    published by the body (:meth:`neurodsl.body.core.CatCore.lockstep_binding`), by name: the
    coupler packs them into the generated function's arguments (its slot tables).

    The arrays are live views: the compiled code reads and writes them in place.  ``live`` returns
    ``(warnings counted so far, released 0/1, simulated time s)`` at call time; after a call the
    coupler hands back what the compiled code changed with ``settle(released, failed_force_sum)``,
    which stores the release state and, when the call stopped at a body failure, its force sum
    (then it raises the body's located :class:`NumericError`).
    """

    model_address: int  # of the mujoco.MjModel
    data_address: int  # of the mujoco.MjData
    sensordata: np.ndarray  # MjData.sensordata (a live view)
    sensor_adr: int  # the first of the body's sensors in it
    n_joints: int
    n_muscles: int
    n_feet: int
    inv_L_opt: np.ndarray  # 1/L_opt per muscle (a view of params: the sensors' lnorm)
    ten_length: np.ndarray  # the muscles' tendon lengths (a live view)
    ten_velocity: np.ndarray
    ctrl: np.ndarray  # the muscles' actuator controls
    bias: np.ndarray  # the actuators' bias parameters (the velocity damping)
    act0: int  # the first muscle actuator
    excitation: np.ndarray  # u, one per muscle
    activation: np.ndarray
    params: np.ndarray  # MuscleModel.P (rows: muscles.PARAMETER_NAMES)
    constants: np.ndarray  # MuscleModel.C (muscles.CONSTANT_NAMES)
    alpha_up: float
    alpha_down: float
    force: np.ndarray
    warnings: np.ndarray  # MuJoCo's warning counters (a live view)
    eq_active: np.ndarray
    eq_hold: int  # the equality constraint switched off at the release event (-1: none)
    release_time: float  # s; math.inf: no release event
    dt: float  # physics step, s
    live: Callable[[], tuple[int, int, float]] = field(repr=False)
    settle: Callable[[bool, "float | None"], None] = field(repr=False)
