"""What a closed-loop run records, and the fall test applied while it runs.

:class:`Recording` holds the rows of one run: a row every ``every`` physics steps (row 0: the state
the run starts from) with the time (s), the outputs of chosen populations and the whole sensor
vector.  Every stepper (:mod:`neurodsl.couple.steppers`) fills it the same way: the compiled one
inside the lock-step, the Python ones between their steps.

:class:`FallWatch` applies a :class:`~neurodsl.body.fall.FallCriterion` to a recording in
progress.  An absolute floor on ``torso.z`` goes into the recording itself (``z_idx``, ``floor``)
and is tested at every row, inside the compiled loop too; any other criterion (a floor relative
to the reference height, roll and pitch) is tested by the run loop on the last row, every
``check_every`` rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..body.fall import SENSORS, FallCriterion

__all__ = ["Recording", "FallWatch"]


@dataclass
class Recording:
    """Rows of one closed-loop run (see the module doc); ``rows`` of them are written."""

    every: int  # physics steps between rows
    pop_idx: np.ndarray  # network output index of each recorded population (int64)
    t: np.ndarray  # (capacity,) s
    outputs: np.ndarray  # (capacity, len(pop_idx))
    sensors: np.ndarray  # (capacity, n_sensors)
    rows: int = 0
    steps: int = 0  # physics steps done in this run
    z_idx: int = -1  # the in-loop fall test: sensor z_idx below floor at a row (-1: none)
    floor: float = 0.0
    fallen: bool = False  # stopped at a fall
    stopped: bool = False  # stopped by the caller's test

    @classmethod
    def allocate(cls, n_steps: int, every: int, pop_idx, n_sensors: int, dtype=np.float32) -> "Recording":
        """Room for a run of ``n_steps`` physics steps: ``n_steps // every + 1`` rows."""
        n = n_steps // every + 1
        pop_idx = np.asarray(pop_idx, dtype=np.int64)
        return cls(
            int(every),
            pop_idx,
            np.zeros(n),
            np.zeros((n, len(pop_idx)), dtype=dtype),
            np.zeros((n, n_sensors), dtype=dtype),
        )

    @property
    def capacity(self) -> int:
        return len(self.t)

    def add(self, t_s: float, out: np.ndarray, sensors: np.ndarray) -> None:
        """One row: time (s), all network outputs (``out``, picked by :attr:`pop_idx`), the sensors."""
        r = self.rows
        self.outputs[r], self.sensors[r], self.t[r] = out[self.pop_idx], sensors, t_s
        self.rows = r + 1


class FallWatch:
    """A fall criterion applied to a recording in progress (the torso sensors of ``sensor_names``;
    a body without ``torso.z`` never falls)."""

    def __init__(self, criterion: FallCriterion, sensor_names: list[str]):
        self.criterion = criterion
        self.z, self.roll, self.pitch = (
            sensor_names.index(s) if s in sensor_names else None for s in SENSORS
        )
        self.reference_height: float | None = None

    @property
    def in_loop(self) -> bool:
        """True when the whole test is an absolute floor on ``torso.z``, tested at every row."""
        return self.z is None or self.criterion.absolute_floor is not None

    def arm(self, rec: Recording) -> None:
        """Put the in-loop part of the test into the recording."""
        floor = self.criterion.absolute_floor
        if self.z is not None and floor is not None:
            rec.z_idx, rec.floor = self.z, floor

    def fallen(self, rec: Recording) -> bool:
        """Has the body fallen at the last row?  False until the reference row is recorded."""
        if self.z is None or rec.rows == 0:
            return False
        c = self.criterion
        if c.needs_reference and self.reference_height is None:
            k0 = c.reference_index(rec.t[: rec.rows])
            if rec.t[k0] < rec.t[0] + c.reference_time:
                return False  # not there yet
            self.reference_height = rec.sensors[k0, self.z]
        row = rec.sensors[rec.rows - 1]
        return c.fallen(
            row[self.z],
            0.0 if self.roll is None else row[self.roll],
            0.0 if self.pitch is None else row[self.pitch],
            self.reference_height,
        )
