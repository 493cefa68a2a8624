"""``thermovib respond``: tip response to a night-to-day transition with parallel-member shadowing."""

from __future__ import annotations

from thermovib.cli._common import (
    SUNRISE_OPTIONS,
    Option,
    add_blanket_force_option,
    add_case_option,
    add_csv_option,
    add_json_option,
    add_number_option,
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
from thermovib.errors import InputError
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.response import AMPLITUDE_FLOOR, MODELS, thermal_response

OPTIONS = {**SUNRISE_OPTIONS, "rtol": Option("--rtol")}


def register(subparsers) -> None:
    """Add the ``respond`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "respond", help="time history U(t) after sunrise: linear Eq. (33), un-linearised, or with radiation"
    )
    add_case_option(parser)
    add_json_option(parser)
    add_sunrise_options(
        parser,
        MODELS,
        duration_default=1800.0,
        duration_help="simulated time after sunrise [s] (default 1800)",
        temperature_help="longeron temperature at sunrise [K], radiation model only (default: the sunrise "
        "temperature of the case's orbit and environment set, as orbit, eclipse-exit and the report use)",
    )
    add_number_option(
        parser,
        "--rtol",
        "integrator relative tolerance, nonlinear and radiation models (default 1e-10)",
        default=1e-10,
    )
    add_blanket_force_option(parser)
    add_csv_option(parser, "the time history")
    add_plot_option(parser, "the response plot")
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    if arguments.initial_temperature_k is not None and arguments.model != "radiation":
        raise InputError("--initial-temperature-k: only used with --model radiation")
    array = load(arguments)
    reduction = sdof_reduction(array, blanket_force=arguments.blanket_force)
    warn_reduction(reduction, pull_option="--blanket-force pull")
    response = thermal_response(array, reduction=reduction, rtol=arguments.rtol, **sunrise_arguments(arguments))
    save_outputs(arguments.csv, response.to_table, arguments.plot, response.plot)

    def render(data):
        def number(value, fmt=".5g"):
            return "n/a" if value is None else format(value, fmt)

        rows = [
            ("model", data["model"] + ("" if data["blanket_force"] == "printed" else " (Eq. 31b with 2 b F_x)")),
            ("theta_s / gamma [deg]", f"{data['solar_angle_deg']:g} / {data['cant_angle_deg']:g}"),
            ("damping ratio", f"{data['damping_ratio']:g}"),
            ("duration [s] (samples)", f"{data['duration_s']:g} ({data['samples']})"),
            ("initial temperature [K]", number(data["initial_temperature_k"])),
            ("final U [m]", number(data["final_tip_displacement_m"])),
            ("final quasi-static U [m]", number(data["final_quasi_static_m"])),
            (
                "largest vibration amplitude, first / last eighth [m]",
                f"{number(data['vibratory_amplitude_start_m'])} / "
                + (
                    f"below {AMPLITUDE_FLOOR:g} of the start"
                    if data["vibratory_amplitude_end_m"] is None and data["vibratory_amplitude_start_m"] is not None
                    else number(data["vibratory_amplitude_end_m"])
                ),
            ),
            ("final Delta T [K]", number(data["final_temperature_difference_k"])),
            ("fitted rate [1/s]", number(data["fitted_rate_per_s"])),
            ("Eq. (34) rate [1/s]", number(data["predicted_rate_per_s"])),
            (
                "eta / eta_cr (margin)",
                f"{number(data['eta'])} / {number(data['eta_critical'])} "
                f"({'inf' if data['margin'] is None else number(data['margin'])})",
            ),
            ("verdict", "stable" if data["stable"] else "THERMAL FLUTTER"),
        ]
        text = table(["quantity", "value"], rows)
        if arguments.csv is not None:
            text += f"\nwrote {data['samples']} rows to {arguments.csv}"
        return text

    data = response.to_dict() if arguments.json else response.summary()
    emit(data, arguments.json, render)
    return 0
