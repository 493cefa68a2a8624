"""``thermovib frf``: elastic amplification against excitation frequency (Eqs. 21-23, Fig. 10)."""
from __future__ import annotations

import math

from thermovib.cli._common import add_case_option, add_json_option, check_dampings, emit, finite_float, load, require, table


def register(subparsers) -> None:
    parser = subparsers.add_parser("frf", help="torsional frequency response to a base rotation (Fig. 10)")
    add_case_option(parser)
    add_json_option(parser)
    parser.add_argument("--damping", type=finite_float("--damping"), default=0.001, metavar="Z",
                        help="modal damping ratio in (0, 1) (default 0.001, as in Fig. 10)")
    parser.add_argument("--from", dest="frequency_min", type=finite_float("--from"), metavar="HZ",
                        help="lowest excitation frequency [Hz] (default 0.5 f_1 of the first torsional mode)")
    parser.add_argument("--to", dest="frequency_max", type=finite_float("--to"), metavar="HZ",
                        help="highest excitation frequency [Hz] (default 3 f_1)")
    parser.add_argument("--points", type=int, default=401, help="uniform grid points, refined at each peak (default 401)")
    parser.set_defaults(handler=_run)


def _run(arguments) -> int:
    from thermovib.structure.forced import frequency_response

    check_dampings([arguments.damping])
    for option, value in (("--from", arguments.frequency_min), ("--to", arguments.frequency_max)):
        require(value is None or value > 0, f"{option} = {value} Hz: must be > 0")
    if arguments.frequency_min is not None and arguments.frequency_max is not None:
        require(arguments.frequency_max > arguments.frequency_min,
                f"--to = {arguments.frequency_max:g} Hz: must be > --from = {arguments.frequency_min:g} Hz")
    require(2 <= arguments.points <= 100000, f"--points = {arguments.points}: must be in [2, 100000]")
    to_omega = lambda hz: None if hz is None else 2.0 * math.pi * hz
    result = frequency_response(load(arguments), damping_ratio=arguments.damping,
                                frequency_min=to_omega(arguments.frequency_min),
                                frequency_max=to_omega(arguments.frequency_max), points=arguments.points)

    def render(data):
        rows = [(peak["mode_index"], f"{peak['natural_frequency_hz']:.6f}", f"{peak['frequency_hz']:.6f}",
                 f"{peak['amplification']:.5g}", f"{peak['max_amplification']:.5g}") for peak in data["peaks"]]
        points = data["points"]
        return (f"damping ratio {data['damping_ratio']:g}, {data['modes_used']} torsional modes, "
                f"{len(points)} frequencies from {points[0]['frequency_hz']:.4g} to {points[-1]['frequency_hz']:.4g} Hz\n"
                + table(["mode", "f_n [Hz]", "peak [Hz]", "tip theta_E/theta_0", "max over x"], rows))

    emit(result.to_dict(), arguments.json, render)
    return 0
