"""Orbital heating of a longeron (environment.orbit): geometry, energy balance, limits, bad input."""

import dataclasses
import math
import re

import numpy as np
import pytest

from thermovib.config import STEFAN_BOLTZMANN
from thermovib.environment.orbit import (
    EARTH_RADIUS,
    MAXIMUM_ALTITUDE,
    CircularOrbit,
    case_orbit,
    default_orbit,
    face_view_factors,
    orbit_temperature,
    sunrise_temperature,
)
from thermovib.environment.view_factors import plate_view_factor
from thermovib.errors import InputError


def test_iss_like_orbit_period_and_cylindrical_eclipse():
    orbit = default_orbit()
    # Kepler: T = 2 pi sqrt(r^3/GM) = 92.4 min at 400 km; cylindrical shadow at beta = 0:
    # acos(sqrt(h^2 + 2 R_E h)/r)/pi = 0.3900 (35.9 min), the textbook ISS value of about 36 min.
    assert orbit.period / 60 == pytest.approx(92.41, abs=0.01)
    radius = EARTH_RADIUS + 4e5
    expected = math.acos(math.sqrt(4e5**2 + 2 * EARTH_RADIUS * 4e5) / radius) / math.pi
    assert orbit.eclipse_fraction == pytest.approx(expected, rel=1e-14)


def test_face_view_factors_at_noon():
    # At orbit noon (beta = 0) the anti-sun face looks straight down, the sunlit face straight up and
    # the two others are edge-on.
    orbit = default_orbit()
    ratio = orbit.radius / EARTH_RADIUS
    factors = face_view_factors(orbit, 0.0)
    expected = plate_view_factor(ratio, np.array([math.pi, 0.0, math.pi / 2, math.pi / 2]))
    np.testing.assert_allclose(factors, expected, rtol=1e-14)
    assert factors[1] == pytest.approx(1 / ratio**2)


def test_constant_environment_gives_radiative_equilibrium(ssf):
    # No eclipse, no albedo: dT/dt = 0 only where absorbed = 4 sigma eps T^4 at every instant; the
    # view factor varies along the orbit, so check the balance pointwise against the slow response.
    orbit = CircularOrbit(altitude=4e5, beta_angle=math.radians(80), earth_infrared_flux=0.0, albedo=0.0)
    result = orbit_temperature(ssf, orbit)
    expected = (ssf.longeron.absorptivity * ssf.sun.flux / (4 * STEFAN_BOLTZMANN * ssf.longeron.emissivity)) ** 0.25
    np.testing.assert_allclose(result.temperature, expected, rtol=1e-8)


def test_periodic_cycle_balances_energy(ssf):
    # Over a periodic cycle the absorbed energy equals the radiated energy (integral of dT/dt = 0).
    result = orbit_temperature(ssf)
    assert result.temperature[0] == pytest.approx(result.temperature[-1], abs=1e-5)
    orbit, longeron = result.orbit, ssf.longeron
    angle = 2 * math.pi * result.time / orbit.period
    absorbed = (
        longeron.absorptivity * ssf.sun.flux * result.visible_fraction
        + result.view_factor * longeron.emissivity * orbit.earth_infrared_flux
        + result.view_factor * longeron.absorptivity * orbit.albedo * ssf.sun.flux * np.maximum(np.cos(angle), 0)
    )
    emitted = 4 * STEFAN_BOLTZMANN * longeron.emissivity * result.temperature**4
    mismatch = np.trapezoid(absorbed - emitted, result.time) / np.trapezoid(absorbed, result.time)
    assert abs(mismatch) < 2e-3  # trapezoid over 2001 samples, the eclipse edges resolved to a sample


def test_sunrise_is_near_the_coldest_point(ssf):
    result = orbit_temperature(ssf)
    assert result.end_of_eclipse_temperature == pytest.approx(result.minimum_temperature, abs=0.05)
    assert result.sunrise_temperature == sunrise_temperature(ssf)


@pytest.mark.parametrize("altitude", [35_786e3, 1e9])
def test_the_extremes_are_not_read_off_the_sampled_history(ssf, altitude):
    # The coldest point lies in the exit penumbra, between the samples of the history (one per
    # period / 2000): in GEO 17 mK and at 1e6 km 0.78 K below the coarse grid's minimum.
    orbit = dataclasses.replace(case_orbit(ssf), altitude=altitude)
    result = orbit_temperature(ssf, orbit)
    dense = orbit_temperature(ssf, orbit, points=400_001)
    assert result.minimum_temperature == pytest.approx(dense.temperature.min(), abs=1e-4)
    assert result.maximum_temperature == pytest.approx(dense.temperature.max(), abs=1e-4)
    assert result.minimum_temperature < result.temperature.min() - 1e-3


def test_shadowed_member_is_colder(ssf):
    from thermovib.geometry.shadow import member_shadow_factor

    front = orbit_temperature(ssf)
    rear = orbit_temperature(ssf, shadow_factor=member_shadow_factor(ssf))
    assert rear.maximum_temperature < front.maximum_temperature - 30


def test_hot_set_is_hotter_than_cold(ssf):
    hot = orbit_temperature(ssf, case_orbit(ssf, "hot"))
    cold = orbit_temperature(ssf, case_orbit(ssf, "cold"))
    assert hot.maximum_temperature > orbit_temperature(ssf).maximum_temperature > cold.maximum_temperature


def test_highest_altitude_is_bounded(ssf):
    # The Hill-sphere limit: a 212-day orbit still integrates (the member follows the sun closely).
    result = orbit_temperature(ssf, CircularOrbit(MAXIMUM_ALTITUDE, 0.0, 237.0, 0.3))
    assert result.orbits_to_periodic <= 5


@pytest.mark.parametrize(
    "changes, fragment",
    [
        ({"altitude": -1.0}, "orbit.altitude = -1 m: must be at least 100 km"),
        ({"altitude": 1e12}, "orbit.altitude = 1e+12 m: must be at most"),
        ({"albedo": 1.5}, "orbit.albedo = 1.5: must be in [0, 1]"),
        ({"beta_angle": math.radians(95)}, "orbit.beta_angle = 95 deg: must be in (-90, 90) deg"),
    ],
)
def test_bad_orbit(changes, fragment):
    values = dict(altitude=4e5, beta_angle=0.0, earth_infrared_flux=237.0, albedo=0.3) | changes
    with pytest.raises(InputError, match=re.escape(fragment)):
        CircularOrbit(**values)


def test_no_eclipse_has_no_sunrise(ssf):
    with pytest.raises(InputError, match="no eclipse"):
        sunrise_temperature(ssf, CircularOrbit(4e5, math.radians(80), 237.0, 0.3))


def test_bad_shadow_factor(ssf):
    with pytest.raises(InputError, match=re.escape("shadow_factor = 1.5: must be in")):
        orbit_temperature(ssf, shadow_factor=1.5)
