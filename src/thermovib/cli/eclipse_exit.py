"""``thermovib eclipse-exit``: the coupled response through the real sunrise, against an instant one."""

from __future__ import annotations

import sys

from thermovib.cli._common import (
    SUNRISE_OPTIONS,
    add_case_option,
    add_csv_option,
    add_json_option,
    add_plot_option,
    add_sunrise_options,
    check_plot_file,
    emit,
    load,
    save_outputs,
    sunrise_arguments,
    table,
    warn_reduction,
)
from thermovib.cli.orbit import OPTIONS as ORBIT_OPTIONS
from thermovib.cli.orbit import add_orbit_options, orbit_from_arguments
from thermovib.parallel_member.eclipse_exit import eclipse_exit
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.response import MODELS

OPTIONS = {**ORBIT_OPTIONS, **SUNRISE_OPTIONS}


def register(subparsers) -> None:
    """Add the ``eclipse-exit`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "eclipse-exit",
        help="coupled response through the exit penumbra (real sunrise) and with an instant sunrise, compared",
    )
    add_case_option(parser)
    add_json_option(parser)
    add_orbit_options(parser)
    add_sunrise_options(
        parser,
        MODELS,
        duration_default=None,
        duration_help="record after the end of the umbra [s] (default: the penumbra and 4 periods of omega_0)",
        temperature_help="longeron temperature at the end of the umbra [K] (default: the sunrise temperature "
        "of the orbit)",
    )
    add_csv_option(parser, "the histories")
    add_plot_option(parser, "the emergence and vibration plot")
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    array = load(arguments)
    warn_reduction(sdof_reduction(array))
    orbit = orbit_from_arguments(array, arguments)
    result = eclipse_exit(
        array, orbit, **sunrise_arguments(arguments), progress=lambda text: print(f"thermovib: {text}", file=sys.stderr)
    )
    save_outputs(arguments.csv, result.to_table, arguments.plot, result.plot)

    def render(data):
        def pair(first: str, second: str) -> str:
            return f"{data[first]:.4g} / {data[second]:.4g}"

        rows = [
            ("orbit", f"{data['altitude_km']:.6g} km, beta {data['beta_deg']:.3g} deg, {data['environment_set']} set"),
            ("umbra / exit penumbra [s]", f"{data['eclipse_duration_s']:.1f} / {data['penumbra_duration_s']:.3f}"),
            ("sunrise temperature [K]", f"{data['sunrise_temperature_k']:.2f}"),
            ("model, theta_s [deg]", f"{data['model']}, {data['solar_angle_deg']:g}"),
            ("quasi-static tip deflection [m]", f"{data['quasi_static_tip_deflection_m']:.4g}"),
            ("vibratory amplitude, real / instant [m]", pair("vibratory_amplitude_m", "step_vibratory_amplitude_m")),
            ("amplitude ratio (prediction)", f"{data['amplitude_ratio']:.4f} ({data['predicted_amplitude_ratio']:.4f})"),
            ("peak root moment, real / instant [N m]", pair("peak_root_moment_n_m", "step_peak_root_moment_n_m")),
            ("peak dynamic amplification", f"{data['peak_dynamic_amplification']:.4f}"),
        ]  # fmt: skip
        text = table(["quantity", "value"], rows)
        if arguments.csv is not None:
            text += f"\nwrote the histories to {arguments.csv}"
        return text

    emit(result.to_dict() if arguments.json else result.summary(), arguments.json, render)
    return 0
