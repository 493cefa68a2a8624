"""Free vibration of the split-blanket array: flexural, torsional and blanket modes (Eqs. 14-20).

Three families (Thornton, Chini & Gulik 1995, "Vibration Modes"):

* flexural: truss bending with preload P, both blankets as one string, spreader-bar mass
  (Eqs. 15-16);
* torsional: truss torsion, blankets twisting as w = y Lambda(x), spreader-bar inertia
  (Eqs. 17-18);
* blanket: membrane modes with truss and spreader bar at rest (Eqs. 19-20).

The frequency equations and eigenvalue counts are those of :mod:`thermovib.structure.equations`,
solved by the certified engine of :mod:`thermovib.structure.roots`, for one array (a batch of
one) or for arrays of designs (:func:`flexural_roots`, :func:`torsional_roots`).
"""

from __future__ import annotations

import collections
import functools
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray
from thermovib.designs import DesignBatch
from thermovib.errors import InputError
from thermovib.plotting import modes as mode_plots
from thermovib.results import Result, Table
from thermovib.structure import compiled, equations
from thermovib.structure import roots as root_engine
from thermovib.structure.equations import (
    BlanketParameters,
    FlexuralParameters,
    TorsionalParameters,
    blanket_frequency,
    blanket_pair_count,
    flexural_blanket_amplitude,
    flexural_count,
    flexural_equation,
    flexural_first_bound,
    flexural_second_bound,
    flexural_shape,
    sincos,
    torsional_blanket_amplitude,
    torsional_count,
    torsional_equation,
    torsional_first_bound,
    torsional_second_bound,
)

FLEXURAL = root_engine.EigenProblem(
    "flexural",
    flexural_count,
    flexural_equation,
    flexural_second_bound,
    compiled_kind=compiled.FLEXURAL,
    secant=True,
)
"""The flexural family of Eqs. (15-16)."""
TORSIONAL = root_engine.EigenProblem(
    "torsional",
    torsional_count,
    torsional_equation,
    torsional_second_bound,
    equations.torsional_equation_slope,
    compiled.TORSIONAL,
)
"""The torsional family of Eqs. (17-18)."""

MAX_MODES = 100_000
"""Most modes of one family a single call returns (a larger request is refused, not attempted)."""


# --------------------------------------------------------------------------------------------
# Arrays of designs
# --------------------------------------------------------------------------------------------


def flexural_roots(batch: DesignBatch, count: int) -> root_engine.Roots:
    """The lowest ``count`` flexural frequencies of every design, certified, with a status per design."""
    parameters = FlexuralParameters.of(batch)
    return root_engine.lowest_eigenvalues(FLEXURAL, parameters, count, flexural_first_bound(parameters))


def torsional_roots(batch: DesignBatch, count: int) -> root_engine.Roots:
    """The lowest ``count`` torsional frequencies of every design, certified, with a status per design."""
    parameters = TorsionalParameters.of(batch)
    return root_engine.lowest_eigenvalues(TORSIONAL, parameters, count, torsional_first_bound(parameters))


def flexural_frequencies_hz(batch: DesignBatch, count: int = 1) -> np.ndarray:
    """The first ``count`` flexural natural frequencies of every design [Hz], shape (size, count).

    Raises
    ------
    ConvergenceError
        If a design's roots cannot be certified (:func:`flexural_roots` gives a status per
        design instead).

    Examples
    --------
    >>> from thermovib import load_case
    >>> batch = DesignBatch.from_case(load_case("ssf"), {"truss.length": [32.92, 40.0]})
    >>> np.round(flexural_frequencies_hz(batch, 2), 4)
    array([[0.1152, 0.2215],
           [0.0918, 0.1723]])
    """
    count = validation.integer(count, "count", 1, MAX_MODES)
    found = flexural_roots(batch, count)
    found.raise_failures("flexural")
    return found.omega_rad_s / (2.0 * math.pi)


def torsional_frequencies_hz(batch: DesignBatch, count: int = 1) -> np.ndarray:
    """The first ``count`` torsional natural frequencies of every design [Hz] (see :func:`flexural_frequencies_hz`)."""
    count = validation.integer(count, "count", 1, MAX_MODES)
    found = torsional_roots(batch, count)
    found.raise_failures("torsional")
    return found.omega_rad_s / (2.0 * math.pi)


# --------------------------------------------------------------------------------------------
# One array
# --------------------------------------------------------------------------------------------


def flexural_frequency_function(array: SolarArray, omega) -> np.ndarray:
    """Eq. (16) with denominators cleared, for one array at circular frequencies ``omega`` [rad/s]."""
    omega = np.asarray(omega, dtype=float)
    return flexural_equation(FlexuralParameters.of_array(array), omega).reshape(omega.shape)


def torsional_frequency_function(array: SolarArray, omega) -> np.ndarray:
    """Eq. (18) with denominators cleared, for one array at circular frequencies ``omega`` [rad/s]."""
    omega = np.asarray(omega, dtype=float)
    return torsional_equation(TorsionalParameters.of_array(array), omega).reshape(omega.shape)


def flexural_eigenvalue_count(array: SolarArray, omega: float) -> int:
    """Number of flexural natural frequencies strictly below ``omega`` [rad/s] (Wittrick-Williams)."""
    if not omega > 0:
        return 0
    return int(flexural_count(FlexuralParameters.of_array(array), np.array([float(omega)]))[0])


def torsional_eigenvalue_count(array: SolarArray, omega: float) -> int:
    """Number of torsional natural frequencies strictly below ``omega`` [rad/s] (Wittrick-Williams)."""
    if not omega > 0:
        return 0
    return int(torsional_count(TorsionalParameters.of_array(array), np.array([float(omega)]))[0])


def beam_wavenumbers(array: SolarArray, omega):
    """delta and epsilon of Eq. (15d) [1/m] for one array (see :func:`~thermovib.structure.equations.beam_wavenumbers`)."""
    omega = np.asarray(omega, dtype=float)
    delta, epsilon2 = equations.beam_wavenumbers(FlexuralParameters.of_array(array), omega)
    return delta.reshape(omega.shape), np.sqrt(epsilon2).reshape(omega.shape)


def _check_selection(count: int | None, below_hz: float | None) -> None:
    if (count is None) == (below_hz is None):
        raise InputError("give exactly one of count (the first N modes) and below_hz (all modes below f_max)")
    if count is not None:
        validation.integer(count, "count", 1, MAX_MODES)
    if below_hz is not None and not (
        isinstance(below_hz, (int, float))
        and not isinstance(below_hz, bool)
        and math.isfinite(below_hz)
        and below_hz > 0
    ):
        raise InputError(
            f"below_hz = {below_hz!r}: must be a finite frequency > 0 Hz", field="below_hz", value=below_hz
        )


def _problem(family: str, array: SolarArray):
    """The eigenproblem of a family, the parameters of ``array`` and an upper guess of its first root."""
    batch = DesignBatch.from_array(array)
    if family == "flexural":
        flexural = FlexuralParameters.of(batch)
        return FLEXURAL, flexural, flexural_first_bound(flexural)
    torsional = TorsionalParameters.of(batch)
    return TORSIONAL, torsional, torsional_first_bound(torsional)


def modes_at_least(array: SolarArray, family: str, omega: float) -> float:
    """A lower bound of the number of ``family`` modes below ``omega`` [rad/s], from closed forms only.

    Used to refuse a request before any eigenvalue count is assembled. Wittrick-Williams gives
    J = J_0 + s{K} with s{K} >= 0, and J_0 counts the fixed-end frequencies of the members: for
    the torsional family the torsion rod and the rotational string (both in J_0 exactly), for the
    flexural family the blanket string, and the truss as a clamped-pinned beam (the spreader bar
    held: one constraint, so at most one fewer mode, Rayleigh's theorem of constraint; a
    compressive preload only lowers its frequencies), whose roots exceed (n + 1/4) pi - 0.01.
    The result is a float (it may exceed any integer type).
    """
    omega = float(omega)
    if not omega > 0:
        return 0.0
    if not math.isfinite(omega):
        return math.inf
    _, parameters, _ = _problem(family, array)
    length = float(parameters.length[0])
    string = _fixed_end_modes(float(parameters.slowness[0]) * omega * length / math.pi)
    if family == "torsional":
        return string + _fixed_end_modes(float(parameters.torsion_slowness[0]) * omega * length / math.pi)
    with np.errstate(over="ignore"):
        wavenumber = length * float(np.sqrt(np.sqrt(omega * omega * parameters.mass[0] / parameters.stiffness[0])))
    return string + max(_fixed_end_modes(wavenumber / math.pi - 0.25 + 0.01 / math.pi + 1.0) - 1.0, 0.0)


def _fixed_end_modes(ratio: float) -> float:
    """The n >= 1 with n < ratio, as a float (ratio may be huge or infinite)."""
    if not ratio < 2.0**52:
        return ratio
    return max(math.ceil(ratio) - 1.0, 0.0)


def _refuse_above_limit(array: SolarArray, family: str, below_hz: float) -> None:
    omega = 2.0 * math.pi * below_hz
    least = modes_at_least(array, family, omega)
    if least > MAX_MODES:
        shown = f"at least {least:.3g}" if math.isfinite(least) else "more than 1e308"
        raise InputError(
            f"below_hz = {below_hz:.6g} Hz: {shown} {family} modes lie below it, more than {MAX_MODES}; lower it",
            field="below_hz",
            value=below_hz,
            allowed=f"at most {MAX_MODES} {family} modes may lie below it ({shown} do); lower it",
        )


class _Spectrum:
    """Every certified eigenvalue of one family below ``upper``, grown on demand and never recomputed.

    The range is cut into fixed segments (0, E], (E, 2E], (2E, 4E], ..., E the power of two
    at or above the family's bound of its first frequency, and each segment is certified once,
    when a request first reaches it: a root's value depends only on its segment, never on the
    order of the requests, so results are the same in every process. A request below omega is
    served by one eigenvalue count: J(omega) eigenvalues lie below omega, and they are the first J
    of the stored ones (the count, not the stored values, decides). A new segment (S, 2S] is
    searched on the shifted variable nu = omega - S with J(S + nu) - J(S) as its count, so every
    new root is isolated and checked by the same engine, and none found before is found again.
    """

    def __init__(self, family: str, array: SolarArray) -> None:
        self.family = family
        self.problem, self.parameters, first = _problem(family, array)
        bound = float(first[0])
        self.first_edge = 2.0 ** math.ceil(math.log2(bound)) if 0 < bound < math.inf else 1.0
        self.upper = 0.0
        self.count_upper = 0
        self.omegas = np.empty(0)
        self.multiplicities = np.empty(0, dtype=np.int64)

    def count(self, omega: float) -> int:
        return int(self.problem.count(self.parameters, np.array([float(omega)]))[0])

    def below(self, omega: float) -> tuple[np.ndarray, np.ndarray]:
        """(omegas [rad/s], multiplicities) of every eigenvalue strictly below ``omega``."""
        while omega > self.upper:
            self._extend(2.0 * self.upper if self.upper > 0 else self.first_edge)
        number = self.count(omega) if omega < self.upper else self.count_upper
        return self.omegas[:number], self.multiplicities[:number]

    def _extend(self, omega: float) -> None:
        start, known = self.upper, self.count_upper
        if start > 0:
            problem = root_engine.EigenProblem(
                self.family,
                lambda p, nu: self.problem.count(p, start + nu) - known,
                lambda p, nu: self.problem.equation(p, start + nu),
            )
            found = root_engine.eigenvalues_below(problem, self.parameters, np.array([omega - start]))
        if start == 0 or found.status[0] == root_engine.Status.NEAR_ZERO:
            # An eigenvalue within 1e-9 of the old limit: search the whole range again.
            start, known = 0.0, 0
            found = root_engine.eigenvalues_below(self.problem, self.parameters, np.array([omega]))
        found.raise_failures(self.family)
        number = int(found.number[0])
        self.omegas = np.concatenate([self.omegas[:known], start + found.omega_rad_s[0, :number]])
        self.multiplicities = np.concatenate([self.multiplicities[:known], found.multiplicity[0, :number]])
        self.upper, self.count_upper = omega, known + number


_SPECTRA: collections.OrderedDict[tuple[SolarArray, str], _Spectrum] = collections.OrderedDict()
_SPECTRA_KEPT = 32


def _spectrum(array: SolarArray, family: str) -> _Spectrum:
    key = (array, family)
    if key in _SPECTRA:
        _SPECTRA.move_to_end(key)
    else:
        _SPECTRA[key] = _Spectrum(family, array)
        while len(_SPECTRA) > _SPECTRA_KEPT:
            _SPECTRA.popitem(last=False)
    return _SPECTRA[key]


def natural_frequencies_below(array: SolarArray, family: str, below_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Every certified ``family`` ("flexural" or "torsional") frequency below ``below_hz`` [Hz].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The circular frequencies [rad/s], a repeated one once per multiplicity, and their
        multiplicities. The roots of one array are kept for the process (the 32 arrays used
        last), so a higher limit only certifies the roots it adds (see the module notes).

    Raises
    ------
    InputError
        If more than :data:`MAX_MODES` modes lie below ``below_hz`` (refused before searching).
    ConvergenceError
        If a root cannot be certified.
    """
    _refuse_above_limit(array, family, below_hz)
    spectrum = _spectrum(array, family)
    omega = 2.0 * math.pi * below_hz
    if omega > spectrum.upper:
        number = spectrum.count(omega)
        if number > MAX_MODES:
            raise InputError(
                f"below_hz = {below_hz:.6g} Hz: {number} {family} modes lie below it, more than {MAX_MODES}; lower it",
                field="below_hz",
                value=below_hz,
                allowed=f"at most {MAX_MODES} {family} modes may lie below it ({number} do); lower it",
            )
    return spectrum.below(omega)


@functools.lru_cache(maxsize=256)
def _certified(array: SolarArray, family: str, count: int | None, below_hz: float | None):
    """(omegas, multiplicities) of a family; cached, since the arrays are immutable and hashable."""
    if count is None:
        assert below_hz is not None
        omegas, multiplicities = natural_frequencies_below(array, family, below_hz)
        return tuple(omegas.tolist()), tuple(multiplicities.tolist())
    problem, parameters, guess = _problem(family, array)
    found = root_engine.lowest_eigenvalues(problem, parameters, count, guess)
    found.raise_failures(family)
    number = int(found.number[0])
    return tuple(found.omega_rad_s[0, :number]), tuple(int(m) for m in found.multiplicity[0, :number])


@dataclass(frozen=True)
class _TrussMode:
    """What flexural and torsional modes share: the array, omega, order and multiplicity."""

    array: SolarArray = field(repr=False)
    omega_rad_s: float
    index: int
    multiplicity: int = 1
    family: str = ""

    @property
    def frequency_hz(self) -> float:
        """Natural frequency f = omega / 2 pi [Hz]."""
        return self.omega_rad_s / (2.0 * math.pi)

    def to_dict(self) -> dict[str, Any]:
        return {
            "family": self.family,
            "index": self.index,
            "frequency_hz": self.frequency_hz,
            "period_s": 1.0 / self.frequency_hz,
            "omega_rad_s": self.omega_rad_s,
            "multiplicity": self.multiplicity,
        }


def _derivative(value: Any, allowed: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= allowed:
        raise InputError(
            f"derivative = {value}: must be {', '.join(str(k) for k in range(allowed))} or {allowed}",
            field="derivative",
            value=value,
        )
    return int(value)


@dataclass(frozen=True)
class FlexuralMode(_TrussMode):
    """A flexural mode (Eq. 15): truss shape phi(x) and blanket shape psi(x), phi(L) = 1.

    Attributes
    ----------
    omega_rad_s : float
        Natural circular frequency [rad/s].
    index : int
        1-based order within the family.
    multiplicity : int
        Number of modes sharing the frequency (1 unless the count found a repeated root).
    """

    family: str = "flexural"

    @cached_property
    def _parameters(self) -> FlexuralParameters:
        return FlexuralParameters.of_array(self.array)

    @cached_property
    def _tip(self) -> float:
        return float(flexural_shape(self._parameters, self.omega_rad_s)[0][0])

    def truss_shape(self, x, derivative: int = 0) -> np.ndarray:
        """phi^(derivative)(x) of Eq. (15a), normalised to phi(L) = 1 [m^-derivative]."""
        derivative = _derivative(derivative, 3)
        values = flexural_shape(self._parameters, self.omega_rad_s, np.asarray(x, dtype=float))[derivative]
        return np.asarray(values / self._tip).reshape(np.shape(x))

    @cached_property
    def blanket_amplitude(self) -> float:
        """c in psi(x) = c sin(kx) (Eq. 15b with phi(L) = 1)."""
        return float(flexural_blanket_amplitude(self._parameters, self.omega_rad_s, 1.0)[0])

    def blanket_shape(self, x, derivative: int = 0) -> np.ndarray:
        """psi^(derivative)(x) of Eq. (15b) with phi(L) = 1."""
        derivative = _derivative(derivative, 2)
        wavenumber = self.array.blanket.wave_slowness * self.omega_rad_s
        return self.blanket_amplitude * _sine_derivative(wavenumber, np.asarray(x, dtype=float), derivative)


def _sine_derivative(wavenumber: float, x: np.ndarray, derivative: int) -> np.ndarray:
    sin, cos = sincos(wavenumber * x)
    return [sin, wavenumber * cos, -(wavenumber**2) * sin, -(wavenumber**3) * cos][derivative]


@dataclass(frozen=True)
class TorsionalMode(_TrussMode):
    """A torsional mode (Eq. 17): truss twist Gamma(x) = sin(beta x), blanket Lambda(x).

    Normalisation as printed in Eq. (17): Gamma(x) = sin(sqrt(I_x/GJ) omega x), Lambda(L) = Gamma(L).
    """

    family: str = "torsional"

    @property
    def truss_wavenumber(self) -> float:
        """beta = sqrt(I_x / GJ) omega [1/m]."""
        truss = self.array.truss
        return math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * self.omega_rad_s

    @property
    def blanket_wavenumber(self) -> float:
        """k = sqrt(sigma_sb / F_x) omega [1/m]."""
        return self.array.blanket.wave_slowness * self.omega_rad_s

    @cached_property
    def blanket_amplitude(self) -> float:
        """c in Lambda(x) = c sin(kx) (Eq. 17b; its limit where the mode sits on a blanket pole)."""
        parameters = TorsionalParameters.of_array(self.array)
        return float(torsional_blanket_amplitude(parameters, self.omega_rad_s)[0])

    def truss_shape(self, x, derivative: int = 0) -> np.ndarray:
        """Gamma^(derivative)(x) of Eq. (17a) [rad m^-derivative]."""
        derivative = _derivative(derivative, 2)
        return _sine_derivative(self.truss_wavenumber, np.asarray(x, dtype=float), derivative)

    def blanket_shape(self, x, derivative: int = 0) -> np.ndarray:
        """Lambda^(derivative)(x) of Eq. (17b) [rad m^-derivative]."""
        derivative = _derivative(derivative, 2)
        return self.blanket_amplitude * _sine_derivative(
            self.blanket_wavenumber, np.asarray(x, dtype=float), derivative
        )


@dataclass(frozen=True)
class BlanketMode:
    """A membrane mode of the blanket pair with truss and spreader bar at rest (Eqs. 19-20).

    w_sb = psi_n(y) sin(m pi x / L), psi_0 = c1 + c2 y, psi_n = cos(n pi (y - a) / b).

    ``multiplicity`` is the number of independent blanket-pair shapes at this (m, n) that leave
    the spreader bar in force and moment equilibrium (Eqs. 9a, 10a): both blankets' shapes
    combine symmetrically or antisymmetrically; for odd n the antisymmetric pairing exerts a
    net moment on the spreader bar and is excluded, and for n = 0 the four constants
    c1, c2 (per blanket) are cut to two by the force and moment conditions.
    """

    array: SolarArray = field(repr=False)
    omega_rad_s: float
    index: int
    axial_order: int
    transverse_order: int
    multiplicity: int
    family: str = "blanket"

    @property
    def frequency_hz(self) -> float:
        return self.omega_rad_s / (2.0 * math.pi)

    def shape(self, x, y) -> np.ndarray:
        """Blanket deflection shape on the y > 0 blanket (Eq. 19), for y in [a, a + b]."""
        blanket, length = self.array.blanket, self.array.truss.length
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if self.transverse_order == 0:
            across = np.ones_like(y)
        else:
            across = np.cos(self.transverse_order * math.pi * (y - blanket.separation) / blanket.width)
        return across * np.sin(self.axial_order * math.pi * x / length)

    def to_dict(self) -> dict[str, Any]:
        return {
            "family": self.family,
            "index": self.index,
            "frequency_hz": self.frequency_hz,
            "period_s": 1.0 / self.frequency_hz,
            "omega_rad_s": self.omega_rad_s,
            "m": self.axial_order,
            "n": self.transverse_order,
            "multiplicity": self.multiplicity,
        }


def _expand(family: str, array: SolarArray, omegas, multiplicities) -> tuple:
    kind = FlexuralMode if family == "flexural" else TorsionalMode
    return tuple(
        kind(array, float(omega), index, int(multiplicity))
        for index, (omega, multiplicity) in enumerate(zip(omegas, multiplicities), start=1)
    )


def flexural_modes(array: SolarArray, *, count: int | None = None, below_hz: float | None = None) -> ModeSet:
    """Flexural modes of the array (Eqs. 15-16): the first ``count``, or all below ``below_hz``.

    Parameters
    ----------
    array : SolarArray
    count : int, optional
        Number of lowest modes to return.
    below_hz : float, optional
        Return every mode with f < below_hz [Hz].

    Returns
    -------
    ModeSet

    Raises
    ------
    ConvergenceError
        If a root cannot be certified (never returns a partial or pole-contaminated list).

    Examples
    --------
    >>> from thermovib import load_case
    >>> round(float(flexural_modes(load_case("ssf"), count=1).frequencies_hz[0]), 3)
    0.115
    """
    _check_selection(count, below_hz)
    omegas, multiplicities = _certified(array, "flexural", count, below_hz)
    return ModeSet(array, "flexural", _expand("flexural", array, omegas, multiplicities))


def torsional_modes(array: SolarArray, *, count: int | None = None, below_hz: float | None = None) -> ModeSet:
    """Torsional modes of the array (Eqs. 17-18): the first ``count``, or all below ``below_hz``.

    See :func:`flexural_modes` for the parameters and guarantees.
    """
    _check_selection(count, below_hz)
    omegas, multiplicities = _certified(array, "torsional", count, below_hz)
    return ModeSet(array, "torsional", _expand("torsional", array, omegas, multiplicities))


def _blanket_multiplicity(transverse_order: np.ndarray) -> np.ndarray:
    return np.where(transverse_order % 2 == 1, 1, 2)


def _blanket_pairs(parameters: BlanketParameters, omega_max: float, limit: int):
    """Every (m, n) with omega_mn <= omega_max, at most ``limit`` values of n per m, by (omega, m, n)."""
    axial, transverse = float(parameters.axial[0]), float(parameters.transverse[0])
    squared = omega_max * omega_max
    highest = min(int(math.floor(math.sqrt(squared / axial))), limit)
    m = np.arange(1, highest + 1)
    room = np.maximum(squared - m * m * axial, 0.0)
    with np.errstate(over="ignore", divide="ignore"):  # a vanishing tension_y: every n qualifies, up to limit
        per_m = np.minimum(np.floor(np.sqrt(room / transverse)) + 1, limit).astype(np.int64)
    axial_orders = np.repeat(m, per_m)
    starts = np.repeat(np.cumsum(per_m) - per_m, per_m)
    transverse_orders = np.arange(axial_orders.size) - starts
    omegas = blanket_frequency(parameters, axial_orders, transverse_orders)
    order = np.lexsort((transverse_orders, axial_orders, omegas))
    return omegas[order], axial_orders[order], transverse_orders[order]


def _blanket_count(parameters: BlanketParameters, omega: float) -> float:
    """The pairs below ``omega`` [rad/s] (Eq. 20), or a lower bound above MAX_MODES, without a huge array.

    Each m with m^2 a < omega^2 has at least its n = 0 pair, so when more than MAX_MODES values
    of m qualify the count is not needed; the per-m counts may overflow to inf for a vanishing
    transverse term (tension_y -> 0), which is then the answer.
    """
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        orders = omega / np.sqrt(float(parameters.axial[0]))
        if not orders <= MAX_MODES + 1:
            return float(orders) if math.isfinite(orders) else math.inf
        return blanket_pair_count(parameters, omega)


def blanket_modes(array: SolarArray, *, count: int | None = None, below_hz: float | None = None) -> ModeSet:
    """Solar-blanket membrane modes (Eq. 20), each (m, n) once with its multiplicity.

    ``count`` selects the lowest ``count`` distinct (m, n) pairs; ``below_hz`` every pair with
    f_mn < below_hz (at most :data:`MAX_MODES` of them).

    Notes
    -----
    The pairs below a frequency are counted exactly, n < sqrt((omega^2 - m^2 a) / c) for each m
    (a, c the axial and transverse terms of Eq. 20), so the search for the ``count`` lowest
    enumerates at most about four times that many pairs, whatever the tensions.
    """
    _check_selection(count, below_hz)
    parameters = BlanketParameters.of_array(array)
    lowest = float(np.sqrt(parameters.axial[0]))  # (1, 0)
    if below_hz is not None:
        omega_max = 2.0 * math.pi * below_hz
        total = _blanket_count(parameters, omega_max)
        if total > MAX_MODES:
            shown = f"{total:.3g}" if math.isfinite(total) else "more than 1e308"
            raise InputError(
                f"below_hz = {below_hz:.6g} Hz: {shown} blanket (m, n) pairs lie below it, more "
                f"than {MAX_MODES}; lower it",
                field="below_hz",
                value=below_hz,
            )
        omegas, axial_orders, transverse_orders = _blanket_pairs(parameters, omega_max, MAX_MODES)
        keep = omegas < omega_max
    else:
        assert count is not None
        omega_max = lowest
        while _blanket_count(parameters, omega_max * (1 + 1e-12)) < count:
            omega_max *= 2.0
        omegas, axial_orders, transverse_orders = _blanket_pairs(parameters, omega_max * (1 + 1e-12), count)
        keep = np.arange(omegas.size) < count
    multiplicities = _blanket_multiplicity(transverse_orders[keep])
    modes = tuple(
        BlanketMode(array, float(omega), index, int(m), int(n), int(k))
        for index, (omega, m, n, k) in enumerate(
            zip(omegas[keep], axial_orders[keep], transverse_orders[keep], multiplicities), start=1
        )
    )
    return ModeSet(array, "blanket", modes)


def blanket_frequency_hz(array: SolarArray, axial_order, transverse_order) -> np.ndarray:
    """f_mn of Eq. (20) [Hz] for one array."""
    parameters = BlanketParameters.of_array(array)
    single = BlanketParameters(parameters.axial[0], parameters.transverse[0])
    return blanket_frequency(single, axial_order, transverse_order) / (2.0 * math.pi)


@dataclass(frozen=True)
class ModeSet(Result):
    """Modes of one family, in increasing frequency.

    Attributes
    ----------
    array : SolarArray
    family : str
        "flexural", "torsional" or "blanket".
    modes : tuple
        The mode objects.
    """

    array: SolarArray = field(repr=False)
    family: str
    modes: tuple

    def __len__(self) -> int:
        return len(self.modes)

    def __getitem__(self, item):
        return self.modes[item]

    def __iter__(self):
        return iter(self.modes)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return np.array([mode.frequency_hz for mode in self.modes])

    def summary(self) -> dict[str, Any]:
        return {"family": self.family, "count": len(self.modes)}

    def details(self) -> dict[str, Any]:
        return {"modes": [mode.to_dict() for mode in self.modes]}

    def to_table(self) -> Table:
        return _mode_table(self.modes)

    def shape_table(self, points: int = 201) -> Table:
        """Truss and blanket shapes of every mode along the truss (flexural and torsional families)."""
        length = self.array.truss.length
        x = np.linspace(0.0, length, points)
        columns = [("x_over_l", "", "position along the truss x/L")]
        data: list[Any] = [x / length]
        for mode in self.modes:
            columns += [
                (f"mode{mode.index}_truss", "", f"{self.family} mode {mode.index}: truss shape"),
                (f"mode{mode.index}_blanket", "", f"{self.family} mode {mode.index}: blanket shape"),
            ]
            data += [mode.truss_shape(x), mode.blanket_shape(x)]
        return Table.of(columns, data)

    def plot(self, ax: Any = None) -> Any:
        """Mode shapes along the array (Figs. 7-9)."""
        return mode_plots.plot_mode_set(self, axes=ax)


def _mode_table(modes) -> Table:
    def column(name: str) -> list[Any]:
        return [getattr(mode, name, None) for mode in modes]

    return Table.of(
        [
            ("family", "", "mode family"),
            ("index", "", "order within the family"),
            ("frequency_hz", "Hz", "natural frequency"),
            ("period_s", "s", "period"),
            ("multiplicity", "", "modes sharing the frequency"),
            ("m", "", "blanket mode axial order (Eq. 20)"),
            ("n", "", "blanket mode transverse order"),
        ],
        [
            column("family"),
            column("index"),
            [mode.frequency_hz for mode in modes],
            [1.0 / mode.frequency_hz for mode in modes],
            column("multiplicity"),
            column("axial_order"),
            column("transverse_order"),
        ],
    )


@dataclass(frozen=True)
class FreeVibration(Result):
    """All three mode families of an array and its buckling loads (Eqs. 14-20)."""

    array: SolarArray = field(repr=False)
    flexural: ModeSet
    torsional: ModeSet
    blanket: ModeSet
    buckling_loads: tuple[float, ...]

    @property
    def axial_load(self) -> float:
        """P [N]."""
        return self.array.truss.axial_load

    def sorted_modes(self) -> list:
        """Every mode of every family, by increasing frequency."""
        return sorted([*self.flexural, *self.torsional, *self.blanket], key=lambda mode: mode.omega_rad_s)

    def summary(self) -> dict[str, Any]:
        return {
            "euler_buckling_load_n": self.buckling_loads[0],
            "buckling_loads_n": list(self.buckling_loads),
            "axial_load_n": self.axial_load,
            "load_ratio": self.axial_load / self.buckling_loads[0],
            "buckling_load_n": self.array.buckling_load,
            "buckling_load_ratio": self.axial_load / self.array.buckling_load,
        }

    def details(self) -> dict[str, Any]:
        return {"modes": [mode.to_dict() for mode in self.sorted_modes()]}

    def to_table(self) -> Table:
        return _mode_table(self.sorted_modes())

    def plot(self, ax: Any = None) -> Any:
        """Mode shapes of the three families (one column of panels per family)."""
        return mode_plots.plot_free_vibration(self, axes=ax)


def free_vibration(
    array: SolarArray, *, count: int | None = None, below_hz: float | None = None, buckling_orders: int = 3
) -> FreeVibration:
    """Flexural, torsional and blanket modes and the buckling loads of Eq. (14).

    Parameters
    ----------
    array : SolarArray
    count : int, optional
        The first ``count`` modes of *each* family (Figs. 7-9 show three each; the default).
    below_hz : float, optional
        Every mode of every family below this frequency [Hz].
    buckling_orders : int, optional
        Number of Euler loads n = 1, 2, ... to report.
    """
    if count is None and below_hz is None:
        count = 3
    buckling_orders = validation.integer(buckling_orders, "buckling_orders", 1, 1000)
    return FreeVibration(
        array=array,
        flexural=flexural_modes(array, count=count, below_hz=below_hz),
        torsional=torsional_modes(array, count=count, below_hz=below_hz),
        blanket=blanket_modes(array, count=count, below_hz=below_hz),
        buckling_loads=tuple(array.truss.buckling_load(order) for order in range(1, buckling_orders + 1)),
    )
