"""``thermovib orbit``: periodic longeron temperature over a circular orbit (beyond the paper)."""

from __future__ import annotations

import math

from thermovib.cli._common import (
    DEGREES,
    Option,
    add_case_option,
    add_csv_option,
    add_json_option,
    add_number_option,
    add_plot_option,
    check_plot_file,
    emit,
    load,
    save_outputs,
)
from thermovib.environment.environments import environment_set, stated_orbit
from thermovib.environment.orbit import CircularOrbit, orbit_temperature
from thermovib.geometry.shadow import member_shadow_factor

OPTIONS = {
    "orbit.altitude": Option("--altitude-km", "km", 1e-3),
    "orbit.beta_angle": Option("--beta-deg", scale=DEGREES),
    "orbit.earth_infrared_flux": Option("--earth-ir", "W/m^2"),
    "orbit.albedo": Option("--albedo"),
    "environment": Option("--environment"),
}


def add_orbit_options(parser) -> None:
    """Options naming the orbit and its environment set (shared with ``eclipse-exit``)."""
    add_number_option(
        parser,
        "--altitude-km",
        "circular orbit altitude above the mean Earth radius [km] (default: the case's orbit, else 400)",
    )
    add_number_option(
        parser,
        "--beta-deg",
        "sun angle to the orbit plane [deg] (default: the case's orbit, from its elements or TLE, else 0)",
    )
    parser.add_argument(
        "--environment",
        metavar="SET",
        help="named environment set: nominal, hot, cold or one the case defines (default: the case's, else nominal)",
    )
    add_number_option(
        parser, "--earth-ir", "Earth outgoing longwave flux [W/m^2] (default: the environment set's; nominal 237)"
    )
    add_number_option(
        parser,
        "--albedo",
        "Earth albedo, fraction of the solar flux reflected, in [0, 1] (default: the environment set's; nominal 0.30)",
    )


def orbit_from_arguments(array, arguments) -> CircularOrbit:
    """The orbit of the case, with the options given on the command line in place of its values."""
    stated = stated_orbit(array) if arguments.altitude_km is None or arguments.beta_deg is None else None
    heating = environment_set(array, arguments.environment)
    return CircularOrbit(
        altitude=arguments.altitude_km * 1e3 if arguments.altitude_km is not None else stated.altitude,  # type: ignore[union-attr]
        beta_angle=math.radians(arguments.beta_deg) if arguments.beta_deg is not None else stated.beta_angle,  # type: ignore[union-attr]
        earth_infrared_flux=arguments.earth_ir if arguments.earth_ir is not None else heating.earth_infrared_flux,
        albedo=arguments.albedo if arguments.albedo is not None else heating.albedo,
        solar_flux=heating.solar_flux,
        set_name=heating.name,
    )


def register(subparsers) -> None:
    """Add the ``orbit`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "orbit", help="longeron temperature over an orbit: umbra, penumbra, Earth view factors, sunrise temperature"
    )
    add_case_option(parser)
    add_json_option(parser)
    add_orbit_options(parser)
    parser.add_argument(
        "--shadowed", action="store_true", help="the rear longeron behind a front one (width-averaged SHAD in daylight)"
    )
    add_csv_option(parser, "the temperature over one orbit")
    add_plot_option(parser, "the temperature plot")
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    array = load(arguments)
    orbit = orbit_from_arguments(array, arguments)
    shad = member_shadow_factor(array) if arguments.shadowed else 1.0
    result = orbit_temperature(array, orbit, shadow_factor=shad)
    save_outputs(arguments.csv, result.to_table, arguments.plot, result.plot)

    def render(data):
        sunrise = data["sunrise_temperature_k"]
        if data["eclipse_fraction"] == 0:
            eclipse = "no eclipse at this beta angle"
            temperature = "no sunrise (no eclipse)"
        else:
            eclipse = (
                f"umbra {data['umbra_duration_s'] / 60:.2f} min ({100 * data['umbra_fraction']:.2f} %), "
                f"penumbra {data['penumbra_duration_s']:.2f} s at each transition"
            )
            if data["umbra_duration_s"] == 0:
                eclipse += (
                    f" (penumbra only: at least {100 * data['minimum_visible_fraction']:.1f} % of the sun visible)"
                )
            temperature = f"sunrise {sunrise:.2f} K"
        low, high = data["view_factor_range"]
        return (
            f"orbit {data['altitude_m'] / 1e3:.6g} km, beta {data['beta_angle_deg']:.2f} deg, "
            f"{data['environment_set'] or 'given'} environment (q_s {data['solar_flux_w_m2']:.6g} W/m^2, albedo "
            f"{data['albedo']:.3g}, Earth IR {data['earth_infrared_flux_w_m2']:.4g} W/m^2): period "
            f"{data['period_s'] / 60:.2f} min\n"
            f"eclipse: {eclipse}\n"
            f"Earth view factor of the four longeron faces, summed: {low:.4f} to {high:.4f}\n"
            f"longeron (SHAD {data['shadow_factor']:.4f}): {data['minimum_temperature_k']:.2f} K to "
            f"{data['maximum_temperature_k']:.2f} K; {temperature}"
        )

    emit(result.to_dict(), arguments.json, render)
    return 0
