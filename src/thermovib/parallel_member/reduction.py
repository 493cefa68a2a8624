"""Single-degree-of-freedom reduction of the array for parallel-member shadowing (Eqs. 30-31).

The truss and blanket deflections are taken as w_b = N_b(x) U(t), w_sb = N_sb(x) U(t) (Eq. 30)
and the method of weighted residuals gives U'' + omega_0^2 U = F / M with the stiffness K and
mass M of Eqs. (31b, 31c). The default shape functions are those of the paper ("Parallel-Member
Shadowing"): the first flexural mode of Eq. (15), N_b = phi, N_sb = psi, normalised to the tip,
phi(L) = 1, so that U(t) is the tip deflection.

Eq. (31b) is implemented as printed by default: the blanket term is P int N_sb'^2. The modes use the
blanket force 2 b F_x of Eq. (9a) in Eq. (16); with the Table 1 preload P = 667.2 N
(2 b F_x = 667.185 N rounded) omega_0 therefore differs from the exact first flexural frequency
in the fifth digit, and equals it to rounding when P = 2 b F_x (``preload = "equilibrium"``).
A stated P far from 2 b F_x moves omega_0 far from the modes' frequency (P = 11,300 N on SSF:
+534 %); :attr:`SdofReduction.blanket_pull_omega0_rad_s` gives omega_0 with 2 b F_x in that term,
the warnings name it (:func:`thermovib.report.prose.reduction_warning`), and
``sdof_reduction(array, blanket_force="pull")`` puts 2 b F_x there (:data:`BLANKET_FORCES`).

The reduction of many designs (:func:`reductions`) and of one (:func:`sdof_reduction`) are the
same computation: :func:`eq31` assembles K and M from the integrals of the shapes, which come
from Gauss-Legendre quadrature of the truss shape (order chosen per design by an a-priori error
bound) and closed forms for the blanket's sines, or from quadrature of user-supplied shapes.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray
from thermovib.designs import DesignBatch
from thermovib.errors import InputError
from thermovib.plotting import flutter as flutter_plots
from thermovib.results import Result, Table
from thermovib.structure.equations import (
    FlexuralParameters,
    beam_wavenumbers,
    flexural_blanket_amplitude,
    flexural_shape,
    flexural_tip,
    sine_squared_means,
)
from thermovib.structure.modes import FlexuralMode, flexural_modes, flexural_roots

FREQUENCY_TOLERANCE = 0.01
"""Largest |omega_0 / omega_1 - 1| (:attr:`SdofReduction.frequency_error`) passed without a warning:
beyond it the single-mode frequency of Eq. (31a) misses the exact first flexural frequency of
Eq. (16) by more than 1 %, and kappa and the flutter margin (Eqs. 36-37) inherit that error."""

BLANKET_FORCES = ("printed", "pull")
"""The force of the blanket term of Eq. (31b): "printed" P, as the paper writes it (the default), or
"pull", the blankets' pull 2 b F_x that the modes (Eq. 16) have at the spreader bar. The two are
equal in equilibrium; for a stated P far from 2 b F_x, "pull" is the Rayleigh quotient of the
structure the modes describe (with the default shapes, omega_0 is then the exact first frequency)."""

PRELOAD_CAUSE = (
    "Eq. (31b) as printed puts P in its blanket term P int N_sb'^2, where the modes (Eq. 16) have the "
    "blankets' pull 2 b F_x"
)
"""Why a stated P far from 2 b F_x moves omega_0 off the modes' frequency (module docstring), in
the words of every warning that names it."""

USER_QUADRATURE_ORDER = 32
"""Gauss-Legendre points on [0, L] for user-supplied shapes (the default shapes choose their own)."""

QUADRATURE_ORDERS = (8, 12, 16, 24, 32)
"""Orders the default shapes choose from (see :func:`quadrature_order`)."""

_QUADRATURE_TOLERANCE = 1e-15
_ADMISSIBILITY_TOLERANCE = 1e-9
"""Relative tolerance of the boundary conditions of Eq. (30) checked on user-supplied shapes."""
_BLOCK = 8192  # designs per quadrature pass: keeps the working set in cache

ShapeFunction = Callable[..., Any]
"""``f(x, derivative=0)`` -> array: a shape function and its x-derivatives [m^-derivative]."""


def gauss_legendre(length: Any, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes [m] and weights [m] on [0, length]; an array of lengths gives one row per length."""
    reference_nodes, reference_weights = np.polynomial.legendre.leggauss(order)
    length = np.asarray(length, dtype=float)
    if length.ndim:
        length = length[..., None]
    return 0.5 * length * (reference_nodes + 1.0), 0.5 * length * reference_weights


def quadrature_order(wave_phase) -> np.ndarray:
    """Fewest Gauss nodes of :data:`QUADRATURE_ORDERS` whose a-priori error bound is below 1e-15.

    ``wave_phase`` is kappa = max(delta, epsilon) L of the first mode. The truss integrands are sums
    of products of sin, cos (delta x) and sinh, cosh (epsilon x), whose 2n-th derivative is at
    most (2 kappa / L)^(2n) times the integrand's scale; the n-point Gauss-Legendre error is then
    below (2 kappa)^(2n) (n!)^4 / ((2n + 1) ((2n)!)^3) relative (Davis & Rabinowitz, Methods of
    Numerical Integration, Sec. 2.7).
    """
    order = np.full(np.shape(wave_phase), QUADRATURE_ORDERS[-1])
    with np.errstate(divide="ignore"):
        log_kappa = np.log(2.0 * np.asarray(wave_phase, dtype=float))
    for count in reversed(QUADRATURE_ORDERS[:-1]):
        log_factor = 4 * math.lgamma(count + 1) - 3 * math.lgamma(2 * count + 1) - math.log(2 * count + 1)
        order = np.where(2 * count * log_kappa + log_factor < math.log(_QUADRATURE_TOLERANCE), count, order)
    return order


@dataclass(frozen=True)
class ShapeIntegrals:
    """The integrals of Eq. (31) over [0, L], per design.

    Attributes
    ----------
    curvature_squared, slope_squared, value_squared : int N_b''^2 [1/m^3], int N_b'^2 [1/m], int N_b^2 [m].
    blanket_slope_squared, blanket_value_squared : int N_sb'^2 [1/m], int N_sb^2 [m].
    tip_value : N_b(L) [-].  tip_slope : N_b'(L) [1/m].
    slope_curvature : int N_b' N_b'' [1/m^2] (Eq. 36b).  curvature : int N_b'' [1/m] (Eq. 33).
    load_slope_squared : P int N_b'^2 [N/m] where it is known without dividing by P (else None).
    """

    curvature_squared: Any
    slope_squared: Any
    value_squared: Any
    blanket_slope_squared: Any
    blanket_value_squared: Any
    tip_value: Any
    tip_slope: Any
    slope_curvature: Any
    curvature: Any
    load_slope_squared: Any = None


def eq31(
    p: FlexuralParameters, blanket_mass: Any, integrals: ShapeIntegrals, blanket_tension: Any = None
) -> tuple[tuple, tuple]:
    """The three terms of K (Eq. 31b) [N/m] and of M (Eq. 31c) [kg].

    K = EI int N_b''^2 - P int N_b'^2 + P int N_sb'^2 (as printed, with P),
    M = m_x int N_b^2 + 2 b sigma_sb int N_sb^2 + M_s N_b(L)^2; ``blanket_mass`` is b sigma_sb.
    ``blanket_tension`` [N], if given, replaces P in the blanket term (2 b F_x for :data:`BLANKET_FORCES` "pull").
    """
    load_term = (
        p.load * integrals.slope_squared if integrals.load_slope_squared is None else integrals.load_slope_squared
    )
    stiffness_terms = (
        p.stiffness * integrals.curvature_squared,
        -load_term,
        (p.load if blanket_tension is None else blanket_tension) * integrals.blanket_slope_squared,
    )
    mass_terms = (
        p.mass * integrals.value_squared,
        2.0 * blanket_mass * integrals.blanket_value_squared,
        p.tip_mass * integrals.tip_value**2,
    )
    return stiffness_terms, mass_terms


@functools.lru_cache(maxsize=16)
def _unit_rule(order: int) -> tuple[np.ndarray, np.ndarray]:
    return gauss_legendre(1.0, order)


def _mode_integrals(p: FlexuralParameters, omega: np.ndarray, order: int) -> ShapeIntegrals:
    """Integrals of the first-mode shapes N_b = phi / phi(L), N_sb = psi (Eq. 15) of every design.

    Only C = int N_b^2 needs the shape along the span: with ``order`` > 0 it is a Gauss-Legendre
    quadrature of that order (nodes along the first axis, designs along the second, so numpy's
    inner loops run over the designs); with ``order`` = 0 it is the closed form of
    :func:`value_squared_closed_form`. A = int N_b''^2 and B = int N_b'^2 follow from
    N_b solving Eq. (5) with N_b(0) = N_b'(0) = 0 and a moment-free tip: integrating by parts
    phi (EI phi'''' + P phi'' - m omega^2 phi) = 0 and x phi' (...) = 0 over [0, L] gives, with the
    tip values phi(L) = 1, s = phi'(L), t = phi'''(L),

        EI A - P B = m omega^2 C - (EI t + P s),
        P B = -2 m omega^2 C - EI L s t + (3/2)(EI t + P s) - P L s^2 / 2 + m omega^2 L / 2;

    int N_b' N_b'' = s^2 / 2 and int N_b'' = s exactly. The blanket's sines integrate in closed form.
    """
    tip = flexural_tip(p, omega)
    tip_shape, tip_slope, tip_third = tip[0], tip[1], tip[2]
    scale = 1.0 / tip_shape
    if order:
        unit, unit_weights = _unit_rule(order)
        x = unit[:, None] * p.length
        w = unit_weights[:, None] * p.length
        (shape,) = flexural_shape(p, omega, x, orders=1)
        value_squared = np.sum(shape * shape * w, axis=0) * scale * scale  # C
    else:
        value_squared, cancellation = value_squared_closed_form(p, *tip)
        value_squared = np.where(cancellation <= CLOSED_FORM_CANCELLATION, value_squared, np.nan)
    slope, third = tip_slope * scale, tip_third * scale
    inertia = p.mass * omega * omega * value_squared  # m omega^2 C
    shear = p.stiffness * third + p.load * slope  # EI t + P s
    load_slope = (
        -2.0 * inertia
        - p.stiffness * p.length * slope * third
        + 1.5 * shear
        - 0.5 * p.load * p.length * slope * slope
        + 0.5 * p.mass * omega * omega * p.length
    )  # P B
    bending = load_slope + inertia - shear  # EI A
    with np.errstate(divide="ignore", invalid="ignore"):
        slope_squared = load_slope / p.load
    # psi = c sin(kx) (Eq. 15b with phi(L) = 1) integrates in closed form.
    amplitude = flexural_blanket_amplitude(p, omega, 1.0)
    wavenumber = p.slowness * omega
    sine_square, cosine_square = sine_squared_means(wavenumber * p.length)
    return ShapeIntegrals(
        curvature_squared=bending / p.stiffness,
        slope_squared=slope_squared,
        value_squared=value_squared,
        blanket_slope_squared=amplitude**2 * wavenumber**2 * p.length * cosine_square,
        blanket_value_squared=amplitude**2 * p.length * sine_square,
        tip_value=np.ones_like(omega),
        tip_slope=slope,
        slope_curvature=0.5 * slope * slope,
        curvature=slope,
        load_slope_squared=load_slope,
    )


CLOSED_FORM_CANCELLATION = 100.0
"""Largest cancellation factor of :func:`value_squared_closed_form` accepted: the two products
carry ~2e-15 relative rounding each, so the closed form is then good to ~3e-13 relative. The
other designs (a first mode close to a blanket pole, kL near pi; about 10 % of the benchmark's
Monte Carlo, a third or more of wider ones) take the quadrature of :func:`quadrature_order`."""


def value_squared_closed_form(p: FlexuralParameters, tip_shape, tip_slope, tip_third, shape_rate, shear_rate):
    """int_0^L N_b^2 dx [m] of the first-mode shape in closed form, and the cancellation factor of the formula.

    Phi(x; omega) of Eq. (15a) solves E[Phi] = EI Phi'''' + P Phi'' - m_x omega^2 Phi = 0 with
    Phi(0) = Phi'(0) = 0 and Phi''(L) = 0 for every omega, so its omega^2-derivative Psi solves
    E[Psi] = m_x Phi with the same conditions. Green's identity on [0, L],
    int (Phi E[Psi] - Psi E[Phi]) dx = [EI (Phi Psi''' - Phi''' Psi) + P (Phi Psi' - Phi' Psi)] at 0 and L,
    gives

        m_x int_0^L Phi^2 dx = Phi(L) dS/d(omega^2) - S dPhi(L)/d(omega^2),   S = EI Phi'''(L) + P Phi'(L),

    with the tip values and derivatives of :func:`~thermovib.structure.equations.flexural_tip`,
    and N_b = Phi / Phi(L). The factor |Phi(L) dS/d(omega^2)| / |difference| is how much the
    rounding of the two products is amplified.
    """
    shear = p.stiffness * tip_third + p.load * tip_slope
    first = tip_shape * shear_rate
    difference = first - shear * shape_rate
    with np.errstate(divide="ignore", invalid="ignore"):
        cancellation = np.abs(first) / np.abs(difference)
        return difference / (p.mass * tip_shape * tip_shape), cancellation


@dataclass(frozen=True)
class Reductions:
    """The reduction of Eqs. (30-31) of every design, one array per quantity.

    Attributes
    ----------
    stiffness : K of Eq. (31b) [N/m].
    mass : M of Eq. (31c) [kg].
    first_flexural_omega_rad_s : the exact first flexural frequency whose mode shapes are N_b, N_sb [rad/s].
    integrals : ShapeIntegrals
    stiffness_terms, mass_terms : tuple of arrays, the terms of Eqs. (31b, 31c).
    quadrature_order : Gauss nodes used per design (0: int N_b^2 in closed form).
    """

    stiffness: np.ndarray
    mass: np.ndarray
    first_flexural_omega_rad_s: np.ndarray
    integrals: ShapeIntegrals
    stiffness_terms: tuple
    mass_terms: tuple
    quadrature_order: np.ndarray

    @property
    def omega0_rad_s(self) -> np.ndarray:
        """omega_0 = sqrt(K / M) [rad/s] (Eq. 31a); NaN where K <= 0."""
        with np.errstate(invalid="ignore"):
            return np.sqrt(self.stiffness / self.mass)

    @property
    def slope_curvature_integral(self) -> np.ndarray:
        """int_0^L N_b' N_b'' dx [1/m^2] (Eqs. 33-36)."""
        return self.integrals.slope_curvature

    @property
    def curvature_integral(self) -> np.ndarray:
        """int_0^L N_b'' dx [1/m] (Eq. 33)."""
        return self.integrals.curvature


def reductions(batch: DesignBatch, first_flexural_omega=None, *, nodes: int | None = None) -> Reductions:
    """K, M and omega_0 of Eqs. (31b, c) of every design, with its first flexural mode as N_b and N_sb.

    Parameters
    ----------
    batch : DesignBatch
    first_flexural_omega : array_like, optional
        First flexural frequency of every design [rad/s]; computed (certified) if not given.
    nodes : int, optional
        Gauss-Legendre nodes on [0, L] for every design. By default int N_b^2 is the closed form
        of :func:`value_squared_closed_form` (``quadrature_order`` 0), and a design whose closed
        form cancels by more than :data:`CLOSED_FORM_CANCELLATION` gets the fewest nodes of
        :data:`QUADRATURE_ORDERS` that :func:`quadrature_order` proves converged.
    """
    if first_flexural_omega is None:
        found = flexural_roots(batch, 1)
        found.raise_failures("flexural")
        first_flexural_omega = found.omega_rad_s[:, 0]
    omega = np.ascontiguousarray(np.broadcast_to(np.asarray(first_flexural_omega, dtype=float), (batch.size,)))
    p = FlexuralParameters.of(batch)
    if nodes is None:
        order = np.zeros(batch.size, dtype=np.int64)
    else:
        order = np.full(batch.size, validation.integer(nodes, "quadrature_order", 4))
    names = list(ShapeIntegrals.__dataclass_fields__)
    columns: dict[str, Any] = {}
    for count in np.unique(order):
        group = np.flatnonzero(order == count)
        for start in range(0, group.size, _BLOCK):
            where = group[start : start + _BLOCK]
            sub = p if where.size == batch.size else p.take(where)
            block = _mode_integrals(sub, omega[where], int(count))
            if where.size == batch.size:
                columns = {name: np.asarray(getattr(block, name), dtype=float) for name in names}
                continue
            for name in names:
                columns.setdefault(name, np.empty(batch.size))[where] = getattr(block, name)
    if nodes is None:
        # Designs whose closed form is not accurate enough (NaN there) take the quadrature.
        redo = np.flatnonzero(np.isnan(columns["value_squared"]) & np.isfinite(omega))
        if redo.size:
            delta, epsilon2 = beam_wavenumbers(p.take(redo), omega[redo])
            order[redo] = quadrature_order(np.maximum(delta, np.sqrt(epsilon2)) * p.length[redo])
            for count in np.unique(order[redo]):
                where = redo[order[redo] == count]
                block = _mode_integrals(p.take(where), omega[where], int(count))
                for name in names:
                    columns[name][where] = getattr(block, name)
    integrals = ShapeIntegrals(**columns)
    blanket_mass = batch["blanket.width"] * batch["blanket.mass_per_area"]
    stiffness_terms, mass_terms = eq31(p, blanket_mass, integrals)
    stiffness = stiffness_terms[0] + stiffness_terms[1] + stiffness_terms[2]
    mass = mass_terms[0] + mass_terms[1] + mass_terms[2]
    return Reductions(stiffness, mass, omega.copy(), integrals, stiffness_terms, mass_terms, order)


# --------------------------------------------------------------------------------------------
# One array
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SdofReduction(Result):
    """The single-degree-of-freedom model of Eqs. (30-31) of one array.

    Attributes
    ----------
    array : SolarArray
    stiffness : float
        K of Eq. (31b) [N/m].
    mass : float
        M of Eq. (31c) [kg].
    first_flexural_omega_rad_s : float
        The exact first flexural natural frequency of Eq. (16) [rad/s].
    slope_curvature_integral : float
        int_0^L N_b' N_b'' dx [1/m^2] (Eqs. 33-36).
    curvature_integral : float
        int_0^L N_b'' dx [1/m] (Eq. 33).
    tip_slope : float
        N_b'(L) [1/m].
    tip_value : float
        N_b(L) [-] (1 for the shapes accepted here).
    blanket_slope_squared : float
        int_0^L N_sb'^2 dx [1/m], the integral of the blanket term of Eq. (31b).
    stiffness_terms : tuple of float
        (EI int N_b''^2, -P int N_b'^2, P int N_sb'^2) [N/m], the three terms of Eq. (31b) (with
        ``blanket_force = "pull"``, 2 b F_x int N_sb'^2 the third).
    mass_terms : tuple of float
        (m_x int N_b^2, 2 b sigma_sb int N_sb^2, M_s N_b(L)^2) [kg], the three terms of Eq. (31c).
    shape_name : str
        "first flexural mode" for the default shapes, else "user".
    quadrature_order : int
        Gauss-Legendre points used on [0, L] (0: int N_b^2 in closed form, see :func:`value_squared_closed_form`).
    blanket_force : {"printed", "pull"}
        The force of the blanket term of Eq. (31b) (:data:`BLANKET_FORCES`).
    """

    array: SolarArray = field(repr=False)
    stiffness: float
    mass: float
    first_flexural_omega_rad_s: float
    slope_curvature_integral: float
    curvature_integral: float
    tip_slope: float
    tip_value: float
    blanket_slope_squared: float
    stiffness_terms: tuple[float, ...]
    mass_terms: tuple[float, ...]
    shape_name: str
    quadrature_order: int
    blanket_force: str = "printed"

    @property
    def omega0_rad_s(self) -> float:
        """sqrt(K / M) [rad/s] (Eq. 31a): the Rayleigh-quotient approximation of the first flexural frequency."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def term_names(self) -> tuple[str, ...]:
        """The names of the terms of Eqs. (31b, 31c), the blanket term's with the force used."""
        if self.blanket_force == "printed":
            return TERM_NAMES
        return (*TERM_NAMES[:2], "2 b F_x int N_sb'^2", *TERM_NAMES[3:])

    @property
    def blanket_pull_omega0_rad_s(self) -> float:
        """omega_0 [rad/s] with the blankets' pull 2 b F_x in the blanket term of Eq. (31b) instead of P.

        The modes (Eq. 16) take the blanket force at the bar as 2 b F_x; Eq. (31b) as printed takes
        P, equal to it in equilibrium. For a stated P far from 2 b F_x this is the Rayleigh quotient
        of the structure the modes describe (with the default shapes, the exact first frequency);
        it is ``omega0_rad_s`` itself with ``blanket_force = "pull"``.
        """
        used = self.array.truss.axial_load if self.blanket_force == "printed" else self.array.blanket.total_tension
        pull_stiffness = self.stiffness + (self.array.blanket.total_tension - used) * self.blanket_slope_squared
        return math.sqrt(pull_stiffness / self.mass) if pull_stiffness > 0 else math.nan

    @property
    def first_flexural_hz(self) -> float:
        """Exact first flexural frequency [Hz]."""
        return self.first_flexural_omega_rad_s / (2.0 * math.pi)

    @property
    def frequency_hz(self) -> float:
        """omega_0 / 2 pi [Hz]."""
        return self.omega0_rad_s / (2.0 * math.pi)

    @property
    def frequency_error(self) -> float:
        """omega_0 / omega_1 - 1 [-]: relative error of the reduction's frequency."""
        return self.omega0_rad_s / self.first_flexural_omega_rad_s - 1.0

    def summary(self) -> dict[str, Any]:
        return {
            "stiffness_n_per_m": self.stiffness,
            "mass_kg": self.mass,
            "omega0_rad_s": self.omega0_rad_s,
            "frequency_hz": self.frequency_hz,
            "first_flexural_omega_rad_s": self.first_flexural_omega_rad_s,
            "first_flexural_hz": self.first_flexural_hz,
            "frequency_error": self.frequency_error,
            "blanket_pull_omega0_rad_s": self.blanket_pull_omega0_rad_s,
            "blanket_force": self.blanket_force,
            "slope_curvature_integral_per_m2": self.slope_curvature_integral,
            "curvature_integral_per_m": self.curvature_integral,
            "tip_slope_per_m": self.tip_slope,
            "stiffness_terms_n_per_m": list(self.stiffness_terms),
            "mass_terms_kg": list(self.mass_terms),
            "shape": self.shape_name,
            "quadrature_order": self.quadrature_order,
        }

    def to_table(self) -> Table:
        return Table.of(
            [("term", "", "term of Eq. (31b) or (31c)"), ("value", "", "N/m for K, kg for M")],
            [list(self.term_names), [*self.stiffness_terms, *self.mass_terms]],
        )

    def plot(self, ax: Any = None) -> Any:
        """The three terms of K and of M, each as a share of its total."""
        return flutter_plots.plot_reduction_terms(self, self.term_names, ax=ax)


TERM_NAMES = (
    "EI int N_b''^2",
    "-P int N_b'^2",
    "P int N_sb'^2",
    "m_x int N_b^2",
    "2 b sigma_sb int N_sb^2",
    "M_s N_b(L)^2",
)
"""The terms of Eq. (31b) (stiffness K, first three) and Eq. (31c) (mass M, last three)."""


def _evaluate(function: ShapeFunction, x, derivative: int, name: str) -> np.ndarray:
    try:
        values = np.asarray(function(x, derivative), dtype=float)
    except (TypeError, ValueError) as error:
        raise InputError(
            f"shape {name}: must be callable as f(x, derivative) returning numbers ({error})", field="shape"
        ) from None
    values = np.broadcast_to(values, np.shape(x))
    if not np.all(np.isfinite(values)):
        raise InputError(f"shape {name} (derivative {derivative}): must be finite on [0, L]", field="shape")
    return values


def _check_admissible(truss_shape: ShapeFunction, blanket_shape: ShapeFunction, length: float) -> None:
    """The conditions after Eq. (30), and N_b(L) = 1 so that U(t) is the tip deflection."""
    tip = float(_evaluate(truss_shape, np.float64(length), 0, "N_b"))
    if not math.isclose(tip, 1.0, rel_tol=_ADMISSIBILITY_TOLERANCE):
        raise InputError(f"shape N_b(L) = {tip:.6g}: must be 1 (U(t) is the tip deflection, Eq. 30)", field="shape")
    # Values are compared with the tip value 1, the base slope with 1 / L (its scale over the truss).
    conditions = (
        ("N_b(0)", float(_evaluate(truss_shape, np.float64(0.0), 0, "N_b")), 1.0),
        ("N_b'(0)", float(_evaluate(truss_shape, np.float64(0.0), 1, "N_b")), 1.0 / length),
        ("N_sb(0)", float(_evaluate(blanket_shape, np.float64(0.0), 0, "N_sb")), 1.0),
        ("N_sb(L) - N_b(L)", float(_evaluate(blanket_shape, np.float64(length), 0, "N_sb")) - tip, 1.0),
    )
    for label, value, scale in conditions:
        if abs(value) > _ADMISSIBILITY_TOLERANCE * scale:
            raise InputError(
                f"shape {label} = {value:.3g}: must be 0 (admissibility conditions of Eq. 30)", field="shape"
            )


def _user_integrals(
    truss_shape: ShapeFunction, blanket_shape: ShapeFunction, length: float, order: int
) -> ShapeIntegrals:
    nodes, weights = gauss_legendre(length, order)

    def integral(values: np.ndarray) -> np.ndarray:
        return np.array([float(np.dot(weights, values))])

    deflection, slope, curvature = (_evaluate(truss_shape, nodes, k, "N_b") for k in range(3))
    blanket_deflection, blanket_slope = (_evaluate(blanket_shape, nodes, k, "N_sb") for k in range(2))
    return ShapeIntegrals(
        curvature_squared=integral(curvature**2),
        slope_squared=integral(slope**2),
        value_squared=integral(deflection**2),
        blanket_slope_squared=integral(blanket_slope**2),
        blanket_value_squared=integral(blanket_deflection**2),
        tip_value=np.array([float(_evaluate(truss_shape, np.float64(length), 0, "N_b"))]),
        tip_slope=np.array([float(_evaluate(truss_shape, np.float64(length), 1, "N_b"))]),
        slope_curvature=integral(slope * curvature),
        curvature=integral(curvature),
    )


def _shape_pair(shape: Any) -> tuple[ShapeFunction, ShapeFunction]:
    if hasattr(shape, "truss_shape") and hasattr(shape, "blanket_shape"):
        return shape.truss_shape, shape.blanket_shape
    try:
        truss_shape, blanket_shape = shape
    except (TypeError, ValueError):
        raise InputError(
            "shape: must be None, a mode object with truss_shape/blanket_shape, or a pair "
            "(N_b, N_sb) of callables f(x, derivative)",
            field="shape",
        ) from None
    if not (callable(truss_shape) and callable(blanket_shape)):
        raise InputError("shape: both N_b and N_sb must be callables f(x, derivative)", field="shape")
    return truss_shape, blanket_shape


def sdof_reduction(
    array: SolarArray, shape: Any = None, *, quadrature_order: int | None = None, blanket_force: str = "printed"
) -> SdofReduction:
    """Stiffness, mass and frequency of the single-degree-of-freedom model (Eqs. 30-31).

    Parameters
    ----------
    array : SolarArray
    shape : None, mode object or (callable, callable), optional
        The approximating functions N_b, N_sb of Eq. (30). ``None`` (default) uses the first
        flexural mode of Eq. (15) normalised to the tip (N_b = phi, N_sb = psi, phi(L) = 1), as
        the paper does. Otherwise an object with ``truss_shape(x, derivative)`` and
        ``blanket_shape(x, derivative)`` (e.g. a :class:`~thermovib.structure.modes.FlexuralMode`),
        or a pair ``(N_b, N_sb)`` of callables ``f(x, derivative)``; N_b needs derivatives 0-2
        [m^-k], N_sb 0-1. They must satisfy N_b(0) = N_b'(0) = 0, N_sb(0) = 0,
        N_sb(L) = N_b(L) (Eq. 30) and N_b(L) = 1.
    quadrature_order : int, optional
        Gauss-Legendre points on [0, L] (>= 4). Default: for the default shapes int N_b^2 in
        closed form (reported as order 0; see :func:`reductions`), :data:`USER_QUADRATURE_ORDER`
        for others.
    blanket_force : {"printed", "pull"}, optional
        The force of the blanket term of Eq. (31b): P as printed (default), or the blankets' pull
        2 b F_x (:data:`BLANKET_FORCES`; they differ only for a stated P off the pull).

    Returns
    -------
    SdofReduction

    Raises
    ------
    InputError
        If the shapes are not admissible or the order is too small.

    Notes
    -----
    K = EI int N_b''^2 - P int N_b'^2 + P int N_sb'^2 (Eq. 31b, as printed, with P),
    M = m_x int N_b^2 + 2 b sigma_sb int N_sb^2 + M_s N_b(L)^2 (Eq. 31c), omega_0 = sqrt(K/M).

    Examples
    --------
    >>> from thermovib import load_case
    >>> reduction = sdof_reduction(load_case("ssf"))
    >>> round(reduction.omega0_rad_s / reduction.first_flexural_omega_rad_s, 4)
    1.0
    """
    if quadrature_order is not None:
        quadrature_order = validation.integer(quadrature_order, "quadrature_order", 4)
    if blanket_force not in BLANKET_FORCES:
        raise InputError(
            f"blanket_force = {blanket_force!r}: must be one of {', '.join(map(repr, BLANKET_FORCES))}",
            field="blanket_force",
            value=blanket_force,
            allowed=f"must be one of {', '.join(map(repr, BLANKET_FORCES))}",
        )
    first = flexural_modes(array, count=1)[0]
    if shape is None or (isinstance(shape, FlexuralMode) and shape == first and quadrature_order is None):
        batch = DesignBatch.from_array(array)
        reduced = reductions(batch, [first.omega_rad_s], nodes=quadrature_order)
        integrals, order, name = reduced.integrals, int(reduced.quadrature_order[0]), "first flexural mode"
        if shape is not None:
            name = "user"
    else:
        truss_shape, blanket_shape = _shape_pair(shape)
        _check_admissible(truss_shape, blanket_shape, array.truss.length)
        order = USER_QUADRATURE_ORDER if quadrature_order is None else quadrature_order
        integrals = _user_integrals(truss_shape, blanket_shape, array.truss.length, order)
        name = "user"
    parameters = FlexuralParameters.of_array(array)
    force = None if blanket_force == "printed" else parameters.tension
    stiffness_terms, mass_terms = eq31(parameters, array.blanket.width * array.blanket.mass_per_area, integrals, force)
    stiffness_values = tuple(float(term[0]) for term in stiffness_terms)
    mass_values = tuple(float(term[0]) for term in mass_terms)
    stiffness, mass = math.fsum(stiffness_values), math.fsum(mass_values)
    if not stiffness > 0:
        raise InputError(f"shape: gives K = {stiffness:.6g} N/m of Eq. (31b): must be > 0", field="shape")
    return SdofReduction(
        array=array,
        stiffness=stiffness,
        mass=mass,
        first_flexural_omega_rad_s=first.omega_rad_s,
        slope_curvature_integral=float(integrals.slope_curvature[0]),
        curvature_integral=float(integrals.curvature[0]),
        tip_slope=float(integrals.tip_slope[0]),
        tip_value=float(integrals.tip_value[0]),
        blanket_slope_squared=float(integrals.blanket_slope_squared[0]),
        stiffness_terms=stiffness_values,
        mass_terms=mass_values,
        shape_name=name,
        quadrature_order=order,
        blanket_force=blanket_force,
    )
