"""The integrators of neurodsl: one registry, read by every layer that names a method.

The language checks ``simulation.method`` against it, :func:`neurodsl.simulate` and
:class:`neurodsl.ClosedLoop` dispatch on it, tuning specs validate ``task.method`` with it and the
command line builds its help from it.  The compiled kernels (``neurodsl/compile/kernels/steps.py``)
implement one step function per fixed-step method and dispatch on :attr:`Integrator.id`.

Fixed-step methods run inside the generated kernels (standalone and in lock-step with the body);
``solve_ivp:<scipy method>`` hands the right-hand side to :func:`scipy.integrate.solve_ivp`
(standalone only).
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import SpecError, did_you_mean

__all__ = [
    "Integrator",
    "INTEGRATORS",
    "FIXED_STEP",
    "SOLVE_IVP_PREFIX",
    "SOLVE_IVP_METHODS",
    "get",
    "check_method",
    "methods_help",
    "MAX_DURATION_S",
    "MAX_STEPS",
    "MAX_SUBSTEPS",
    "run_length_problem",
]

#: the longest run (simulated seconds): a day
MAX_DURATION_S = 86400.0
#: the most integration steps of one run (duration / dt x substeps): about a day of simulated time
#: at the shipped 1 ms x 4, hours of computing; more is a typo (a dt of 1e-9 ms), not a run
MAX_STEPS = 1e9
#: the most integrator steps per macro step
MAX_SUBSTEPS = 10_000


def run_length_problem(duration_ms: float, dt_ms: float, substeps: int = 1) -> str | None:
    """What is wrong with a run of ``duration_ms`` at ``dt_ms`` x ``substeps`` (too long, too many
    steps, a step longer than the run), or None."""
    if duration_ms > MAX_DURATION_S * 1000.0:
        return f"{duration_ms / 1000:g} s is more than the {MAX_DURATION_S:g} s a run may take"
    if not 1 <= substeps <= MAX_SUBSTEPS:
        return f"substeps must be 1 to {MAX_SUBSTEPS:,}, got {substeps}"
    if dt_ms > duration_ms:
        return (
            f"a step of {dt_ms:g} ms is longer than the run ({duration_ms:g} ms): nothing would be integrated"
        )
    n = duration_ms / dt_ms * substeps
    if n > MAX_STEPS:
        return (
            f"{duration_ms:g} ms at a step of {dt_ms:g} ms x {substeps} substeps is {n:.3g} integration "
            f"steps, more than the {MAX_STEPS:.0e} a run may take"
        )
    return None


@dataclass(frozen=True)
class Integrator:
    """A fixed-step integrator: ``id`` is the number the kernels dispatch on."""

    name: str
    id: int
    order: int
    doc: str


#: name -> integrator, in the order the help lists them
INTEGRATORS: dict[str, Integrator] = {
    i.name: i
    for i in (
        Integrator("rk4", 1, 4, "classical Runge-Kutta, 4th order"),
        Integrator(
            "exp_midpoint",
            3,
            2,
            "exponential midpoint: exponential Euler from the half-step state, 2nd order",
        ),
        Integrator(
            "exp_euler", 0, 1, "exponential Euler on the diagonal of the Jacobian, 1st order (stiff-stable)"
        ),
        Integrator("euler", 2, 1, "forward Euler, 1st order (a reference)"),
    )
}
FIXED_STEP = tuple(INTEGRATORS)
SOLVE_IVP_PREFIX = "solve_ivp"
#: scipy's methods for ``solve_ivp:<method>`` (adaptive; standalone runs only)
SOLVE_IVP_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def get(name: str) -> Integrator:
    """The fixed-step integrator ``name`` (a :class:`SpecError` with a suggestion otherwise)."""
    try:
        return INTEGRATORS[name]
    except KeyError:
        raise SpecError(
            f"unknown method '{name}'"
            + did_you_mean(name, FIXED_STEP)
            + f" (fixed-step methods: {', '.join(FIXED_STEP)})"
        ) from None


def check_method(name: str, fixed_only: bool = False) -> str | None:
    """None if ``name`` is a method (``solve_ivp:X`` too unless ``fixed_only``), else the problem."""
    if name in INTEGRATORS:
        return None
    if not fixed_only and (name == SOLVE_IVP_PREFIX or name.startswith(SOLVE_IVP_PREFIX + ":")):
        sub = name.split(":", 1)[1] if ":" in name else "LSODA"
        if sub in SOLVE_IVP_METHODS:
            return None
        return (
            f"unknown solve_ivp method '{sub}'"
            + did_you_mean(sub, SOLVE_IVP_METHODS)
            + f" (scipy: {', '.join(SOLVE_IVP_METHODS)})"
        )
    choices = list(FIXED_STEP) + ([] if fixed_only else [f"{SOLVE_IVP_PREFIX}:LSODA"])
    return f"unknown method '{name}'" + did_you_mean(name, choices) + f" ({methods_help(fixed_only)})"


def methods_help(fixed_only: bool = False) -> str:
    """``rk4, exp_midpoint, exp_euler, euler[, solve_ivp:<scipy method>]`` for messages and help."""
    return ", ".join(FIXED_STEP) + (
        "" if fixed_only else f", {SOLVE_IVP_PREFIX}:<{'|'.join(SOLVE_IVP_METHODS)}>"
    )
