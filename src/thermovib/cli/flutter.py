"""``thermovib flutter``: thermal-flutter stability under parallel-member shadowing (Eqs. 34-37, Fig. 12)."""

from __future__ import annotations

import math

from thermovib.cli._common import (
    DEGREES,
    Option,
    add_blanket_force_option,
    add_case_option,
    add_json_option,
    add_number_option,
    add_plot_option,
    check_plot_file,
    emit,
    float_list,
    load,
    table,
    warn_reduction,
)
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.stability import stability_map

FIG12_SOLAR_ANGLES_DEG = (5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0)
"""theta_s of the SSF design points of Fig. 12 ("theta_s = 5 through 80 deg")."""

FIG12_DAMPING_RATIOS = (0.02, 0.002, 0.0002)
"""Damping ratios of the stability boundaries of Fig. 12."""

OPTIONS = {
    "solar_angle": Option("--theta-s-deg", scale=DEGREES),
    "damping_ratio": Option("--damping"),
    "cant_angle": Option("--cant-deg", scale=DEGREES),
}


def register(subparsers) -> None:
    """Add the ``flutter`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "flutter", help="thermal-flutter stability map (Eqs. 34-37); --cant-deg 0 reproduces Fig. 12"
    )
    add_case_option(parser)
    add_json_option(parser)
    parser.add_argument(
        "--theta-s-deg",
        type=float_list("--theta-s-deg"),
        default=list(FIG12_SOLAR_ANGLES_DEG),
        metavar="LIST",
        help="solar inclinations theta_s [deg], comma-separated (default "
        "5,10,20,...,80 as in Fig. 12); write --theta-s-deg=-10,0 for "
        "negative values",
    )
    add_number_option(
        parser,
        "--cant-deg",
        "truss cant angle gamma in Eq. (28) [deg] (default: the case's truss.cant_angle, as in the Python "
        "API; Fig. 12 is at 0)",
        metavar="G",
    )
    parser.add_argument(
        "--damping",
        type=float_list("--damping"),
        default=list(FIG12_DAMPING_RATIOS),
        metavar="LIST",
        help="damping ratios zeta, comma-separated (default 0.02,0.002,0.0002)",
    )
    add_blanket_force_option(parser)
    add_plot_option(parser, "the stability map (Fig. 12)")
    parser.add_argument(
        "--check",
        action="store_true",
        help=f"exit with code {EXIT_FLUTTER} if any point flutters (for scripts and CI gates)",
    )
    parser.set_defaults(handler=_run, options=OPTIONS)


EXIT_FLUTTER = 3
"""Exit code of ``flutter --check`` when a point of the map is unstable."""


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    array = load(arguments)
    result = stability_map(
        array,
        solar_angles=[math.radians(value) for value in arguments.theta_s_deg],
        damping_ratios=arguments.damping,
        cant_angle=None if arguments.cant_deg is None else math.radians(arguments.cant_deg),
        reduction=sdof_reduction(array, blanket_force=arguments.blanket_force),
    )
    warn_reduction(result.reduction, pull_option="--blanket-force pull")
    if arguments.plot is not None:
        result.plot().save(arguments.plot)

    def render(data):
        rows = []
        for point in data["points"]:
            margin = "inf" if point["margin"] is None else f"{point['margin']:.4g}"
            rows.append(
                (
                    f"{point['solar_angle_deg']:g}",
                    f"{point['damping_ratio']:g}",
                    f"{point['eta']:.5g}",
                    f"{point['eta_critical']:.5g}",
                    margin,
                    ("stable*" if point["divergent"] else "stable") if point["stable"] else "FLUTTER",
                    f"{point['growth_rate_per_s']:.5g}",
                )
            )
        return (
            f"K = {data['stiffness_n_per_m']:.6g} N/m, M = {data['mass_kg']:.6g} kg "
            f"(Eq. 31{'' if data['blanket_force'] == 'printed' else ', blanket term with 2 b F_x'}); "
            f"omega0 = {data['omega0_rad_s']:.6g} rad/s ({data['frequency_hz']:.6g} Hz; exact f1 = "
            f"{data['first_flexural_hz']:.6g} Hz)\n"
            f"SHAD = {data['shadow_factor']:.4f}, T_R = {data['radiation_temperature_k']:.5g} K, "
            f"tau = {data['thermal_time_constant_s']:.5g} s, kappa = {data['kappa']:.5g} (Eq. 36), "
            f"gamma = {data['cant_angle_deg']:g} deg\n"
            + table(["theta_s [deg]", "zeta", "eta", "eta_cr", "margin", "verdict", "Re s [1/s]"], rows)
            + (
                "\nall points stable (no thermal flutter)"
                if data["all_stable"]
                else "\nTHERMAL FLUTTER at the points marked FLUTTER"
            )
            + _drift_note(data["points"])
        )

    emit(result.to_dict(), arguments.json, render)
    return EXIT_FLUTTER if arguments.check and not result.all_stable else 0


def _drift_note(points) -> str:
    """The footnote of the points marked ``stable*``: eta < 0, no flutter, but a positive real root."""
    drifting = [point for point in points if point["divergent"]]
    if not drifting:
        return ""
    fastest = max(point["thermal_root_per_s"] for point in drifting)
    return (
        "\n* eta < 0: no thermal flutter (Eq. 37), but the real root of Eq. (34) is positive "
        f"(up to {fastest:.3g} 1/s): a slow, non-oscillatory drift of the quasi-static deflection, which the "
        "paper's criterion does not address"
    )
