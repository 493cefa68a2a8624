"""Thermal flutter under parallel-member shadowing: the cubic of Eq. (34) and Eqs. (35-37).

With the thermal moment of Eq. (29) the reduced equation of motion is (Eqs. 32-33)

    U'' + 2 zeta omega_0 U' + omega_0^2 U + c_0 int_0^t U dt = -b_0 t,
    c_0 = C sin(theta_s) int N_b' N_b'' dx / M,   b_0 = C cos(theta_s) int N_b'' dx / M,

with C of Eq. (32c). The slope is linearised as cos(theta_s - w') ~ cos(theta_s) + w' sin(theta_s)
(the Taylor expansion; the paper prints '-', but Eqs. 33-34 follow from '+', NOTES.md). The
characteristic polynomial is q(s) = s^3 + 2 zeta omega_0 s^2 + omega_0^2 s + c_0 (Eq. 34).

Because alpha (1 - SHAD) q_s = 4 sigma epsilon T_R^4 and I = A D^2 / 4, C = EI alpha_T cos(gamma)
T_R / (D tau), so c_0 = eta omega_0^2 / tau with eta of Eq. (36b), and the Routh-Hurwitz
condition 2 zeta omega_0^3 > c_0 (Eq. 35) is exactly eta < eta_cr = 2 zeta / kappa (Eq. 37).

For eta > 0 the real root is negative (about -eta / tau) and the design is stable when the
oscillatory pair is, i.e. when eta < eta_cr. For eta <= 0 (theta_s <= 0, or cos gamma < 0 cannot
occur) the oscillatory pair always lies in the left half-plane: thermal flutter is impossible,
which is the paper's "unconditionally stable". The real root is then >= 0 (about |eta| / tau): a
slow, non-oscillatory thermal drift (divergence) of the quasi-static deflection on the thermal
time scale tau / |eta|, reported as :attr:`FlutterPoint.divergent`; it is not a vibration and the
paper's criterion does not address it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib.config import SolarArray
from thermovib.coupled.reduction import SdofReduction, sdof_reduction
from thermovib import checks
from thermovib.errors import InputError
from thermovib.thermal.parallel_member import (
    _cant,
    _rear_shadow_factor,
    heating_rate_difference,
    radiation_temperature,
    thermal_moment,
    thermal_time_constant,
)

DEFAULT_KAPPA_DECADES = 2.0
"""Half-width of the default kappa range of the boundary curves of a stability map [decades]."""


def _structural_sections(case: dict[str, Any]) -> tuple:
    truss = {key: value for key, value in case["truss"].items() if key != "cant_angle"}
    return truss, case["blanket"], case["spreader_bar"]


def resolve_reduction(array: SolarArray, reduction: SdofReduction | None) -> SdofReduction:
    """The default reduction of ``array``, or ``reduction`` after checking it is of the same structure."""
    if reduction is None:
        return sdof_reduction(array)
    if not isinstance(reduction, SdofReduction):
        raise InputError(f"reduction: must be an SdofReduction, got {type(reduction).__name__}")
    if _structural_sections(reduction.case) != _structural_sections(array.to_dict()):
        raise InputError("reduction: was computed for a different truss, blanket or spreader bar than this array")
    return reduction


def thermal_coupling_coefficient(array: SolarArray, *, cant_angle: float | None = None,
                                 shadow_factor: float | None = None) -> float:
    """C of Eq. (32c) [N m / s]: the rate of growth of the thermal moment at normal incidence.

    C = E alpha_T D A cos(gamma) / 4 * alpha (1 - SHAD) q_s / (rho c d) (Eqs. 28, 29).
    """
    return thermal_moment(array, heating_rate_difference(array, shadow_factor), cant_angle)


def stability_parameter(array: SolarArray, *, solar_angle: float, cant_angle: float | None = None,
                        reduction: SdofReduction | None = None, shadow_factor: float | None = None) -> float:
    """Nondimensional stability parameter eta (Eq. 36b).

    eta = (alpha_T T_R / D) (EI / K) int_0^L N_b' N_b'' dx cos(gamma) sin(theta_s).

    Parameters
    ----------
    solar_angle : float
        theta_s [rad], |theta_s| < 90 deg.
    cant_angle : float, optional
        gamma [rad]; default ``array.truss.cant_angle``.
    reduction : SdofReduction, optional
        Precomputed reduction of the same structure (default: :func:`sdof_reduction`).
    shadow_factor : float, optional
        SHAD of the rear longeron (default as in
        :func:`~thermovib.thermal.parallel_member.radiation_temperature`).
    """
    theta = checks.solar_angle(solar_angle)
    gamma = _cant(array, cant_angle)
    reduction = resolve_reduction(array, reduction)
    truss = array.truss
    return (array.longeron.thermal_expansion * radiation_temperature(array, shadow_factor) / truss.longeron_spacing
            * truss.flexural_stiffness / reduction.stiffness * reduction.slope_curvature_integral
            * math.cos(gamma) * math.sin(theta))


def time_constant_ratio(array: SolarArray, *, reduction: SdofReduction | None = None,
                        shadow_factor: float | None = None) -> float:
    """kappa = 1 / (omega_0 tau) (Eq. 36c): structural over thermal response time [-]."""
    reduction = resolve_reduction(array, reduction)
    return 1.0 / (reduction.omega0 * thermal_time_constant(array, shadow_factor))


def characteristic_coefficients(array: SolarArray, *, solar_angle: float, damping_ratio: float,
                                cant_angle: float | None = None, reduction: SdofReduction | None = None,
                                shadow_factor: float | None = None) -> tuple[float, float, float, float]:
    """Coefficients (1, 2 zeta omega_0, omega_0^2, c_0) of q(s) of Eq. (34), c_0 [1/s^3].

    c_0 = C sin(theta_s) int N_b' N_b'' dx / M, with C of Eq. (32c).
    """
    theta = checks.solar_angle(solar_angle)
    zeta = checks.damping_ratio(damping_ratio)
    reduction = resolve_reduction(array, reduction)
    coupling = thermal_coupling_coefficient(array, cant_angle=cant_angle, shadow_factor=shadow_factor)
    constant = coupling * math.sin(theta) * reduction.slope_curvature_integral / reduction.mass
    return 1.0, 2.0 * zeta * reduction.omega0, reduction.omega0**2, constant


def _polish(coefficients, root: complex) -> complex:
    for _ in range(3):
        value = ((root + coefficients[1]) * root + coefficients[2]) * root + coefficients[3]
        slope = (3.0 * root + 2.0 * coefficients[1]) * root + coefficients[2]
        if slope == 0:
            break
        step = value / slope
        root -= step
        if abs(step) <= 1e-16 * abs(root):
            break
    return root


def characteristic_roots(coefficients) -> tuple[complex, complex, complex]:
    """The three roots of the monic cubic ``coefficients`` = (1, a2, a1, a0), Newton-polished.

    Ordered: with one real root and a complex pair, (real, pair with Im > 0, pair with Im < 0);
    with three real roots, by decreasing real part. Real roots have an exactly zero imaginary part.
    """
    coefficients = [float(value) for value in coefficients]
    if coefficients[0] != 1.0:
        raise InputError(f"coefficients[0] = {coefficients[0]}: the cubic must be monic")
    raw = [_polish(coefficients, complex(root)) for root in np.roots(coefficients)]
    scale = max(abs(root) for root in raw)
    complex_roots = [root for root in raw if abs(root.imag) > 1e-9 * scale]
    if complex_roots:
        real = [root for root in raw if abs(root.imag) <= 1e-9 * scale]
        upper = max(complex_roots, key=lambda root: root.imag)
        upper = complex(upper.real, abs(upper.imag))
        # The real root follows from the sum of the roots, -a2, free of the companion-matrix error.
        real_root = real[0].real if real else -coefficients[1] - 2.0 * upper.real
        return complex(real_root, 0.0), upper, upper.conjugate()
    ordered = sorted((root.real for root in raw), reverse=True)
    return tuple(complex(value, 0.0) for value in ordered)  # type: ignore[return-value]


@dataclass(frozen=True)
class FlutterPoint:
    """The thermal-flutter stability of one design point (Eqs. 34-37).

    Attributes
    ----------
    solar_angle : float
        theta_s [rad].
    damping_ratio : float
        zeta [-].
    cant_angle : float
        gamma [rad].
    eta : float
        Stability parameter of Eq. (36b) [-].
    kappa : float
        1 / (omega_0 tau) of Eq. (36c) [-].
    eta_critical : float
        2 zeta / kappa (Eq. 37) [-].
    margin : float
        eta_critical / eta for eta > 0; ``math.inf`` for eta <= 0 (serialised as null).
    stable : bool
        eta < eta_critical: no thermal flutter (always true for eta <= 0).
    roots : tuple of complex
        The roots of q(s) of Eq. (34) [1/s], ordered as :func:`characteristic_roots`.
    radiation_temperature : float
        T_R of Eq. (36d) [K].
    thermal_time_constant : float
        tau of Eq. (36a) [s].
    omega0 : float
        sqrt(K / M) [rad/s].
    shadow_factor : float
        SHAD of the rear longeron [-].
    coefficients : tuple of float
        (1, 2 zeta omega_0, omega_0^2, c_0) of Eq. (34).
    case : dict
    """

    solar_angle: float
    damping_ratio: float
    cant_angle: float
    eta: float
    kappa: float
    eta_critical: float
    margin: float
    stable: bool
    roots: tuple[complex, complex, complex]
    radiation_temperature: float
    thermal_time_constant: float
    omega0: float
    shadow_factor: float
    coefficients: tuple[float, float, float, float]
    case: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def oscillatory_root(self) -> complex | None:
        """The root with Im > 0 (the damped vibration), or None if all three are real."""
        upper = self.roots[1]
        return upper if upper.imag > 0 else None

    @property
    def growth_rate(self) -> float:
        """Re of the oscillatory roots [1/s]: < 0 decays, > 0 is thermal flutter (nan if none)."""
        root = self.oscillatory_root
        return root.real if root is not None else math.nan

    @property
    def oscillation_frequency(self) -> float:
        """Im of the oscillatory root [rad/s] (nan if none)."""
        root = self.oscillatory_root
        return root.imag if root is not None else math.nan

    @property
    def thermal_root(self) -> float:
        """The real root [1/s] (about -eta / tau): the slow thermal mode of the quasi-static deflection."""
        return self.roots[0].real

    @property
    def divergent(self) -> bool:
        """c_0 < 0 (eta < 0): the real root is positive, a slow non-oscillatory thermal drift."""
        return self.coefficients[3] < 0

    def summary(self) -> dict[str, Any]:
        """Plain data of the point without the case (as listed inside a stability map)."""
        return {
            "solar_angle_deg": math.degrees(self.solar_angle),
            "damping_ratio": self.damping_ratio,
            "cant_angle_deg": math.degrees(self.cant_angle),
            "eta": self.eta,
            "kappa": self.kappa,
            "eta_critical": self.eta_critical,
            "margin": self.margin,
            "stable": bool(self.stable),
            "roots": [[root.real, root.imag] for root in self.roots],
            "growth_rate_per_s": self.growth_rate,
            "oscillation_frequency_rad_s": self.oscillation_frequency,
            "thermal_root_per_s": self.thermal_root,
            "divergent": bool(self.divergent),
        }

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form with the thermal groups and provenance."""
        from thermovib.results import provenance

        return {
            **self.summary(),
            "omega0_rad_s": self.omega0,
            "radiation_temperature_k": self.radiation_temperature,
            "thermal_time_constant_s": self.thermal_time_constant,
            "shadow_factor": self.shadow_factor,
            "characteristic_coefficients": list(self.coefficients),
            **provenance(self.case),
        }


def flutter_point(array: SolarArray, *, solar_angle: float, damping_ratio: float, cant_angle: float | None = None,
                  reduction: SdofReduction | None = None, shadow_factor: float | None = None) -> FlutterPoint:
    """Thermal-flutter stability of ``array`` for one solar inclination and damping ratio.

    Parameters
    ----------
    array : SolarArray
    solar_angle : float
        Inclination theta_s of the solar vector from the blanket normal [rad], |theta_s| < 90 deg
        (Fig. 6).
    damping_ratio : float
        Equivalent viscous damping ratio zeta of the first mode, in (0, 1) (Eq. 32a).
    cant_angle : float, optional
        Truss cant angle gamma [rad] (Eq. 28); default ``array.truss.cant_angle``.
    reduction : SdofReduction, optional
        Precomputed :func:`~thermovib.coupled.reduction.sdof_reduction` of the same structure.
    shadow_factor : float, optional
        SHAD of the rear longeron; default the aligned width-averaged value (see
        :mod:`thermovib.thermal.parallel_member`).

    Returns
    -------
    FlutterPoint

    Raises
    ------
    InputError
        For zeta outside (0, 1), |theta_s| >= 90 deg or |gamma| >= 90 deg.

    Notes
    -----
    Eqs. (34-37); see the module docstring for the identity c_0 = eta omega_0^2 / tau.

    Examples
    --------
    >>> import math
    >>> from thermovib import load_case
    >>> point = flutter_point(load_case("ssf"), solar_angle=math.radians(80), damping_ratio=2e-4, cant_angle=0.0)
    >>> point.stable
    True
    """
    theta = checks.solar_angle(solar_angle)
    zeta = checks.damping_ratio(damping_ratio)
    gamma = _cant(array, cant_angle)
    shad = _rear_shadow_factor(array, shadow_factor)
    reduction = resolve_reduction(array, reduction)
    eta = stability_parameter(array, solar_angle=theta, cant_angle=gamma, reduction=reduction, shadow_factor=shad)
    kappa = time_constant_ratio(array, reduction=reduction, shadow_factor=shad)
    eta_critical = 2.0 * zeta / kappa
    coefficients = characteristic_coefficients(array, solar_angle=theta, damping_ratio=zeta, cant_angle=gamma,
                                               reduction=reduction, shadow_factor=shad)
    return FlutterPoint(
        solar_angle=theta,
        damping_ratio=zeta,
        cant_angle=gamma,
        eta=eta,
        kappa=kappa,
        eta_critical=eta_critical,
        margin=eta_critical / eta if eta > 0 else math.inf,
        stable=bool(eta < eta_critical),
        roots=characteristic_roots(coefficients),
        radiation_temperature=radiation_temperature(array, shad),
        thermal_time_constant=thermal_time_constant(array, shad),
        omega0=reduction.omega0,
        shadow_factor=shad,
        coefficients=coefficients,
        case=array.to_dict(),
    )


@dataclass(frozen=True)
class StabilityMap:
    """Fig. 12: stability boundaries eta_cr = 2 zeta / kappa and the design points of a case.

    Attributes
    ----------
    points : tuple of FlutterPoint
        One per (theta_s, zeta), theta_s varying slowest.
    solar_angles : numpy.ndarray
        theta_s [rad].
    damping_ratios : numpy.ndarray
        zeta [-].
    cant_angle : float
        gamma [rad].
    kappa : float
        The case's kappa (the same for every point) [-].
    boundary_kappa : numpy.ndarray
        kappa values of the boundary curves [-].
    boundary_eta : numpy.ndarray
        eta_cr = 2 zeta / kappa, shape (len(damping_ratios), len(boundary_kappa)) [-].
    reduction : SdofReduction
    radiation_temperature : float
        T_R [K].
    thermal_time_constant : float
        tau [s].
    shadow_factor : float
        SHAD [-].
    case : dict
    """

    points: tuple[FlutterPoint, ...]
    solar_angles: np.ndarray
    damping_ratios: np.ndarray
    cant_angle: float
    kappa: float
    boundary_kappa: np.ndarray
    boundary_eta: np.ndarray
    reduction: SdofReduction = field(repr=False)
    radiation_temperature: float = 0.0
    thermal_time_constant: float = 0.0
    shadow_factor: float = 0.0
    case: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def all_stable(self) -> bool:
        """True if no point flutters."""
        return all(point.stable for point in self.points)

    @property
    def minimum_margin(self) -> float:
        """Smallest eta_cr / eta over the points (inf if every eta <= 0)."""
        return min(point.margin for point in self.points)

    def to_dict(self) -> dict[str, Any]:
        """Plain data, as printed by ``thermovib flutter --json``."""
        from thermovib.results import provenance

        reduction = self.reduction
        return {
            "stiffness_n_per_m": reduction.stiffness,
            "mass_kg": reduction.mass,
            "omega0_rad_s": reduction.omega0,
            "frequency_hz": reduction.frequency_hz,
            "first_flexural_hz": reduction.first_flexural_hz,
            "frequency_error": reduction.frequency_error,
            "slope_curvature_integral_per_m2": reduction.slope_curvature_integral,
            "radiation_temperature_k": self.radiation_temperature,
            "thermal_time_constant_s": self.thermal_time_constant,
            "shadow_factor": self.shadow_factor,
            "kappa": self.kappa,
            "cant_angle_deg": math.degrees(self.cant_angle),
            "all_stable": self.all_stable,
            "minimum_margin": self.minimum_margin,
            "points": [point.summary() for point in self.points],
            "boundaries": [
                {"damping_ratio": float(zeta), "kappa": self.boundary_kappa.tolist(), "eta_critical": row.tolist()}
                for zeta, row in zip(self.damping_ratios, self.boundary_eta)
            ],
            **provenance(self.case),
        }

    def plot(self, ax=None):
        """Fig. 12 on log-log axes; returns the matplotlib Axes."""
        from thermovib.plotting.flutter import plot_stability_map

        return plot_stability_map(self, ax=ax)


def _angle_list(values, name: str) -> np.ndarray:
    values = np.atleast_1d(np.asarray(values, dtype=float))
    if values.ndim != 1 or values.size == 0:
        raise InputError(f"{name}: must be a non-empty list of numbers")
    return values


def stability_map(array: SolarArray, *, solar_angles, damping_ratios, cant_angle: float = 0.0,
                  kappa_range: tuple[float, float] | None = None, boundary_points: int = 61,
                  reduction: SdofReduction | None = None, shadow_factor: float | None = None) -> StabilityMap:
    """Stability map of Fig. 12: design points and boundaries for several damping ratios.

    Parameters
    ----------
    solar_angles : array_like
        theta_s [rad], each |theta_s| < 90 deg.
    damping_ratios : array_like
        zeta, each in (0, 1).
    cant_angle : float, optional
        gamma [rad]; 0 (default) as in Fig. 12.
    kappa_range : (float, float), optional
        kappa interval of the boundary curves; default the case's kappa times 10^(+-2).
    boundary_points : int, optional
        Points per boundary curve (>= 2).
    reduction, shadow_factor
        As in :func:`flutter_point`.

    Returns
    -------
    StabilityMap
    """
    angles = _angle_list(solar_angles, "solar_angles")
    dampings = _angle_list(damping_ratios, "damping_ratios")
    for angle in angles:
        checks.solar_angle(float(angle))
    for zeta in dampings:
        checks.damping_ratio(float(zeta))
    checks.integer(boundary_points, "boundary_points", 2)
    gamma = _cant(array, cant_angle)
    shad = _rear_shadow_factor(array, shadow_factor)
    reduction = resolve_reduction(array, reduction)
    points = tuple(
        flutter_point(array, solar_angle=float(angle), damping_ratio=float(zeta), cant_angle=gamma,
                      reduction=reduction, shadow_factor=shad)
        for angle in angles for zeta in dampings
    )
    kappa = time_constant_ratio(array, reduction=reduction, shadow_factor=shad)
    if kappa_range is None:
        kappa_range = (kappa * 10.0**-DEFAULT_KAPPA_DECADES, kappa * 10.0**DEFAULT_KAPPA_DECADES)
    low, high = (float(value) for value in kappa_range)
    if not (0 < low < high and math.isfinite(high)):
        raise InputError(f"kappa_range = ({low:.6g}, {high:.6g}): must satisfy 0 < low < high")
    boundary_kappa = np.geomspace(low, high, boundary_points)
    return StabilityMap(
        points=points,
        solar_angles=angles,
        damping_ratios=dampings,
        cant_angle=gamma,
        kappa=kappa,
        boundary_kappa=boundary_kappa,
        boundary_eta=2.0 * dampings[:, None] / boundary_kappa[None, :],
        reduction=reduction,
        radiation_temperature=radiation_temperature(array, shad),
        thermal_time_constant=thermal_time_constant(array, shad),
        shadow_factor=shad,
        case=array.to_dict(),
    )
