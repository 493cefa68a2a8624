"""Single-degree-of-freedom reduction of the array for parallel-member shadowing (Eqs. 30-31).

The truss and blanket deflections are taken as w_b = N_b(x) U(t), w_sb = N_sb(x) U(t) (Eq. 30)
and the method of weighted residuals gives U'' + omega_0^2 U = F / M with the stiffness K and
mass M of Eqs. (31b, 31c). The default shape functions are those of the paper ("Parallel-Member
Shadowing"): the first flexural mode of Eq. (15), N_b = phi, N_sb = psi, normalised to the tip,
phi(L) = 1, so that U(t) is the tip deflection.

Every integral is done with Gauss-Legendre quadrature on [0, L]. The shapes are entire functions
(sines, hyperbolic functions) whose wavelengths are long compared with L for the first mode, so
the default order is converged to rounding (the tests show the convergence and compare with the
exact integrals int N_b' N_b'' = N_b'(L)^2 / 2 and int N_b'' = N_b'(L)).

Eq. (31b) is implemented as printed: the blanket term is P int N_sb'^2. The modes module uses
the blanket force 2 b F_x of Eq. (9a) in Eq. (16); with the Table 1 preload P = 667.2 N
(2 b F_x = 667.185 N rounded, NOTES.md) omega_0 therefore differs from the exact first flexural
frequency in the fifth digit, and equals it to rounding when P = 2 b F_x.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from thermovib import checks
from thermovib.config import SolarArray
from thermovib.errors import InputError

DEFAULT_QUADRATURE_ORDER = 32
"""Gauss-Legendre points on [0, L] for the integrals of Eq. (31) (converged to rounding for SSF)."""

_ADMISSIBILITY_TOLERANCE = 1e-9
"""Relative tolerance of the boundary conditions of Eq. (30) checked on user-supplied shapes."""

ShapeFunction = Callable[..., Any]
"""``f(x, derivative=0)`` -> array: a shape function and its x-derivatives [m^-derivative]."""


@dataclass(frozen=True)
class SdofReduction:
    """The single-degree-of-freedom model of Eqs. (30-31).

    Attributes
    ----------
    stiffness : float
        K of Eq. (31b) [N/m].
    mass : float
        M of Eq. (31c) [kg].
    first_flexural_omega : float
        The exact first flexural natural frequency of Eq. (16) [rad/s].
    slope_curvature_integral : float
        int_0^L N_b' N_b'' dx [1/m^2] (Eqs. 33-36).
    curvature_integral : float
        int_0^L N_b'' dx [1/m] (Eq. 33).
    tip_slope : float
        N_b'(L) [1/m].
    tip_value : float
        N_b(L) [-] (1 for the shapes accepted here).
    stiffness_terms : tuple of float
        (EI int N_b''^2, -P int N_b'^2, P int N_sb'^2) [N/m], the three terms of Eq. (31b).
    mass_terms : tuple of float
        (m_x int N_b^2, 2 b sigma_sb int N_sb^2, M_s N_b(L)^2) [kg], the three terms of Eq. (31c).
    shape_name : str
        "first flexural mode" for the default shapes, else "user".
    quadrature_order : int
        Gauss-Legendre points used on [0, L].
    nodes, weights : numpy.ndarray
        The Gauss-Legendre nodes x_j [m] and weights [m] on [0, L].
    slope_at_nodes, curvature_at_nodes : numpy.ndarray
        N_b'(x_j) [1/m] and N_b''(x_j) [1/m^2].
    case : dict
        The full case the reduction came from.
    """

    stiffness: float
    mass: float
    first_flexural_omega: float
    slope_curvature_integral: float
    curvature_integral: float
    tip_slope: float
    tip_value: float
    stiffness_terms: tuple[float, float, float]
    mass_terms: tuple[float, float, float]
    shape_name: str
    quadrature_order: int
    nodes: np.ndarray = field(repr=False)
    weights: np.ndarray = field(repr=False)
    slope_at_nodes: np.ndarray = field(repr=False)
    curvature_at_nodes: np.ndarray = field(repr=False)
    case: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def omega0(self) -> float:
        """sqrt(K / M) [rad/s] (Eq. 31a): the Rayleigh-quotient approximation of the first flexural frequency."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def first_flexural_hz(self) -> float:
        """Exact first flexural frequency [Hz]."""
        return self.first_flexural_omega / (2.0 * math.pi)

    @property
    def frequency_hz(self) -> float:
        """omega_0 / 2 pi [Hz]."""
        return self.omega0 / (2.0 * math.pi)

    @property
    def frequency_error(self) -> float:
        """omega_0 / omega_1 - 1 [-]: relative error of the reduction's frequency."""
        return self.omega0 / self.first_flexural_omega - 1.0

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (SI units), with provenance."""
        from thermovib.results import provenance

        return {
            "stiffness_n_per_m": self.stiffness,
            "mass_kg": self.mass,
            "omega0_rad_s": self.omega0,
            "frequency_hz": self.frequency_hz,
            "first_flexural_omega_rad_s": self.first_flexural_omega,
            "first_flexural_hz": self.first_flexural_hz,
            "frequency_error": self.frequency_error,
            "slope_curvature_integral_per_m2": self.slope_curvature_integral,
            "curvature_integral_per_m": self.curvature_integral,
            "tip_slope_per_m": self.tip_slope,
            "stiffness_terms_n_per_m": list(self.stiffness_terms),
            "mass_terms_kg": list(self.mass_terms),
            "shape": self.shape_name,
            "quadrature_order": self.quadrature_order,
            **provenance(self.case),
        }


def _gauss_legendre(length: float, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes [m] and weights [m] on [0, length]."""
    reference_nodes, reference_weights = np.polynomial.legendre.leggauss(order)
    return 0.5 * length * (reference_nodes + 1.0), 0.5 * length * reference_weights


def _evaluate(function: ShapeFunction, x, derivative: int, name: str) -> np.ndarray:
    try:
        values = np.asarray(function(x, derivative), dtype=float)
    except (TypeError, ValueError) as error:
        raise InputError(f"shape {name}: must be callable as f(x, derivative) returning numbers ({error})") from None
    values = np.broadcast_to(values, np.shape(x))
    if not np.all(np.isfinite(values)):
        raise InputError(f"shape {name} (derivative {derivative}): must be finite on [0, L]")
    return values


def _check_admissible(truss_shape: ShapeFunction, blanket_shape: ShapeFunction, length: float) -> None:
    """The conditions after Eq. (30), and N_b(L) = 1 so that U(t) is the tip deflection."""
    tip = float(_evaluate(truss_shape, np.float64(length), 0, "N_b"))
    if not math.isclose(tip, 1.0, rel_tol=_ADMISSIBILITY_TOLERANCE):
        raise InputError(f"shape N_b(L) = {tip:.6g}: must be 1 (U(t) is the tip deflection, Eq. 30)")
    # Values are compared with the tip value 1, the base slope with 1 / L (its scale over the truss).
    conditions = (
        ("N_b(0)", float(_evaluate(truss_shape, np.float64(0.0), 0, "N_b")), 1.0),
        ("N_b'(0)", float(_evaluate(truss_shape, np.float64(0.0), 1, "N_b")), 1.0 / length),
        ("N_sb(0)", float(_evaluate(blanket_shape, np.float64(0.0), 0, "N_sb")), 1.0),
        ("N_sb(L) - N_b(L)", float(_evaluate(blanket_shape, np.float64(length), 0, "N_sb")) - tip, 1.0),
    )
    for label, value, scale in conditions:
        if abs(value) > _ADMISSIBILITY_TOLERANCE * scale:
            raise InputError(f"shape {label} = {value:.3g}: must be 0 (admissibility conditions of Eq. 30)")


def _shape_pair(array: SolarArray, shape) -> tuple[ShapeFunction, ShapeFunction, str, float]:
    from thermovib.structure.modes import flexural_modes

    first = flexural_modes(array, count=1)[0]
    if shape is None:
        return first.truss_shape, first.blanket_shape, "first flexural mode", first.omega
    if hasattr(shape, "truss_shape") and hasattr(shape, "blanket_shape"):
        return shape.truss_shape, shape.blanket_shape, "user", first.omega
    try:
        truss_shape, blanket_shape = shape
    except (TypeError, ValueError):
        raise InputError(
            "shape: must be None, a mode object with truss_shape/blanket_shape, or a pair "
            "(N_b, N_sb) of callables f(x, derivative)"
        ) from None
    if not (callable(truss_shape) and callable(blanket_shape)):
        raise InputError("shape: both N_b and N_sb must be callables f(x, derivative)")
    return truss_shape, blanket_shape, "user", first.omega


def sdof_reduction(array: SolarArray, shape=None, *, quadrature_order: int = DEFAULT_QUADRATURE_ORDER) -> SdofReduction:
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
        Gauss-Legendre points on [0, L] (>= 4).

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
    >>> round(reduction.omega0 / reduction.first_flexural_omega, 4)
    1.0
    """
    checks.integer(quadrature_order, "quadrature_order", 4)
    if shape is None:
        return _default_reduction(array, quadrature_order)
    return _reduce(array, shape, quadrature_order)


@functools.lru_cache(maxsize=64)
def _default_reduction(array: SolarArray, quadrature_order: int) -> SdofReduction:
    return _reduce(array, None, quadrature_order)


def _reduce(array: SolarArray, shape, quadrature_order: int) -> SdofReduction:
    truss, blanket = array.truss, array.blanket
    length = truss.length
    truss_shape, blanket_shape, shape_name, first_omega = _shape_pair(array, shape)
    if shape_name == "user":
        _check_admissible(truss_shape, blanket_shape, length)
    nodes, weights = _gauss_legendre(length, quadrature_order)
    deflection = _evaluate(truss_shape, nodes, 0, "N_b")
    slope = _evaluate(truss_shape, nodes, 1, "N_b")
    curvature = _evaluate(truss_shape, nodes, 2, "N_b")
    blanket_deflection = _evaluate(blanket_shape, nodes, 0, "N_sb")
    blanket_slope = _evaluate(blanket_shape, nodes, 1, "N_sb")
    tip_value = float(_evaluate(truss_shape, np.float64(length), 0, "N_b"))
    tip_slope = float(_evaluate(truss_shape, np.float64(length), 1, "N_b"))

    integral = lambda values: float(np.dot(weights, values))
    stiffness_terms = (  # Eq. (31b)
        truss.flexural_stiffness * integral(curvature**2),
        -truss.axial_load * integral(slope**2),
        truss.axial_load * integral(blanket_slope**2),
    )
    mass_terms = (  # Eq. (31c)
        truss.mass_per_length * integral(deflection**2),
        2.0 * blanket.width * blanket.mass_per_area * integral(blanket_deflection**2),
        array.spreader_bar.mass * tip_value**2,
    )
    stiffness, mass = math.fsum(stiffness_terms), math.fsum(mass_terms)
    for values in (nodes, weights, slope, curvature):  # shared through the cache: keep them immutable
        values.flags.writeable = False
    if not stiffness > 0:
        raise InputError(f"shape: gives K = {stiffness:.6g} N/m of Eq. (31b): must be > 0")
    return SdofReduction(
        stiffness=stiffness,
        mass=mass,
        first_flexural_omega=first_omega,
        slope_curvature_integral=integral(slope * curvature),
        curvature_integral=integral(curvature),
        tip_slope=tip_slope,
        tip_value=tip_value,
        stiffness_terms=stiffness_terms,
        mass_terms=mass_terms,
        shape_name=shape_name,
        quadrature_order=quadrature_order,
        nodes=nodes,
        weights=weights,
        slope_at_nodes=slope,
        curvature_at_nodes=curvature,
        case=array.to_dict(),
    )
