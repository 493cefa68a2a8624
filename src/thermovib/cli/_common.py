"""Options and output helpers shared by the commands.

The commands do not check ranges themselves: the library does, and its
:class:`~thermovib.errors.InputError` names the field. Each command maps the library's field
names to its own options (:class:`Option`), so that an error names what the user typed, in the
user's unit.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from thermovib.cases import load_case
from thermovib.config import SolarArray
from thermovib.environment.orbit import case_orbit
from thermovib.errors import InputError
from thermovib.parallel_member.reduction import BLANKET_FORCES
from thermovib.plotting import FIGURE_FORMATS
from thermovib.report.prose import preload_warning, reduction_warning
from thermovib.results import Table, atomic_target, to_json, write_atomic
from thermovib.text import escape


@dataclass(frozen=True)
class Option:
    """How a library field appears on the command line.

    Attributes
    ----------
    flag : str
        The option (``"--theta-s-deg"``).
    unit : str
        Shown after the value in messages ("" where the flag names the unit).
    scale : float
        Library value [SI] times ``scale`` is the value in the option's unit.
    """

    flag: str
    unit: str = ""
    scale: float = 1.0


DEGREES = 180.0 / math.pi


def given_fields(options: Mapping[str, Option], argv: Sequence[str]) -> set[str]:
    """The fields of ``options`` whose flag is on the command line ``argv`` (also as ``--flag=value``
    or a prefix argparse accepts)."""
    written = {token.split("=", 1)[0] for token in argv if token.startswith("--") and len(token) > 2}
    return {field for field, option in options.items() if any(option.flag.startswith(name) for name in written)}


def translate(error: InputError, options: Mapping[str, Option], given: set[str]) -> str:
    """The message of ``error`` in the command's terms: its option, and the value in the option's unit.

    ``given`` are the fields whose option is on the command line (:func:`given_fields`): an error
    in a value the user did not give (from the case file or a default) keeps the library's field
    name instead of naming an option. Control characters echoed from the input (a key or case
    name, a path) are escaped.
    """
    return escape(_translate(error, options, given))


def _translate(error: InputError, options: Mapping[str, Option], given: set[str]) -> str:
    message = str(error)
    if error.field is None or error.field not in options or error.field not in given:
        return message
    option = options[error.field]
    allowed = error.allowed if error.allowed is not None else message.split(": ", 1)[-1]
    for field, other in options.items():
        allowed = allowed.replace(field, other.flag)
    value = error.value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        shown = f"{value * option.scale:g}" if math.isfinite(value) else f"{value}"
        return f"{option.flag} = {shown}{' ' + option.unit if option.unit else ''}: {allowed}"
    return f"{option.flag} = {value!r}: {allowed}"


def add_case_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--case NAME_OR_FILE`` (default: the ssf preset)."""
    parser.add_argument(
        "--case",
        default="ssf",
        metavar="NAME_OR_FILE",
        help="embedded preset name or TOML case file (default: ssf)",
    )


def add_json_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--json``: print the result's ``to_dict()``."""
    parser.add_argument("--json", action="store_true", help="print the result as JSON (the result's to_dict())")


def add_csv_option(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--csv FILE``: also write the result's table."""
    parser.add_argument("--csv", metavar="FILE", help=f"also write {what} to FILE (CSV, SI units)")


def add_plot_option(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--plot FILE``: also save the result's figure."""
    parser.add_argument("--plot", metavar="FILE", help=f"also save {what} to FILE (png, pdf, svg)")


def load(arguments: argparse.Namespace) -> SolarArray:
    """The case named by ``--case``; a stated preload far from the blankets' pull is warned about on stderr.

    A case's ``[environment]`` is checked here in full (its orbit and heating set resolved), so that
    a bad value in it is refused before any analysis runs, in the case file's terms.
    """
    array = load_case(arguments.case)
    if array.environment is not None:
        try:
            case_orbit(array)
        except InputError as error:
            raise InputError(f"{arguments.case}: [environment]: {_in_case_file_terms(error, array)}") from None
    warning = preload_warning(array)
    if warning is not None:
        warn(warning)
    return array


CASE_FILE_ORBIT_KEYS = {
    "orbit.altitude": "environment.orbit.altitude",
    "orbit.beta_angle": "environment.orbit.beta_angle_deg",
    "orbit.inclination": "environment.orbit.inclination_deg",
    "orbit.ascending_node": "environment.orbit.ascending_node_deg",
    "orbit.date": "environment.orbit.date",
    "orbit.tle": "environment.orbit.tle",
}
"""The case-file key of each orbit field the library names (angles: the message gives degrees)."""


def _in_case_file_terms(error: InputError, array: SolarArray) -> str:
    """The message of an error in a case's ``[environment]``, naming the case file's key.

    An altitude or beta angle that comes from the case's TLE is named as the TLE's.
    """
    message, field = str(error), error.field or ""
    key = CASE_FILE_ORBIT_KEYS.get(field)
    if key is None or not message.startswith(field):
        return message
    statement = array.environment.orbit if array.environment is not None else None
    if statement is not None and statement.tle is not None and field in ("orbit.altitude", "orbit.beta_angle"):
        return f"environment.orbit.tle: gives {message}"
    return key + message[len(field) :]


def add_blanket_force_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--blanket-force {printed,pull}``: the force of Eq. (31b)'s blanket term."""
    parser.add_argument(
        "--blanket-force",
        choices=BLANKET_FORCES,
        default="printed",
        help="force of the blanket term of Eq. (31b): P as printed (default), or the blankets' pull 2 b F_x, "
        "which the modes (Eq. 16) use; they differ only for a stated preload off the pull",
    )


def warn_reduction(reduction: Any, *, pull_option: str | None = None) -> None:
    """Warn on stderr when the single-mode omega_0 (Eq. 31) is off the exact first flexural frequency.

    ``pull_option``: the command's option for 2 b F_x in Eq. (31b)'s blanket term, if it has one.
    """
    warning = reduction_warning(reduction, pull_option=pull_option)
    if warning is not None:
        warn(warning)


def warn(message: str) -> None:
    """One line ``thermovib: warning: ...`` on stderr."""
    print(f"thermovib: warning: {escape(message)}", file=sys.stderr)


def float_list(option: str) -> Callable[[str], list[float]]:
    """An argparse type for comma-separated numbers; errors name the option."""

    def parse(text: str) -> list[float]:
        try:
            values = [float(item) for item in text.split(",")]  # an empty item ("10,,20") is an error too
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be comma-separated numbers") from None
        if not values or not all(math.isfinite(v) for v in values):
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be finite comma-separated numbers")
        return values

    return parse


def finite_float(option: str) -> Callable[[str], float]:
    """An argparse type for one finite number; errors name the option."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be finite")
        return value

    return parse


def add_number_option(
    parser: argparse.ArgumentParser,
    flag: str,
    help: str,
    *,
    default: float | None = None,
    metavar: str | None = None,
    dest: str | None = None,
) -> None:
    """Add ``flag`` taking one finite number; a bad value is an error that names ``flag``."""
    extra: dict[str, Any] = {} if dest is None else {"dest": dest}
    parser.add_argument(flag, type=finite_float(flag), default=default, metavar=metavar, help=help, **extra)


SUNRISE_OPTIONS = {
    "solar_angle": Option("--theta-s-deg", scale=DEGREES),
    "cant_angle": Option("--cant-deg", scale=DEGREES),
    "damping_ratio": Option("--damping"),
    "duration": Option("--duration", "s"),
    "initial_temperature": Option("--initial-temperature-k", "K"),
    "model": Option("--model"),
}
"""Library fields of the options of :func:`add_sunrise_options`, for the error messages."""


def add_sunrise_options(
    parser: argparse.ArgumentParser,
    models: Sequence[str],
    *,
    duration_default: float | None,
    duration_help: str,
    temperature_help: str,
) -> None:
    """The options of the commands that start at sunrise (``respond``, ``eclipse-exit``).

    ``--model``, ``--theta-s-deg`` (default 80), ``--cant-deg`` (default: the case's),
    ``--damping`` (default 0.002), ``--duration`` and ``--initial-temperature-k``; read them back
    with :func:`sunrise_arguments`.
    """
    parser.add_argument(
        "--model",
        choices=models,
        default="linear",
        help="linear Eq. (33); nonlinear keeps cos(theta_s - w'); radiation adds Eq. (26) (default linear)",
    )
    add_number_option(
        parser, "--theta-s-deg", "solar inclination theta_s [deg] (default 80)", default=80.0, metavar="T"
    )
    add_number_option(
        parser,
        "--cant-deg",
        "truss cant angle gamma in Eq. (28) [deg] (default: the case's truss.cant_angle, as in the Python API)",
        metavar="G",
    )
    add_number_option(parser, "--damping", "damping ratio zeta (default 0.002)", default=0.002, metavar="Z")
    add_number_option(parser, "--duration", duration_help, default=duration_default, metavar="S")
    add_number_option(parser, "--initial-temperature-k", temperature_help, metavar="K")


def sunrise_arguments(arguments: argparse.Namespace) -> dict[str, Any]:
    """The library keywords [SI, rad] of the options of :func:`add_sunrise_options`."""
    return {
        "model": arguments.model,
        "solar_angle": math.radians(arguments.theta_s_deg),
        "damping_ratio": arguments.damping,
        "duration": arguments.duration,
        "cant_angle": None if arguments.cant_deg is None else math.radians(arguments.cant_deg),
        "initial_temperature": arguments.initial_temperature_k,
    }


def check_plot_file(path: str | None, option: str = "--plot") -> None:
    """Refuse a figure file name whose suffix is not a figure format, before anything is computed."""
    if path is not None and path.rsplit(".", 1)[-1].lower() not in FIGURE_FORMATS:
        raise InputError(f"{option} = {path!r}: must end in {', '.join('.' + f for f in FIGURE_FORMATS)}")


def write_table(path: str, table: Table) -> None:
    """``table`` as CSV at ``path`` (column names carry their units), atomically."""
    write_atomic(path, table.to_csv())


def save_outputs(csv: str | None, table: Callable[[], Table], plot: str | None, figure: Callable[[], Any]) -> None:
    """The CSV of ``table()`` at ``csv`` and the figure ``figure()`` at ``plot``: both or neither.

    The CSV goes to a temporary file beside it, renamed into place once the figure is saved (by
    :meth:`thermovib.plotting.Plot.save`, atomically), so a figure that cannot be written leaves no
    CSV behind. A path that is a folder is refused before anything is written.
    """
    for option, path in (("--csv", csv), ("--plot", plot)):
        if path is not None and Path(path).is_dir():
            raise InputError(f"{option} = {escape(path)!r}: is a folder; give a file name")
    with atomic_target(csv) if csv is not None else contextlib.nullcontext() as temporary:
        if temporary is not None:
            temporary.write_text(table().to_csv(), encoding="utf-8")
        if plot is not None:
            figure().save(plot)


def emit(data: dict[str, Any], as_json: bool, render: Callable[[dict[str, Any]], str]) -> None:
    """Print ``data`` as JSON, or the text ``render(data)``."""
    sys.stdout.write((to_json(data) if as_json else escape(render(data), newlines=False)) + "\n")


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A plain aligned text table."""
    text_rows = [[str(cell) for cell in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in text_rows)) if text_rows else len(h) for i, h in enumerate(headers)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths)), "  ".join("-" * w for w in widths)]
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in text_rows]
    return "\n".join(lines)
