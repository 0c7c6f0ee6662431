"""The closed loop's physics steps as one compiled function: network, muscles, sensors, MuJoCo.

:class:`~neurodsl.couple.loop.ClosedLoop` can run a physics step as a sequence of calls from Python
(sensor read-out, the network's ``couple_step``, the muscle kernel, ``mj_step2``/``mj_step1``):
each call is compiled, but crossing from Python into compiled code costs 1-4 µs per call with
this many array arguments — as much as the network's own arithmetic.  This module generates one
numba function that runs *n* physics steps of the same sequence without returning to Python.  It
composes the two layers' kernels, it does not reimplement them:

* the shared network kernels (``couple_step``, ``advance``, ``outputs_member`` from
  :mod:`neurodsl.compile.kernels`, which call each network's own functions through the addresses in
  its packed buffer: the lock-step does not depend on the network and is compiled once per
  installation, like them — :mod:`neurodsl.couple.precompile`),
* the body's kernels (:func:`neurodsl.body.core.fill_sensors`,
  :func:`neurodsl.body.muscles.muscle_step`) and MuJoCo's C step (:mod:`neurodsl.body.mjcapi`),

so the trajectory is the Python path's, bit for bit (``tests/couple/test_lockstep.py``).  The function
stops early, with a status code, at the first non-finite network state, the first new MuJoCo
warning, a non-finite muscle force or a fall below an absolute torso height; the caller then
raises the same located errors as the Python path.

The function's source is a real file, :data:`TEMPLATE` (``couple/kernels/lockstep.py``).  Its
arguments are packed the way :mod:`neurodsl.compile.abi` packs a network's: the scalars by slot in
two arrays, ``LI`` (int64, :data:`INT_SLOTS`) and ``LF`` (float64, :data:`FLOAT_SLOTS`), which the
template names ``INT.<name>`` / ``FLOAT.<name>`` and the generator writes as integer literals; the
arrays follow one by one (:data:`ARRAYS`).  :class:`LockstepArgs` packs them — the loop's state
(:class:`~neurodsl.couple.state.LoopState`), its wiring, the body's
:class:`~neurodsl.body.plant.LockstepBinding` and the recording — for
:class:`~neurodsl.couple.steppers.CompiledStepper`, and reads back what the call wrote.  The
generated source is written next to the shared kernels (:func:`neurodsl.compile.loader.shared_dir`)
and cached by numba like them; its file name hashes its text (the shared module's name, the source
of every kernel it calls, the slots), so a change to any of them compiles a new one.
"""

from __future__ import annotations

import hashlib
import inspect
import re
from pathlib import Path
from types import MappingProxyType, SimpleNamespace

import numpy as np

from ..body import muscles
from ..body.muscles import HAVE_NUMBA
from ..compile import fastmath
from ..compile.loader import KERNEL_VERSION, load_kernels

__all__ = [
    "ARRAYS",
    "FLOAT_SLOTS",
    "INT_SLOTS",
    "LockstepArgs",
    "available",
    "load_lockstep",
    "source",
    "STATUS_OK",
    "STATUS_NETWORK",
    "STATUS_BODY",
    "STATUS_FALL",
]

#: the generated function's status codes (``info[0]``)
STATUS_OK, STATUS_NETWORK, STATUS_BODY, STATUS_FALL = 0, 1, 2, 3

#: the template, a real .py file (lint-able, diff-able); see :func:`source`
TEMPLATE = Path(__file__).with_name("kernels") / "lockstep.py"

#: the int scalars, by slot of ``LI``: those of every call first (one slice write), then those a
#: binding fixes, then what the call writes back (``fresh`` and ``released`` are written back too)
INT_SLOTS = (
    *("n", "fresh", "k0", "warn_total", "released", "rec_every", "s0", "r0", "z_idx"),
    *("nsub", "method", "m_adr", "d_adr", "sadr", "nj", "nm", "nf", "act0", "eq_hold"),
    *("code", "rows"),
)
#: the float scalars, by slot of ``LF``: every call's, the binding's, then what is written back
#: (``t_ms`` is written back too)
FLOAT_SLOTS = (
    "t_ms",
    "t_phys",
    "fall_height",
    "dt_ms",
    "h",
    "alpha_up",
    "alpha_down",
    "release_time",
    "dt_s",
    "fsum",
)
#: the array arguments after ``LI`` and ``LF``, in the template's order
ARRAYS = (
    *("Y", "FB", "IB", "meta", "tab_t", "tab_v", "ext", "WK", "status"),  # the network's
    *("sens", "cidx", "scale", "u", "rbuf", "delay", "out", "mn"),  # the loop's
    *("sd", "inv_L", "tl", "tv", "ctrl", "bias", "act", "P", "C", "force", "warn", "eq_active"),  # the body's
    *("pop_idx", "rec_out", "rec_sens", "rec_t"),  # the recording's
)
_CALL_I = INT_SLOTS.index("nsub")  # LI[:_CALL_I] and LF[:_CALL_F] change with every call
_CALL_F = FLOAT_SLOTS.index("dt_ms")
#: slot name -> index, as the template spells them after ``INT.`` / ``FLOAT.``
SLOTS = MappingProxyType(
    {"INT": {n: i for i, n in enumerate(INT_SLOTS)}, "FLOAT": {n: i for i, n in enumerate(FLOAT_SLOTS)}}
)
INT = SimpleNamespace(**SLOTS["INT"])
FLOAT = SimpleNamespace(**SLOTS["FLOAT"])
_SLOT = re.compile(r"(?<=\[)(INT|FLOAT)\.([A-Za-z_]\w*)(?=\])")

_MODULES: dict[str, object] = {}


def available() -> bool:
    """True when the compiled path can run here (numba and a loadable libmujoco)."""
    from ..body.mjcapi import AVAILABLE

    return bool(AVAILABLE and HAVE_NUMBA)


def _stamp() -> str:
    """A hash of the source of every kernel the generated function calls besides the network's."""
    from ..body import core, mjcapi

    src = "".join(
        [
            inspect.getsource(core._fill_sensors_py),
            inspect.getsource(muscles._muscle_step_py),
            inspect.getsource(fastmath),
            inspect.getsource(mjcapi),
            KERNEL_VERSION,
        ]
    )
    return hashlib.sha1(src.encode()).hexdigest()[:16]


def source(netmod: str) -> str:
    """The generated module's text for the network kernel module ``netmod``: :data:`TEMPLATE`
    without its leading comment lines, with the module name, the kernel stamp and the slots
    (``LI[INT.n]`` → ``LI[0]``) filled in."""
    lines = TEMPLATE.read_text().splitlines(keepends=True)
    while lines and lines[0].startswith("#"):
        lines.pop(0)
    text = "".join(lines).replace("NETWORK_KERNELS", netmod).replace("KERNEL_STAMP", _stamp())

    def literal(m: re.Match) -> str:
        try:
            return str(SLOTS[m[1]][m[2]])
        except KeyError:
            raise ValueError(f"lockstep template: unknown slot {m[0]}") from None

    return _SLOT.sub(literal, text)


def load_lockstep(kernels):
    """The generated lock-step function over the shared kernel module ``kernels`` (``cn.kernels``;
    loaded once per process, compiled once per installation)."""
    name = kernels.__name__
    if name not in _MODULES:
        _MODULES[name] = load_kernels(source(name)).lockstep
    return _MODULES[name]


_NO_REC = (
    np.zeros(0, dtype=np.int64),
    np.zeros((0, 0), np.float32),
    np.zeros((0, 0), np.float32),
    np.zeros(0),
)


class LockstepArgs:
    """The generated lock-step's arguments for one loop (see the module doc): :meth:`call` packs
    a loop state, the body's binding and a recording into them, calls, and returns the steps done;
    the rest of what the call wrote is read with :meth:`code`, :meth:`fresh`, …"""

    def __init__(self, function, wiring):
        self.function, self.wiring = function, wiring
        self.LI = np.zeros(len(INT_SLOTS), dtype=np.int64)
        self.LF = np.zeros(len(FLOAT_SLOTS))
        self._binding = None
        self._arrays: tuple = ()

    def _bind(self, state, body) -> None:
        """What stays fixed while the body's binding and the loop's buffers do."""
        w, LI, LF = self.wiring, self.LI, self.LF
        for name, v in (
            ("nsub", w.substeps),
            ("method", w.method),
            ("m_adr", body.model_address),
            ("d_adr", body.data_address),
            ("sadr", body.sensor_adr),
            ("nj", body.n_joints),
            ("nm", body.n_muscles),
            ("nf", body.n_feet),
            ("act0", body.act0),
            ("eq_hold", body.eq_hold),
        ):
            LI[INT_SLOTS.index(name)] = v
        for name, v in (
            ("dt_ms", w.dt_ms),
            ("h", w.h),
            ("alpha_up", body.alpha_up),
            ("alpha_down", body.alpha_down),
            ("release_time", body.release_time),
            ("dt_s", body.dt),
        ):
            LF[FLOAT_SLOTS.index(name)] = v
        self._loop_arrays = (
            state.ext,
            state.work,
            state.status,
            state.sens,
            w.cidx,
            w.scale,
            body.excitation,
            state.ring,
            w.delay,
            state.out,
            w.mn_index,
        )
        self._body_arrays = (
            body.sensordata,
            body.inv_L_opt,
            body.ten_length,
            body.ten_velocity,
            body.ctrl,
            body.bias,
            body.activation,
            body.params,
            body.constants,
            body.force,
            body.warnings,
            body.eq_active,
        )
        self._binding, self._state = body, state

    def call(self, state, body, n: int, rec=None) -> int:
        """``n`` physics steps of ``state`` on ``body`` (recording into ``rec`` if given)."""
        if body is not self._binding or state is not self._state:
            self._bind(state, body)
        warn_total, released, t_phys = body.live()
        fresh = state.take_fresh(self.wiring.plant)
        LI, LF = self.LI, self.LF
        if rec is None:
            LI[:_CALL_I] = (n, fresh, state.k, warn_total, released, 0, 0, 0, -1)
            LF[:_CALL_F] = (state.t_ms, t_phys, 0.0)
            recording = _NO_REC
        else:
            LI[:_CALL_I] = (
                n,
                fresh,
                state.k,
                warn_total,
                released,
                rec.every,
                rec.steps,
                rec.rows,
                rec.z_idx,
            )
            LF[:_CALL_F] = (state.t_ms, t_phys, rec.floor)
            recording = (rec.pop_idx, rec.outputs, rec.sensors, rec.t)
        ext, work, status, sens, cidx, scale, u, ring, delay, out, mn = self._loop_arrays
        FB, IB, meta, tab_t, tab_v = self.wiring.cn.net_args  # the tables now: the noise may replace them
        return int(
            self.function(
                LI, LF, state.Y, FB, IB, meta, tab_t, tab_v, ext, work, status,
                sens, cidx, scale, u, ring, delay, out, mn, *self._body_arrays, *recording,
            )
        )  # fmt: skip

    def code(self) -> int:
        """How the last call ended: :data:`STATUS_OK`, ``_NETWORK``, ``_BODY`` or ``_FALL``."""
        return int(self.LI[INT.code])

    def released(self) -> bool:
        return bool(self.LI[INT.released])

    def fresh(self) -> bool:
        """The sensors were read at the state the call left."""
        return bool(self.LI[INT.fresh])

    def rows(self) -> int:
        return int(self.LI[INT.rows])

    def t_ms(self) -> float:
        return float(self.LF[FLOAT.t_ms])

    def failed_force_sum(self) -> float:
        return float(self.LF[FLOAT.fsum])
