"""The coupled response through the real sunrise: the array leaving the Earth's penumbra.

Beyond the paper. The record starts at the end of the umbra (t = 0, nu = 0, the structure at
rest, both longerons at the sunrise temperature of :func:`~thermovib.environment.orbit.sunrise_temperature`)
and the solar input rises as nu(t) through the exit penumbra (:mod:`thermovib.environment.eclipse`).
The solar flux is the environment set's (:meth:`CircularOrbit.flux`) in the orbit and in the
coupled model alike. The same model is run again with an instant sunrise at t_step = T_p - int_0^T_p nu dt (T_p the
penumbra duration), the step that delivers the same heat by the end of the penumbra, and the two
vibratory parts are compared over the same window, from one period after the penumbra for two
periods (:data:`WINDOW_PERIODS`).

The vibration's amplitude is fitted in that window, not read off as the largest |U - U_qs|:
U_qs, the response without inertia, leaves out the damping lag of the quasi-static deflection,
about -(2 zeta / omega_0) U_qs', so U - U_qs holds that slow offset beside the vibration. It is
small against the vibration of an instant sunrise, but a slow emergence (a long penumbra, high
orbits) leaves a vibration smaller than the lag: in GEO at zeta = 0.02 the largest |U - U_qs|
gave 17 times the vibration. The fit, U - U_qs = c_0 + c_1 (t - t_w) + exp(Re lambda (t - t_w))
(a cos + b sin)(Im lambda (t - t_w)) by least squares, lambda the oscillatory root of Eq. (34)
(the linear model's), takes the offset and its drift into c_0 + c_1 t and gives the amplitude
hypot(a, b) at the window's start t_w. The prediction of the ratio uses the same lambda
(:func:`~thermovib.parallel_member.sunrise.emergence_amplitude_ratio`), that of the full sun: while
the disk emerges, the thermal coupling of the linear model grows with nu, which the prediction
leaves out (SSF: 1e-5; a strongly coupled, fluttering variant: 1.2 %).

Outputs: the tip deflection U(t), its quasi-static part U_qs and the vibratory part U - U_qs;
the root bending moment of U - U_qs, EI N_b''(0) (U - U_qs) (single-mode shape, N_b(L) = 1; the
vibration's and the damping lag's below, not the quasi-static thermal bow); the peak dynamic amplification
max |U| / max |U_qs| over the record. An orbit without umbra (penumbra only, or no eclipse) has no
sunrise and is refused.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray, degrees
from thermovib.environment.eclipse import EclipseEvents, eclipse_events
from thermovib.environment.orbit import CircularOrbit, case_orbit, sunrise_temperature
from thermovib.errors import InputError
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.response import ThermalResponse
from thermovib.parallel_member.sunrise import emergence_amplitude_ratio, sunrise_response
from thermovib.plotting import eclipse as eclipse_plots
from thermovib.results import Result, Table
from thermovib.structure.modes import flexural_modes

WINDOW_PERIODS = (1.0, 3.0)
"""The vibration's amplitude is fitted from T_p + 1 to T_p + 3 periods 2 pi / omega_0 (module docstring)."""

PROFILE_SAMPLES = 401
"""Fewest samples of nu(t) across the penumbra (interpolated linearly in between)."""

SAMPLES_PER_RADIAN = 300
"""Samples of nu(t) per radian of omega_0 T_p, if that gives more: linear interpolation of nu
shrinks the vibration it excites by about (omega_0 h)^2 / 12 (h the spacing), here 1e-6. With
401 samples the 127 s penumbra of GEO, 92 rad of omega_0 T_p, lost 0.4 % of the vibration, and up
to 8 % where the ratio is a deep cancellation (beta = 8.4 deg)."""


@dataclass(frozen=True)
class EclipseExit(Result):
    """The response to the real sunrise and to an instant one (module docstring).

    Attributes
    ----------
    array : SolarArray
    orbit : CircularOrbit
    events : EclipseEvents
    sunrise_temperature : float
        [K].
    real, step : ThermalResponse
        With nu(t), and with the instant sunrise at ``step_time``.
    profile_time, profile_fraction : numpy.ndarray
        The emergence nu(t) [-] sampled across the penumbra [s].
    step_time : float
        t_step [s].
    root_moment_per_tip_displacement : float
        EI N_b''(0) [N m / m].
    window : tuple of float
        Start and end of the amplitude window [s].
    """

    array: SolarArray = field(repr=False)
    orbit: CircularOrbit
    events: EclipseEvents
    sunrise_temperature: float
    real: ThermalResponse = field(repr=False)
    step: ThermalResponse = field(repr=False)
    profile_time: np.ndarray = field(repr=False)
    profile_fraction: np.ndarray = field(repr=False)
    step_time: float
    root_moment_per_tip_displacement: float
    window: tuple[float, float]

    @property
    def vibration_root(self) -> complex:
        """lambda [1/s]: the free vibration exp(lambda t) the amplitudes are fitted with (module docstring).

        The oscillatory root of Eq. (34) of the linear model; for a design whose three roots are
        real, that of the structure alone, -zeta omega_0 + i omega_0 sqrt(1 - zeta^2).
        """
        root = self.real.flutter.oscillatory_root
        if root is not None:
            return root
        omega0, zeta = self.real.flutter.omega0_rad_s, self.real.damping_ratio
        return complex(-zeta * omega0, omega0 * math.sqrt(1.0 - zeta**2))

    def _amplitude(self, response: ThermalResponse) -> float:
        """Amplitude of the vibration exp(lambda t) at the start of the window, fitted (module docstring) [m]."""
        inside = (response.time >= self.window[0]) & (response.time <= self.window[1])
        elapsed = response.time[inside] - self.window[0]
        root = self.vibration_root
        envelope = np.exp(root.real * elapsed)
        basis = np.column_stack(
            (
                np.ones_like(elapsed),
                elapsed,
                envelope * np.cos(root.imag * elapsed),
                envelope * np.sin(root.imag * elapsed),
            )
        )
        coefficients = np.linalg.lstsq(basis, response.vibratory[inside], rcond=None)[0]
        return float(math.hypot(coefficients[2], coefficients[3]))

    @property
    def vibratory_amplitude(self) -> float:
        """Amplitude of the vibration at the start of the window, real sunrise [m] (module docstring)."""
        return self._amplitude(self.real)

    @property
    def step_vibratory_amplitude(self) -> float:
        """Amplitude of the vibration at the start of the window, instant sunrise [m]."""
        return self._amplitude(self.step)

    @property
    def root_moment(self) -> np.ndarray:
        """Root bending moment of U - U_qs, EI N_b''(0) (U - U_qs) [N m]: the vibration's and the damping lag's."""
        return self.root_moment_per_tip_displacement * self.real.vibratory

    @property
    def predicted_amplitude_ratio(self) -> float:
        """|int nu' exp(lambda (t_step - t)) dt| [-]: the linear single-mode prediction of the ratio.

        lambda is :attr:`vibration_root` (with damping and the thermal coupling), t_step :attr:`step_time`.
        """
        root = self.vibration_root
        return emergence_amplitude_ratio(
            self.profile_time, self.profile_fraction, root.imag, growth_rate=root.real, step_time=self.step_time
        )

    def summary(self) -> dict[str, Any]:
        real = self.real
        ratio = (
            self.vibratory_amplitude / self.step_vibratory_amplitude if self.step_vibratory_amplitude > 0 else math.nan
        )
        quasi = float(np.max(np.abs(real.quasi_static)))
        return {
            "altitude_km": self.orbit.altitude / 1e3,
            "beta_deg": degrees(self.orbit.beta_angle),
            "environment_set": self.orbit.set_name,
            "model": real.model,
            "solar_angle_deg": degrees(real.solar_angle),
            "damping_ratio": real.damping_ratio,
            "cant_angle_deg": degrees(real.cant_angle),
            "omega0_rad_s": real.flutter.omega0_rad_s,
            "eclipse_duration_s": self.events.umbra_duration,
            "penumbra_duration_s": self.events.penumbra_duration,
            "step_time_s": self.step_time,
            "sunrise_temperature_k": self.sunrise_temperature,
            "duration_s": float(real.time[-1]),
            "quasi_static_tip_deflection_m": float(real.quasi_static[-1]),
            "vibratory_amplitude_m": self.vibratory_amplitude,
            "step_vibratory_amplitude_m": self.step_vibratory_amplitude,
            "amplitude_ratio": ratio,
            "predicted_amplitude_ratio": self.predicted_amplitude_ratio,
            "amplitude_window_s": list(self.window),
            "peak_root_moment_n_m": float(np.max(np.abs(self.root_moment))),
            "step_peak_root_moment_n_m": float(
                np.max(np.abs(self.root_moment_per_tip_displacement * self.step.vibratory))
            ),
            "peak_dynamic_amplification": float(np.max(np.abs(real.tip_displacement))) / quasi
            if quasi > 0
            else math.nan,
        }

    def details(self) -> dict[str, Any]:
        table = self.to_table()
        return {
            "history": {
                "columns": [{"name": c.name, "unit": c.unit, "description": c.description} for c in table.columns],
                **{column.name: list(values) for column, values in zip(table.columns, table.data)},
            }
        }

    def to_table(self) -> Table:
        real, step = self.real, self.step
        fraction = np.interp(real.time, self.profile_time, self.profile_fraction, right=1.0)
        return Table.of(
            [
                ("time_s", "s", "time after the end of the umbra"),
                ("visible_fraction", "", "visible fraction of the solar disk"),
                ("tip_displacement_m", "m", "U(t), real sunrise"),
                ("quasi_static_m", "m", "quasi-static part U_qs(t), real sunrise"),
                ("vibratory_m", "m", "U - U_qs, real sunrise"),
                ("root_moment_n_m", "N m", "root bending moment of U - U_qs, real sunrise"),
                ("temperature_difference_k", "K", "curvature-weighted front-rear temperature difference"),
                ("step_tip_displacement_m", "m", "U(t), instant sunrise at step_time_s"),
                ("step_vibratory_m", "m", "U - U_qs, instant sunrise"),
            ],
            [
                real.time.tolist(),
                fraction.tolist(),
                real.tip_displacement.tolist(),
                real.quasi_static.tolist(),
                real.vibratory.tolist(),
                self.root_moment.tolist(),
                real.temperature_difference.tolist(),
                step.tip_displacement.tolist(),
                step.vibratory.tolist(),
            ],
        )

    def plot(self, ax: Any = None) -> Any:
        """nu(t), and U - U_qs for the real and the instant sunrise."""
        return eclipse_plots.plot_eclipse_exit(self, axes=ax)


def eclipse_exit(
    array: SolarArray,
    orbit: CircularOrbit | None = None,
    *,
    model: str = "linear",
    solar_angle: float = math.radians(80.0),
    damping_ratio: float = 0.002,
    duration: float | None = None,
    cant_angle: float | None = None,
    initial_temperature: float | None = None,
    rtol: float = 1e-9,
    progress: Callable[[str], None] | None = None,
) -> EclipseExit:
    """The coupled response through the exit penumbra, and with an instant sunrise (module docstring).

    Parameters
    ----------
    array : SolarArray
    orbit : CircularOrbit, optional
        Default :func:`~thermovib.environment.orbit.case_orbit`.
    model : {"linear", "nonlinear", "radiation"}
        As for ``respond``.
    solar_angle : float, optional
        theta_s [rad] (default 80 deg, as ``respond``).
    damping_ratio : float, optional
        zeta (default 0.002).
    duration : float, optional
        Record length [s] after the end of the umbra; default the penumbra plus
        ``WINDOW_PERIODS[1]`` + 1 periods.
    cant_angle : float, optional
        gamma [rad]; default the case's.
    initial_temperature : float, optional
        Longeron temperature at the end of the umbra [K]; default :func:`sunrise_temperature`.
    rtol : float, optional
        Integrator relative tolerance.
    progress : callable, optional
        Called with one line of text before the two integrations (nonlinear and radiation models,
        which take seconds), once the inputs are checked.

    Returns
    -------
    EclipseExit

    Raises
    ------
    InputError
        If the orbit has no umbra (no sunrise), or bad options.
    """
    orbit = case_orbit(array) if orbit is None else orbit
    geometry = orbit.shadow(array)
    events = eclipse_events(geometry)
    if not events.has_umbra:
        what = "penumbra only (the sun never sets)" if events.has_eclipse else "no eclipse"
        raise InputError(
            f"orbit: {what} at beta = {math.degrees(orbit.beta_angle):.4g} deg, {orbit.altitude / 1e3:.6g} km: "
            "no sunrise to simulate",
            field="orbit.beta_angle",
            value=orbit.beta_angle,
            allowed=f"{what} at this beta angle: no sunrise to simulate",
        )
    if initial_temperature is not None:  # the radiation model starts from it; every model reports it
        initial_temperature = validation.checked(initial_temperature, "initial_temperature", "positive", "K")
    temperature = sunrise_temperature(array, orbit) if initial_temperature is None else initial_temperature
    if orbit.flux(array) != array.sun.flux:  # the environment set's solar flux drives the response too
        array = array.replace(**{"sun.flux": orbit.flux(array)})
    reduction = sdof_reduction(array)
    period = 2.0 * math.pi / reduction.omega0_rad_s
    penumbra = events.penumbra_duration
    start = events.umbra_exit_time
    samples = max(PROFILE_SAMPLES, math.ceil(SAMPLES_PER_RADIAN * reduction.omega0_rad_s * penumbra) + 1)
    profile_time = np.linspace(0.0, penumbra, samples)
    profile = geometry.visible_fraction(geometry.mean_motion * (start + profile_time))
    profile[-1] = 1.0
    if duration is None:
        duration = penumbra + (WINDOW_PERIODS[1] + 1.0) * period
    window = (penumbra + WINDOW_PERIODS[0] * period, penumbra + WINDOW_PERIODS[1] * period)
    if duration < window[1]:
        raise InputError(
            f"duration = {duration:.6g} s: must be >= {window[1]:.6g} s (the penumbra and {WINDOW_PERIODS[1]:g} periods)",
            field="duration",
            value=duration,
            allowed=f"must be >= {window[1]:.6g} s",
        )
    step_time = penumbra - float(np.trapezoid(profile, profile_time))

    def emerging(t: float) -> float:
        return float(np.interp(t, profile_time, profile, right=1.0))

    def instant(t: float) -> float:
        return 1.0 if t >= step_time else 0.0

    settings: dict[str, Any] = {
        "solar_angle": solar_angle,
        "damping_ratio": damping_ratio,
        "duration": duration,
        "model": model,
        "cant_angle": cant_angle,
        "initial_temperature": temperature if model == "radiation" else None,
        "rtol": rtol,
        "reduction": reduction,
    }
    if progress is not None and model != "linear":
        progress(f"integrating the {model} model twice (real and instant sunrise)...")
    kinks = [float(t) for t in profile_time]
    real = sunrise_response(array, visible_fraction=emerging, breakpoints=[kinks[0], kinks[-1]], **settings)
    step = sunrise_response(array, visible_fraction=instant, breakpoints=[step_time], **settings)
    mode = flexural_modes(array, count=1)[0]
    per_displacement = array.truss.flexural_stiffness * float(mode.truss_shape(0.0, 2))
    return EclipseExit(
        array=array,
        orbit=orbit,
        events=events,
        sunrise_temperature=float(temperature),
        real=real,
        step=step,
        profile_time=profile_time,
        profile_fraction=profile,
        step_time=step_time,
        root_moment_per_tip_displacement=per_displacement,
        window=window,
    )
