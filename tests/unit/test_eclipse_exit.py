"""The coupled response through the real sunrise (parallel_member.eclipse_exit, parallel_member.sunrise)."""

import dataclasses
import math

import numpy as np
import pytest

from thermovib.environment.eclipse import eclipse_events
from thermovib.environment.orbit import CircularOrbit, case_orbit, sunrise_temperature
from thermovib.errors import InputError
from thermovib.parallel_member.eclipse_exit import eclipse_exit
from thermovib.parallel_member.response import thermal_response
from thermovib.parallel_member.sunrise import emergence_amplitude_ratio, sunrise_response

SETTINGS = dict(solar_angle=math.radians(80), damping_ratio=0.002, duration=100.0, cant_angle=0.0)


@pytest.mark.parametrize("model", ["linear", "nonlinear", "radiation"])
def test_full_sun_reproduces_the_step_models(ssf, model):
    extra = {"initial_temperature": 250.0} if model == "radiation" else {}
    step = thermal_response(ssf, model=model, **SETTINGS, **extra)
    ours = sunrise_response(ssf, visible_fraction=lambda t: 1.0, model=model, **SETTINGS, **extra)
    scale = np.max(np.abs(step.vibratory))
    assert np.max(np.abs(ours.tip_displacement - step.tip_displacement)) < 1e-5 * scale  # both integrators ~1e-7
    np.testing.assert_allclose(ours.quasi_static, step.quasi_static, rtol=1e-6, atol=1e-9 * scale)


def test_amplitude_ratio_is_the_fourier_transform_of_the_emergence(ssf):
    # Linear single-mode model, theta_s small (c_0 ~ sin theta_s negligible), light damping:
    # V'' + omega_0^2 V = (b_0 / omega_0^2) nu', so the ratio is |int nu' exp(-i omega_0 t) dt|.
    result = eclipse_exit(ssf, solar_angle=math.radians(2.0), damping_ratio=1e-4)
    predicted = emergence_amplitude_ratio(
        result.profile_time, result.profile_fraction, result.real.flutter.omega0_rad_s
    )
    measured = result.vibratory_amplitude / result.step_vibratory_amplitude
    # Fitted amplitudes: only the neglected damping and coupling (zeta = 1e-4, theta_s = 2 deg) differ.
    assert measured == pytest.approx(predicted, rel=1e-3)
    assert measured < 0.5  # an 8 s emergence against an 8.7 s period: the real sunrise excites far less


@pytest.mark.parametrize("zeta", [0.002, 0.02])
def test_a_slow_emergence_gives_its_vibration_not_the_damping_lag(ssf, zeta):
    # GEO: a 127 s emergence against the 8.7 s period leaves a vibration of some 0.5 % of the
    # step's, smaller than the damping lag -(2 zeta / omega_0) U_qs' that U - U_qs also holds
    # (its largest value in the window gave a ratio of 0.12 at zeta = 0.02). The fitted amplitude
    # follows the prediction with the coupled root of Eq. (34) to the integrator's accuracy.
    orbit = dataclasses.replace(case_orbit(ssf), altitude=35_786e3)
    result = eclipse_exit(ssf, orbit, damping_ratio=zeta)
    measured = result.vibratory_amplitude / result.step_vibratory_amplitude
    assert measured == pytest.approx(result.predicted_amplitude_ratio, rel=1e-3)
    assert measured < 0.01
    inside = (result.real.time >= result.window[0]) & (result.real.time <= result.window[1])
    assert np.max(np.abs(result.real.vibratory[inside])) > 1.5 * result.vibratory_amplitude  # the lag it leaves out


def test_the_prediction_with_a_decaying_root_is_that_of_a_damped_ramp():
    # A linear ramp over T compared with a step at T / 2: |2 sinh(lambda T / 2) / (lambda T)|.
    time = np.linspace(0.0, 2.0, 2001)
    root = complex(-0.4, 3.0)
    expected = abs(2 * np.sinh(root) / (2 * root))
    ratio = emergence_amplitude_ratio(time, time / 2.0, root.imag, growth_rate=root.real, step_time=1.0)
    assert ratio == pytest.approx(expected, rel=1e-9)


def test_fourier_ratio_limits():
    time = np.linspace(0.0, 1.0, 1001)
    ramp = time.copy()
    assert emergence_amplitude_ratio(time, ramp, 1e-6) == pytest.approx(1.0, rel=1e-9)  # slow mode: a step
    # A linear ramp of length T: |sin(omega T / 2) / (omega T / 2)|.
    omega = 3.0
    assert emergence_amplitude_ratio(time, ramp, omega) == pytest.approx(abs(math.sin(1.5) / 1.5), rel=1e-9)


def test_summary_keys_and_the_sunrise_temperature(ssf):
    data = eclipse_exit(ssf).to_dict()
    for key in (
        "altitude_km",
        "beta_deg",
        "eclipse_duration_s",
        "penumbra_duration_s",
        "sunrise_temperature_k",
        "quasi_static_tip_deflection_m",
        "vibratory_amplitude_m",
        "step_vibratory_amplitude_m",
        "amplitude_ratio",
        "peak_root_moment_n_m",
        "history",
    ):
        assert key in data
    assert data["sunrise_temperature_k"] == pytest.approx(sunrise_temperature(ssf))
    assert {c["name"] for c in data["history"]["columns"]} >= {"time_s", "tip_displacement_m", "root_moment_n_m"}


def test_no_sunrise_is_refused(ssf):
    with pytest.raises(InputError, match="no eclipse"):
        eclipse_exit(ssf, CircularOrbit(4e5, math.radians(80), 237.0, 0.3))


def test_environment_set_flux_drives_the_response(ssf):
    from thermovib.environment.orbit import case_orbit

    hot = eclipse_exit(ssf, case_orbit(ssf, "hot"))
    nominal = eclipse_exit(ssf)
    assert hot.array.sun.flux == 1414.0 and nominal.array.sun.flux == ssf.sun.flux
    # The quasi-static bow grows with the absorbed flux (linear model: proportional to q_s).
    ratio = hot.real.quasi_static[-1] / nominal.real.quasi_static[-1]
    assert ratio == pytest.approx(1414.0 / ssf.sun.flux, rel=1e-6)


def test_a_long_penumbra_is_sampled_finely_enough(ssf):
    # GEO at beta = 8.4 deg: a 92 rad emergence (omega_0 T_p) whose vibration is a deep cancellation.
    # 401 samples of nu(t) lost 8 % of it; the ratio now agrees with one on a profile 4 times finer.
    orbit = dataclasses.replace(case_orbit(ssf), altitude=35_786e3, beta_angle=math.radians(8.4))
    result = eclipse_exit(ssf, orbit)
    geometry = orbit.shadow(ssf)
    events = eclipse_events(geometry)
    fine = np.linspace(0.0, events.penumbra_duration, 4 * result.profile_time.size)
    fraction = geometry.visible_fraction(geometry.mean_motion * (events.umbra_exit_time + fine))
    fraction[-1] = 1.0
    root = result.vibration_root
    step_time = events.penumbra_duration - float(np.trapezoid(fraction, fine))
    reference = emergence_amplitude_ratio(fine, fraction, root.imag, growth_rate=root.real, step_time=step_time)
    assert result.predicted_amplitude_ratio == pytest.approx(reference, rel=1e-4)
    measured = result.vibratory_amplitude / result.step_vibratory_amplitude
    assert measured == pytest.approx(reference, rel=1e-3)


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_a_sunrise_temperature_below_zero_kelvin_is_refused_by_every_model(ssf, model):
    # The linear and nonlinear models only report it, but reported it as given (-50 K).
    with pytest.raises(InputError, match="initial_temperature = -50 K: must be > 0"):
        eclipse_exit(ssf, model=model, initial_temperature=-50.0)
