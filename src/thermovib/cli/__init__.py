"""Command-line interface: argument parsing and output only; the physics lives in the library.

Each command is a module of this package with ``register(subparsers)``; it parses its options,
calls the library and prints a table, or the result's ``to_dict()`` as JSON with ``--json``.
Bad input (including a path that cannot be written) prints one line ``thermovib: error: ...`` and
exits with code 2; a numerical failure exits with code 1. Neither prints a traceback or writes a
file.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from thermovib.errors import ConvergenceError, InputError

COMMANDS = [
    "case",
    "shadow",
    "modes",
    "frf",
    "cross_shadow",
    "flutter",
    "respond",
    "orbit",
    "report",
    "sweep",
]
"""Command modules, in the order ``thermovib --help`` lists them (missing ones are skipped)."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit code 2."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"thermovib: error: {self.prog}: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    from thermovib import __version__

    parser = _Parser(prog="thermovib", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"thermovib {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"thermovib.cli.{name}")
        except ModuleNotFoundError as error:
            if error.name == f"thermovib.cli.{name}":
                continue
            raise
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``thermovib`` command; returns the exit code."""
    parser = build_parser()
    arguments = parser.parse_args(argv)
    try:
        return int(arguments.handler(arguments) or 0)
    except InputError as error:
        print(f"thermovib: error: {error}", file=sys.stderr)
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
        where = f"{error.filename}: " if error.filename else ""
        print(f"thermovib: error: {where}{error.strerror or error}", file=sys.stderr)
        return 2


def run() -> None:
    sys.exit(main())
