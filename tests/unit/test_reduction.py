"""Single-degree-of-freedom reduction (Eqs. 30-31): integrals, convergence, admissibility."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from thermovib import flutter_point
from thermovib.errors import InputError
from thermovib.parallel_member.reduction import USER_QUADRATURE_ORDER, sdof_reduction
from thermovib.report.prose import reduction_warning
from thermovib.structure.modes import flexural_modes


@pytest.fixture(scope="module")
def reduction(ssf):
    return sdof_reduction(ssf)


@pytest.fixture(scope="module")
def balanced(ssf):
    """SSF with P = 2 b F_x exactly (spreader-bar equilibrium, Eq. 9a)."""
    return ssf.replace(**{"truss.axial_load": ssf.blanket.total_tension})


def test_quadrature_converges_to_rounding(ssf):
    reference = sdof_reduction(ssf, quadrature_order=96)
    errors = {}
    for order in (6, 8, 12, 16, USER_QUADRATURE_ORDER):
        value = sdof_reduction(ssf, quadrature_order=order)
        errors[order] = max(abs(value.stiffness / reference.stiffness - 1), abs(value.mass / reference.mass - 1))
    # The blanket integrals are closed forms; the truss ones converge to rounding by 8 points, the
    # order the a-priori bound of quadrature_order() picks for SSF (Gauss-Legendre error ~ (2 kappa)^2n).
    assert errors[6] > 1e-14  # still converging at 6 points
    assert errors[8] < 1e-13 and errors[16] < 1e-13 and errors[USER_QUADRATURE_ORDER] < 1e-13
    default = sdof_reduction(ssf)
    assert default.quadrature_order == 0  # int N_b^2 in closed form (Green's identity)
    assert abs(default.stiffness / reference.stiffness - 1) < 1e-13 and abs(default.mass / reference.mass - 1) < 1e-13


def test_integrals_against_adaptive_quadrature(ssf, reduction):
    mode = flexural_modes(ssf, count=1)[0]
    length, truss, blanket = ssf.truss.length, ssf.truss, ssf.blanket
    integral = lambda f: quad(f, 0.0, length, epsabs=0, epsrel=1e-13, limit=200)[0]
    stiffness = (
        truss.flexural_stiffness * integral(lambda x: mode.truss_shape(x, 2) ** 2)
        - truss.axial_load * integral(lambda x: mode.truss_shape(x, 1) ** 2)
        + truss.axial_load * integral(lambda x: mode.blanket_shape(x, 1) ** 2)
    )  # Eq. (31b)
    mass = (
        truss.mass_per_length * integral(lambda x: mode.truss_shape(x) ** 2)
        + 2 * blanket.width * blanket.mass_per_area * integral(lambda x: mode.blanket_shape(x) ** 2)
        + ssf.spreader_bar.mass
    )  # Eq. (31c), N_b(L) = 1
    assert reduction.stiffness == pytest.approx(stiffness, rel=1e-12)
    assert reduction.mass == pytest.approx(mass, rel=1e-12)
    assert reduction.omega0_rad_s == pytest.approx(math.sqrt(stiffness / mass), rel=1e-12)


def test_exact_slope_integrals(reduction):
    # int N' N'' = N'(L)^2 / 2 and int N'' = N'(L) because N_b'(0) = 0.
    assert reduction.slope_curvature_integral == pytest.approx(reduction.tip_slope**2 / 2, rel=1e-13)
    assert reduction.curvature_integral == pytest.approx(reduction.tip_slope, rel=1e-13)
    assert reduction.tip_value == pytest.approx(1.0, rel=1e-14)


def test_omega0_is_exact_when_preload_balances_blankets(balanced):
    # Rayleigh quotient of the exact mode: omega_0 = omega_1 to rounding when P = 2 b F_x.
    reduction = sdof_reduction(balanced)
    assert reduction.omega0_rad_s == pytest.approx(reduction.first_flexural_omega_rad_s, rel=1e-12)


def test_table1_preload_shifts_omega0_by_the_rounding_of_p(ssf, reduction):
    # Only the blanket term P int N_sb'^2 of Eq. (31b) sees P - 2 b F_x (docs/paper-readings.md).
    excess = ssf.truss.axial_load - ssf.blanket.total_tension
    blanket_term = reduction.stiffness_terms[2] / ssf.truss.axial_load
    expected = math.sqrt(1 + excess * blanket_term / (reduction.first_flexural_omega_rad_s**2 * reduction.mass)) - 1
    assert reduction.frequency_error == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("preload", [2000.0, 11_300.0])
def test_a_stated_preload_far_from_the_pull_is_named_as_the_cause(ssf, preload):
    # Eq. (31b) as printed puts P in its blanket term; the modes (Eq. 16) have 2 b F_x at the bar.
    # With 2 b F_x there, the Rayleigh quotient of the exact first mode is its frequency again.
    reduction = sdof_reduction(ssf.replace(**{"truss.axial_load": preload}))
    assert reduction.frequency_error > 0.5  # +64 % and +534 %: not a single-mode approximation error
    assert reduction.blanket_pull_omega0_rad_s == pytest.approx(reduction.first_flexural_omega_rad_s, rel=1e-9)
    warning = reduction_warning(reduction)
    assert "stated preload" in warning and "2 b F_x" in warning and "verdicts may change" in warning
    assert f"{reduction.blanket_pull_omega0_rad_s:.6g} rad/s" in warning
    assert reduction.summary()["blanket_pull_omega0_rad_s"] == reduction.blanket_pull_omega0_rad_s
    # The SSF preset (P = 2 b F_x rounded) keeps Eq. (31b) as printed, with no warning.
    assert reduction_warning(sdof_reduction(ssf)) is None


def test_the_pull_in_the_blanket_term_gives_the_modes_frequency_and_the_flutter_it_hides(ssf):
    # P = 11,300 N stated: Eq. (31b) as printed gives omega_0 6.3 times f_1 and a margin of 84;
    # with 2 b F_x in the blanket term omega_0 is f_1 and the point flutters (margin 0.33).
    array = ssf.replace(**{"truss.axial_load": 11_300.0})
    printed, pulled = (sdof_reduction(array, blanket_force=force) for force in ("printed", "pull"))
    assert pulled.omega0_rad_s == pytest.approx(pulled.first_flexural_omega_rad_s, rel=1e-12)
    assert pulled.omega0_rad_s == pytest.approx(printed.blanket_pull_omega0_rad_s, rel=1e-12)
    assert pulled.blanket_pull_omega0_rad_s == pytest.approx(pulled.omega0_rad_s, rel=1e-12)
    assert pulled.stiffness_terms[2] == pytest.approx(ssf.blanket.total_tension * pulled.blanket_slope_squared)
    assert reduction_warning(pulled) is None and pulled.summary()["blanket_force"] == "pull"
    settings = dict(solar_angle=math.radians(80), damping_ratio=0.0002)
    assert flutter_point(array, reduction=printed, **settings).stable
    point = flutter_point(array, reduction=pulled, **settings)
    assert not point.stable and point.margin == pytest.approx(0.3306, abs=1e-4)
    assert point.to_dict()["blanket_force"] == "pull"
    # In equilibrium the two are the same computation.
    balanced = ssf.replace(preload="equilibrium")
    assert sdof_reduction(balanced, blanket_force="pull").stiffness == sdof_reduction(balanced).stiffness
    with pytest.raises(InputError, match="blanket_force = 'P': must be one of 'printed', 'pull'"):
        sdof_reduction(ssf, blanket_force="P")


def test_no_preload_has_a_blanket_pull_omega0(ssf):
    # P = 0: Eq. (31b)'s blanket term vanishes as printed; with the pull it is the exact frequency.
    reduction = sdof_reduction(ssf.replace(**{"truss.axial_load": 0.0}))
    assert reduction.stiffness_terms[2] == 0.0 and reduction.blanket_slope_squared > 0
    assert reduction.blanket_pull_omega0_rad_s == pytest.approx(reduction.first_flexural_omega_rad_s, rel=1e-9)
    assert reduction.summary()["blanket_pull_omega0_rad_s"] == reduction.blanket_pull_omega0_rad_s


def _polynomial_shapes(length):
    """Static cantilever tip-load shape for the truss, a straight line for the blanket."""

    def truss_shape(x, derivative=0):
        xi = np.asarray(x) / length
        return [(3 * xi**2 - xi**3) / 2, (6 * xi - 3 * xi**2) / (2 * length), (6 - 6 * xi) / (2 * length**2)][
            derivative
        ]

    def blanket_shape(x, derivative=0):
        xi = np.asarray(x) / length
        return [xi, np.full_like(xi, 1.0 / length)][derivative]

    return truss_shape, blanket_shape


def test_user_shapes_closed_form_and_rayleigh_bound(ssf, balanced):
    length, truss, blanket = ssf.truss.length, ssf.truss, ssf.blanket
    user = sdof_reduction(ssf, _polynomial_shapes(length))
    stiffness = (
        3 * truss.flexural_stiffness / length**3 - 6 * truss.axial_load / (5 * length) + truss.axial_load / length
    )
    mass = (
        33 * truss.mass_per_length * length / 140
        + 2 * blanket.width * blanket.mass_per_area * length / 3
        + ssf.spreader_bar.mass
    )
    assert user.stiffness == pytest.approx(stiffness, rel=1e-12)
    assert user.mass == pytest.approx(mass, rel=1e-12)
    assert user.shape_name == "user"
    # Rayleigh quotient of an admissible shape bounds omega_1 from above (P = 2 b F_x).
    bound = sdof_reduction(balanced, _polynomial_shapes(length))
    assert bound.omega0_rad_s > bound.first_flexural_omega_rad_s


def test_mode_object_as_shape_matches_default(ssf, reduction):
    mode = flexural_modes(ssf, count=1)[0]
    assert sdof_reduction(ssf, mode).stiffness == pytest.approx(reduction.stiffness, rel=1e-14)


@pytest.mark.parametrize(
    "broken, message",
    [
        (
            lambda t, b, L: (lambda x, d=0: t(x, d) + (0.01 if d == 0 else 0.0) * (1 - np.asarray(x) / L), b),
            r"N_b\(0\)",
        ),
        (lambda t, b, L: (lambda x, d=0: t(x, d) * 1.5, b), r"N_b\(L\) = 1.5"),
        (lambda t, b, L: (t, lambda x, d=0: b(x, d) * 0.5), r"N_sb\(L\) - N_b\(L\)"),
        (
            lambda t, b, L: (t, lambda x, d=0: b(x, d) + (0.1 if d == 0 else 0.0) * (1 - np.asarray(x) / L)),
            r"N_sb\(0\)",
        ),
    ],
)
def test_inadmissible_shapes_are_refused(ssf, broken, message):
    length = ssf.truss.length
    truss_shape, blanket_shape = _polynomial_shapes(length)
    with pytest.raises(InputError, match=message):
        sdof_reduction(ssf, broken(truss_shape, blanket_shape, length))


def test_nonzero_base_slope_is_refused(ssf):
    length = ssf.truss.length

    def tilted(x, derivative=0):  # N(0) = 0, N(L) = 1, but N'(0) = 1/L
        xi = np.asarray(x) / length
        return [xi, np.full_like(xi, 1 / length), np.zeros_like(xi)][derivative]

    with pytest.raises(InputError, match=r"N_b'\(0\)"):
        sdof_reduction(ssf, (tilted, tilted))


@pytest.mark.parametrize("shape", ["phi", (len,), 3.0])
def test_malformed_shape_argument(ssf, shape):
    with pytest.raises(InputError, match="shape"):
        sdof_reduction(ssf, shape)


@pytest.mark.parametrize("order", [0, 3, 2.5, True])
def test_quadrature_order_validated(ssf, order):
    with pytest.raises(InputError, match="quadrature_order"):
        sdof_reduction(ssf, quadrature_order=order)


def test_to_dict(reduction):
    data = reduction.to_dict()
    assert {"stiffness_n_per_m", "mass_kg", "omega0_rad_s", "first_flexural_hz", "thermovib_version", "case"} <= set(
        data
    )
    assert data["stiffness_n_per_m"] == reduction.stiffness
    assert sum(data["mass_terms_kg"]) == pytest.approx(reduction.mass, rel=1e-14)


def test_the_preload_is_named_as_the_cause_only_where_it_is_one(ssf):
    # With user shapes the single-mode error is the shapes': 2 b F_x in the blanket term does not
    # bring omega_0 to f_1, so the warning gives no such remedy; under "pull" it never does.
    array = ssf.replace(**{"truss.axial_load": 11_300.0})
    for force in ("printed", "pull"):
        user = sdof_reduction(array, _polynomial_shapes(array.truss.length), blanket_force=force)
        warning = reduction_warning(user)
        assert warning is not None and "stated preload" not in warning
    pulled = sdof_reduction(array, _polynomial_shapes(array.truss.length), blanket_force="pull")
    assert (
        pulled.term_names[2] == "2 b F_x int N_sb'^2" and list(pulled.to_table().rows())[2][0] == pulled.term_names[2]
    )
    # A caller with the option names it; one without says it uses Eq. (31b) as printed.
    printed = sdof_reduction(array)
    assert "--blanket-force pull puts 2 b F_x there" in reduction_warning(printed, pull_option="--blanket-force pull")
    bare = reduction_warning(printed)
    assert "--blanket-force" not in bare and "this command uses Eq. (31b) as printed" in bare
