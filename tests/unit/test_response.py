"""Time-domain response after sunrise: models, decomposition, fitted rates, convergence."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from thermovib.errors import ConvergenceError, InputError
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.response import (
    above_amplitude_floor,
    envelope_rate,
    extremum_amplitudes,
    thermal_response,
)
from thermovib.parallel_member.stability import flutter_point, thermal_coupling_coefficient
from thermovib.parallel_member.thermal import temperature_difference_without_radiation

DEG = math.pi / 180
STABLE = dict(solar_angle=80 * DEG, damping_ratio=2e-4, cant_angle=0.0)
"""The least damped Fig. 12 point at its steepest sun: the thermal coupling is largest here."""

RATE_RTOL = 1e-8
"""Integrator tolerance of the long runs whose fitted rates are checked to 1 %: at 1e-8 the tip
history of a 1800 s radiation run is within 3e-6 of its amplitude and the fitted rate within 4e-6
relative of an rtol 1e-12 run, four decades below what these tests resolve."""


@pytest.fixture(scope="module")
def reduction(ssf):
    return sdof_reduction(ssf)


@pytest.fixture(scope="module")
def unstable(ssf):
    """Artificially unstable SSF: alpha_T x 1000 and zeta = 1e-5 give eta = 13.8 > eta_cr = 0.33."""
    return ssf.replace(**{"longeron.thermal_expansion": 1000 * ssf.longeron.thermal_expansion})


@pytest.fixture(scope="module")
def stable_linear(ssf, reduction):
    return thermal_response(ssf, duration=3000.0, model="linear", reduction=reduction, **STABLE)


def _relative(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


# ------------------------------------------------------------------ rates: Eq. (34) in the time domain


def test_stable_ssf_linear_rate_matches_the_cubic(ssf, stable_linear):
    response = stable_linear
    assert response.predicted_rate < 0 and response.flutter.stable
    assert response.fitted_rate == pytest.approx(response.predicted_rate, rel=1e-2)
    # Finer still: the fit resolves the thermal shift eta / (2 tau) of the rate (0.2 % of it).
    damping_only = -STABLE["damping_ratio"] * response.flutter.omega0_rad_s
    assert abs(response.fitted_rate - response.predicted_rate) < 0.1 * abs(response.predicted_rate - damping_only)


@pytest.mark.slow  # a few seconds: thousands of seconds of nonlinear or radiation response
def test_stable_ssf_nonlinear_rate_matches_the_cubic(ssf, reduction):
    response = thermal_response(ssf, duration=3000.0, model="nonlinear", rtol=RATE_RTOL, reduction=reduction, **STABLE)
    assert response.fitted_rate == pytest.approx(response.predicted_rate, rel=1e-2)
    damping_only = -STABLE["damping_ratio"] * response.flutter.omega0_rad_s
    assert abs(response.fitted_rate - response.predicted_rate) < 0.1 * abs(response.predicted_rate - damping_only)


@pytest.mark.slow  # a few seconds: thousands of seconds of nonlinear or radiation response
def test_stable_ssf_radiation_rate_matches_the_cubic(ssf, reduction):
    # Radiation adds a relaxation lambda to the thermal root; to first order the pair's real part
    # -zeta omega_0 + c_0 / (2 omega_0^2) is unchanged, so Eq. (34) still predicts the decay.
    response = thermal_response(
        ssf, duration=2000.0, model="radiation", nodes=8, rtol=RATE_RTOL, reduction=reduction, **STABLE
    )
    assert response.fitted_rate == pytest.approx(response.predicted_rate, rel=1e-2)


def test_unstable_variant_grows_at_the_cubic_rate(unstable, reduction):
    response = thermal_response(
        unstable,
        solar_angle=80 * DEG,
        damping_ratio=1e-5,
        cant_angle=0.0,
        duration=3000.0,
        model="linear",
        reduction=reduction,
    )
    assert not response.flutter.stable and response.flutter.eta > response.flutter.eta_critical
    assert response.predicted_rate > 0
    assert response.fitted_rate == pytest.approx(response.predicted_rate, rel=1e-2)
    summary = response.summary()
    assert summary["vibratory_amplitude_end_m"] > 2 * summary["vibratory_amplitude_start_m"]


@pytest.mark.slow  # a few seconds: thousands of seconds of nonlinear or radiation response
def test_unstable_variant_also_flutters_without_linearising(unstable, reduction):
    # By the time the growth is visible the quasi-static slope is O(cot theta_s) (about 0.3 rad
    # here), so the un-linearised rate differs from Eq. (34) by about 1 %; it still grows.
    response = thermal_response(
        unstable,
        solar_angle=80 * DEG,
        damping_ratio=1e-5,
        cant_angle=0.0,
        duration=3000.0,
        model="nonlinear",
        nodes=8,
        rtol=RATE_RTOL,
        reduction=reduction,
    )
    assert response.fitted_rate > 0
    assert response.fitted_rate == pytest.approx(response.predicted_rate, rel=5e-2)


# ------------------------------------------------------------------ models agree; convergence


def test_linear_propagation_against_an_independent_integration(ssf, reduction):
    response = thermal_response(ssf, duration=300.0, model="linear", reduction=reduction, **STABLE)
    _, damping, omega_squared, constant = response.flutter.coefficients
    forcing = (
        thermal_coupling_coefficient(ssf, cant_angle=0.0)
        * math.cos(STABLE["solar_angle"])
        * reduction.curvature_integral
        / reduction.mass
    )

    def eq33(t, y):  # y = (int U, U, U')
        return [y[1], y[2], -damping * y[2] - omega_squared * y[1] - constant * y[0] - forcing * t]

    solution = solve_ivp(eq33, (0, 300.0), [0, 0, 0], method="DOP853", t_eval=response.time, rtol=1e-13, atol=1e-20)
    assert _relative(response.tip_displacement, solution.y[1]) < 1e-9
    assert _relative(response.vibratory, solution.y[1] - response.quasi_static) < 1e-7


def test_linear_quasi_static_part_is_the_inertia_free_solution(ssf, reduction):
    response = thermal_response(ssf, duration=300.0, model="linear", reduction=reduction, **STABLE)
    _, _, omega_squared, constant = response.flutter.coefficients
    forcing = (
        thermal_coupling_coefficient(ssf, cant_angle=0.0)
        * math.cos(STABLE["solar_angle"])
        * reduction.curvature_integral
        / reduction.mass
    )
    # omega_0^2 U_qs + c_0 int U_qs = -b_0 t, differentiated: omega_0^2 U_qs' + c_0 U_qs = -b_0.
    derivative = np.gradient(response.quasi_static, response.time, edge_order=2)
    np.testing.assert_allclose(omega_squared * derivative + constant * response.quasi_static, -forcing, rtol=1e-8)


def test_linear_and_unlinearised_agree_for_small_slopes(ssf, reduction):
    disagreement = []
    for scale in (1.0, 10.0):
        variant = ssf.replace(**{"longeron.thermal_expansion": scale * ssf.longeron.thermal_expansion})
        linear = thermal_response(variant, duration=300.0, model="linear", reduction=reduction, **STABLE)
        nonlinear = thermal_response(
            variant, duration=300.0, model="nonlinear", rtol=1e-12, reduction=reduction, **STABLE
        )
        disagreement.append(_relative(nonlinear.tip_displacement, linear.tip_displacement))
        if scale == 1.0:
            assert disagreement[0] < 1e-8
            assert _relative(nonlinear.vibratory, linear.vibratory) < 1e-8
            assert _relative(nonlinear.quasi_static, linear.quasi_static) < 1e-8
    # The linearisation error is O(slope^2): ten times the slope, a hundred times the error.
    assert 50 < disagreement[1] / disagreement[0] < 200


@pytest.mark.parametrize("model", ["nonlinear", "radiation"])
def test_integrator_tolerance_converges(ssf, reduction, model):
    reference = thermal_response(ssf, duration=200.0, model=model, rtol=1e-13, nodes=8, reduction=reduction, **STABLE)
    amplitude = np.max(np.abs(reference.vibratory))
    errors = []
    for rtol in (1e-6, 1e-8, 1e-10):
        response = thermal_response(ssf, duration=200.0, model=model, rtol=rtol, nodes=8, reduction=reduction, **STABLE)
        errors.append(np.max(np.abs(response.tip_displacement - reference.tip_displacement)) / amplitude)
    assert errors[0] > errors[1] > errors[2]
    assert errors[0] / errors[2] > 100  # error ~ rtol
    assert errors[2] < 1e-6  # the default rtol resolves the vibration to better than 1e-6 of its size


@pytest.mark.parametrize("model", ["nonlinear", "radiation"])
def test_gauss_nodes_converge(ssf, reduction, model):
    reference = thermal_response(ssf, duration=100.0, model=model, rtol=1e-12, nodes=16, reduction=reduction, **STABLE)
    amplitude = np.max(np.abs(reference.vibratory))
    errors = [
        np.max(
            np.abs(
                thermal_response(
                    ssf, duration=100.0, model=model, rtol=1e-12, nodes=n, reduction=reduction, **STABLE
                ).tip_displacement
                - reference.tip_displacement
            )
        )
        / amplitude
        for n in (2, 4, 8)
    ]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-8


@pytest.mark.slow  # a few seconds: thousands of seconds of nonlinear or radiation response
def test_radiation_model_temperature_difference(ssf, reduction):
    response = thermal_response(
        ssf, duration=600.0, model="radiation", nodes=8, rtol=RATE_RTOL, reduction=reduction, **STABLE
    )
    without = temperature_difference_without_radiation(ssf, response.time, solar_angle=STABLE["solar_angle"])
    assert response.temperature_difference[0] == 0.0
    assert np.all(response.temperature_difference[1:] < without[1:])
    np.testing.assert_allclose(response.temperature_difference[1:50], without[1:50], rtol=1e-2)
    colder = thermal_response(
        ssf,
        duration=600.0,
        model="radiation",
        nodes=8,
        initial_temperature=150.0,
        rtol=RATE_RTOL,
        reduction=reduction,
        **STABLE,
    )
    assert colder.initial_temperature == 150.0
    # A colder truss radiates less, so the difference grows faster.
    assert colder.temperature_difference[-1] > response.temperature_difference[-1]


# ------------------------------------------------------------------ envelope fit


@pytest.mark.parametrize("rate", [-3e-3, -1e-4, 2e-4])
def test_envelope_rate_recovers_synthetic_rate(rate):
    time = np.linspace(0, 1000, 4001)
    # An offset and a slow drift (slower than the oscillation's own slope) do not bias the fit.
    signal = 1e-3 * np.exp(rate * time) * np.cos(0.72 * time + 0.3) + 5e-2 + 1e-7 * time
    assert envelope_rate(time, signal) == pytest.approx(rate, rel=1e-3)


@pytest.mark.parametrize("zeta", [0.002, 0.02])
def test_a_decayed_vibration_is_not_read_off_the_damping_lag(ssf, reduction, zeta):
    # U - U_qs also holds the quasi-static part's damping lag, about -(2 zeta / omega_0) U_qs'
    # (2.6e-7 m at zeta = 0.02). After 1800 s at zeta = 0.02 the vibration has decayed by e^-26,
    # below that lag: the largest |U - U_qs| of the last eighth read 2.6e-7 m, and the extrema
    # there, the lag's curvature, put the fitted rate 0.4 % off Eq. (34)'s.
    response = thermal_response(
        ssf, solar_angle=math.radians(80), damping_ratio=zeta, duration=1800.0, reduction=reduction
    )
    assert response.fitted_rate == pytest.approx(response.predicted_rate, rel=1e-4)
    start, end = response.vibratory_amplitudes
    if zeta == 0.02:
        assert end is None  # decayed into the lag: no amplitude to give
    else:  # the envelope exp(rate t) between the first and the last eighth, to the window's edges
        decay = math.exp(response.predicted_rate * (7 / 8) * response.time[-1])
        assert end == pytest.approx(start * decay, rel=2e-2)


def test_a_short_record_still_gives_its_amplitudes(ssf, reduction):
    # 30 s, 3.4 periods: each window is at least 1.5 periods, so it holds an extremum.
    settings = dict(solar_angle=math.radians(80), damping_ratio=0.002, reduction=reduction)
    start, end = thermal_response(ssf, duration=30.0, **settings).vibratory_amplitudes
    assert start == pytest.approx(end, rel=0.05) and start > 1e-6
    assert thermal_response(ssf, duration=10.0, **settings).vibratory_amplitudes == (None, None)  # < 1.5 periods


def test_a_vibration_growing_past_the_floor_keeps_every_extremum():
    # The floor is relative to the vibration at the start: a flutter record growing by e^30 is fitted whole.
    time = np.linspace(0.0, 3000.0, 120_001)
    signal = 1e-6 * np.exp(1e-2 * time) * np.cos(0.72 * time) + 1e-3 + 1e-7 * time
    times, amplitudes = extremum_amplitudes(time, signal)
    assert above_amplitude_floor(times, amplitudes)[0].size == times.size
    assert envelope_rate(time, signal) == pytest.approx(1e-2, rel=1e-3)


def test_envelope_rate_needs_extrema():
    time = np.linspace(0, 10, 101)
    with pytest.raises(ConvergenceError, match="extrema"):
        envelope_rate(time, time**2)
    with pytest.raises(InputError):
        envelope_rate(time, time[:-1])


# ------------------------------------------------------------------ results and bad input


def test_result_forms(stable_linear):
    response = stable_linear
    data = response.to_dict()
    assert {"model", "fitted_rate_per_s", "predicted_rate_per_s", "history", "case", "thermovib_version"} <= set(data)
    assert len(data["history"]["time_s"]) == response.time.size
    # Plain data: strict JSON takes it as it is. The integrator tolerance does not apply to the
    # exact propagation of the linear model: None (it was NaN, which strict JSON refuses).
    json.dumps(data, allow_nan=False)
    assert response.rtol != response.rtol and data["rtol"] is None
    lines = response.to_csv().splitlines()
    assert lines[0] == "time_s,tip_displacement_m,quasi_static_m,vibratory_m,temperature_difference_k"
    assert len(lines) == response.time.size + 1
    assert float(lines[-1].split(",")[1]) == response.tip_displacement[-1]
    np.testing.assert_array_equal(response.vibratory, response.tip_displacement - response.quasi_static)
    assert response.tip_displacement[0] == 0.0 and response.quasi_static[0] == 0.0
    figure = response.plot()
    assert len(figure.axes) == 2


@pytest.mark.parametrize(
    "options, message",
    [
        ({"duration": 0.0}, "duration"),
        ({"duration": -5.0}, "duration"),
        ({"duration": math.inf}, "duration"),
        ({"damping_ratio": 1.0}, r"damping_ratio = 1: must be in \(0, 1\)"),
        ({"damping_ratio": 0.0}, "damping_ratio"),
        ({"solar_angle": 90 * DEG}, "solar_angle"),
        ({"model": "quadratic"}, "model"),
        ({"initial_temperature": 200.0}, "initial_temperature"),
        ({"model": "radiation", "initial_temperature": -3.0}, "initial_temperature"),
        ({"model": "nonlinear", "rtol": 1e-2}, "rtol"),
        ({"model": "nonlinear", "nodes": 1}, "nodes"),
        ({"samples_per_period": 4}, "samples_per_period"),
        ({"duration": 1e9}, "samples"),
    ],
)
def test_bad_input_is_refused(ssf, options, message):
    arguments = {"solar_angle": 0.5, "damping_ratio": 0.01, "duration": 10.0, **options}
    with pytest.raises(InputError, match=message):
        thermal_response(ssf, **arguments)


def test_rate_is_nan_when_the_record_is_too_short(ssf, reduction):
    response = thermal_response(ssf, duration=5.0, reduction=reduction, **STABLE)
    assert math.isnan(response.fitted_rate)
    # The attribute is NaN; its summary (and JSON) says None, which strict JSON accepts.
    assert response.summary()["fitted_rate_per_s"] is None and response.summary()["rate_error"] is None
    assert flutter_point(ssf, **STABLE).growth_rate == response.predicted_rate
