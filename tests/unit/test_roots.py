"""Unit tests of the certified root isolation (thermovib.structure.roots) on synthetic problems.

A synthetic problem is a known set of eigenvalues: the count is the number strictly below omega
and the characteristic function the product of (omega - root), optionally multiplied by a
positive factor with a pole-like profile, as Eqs. (16)/(18) are near sin(kL) = 0.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from thermovib import ConvergenceError
from thermovib.structure.roots import Eigenvalue, eigenvalues_below, first_eigenvalues


def _problem(roots):
    roots = sorted(roots)

    def count(omega):
        return sum(1 for root in roots if root < omega)

    def characteristic(omega):
        return math.prod(omega - root for root in roots)

    return count, characteristic


def test_well_separated_roots_are_all_found_in_order():
    count, characteristic = _problem([0.5, 1.3, 2.0, 3.7])
    found = eigenvalues_below(count, characteristic, 4.0)
    np.testing.assert_allclose([r.omega for r in found], [0.5, 1.3, 2.0, 3.7], rtol=1e-13)
    assert all(r.multiplicity == 1 for r in found)


@pytest.mark.parametrize("gap", [1e-6, 1e-9, 1e-11])
def test_close_pairs_are_both_found(gap):
    """Regression: the count check after refinement used to probe omega (1 +- 1e-8), beyond a
    neighbour closer than that, and raised ConvergenceError for a perfectly isolated pair."""
    roots = [1.0, 1.0 + gap, 2.0]
    count, characteristic = _problem(roots)
    found = eigenvalues_below(count, characteristic, 3.0)
    assert [r.multiplicity for r in found] == [1, 1, 1]
    np.testing.assert_allclose([r.omega for r in found], roots, rtol=1e-14, atol=0)


def test_a_cluster_below_the_resolution_is_one_repeated_eigenvalue():
    # A double root: the count jumps by two at 1.5, the characteristic touches zero there.
    count = lambda omega: (omega > 1.5) * 2 + (omega > 2.5)
    characteristic = lambda omega: (omega - 1.5) ** 2 * (omega - 2.5)
    found = eigenvalues_below(count, characteristic, 3.0)
    assert [r.multiplicity for r in found] == [2, 1]
    assert found[0].omega == pytest.approx(1.5, rel=1e-11)


def test_a_pole_in_the_characteristic_is_refused_not_returned():
    # An uncleared equation: a sign change through a pole at 1.0 and a zero at 2.0 cancel over
    # the isolating interval. The search must raise, not report the pole (hence Eqs. 16/18 are
    # solved with their denominators cleared).
    count = lambda omega: int(omega > 2.0)
    characteristic = lambda omega: (omega - 2.0) / (omega - 1.0)
    with pytest.raises(ConvergenceError, match="no sign change"):
        eigenvalues_below(count, characteristic, 3.0)


def test_count_jump_without_a_sign_change_is_a_convergence_error():
    count = lambda omega: int(omega > 1.5)
    characteristic = lambda omega: omega - 5.0  # no zero near 1.5
    with pytest.raises(ConvergenceError, match="no sign change"):
        eigenvalues_below(count, characteristic, 3.0)


def test_a_zero_that_is_not_the_counted_eigenvalue_is_a_convergence_error():
    # The count puts its eigenvalue at 1.9, the characteristic its zero at 1.6; both lie in the
    # isolating interval, so only the count check after refinement can catch the mismatch.
    count = lambda omega: int(omega > 1.9)
    characteristic = lambda omega: omega - 1.6
    with pytest.raises(ConvergenceError, match="count check failed"):
        eigenvalues_below(count, characteristic, 2.0)


def test_a_decreasing_count_is_a_convergence_error():
    # J(2) = 2 but J(1) = 3: the bisection meets an interval over which the count falls.
    count = lambda omega: 0 if omega <= 0.5 else (3 if omega <= 1.5 else 2)
    characteristic = lambda omega: omega - 0.7
    with pytest.raises(ConvergenceError, match="count decreased"):
        eigenvalues_below(count, characteristic, 2.0)


def test_an_eigenvalue_at_zero_frequency_is_a_convergence_error():
    count = lambda omega: 1 + int(omega > 1.0)  # a root at (or below) omega = 0: a buckled model
    characteristic = lambda omega: omega - 1.0
    with pytest.raises(ConvergenceError, match="instability"):
        eigenvalues_below(count, characteristic, 2.0)


def test_a_count_that_never_finishes_is_a_convergence_error():
    count, characteristic = _problem([1.0])
    with pytest.raises(ConvergenceError, match="fewer than 2 eigenvalues"):
        first_eigenvalues(count, characteristic, 2, 0.3, omega_limit=1e3)


def test_first_eigenvalues_grows_the_interval_and_stops_at_the_number():
    count, characteristic = _problem([0.9, 10.0, 55.0, 300.0])
    found = first_eigenvalues(count, characteristic, 3, 0.1)
    np.testing.assert_allclose([r.omega for r in found], [0.9, 10.0, 55.0], rtol=1e-13)


def test_first_eigenvalues_keeps_a_repeated_root_whole():
    count = lambda omega: (omega > 1.0) + (omega > 2.0) * 2
    characteristic = lambda omega: (omega - 1.0) * (omega - 2.0) ** 2
    found = first_eigenvalues(count, characteristic, 2, 0.5)
    assert found == [Eigenvalue(pytest.approx(1.0, rel=1e-13), 1), Eigenvalue(pytest.approx(2.0, rel=1e-11), 2)]
