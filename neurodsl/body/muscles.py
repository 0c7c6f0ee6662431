r"""Vectorised Brown-type muscle model for all muscles of a body (24 for the cat).

Equations (Brown, Scott & Loeb 1996 forms, as reconstructed for Habu et al. 2019 eqs (1)–(4) in
``equations.md`` §4.5; feline-soleus constants by default, all in the body spec's ``muscle_model``)::

    l  = L / L_opt                       normalised length (L: spatial-tendon path length, m)
    v  = (dL/dt) / L_opt                 normalised velocity, L_opt/s (+ lengthening)

    (1) F   = F_max · [ λ · a · F_L(l) · F_V(v, l) + F_P(l) ]          tension, N (≥ 0)
    (2) F_L = exp( −| (l^β − 1) / ω |^ρ )                              F_L(1) = 1 is the peak
    (3) F_V = (V_max − v) / (V_max + (c_v0 + c_v1·l̃)·v)                 v ≤ 0 (shortening), v ≥ V_max
            = (b_v − (a_v0 + a_v1·l̃ + a_v2·l̃²)·v) / (b_v + v)           v > 0 (lengthening)
        with l̃ = clip(l, 0.8, 1.2): outside that band Brown's velocity surfaces are fitted to no data
        (and the shortening denominator could cross zero); F_V(0) = 1 on both branches, F_V ≥ 0.
    (4) F_P = k_stiff · ln(1 + exp((l − l_eq) / k1))

``(4)`` is Habu's adjustable passive element (Brown's PE1 with ``k_stiff`` in place of c1·k1 and
``l_eq`` in place of L_r1): ``k_stiff`` sets its stiffness (slope k_stiff/k1 in F_max per unit of
l above ``l_eq``), ``l_eq`` is its equilibrium length (in L_opt), ``k1`` the width of the knee.
Well below ``l_eq`` F_P vanishes (< 1e-3·k_stiff more than 7·k1 below), above it
F_P ≈ k_stiff·(l − l_eq)/k1.

Activation ``a`` follows the excitation ``u`` (motoneuron output, clipped to [0, 1]) either
instantaneously (``tau_act = tau_deact = 0``, as in Markin 2010 and Habu) or through first-order
dynamics, integrated exactly over each physics step::

    da/dt = (u − a) / τ,    τ = tau_act if u > a else tau_deact

The force is applied through an actuator on the muscle's spatial tendon (a negative tendon force
pulls).  Its force–velocity damping dF/dv is handed to MuJoCo as the actuator's velocity bias, so
the implicit integrators (``implicitfast``, the default) treat it implicitly: actuator force
``= ctrl + bias2·v`` with ``bias2 = −dF/dv`` and ``ctrl = −F + (dF/dv)·v`` equals −F at the step's
start velocity.  The hot path is one compiled kernel
(:func:`muscle_step`) when numba is available, plain numpy otherwise.
"""

from __future__ import annotations

import fnmatch
import math

import numpy as np

from ..core.errors import SpecError, did_you_mean
from .sensors import _locate
from .spec import BodySpec

__all__ = [
    "MuscleModel",
    "force_length",
    "force_velocity",
    "passive_force",
    "muscle_step",
    "HAVE_NUMBA",
    "CONSTANT_NAMES",
    "PARAMETER_NAMES",
    "NETWORK_PARAMETERS",
    "NETWORK_CONSTANTS",
]

try:  # numba is a declared dependency; keep a numpy fallback for exotic platforms
    import numba

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    numba = None
    HAVE_NUMBA = False

#: the model constants shared by all muscles, in the order of the kernel's vector ``C``
CONSTANT_NAMES = ("beta", "omega", "rho", "V_max", "c_v0", "c_v1", "b_v", "a_v0", "a_v1", "a_v2", "k1")
#: the per-muscle parameters, in the order of the rows of ``P`` (row 1 holds 1/L_opt, not L_opt)
PARAMETER_NAMES = ("F_max", "L_opt", "k_stiff", "l_eq", "lambda")
#: the parameters a network spec may set from its variables (``body.muscles``, the Literal of
#: ``neurodsl.lang.schema.BodyBindingSpec``, held equal by ``tests/body/test_muscles.py``): all but
#: ``L_opt``, which is the body's geometry (it scales the sensors' ``lnorm`` too)
NETWORK_PARAMETERS = tuple(n for n in PARAMETER_NAMES if n != "L_opt")
#: the muscle model constants a network spec may set (``body.muscle_model``)
NETWORK_CONSTANTS = ("k1",)
_ROW_OF = {**{name: i for i, name in enumerate(PARAMETER_NAMES)}, "lam": PARAMETER_NAMES.index("lambda")}
# the rows of P and the entries of C by name (module constants: the numba kernel reads them as literals)
_F_MAX, _INV_L_OPT, _K_STIFF, _L_EQ, _LAMBDA = (_ROW_OF[n] for n in PARAMETER_NAMES)
_BETA, _OMEGA, _RHO, _V_MAX, _C_V0, _C_V1, _B_V, _A_V0, _A_V1, _A_V2, _K1 = range(len(CONSTANT_NAMES))


# ----------------------------------------------------------------------------- reference (numpy)
def force_length(lnorm, beta=2.30, omega=1.26, rho=1.62):
    """F_L(l) = exp(−|(l^β − 1)/ω|^ρ); l = L/L_opt (array-like)."""
    lnorm = np.maximum(np.asarray(lnorm, dtype=float), 1e-9)
    return np.exp(-(np.abs((lnorm**beta - 1.0) / omega) ** rho))


def force_velocity(
    v, lnorm=1.0, V_max=-7.39, c_v0=-3.21, c_v1=4.17, b_v=0.62, a_v0=-3.12, a_v1=4.21, a_v2=-2.67
):
    """Two-branch Brown F_V(v, l); v in L_opt/s, + lengthening (array-like)."""
    v = np.asarray(v, dtype=float)
    lt = np.clip(np.asarray(lnorm, dtype=float), 0.8, 1.2)
    vs = np.maximum(v, V_max)
    short = (V_max - vs) / (V_max + (c_v0 + c_v1 * lt) * vs)
    vl = np.maximum(v, 0.0)
    lng = (b_v - (a_v0 + a_v1 * lt + a_v2 * lt * lt) * vl) / (b_v + vl)
    return np.maximum(np.where(v <= 0.0, short, lng), 0.0)


def passive_force(lnorm, k_stiff, l_eq, k1=0.01):
    """F_P(l) = k_stiff·ln(1 + exp((l − l_eq)/k1)), in units of F_max (array-like)."""
    x = (np.asarray(lnorm, dtype=float) - l_eq) / k1
    return k_stiff * (np.maximum(x, 0.0) + np.log1p(np.exp(-np.abs(x))))


# ----------------------------------------------------------------------------- hot kernel
def _muscle_step_py(length, velocity, u, act, P, C, alpha_up, alpha_down, force, ctrl, bias, row0):
    """One physics step of all muscles, in place: activation update, force F, actuator inputs.
    Returns the sum of the forces (non-finite if any force is).

    Without ``bias`` rows (``bias.shape[0] == 0``): ``ctrl = −F``.  With them (the actuators'
    ``biasprm``, from row ``row0``): ``bias[row0 + i, 2] = −dF/dv`` and ``ctrl = −F + (dF/dv)·v``, so
    the actuator force ``ctrl + bias2·v`` is −F now and MuJoCo's implicit integrators treat the
    force–velocity damping implicitly (stable at 1 ms even for the light feet at full activation).
    """
    beta, omega, rho, V_max = C[_BETA], C[_OMEGA], C[_RHO], C[_V_MAX]
    c_v0, c_v1, b_v, a_v0, a_v1, a_v2, k1 = C[_C_V0], C[_C_V1], C[_B_V], C[_A_V0], C[_A_V1], C[_A_V2], C[_K1]
    total = 0.0
    for i in range(length.shape[0]):
        ui = u[i]
        if ui < 0.0:
            ui = 0.0
        elif ui > 1.0:
            ui = 1.0
        ai = act[i]
        if ui > ai:
            ai += alpha_up * (ui - ai)
        else:
            ai += alpha_down * (ui - ai)
        act[i] = ai
        inv_L = P[_INV_L_OPT, i]
        lnorm = length[i] * inv_L
        v = velocity[i] * inv_L
        lc = lnorm if lnorm > 1e-9 else 1e-9
        fl = math.exp(-(abs((lc**beta - 1.0) / omega) ** rho))
        lt = lnorm
        if lt < 0.8:
            lt = 0.8
        elif lt > 1.2:
            lt = 1.2
        if v <= 0.0:
            kv = c_v0 + c_v1 * lt
            if v > V_max:
                den = V_max + kv * v
                fv = (V_max - v) / den
                dfv = -V_max * (1.0 + kv) / (den * den)
            else:
                fv = 0.0
                dfv = 0.0
        else:
            cv = a_v0 + a_v1 * lt + a_v2 * lt * lt
            fv = (b_v - cv * v) / (b_v + v)
            dfv = -b_v * (1.0 + cv) / ((b_v + v) * (b_v + v))
        if fv < 0.0:
            fv = 0.0
            dfv = 0.0
        x = (lnorm - P[_L_EQ, i]) / k1
        if x > 0.0:
            sp = x + math.log1p(math.exp(-x))
        else:
            sp = math.log1p(math.exp(x))
        gain = P[_F_MAX, i] * P[_LAMBDA, i] * ai * fl
        f = gain * fv + P[_F_MAX, i] * P[_K_STIFF, i] * sp
        force[i] = f
        total += f
        if bias.shape[0] > 0:
            dfdv = gain * dfv * inv_L  # N per m/s, >= 0
            bias[row0 + i, 2] = -dfdv
            ctrl[i] = -f + dfdv * velocity[i]
        else:
            ctrl[i] = -f
    return total


_NO_BIAS = np.zeros((0, 10))

if HAVE_NUMBA:
    muscle_step = numba.njit(cache=True, fastmath=False, nogil=True)(_muscle_step_py)
else:  # pragma: no cover
    muscle_step = _muscle_step_py


class MuscleModel:
    """Parameters and state of all muscles of a body, in flat-vector order.

    ``step(length, velocity, ctrl)`` advances activation by one physics step from the current
    excitation ``u`` (set with :meth:`set_excitation`), computes the tension of every muscle into
    :attr:`force` and writes ``−force`` into ``ctrl`` (the tendon actuators' controls).
    """

    def __init__(self, spec: BodySpec, dt: float | None = None):
        self.spec = spec
        self.names = spec.muscle_names()
        n = len(self.names)
        self.n = n
        mm = spec.muscle_model
        self.C = np.array([getattr(mm, k) for k in CONSTANT_NAMES], dtype=float)
        P = np.zeros((len(PARAMETER_NAMES), n))
        for i, name in enumerate(self.names):
            m = spec.muscle(name)
            row = {
                "F_max": m.F_max,
                "L_opt": 1.0 / m.L_opt,
                "k_stiff": m.k_stiff,
                "l_eq": m.l_eq,
                "lambda": m.lam,
            }
            P[:, i] = [row[k] for k in PARAMETER_NAMES]
        self.P = P
        self.dt = float(dt if dt is not None else spec.physics.timestep_s)
        self.u = np.zeros(n)
        self.act = np.zeros(n)
        self.force = np.zeros(n)
        self._set_alphas()

    def _set_alphas(self) -> None:
        mm = self.spec.muscle_model
        ta, td = mm.tau_act * 1e-3, mm.tau_deact * 1e-3
        self.alpha_up = 1.0 if ta <= 0 else 1.0 - math.exp(-self.dt / ta)
        self.alpha_down = 1.0 if td <= 0 else 1.0 - math.exp(-self.dt / td)

    # parameters as named views (writable: changing them changes the model)
    @property
    def F_max(self) -> np.ndarray:
        return self.P[_F_MAX]

    @property
    def L_opt(self) -> np.ndarray:
        return 1.0 / self.P[_INV_L_OPT]

    @property
    def inv_L_opt(self) -> np.ndarray:
        """1/L_opt, the row of :attr:`P` the kernel reads (a view: the sensors' ``lnorm`` use it)."""
        return self.P[_INV_L_OPT]

    @property
    def k_stiff(self) -> np.ndarray:
        return self.P[_K_STIFF]

    @property
    def l_eq(self) -> np.ndarray:
        return self.P[_L_EQ]

    @property
    def lam(self) -> np.ndarray:
        return self.P[_LAMBDA]

    def constant(self, name: str) -> float:
        """The current value of one of :data:`CONSTANT_NAMES` (as :meth:`set_constant` left it)."""
        return float(self.C[CONSTANT_NAMES.index(name)])

    def index(self, names, where=None) -> np.ndarray:
        """Indices of muscle names (``"LH.IP"``) in the flat order; located did-you-mean errors
        (``where`` as in :func:`neurodsl.body.sensors.resolve_sensors`)."""
        pos = {n: i for i, n in enumerate(self.names)}
        names = list(names)
        diags, out = [], np.empty(len(names), dtype=np.intp)
        for k, n in enumerate(names):
            i = pos.get(n)
            if i is None:
                diags.append(
                    _locate(
                        where,
                        k,
                        n,
                        f"unknown muscle '{n}'"
                        + did_you_mean(n, self.names)
                        + " (muscles are <leg>.<name>, e.g. LH.IP)",
                    )
                )
                i = -1
            out[k] = i
        if diags:
            raise SpecError(diags)
        return out

    def match(self, pattern: str) -> np.ndarray:
        """Indices of the muscles whose flat name matches the shell pattern (``"*.IP"``, ``"LH.*"``);
        empty when none does."""
        return np.array(
            [i for i, n in enumerate(self.names) if fnmatch.fnmatchcase(n, pattern)], dtype=np.intp
        )

    def set_params(self, pattern: str, where=None, **values: float) -> np.ndarray:
        """Set ``F_max``, ``L_opt``, ``k_stiff``, ``l_eq`` or ``lambda`` (alias ``lam``) of every
        muscle whose name matches the shell pattern (``"*"``, ``"*.IP"``, ``"LH.*"``, ``"LH.IP"``);
        returns the indices.  A pattern matching nothing or an unknown parameter is a
        :class:`SpecError`.  Writes in place: the muscle kernel reads :attr:`P` itself."""
        idx = self.match(pattern)
        if idx.size == 0:
            raise SpecError(
                _locate(
                    where, 0, pattern, f"no muscle matches '{pattern}'" + did_you_mean(pattern, self.names)
                )
            )
        for key, val in values.items():
            row = _ROW_OF.get(key)
            if row is None:
                raise SpecError(
                    _locate(
                        where,
                        0,
                        key,
                        f"unknown muscle parameter '{key}'" + did_you_mean(key, list(PARAMETER_NAMES)),
                    )
                )
            self.P[row, idx] = 1.0 / float(val) if key == "L_opt" else float(val)
        return idx

    def set_constant(self, name: str, value: float) -> None:
        """Set one of :data:`CONSTANT_NAMES` (shared by all muscles), in place."""
        if name not in CONSTANT_NAMES:
            raise SpecError(
                f"unknown muscle model constant '{name}'" + did_you_mean(name, list(CONSTANT_NAMES))
            )
        self.C[CONSTANT_NAMES.index(name)] = float(value)

    def save_params(self) -> tuple[np.ndarray, np.ndarray]:
        """A copy of the parameters and constants, for :meth:`restore_params`."""
        return self.P.copy(), self.C.copy()

    def restore_params(self, saved: tuple[np.ndarray, np.ndarray]) -> None:
        """Back to parameters saved by :meth:`save_params` (in place: compiled loops hold the arrays)."""
        self.P[:] = saved[0]
        self.C[:] = saved[1]

    def reset(self, activation: float | np.ndarray = 0.0) -> None:
        self.act[:] = activation
        self.u[:] = activation
        self.force[:] = 0.0

    def set_excitation(self, u) -> None:
        self.u[:] = u

    def step(
        self,
        length: np.ndarray,
        velocity: np.ndarray,
        ctrl: np.ndarray,
        bias: np.ndarray | None = None,
        row0: int = 0,
    ) -> np.ndarray:
        """Advance activation, compute :attr:`force`; write ``ctrl`` (and the actuators' velocity
        bias ``bias[row0 + i, 2]`` when given: implicit force–velocity damping).  Returns the sum of
        the forces (a cheap finiteness check)."""
        return muscle_step(
            length,
            velocity,
            self.u,
            self.act,
            self.P,
            self.C,
            self.alpha_up,
            self.alpha_down,
            self.force,
            ctrl,
            _NO_BIAS if bias is None else bias,
            row0,
        )

    def forces(self, length, velocity, activation) -> np.ndarray:
        """Tension for given lengths (m), velocities (m/s) and activations, without state change;
        with the current parameters and constants (:attr:`P`, :attr:`C`), as the kernel reads them."""
        c = {name: float(x) for name, x in zip(CONSTANT_NAMES, self.C)}
        inv_L = self.P[_INV_L_OPT]
        lnorm = np.asarray(length) * inv_L
        v = np.asarray(velocity) * inv_L
        fl = force_length(lnorm, c["beta"], c["omega"], c["rho"])
        fv = force_velocity(
            v, lnorm, *(c[k] for k in ("V_max", "c_v0", "c_v1", "b_v", "a_v0", "a_v1", "a_v2"))
        )
        fp = passive_force(lnorm, self.k_stiff, self.l_eq, c["k1"])
        return self.F_max * (self.lam * np.clip(activation, 0, 1) * fl * fv + fp)
