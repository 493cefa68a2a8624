"""``thermovib report``: every analysis of the paper for a case, as a self-contained report."""

from __future__ import annotations

import sys
import traceback

from thermovib.cli._common import Option, add_case_option, finite_float, float_list, load, warn
from thermovib.report.build import ReportError, build_report
from thermovib.report.model import ReportOptions

_DEFAULTS = ReportOptions()

OPTIONS = {
    "excitation_amplitude_deg": Option("--excitation-deg", "deg"),
    "excitation_frequency_ratio": Option("--excitation-ratio"),
    "excitation_damping_ratio": Option("--excitation-damping"),
    "tolerance_deg": Option("--tolerance-deg", "deg"),
    "solar_angles_deg": Option("--theta-s-deg"),
    "damping_ratios": Option("--damping"),
    "response_solar_angle_deg": Option("--response-theta-s-deg", "deg"),
    "response_damping_ratio": Option("--response-damping"),
    "response_duration_s": Option("--response-duration-s", "s"),
}


def register(subparsers) -> None:
    """Add the ``report`` command to ``subparsers``."""
    parser = subparsers.add_parser("report", help="write the full report (index.html, results.json, figures/)")
    add_case_option(parser)
    parser.add_argument(
        "--out",
        default="thermovib-report",
        metavar="DIR",
        help="report folder: new, empty, or a previous report, replaced as a whole when the run succeeds "
        "(default ./thermovib-report); a folder holding other files is refused",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace a previous report even if files it did not write were added to its folder",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    _add_analysis_options(parser)
    parser.set_defaults(handler=_run, options=OPTIONS)


def _add_analysis_options(parser) -> None:
    """The settings of the report's analyses (defaults: the paper's figures)."""
    group = parser.add_argument_group("analysis settings (defaults reproduce the paper's figures)")
    for flag, field, text in (
        ("--excitation-deg", "excitation_amplitude_deg", "base rotation amplitude theta_0 of Fig. 11 [deg]"),
        ("--excitation-ratio", "excitation_frequency_ratio", "excitation frequency q_1/f_1 of Fig. 11 [-]"),
        ("--excitation-damping", "excitation_damping_ratio", "damping ratio of the forced response, Figs. 10-11"),
        ("--tolerance-deg", "tolerance_deg", "shadow tolerance band epsilon of Fig. 11 [deg]"),
        ("--response-theta-s-deg", "response_solar_angle_deg", "solar inclination of the time-domain response [deg]"),
        ("--response-damping", "response_damping_ratio", "damping ratio of the time-domain response"),
        ("--response-duration-s", "response_duration_s", "duration of the time-domain response [s]"),
    ):
        default = getattr(_DEFAULTS, field)
        group.add_argument(
            flag,
            dest=field,
            type=finite_float(flag),
            default=default,
            metavar="X",
            help=f"{text} (default {default:g})",
        )
    group.add_argument(
        "--theta-s-deg",
        dest="solar_angles_deg",
        type=float_list("--theta-s-deg"),
        default=list(_DEFAULTS.solar_angles_deg),
        metavar="LIST",
        help="solar inclinations of the flutter points [deg], comma-separated (default 5,10,20,...,80 as in Fig. 12)",
    )
    group.add_argument(
        "--damping",
        dest="damping_ratios",
        type=float_list("--damping"),
        default=list(_DEFAULTS.damping_ratios),
        metavar="LIST",
        help="damping ratios of the flutter map, comma-separated (default 0.02,0.002,0.0002 as in Fig. 12)",
    )
    group.add_argument(
        "--quick",
        action="store_true",
        help="reduced resolution (coarser grids and FE meshes, response of at most 300 s) for a fast look; not for publication",
    )


def _options(arguments) -> ReportOptions:
    return ReportOptions(
        **{field: getattr(arguments, field) for field in OPTIONS},
        quick=arguments.quick,
    )


def _run(arguments) -> int:
    options = _options(arguments)
    array = load(arguments)

    def on_warning(step: str, message: str) -> None:
        if step != "inputs":  # the case's own warnings were printed when it was loaded
            warn(message)

    try:
        folder = build_report(
            array,
            arguments.out,
            quiet=arguments.quiet,
            options=options,
            source=arguments.case,
            command_line=["thermovib", *sys.argv[1:]],
            on_warning=on_warning,
            force=arguments.force,
        )
    except ReportError as error:
        if getattr(arguments, "debug", False):
            traceback.print_exception(error.error)
        print(f"thermovib: {error}", file=sys.stderr)
        return 1
    print(folder / "index.html")
    return 0
