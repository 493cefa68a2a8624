"""Free vibration of the split-blanket array: flexural, torsional and blanket modes (Eqs. 14-20).

Three families (Johnston & Thornton, "Vibration Modes"):

* flexural: truss bending with preload P, both blankets as one string, spreader-bar mass
  (Eqs. 15-16);
* torsional: truss torsion, blankets twisting as w = y Lambda(x), spreader-bar inertia
  (Eqs. 17-18);
* blanket: membrane modes with truss and spreader bar at rest (Eqs. 19-20).

Roots of Eqs. (16) and (18) are found by :mod:`thermovib.structure.roots`: an exact eigenvalue
count (Wittrick-Williams) isolates each one, and it is refined on the frequency equation with
its denominators cleared. The cleared equations used here are

    g_flex(omega) = sin(kL) [EI Phi'''(L) + P Phi'(L) + M_s omega^2 Phi(L)] - 2 b F_x k cos(kL) Phi(L)
    g_tors(omega) = sin(kL) [GJ beta cos(beta L) - I_s omega^2 sin(beta L)] + F_I k cos(kL) sin(beta L)

with k = sqrt(sigma_sb / F_x) omega (blanket), beta = sqrt(I_x / GJ) omega (truss torsion),
F_I = (2/3) F_x [(b + a)^3 - a^3], and Phi = D_2 phi the flexural shape of Eq. (15a) multiplied
by D_2 (which clears the D_1 / D_2 of Eq. 15a). The blanket force on the spreader bar is
2 b F_x, as in Eq. (9a); Eq. (16) writes it as P, which equals 2 b F_x in equilibrium.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from thermovib import checks
from thermovib.config import SolarArray, Truss
from thermovib.errors import InputError
from thermovib.structure.roots import Eigenvalue, eigenvalues_below, first_eigenvalues

Family = Literal["flexural", "torsional", "blanket"]

# First clamped-clamped beam eigenvalue (lambda L)^2 = 4.730040745^2 (Blevins, Table 8-1).
_CLAMPED_CLAMPED_LAMBDA_SQUARED = 4.730040744862704**2


# --------------------------------------------------------------------------------------------
# Flexure: Eq. (15)
# --------------------------------------------------------------------------------------------

def beam_wavenumbers(truss: Truss, omega):
    """delta and epsilon of Eq. (15d) [1/m]: the roots of EI r^4 + P r^2 - m_x omega^2 = 0.

    Uses the corrected Eq. (15d) of NOTES.md,
    delta, epsilon = sqrt{ P/(2 EI) [ sqrt(1 + 4 m_x omega^2 EI / P^2) +- 1 ] },
    written as delta^2 = (R + P)/(2 EI), epsilon^2 = 2 m_x omega^2 / (R + P) with
    R = sqrt(P^2 + 4 m_x omega^2 EI), which is free of cancellation and valid for P = 0.
    """
    omega = np.asarray(omega, dtype=float)
    load, stiffness, mass = truss.axial_load, truss.flexural_stiffness, truss.mass_per_length
    discriminant = np.sqrt(load * load + 4.0 * mass * omega * omega * stiffness)
    delta = np.sqrt((discriminant + load) / (2.0 * stiffness))
    epsilon = np.sqrt(2.0 * mass * omega * omega / (discriminant + load))
    return delta, epsilon


def _sinhc(epsilon, x):
    """sinh(epsilon x) / epsilon, equal to x in the limit epsilon -> 0."""
    product = epsilon * x
    safe = np.where(np.abs(product) > 1e-8, epsilon, 1.0)
    return np.where(np.abs(product) > 1e-8, np.sinh(product) / safe, x * (1.0 + product * product / 6.0))


def _beam_basis(delta, epsilon, x):
    """Basis [sin dx, cos dx, sinh(ex)/e, cosh ex] and derivatives 0..3, shape (4 orders, 4 functions, ...)."""
    delta, epsilon, x = np.broadcast_arrays(delta, epsilon, x)
    sin, cos = np.sin(delta * x), np.cos(delta * x)
    sinh_e, cosh = _sinhc(epsilon, x), np.cosh(epsilon * x)
    e2 = epsilon * epsilon
    return np.array(
        [
            [sin, cos, sinh_e, cosh],
            [delta * cos, -delta * sin, cosh, e2 * sinh_e],
            [-delta**2 * sin, -delta**2 * cos, e2 * sinh_e, e2 * cosh],
            [-delta**3 * cos, delta**3 * sin, e2 * cosh, e2 * e2 * sinh_e],
        ]
    )


def _flexural_shape(truss: Truss, omega, x):
    """Phi = D2 * phi (Eq. 15a) and its derivatives 0..3 at x, shape (4 orders, ...).

    D1 sin(dx) - D2 cos(dx) - D1 (d/e) sinh(ex) + D2 cosh(ex) written with the identity
    sinh(eL) cosh(ex) - cosh(eL) sinh(ex) = sinh(e(L - x)) as
    D1 sin(dx) - D2 cos(dx) - d^3 cos(dL) sinh(ex)/e + d^2 sin(dL) cosh(ex) + d e^2 sinh(e(L-x))/e:
    the printed form cancels terms of size cosh(eL) (e^23 for a slender truss's eighth mode),
    which put the roots of Eq. (16) off by ~1e-7; this form has no such cancellation.
    """
    delta, epsilon = beam_wavenumbers(truss, omega)
    length = truss.length
    delta, epsilon, x = np.broadcast_arrays(delta, epsilon, np.asarray(x, dtype=float))
    d1 = delta**2 * np.cos(delta * length) + epsilon**2 * np.cosh(epsilon * length)  # Eq. (15c)
    d2 = delta**2 * np.sin(delta * length) + delta * epsilon**2 * _sinhc(epsilon, length)
    sin, cos = np.sin(delta * x), np.cos(delta * x)
    trig, trig_slope = d1 * sin - d2 * cos, delta * (d1 * cos + d2 * sin)
    along, cosh = _sinhc(epsilon, x), np.cosh(epsilon * x)
    back, cosh_back = _sinhc(epsilon, length - x), np.cosh(epsilon * (length - x))
    near = -delta**3 * np.cos(delta * length)  # coefficient of sinh(ex)/e
    far = delta**2 * np.sin(delta * length)  # coefficient of cosh(ex)
    tail = delta * epsilon**2  # coefficient of sinh(e(L-x))/e
    e2 = epsilon * epsilon
    return np.array([
        trig + near * along + far * cosh + tail * back,
        trig_slope + near * cosh + far * e2 * along - tail * cosh_back,
        -delta**2 * trig + e2 * (near * along + far * cosh + tail * back),
        -delta**2 * trig_slope + e2 * (near * cosh + far * e2 * along - tail * cosh_back),
    ])


def flexural_frequency_function(array: SolarArray, omega):
    """Eq. (16) with denominators cleared: zero exactly at the flexural natural frequencies.

    Parameters
    ----------
    array : SolarArray
    omega : array_like
        Circular frequency [rad/s], > 0.

    Returns
    -------
    numpy.ndarray
        g_flex(omega) [N m^-2 scale; only its zeros matter]; entire in omega (no poles).
    """
    truss, blanket = array.truss, array.blanket
    omega = np.asarray(omega, dtype=float)
    shape, slope, _, third = _flexural_shape(truss, omega, truss.length)
    wavenumber = blanket.wave_slowness * omega
    kl = wavenumber * truss.length
    return (
        np.sin(kl) * (truss.flexural_stiffness * third + truss.axial_load * slope
                      + array.spreader_bar.mass * omega**2 * shape)
        - blanket.total_tension * wavenumber * np.cos(kl) * shape
    )


def _beam_element_stiffness(truss: Truss, omega: float, length: float) -> np.ndarray:
    """Exact dynamic stiffness (4x4) of a beam element with preload P, DOFs [w0, w0', w1, w1'].

    It is the Hessian of (1/2) integral (EI w''^2 - P w'^2 - m_x omega^2 w^2) dx over the exact
    solutions of Eq. (5) (no thermal moment) with the given end values.
    """
    delta, epsilon = beam_wavenumbers(truss, omega)
    start, end = _beam_basis(delta, epsilon, 0.0), _beam_basis(delta, epsilon, length)
    stiffness, load = truss.flexural_stiffness, truss.axial_load
    displacements = np.array([start[0], start[1], end[0], end[1]])
    forces = np.array(
        [
            stiffness * start[3] + load * start[1],
            -stiffness * start[2],
            -(stiffness * end[3] + load * end[1]),
            stiffness * end[2],
        ]
    )
    matrix = np.linalg.solve(displacements.T, forces.T).T
    return 0.5 * (matrix + matrix.T)


def _elements_needed(truss: Truss, omega: float) -> int:
    """Number of beam elements such that no element has a clamped-clamped mode below omega.

    Uses the rigorous lower bound omega_cc^2(P) >= omega_cc^2(0) (1 - P / P_cc): the fundamental
    omega^2 of a clamped-clamped element is a minimum of Rayleigh quotients affine in P, hence
    concave in P, and it vanishes at the clamped-clamped buckling load P_cc = 4 pi^2 EI / l^2.
    """
    count = 1
    while True:
        length = truss.length / count
        bound_squared = (_CLAMPED_CLAMPED_LAMBDA_SQUARED / length**2) ** 2 * (
            truss.flexural_stiffness / truss.mass_per_length
        ) * (1.0 - truss.axial_load * length**2 / (4.0 * math.pi**2 * truss.flexural_stiffness))
        if omega * omega < 0.8 * bound_squared:
            return count
        count += 1


def _string_fixed_count(kl: float) -> int:
    """Fixed-fixed string natural frequencies below omega: the n >= 1 with n pi < k L."""
    nearest = round(kl / math.pi)
    if nearest >= 1 and abs(kl / math.pi - nearest) < 1e-9:
        # On a pole to rounding: take the side that tan(kL), hence the cot term of s{K}, sees.
        return nearest if math.tan(kl) > 0.0 else nearest - 1
    return max(math.ceil(kl / math.pi) - 1, 0)


def flexural_eigenvalue_count(array: SolarArray, omega: float) -> int:
    """Number of flexural natural frequencies strictly below ``omega`` (Wittrick-Williams).

    J = J0 + s{K}: J0 counts the fixed-fixed blanket-string frequencies below omega (the truss
    elements are short enough to have none), and s{K} is the number of negative eigenvalues of
    the assembled exact dynamic stiffness of truss elements, blanket string and spreader bar.
    """
    if omega <= 0:
        return 0
    truss, blanket = array.truss, array.blanket
    count = _elements_needed(truss, omega)
    element = _beam_element_stiffness(truss, omega, truss.length / count)
    size = 2 * count
    assembled = np.zeros((size + 2, size + 2))
    for index in range(count):
        window = slice(2 * index, 2 * index + 4)
        assembled[window, window] += element
    assembled = assembled[2:, 2:]  # clamped base, Eq. (11a)
    kl = blanket.wave_slowness * omega * truss.length
    wavenumber = blanket.wave_slowness * omega
    # Both blankets as one string of tension 2 b F_x (y-independent flexural motion), Eq. (9a).
    tip_term = blanket.total_tension * wavenumber / math.tan(kl) - array.spreader_bar.mass * omega**2
    # The cot term is unbounded near the string poles; added to the matrix it would swamp the
    # other eigenvalues in rounding (eigvalsh is accurate to eps ||K||). Count instead with the
    # Schur complement on the tip displacement (Sylvester's law of inertia):
    # s{K} = s{K_r} + [tip stiffness - c^T K_r^-1 c < 0], K_r the truss with its tip held.
    held = np.delete(np.delete(assembled, -2, axis=0), -2, axis=1)
    coupling = np.delete(assembled[:, -2], -2)
    schur = assembled[-2, -2] + tip_term - coupling @ np.linalg.solve(held, coupling)
    negative = int(np.sum(np.linalg.eigvalsh(held) < 0.0)) + int(schur < 0.0)
    return _string_fixed_count(kl) + negative


# --------------------------------------------------------------------------------------------
# Torsion: Eqs. (17)-(18)
# --------------------------------------------------------------------------------------------

def torsional_frequency_function(array: SolarArray, omega):
    """Eq. (18) with denominators cleared (multiplied by sin kL): zero at the torsional frequencies."""
    truss, blanket = array.truss, array.blanket
    omega = np.asarray(omega, dtype=float)
    beta_l = math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * omega * truss.length
    wavenumber = blanket.wave_slowness * omega
    kl = wavenumber * truss.length
    return np.sin(kl) * (
        truss.torsional_stiffness * beta_l / truss.length * np.cos(beta_l)
        - array.spreader_bar.inertia * omega**2 * np.sin(beta_l)
    ) + blanket.torsional_tension * wavenumber * np.cos(kl) * np.sin(beta_l)


def torsional_eigenvalue_count(array: SolarArray, omega: float) -> int:
    """Number of torsional natural frequencies strictly below ``omega`` (Wittrick-Williams).

    Members: the truss as a torsion rod and the blanket pair as a rotational string, both fixed
    at the base and joined at the spreader bar; J0 counts their fixed-fixed frequencies and s{K}
    the sign of the tip dynamic stiffness GJ beta cot(beta L) + F_I k cot(k L) - I_s omega^2.
    """
    if omega <= 0:
        return 0
    truss, blanket = array.truss, array.blanket
    beta = math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * omega
    wavenumber = blanket.wave_slowness * omega
    tip = (
        truss.torsional_stiffness * beta / math.tan(beta * truss.length)
        + blanket.torsional_tension * wavenumber / math.tan(wavenumber * truss.length)
        - array.spreader_bar.inertia * omega**2
    )
    return _string_fixed_count(beta * truss.length) + _string_fixed_count(wavenumber * truss.length) + int(tip < 0)


_FAMILY_EQUATIONS = {
    "flexural": (flexural_eigenvalue_count, flexural_frequency_function),
    "torsional": (torsional_eigenvalue_count, torsional_frequency_function),
}


# --------------------------------------------------------------------------------------------
# Mode objects
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _TrussMode:
    """What flexural and torsional modes share: the array, omega, order and multiplicity."""

    array: SolarArray = field(repr=False)
    omega: float
    index: int
    multiplicity: int = 1

    @property
    def frequency_hz(self) -> float:
        """Natural frequency f = omega / 2 pi [Hz]."""
        return self.omega / (2.0 * math.pi)

    def to_dict(self) -> dict[str, Any]:
        return {"family": self.family, "index": self.index, "frequency_hz": self.frequency_hz,
                "period_s": 1.0 / self.frequency_hz, "omega_rad_s": self.omega,
                "multiplicity": self.multiplicity}


@dataclass(frozen=True)
class FlexuralMode(_TrussMode):
    """A flexural mode (Eq. 15): truss shape phi(x) and blanket shape psi(x), phi(L) = 1.

    Attributes
    ----------
    omega : float
        Natural circular frequency [rad/s].
    index : int
        1-based order within the family.
    multiplicity : int
        Number of modes sharing the frequency (1 unless the count found a repeated root).
    """

    family: str = "flexural"

    def truss_shape(self, x, derivative: int = 0) -> np.ndarray:
        """phi^(derivative)(x) of Eq. (15a), normalised to phi(L) = 1 [m^-derivative]."""
        if derivative not in (0, 1, 2, 3):
            raise InputError(f"derivative = {derivative}: must be 0, 1, 2 or 3")
        truss = self.array.truss
        tip = float(_flexural_shape(truss, self.omega, truss.length)[0])
        return _flexural_shape(truss, self.omega, x)[derivative] / tip

    def blanket_shape(self, x, derivative: int = 0) -> np.ndarray:
        """psi^(derivative)(x) of Eq. (15b) with phi(L) = 1."""
        if derivative not in (0, 1, 2):
            raise InputError(f"derivative = {derivative}: must be 0, 1 or 2")
        wavenumber = self.array.blanket.wave_slowness * self.omega
        x = np.asarray(x, dtype=float)
        base = [np.sin(wavenumber * x), wavenumber * np.cos(wavenumber * x), -wavenumber**2 * np.sin(wavenumber * x)]
        return base[derivative] / math.sin(wavenumber * self.array.truss.length)

@dataclass(frozen=True)
class TorsionalMode(_TrussMode):
    """A torsional mode (Eq. 17): truss twist Gamma(x) = sin(beta x), blanket Lambda(x).

    Normalisation as printed in Eq. (17): Gamma(x) = sin(sqrt(I_x/GJ) omega x) (with the omega
    that NOTES.md restores), Lambda(L) = Gamma(L).
    """

    family: str = "torsional"

    @property
    def truss_wavenumber(self) -> float:
        """beta = sqrt(I_x / GJ) omega [1/m]."""
        truss = self.array.truss
        return math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * self.omega

    @property
    def blanket_wavenumber(self) -> float:
        """k = sqrt(sigma_sb / F_x) omega [1/m]."""
        return self.array.blanket.wave_slowness * self.omega

    def truss_shape(self, x, derivative: int = 0) -> np.ndarray:
        """Gamma^(derivative)(x) of Eq. (17a) [rad m^-derivative]."""
        if derivative not in (0, 1, 2):
            raise InputError(f"derivative = {derivative}: must be 0, 1 or 2")
        beta, x = self.truss_wavenumber, np.asarray(x, dtype=float)
        return [np.sin(beta * x), beta * np.cos(beta * x), -beta**2 * np.sin(beta * x)][derivative]

    def blanket_shape(self, x, derivative: int = 0) -> np.ndarray:
        """Lambda^(derivative)(x) of Eq. (17b) [rad m^-derivative]."""
        if derivative not in (0, 1, 2):
            raise InputError(f"derivative = {derivative}: must be 0, 1 or 2")
        k, x = self.blanket_wavenumber, np.asarray(x, dtype=float)
        length = self.array.truss.length
        scale = math.sin(self.truss_wavenumber * length) / math.sin(k * length)
        return scale * [np.sin(k * x), k * np.cos(k * x), -k**2 * np.sin(k * x)][derivative]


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
    omega: float
    index: int
    axial_order: int
    transverse_order: int
    multiplicity: int
    family: str = "blanket"

    @property
    def frequency_hz(self) -> float:
        return self.omega / (2.0 * math.pi)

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
        return {"family": self.family, "index": self.index, "frequency_hz": self.frequency_hz,
                "period_s": 1.0 / self.frequency_hz, "omega_rad_s": self.omega,
                "m": self.axial_order, "n": self.transverse_order, "multiplicity": self.multiplicity}


def blanket_frequency(array: SolarArray, axial_order, transverse_order):
    """omega_mn of Eq. (20) [rad/s]."""
    blanket, length = array.blanket, array.truss.length
    m = np.asarray(axial_order, dtype=float)
    n = np.asarray(transverse_order, dtype=float)
    return math.pi * np.sqrt(
        m**2 * blanket.tension_x / (length**2 * blanket.mass_per_area)
        + n**2 * blanket.tension_y / (blanket.width**2 * blanket.mass_per_area)
    )


def _blanket_multiplicity(transverse_order: int) -> int:
    return 1 if transverse_order % 2 == 1 else 2


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------

def _check_selection(count: int | None, below_hz: float | None) -> None:
    if (count is None) == (below_hz is None):
        raise InputError("give exactly one of count (the first N modes) and below_hz (all modes below f_max)")
    if count is not None:
        checks.integer(count, "count", 1)
    if below_hz is not None and not (isinstance(below_hz, (int, float)) and math.isfinite(below_hz) and below_hz > 0):
        raise InputError(f"below_hz = {below_hz!r}: must be a finite frequency > 0 Hz")


def _guess(array: SolarArray) -> float:
    """A frequency near the first mode [rad/s] to start the search from."""
    return math.pi / array.truss.length * min(
        math.sqrt(array.blanket.tension_x / array.blanket.mass_per_area),
        math.sqrt(array.truss.torsional_stiffness / array.truss.torsional_inertia_per_length),
    )


@functools.lru_cache(maxsize=256)
def _certified_cached(array: SolarArray, family: str, count: int | None, below_hz: float | None) -> tuple[Eigenvalue, ...]:
    count_fn, characteristic = _FAMILY_EQUATIONS[family]
    count_at = lambda omega: count_fn(array, omega)
    equation = lambda omega: float(characteristic(array, omega))
    if count is not None:
        return tuple(first_eigenvalues(count_at, equation, count, _guess(array)))
    return tuple(eigenvalues_below(count_at, equation, 2.0 * math.pi * below_hz))


def _certified(array, family: str, count, below_hz) -> list[Eigenvalue]:
    """Certified eigenvalues of a family; cached, since the arrays are immutable and hashable."""
    return list(_certified_cached(array, family, count, below_hz))


def _expand(roots: list[Eigenvalue], limit: int | None):
    index = 0
    for root in roots:
        for _ in range(root.multiplicity):
            index += 1
            if limit is not None and index > limit:
                return
            yield index, root


def flexural_modes(array: SolarArray, *, count: int | None = None, below_hz: float | None = None) -> "ModeSet":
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
    roots = _certified(array, "flexural", count, below_hz)
    modes = [FlexuralMode(array, root.omega, index, root.multiplicity) for index, root in _expand(roots, count)]
    return ModeSet("flexural", tuple(modes), array.to_dict())


def torsional_modes(array: SolarArray, *, count: int | None = None, below_hz: float | None = None) -> "ModeSet":
    """Torsional modes of the array (Eqs. 17-18): the first ``count``, or all below ``below_hz``.

    See :func:`flexural_modes` for the parameters and guarantees.
    """
    _check_selection(count, below_hz)
    roots = _certified(array, "torsional", count, below_hz)
    modes = [TorsionalMode(array, root.omega, index, root.multiplicity) for index, root in _expand(roots, count)]
    return ModeSet("torsional", tuple(modes), array.to_dict())


def blanket_modes(array: SolarArray, *, count: int | None = None, below_hz: float | None = None) -> "ModeSet":
    """Solar-blanket membrane modes (Eq. 20), each (m, n) once with its multiplicity.

    ``count`` selects the lowest ``count`` distinct (m, n) pairs; ``below_hz`` every pair with
    f_mn < below_hz.
    """
    _check_selection(count, below_hz)
    blanket, length = array.blanket, array.truss.length
    axial = math.pi / length * math.sqrt(blanket.tension_x / blanket.mass_per_area)
    transverse = math.pi / blanket.width * math.sqrt(blanket.tension_y / blanket.mass_per_area)
    if below_hz is not None:
        omega_max = 2.0 * math.pi * below_hz
    else:
        # Enough pairs: the count-th lowest omega is at most max(count * axial, axial + count * transverse).
        omega_max = max(count * axial, axial + count * transverse) * (1 + 1e-12)
    pairs = []
    for m in range(1, int(omega_max / axial) + 2):
        for n in range(0, int(omega_max / transverse) + 2):
            omega = float(blanket_frequency(array, m, n))
            if omega > omega_max:
                break
            pairs.append((omega, m, n))
    pairs.sort()
    if below_hz is not None:
        pairs = [p for p in pairs if p[0] < omega_max]
    else:
        pairs = pairs[:count]
    modes = tuple(
        BlanketMode(array, omega, index, m, n, _blanket_multiplicity(n))
        for index, (omega, m, n) in enumerate(pairs, start=1)
    )
    return ModeSet("blanket", modes, array.to_dict())


@dataclass(frozen=True)
class ModeSet:
    """Modes of one family, in increasing frequency.

    Attributes
    ----------
    family : str
        "flexural", "torsional" or "blanket".
    modes : tuple
        The mode objects.
    case : dict
        The full case they came from.
    """

    family: str
    modes: tuple
    case: dict[str, Any] = field(repr=False, default_factory=dict)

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

    def to_dict(self) -> dict[str, Any]:
        from thermovib.results import provenance

        return {"family": self.family, "modes": [mode.to_dict() for mode in self.modes], **provenance(self.case)}

    def plot(self, axes=None):
        """Mode shapes along the array (Figs. 7-9); returns the matplotlib Figure."""
        from thermovib.plotting.modes import plot_mode_set

        return plot_mode_set(self, axes=axes)


@dataclass(frozen=True)
class FreeVibration:
    """All three mode families of an array and its buckling loads (Eqs. 14-20)."""

    flexural: ModeSet
    torsional: ModeSet
    blanket: ModeSet
    buckling_loads: tuple[float, ...]
    axial_load: float
    case: dict[str, Any] = field(repr=False, default_factory=dict)

    def sorted_modes(self) -> list:
        """Every mode of every family, by increasing frequency."""
        return sorted([*self.flexural, *self.torsional, *self.blanket], key=lambda mode: mode.omega)

    def to_dict(self) -> dict[str, Any]:
        from thermovib.results import provenance

        return {
            "modes": [mode.to_dict() for mode in self.sorted_modes()],
            "euler_buckling_load_n": self.buckling_loads[0],
            "buckling_loads_n": list(self.buckling_loads),
            "axial_load_n": self.axial_load,
            "load_ratio": self.axial_load / self.buckling_loads[0],
            **provenance(self.case),
        }

    def plot(self):
        """Mode shapes of the three families; returns a list of matplotlib Figures."""
        return [self.flexural.plot(), self.torsional.plot(), self.blanket.plot()]


def free_vibration(array: SolarArray, *, count: int | None = None, below_hz: float | None = None,
                   buckling_orders: int = 3) -> FreeVibration:
    """Flexural, torsional and blanket modes and the buckling loads of Eq. (14).

    Parameters
    ----------
    array : SolarArray
    count : int, optional
        The first ``count`` modes of *each* family (Figs. 7-9 show three each).
    below_hz : float, optional
        Every mode of every family below this frequency [Hz].
    buckling_orders : int, optional
        Number of Euler loads n = 1, 2, ... to report.
    """
    if count is None and below_hz is None:
        count = 3
    return FreeVibration(
        flexural=flexural_modes(array, count=count, below_hz=below_hz),
        torsional=torsional_modes(array, count=count, below_hz=below_hz),
        blanket=blanket_modes(array, count=count, below_hz=below_hz),
        buckling_loads=tuple(array.truss.buckling_load(order) for order in range(1, buckling_orders + 1)),
        axial_load=array.truss.axial_load,
        case=array.to_dict(),
    )
