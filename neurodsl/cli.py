"""The ``neurodsl`` command line.  Spec errors print as ``file:line:col: path: message`` and exit 2."""

from __future__ import annotations

import sys

import typer

from .errors import NumericError, SpecError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="neurodsl: declarative neural networks for neuromechanics.")


def _register_plugins() -> None:
    """Sub-commands that live beside their layer (the body's commands live in neurodsl.body.cli)."""
    try:
        from .body import cli as body_cli
    except ImportError:  # pragma: no cover - body layer not installed
        return
    body_cli.register(app)


def main(argv: list[str] | None = None) -> None:
    _register_plugins()
    try:
        app(args=argv, standalone_mode=False)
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
        import click

        if isinstance(e, click.ClickException):
            e.show()
            sys.exit(e.exit_code)
        raise
