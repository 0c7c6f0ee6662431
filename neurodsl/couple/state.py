"""What a closed loop is made of, apart from the code that runs it: its wiring and its state.

:class:`LoopWiring` is what stays fixed while a loop runs — the compiled network, the plant, the
integrator and its step, and how the two are connected (which sensors feed which external
inputs, scaled and delayed; which network outputs drive which muscles).  :class:`LoopState` is what
a physics step changes — the network state ``Y``, the time, the step count, the sensor read-out
and whether it is still fresh, the delay ring, the kernels' buffers.  A
:class:`~neurodsl.couple.loop.ClosedLoop` owns one of each and hands them to its stepper
(:mod:`neurodsl.couple.steppers`), which advances the state and reads nothing else of the loop
(diffrax's ``step(terms, t0, t1, y0, args, solver_state, …)``, as the review put it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..core.errors import NumericError

__all__ = ["LoopWiring", "LoopState"]


@dataclass(frozen=True)
class LoopWiring:
    """The fixed part of a closed loop: network, plant, integrator and the binding between them."""

    cn: Any  # the CompiledNetwork (batch of 1)
    plant: Any  # a neurodsl.body.plant.Plant
    method: int  # the integrator's id (core.integrators)
    h: float  # the neural step, ms
    substeps: int  # neural steps per physics step
    dt_ms: float  # the physics step, ms
    sensor_idx: np.ndarray  # per external input: its sensor in the plant's flat vector
    scale: np.ndarray  # per external input: to the spec's canonical units
    delay: np.ndarray  # per external input: its delay in whole physics steps
    mn_index: np.ndarray  # per muscle: the network output that drives it (-1: none)
    cidx: np.ndarray = field(repr=False)  # sensor_idx then mn_index (int64): couple_step's index

    @property
    def max_delay(self) -> int:
        return int(self.delay.max()) if len(self.delay) else 0


@dataclass
class LoopState:
    """What a physics step changes (see the module doc); made by :meth:`allocate`."""

    Y: np.ndarray  # (1, n_state) the network state
    t_ms: float  # the loop's time, ms
    k: int  # physics steps since the reset
    sens: np.ndarray  # the plant's sensor vector, as last read
    sens_fresh: float | None  # the plant time it was read at (None: not fresh)
    ring: np.ndarray  # (max delay + 1, inputs): the sensor delay ring
    ext: np.ndarray  # (1, inputs) the network's external inputs
    work: np.ndarray  # the kernels' scratch buffer
    status: np.ndarray  # (1,) the kernels' non-finite report (-1: none)
    out: np.ndarray  # the network's outputs: a view of the start of ``work``
    u: np.ndarray  # the excitation, one per muscle

    @classmethod
    def allocate(cls, wiring: LoopWiring) -> "LoopState":
        cn, plant = wiring.cn, wiring.plant
        work = cn.make_work()
        return cls(
            Y=cn.initial_state(),
            t_ms=0.0,
            k=0,
            sens=np.empty(plant.n_sensors),
            sens_fresh=None,
            ring=np.zeros((wiring.max_delay + 1, max(1, len(cn.sensors)))),
            ext=cn.zero_external(),
            work=work,
            status=np.full(1, -1, dtype=np.int64),
            out=work[: cn.n_neurons],  # a view: the kernels leave the outputs at the start of work
            u=np.zeros(len(plant.muscle_names)),
        )

    def read_sensors(self, plant) -> None:
        """Read the plant's sensors; the next step uses this read-out."""
        plant.read_sensors(self.sens)
        self.sens_fresh = plant.time

    def take_fresh(self, plant) -> bool:
        """True (once) when the sensors were read at this very state and the plant has not moved
        since, so the next step need not read them again."""
        fresh = self.sens_fresh is not None and self.sens_fresh == plant.time
        self.sens_fresh = None
        return fresh

    def raise_nonfinite(self, cn) -> None:
        """The located error for the non-finite network state the kernels reported."""
        i = int(self.status[0])
        raise NumericError(
            f"network state '{cn.state_names[i]}' became non-finite at t = {self.t_ms / 1000:.3f} s",
            time_ms=self.t_ms,
            variable=cn.state_names[i],
        )
