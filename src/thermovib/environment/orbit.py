"""Orbital heating of a longeron (Eq. 1): sun with a conical eclipse, Earth infrared and albedo.

Beyond the paper. Thornton, Chini & Gulik start the coupled analysis at the night-to-day transition
and neglect Earth heating (Eq. 1 has q_e and q_a, but the analyses use the solar term only).
This module supplies what that transition starts from: the longeron temperature history over a
circular orbit, and so the sunrise temperature, the initial temperature of every model that
needs one (:func:`sunrise_temperature`).

Model (stated so it can be defended and replaced):

* circular orbit of radius r = R_E + h about a spherical Earth; beta is the angle between the
  sun line and the orbit plane; u the orbit angle from orbit noon, u = 2 pi t / period;
* the Earth's shadow is conical: the sunlit face receives nu(u) SHAD q_s, nu the visible fraction
  of the solar disk (:mod:`thermovib.environment.eclipse`: umbra, penumbra, full sun);
* the array tracks the sun with its truss axis normal to the sun line, in the plane of the sun
  line and the orbit normal (the alpha/beta solar-array joints of a station). The square
  longeron of width d then has faces whose outward normals are +s, -s and +-(a x s), a the
  truss axis, and face k sees the Earth through the flat-plate view factor F_k(u) of
  :func:`~thermovib.environment.view_factors.plate_view_factor` (full and partial view), with
  cos(lambda) = -cos(beta) cos(u) for +s, +cos(beta) cos(u) for -s and -+sin(u) for +-(a x s);
* Earth infrared eps q_IR sum_k F_k, and albedo alpha A q_s max(cos zeta, 0) sum_k F_k with the
  solar zenith angle at the sub-satellite point cos(zeta) = cos(beta) cos(u) (the usual
  cosine fall-off; Gilmore, *Spacecraft Thermal Control Handbook*, Vol. I, 2nd ed., 2002, ch. 2);
* the member is isothermal and radiates from its four faces (4 d, as in Eq. 24).

Then rho c d dT/dt = alpha SHAD nu q_s + eps q_IR sum F_k + alpha A q_s max(cos zeta, 0) sum F_k
- 4 sigma eps T^4, integrated over orbits until it is periodic.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from thermovib import validation
from thermovib.config import STEFAN_BOLTZMANN, SolarArray, degrees
from thermovib.environment.eclipse import (
    EARTH_GRAVITATIONAL_PARAMETER,
    EARTH_RADIUS,
    MAXIMUM_ORBIT_RADIUS,
    EclipseEvents,
    ShadowGeometry,
    cylindrical_eclipse_fraction,
    eclipse_events,
)
from thermovib.environment.environments import environment_set, stated_orbit
from thermovib.environment.view_factors import plate_view_factor
from thermovib.errors import ConvergenceError, InputError
from thermovib.plotting import environment as environment_plots
from thermovib.results import Result, Table

__all__ = [
    "EARTH_GRAVITATIONAL_PARAMETER",
    "EARTH_RADIUS",
    "MAXIMUM_ALTITUDE",
    "CircularOrbit",
    "OrbitTemperature",
    "case_orbit",
    "default_orbit",
    "face_view_factors",
    "orbit_temperature",
    "sunrise_temperature",
]

MAXIMUM_ALTITUDE = MAXIMUM_ORBIT_RADIUS - EARTH_RADIUS
"""Largest altitude accepted [m] (the Earth's Hill sphere, :data:`~thermovib.environment.eclipse.MAXIMUM_ORBIT_RADIUS`)."""

MINIMUM_ALTITUDE = 1.0e5
"""Smallest altitude accepted [m]: 100 km, the Karman line, below which no orbit lasts. It also
catches an altitude in km written into a case file, which gives it in m (400 for 400 km)."""


@dataclass(frozen=True)
class CircularOrbit:
    """A circular Earth orbit and the Earth's radiation environment.

    Attributes
    ----------
    altitude : float
        h [m], in (0, :data:`MAXIMUM_ALTITUDE`].
    beta_angle : float
        Angle between the sun line and the orbit plane [rad], |beta| < 90 deg.
    earth_infrared_flux : float
        Earth outgoing longwave radiation q_IR [W/m^2], >= 0.
    albedo : float
        Earth albedo A [-], in [0, 1].
    solar_flux : float or None
        q_s [W/m^2], > 0; None: the case's ``sun.flux``.
    set_name : str
        The environment set the fluxes come from ("" when given directly).

    Defaults (:func:`default_orbit`): a 400 km orbit at beta = 0 (longest eclipse) in the nominal
    set (:mod:`thermovib.environment.environments`).
    """

    altitude: float
    beta_angle: float
    earth_infrared_flux: float
    albedo: float
    solar_flux: float | None = None
    set_name: str = ""

    def __post_init__(self) -> None:
        # The altitude's rule is its range below (a negative one is under 100 km too).
        object.__setattr__(self, "altitude", validation.number(self.altitude, "orbit.altitude"))
        for name, rule, unit in (
            ("beta_angle", "angle", "rad"),
            ("earth_infrared_flux", "nonnegative", "W/m^2"),
            ("albedo", "shadow_factor", ""),
        ):
            object.__setattr__(self, name, validation.checked(getattr(self, name), f"orbit.{name}", rule, unit))
        if self.altitude < MINIMUM_ALTITUDE:
            allowed = (
                f"must be at least {MINIMUM_ALTITUDE / 1e3:.6g} km = {MINIMUM_ALTITUDE:.6g} m (no orbit lasts "
                "below the Karman line; a case file gives the altitude in m, --altitude-km in km)"
            )
            raise InputError(
                f"orbit.altitude = {self.altitude:.6g} m: {allowed}",
                field="orbit.altitude",
                value=self.altitude,
                allowed=allowed,
            )
        if self.altitude > MAXIMUM_ALTITUDE:
            allowed = (
                f"must be at most {MAXIMUM_ALTITUDE / 1e3:.6g} km = {MAXIMUM_ALTITUDE:.6g} m "
                "(beyond the Earth's Hill sphere there is no Earth orbit)"
            )
            raise InputError(
                f"orbit.altitude = {self.altitude:.6g} m: {allowed}",
                field="orbit.altitude",
                value=self.altitude,
                allowed=allowed,
            )
        if self.solar_flux is not None:
            object.__setattr__(
                self, "solar_flux", validation.checked(self.solar_flux, "orbit.solar_flux", "positive", "W/m^2")
            )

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
        """Flat plate facing nadir to the Earth, (R_E / r)^2 [-] (the largest face view factor)."""
        return (EARTH_RADIUS / self.radius) ** 2

    @property
    def eclipse_fraction(self) -> float:
        """Fraction of the orbit in a cylindrical Earth shadow [-]: the limit of the conical model, mid-penumbra."""
        return cylindrical_eclipse_fraction(self.radius, self.beta_angle)

    def shadow(self, array: SolarArray) -> ShadowGeometry:
        """The conical-shadow geometry of this orbit about the case's sun."""
        return ShadowGeometry.of(radius=self.radius, beta_angle=self.beta_angle, sun=array.sun)

    def flux(self, array: SolarArray) -> float:
        """q_s [W/m^2]: this orbit's solar flux, or the case's."""
        return array.sun.flux if self.solar_flux is None else self.solar_flux


def default_orbit() -> CircularOrbit:
    """400 km, beta = 0, q_IR = 237 W/m^2, albedo 0.30: a Space-Station-like worst eclipse (nominal set)."""
    return CircularOrbit(altitude=4.0e5, beta_angle=0.0, earth_infrared_flux=237.0, albedo=0.30, set_name="nominal")


def case_orbit(array: SolarArray, set_name: str | None = None) -> CircularOrbit:
    """The orbit the case states (default 400 km, beta = 0) in its selected environment set, or ``set_name``."""
    orbit = stated_orbit(array)
    heating = environment_set(array, set_name)
    return CircularOrbit(
        altitude=orbit.altitude,
        beta_angle=orbit.beta_angle,
        earth_infrared_flux=heating.earth_infrared_flux,
        albedo=heating.albedo,
        solar_flux=heating.solar_flux,
        set_name=heating.name,
    )


def face_view_factors(orbit: CircularOrbit, orbit_angle) -> np.ndarray:
    """View factors to the Earth of the four longeron faces of a sun-tracking array [-].

    Parameters
    ----------
    orbit : CircularOrbit
    orbit_angle : array_like
        u from orbit noon [rad].

    Returns
    -------
    numpy.ndarray
        Shape (4, ...): the faces with outward normals +s (sunlit), -s, +(a x s), -(a x s)
        (module docstring).
    """
    angle = np.asarray(orbit_angle, dtype=float)
    ratio = orbit.radius / EARTH_RADIUS
    cos_beta = math.cos(orbit.beta_angle)
    cosines = np.stack(
        [-cos_beta * np.cos(angle), cos_beta * np.cos(angle), -np.sin(angle), np.sin(angle)]
    )  # cos(lambda) of each normal with nadir -r_hat
    return plate_view_factor(ratio, np.arccos(np.clip(cosines, -1.0, 1.0)))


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
    visible_fraction : numpy.ndarray
        Visible fraction nu of the solar disk [-].
    view_factor : numpy.ndarray
        Sum of the four faces' view factors to the Earth [-].
    end_of_eclipse_temperature : float
        The sunrise temperature [K]: at the end of the umbra, where the sun starts to emerge, or
        at orbit midnight (deepest shadow) for an orbit with penumbra only; nan without eclipse.
    maximum_temperature, minimum_temperature : float
        Extremes over the period [K], refined where dT/dt = 0 (not read off the ``time`` grid).
    events : EclipseEvents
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
    visible_fraction: np.ndarray
    view_factor: np.ndarray
    end_of_eclipse_temperature: float
    maximum_temperature: float
    minimum_temperature: float
    events: EclipseEvents
    period: float
    shadow_factor: float
    orbits_to_periodic: int
    orbit: CircularOrbit

    @property
    def sunlit(self) -> np.ndarray:
        """Whether any of the solar disk is visible (bool array)."""
        return self.visible_fraction > 0.0

    @property
    def sunrise_temperature(self) -> float:
        """The same as :attr:`end_of_eclipse_temperature` [K]."""
        return self.end_of_eclipse_temperature

    @property
    def eclipse_fraction(self) -> float:
        """Fraction of the orbit with any part of the sun hidden [-] (first to last contact)."""
        return self.events.eclipse_fraction

    def summary(self) -> dict[str, Any]:
        events = self.events
        return {
            "altitude_m": self.orbit.altitude,
            "beta_angle_deg": degrees(self.orbit.beta_angle),
            "environment_set": self.orbit.set_name,
            "solar_flux_w_m2": self.orbit.flux(self.array),
            "albedo": self.orbit.albedo,
            "earth_infrared_flux_w_m2": self.orbit.earth_infrared_flux,
            "period_s": self.period,
            "eclipse_fraction": events.eclipse_fraction,
            "umbra_fraction": events.umbra_fraction,
            "umbra_duration_s": events.umbra_duration,
            "penumbra_duration_s": events.penumbra_duration,
            "minimum_visible_fraction": events.minimum_visible_fraction,
            "view_factor_range": [float(self.view_factor.min()), float(self.view_factor.max())],
            "shadow_factor": self.shadow_factor,
            "sunrise_temperature_k": self.end_of_eclipse_temperature,
            "maximum_temperature_k": self.maximum_temperature,
            "minimum_temperature_k": self.minimum_temperature,
            "orbits_to_periodic": self.orbits_to_periodic,
        }

    def details(self) -> dict[str, Any]:
        return {
            "history": [
                {
                    "time_s": float(t),
                    "temperature_k": float(T),
                    "visible_fraction": float(v),
                    "view_factor": float(f),
                }
                for t, T, v, f in zip(
                    self.time[::10], self.temperature[::10], self.visible_fraction[::10], self.view_factor[::10]
                )
            ]
        }

    def to_table(self) -> Table:
        return Table.of(
            [
                ("time_s", "s", "time from orbit noon"),
                ("temperature_k", "K", "longeron temperature"),
                ("visible_fraction", "", "visible fraction of the solar disk"),
                ("view_factor", "", "sum of the four faces' view factors to the Earth"),
                ("sunlit", "", "any of the sun visible"),
            ],
            [self.time, self.temperature, self.visible_fraction, self.view_factor, self.sunlit],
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
    """Periodic temperature of a longeron over a circular orbit (module docstring).

    Parameters
    ----------
    array : SolarArray
        Longeron properties (rho, c, alpha, eps, d), the solar flux and the solar disk.
    orbit : CircularOrbit, optional
        Default :func:`case_orbit` (the case's orbit and environment set).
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
    orbit = case_orbit(array) if orbit is None else orbit
    shadow_factor = validation.checked(shadow_factor, "shadow_factor", "shadow_factor")
    longeron = array.longeron
    flux = orbit.flux(array)
    capacity = array.longeron_heat_capacity
    geometry = orbit.shadow(array)
    events = eclipse_events(geometry)
    period = orbit.period
    radiation = 4.0 * STEFAN_BOLTZMANN * longeron.emissivity
    cos_beta = math.cos(orbit.beta_angle)

    def absorbed(time):
        angle = 2.0 * math.pi * np.asarray(time, dtype=float) / period
        view = np.sum(face_view_factors(orbit, angle), axis=0)
        solar = longeron.absorptivity * shadow_factor * flux * geometry.visible_fraction(angle)
        albedo = longeron.absorptivity * orbit.albedo * flux * np.maximum(cos_beta * np.cos(angle), 0.0)
        return solar + (longeron.emissivity * orbit.earth_infrared_flux + albedo) * view, view

    # Absorbed flux tabulated once (dense in the penumbrae, contacts as nodes) and interpolated
    # linearly: relative error below 1e-6 of the flux, and one cheap call per integrator step.
    breaks = [0.0, *events.breakpoints(), period]
    nodes = [np.linspace(0.0, period, 8001)]
    nodes += [np.linspace(low, high, 201) for low, high in zip(breaks[:-1], breaks[1:]) if high - low < 0.01 * period]
    table_time = np.unique(np.concatenate([*nodes, breaks]))
    table_flux = absorbed(table_time)[0]

    def rate(time, temperature):
        return (np.interp(time, table_time, table_flux) - radiation * temperature**4) / capacity

    def one_orbit(initial: float, dense: bool = False):
        temperature, pieces = initial, []
        for low, high in zip(breaks[:-1], breaks[1:]):  # piecewise: no kink of nu(t) inside a step
            if high <= low:
                continue
            solution = solve_ivp(
                rate, (low, high), [temperature], method="LSODA", rtol=1e-10, atol=1e-8, dense_output=dense
            )
            if not solution.success:
                raise ConvergenceError(f"orbit temperature integration failed: {solution.message}")
            pieces.append((low, high, solution.sol))
            temperature = float(solution.y[0, -1])
        return temperature, pieces

    # The periodic cycle is the fixed point of the one-orbit map P: secant iterations on P(T) - T.
    previous = float((table_flux[0] / radiation) ** 0.25)
    previous_gap = one_orbit(previous)[0] - previous
    current = previous + previous_gap
    orbits = 1
    while True:
        orbits += 1
        gap = one_orbit(current)[0] - current
        if abs(gap) < tolerance:
            break
        if orbits >= max_orbits or gap == previous_gap:
            raise ConvergenceError(f"orbit temperature not periodic within {tolerance} K after {orbits} orbits")
        previous, current, previous_gap = current, current - gap * (current - previous) / (gap - previous_gap), gap
    _, pieces = one_orbit(current, dense=True)

    def evaluate(times):
        times = np.atleast_1d(np.asarray(times, dtype=float))
        out = np.empty_like(times)
        for low, high, sol in pieces:
            inside = (times >= low) & (times <= high)
            if np.any(inside):
                out[inside] = sol(times[inside])[0]
        return out

    node_values = evaluate(table_time)

    def extreme(sign: float) -> float:
        """The largest (sign 1) or smallest (sign -1) temperature of the cycle [K]: the best of the
        flux table's nodes (dense in the penumbrae), refined to where dT/dt = 0 beside it."""
        best = int(np.argmax(sign * node_values))
        found = float(node_values[best])

        def slope(time: float) -> float:
            return float(rate(time, evaluate(time)[0]))

        for low, high in ((best - 1, best), (best, best + 1)):
            if low < 0 or high >= table_time.size:
                continue
            left, right = float(table_time[low]), float(table_time[high])
            if slope(left) * slope(right) < 0:
                where = brentq(slope, left, right, xtol=1e-12 * period)
                found = max(found, float(evaluate(where)[0]), key=lambda value: sign * value)
        return found

    grid = np.linspace(0.0, period, points)
    history = evaluate(grid)
    if events.has_umbra:
        sunrise = float(evaluate(events.umbra_exit_time)[0])
    elif events.has_eclipse:
        sunrise = float(evaluate(0.5 * period)[0])
    else:
        sunrise = math.nan
    _, view = absorbed(grid)
    return OrbitTemperature(
        array=array,
        time=grid,
        temperature=history,
        visible_fraction=geometry.visible_fraction(2.0 * math.pi * grid / period),
        view_factor=view,
        end_of_eclipse_temperature=sunrise,
        maximum_temperature=extreme(1.0),
        minimum_temperature=float(np.nanmin([extreme(-1.0), sunrise])),
        events=events,
        period=period,
        shadow_factor=shadow_factor,
        orbits_to_periodic=orbits,
        orbit=orbit,
    )


def sunrise_temperature(array: SolarArray, orbit: CircularOrbit | None = None) -> float:
    """The one default initial temperature of every model that starts at sunrise [K].

    The front (sunlit) longeron's temperature at the end of the umbra on the periodic orbit of
    :func:`orbit_temperature`, for the case's orbit and environment set (default 400 km, beta = 0,
    nominal set). Front and rear longerons are both in the dark then, so they start equal
    (Delta T(0) = 0, as the paper requires after Eq. 26).

    Raises
    ------
    InputError
        If the orbit has no eclipse (no sunrise to start from): give the initial temperature.
    """
    return _sunrise_temperature(array, case_orbit(array) if orbit is None else orbit)


@functools.lru_cache(maxsize=64)
def _sunrise_temperature(array: SolarArray, orbit: CircularOrbit) -> float:
    """:func:`sunrise_temperature`, computed once per (array, orbit) in a process (a periodic-orbit solve)."""
    result = orbit_temperature(array, orbit)
    if math.isnan(result.end_of_eclipse_temperature):
        raise InputError(
            f"orbit: no eclipse at beta = {math.degrees(result.orbit.beta_angle):.4g} deg and "
            f"{result.orbit.altitude / 1e3:.6g} km, so no sunrise temperature; give the initial temperature",
            field="initial_temperature",
        )
    return result.end_of_eclipse_temperature
