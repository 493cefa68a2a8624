"""``thermovib cross-shadow``: cross-member shadowing during a forced torsional oscillation (Eqs. 21-24, Fig. 11)."""

from __future__ import annotations

import math

from thermovib.cli._common import (
    DEGREES,
    Option,
    add_case_option,
    add_json_option,
    add_number_option,
    emit,
    load,
    table,
)
from thermovib.cross_member.segment import shadowed_segment_temperature
from thermovib.cross_member.tracking import cross_member_shadow_history
from thermovib.report.prose import cross_member_conclusion, unshadowed_reason
from thermovib.structure.forced import ROTATIONS

OPTIONS = {
    "amplitude": Option("--theta0-deg", scale=DEGREES),
    "frequency_ratio": Option("--frequency-ratio"),
    "damping_ratio": Option("--damping"),
    "tolerance_angle": Option("--tolerance-deg", scale=DEGREES),
}


def register(subparsers) -> None:
    """Add the ``cross-shadow`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "cross-shadow",
        help="shadows swept by a forced torsional oscillation and the temperature drop (Fig. 11, Eq. 24)",
    )
    add_case_option(parser)
    add_json_option(parser)
    add_number_option(parser, "--theta0-deg", "base rotation amplitude theta_0 [deg] (default 5)", default=5.0)
    add_number_option(
        parser, "--frequency-ratio", "excitation frequency / first torsional frequency (default 0.95)", default=0.95
    )
    add_number_option(parser, "--damping", "modal damping ratio in (0, 1) (default 0.001)", default=0.001)
    add_number_option(
        parser,
        "--tolerance-deg",
        "shadow band half-width epsilon around the cant angle [deg] (default 0.5)",
        default=0.5,
    )
    parser.add_argument(
        "--rotation",
        choices=ROTATIONS,
        default="total",
        help="rotation that decides shadowing: in inertial space (default) or relative to the base",
    )
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    history = cross_member_shadow_history(
        load(arguments),
        amplitude=math.radians(arguments.theta0_deg),
        frequency_ratio=arguments.frequency_ratio,
        damping_ratio=arguments.damping,
        tolerance_angle=math.radians(arguments.tolerance_deg),
        rotation=arguments.rotation,
    )
    if history.shadowed:
        thermal = shadowed_segment_temperature(history)
        data = {**history.to_dict(), **thermal.to_dict(), "conclusion": cross_member_conclusion(thermal)}
    else:  # no segment is shadowed: there is no segment temperature (Eq. 24) to give
        reason = unshadowed_reason(history, arguments.theta0_deg, arguments.frequency_ratio, arguments.damping)
        data = {**history.to_dict(), "conclusion": reason}

    def render(values):
        def fraction(value):
            return "-" if value is None else f"{value:.4f}"

        lines = [
            f"excitation {values['excitation_frequency_hz']:.5f} Hz (T_q = {values['period_s']:.4f} s), "
            f"tip elastic amplification {values['tip_elastic_amplification']:.4f} ({values['modes_used']} modes), "
            f"{values['rotation']} rotation",
            f"max shadowed length {fraction(values['max_shadowed_length_fraction'])} L "
            f"(at the peak of the motion {fraction(values['peak_shadowed_length_fraction'])} L), "
            f"innermost shadowed section x/L = {fraction(values['innermost_shadowed_x_over_l'])}",
            f"longest single shadow {values['longest_section_shadow_s']:.4f} s at x/L = "
            f"{fraction(values['longest_section_shadow_x_over_l'])}; tip shadowed {values['tip_shadow_s']:.4f} s",
            *(
                [
                    f"T_0 = {values['initial_temperature_k']:.4f} K, largest drop {values['max_temperature_drop_k']:.4g} K"
                ]
                if values["shadowed"]
                else []
            ),
            values["conclusion"],
            "",
        ]
        rows = [
            (
                frame["index"],
                f"{frame['time_over_period']:.2f}",
                ", ".join(f"[{a:.3f}, {b:.3f}]" for a, b in frame["intervals_x_over_l"]) or "-",
            )
            for frame in values["frames"]
        ]
        return "\n".join(lines) + table(["frame", "t/T_q", "shadowed x/L"], rows)

    emit(data, arguments.json, render)
    return 0
