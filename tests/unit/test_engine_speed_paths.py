"""The fast paths of the engine against independent certified routes, on thousands of designs.

Each fast path has an independent route in the package that certifies the same numbers another
way, and the tests compare them to 1e-12 relative (the tolerance every public result is held to):

* the first frequency by interlacing + Newton / Chandrupatla (numpy) or compiled Chandrupatla
  (numba) against the general path: Wittrick-Williams eigenvalue counts, bisection, refinement;
* int N_b^2 of Eq. (31) in closed form (Green's identity) against Gauss-Legendre quadrature;
* the omega-derivatives of the tip values and of Eq. (18) against complex-step derivatives of
  the array kernels (exact to rounding, no step-size error);
* the compiled kernels (when numba is installed) against the numpy path through
  :func:`evaluate_designs`.
"""

import dataclasses
import math

import numpy as np
import pytest

from thermovib.designs import DesignBatch
from thermovib.evaluation import evaluate_designs
from thermovib.parallel_member import reduction as reduction_module
from thermovib.parallel_member.reduction import reductions
from thermovib.structure import compiled, roots
from thermovib.structure.equations import (
    FlexuralParameters,
    TorsionalParameters,
    flexural_equation,
    flexural_first_bound,
    flexural_second_bound,
    flexural_shape,
    flexural_tip,
    torsional_equation,
    torsional_equation_slope,
    torsional_first_bound,
)
from thermovib.structure.modes import FLEXURAL, TORSIONAL, flexural_roots, torsional_roots

TOLERANCE = 1e-12


def monte_carlo(ssf, size, seed):
    """The benchmark's Monte Carlo around SSF (P = 2 b F_x), plus wider spreader-bar and blanket values."""
    rng = np.random.default_rng(seed)
    varied = {
        "truss.length": rng.uniform(15.0, 60.0, size),
        "blanket.tension_x": rng.uniform(30.0, 150.0, size),
        "truss.flexural_stiffness": rng.uniform(2e6, 1e7, size),
        "truss.torsional_stiffness": rng.uniform(5e4, 4e5, size),
        "truss.mass_per_length": rng.uniform(2.0, 7.0, size),
        "blanket.mass_per_area": rng.uniform(0.5, 2.0, size),
        "spreader_bar.mass": rng.uniform(10.0, 300.0, size),
        "spreader_bar.inertia": rng.uniform(100.0, 3000.0, size),
        "longeron.thermal_expansion": rng.normal(23.6e-6, 1.2e-6, size),
        "damping_ratio": rng.lognormal(math.log(0.002), 0.5, size),
        "solar_angle": np.radians(rng.uniform(5.0, 80.0, size)),
    }
    batch = DesignBatch.from_case(ssf, varied, preload="equilibrium")
    return batch.take(np.flatnonzero(~batch.verdicts().invalid))


@pytest.fixture(scope="module")
def designs(ssf):
    return monte_carlo(ssf, 3000, seed=11)


@pytest.fixture(autouse=True)
def compiled_for_every_batch(monkeypatch):
    """The compiled kernels take every batch here, however small (the library keeps them for large ones)."""
    monkeypatch.setattr(compiled, "MIN_DESIGNS", 1)


def counting_only(problem):
    """The same family with the interlacing, Newton and compiled shortcuts removed."""
    return dataclasses.replace(problem, second_bound=None, equation_slope=None, compiled_kind=None)


@pytest.mark.parametrize("use_compiled", [False, True])
def test_first_frequencies_equal_the_counting_path(designs, monkeypatch, use_compiled):
    if use_compiled and not compiled.AVAILABLE:
        pytest.skip("numba not installed")
    monkeypatch.setattr(compiled, "ENABLED", use_compiled)
    for problem, parameters, bound, fast in (
        (FLEXURAL, FlexuralParameters.of(designs), flexural_first_bound, flexural_roots),
        (TORSIONAL, TorsionalParameters.of(designs), torsional_first_bound, torsional_roots),
    ):
        found = fast(designs, 1)
        reference = roots.lowest_eigenvalues(counting_only(problem), parameters, 1, bound(parameters))
        assert np.all(found.ok) and np.all(reference.ok)
        relative = np.abs(found.omega_rad_s[:, 0] / reference.omega_rad_s[:, 0] - 1.0)
        assert relative.max() < TOLERANCE, problem.name


def test_closed_form_integral_equals_quadrature(designs):
    omega = flexural_roots(designs, 1).omega_rad_s[:, 0]
    closed = reductions(designs, omega)
    quadrature = reductions(designs, omega, nodes=32)
    assert np.mean(closed.quadrature_order == 0) > 0.8  # the rest would cancel: quadrature there
    assert np.all((closed.quadrature_order == 0) | (closed.quadrature_order >= 8))
    for name in ("value_squared", "curvature_squared", "slope_squared"):
        got, expected = getattr(closed.integrals, name), getattr(quadrature.integrals, name)
        assert np.max(np.abs(got / expected - 1.0)) < TOLERANCE, name
    for got, expected in ((closed.stiffness, quadrature.stiffness), (closed.mass, quadrature.mass)):
        assert np.max(np.abs(got / expected - 1.0)) < TOLERANCE


def test_closed_form_falls_back_to_quadrature_where_it_would_cancel(designs, monkeypatch):
    omega = flexural_roots(designs, 1).omega_rad_s[:, 0]
    closed = reductions(designs, omega)
    monkeypatch.setattr(reduction_module, "CLOSED_FORM_CANCELLATION", 0.0)  # every design cancels
    fallback = reductions(designs, omega)
    assert np.all(fallback.quadrature_order >= 8)
    assert np.max(np.abs(fallback.stiffness / closed.stiffness - 1.0)) < TOLERANCE


def complex_step(function, omega):
    """d function / d omega by the complex step (function analytic in omega; no cancellation)."""
    step = 1e-30 * omega
    return np.imag(function(omega + 1j * step)) / step


def test_tip_values_and_rates_equal_the_shape_and_its_complex_step(designs):
    p = FlexuralParameters.of(designs)
    omega = 0.9 * flexural_first_bound(p)
    shape, slope, third, shape_rate, shear_rate = flexural_tip(p, omega)
    full = flexural_shape(p, omega)
    assert np.max(np.abs(shape / full[0] - 1.0)) < TOLERANCE
    assert np.max(np.abs(slope / full[1] - 1.0)) < TOLERANCE
    assert np.max(np.abs(third / full[3] - 1.0)) < TOLERANCE

    def tip_shape(frequency):
        return flexural_shape(p, frequency)[0]

    def tip_shear(frequency):
        values = flexural_shape(p, frequency)
        return p.stiffness * values[3] + p.load * values[1]

    # d/d(omega^2) = (d/d omega) / (2 omega)
    assert np.max(np.abs(shape_rate / (complex_step(tip_shape, omega) / (2 * omega)) - 1.0)) < 1e-11
    assert np.max(np.abs(shear_rate / (complex_step(tip_shear, omega) / (2 * omega)) - 1.0)) < 1e-11


def test_torsional_derivative_is_the_complex_step_of_eq_18(designs):
    p = TorsionalParameters.of(designs)
    for fraction in (0.3, 0.7, 0.95):
        omega = fraction * torsional_first_bound(p)
        value, slope = torsional_equation_slope(p, omega)
        assert np.max(np.abs(value / torsional_equation(p, omega) - 1.0)) < TOLERANCE
        assert np.max(np.abs(slope / complex_step(lambda w: torsional_equation(p, w), omega) - 1.0)) < 1e-11


def test_flexural_equation_equals_its_tip_value_form(designs):
    """Eq. (16) through the invariants r = P / EI, q = m_x omega^2 / EI equals it from the tip values of
    flexural_tip, to the rounding of its largest term, below and far above the first mode."""
    p = FlexuralParameters.of(designs)
    for fraction in (0.3, 0.9, 3.0, 20.0):
        omega = fraction * flexural_first_bound(p)
        shape, slope, third = flexural_tip(p, omega, rates=False)
        wavenumber = p.slowness * omega
        sin_k, cos_k = np.sin(wavenumber * p.length), np.cos(wavenumber * p.length)
        terms = (
            sin_k * p.stiffness * third,
            sin_k * p.load * slope,
            sin_k * p.tip_mass * omega**2 * shape,
            -p.tension * wavenumber * cos_k * shape,
        )
        scale = sum(np.abs(term) for term in terms)
        assert np.max(np.abs(flexural_equation(p, omega) - sum(terms)) / scale) < 1e-11, fraction


def test_flexural_equation_keeps_its_roots_for_higher_modes(ssf):
    """Eq. (16) from the collected tip values has the same roots as from the full shape, mode 1 to 8."""
    batch = monte_carlo(ssf, 200, seed=3)
    p = FlexuralParameters.of(batch)

    def from_shape(parameters, omega):
        shape, slope, _, third = flexural_shape(parameters, omega)
        wavenumber = parameters.slowness * omega
        return (
            np.sin(wavenumber * parameters.length)
            * (parameters.stiffness * third + parameters.load * slope + parameters.tip_mass * omega**2 * shape)
            - parameters.tension * wavenumber * np.cos(wavenumber * parameters.length) * shape
        )

    bound = flexural_first_bound(p)
    new = roots.lowest_eigenvalues(counting_only(FLEXURAL), p, 8, bound)
    old = roots.lowest_eigenvalues(dataclasses.replace(counting_only(FLEXURAL), equation=from_shape), p, 8, bound)
    assert np.all(new.ok) and np.all(old.ok)
    assert np.max(np.abs(new.omega_rad_s / old.omega_rad_s - 1.0)) < TOLERANCE


class _Scalar:
    """A parameter bundle of nothing: the test functions below take only omega."""

    def take(self, index):
        return self


def test_checked_newton_certifies_or_hands_back():
    low, high = np.array([0.1, 0.1]), np.array([1.4, 1.4])

    def good(_, x):
        return np.cos(x) - x, -np.sin(x) - 1.0

    def wrong_slope(_, x):  # a derivative of the wrong sign walks away from the root
        return np.cos(x) - x, np.sin(x) + 1.0

    root, _ = roots.checked_newton(good, _Scalar(), low, high, 1e-14 * high, first=0.85)
    assert np.all(np.abs(root - 0.7390851332151607) < 1e-14)
    root, _ = roots.checked_newton(wrong_slope, _Scalar(), low, high, 1e-14 * high, first=0.85)
    assert np.all(np.isnan(root))  # not certified: the caller refines these by Chandrupatla


def test_checked_secant_certifies_or_hands_back():
    low, high = np.array([0.1, 0.1, 0.1]), np.array([1.4, 1.4, 0.5])

    def equation(_, x):
        return np.cos(x) - x

    root, evaluations, bracket = roots.checked_secant(equation, _Scalar(), low, high, 1e-14 * high)
    assert np.all(np.abs(root[:2] - 0.7390851332151607) < 1e-14)
    assert np.isnan(root[2])  # the root 0.739 is outside (0.1, 0.5): not certified there
    assert evaluations > 0
    assert np.all(np.isnan(bracket[0]))  # ... and no sign change inside (0.1, 0.5) to frame it

    def flat(_, x):  # no root anywhere: the chord is flat, the sign check refuses
        return np.ones_like(x)

    root, _, bracket = roots.checked_secant(flat, _Scalar(), low, high, 1e-14 * high)
    assert np.all(np.isnan(root)) and np.all(np.isnan(bracket[0]))


@pytest.mark.parametrize("family", ["flexural", "torsional"])
def test_checked_secant_frames_what_it_abandons(designs, family):
    """Designs whose iterates head away from the root are abandoned; the sign change they saw frames it."""
    problem, bundle, equation, bound, second = {
        "flexural": (FLEXURAL, FlexuralParameters, flexural_equation, flexural_first_bound, flexural_second_bound),
        "torsional": (TORSIONAL, TorsionalParameters, torsional_equation, torsional_first_bound, torsional_first_bound),
    }[family]
    parameters = bundle.of(designs)
    high = second(parameters) * (1.0 - roots.GAP_MARGIN)
    found, _, (lower, upper, f_lower, f_upper) = roots.checked_secant(
        equation, parameters, 1e-9 * high, high, roots.XTOL * high, rtol=roots.XTOL
    )
    framed = np.flatnonzero(np.isfinite(lower))
    assert framed.size and np.all(np.isnan(found[framed]))  # some (roots far below B) are framed
    reference = roots.lowest_eigenvalues(counting_only(problem), parameters, 1, bound(parameters))
    omega = reference.omega_rad_s[framed, 0]
    slack = 1e-13 * omega  # the counted root is refined to 1e-14; a bracket end may be at the root itself
    assert np.all((lower[framed] < omega + slack) & (omega - slack < upper[framed]) & (upper[framed] < high[framed]))
    sub = parameters.take(framed)
    assert np.array_equal(f_lower[framed], equation(sub, lower[framed]))
    assert np.array_equal(f_upper[framed], equation(sub, upper[framed]))
    assert np.all(f_lower[framed] * f_upper[framed] < 0)


def test_flexural_first_root_survives_a_failed_secant(designs, monkeypatch):
    """Designs the secant method cannot certify are refined by Chandrupatla, with the same result."""
    monkeypatch.setattr(compiled, "ENABLED", False)
    parameters = FlexuralParameters.of(designs)
    monkeypatch.setattr(roots, "SECANT_TRIALS", (0.9, 0.95))

    def secant_that_fails(function, p, low, high, xtol, **options):
        found, evaluations, bracket = roots_checked_secant(function, p, low, high, xtol, **options)
        found[::3] = np.nan  # a third handed back, as if not converged, half of them with a bracket
        for part in bracket:
            part[::6] = np.nan
        return found, evaluations, bracket

    roots_checked_secant = roots.checked_secant
    monkeypatch.setattr(roots, "checked_secant", secant_that_fails)
    found = roots.lowest_eigenvalues(FLEXURAL, parameters, 1, flexural_first_bound(parameters))
    monkeypatch.undo()
    monkeypatch.setattr(compiled, "ENABLED", False)
    reference = flexural_roots(designs, 1)
    assert np.all(found.ok)
    assert np.max(np.abs(found.omega_rad_s / reference.omega_rad_s - 1.0)) < TOLERANCE


@pytest.mark.parametrize("use_compiled", [False, True])
def test_first_flexural_root_is_at_rounding_level(designs, monkeypatch, use_compiled):
    """The secant's last step lands on the root of Eq. (16) to a few ulps, well inside the 1e-14 tolerance.

    Near a blanket pole (kL close to pi) K, M and eta of Eq. (31) amplify an error of omega by
    several hundred; a root 1e-14 off moved them by 1.6e-12 (Chandrupatla stopped anywhere in
    its last bracket). The reference is Chandrupatla run to the rounding of omega.
    """
    if use_compiled and not compiled.AVAILABLE:
        pytest.skip("numba not installed")
    monkeypatch.setattr(compiled, "ENABLED", use_compiled)
    parameters = FlexuralParameters.of(designs)
    high = flexural_second_bound(parameters) * (1.0 - roots.GAP_MARGIN)
    low = 1e-9 * high
    exact, _ = roots.chandrupatla(
        flexural_equation,
        parameters,
        low,
        high,
        flexural_equation(parameters, low),
        flexural_equation(parameters, high),
        np.zeros_like(high),
        iterations=400,
    )
    error = np.abs(flexural_roots(designs, 1).omega_rad_s[:, 0] / exact - 1.0)
    # The few the secant cannot certify (a root far below the bound, where the iterates run to
    # the trivial zero at omega = 0) take Chandrupatla: within the tolerance.
    assert np.mean(error < 2e-15) > 0.99
    assert error.max() < 2e-14


def test_torsional_first_root_survives_a_failed_newton(designs, monkeypatch):
    """Designs Newton cannot certify are refined by Chandrupatla, with the same result."""
    monkeypatch.setattr(compiled, "ENABLED", False)
    parameters = TorsionalParameters.of(designs)

    def misleading(p, omega):
        value, slope = torsional_equation_slope(p, omega)
        return value, -slope

    problem = dataclasses.replace(TORSIONAL, equation_slope=misleading)
    found = roots.lowest_eigenvalues(problem, parameters, 1, torsional_first_bound(parameters))
    reference = torsional_roots(designs, 1)
    assert np.all(found.ok)
    assert np.max(np.abs(found.omega_rad_s / reference.omega_rad_s - 1.0)) < TOLERANCE


@pytest.mark.skipif(not compiled.AVAILABLE, reason="numba not installed")
def test_compiled_kernels_agree_with_the_numpy_path(designs, monkeypatch):
    outputs = ["flexural_hz", "torsional_hz", "margin", "stiffness_n_per_m", "mass_kg", "eta"]
    monkeypatch.setattr(compiled, "ENABLED", True)
    fast = evaluate_designs(designs, outputs)
    monkeypatch.setattr(compiled, "ENABLED", False)
    plain = evaluate_designs(designs, outputs)
    assert np.array_equal(fast["status"], plain["status"])
    for name, values in plain.items():
        if values.dtype == object:
            continue
        assert np.max(np.abs(fast[name] / values - 1.0)) < TOLERANCE, name


def test_compiled_equations_equal_the_array_kernels(designs):
    if not compiled.AVAILABLE:
        pytest.skip("numba not installed")
    compiled._compile()
    for kind, parameters, equation, bound in (
        (compiled.FLEXURAL, FlexuralParameters.of(designs), flexural_equation, flexural_first_bound),
        (compiled.TORSIONAL, TorsionalParameters.of(designs), torsional_equation, torsional_first_bound),
    ):
        names = parameters._names()
        columns = np.array([np.asarray(getattr(parameters, name), dtype=float) for name in names])
        omega = 0.8 * bound(parameters)
        scalar = np.array([compiled._value(kind, columns, index, omega[index]) for index in range(omega.size)])
        assert np.max(np.abs(scalar / equation(parameters, omega) - 1.0)) < 1e-11
