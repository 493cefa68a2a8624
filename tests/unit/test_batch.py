"""Batch kernels against the scalar path (structure.modes, geometry.shadow) design by design."""
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from thermovib.errors import ConvergenceError, InputError
from thermovib.geometry.shadow import width_averaged_shadow_factor
from thermovib.structure import modes as scalar
from thermovib.sweep import batch as bm
from thermovib.sweep.batch import DesignBatch

RTOL = 1e-10  # the agreement the batch engine promises with the scalar path


def random_designs(ssf, size, seed, *, equilibrium=True):
    """Designs spread widely around SSF; P = 2 b F_x (equilibrium) unless told otherwise."""
    rng = np.random.default_rng(seed)
    varied = {
        "truss.length": rng.uniform(12.0, 70.0, size),
        "truss.mass_per_length": rng.uniform(1.5, 9.0, size),
        "truss.flexural_stiffness": rng.uniform(8e5, 3e7, size),
        "truss.torsional_stiffness": rng.uniform(3e4, 6e5, size),
        "truss.torsional_inertia_per_length": rng.uniform(0.2, 2.5, size),
        "blanket.tension_x": rng.uniform(20.0, 200.0, size),
        "blanket.width": rng.uniform(2.0, 7.0, size),
        "blanket.separation": rng.uniform(0.2, 2.5, size),
        "blanket.mass_per_area": rng.uniform(0.4, 2.5, size),
        "spreader_bar.mass": rng.uniform(5.0, 400.0, size),
        "spreader_bar.inertia": rng.uniform(50.0, 4000.0, size),
    }
    if equilibrium:
        varied["truss.axial_load"] = 2.0 * varied["blanket.width"] * varied["blanket.tension_x"]
    batch = DesignBatch.from_case(ssf, varied, solar_angle=math.radians(30.0), damping_ratio=0.002)
    keep = np.flatnonzero(bm.validate(batch) == None)  # noqa: E711
    return batch.take(keep)


def design(ssf, batch, index):
    """The SolarArray of design ``index`` of ``batch``."""
    changes = {name: float(values[index]) for name, values in batch.values.items()
               if "." in name and not name.startswith("case.")}
    return ssf.replace(**changes)


def test_ssf_frequencies_equal_the_scalar_path(ssf):
    batch = DesignBatch.from_case(ssf)
    assert_allclose(bm.flexural_frequencies(batch, 3)[0],
                    [m.omega for m in scalar.flexural_modes(ssf, count=3)], rtol=RTOL)
    assert_allclose(bm.torsional_frequencies(batch, 3)[0],
                    [m.omega for m in scalar.torsional_modes(ssf, count=3)], rtol=RTOL)


def test_random_designs_equal_the_scalar_path(ssf):
    batch = random_designs(ssf, 60, seed=1)
    flexural = bm.flexural_frequencies(batch, 3)
    torsional = bm.torsional_frequencies(batch, 3)
    for index in range(batch.size):
        array = design(ssf, batch, index)
        assert_allclose(flexural[index], [m.omega for m in scalar.flexural_modes(array, count=3)], rtol=RTOL)
        assert_allclose(torsional[index], [m.omega for m in scalar.torsional_modes(array, count=3)], rtol=RTOL)


def test_counts_equal_the_scalar_counts_including_multi_element_meshes(ssf):
    batch = random_designs(ssf, 40, seed=2)
    rng = np.random.default_rng(3)
    # Up to ~40 rad/s the flexural count needs several beam elements for the stiff short designs.
    for omega in rng.uniform(0.01, 40.0, 6):
        flexural = bm.flexural_eigenvalue_counts(batch, omega)
        torsional = bm.torsional_eigenvalue_counts(batch, omega)
        for index in range(batch.size):
            array = design(ssf, batch, index)
            assert flexural[index] == scalar.flexural_eigenvalue_count(array, omega)
            assert torsional[index] == scalar.torsional_eigenvalue_count(array, omega)
    parameters = bm._flexural_parameters(batch)
    assert bm._elements_needed(parameters, np.full(batch.size, 40.0)).max() > 1


def test_one_element_closed_form_equals_the_assembled_stiffness(ssf):
    batch = random_designs(ssf, 200, seed=4)
    parameters = bm._flexural_parameters(batch)
    omega = np.random.default_rng(5).uniform(0.05, 3.0, batch.size)
    single = bm._elements_needed(parameters, omega) == 1
    sub, omega = bm._take(parameters, single), omega[single]
    closed = bm._negative_eigenvalues_with_tip(*bm._tip_stiffness_one_element(sub, omega),
                                               bm._tip_string_and_mass(sub, omega))
    np.testing.assert_array_equal(closed, bm._assembled_negative_eigenvalues(sub, omega, 1))


def test_roots_are_zeros_not_poles(ssf):
    """Eqs. (16) and (18) have poles at the blanket string frequencies (NOTES.md)."""
    batch = random_designs(ssf, 200, seed=6)
    for kernel, function, parameters in (
        (bm.flexural_frequencies, bm._flexural_function, bm._flexural_parameters(batch)),
        (bm.torsional_frequencies, bm._torsional_function, bm._torsional_parameters(batch)),
    ):
        omega = kernel(batch, 3)
        for column in omega.T:
            string_phase = parameters["slowness"] * column * parameters["length"] / math.pi
            assert np.all(np.abs(string_phase - np.round(string_phase)) > 1e-9)
            # A zero of the cleared function: it changes sign across the root.
            step = 1e-9 * column
            assert np.all(function(parameters, column - step) * function(parameters, column + step) <= 0)


def test_torsional_mode_next_to_a_blanket_pole_is_not_missed(ssf):
    """Tune F_x so the first blanket string frequency sits just above the first torsional mode."""
    first = scalar.torsional_modes(ssf, count=1)[0].omega
    tensions = []
    for offset in (1e-3, 1e-5, -1e-5, -1e-3):
        # Eq. (15b): sin(kL) = 0 at omega = (pi / L) sqrt(F_x / sigma_sb).
        tensions.append(ssf.blanket.mass_per_area * (first * (1 + offset) * ssf.truss.length / math.pi) ** 2)
    tensions = np.array(tensions)
    batch = DesignBatch.from_case(ssf, {"blanket.tension_x": tensions,
                                        "truss.axial_load": 2 * ssf.blanket.width * tensions})
    omega = bm.torsional_frequencies(batch, 3)
    for index in range(batch.size):
        array = design(ssf, batch, index)
        assert_allclose(omega[index], [m.omega for m in scalar.torsional_modes(array, count=3)], rtol=RTOL)


def test_shadow_equals_the_scalar_path_with_the_sun_varied(ssf):
    rng = np.random.default_rng(7)
    size = 25
    batch = DesignBatch.from_case(ssf, {
        "truss.longeron_spacing": rng.uniform(0.2, 2.0, size),
        "truss.longeron_width": rng.uniform(0.005, 0.03, size),
        "sun.radius": rng.uniform(5e8, 9e8, size),
        "sun.distance": rng.uniform(1.0e11, 2.5e11, size),
    })
    shadow = bm.width_averaged_shadow(batch)
    for index in range(size):
        array = design(ssf, batch, index)
        ratio = array.truss.longeron_spacing / array.truss.longeron_width
        assert_allclose(shadow[index], width_averaged_shadow_factor(ratio, sun=array.sun), rtol=RTOL, atol=1e-14)


def test_shadow_of_identical_designs_is_evaluated_once_and_equal(ssf):
    batch = DesignBatch.from_case(ssf, {"truss.length": np.linspace(20, 40, 5)})
    assert_allclose(bm.width_averaged_shadow(batch), width_averaged_shadow_factor(
        ssf.truss.longeron_spacing / ssf.truss.longeron_width, sun=ssf.sun), rtol=RTOL)


def test_reduction_integrals_against_adaptive_quadrature(ssf):
    """K and M of Eqs. (31b, c) from the scalar mode shapes, integrated by scipy.quad."""
    batch = random_designs(ssf, 6, seed=8)
    reduction = bm.sdof_reduction(batch)
    for index in range(batch.size):
        array = design(ssf, batch, index)
        mode = scalar.flexural_modes(array, count=1)[0]
        length = array.truss.length
        integral = lambda f: quad(f, 0.0, length, epsabs=0, epsrel=1e-13, limit=200)[0]
        beam = lambda k: (lambda x: float(mode.truss_shape(x, k)))
        blanket = lambda k: (lambda x: float(mode.blanket_shape(x, k)))
        load = array.truss.axial_load
        stiffness = (array.truss.flexural_stiffness * integral(lambda x: beam(2)(x) ** 2)
                     - load * integral(lambda x: beam(1)(x) ** 2) + load * integral(lambda x: blanket(1)(x) ** 2))
        mass = (array.truss.mass_per_length * integral(lambda x: beam(0)(x) ** 2)
                + 2 * array.blanket.width * array.blanket.mass_per_area * integral(lambda x: blanket(0)(x) ** 2)
                + array.spreader_bar.mass)
        assert_allclose(reduction.stiffness[index], stiffness, rtol=1e-9)
        assert_allclose(reduction.mass[index], mass, rtol=1e-10)
        assert_allclose(reduction.slope_curvature_integral[index],
                        integral(lambda x: beam(1)(x) * beam(2)(x)), rtol=1e-10)
        assert_allclose(reduction.first_flexural_omega_rad_s[index], mode.omega_rad_s, rtol=RTOL)


def test_reduction_quadrature_is_converged(ssf):
    """The a-priori node counts agree with 48 nodes to rounding (K is a difference of terms)."""
    batch = random_designs(ssf, 500, seed=9)
    omega = bm.flexural_frequencies(batch, 1)[:, 0]
    coarse, fine = bm.sdof_reduction(batch, omega), bm.sdof_reduction(batch, omega, nodes=48)
    delta, epsilon2 = bm._wavenumbers(bm._flexural_parameters(batch), omega)
    orders = bm._quadrature_order(np.maximum(delta, np.sqrt(epsilon2)) * batch["truss.length"])
    assert len(set(orders)) > 1  # the sample exercises several node counts
    for name in ("stiffness", "mass", "slope_curvature_integral", "curvature_integral"):
        assert_allclose(getattr(coarse, name), getattr(fine, name), rtol=1e-11)
    # int N_b' N_b'' dx = N_b'(L)^2 / 2 because N_b'(0) = 0 (Eq. 30).
    for index in range(0, batch.size, 100):
        mode = scalar.flexural_modes(design(ssf, batch, index), count=1)[0]
        assert_allclose(coarse.slope_curvature_integral[index],
                        0.5 * float(mode.truss_shape(batch["truss.length"][index], 1)) ** 2, rtol=1e-11)


def test_flutter_quantities_follow_eqs_36_37(ssf):
    batch = random_designs(ssf, 30, seed=10)
    flutter = bm.flutter_points(batch)
    reduction = flutter.reduction
    # Eq. (35): 2 zeta omega0^3 > C sin(theta_s) int N_b' N_b'' / M  <=>  eta < eta_cr (Eq. 37).
    truss_modulus = batch["truss.flexural_stiffness"] / (4 * batch["truss.longeron_width"] ** 2
                                                         * batch["truss.longeron_spacing"] ** 2 / 4)
    coefficient = (truss_modulus * batch["longeron.thermal_expansion"] * batch["truss.longeron_spacing"]
                   * 4 * batch["truss.longeron_width"] ** 2 * np.cos(batch["truss.cant_angle"]) / 4
                   * batch["longeron.absorptivity"] * (1 - flutter.shadow_factor) * batch["sun.flux"]
                   / (batch["longeron.density"] * batch["longeron.specific_heat"] * batch["truss.longeron_width"]))
    left = 2 * batch["damping_ratio"] * reduction.omega0_rad_s**3
    right = coefficient * np.sin(batch["solar_angle"]) * reduction.slope_curvature_integral / reduction.mass
    assert_allclose(flutter.eta_critical / flutter.eta, left / right, rtol=1e-12)
    assert_allclose(flutter.margin, flutter.eta_critical / flutter.eta, rtol=1e-15)
    np.testing.assert_array_equal(flutter.stable, left > right)


def test_margin_is_infinite_for_non_positive_sun_angle(ssf):
    batch = DesignBatch.from_case(ssf, {"solar_angle": [-0.3, 0.0, 0.3]}, damping_ratio=0.002)
    flutter = bm.flutter_points(batch)
    assert np.isinf(flutter.margin[:2]).all() and np.isfinite(flutter.margin[2])
    assert flutter.stable.all()


def test_against_the_scalar_flutter_path_when_present(ssf):
    """The coupled helper's scalar path (thermovib.coupled) must agree to 1e-10."""
    reduction_module = pytest.importorskip("thermovib.parallel_member.reduction")
    stability = pytest.importorskip("thermovib.parallel_member.stability")
    thermal = pytest.importorskip("thermovib.parallel_member.thermal")
    batch = random_designs(ssf, 8, seed=11)
    flutter = bm.flutter_points(batch)
    for index in range(batch.size):
        array = design(ssf, batch, index)
        assert_allclose(flutter.radiation_temperature[index], thermal.radiation_temperature(array), rtol=RTOL)
        assert_allclose(flutter.thermal_time_constant[index], thermal.thermal_time_constant(array), rtol=RTOL)
        reduction = reduction_module.sdof_reduction(array)
        assert_allclose(flutter.reduction.stiffness[index], reduction.stiffness, rtol=RTOL)
        assert_allclose(flutter.reduction.mass[index], reduction.mass, rtol=RTOL)
        assert_allclose(flutter.reduction.omega0_rad_s[index], reduction.omega0_rad_s, rtol=RTOL)
        point = stability.flutter_point(array, solar_angle=float(batch["solar_angle"][index]),
                                        damping_ratio=float(batch["damping_ratio"][index]))
        assert_allclose([flutter.kappa[index], flutter.eta[index], flutter.eta_critical[index], flutter.margin[index]],
                        [point.kappa, point.eta, point.eta_critical, point.margin], rtol=RTOL)


def test_validate_gives_the_dataclass_messages(ssf):
    bad = {
        "truss.length": -1.0,
        "truss.axial_load": 5e4,
        "longeron.absorptivity": 1.5,
        "truss.cant_angle": 2.0,
        "truss.longeron_spacing": 0.01,
        "sun.radius": 2e11,
    }
    for name, value in bad.items():
        batch = DesignBatch.from_case(ssf, {name: [value]})
        with pytest.raises(InputError) as error:
            ssf.replace(**{name: value})
        assert bm.validate(batch)[0] == str(error.value)
    batch = DesignBatch.from_case(ssf, {"damping_ratio": [0.5, 1.0, np.nan]})
    assert list(bm.validate(batch)) == [None, "damping_ratio = 1: must be in (0, 1)", "damping_ratio = nan: must be finite"]


def test_evaluate_designs_statuses_and_reasons(ssf):
    batch = DesignBatch.from_case(ssf, {
        # valid; above buckling; P above the blanket pull 2 b F_x with a long soft truss: the
        # clamped-free column buckles statically (negative static tip stiffness), refused at input.
        "truss.axial_load": [667.2, 5e4, 667.2],
        "blanket.tension_x": [75.92, 75.92, 45.2],
        "truss.length": [32.92, 32.92, 70.5],
        "truss.flexural_stiffness": [4.821e6, 4.821e6, 6.6e5],
    }, solar_angle=0.5, damping_ratio=0.002)
    result = bm.evaluate_designs(batch, modes=2)
    assert list(result["status"]) == ["ok", "invalid", "invalid"]
    assert result["reason"][0] == ""
    assert "Euler buckling load" in result["reason"][1]
    assert "buckles statically against the blankets' pull" in result["reason"][2]
    # The scalar path refuses the same design with the same message.
    with pytest.raises(InputError) as refused:
        design(ssf, batch, 2)
    assert result["reason"][2] in str(refused.value)
    assert np.isnan(result["flexural_1_hz"][1:]).all() and np.isnan(result["flutter_margin"][1:]).all()
    assert not result["stable"][1:].any()
    for name in bm.output_columns(bm.OUTPUTS, 2):
        assert np.isfinite(result[name][0]) or name == "flutter_margin"


def test_static_tip_stiffness_matches_scalar_and_the_eigenvalue_count(ssf):
    """The batch static stiffness equals SolarArray.static_tip_stiffness, and its sign decides
    whether the Wittrick-Williams count finds a flexural frequency at ~0 (static buckling)."""
    import dataclasses

    from thermovib.structure.modes import flexural_eigenvalue_count

    weak = ssf.replace(**{"blanket.tension_x": 1.0})
    euler = weak.truss.euler_buckling_load
    loads = euler * np.array([0.0, 0.1, 0.24, 0.249, 0.26, 0.5, 0.9])
    batch = DesignBatch.from_case(weak, {"truss.axial_load": loads})
    stiffness = bm.static_tip_stiffness(batch)
    for load, value in zip(loads, stiffness):
        truss = dataclasses.replace(weak.truss, axial_load=float(load))
        # Bypass SolarArray's own check to probe the unstable side with the count.
        array = object.__new__(type(weak))
        for item in dataclasses.fields(weak):
            object.__setattr__(array, item.name, getattr(weak, item.name))
        object.__setattr__(array, "truss", truss)
        assert value == pytest.approx(array.static_tip_stiffness, rel=1e-12)
        assert flexural_eigenvalue_count(array, 1e-6) == (0 if value > 0 else 1)
    assert (stiffness > 0).tolist() == [True, True, True, True, False, False, False]


def test_evaluate_designs_refuses_bad_requests(ssf):
    batch = DesignBatch.from_case(ssf)
    with pytest.raises(InputError, match="solar_angle: needed for the flutter outputs"):
        bm.evaluate_designs(batch, ["eta"])
    with pytest.raises(InputError, match="unknown output"):
        bm.evaluate_designs(batch, ["frequency"])
    with pytest.raises(InputError, match="count = 0"):
        bm.flexural_frequencies(batch, 0)
    with pytest.raises(InputError, match="nodes = 1"):
        bm.sdof_reduction(batch, nodes=1)
    with pytest.raises(InputError, match="unknown parameter"):
        DesignBatch.from_case(ssf, {"truss.lenght": [1.0]})
    with pytest.raises(InputError, match="same length"):
        DesignBatch.from_case(ssf, {"truss.length": [30.0, 31.0], "blanket.width": [4.0, 4.1, 4.2]})


def test_evaluate_designs_of_no_designs(ssf):
    batch = DesignBatch.from_case(ssf, {"truss.length": np.empty(0)}, solar_angle=0.5, damping_ratio=0.01)
    result = bm.evaluate_designs(batch)
    assert all(len(values) == 0 for values in result.values())


def test_pole_regression_case_of_the_scalar_path(ssf):
    """The POLE_CASE of tests/unit/test_modes.py: the search lands exactly on blanket poles."""
    array = ssf.replace(**{
        "truss.length": 18.0, "truss.axial_load": 0.0, "truss.mass_per_length": 10.0,
        "truss.torsional_inertia_per_length": 1.0, "truss.flexural_stiffness": 1e4,
        "truss.torsional_stiffness": 1e3, "blanket.separation": 0.0, "blanket.width": 2.0,
        "blanket.tension_x": 10**1.6875, "blanket.tension_y": 1.0, "blanket.mass_per_area": 1.0,
        "spreader_bar.mass": 1.0, "spreader_bar.inertia": 1.0,
    })
    batch = DesignBatch.from_case(array)
    pole = 4 * math.pi / (array.blanket.wave_slowness * array.truss.length)  # sin(kL) = 0
    assert bm.flexural_eigenvalue_counts(batch, pole)[0] == scalar.flexural_eigenvalue_count(array, pole) == 5
    assert bm.flexural_eigenvalue_counts(batch, pole * (1 - 1e-12))[0] == 5
    assert_allclose(bm.flexural_frequencies(batch, 4)[0], [m.omega for m in scalar.flexural_modes(array, count=4)],
                    rtol=RTOL)


def test_slender_truss_high_modes_match_scalar_path(ssf):
    """The batch Eq. (16) uses the cancellation-free Phi of structure.modes: for the slender truss
    of tests/unit/test_modes.py (eps L = 23 at the 8th mode) the printed form cancels terms of size
    cosh(eps L) and moves the root off the counted eigenvalue."""
    from thermovib.structure.modes import flexural_modes
    from thermovib.sweep.batch import flexural_frequencies

    array = ssf.replace(**{  # SLENDER_CASE of tests/unit/test_modes.py
        "truss.length": 54.0, "truss.axial_load": 0.0, "truss.mass_per_length": 10**1.5,
        "truss.torsional_inertia_per_length": 1.0, "truss.flexural_stiffness": 1e4,
        "truss.torsional_stiffness": 1e4, "blanket.separation": 0.0, "blanket.width": 1.0,
        "blanket.tension_x": 10**2.5, "blanket.tension_y": 1.0, "blanket.mass_per_area": 0.1,
        "spreader_bar.mass": 1.0, "spreader_bar.inertia": 1.0,
    })
    batch_omegas = flexural_frequencies(DesignBatch.from_case(array, {}), count=8)[0]
    scalar_omegas = np.array([mode.omega_rad_s for mode in flexural_modes(array, count=8)])
    np.testing.assert_allclose(batch_omegas, scalar_omegas, rtol=1e-10)
