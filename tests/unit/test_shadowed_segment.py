"""Shadowed-segment temperature (Eq. 24) and its thermal moment (Eq. 28)."""

import math
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from thermovib import STEFAN_BOLTZMANN, ConvergenceError, InputError
from thermovib.cross_member import segment as shadowed_segment
from thermovib.cross_member.segment import (
    parallel_member_temperature_difference,
    segment_temperature,
    shadowed_segment_temperature,
    unshadowed_temperature,
)
from thermovib.cross_member.tracking import cross_member_shadow_history
from thermovib.geometry.shadow import member_shadow_factor
from thermovib.report.prose import cross_member_conclusion


def _capacity(array):
    return array.longeron.density * array.longeron.specific_heat * array.truss.longeron_width


def test_initial_temperature_is_the_unshadowed_equilibrium(ssf):
    longeron = ssf.longeron
    expected = (longeron.absorptivity * ssf.sun.flux / (4 * STEFAN_BOLTZMANN * longeron.emissivity)) ** 0.25
    assert_allclose(unshadowed_temperature(ssf), expected, rtol=1e-14)


def test_no_shadow_means_no_drop(ssf):
    result = segment_temperature(ssf, [], 9.2)
    assert result.temperature_drop == 0 and result.periodic_swing == 0 and result.periodic_mean_drop == 0


@pytest.mark.parametrize("duration", [0.1, 1.3, 30.0])
def test_single_shadow_matches_the_linearised_solution(ssf, duration):
    # Linearised Eq. (24): u' = -q - k u, u(0) = 0, with q = alpha (1 - SHAD) q_s / (rho c d) and
    # k = 16 sigma eps T_0^3 / (rho c d); the quartic terms change u by O(u^2 / T_0), < 1e-4 relative here.
    shad = member_shadow_factor(ssf)
    capacity = _capacity(ssf)
    q = ssf.longeron.absorptivity * (1 - shad) * ssf.sun.flux / capacity
    k = 16 * STEFAN_BOLTZMANN * ssf.longeron.emissivity * unshadowed_temperature(ssf) ** 3 / capacity
    result = segment_temperature(ssf, [(2.0, 2.0 + duration)], 100.0)
    assert_allclose(result.temperature_drop, q / k * (1 - math.exp(-k * duration)), rtol=1e-4)


def test_periodic_state_is_a_fixed_point_at_the_mean_flux(ssf):
    shad = member_shadow_factor(ssf)
    period, intervals = 9.2, [(1.0, 2.0), (3.0, 3.3)]
    result = segment_temperature(ssf, intervals, period)
    assert result.periodic_residual < 1e-9
    assert_allclose(result.periodic_deviation[-1], result.periodic_deviation[0], atol=1e-9)
    # tau >> period: the cycle mean is the equilibrium at the period-averaged flux.
    fraction = 1.3 / period
    mean = unshadowed_temperature(ssf) * (1 - (1 - shad) * fraction) ** 0.25
    assert_allclose(unshadowed_temperature(ssf) - result.periodic_mean_drop, mean, rtol=1e-6)
    assert 0 < result.contraction < 1
    # Iterating the linear contraction from T_0 reaches 1 % of the offset after the reported count.
    n = result.periods_to_periodic(0.01)
    assert result.contraction**n <= 0.01 < result.contraction ** (n - 1)


def test_bad_intervals_and_factors_are_refused(ssf):
    with pytest.raises(InputError, match="must have end > start"):
        segment_temperature(ssf, [(2.0, 1.0)], 9.2)
    with pytest.raises(InputError, match="must not overlap"):
        segment_temperature(ssf, [(1.0, 3.0), (2.0, 4.0)], 9.2)
    with pytest.raises(InputError, match="more than one period"):
        segment_temperature(ssf, [(1.0, 3.0), (8.0, 11.0)], 9.2)
    with pytest.raises(InputError, match="period = 0"):
        segment_temperature(ssf, [(1.0, 2.0)], 0.0)
    with pytest.raises(InputError, match=r"shadow_factor = 1.5: must be in \[0, 1\]"):
        segment_temperature(ssf, [(1.0, 2.0)], 9.2, shadow_factor=1.5)


def test_newton_failure_raises_convergence_error(ssf, monkeypatch):
    monkeypatch.setattr(shadowed_segment, "_NEWTON_STEPS", 1)
    with pytest.raises(ConvergenceError, match=re.escape("Newton iteration did not converge in 1 steps")):
        segment_temperature(ssf, [(1.0, 2.0)], 9.2)


def test_closed_form_matches_a_tight_integration_of_eq_24(ssf):
    """The closed-form Eq. (24) history agrees with DOP853 at rtol 1e-12 to 1e-9 of the drop."""
    from scipy.integrate import solve_ivp

    shadow_factor = member_shadow_factor(ssf)
    result = segment_temperature(ssf, [(0.0, 0.5), (1.0, 1.4)], 9.2)
    capacity = ssf.longeron_heat_capacity
    emission = 4.0 * STEFAN_BOLTZMANN * ssf.longeron.emissivity
    absorbed = ssf.longeron.absorptivity * ssf.sun.flux
    reference = result.initial_temperature

    def rate(t, deviation):
        shadowed = (t % 9.2) < 0.5 or 1.0 <= (t % 9.2) < 1.4
        flux = absorbed * (shadow_factor if shadowed else 1.0)
        return [(flux - emission * (reference + deviation[0]) ** 4) / capacity]

    times = result.first_period_time
    expected = np.zeros_like(times)
    for start, end in [(0.0, 0.5), (0.5, 1.0), (1.0, 1.4), (1.4, 9.2)]:
        inside = (times > start) & (times <= end)
        initial = expected[times <= start][-1]
        solution = solve_ivp(
            rate, (start, end), [initial], method="DOP853", rtol=1e-12, atol=1e-15, t_eval=times[inside]
        )
        expected[inside] = solution.y[0]
    assert_allclose(result.first_period_deviation, expected, rtol=0, atol=1e-9 * result.temperature_drop)


@pytest.fixture(scope="module")
def result(ssf):
    return shadowed_segment_temperature(cross_member_shadow_history(ssf))


def test_thermal_moment_is_eq_28(ssf, result):
    truss = ssf.truss
    expected = (
        truss.longeron_modulus
        * ssf.longeron.thermal_expansion
        * truss.longeron_spacing
        * truss.longeron_area
        * math.cos(truss.cant_angle)
        * result.max_temperature_drop
        / 4
    )
    assert_allclose(result.thermal_moment, expected, rtol=1e-12)
    parallel = parallel_member_temperature_difference(ssf)
    assert_allclose(
        result.parallel_member_moment / result.thermal_moment, parallel / result.max_temperature_drop, rtol=1e-12
    )


def test_worst_section_has_the_largest_drop(result):
    assert result.worst.temperature_drop >= np.max(result.profile_drop) * (1 - 1e-9)
    assert result.max_temperature_drop == pytest.approx(result.worst.temperature_drop)


def test_verdict_is_computed_from_the_threshold(ssf, result):
    assert result.can_drive_vibrations is False
    assert cross_member_conclusion(result).startswith("cross-member shadowing cannot drive")
    strict = shadowed_segment_temperature(result.history, significance=0.5 * result.moment_ratio)
    assert strict.can_drive_vibrations is True
    assert cross_member_conclusion(strict).startswith("cross-member shadowing can drive")


def test_result_dict_and_plot(result):
    data = result.to_dict()
    for key in (
        "initial_temperature_k",
        "max_temperature_drop_k",
        "thermal_moment_n_m",
        "parallel_member_moment_n_m",
        "moment_ratio",
        "can_drive_vibrations",
        "periodic_mean_drop_k",
        "periodic_swing_k",
        "case",
    ):
        assert key in data
    assert result.plot().ax.get_ylabel() == "$T - T_0$ [mK]"


def test_bad_options_are_refused(result):
    with pytest.raises(InputError, match="sections = 1"):
        shadowed_segment_temperature(result.history, sections=1)
    with pytest.raises(InputError, match="significance = 2"):
        shadowed_segment_temperature(result.history, significance=2)
