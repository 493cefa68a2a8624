"""The frequency equations of the split-blanket array (Eqs. 15-18, 20) and their eigenvalue counts, on arrays.

Every function takes a parameter bundle (:class:`FlexuralParameters`, :class:`TorsionalParameters`)
whose fields are arrays of designs, and circular frequencies omega [rad/s] broadcast with them.
The analyses of one array use a bundle of one design; the batch engine one of thousands.

Flexure (Eqs. 15-16)
    The truss shape phi of Eq. (15a) is used multiplied by D_2 (Phi = D_2 phi), which clears the
    D_1 / D_2 of Eq. (15a), and written without cancellation (see :func:`flexural_shape`). The
    frequency equation (16) is solved with its blanket denominator sin(kL) cleared,

        g_flex(omega) = sin(kL) [EI Phi'''(L) + P Phi'(L) + M_s omega^2 Phi(L)] - 2 b F_x k cos(kL) Phi(L),

    k = sqrt(sigma_sb / F_x) omega. The blanket force on the spreader bar is 2 b F_x, as in
    Eq. (9a); Eq. (16) writes it as P, which equals 2 b F_x in equilibrium.

Torsion (Eqs. 17-18)
    Gamma(x) = sin(beta x), beta = sqrt(I_x / GJ) omega (Eq. 17a with the omega the printed
    equation lacks), and Eq. (18) cleared:

        g_tors(omega) = sin(kL) [GJ beta cos(beta L) - I_s omega^2 sin(beta L)] + F_I k cos(kL) sin(beta L),

    F_I = (2/3) F_x [(b + a)^3 - a^3].

Eigenvalue counts
    J(omega), the number of natural frequencies strictly below omega, by the Wittrick-Williams
    algorithm (Q. J. Mech. Appl. Math. 24, 1971, 263-284): J = J_0 + s{K}, J_0 the fixed-end
    frequencies of the members below omega and s{K} the negative eigenvalues of the exact
    dynamic stiffness at the joints. :mod:`thermovib.structure.roots` isolates each root with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from thermovib.config import SolarArray
from thermovib.designs import DesignBatch

# First clamped-clamped beam eigenvalue (lambda L)^2 = 4.730040745^2 (Blevins, Formulas for
# Natural Frequency and Mode Shape, Table 8-1).
_CLAMPED_CLAMPED_LAMBDA_SQUARED = 4.730040744862704**2
# First clamped-pinned beam eigenvalue lambda L (Blevins, Table 8-1).
_CLAMPED_PINNED_LAMBDA = 3.926602312047919
# Clamped-pinned Euler buckling: the first positive root of tan(x) = x, P_cp = (x / L)^2 EI
# (Timoshenko and Gere, Theory of Elastic Stability, 2.4).
_CLAMPED_PINNED_BUCKLING = 4.493409457909064
# |sin(beta L)| below which a torsional mode's spreader bar is at rest (Eq. 17b is then 0/0).
_TIP_AT_REST = 1e-8


class _Bundle:
    """Arrays of designs, one per field; subsets and column views keep the same type."""

    def _names(self) -> list[str]:
        return [spec.name for spec in fields(self)]  # type: ignore[arg-type]

    def take(self, index: Any) -> Any:
        """The designs at ``index``."""
        return type(self)(**{name: getattr(self, name)[index] for name in self._names()})

    def column(self) -> Any:
        """Every field reshaped to (n, 1), to broadcast against a grid of shape (n, points)."""
        return type(self)(**{name: np.asarray(getattr(self, name))[:, None] for name in self._names()})

    @property
    def size(self) -> int:
        return int(np.size(getattr(self, self._names()[0])))


@dataclass(frozen=True)
class FlexuralParameters(_Bundle):
    """What Eqs. (15-16) need, per design [SI units].

    Attributes
    ----------
    length : L [m].  load : P [N].  mass : m_x [kg/m].  stiffness : EI [N m^2].
    tip_mass : M_s [kg].  tension : 2 b F_x, both blankets on the bar [N].
    slowness : sqrt(sigma_sb / F_x), blanket wavenumber per omega [s/m].
    """

    length: np.ndarray
    load: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    tip_mass: np.ndarray
    tension: np.ndarray
    slowness: np.ndarray

    @classmethod
    def of(cls, batch: DesignBatch) -> FlexuralParameters:
        return cls(
            length=batch["truss.length"],
            load=batch["truss.axial_load"],
            mass=batch["truss.mass_per_length"],
            stiffness=batch["truss.flexural_stiffness"],
            tip_mass=batch["spreader_bar.mass"],
            tension=2.0 * batch["blanket.width"] * batch["blanket.tension_x"],
            slowness=np.sqrt(batch["blanket.mass_per_area"] / batch["blanket.tension_x"]),
        )

    @classmethod
    def of_array(cls, array: SolarArray) -> FlexuralParameters:
        return cls.of(DesignBatch.from_array(array))


@dataclass(frozen=True)
class TorsionalParameters(_Bundle):
    """What Eqs. (17-18) need, per design [SI units].

    Attributes
    ----------
    length : L [m].  stiffness : GJ [N m^2].  torsion_slowness : sqrt(I_x / GJ) [s/m].
    tip_inertia : I_s [kg m^2].  tension : F_I = (2/3) F_x [(b+a)^3 - a^3] [N m].
    slowness : sqrt(sigma_sb / F_x) [s/m].
    """

    length: np.ndarray
    stiffness: np.ndarray
    torsion_slowness: np.ndarray
    tip_inertia: np.ndarray
    tension: np.ndarray
    slowness: np.ndarray

    @classmethod
    def of(cls, batch: DesignBatch) -> TorsionalParameters:
        separation, width = batch["blanket.separation"], batch["blanket.width"]
        return cls(
            length=batch["truss.length"],
            stiffness=batch["truss.torsional_stiffness"],
            torsion_slowness=np.sqrt(batch["truss.torsional_inertia_per_length"] / batch["truss.torsional_stiffness"]),
            tip_inertia=batch["spreader_bar.inertia"],
            tension=2.0 / 3.0 * batch["blanket.tension_x"] * ((width + separation) ** 3 - separation**3),
            slowness=np.sqrt(batch["blanket.mass_per_area"] / batch["blanket.tension_x"]),
        )

    @classmethod
    def of_array(cls, array: SolarArray) -> TorsionalParameters:
        return cls.of(DesignBatch.from_array(array))


# --------------------------------------------------------------------------------------------
# Elementary functions
# --------------------------------------------------------------------------------------------


def sincos(angle):
    """sin and cos of ``angle`` from one tangent of the half angle.

    numpy's tan is vectorised on this hardware and its sin and cos are not, so this is several
    times faster; the absolute error is ~1e-16, as good as the rounding of ``angle`` itself.
    """
    half = np.tan(0.5 * angle)
    square = half * half
    scale = 1.0 / (1.0 + square)
    return 2.0 * half * scale, (1.0 - square) * scale


def sinhc(epsilon, x):
    """sinh(epsilon x) / epsilon, equal to x in the limit epsilon x -> 0."""
    product = epsilon * x
    small = np.abs(product) < 1e-8
    if not np.any(small):
        return np.sinh(product) / epsilon
    return np.where(small, x * (1.0 + product * product / 6.0), np.sinh(product) / np.where(small, 1.0, epsilon))


def sine_squared_means(phase):
    """(1/L) int_0^L sin^2(kx) dx and (1/L) int_0^L cos^2(kx) dx for phase = kL, free of cancellation at small kL."""
    sin, cos = sincos(phase)
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = 0.5 - 0.5 * sin * cos / phase
    u2 = (2.0 * phase) ** 2  # 1/2 - sin(2kL)/(4kL) = (u - sin u)/(2u), u = 2kL
    series = u2 / 12.0 * (1.0 - u2 / 20.0 * (1.0 - u2 / 42.0 * (1.0 - u2 / 72.0)))
    sine = np.where(np.abs(phase) < 0.05, series, direct)
    return sine, 1.0 - sine


def sine_integral(wavenumber, length):
    """int_0^L sin(kx) dx = 2 sin^2(kL/2) / k, without cancellation [m]."""
    sin, _ = sincos(0.5 * wavenumber * length)
    return 2.0 * sin * sin / wavenumber


# --------------------------------------------------------------------------------------------
# Flexure: Eqs. (15)-(16)
# --------------------------------------------------------------------------------------------


def beam_wavenumbers(p: FlexuralParameters, omega):
    """delta and epsilon^2 of Eq. (15d) [1/m, 1/m^2]: the roots of EI r^4 + P r^2 - m_x omega^2 = 0.

    Eq. (15d) as printed lacks an inner square root; its correct form is
    delta, epsilon = sqrt{ P/(2 EI) [ sqrt(1 + 4 m_x omega^2 EI / P^2) +- 1 ] }, written here as
    delta^2 = (R + P)/(2 EI), epsilon^2 = 2 m_x omega^2 / (R + P), R = sqrt(P^2 + 4 m_x omega^2 EI),
    which is free of cancellation and valid for P = 0.
    """
    mass_omega2 = p.mass * omega * omega
    discriminant = np.sqrt(p.load * p.load + 4.0 * mass_omega2 * p.stiffness)
    delta = np.sqrt((discriminant + p.load) / (2.0 * p.stiffness))
    epsilon2 = 2.0 * mass_omega2 / (discriminant + p.load)
    return delta, epsilon2


def flexural_shape(p: FlexuralParameters, omega, x=None, *, orders: int = 4):
    """Phi = D_2 phi of Eq. (15a) and its derivatives [m^-k scale; only ratios matter].

    Parameters
    ----------
    p : FlexuralParameters
    omega : array_like
        Circular frequency [rad/s], broadcast with the parameters.
    x : array_like, optional
        Positions [m], broadcast with the parameters; ``None`` for the tip x = L.
    orders : {1, 4}, optional
        1 for Phi alone, 4 for Phi and its first three derivatives.

    Returns
    -------
    tuple of numpy.ndarray
        (Phi,) or (Phi, dPhi/dx, d2Phi/dx2, d3Phi/dx3).

    Notes
    -----
    Eq. (15a) times D_2 is D_1 sin(dx) - D_2 cos(dx) - D_1 (d/e) sinh(ex) + D_2 cosh(ex) with D_1,
    D_2 of Eq. (15c). With sinh(eL) cosh(ex) - cosh(eL) sinh(ex) = sinh(e(L - x)) it is written
    D_1 sin(dx) - D_2 cos(dx) - d^3 cos(dL) sinh(ex)/e + d^2 sin(dL) cosh(ex) + d e^2 sinh(e(L-x))/e:
    the printed form cancels terms of size cosh(eL) (e^23 for a slender truss's eighth mode),
    which would put the roots of Eq. (16) off by ~1e-7; this form has no such cancellation.
    The curvature vanishes at the tip for every omega (the moment-free tip of Eq. 11a, which
    D_1 / D_2 enforces).
    """
    delta, epsilon2 = beam_wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    length = p.length
    sin_dl, cos_dl = sincos(delta * length)
    sinh_el, cosh_el = sinhc(epsilon, length), np.cosh(epsilon * length)
    delta2 = delta * delta
    d1 = delta2 * cos_dl + epsilon2 * cosh_el  # Eq. (15c)
    d2 = delta2 * sin_dl + delta * epsilon2 * sinh_el
    near = -delta2 * delta * cos_dl  # coefficient of sinh(ex)/e
    far = delta2 * sin_dl  # coefficient of cosh(ex)
    tail = delta * epsilon2  # coefficient of sinh(e(L - x))/e
    if x is None:
        sin, cos, along, cosh, back = sin_dl, cos_dl, sinh_el, cosh_el, 0.0
    else:
        sin, cos = sincos(delta * x)
        along, cosh = sinhc(epsilon, x), np.cosh(epsilon * x)
        back = sinhc(epsilon, length - x)
    trig = d1 * sin - d2 * cos
    hyperbolic = near * along + far * cosh + tail * back
    if orders == 1:
        return (trig + hyperbolic,)
    cosh_back = 1.0 if x is None else np.cosh(epsilon * (length - x))
    trig_slope = delta * (d1 * cos + d2 * sin)
    hyperbolic_slope = near * cosh + far * epsilon2 * along - tail * cosh_back
    return (
        trig + hyperbolic,
        trig_slope + hyperbolic_slope,
        -delta2 * trig + epsilon2 * hyperbolic,
        -delta2 * trig_slope + epsilon2 * hyperbolic_slope,
    )


def flexural_equation(p: FlexuralParameters, omega):
    """g_flex(omega): Eq. (16) with its denominator cleared; entire in omega, zero at the flexural frequencies.

    The tip values of Phi are those of :func:`flexural_tip` (the terms of :func:`flexural_shape`
    at x = L, collected), with the truss shear written through the invariants of Eq. (15d),
    r = delta^2 - epsilon^2 = P / EI and q = delta^2 epsilon^2 = m_x omega^2 / EI:

        EI Phi'''(L) + P Phi'(L) = EI [-delta (2 q + (r^2 + 2 q) cos(dL) cosh(eL)) + q r sin(dL) sinh(eL)/e],
        Phi(L) = sqrt(r^2 + 4 q) [cosh(eL) sin(dL) - delta sinh(eL)/e cos(dL)],

    the same function as from :func:`flexural_tip` (no term cancels: r^2 + 2 q = delta^4 + epsilon^4),
    in about two thirds of the operations: the root solvers evaluate it most.
    """
    omega2 = omega * omega
    ratio = p.load / p.stiffness  # r
    inertia = p.mass / p.stiffness * omega2  # q
    total = np.sqrt(ratio * ratio + 4.0 * inertia)  # delta^2 + epsilon^2
    twice_delta2 = total + ratio
    delta = np.sqrt(0.5 * twice_delta2)
    epsilon2 = 2.0 * inertia / twice_delta2  # q / delta^2, as in beam_wavenumbers
    epsilon = np.sqrt(epsilon2)
    length = p.length
    sin_d, cos_d = sincos(delta * length)
    sinh_e, cosh_e = sinhc(epsilon, length), np.cosh(epsilon * length)
    shape = total * (cosh_e * sin_d - delta * sinh_e * cos_d)
    twice_inertia = 2.0 * inertia
    shear = p.stiffness * (
        inertia * ratio * (sin_d * sinh_e)
        - delta * (twice_inertia + (ratio * ratio + twice_inertia) * (cos_d * cosh_e))
    )
    wavenumber = p.slowness * omega
    sin_k, cos_k = sincos(wavenumber * length)
    return sin_k * (shear + p.tip_mass * omega2 * shape) - p.tension * wavenumber * cos_k * shape


def flexural_blanket_amplitude(p: FlexuralParameters, omega, tip_shape):
    """c with psi(x) = c sin(kx) (Eq. 15b), c = phi(L) / sin(kL), for the truss tip value phi(L).

    The continuity psi(L) = phi(L) (Eq. 12b) holds exactly by construction. A mode exactly on a
    blanket pole (sin kL = 0) has phi(L) = 0, where the tip normalisation phi(L) = 1 of the modes
    is itself undefined; such modes are found and counted, but their shapes are not normalised.
    """
    wavenumber = p.slowness * omega
    sin_k, _ = sincos(wavenumber * p.length)
    with np.errstate(divide="ignore", invalid="ignore"):
        return tip_shape / sin_k


def _elements_needed(p: FlexuralParameters, omega) -> np.ndarray:
    """Beam elements such that no element has a clamped-clamped mode below omega.

    Uses the rigorous lower bound omega_cc^2(P) >= omega_cc^2(0) (1 - P / P_cc): the fundamental
    omega^2 of a clamped-clamped element is a minimum of Rayleigh quotients affine in P, hence
    concave in P, and it vanishes at the clamped-clamped buckling load P_cc = 4 pi^2 EI / l^2.
    """
    count = np.ones(np.shape(omega), dtype=np.int64)
    while True:
        length = p.length / count
        bound_squared = (
            (_CLAMPED_CLAMPED_LAMBDA_SQUARED / length**2) ** 2
            * (p.stiffness / p.mass)
            * (1.0 - p.load * length**2 / (4.0 * math.pi**2 * p.stiffness))
        )
        pending = omega * omega >= 0.8 * bound_squared
        if not pending.any():
            return count
        count[pending] += 1


def fixed_end_count(phase) -> np.ndarray:
    """Fixed-fixed string (or rod) natural frequencies below omega: the n >= 1 with n pi < phase.

    ``phase`` is k L (or beta L). On a pole to rounding it takes the side that tan(phase), hence
    the cot term of s{K}, sees.
    """
    ratio = phase / math.pi
    nearest = np.round(ratio)
    count = np.maximum(np.ceil(ratio) - 1.0, 0.0)
    on_pole = (nearest >= 1) & (np.abs(ratio - nearest) < 1e-9)
    if np.any(on_pole):
        count = np.where(on_pole, np.where(np.tan(phase) > 0.0, nearest, nearest - 1.0), count)
    return np.asarray(count, dtype=np.int64)


def _beam_basis(delta, epsilon, x):
    """Basis [sin dx, cos dx, sinh(ex)/e, cosh ex] and derivatives 0..3, shape (4 orders, 4 functions, ...)."""
    delta, epsilon, x = np.broadcast_arrays(delta, epsilon, x)
    sin, cos = np.sin(delta * x), np.cos(delta * x)
    sinh_e, cosh = sinhc(epsilon, x), np.cosh(epsilon * x)
    e2 = epsilon * epsilon
    return np.array(
        [
            [sin, cos, sinh_e, cosh],
            [delta * cos, -delta * sin, cosh, e2 * sinh_e],
            [-(delta**2) * sin, -(delta**2) * cos, e2 * sinh_e, e2 * cosh],
            [-(delta**3) * cos, delta**3 * sin, e2 * cosh, e2 * e2 * sinh_e],
        ]
    )


def _tip_stiffness_one_element(p: FlexuralParameters, omega):
    """Tip (w, w') dynamic stiffness of one clamped-base beam element: entries (k00, k01, k11).

    The lower-right 2x2 block of the exact element dynamic stiffness (the Hessian of
    1/2 integral (EI w''^2 - P w'^2 - m_x omega^2 w^2) dx over the exact solutions of Eq. 5)
    with the base clamped (Eq. 11a), in closed form.
    """
    delta, epsilon2 = beam_wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    sin_d, cos_d = sincos(delta * p.length)
    sinh_e, cosh_e = sinhc(epsilon, p.length), np.cosh(epsilon * p.length)
    d2 = delta * delta
    # Clamped-base solutions f_a = cos - cosh, f_b = sin - delta sinh(eps x)/eps and derivatives at L.
    fa, fa1 = cos_d - cosh_e, -delta * sin_d - epsilon2 * sinh_e
    fa2, fa3 = -d2 * cos_d - epsilon2 * cosh_e, d2 * delta * sin_d - epsilon2 * epsilon2 * sinh_e
    fb, fb1 = sin_d - delta * sinh_e, delta * (cos_d - cosh_e)
    fb2, fb3 = -d2 * sin_d - delta * epsilon2 * sinh_e, -d2 * delta * cos_d - delta * epsilon2 * cosh_e
    shear_a, shear_b = -(p.stiffness * fa3 + p.load * fa1), -(p.stiffness * fb3 + p.load * fb1)
    moment_a, moment_b = p.stiffness * fa2, p.stiffness * fb2
    determinant = fa * fb1 - fb * fa1
    k00 = (shear_a * fb1 - shear_b * fa1) / determinant
    k01 = (-shear_a * fb + shear_b * fa) / determinant
    k10 = (moment_a * fb1 - moment_b * fa1) / determinant
    k11 = (-moment_a * fb + moment_b * fa) / determinant
    return k00, 0.5 * (k01 + k10), k11


def _tip_string_and_mass(p: FlexuralParameters, omega):
    """Both blankets as one string of tension 2 b F_x (y-independent motion, Eq. 9a), and the bar."""
    wavenumber = p.slowness * omega
    return p.tension * wavenumber / np.tan(wavenumber * p.length) - p.tip_mass * omega * omega


def _assembled_negative_eigenvalues(p: FlexuralParameters, omega, elements: int):
    """s{K} of ``elements`` exact beam elements, the blanket string and the spreader bar."""
    delta, epsilon2 = beam_wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    length = p.length / elements
    start = _beam_basis(delta, epsilon, np.zeros_like(length))
    end = _beam_basis(delta, epsilon, length)
    displacements = np.array([start[0], start[1], end[0], end[1]])  # (4 dofs, 4 functions, n)
    forces = np.array(
        [
            p.stiffness * start[3] + p.load * start[1],
            -p.stiffness * start[2],
            -(p.stiffness * end[3] + p.load * end[1]),
            p.stiffness * end[2],
        ]
    )
    displacements, forces = np.moveaxis(displacements, -1, 0), np.moveaxis(forces, -1, 0)
    element = np.swapaxes(np.linalg.solve(np.swapaxes(displacements, 1, 2), np.swapaxes(forces, 1, 2)), 1, 2)
    element = 0.5 * (element + np.swapaxes(element, 1, 2))
    size = 2 * elements + 2
    assembled = np.zeros((np.size(omega), size, size))
    for index in range(elements):
        assembled[:, 2 * index : 2 * index + 4, 2 * index : 2 * index + 4] += element
    assembled = assembled[:, 2:, 2:]  # clamped base, Eq. (11a)
    # The cot term of the blanket string is unbounded near its poles; added to the matrix it
    # would swamp the other eigenvalues in rounding. Count with the Schur complement on the tip
    # displacement instead (Sylvester's law of inertia):
    # s{K} = s{K_r} + [tip stiffness - c^T K_r^-1 c < 0], K_r the truss with its tip held.
    tip = assembled.shape[1] - 2
    others = [index for index in range(assembled.shape[1]) if index != tip]
    held = assembled[:, others][:, :, others]
    coupling = assembled[:, others, tip]
    schur = (
        assembled[:, tip, tip]
        + _tip_string_and_mass(p, omega)
        - np.einsum("ni,ni->n", coupling, np.linalg.solve(held, coupling[:, :, None])[:, :, 0])
    )
    return np.sum(np.linalg.eigvalsh(held) < 0.0, axis=1) + (schur < 0)


def flexural_count(p: FlexuralParameters, omega) -> np.ndarray:
    """J(omega): flexural natural frequencies strictly below ``omega`` of every design (Wittrick-Williams).

    J_0 counts the fixed-fixed blanket-string frequencies below omega (the truss elements are
    short enough to have none), and s{K} the negative eigenvalues of the assembled exact dynamic
    stiffness of truss elements, blanket string and spreader bar.
    """
    omega = np.asarray(omega, dtype=float)
    elements = _elements_needed(p, omega)
    if np.all(elements == 1):
        k00, k01, k11 = _tip_stiffness_one_element(p, omega)
        # Schur complement on the tip displacement, as in _assembled_negative_eigenvalues. At a
        # clamped-pinned frequency of the truss k11 is 0 and the complement -inf: a count, not a failure.
        with np.errstate(divide="ignore"):
            schur = k00 + _tip_string_and_mass(p, omega) - k01 * k01 / k11
        return fixed_end_count(p.slowness * omega * p.length) + (k11 < 0) + (schur < 0)
    negative = np.empty(omega.shape, dtype=np.int64)
    for count in np.unique(elements):
        where = np.flatnonzero(elements == count)
        sub, at = (p, omega) if where.size == omega.size else (p.take(where), omega[where])
        if count == 1:
            k00, k01, k11 = _tip_stiffness_one_element(sub, at)
            # Schur complement on the tip displacement, as in _assembled_negative_eigenvalues.
            with np.errstate(divide="ignore"):  # k11 = 0 at a clamped-pinned frequency (above)
                schur = k00 + _tip_string_and_mass(sub, at) - k01 * k01 / k11
            value = (k11 < 0).astype(np.int64) + (schur < 0)
        else:
            value = _assembled_negative_eigenvalues(sub, at, int(count))
        if where.size == omega.size:
            negative[:] = value
        else:
            negative[where] = value
    return fixed_end_count(p.slowness * omega * p.length) + negative


def flexural_first_bound(p: FlexuralParameters) -> np.ndarray:
    """An upper bound of the first flexural frequency [rad/s] (interlacing).

    Holding the spreader bar (w(L) = 0) adds one constraint, so the first frequency of the array
    is at most the first of the constrained system (Rayleigh's theorem): the clamped-pinned truss
    under the compression P, at most its P = 0 value (Blevins, Table 8-1), and the fixed-fixed
    blanket string, pi / (L sqrt(sigma_sb / F_x)).
    """
    beam = (_CLAMPED_PINNED_LAMBDA / p.length) ** 2 * np.sqrt(p.stiffness / p.mass)
    return np.minimum(beam, math.pi / (p.length * p.slowness))


def flexural_second_bound(p: FlexuralParameters) -> np.ndarray:
    """A lower bound of the second flexural frequency [rad/s]: at most one lies below it (interlacing).

    Holding the spreader bar (w(L) = 0) is one constraint, so the constrained system's first
    frequency omega_c lies between the array's first and second (Rayleigh's theorem of
    constraint): omega_1 <= omega_c <= omega_2. The constrained system is the clamped-pinned
    truss under the compression P and the fixed-fixed blanket string, pi / (L sqrt(sigma_sb/F_x)).
    The truss's omega^2 is a minimum of Rayleigh quotients affine in P, hence concave in P, and
    vanishes at its buckling load P_cp = (4.4934 / L)^2 EI, so omega_cp^2(P) >= omega_cp^2(0)
    (1 - P / P_cp) for 0 <= P <= P_cp (and >= omega_cp^2(0) for a tensile P < 0). The bound is
    the lower of the string's and this one; 0 where P >= P_cp.
    """
    beam = (_CLAMPED_PINNED_LAMBDA / p.length) ** 2 * np.sqrt(p.stiffness / p.mass)
    buckling = (_CLAMPED_PINNED_BUCKLING / p.length) ** 2 * p.stiffness
    factor = np.clip(1.0 - p.load / buckling, 0.0, 1.0)
    return np.minimum(beam * np.sqrt(factor), math.pi / (p.length * p.slowness))


# --------------------------------------------------------------------------------------------
# Torsion: Eqs. (17)-(18)
# --------------------------------------------------------------------------------------------


def torsional_equation(p: TorsionalParameters, omega):
    """g_tors(omega): Eq. (18) multiplied by sin(kL); zero at the torsional frequencies."""
    beta_l = p.torsion_slowness * omega * p.length
    wavenumber = p.slowness * omega
    sin_k, cos_k = sincos(wavenumber * p.length)
    sin_beta, cos_beta = sincos(beta_l)
    return (
        sin_k * (p.stiffness * beta_l / p.length * cos_beta - p.tip_inertia * omega * omega * sin_beta)
        + p.tension * wavenumber * cos_k * sin_beta
    )


def torsional_count(p: TorsionalParameters, omega) -> np.ndarray:
    """J(omega): torsional natural frequencies strictly below ``omega`` of every design (Wittrick-Williams).

    Members: the truss as a torsion rod and the blanket pair as a rotational string, both fixed
    at the base and joined at the spreader bar; J_0 counts their fixed-fixed frequencies and s{K}
    the sign of the tip dynamic stiffness GJ beta cot(beta L) + F_I k cot(k L) - I_s omega^2.
    """
    omega = np.asarray(omega, dtype=float)
    beta = p.torsion_slowness * omega
    wavenumber = p.slowness * omega
    beta_l, kl = beta * p.length, wavenumber * p.length
    with np.errstate(divide="ignore", invalid="ignore"):
        tip = p.stiffness * beta / np.tan(beta_l) + p.tension * wavenumber / np.tan(kl) - p.tip_inertia * omega * omega
    return fixed_end_count(beta_l) + fixed_end_count(kl) + (tip < 0)


def torsional_first_bound(p: TorsionalParameters) -> np.ndarray:
    """The first frequency of the spreader bar held fixed [rad/s]: an upper bound of the first torsional one.

    With theta(L) = 0 the truss is a fixed-fixed torsion rod and the blankets a fixed-fixed
    string; by Rayleigh's theorem the array's first frequency is at most the lower of theirs.
    """
    return math.pi / p.length / np.maximum(p.torsion_slowness, p.slowness)


def torsional_second_bound(p: TorsionalParameters) -> np.ndarray:
    """A lower bound of the second torsional frequency [rad/s]: at most one lies below it.

    The spreader bar held (theta(L) = 0, one constraint) leaves the fixed-fixed torsion rod and
    the fixed-fixed rotational string; their lower first frequency omega_c satisfies
    omega_1 <= omega_c <= omega_2 (Rayleigh's theorem of constraint), so it is both the upper
    bound of :func:`torsional_first_bound` and this lower bound of the second frequency.
    """
    return torsional_first_bound(p)


def torsional_blanket_amplitude(p: TorsionalParameters, omega):
    """c with Lambda(x) = c sin(kx) (Eq. 17b) for Gamma(x) = sin(beta x).

    Eq. (17b), c = sin(beta L) / sin(kL), gives the continuity Lambda(L) = Gamma(L) (Eq. 12b)
    exactly and is used wherever the tip moves. It is 0/0 where a mode has the spreader bar at
    rest (sin(beta L) = 0, which at a natural frequency means sin kL = 0 too: e.g. every such mode
    when the truss and blanket wave speeds coincide, sqrt(I_x / GJ) = sqrt(sigma_sb / F_x), where
    the ratio would come out 1). There the bar's moment balance (Eq. 10a, the terms of Eq. 18)
    gives Lambda'(L) = [I_s omega^2 Gamma(L) - GJ Gamma'(L)] / F_I and c = Lambda'(L) / (k cos kL),
    the limit of the ratio. At a natural frequency both are equal.
    """
    beta = p.torsion_slowness * omega
    wavenumber = p.slowness * omega
    sin_beta, cos_beta = sincos(beta * p.length)
    sin_k, cos_k = sincos(wavenumber * p.length)
    balance = (p.tip_inertia * omega * omega * sin_beta - p.stiffness * beta * cos_beta) / p.tension
    near_pole = np.abs(sin_beta) < _TIP_AT_REST
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(near_pole, balance / (wavenumber * cos_k), sin_beta / sin_k)


# --------------------------------------------------------------------------------------------
# Blanket modes: Eq. (20)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BlanketParameters(_Bundle):
    """What Eq. (20) needs: (pi^2 F_x / (L^2 sigma_sb)) and (pi^2 F_y / (b^2 sigma_sb)) [1/s^2]."""

    axial: np.ndarray
    transverse: np.ndarray

    @classmethod
    def of(cls, batch: DesignBatch) -> BlanketParameters:
        sigma = batch["blanket.mass_per_area"]
        return cls(
            axial=math.pi**2 * batch["blanket.tension_x"] / (batch["truss.length"] ** 2 * sigma),
            transverse=math.pi**2 * batch["blanket.tension_y"] / (batch["blanket.width"] ** 2 * sigma),
        )

    @classmethod
    def of_array(cls, array: SolarArray) -> BlanketParameters:
        return cls.of(DesignBatch.from_array(array))


def blanket_frequency(p: BlanketParameters, axial_order, transverse_order):
    """omega_mn = pi sqrt(m^2 F_x / (L^2 sigma_sb) + n^2 F_y / (b^2 sigma_sb)) [rad/s] (Eq. 20)."""
    m = np.asarray(axial_order, dtype=float)
    n = np.asarray(transverse_order, dtype=float)
    return np.sqrt(m * m * p.axial + n * n * p.transverse)


def blanket_pair_count(p: BlanketParameters, omega: float) -> float:
    """Number of (m >= 1, n >= 0) pairs with omega_mn < omega, for one design (exact, as a float)."""
    squared = float(omega) ** 2
    axial, transverse = float(np.ravel(p.axial)[0]), float(np.ravel(p.transverse)[0])
    highest = math.ceil(math.sqrt(squared / axial)) - 1 if squared > axial else 0
    if highest < 1:
        return 0.0
    m = np.arange(1, highest + 1, dtype=float)
    room = squared - m * m * axial
    room = room[room > 0]
    # n < sqrt(room / transverse): n = 0 .. ceil(.) - 1.
    return float(np.sum(np.ceil(np.sqrt(room / transverse))))


# --------------------------------------------------------------------------------------------
# Tip values of Eq. (15a) and their frequency derivatives (Newton steps, Eq. 31 in closed form)
# --------------------------------------------------------------------------------------------


def _sinhc_rate(phase, length):
    """(v cosh v - sinh v) / v^3 times length^3, v = epsilon L: the epsilon^2-derivative of sinh(eL)/e, times 2.

    Free of cancellation at small v (series 1/3 + v^2/30 + v^4/840 + v^6/45360 below v = 0.1).
    """
    square = phase * phase
    small = phase < 0.1
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = (phase * np.cosh(phase) - np.sinh(phase)) / (square * phase)
    if small.any():
        series = 1.0 / 3.0 + square * (1.0 / 30.0 + square * (1.0 / 840.0 + square / 45360.0))
        direct = np.where(small, series, direct)
    return direct * (length * length * length)


def flexural_tip(p: FlexuralParameters, omega, *, rates: bool = True):
    """Tip values of Phi = D_2 phi (Eq. 15a) and of the shear, with their derivatives in omega^2.

    Parameters
    ----------
    p : FlexuralParameters
    omega : array_like
        Circular frequency [rad/s].

    rates : bool, optional
        False for the tip values alone.

    Returns
    -------
    tuple of numpy.ndarray
        (Phi(L), Phi'(L), Phi'''(L), dPhi(L)/d(omega^2), dS/d(omega^2)) with the tip shear
        S = EI Phi'''(L) + P Phi'(L); the first three alone if not ``rates``.

    Notes
    -----
    With delta^2 - epsilon^2 = P / EI and delta^2 epsilon^2 = m_x omega^2 / EI (Eq. 15d), the terms
    of :func:`flexural_shape` at x = L collect to

        Phi(L) = (delta^2 + epsilon^2) [cosh(eL) sin(dL) - delta sinh(eL)/e cos(dL)],
        Phi'(L) = delta (delta^2 - epsilon^2) (1 - cos(dL) cosh(eL)) + 2 delta^2 e sin(dL) sinh(eL),
        S / EI = -2 delta^3 e^2 - delta (delta^4 + e^4) cos(dL) cosh(eL)
                 + delta^2 e^2 (delta^2 - e^2) sin(dL) sinh(eL)/e,

    (e = epsilon), each free of the cancellation of the printed form; both delta^2 and epsilon^2
    move by m_x / (EI (delta^2 + epsilon^2)) per unit of omega^2, which gives the derivatives.
    """
    delta, epsilon2 = beam_wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    length = p.length
    delta2 = delta * delta
    total = delta2 + epsilon2
    difference = delta2 - epsilon2
    sin_d, cos_d = sincos(delta * length)
    sinh_e, cosh_e = sinhc(epsilon, length), np.cosh(epsilon * length)
    product_cc, product_ss = cos_d * cosh_e, sin_d * sinh_e
    bracket = cosh_e * sin_d - delta * sinh_e * cos_d
    shape = total * bracket
    slope = delta * difference * (1.0 - product_cc) + 2.0 * delta2 * epsilon2 * product_ss
    squares = delta2 * delta2 + epsilon2 * epsilon2
    shear_scaled = (
        -2.0 * delta2 * delta * epsilon2 - delta * squares * product_cc + delta2 * epsilon2 * difference * product_ss
    )
    third = shear_scaled - difference * slope
    if not rates:
        return shape, slope, third
    sinh_rate = 0.5 * _sinhc_rate(epsilon * length, length)  # d(sinh(eL)/e) / d(epsilon^2)
    cosh_rate = 0.5 * length * sinh_e  # d cosh(eL) / d(epsilon^2)
    sin_rate = 0.5 * length * cos_d / delta  # d sin(dL) / d(delta^2)
    cos_rate = -0.5 * length * sin_d / delta
    delta_rate = 0.5 / delta
    # Derivatives in delta^2 (suffix _d) and epsilon^2 (suffix _e), then d/d(omega^2) = rate (_d + _e).
    bracket_d = cosh_e * sin_rate - delta_rate * sinh_e * cos_d - delta * sinh_e * cos_rate
    bracket_e = cosh_rate * sin_d - delta * sinh_rate * cos_d
    cc_d, cc_e = cos_rate * cosh_e, cos_d * cosh_rate
    ss_d, ss_e = sin_rate * sinh_e, sin_d * sinh_rate
    shear_d = (
        -3.0 * delta * epsilon2
        - delta_rate * squares * product_cc
        - 2.0 * delta * delta2 * product_cc
        - delta * squares * cc_d
        + epsilon2 * (2.0 * delta2 - epsilon2) * product_ss
        + delta2 * epsilon2 * difference * ss_d
    )
    shear_e = (
        -2.0 * delta2 * delta
        - 2.0 * delta * epsilon2 * product_cc
        - delta * squares * cc_e
        + delta2 * (delta2 - 2.0 * epsilon2) * product_ss
        + delta2 * epsilon2 * difference * ss_e
    )
    rate = p.mass / (p.stiffness * total)
    shape_rate = rate * (2.0 * bracket + total * (bracket_d + bracket_e))
    shear_rate = rate * p.stiffness * (shear_d + shear_e)
    return shape, slope, third, shape_rate, shear_rate


def torsional_equation_slope(p: TorsionalParameters, omega):
    """g_tors(omega) of :func:`torsional_equation` and its derivative d g_tors / d omega [per rad/s].

    g_tors = sin(kL) A + F_I k cos(kL) sin(beta L), A = GJ beta cos(beta L) - I_s omega^2 sin(beta L),
    with d(kL)/d omega = sqrt(sigma_sb / F_x) L and d(beta L)/d omega = sqrt(I_x / GJ) L. Used
    for Newton steps.
    """
    beta = p.torsion_slowness * omega
    wavenumber = p.slowness * omega
    sin_k, cos_k = sincos(wavenumber * p.length)
    sin_beta, cos_beta = sincos(beta * p.length)
    inertia = p.tip_inertia * omega * omega
    truss = p.stiffness * beta * cos_beta - inertia * sin_beta
    blanket = p.tension * wavenumber
    value = sin_k * truss + blanket * cos_k * sin_beta
    beta_rate = p.torsion_slowness * p.length
    phase_rate = p.slowness * p.length
    truss_rate = (p.stiffness * p.torsion_slowness - inertia * beta_rate) * cos_beta - (
        p.stiffness * beta * beta_rate + 2.0 * p.tip_inertia * omega
    ) * sin_beta
    derivative = (
        phase_rate * (cos_k * truss - blanket * sin_k * sin_beta)
        + sin_k * truss_rate
        + p.tension * p.slowness * cos_k * sin_beta
        + blanket * beta_rate * cos_k * cos_beta
    )
    return value, derivative
