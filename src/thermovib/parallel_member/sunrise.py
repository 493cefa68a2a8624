"""The coupled response of :mod:`thermovib.parallel_member.response` with a time-varying solar input.

Beyond the paper, whose night-to-day transition is an instant step. Here the solar flux on both
longerons is nu(t) q_s, nu(t) in [0, 1] the visible fraction of the solar disk as the spacecraft
leaves the Earth's shadow (:mod:`thermovib.environment.eclipse`); nu = 1 reproduces the step
models of :func:`~thermovib.parallel_member.response.thermal_response` exactly (same equations,
a test compares them). The three models:

``linear``
    Eq. (33) with the heating weighted by nu: Delta T ~ int_0^t nu(t') [cos theta_s +
    sin theta_s N_b' U(t')] dt', so the state (int nu U, U, U', int nu, and int nu U_qs for
    the quasi-static part) obeys I' = nu U, U'' + 2 zeta omega_0 U' + omega_0^2 U + c_0 I =
    -b_0 g, g' = nu. It is no longer time-invariant, so it is integrated (DOP853), not
    propagated with a matrix exponential.
``nonlinear``
    h(x, t) = int_0^t nu cos(theta_s - N_b'(x) U) dt' at the Gauss nodes (Eqs. 29, 31d).
``radiation``
    Eq. (26) with q_n = nu q_s cos(theta_s - N_b' U) (Eq. 25).

Assumption: SHAD of the rear longeron is that of the full solar disk throughout (while the disk
emerges its visible part is a lens, whose self-shadowing differs; the difference lasts only the
few seconds of the penumbra and scales a flux that is itself small then).

For a linear single-mode model the vibratory part V = U - U_qs obeys, neglecting damping and
c_0, V'' + omega_0^2 V = (b_0 / omega_0^2) nu'(t), so the vibration left after the transition
has the amplitude of the step's times |int nu'(t) exp(-i omega_0 t) dt|, the Fourier transform of
the emergence rate at omega_0 (:func:`emergence_amplitude_ratio`). With damping and the thermal
coupling the free vibration goes as exp(lambda t), lambda the oscillatory root of Eq. (34), and
each part of the emergence excites its share of it: against an instant sunrise at t_step the ratio
is |int nu'(t) exp(lambda (t_step - t)) dt|, which the undamped transform approaches when the
emergence is short against 1 / |Re lambda|. lambda is that of the full sun: during the emergence
the coupling c_0 of the linear model grows with nu, which this leaves out (small unless the design
is strongly coupled: 1.2 % for a fluttering variant).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray
from thermovib.designs import check_parameter
from thermovib.errors import InputError
from thermovib.parallel_member import thermal
from thermovib.parallel_member.reduction import SdofReduction
from thermovib.parallel_member.response import (
    MAX_SAMPLES,
    MODELS,
    ThermalResponse,
    integrate_with_restarts,
    integrated_response,
    response_record,
)
from thermovib.parallel_member.stability import flutter_point, resolve_reduction, thermal_coupling_coefficient

VisibleFraction = Callable[[float], float]
"""nu(t): visible fraction of the solar disk [-] at time t [s] after the start of the record."""


def emergence_amplitude_ratio(
    time, visible_fraction, omega: float, *, growth_rate: float = 0.0, step_time: float = 0.0
) -> float:
    """|int nu'(t) exp(lambda (t_step - t)) dt|, lambda = growth_rate + i omega, over a sampled emergence [-].

    The vibration left by the emergence nu(t) from 0 to 1 against that of an instant sunrise at
    ``step_time``, for a free vibration exp(lambda t) (module docstring). With ``growth_rate`` 0
    (undamped) it is the modulus of the Fourier transform of nu' at omega, whatever ``step_time``.

    Parameters
    ----------
    time : array_like
        Increasing sample times [s], covering the whole emergence.
    visible_fraction : array_like
        nu at those times [-], 0 at the first and 1 at the last.
    omega : float
        Angular frequency of the free vibration, Im lambda [rad/s] (omega_0 undamped).
    growth_rate : float, optional
        Re lambda [1/s], negative for a decaying vibration (default 0: undamped).
    step_time : float, optional
        Time of the instant sunrise compared with [s] (only matters with a ``growth_rate``).

    Notes
    -----
    nu is taken piecewise linear between the samples, for which the integral is exact:
    on each interval the rate is constant, and int exp(lambda (t_step - t)) dt is written in closed form.
    """
    time = np.asarray(time, dtype=float)
    fraction = np.asarray(visible_fraction, dtype=float)
    start, end = time[:-1], time[1:]
    rate = np.diff(fraction) / np.diff(time)
    root = complex(growth_rate, omega)
    integral = np.where(
        abs(root) * (end - start) > 1e-12,
        (np.exp(root * (step_time - start)) - np.exp(root * (step_time - end))) / (root if root != 0 else 1.0),
        (end - start) * np.exp(root * (step_time - 0.5 * (start + end))),
    )
    return float(abs(np.sum(rate * integral)))


def sunrise_response(
    array: SolarArray,
    *,
    visible_fraction: VisibleFraction,
    breakpoints: Sequence[float] = (),
    solar_angle: float,
    damping_ratio: float,
    duration: float,
    model: str = "linear",
    cant_angle: float | None = None,
    initial_temperature: float | None = None,
    rtol: float = 1e-9,
    nodes: int = 16,
    samples_per_period: int = 32,
    reduction: SdofReduction | None = None,
    shadow_factor: float | None = None,
) -> ThermalResponse:
    """Tip response U(t) with the solar input nu(t) q_s (module docstring).

    Parameters
    ----------
    visible_fraction : callable
        nu(t) [-] for t [s] in [0, duration]; continuous between ``breakpoints``.
    breakpoints : sequence of float
        Times [s] where nu or its slope jumps (the integrator restarts there).
    solar_angle, damping_ratio, duration, model, cant_angle, initial_temperature, rtol, nodes,
    samples_per_period, reduction, shadow_factor
        As for :func:`~thermovib.parallel_member.response.thermal_response`; ``initial_temperature``
        [K] is required by the radiation model (the caller's sunrise temperature).

    Returns
    -------
    ThermalResponse
    """
    if model not in MODELS:
        raise InputError(f"model = {model!r}: must be one of {', '.join(MODELS)}", field="model", value=model)
    theta = check_parameter("solar_angle", solar_angle)
    zeta = check_parameter("damping_ratio", damping_ratio)
    duration = validation.checked(duration, "duration", "positive", "s")
    gamma = thermal.cant(array, cant_angle)
    shad = thermal.rear_shadow_factor(array, shadow_factor)
    start = None
    if model == "radiation":
        if initial_temperature is None:
            raise InputError("initial_temperature: required by model = 'radiation'", field="initial_temperature")
        start = validation.checked(initial_temperature, "initial_temperature", "positive", "K")
    reduction = resolve_reduction(array, reduction)
    point = flutter_point(
        array, solar_angle=theta, damping_ratio=zeta, cant_angle=gamma, reduction=reduction, shadow_factor=shad
    )
    omega0 = reduction.omega0_rad_s
    count = int(math.ceil(duration * omega0 / (2.0 * math.pi) * samples_per_period)) + 1
    if count > MAX_SAMPLES:
        raise InputError(
            f"duration = {duration:.6g} s: gives {count} samples, more than {MAX_SAMPLES}",
            field="duration",
            value=duration,
        )
    time = np.linspace(0.0, duration, max(count, 3))
    coupling = thermal_coupling_coefficient(array, cant_angle=gamma, shadow_factor=shad)
    rate = thermal.heating_rate_difference(array, shad)
    _, damping, omega_squared, constant = point.coefficients
    if model == "linear":
        forcing = coupling * math.cos(theta) * reduction.curvature_integral / reduction.mass  # b_0
        weighted_slope = reduction.slope_curvature_integral / reduction.curvature_integral

        def rhs(t, y):
            nu = visible_fraction(t)
            integral, u, v, heat, integral_qs = y
            u_qs = -(forcing * heat + constant * integral_qs) / omega_squared
            return [nu * u, v, -constant * integral - omega_squared * u - damping * v - forcing * heat, nu, nu * u_qs]

        scale = abs(forcing) / omega0**3
        atol = 1e-3 * rtol * np.array([scale, scale, scale * omega0, 1.0 / omega0, scale])
        y = integrate_with_restarts(rhs, np.zeros(5), time, breakpoints, rtol, atol, model)
        displacement = y[1]
        quasi_static = -(forcing * y[3] + constant * y[4]) / omega_squared
        difference = rate * (math.cos(theta) * y[3] + math.sin(theta) * weighted_slope * y[0])
    else:
        nodes = validation.integer(nodes, "nodes", 2, 1000)
        # The step response's own right-hand sides (Eqs. 25-31), with the flux weighted by nu(t).
        displacement, quasi_static, difference = integrated_response(
            model, array, reduction, point, coupling, time, gamma, shad, start, rtol, nodes,
            visible=visible_fraction, breakpoints=breakpoints,
        )  # fmt: skip
    return response_record(
        array, model, time, (displacement, quasi_static, difference), point, theta, zeta, gamma, start,
        float(rtol), 0 if model == "linear" else nodes,
    )  # fmt: skip
