"""Network ↔ muscles ↔ physics in lock-step: the closed loop (hot path of every GA evaluation).

One physics step of ``dt`` (1 ms) does, in this order::

    ext  ← sensors (scaled to canonical units, delayed per pathway)        # body → network
    y    ← network advanced by ``substeps`` integrator steps of dt/substeps
    u    ← outputs of the motoneuron populations named in the spec's ``motors``
    body ← set_excitation(u); one physics step                             # network → body

Feedback inputs bind by name to the body's sensors (``LH.BFA.lnorm``, ``LH.foot.load``...); a
misspelt name is reported at the spec's file and line.  Delays declared on a pathway are ring
buffers of whole physics steps.  The neural/physics step ratio must be a whole number ≥ 1.

:class:`ClosedLoop` owns the loop: it builds the binding (:mod:`neurodsl.couple.binding`), picks a
stepper (:mod:`neurodsl.couple.steppers`: compiled, delayed or plain Python; the same trajectory)
and runs it.  :meth:`ClosedLoop.record` is the one recording loop (rows every ``every`` steps,
frames, progress, a :class:`~neurodsl.body.fall.FallCriterion`, a caller's stop test), used by
:meth:`ClosedLoop.run` and by the tuner (:func:`neurodsl.tune.evaluate.run_loop_terms`).  The
plant is anything that implements :class:`~neurodsl.body.plant.Plant`.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from ..body.fall import FallCriterion
from ..compile.noise import NoiseStream, check_noise_method
from ..compile.variables import closure, reached_variables
from ..core import integrators
from ..core.errors import SpecError
from ..core.progress import Progress
from ..integrate.results import LoopResult, package_versions, resolved_spec
from ..lang.expr import free_symbols
from .binding import BodyParams, bind_io
from .hooks import ScheduleHook, run_hooks
from .parts import compiled_network, make_plant, neural_substeps, variable_values
from .recording import FallWatch, Recording
from .state import LoopState, LoopWiring
from .steppers import CompiledStepper, make_stepper

__all__ = ["ClosedLoop", "LoopResult"]


class ClosedLoop:
    """A compiled network bound to a plant (by default the cat in a task).

    ``ClosedLoop(network, task="suspended", body=None, method=None, substeps=None, variables=None,
    **task_params)``; method and substeps default to the spec's ``simulation`` section.  ``network``
    is a path, a :class:`ResolvedNetwork` or a :class:`CompiledNetwork`; ``body`` a body spec path
    (default: the network's ``body.spec``, else ``bodies/cat.yaml``) or a plant object
    (:class:`~neurodsl.body.plant.Plant`, e.g. :class:`~neurodsl.body.limb.MarkinLimb`).

    ``variables``: values of named variables, a mapping or a variable file such as
    ``networks/habu2019_cat.bound.yaml``.

    ``compiled``: run the physics steps of the cat in one compiled function
    (:mod:`neurodsl.couple.lockstep`; the same trajectory, 2-3x faster).  ``None`` (default): whenever
    possible, i.e. for a plant that publishes a lock-step binding (the cat,
    :class:`~neurodsl.body.fastcat.FastCat`) with numba and a loadable ``libmujoco``; ``False``: the
    step-by-step Python path; ``True``: required (error if impossible).
    """

    def __init__(
        self,
        network: Any,
        task: str = "suspended",
        body: Any = None,
        method: str | None = None,
        substeps: int | None = None,
        variables: Mapping[str, float] | str | Path | None = None,
        neural_dt_ms: float | None = None,
        compiled: bool | None = None,
        **task_params,
    ):
        given = variable_values(variables)
        self.overrides = dict(given or {})  # the values given, before the spec's expressions
        self.cn = compiled_network(network, None if given is None else self.overrides, method)
        net = self.cn.net
        method = method or net.simulation.method
        if self.cn.batch != 1:
            raise SpecError("the closed loop runs one parameter set at a time (batch of 1)")
        self.method = integrators.get(method).id  # fixed-step only: the body steps at a fixed rate

        problem = check_noise_method(method, self.cn.noise)
        if problem is not None:
            raise SpecError(problem)
        self.method_name = method
        self.plant = make_plant(body, task, net, task_params)
        self.body_params = BodyParams(net, self.plant)
        self.body_params.apply(self.cn.variables[0])
        self.task_name = task
        self.task_params = dict(task_params)
        dt_ms = self.plant.dt * 1000.0
        substeps = neural_substeps(
            net.simulation.substeps if substeps is None else substeps, dt_ms, neural_dt_ms
        )
        mn_index, sensors = bind_io(net, self.cn, self.plant, dt_ms)
        self.undriven = [m for m, k in zip(self.plant.muscle_names, mn_index) if k < 0]
        self.wiring = LoopWiring(
            cn=self.cn,
            plant=self.plant,
            method=self.method,
            h=dt_ms / substeps,
            substeps=substeps,
            dt_ms=dt_ms,
            sensor_idx=sensors.index,
            scale=sensors.scale,
            delay=sensors.delay,
            mn_index=mn_index,
            cidx=np.concatenate([np.asarray(sensors.index, dtype=np.int64), mn_index]).astype(np.int64),
        )
        self.state = LoopState.allocate(self.wiring)
        self._noise = None
        self._stepper = make_stepper(self.wiring, compiled)
        self.reset()

    # the wiring and the state, by the names the loop has always had
    @property
    def cat(self):
        """The plant (deprecated name: use :attr:`plant`)."""
        warnings.warn("ClosedLoop.cat is now ClosedLoop.plant", DeprecationWarning, stacklevel=2)
        return self.plant

    @property
    def dt_ms(self) -> float:
        return self.wiring.dt_ms

    @property
    def substeps(self) -> int:
        return self.wiring.substeps

    @property
    def h(self) -> float:
        return self.wiring.h

    @property
    def max_delay(self) -> int:
        return self.wiring.max_delay

    @property
    def Y(self) -> np.ndarray:
        """The network state, shape (1, n_state) (the loop's :class:`~.state.LoopState`)."""
        return self.state.Y

    @property
    def t_ms(self) -> float:
        return self.state.t_ms

    @property
    def ext(self) -> np.ndarray:
        return self.state.ext

    @property
    def compiled(self) -> bool:
        """True when physics steps run in one compiled function (:mod:`neurodsl.couple.lockstep`)."""
        return isinstance(self._stepper, CompiledStepper)

    def set_variables(self, values: Mapping[str, float] | str | Path | None) -> None:
        """New values of named variables for network and body (no recompilation); ``values`` is a
        mapping or a variable file (:func:`neurodsl.lang.varfile.load_variables`)."""
        self.overrides = dict(variable_values(values) or {})
        self.cn.set_variables(self.overrides)
        self.body_params.apply(self.cn.variables[0])

    def unreached(self, names) -> dict[str, str]:
        """Of ``names``, the variables that change nothing in this loop (network or body), each
        with the reason: a variable that no value uses, or whose only uses are muscle parameters
        that later, more specific ``body.muscles`` entries overwrite for every muscle."""
        reached = reached_variables(self.cn)
        for e in self.body_params.used_expressions():
            reached |= {s for s in free_symbols(e) if s in self.cn.net.variables}
        reached = closure(self.cn.net, reached)
        out = {}
        for n in names:
            if n in reached or n not in self.cn.net.variables:
                continue
            entries = self.body_params.entries
            shadows = [
                (entries[i], [entries[j] for j in js])
                for i, js in self.body_params.shadowed()
                if n in free_symbols(entries[i].expr)
            ]
            if shadows:
                b, over = shadows[0]
                names_over = sorted({s for o in over for s in free_symbols(o.expr)} - {n})
                out[n] = (
                    f"'{n}' reaches nothing: body.muscles['{b.pattern}'].{b.param} is overwritten for every "
                    "muscle by "
                    + ", ".join(f"'{o.pattern}'" for o in over[:4])
                    + (" …" if len(over) > 4 else "")
                    + (
                        f" (set {', '.join(names_over[:6])}{' …' if len(names_over) > 6 else ''} instead)"
                        if names_over
                        else ""
                    )
                )
            else:
                out[n] = (
                    f"'{n}' reaches nothing: no parameter, weight, drive or muscle value of the network "
                    "uses it"
                )
        return out

    # ------------------------------------------------------------------------------ running
    def reset(
        self,
        seed: int | None = None,
        posture: Mapping[str, float] | None = None,
        noise: float = 0.0,
        neural_noise_mV: float = 0.0,
    ) -> None:
        """Back to t = 0: body at the task's start (optionally perturbed), network at its initial state."""
        self.plant.reset(seed=seed, posture=dict(posture) if posture else None, noise=noise)
        st = self.state
        st.Y = self.cn.initial_state()
        if neural_noise_mV:
            rng = np.random.default_rng(None if seed is None else seed + 1)
            for i, name in enumerate(self.cn.state_names):
                if name.endswith(".V"):
                    st.Y[0, i] += rng.normal(0.0, neural_noise_mV)
        st.t_ms = 0.0
        st.ring[:] = 0.0
        st.k = 0
        self._noise = None
        if self.cn.noise:  # the network's noise currents, sampled ahead as the run goes (compile.noise)
            self._noise = NoiseStream(self.cn, 0 if seed is None else seed, self.dt_ms, self.h)
        st.read_sensors(self.plant)

    def step(self, n: int = 1) -> None:
        """``n`` lock-step physics steps (sensors are read at the start of each)."""
        self._noise_until(n)
        self._stepper.step(self.state, n)

    def _noise_until(self, n: int) -> None:
        """The noise currents sampled for the next ``n`` steps."""
        if self._noise is not None:
            self._noise.ensure(self.state.t_ms + n * self.dt_ms)

    def current_outputs(self, out: np.ndarray | None = None) -> np.ndarray:
        """The output of every population at the current state (index ``self.cn.index[name]``), as
        :meth:`run` records them; into ``out`` if given, else a fresh array."""
        if out is None:
            out = np.empty_like(self.state.out)
        FB, IB, meta = self.cn.net_args[:3]
        self.cn.kernels.outputs_member(self.state.t_ms, self.state.Y[0], 0, FB, IB, meta, out)
        return out

    def record(
        self,
        n_steps: int,
        every: int = 1,
        *,
        pops: list[str] | None = None,
        dtype=np.float32,
        fall: FallCriterion | None = None,
        check_every: int = 1,
        until: Callable[[Recording], bool] | None = None,
        frame: Callable | None = None,
        frame_every: int = 33,
        progress: Callable[[int], None] | None = None,
        hooks: list | None = None,
    ) -> Recording:
        """``n_steps`` physics steps from the current state, recorded: the one recording loop.

        A row (time, outputs of ``pops`` — default every population —, all sensors, as ``dtype``)
        at the start and after every ``every`` steps.  Stops at a fall by ``fall`` (an absolute
        floor: tested at every row; any other criterion: every ``check_every`` rows, as is
        ``until(recording)``, a caller's stop test).  ``frame(plant.data)`` is called every
        ``frame_every`` steps, ``progress(steps done)`` after every chunk of steps, and each of
        ``hooks`` (:mod:`neurodsl.couple.hooks`) at the steps it asks for.
        """
        pops = list(self.cn.net.populations) if pops is None else list(pops)
        st, plant = self.state, self.plant
        rec = Recording.allocate(n_steps, every, [self.cn.index[p] for p in pops], plant.n_sensors, dtype)
        st.read_sensors(plant)
        rec.add(st.t_ms / 1000.0, self.current_outputs(st.out), st.sens)
        watch = None if fall is None else FallWatch(fall, list(plant.sensor_names))
        if watch is not None:
            watch.arm(rec)
        checking = until is not None or (watch is not None and not watch.in_loop)
        chunk = frame_every if frame is not None else max(every, 200 // every * every)
        hooks = list(hooks or [])
        run_hooks(self, hooks, 0)
        done = 0
        while done < n_steps:
            k = min(n_steps - done, chunk - done % chunk)
            if checking:  # end the chunk where the row count reaches a multiple of check_every
                k = min(k, (check_every - rec.rows % check_every) * every - done % every)
            for h in hooks:
                stop = h.next_stop(done + 1)
                if stop is not None:
                    k = min(k, stop - done)
            self._noise_until(k)
            n_done, fallen = self._stepper.step(st, k, rec)
            done += n_done
            run_hooks(self, hooks, done)
            if frame is not None and done % frame_every == 0:
                frame(plant.data)
            if progress is not None:
                progress(done)
            if fallen:
                rec.fallen = True
                break
            if checking and rec.rows % check_every == 0:
                if watch is not None and not watch.in_loop and watch.fallen(rec):
                    rec.fallen = True
                    break
                if until is not None and until(rec):
                    rec.stopped = True
                    break
        return rec

    def run(
        self,
        duration_s: float,
        record_every: int = 1,
        progress: bool = False,
        stop_on_fall: bool = False,
        fall_height: float | None = None,
        frame: Any = None,
        frame_every: int = 33,
        fall: FallCriterion | None = None,
        schedules: list | None = None,
        schedule_every: int = 10,
        hooks: list | None = None,
        dtype=np.float32,
    ) -> LoopResult:
        """Run ``duration_s`` seconds from the current state; record every ``record_every`` steps.

        Stops at a fall by ``fall`` (checked at every recorded step), or, with ``stop_on_fall``, when
        the torso is below ``fall_height`` (m).  ``frame(data)`` (e.g. a video recorder's ``frame``)
        is called every ``frame_every`` steps.  ``schedules``
        (:class:`~neurodsl.lang.schedule.Schedule`) make variables follow functions of time, set
        every ``schedule_every`` physics steps (:class:`~neurodsl.couple.hooks.ScheduleHook`); the
        applied values are recorded in the traces and ``run.json``.  ``hooks``: more
        :mod:`neurodsl.couple.hooks`, whose reports go into ``run.json``.  ``dtype``: of the recorded
        outputs and sensors (``np.float64``: what a replay needs to reproduce the run bit for bit).
        """
        hooks = list(hooks or [])
        sched = ScheduleHook(self, schedules, schedule_every) if schedules else None
        if sched is not None:
            hooks.append(sched)
        if frame is not None:
            record_every = math.gcd(record_every, frame_every)
        if fall is None and stop_on_fall and fall_height is not None:
            fall = FallCriterion.below(fall_height)
        nsteps = int(round(duration_s * 1000.0 / self.dt_ms))
        wall0 = _time.perf_counter()
        with Progress(("description", "bar", "time", "remaining"), transient=True, enabled=progress) as bar:
            bar.task("run", nsteps, description=self.task_name, t=0.0)
            rec = self.record(
                nsteps,
                record_every,
                fall=fall,
                frame=frame,
                frame_every=frame_every,
                progress=(lambda done: bar.step("run", done, t=self.t_ms / 1000.0)) if progress else None,
                hooks=hooks,
                dtype=dtype,
            )
        meta = self._meta(rec.steps, _time.perf_counter() - wall0, rec.fallen)
        for h in hooks:
            meta.update(h.report())
        r = rec.rows
        res = LoopResult(
            rec.t[:r],
            list(self.cn.net.populations),
            rec.outputs[:r],
            list(self.plant.sensor_names),
            rec.sensors[:r],
            meta,
        )
        if sched is not None:
            res.extras["scheduled"] = sched.value_at(res.t)
            res.extras["scheduled_names"] = np.array([s.variable for s in sched.schedules])
        return res

    def _meta(self, steps: int, wall: float, fallen: bool) -> dict:
        """run.json of a run of ``steps`` physics steps that took ``wall`` seconds."""
        duration = steps * self.dt_ms / 1000.0
        return {
            "kind": "closed_loop",
            "spec": str(self.cn.net.file),
            "network": self.cn.net.name,
            "task": self.task_name,
            "task_params": self.task_params,
            "body": str(self.plant.name),
            "body_mass_kg": self.plant.mass,
            "muscles": list(self.plant.muscle_names),
            "duration_s": duration,
            "physics_dt_ms": self.dt_ms,
            "method": self.method_name,
            "substeps": self.substeps,
            "wall_time_s": wall,
            "real_time_factor": duration / wall if wall > 0 else None,
            "stopped_on_fall": fallen,
            "variables": self.cn.variables[0],
            "undriven_muscles": self.undriven,
            "resolved_spec": resolved_spec(self.cn.net, self.cn.variables[0]),
            "versions": package_versions(),
            "created": _time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            **({"noise": self.cn.noise_record(self._noise.seed)} if self._noise is not None else {}),
        }
