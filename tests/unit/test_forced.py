"""Forced torsional response (Eqs. 21-23) and frequency response (Fig. 10)."""

import math
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from thermovib import InputError
from thermovib.structure.forced import (
    first_torsional_frequency_hz,
    frequency_response,
    torsional_modal_basis,
    torsional_response,
)
from thermovib.structure.modes import torsional_modes


def closed_form_phasor(array, frequency, x):
    """Theta(x) / theta_0 without modal truncation or damping.

    Theta'' + beta^2 Theta = 0 on the truss with Theta(0) = 1, the blanket pair
    Lambda'' + k^2 Lambda = 0 with Lambda(0) = 1 and Lambda(L) = Theta(L) (Eqs. 7-8, 12, 21), and the
    spreader-bar condition GJ Theta'(L) + F_I Lambda'(L) - I_s Omega^2 Theta(L) = 0 (Eq. 10a).
    """
    truss, blanket = array.truss, array.blanket
    beta = math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * frequency
    k = blanket.wave_slowness * frequency
    length, stiffness, tension = truss.length, truss.torsional_stiffness, blanket.torsional_tension
    inertia = array.spreader_bar.inertia
    # Theta = cos(beta x) + C sin(beta x), Lambda = cos(k x) + D sin(k x); unknowns C, D.
    matrix = np.array(
        [
            [math.sin(beta * length), -math.sin(k * length)],
            [
                stiffness * beta * math.cos(beta * length) - inertia * frequency**2 * math.sin(beta * length),
                tension * k * math.cos(k * length),
            ],
        ]
    )
    rhs = np.array(
        [
            math.cos(k * length) - math.cos(beta * length),
            stiffness * beta * math.sin(beta * length)
            + tension * k * math.sin(k * length)
            + inertia * frequency**2 * math.cos(beta * length),
        ]
    )
    c, _ = np.linalg.solve(matrix, rhs)
    x = np.asarray(x, dtype=float)
    return np.cos(beta * x) + c * np.sin(beta * x)


@pytest.fixture(scope="module")
def first(ssf):
    return 2 * math.pi * first_torsional_frequency_hz(ssf)


@pytest.mark.parametrize("ratio", [0.3, 0.95, 1.05, 1.5, 2.4])
def test_modal_series_matches_closed_form_without_damping(ssf, first, ratio):
    # zeta -> 0 limit; tolerance 1e-8 theta_0 on the series, so agreement to ~1e-7 of the response.
    frequency = ratio * first
    response = torsional_response(
        ssf, amplitude=1.0, frequency_hz=(frequency) / (2 * math.pi), damping_ratio=1e-10, tolerance=1e-8
    )
    x = np.linspace(0.0, ssf.truss.length, 23)
    exact = closed_form_phasor(ssf, frequency, x)
    assert np.max(np.abs(response.phasor(x) - exact)) < 1e-6 * max(1.0, np.max(np.abs(exact)))


def test_tip_elastic_amplification_at_fig11_frequency_matches_closed_form(ssf, first):
    response = torsional_response(
        ssf, amplitude=math.radians(5), frequency_hz=(0.95 * first) / (2 * math.pi), damping_ratio=0.001
    )
    exact = closed_form_phasor(ssf, 0.95 * first, ssf.truss.length) - 1.0
    # zeta = 0.001 changes |theta_E| by O(zeta^2 / (1 - r^2)^2) relative, ~1e-4 at r = 0.95.
    assert_allclose(response.tip_elastic_amplification, exact, rtol=1e-3)


def _damping_bound(basis, frequency, x):
    """Sum over modes of |a_n Gamma_n(x)| Omega^2 2 omega_n Omega / (omega_n^2 - Omega^2)^2: |change| <= zeta * this."""
    detuning = basis.omegas**2 - frequency**2
    terms = np.abs(basis.participation) * frequency**2 * 2 * basis.omegas * frequency / detuning**2
    return np.abs(np.sin(np.outer(x, basis.truss_wavenumbers))) @ terms


@pytest.mark.parametrize("ratio", [0.95, 1.5])
def test_damped_series_approaches_closed_form_with_order_zeta_bound(ssf, first, ratio):
    frequency = ratio * first
    x = np.linspace(0.0, ssf.truss.length, 9)
    exact = closed_form_phasor(ssf, frequency, x)
    zetas = np.array([1e-2, 1e-3, 1e-4])
    errors = []
    for zeta in zetas:
        response = torsional_response(
            ssf, amplitude=1.0, frequency_hz=(frequency) / (2 * math.pi), damping_ratio=zeta, tolerance=1e-8
        )
        error = np.abs(response.phasor(x) - exact)
        bound = zeta * _damping_bound(response.basis, frequency, x) + 1e-6
        assert np.all(error <= bound)
        errors.append(np.max(error))
    slope = np.polyfit(np.log(zetas), np.log(errors), 1)[0]
    assert 0.9 < slope < 1.1


def test_series_converges_and_reports_its_modes(ssf, first):
    coarse = torsional_response(ssf, amplitude=1.0, frequency_hz=(0.95 * first) / (2 * math.pi), tolerance=1e-4)
    fine = torsional_response(ssf, amplitude=1.0, frequency_hz=(0.95 * first) / (2 * math.pi), tolerance=1e-7)
    assert coarse.series_change < 1e-4 and fine.series_change < 1e-7
    assert fine.modes_used > coarse.modes_used > 1
    x = np.linspace(0.0, ssf.truss.length, 17)
    # The accepted basis differs from a basis twice as wide by less than the tolerance.
    assert np.max(np.abs(coarse.phasor(x) - fine.phasor(x))) < 2e-4
    # Every torsional mode below the cut-off is used, blanket-dominated ones included.
    assert fine.modes_used == len(torsional_modes(ssf, below_hz=fine.basis.cutoff_hz))


def test_phase_is_quadrant_correct_and_principal_arctan_flips_the_sign(ssf, first):
    # Below the first resonance the elastic twist follows the base; above it, it opposes it.
    below = torsional_response(ssf, amplitude=1.0, frequency_hz=(0.95 * first) / (2 * math.pi), damping_ratio=0.001)
    above = torsional_response(ssf, amplitude=1.0, frequency_hz=(1.05 * first) / (2 * math.pi), damping_ratio=0.001)
    length = ssf.truss.length
    assert abs(np.angle(below.phasor(length, rotation="elastic"))) < 0.05
    assert abs(abs(np.angle(above.phasor(length, rotation="elastic"))) - math.pi) < 0.05
    # Eq. (23a) with the principal-value arctan of Eq. (23c), evaluated at Omega t = pi/2:
    basis, frequency, zeta = below.basis, below.frequency_rad_s, below.damping_ratio
    principal = np.arctan((frequency**2 - basis.omegas**2) / (2 * zeta * frequency * basis.omegas))
    magnitude = np.abs(basis.omegas**2 - frequency**2 + 2j * zeta * basis.omegas * frequency)
    printed = np.sum(
        basis.participation
        * np.sin(basis.truss_wavenumbers * length)
        * frequency**2
        * np.cos(math.pi / 2 - principal)
        / magnitude
    )
    quadrant = float(below.rotation(length, math.pi / 2 / frequency, rotation="elastic"))
    assert np.sign(printed) == -np.sign(quadrant)
    assert_allclose(-printed, quadrant, rtol=1e-6)


def test_modes_are_orthogonal_with_the_weights_of_eq_22(ssf):
    basis = torsional_modal_basis(ssf, below_hz=0.5)
    modes = torsional_modes(ssf, below_hz=0.5)
    truss, blanket = ssf.truss, ssf.blanket
    length = truss.length

    def inner(m, n):
        truss_part = quad(lambda x: m.truss_shape(x) * n.truss_shape(x), 0, length, epsabs=0, epsrel=1e-12)[0]
        blanket_part = quad(lambda x: m.blanket_shape(x) * n.blanket_shape(x), 0, length, epsabs=0, epsrel=1e-12)[0]
        return (
            truss.torsional_inertia_per_length * truss_part
            + ssf.spreader_bar.inertia * m.truss_shape(length) * n.truss_shape(length)
            + blanket.rotary_inertia_per_length * blanket_part
        )

    gram = np.array([[inner(m, n) for n in modes] for m in modes])
    off_diagonal = gram - np.diag(np.diag(gram))
    assert np.max(np.abs(off_diagonal)) < 1e-8 * np.max(np.abs(np.diag(gram)))
    # Eq. (23b) by quadrature.
    for mode, a_n, norm in zip(modes, basis.participation, np.diag(gram)):
        numerator = (
            truss.torsional_inertia_per_length * quad(mode.truss_shape, 0, length, epsrel=1e-12)[0]
            + ssf.spreader_bar.inertia * mode.truss_shape(length)
            + blanket.rotary_inertia_per_length * quad(mode.blanket_shape, 0, length, epsrel=1e-12)[0]
        )
        assert_allclose(a_n, numerator / norm, rtol=1e-9)


def test_quasi_static_limit_is_the_rigid_rotation(ssf, first):
    response = torsional_response(ssf, amplitude=0.1, frequency_hz=(1e-3 * first) / (2 * math.pi))
    x = np.linspace(0.0, ssf.truss.length, 11)
    assert_allclose(response.phasor(x), 0.1, rtol=1e-5)
    assert response.phasor(0.0, rotation="elastic") == 0


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("amplitude", 0.0, "amplitude = 0 deg: must be > 0"),
        ("amplitude", -0.1, "amplitude = -5.72958 deg: must be > 0"),
        ("frequency_hz", 0.0, "frequency_hz = 0 Hz: must be > 0"),
        ("damping_ratio", 0.0, r"damping_ratio = 0: must be in \(0, 1\)"),
        ("damping_ratio", 1.0, r"damping_ratio = 1: must be in \(0, 1\)"),
        ("damping_ratio", float("nan"), "damping_ratio = nan"),
        ("tolerance", -1e-6, "tolerance = -1e-06: must be > 0"),
    ],
)
def test_bad_response_input_is_refused(ssf, field, value, message):
    arguments = {"amplitude": 0.1, "frequency_hz": 0.08, "damping_ratio": 0.001, "tolerance": 1e-6, field: value}
    with pytest.raises(InputError, match=message):
        torsional_response(ssf, **arguments)


def test_bad_frequency_response_input_is_refused(ssf):
    with pytest.raises(InputError, match=re.escape("frequency_max_hz = 0.5 Hz: must be > frequency_min_hz = 1 Hz")):
        frequency_response(ssf, frequency_min_hz=1.0, frequency_max_hz=0.5)
    with pytest.raises(InputError, match="points = 1"):
        frequency_response(ssf, points=1)
    with pytest.raises(InputError, match=r"damping_ratio = 1.5: must be in \(0, 1\)"):
        frequency_response(ssf, damping_ratio=1.5)


@pytest.fixture(scope="module")
def frf(ssf):
    return frequency_response(ssf, damping_ratio=0.001, points=101)


def test_every_resonance_in_range_is_resolved(ssf, frf):
    modes = torsional_modes(ssf, below_hz=frf.frequencies_hz.max())
    in_range = [m for m in modes if frf.frequencies_hz.min() <= m.frequency_hz]
    assert [p["mode_index"] for p in frf.peaks] == [m.index for m in in_range]
    basis = torsional_modal_basis(ssf, below_hz=50.0)
    for peak in frf.peaks:
        # A true local maximum within a fraction zeta of the natural frequency ...
        assert abs(peak["frequency_hz"] / peak["natural_frequency_hz"] - 1) < frf.damping_ratio
        omega = 2 * math.pi * peak["frequency_hz"]
        nearby = np.abs(
            basis.elastic_phasor(ssf.truss.length, omega * (1 + np.array([-1e-5, 1e-5])), frf.damping_ratio)
        )
        assert np.all(nearby <= peak["amplification"] * (1 + 1e-6))
        # ... above every sampled point (not sampled past).
        assert peak["amplification"] >= np.max(
            frf.tip_amplification[np.abs(frf.frequencies_hz - peak["frequency_hz"]) < 0.05 * peak["frequency_hz"]]
        ) * (1 - 1e-9)
        # Damping-limited height ~ |a_n Gamma_n(L)| / (2 zeta) of the resonant mode alone.
        n = peak["mode_index"] - 1
        single = abs(basis.participation[n] * math.sin(basis.truss_wavenumbers[n] * ssf.truss.length)) / (
            2 * frf.damping_ratio
        )
        assert_allclose(peak["amplification"], single, rtol=0.05)


def test_frequency_response_dict_has_the_documented_keys(frf):
    data = frf.to_dict()
    assert data["damping_ratio"] == 0.001
    assert {"frequency_hz", "tip_amplification", "max_amplification"} <= set(data["points"][0])
    assert {"frequency_hz", "amplification"} <= set(data["peaks"][0])
    assert data["case"]["name"] == "ssf" and "thermovib_version" in data
    frequencies = [p["frequency_hz"] for p in data["points"]]
    assert frequencies == sorted(frequencies)
    assert all(p["max_amplification"] >= p["tip_amplification"] * (1 - 1e-12) for p in data["points"])


def test_plots_return_axes(ssf, first, frf):
    assert frf.plot().ax.get_xlabel() == "excitation frequency [Hz]"
    response = torsional_response(ssf, amplitude=0.1, frequency_hz=(0.95 * first) / (2 * math.pi))
    assert response.plot().ax.get_xlabel() == "x / L"


@pytest.fixture(scope="module")
def matched(ssf):
    """I_x / GJ = sigma_sb / F_x: truss and blankets share one torsional wave speed. Every mode with
    sin(kL) = 0 then has the spreader bar at rest, where Eq. (17b) is 0/0."""
    return ssf.replace(
        **{
            "truss.torsional_inertia_per_length": ssf.truss.torsional_stiffness
            * ssf.blanket.mass_per_area
            / ssf.blanket.tension_x
        }
    )


def test_matched_wave_speeds_give_the_limit_of_eq_17b_not_gamma(matched):
    truss, blanket = matched.truss, matched.blanket
    length = truss.length
    at_rest = [
        mode for mode in torsional_modes(matched, below_hz=0.5) if abs(math.sin(mode.truss_wavenumber * length)) < 1e-8
    ]
    assert len(at_rest) >= 2
    for mode in at_rest:
        # The bar's moment balance (Eq. 10a) with theta(L) = 0: GJ Gamma'(L) + F_I Lambda'(L) = 0,
        # so Lambda = -(GJ / F_I) Gamma, not Gamma (which the 0/0 ratio would give).
        assert_allclose(mode.blanket_amplitude, -truss.torsional_stiffness / blanket.torsional_tension, rtol=1e-10)
        terms = [
            truss.torsional_stiffness * float(mode.truss_shape(length, 1)),
            blanket.torsional_tension * float(mode.blanket_shape(length, 1)),
        ]
        assert abs(sum(terms)) < 1e-10 * max(map(abs, terms))


def test_matched_wave_speeds_modes_are_orthogonal_and_the_response_is_exact(matched):
    modes = torsional_modes(matched, below_hz=0.5)
    truss, blanket, length = matched.truss, matched.blanket, matched.truss.length

    def inner(m, n):
        truss_part = quad(lambda x: m.truss_shape(x) * n.truss_shape(x), 0, length, epsabs=0, epsrel=1e-12)[0]
        blanket_part = quad(lambda x: m.blanket_shape(x) * n.blanket_shape(x), 0, length, epsabs=0, epsrel=1e-12)[0]
        return (
            truss.torsional_inertia_per_length * truss_part
            + matched.spreader_bar.inertia * m.truss_shape(length) * n.truss_shape(length)
            + blanket.rotary_inertia_per_length * blanket_part
        )

    gram = np.array([[inner(m, n) for n in modes] for m in modes])
    assert np.max(np.abs(gram - np.diag(np.diag(gram)))) < 1e-8 * np.max(np.abs(np.diag(gram)))
    # Inside the span the forced response (modal series) equals the untruncated solution.
    first = modes[0].omega_rad_s
    for ratio in (0.6, 1.7):
        response = torsional_response(
            matched, amplitude=1.0, frequency_hz=ratio * first / (2 * math.pi), damping_ratio=1e-10, tolerance=1e-8
        )
        x = np.linspace(0.0, length, 23)
        exact = closed_form_phasor(matched, ratio * first, x)
        assert np.max(np.abs(response.phasor(x) - exact)) < 1e-6 * max(1.0, np.max(np.abs(exact)))
