"""The ``neurodsl`` command line.  Spec errors print as ``file:line:col: path: message`` and exit 2.

Exit codes: 0 success, 1 a check failed (e.g. ``validate`` found warnings with ``--strict``),
2 invalid input (spec, options), 3 numeric failure (NaN, unstable physics).

Every command lives in a module of this package by topic (:mod:`.network`, :mod:`.run`,
:mod:`.sweep`, :mod:`.body`, :mod:`.tune`, :mod:`.compare`, :mod:`.interchange`), each with a
``register(app)``; :data:`COMMAND_MODULES` is the one list of them.
"""

from __future__ import annotations

import sys

import typer

from ..core.errors import NumericError, SpecError, SpecWarning
from . import body, compare, experiment, interchange, network, run, sweep, tune

__all__ = ["app", "main"]

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="neurodsl: declarative neural networks for neuromechanics.",
)


def _version(value: bool) -> None:
    if value:
        from .. import __version__

        typer.echo(f"neurodsl {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="print the version and exit"
    ),
) -> None:
    """neurodsl: declarative neural networks for neuromechanics."""


COMMAND_MODULES = (network, run, sweep, body, tune, experiment, compare, interchange)
for _module in COMMAND_MODULES:
    _module.register(app)


def _warnings() -> None:
    """Warnings of neurodsl (:class:`SpecWarning`: a checkpoint without a content hash, a record of
    other physics) print as ``warning: ...`` lines; glfw's are silenced."""
    import warnings

    warnings.filterwarnings("ignore", module="glfw")
    warnings.filterwarnings("always", category=SpecWarning)
    shown = warnings.showwarning

    def show(message, category, *args, **kw):
        if issubclass(category, SpecWarning):
            print(f"warning: {message}", file=sys.stderr)
        else:
            shown(message, category, *args, **kw)

    warnings.showwarning = show


def main(argv: list[str] | None = None) -> None:
    _warnings()
    try:
        rv = app(args=argv, standalone_mode=False)
        if isinstance(rv, int) and not isinstance(rv, bool) and rv != 0:
            sys.exit(rv)  # typer.Exit(code) comes back as a return value in non-standalone mode
    except SpecError as e:
        print(e.format(), file=sys.stderr)
        sys.exit(2)
    except NumericError as e:
        print(f"numeric error: {e}", file=sys.stderr)
        sys.exit(3)
    except typer.Exit as e:
        sys.exit(e.exit_code)
    except typer.Abort:
        sys.exit(130)
    except Exception as e:  # click usage errors
        exits, usage = _click_exceptions()
        if isinstance(e, exits):
            sys.exit(e.exit_code)
        if isinstance(e, usage):
            e.show()
            sys.exit(2)
        raise


def _click_exceptions() -> tuple[tuple, tuple]:
    """(Exit types, ClickException types) of click and of the copy of click that newer typer
    vendors as ``typer._click`` (its usage errors are not ``click.ClickException``, and click itself
    may not be installed)."""
    exits, usage = [], []
    try:
        import click
    except ImportError:
        pass
    else:
        exits.append(click.exceptions.Exit)
        usage.append(click.ClickException)
    try:
        from typer._click import exceptions as tce
    except ImportError:
        pass
    else:
        usage.append(tce.ClickException)
        if hasattr(tce, "Exit"):
            exits.append(tce.Exit)
    return tuple(exits), tuple(usage)
