"""Forced torsional response to a harmonic base rotation (Eqs. 21-23) and its frequency response (Fig. 10).

The base of the array turns as theta(0, t) = theta_0 sin(Omega t) (Eq. 21). The steady state is
the rigid (quasi-static) rotation theta_0 sin(Omega t) plus a modal series over the torsional
modes of Eq. (17) with the mass weighting of Eq. (22) and the participation factors of Eq. (23b):

    theta(x, t) = theta_0 sin(Omega t)
                  + theta_0 sum_n a_n Gamma_n(x) Omega^2 sin(Omega t - chi_n) / |omega_n^2 - Omega^2 + 2 i zeta omega_n Omega|

with chi_n = atan2(2 zeta omega_n Omega, omega_n^2 - Omega^2) in [0, pi]. Eq. (23a) writes the
same term as cos(Omega t - phi_n) with phi_n = chi_n + pi/2; the principal-value arctan of
Eq. (23c) gives phi_n - pi below resonance, which flips the sign of the elastic term
(``docs/paper-readings.md``). Here the response is held as a complex phasor Theta(x),
theta(x, t) = Im[Theta(x) exp(i Omega t)], so every section moves as A(x) sin(Omega t + psi(x))
with A = |Theta| and psi = arg Theta, the form the shadow tracking of
:mod:`thermovib.geometry.cross_shadow` needs for exact crossing times.

The series runs over *every* torsional mode below a cut-off (including the blanket-dominated
modes next to the blanket string frequencies); the cut-off is doubled until the response
changes by less than a tolerance, and the number of modes used is reported.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal

import numpy as np
from numpy.polynomial import chebyshev
from scipy.special import jv
from threadpoolctl import threadpool_limits

from thermovib import validation
from thermovib.config import SolarArray, degrees
from thermovib.designs import check_parameter
from thermovib.errors import ConvergenceError, InputError
from thermovib.plotting import forced as forced_plots
from thermovib.results import Result, Table
from thermovib.structure.equations import (
    TorsionalParameters,
    sincos,
    sine_integral,
    sine_squared_means,
    torsional_blanket_amplitude,
)
from thermovib.structure.modes import modes_at_least, natural_frequencies_below, torsional_modes

Rotation = Literal["total", "elastic"]
ROTATIONS = ("total", "elastic")
"""Which rotation a section is tracked by: in inertial space, or relative to the base."""

_MAX_DOUBLINGS = 12
_CHECK_SECTIONS = 65
_BLOCK_TERMS = 1 << 20
"""Frequency x mode terms held at once (8 MiB per float array): memory does not grow with the grid."""

MAX_SERIES_MODES = 20_000
"""Most torsional modes the series of Eq. (23a) may need (a range that needs more is refused)."""
MAX_TERMS = 2e9
"""Most frequency x mode terms one frequency response may evaluate (points times modes)."""
PROGRESS_TERMS = 2e8
"""Work (frequency x mode terms) above which a frequency response reports its progress."""

Progress = Callable[[str], None]


def _positive(name: str, value: Any, unit: str = "") -> float:
    return validation.checked(value, name, "positive", unit)


def check_rotation(rotation: str) -> str:
    """Return ``rotation`` if it is "total" or "elastic"."""
    if rotation not in ROTATIONS:
        raise InputError(
            f"rotation = {rotation!r}: must be one of {', '.join(ROTATIONS)}", field="rotation", value=rotation
        )
    return rotation


# --------------------------------------------------------------------------------------------
# Modal quantities of Eqs. (22)-(23b)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TorsionalModalBasis:
    """The torsional modes used by the series of Eq. (23a), with their Eq. (23b) factors.

    Attributes
    ----------
    omegas : numpy.ndarray
        Natural circular frequencies omega_n [rad/s].
    truss_wavenumbers : numpy.ndarray
        beta_n = sqrt(I_x / GJ) omega_n [1/m]; Gamma_n(x) = sin(beta_n x).
    participation : numpy.ndarray
        a_n of Eq. (23b) [-].
    length : float
        Truss length L [m].
    cutoff_hz : float
        Every torsional mode below this frequency is included [Hz].
    """

    omegas: np.ndarray
    truss_wavenumbers: np.ndarray
    participation: np.ndarray
    length: float
    cutoff_hz: float

    def __len__(self) -> int:
        return len(self.omegas)

    def modal_gains(self, frequency, damping_ratio: float) -> np.ndarray:
        """a_n Omega^2 / (omega_n^2 - Omega^2 + 2 i zeta omega_n Omega), shape (..., n) [-]."""
        frequency = np.asarray(frequency, dtype=float)[..., None]
        omegas = self.omegas
        return self.participation * frequency**2 / (omegas**2 - frequency**2 + 2j * damping_ratio * omegas * frequency)

    def elastic_phasor(self, x, frequency, damping_ratio: float, derivative: int = 0) -> np.ndarray:
        """Theta_E^(derivative)(x) / theta_0 for excitation ``frequency`` [rad/s]; shape broadcast(frequency, x)."""
        gains = self.modal_gains(frequency, damping_ratio)
        if gains.ndim == 1:  # one frequency: a matrix-vector product over the modes
            return self.combine(x, gains, derivative)
        return np.sum(gains * self.mode_shapes(x, derivative), axis=-1)

    def mode_shapes(self, x, derivative: int = 0) -> np.ndarray:
        """Gamma_n^(derivative)(x) = d^k/dx^k sin(beta_n x) at ``x`` [m], shape (..., n) [m^-derivative]."""
        x = np.asarray(x, dtype=float)[..., None]
        beta = self.truss_wavenumbers
        shape = np.sin(beta * x) if derivative % 2 == 0 else np.cos(beta * x)
        if derivative:
            shape *= beta**derivative
        if derivative % 4 in (2, 3):
            shape = -shape
        return shape

    def combine(self, x, gains: np.ndarray, derivative: int = 0) -> np.ndarray:
        """sum_n gains_n Gamma_n^(derivative)(x) for complex modal ``gains`` of shape (n,); shape of ``x``.

        One real matrix product with the gains as (n, 2) columns (real, imaginary), read back as
        complex numbers: no complex copy of the (..., n) shape array.
        """
        shapes = self.mode_shapes(x, derivative)
        parts = shapes @ np.stack((gains.real, gains.imag), axis=-1)
        return parts[..., 0] + 1j * parts[..., 1]

    def elastic_phasor_grid(self, x, frequencies, damping_ratio: float) -> np.ndarray:
        """Theta_E(x) / theta_0 on the grid frequencies x sections, shape (len(frequencies), len(x)).

        The same sum as :meth:`elastic_phasor`, done block by block of frequencies as matrix
        products, without forming the (frequencies, sections, modes) array.
        """
        frequencies = np.atleast_1d(np.asarray(frequencies, dtype=float))
        shapes = np.sin(np.outer(np.atleast_1d(np.asarray(x, dtype=float)), self.truss_wavenumbers))
        out = np.empty((frequencies.size, shapes.shape[0]), dtype=complex)
        for block in _blocks(frequencies.size, len(self)):
            out[block] = _phasors(self, frequencies[block], damping_ratio, shapes)
        return out

    def modes(self, start: int, stop: int | None = None) -> TorsionalModalBasis:
        """The basis of modes start .. stop - 1 only (same cut-off)."""
        return self.select(slice(start, stop))

    def select(self, part) -> TorsionalModalBasis:
        """The basis of the modes ``part`` (a slice, mask or index array) only (same cut-off)."""
        return TorsionalModalBasis(
            self.omegas[part], self.truss_wavenumbers[part], self.participation[part], self.length, self.cutoff_hz
        )


def _blocks(size: int, modes: int):
    step = max(1, _BLOCK_TERMS // max(modes, 1))
    return (slice(start, min(start + step, size)) for start in range(0, size, step))


def _gain_parts(basis: TorsionalModalBasis, frequencies: np.ndarray, damping_ratio: float):
    """Real and imaginary parts of the modal gains a_n Omega^2 / (omega_n^2 - Omega^2 + 2 i zeta omega_n Omega)."""
    squared = frequencies[:, None] ** 2
    detuning = basis.omegas**2 - squared
    loss = (2.0 * damping_ratio * basis.omegas) * frequencies[:, None]
    scale = basis.participation * squared / (detuning * detuning + loss * loss)
    return scale * detuning, -(scale * loss)


def _phasors(basis: TorsionalModalBasis, frequencies: np.ndarray, damping_ratio: float, shapes: np.ndarray):
    """Theta_E / theta_0 at the sections of ``shapes`` (sin(beta_n x_j), sections x modes), one row per frequency."""
    real, imaginary = _gain_parts(basis, frequencies, damping_ratio)
    return real @ shapes.T + 1j * (imaginary @ shapes.T)


class _FarModes:
    """The series over modes far above the excitation, summed as a power series in Omega.

    With u_n = Omega / omega_n the gain of mode n is a_n u_n^2 / (1 - u_n^2 + 2 i zeta u_n)
    = a_n sum_k q_k u_n^(k+2), q_0 = 1, q_1 = -2 i zeta, q_k = q_(k-2) - 2 i zeta q_(k-1): the
    denominator's roots i zeta +- sqrt(1 - zeta^2) lie on |u| = 1. So at the sections x_j

        Theta_far(Omega, x_j) = sum_k (Omega / omega_ref)^(k+2) q_k sum_n a_n (omega_ref / omega_n)^(k+2) sin(beta_n x_j),

    omega_ref the lowest of these modes: one (modes x terms) product once, then (frequencies x
    terms) per frequency instead of (frequencies x modes). For u <= u_max the coefficients obey
    the Cauchy bound |q_k| <= rho^(-k) / (1 - rho)^2 on |u| = rho = (1 + u_max) / 2, and the
    number of terms K makes the neglected part below 1e-17 of sum |a_n| u_n^2.
    """

    def __init__(self, basis: TorsionalModalBasis, x: np.ndarray, damping_ratio: float, u_max: float) -> None:
        self.reference = float(basis.omegas.min())
        rho = 0.5 * (1.0 + u_max)
        ratio = u_max / rho
        terms = math.ceil(math.log(_SERIES_TAIL * (1.0 - rho) ** 2 * (1.0 - ratio)) / math.log(ratio))
        q = np.empty(terms, dtype=complex)
        q[0] = 1.0
        if terms > 1:
            q[1] = -2j * damping_ratio
        for k in range(2, terms):
            q[k] = q[k - 2] - 2j * damping_ratio * q[k - 1]
        self.exponents = np.arange(terms) + 2.0
        with np.errstate(under="ignore"):
            powers = (self.reference / basis.omegas)[None, :] ** self.exponents[:, None]
        shapes = np.sin(np.outer(x, basis.truss_wavenumbers))
        self.weights = q[:, None] * ((powers * basis.participation) @ shapes.T)

    def __call__(self, frequencies: np.ndarray) -> np.ndarray:
        """Theta_far / theta_0 at the sections, one row per frequency [rad/s]."""
        with np.errstate(under="ignore"):
            return ((frequencies / self.reference)[:, None] ** self.exponents) @ self.weights


_FAR = 4.0
"""Modes at or above this multiple of the highest excitation frequency are summed by :class:`_FarModes`."""


class _SectionSum:
    """Theta_E / theta_0 at fixed sections for frequencies up to ``frequency_max`` [rad/s], block by block.

    Modes below 4 frequency_max are summed directly (their gains for a block of frequencies at a
    time), those above as the power series of :class:`_FarModes`.
    """

    def __init__(self, basis: TorsionalModalBasis, x: np.ndarray, damping_ratio: float, frequency_max: float) -> None:
        far = basis.omegas >= _FAR * frequency_max
        self.far = None
        if np.count_nonzero(far) > 4 * _CHECK_SECTIONS:
            self.far = _FarModes(basis.select(far), x, damping_ratio, 1.0 / _FAR)
            basis = basis.select(~far)
        self.near = basis
        self.damping_ratio = damping_ratio
        self.shapes = np.sin(np.outer(x, basis.truss_wavenumbers))

    def __call__(self, frequencies: np.ndarray) -> np.ndarray:
        """(frequencies, sections) complex; ``frequencies`` [rad/s] at most the ``frequency_max`` given."""
        out = np.zeros((frequencies.size, self.shapes.shape[0]), dtype=complex)
        if self.far is not None:
            out += self.far(frequencies)
        if len(self.near):
            for block in _blocks(frequencies.size, len(self.near)):
                out[block] += _phasors(self.near, frequencies[block], self.damping_ratio, self.shapes)
        return out


def _largest_change(added: TorsionalModalBasis, frequencies: np.ndarray, damping_ratio: float, x: np.ndarray) -> float:
    """max over frequencies and sections of |sum over the added modes| / theta_0, block by block."""
    if len(added) == 0:
        return 0.0
    sums = _SectionSum(added, x, damping_ratio, float(frequencies.max()))
    return max(
        float(np.max(np.abs(sums(frequencies[block])))) for block in _blocks(frequencies.size, 16 * _CHECK_SECTIONS)
    )


def torsional_modal_basis(array: SolarArray, *, below_hz: float) -> TorsionalModalBasis:
    """Every torsional mode below ``below_hz`` with its participation factor a_n (Eq. 23b).

    Parameters
    ----------
    array : SolarArray
    below_hz : float
        Cut-off frequency [Hz].

    Returns
    -------
    TorsionalModalBasis

    Notes
    -----
    Eq. (23b) with r(x) = I_x + I_s delta(x - L) and r_sb = I_sb (Eq. 22b), Gamma_n = sin(beta_n x)
    and Lambda_n = [sin(beta_n L) / sin(k_n L)] sin(k_n x) (Eq. 17); the integrals are analytic.
    """
    omegas, multiplicities = natural_frequencies_below(array, "torsional", below_hz)
    if np.any(multiplicities > 1):
        raise ConvergenceError(
            f"a repeated torsional frequency below {below_hz:.6g} Hz: the modal series of Eq. (23a) "
            "needs distinct modes"
        )
    truss, blanket = array.truss, array.blanket
    length = truss.length
    beta = math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * omegas
    wavenumber = blanket.wave_slowness * omegas
    parameters = TorsionalParameters.of_array(array)
    tip, _ = sincos(beta * length)
    blanket_scale = torsional_blanket_amplitude(parameters, omegas)  # Eq. (17b), its limit on a pole
    inertia_truss, inertia_bar = truss.torsional_inertia_per_length, array.spreader_bar.inertia
    inertia_blanket = blanket.rotary_inertia_per_length
    numerator = (
        inertia_truss * sine_integral(beta, length)
        + inertia_bar * tip
        + inertia_blanket * blanket_scale * sine_integral(wavenumber, length)
    )
    denominator = (
        inertia_truss * length * sine_squared_means(beta * length)[0]
        + inertia_bar * tip**2
        + inertia_blanket * blanket_scale**2 * length * sine_squared_means(wavenumber * length)[0]
    )
    return TorsionalModalBasis(omegas, beta, numerator / denominator, length, float(below_hz))


def _initial_cutoff_hz(array: SolarArray, frequency_max: float) -> float:
    first = torsional_modes(array, count=1)[0].omega_rad_s
    return 4.0 * max(first, frequency_max) / (2.0 * math.pi)


def converged_modal_basis(
    array: SolarArray, frequencies, damping_ratio: float, tolerance: float, *, progress: Progress | None = None
):
    """The smallest doubled cut-off whose elastic response changes by < ``tolerance`` theta_0.

    The change is measured as max |Delta Theta_E(x)| / theta_0 over ``frequencies`` [rad/s] and
    65 sections in [0, L] between successive cut-offs f_c and 2 f_c. The roots below f_c are
    those below 2 f_c (they are certified once, :func:`~thermovib.structure.modes.natural_frequencies_below`),
    so the change is the sum over the modes in [f_c, 2 f_c) alone, evaluated block by block of
    frequencies: memory does not grow with frequencies x modes.

    Returns
    -------
    (TorsionalModalBasis, float)
        The basis at the accepted cut-off and the last change [-].

    Raises
    ------
    ConvergenceError
        If the change is still above the tolerance after 12 doublings, or the series would
        need more than :data:`MAX_SERIES_MODES` modes.
    """
    frequencies = np.atleast_1d(np.asarray(frequencies, dtype=float))
    # One BLAS thread: the products are many and small, and threads only spin on them.
    with threadpool_limits(limits=1, user_api="blas"):
        return _converged_modal_basis(array, frequencies, damping_ratio, tolerance, progress)


def _converged_modal_basis(array, frequencies, damping_ratio, tolerance, progress):
    x = np.linspace(0.0, array.truss.length, _CHECK_SECTIONS)
    cutoff = _initial_cutoff_hz(array, float(frequencies.max()))
    basis = _series_basis(array, cutoff, tolerance)
    change = math.inf
    for _ in range(_MAX_DOUBLINGS):
        candidate = _series_basis(array, 2.0 * cutoff, tolerance)
        change = _largest_change(candidate.modes(len(basis)), frequencies, damping_ratio, x)
        cutoff = 2.0 * cutoff
        if progress is not None:
            progress(f"modal series: {len(candidate)} modes below {cutoff:.4g} Hz, change {change:.3g} theta_0")
        if change < tolerance:
            # Return the smaller basis: the doubled one only proved it converged.
            return basis, change
        basis = candidate
    raise ConvergenceError(
        f"torsional modal series not converged to {tolerance:.3g} theta_0 with all modes below "
        f"{cutoff:.6g} Hz (last change {change:.3g})"
    )


def _series_basis(array: SolarArray, cutoff_hz: float, tolerance: float) -> TorsionalModalBasis:
    needed = modes_at_least(array, "torsional", 2.0 * math.pi * cutoff_hz)
    if needed > MAX_SERIES_MODES:
        raise ConvergenceError(
            f"torsional modal series not converged to {tolerance:.3g} theta_0 with at most "
            f"{MAX_SERIES_MODES} modes (all modes below {cutoff_hz:.6g} Hz would be {needed:.3g})"
        )
    return torsional_modal_basis(array, below_hz=cutoff_hz)


# --------------------------------------------------------------------------------------------
# Steady-state response at one frequency
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TorsionalResponse(Result):
    """Steady-state torsional response to theta(0, t) = theta_0 sin(Omega t) (Eqs. 21-23).

    theta(x, t) = Im[Theta(x) exp(i Omega t)], Theta = theta_0 (1 + Theta_E / theta_0).

    Attributes
    ----------
    array : SolarArray
    amplitude : float
        Base rotation amplitude theta_0 [rad].
    frequency_rad_s : float
        Excitation circular frequency Omega [rad/s].
    damping_ratio : float
        Modal damping ratio zeta [-], the same for every mode.
    tolerance : float
        Convergence tolerance of the series, relative to theta_0 [-].
    basis : TorsionalModalBasis
        The modes used (every torsional mode below ``basis.cutoff_hz``).
    series_change : float
        Change of the elastic response (relative to theta_0) on the last cut-off doubling [-]:
        the convergence test, below ``tolerance``; not a bound of the truncation error, since the
        series is not monotone (a slack blanket's series with 96 modes changed by 1.4e-7 on the
        doubling and was 6.5e-7 from its limit).
    """

    array: SolarArray = field(repr=False)
    amplitude: float
    frequency_rad_s: float
    damping_ratio: float
    tolerance: float
    basis: TorsionalModalBasis = field(repr=False)
    series_change: float

    @property
    def length(self) -> float:
        """Truss length L [m]."""
        return self.basis.length

    @property
    def frequency_hz(self) -> float:
        """Excitation frequency q = Omega / 2 pi [Hz]."""
        return self.frequency_rad_s / (2.0 * math.pi)

    @property
    def period(self) -> float:
        """Excitation period T_q [s]."""
        return 2.0 * math.pi / self.frequency_rad_s

    @property
    def modes_used(self) -> int:
        """Number of torsional modes in the series."""
        return len(self.basis)

    def phasor(self, x, *, rotation: Rotation = "total", derivative: int = 0) -> np.ndarray:
        """Complex amplitude Theta(x) (or its x-derivative) of the chosen rotation [rad m^-derivative].

        ``rotation="total"`` is the rotation in inertial space, ``"elastic"`` the rotation
        relative to the base, theta - theta_0 sin(Omega t).
        """
        check_rotation(rotation)
        elastic = self.basis.combine(x, self._scaled_gains, derivative)
        if rotation == "elastic" or derivative > 0:
            return elastic
        return self.amplitude + elastic

    @cached_property
    def _scaled_gains(self) -> np.ndarray:
        """theta_0 times the modal gains at the excitation frequency (Eq. 23b), shape (n,) [rad]."""
        return self.amplitude * self.basis.modal_gains(self.frequency_rad_s, self.damping_ratio)

    def amplitude_and_phase(self, x, *, rotation: Rotation = "total"):
        """A(x) [rad] and psi(x) [rad] with theta(x, t) = A sin(Omega t + psi)."""
        phasor = self.phasor(x, rotation=rotation)
        return np.abs(phasor), np.angle(phasor)

    def rotation(self, x, t, *, rotation: Rotation = "total") -> np.ndarray:
        """theta(x, t) [rad] (Eq. 23a), broadcast over x [m] and t [s]."""
        phasor = self.phasor(x, rotation=rotation)
        return np.imag(phasor * np.exp(1j * self.frequency_rad_s * np.asarray(t, dtype=float)))

    def elastic_amplification(self, x) -> np.ndarray:
        """|theta_E(x)| / theta_0 [-], the quantity of Fig. 10."""
        return np.abs(self.basis.elastic_phasor(x, self.frequency_rad_s, self.damping_ratio))

    @property
    def tip_elastic_amplification(self) -> float:
        """|theta_E(L)| / theta_0 [-]."""
        return float(self.elastic_amplification(self.length))

    def summary(self) -> dict[str, Any]:
        return {
            "amplitude_deg": degrees(self.amplitude),
            "excitation_frequency_hz": self.frequency_hz,
            "period_s": self.period,
            "damping_ratio": self.damping_ratio,
            "series_tolerance": self.tolerance,
            "series_change": self.series_change,
            "modes_used": self.modes_used,
            "cutoff_hz": self.basis.cutoff_hz,
            "tip_elastic_amplification": self.tip_elastic_amplification,
        }

    def details(self) -> dict[str, Any]:
        table = self.to_table()
        return {
            "sections": [dict(zip(table.names, row)) for row in table.rows()],
            "modes": [
                {"frequency_hz": float(omega) / (2.0 * math.pi), "participation": float(a_n)}
                for omega, a_n in zip(self.basis.omegas, self.basis.participation)
            ],
        }

    def to_table(self, points: int = 21) -> Table:
        """Amplitude and phase of the total and elastic rotation along the truss."""
        x = np.linspace(0.0, self.length, points)
        total, total_phase = self.amplitude_and_phase(x)
        elastic, elastic_phase = self.amplitude_and_phase(x, rotation="elastic")
        return Table.of(
            [
                ("x_over_l", "", "position x/L"),
                ("total_amplitude_deg", "deg", "amplitude of theta"),
                ("total_phase_deg", "deg", "phase of theta"),
                ("elastic_amplitude_deg", "deg", "amplitude of theta - theta_0 sin(Omega t)"),
                ("elastic_phase_deg", "deg", "its phase"),
            ],
            [
                x / self.length,
                np.degrees(total),
                np.degrees(total_phase),
                np.degrees(elastic),
                np.degrees(elastic_phase),
            ],
        )

    def plot(self, ax: Any = None) -> Any:
        """Amplitude of the total and elastic rotation along the truss."""
        return forced_plots.plot_torsional_response(self, ax=ax)


def _check_response_inputs(amplitude, frequency_hz, damping_ratio, tolerance):
    return (
        _positive("amplitude", amplitude, "rad"),
        _positive("frequency_hz", frequency_hz, "Hz"),
        check_parameter("damping_ratio", damping_ratio),
        _positive("tolerance", tolerance),
    )


def torsional_response(
    array: SolarArray, *, amplitude: float, frequency_hz: float, damping_ratio: float = 0.001, tolerance: float = 1e-6
) -> TorsionalResponse:
    """Steady-state response to the base rotation theta_0 sin(Omega t) (Eqs. 21-23).

    Parameters
    ----------
    array : SolarArray
    amplitude : float
        Base rotation amplitude theta_0 [rad], > 0.
    frequency_hz : float
        Excitation frequency q = Omega / 2 pi [Hz], > 0.
    damping_ratio : float, optional
        Modal damping ratio zeta [-], in (0, 1); the paper uses 0.001.
    tolerance : float, optional
        The modal cut-off is doubled until the elastic response changes by less than
        ``tolerance`` theta_0 at every section [-].

    Returns
    -------
    TorsionalResponse

    Raises
    ------
    InputError
        For a non-positive amplitude, frequency or tolerance, or damping outside (0, 1).
    ConvergenceError
        If the modal series does not converge.

    Notes
    -----
    Eqs. (21)-(23) with the quadrant-correct phase of Eq. (23c).

    Examples
    --------
    >>> import math
    >>> from thermovib import load_case
    >>> response = torsional_response(load_case("ssf"), amplitude=math.radians(5), frequency_hz=0.08)
    >>> response.modes_used > 1
    True
    """
    amplitude, frequency_hz, damping_ratio, tolerance = _check_response_inputs(
        amplitude, frequency_hz, damping_ratio, tolerance
    )
    frequency = 2.0 * math.pi * frequency_hz
    basis, change = converged_modal_basis(array, frequency, damping_ratio, tolerance)
    return TorsionalResponse(array, amplitude, frequency, damping_ratio, tolerance, basis, change)


def first_torsional_frequency_hz(array: SolarArray) -> float:
    """f_1 of the first torsional mode [Hz] (Eq. 18)."""
    return torsional_modes(array, count=1)[0].frequency_hz


# --------------------------------------------------------------------------------------------
# Frequency response (Fig. 10)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FrequencyResponse(Result):
    """Elastic amplification theta_E / theta_0 against excitation frequency (Fig. 10).

    Attributes
    ----------
    array : SolarArray
    damping_ratio : float
        Modal damping ratio zeta [-].
    frequencies_rad_s : numpy.ndarray
        Excitation circular frequencies Omega [rad/s], increasing (grid plus refined peaks).
    tip_amplification : numpy.ndarray
        |theta_E(L)| / theta_0 [-].
    max_amplification : numpy.ndarray
        max over x of |theta_E(x)| / theta_0 [-].
    max_location : numpy.ndarray
        The x of that maximum [m].
    peaks : tuple of dict
        One per resonance in range: natural frequency, peak frequency and heights.
    modes_used : int
        Number of torsional modes in the series.
    series_change : float
        Change of the response on the last cut-off doubling [-].
    length : float
        Truss length L [m].
    """

    array: SolarArray = field(repr=False)
    damping_ratio: float
    frequencies_rad_s: np.ndarray
    tip_amplification: np.ndarray
    max_amplification: np.ndarray
    max_location: np.ndarray
    peaks: tuple
    modes_used: int
    series_change: float
    length: float

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.frequencies_rad_s / (2.0 * math.pi)

    def summary(self) -> dict[str, Any]:
        return {"damping_ratio": self.damping_ratio, "modes_used": self.modes_used, "series_change": self.series_change}

    def details(self) -> dict[str, Any]:
        table = self.to_table()
        return {
            "points": [dict(zip(table.names, row)) for row in table.rows()],
            "peaks": [dict(peak) for peak in self.peaks],
        }

    def to_table(self) -> Table:
        return Table.of(
            [
                ("frequency_hz", "Hz", "excitation frequency"),
                ("tip_amplification", "", "|theta_E(L)|/theta_0"),
                ("max_amplification", "", "max over x of |theta_E(x)|/theta_0"),
                ("max_x_over_l", "", "where that maximum is, x/L"),
            ],
            [self.frequencies_hz, self.tip_amplification, self.max_amplification, self.max_location / self.length],
        )

    def plot(self, ax: Any = None) -> Any:
        """Fig. 10: amplification against frequency with the resolved peaks."""
        return forced_plots.plot_frequency_response(self, ax=ax)


_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
_SERIES_TAIL = 1e-17
"""Bound on the neglected Chebyshev coefficients of the local expansions, relative to each mode's gain."""


def _golden_maximum(function: Callable[[np.ndarray], np.ndarray], low, high, tolerance):
    """Elementwise maximum of a unimodal ``function`` on [low, high] by golden-section search.

    Every element is narrowed until its bracket is below ``tolerance``; returns the better of
    the two interior points and its value.
    """
    low, high = np.array(low, dtype=float), np.array(high, dtype=float)
    left, right = high - _GOLDEN * (high - low), low + _GOLDEN * (high - low)
    f_left, f_right = function(left), function(right)
    while np.any(high - low > tolerance):
        keep_left = f_left >= f_right  # the maximum lies in [low, right]
        high = np.where(keep_left, right, high)
        low = np.where(keep_left, low, left)
        trial = np.where(keep_left, high - _GOLDEN * (high - low), low + _GOLDEN * (high - low))
        f_trial = function(trial)
        left, right, f_left, f_right = (
            np.where(keep_left, trial, right),
            np.where(keep_left, left, trial),
            np.where(keep_left, f_trial, f_right),
            np.where(keep_left, f_left, f_trial),
        )
        # Where the left point moved right of the old one, swap to keep left < right.
        swap = left > right
        left, right = np.where(swap, right, left), np.where(swap, left, right)
        f_left, f_right = np.where(swap, f_right, f_left), np.where(swap, f_left, f_right)
    best = f_left >= f_right
    return np.where(best, left, right), np.where(best, f_left, f_right)


class _SectionMaximum:
    """max over x in [0, L] of |Theta_E(x)| / theta_0 and where, for many frequencies at once.

    The 65 sections x_j = j L / 64 are evaluated first. Where the largest is inside, the
    maximum is sought on [x_(j-1), x_(j+1)], where Theta_E(x_j + h tau), h = L / 64, is expanded
    in Chebyshev polynomials of tau: by the Jacobi-Anger expansions
    cos(z tau) = J_0(z) + 2 sum_k (-1)^k J_2k(z) T_2k(tau) and
    sin(z tau) = 2 sum_k (-1)^k J_(2k+1)(z) T_(2k+1)(tau), z_n = beta_n h, each mode's
    sin(beta_n (x_j + h tau)) = sin(beta_n x_j) cos(z_n tau) + cos(beta_n x_j) sin(z_n tau) is
    a Chebyshev series whose coefficients after degree K are below |J_K(z)| <= (z/2)^K / K!; K
    is chosen so that they are below 1e-17. The polynomial is sampled on a grid of tau fine
    enough for its highest wavenumber, and its largest sample refined by golden-section search
    to 1e-9 L: the same maximum as a bounded scalar search per frequency, at the cost of one
    small matrix product per frequency.
    """

    def __init__(self, basis: TorsionalModalBasis) -> None:
        self.basis = basis
        self.x = np.linspace(0.0, basis.length, _CHECK_SECTIONS)
        self.step = basis.length / (_CHECK_SECTIONS - 1)
        phase = np.outer(self.x, basis.truss_wavenumbers)
        self.sines, self.cosines = np.sin(phase), np.cos(phase)
        highest = float(basis.truss_wavenumbers.max(initial=0.0)) * self.step
        degree = 8
        while 2.0 * (0.5 * highest) ** degree / math.factorial(degree) > _SERIES_TAIL:
            degree += 1
        z = basis.truss_wavenumbers[:, None] * self.step
        orders = np.arange(degree + 1)
        sign = np.where((orders // 2) % 2 == 0, 1.0, -1.0)
        bessel = jv(orders, z) * sign * np.where(orders == 0, 1.0, 2.0)
        # T_k coefficients: even k from cos(z tau) (times sin beta x_j), odd k from sin(z tau).
        self.even = np.where(orders % 2 == 0, bessel, 0.0)
        self.odd = np.where(orders % 2 == 1, bessel, 0.0)
        samples = max(33, 8 * math.ceil(highest) + 1)
        self.tau = np.linspace(-1.0, 1.0, samples)
        self.tau_tolerance = 1e-9 * basis.length / self.step

    def __call__(self, frequencies, damping_ratio: float):
        """(max over x of |Theta_E(x)| / theta_0 [-], its x [m], |Theta_E(L)| / theta_0 [-]) per frequency [rad/s]."""
        frequencies = np.atleast_1d(np.asarray(frequencies, dtype=float))
        heights, where, tips = np.empty(frequencies.size), np.empty(frequencies.size), np.empty(frequencies.size)
        if not frequencies.size:
            return heights, where, tips
        sums = _SectionSum(self.basis, self.x, damping_ratio, float(frequencies.max()))
        for block in _blocks(frequencies.size, 16 * _CHECK_SECTIONS):
            values = np.abs(sums(frequencies[block]))
            tips[block] = values[:, -1]
            heights[block], where[block] = self._refined(frequencies[block], damping_ratio, values)
        return heights, where, tips

    def _refined(self, frequencies: np.ndarray, damping_ratio: float, values: np.ndarray):
        best = np.argmax(values, axis=1)
        heights, where = values[np.arange(frequencies.size), best], self.x[best]
        inside = np.flatnonzero((best > 0) & (best < _CHECK_SECTIONS - 1))
        for part in _blocks(inside.size, len(self.basis)):
            rows = inside[part]
            real, imaginary = _gain_parts(self.basis, frequencies[rows], damping_ratio)
            gains = real + 1j * imaginary
            centre = best[rows]
            coefficients = (gains * self.sines[centre]) @ self.even + (gains * self.cosines[centre]) @ self.odd
            sampled = np.abs(chebyshev.chebval(self.tau, coefficients.T, tensor=True)).reshape(rows.size, -1)
            top = np.argmax(sampled, axis=1)
            low = self.tau[np.maximum(top - 1, 0)]
            high = self.tau[np.minimum(top + 1, self.tau.size - 1)]

            def magnitude(tau, coefficients=coefficients):
                return np.abs(chebyshev.chebval(tau, coefficients.T, tensor=False))

            tau, height = _golden_maximum(magnitude, low, high, self.tau_tolerance)
            better = height >= heights[rows]
            heights[rows[better]] = height[better]
            where[rows[better]] = self.x[centre[better]] + self.step * tau[better]
        return heights, where


def _resonance_peaks(basis: TorsionalModalBasis, frequency_min: float, frequency_max: float, damping_ratio: float):
    """Tip maxima near every resonance in range: (index, omega_n, low, high, peak Omega, tip height).

    Each window is min(10 zeta omega_n, half the distance to the neighbouring modes) either side
    of omega_n; all windows are searched at once by golden section to 1e-10 omega_n.
    """
    omegas = basis.omegas
    index = np.flatnonzero((omegas >= frequency_min) & (omegas <= frequency_max))
    below = np.concatenate([[omegas[0]], np.diff(omegas)])  # gap to the previous mode (omega_1 itself first)
    above = np.concatenate([np.diff(omegas), [omegas[-1]]])
    half_width = np.minimum(10.0 * damping_ratio * omegas, 0.5 * np.minimum(below, above))[index]
    low = np.maximum(omegas[index] - half_width, frequency_min)
    high = np.minimum(omegas[index] + half_width, frequency_max)
    tip = np.sin(basis.truss_wavenumbers * basis.length)

    def amplification(frequency):
        real, imaginary = _gain_parts(basis, frequency, damping_ratio)
        return np.hypot(real @ tip, imaginary @ tip)

    peak, height = _golden_maximum(amplification, low, high, 1e-10 * omegas[index]) if index.size else (low, low)
    return index, omegas[index], low, high, peak, height


def _check_range(array: SolarArray, frequency_min_hz, frequency_max_hz, points: int):
    first = 2.0 * math.pi * first_torsional_frequency_hz(array)
    frequency_min = (
        0.5 * first
        if frequency_min_hz is None
        else 2.0 * math.pi * _positive("frequency_min_hz", frequency_min_hz, "Hz")
    )
    frequency_max = (
        3.0 * first
        if frequency_max_hz is None
        else 2.0 * math.pi * _positive("frequency_max_hz", frequency_max_hz, "Hz")
    )
    if frequency_max <= frequency_min:
        lowest = (
            f"frequency_min_hz = {frequency_min / (2 * math.pi):.6g} Hz"
            if frequency_min_hz is not None
            else f"the default frequency_min_hz = 0.5 f_1 = {frequency_min / (2 * math.pi):.6g} Hz"
        )
        raise InputError(
            f"frequency_max_hz = {frequency_max / (2 * math.pi):.6g} Hz: must be > {lowest}",
            field="frequency_max_hz",
            value=frequency_max / (2 * math.pi),
            allowed=f"must be > {lowest}",
        )
    # The series starts with every mode below 4 f_max and doubles at least once.
    needed = modes_at_least(array, "torsional", 8.0 * max(first, frequency_max))
    if needed > MAX_SERIES_MODES:
        raise InputError(
            f"frequency_max_hz = {frequency_max / (2 * math.pi):.6g} Hz: the modal series would need at least "
            f"{needed:.3g} torsional modes, more than {MAX_SERIES_MODES}; lower it",
            field="frequency_max_hz",
            value=frequency_max / (2 * math.pi),
            allowed=f"needs at least {needed:.3g} torsional modes in the series, more than {MAX_SERIES_MODES}; lower it",
        )
    terms = points * 2.0 * needed
    if terms > MAX_TERMS:
        raise InputError(
            f"points = {points}: with at least {needed:.3g} modes in the series this is {terms:.3g} "
            f"frequency x mode terms, more than {MAX_TERMS:.3g}; lower it or the highest frequency",
            field="points",
            value=points,
            allowed=f"gives {terms:.3g} frequency x mode terms, more than {MAX_TERMS:.3g}; lower it or the "
            "highest frequency",
        )
    return frequency_min, frequency_max


def frequency_response(
    array: SolarArray,
    *,
    damping_ratio: float = 0.001,
    frequency_min_hz: float | None = None,
    frequency_max_hz: float | None = None,
    points: int = 401,
    tolerance: float = 1e-6,
    progress: Progress | None = None,
) -> FrequencyResponse:
    """Elastic amplification theta_E / theta_0 at the tip and its maximum over x (Fig. 10).

    Parameters
    ----------
    array : SolarArray
    damping_ratio : float, optional
        Modal damping ratio zeta [-] in (0, 1); Fig. 10 uses 0.001.
    frequency_min_hz, frequency_max_hz : float, optional
        Excitation range [Hz]; default 0.5 f_1 to 3 f_1 (f_1: first torsional mode).
    points : int, optional
        Uniform grid points (>= 2); refined points at every resonance are added.
    tolerance : float, optional
        Series convergence tolerance relative to theta_0 [-] (see :func:`torsional_response`).
    progress : callable, optional
        Called with a one-line message at each stage of a long computation (more than
        :data:`PROGRESS_TERMS` frequency x mode terms).

    Returns
    -------
    FrequencyResponse

    Raises
    ------
    InputError
        Bad damping, range or points, or a range whose series would need more than
        :data:`MAX_SERIES_MODES` modes or more than :data:`MAX_TERMS` frequency x mode terms
        (refused before anything is computed).
    ConvergenceError
        If the modal series does not converge.

    Notes
    -----
    Each resonance omega_n in range is resolved by maximising the tip amplification within
    min(10 zeta omega_n, half the distance to the neighbouring modes) of omega_n (golden
    section to 1e-10 omega_n, all resonances at once); a maximum found on the edge of that window
    is not a peak and is not reported. The maximum over x is that of :class:`_SectionMaximum`.
    Everything is evaluated block by block of frequencies: memory is bounded by the block size
    and the number of modes, not by points x modes.
    """
    damping_ratio = check_parameter("damping_ratio", damping_ratio)
    tolerance = _positive("tolerance", tolerance)
    points = validation.integer(points, "points", 2, 100000)
    frequency_min, frequency_max = _check_range(array, frequency_min_hz, frequency_max_hz, points)
    with threadpool_limits(limits=1, user_api="blas"):
        return _frequency_response(array, damping_ratio, frequency_min, frequency_max, points, tolerance, progress)


def _frequency_response(array, damping_ratio, frequency_min, frequency_max, points, tolerance, progress):
    grid = np.linspace(frequency_min, frequency_max, points)
    # Convergence is checked on the grid and next to every resonance, where the response peaks.
    provisional = torsional_modal_basis(array, below_hz=_initial_cutoff_hz(array, frequency_max))
    near = provisional.omegas[(provisional.omegas >= frequency_min) & (provisional.omegas <= frequency_max)]
    report = progress if progress is not None and points * 2.0 * len(provisional) > PROGRESS_TERMS else None
    basis, change = converged_modal_basis(
        array, np.concatenate([grid, near]), damping_ratio, tolerance, progress=report
    )
    index, omegas, low, high, peak_frequency, tip_height = _resonance_peaks(
        basis, frequency_min, frequency_max, damping_ratio
    )
    extra = np.concatenate([np.linspace(low, high, 41).T.ravel(), peak_frequency] if index.size else [np.empty(0)])
    edge = 1e-6 * (high - low)
    resolved = (peak_frequency - low >= edge) & (high - peak_frequency >= edge)
    section_maximum = _SectionMaximum(basis)
    heights, where, _ = section_maximum(peak_frequency[resolved], damping_ratio)
    peaks = tuple(
        {
            "mode_index": int(mode) + 1,
            "natural_frequency_hz": float(omega) / (2.0 * math.pi),
            "frequency_hz": float(frequency) / (2.0 * math.pi),
            "amplification": float(amplification),
            "max_amplification": float(height),
            "max_x_over_l": float(position) / basis.length,
        }
        for mode, omega, frequency, amplification, height, position in zip(
            index[resolved], omegas[resolved], peak_frequency[resolved], tip_height[resolved], heights, where
        )
    )
    frequencies = np.unique(np.concatenate([grid, extra]))
    if report is not None:
        report(f"response at {frequencies.size} frequencies with {len(basis)} modes")
    maxima, locations, tips = section_maximum(frequencies, damping_ratio)
    return FrequencyResponse(
        array=array,
        damping_ratio=damping_ratio,
        frequencies_rad_s=frequencies,
        tip_amplification=tips,
        max_amplification=maxima,
        max_location=locations,
        peaks=peaks,
        modes_used=len(basis),
        series_change=change,
        length=basis.length,
    )
