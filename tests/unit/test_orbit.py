"""Orbital heating of a longeron (environment.orbit): geometry, energy balance, limits, bad input."""

import math
import re

import numpy as np
import pytest

from thermovib.config import STEFAN_BOLTZMANN
from thermovib.environment.orbit import EARTH_RADIUS, CircularOrbit, default_orbit, orbit_temperature
from thermovib.errors import InputError


def test_iss_like_orbit_period_and_eclipse():
    orbit = default_orbit()
    # Kepler: T = 2 pi sqrt(r^3/GM) = 92.4 min at 400 km; cylindrical shadow at beta = 0:
    # acos(sqrt(h^2 + 2 R_E h)/r)/pi = 0.3900 (35.9 min), the textbook ISS value of about 36 min.
    assert orbit.period / 60 == pytest.approx(92.41, abs=0.01)
    radius = EARTH_RADIUS + 4e5
    expected = math.acos(math.sqrt(4e5**2 + 2 * EARTH_RADIUS * 4e5) / radius) / math.pi
    assert orbit.eclipse_fraction == pytest.approx(expected, rel=1e-14)
    assert orbit.eclipse_fraction * orbit.period / 60 == pytest.approx(36.0, abs=0.2)


def test_no_eclipse_beyond_critical_beta():
    critical = math.asin(EARTH_RADIUS / (EARTH_RADIUS + 4e5))
    high = CircularOrbit(altitude=4e5, beta_angle=critical + 1e-3, earth_infrared_flux=237.0, albedo=0.3)
    low = CircularOrbit(altitude=4e5, beta_angle=critical - 1e-2, earth_infrared_flux=237.0, albedo=0.3)
    assert high.eclipse_fraction == 0.0
    assert 0.0 < low.eclipse_fraction < default_orbit().eclipse_fraction


def test_constant_environment_gives_radiative_equilibrium(ssf):
    # No eclipse, no albedo: the temperature is the constant root of absorbed = 4 sigma eps T^4.
    orbit = CircularOrbit(altitude=4e5, beta_angle=math.radians(80), earth_infrared_flux=237.0, albedo=0.0)
    result = orbit_temperature(ssf, orbit)
    absorbed = ssf.longeron.absorptivity * ssf.sun.flux + ssf.longeron.emissivity * orbit.view_factor * 237.0
    expected = (absorbed / (4 * STEFAN_BOLTZMANN * ssf.longeron.emissivity)) ** 0.25
    np.testing.assert_allclose(result.temperature, expected, rtol=1e-9)


def test_periodic_cycle_balances_energy(ssf):
    # Over a periodic cycle the absorbed energy equals the radiated energy (integral of dT/dt = 0).
    result = orbit_temperature(ssf)
    assert result.temperature[0] == pytest.approx(result.temperature[-1], abs=1e-5)
    orbit, longeron = result.orbit, ssf.longeron
    angle = 2 * math.pi * result.time / orbit.period
    absorbed = (
        longeron.absorptivity * ssf.sun.flux * result.sunlit
        + orbit.view_factor * longeron.emissivity * orbit.earth_infrared_flux
        + orbit.view_factor * longeron.absorptivity * orbit.albedo * ssf.sun.flux * np.maximum(np.cos(angle), 0)
    )
    emitted = 4 * STEFAN_BOLTZMANN * longeron.emissivity * result.temperature**4
    # Trapezoid over the sampled period; the eclipse edges are resolved to one sample (2001 points).
    mismatch = np.trapezoid(absorbed - emitted, result.time) / np.trapezoid(absorbed, result.time)
    assert abs(mismatch) < 2e-3


def test_end_of_eclipse_is_the_coldest_point(ssf):
    result = orbit_temperature(ssf)
    assert result.end_of_eclipse_temperature == pytest.approx(result.minimum_temperature, abs=0.01)
    assert result.end_of_eclipse_temperature < result.maximum_temperature


def test_shadowed_member_is_colder(ssf):
    from thermovib.geometry.shadow import member_shadow_factor

    front = orbit_temperature(ssf)
    rear = orbit_temperature(ssf, shadow_factor=member_shadow_factor(ssf))
    assert rear.maximum_temperature < front.maximum_temperature - 30


@pytest.mark.parametrize(
    "changes, fragment",
    [
        ({"altitude": -1.0}, "orbit.altitude = -1 m: must be > 0"),
        ({"albedo": 1.5}, "orbit.albedo = 1.5: must be in [0, 1]"),
        ({"beta_angle": math.radians(95)}, "orbit.beta_angle = 95 deg: must be in (-90, 90) deg"),
    ],
)
def test_bad_orbit(changes, fragment):
    values = dict(altitude=4e5, beta_angle=0.0, earth_infrared_flux=237.0, albedo=0.3) | changes
    with pytest.raises(InputError, match=__import__("re").escape(fragment)):
        CircularOrbit(**values)


def test_bad_shadow_factor(ssf):
    with pytest.raises(InputError, match=re.escape("shadow_factor = 1.5: must be in")):
        orbit_temperature(ssf, shadow_factor=1.5)
