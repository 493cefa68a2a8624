"""Named orbital heating sets (nominal, hot, cold) and the orbit a case states.

A case may carry an ``[environment]`` table (:class:`thermovib.config.Environment`): the orbit
(altitude and beta angle, classical elements and a date, or a two-line element set) and named
sets of the solar flux, the Earth albedo and the Earth infrared flux. Sets given in the case
replace the built-in ones below of the same name; without the table the case uses the nominal
set and a 400 km orbit at beta = 0.

Built-in sets (beyond the paper, which neglects Earth heating; replace them by the mission's own
design environment):

``nominal``
    q_s = the case's ``sun.flux`` (Table 1: 1390 W/m^2), albedo 0.30, q_IR = 237 W/m^2: the
    global, annual means of the Earth's radiation budget (Bond albedo about 0.30 and outgoing
    longwave radiation about 237-240 W/m^2; e.g. Gilmore, *Spacecraft Thermal Control Handbook*,
    Vol. I, 2nd ed., Aerospace Press 2002, ch. 2; Wild et al., Clim. Dyn. 40, 2013).
``hot``
    q_s = 1414 W/m^2 (perihelion, Gilmore Table 2.1), albedo 0.35, q_IR = 260 W/m^2.
``cold``
    q_s = 1322 W/m^2 (aphelion, Gilmore Table 2.1), albedo 0.25, q_IR = 215 W/m^2.

The hot and cold albedo and infrared values are representative orbit-average extremes for low-
and mid-inclination orbits of the kind tabulated, by averaging time and inclination, in
Anderson, Justus and Batts, "Guidelines for the Selection of Near-Earth Thermal Environment
Parameters for Spacecraft Design", NASA/TM-2001-211221, rounded; a design should take its own
values from those tables (they depend on the averaging time matched to the thermal time
constant of the part).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from thermovib.config import EnvironmentSet, OrbitStatement, SolarArray, degrees
from thermovib.environment.elements import beta_angle_from_elements, tle_orbit
from thermovib.environment.solar_position import parse_date
from thermovib.errors import InputError

_GILMORE = "Gilmore, Spacecraft Thermal Control Handbook, Vol. I, 2nd ed. (2002), ch. 2"
_ANDERSON = "Anderson, Justus & Batts, NASA/TM-2001-211221 (representative orbit-average extremes, rounded)"

BUILT_IN_SETS: dict[str, EnvironmentSet] = {
    "nominal": EnvironmentSet(
        "nominal",
        albedo=0.30,
        earth_infrared_flux=237.0,
        source=f"solar flux: the case's sun.flux; albedo 0.30 and Earth IR 237 W/m^2: global annual means ({_GILMORE})",
    ),
    "hot": EnvironmentSet(
        "hot",
        albedo=0.35,
        earth_infrared_flux=260.0,
        solar_flux=1414.0,
        source=f"solar flux at perihelion ({_GILMORE}, Table 2.1); albedo and Earth IR: {_ANDERSON}",
    ),
    "cold": EnvironmentSet(
        "cold",
        albedo=0.25,
        earth_infrared_flux=215.0,
        solar_flux=1322.0,
        source=f"solar flux at aphelion ({_GILMORE}, Table 2.1); albedo and Earth IR: {_ANDERSON}",
    ),
}
"""The built-in sets by name (module docstring)."""

DEFAULT_ALTITUDE = 4.0e5
"""Altitude of a case that states no orbit [m]: the Space Station's, about 400 km."""


def environment_sets(array: SolarArray) -> dict[str, EnvironmentSet]:
    """Every set available to ``array``: the built-in ones, replaced or extended by the case's, solar flux resolved."""
    sets = dict(BUILT_IN_SETS)
    if array.environment is not None:
        sets.update({item.name: item for item in array.environment.sets})
    return {
        name: item if item.solar_flux is not None else replace(item, solar_flux=array.sun.flux)
        for name, item in sets.items()
    }


def environment_set(array: SolarArray, name: str | None = None) -> EnvironmentSet:
    """The set ``name`` (default: the one the case selects, else ``nominal``), its solar flux resolved."""
    sets = environment_sets(array)
    if name is None:
        name = array.environment.selected if array.environment is not None else "nominal"
    if name not in sets:
        raise InputError(
            f"environment = {name!r}: no such set; available: {', '.join(sets)}",
            field="environment",
            value=name,
            allowed=f"must be one of {', '.join(sets)}",
        )
    return sets[name]


@dataclass(frozen=True)
class StatedOrbit:
    """The circular orbit a case states, resolved to an altitude and a beta angle.

    Attributes
    ----------
    altitude : float
        [m].
    beta_angle : float
        [rad].
    how : str
        ``"default"``, ``"beta angle"``, ``"elements"`` or ``"tle"``.
    statement : OrbitStatement
    details : dict
        What the resolution found (TLE epoch, osculating inclination and node, ...).
    """

    altitude: float
    beta_angle: float
    how: str
    statement: OrbitStatement
    details: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """Plain data (SI units, angles in degrees)."""
        return {
            "altitude_m": self.altitude,
            "beta_angle_deg": degrees(self.beta_angle),
            "from": self.how,
            "source": self.statement.source,
            **self.details,
        }


def stated_orbit(array: SolarArray) -> StatedOrbit:
    """Altitude and beta angle of the case's orbit (module docstring; :mod:`thermovib.environment.elements`)."""
    statement = array.environment.orbit if array.environment is not None else OrbitStatement()
    altitude = statement.altitude if statement.altitude is not None else DEFAULT_ALTITUDE
    if statement.tle is not None:
        moment = parse_date(statement.date, "environment.orbit.date") if statement.date is not None else None
        tle = tle_orbit(*statement.tle, moment)
        details = {
            "tle_epoch_julian_date": tle.epoch_julian_date,
            "julian_date": tle.julian_date,
            "inclination_deg": degrees(tle.inclination),
            "ascending_node_deg": degrees(tle.ascending_node),
        }
        return StatedOrbit(tle.altitude, tle.beta_angle, "tle", statement, details)
    if statement.inclination is not None and statement.ascending_node is not None and statement.date is not None:
        moment = parse_date(statement.date, "environment.orbit.date")
        beta = beta_angle_from_elements(statement.inclination, statement.ascending_node, moment)
        return StatedOrbit(altitude, beta, "elements", statement, {"date": statement.date})
    if statement.beta_angle is not None:
        return StatedOrbit(altitude, statement.beta_angle, "beta angle", statement, {})
    return StatedOrbit(altitude, 0.0, "default", statement, {})
