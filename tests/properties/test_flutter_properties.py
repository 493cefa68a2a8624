"""Invariants of the flutter criterion and the thermal groups (hypothesis)."""

import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.parallel_member.stability import characteristic_roots, flutter_point
from thermovib.parallel_member.thermal import radiation_temperature, sunlit_equilibrium_temperature

DEG = math.pi / 180
angles = st.floats(min_value=-89.0, max_value=89.0).map(lambda degrees: degrees * DEG)
cants = st.floats(min_value=-80.0, max_value=80.0).map(lambda degrees: degrees * DEG)
dampings = st.floats(min_value=1e-6, max_value=0.9)
expansion_scales = st.floats(min_value=1e-2, max_value=1e6)


@pytest.fixture(scope="module")
def reduction(ssf):
    return sdof_reduction(ssf)


def _variant(ssf, scale):
    return ssf.replace(**{"longeron.thermal_expansion": ssf.longeron.thermal_expansion * scale})


@settings(max_examples=200, deadline=None)
@given(theta=angles, zeta=dampings, gamma=cants, scale=expansion_scales)
def test_criterion_agrees_with_the_roots(ssf, reduction, theta, zeta, gamma, scale):
    point = flutter_point(
        _variant(ssf, scale), solar_angle=theta, damping_ratio=zeta, cant_angle=gamma, reduction=reduction
    )
    assume(abs(point.eta / point.eta_critical - 1) > 1e-6)  # off the boundary itself
    oscillatory = point.oscillatory_root
    if oscillatory is not None:
        assert (oscillatory.real < 0) == point.stable
    if point.eta <= 0:
        assert point.stable and point.margin == math.inf
    else:
        assert (point.margin > 1) == point.stable
    assert (point.thermal_root > 0) == point.divergent or point.thermal_root == 0


@settings(max_examples=200, deadline=None)
@given(theta=angles, zeta=dampings, scale=expansion_scales)
def test_roots_are_roots(ssf, reduction, theta, zeta, scale):
    point = flutter_point(
        _variant(ssf, scale), solar_angle=theta, damping_ratio=zeta, cant_angle=0.0, reduction=reduction
    )
    _, a2, a1, a0 = point.coefficients
    size = max(abs(root) for root in point.roots)
    for root in point.roots:
        residual = ((root + a2) * root + a1) * root + a0
        assert abs(residual) <= 1e-12 * (size**3 + a2 * size**2 + a1 * size + abs(a0))
    assert sum(point.roots).real == pytest.approx(-a2, rel=1e-9, abs=1e-12 * size)


@settings(max_examples=100, deadline=None)
@given(theta=angles, gamma=cants)
def test_eta_is_odd_in_theta_and_even_in_gamma(ssf, reduction, theta, gamma):
    point = lambda t, g: flutter_point(ssf, solar_angle=t, damping_ratio=0.01, cant_angle=g, reduction=reduction)
    assert point(-theta, gamma).eta == pytest.approx(-point(theta, gamma).eta, rel=1e-14, abs=1e-300)
    assert point(theta, -gamma).eta == pytest.approx(point(theta, gamma).eta, rel=1e-14, abs=1e-300)


@settings(max_examples=100, deadline=None)
@given(theta=angles, low=dampings, high=dampings)
def test_more_damping_never_destabilises(ssf, reduction, theta, low, high):
    assume(low < high)
    variant = _variant(ssf, 1e4)
    weak = flutter_point(variant, solar_angle=theta, damping_ratio=low, cant_angle=0.0, reduction=reduction)
    strong = flutter_point(variant, solar_angle=theta, damping_ratio=high, cant_angle=0.0, reduction=reduction)
    assert strong.margin >= weak.margin
    assert strong.stable or not weak.stable


@settings(max_examples=100, deadline=None)
@given(shad=st.floats(min_value=0.0, max_value=0.999))
def test_radiation_temperature_closes_the_equilibrium_balance(ssf, shad):
    front = sunlit_equilibrium_temperature(ssf)
    rear = sunlit_equilibrium_temperature(ssf, shadow_factor=shad)
    assert radiation_temperature(ssf, shad) ** 4 == pytest.approx(front**4 - rear**4, rel=1e-10)


@settings(max_examples=50, deadline=None)
@given(a=st.floats(-1.0, 1.0), b=st.floats(0.1, 2.0), c=st.floats(-1.0, 1.0))
def test_characteristic_roots_of_known_factors(a, b, c):
    # (s - c)(s^2 - 2 a s + a^2 + b^2): roots c and a +- i b.
    coefficients = (1.0, -(2 * a + c), a * a + b * b + 2 * a * c, -c * (a * a + b * b))
    real, upper, lower = characteristic_roots(coefficients)
    assert real.real == pytest.approx(c, abs=1e-9)
    assert upper.real == pytest.approx(a, abs=1e-9) and upper.imag == pytest.approx(b, abs=1e-9)
    assert lower == upper.conjugate()
