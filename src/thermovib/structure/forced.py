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
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from scipy.optimize import minimize_scalar

from thermovib import validation
from thermovib.config import SolarArray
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
from thermovib.structure.modes import torsional_modes

Rotation = Literal["total", "elastic"]
ROTATIONS = ("total", "elastic")
"""Which rotation a section is tracked by: in inertial space, or relative to the base."""

_MAX_DOUBLINGS = 12
_CHECK_SECTIONS = 65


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
        x = np.asarray(x, dtype=float)[..., None]
        beta = self.truss_wavenumbers
        shape = beta**derivative * (np.sin(beta * x) if derivative % 2 == 0 else np.cos(beta * x))
        if derivative % 4 in (2, 3):
            shape = -shape
        return np.sum(gains * shape, axis=-1)

    def elastic_phasor_grid(self, x, frequencies, damping_ratio: float) -> np.ndarray:
        """Theta_E(x) / theta_0 on the grid frequencies x sections, shape (len(frequencies), len(x)).

        The same sum as :meth:`elastic_phasor` done as one matrix product, without forming the
        (frequencies, sections, modes) array.
        """
        gains = self.modal_gains(np.atleast_1d(np.asarray(frequencies, dtype=float)), damping_ratio)
        shapes = np.sin(np.outer(np.atleast_1d(np.asarray(x, dtype=float)), self.truss_wavenumbers))
        return gains @ shapes.T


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
    modes = torsional_modes(array, below_hz=below_hz)
    if any(mode.multiplicity > 1 for mode in modes):
        raise ConvergenceError(
            f"a repeated torsional frequency below {below_hz:.6g} Hz: the modal series of Eq. (23a) "
            "needs distinct modes"
        )
    truss, blanket = array.truss, array.blanket
    length = truss.length
    omegas = np.array([mode.omega_rad_s for mode in modes])
    beta = np.array([mode.truss_wavenumber for mode in modes])
    wavenumber = np.array([mode.blanket_wavenumber for mode in modes])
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


def converged_modal_basis(array: SolarArray, frequencies, damping_ratio: float, tolerance: float):
    """The smallest doubled cut-off whose elastic response changes by < ``tolerance`` theta_0.

    The change is measured as max |Delta Theta_E(x)| / theta_0 over ``frequencies`` [rad/s] and
    65 sections in [0, L] between successive cut-offs f_c and 2 f_c.

    Returns
    -------
    (TorsionalModalBasis, float)
        The basis at the accepted cut-off and the last change [-].

    Raises
    ------
    ConvergenceError
        If the change is still above the tolerance after 12 doublings.
    """
    frequencies = np.atleast_1d(np.asarray(frequencies, dtype=float))
    x = np.linspace(0.0, array.truss.length, _CHECK_SECTIONS)
    cutoff = _initial_cutoff_hz(array, float(frequencies.max()))
    basis = torsional_modal_basis(array, below_hz=cutoff)
    previous = basis.elastic_phasor_grid(x, frequencies, damping_ratio)
    change = math.inf
    for _ in range(_MAX_DOUBLINGS):
        candidate = torsional_modal_basis(array, below_hz=2.0 * cutoff)
        current = candidate.elastic_phasor_grid(x, frequencies, damping_ratio)
        change = float(np.max(np.abs(current - previous)))
        cutoff, previous = 2.0 * cutoff, current
        if change < tolerance:
            # Return the smaller basis: the doubled one only proved it converged.
            return basis, change
        basis = candidate
    raise ConvergenceError(
        f"torsional modal series not converged to {tolerance:.3g} theta_0 with all modes below "
        f"{cutoff:.6g} Hz (last change {change:.3g})"
    )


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
        Change of the elastic response (relative to theta_0) on the last cut-off doubling [-].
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
        elastic = self.amplitude * self.basis.elastic_phasor(x, self.frequency_rad_s, self.damping_ratio, derivative)
        if rotation == "elastic" or derivative > 0:
            return elastic
        return self.amplitude + elastic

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
            "amplitude_deg": math.degrees(self.amplitude),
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


def _max_over_x(basis: TorsionalModalBasis, frequency: float, damping_ratio: float):
    """max over x in [0, L] of |Theta_E(x)| / theta_0 and where: a grid, then bounded refinement."""
    x = np.linspace(0.0, basis.length, _CHECK_SECTIONS)
    values = np.abs(basis.elastic_phasor(x, frequency, damping_ratio))
    best = int(np.argmax(values))
    if best == len(x) - 1 or best == 0:
        return float(values[best]), float(x[best])
    found = minimize_scalar(
        lambda position: -float(np.abs(basis.elastic_phasor(position, frequency, damping_ratio))),
        bounds=(x[best - 1], x[best + 1]),
        method="bounded",
        options={"xatol": 1e-9 * basis.length},
    )
    if -found.fun >= values[best]:
        return -float(found.fun), float(found.x)
    return float(values[best]), float(x[best])


def frequency_response(
    array: SolarArray,
    *,
    damping_ratio: float = 0.001,
    frequency_min_hz: float | None = None,
    frequency_max_hz: float | None = None,
    points: int = 401,
    tolerance: float = 1e-6,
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

    Returns
    -------
    FrequencyResponse

    Notes
    -----
    Each resonance omega_n in range is resolved by a bounded scalar maximisation of the tip
    amplification within min(10 zeta omega_n, half the distance to the neighbouring modes) of
    omega_n; a maximum found on the edge of that window is not a peak and is not reported.
    """
    damping_ratio = check_parameter("damping_ratio", damping_ratio)
    tolerance = _positive("tolerance", tolerance)
    points = validation.integer(points, "points", 2, 100000)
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
        raise InputError(
            f"frequency_max_hz = {frequency_max / (2 * math.pi):.6g} Hz: must be > frequency_min_hz = "
            f"{frequency_min / (2 * math.pi):.6g} Hz",
            field="frequency_max_hz",
            value=frequency_max / (2 * math.pi),
        )
    grid = np.linspace(frequency_min, frequency_max, points)
    # Convergence is checked on the grid and next to every resonance, where the response peaks.
    provisional = torsional_modal_basis(array, below_hz=_initial_cutoff_hz(array, frequency_max))
    near = provisional.omegas[(provisional.omegas >= frequency_min) & (provisional.omegas <= frequency_max)]
    basis, change = converged_modal_basis(array, np.concatenate([grid, near]), damping_ratio, tolerance)

    def tip(frequency: float) -> float:
        return float(np.abs(basis.elastic_phasor(basis.length, frequency, damping_ratio)))

    peaks, extra = [], []
    omegas = basis.omegas
    for index, omega in enumerate(omegas):
        if not frequency_min <= omega <= frequency_max:
            continue
        gaps = [
            omega - omegas[index - 1] if index > 0 else omega,
            omegas[index + 1] - omega if index + 1 < len(omegas) else omega,
        ]
        half_width = min(10.0 * damping_ratio * omega, 0.5 * min(gaps))
        low, high = max(omega - half_width, frequency_min), min(omega + half_width, frequency_max)
        found = minimize_scalar(
            lambda frequency: -tip(frequency), bounds=(low, high), method="bounded", options={"xatol": 1e-10 * omega}
        )
        peak_frequency = float(found.x)
        extra += list(np.linspace(low, high, 41)) + [peak_frequency]
        edge = 1e-6 * (high - low)
        if peak_frequency - low < edge or high - peak_frequency < edge:
            continue
        height, where = _max_over_x(basis, peak_frequency, damping_ratio)
        peaks.append(
            {
                "mode_index": index + 1,
                "natural_frequency_hz": float(omega) / (2.0 * math.pi),
                "frequency_hz": peak_frequency / (2.0 * math.pi),
                "amplification": -float(found.fun),
                "max_amplification": height,
                "max_x_over_l": where / basis.length,
            }
        )
    frequencies = np.unique(np.concatenate([grid, np.asarray(extra, dtype=float)]))
    tips = np.abs(basis.elastic_phasor(basis.length, frequencies, damping_ratio))
    maxima = [_max_over_x(basis, frequency, damping_ratio) for frequency in frequencies]
    return FrequencyResponse(
        array=array,
        damping_ratio=damping_ratio,
        frequencies_rad_s=frequencies,
        tip_amplification=tips,
        max_amplification=np.array([m[0] for m in maxima]),
        max_location=np.array([m[1] for m in maxima]),
        peaks=tuple(peaks),
        modes_used=len(basis),
        series_change=change,
        length=basis.length,
    )
