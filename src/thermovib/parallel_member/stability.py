"""Thermal flutter under parallel-member shadowing: the cubic of Eq. (34) and Eqs. (35-37).

With the thermal moment of Eq. (29) the reduced equation of motion is (Eqs. 32-33)

    U'' + 2 zeta omega_0 U' + omega_0^2 U + c_0 int_0^t U dt = -b_0 t,
    c_0 = C sin(theta_s) int N_b' N_b'' dx / M,   b_0 = C cos(theta_s) int N_b'' dx / M,

with C of Eq. (32c). The slope is linearised as cos(theta_s - w') ~ cos(theta_s) + w' sin(theta_s)
(the Taylor expansion; the paper prints '-', but Eqs. 33-34 follow from '+'). The characteristic
polynomial is q(s) = s^3 + 2 zeta omega_0 s^2 + omega_0^2 s + c_0 (Eq. 34).

Because alpha (1 - SHAD) q_s = 4 sigma epsilon T_R^4 and I = A D^2 / 4, C = EI alpha_T cos(gamma)
T_R / (D tau), so c_0 = eta omega_0^2 / tau with eta of Eq. (36b), and the Routh-Hurwitz
condition 2 zeta omega_0^3 > c_0 (Eq. 35) is exactly eta < eta_cr = 2 zeta / kappa (Eq. 37).

For eta > 0 the real root is negative (about -eta / tau) and the design is stable when the
oscillatory pair is, i.e. when eta < eta_cr. For eta <= 0 (theta_s <= 0) the oscillatory pair
always lies in the left half-plane: thermal flutter is impossible, the paper's "unconditionally
stable". The real root is then >= 0 (about |eta| / tau): a slow, non-oscillatory thermal drift
(divergence) of the quasi-static deflection on the thermal time scale tau / |eta|, reported as
:attr:`FlutterPoint.divergent`; it is not a vibration and the paper's criterion does not address it.

The groups are computed by :func:`flutter_groups` on arrays of designs; one point
(:func:`flutter_point`) and Fig. 12 (:func:`stability_map`) are batches of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray, degrees
from thermovib.designs import DesignBatch, check_parameter
from thermovib.errors import InputError
from thermovib.parallel_member import thermal
from thermovib.parallel_member.reduction import SdofReduction, sdof_reduction
from thermovib.plotting import flutter as flutter_plots
from thermovib.results import Result, Table

DEFAULT_KAPPA_DECADES = 2.0
"""Half-width of the default kappa range of the boundary curves of a stability map [decades]."""


@dataclass(frozen=True)
class FlutterGroups:
    """The thermal-flutter groups of every design (Eqs. 32c, 34, 36-37), one array per quantity.

    Attributes
    ----------
    shadow_factor : SHAD of the rear longeron [-].
    radiation_temperature : T_R of Eq. (36d) [K].
    thermal_time_constant : tau of Eq. (36a) [s].
    kappa : 1 / (omega_0 tau) of Eq. (36c) [-].
    eta : the stability parameter of Eq. (36b) [-].
    eta_critical : 2 zeta / kappa (Eq. 37) [-].
    margin : eta_critical / eta for eta > 0, +inf for eta <= 0 [-].
    stable : eta < eta_critical (Eq. 37).
    coupling : C of Eq. (32c) [N m/s].
    constant : c_0 of Eq. (34) [1/s^3].
    """

    shadow_factor: np.ndarray
    radiation_temperature: np.ndarray
    thermal_time_constant: np.ndarray
    kappa: np.ndarray
    eta: np.ndarray
    eta_critical: np.ndarray
    margin: np.ndarray
    stable: np.ndarray
    coupling: np.ndarray
    constant: np.ndarray


def flutter_groups(
    batch: DesignBatch, reduction: Any, *, shadow_factor: Any = None, cant_angle: Any = None
) -> FlutterGroups:
    """kappa, eta, eta_cr, the margin and the Eq. (34) constant of every design.

    Parameters
    ----------
    batch : DesignBatch
        Must set ``solar_angle`` [rad] and ``damping_ratio`` [-].
    reduction : Reductions or SdofReduction
        K, M, omega_0 and int N_b' N_b'' of the designs (arrays broadcast with the batch).
    shadow_factor : array_like, optional
        SHAD of the rear longeron [-]; the aligned width average if not given.
    cant_angle : array_like, optional
        gamma of Eqs. (28, 36b) [rad]; the designs' truss cant angle if not given.

    Notes
    -----
    T_R (36d), 1/tau = 4 sigma eps T_R^3 / (rho c d) (36a), kappa = 1 / (omega_0 tau) (36c),
    eta = (alpha_T T_R / D)(EI / K) int N_b' N_b'' dx cos(gamma) sin(theta_s) (36b),
    eta_cr = 2 zeta / kappa and stability eta < eta_cr (37); C = M_T per kelvin times the heating
    rate (Eqs. 28, 32c) and c_0 = C sin(theta_s) int N_b' N_b'' dx / M (34).
    """
    shad = thermal.rear_shadow_factor(batch, shadow_factor)
    gamma = thermal.cant(batch, cant_angle)
    theta = batch["solar_angle"]
    temperature = thermal.radiation_temperature(batch, shad)
    tau = thermal.thermal_time_constant(batch, shad)
    omega0 = np.asarray(reduction.omega0_rad_s, dtype=float)
    slope_curvature = np.asarray(reduction.slope_curvature_integral, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        kappa = 1.0 / (omega0 * tau)
        eta = (
            batch["longeron.thermal_expansion"]
            * temperature
            / batch["truss.longeron_spacing"]
            * batch["truss.flexural_stiffness"]
            / np.asarray(reduction.stiffness)
            * slope_curvature
            * np.cos(gamma)
            * np.sin(theta)
        )
        eta_critical = 2.0 * batch["damping_ratio"] / kappa
        margin = np.where(eta > 0, eta_critical / np.where(eta > 0, eta, 1.0), np.inf)
        coupling = thermal.thermal_moment(batch, thermal.heating_rate_difference(batch, shad), gamma)
        constant = coupling * np.sin(theta) * slope_curvature / np.asarray(reduction.mass)
    shape = (batch.size,)
    return FlutterGroups(
        *(
            np.broadcast_to(value, shape)
            for value in (
                shad,
                temperature,
                tau,
                kappa,
                eta,
                eta_critical,
                margin,
                eta < eta_critical,
                coupling,
                constant,
            )
        )
    )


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


def resolve_reduction(array: SolarArray, reduction: SdofReduction | None) -> SdofReduction:
    """The default reduction of ``array``, or ``reduction`` after checking it is of the same structure."""
    if reduction is None:
        return sdof_reduction(array)
    if not isinstance(reduction, SdofReduction):
        raise InputError(f"reduction: must be an SdofReduction, got {type(reduction).__name__}", field="reduction")
    if not array.same_structure(reduction.array):
        raise InputError(
            "reduction: was computed for a different truss, blanket or spreader bar than this array", field="reduction"
        )
    return reduction


def thermal_coupling_coefficient(
    array: SolarArray, *, cant_angle: float | None = None, shadow_factor: float | None = None
) -> float:
    """C of Eq. (32c) [N m / s]: the rate of growth of the thermal moment at normal incidence.

    C = E alpha_T D A cos(gamma) / 4 * alpha (1 - SHAD) q_s / (rho c d) (Eqs. 28, 29).
    """
    return thermal.thermal_moment(
        array, thermal.heating_rate_difference(array, shadow_factor), thermal.cant(array, cant_angle)
    )


@dataclass(frozen=True)
class FlutterPoint(Result):
    """The thermal-flutter stability of one design point (Eqs. 34-37).

    Attributes
    ----------
    array : SolarArray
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
    omega0_rad_s : float
        sqrt(K / M) [rad/s].
    shadow_factor : float
        SHAD of the rear longeron [-].
    coefficients : tuple of float
        (1, 2 zeta omega_0, omega_0^2, c_0) of Eq. (34).
    blanket_force : {"printed", "pull"}
        The force of the blanket term of Eq. (31b) in the reduction omega_0 comes from
        (:data:`~thermovib.parallel_member.reduction.BLANKET_FORCES`).
    """

    array: SolarArray = field(repr=False)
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
    omega0_rad_s: float
    shadow_factor: float
    coefficients: tuple[float, float, float, float]
    blanket_force: str = "printed"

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
    def oscillation_frequency_rad_s(self) -> float:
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
        """Plain data of the point (as listed inside a stability map)."""
        return {
            "solar_angle_deg": degrees(self.solar_angle),
            "damping_ratio": self.damping_ratio,
            "cant_angle_deg": degrees(self.cant_angle),
            "eta": self.eta,
            "kappa": self.kappa,
            "eta_critical": self.eta_critical,
            "margin": self.margin,
            "stable": bool(self.stable),
            "roots": [[root.real, root.imag] for root in self.roots],
            "growth_rate_per_s": self.growth_rate,
            "oscillation_frequency_rad_s": self.oscillation_frequency_rad_s,
            "thermal_root_per_s": self.thermal_root,
            "divergent": bool(self.divergent),
            "blanket_force": self.blanket_force,
        }

    def details(self) -> dict[str, Any]:
        return {
            "omega0_rad_s": self.omega0_rad_s,
            "radiation_temperature_k": self.radiation_temperature,
            "thermal_time_constant_s": self.thermal_time_constant,
            "shadow_factor": self.shadow_factor,
            "characteristic_coefficients": list(self.coefficients),
        }

    def to_table(self) -> Table:
        return _points_table((self,))

    def plot(self, ax: Any = None) -> Any:
        """The roots of q(s) of Eq. (34) in the complex plane, with the stability boundary."""
        return flutter_plots.plot_characteristic_roots(self, ax=ax)


def _points_table(points) -> Table:
    return Table.of(
        [
            ("solar_angle_deg", "deg", "solar inclination theta_s"),
            ("damping_ratio", "", "zeta"),
            ("kappa", "", "1/(omega_0 tau), Eq. 36c"),
            ("eta", "", "Eq. 36b"),
            ("eta_critical", "", "2 zeta/kappa, Eq. 37"),
            ("margin", "", "eta_critical/eta (inf where eta <= 0)"),
            ("stable", "", "eta < eta_critical"),
        ],
        [
            [degrees(p.solar_angle) for p in points],
            [p.damping_ratio for p in points],
            [p.kappa for p in points],
            [p.eta for p in points],
            [p.eta_critical for p in points],
            [p.margin for p in points],
            [bool(p.stable) for p in points],
        ],
    )


def _points(
    array: SolarArray, angles: np.ndarray, dampings: np.ndarray, gamma: float, shad: float, reduction: SdofReduction
) -> tuple[FlutterPoint, ...]:
    """The FlutterPoint of every (theta_s, zeta) pair, evaluated as one batch."""
    batch = DesignBatch.from_case(array, {"solar_angle": angles, "damping_ratio": dampings}, preload="stated")
    groups = flutter_groups(batch, reduction, shadow_factor=shad, cant_angle=gamma)
    omega0 = reduction.omega0_rad_s
    points = []
    for index, (theta, zeta) in enumerate(zip(angles, dampings)):
        coefficients = (1.0, 2.0 * float(zeta) * omega0, omega0**2, float(groups.constant[index]))
        eta = float(groups.eta[index])
        points.append(
            FlutterPoint(
                array=array,
                solar_angle=float(theta),
                damping_ratio=float(zeta),
                cant_angle=gamma,
                eta=eta,
                kappa=float(groups.kappa[index]),
                eta_critical=float(groups.eta_critical[index]),
                margin=float(groups.margin[index]),
                stable=bool(groups.stable[index]),
                roots=characteristic_roots(coefficients),
                radiation_temperature=float(groups.radiation_temperature[index]),
                thermal_time_constant=float(groups.thermal_time_constant[index]),
                omega0_rad_s=omega0,
                shadow_factor=shad,
                coefficients=coefficients,
                blanket_force=reduction.blanket_force,
            )
        )
    return tuple(points)


def flutter_point(
    array: SolarArray,
    *,
    solar_angle: float,
    damping_ratio: float,
    cant_angle: float | None = None,
    reduction: SdofReduction | None = None,
    shadow_factor: float | None = None,
) -> FlutterPoint:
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
        Precomputed :func:`~thermovib.parallel_member.reduction.sdof_reduction` of the same structure.
    shadow_factor : float, optional
        SHAD of the rear longeron; default the aligned width-averaged value.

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
    theta = check_parameter("solar_angle", solar_angle)
    zeta = check_parameter("damping_ratio", damping_ratio)
    gamma = thermal.cant(array, cant_angle)
    shad = thermal.rear_shadow_factor(array, shadow_factor)
    reduction = resolve_reduction(array, reduction)
    return _points(array, np.array([theta]), np.array([zeta]), gamma, shad, reduction)[0]


def stability_parameter(
    array: SolarArray,
    *,
    solar_angle: float,
    cant_angle: float | None = None,
    reduction: SdofReduction | None = None,
    shadow_factor: float | None = None,
) -> float:
    """Nondimensional stability parameter eta (Eq. 36b) of one array."""
    return flutter_point(
        array,
        solar_angle=solar_angle,
        damping_ratio=0.5,
        cant_angle=cant_angle,
        reduction=reduction,
        shadow_factor=shadow_factor,
    ).eta


def time_constant_ratio(
    array: SolarArray, *, reduction: SdofReduction | None = None, shadow_factor: float | None = None
) -> float:
    """kappa = 1 / (omega_0 tau) (Eq. 36c): structural over thermal response time [-]."""
    return flutter_point(
        array, solar_angle=0.0, damping_ratio=0.5, reduction=reduction, shadow_factor=shadow_factor
    ).kappa


def characteristic_coefficients(
    array: SolarArray,
    *,
    solar_angle: float,
    damping_ratio: float,
    cant_angle: float | None = None,
    reduction: SdofReduction | None = None,
    shadow_factor: float | None = None,
) -> tuple[float, float, float, float]:
    """Coefficients (1, 2 zeta omega_0, omega_0^2, c_0) of q(s) of Eq. (34), c_0 [1/s^3]."""
    return flutter_point(
        array,
        solar_angle=solar_angle,
        damping_ratio=damping_ratio,
        cant_angle=cant_angle,
        reduction=reduction,
        shadow_factor=shadow_factor,
    ).coefficients


@dataclass(frozen=True)
class StabilityMap(Result):
    """Fig. 12: stability boundaries eta_cr = 2 zeta / kappa and the design points of a case.

    Attributes
    ----------
    array : SolarArray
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
    """

    array: SolarArray = field(repr=False)
    points: tuple[FlutterPoint, ...]
    solar_angles: np.ndarray
    damping_ratios: np.ndarray
    cant_angle: float
    kappa: float
    boundary_kappa: np.ndarray
    boundary_eta: np.ndarray
    reduction: SdofReduction = field(repr=False)
    radiation_temperature: float
    thermal_time_constant: float
    shadow_factor: float

    @property
    def all_stable(self) -> bool:
        """True if no point flutters."""
        return all(point.stable for point in self.points)

    @property
    def minimum_margin(self) -> float:
        """Smallest eta_cr / eta over the points (inf if every eta <= 0)."""
        return min(point.margin for point in self.points)

    def summary(self) -> dict[str, Any]:
        reduction = self.reduction
        return {
            "stiffness_n_per_m": reduction.stiffness,
            "mass_kg": reduction.mass,
            "omega0_rad_s": reduction.omega0_rad_s,
            "frequency_hz": reduction.frequency_hz,
            "first_flexural_hz": reduction.first_flexural_hz,
            "frequency_error": reduction.frequency_error,
            "blanket_force": reduction.blanket_force,
            "slope_curvature_integral_per_m2": reduction.slope_curvature_integral,
            "radiation_temperature_k": self.radiation_temperature,
            "thermal_time_constant_s": self.thermal_time_constant,
            "shadow_factor": self.shadow_factor,
            "kappa": self.kappa,
            "cant_angle_deg": degrees(self.cant_angle),
            "all_stable": self.all_stable,
            "minimum_margin": self.minimum_margin,
        }

    def details(self) -> dict[str, Any]:
        return {
            "points": [point.summary() for point in self.points],
            "boundaries": [
                {"damping_ratio": float(zeta), "kappa": self.boundary_kappa.tolist(), "eta_critical": row.tolist()}
                for zeta, row in zip(self.damping_ratios, self.boundary_eta)
            ],
        }

    def to_table(self) -> Table:
        return _points_table(self.points)

    def plot(self, ax: Any = None) -> Any:
        """Fig. 12 on log-log axes."""
        return flutter_plots.plot_stability_map(self, ax=ax)


def _value_list(values: Any, name: str) -> np.ndarray:
    try:
        values = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{name}: must be a non-empty list of numbers", field=name) from None
    if values.ndim != 1 or values.size == 0:
        raise InputError(f"{name}: must be a non-empty list of numbers", field=name)
    return values


def stability_map(
    array: SolarArray,
    *,
    solar_angles,
    damping_ratios,
    cant_angle: float | None = None,
    kappa_range: tuple[float, float] | None = None,
    boundary_points: int = 61,
    reduction: SdofReduction | None = None,
    shadow_factor: float | None = None,
) -> StabilityMap:
    """Stability map of Fig. 12: design points and boundaries for several damping ratios.

    Parameters
    ----------
    solar_angles : array_like
        theta_s [rad], each |theta_s| < 90 deg.
    damping_ratios : array_like
        zeta, each in (0, 1).
    cant_angle : float, optional
        gamma [rad]; default ``array.truss.cant_angle``, as in every analysis of the package and the
        command line (pass 0 for the geometry of Fig. 12).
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
    angles = _value_list(solar_angles, "solar_angles")
    dampings = _value_list(damping_ratios, "damping_ratios")
    for angle in angles:
        check_parameter("solar_angle", float(angle))
    for zeta in dampings:
        check_parameter("damping_ratio", float(zeta))
    boundary_points = validation.integer(boundary_points, "boundary_points", 2, 100_000)
    gamma = thermal.cant(array, cant_angle)
    shad = thermal.rear_shadow_factor(array, shadow_factor)
    reduction = resolve_reduction(array, reduction)
    grid_angles, grid_dampings = np.repeat(angles, dampings.size), np.tile(dampings, angles.size)
    points = _points(array, grid_angles, grid_dampings, gamma, shad, reduction)
    kappa = points[0].kappa
    if kappa_range is None:
        kappa_range = (kappa * 10.0**-DEFAULT_KAPPA_DECADES, kappa * 10.0**DEFAULT_KAPPA_DECADES)
    low, high = (float(value) for value in kappa_range)
    if not (0 < low < high and math.isfinite(high)):
        raise InputError(f"kappa_range = ({low:.6g}, {high:.6g}): must satisfy 0 < low < high", field="kappa_range")
    boundary_kappa = np.geomspace(low, high, boundary_points)
    return StabilityMap(
        array=array,
        points=points,
        solar_angles=angles,
        damping_ratios=dampings,
        cant_angle=gamma,
        kappa=kappa,
        boundary_kappa=boundary_kappa,
        boundary_eta=2.0 * dampings[:, None] / boundary_kappa[None, :],
        reduction=reduction,
        radiation_temperature=points[0].radiation_temperature,
        thermal_time_constant=points[0].thermal_time_constant,
        shadow_factor=shad,
    )
