"""``thermovib critical PARAM``: the value of a parameter at which the array flutters or buckles."""

from __future__ import annotations

import argparse
import math
from typing import Any

from thermovib.cli._common import (
    DEGREES,
    Option,
    add_case_option,
    add_json_option,
    add_number_option,
    add_plot_option,
    check_plot_file,
    emit,
    finite_float,
    float_list,
    load,
    warn,
    warn_reduction,
)
from thermovib.cli.flutter import FIG12_DAMPING_RATIOS, FIG12_SOLAR_ANGLES_DEG
from thermovib.design.conditions import WORST
from thermovib.design.critical import CRITERIA, critical_value
from thermovib.designs import PARAMETERS
from thermovib.errors import InputError
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.report.prose import critical_omega0_warning

OPTIONS = {
    "solar_angle": Option("--theta-s-deg", scale=DEGREES),
    "damping_ratio": Option("--damping"),
    "truss.cant_angle": Option("--cant-deg", scale=DEGREES),
    "parameter": Option("PARAM"),
    "criterion": Option("--criterion"),
    "search_range": Option("--range"),
}


def solar_angles_or_worst(text: str) -> list[float] | str:
    """An argparse type: comma-separated theta_s [deg], or ``worst``."""
    if text.strip().lower() == WORST:
        return WORST
    return float_list("--theta-s-deg")(text)


def add_condition_options(parser: argparse.ArgumentParser) -> None:
    """``--theta-s-deg LIST|worst``, ``--damping LIST`` and ``--cant-deg G`` with the defaults of ``flutter``."""
    parser.add_argument(
        "--theta-s-deg",
        type=solar_angles_or_worst,
        default=list(FIG12_SOLAR_ANGLES_DEG),
        metavar="LIST|worst",
        help="solar inclinations theta_s [deg], comma-separated (default 5,10,20,...,80 as flutter), or 'worst': "
        "the most severe in (0, 90) deg; each design is judged at its most severe listed point",
    )
    parser.add_argument(
        "--damping",
        type=float_list("--damping"),
        default=list(FIG12_DAMPING_RATIOS),
        metavar="LIST",
        help="damping ratios zeta, comma-separated (default 0.02,0.002,0.0002 as flutter)",
    )
    add_number_option(
        parser,
        "--cant-deg",
        "truss cant angle gamma of every design [deg] (default: each design's truss.cant_angle, as flutter "
        "and the Python API; Fig. 12 is at 0)",
        metavar="G",
    )


def condition_arguments(arguments: argparse.Namespace) -> dict[str, Any]:
    """The library's condition keywords [rad] from the parsed options [deg]."""
    angles = arguments.theta_s_deg
    return {
        "solar_angles": angles if angles == WORST else [math.radians(value) for value in angles],
        "damping_ratios": arguments.damping,
        "cant_angle": None if arguments.cant_deg is None else math.radians(arguments.cant_deg),
    }


def parameter_name(text: str) -> str:
    """PARAM as a key of PARAMETERS; angles may be written with ``_deg`` (``truss.cant_angle_deg``)."""
    if text in PARAMETERS:
        return text
    stem = text.removesuffix("_deg")
    if text.endswith("_deg") and PARAMETERS.get(stem, {}).get("unit") == "rad":
        return stem
    raise InputError(
        f"PARAM = {text!r}: unknown parameter; allowed: {', '.join(PARAMETERS)}",
        field=None,
        value=text,
        allowed=f"must be one of {', '.join(PARAMETERS)}",
    )


def _shown_name(name: str) -> str:
    unit = PARAMETERS[name]["unit"]
    return f"{name}_deg" if unit == "rad" else f"{name} [{unit}]" if unit else name


def register(subparsers) -> None:
    """Add the ``critical`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "critical",
        help="the value of a parameter at which the array flutters (margin eta_cr/eta = 1) or buckles",
        description="Find the value of PARAM (a dotted case field such as truss.length, or damping_ratio / "
        "solar_angle_deg) at which the criterion is crossed, bracketed on many designs at once and certified "
        "(the margin changes sign across a bracket narrower than 1e-6 relative). No crossing in the range is "
        "an answer, not an error. The case's axial_load rule (stated or equilibrium) holds for every design.",
        epilog="PARAM is one of: " + ", ".join(_shown_name(name) for name in PARAMETERS),
    )
    parser.add_argument("parameter", metavar="PARAM", help="parameter to search (SI units; angles in degrees)")
    add_case_option(parser)
    add_json_option(parser)
    parser.add_argument(
        "--criterion",
        choices=tuple(CRITERIA),
        default="flutter",
        help="flutter: margin eta_cr/eta = 1 (Eq. 37, default); buckling: P = P_cr",
    )
    add_condition_options(parser)
    parser.add_argument(
        "--range",
        nargs=2,
        type=finite_float("--range"),
        metavar=("LO", "HI"),
        help="values to search (SI units, angles in degrees); default 0.1x to 10x the case value, cut at the "
        "first invalid design",
    )
    add_plot_option(parser, "the margin against PARAM with the crossing marked")
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    parameter = parameter_name(arguments.parameter)
    scale = DEGREES if PARAMETERS[parameter]["unit"] == "rad" else 1.0
    search_range = None
    if arguments.range is not None:
        low, high = arguments.range
        if not low < high:
            raise InputError(f"--range = {low:g} {high:g}: must have LO < HI")
        search_range = (low / scale, high / scale)
    conditions = condition_arguments(arguments)
    if arguments.criterion == "buckling":  # only the cant angle can matter (a searched cant angle)
        conditions = {"cant_angle": conditions["cant_angle"]}
    array = load(arguments)
    if arguments.criterion == "flutter":  # the omega_0 of the case value's margin
        warn_reduction(sdof_reduction(array))
    result = critical_value(array, parameter, criterion=arguments.criterion, search_range=search_range, **conditions)
    warning = critical_omega0_warning(result)
    if warning is not None:
        warn(warning)
    if arguments.plot is not None:
        result.plot().save(arguments.plot)
    emit(result.to_dict(), arguments.json, _render)
    return 0


def _render(data: dict[str, Any]) -> str:
    unit = f" {data['unit']}" if data["unit"] else ""
    lines = []
    if data["critical_value"] is None:
        lines.append(f"no critical {data['parameter']} ({data['criterion_description']}): {data['reason']}")
    else:
        low, high = data["bracket"]
        margins = data["bracket_margins"]
        ratio = data["ratio_to_base"]
        relative = f"{ratio:.5g} x the case value" if ratio is not None else "the case value is"
        lines.append(
            f"critical {data['parameter']} = {data['critical_value']:.8g}{unit} "
            f"({relative} {data['base_value']:.6g}{unit}); {data['criterion_description']}"
        )
        lines.append(
            f"certified: margin {margins[0]:.12g} at {low:.10g}{unit}, {margins[1]:.12g} at {high:.10g}{unit} "
            f"(relative width {data['relative_width']:.2g})"
        )
    lines.append(
        f"margin at the case value: {data['margin_at_base']:.6g}" if data["margin_at_base"] is not None else ""
    )
    conditions = data["conditions"]
    if conditions["used"]:
        theta, zeta = angles_text(conditions), ",".join(f"{v:g}" for v in conditions["damping_ratio"])
        if conditions["searched"] == "solar_angle":  # its listed values only give the case value
            theta = f"searched (listed {theta})"
        elif conditions["searched"] == "damping_ratio":
            zeta = f"searched (listed {zeta})"
        lines.append(
            f"conditions: theta_s = {theta}, zeta = {zeta}, gamma = {cant_text(conditions)}; {conditions['rule']}"
        )
    lines.append(f"preload: {data['preload']}")
    searched, requested = data["range"]["searched"], data["range"]["requested"]
    lines.append(
        f"searched {searched[0]:.6g} to {searched[1]:.6g}{unit} of the range {requested[0]:.6g} to {requested[1]:.6g}{unit}"
    )
    for side in ("cut_below", "cut_above"):
        if data["range"][side]:
            lines.append(f"{side.replace('_', ' ')}: {data['range'][side]}")
    return "\n".join(line for line in lines if line)


def angles_text(conditions: dict[str, Any]) -> str:
    """The solar angles of a conditions dict as text: ``5,10,20 deg``, or ``worst`` (the most severe)."""
    angles = conditions["solar_angle_deg"]
    if isinstance(angles, str):
        return f"{angles} (the most severe in (0, 90) deg)"
    return ",".join(f"{value:g}" for value in angles) + " deg"


def cant_text(conditions: dict[str, Any]) -> str:
    """The cant angle of a conditions dict as text ("the case's" where it was not set)."""
    gamma = conditions["cant_angle_deg"]
    return "the case's" if gamma is None else f"{gamma:g} deg"
