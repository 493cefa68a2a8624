"""Parallel-member shadowing against Thornton, Chini & Gulik (1995) (Eqs. 30-37, Fig. 12 and its text).

The paper prints no numbers for Fig. 12 other than its conclusion: every SSF design point
(gamma = 0, theta_s = 5 ... 80 deg) lies below the boundaries for zeta = 0.02, 0.002 and 0.0002,
i.e. the vibrations are stable and decay. The structural numbers come from Fig. 7a (three
significant figures) and docs/paper-readings.md (the rounding of P in Table 1).
"""

import math

import pytest

from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.stability import flutter_point, stability_map
from thermovib.parallel_member.thermal import radiation_temperature

DEG = math.pi / 180
FIG12_SOLAR_ANGLES = [5, 10, 20, 30, 40, 50, 60, 70, 80]  # "theta_s = 5 through 80 deg"
FIG12_DAMPING_RATIOS = [0.02, 0.002, 0.0002]  # "zeta = 0.02, 0.002, and 0.0002"


@pytest.fixture(scope="module")
def fig12(ssf):
    return stability_map(
        ssf,
        solar_angles=[angle * DEG for angle in FIG12_SOLAR_ANGLES],
        damping_ratios=FIG12_DAMPING_RATIOS,
        cant_angle=0.0,
    )


@pytest.mark.parametrize("theta_deg", FIG12_SOLAR_ANGLES)
@pytest.mark.parametrize("zeta", FIG12_DAMPING_RATIOS)
def test_fig12_every_ssf_point_is_stable_and_decays(fig12, theta_deg, zeta):
    # Text after Fig. 12: "the vibrations will be stable and will decay with time."
    (point,) = [p for p in fig12.points if math.isclose(p.solar_angle, theta_deg * DEG) and p.damping_ratio == zeta]
    assert point.eta > 0
    assert point.stable and point.eta < point.eta_critical and point.margin > 1
    assert point.growth_rate < 0 and point.thermal_root < 0


def test_fig12_normal_operations_at_ten_degrees_cant_are_stable(ssf):
    # "the central truss is oriented with a 10-deg cant angle ... thermally induced vibrations are
    # highly unlikely": with parallel shadowing at gamma = 10 deg every point is stable too.
    result = stability_map(
        ssf,
        solar_angles=[a * DEG for a in FIG12_SOLAR_ANGLES],
        damping_ratios=FIG12_DAMPING_RATIOS,
        cant_angle=ssf.truss.cant_angle,
    )
    assert result.all_stable


def test_fig7a_omega0_is_the_first_flexural_frequency(ssf):
    # "the eigenfunctions for the first mode ... yield a good approximation for the first-mode
    # frequency"; Fig. 7a prints f_1 = 0.115 Hz.
    reduction = sdof_reduction(ssf)
    assert 0.1145 <= reduction.frequency_hz < 0.1155


def test_notes_omega0_differs_from_exact_f1_in_the_fifth_digit(ssf):
    # docs/paper-readings.md: P = 667.2 N is 2 b F_x = 667.185 N rounded, so omega_0 of Eq. (31) differs from the
    # exact first flexural frequency in the fifth digit, and equals it when P = 2 b F_x.
    reduction = sdof_reduction(ssf)
    assert 1e-6 < reduction.frequency_error < 1e-4
    digits = lambda value, count: math.floor(value * 10**count)  # omega ~ 0.72: leading digit at 1e-1
    assert digits(reduction.omega0_rad_s, 4) == digits(reduction.first_flexural_omega_rad_s, 4)
    assert digits(reduction.omega0_rad_s, 5) != digits(reduction.first_flexural_omega_rad_s, 5)
    balanced = sdof_reduction(ssf.replace(**{"truss.axial_load": ssf.blanket.total_tension}))
    assert abs(balanced.frequency_error) < 1e-12


@pytest.mark.parametrize("theta_deg", [5, 30, 80])
@pytest.mark.parametrize("gamma_deg", [0, 10, 45])
def test_eta_proportional_to_sin_theta_and_cos_gamma(ssf, theta_deg, gamma_deg):
    # Text after Fig. 12: "eta is proportional to ... the cosine of the cant angle gamma, and the
    # sine of the angle theta_s".
    reduction = sdof_reduction(ssf)
    reference = flutter_point(
        ssf, solar_angle=90 * DEG - 1e-9, damping_ratio=0.01, cant_angle=0.0, reduction=reduction
    ).eta
    point = flutter_point(
        ssf, solar_angle=theta_deg * DEG, damping_ratio=0.01, cant_angle=gamma_deg * DEG, reduction=reduction
    )
    assert point.eta == pytest.approx(reference * math.sin(theta_deg * DEG) * math.cos(gamma_deg * DEG), rel=1e-12)


def test_eta_proportional_to_thermal_expansion_and_radiation_temperature(ssf):
    # "... proportional to the coefficient of thermal expansion alpha_T, a shaded longeron
    # radiation temperature T_R".
    reduction = sdof_reduction(ssf)
    base = flutter_point(ssf, solar_angle=40 * DEG, damping_ratio=0.01, cant_angle=0.0, reduction=reduction)
    doubled = ssf.replace(**{"longeron.thermal_expansion": 2 * ssf.longeron.thermal_expansion})
    assert flutter_point(
        doubled, solar_angle=40 * DEG, damping_ratio=0.01, cant_angle=0.0, reduction=reduction
    ).eta == pytest.approx(2 * base.eta, rel=1e-14)
    brighter = ssf.replace(**{"sun.flux": 16 * ssf.sun.flux})  # T_R x 2
    assert radiation_temperature(brighter) == pytest.approx(2 * radiation_temperature(ssf), rel=1e-14)
    assert flutter_point(
        brighter, solar_angle=40 * DEG, damping_ratio=0.01, cant_angle=0.0, reduction=reduction
    ).eta == pytest.approx(2 * base.eta, rel=1e-13)


@pytest.mark.parametrize("theta_deg", [0, -5, -45, -89])
def test_nonpositive_solar_angle_is_unconditionally_stable(ssf, theta_deg):
    # After Eq. (37): "when theta_s is zero or negative, eta <= 0. Thus ... always stable."
    point = flutter_point(ssf, solar_angle=theta_deg * DEG, damping_ratio=1e-6, cant_angle=0.0)
    assert point.eta <= 0 and point.stable and point.margin == math.inf and point.growth_rate < 0


def test_more_damping_enlarges_the_stable_region(fig12):
    # "increased damping corresponds to a larger region of stable vibrations".
    critical = {point.damping_ratio: point.eta_critical for point in fig12.points}
    assert critical[0.02] > critical[0.002] > critical[0.0002]
    assert critical[0.02] == pytest.approx(100 * critical[0.0002], rel=1e-14)


def test_fig12_kappa_is_the_same_for_every_design_point(fig12):
    # Fig. 12 draws the SSF squares on one vertical line: kappa = 1 / (omega_0 tau) depends on
    # neither theta_s nor zeta.
    assert len({point.kappa for point in fig12.points}) == 1
    assert fig12.kappa == pytest.approx(1 / (fig12.reduction.omega0_rad_s * fig12.thermal_time_constant), rel=1e-15)
