"""The closed loop's physics steps, three ways behind one ``step(state, n, rec=None)``.

Every stepper runs the same sequence per physics step (module doc of :mod:`neurodsl.couple.loop`):
sensors (unless the last read-out is still fresh) → network → excitation → one plant step.

* :class:`PythonStepper`: the network's ``couple_step`` (sensors in, outputs to the excitation
  buffer, one compiled call) and the plant's ``step`` from Python; any plant;
* :class:`DelayedStepper`: the same with per-sensor delays (a ring buffer of whole physics steps);
* :class:`CompiledStepper`: the whole sequence for ``n`` steps in one call of the generated
  lock-step (:mod:`neurodsl.couple.lockstep`), for a plant that publishes a
  :class:`~neurodsl.body.plant.LockstepBinding` (the cat); 2-3x faster, the same trajectory bit
  for bit.

``step(state, n, rec)`` returns ``(steps done, fallen)``: with a
:class:`~neurodsl.couple.recording.Recording` it also records a row whenever the run's step count
reaches a multiple of ``rec.every`` and stops after a row that is below the recording's absolute
floor.  A stepper is made for a loop's :class:`~neurodsl.couple.state.LoopWiring` and advances the
:class:`~neurodsl.couple.state.LoopState` it is handed (network state ``Y``, time ``t_ms``, the step
count, the sensor read-out, the delay ring); it reads nothing else of the loop.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import SpecError
from . import lockstep
from .lockstep import STATUS_BODY, STATUS_FALL, STATUS_NETWORK, LockstepArgs
from .recording import Recording
from .state import LoopState, LoopWiring

__all__ = ["PythonStepper", "DelayedStepper", "CompiledStepper", "make_stepper"]


class PythonStepper:
    """Network and plant stepped from Python (no sensor delays)."""

    def __init__(self, wiring: LoopWiring):
        self.wiring = wiring

    def step(self, state: LoopState, n: int, rec: Recording | None = None) -> tuple[int, bool]:
        """``n`` physics steps of ``state`` (recording into ``rec`` if given); returns (steps done,
        fallen)."""
        if rec is None:
            self._advance(state, n)
            return n, False
        plant, done = self.wiring.plant, 0
        while done < n:
            k = min(rec.every - rec.steps % rec.every, n - done)
            self._advance(state, k)
            done += k
            rec.steps += k
            if rec.steps % rec.every == 0 and rec.rows < rec.capacity:
                state.read_sensors(plant)  # the next step uses this read-out
                rec.add(state.t_ms / 1000.0, state.out, state.sens)
                if rec.z_idx >= 0 and state.sens[rec.z_idx] < rec.floor:
                    return done, True
        return done, False

    def _advance(self, state: LoopState, n: int) -> None:
        w = self.wiring
        plant, cn = w.plant, w.cn
        couple = cn.kernels.couple_step
        FB, IB, meta, tab_t, tab_v = cn.net_args
        ext, work, status = state.ext, state.work, state.status
        sens, cidx, scale = state.sens, w.cidx, w.scale
        u = plant.excitation  # the plant's excitation buffer, filled in place
        read, pstep = plant.read_sensors, plant.step
        Y, h, nsub, m, dt_ms = state.Y, w.h, w.substeps, w.method, w.dt_ms
        fresh = state.take_fresh(plant)
        for _ in range(n):
            if not fresh:
                read(sens)
            fresh = False
            if couple(
                Y, state.t_ms, h, nsub, m, FB, IB, meta, tab_t, tab_v, ext, work, status, sens, cidx, scale, u
            ):
                state.raise_nonfinite(cn)
            state.t_ms += dt_ms
            pstep()
        state.k += n


class DelayedStepper(PythonStepper):
    """The Python step with per-sensor delays (ring buffer of whole physics steps)."""

    def _advance(self, state: LoopState, n: int) -> None:
        w = self.wiring
        plant, cn, ext, idx, scale = w.plant, w.cn, state.ext, w.sensor_idx, w.scale
        adv, outs, args = cn.kernels.advance, cn.kernels.outputs_member, cn.net_args
        mn = w.mn_index
        driven = mn >= 0
        L = w.max_delay + 1
        cols = np.arange(len(idx))
        ring, sens, out, u = state.ring, state.sens, state.out, state.u
        fresh = state.take_fresh(plant)
        for _ in range(n):
            if not fresh:
                plant.read_sensors(sens)
            fresh = False
            ring[state.k % L] = sens[idx] * scale
            ext[0, : len(idx)] = ring[(state.k - w.delay) % L, cols]
            if adv(state.Y, state.t_ms, w.h, w.substeps, w.method, *args, ext, state.work, state.status):
                state.raise_nonfinite(cn)
            state.t_ms += w.dt_ms
            outs(state.t_ms, state.Y[0], 0, args[0], args[1], args[2], out)
            u[driven] = out[mn[driven]]
            plant.set_excitation(u)
            plant.step()
            state.k += 1


class CompiledStepper:
    """``n`` physics steps in one call of the generated lock-step (recording inside it)."""

    def __init__(self, wiring: LoopWiring, function):
        self.wiring = wiring
        self.lockstep_args = LockstepArgs(function, wiring)

    def step(self, state: LoopState, n: int, rec: Recording | None = None) -> tuple[int, bool]:
        """``n`` physics steps of ``state`` (recording into ``rec`` if given); returns (steps done,
        fallen)."""
        plant, args = self.wiring.plant, self.lockstep_args
        body = plant.lockstep_binding()
        done = args.call(state, body, int(n), rec)
        state.t_ms = args.t_ms()
        state.k += done
        if args.fresh():
            state.sens_fresh = plant.time  # the next step uses this read-out
        if rec is not None:
            rec.rows = args.rows()
            rec.steps += done
        status = args.code()
        body.settle(
            args.released(), args.failed_force_sum() if status == STATUS_BODY else None
        )  # raises on a body failure
        if status == STATUS_NETWORK:
            state.raise_nonfinite(self.wiring.cn)
        return done, status == STATUS_FALL


def make_stepper(wiring: LoopWiring, compiled: bool | None):
    """The stepper for ``wiring``: compiled whenever possible unless ``compiled`` is False (True:
    required, a :class:`SpecError` saying why it is impossible); else delayed or plain Python."""
    if compiled is not False:
        why = None
        if not hasattr(wiring.plant, "lockstep_binding"):
            why = f"the plant is a {type(wiring.plant).__name__}, not the cat (FastCat)"
        elif not lockstep.available():
            why = "numba or a loadable libmujoco is missing"
        if why is None:
            return CompiledStepper(wiring, lockstep.load_lockstep(wiring.cn.kernels))
        if compiled:
            raise SpecError(f"the compiled closed loop is not available: {why}")
    return DelayedStepper(wiring) if wiring.max_delay > 0 else PythonStepper(wiring)
