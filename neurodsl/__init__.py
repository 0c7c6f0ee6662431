"""neurodsl: a declarative neural-simulation language and network builder for neuromechanics."""

__version__ = "0.1.0"

from .errors import Diagnostic, NumericError, SpecError, SpecWarning  # noqa: E402

__all__ = ["__version__", "Diagnostic", "NumericError", "SpecError", "SpecWarning"]
