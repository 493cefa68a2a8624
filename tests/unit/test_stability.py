"""Thermal groups (Eqs. 26-28, 36) and the flutter criterion (Eqs. 34-37)."""

import json
import math

import numpy as np
import pytest

from thermovib.config import STEFAN_BOLTZMANN
from thermovib.environment.orbit import orbit_temperature, sunrise_temperature
from thermovib.errors import InputError
from thermovib.geometry.shadow import member_shadow_factor
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.response import thermal_response
from thermovib.parallel_member.stability import (
    characteristic_coefficients,
    characteristic_roots,
    flutter_point,
    stability_map,
    stability_parameter,
    thermal_coupling_coefficient,
    time_constant_ratio,
)
from thermovib.parallel_member.thermal import (
    heating_rate_difference,
    longeron_temperatures,
    radiation_temperature,
    sunlit_equilibrium_temperature,
    temperature_difference_without_radiation,
    thermal_moment,
    thermal_time_constant,
)
from thermovib.results import to_json

DEG = math.pi / 180


@pytest.fixture(scope="module")
def reduction(ssf):
    return sdof_reduction(ssf)


# ------------------------------------------------------------------ thermal groups


def test_radiation_temperature_is_the_fourth_power_difference_of_the_equilibria(ssf):
    shad = member_shadow_factor(ssf)
    front = sunlit_equilibrium_temperature(ssf)
    rear = sunlit_equilibrium_temperature(ssf, shadow_factor=shad)
    assert radiation_temperature(ssf) ** 4 == pytest.approx(front**4 - rear**4, rel=1e-13)  # Eq. (36d)


def test_time_constant_and_heating_rate(ssf):
    longeron = ssf.longeron
    capacity = longeron.density * longeron.specific_heat * ssf.truss.longeron_width
    temperature = radiation_temperature(ssf)
    assert thermal_time_constant(ssf) == pytest.approx(
        capacity / (4 * STEFAN_BOLTZMANN * longeron.emissivity * temperature**3), rel=1e-14
    )  # Eq. (36a)
    # alpha (1 - SHAD) q_s / (rho c d) = T_R / tau.
    assert heating_rate_difference(ssf) == pytest.approx(temperature / thermal_time_constant(ssf), rel=1e-13)


def test_explicit_shadow_factor(ssf):
    assert radiation_temperature(ssf, 0.0) > radiation_temperature(ssf) > radiation_temperature(ssf, 0.9)
    assert radiation_temperature(ssf, 1.0) == 0.0  # no shadow: no gradient (one rule for SHAD: [0, 1])
    for bad in (1.5, -0.1, "x"):
        with pytest.raises(InputError, match="shadow_factor"):
            radiation_temperature(ssf, bad)


def test_thermal_moment_eq28(ssf):
    truss = ssf.truss
    moment = thermal_moment(ssf, 2.0, cant_angle=30 * DEG)
    assert moment == pytest.approx(
        truss.longeron_modulus
        * ssf.longeron.thermal_expansion
        * truss.longeron_spacing
        * truss.longeron_area
        * math.cos(30 * DEG)
        * 2.0
        / 4,
        rel=1e-14,
    )
    # E A D / 4 = EI / D with I = A D^2 / 4.
    assert moment == pytest.approx(
        truss.flexural_stiffness * ssf.longeron.thermal_expansion * math.cos(30 * DEG) * 2.0 / truss.longeron_spacing,
        rel=1e-13,
    )
    assert thermal_moment(ssf, 1.0) == pytest.approx(thermal_moment(ssf, 1.0, truss.cant_angle), rel=1e-15)
    np.testing.assert_allclose(thermal_moment(ssf, [1.0, 2.0], 0.0), np.array([0.5, 1.0]) * moment / math.cos(30 * DEG))
    with pytest.raises(InputError, match="cant_angle"):
        thermal_moment(ssf, 1.0, cant_angle=math.pi / 2)


def test_eq27_is_linear_in_time(ssf):
    values = temperature_difference_without_radiation(ssf, [0.0, 60.0, 120.0], solar_angle=40 * DEG)
    assert values[0] == 0.0
    assert values[2] == pytest.approx(2 * values[1], rel=1e-14)
    assert values[1] == pytest.approx(heating_rate_difference(ssf) * math.cos(40 * DEG) * 60.0, rel=1e-14)
    with pytest.raises(InputError, match="time"):
        temperature_difference_without_radiation(ssf, -1.0, solar_angle=0.0)


def _implicit_time(temperature, start, equilibrium, emission):
    """t(T) of dT/dt = emission (T_eq^4 - T^4), exact: [atanh + atan](T / T_eq) / (2 emission T_eq^3)."""

    def primitive(value):
        ratio = value / equilibrium
        hyperbolic = math.atanh(ratio) if ratio < 1 else math.atanh(1 / ratio)
        return (hyperbolic + math.atan(ratio)) / (2 * emission * equilibrium**3)

    return primitive(temperature) - primitive(start)


def test_eq26_members_match_the_closed_form(ssf):
    times = np.array([30.0, 300.0, 3000.0, 20000.0])
    history = longeron_temperatures(ssf, times, solar_angle=0.0)
    longeron = ssf.longeron
    emission = (
        4
        * STEFAN_BOLTZMANN
        * longeron.emissivity
        / (longeron.density * longeron.specific_heat * ssf.truss.longeron_width)
    )
    front_equilibrium = sunlit_equilibrium_temperature(ssf)
    rear_equilibrium = sunlit_equilibrium_temperature(ssf, shadow_factor=history.shadow_factor)
    start = history.initial_temperature
    assert start == sunrise_temperature(ssf)
    for time, front, rear in zip(times, history.front, history.rear):
        assert _implicit_time(front, start, front_equilibrium, emission) == pytest.approx(time, rel=1e-7)
        assert _implicit_time(rear, start, rear_equilibrium, emission) == pytest.approx(time, rel=1e-7)


def test_eq26_reduces_to_eq27_in_the_first_minutes(ssf):
    history = longeron_temperatures(ssf, [10.0, 120.0], solar_angle=20 * DEG)
    without = temperature_difference_without_radiation(ssf, [10.0, 120.0], solar_angle=20 * DEG)
    assert np.all(history.difference < without)  # radiation only removes heat from the hotter member
    np.testing.assert_allclose(history.difference, without, rtol=2e-2)


def test_every_model_that_starts_at_sunrise_defaults_to_one_temperature(ssf):
    """The API's radiation models, the time response and the orbit start from the same temperature."""
    expected = orbit_temperature(ssf).end_of_eclipse_temperature
    assert sunrise_temperature(ssf) == expected
    assert longeron_temperatures(ssf, [1.0], solar_angle=0.0).initial_temperature == expected
    reduction = sdof_reduction(ssf)
    response = thermal_response(
        ssf, reduction=reduction, solar_angle=0.5, damping_ratio=0.002, duration=20.0, model="radiation"
    )
    assert response.initial_temperature == expected
    assert 200.0 < expected < sunlit_equilibrium_temperature(ssf)


# ------------------------------------------------------------------ flutter criterion


@pytest.mark.parametrize("theta_deg, gamma_deg", [(5, 0), (45, 10), (80, -30), (-20, 0)])
def test_constant_term_is_eta_omega0_squared_over_tau(ssf, reduction, theta_deg, gamma_deg):
    theta, gamma = theta_deg * DEG, gamma_deg * DEG
    _, damping, stiffness_term, constant = characteristic_coefficients(
        ssf, solar_angle=theta, damping_ratio=0.01, cant_angle=gamma, reduction=reduction
    )
    eta = stability_parameter(ssf, solar_angle=theta, cant_angle=gamma, reduction=reduction)
    tau = thermal_time_constant(ssf)
    assert constant == pytest.approx(eta * reduction.omega0_rad_s**2 / tau, rel=1e-13)
    assert damping == pytest.approx(0.02 * reduction.omega0_rad_s, rel=1e-15)
    assert stiffness_term == pytest.approx(reduction.stiffness / reduction.mass, rel=1e-14)
    # C of Eq. (32c) = EI alpha_T cos(gamma) T_R / (D tau).
    expected = (
        ssf.truss.flexural_stiffness
        * ssf.longeron.thermal_expansion
        * math.cos(gamma)
        * radiation_temperature(ssf)
        / (ssf.truss.longeron_spacing * tau)
    )
    assert thermal_coupling_coefficient(ssf, cant_angle=gamma) == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("zeta", [1e-5, 2e-4, 0.02])
@pytest.mark.parametrize("scale", [1.0, 1e3, 1e5])
def test_routh_hurwitz_is_eta_below_eta_critical(ssf, reduction, zeta, scale):
    variant = ssf.replace(**{"longeron.thermal_expansion": ssf.longeron.thermal_expansion * scale})
    point = flutter_point(variant, solar_angle=60 * DEG, damping_ratio=zeta, cant_angle=0.0, reduction=reduction)
    _, a2, a1, a0 = point.coefficients
    assert (a2 * a1 > a0) == (point.eta < point.eta_critical) == point.stable  # Eqs. (35), (37)
    assert (point.growth_rate < 0) == point.stable
    assert point.eta_critical == pytest.approx(2 * zeta / point.kappa, rel=1e-15)
    assert point.margin == pytest.approx(point.eta_critical / point.eta, rel=1e-15)


def test_roots_satisfy_the_cubic(ssf, reduction):
    point = flutter_point(ssf, solar_angle=80 * DEG, damping_ratio=2e-4, cant_angle=0.0, reduction=reduction)
    _, a2, a1, a0 = point.coefficients
    real, upper, lower = point.roots
    assert real.imag == 0.0 and upper.imag > 0 and lower == upper.conjugate()
    for root in point.roots:
        assert abs(((root + a2) * root + a1) * root + a0) < 1e-15 * a1 * abs(root)
    assert sum(point.roots).real == pytest.approx(-a2, rel=1e-12)
    assert (real * upper * lower).real == pytest.approx(-a0, rel=1e-10)
    # First order in the small groups: thermal root -eta / tau, pair -zeta omega_0 + eta / (2 tau).
    assert point.thermal_root == pytest.approx(-point.eta / point.thermal_time_constant, rel=1e-3)
    assert point.growth_rate == pytest.approx(
        -2e-4 * point.omega0_rad_s + point.eta / (2 * point.thermal_time_constant), rel=1e-6
    )


def test_three_real_roots_are_ordered():
    roots = characteristic_roots((1.0, 6.0, 11.0, 6.0))  # (s + 1)(s + 2)(s + 3)
    assert [root.real for root in roots] == pytest.approx([-1.0, -2.0, -3.0], rel=1e-14)
    assert all(root.imag == 0 for root in roots)
    with pytest.raises(InputError, match="monic"):
        characteristic_roots((2.0, 1.0, 1.0, 1.0))


@pytest.mark.parametrize("theta_deg", [0.0, -5.0, -80.0])
def test_nonpositive_solar_angle_is_unconditionally_stable(ssf, reduction, theta_deg):
    point = flutter_point(ssf, solar_angle=theta_deg * DEG, damping_ratio=1e-6, cant_angle=0.0, reduction=reduction)
    assert point.eta <= 0 and point.stable and point.margin == math.inf
    assert point.growth_rate < 0  # the oscillatory pair always decays
    assert point.divergent == (theta_deg < 0)  # slow non-oscillatory drift, real root >= 0
    assert point.thermal_root >= 0
    data = json.loads(to_json(point.to_dict()))
    assert data["margin"] is None and data["stable"] is True


def test_default_cant_angle_is_the_arrays(ssf, reduction):
    default = flutter_point(ssf, solar_angle=30 * DEG, damping_ratio=0.002, reduction=reduction)
    aligned = flutter_point(ssf, solar_angle=30 * DEG, damping_ratio=0.002, cant_angle=0.0, reduction=reduction)
    assert default.cant_angle == ssf.truss.cant_angle
    assert default.eta == pytest.approx(aligned.eta * math.cos(ssf.truss.cant_angle), rel=1e-14)


@pytest.mark.parametrize("zeta", [0.0, 1.0, 1.5, -0.1, math.nan, True, "0.1"])
def test_damping_outside_unit_interval_is_refused(ssf, zeta):
    with pytest.raises(InputError, match=r"damping_ratio = .*: must be (in \(0, 1\)|finite|a number)"):
        flutter_point(ssf, solar_angle=0.1, damping_ratio=zeta)


@pytest.mark.parametrize("theta", [math.pi / 2, -math.pi / 2, 2.0, math.inf])
def test_solar_angle_of_90_degrees_or_more_is_refused(ssf, theta):
    with pytest.raises(InputError, match="solar_angle"):
        flutter_point(ssf, solar_angle=theta, damping_ratio=0.01)


def test_reduction_of_another_structure_is_refused(ssf, reduction):
    longer = ssf.replace(**{"truss.length": 40.0})
    with pytest.raises(InputError, match="reduction"):
        flutter_point(longer, solar_angle=0.1, damping_ratio=0.01, reduction=reduction)
    # Thermal and cant-angle changes keep the structure: the reduction is reusable.
    hotter = ssf.replace(**{"longeron.absorptivity": 0.9, "truss.cant_angle": 0.0})
    flutter_point(hotter, solar_angle=0.1, damping_ratio=0.01, reduction=reduction)


def test_kappa(ssf, reduction):
    assert time_constant_ratio(ssf) == pytest.approx(
        1 / (reduction.omega0_rad_s * thermal_time_constant(ssf)), rel=1e-15
    )


def test_stability_map_structure_and_plot(ssf, reduction):
    angles, dampings = [-10 * DEG, 10 * DEG, 80 * DEG], [0.02, 0.0002]
    result = stability_map(ssf, solar_angles=angles, damping_ratios=dampings, reduction=reduction)
    assert len(result.points) == 6
    assert [(p.solar_angle, p.damping_ratio) for p in result.points] == [(a, z) for a in angles for z in dampings]
    assert all(p.cant_angle == ssf.truss.cant_angle for p in result.points)  # the case's, by default
    np.testing.assert_allclose(result.boundary_eta[1], 2 * 0.0002 / result.boundary_kappa, rtol=1e-15)
    assert result.boundary_kappa[0] < result.kappa < result.boundary_kappa[-1]
    assert result.all_stable
    data = json.loads(to_json(result.to_dict()))
    assert {
        "stiffness_n_per_m",
        "mass_kg",
        "omega0_rad_s",
        "first_flexural_hz",
        "radiation_temperature_k",
        "thermal_time_constant_s",
        "kappa",
        "points",
        "boundaries",
        "case",
        "thermovib_version",
    } <= set(data)
    assert {"solar_angle_deg", "damping_ratio", "eta", "eta_critical", "margin", "stable", "roots"} <= set(
        data["points"][0]
    )
    ax = result.plot().ax
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert len(ax.get_lines()) >= 3


@pytest.mark.parametrize(
    "options, message",
    [
        ({"solar_angles": [], "damping_ratios": [0.1]}, "solar_angles"),
        ({"solar_angles": [0.1], "damping_ratios": [1.2]}, "damping_ratio"),
        ({"solar_angles": [1.6], "damping_ratios": [0.1]}, "solar_angle"),
        ({"solar_angles": [0.1], "damping_ratios": [0.1], "kappa_range": (1.0, 0.1)}, "kappa_range"),
        ({"solar_angles": [0.1], "damping_ratios": [0.1], "boundary_points": 1}, "boundary_points"),
    ],
)
def test_stability_map_refuses_bad_input(ssf, options, message):
    with pytest.raises(InputError, match=message):
        stability_map(ssf, **options)


def test_a_flutter_point_and_a_reduction_plot_what_they_hold(ssf, reduction, tmp_path):
    # Every result's plot() returns a Plot (README); these two had only the protocol's placeholder.
    point = flutter_point(ssf, solar_angle=math.radians(80.0), damping_ratio=0.002, reduction=reduction)
    roots = point.plot()
    drawn = roots.ax.lines[-1]
    assert np.allclose(drawn.get_xdata(), [root.real for root in point.roots])
    assert np.allclose(drawn.get_ydata(), [root.imag for root in point.roots])
    roots.save(tmp_path / "roots.png")
    terms = reduction.plot()
    widths = [patch.get_width() for patch in terms.ax.patches]
    assert widths == pytest.approx(
        [100 * term / reduction.stiffness for term in reduction.stiffness_terms]
        + [100 * term / reduction.mass for term in reduction.mass_terms]
    )
    assert sum(widths[:3]) == pytest.approx(100.0) and sum(widths[3:]) == pytest.approx(100.0)
    terms.save(tmp_path / "terms.svg")
    assert (tmp_path / "roots.png").stat().st_size > 0 and (tmp_path / "terms.svg").stat().st_size > 0
