"""``thermovib orbit``: periodic longeron temperature over a circular orbit (beyond the paper)."""

from __future__ import annotations

import math

from thermovib.cli._common import DEGREES, Option, add_case_option, add_json_option, emit, finite_float, load
from thermovib.environment.orbit import CircularOrbit, orbit_temperature
from thermovib.geometry.shadow import member_shadow_factor

OPTIONS = {
    "orbit.altitude": Option("--altitude-km", "km", 1e-3),
    "orbit.beta_angle": Option("--beta-deg", scale=DEGREES),
    "orbit.earth_infrared_flux": Option("--earth-ir", "W/m^2"),
    "orbit.albedo": Option("--albedo"),
}


def register(subparsers) -> None:
    """Add the ``orbit`` command to ``subparsers``."""
    parser = subparsers.add_parser("orbit", help="longeron temperature over an orbit; end-of-eclipse temperature")
    add_case_option(parser)
    add_json_option(parser)
    parser.add_argument(
        "--altitude-km",
        type=finite_float("--altitude-km"),
        default=400.0,
        help="circular orbit altitude above the mean Earth radius [km] (default 400)",
    )
    parser.add_argument(
        "--beta-deg",
        type=finite_float("--beta-deg"),
        default=0.0,
        help="sun angle to the orbit plane [deg] (default 0)",
    )
    parser.add_argument(
        "--earth-ir",
        type=finite_float("--earth-ir"),
        default=237.0,
        help="Earth outgoing longwave flux [W/m^2] (default 237)",
    )
    parser.add_argument(
        "--albedo",
        type=finite_float("--albedo"),
        default=0.30,
        help="Earth albedo, fraction of the solar flux reflected, in [0, 1] (default 0.30)",
    )
    parser.add_argument(
        "--shadowed", action="store_true", help="the rear longeron behind a front one (width-averaged SHAD in daylight)"
    )
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    array = load(arguments)
    orbit = CircularOrbit(
        altitude=arguments.altitude_km * 1e3,
        beta_angle=math.radians(arguments.beta_deg),
        earth_infrared_flux=arguments.earth_ir,
        albedo=arguments.albedo,
    )
    shad = member_shadow_factor(array) if arguments.shadowed else 1.0
    result = orbit_temperature(array, orbit, shadow_factor=shad)

    def render(data):
        end = data["end_of_eclipse_temperature_k"]
        eclipse = f"end of eclipse {end:.2f} K" if end is not None and end == end else "no eclipse at this beta angle"
        return (
            f"orbit {data['altitude_m'] / 1e3:.0f} km, beta {data['beta_angle_deg']:.1f} deg: period "
            f"{data['period_s'] / 60:.2f} min, eclipse {100 * data['eclipse_fraction']:.1f} %\n"
            f"longeron (SHAD {data['shadow_factor']:.4f}): {data['minimum_temperature_k']:.2f} K to "
            f"{data['maximum_temperature_k']:.2f} K; {eclipse}"
        )

    emit(result.to_dict(), arguments.json, render)
    return 0
