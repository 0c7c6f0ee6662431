"""Things a closed-loop run does between physics steps, at the steps they ask for.

A hook tells the one recording loop (:meth:`neurodsl.couple.loop.ClosedLoop.record`) the first step
of the run at or after a given one at which it must get control (``next_stop(step)``; None: never
again), and is called there (``hook(loop, step)``, after that many steps of the run); the loop cuts its
compiled chunks at those steps, which leaves the trajectory as it is (the lock-step is the same
whatever the chunking, ``tests/couple/test_lockstep.py``).  Two hooks:

* :class:`ScheduleHook` — variables that follow a function of time (:mod:`neurodsl.lang.schedule`):
  from its start to its end each scheduled variable is set every ``every`` steps (10 ms by
  default: a piecewise-constant hold of the schedule), through a
  :class:`~neurodsl.compile.variables.VariableWriter` (microseconds per update) and, when muscle
  parameters depend on it, the body parameters too.  Before the schedule starts nothing is
  written, so the run is the constant run until then.
* :class:`ContactWatch` — checks MuJoCo's contacts after every step of a time window and records
  the first contact between two sets of geoms (e.g. a pendulum's bob and the cat): when, where,
  which geoms.

Each hook's :meth:`report` goes into the run's ``run.json``; :class:`ScheduleHook` also adds the
applied values at every recorded row to the traces (``scheduled``, ``scheduled_names``).
"""

from __future__ import annotations

import math

import numpy as np

from ..compile.variables import VariableWriter, dependents
from ..lang.expr import free_symbols

__all__ = ["ScheduleHook", "ContactWatch", "run_hooks"]


class ScheduleHook:
    """Apply :class:`~neurodsl.lang.schedule.Schedule` s during a run (see the module doc)."""

    def __init__(self, loop, schedules, every: int = 10):
        self.loop, self.schedules, self.every = loop, list(schedules), int(every)
        if self.every < 1:
            raise ValueError("a schedule's update interval must be at least one physics step")
        names = [s.variable for s in self.schedules]
        self.writer = VariableWriter(loop.cn, names, loop.overrides)
        affected = dependents(loop.cn.net, names)
        body_vars = set()

        for e in loop.body_params.used_expressions():
            body_vars |= free_symbols(e)
        self.touches_body = bool(affected & body_vars)
        dt = loop.dt_ms / 1000.0
        self.first = min(int(math.floor(s.start / dt / self.every)) * self.every for s in self.schedules)
        self.last = max(int(math.ceil(s.end / dt / self.every)) * self.every for s in self.schedules)
        self.applied: list[tuple[float, dict[str, float]]] = []

    def next_stop(self, step: int) -> int | None:
        """The first update step at or after ``step`` (None: the schedules are over)."""
        if step > self.last:
            return None
        s = max(step, self.first)
        s = -(-s // self.every) * self.every
        return s if s <= self.last else None

    def __call__(self, loop, step: int) -> None:
        t = loop.t_ms / 1000.0
        values = {s.variable: s.value(t) for s in self.schedules}
        if self.applied and self.applied[-1][1] == values:
            return
        env = self.writer(values)
        if self.touches_body:
            loop.body_params.apply(env)
        self.applied.append((t, values))

    def value_at(self, t_rows: np.ndarray) -> np.ndarray:
        """The applied value of each scheduled variable at each time (rows × variables)."""
        base = [self.writer.cn.net.variable_values(self.loop.overrides)[s.variable] for s in self.schedules]
        out = np.tile(np.asarray(base, float), (len(t_rows), 1))
        for t, vals in self.applied:
            k = t_rows >= t - 1e-12
            for j, s in enumerate(self.schedules):
                out[k, j] = vals[s.variable]
        return out

    def report(self) -> dict:
        return {
            "schedules": [dict(s.to_json(), update_every_steps=self.every) for s in self.schedules],
            "schedule_updates": len(self.applied),
        }


class ContactWatch:
    """The first contact between geoms ``a`` and ``b`` (MuJoCo geom ids) within [t0, t1] s."""

    def __init__(self, loop, a, b, t0: float, t1: float, label: str = "contact"):
        self.a, self.b = set(int(x) for x in a), set(int(x) for x in b)
        dt = loop.dt_ms / 1000.0
        self.s0, self.s1 = max(0, int(math.floor(t0 / dt))), int(math.ceil(t1 / dt))
        self.label = label
        self.hit: dict | None = None

    def next_stop(self, step: int) -> int | None:
        """Every step of the window, from ``step`` on, until the first contact."""
        if self.hit is not None or step > self.s1:
            return None
        return max(step, self.s0)

    def __call__(self, loop, step: int) -> None:
        if self.hit is not None or step < self.s0:
            return
        import mujoco

        m, d = loop.plant.model, loop.plant.data
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if (g1 in self.a and g2 in self.b) or (g1 in self.b and g2 in self.a):
                other = g2 if g1 in self.a else g1
                self.hit = {
                    "time_s": float(d.time),
                    "position_m": [float(x) for x in c.pos],
                    "geom": mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, other),
                }
                return

    def report(self) -> dict:
        return {self.label: self.hit}


def run_hooks(loop, hooks: list, step: int) -> None:
    """Call each hook that asked for control at ``step``."""
    for h in hooks:
        if h.next_stop(step) == step:
            h(loop, step)
