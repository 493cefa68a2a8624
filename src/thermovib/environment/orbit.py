"""Orbital heating of a longeron (Eq. 1): sun with eclipse, Earth infrared and albedo.

Beyond the paper. Thornton, Chini & Gulik start the coupled analysis at the night-to-day transition
and neglect Earth heating (Eq. 1 has q_e and q_a, but the analyses use the solar term only).
This module supplies what that transition starts from: the longeron temperature history over a
circular orbit, and so the end-of-eclipse temperature used as the initial temperature of the
radiation model of Eq. (26).

Model (stated so it can be defended and replaced):

* circular orbit of altitude h about a spherical Earth; beta is the angle between the sun line
  and the orbit plane; the Earth's shadow is a cylinder, so the eclipse half-angle phi_e obeys
  cos(phi_e) = sqrt(h^2 + 2 R_E h) / (r cos beta) (e.g. Gilmore, Spacecraft Thermal Control
  Handbook, 2nd ed., ch. 2), and there is no eclipse when |beta| >= asin(R_E / r);
* the array tracks the sun: in daylight the sun-facing longeron face of width d receives
  SHAD * q_s at normal incidence (Eq. 24, theta_s = 0);
* one longeron face looks at the Earth with the flat-plate view factor F = (R_E / r)^2 (nadir
  facing, an upper bound for other attitudes); it absorbs eps * F * q_IR of Earth infrared and
  alpha * F * A * q_s * max(cos u cos beta, 0) of albedo, u the orbit angle from orbit noon;
* the member is isothermal and radiates from its four faces (4 d, as in Eq. 24).

Then rho c d dT/dt = alpha SHAD q_s [day] + eps F q_IR + alpha F A q_s max(cos u cos beta, 0)
- 4 sigma eps T^4, integrated over orbits until it is periodic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from thermovib import validation
from thermovib.config import STEFAN_BOLTZMANN, SolarArray
from thermovib.errors import ConvergenceError
from thermovib.parallel_member.thermal import heat_capacity
from thermovib.plotting import environment as environment_plots
from thermovib.results import Result, Table

EARTH_RADIUS = 6.371e6
"""Mean Earth radius [m] (IUGG)."""

EARTH_GRAVITATIONAL_PARAMETER = 3.986004418e14
"""GM of the Earth [m^3/s^2] (IERS)."""


@dataclass(frozen=True)
class CircularOrbit:
    """A circular Earth orbit and the Earth's radiation environment.

    Attributes
    ----------
    altitude : float
        h [m], > 0.
    beta_angle : float
        Angle between the sun line and the orbit plane [rad], |beta| < 90 deg.
    earth_infrared_flux : float
        Earth outgoing longwave radiation q_IR [W/m^2], >= 0.
    albedo : float
        Earth albedo A [-], in [0, 1].

    Defaults: a 400 km orbit at beta = 0 (longest eclipse), the global-mean outgoing longwave
    radiation 237 W/m^2 and Bond albedo 0.30 (e.g. Gilmore, Table 2.2 orbit-average values).
    """

    altitude: float
    beta_angle: float
    earth_infrared_flux: float
    albedo: float

    def __post_init__(self) -> None:
        for name, rule, unit in (
            ("altitude", "positive", "m"),
            ("beta_angle", "angle", "rad"),
            ("earth_infrared_flux", "nonnegative", "W/m^2"),
            ("albedo", "shadow_factor", ""),
        ):
            object.__setattr__(self, name, validation.checked(getattr(self, name), f"orbit.{name}", rule, unit))

    @property
    def radius(self) -> float:
        """Orbit radius r = R_E + h [m]."""
        return EARTH_RADIUS + self.altitude

    @property
    def period(self) -> float:
        """Orbital period 2 pi sqrt(r^3 / GM) [s]."""
        return 2.0 * math.pi * math.sqrt(self.radius**3 / EARTH_GRAVITATIONAL_PARAMETER)

    @property
    def view_factor(self) -> float:
        """Flat plate facing nadir to the Earth, (R_E / r)^2 [-]."""
        return (EARTH_RADIUS / self.radius) ** 2

    @property
    def eclipse_fraction(self) -> float:
        """Fraction of the orbit in the Earth's (cylindrical) shadow [-]."""
        if abs(self.beta_angle) >= math.asin(EARTH_RADIUS / self.radius):
            return 0.0
        ratio = math.sqrt(self.altitude**2 + 2.0 * EARTH_RADIUS * self.altitude) / (
            self.radius * math.cos(self.beta_angle)
        )
        return math.acos(min(ratio, 1.0)) / math.pi


def default_orbit() -> CircularOrbit:
    """400 km, beta = 0, q_IR = 237 W/m^2, albedo 0.30: a Space-Station-like worst eclipse."""
    return CircularOrbit(altitude=4.0e5, beta_angle=0.0, earth_infrared_flux=237.0, albedo=0.30)


@dataclass(frozen=True)
class OrbitTemperature(Result):
    """Periodic longeron temperature over one orbit.

    Attributes
    ----------
    array : SolarArray
    time : numpy.ndarray
        Time from orbit noon [s], one period.
    temperature : numpy.ndarray
        Longeron temperature [K].
    sunlit : numpy.ndarray of bool
        Whether the orbit point is in daylight.
    end_of_eclipse_temperature : float
        Temperature at the night-to-day transition [K]: where the paper's analyses start (nan
        when the orbit has no eclipse).
    maximum_temperature, minimum_temperature : float
        Extremes over the period [K].
    eclipse_fraction : float
        Fraction of the orbit in eclipse [-].
    period : float
        Orbital period [s].
    shadow_factor : float
        SHAD on the member in daylight [-].
    orbits_to_periodic : int
        Orbits integrated before the cycle repeated within the tolerance.
    orbit : CircularOrbit
    """

    array: SolarArray = field(repr=False)
    time: np.ndarray
    temperature: np.ndarray
    sunlit: np.ndarray
    end_of_eclipse_temperature: float
    maximum_temperature: float
    minimum_temperature: float
    eclipse_fraction: float
    period: float
    shadow_factor: float
    orbits_to_periodic: int
    orbit: CircularOrbit

    def summary(self) -> dict[str, Any]:
        return {
            "altitude_m": self.orbit.altitude,
            "beta_angle_deg": math.degrees(self.orbit.beta_angle),
            "period_s": self.period,
            "eclipse_fraction": self.eclipse_fraction,
            "shadow_factor": self.shadow_factor,
            "end_of_eclipse_temperature_k": self.end_of_eclipse_temperature,
            "maximum_temperature_k": self.maximum_temperature,
            "minimum_temperature_k": self.minimum_temperature,
            "orbits_to_periodic": self.orbits_to_periodic,
        }

    def details(self) -> dict[str, Any]:
        return {
            "history": [
                {"time_s": float(t), "temperature_k": float(T), "sunlit": bool(s)}
                for t, T, s in zip(self.time[::10], self.temperature[::10], self.sunlit[::10])
            ]
        }

    def to_table(self) -> Table:
        return Table.of(
            [
                ("time_s", "s", "time from orbit noon"),
                ("temperature_k", "K", "longeron temperature"),
                ("sunlit", "", "in daylight"),
            ],
            [self.time, self.temperature, self.sunlit],
        )

    def plot(self, ax: Any = None) -> Any:
        """Temperature over one orbit, eclipse shaded."""
        return environment_plots.plot_orbit_temperature(self, ax=ax)


def orbit_temperature(
    array: SolarArray,
    orbit: CircularOrbit | None = None,
    *,
    shadow_factor: float = 1.0,
    tolerance: float = 1e-6,
    max_orbits: int = 200,
    points: int = 2001,
) -> OrbitTemperature:
    """Periodic temperature of a longeron over a circular orbit.

    Parameters
    ----------
    array : SolarArray
        Longeron properties (rho, c, alpha, eps, d) and the solar flux.
    orbit : CircularOrbit, optional
        Default :func:`default_orbit`.
    shadow_factor : float, optional
        SHAD on the member in daylight (1 for a front longeron, the width-averaged SHAD for one
        behind another).
    tolerance : float, optional
        The cycle is periodic when the temperature at orbit noon changes by less than
        ``tolerance`` K from one orbit to the next.
    max_orbits : int, optional
        ConvergenceError beyond this many orbits.
    points : int, optional
        Samples of the returned period.

    Returns
    -------
    OrbitTemperature
    """
    orbit = default_orbit() if orbit is None else orbit
    shadow_factor = validation.checked(shadow_factor, "shadow_factor", "shadow_factor")
    longeron, sun = array.longeron, array.sun
    capacity = heat_capacity(array)
    period, half_eclipse = orbit.period, math.pi * orbit.eclipse_fraction
    earth = orbit.view_factor * (longeron.emissivity * orbit.earth_infrared_flux)
    albedo = orbit.view_factor * longeron.absorptivity * orbit.albedo * sun.flux * math.cos(orbit.beta_angle)
    radiation = 4.0 * STEFAN_BOLTZMANN * longeron.emissivity

    def sunlit(angle):
        wrapped = np.mod(angle, 2.0 * math.pi)
        return np.abs(wrapped - math.pi) > half_eclipse

    def rate(time, temperature):
        angle = 2.0 * math.pi * time / period
        solar = longeron.absorptivity * shadow_factor * sun.flux * sunlit(angle)
        return (solar + earth + albedo * max(math.cos(angle), 0.0) - radiation * temperature**4) / capacity

    # Integrate piecewise between the eclipse entry/exit so the discontinuous flux never falls inside a step.
    entry, exit_ = (math.pi - half_eclipse) / (2 * math.pi) * period, (math.pi + half_eclipse) / (2 * math.pi) * period
    breaks = [0.0, entry, exit_, period] if half_eclipse > 0 else [0.0, period]
    temperature = ((longeron.absorptivity * shadow_factor * sun.flux + earth) / radiation) ** 0.25
    orbits = 0
    while orbits < max_orbits:
        orbits += 1
        start = temperature
        times = []
        for low, high in zip(breaks[:-1], breaks[1:]):
            if high <= low:
                continue
            solution = solve_ivp(
                rate, (low, high), [temperature], method="LSODA", rtol=1e-10, atol=1e-8, dense_output=True
            )
            if not solution.success:
                raise ConvergenceError(f"orbit temperature integration failed: {solution.message}")
            times.append((low, high, solution.sol))
            temperature = float(solution.y[0, -1])
        if abs(temperature - start) < tolerance:
            break
    if abs(temperature - start) >= tolerance:
        raise ConvergenceError(f"orbit temperature not periodic within {tolerance} K after {max_orbits} orbits")
    grid = np.linspace(0.0, period, points)
    history = np.empty_like(grid)
    for low, high, sol in times:
        inside = (grid >= low) & (grid <= high)
        history[inside] = sol(grid[inside])[0]
    lit = sunlit(2.0 * math.pi * grid / period)
    end_of_eclipse = float(times[1][2](exit_)[0]) if half_eclipse > 0 else float("nan")
    return OrbitTemperature(
        array=array,
        time=grid,
        temperature=history,
        sunlit=lit,
        end_of_eclipse_temperature=end_of_eclipse,
        maximum_temperature=float(history.max()),
        minimum_temperature=float(np.nanmin([history.min(), end_of_eclipse])),
        eclipse_fraction=orbit.eclipse_fraction,
        period=period,
        shadow_factor=shadow_factor,
        orbits_to_periodic=orbits,
        orbit=orbit,
    )
