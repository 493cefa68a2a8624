"""Time-domain response to a night-to-day transition under parallel-member shadowing.

Three models of the tip deflection U(t) of the single-degree-of-freedom system (Eqs. 30-32),
all starting at sunrise with the structure at rest and Delta T(0) = 0:

``linear``
    Eq. (33): U'' + 2 zeta omega_0 U' + omega_0^2 U + c_0 int_0^t U dt = -b_0 t, with the slope
    linearised as cos(theta_s - w') ~ cos theta_s + w' sin theta_s (the Taylor expansion). The state
    (int U, U, U', t, 1) obeys z' = A z and is propagated exactly with the matrix exponential
    (no integrator error).
``nonlinear``
    Eqs. (31a, 29, 32) without linearising the slope: M_T(x, t) = C h(x, t) with
    h(x, t) = int_0^t cos(theta_s - N_b'(x) U) dt, carried at the Gauss nodes x_j of the
    x-integral F = -int_0^L N_b'' M_T dx (Eq. 31d).
``radiation``
    Beyond the paper: Eq. (26) in the loop. Front temperature T_f and difference Delta T at each
    node obey the two longeron energy balances (front absorbs alpha q_n, rear alpha SHAD q_n,
    both radiate 4 sigma epsilon T^4, over rho c d) with q_n = q_s cos(theta_s - N_b' U)
    (Eq. 25), and M_T = E alpha_T D A cos(gamma) Delta T / 4 (Eq. 28). It needs the temperature
    at the end of eclipse: ``initial_temperature`` (default
    :func:`~thermovib.environment.orbit.sunrise_temperature`).

Decomposition: the *quasi-static* part U_qs is the inertia- and damping-free solution of the
same model, K U_qs(t) = F(t), with the thermal state driven by U_qs itself (for the linear
model U_qs = -(b_0 / omega_0^2) t phi_1(-c_0 t / omega_0^2), phi_1(z) = (e^z - 1) / z). The
*vibratory* part is U - U_qs. Its growth or decay rate is fitted from the envelope of its
extrema (:func:`envelope_rate`) and compared with Re of the oscillatory roots of Eq. (34).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from thermovib import validation
from thermovib.config import SolarArray, degrees
from thermovib.designs import check_parameter
from thermovib.environment.orbit import sunrise_temperature
from thermovib.errors import ConvergenceError, InputError
from thermovib.parallel_member import thermal
from thermovib.parallel_member.reduction import SdofReduction, gauss_legendre
from thermovib.parallel_member.stability import (
    FlutterPoint,
    flutter_point,
    resolve_reduction,
    thermal_coupling_coefficient,
)
from thermovib.plotting import flutter as flutter_plots
from thermovib.results import Result, Table
from thermovib.structure.modes import flexural_modes

MODELS = ("linear", "nonlinear", "radiation")
"""Time-domain models, see the module docstring."""

DEFAULT_RTOL = 1e-10
"""Relative tolerance of the integrator (nonlinear and radiation models)."""

DEFAULT_NODES = 16
"""Gauss-Legendre nodes of the x-integral of Eq. (31d) in the nonlinear and radiation models."""

DEFAULT_SAMPLES_PER_PERIOD = 32
"""Output samples per period 2 pi / omega_0."""

MAX_SAMPLES = 2_000_000
"""Largest number of output samples accepted."""


def _phi1(argument: np.ndarray) -> np.ndarray:
    """(e^z - 1) / z, equal to 1 at z = 0."""
    argument = np.asarray(argument, dtype=float)
    small = np.abs(argument) < 1e-8
    safe = np.where(small, 1.0, argument)
    return np.where(small, 1.0 + argument / 2.0, np.expm1(safe) / safe)


def _finite_or_none(value: float) -> float | None:
    """``value``, or None where it is NaN: a rate the record is too short to fit, the integrator
    tolerance of the exact linear model (strict JSON has no NaN)."""
    return None if math.isnan(value) else float(value)


AMPLITUDE_FLOOR = 1e-5
"""Extrema whose amplitude is below this fraction of the vibration at the start (the largest of
the first eighth of the extrema) are not taken for the vibration: far down the decay, U - U_qs is
the curvature of the quasi-static part's damping lag and the integrator's error. In SSF's 1800 s
records (zeta = 0.005 to 0.05) they reach 1 % of an extremum's amplitude only below 5e-7 to 2e-6
of the start, and the extrema above this floor follow the envelope of Eq. (34) to 1e-3. They are
left out of the envelope fit (at zeta = 0.02 they put the fitted rate 0.4 % off Eq. (34)'s;
without them it agrees to 3e-6) and of the amplitudes of the summary. A growing vibration keeps
every extremum."""


def above_amplitude_floor(times: np.ndarray, amplitudes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The extrema (times [s], amplitudes) at or above :data:`AMPLITUDE_FLOOR` times the starting vibration."""
    if not amplitudes.size:
        return times, amplitudes
    keep = amplitudes >= AMPLITUDE_FLOOR * np.max(amplitudes[: max(1, amplitudes.size // 8)])
    return times[keep], amplitudes[keep]


def extremum_amplitudes(time, signal) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and amplitudes of an oscillation's extrema, an offset linear in time removed.

    Parameters
    ----------
    time : array_like
        Uniformly sampled times [s].
    signal : array_like
        Oscillating signal, sampled densely enough to resolve each extremum (>= 8 per period).

    Returns
    -------
    tuple of numpy.ndarray
        t_k, the extrema (parabolic refinement), and a_k = |e_k - (e_(k-1) + e_(k+1)) / 2| / 2,
        the second-difference amplitude: the amplitude of a sinusoid plus any offset linear in
        time (such as the damping lag of the quasi-static part, about -(2 zeta / omega_0) U_qs',
        in U - U_qs), proportional to the envelope for an exponential one. The first and last
        extrema have no neighbour and are left out; empty if fewer than 3 extrema.
    """
    time, signal = np.asarray(time, dtype=float), np.asarray(signal, dtype=float)
    if time.shape != signal.shape or time.ndim != 1:
        raise InputError("time and signal: must be 1-D arrays of the same length", field="time")
    slope = np.diff(signal)
    index = np.nonzero(slope[:-1] * slope[1:] < 0)[0] + 1
    if index.size < 3:
        return np.empty(0), np.empty(0)
    left, centre, right = signal[index - 1], signal[index], signal[index + 1]
    curvature = left - 2.0 * centre + right
    offset = np.where(curvature != 0, 0.5 * (left - right) / np.where(curvature != 0, curvature, 1.0), 0.0)
    step = time[1] - time[0]
    times = time[index] + offset * step
    values = centre - 0.25 * (left - right) * offset
    amplitudes = 0.5 * np.abs(values[1:-1] - 0.5 * (values[:-2] + values[2:]))
    return times[1:-1], amplitudes


def envelope_rate(time, signal, *, skip_periods: float = 0.0) -> float:
    """Exponential growth (> 0) or decay (< 0) rate of an oscillation's envelope [1/s].

    Parameters
    ----------
    time : array_like
        Uniformly sampled times [s].
    signal : array_like
        Oscillating signal, sampled densely enough to resolve each extremum (>= 8 per period).
    skip_periods : float, optional
        Leading time to ignore, in mean extremum-to-extremum periods.

    Returns
    -------
    float
        The slope of a least-squares line through log a_k against t_k, the extrema and their
        amplitudes of :func:`extremum_amplitudes` (an offset linear in time removed), those below
        the floor of :func:`above_amplitude_floor` left out.

    Raises
    ------
    ConvergenceError
        If fewer than 5 extrema are found.
    """
    times, amplitudes = extremum_amplitudes(time, signal)
    if times.size < 3:  # the first and last extremum have no neighbour: fewer than 5 in all
        found = 0 if not times.size else times.size + 2
        raise ConvergenceError(
            f"envelope rate: {found if found else 'fewer than 3'} extrema found, need >= 5 (simulate longer)"
        )
    if skip_periods > 0 and times.size > 2:
        period = 2.0 * np.mean(np.diff(times))
        keep = times >= float(np.asarray(time)[0]) + skip_periods * period
        times, amplitudes = times[keep], amplitudes[keep]
    times, amplitudes = above_amplitude_floor(times, amplitudes)
    if times.size < 3 or np.any(amplitudes <= 0):
        raise ConvergenceError("envelope rate: too few usable extrema to fit an envelope")
    return float(np.polyfit(times, np.log(amplitudes), 1)[0])


@dataclass(frozen=True)
class ThermalResponse(Result):
    """Tip response U(t) after a night-to-day transition (module docstring).

    Attributes
    ----------
    array : SolarArray
    model : str
        "linear", "nonlinear" or "radiation".
    time : numpy.ndarray
        Time since sunrise [s].
    tip_displacement : numpy.ndarray
        U(t) [m].
    quasi_static : numpy.ndarray
        Inertia- and damping-free solution U_qs(t) [m].
    temperature_difference : numpy.ndarray
        Curvature-weighted mean front-rear difference int N_b'' Delta T dx / int N_b'' dx [K],
        the Delta T that drives F of Eq. (31d).
    solar_angle, damping_ratio, cant_angle : float
        theta_s [rad], zeta [-], gamma [rad].
    fitted_rate : float
        Envelope rate of the vibratory part [1/s] (nan if the record is too short to fit).
    predicted_rate : float
        Re of the oscillatory roots of Eq. (34) [1/s].
    flutter : FlutterPoint
        The stability analysis of the same point.
    initial_temperature : float or None
        Longeron temperature at sunrise [K] (radiation model only).
    rtol : float
        Integrator relative tolerance (nan for the exact linear propagation).
    nodes : int
        Gauss nodes of the x-integral (0 for the linear model, which uses the exact integrals).
    """

    array: SolarArray = field(repr=False)
    model: str
    time: np.ndarray
    tip_displacement: np.ndarray
    quasi_static: np.ndarray
    temperature_difference: np.ndarray
    solar_angle: float
    damping_ratio: float
    cant_angle: float
    fitted_rate: float
    predicted_rate: float
    flutter: FlutterPoint = field(repr=False)
    initial_temperature: float | None = None
    rtol: float = math.nan
    nodes: int = 0

    @property
    def vibratory(self) -> np.ndarray:
        """U - U_qs [m]."""
        return self.tip_displacement - self.quasi_static

    @property
    def rate_error(self) -> float:
        """fitted_rate / predicted_rate - 1 [-]."""
        return self.fitted_rate / self.predicted_rate - 1.0

    @property
    def vibratory_amplitudes(self) -> tuple[float | None, float | None]:
        """Largest vibration amplitude at the start and at the end of the record [m].

        The amplitudes of the extrema of U - U_qs with an offset linear in time removed
        (:func:`extremum_amplitudes`), in the first and the last eighth of the record, or 1.5
        periods 2 pi / omega_0 where that is longer. U - U_qs also holds the damping lag of the
        quasi-static part, about -(2 zeta / omega_0) U_qs', which a decayed vibration falls below
        (at zeta = 0.02 after 1800 s the largest |U - U_qs| of the last eighth was that lag,
        2.6e-7 m, for a vibration some 1e-15 m). None where the window holds no extremum with a
        neighbour on each side (a record shorter than about 1.5 periods), or only extrema below the
        floor of :func:`above_amplitude_floor` (the vibration has decayed into the lag).
        """
        times, amplitudes = above_amplitude_floor(*extremum_amplitudes(self.time, self.vibratory))
        window = max((self.time[-1] - self.time[0]) / 8.0, 1.5 * 2.0 * math.pi / self.flutter.omega0_rad_s)
        first = amplitudes[times <= self.time[0] + window]
        last = amplitudes[times >= self.time[-1] - window]
        return (
            float(np.max(first)) if first.size else None,
            float(np.max(last)) if last.size else None,
        )

    def summary(self) -> dict[str, Any]:
        """Scalars of the response, without the history."""
        start, end = self.vibratory_amplitudes
        return {
            "model": self.model,
            "solar_angle_deg": degrees(self.solar_angle),
            "damping_ratio": self.damping_ratio,
            "cant_angle_deg": degrees(self.cant_angle),
            "duration_s": float(self.time[-1]),
            "samples": int(self.time.size),
            "initial_temperature_k": self.initial_temperature,
            "final_tip_displacement_m": float(self.tip_displacement[-1]),
            "final_quasi_static_m": float(self.quasi_static[-1]),
            "max_abs_tip_displacement_m": float(np.max(np.abs(self.tip_displacement))),
            "vibratory_amplitude_start_m": start,
            "vibratory_amplitude_end_m": end,
            "final_temperature_difference_k": float(self.temperature_difference[-1]),
            "fitted_rate_per_s": _finite_or_none(self.fitted_rate),
            "predicted_rate_per_s": _finite_or_none(self.predicted_rate),
            "rate_error": _finite_or_none(self.rate_error),
            "eta": self.flutter.eta,
            "eta_critical": self.flutter.eta_critical,
            "margin": self.flutter.margin,
            "stable": bool(self.flutter.stable),
            "omega0_rad_s": self.flutter.omega0_rad_s,
            "blanket_force": self.flutter.blanket_force,
            "rtol": _finite_or_none(self.rtol),
            "nodes": self.nodes,
        }

    def details(self) -> dict[str, Any]:
        """The time history (SI units)."""
        table = self.to_table()
        return {"history": {column.name: list(values) for column, values in zip(table.columns, table.data)}}

    def to_table(self) -> Table:
        """The time history (one row per sample, SI units)."""
        return Table.of(
            [
                ("time_s", "s", "time after sunrise"),
                ("tip_displacement_m", "m", "U(t)"),
                ("quasi_static_m", "m", "quasi-static part U_qs(t)"),
                ("vibratory_m", "m", "vibratory part U - U_qs"),
                ("temperature_difference_k", "K", "curvature-weighted front-rear temperature difference"),
            ],
            [
                self.time.tolist(),
                self.tip_displacement.tolist(),
                self.quasi_static.tolist(),
                self.vibratory.tolist(),
                self.temperature_difference.tolist(),
            ],
        )

    def to_csv(self) -> str:
        """The time history as CSV text (one header line, SI units)."""
        return self.to_table().to_csv()

    def plot(self, ax: Any = None) -> Any:
        """U(t) with its quasi-static part, and the vibratory part with the fitted envelope (two panels)."""
        return flutter_plots.plot_response(self, axes=ax)


def thermal_response(
    array: SolarArray,
    *,
    solar_angle: float,
    damping_ratio: float,
    duration: float,
    model: str = "linear",
    cant_angle: float | None = None,
    initial_temperature: float | None = None,
    rtol: float = DEFAULT_RTOL,
    nodes: int = DEFAULT_NODES,
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD,
    reduction: SdofReduction | None = None,
    shadow_factor: float | None = None,
) -> ThermalResponse:
    """Tip response U(t) to a night-to-day transition with parallel-member shadowing.

    Parameters
    ----------
    array : SolarArray
    solar_angle : float
        theta_s [rad], |theta_s| < 90 deg.
    damping_ratio : float
        zeta in (0, 1).
    duration : float
        Simulated time after sunrise [s], > 0.
    model : {"linear", "nonlinear", "radiation"}
        See the module docstring.
    cant_angle : float, optional
        gamma [rad]; default ``array.truss.cant_angle``.
    initial_temperature : float, optional
        Longeron temperature at sunrise [K], radiation model only; default
        :func:`~thermovib.environment.orbit.sunrise_temperature`.
    rtol : float, optional
        Relative tolerance of the DOP853 integrator (nonlinear and radiation), in [1e-13, 1e-4].
    nodes : int, optional
        Gauss nodes of the x-integral of Eq. (31d) (nonlinear and radiation), >= 2.
    samples_per_period : int, optional
        Output samples per 2 pi / omega_0 (>= 8).
    reduction : SdofReduction, optional
        Precomputed reduction of the same structure.
    shadow_factor : float, optional
        SHAD of the rear longeron (default: aligned width average).

    Returns
    -------
    ThermalResponse

    Raises
    ------
    InputError
        Bad damping, angle, duration, model or option.
    ConvergenceError
        If the integrator fails.

    Notes
    -----
    Eqs. (25-33); the radiation model extends the paper with Eq. (26).
    """
    if model not in MODELS:
        raise InputError(f"model = {model!r}: must be one of {', '.join(MODELS)}", field="model", value=model)
    theta = check_parameter("solar_angle", solar_angle)
    zeta = check_parameter("damping_ratio", damping_ratio)
    duration = _check_positive_duration(duration)
    gamma = thermal.cant(array, cant_angle)
    shad = thermal.rear_shadow_factor(array, shadow_factor)
    samples_per_period = validation.integer(samples_per_period, "samples_per_period", 8)
    start: float | None
    if model == "radiation":
        start = (
            sunrise_temperature(array)
            if initial_temperature is None
            else validation.checked(initial_temperature, "initial_temperature", "positive", "K")
        )
    elif initial_temperature is not None:
        raise InputError(
            f"initial_temperature = {initial_temperature!r}: only used by model = 'radiation'",
            field="initial_temperature",
            value=initial_temperature,
        )
    else:
        start = None
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not 1e-13 <= rtol <= 1e-4:
        raise InputError(
            f"rtol = {rtol!r}: must be in [1e-13, 1e-4]", field="rtol", value=rtol, allowed="must be in [1e-13, 1e-4]"
        )
    if model != "linear":
        nodes = validation.integer(nodes, "nodes", 2, 1000)
    reduction = resolve_reduction(array, reduction)
    point = flutter_point(
        array, solar_angle=theta, damping_ratio=zeta, cant_angle=gamma, reduction=reduction, shadow_factor=shad
    )
    period = 2.0 * math.pi / reduction.omega0_rad_s
    count = int(math.ceil(duration / period * samples_per_period)) + 1
    if count > MAX_SAMPLES:
        raise InputError(
            f"duration = {duration:.6g} s: gives {count} samples, more than {MAX_SAMPLES}; "
            "shorten it or lower samples_per_period",
            field="duration",
            value=duration,
            allowed=f"gives {count} samples, more than {MAX_SAMPLES}: must be shorter",
        )
    time = np.linspace(0.0, duration, max(count, 3))
    coupling = thermal_coupling_coefficient(array, cant_angle=gamma, shadow_factor=shad)
    if model == "linear":
        displacement, quasi_static, difference = _linear(point, reduction, coupling, time, array, shad)
        used_rtol, used_nodes = math.nan, 0
    else:
        displacement, quasi_static, difference = integrated_response(
            model, array, reduction, point, coupling, time, gamma, shad, start, rtol, nodes
        )
        used_rtol, used_nodes = float(rtol), nodes
    return response_record(
        array, model, time, (displacement, quasi_static, difference), point, theta, zeta, gamma, start,
        used_rtol, used_nodes,
    )  # fmt: skip


def response_record(array, model, time, histories, point, theta, zeta, gamma, start, rtol, nodes) -> ThermalResponse:
    """The :class:`ThermalResponse` of computed histories (tip, quasi-static part, Delta T), with the
    growth rate fitted to the envelope of the vibratory part (NaN where it cannot be fitted)."""
    displacement, quasi_static, difference = histories
    try:
        fitted = envelope_rate(time, displacement - quasi_static, skip_periods=1.0)
    except ConvergenceError:
        fitted = math.nan
    return ThermalResponse(
        array=array,
        model=model,
        time=time,
        tip_displacement=displacement,
        quasi_static=quasi_static,
        temperature_difference=difference,
        solar_angle=theta,
        damping_ratio=zeta,
        cant_angle=gamma,
        fitted_rate=fitted,
        predicted_rate=point.growth_rate,
        flutter=point,
        initial_temperature=start,
        rtol=rtol,
        nodes=nodes,
    )


def _check_positive_duration(duration) -> float:
    return validation.checked(duration, "duration", "positive", "s")


def _linear(
    point: FlutterPoint, reduction: SdofReduction, coupling: float, time: np.ndarray, array: SolarArray, shad: float
):
    """Exact propagation of Eq. (33) on the uniform grid ``time``."""
    _, damping, omega_squared, constant = point.coefficients
    forcing = coupling * math.cos(point.solar_angle) * reduction.curvature_integral / reduction.mass  # b_0
    system = np.zeros((5, 5))
    system[0, 1] = 1.0  # (int U)' = U
    system[1, 2] = 1.0  # U' = V
    system[2, :] = [-constant, -omega_squared, -damping, -forcing, 0.0]  # Eq. (33)
    system[3, 4] = 1.0  # t' = 1
    propagator = expm(system * (time[1] - time[0]))
    states = np.empty((time.size, 5))
    states[0] = [0.0, 0.0, 0.0, 0.0, 1.0]
    for index in range(1, time.size):
        states[index] = propagator @ states[index - 1]
    displacement, integral = states[:, 1], states[:, 0]
    quasi_static = -forcing / omega_squared * time * _phi1(-constant / omega_squared * time) + 0.0  # no -0.0
    # Delta T(x, t) = rate (cos theta t + sin theta N_b'(x) int U), weighted by N_b'' (Eq. 27 linearised).
    rate = thermal.heating_rate_difference(array, shad)
    weighted_slope = reduction.slope_curvature_integral / reduction.curvature_integral
    difference = rate * (math.cos(point.solar_angle) * time + math.sin(point.solar_angle) * weighted_slope * integral)
    return displacement, quasi_static, difference


def integrate_with_restarts(rhs, initial, time, breakpoints, rtol, atol, model) -> np.ndarray:
    """DOP853 from 0 to time[-1], restarted at each breakpoint (a kink of the forcing); the state at ``time``."""
    end = float(time[-1])
    edges = [0.0, *sorted(b for b in breakpoints if 0.0 < b < end), end]
    state = np.asarray(initial, dtype=float)
    out = np.empty((state.size, time.size))
    out[:, 0] = state
    for low, high in zip(edges[:-1], edges[1:]):
        inside = np.nonzero((time > low) & (time <= high))[0]
        solution = solve_ivp(
            rhs, (low, high), state, method="DOP853", t_eval=time[inside], rtol=rtol, atol=atol, dense_output=True
        )
        if not solution.success:
            raise ConvergenceError(f"time-domain response ({model}): integrator failed ({solution.message})")
        out[:, inside] = solution.y
        state = solution.sol(high)
    return out


def _longeron_temperature_map(nodes: int) -> np.ndarray:
    """The radiation model's state to the longeron temperatures and differences, as one matrix.

    The state is (u, v, then T_f and Delta T at the ``nodes`` nodes, vibrating system then
    quasi-static); its image, read as shape (3, 2, nodes), is T_f, T_r = T_f - Delta T (the rear
    longeron, Eq. 26) and Delta T, each of both systems at the nodes. The entries are 0 and +-1, so
    the product is exact whatever the summation order: T_r rounded once, as T_f - Delta T is.
    """
    columns = 2 + np.arange(4 * nodes).reshape(2, 2, nodes)  # state index of (system, T_f or Delta T, node)
    front, difference = columns[:, 0], columns[:, 1]
    system, node = np.indices((2, nodes))
    mapping = np.zeros((3, 2, nodes, 2 + 4 * nodes))
    mapping[0, system, node, front] = 1.0
    mapping[1, system, node, front] = 1.0
    mapping[1, system, node, difference] = -1.0
    mapping[2, system, node, difference] = 1.0
    return mapping.reshape(6 * nodes, 2 + 4 * nodes)


def integrated_response(
    model, array, reduction, point, coupling, time, gamma, shad, start, rtol, nodes, *, visible=None, breakpoints=()
):
    """DOP853 integration of the nonlinear or radiation model and its quasi-static counterpart.

    ``visible``, if given, is the visible fraction nu(t) of the solar disk that weights the flux
    (the real sunrise of :mod:`thermovib.parallel_member.sunrise`), and ``breakpoints`` the times
    at which its slope jumps (the integration restarts there); by default the sun is fully visible.
    """
    if reduction.shape_name != "first flexural mode":
        raise InputError("model: the nonlinear and radiation models use the default (first flexural mode) shapes")
    mode = flexural_modes(array, count=1)[0]
    positions, weights = gauss_legendre(array.truss.length, nodes)
    slope = mode.truss_shape(positions, 1)
    curvature_weights = weights * mode.truss_shape(positions, 2)
    theta = point.solar_angle
    omega0, damping = reduction.omega0_rad_s, point.coefficients[1]
    stiffness, mass = reduction.stiffness, reduction.mass
    curvature_integral = float(np.sum(curvature_weights))
    flux = array.sun.flux
    moment_per_kelvin = thermal.thermal_moment(array, 1.0, gamma)
    # Scales for the absolute tolerances: displacement of the vibration excited at sunrise.
    displacement_scale = abs(coupling) * max(abs(curvature_integral), 1e-300) / (mass * omega0**3)
    rate = thermal.heating_rate_difference(array, shad)
    n = nodes

    omega_squared = omega0**2
    # Both systems (vibrating, quasi-static) at once: their forces are one matrix-vector product, their
    # node angles one outer product. The right-hand side is called some 30,000 times a response on
    # arrays so small that numpy's cost per call, not the arithmetic, is most of its cost: so it makes
    # few calls, on contiguous arrays, into work arrays allocated here once. Only ``derivative`` is
    # returned (the integrator keeps it), fresh at each call; the work arrays are overwritten.
    displacements = np.empty((2, 1))  # U, U_qs: the tip displacement of each system
    angles = np.empty((2, n))  # theta_s - N_b'(x_j) U of each system at each node
    node_angles = angles.reshape(2 * n)
    if model == "nonlinear":
        heating_gain = -coupling  # Eq. (31d) with M_T = C h (Eq. 29): F = -C sum_j w_j N_b''(x_j) h_j
        size = 2 + 2 * n

        def rhs(t, y):
            # State: u, v, then the heating h of the n nodes (vibrating), then h quasi-static.
            # sum_j w_j N_b''(x_j) h_j of each system (Eq. 31d)
            integral, quasi_integral = np.dot(y[2:].reshape(2, n), curvature_weights).tolist()
            position, velocity = y[:2].tolist()
            displacements[0, 0] = position
            displacements[1, 0] = heating_gain * quasi_integral / stiffness  # U_qs = F_qs / K
            np.multiply(displacements, slope, out=angles)
            np.subtract(theta, angles, out=angles)
            derivative = np.empty(size)
            derivative[0] = velocity
            derivative[1] = -damping * velocity - omega_squared * position + heating_gain * integral / mass
            heating = derivative[2:]
            np.cos(node_angles, out=heating)  # h' = cos(theta_s - N_b' U) (Eq. 29)
            if visible is not None:
                heating *= visible(t)
            return derivative

        initial = np.zeros(2 + 2 * n)
        thermal_scale = np.full(2 * n, 1.0 / omega0)
    else:
        moment_weights = -moment_per_kelvin * curvature_weights  # Eqs. (28, 31d): F = sum_j w_j N_b'' M_T(Delta T_j)
        heating_per_flux, cooling = thermal.balance_coefficients(array)
        heating_gain = heating_per_flux * flux  # alpha q_s / (rho c d): heating at normal incidence [K/s]
        compliance = 1.0 / stiffness
        size = 2 + 4 * n
        absorbed = thermal.absorbed_fractions(shad, 3)  # (1, SHAD) on the longeron axis of ``temperatures``
        temperature_map = _longeron_temperature_map(n)
        gathered = np.empty(6 * n)  # temperature_map @ y: T_f, T_r, Delta T, each of (system, node)
        temperatures, differences = gathered.reshape(3, 2, n)[:2], gathered.reshape(3, 2, n)[2]
        rates = np.empty((2, 2, n))  # T_f', T_r' (then system, node), then T_f', (Delta T)'
        front_rates, rear_rates = rates

        def rhs(t, y):
            # State: u, v, then T_f and Delta T at the n nodes, vibrating system then quasi-static.
            np.dot(temperature_map, y, out=gathered)
            force, quasi_force = np.dot(differences, moment_weights).tolist()  # F, F_qs (Eqs. 28, 31d)
            position, velocity = y[:2].tolist()
            displacements[0, 0] = position
            displacements[1, 0] = quasi_force * compliance  # U_qs = F_qs / K
            np.multiply(displacements, slope, out=angles)
            np.subtract(theta, angles, out=angles)
            heating = np.cos(angles)  # q_n / q_s (Eq. 25)
            heating *= heating_gain if visible is None else heating_gain * visible(t)
            thermal.balance_rates(heating, temperatures, cooling, absorbed, out=rates)
            np.subtract(front_rates, rear_rates, out=rear_rates)  # Eq. (26): (Delta T)' = T_f' - T_r'
            derivative = np.empty(size)
            derivative[0] = velocity
            derivative[1] = -damping * velocity - omega_squared * position + force / mass
            derivative[2:].reshape(2, 2, n)[...] = rates.transpose(1, 0, 2)  # to (system, T_f or Delta T, node)
            return derivative

        initial = np.concatenate(([0.0, 0.0], np.full(n, start), np.zeros(n), np.full(n, start), np.zeros(n)))
        temperature_scale = rate / omega0
        thermal_scale = np.concatenate(
            (
                np.full(n, temperature_scale * 1e3),
                np.full(n, temperature_scale),
                np.full(n, temperature_scale * 1e3),
                np.full(n, temperature_scale),
            )
        )
    atol = 1e-2 * rtol * np.concatenate(([displacement_scale, displacement_scale * omega0], thermal_scale))
    if visible is None and not breakpoints:
        solution = solve_ivp(rhs, (0.0, float(time[-1])), initial, method="DOP853", t_eval=time, rtol=rtol, atol=atol)
        if not solution.success:
            raise ConvergenceError(f"thermal response ({model}): integrator failed ({solution.message})")
        y = solution.y
    else:
        y = integrate_with_restarts(rhs, initial, time, breakpoints, rtol, atol, model)
    if model == "nonlinear":
        quasi_static = -coupling * (curvature_weights @ y[2 + n :]) / stiffness
        difference = rate * (curvature_weights @ y[2 : 2 + n]) / curvature_integral
    else:
        quasi_static = -moment_per_kelvin * (curvature_weights @ y[2 + 3 * n :]) / stiffness
        difference = (curvature_weights @ y[2 + n : 2 + 2 * n]) / curvature_integral
    return y[0], quasi_static, difference
