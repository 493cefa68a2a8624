"""Command-line interface: argument parsing and output only; the physics lives in the library.

Each command is a module of this package with ``register(subparsers)``; it parses its options,
calls the library and prints a table, or the result's ``to_dict()`` as JSON with ``--json``.
Bad input (including a path that cannot be written) prints one line ``thermovib: error: ...`` and
exits with code 2; a numerical method that cannot certify its answer exits with code 1; an
unexpected error prints one line naming the command and exits with code 1 (``--debug`` shows the
traceback). Nothing is written when a command fails.
"""

from __future__ import annotations

import argparse
import sys
import traceback
from typing import NoReturn

from thermovib.cli import (
    case,
    critical,
    cross_shadow,
    eclipse_exit,
    fe,
    flutter,
    frf,
    modes,
    orbit,
    report,
    respond,
    sensitivity,
    shadow,
    sweep,
    sweep_plot,
    sweep_report,
)
from thermovib.cli._common import given_fields, translate
from thermovib.errors import ConvergenceError, InputError
from thermovib.results import thermovib_version
from thermovib.text import escape

COMMANDS = [
    case,
    shadow,
    modes,
    frf,
    cross_shadow,
    flutter,
    critical,
    sensitivity,
    respond,
    orbit,
    eclipse_exit,
    fe,
    report,
    sweep,
    sweep_plot,
    sweep_report,
]
"""Command modules, in the order ``thermovib --help`` lists them."""

DESCRIPTION = (
    "Thermally induced vibrations and thermal flutter of split-blanket solar arrays "
    "(Thornton, Chini & Gulik, J. Spacecraft and Rockets 32(2), 1995). Every command takes "
    "--case NAME_OR_FILE (default: the ssf preset)."
)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        command = self.prog.removeprefix("thermovib").strip()
        self.exit(2, f"thermovib: error: {command + ': ' if command else ''}{message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``thermovib`` argument parser with every command registered."""
    parser = _Parser(prog="thermovib", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"thermovib {thermovib_version()}")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    for module in COMMANDS:
        module.register(subparsers)
    return parser


def _strip(message: str) -> str:
    return message.removeprefix("thermovib: error: ").removeprefix("thermovib: ")


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``thermovib`` command; returns the exit code."""
    parser = build_parser()
    arguments = parser.parse_args(argv)
    try:
        return int(arguments.handler(arguments) or 0)
    except InputError as error:
        options = getattr(arguments, "options", {})
        given = given_fields(options, sys.argv[1:] if argv is None else argv)
        print(f"thermovib: error: {_strip(translate(error, options, given))}", file=sys.stderr)
        return 2
    except ConvergenceError as error:
        print(f"thermovib: numerical failure: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("thermovib: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as error:  # an output (or input) path that cannot be written or read
        where = f"{escape(str(error.filename))}: " if error.filename else ""
        option = _option_of_path(arguments, error.filename)
        if option is not None:
            where = f"{option} = {where}"
        print(f"thermovib: error: {where}{error.strerror or error}", file=sys.stderr)
        return 2
    except Exception as error:
        if arguments.debug:
            traceback.print_exc()
        summary = str(error).splitlines()[0] if str(error) else ""
        print(
            f"thermovib: internal error in '{arguments.command}': {type(error).__name__}: {summary} "
            "(run with --debug for the traceback)",
            file=sys.stderr,
        )
        return 1


def _option_of_path(arguments: argparse.Namespace, path: object) -> str | None:
    """The option (``--csv``) whose value is ``path``, if one is."""
    if path is None:
        return None
    for name, value in vars(arguments).items():
        if isinstance(value, str) and value and value == str(path):
            return "--" + name.replace("_", "-")
    return None


def run() -> None:
    """Console-script entry point: run :func:`main` and exit with its code."""
    sys.exit(main())
