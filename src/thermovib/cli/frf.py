"""``thermovib frf``: elastic amplification against excitation frequency (Eqs. 21-23, Fig. 10)."""

from __future__ import annotations

import sys

from thermovib.cli._common import Option, add_case_option, add_json_option, add_number_option, emit, load, table
from thermovib.structure.forced import frequency_response

OPTIONS = {
    "damping_ratio": Option("--damping"),
    "frequency_min_hz": Option("--from", "Hz"),
    "frequency_max_hz": Option("--to", "Hz"),
    "points": Option("--points"),
}


def register(subparsers) -> None:
    """Add the ``frf`` command to ``subparsers``."""
    parser = subparsers.add_parser("frf", help="torsional frequency response to a base rotation (Fig. 10)")
    add_case_option(parser)
    add_json_option(parser)
    add_number_option(
        parser, "--damping", "modal damping ratio in (0, 1) (default 0.001, as in Fig. 10)", default=0.001, metavar="Z"
    )
    add_number_option(
        parser,
        "--from",
        "lowest excitation frequency [Hz] (default 0.5 f_1 of the first torsional mode)",
        metavar="HZ",
        dest="frequency_min",
    )
    add_number_option(
        parser, "--to", "highest excitation frequency [Hz] (default 3 f_1)", metavar="HZ", dest="frequency_max"
    )
    parser.add_argument(
        "--points", type=int, default=401, help="uniform grid points, refined at each peak (default 401)"
    )
    parser.set_defaults(handler=_run, options=OPTIONS)


def _progress(message: str) -> None:
    print(f"thermovib: frf: {message}", file=sys.stderr, flush=True)


def _run(arguments) -> int:
    result = frequency_response(
        load(arguments),
        damping_ratio=arguments.damping,
        frequency_min_hz=arguments.frequency_min,
        frequency_max_hz=arguments.frequency_max,
        points=arguments.points,
        progress=_progress,
    )

    def render(data):
        rows = [
            (
                peak["mode_index"],
                f"{peak['natural_frequency_hz']:.6f}",
                f"{peak['frequency_hz']:.6f}",
                f"{peak['amplification']:.5g}",
                f"{peak['max_amplification']:.5g}",
            )
            for peak in data["peaks"]
        ]
        points = data["points"]
        return (
            f"damping ratio {data['damping_ratio']:g}, {data['modes_used']} torsional modes, "
            f"{len(points)} frequencies from {points[0]['frequency_hz']:.4g} to {points[-1]['frequency_hz']:.4g} Hz\n"
            + (
                table(["mode", "f_n [Hz]", "peak [Hz]", "tip theta_E/theta_0", "max over x"], rows)
                if rows
                else "no resonance peak in this band: at this damping the tip response has no local maximum"
            )
        )

    emit(result.to_dict(), arguments.json, render)
    return 0
