"""Options and output helpers shared by the commands."""
from __future__ import annotations

import argparse
import math
import sys
from typing import Any, Callable, Sequence

from thermovib.errors import InputError


def add_case_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--case", default="ssf", metavar="NAME_OR_FILE",
        help="embedded preset name or TOML case file (default: ssf)",
    )


def add_json_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def load(arguments: argparse.Namespace):
    from thermovib.cases import load_case

    return load_case(arguments.case)


def float_list(option: str) -> Callable[[str], list[float]]:
    """An argparse type for comma-separated numbers; errors name the option."""

    def parse(text: str) -> list[float]:
        try:
            values = [float(item) for item in text.split(",") if item.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be comma-separated numbers") from None
        if not values or not all(math.isfinite(v) for v in values):
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be finite comma-separated numbers")
        return values

    return parse


def finite_float(option: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be finite")
        return value

    return parse


def require(condition: bool, message: str) -> None:
    """Raise InputError(message) unless condition holds."""
    if not condition:
        raise InputError(message)


def check_angles_deg(values, option: str) -> None:
    """Refuse any angle [deg] outside (-90, 90), naming ``option``."""
    for value in values:
        require(abs(value) < 90, f"{option} = {value:g}: must be in (-90, 90) deg")


def check_dampings(values, option: str = "--damping") -> None:
    """Refuse any damping ratio outside (0, 1), naming ``option``."""
    for value in values:
        require(0 < value < 1, f"{option} = {value:g}: must be in (0, 1)")


def check_plot_file(path: str | None, option: str = "--plot") -> None:
    """Refuse a figure file name that does not end in .png, .pdf or .svg (``None``: no figure)."""
    if path is not None:
        require(path.rsplit(".", 1)[-1].lower() in ("png", "pdf", "svg"),
                f"{option} = {path!r}: must end in .png, .pdf or .svg")


def emit(data: dict[str, Any], as_json: bool, render: Callable[[dict[str, Any]], str]) -> None:
    """Print ``data`` as JSON, or the text ``render(data)``."""
    from thermovib.results import to_json

    sys.stdout.write((to_json(data) if as_json else render(data)) + "\n")


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A plain aligned text table."""
    text_rows = [[str(cell) for cell in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in text_rows)) if text_rows else len(h) for i, h in enumerate(headers)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths)),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in text_rows]
    return "\n".join(lines)
