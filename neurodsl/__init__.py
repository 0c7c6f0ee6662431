"""neurodsl: a declarative neural-simulation language and network builder for neuromechanics.

The pipeline, one folder per layer (``docs/design/architecture.md``), each usable alone:

* ``lang`` — :func:`load_network` reads YAML (pydantic schema, located errors) into a
  :class:`ResolvedNetwork` (names, units, expressions over named variables resolved);
* ``graph`` — :func:`build_graph` makes a typed networkx graph and checks references;
* ``compile`` — :func:`compile_network` lays out arrays and loads generated numba kernels;
* ``integrate`` — :func:`simulate` composes a compiled network, an integrator and a sampling;
* ``body`` — the plants (the MuJoCo cat, the Markin limb), beside the language;
* ``couple`` — :class:`ClosedLoop` runs a network in lock-step with a plant on a task;
* ``analysis`` — :func:`rhythm_summary`, :func:`gait_summary`; then ``plots``, ``tune``,
  ``compare`` and the ``cli`` on top.

The body layer (MuJoCo, dm_control) is imported only when a closed loop is built.
"""

__version__ = "0.1.0"

from .analysis.gait import gait_summary  # noqa: E402
from .analysis.rhythm import bursts, rhythm_summary  # noqa: E402
from .compile.network import CompiledNetwork, compile_network  # noqa: E402
from .core.errors import Diagnostic, NumericError, SpecError, SpecWarning  # noqa: E402
from .graph.build import build_graph  # noqa: E402
from .integrate.results import SimulationResult  # noqa: E402
from .integrate.simulate import simulate  # noqa: E402
from .lang.expr import parse_expr  # noqa: E402
from .lang.resolve import ResolvedNetwork, library_models, load_network  # noqa: E402


def __getattr__(name):  # lazy: the closed loop pulls in mujoco and dm_control
    if name in ("ClosedLoop", "LoopResult"):
        from .couple import loop

        return getattr(loop, name)
    raise AttributeError(f"module 'neurodsl' has no attribute '{name}'")


__all__ = [
    "ClosedLoop",
    "LoopResult",
    "gait_summary",
    "__version__",
    "load_network",
    "ResolvedNetwork",
    "build_graph",
    "compile_network",
    "CompiledNetwork",
    "simulate",
    "SimulationResult",
    "rhythm_summary",
    "bursts",
    "parse_expr",
    "library_models",
    "Diagnostic",
    "SpecError",
    "NumericError",
    "SpecWarning",
]
