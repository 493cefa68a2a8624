"""Properties of the flexural and torsional modes (Eqs. 15-18) over random valid arrays.

Each returned frequency is checked to be a zero of its frequency equation (the cleared form the
library solves and the printed Eq. 16 / Eq. 18), its shapes to satisfy Eqs. (5), (7), (8) and the
boundary and continuity conditions (11)-(12), and the eigenvalue count to agree with the
independent finite-element model of ``fe_models`` (which imports nothing from the library's
mode code).

Tolerances
----------
* Root residuals: the roots are refined to xtol = 1e-14 relative. The printed equations,
  divided by their largest term, must vanish to RESIDUAL = 1e-8 plus 1e-12 times their
  condition number |d(residual)/d ln omega| / max|term| (large next to a pole, where the
  blanket term goes as cot kL); the cleared equation must change sign within 1e-9 relative.
* Shapes: boundary values to 1e-10 of the shape's scale; Eqs. (5), (7), (8) via central
  differences with kappa h = 1e-4 (truncation ~1e-9) to 1e-6.
* FE: cubic Hermite elements, consistent mass, exact geometric stiffness. The FE eigenvalues
  bound the exact ones from above (min-max) and decrease under the nested refinement
  coarse -> fine (elements doubled). Beam eigenvalue errors go as h^4, string and rod ones as
  h^6, so the fine-mesh error is at most (coarse - fine) / 15; the tests allow (coarse - fine),
  plus a rounding floor 1e3 eps lambda_max / lambda_i of the generalised eigensolver. With the
  meshes used (3 to 6 elements per radian of the fastest wave) the first four frequencies agree
  to 1e-6 relative, which is also asserted.
* Counts: at the midpoints between consecutive exact eigenvalues J_library = J_FE = index,
  whenever the gap exceeds 4 times the FE error bound; J_FE <= J_library at any frequency
  (min-max, no resolution needed). Closer pairs are built on purpose in the adversarial tests
  at the end, with FE meshes fine enough to resolve them.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from fe_models import flexural_mesh, flexural_model, torsional_mesh, torsional_model
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from strategies import SSF, solar_arrays

from thermovib.designs import DesignBatch
from thermovib.structure.equations import (
    FlexuralParameters,
    TorsionalParameters,
    flexural_first_bound,
    flexural_second_bound,
    torsional_first_bound,
    torsional_second_bound,
)
from thermovib.structure.modes import (
    FLEXURAL,
    TORSIONAL,
    beam_wavenumbers,
    flexural_eigenvalue_count,
    flexural_frequency_function,
    flexural_modes,
    torsional_eigenvalue_count,
    torsional_frequency_function,
    torsional_modes,
)
from thermovib.structure.roots import lowest_eigenvalues

PROPERTY = settings(max_examples=40, deadline=None)
FE_PROPERTY = settings(max_examples=30, deadline=None)
MODES = 4
RESIDUAL = 1e-8

FAMILIES = {
    "flexural": (flexural_modes, flexural_eigenvalue_count, flexural_frequency_function, flexural_model, flexural_mesh),
    "torsional": (
        torsional_modes,
        torsional_eigenvalue_count,
        torsional_frequency_function,
        torsional_model,
        torsional_mesh,
    ),
}


def _blanket_phase(array, omega):
    """k L = sqrt(sigma_sb / F_x) omega L."""
    return math.sqrt(array.blanket.mass_per_area / array.blanket.tension_x) * omega * array.truss.length


# ------------------------------------------------------------------------------------------
# Roots are zeros of the frequency equations, and not poles
# ------------------------------------------------------------------------------------------


def _printed_eq16_terms(mode):
    """Terms of Eq. (16), EI phi'''(L) + P phi'(L) - 2 b F_x psi'(L) + M_s omega^2 phi(L).

    The printed equation writes P for the blanket force on the spreader bar; Eq. (9a) gives
    2 b F_x (equal to P in equilibrium), which is the one the library and the FE model use.
    """
    array, length = mode.array, mode.array.truss.length
    return np.array(
        [
            array.truss.flexural_stiffness * float(mode.truss_shape(length, 3)),
            array.truss.axial_load * float(mode.truss_shape(length, 1)),
            -array.blanket.total_tension * float(mode.blanket_shape(length, 1)),
            array.spreader_bar.mass * mode.omega_rad_s**2 * float(mode.truss_shape(length, 0)),
        ]
    )


def _printed_eq18_terms(mode):
    """Terms of Eq. (18), GJ Gamma'(L) + F_I Lambda'(L) - I_s Gamma(L) omega^2."""
    array, length = mode.array, mode.array.truss.length
    return np.array(
        [
            array.truss.torsional_stiffness * float(mode.truss_shape(length, 1)),
            array.blanket.torsional_tension * float(mode.blanket_shape(length, 1)),
            -array.spreader_bar.inertia * float(mode.truss_shape(length, 0)) * mode.omega_rad_s**2,
        ]
    )


def _assert_printed_residual_small(mode, printed):
    """|sum of terms| / max|term| of Eq. (16) or (18) at the root, against its conditioning.

    Next to a pole the printed equation is steep (its blanket term goes as cot kL), so a root
    accurate to ~1e-14 relative leaves a residual of 1e-14 times the condition number
    |d(residual)/d ln omega| / max|term|; the test allows 1e-12 times it, plus RESIDUAL.
    """
    terms = printed(mode)
    assert np.all(np.isfinite(terms))
    scale = np.max(np.abs(terms))
    # Secant step for the slope: smaller than the distance to the nearest pole, not across it.
    phase = _blanket_phase(mode.array, mode.omega_rad_s)
    step = min(1e-7, 0.1 * abs(phase - math.pi * round(phase / math.pi)) / phase)
    shifted = [
        printed(type(mode)(mode.array, mode.omega_rad_s * (1 + sign * step), mode.index)).sum() for sign in (-1, 1)
    ]
    condition = abs(shifted[1] - shifted[0]) / (2 * step) / scale
    assert abs(terms.sum()) <= (RESIDUAL + 1e-12 * condition) * scale


@PROPERTY
@given(solar_arrays(), st.sampled_from(sorted(FAMILIES)))
def test_every_root_is_a_zero_of_its_frequency_equation_and_not_a_pole(array, family):
    modes_fn, count_fn, cleared_fn, _, _ = FAMILIES[family]
    modes = modes_fn(array, count=MODES)
    assert len(modes) == MODES
    printed = _printed_eq16_terms if family == "flexural" else _printed_eq18_terms
    for mode in modes:
        omega = mode.omega_rad_s
        # Cleared equation: a sign change brackets the root within 1e-9 relative.
        below, above = (float(cleared_fn(array, omega * (1 + s * 1e-9))) for s in (-1, 1))
        assert below * above <= 0.0
        # The printed (uncleared) equation, relative to its largest term.
        _assert_printed_residual_small(mode, printed)
        # Not a blanket pole: the Wittrick-Williams count really rises across the root.
        assert count_fn(array, omega * (1 - 1e-9)) < count_fn(array, omega * (1 + 1e-9))
        assert abs(math.sin(_blanket_phase(array, omega))) > 1e-9


@PROPERTY
@given(solar_arrays(equilibrium_only=True))
def test_eq16_as_printed_with_p_holds_when_the_array_is_in_equilibrium(array):
    """Eq. (16) writes P for the blanket force on the spreader bar; with P = 2 b F_x (the
    equilibrium the paper states before Eq. 14) the literal printed form vanishes too."""
    assume(array.truss.axial_load == array.blanket.total_tension)

    def literal(mode):
        length, load = mode.array.truss.length, mode.array.truss.axial_load
        return np.array(
            [
                mode.array.truss.flexural_stiffness * float(mode.truss_shape(length, 3)),
                load * float(mode.truss_shape(length, 1)),
                -load * float(mode.blanket_shape(length, 1)),
                mode.array.spreader_bar.mass * mode.omega_rad_s**2 * float(mode.truss_shape(length, 0)),
            ]
        )

    for mode in flexural_modes(array, count=MODES):
        _assert_printed_residual_small(mode, literal)


# ------------------------------------------------------------------------------------------
# Mode shapes satisfy the field equations and the boundary/continuity conditions
# ------------------------------------------------------------------------------------------


def _finite_difference(function, x, step):
    return (function(x + step) - function(x - step)) / (2.0 * step)


@PROPERTY
@given(solar_arrays())
def test_flexural_shapes_satisfy_eq5_eq8_and_boundary_conditions(array):
    truss = array.truss
    length = truss.length
    for mode in flexural_modes(array, count=MODES):
        # Eq. (15d): delta^2 and -epsilon^2 are the roots of EI r^2 - P r - m_x omega^2 = 0 in r = kappa^2.
        delta, epsilon = (float(v) for v in beam_wavenumbers(array, mode.omega_rad_s))
        inertia = truss.mass_per_length * mode.omega_rad_s**2
        for value in (delta**2, -(epsilon**2)):
            terms = [truss.flexural_stiffness * value**2, -truss.axial_load * value, -inertia]
            assert abs(sum(terms)) <= 1e-12 * max(abs(t) for t in terms)
        x = np.linspace(0.0, length, 41)
        shape = [mode.truss_shape(x, order) for order in range(4)]
        scales = [np.max(np.abs(s)) for s in shape]
        # Eq. (11a): phi(0) = phi'(0) = 0, M_y(L) = -EI phi''(L) = 0; phi(L) = 1 (normalisation).
        assert abs(float(mode.truss_shape(0.0, 0))) <= 1e-10 * scales[0]
        assert abs(float(mode.truss_shape(0.0, 1))) <= 1e-10 * scales[1]
        assert abs(float(mode.truss_shape(length, 2))) <= RESIDUAL * scales[2]
        # Rounding: phi(L) of Eq. (15a) is a sum of four terms that cancel (cosh/sinh grow as
        # e^(eps L)); the library normalises with one summation order and evaluates with another,
        # so allow 50 eps times the condition number sum|term| / |sum| of that sum.
        d1 = delta**2 * math.cos(delta * length) + epsilon**2 * math.cosh(epsilon * length)  # Eq. (15c)
        d2 = delta**2 * math.sin(delta * length) + delta * epsilon * math.sinh(epsilon * length)
        tip_terms = [
            d1 / d2 * math.sin(delta * length),
            -math.cos(delta * length),
            -d1 / d2 * delta / epsilon * math.sinh(epsilon * length),
            math.cosh(epsilon * length),
        ]
        rounding = 50 * np.finfo(float).eps * sum(map(abs, tip_terms)) / abs(sum(tip_terms)) + 1e-13
        assert float(mode.truss_shape(length, 0)) == pytest.approx(1.0, rel=rounding)
        # Eq. (12): psi(0) = 0 and psi(L) = phi(L).
        assert float(mode.blanket_shape(0.0, 0)) == 0.0
        assert float(mode.blanket_shape(length, 0)) == pytest.approx(1.0, rel=1e-10)
        # Eq. (5) on the shape: EI phi'''' + P phi'' - m_x omega^2 phi = 0, phi'''' by central
        # differences of phi''' (error (kappa h)^2 / 6 with kappa h <= 1e-4 -> about 1e-9).
        step = 1e-4 / max(delta, epsilon, 1.0 / length)
        interior = x[1:-1]
        fourth = _finite_difference(lambda at: mode.truss_shape(at, 3), interior, step)
        residual = (
            truss.flexural_stiffness * fourth
            + truss.axial_load * mode.truss_shape(interior, 2)
            - inertia * mode.truss_shape(interior, 0)
        )
        assert np.max(np.abs(residual)) <= 1e-6 * truss.flexural_stiffness * scales[3] * max(delta, epsilon)
        # The derivative orders are consistent with one another.
        for order in range(3):
            numeric = _finite_difference(lambda at: mode.truss_shape(at, order), interior, step)
            assert np.max(np.abs(numeric - shape[order + 1][1:-1])) <= 1e-6 * scales[order + 1]
        # Eq. (8) for y-independent motion: psi'' = -k^2 psi.
        k = array.blanket.wave_slowness * mode.omega_rad_s
        blanket = mode.blanket_shape(x, 0)
        assert np.max(np.abs(mode.blanket_shape(x, 2) + k * k * blanket)) <= 1e-10 * k * k * np.max(np.abs(blanket))


@PROPERTY
@given(solar_arrays())
def test_torsional_shapes_satisfy_eq7_eq8_and_boundary_conditions(array):
    truss, length = array.truss, array.truss.length
    for mode in torsional_modes(array, count=MODES):
        x = np.linspace(0.0, length, 41)
        beta = math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * mode.omega_rad_s
        k = array.blanket.wave_slowness * mode.omega_rad_s
        twist, blanket = mode.truss_shape(x, 0), mode.blanket_shape(x, 0)
        # Eq. (11c)/(12): Gamma(0) = 0, Lambda(0) = 0, Lambda(L) = Gamma(L) = theta_s.
        assert float(mode.truss_shape(0.0, 0)) == 0.0
        assert float(mode.blanket_shape(0.0, 0)) == 0.0
        assert float(mode.blanket_shape(length, 0)) == pytest.approx(float(mode.truss_shape(length, 0)), rel=1e-10)
        # Eq. (7): GJ Gamma'' = -I_x omega^2 Gamma; Eq. (8) for w = y Lambda(x): Lambda'' = -k^2 Lambda.
        assert np.max(np.abs(mode.truss_shape(x, 2) + beta**2 * twist)) <= 1e-12 * beta**2
        assert np.max(np.abs(mode.blanket_shape(x, 2) + k * k * blanket)) <= 1e-10 * k * k * np.max(np.abs(blanket))
        step = 1e-4 / max(beta, k)
        for shape in (mode.truss_shape, mode.blanket_shape):
            numeric = _finite_difference(lambda at: shape(at, 0), x[1:-1], step)
            assert np.max(np.abs(numeric - shape(x[1:-1], 1))) <= 1e-6 * np.max(np.abs(shape(x, 1)))


# ------------------------------------------------------------------------------------------
# Counts and frequencies agree with the independent finite-element model
# ------------------------------------------------------------------------------------------


def _fe_pair(array, family, omega_max, scale=2):
    """(coarse, fine) FE omegas and the rounding floor of the fine ones (relative, per mode)."""
    _, _, _, model_fn, mesh_fn = FAMILIES[family]
    coarse_mesh = mesh_fn(array, omega_max, scale)
    fine_model = model_fn(array, *(2 * n for n in coarse_mesh))
    coarse, fine = model_fn(array, *coarse_mesh).omegas(), fine_model.omegas()
    floor = 1e3 * np.finfo(float).eps * (fine[-1] / fine) ** 2
    return coarse, fine, floor, fine_model


@FE_PROPERTY
@given(solar_arrays(), st.sampled_from(sorted(FAMILIES)), st.lists(st.floats(1e-6, 1.0), min_size=3, max_size=3))
def test_counts_and_frequencies_agree_with_finite_elements(array, family, fractions):
    modes_fn, count_fn, _, _, _ = FAMILIES[family]
    exact = np.array([mode.omega_rad_s for mode in modes_fn(array, count=MODES)])
    coarse, fine, floor, fine_model = _fe_pair(array, family, 1.2 * exact[-1])
    head = slice(0, MODES)
    # Rayleigh-Ritz: upper bounds, monotone under nested refinement.
    assert np.all(fine[head] >= exact * (1 - floor[head]))
    assert np.all(coarse[head] >= fine[head] * (1 - floor[head]))
    # A-posteriori error bound from the refinement (error(fine) <= (coarse - fine) / 15).
    bound = (coarse[head] - fine[head]) + floor[head] * fine[head]
    assert np.all(np.abs(fine[head] - exact) <= bound)
    # The mesh is fine enough that the first modes agree to 1e-6 (stated tolerance).
    assert np.all(np.abs(fine[head] - exact) <= 1e-6 * exact)
    # Counts at the midpoints between consecutive exact eigenvalues, when the FE resolves them.
    edges = np.concatenate([[0.0], exact])
    for index in range(MODES):
        middle = 0.5 * (edges[index] + edges[index + 1])
        if index > 0 and exact[index] - exact[index - 1] <= 4 * (bound[index] + bound[index - 1]):
            continue  # a pair closer than the FE error bound; the adversarial tests cover those
        assert count_fn(array, middle) == index
        assert fine_model.count_below(middle) == index
    # Min-max: the FE never counts more eigenvalues than there are, at any frequency.
    for fraction in fractions:
        omega = fraction * 1.2 * exact[-1]
        assert fine_model.count_below(omega) <= count_fn(array, omega)


@FE_PROPERTY
@given(solar_arrays(), st.sampled_from(sorted(FAMILIES)))
def test_mode_shapes_agree_with_finite_element_eigenvectors(array, family):
    modes_fn = FAMILIES[family][0]
    modes = modes_fn(array, count=3)
    exact = np.array([mode.omega_rad_s for mode in modes])
    _, _, _, model_fn, mesh_fn = FAMILIES[family]
    mesh = mesh_fn(array, 1.2 * exact[-1], 4)
    _, vectors = model_fn(array, *mesh).modes()
    nodes = np.linspace(0.0, array.truss.length, mesh[0] + 1)
    # Truss DOFs: flexure keeps [w1, w1', w2, ...] (w(0), w'(0) clamped); torsion keeps
    # [theta0', theta1, theta1', ...] (only theta(0) fixed).
    first_value, stride = (0, 2) if family == "flexural" else (1, 2)
    for position, mode in enumerate(modes):
        gaps = np.abs(np.delete(exact, position) - mode.omega_rad_s) / mode.omega_rad_s
        if gaps.size and gaps.min() < 1e-2:
            continue  # near-degenerate pairs mix in the FE eigenvectors
        fe_values = vectors[first_value : first_value + 2 * mesh[0] : stride, position]
        library = mode.truss_shape(nodes[1:], 0)
        # Both scaled to their largest value: a tip normalisation would amplify the FE error by
        # max|phi| / |phi(L)|, large for a mode whose tip barely moves (one next to a blanket pole).
        fe_values = fe_values / fe_values[np.argmax(np.abs(fe_values))]
        library = library / library[np.argmax(np.abs(library))]
        assert np.max(np.abs(fe_values - library)) <= 1e-4


# ------------------------------------------------------------------------------------------
# Count monotonicity and consistency of the selections
# ------------------------------------------------------------------------------------------


@PROPERTY
@given(solar_arrays(), st.sampled_from(sorted(FAMILIES)), st.lists(st.floats(1e-3, 1.0), min_size=2, max_size=6))
def test_count_is_monotone_and_equals_the_number_of_modes_below(array, family, fractions):
    modes_fn, count_fn, _, _, _ = FAMILIES[family]
    top = modes_fn(array, count=MODES)[-1].omega_rad_s * 1.1
    omegas = np.sort(np.array(fractions) * top)
    counts = [count_fn(array, omega) for omega in omegas]
    assert all(low <= high for low, high in zip(counts, counts[1:]))
    for omega, count in zip(omegas, counts):
        below = modes_fn(array, below_hz=omega / (2 * math.pi))
        assert sum(mode.multiplicity for mode in below) == len(below) == count
        assert all(mode.omega_rad_s < omega for mode in below)
    # "first N" and "all below f" select the same modes.
    first = modes_fn(array, count=MODES)
    between = 0.5 * (first[-1].omega_rad_s + modes_fn(array, count=MODES + 1)[-1].omega_rad_s)
    same = modes_fn(array, below_hz=between / (2 * math.pi))
    np.testing.assert_allclose(same.frequencies_hz, first.frequencies_hz, rtol=1e-12)


# ------------------------------------------------------------------------------------------
# Adversarial root finding: roots at, next to, and straddling the blanket poles
# ------------------------------------------------------------------------------------------


def _string_pole(array, order=1):
    """Fixed-fixed blanket string frequency n pi / (L sqrt(sigma_sb / F_x)) [rad/s]: a pole of Eqs. 16/18."""
    return order * math.pi / (array.truss.length * math.sqrt(array.blanket.mass_per_area / array.blanket.tension_x))


def _weaken_blankets(array, factor):
    """Scale F_x and sigma_sb together: the poles stay put, the coupling to the truss shrinks."""
    return array.replace(
        **{
            "blanket.tension_x": array.blanket.tension_x * factor,
            "blanket.mass_per_area": array.blanket.mass_per_area * factor,
        }
    )


def _fe_counts(array, family, omegas, scale=4, mesh_omega=None):
    _, _, _, model_fn, mesh_fn = FAMILIES[family]
    model = model_fn(array, *mesh_fn(array, 1.2 * max(omegas) if mesh_omega is None else mesh_omega, scale))
    return [model.count_below(omega) for omega in omegas]


def _tip_stiffness_without_blankets(array, family, omega):
    """Truss tip dynamic stiffness at omega, by static condensation of the FE truss alone."""
    _, _, _, model_fn, mesh_fn = FAMILIES[family]
    bare = array.replace(**{"spreader_bar.mass": 1e-300, "spreader_bar.inertia": 1e-300})
    model = model_fn(_weaken_blankets(bare, 1e-300), *mesh_fn(array, 2 * omega, 8))
    dynamic = model.stiffness - omega**2 * model.mass
    tip = model.tip_dof
    rest = [i for i in range(dynamic.shape[0]) if i != tip]
    coupling = dynamic[rest, tip]
    return dynamic[tip, tip] - coupling @ np.linalg.solve(dynamic[np.ix_(rest, rest)], coupling)


def _straddling_pair(array, family):
    """Tune the tip mass (inertia) so the bare-truss tip frequency sits on a blanket pole, then
    weaken the blankets: two eigenvalues of different origin, ~1e-6 apart, straddle the pole.

    P = 0, since the weakened blankets' pull 2 b F_x could no longer hold a preload (see
    strategies.py).
    """
    array = array.replace(**{"truss.axial_load": 0.0})
    for order in (1, 2, 3, 4):
        pole = _string_pole(array, order)
        stiffness = _tip_stiffness_without_blankets(array, family, pole)
        if stiffness > 0:
            field = "spreader_bar.mass" if family == "flexural" else "spreader_bar.inertia"
            tuned = array.replace(**{field: stiffness / pole**2})
            # The split grows as sqrt(blanket strength): measure it on the FE model, rescale to 1e-6.
            _, _, _, model_fn, mesh_fn = FAMILIES[family]
            trial = _weaken_blankets(tuned, 1e-11)
            omegas = model_fn(trial, *mesh_fn(trial, 1.5 * pole, 4)).omegas()
            pair = np.sort(omegas[np.argsort(np.abs(omegas - pole))[:2]])
            split = (pair[1] - pair[0]) / pole
            return _weaken_blankets(tuned, 1e-11 * (1e-6 / split) ** 2), pole
    return None, None


@settings(max_examples=12, deadline=None)
@given(solar_arrays(), st.sampled_from(sorted(FAMILIES)))
def test_nearly_coincident_roots_straddling_a_pole_are_both_found(array, family):
    tuned, pole = _straddling_pair(array, family)
    if tuned is None:
        tuned, pole = _straddling_pair(SSF, family)
    modes_fn, count_fn, cleared_fn, _, _ = FAMILIES[family]
    window = 1e-4
    near = [
        m for m in modes_fn(tuned, below_hz=pole * (1 + window) / (2 * math.pi)) if m.omega_rad_s > pole * (1 - window)
    ]
    assert len(near) == 2
    low, high = sorted(m.omega_rad_s for m in near)
    assert low < pole < high  # neither is the pole, one on each side
    assert (high - low) / pole < 3e-6  # the case is as adversarial as intended (~1e-6 apart)
    for mode in near:
        # Locally g ~ (omega - low)(omega - high): probe at a tenth of the gap, not at rounding level.
        below, above = (float(cleared_fn(tuned, mode.omega_rad_s + s * 0.1 * (high - low))) for s in (-1, 1))
        assert below * above <= 0.0
    probes = [pole * (1 - window), pole, pole * (1 + window)]
    library = [count_fn(tuned, omega) for omega in probes]
    assert library[1] - library[0] == 1 and library[2] - library[1] == 1
    # Counted on the mesh the split was tuned on: another mesh moves the FE pair by more than the
    # 1e-6 split, and the count at the pole then says nothing about the library.
    assert _fe_counts(tuned, family, probes, mesh_omega=1.5 * pole) == library


@pytest.mark.parametrize("family", sorted(FAMILIES))
@pytest.mark.parametrize("weakening", [1e-6, 1e-10])
def test_roots_next_to_poles_are_found_and_are_not_the_poles(ssf, family, weakening):
    """With weak blankets (P = 0 for stability) a root sits within ~1e-7 .. 1e-11 of each pole."""
    array = _weaken_blankets(ssf.replace(**{"truss.axial_load": 0.0}), weakening)
    modes_fn, count_fn, cleared_fn, _, _ = FAMILIES[family]
    poles = [_string_pole(array, order) for order in (1, 2, 3)]
    modes = modes_fn(array, below_hz=1.1 * poles[-1] / (2 * math.pi))
    printed = _printed_eq16_terms if family == "flexural" else _printed_eq18_terms
    for pole in poles:
        near = [m for m in modes if abs(m.omega_rad_s / pole - 1) < 1e-5]
        assert len(near) == 1
        mode = near[0]
        assert abs(mode.omega_rad_s - pole) > 100 * np.finfo(float).eps * pole
        below, above = (float(cleared_fn(array, mode.omega_rad_s * (1 + s * 1e-13))) for s in (-1, 1))
        assert below * above <= 0.0
        _assert_printed_residual_small(mode, printed)
    probes = sorted([p * (1 - 1e-5) for p in poles] + [p * (1 + 1e-5) for p in poles])
    assert [count_fn(array, omega) for omega in probes] == _fe_counts(array, family, probes)
    assert len(modes) == count_fn(array, 1.1 * poles[-1])


def test_torsional_eigenvalues_exactly_at_the_poles_when_wave_speeds_match(ssf):
    """I_x / GJ = sigma_sb / F_x: rod and rotational string have one wave speed, and at every
    sin(kL) = 0 the two twist in opposition with the spreader bar at rest. These eigenvalues
    lie exactly on the poles of Eq. (18) and must be returned (once each), not filtered out."""
    array = ssf.replace(
        **{
            "truss.torsional_inertia_per_length": ssf.truss.torsional_stiffness
            * ssf.blanket.mass_per_area
            / ssf.blanket.tension_x
        }
    )
    poles = [_string_pole(array, order) for order in (1, 2, 3)]
    modes = torsional_modes(array, below_hz=1.1 * poles[-1] / (2 * math.pi))
    for pole in poles:
        near = [m for m in modes if abs(m.omega_rad_s / pole - 1) < 1e-6]
        assert len(near) == 1 and near[0].multiplicity == 1
        assert abs(near[0].omega_rad_s / pole - 1) < 1e-12
    probes = sorted([p * (1 - 1e-6) for p in poles] + [p * (1 + 1e-6) for p in poles])
    assert [torsional_eigenvalue_count(array, w) for w in probes] == _fe_counts(array, "torsional", probes)


def test_flexural_eigenvalue_exactly_at_a_pole_when_the_clamped_pinned_beam_matches(ssf):
    """Tune sigma_sb so the first blanket pole is the clamped-pinned beam frequency (P = 0,
    (lambda L) = 3.926602312, Blevins Table 8-1): the beam and blanket then vibrate with the
    spreader bar at rest, an eigenvalue on the pole of Eq. (16)."""
    array = ssf.replace(**{"truss.axial_load": 0.0})
    truss = array.truss
    clamped_pinned = (3.926602312047919 / truss.length) ** 2 * math.sqrt(
        truss.flexural_stiffness / truss.mass_per_length
    )
    array = array.replace(
        **{"blanket.mass_per_area": array.blanket.tension_x * (math.pi / (truss.length * clamped_pinned)) ** 2}
    )
    modes = flexural_modes(array, below_hz=1.5 * clamped_pinned / (2 * math.pi))
    near = [m for m in modes if abs(m.omega_rad_s / clamped_pinned - 1) < 1e-6]
    assert len(near) == 1
    assert abs(near[0].omega_rad_s / clamped_pinned - 1) < 1e-9
    probes = [clamped_pinned * (1 - 1e-5), clamped_pinned * (1 + 1e-5), 1.5 * clamped_pinned]
    assert [flexural_eigenvalue_count(array, w) for w in probes] == _fe_counts(array, "flexural", probes)


@pytest.mark.parametrize("family, minimum_rate", [("flexural", 3.8), ("torsional", 5.5)])
def test_finite_element_model_converges_from_above_at_the_hermite_rate(ssf, family, minimum_rate):
    """Mesh convergence of the independent FE model on SSF against the library's roots.

    Cubic Hermite elements converge in the eigenvalues as h^(2(p + 1 - m)): h^4 for the beam
    (m = 2) and h^6 for the strings and the torsion rod (m = 1). Errors are positive (upper
    bounds) and the fitted slope of log(error) vs log(h) over 6 -> 12 -> 24 elements is at least
    the slower of the rates involved.
    """
    modes_fn, _, _, model_fn, _ = FAMILIES[family]
    exact = np.array([mode.omega_rad_s for mode in modes_fn(ssf, count=3)])
    elements = np.array([6, 12, 24])
    errors = np.array([(model_fn(ssf, n, n).omegas()[:3] - exact) / exact for n in elements])
    assert np.all(errors > 0)
    for mode in range(3):
        slope = -np.polyfit(np.log(elements), np.log(errors[:, mode]), 1)[0]
        assert slope >= minimum_rate


# --------------------------------------------------------------------------------------------
# The first root by interlacing (no eigenvalue counts) against the counted one
# --------------------------------------------------------------------------------------------

INTERLACING = {
    "flexural": (FLEXURAL, FlexuralParameters, flexural_first_bound, flexural_second_bound, flexural_eigenvalue_count),
    "torsional": (
        TORSIONAL,
        TorsionalParameters,
        torsional_first_bound,
        torsional_second_bound,
        torsional_eigenvalue_count,
    ),
}


@PROPERTY
@given(st.lists(solar_arrays(), min_size=1, max_size=5), st.sampled_from(sorted(INTERLACING)))
def test_first_root_by_interlacing_equals_the_counted_one(arrays, family):
    """The bounds hold (the count says at most one eigenvalue below the second-root bound, at least one
    below the first-root bound), and the uncounted first root equals the one isolated by counting
    to 1e-13 relative (both are refined to 1e-14 of their brackets), with the same status."""
    problem, bundle, first_bound, second_bound, count = INTERLACING[family]
    varied = {name: [array.values()[name] for array in arrays] for name in arrays[0].values()}
    parameters = bundle.of(DesignBatch.from_case(arrays[0], varied, preload="stated"))
    upper, lower = first_bound(parameters), second_bound(parameters)
    for index, array in enumerate(arrays):
        assert count(array, float(lower[index])) <= 1
        assert count(array, float(upper[index]) * (1 + 1e-12)) >= 1
    fast = lowest_eigenvalues(problem, parameters, 1, upper)
    counted = lowest_eigenvalues(replace(problem, second_bound=None), parameters, 1, upper)
    np.testing.assert_array_equal(fast.status, counted.status)
    np.testing.assert_array_equal(fast.multiplicity, counted.multiplicity)
    np.testing.assert_allclose(fast.omega_rad_s, counted.omega_rad_s, rtol=1e-13, equal_nan=True)
    # Not a cost check: on a rare design Newton from the bound is dearer than counting (a spreader
    # bar 200 times the truss's torsional inertia, L = 5 m: 21 evaluations against 15). The test
    # below checks the cost on typical designs, and benchmarks/sweep.py measures it.


@pytest.mark.parametrize("family", sorted(INTERLACING))
def test_the_first_root_by_interlacing_is_cheaper_than_counting_on_typical_designs(family):
    problem, bundle, first_bound, _second_bound, _count = INTERLACING[family]
    rng = np.random.default_rng(1995)
    values = SSF.values()
    scaled = ("truss.length", "truss.flexural_stiffness", "truss.torsional_stiffness", "blanket.tension_x")
    varied = {name: values[name] * np.exp(rng.uniform(math.log(0.5), math.log(2.0), 500)) for name in scaled}
    parameters = bundle.of(DesignBatch.from_case(SSF, varied, preload="stated"))
    upper = first_bound(parameters)
    fast = lowest_eigenvalues(problem, parameters, 1, upper)
    counted = lowest_eigenvalues(replace(problem, second_bound=None), parameters, 1, upper)
    assert np.all(fast.ok) and np.all(counted.ok)
    np.testing.assert_allclose(fast.omega_rad_s, counted.omega_rad_s, rtol=1e-13)
    assert fast.evaluations < counted.evaluations


def test_interlacing_path_with_the_second_root_on_the_bound(ssf):
    """Matched torsional wave speeds put the second root exactly on the bound (the rod and the string
    vibrate with the spreader bar at rest, a double root of the constrained system): the open
    interval below the bound holds the first root alone, which must equal the counted one."""
    array = ssf.replace(
        **{
            "blanket.mass_per_area": ssf.truss.torsional_inertia_per_length
            * ssf.blanket.tension_x
            / ssf.truss.torsional_stiffness
        }
    )
    parameters = TorsionalParameters.of_array(array)
    bound = torsional_second_bound(parameters)
    fast = lowest_eigenvalues(TORSIONAL, parameters, 1, torsional_first_bound(parameters))
    counted = lowest_eigenvalues(TORSIONAL, parameters, 2, torsional_first_bound(parameters))
    assert fast.ok.all() and counted.ok.all()
    np.testing.assert_allclose(counted.omega_rad_s[:, 1], bound, rtol=1e-12)
    np.testing.assert_allclose(fast.omega_rad_s[:, 0], counted.omega_rad_s[:, 0], rtol=1e-13)
