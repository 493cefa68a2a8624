"""Front and rear longeron temperatures under parallel-member shadowing (Eqs. 25-28, 36).

With the sun in the plane of two longerons, the rear one lies in the front one's shadow and
receives the fraction SHAD of the normal flux q_n = q_s cos(theta_s - w_b') (Eq. 25). Each
longeron is isothermal over its section and exchanges heat only by absorption and radiation,
per unit length (Eq. 24 for one member; Eq. 26 is front minus rear):

    rho c d dT_f/dt = alpha q_n        - 4 sigma epsilon T_f^4
    rho c d dT_r/dt = alpha SHAD q_n   - 4 sigma epsilon T_r^4

Without radiation (the first minutes after the night-to-day transition, Eq. 27) the
difference grows at the constant rate alpha (1 - SHAD) q_n / (rho c d). The difference bends
the truss through the thermal moment of Eq. (28).

SHAD: the sun lies in the plane of the longerons whatever the truss cant angle (that is what
parallel-member shadowing means), so the default is the aligned, width-averaged SHAD of
:func:`thermovib.geometry.shadow.member_shadow_factor` (0.1182 for SSF); the cant angle gamma
enters only through the cos(gamma) of Eq. (28).

Every group is written once and takes either one :class:`~thermovib.config.SolarArray` (and
returns floats) or a :class:`~thermovib.designs.DesignBatch` (and returns arrays).

The initial temperature at the end of eclipse is not given in the paper (Eq. 27 needs none).
The radiation model's default is the one sunrise temperature of every command,
:func:`thermovib.environment.orbit.sunrise_temperature`: the sunlit longeron at the end of the
umbra on the periodic orbit of the case's orbit and environment set.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from thermovib import validation
from thermovib.config import STEFAN_BOLTZMANN, SolarArray, degrees, longeron_heat_capacity
from thermovib.designs import DesignBatch
from thermovib.environment.orbit import sunrise_temperature
from thermovib.errors import ConvergenceError, InputError
from thermovib.geometry.shadow import member_shadow_factor, member_shadow_factors
from thermovib.results import Result, Table

Designs = SolarArray | DesignBatch
"""One array (results are floats) or a batch of designs (results are arrays)."""


def _values(designs: Designs) -> Any:
    return designs.values() if isinstance(designs, SolarArray) else designs.values


def _out(designs: Designs, value: Any) -> Any:
    return float(value) if isinstance(designs, SolarArray) else value


def rear_shadow_factor(designs: Designs, shadow_factor: Any = None) -> Any:
    """SHAD of the rear longeron: ``shadow_factor`` checked in [0, 1], or the aligned width average."""
    if shadow_factor is None:
        if isinstance(designs, SolarArray):
            return member_shadow_factor(designs)
        return member_shadow_factors(designs)
    if isinstance(designs, SolarArray):
        return validation.checked(shadow_factor, "shadow_factor", "shadow_factor")
    return np.asarray(shadow_factor, dtype=float)


def cant(designs: Designs, cant_angle: Any = None) -> Any:
    """gamma [rad]: ``cant_angle`` checked in (-90, 90) deg, or the designs' truss cant angle."""
    if cant_angle is None:
        return _values(designs)["truss.cant_angle"]
    if isinstance(designs, SolarArray):
        return validation.checked(cant_angle, "cant_angle", "angle", "rad")
    return np.asarray(cant_angle, dtype=float)


def heat_capacity(designs: Designs) -> Any:
    """rho c d [J/(m^2 K)]: a longeron's heat capacity per unit area of its sunlit face (Eqs. 24, 26, 36a)."""
    values = _values(designs)
    return _out(
        designs,
        longeron_heat_capacity(
            values["longeron.density"], values["longeron.specific_heat"], values["truss.longeron_width"]
        ),
    )


def heating_rate_difference(designs: Designs, shadow_factor: Any = None) -> Any:
    """alpha (1 - SHAD) q_s / (rho c d) [K/s]: growth rate of Delta T at normal incidence, no radiation.

    Notes
    -----
    The coefficient of Eq. (27); equal to T_R / tau by Eqs. (36a, 36d).
    """
    values = _values(designs)
    shad = rear_shadow_factor(designs, shadow_factor)
    return _out(designs, values["longeron.absorptivity"] * (1.0 - shad) * values["sun.flux"] / heat_capacity(designs))


def radiation_temperature(designs: Designs, shadow_factor: Any = None) -> Any:
    """Shaded-longeron radiation temperature T_R [K] (Eq. 36d).

    Parameters
    ----------
    designs : SolarArray or DesignBatch
    shadow_factor : float or array, optional
        SHAD of the rear longeron [-], in [0, 1]. Default: the aligned width-averaged value
        :func:`~thermovib.geometry.shadow.member_shadow_factor` (module docstring).

    Returns
    -------
    float or numpy.ndarray
        T_R = [alpha (1 - SHAD) q_s / (4 sigma epsilon)]^(1/4) [K].

    Notes
    -----
    T_R^4 = T_f,eq^4 - T_r,eq^4: the front and rear sunlit equilibria of Eq. (26) at normal
    incidence differ by T_R in the fourth power.
    """
    return _out(designs, _equilibrium_temperature(designs, 1.0 - rear_shadow_factor(designs, shadow_factor)))


def _equilibrium_temperature(designs: Designs, incident_fraction: Any) -> Any:
    """(alpha f q_s / (4 sigma epsilon))^(1/4) [K]: a longeron receiving f q_s in radiative equilibrium."""
    values = _values(designs)
    return (
        values["longeron.absorptivity"]
        * incident_fraction
        * values["sun.flux"]
        / (4.0 * STEFAN_BOLTZMANN * values["longeron.emissivity"])
    ) ** 0.25


def thermal_time_constant(designs: Designs, shadow_factor: Any = None) -> Any:
    """Thermal response time tau = rho c d / (4 sigma epsilon T_R^3) [s] (Eq. 36a); inf where T_R = 0."""
    temperature = radiation_temperature(designs, shadow_factor)
    with np.errstate(divide="ignore"):
        return _out(
            designs,
            heat_capacity(designs)
            / (4.0 * STEFAN_BOLTZMANN * _values(designs)["longeron.emissivity"] * np.power(temperature, 3.0)),
        )


def thermal_moment(designs: Designs, temperature_difference: Any, cant_angle: Any = None) -> Any:
    """Thermal bending moment about y of the four-longeron truss, M_T [N m] (Eq. 28).

    Parameters
    ----------
    designs : SolarArray or DesignBatch
    temperature_difference : array_like
        Delta T = T_f - T_r [K].
    cant_angle : float or array, optional
        Truss cant angle gamma [rad]; default the truss's.

    Returns
    -------
    float or numpy.ndarray
        M_T = E alpha_T D A cos(gamma) Delta T / 4 [N m], with E = EI / I, I = A D^2 / 4
        (Table 1 gives EI, not E), i.e. M_T = EI alpha_T cos(gamma) Delta T / D.
    """
    values = _values(designs)
    gamma = cant(designs, cant_angle)
    area = 4.0 * values["truss.longeron_width"] ** 2
    spacing = values["truss.longeron_spacing"]
    modulus = values["truss.flexural_stiffness"] / (area * spacing**2 / 4.0)
    factor = modulus * values["longeron.thermal_expansion"] * spacing * area * np.cos(gamma) / 4.0
    result = factor * np.asarray(temperature_difference, dtype=float)
    return float(result) if np.ndim(result) == 0 else result


def sunlit_equilibrium_temperature(designs: Designs, *, shadow_factor: Any = 1.0, solar_angle: Any = 0.0) -> Any:
    """Equilibrium temperature of a longeron receiving SHAD q_s cos(theta_s) [K] (Eq. 24 at rest)."""
    if isinstance(designs, SolarArray):
        solar_angle = validation.checked(solar_angle, "solar_angle", "angle", "rad")
        shadow_factor = validation.checked(shadow_factor, "shadow_factor", "shadow_factor")
    return _out(designs, _equilibrium_temperature(designs, shadow_factor * np.cos(solar_angle)))


def longeron_heating_rates(array: SolarArray, front, rear, normal_flux, shadow_factor: float):
    """dT_f/dt and dT_r/dt [K/s] of the front and rear longerons (the two equations behind Eq. 26).

    Parameters
    ----------
    front, rear : array_like
        Longeron temperatures T_f, T_r [K].
    normal_flux : array_like
        Normal solar flux q_n on the front longeron [W/m^2] (Eq. 25).
    shadow_factor : float
        SHAD of the rear longeron [-].
    """
    heating_per_flux, cooling = balance_coefficients(array)
    front, rear, heating = np.broadcast_arrays(
        np.asarray(front, dtype=float),
        np.asarray(rear, dtype=float),
        heating_per_flux * np.asarray(normal_flux, dtype=float),
    )
    temperatures = np.stack((front, rear))
    front_rate, rear_rate = balance_rates(
        heating, temperatures, cooling, absorbed_fractions(shadow_factor, temperatures.ndim)
    )
    return front_rate, rear_rate


def balance_coefficients(array: SolarArray) -> tuple[float, float]:
    """alpha / (rho c d) [m^2 K / J] and 4 sigma epsilon / (rho c d) [1/(K^3 s)]: the longeron
    balances of Eq. (26) per unit normal flux and per T^4."""
    longeron, capacity = array.longeron, array.longeron_heat_capacity
    return longeron.absorptivity / capacity, 4.0 * STEFAN_BOLTZMANN * longeron.emissivity / capacity


def absorbed_fractions(shadow_factor: float, ndim: int = 1) -> np.ndarray:
    """(1, SHAD): the fractions of the front longeron's normal flux absorbed by the front and the
    rear longeron (Eq. 26), on the first of ``ndim`` axes.

    Shaped (2, 1, ..., 1) to broadcast along the longeron axis of the temperatures of
    :func:`balance_rates`.
    """
    return np.reshape((1.0, float(shadow_factor)), (2,) + (1,) * (ndim - 1))


def balance_rates(heating, temperatures, cooling: float, absorbed, out=None):
    """The two longeron energy balances behind Eq. (26), front and rear at once [K/s].

    dT_f/dt = (alpha q_n - 4 sigma epsilon T_f^4) / (rho c d) and
    dT_r/dt = (SHAD alpha q_n - 4 sigma epsilon T_r^4) / (rho c d), with the two longerons
    stacked on the first axis: the kernel of :func:`longeron_heating_rates`, called as it is by
    the coupled model's right-hand side
    (:func:`thermovib.parallel_member.response.integrated_response`) some 30,000 times a
    response, on arrays so small that numpy's cost per call dominates. Hence one pass per
    operation over both longerons, results written into ``out``, and T^4 as two squarings (a
    third of the cost of a general power on small arrays).

    Parameters
    ----------
    heating : numpy.ndarray
        alpha q_n / (rho c d), the absorbed normal flux on the front longeron over its heat
        capacity per area [K/s]; of the shape of ``temperatures[0]``.
    temperatures : numpy.ndarray
        T_f and T_r stacked on the first axis [K]: ``temperatures[0]`` is T_f,
        ``temperatures[1]`` is T_r.
    cooling : float
        4 sigma epsilon / (rho c d) [1/(K^3 s)] (see :func:`balance_coefficients`).
    absorbed : numpy.ndarray
        (1, SHAD), the fractions of alpha q_n each longeron absorbs, shaped to broadcast along
        the first axis of ``temperatures``: :func:`absorbed_fractions`.
    out : numpy.ndarray, optional
        Array of the shape of ``temperatures`` (it may be ``temperatures`` itself) for the result.

    Returns
    -------
    numpy.ndarray
        dT_f/dt and dT_r/dt, stacked like ``temperatures`` (``out`` if given).
    """
    emission = np.square(temperatures, out=out)
    np.square(emission, out=emission)
    np.multiply(emission, cooling, out=emission)  # 4 sigma epsilon T^4 / (rho c d)
    return np.subtract(np.multiply(heating, absorbed), emission, out=emission)


def check_times(time: Any) -> np.ndarray:
    """``time`` as an array after checking it is finite and >= 0 [s]."""
    time = np.asarray(time, dtype=float)
    if not np.all(np.isfinite(time)) or np.any(time < 0):
        raise InputError("time: must be finite and >= 0 s", field="time")
    return time


def temperature_difference_without_radiation(
    array: SolarArray, time, *, solar_angle: float, shadow_factor: float | None = None
):
    """Delta T(t) of Eq. (27) for an undeformed truss (w_b' = 0), Delta T(0) = 0 [K].

    Parameters
    ----------
    time : array_like
        Time since the night-to-day transition [s], >= 0.
    solar_angle : float
        Inclination theta_s of the solar vector from the normal [rad], |theta_s| < 90 deg.

    Returns
    -------
    numpy.ndarray or float
        alpha (1 - SHAD) q_s cos(theta_s) t / (rho c d) [K].
    """
    theta = validation.checked(solar_angle, "solar_angle", "angle", "rad")
    time = check_times(time)
    result = heating_rate_difference(array, shadow_factor) * math.cos(theta) * time
    return float(result) if result.ndim == 0 else result


@dataclass(frozen=True)
class LongeronTemperatures(Result):
    """Front and rear longeron temperatures of an undeformed truss after sunrise (Eq. 26).

    Attributes
    ----------
    array : SolarArray
    time : numpy.ndarray
        Time since the night-to-day transition [s].
    front, rear : numpy.ndarray
        T_f, T_r [K].
    solar_angle : float
        theta_s [rad].
    shadow_factor : float
        SHAD of the rear longeron [-].
    initial_temperature : float
        T_f(0) = T_r(0) [K].
    """

    array: SolarArray = field(repr=False)
    time: np.ndarray
    front: np.ndarray
    rear: np.ndarray
    solar_angle: float
    shadow_factor: float
    initial_temperature: float

    @property
    def difference(self) -> np.ndarray:
        """Delta T = T_f - T_r [K]."""
        return self.front - self.rear

    def summary(self) -> dict[str, Any]:
        return {
            "solar_angle_deg": degrees(self.solar_angle),
            "shadow_factor": self.shadow_factor,
            "initial_temperature_k": self.initial_temperature,
        }

    def details(self) -> dict[str, Any]:
        return {
            "history": [
                {"time_s": float(t), "front_k": float(f), "rear_k": float(r), "difference_k": float(f - r)}
                for t, f, r in zip(self.time, self.front, self.rear)
            ]
        }

    def to_table(self) -> Table:
        return Table.of(
            [
                ("time_s", "s", "time since sunrise"),
                ("front_k", "K", "front longeron T_f"),
                ("rear_k", "K", "rear longeron T_r"),
                ("difference_k", "K", "T_f - T_r"),
            ],
            [self.time, self.front, self.rear, self.difference],
        )


def longeron_temperatures(
    array: SolarArray,
    time,
    *,
    solar_angle: float,
    shadow_factor: float | None = None,
    initial_temperature: float | None = None,
    rtol: float = 1e-11,
) -> LongeronTemperatures:
    """T_f(t), T_r(t) and Delta T(t) with radiation (Eq. 26) for an undeformed truss.

    Parameters
    ----------
    time : array_like
        Increasing output times [s], >= 0.
    solar_angle : float
        theta_s [rad], |theta_s| < 90 deg.
    shadow_factor : float, optional
        SHAD of the rear longeron; default as in :func:`radiation_temperature`.
    initial_temperature : float, optional
        T_f(0) = T_r(0) [K]; default :func:`~thermovib.environment.orbit.sunrise_temperature`.
    rtol : float, optional
        Relative tolerance of the integrator.

    Returns
    -------
    LongeronTemperatures

    Raises
    ------
    ConvergenceError
        If the integrator fails.
    """
    theta = validation.checked(solar_angle, "solar_angle", "angle", "rad")
    times = check_times(np.atleast_1d(time))
    if times.size and np.any(np.diff(times) <= 0):
        raise InputError("time: must be strictly increasing", field="time")
    shad = rear_shadow_factor(array, shadow_factor)
    start = (
        sunrise_temperature(array)
        if initial_temperature is None
        else validation.checked(initial_temperature, "initial_temperature", "positive", "K")
    )
    flux = array.sun.flux * math.cos(theta)

    def rates(_: float, state: np.ndarray) -> np.ndarray:
        return np.concatenate(longeron_heating_rates(array, state[:1], state[1:], flux, shad))

    end = float(times[-1]) if times.size else 0.0
    if end > 0:
        solution = solve_ivp(
            rates, (0.0, end), [start, start], method="DOP853", t_eval=times, rtol=rtol, atol=rtol * start
        )
        if not solution.success:
            raise ConvergenceError(f"longeron temperatures: integrator failed ({solution.message})")
        front, rear = solution.y
    else:
        front = rear = np.full(times.shape, start)
    return LongeronTemperatures(array, times, np.asarray(front), np.asarray(rear), theta, shad, start)
