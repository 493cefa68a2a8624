"""The array kernels on many designs: reduction, flutter groups, validation, statuses (evaluate_designs).

The analyses of one array are batches of one of the same kernels, so these tests check the
kernels against independent computations (adaptive quadrature, the closed forms of Eqs. 35-37,
the dataclass checks), not against a second implementation.
"""

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from thermovib.designs import DesignBatch
from thermovib.errors import InputError
from thermovib.evaluation import OUTPUTS, evaluate_designs, output_columns
from thermovib.parallel_member.reduction import quadrature_order, reductions, sdof_reduction
from thermovib.parallel_member.stability import flutter_groups
from thermovib.structure import compiled
from thermovib.structure.equations import (
    FlexuralParameters,
    TorsionalParameters,
    beam_wavenumbers,
    flexural_equation,
    torsional_equation,
)
from thermovib.structure.modes import (
    flexural_eigenvalue_count,
    flexural_frequencies_hz,
    flexural_modes,
    torsional_frequencies_hz,
    torsional_modes,
)


def random_designs(ssf, size, seed, *, equilibrium=True):
    """Designs spread widely around SSF; P = 2 b F_x (equilibrium) unless told otherwise; valid ones only."""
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
    batch = DesignBatch.from_case(
        ssf,
        varied,
        solar_angle=math.radians(30.0),
        damping_ratio=0.002,
        preload="equilibrium" if equilibrium else "stated",
    )
    return batch.take(np.flatnonzero(~batch.verdicts().invalid))


def test_reduction_integrals_against_adaptive_quadrature(ssf):
    """K and M of Eqs. (31b, c) from the mode shapes, integrated by scipy.quad."""
    batch = random_designs(ssf, 6, seed=8)
    reduction = reductions(batch)
    for index in range(batch.size):
        array = batch.array(index, ssf)
        mode = flexural_modes(array, count=1)[0]
        length = array.truss.length

        def integral(function):
            return quad(function, 0.0, length, epsabs=0, epsrel=1e-13, limit=200)[0]

        def beam(k):
            return lambda x: float(mode.truss_shape(x, k))

        def blanket(k):
            return lambda x: float(mode.blanket_shape(x, k))

        load = array.truss.axial_load
        stiffness = (
            array.truss.flexural_stiffness * integral(lambda x: beam(2)(x) ** 2)
            - load * integral(lambda x: beam(1)(x) ** 2)
            + load * integral(lambda x: blanket(1)(x) ** 2)
        )
        mass = (
            array.truss.mass_per_length * integral(lambda x: beam(0)(x) ** 2)
            + 2 * array.blanket.width * array.blanket.mass_per_area * integral(lambda x: blanket(0)(x) ** 2)
            + array.spreader_bar.mass
        )
        assert_allclose(reduction.stiffness[index], stiffness, rtol=1e-9)
        assert_allclose(reduction.mass[index], mass, rtol=1e-10)
        assert_allclose(
            reduction.slope_curvature_integral[index], integral(lambda x: beam(1)(x) * beam(2)(x)), rtol=1e-10
        )
        assert reduction.first_flexural_omega_rad_s[index] == mode.omega_rad_s


def test_reduction_quadrature_is_converged(ssf):
    """The a-priori node counts agree with 48 nodes to rounding (K is a difference of terms)."""
    batch = random_designs(ssf, 500, seed=9)
    omega = 2 * math.pi * flexural_frequencies_hz(batch, 1)[:, 0]
    coarse, fine = reductions(batch, omega), reductions(batch, omega, nodes=48)
    delta, epsilon2 = beam_wavenumbers(FlexuralParameters.of(batch), omega)
    orders = quadrature_order(np.maximum(delta, np.sqrt(epsilon2)) * batch["truss.length"])
    assert len(set(orders)) > 1  # the sample exercises several node counts
    for name in ("stiffness", "mass", "slope_curvature_integral", "curvature_integral"):
        assert_allclose(getattr(coarse, name), getattr(fine, name), rtol=1e-11)
    # int N_b' N_b'' dx = N_b'(L)^2 / 2 because N_b'(0) = 0 (Eq. 30).
    assert_allclose(coarse.slope_curvature_integral, 0.5 * coarse.integrals.tip_slope**2, rtol=1e-11)


def test_flutter_groups_follow_eqs_35_37(ssf):
    batch = random_designs(ssf, 30, seed=10)
    reduction = reductions(batch)
    groups = flutter_groups(batch, reduction)
    # Eq. (35): 2 zeta omega0^3 > C sin(theta_s) int N_b' N_b'' / M  <=>  eta < eta_cr (Eq. 37), with
    # C = E alpha_T D A cos(gamma) / 4 * alpha (1 - SHAD) q_s / (rho c d) (Eq. 32c).
    area = 4 * batch["truss.longeron_width"] ** 2
    modulus = batch["truss.flexural_stiffness"] / (area * batch["truss.longeron_spacing"] ** 2 / 4)
    coefficient = (
        modulus
        * batch["longeron.thermal_expansion"]
        * batch["truss.longeron_spacing"]
        * area
        * np.cos(batch["truss.cant_angle"])
        / 4
        * batch["longeron.absorptivity"]
        * (1 - groups.shadow_factor)
        * batch["sun.flux"]
        / (batch["longeron.density"] * batch["longeron.specific_heat"] * batch["truss.longeron_width"])
    )
    left = 2 * batch["damping_ratio"] * reduction.omega0_rad_s**3
    right = coefficient * np.sin(batch["solar_angle"]) * reduction.slope_curvature_integral / reduction.mass
    assert_allclose(groups.eta_critical / groups.eta, left / right, rtol=1e-12)
    assert_allclose(groups.constant, right, rtol=1e-12)
    assert_allclose(groups.margin, groups.eta_critical / groups.eta, rtol=1e-15)
    np.testing.assert_array_equal(groups.stable, left > right)


def test_margin_is_infinite_for_non_positive_sun_angle(ssf):
    batch = DesignBatch.from_case(ssf, {"solar_angle": [-0.3, 0.0, 0.3]}, damping_ratio=0.002)
    groups = flutter_groups(batch, reductions(batch))
    assert np.isinf(groups.margin[:2]).all() and np.isfinite(groups.margin[2])
    assert groups.stable.all()


def test_omega0_error_is_the_single_array_reductions(ssf):
    # The 240 m truss of Fig. 12 with a soft truss and a slack blanket: the single-mode omega_0
    # is far off the exact frequency (the flutter command warns of +46 %).
    lengths = np.array([25.0, 32.92, 240.0])
    variant = {"truss.flexural_stiffness": 8e6, "blanket.tension_x": 60.0}
    batch = DesignBatch.from_case(
        ssf.replace(**variant), {"truss.length": lengths, "solar_angle": math.radians(80.0), "damping_ratio": 0.002}
    )
    got = evaluate_designs(batch, ["omega0_error"])["omega0_error"]
    expected = [
        sdof_reduction(ssf.replace(**variant, **{"truss.length": length})).frequency_error for length in lengths
    ]
    assert_allclose(got, expected, rtol=1e-9)
    assert got[-1] == pytest.approx(0.464, abs=1e-3)


def test_verdicts_give_the_dataclass_messages(ssf):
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
        verdicts = batch.verdicts()
        assert verdicts.reason[0] == str(error.value)
        assert verdicts.field[0] == error.value.field
    batch = DesignBatch.from_case(ssf, {"damping_ratio": [0.5, 1.0, np.nan]})
    assert list(batch.verdicts().reason) == [
        None,
        "damping_ratio = 1: must be in (0, 1)",
        "damping_ratio = nan: must be finite",
    ]


def test_a_design_with_several_faults_gets_the_reason_a_single_array_raises_first(ssf):
    batch = DesignBatch.from_case(ssf, {"longeron.emissivity": [2.0], "truss.axial_load": [5e4]})
    with pytest.raises(InputError) as error:
        ssf.replace(**{"longeron.emissivity": 2.0, "truss.axial_load": 5e4})
    assert batch.verdicts().reason[0] == str(error.value)


def test_evaluate_designs_statuses_and_reasons(ssf):
    batch = DesignBatch.from_case(
        ssf,
        {
            # valid; above buckling; P above the blanket pull 2 b F_x with a long soft truss: the
            # clamped-free column buckles statically (negative static tip stiffness), refused at input.
            "truss.axial_load": [667.2, 5e4, 667.2],
            "blanket.tension_x": [75.92, 75.92, 45.2],
            "truss.length": [32.92, 32.92, 70.5],
            "truss.flexural_stiffness": [4.821e6, 4.821e6, 6.6e5],
        },
        solar_angle=0.5,
        damping_ratio=0.002,
    )
    result = evaluate_designs(batch, modes=2)
    assert list(result["status"]) == ["ok", "invalid", "invalid"]
    assert result["reason"][0] == ""
    assert "Euler buckling load" in result["reason"][1]
    assert "buckles statically against the blankets' pull" in result["reason"][2]
    with pytest.raises(InputError) as refused:  # a single array is refused with the same message
        batch.array(2, ssf)
    assert result["reason"][2] == str(refused.value)
    assert np.isnan(result["flexural_1_hz"][1:]).all() and np.isnan(result["margin"][1:]).all()
    assert not result["stable"][1:].any()
    for name in output_columns(OUTPUTS, 2):
        assert np.isfinite(result[name][0]) or name == "margin"


def test_static_tip_stiffness_sign_decides_the_count_at_zero_frequency(ssf):
    """The static stiffness of the relation check and the Wittrick-Williams count agree on
    whether a flexural frequency sits at ~0 (static buckling)."""
    weak = ssf.replace(**{"blanket.tension_x": 1.0})
    euler = weak.truss.euler_buckling_load
    loads = euler * np.array([0.0, 0.1, 0.24, 0.249, 0.26, 0.5, 0.9])
    stiffness = []
    for load in loads:
        truss = dataclasses.replace(weak.truss, axial_load=float(load))
        # Bypass SolarArray's own check to probe the unstable side with the count.
        array = object.__new__(type(weak))
        for item in dataclasses.fields(weak):
            object.__setattr__(array, item.name, getattr(weak, item.name))
        object.__setattr__(array, "truss", truss)
        stiffness.append(array.static_tip_stiffness)
        assert flexural_eigenvalue_count(array, 1e-6) == (0 if stiffness[-1] > 0 else 1)
    assert [value > 0 for value in stiffness] == [True, True, True, True, False, False, False]


def test_evaluate_designs_refuses_bad_requests(ssf):
    batch = DesignBatch.from_case(ssf)
    with pytest.raises(InputError, match="solar_angle: needed for the flutter outputs"):
        evaluate_designs(batch, ["eta"])
    with pytest.raises(InputError, match="unknown output"):
        evaluate_designs(batch, ["frequency"])
    with pytest.raises(InputError, match="count = 0"):
        flexural_frequencies_hz(batch, 0)
    with pytest.raises(InputError, match="quadrature_order = 1"):
        reductions(batch, nodes=1)
    with pytest.raises(InputError, match="unknown parameter"):
        DesignBatch.from_case(ssf, {"truss.lenght": [1.0]})
    with pytest.raises(InputError, match="same length"):
        DesignBatch.from_case(ssf, {"truss.length": [30.0, 31.0], "blanket.width": [4.0, 4.1, 4.2]})
    with pytest.raises(InputError, match="cannot be varied with preload = 'equilibrium'"):
        DesignBatch.from_case(ssf, {"truss.axial_load": [600.0]}, preload="equilibrium")


def test_evaluate_designs_of_no_designs(ssf):
    batch = DesignBatch.from_case(ssf, {"truss.length": np.empty(0)}, solar_angle=0.5, damping_ratio=0.01)
    result = evaluate_designs(batch)
    assert all(len(values) == 0 for values in result.values())


def test_roots_are_zeros_not_poles(ssf):
    """Eqs. (16) and (18) have poles at the blanket string frequencies."""
    batch = random_designs(ssf, 200, seed=6)
    for frequencies, function, parameters in (
        (flexural_frequencies_hz, flexural_equation, FlexuralParameters.of(batch)),
        (torsional_frequencies_hz, torsional_equation, TorsionalParameters.of(batch)),
    ):
        omega = 2 * math.pi * frequencies(batch, 3)
        for column in omega.T:
            string_phase = parameters.slowness * column * parameters.length / math.pi
            assert np.all(np.abs(string_phase - np.round(string_phase)) > 1e-9)
            # A zero of the cleared function: it changes sign across the root.
            step = 1e-9 * column
            assert np.all(function(parameters, column - step) * function(parameters, column + step) <= 0)


def test_torsional_mode_next_to_a_blanket_pole_is_not_missed(ssf):
    """Tune F_x so the first blanket string frequency sits just above or below the first torsional mode."""
    first = torsional_modes(ssf, count=1)[0].omega_rad_s
    # Eq. (15b): sin(kL) = 0 at omega = (pi / L) sqrt(F_x / sigma_sb).
    tensions = np.array(
        [
            ssf.blanket.mass_per_area * (first * (1 + offset) * ssf.truss.length / math.pi) ** 2
            for offset in (1e-3, 1e-5, -1e-5, -1e-3)
        ]
    )
    batch = DesignBatch.from_case(ssf, {"blanket.tension_x": tensions}, preload="equilibrium")
    omega = 2 * math.pi * torsional_frequencies_hz(batch, 3)
    for index in range(batch.size):
        expected = [mode.omega_rad_s for mode in torsional_modes(batch.array(index, ssf), count=3)]
        assert_allclose(omega[index], expected, rtol=1e-12)
        assert np.all(np.diff(omega[index]) > 0)


def test_from_case_columns_are_the_base_values_and_the_varied_arrays(ssf, monkeypatch):
    monkeypatch.setattr(compiled, "ENABLED", False)  # the same kernels for the whole batch and its parts
    lengths = np.array([20.0, 30.0, 40.0])
    batch = DesignBatch.from_case(ssf, {"truss.length": lengths, "solar_angle": [0.1, 0.2, 0.3]}, damping_ratio=0.01)
    base = ssf.values()
    assert list(batch.values)[: len(base)] == list(base)  # the base's order, then the new names
    assert list(batch.values)[len(base) :] == ["damping_ratio", "solar_angle"]
    for name, value in base.items():
        expected = lengths if name == "truss.length" else np.full(3, value)
        assert np.array_equal(batch[name], expected), name
    assert np.array_equal(batch["damping_ratio"], np.full(3, 0.01))
    assert all(column.flags.writeable and column.shape == (3,) for column in batch.values.values())
    # With equal-sized passes, a batch larger than one pass gives the same outputs as its designs one by one.
    many = DesignBatch.from_case(ssf, {"truss.length": np.linspace(20.0, 45.0, 9000)})
    whole = evaluate_designs(many, ["flexural_hz", "torsional_hz"])
    parts = [
        evaluate_designs(many.take(slice(start, start + 1000)), ["flexural_hz", "torsional_hz"])
        for start in range(0, 9000, 1000)
    ]
    for name in ("flexural_1_hz", "torsional_1_hz"):
        assert np.array_equal(whole[name], np.concatenate([part[name] for part in parts]))
