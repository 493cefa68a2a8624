"""Unit tests of thermovib.structure.modes: argument checks, counts at poles, degenerate cases."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest

from thermovib import ConvergenceError, InputError
from thermovib.structure.modes import (
    beam_wavenumbers,
    blanket_modes,
    flexural_eigenvalue_count,
    flexural_frequency_function,
    flexural_modes,
    free_vibration,
    torsional_eigenvalue_count,
    torsional_modes,
)

SELECTORS = (flexural_modes, torsional_modes, blanket_modes, free_vibration)


def _pole(array, order=1):
    """omega of the order-th fixed-fixed blanket string mode, sin(k L) = 0 [rad/s]."""
    return order * math.pi / (array.blanket.wave_slowness * array.truss.length)


@pytest.mark.parametrize("function", SELECTORS[:3])
@pytest.mark.parametrize(
    "selection, message",
    [
        ({"count": 0}, "count = 0: must be an integer in [1, 100000]"),
        ({"count": 2.0}, "count = 2.0: must be an integer in [1, 100000]"),
        ({"count": True}, "count = True: must be an integer in [1, 100000]"),
        ({"below_hz": -0.1}, "below_hz = -0.1: must be a finite frequency > 0 Hz"),
        ({"below_hz": 0.0}, "below_hz = 0.0: must be a finite frequency > 0 Hz"),
        ({"below_hz": math.inf}, "below_hz = inf"),
        ({"below_hz": math.nan}, "below_hz = nan"),
        ({}, "give exactly one of count"),
        ({"count": 3, "below_hz": 0.3}, "give exactly one of count"),
    ],
)
def test_bad_selection_is_an_input_error(ssf, function, selection, message):
    with pytest.raises(InputError, match=re.escape(message)):
        function(ssf, **selection)


@pytest.mark.parametrize("derivative", [-1, 4])
def test_bad_flexural_derivative_order_is_an_input_error(ssf, derivative):
    mode = flexural_modes(ssf, count=1)[0]
    with pytest.raises(InputError, match=f"derivative = {derivative}"):
        mode.truss_shape(1.0, derivative)


@pytest.mark.parametrize("derivative", [-1, 3])
def test_bad_torsional_derivative_order_is_an_input_error(ssf, derivative):
    mode = torsional_modes(ssf, count=1)[0]
    with pytest.raises(InputError, match=f"derivative = {derivative}"):
        mode.blanket_shape(1.0, derivative)


def test_beam_wavenumbers_without_preload_are_equal(ssf):
    # P = 0: EI r^4 = m omega^2 gives delta = epsilon = (m omega^2 / EI)^(1/4) (Eq. 15d).
    array = ssf.replace(**{"truss.axial_load": 0.0})
    delta, epsilon = beam_wavenumbers(array, 2.0)
    expected = (array.truss.mass_per_length * 4.0 / array.truss.flexural_stiffness) ** 0.25
    assert float(delta) == pytest.approx(expected, rel=1e-14)
    assert float(epsilon) == pytest.approx(expected, rel=1e-14)


def test_count_is_zero_at_and_below_zero_frequency(ssf):
    assert flexural_eigenvalue_count(ssf, 0.0) == 0
    assert torsional_eigenvalue_count(ssf, -1.0) == 0


# A random array (found by the hypothesis tests) whose string is much slower than its beam: the
# search's starting guess is then exactly the first blanket pole, so its doublings land exactly
# on poles 2, 4, ...; at 4 omega_p the clamped-pinned beam frequency is also within 0.1 %.
POLE_CASE = {
    "truss.length": 18.0,
    "truss.axial_load": 0.0,
    "truss.mass_per_length": 10.0,
    "truss.torsional_inertia_per_length": 1.0,
    "truss.flexural_stiffness": 1e4,
    "truss.torsional_stiffness": 1e3,
    "blanket.separation": 0.0,
    "blanket.width": 2.0,
    "blanket.tension_x": 10**1.6875,
    "blanket.tension_y": 1.0,
    "blanket.mass_per_area": 1.0,
    "spreader_bar.mass": 1.0,
    "spreader_bar.inertia": 1.0,
}


def test_flexural_count_exactly_at_a_blanket_pole_is_not_corrupted_by_the_cot_term(ssf):
    """Regression: at sin(kL) = 0 the blanket term 2bF_x k cot(kL) is ~1e17; added to the
    assembled dynamic stiffness it swamped a small eigenvalue (9.4, true sign +) in rounding and
    the count came out 6 instead of 5, so ``flexural_modes(count=4)`` raised ConvergenceError.
    The first five frequencies are 0.4689, 1.2966, 2.0039, 2.6839, 3.7546 rad/s (the FE model of
    tests/properties agrees to 1e-7), all below 4 omega_p = 4.8718 rad/s.
    """
    array = ssf.replace(**POLE_CASE)
    pole = _pole(array, 4)
    assert flexural_eigenvalue_count(array, pole) == 5
    assert flexural_eigenvalue_count(array, pole * (1 - 1e-12)) == 5
    modes = flexural_modes(array, count=4)
    np.testing.assert_allclose([m.omega_rad_s for m in modes], [0.468935, 1.296609, 2.003949, 2.683921], rtol=1e-6)


@pytest.mark.parametrize("order", range(1, 9))
def test_counts_at_the_ssf_blanket_poles_match_the_count_just_below(ssf, order):
    # No SSF eigenvalue lies within 1e-10 of a pole, so J(pole) = J(pole (1 - 1e-10)).
    pole = _pole(ssf, order)
    assert flexural_eigenvalue_count(ssf, pole) == flexural_eigenvalue_count(ssf, pole * (1 - 1e-10))
    assert torsional_eigenvalue_count(ssf, pole) == torsional_eigenvalue_count(ssf, pole * (1 - 1e-10))


def test_below_hz_exactly_at_a_blanket_frequency(ssf):
    # A natural request: "all flexural modes below the first blanket string frequency".
    pole_hz = _pole(ssf) / (2 * math.pi)
    assert len(flexural_modes(ssf, below_hz=pole_hz)) == 1
    assert len(torsional_modes(ssf, below_hz=pole_hz)) == 1


def test_preload_beyond_the_blanket_pull_can_buckle_below_euler_and_is_refused(ssf):
    """With P > 2 b F_x the string's tip restoring force no longer balances the preload and the
    cantilever buckles below the Euler load of Eq. (14) that the case validation checks: the
    search must raise rather than return modes of a buckled truss."""
    changes = {"truss.axial_load": 0.9 * ssf.truss.euler_buckling_load, "blanket.tension_x": 1.0}
    # Refused as input: SolarArray checks the static tip stiffness.
    with pytest.raises(InputError, match="buckles statically against the blankets' pull"):
        ssf.replace(**changes)
    # And the search itself still refuses such an array if it is built past that check.
    import dataclasses

    valid = ssf.replace(**{"blanket.tension_x": 1.0})
    array = object.__new__(type(valid))
    for item in dataclasses.fields(valid):
        object.__setattr__(array, item.name, getattr(valid, item.name))
    object.__setattr__(array, "truss", dataclasses.replace(valid.truss, axial_load=changes["truss.axial_load"]))
    with pytest.raises(ConvergenceError, match="instability"):
        flexural_modes(array, count=1)


def test_cleared_flexural_equation_vanishes_at_the_ssf_roots(ssf):
    for mode in flexural_modes(ssf, count=3):
        scale = abs(float(flexural_frequency_function(ssf, mode.omega_rad_s * 1.01)))
        assert abs(float(flexural_frequency_function(ssf, mode.omega_rad_s))) <= 1e-10 * scale


def test_free_vibration_defaults_to_three_modes_per_family(ssf):
    result = free_vibration(ssf)
    assert (len(result.flexural), len(result.torsional), len(result.blanket)) == (3, 3, 3)
    assert [mode.omega_rad_s for mode in result.sorted_modes()] == sorted(
        mode.omega_rad_s for mode in result.sorted_modes()
    )


# A long, flexible truss (found by a hypothesis campaign): at its 8th flexural mode
# epsilon L = 23, so cosh(eps L) = 5e9 and the hyperbolic terms of Eq. (15a) cancel.
SLENDER_CASE = {
    "truss.length": 54.0,
    "truss.axial_load": 0.0,
    "truss.mass_per_length": 10**1.5,
    "truss.torsional_inertia_per_length": 1.0,
    "truss.flexural_stiffness": 1e4,
    "truss.torsional_stiffness": 1e4,
    "blanket.separation": 0.0,
    "blanket.width": 1.0,
    "blanket.tension_x": 10**2.5,
    "blanket.tension_y": 1.0,
    "blanket.mass_per_area": 0.1,
    "spreader_bar.mass": 1.0,
    "spreader_bar.inertia": 1.0,
}


def test_cleared_flexural_equation_is_accurate_for_a_slender_truss(ssf):
    """Regression: phi of Eq. (15a) was evaluated as D1 sin - D2 cos - D1 delta sinh/eps + D2 cosh,
    whose hyperbolic terms cancel to eps cosh(eps L) ~ 1e-6 of phi(L); the cleared Eq. (16) then
    put its root 6.5e-8 (relative) off the eigenvalue that the Wittrick-Williams count brackets,
    and flexural_modes(count=8) raised ConvergenceError (count check failed). The 8th frequency,
    3.23602665 rad/s, is the h^4 Richardson limit of the FE model of tests/properties (meshes of
    40-320 beam elements: 3.2361253, 3.2360329, 3.2360270, 3.2360267 rad/s) and the count's jump.
    """
    array = ssf.replace(**SLENDER_CASE)
    modes = flexural_modes(array, count=8)
    assert modes[-1].omega_rad_s == pytest.approx(3.23602665, rel=3e-9)
    assert flexural_eigenvalue_count(array, modes[-1].omega_rad_s * (1 - 1e-10)) == 7
    assert flexural_eigenvalue_count(array, modes[-1].omega_rad_s * (1 + 1e-10)) == 8
    # The shape is accurate too: M_y(L) = -EI phi''(L) = 0 to rounding of O(1) terms.
    mode = modes[-1]
    curvature = np.abs(mode.truss_shape(np.linspace(0, array.truss.length, 101), 2)).max()
    assert abs(float(mode.truss_shape(array.truss.length, 2))) <= 1e-12 * curvature


def test_a_root_on_a_clamped_pinned_frequency_is_found_without_a_numpy_warning(ssf):
    # sigma_sb tuned so that the blanket string's frequency is the truss's clamped-pinned one
    # (2.41394 Hz): the truss element's tip stiffness is 0 there, and its Schur complement in the
    # eigenvalue count is -inf (a count, not a failure); numpy's divide warning reached stderr.
    array = ssf.replace(**{"blanket.mass_per_area": 0.0030055394295520972})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        frequencies = [mode.frequency_hz for mode in flexural_modes(array, count=3)]
    assert frequencies[1] == pytest.approx(2.4139433, abs=1e-7)
