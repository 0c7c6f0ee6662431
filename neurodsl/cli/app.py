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

__all__ = ["app", "main", "command", "plain_warnings"]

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


def plain_warnings() -> None:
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


def _label(param) -> None:
    """Argparse-style labels in ``--help`` and the usage line: an option that takes a value shows its
    name in capitals (``--duration DURATION``), a flag nothing, an argument its name in capitals —
    ``SPEC``, ``[SPEC]`` when optional, ``...`` when repeated — where typer prints a type
    (``<str>``, ``<bool>``, ``<path>``) and wraps a required argument in braces (``{spec}``)."""
    if param.param_type_name == "argument":
        name = param.metavar or param.name.upper()
        param.metavar = name
        shown = (name if param.required else f"[{name}]") + ("..." if param.nargs != 1 else "")
        param.get_usage_pieces = lambda ctx: [shown]
        param.display_type_rich = lambda ctx: None
    elif param.metavar is None:
        flag = getattr(param, "is_flag", False) or getattr(param, "count", False)
        longest = max(param.opts, key=len).lstrip("-")
        param.metavar = "" if flag else longest.replace("-", "_").upper()


def command():
    """The click command of :data:`app`, with :func:`_label`'s labels on every parameter."""
    global _COMMAND
    if _COMMAND is None:
        cmd = typer.main.get_command(app)
        todo = [cmd]
        while todo:
            c = todo.pop()
            for param in c.params:
                _label(param)
            c.get_help_option = _labelled(c.get_help_option)
            todo += list(getattr(c, "commands", {}).values())
        _COMMAND = cmd
    return _COMMAND


_COMMAND = None


def _labelled(get_help_option):
    """A command's ``get_help_option`` whose ``--help`` is labelled like every other flag."""

    def get(ctx):
        opt = get_help_option(ctx)
        if opt is not None:
            _label(opt)
        return opt

    return get


def main(argv: list[str] | None = None) -> None:
    plain_warnings()
    try:
        rv = command()(args=argv, standalone_mode=False)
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
