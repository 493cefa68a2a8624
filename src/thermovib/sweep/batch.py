"""Vectorised batch kernels: many designs at once, with no Python loop per design.

A :class:`DesignBatch` holds one array per case parameter (every field of every section of
:class:`~thermovib.config.SolarArray`, in SI units, angles in radians) and per analysis
parameter (``solar_angle``, ``damping_ratio``). The kernels evaluate, for every design,

* the width-averaged SHAD of the shadowed longeron (Eqs. 2-4, sun in the plane of the members);
* the first N flexural and torsional natural frequencies (Eqs. 15-18);
* the single-degree-of-freedom reduction K, M, omega_0 (Eqs. 30-31);
* the flutter quantities T_R, tau, kappa, eta, eta_cr and the margin eta_cr / eta (Eqs. 36-37).

Root finding is certified exactly as in :mod:`thermovib.structure.roots`, design by design but
in array form: a Wittrick-Williams eigenvalue count J(omega) isolates the j-th root of every
design by bisection, a bracketed solver (Chandrupatla's) refines it on the frequency equation
with its denominators cleared (an entire function, so no pole can be returned), and the count is
checked on both sides of the refined root. A design whose root cannot be certified is reported
as failed; it never gets a silently wrong number.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Callable, Mapping

import numpy as np

from thermovib.config import _CHECKS, SECTIONS, STEFAN_BOLTZMANN, SolarArray, _format_value
from thermovib.coupled.reduction import _gauss_legendre
from thermovib.errors import ConvergenceError, InputError
from thermovib.geometry.shadow import _width_average

ANALYSIS_PARAMETERS: dict[str, dict[str, str]] = {
    "solar_angle": {"symbol": "theta_s", "unit": "rad", "check": "angle",
                    "description": "inclination of the solar vector from the vertical (Fig. 6)"},
    "damping_ratio": {"symbol": "zeta", "unit": "", "check": "damping",
                      "description": "equivalent viscous damping ratio of the first flexural mode"},
}
"""Analysis parameters that are not part of a case (Eqs. 32a, 36b)."""

# The checks of config._CHECKS (they work elementwise), and the analysis ones.
_ARRAY_CHECKS = {**{name: check for name, (check, _) in _CHECKS.items()}, "damping": lambda v: (v > 0) & (v < 1)}
_MESSAGES = {**{name: message for name, (_, message) in _CHECKS.items()}, "damping": "must be in (0, 1)"}


def case_parameters() -> dict[str, dict[str, str]]:
    """Metadata (symbol, unit, description, check) of every case parameter, by dotted name."""
    out = {}
    for section, kind in SECTIONS.items():
        for spec in fields(kind):
            out[f"{section}.{spec.name}"] = dict(spec.metadata)
    return out


PARAMETERS: dict[str, dict[str, str]] = {**case_parameters(), **ANALYSIS_PARAMETERS}
"""Every parameter a batch can vary: dotted case keys in SI units, and the analysis parameters."""

# First clamped-clamped beam eigenvalue (lambda L)^2 (Blevins, Table 8-1), as in structure.modes.
_CLAMPED_CLAMPED_LAMBDA_SQUARED = 4.730040744862704**2
_QUADRATURE_ORDERS = (8, 12, 16, 24, 32)
_QUADRATURE_TOLERANCE = 1e-15
_BLOCK = 8192  # designs per kernel pass: keeps the working set in cache


# --------------------------------------------------------------------------------------------
# Designs
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DesignBatch:
    """Arrays of designs: one float64 array of length ``size`` per parameter [SI units].

    Build it with :meth:`from_case`: the parameters not varied take the base case's value.

    Attributes
    ----------
    values : dict of str to numpy.ndarray
        Dotted case keys (``"truss.length"``) and analysis parameters (``"solar_angle"`` [rad],
        ``"damping_ratio"`` [-]), each of shape (size,).
    size : int
        Number of designs.
    derived : tuple of str
        Parameters computed from others (e.g. ``truss.axial_load`` = 2 b F_x); :func:`validate`
        checks them last, so a design's reason names the input that was given.
    """

    values: dict[str, np.ndarray]
    size: int
    derived: tuple[str, ...] = ()

    @classmethod
    def from_case(cls, base: SolarArray, varied: Mapping[str, Any] | None = None, *,
                  solar_angle: float | None = None, damping_ratio: float | None = None) -> "DesignBatch":
        """Designs that take ``base``'s values except for the ``varied`` arrays.

        Parameters
        ----------
        base : SolarArray
            The base case.
        varied : mapping of str to array_like, optional
            Parameter name (see :data:`PARAMETERS`; SI units, angles in radians) to values;
            all arrays broadcast to one length.
        solar_angle : float, optional
            theta_s for every design not varying it [rad].
        damping_ratio : float, optional
            zeta for every design not varying it [-].
        """
        varied = dict(varied or {})
        for name in varied:
            if name not in PARAMETERS:
                raise InputError(f"{name}: unknown parameter; allowed: {', '.join(PARAMETERS)}")
        arrays = [np.atleast_1d(np.asarray(value, dtype=float)) for value in varied.values()]
        for name, array in zip(varied, arrays):
            if array.ndim != 1:
                raise InputError(f"{name}: must be a one-dimensional array of designs, got shape {array.shape}")
        try:
            size = int(np.broadcast_shapes(*(a.shape for a in arrays))[0]) if arrays else 1
        except ValueError:
            raise InputError("varied parameters: arrays must all have the same length") from None
        values: dict[str, np.ndarray] = {}
        for section in SECTIONS:
            obj = getattr(base, section)
            for spec in fields(obj):
                values[f"{section}.{spec.name}"] = np.full(size, getattr(obj, spec.name))
        for name, value in (("solar_angle", solar_angle), ("damping_ratio", damping_ratio)):
            if value is not None:
                values[name] = np.full(size, float(value))
        for name, array in zip(varied, arrays):
            values[name] = np.ascontiguousarray(np.broadcast_to(array, (size,)), dtype=float)
        return cls(values, size)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[name]
        except KeyError:
            raise InputError(f"{name}: not set in this batch (give it in the base or as a varied parameter)") from None

    def __len__(self) -> int:
        return self.size

    def take(self, index) -> "DesignBatch":
        """The designs at ``index`` (integer array, slice or boolean mask)."""
        values = {name: array[index] for name, array in self.values.items()}
        size = len(next(iter(values.values())))
        return DesignBatch(values, size, self.derived)


def validate(batch: DesignBatch) -> np.ndarray:
    """Why each design is invalid: an object array of one-line reasons, ``None`` where valid.

    The checks are those of the dataclasses of :mod:`thermovib.config` (and of the analysis
    parameters), with the same messages: ranges of every field, longeron spacing above its
    width, axial load below the Euler buckling load (Eq. 14), sun radius below its distance.
    """
    reasons = np.full(batch.size, None, dtype=object)
    unflagged = np.ones(batch.size, dtype=bool)

    def flag(bad: np.ndarray, message: Callable[[int], str]) -> None:
        first = bad & unflagged  # only the first reason of a design is kept
        if first.any():
            for index in np.flatnonzero(first):
                reasons[index] = message(index)
            unflagged[first] = False

    order = [name for name in PARAMETERS if name not in batch.derived] + list(batch.derived)
    for name in order:
        meta = PARAMETERS[name]
        if name not in batch.values:
            continue
        values = batch.values[name]
        flag(~np.isfinite(values), lambda i, n=name: f"{n} = {batch.values[n][i]}: must be finite")
        check, allowed = _ARRAY_CHECKS[meta["check"]], _MESSAGES[meta["check"]]
        with np.errstate(invalid="ignore"):
            bad = ~check(values) & np.isfinite(values)
        flag(bad, lambda i, n=name, u=meta["unit"], a=allowed: f"{n} = {_format_value(batch.values[n][i], u)}: {a}")
    spacing, width = batch["truss.longeron_spacing"], batch["truss.longeron_width"]
    flag(spacing <= width, lambda i: f"truss.longeron_spacing = {spacing[i]:.6g} m: must be > truss.longeron_width = "
                                     f"{width[i]:.6g} m (longerons may not overlap)")
    buckling = euler_buckling_load(batch)
    load = batch["truss.axial_load"]
    flag(load >= buckling, lambda i: f"truss.axial_load = {load[i]:.6g} N: must be below the Euler buckling load "
                                     f"{buckling[i]:.6g} N of Eq. (14) (a buckled truss has no modes)")
    tension = 2.0 * batch["blanket.width"] * batch["blanket.tension_x"]
    with np.errstate(invalid="ignore", divide="ignore"):
        tip = static_tip_stiffness(batch)
    flag(~(tip > 0) & unflagged, lambda i: (
        f"truss.axial_load = {load[i]:.6g} N: the truss buckles statically against the blankets' pull "
        f"2 b F_x = {tension[i]:.6g} N (static tip stiffness {tip[i]:.4g} N/m, must be > 0); in equilibrium "
        "P = 2 b F_x (Eq. 9a)"))
    radius, distance = batch["sun.radius"], batch["sun.distance"]
    flag(radius >= distance, lambda i: f"sun.radius = {radius[i]:.6g} m: must be < sun.distance = {distance[i]:.6g} m")
    return reasons


def static_tip_stiffness(batch: DesignBatch) -> np.ndarray:
    """Static lateral stiffness at the spreader bar of every design [N/m].

    :attr:`thermovib.config.SolarArray.static_tip_stiffness` over arrays: the cantilever truss
    under P, EI lambda^3 cos(lambda L) / (sin(lambda L) - lambda L cos(lambda L)), plus 2 b F_x / L.
    """
    length, stiffness = batch["truss.length"], batch["truss.flexural_stiffness"]
    argument = length * np.sqrt(batch["truss.axial_load"] / stiffness)
    small = argument < 1e-3
    safe = np.where(small, 1.0, argument)
    beam = np.where(small, 3.0 * stiffness / length**3 * (1.0 - argument**2 / 10.0),
                    stiffness * safe**3 / length**3 * np.cos(safe) / (np.sin(safe) - safe * np.cos(safe)))
    return beam + 2.0 * batch["blanket.width"] * batch["blanket.tension_x"] / length


def euler_buckling_load(batch: DesignBatch) -> np.ndarray:
    """P_cr = pi^2 EI / L^2 [N] of every design (Eq. 14, n = 1)."""
    return math.pi**2 * batch["truss.flexural_stiffness"] / batch["truss.length"] ** 2


# --------------------------------------------------------------------------------------------
# Shadowing: Eqs. (2)-(4)
# --------------------------------------------------------------------------------------------

def width_averaged_shadow(batch: DesignBatch, cant_angle=0.0) -> np.ndarray:
    """Width-averaged SHAD of the shadowed longeron of every design [-].

    Parameters
    ----------
    batch : DesignBatch
    cant_angle : array_like, optional
        Angle between the sun line and the plane of the two longerons [rad]; 0 (the default) is
        the aligned case used by the thermal models (Eqs. 24, 26, 36d).

    Notes
    -----
    The algorithm of :func:`thermovib.geometry.shadow.width_averaged_shadow_factor` (breakpoints
    at the disk rim, smoothstep map, 24-point Gauss-Legendre per piece) with the sun's radius
    and distance per design. Designs with the same (D/d, R_s, S, gamma) are evaluated once.
    """
    spacing_ratio = batch["truss.longeron_spacing"] / batch["truss.longeron_width"]
    half_angle = np.arcsin(batch["sun.radius"] / batch["sun.distance"])
    projection = (batch["sun.distance"] / batch["sun.radius"]) / spacing_ratio  # Eq. (2), s / R_s
    cant = np.broadcast_to(np.asarray(cant_angle, dtype=float), spacing_ratio.shape)
    keys = np.stack([spacing_ratio, cant, half_angle, projection], axis=1)
    if keys.shape[0] == 0:
        return np.empty(0)
    if np.all(keys == keys[0]):
        return np.full(keys.shape[0], _width_average(*keys[:1].T)[0])
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    return _width_average(*unique.T)[inverse.reshape(-1)]


# --------------------------------------------------------------------------------------------
# Flexure: Eqs. (15)-(16) and the Wittrick-Williams count
# --------------------------------------------------------------------------------------------

def _flexural_parameters(batch: DesignBatch) -> dict[str, np.ndarray]:
    return {
        "length": batch["truss.length"], "load": batch["truss.axial_load"],
        "mass": batch["truss.mass_per_length"], "stiffness": batch["truss.flexural_stiffness"],
        "tip_mass": batch["spreader_bar.mass"],
        "tension": 2.0 * batch["blanket.width"] * batch["blanket.tension_x"],
        "slowness": np.sqrt(batch["blanket.mass_per_area"] / batch["blanket.tension_x"]),
    }


def _torsional_parameters(batch: DesignBatch) -> dict[str, np.ndarray]:
    separation, width = batch["blanket.separation"], batch["blanket.width"]
    return {
        "length": batch["truss.length"], "stiffness": batch["truss.torsional_stiffness"],
        "torsion_slowness": np.sqrt(batch["truss.torsional_inertia_per_length"] / batch["truss.torsional_stiffness"]),
        "tip_inertia": batch["spreader_bar.inertia"],
        "tension": 2.0 / 3.0 * batch["blanket.tension_x"] * ((width + separation) ** 3 - separation**3),
        "slowness": np.sqrt(batch["blanket.mass_per_area"] / batch["blanket.tension_x"]),
    }


def _wavenumbers(p, omega):
    """delta, epsilon^2 of Eq. (15d) as corrected in NOTES.md (cancellation-free form)."""
    load, stiffness = p["load"], p["stiffness"]
    mass_omega2 = p["mass"] * omega * omega
    discriminant = np.sqrt(load * load + 4.0 * mass_omega2 * stiffness)
    delta = np.sqrt((discriminant + load) / (2.0 * stiffness))
    epsilon2 = 2.0 * mass_omega2 / (discriminant + load)
    return delta, epsilon2


def _sincos(angle):
    """sin and cos of ``angle`` from one tangent of the half angle (numpy's tan is vectorised,
    its sin and cos are not, so this is several times faster; absolute error ~1e-16, as good
    as the rounding of ``angle`` itself)."""
    half = np.tan(0.5 * angle)
    square = half * half
    scale = 1.0 / (1.0 + square)
    return 2.0 * half * scale, (1.0 - square) * scale


def _sinhc(epsilon, x):
    """sinh(epsilon x) / epsilon (-> x as epsilon x -> 0)."""
    product = epsilon * x
    small = np.abs(product) < 1e-8
    if not small.any():
        return np.sinh(product) / epsilon
    return np.where(small, x * (1.0 + product * product / 6.0), np.sinh(product) / np.where(small, 1.0, epsilon))


def _beam_end(p, omega):
    """sin, cos (delta L), sinh(eps L)/eps, cosh(eps L), delta, eps^2 at x = L."""
    delta, epsilon2 = _wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    length = p["length"]
    sin_d, cos_d = _sincos(delta * length)
    return sin_d, cos_d, _sinhc(epsilon, length), np.cosh(epsilon * length), delta, epsilon2


def _flexural_function(p, omega):
    """g_flex of :func:`thermovib.structure.modes.flexural_frequency_function`, per design."""
    sin_d, cos_d, sinh_e, cosh_e, delta, e2 = _beam_end(p, omega)
    d2_delta = delta * delta
    d1 = d2_delta * cos_d + e2 * cosh_e  # Eq. (15c)
    d2 = d2_delta * sin_d + delta * e2 * sinh_e
    # Phi(L) and its derivatives in the cancellation-free form of structure.modes._flexural_shape
    # (the printed Eq. 15a cancels hyperbolic terms of size cosh(eps L) for slender trusses).
    trig, trig_slope = d1 * sin_d - d2 * cos_d, delta * (d1 * cos_d + d2 * sin_d)
    near, far, tail = -d2_delta * delta * cos_d, d2_delta * sin_d, delta * e2
    shape = trig + near * sinh_e + far * cosh_e
    hyperbolic_slope = near * cosh_e + far * e2 * sinh_e - tail
    slope = trig_slope + hyperbolic_slope
    third = -d2_delta * trig_slope + e2 * hyperbolic_slope
    wavenumber = p["slowness"] * omega
    sin_k, cos_k = _sincos(wavenumber * p["length"])
    return (sin_k * (p["stiffness"] * third + p["load"] * slope + p["tip_mass"] * omega * omega * shape)
            - p["tension"] * wavenumber * cos_k * shape)


def _elements_needed(p, omega) -> np.ndarray:
    """Beam elements so that none has a clamped-clamped mode below omega (as in structure.modes)."""
    count = np.ones(omega.shape, dtype=np.int64)
    pending = np.ones(omega.shape, dtype=bool)
    while True:
        length = p["length"] / count
        bound_squared = (_CLAMPED_CLAMPED_LAMBDA_SQUARED / length**2) ** 2 * (p["stiffness"] / p["mass"]) * (
            1.0 - p["load"] * length**2 / (4.0 * math.pi**2 * p["stiffness"]))
        pending = omega * omega >= 0.8 * bound_squared
        if not pending.any():
            return count
        count[pending] += 1


def _string_count(kl):
    """Fixed-fixed string (or rod) frequencies below omega: the n >= 1 with n pi < k L.

    On a pole to rounding it takes the side that tan(kL), hence the cot term of s{K}, sees
    (as :func:`thermovib.structure.modes._string_fixed_count`).
    """
    ratio = kl / math.pi
    nearest = np.round(ratio)
    count = np.maximum(np.ceil(ratio) - 1.0, 0.0)
    on_pole = (nearest >= 1) & (np.abs(ratio - nearest) < 1e-9)
    if on_pole.any():
        count = np.where(on_pole, np.where(np.tan(kl) > 0.0, nearest, nearest - 1.0), count)
    return count.astype(np.int64)


def _tip_stiffness_one_element(p, omega):
    """Tip (w, w') dynamic stiffness of one clamped-base beam element, entries (k00, k01, k11).

    Closed form of the lower-right 2x2 block of the exact element dynamic stiffness of
    :func:`thermovib.structure.modes._beam_element_stiffness` (base clamped, Eq. 11a).
    """
    sin_d, cos_d, sinh_e, cosh_e, delta, e2 = _beam_end(p, omega)
    stiffness, load = p["stiffness"], p["load"]
    d2 = delta * delta
    # Clamped-base solutions f_a = cos - cosh, f_b = sin - delta sinh(eps x)/eps and derivatives at L.
    fa, fa1 = cos_d - cosh_e, -delta * sin_d - e2 * sinh_e
    fa2, fa3 = -d2 * cos_d - e2 * cosh_e, d2 * delta * sin_d - e2 * e2 * sinh_e
    fb, fb1 = sin_d - delta * sinh_e, delta * (cos_d - cosh_e)
    fb2, fb3 = -d2 * sin_d - delta * e2 * sinh_e, -d2 * delta * cos_d - delta * e2 * cosh_e
    shear_a, shear_b = -(stiffness * fa3 + load * fa1), -(stiffness * fb3 + load * fb1)
    moment_a, moment_b = stiffness * fa2, stiffness * fb2
    determinant = fa * fb1 - fb * fa1
    k00 = (shear_a * fb1 - shear_b * fa1) / determinant
    k01 = (-shear_a * fb + shear_b * fa) / determinant
    k10 = (moment_a * fb1 - moment_b * fa1) / determinant
    k11 = (-moment_a * fb + moment_b * fa) / determinant
    return k00, 0.5 * (k01 + k10), k11


def _negative_eigenvalues_with_tip(k00, k01, k11, tip_term):
    """s{K} of the one-element tip matrix [[k00 + tip_term, k01], [k01, k11]].

    Counted, as in :func:`thermovib.structure.modes.flexural_eigenvalue_count`, through the
    Schur complement on the tip displacement (Sylvester's law of inertia), because the
    unbounded cot term of ``tip_term`` would swamp the other eigenvalue in rounding.
    """
    schur = k00 + tip_term - k01 * k01 / k11
    return (k11 < 0).astype(np.int64) + (schur < 0)


def _assembled_negative_eigenvalues(p, omega, elements: int):
    """Negative eigenvalues of the assembled exact dynamic stiffness of ``elements`` elements."""
    from thermovib.structure.modes import _beam_basis

    delta, epsilon2 = _wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    length = p["length"] / elements
    start = _beam_basis(delta, epsilon, np.zeros_like(length))
    end = _beam_basis(delta, epsilon, length)
    stiffness, load = p["stiffness"], p["load"]
    displacements = np.array([start[0], start[1], end[0], end[1]])  # (4 dofs, 4 functions, n)
    forces = np.array([stiffness * start[3] + load * start[1], -stiffness * start[2],
                       -(stiffness * end[3] + load * end[1]), stiffness * end[2]])
    displacements, forces = np.moveaxis(displacements, -1, 0), np.moveaxis(forces, -1, 0)
    element = np.swapaxes(np.linalg.solve(np.swapaxes(displacements, 1, 2), np.swapaxes(forces, 1, 2)), 1, 2)
    element = 0.5 * (element + np.swapaxes(element, 1, 2))
    size = 2 * elements + 2
    assembled = np.zeros((omega.size, size, size))
    for index in range(elements):
        assembled[:, 2 * index:2 * index + 4, 2 * index:2 * index + 4] += element
    assembled = assembled[:, 2:, 2:]
    # Schur complement on the tip displacement, as in structure.modes.flexural_eigenvalue_count.
    tip = assembled.shape[1] - 2
    others = [index for index in range(assembled.shape[1]) if index != tip]
    held = assembled[:, others][:, :, others]
    coupling = assembled[:, others, tip]
    schur = assembled[:, tip, tip] + _tip_string_and_mass(p, omega) - np.einsum(
        "ni,ni->n", coupling, np.linalg.solve(held, coupling[:, :, None])[:, :, 0])
    return np.sum(np.linalg.eigvalsh(held) < 0.0, axis=1) + (schur < 0)


def _tip_string_and_mass(p, omega):
    wavenumber = p["slowness"] * omega
    return p["tension"] * wavenumber / np.tan(wavenumber * p["length"]) - p["tip_mass"] * omega * omega


def _take(p, index):
    return {name: value[index] for name, value in p.items()}


def _flexural_count(p, omega):
    """J(omega) of :func:`thermovib.structure.modes.flexural_eigenvalue_count`, per design."""
    elements = _elements_needed(p, omega)
    negative = np.empty(omega.shape, dtype=np.int64)
    single = elements == 1
    if single.all():
        negative[:] = _negative_eigenvalues_with_tip(*_tip_stiffness_one_element(p, omega), _tip_string_and_mass(p, omega))
    else:
        for count in np.unique(elements):
            where = np.flatnonzero(elements == count)
            sub = _take(p, where)
            if count == 1:
                negative[where] = _negative_eigenvalues_with_tip(*_tip_stiffness_one_element(sub, omega[where]),
                                                                 _tip_string_and_mass(sub, omega[where]))
            else:
                negative[where] = _assembled_negative_eigenvalues(sub, omega[where], int(count))
    return _string_count(p["slowness"] * omega * p["length"]) + negative


# --------------------------------------------------------------------------------------------
# Torsion: Eqs. (17)-(18)
# --------------------------------------------------------------------------------------------

def _torsional_function(p, omega):
    """g_tors of :func:`thermovib.structure.modes.torsional_frequency_function`, per design."""
    beta_l = p["torsion_slowness"] * omega * p["length"]
    wavenumber = p["slowness"] * omega
    sin_k, cos_k = _sincos(wavenumber * p["length"])
    sin_beta, cos_beta = _sincos(beta_l)
    return sin_k * (p["stiffness"] * beta_l / p["length"] * cos_beta
                    - p["tip_inertia"] * omega * omega * sin_beta) + p["tension"] * wavenumber * cos_k * sin_beta


def _torsional_count(p, omega):
    """J(omega) of :func:`thermovib.structure.modes.torsional_eigenvalue_count`, per design."""
    beta = p["torsion_slowness"] * omega
    wavenumber = p["slowness"] * omega
    beta_l, kl = beta * p["length"], wavenumber * p["length"]
    tip = (p["stiffness"] * beta / np.tan(beta_l) + p["tension"] * wavenumber / np.tan(kl)
           - p["tip_inertia"] * omega * omega)
    return _string_count(beta_l) + _string_count(kl) + (tip < 0)


# --------------------------------------------------------------------------------------------
# Certified roots, vectorised
# --------------------------------------------------------------------------------------------

def _guess(batch: DesignBatch) -> np.ndarray:
    """A frequency near the first mode [rad/s] (as structure.modes._guess)."""
    return math.pi / batch["truss.length"] * np.minimum(
        np.sqrt(batch["blanket.tension_x"] / batch["blanket.mass_per_area"]),
        np.sqrt(batch["truss.torsional_stiffness"] / batch["truss.torsional_inertia_per_length"]))


def _chandrupatla(function, p, low, high, f_low, f_high, xtol, *, iterations: int = 200):
    """Roots of ``function(p, x)`` in the sign-changing brackets [low, high], elementwise.

    Chandrupatla (Adv. Eng. Softw. 28, 1997, 145-149): inverse quadratic interpolation when it
    is safe, bisection otherwise, and (as in Brent's method) bisection whenever two steps have
    not halved the bracket, so each element converges at least a third as fast as bisection.
    An element is done when its bracket is below ``xtol`` or the function vanishes; the end of
    the bracket with the smaller |f| is returned. Converged elements leave the working set.
    Elements not done after ``iterations`` steps are NaN.
    """
    root = np.where(f_low == 0, low, high)
    index = np.flatnonzero((f_low != 0) & (f_high != 0))
    a, b, c = high[index], low[index], high[index]
    fa, fb, fc = f_high[index], f_low[index], f_high[index]
    tol = xtol[index]
    t = np.full(index.size, 0.5)
    width = np.abs(b - a)
    width_before = np.full(index.size, np.inf)
    p = _take(p, index)
    eps2 = 2.0 * np.finfo(float).eps
    for _ in range(iterations):
        if index.size == 0:
            return root
        xt = a + t * (b - a)
        ft = function(p, xt)
        same = (ft > 0) == (fa > 0)
        c = np.where(same, a, b)
        fc = np.where(same, fa, fb)
        b = np.where(same, b, a)
        fb = np.where(same, fb, fa)
        a, fa = xt, ft
        xm = np.where(np.abs(fa) < np.abs(fb), a, b)
        bracket = np.abs(b - a)
        tlim = (eps2 * np.abs(xm) + tol) / bracket
        done = (tlim > 0.5) | (fa == 0)
        if done.any():
            root[index[done]] = xm[done]
            keep = ~done
            index, a, b, c, fa, fb, fc, tol, tlim, bracket, width = (
                v[keep] for v in (index, a, b, c, fa, fb, fc, tol, tlim, bracket, width))
            width_before = width_before[keep]
            p = _take(p, keep)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = (a - b) / (c - b)
            phi = (fa - fb) / (fc - fb)
            interpolate = (phi * phi < xi) & ((1.0 - phi) ** 2 < 1.0 - xi) & (bracket <= 0.5 * width_before)
            t = np.where(interpolate,
                         fa / (fb - fa) * fc / (fb - fc) + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb), 0.5)
        t = np.minimum(np.maximum(t, tlim), 1.0 - tlim)
        width_before, width = width, bracket
    root[index] = np.nan
    return root


@dataclass(frozen=True)
class _Roots:
    omega: np.ndarray            # (n, number) [rad/s]; NaN where failed
    failure: np.ndarray          # (n,) object: None or one-line reason


def _certified_roots(count, function, p, guess, number, *, resolution=1e-12, xtol=1e-14,
                     omega_limit=1e7) -> _Roots:
    """The lowest ``number`` eigenvalues of every design, certified as in structure.roots."""
    size = guess.size
    failure = np.full(size, None, dtype=object)
    upper = guess.astype(float).copy()
    count_upper = count(p, upper)
    pending = np.flatnonzero(count_upper < number)
    while pending.size:
        upper[pending] *= 2.0
        over = upper[pending] > omega_limit
        for index in pending[over]:
            failure[index] = f"fewer than {number} eigenvalues below {omega_limit:.3g} rad/s"
        pending = pending[~over]
        count_upper[pending] = count(_take(p, pending), upper[pending])
        pending = pending[count_upper[pending] < number]
    # The equations are degenerate at omega = 0 (sin kL = 0 there), so start just above it.
    floor = upper * 1e-9
    below = count(p, floor) != 0
    for index in np.flatnonzero(below & (failure == None)):  # noqa: E711
        failure[index] = (f"a natural frequency lies below {floor[index]:.3g} rad/s; "
                          f"the model is at or near instability")
    ok = np.flatnonzero(failure == None)  # noqa: E711

    # One task per (design, root index j): isolate [low, high) with J(low) = j - 1, J(high) = j.
    design = np.repeat(ok, number)
    target = np.tile(np.arange(1, number + 1), ok.size)
    low, high = floor[design].copy(), upper[design].copy()
    count_low, count_high = np.zeros(design.size, dtype=np.int64), count_upper[design].copy()
    active = np.arange(design.size)
    while active.size:
        isolated = (count_low[active] == target[active] - 1) & (count_high[active] == target[active])
        narrow = high[active] - low[active] <= resolution * high[active]
        active = active[~(isolated | narrow)]
        if not active.size:
            break
        middle = 0.5 * (low[active] + high[active])
        count_middle = count(_take(p, design[active]), middle)
        decreasing = (count_middle < count_low[active]) | (count_middle > count_high[active])
        for task in active[decreasing]:
            failure[design[task]] = "eigenvalue count is not monotonic in omega"
        upper_half = count_middle >= target[active]
        go_high, go_low = active[upper_half], active[~upper_half]
        high[go_high], count_high[go_high] = middle[upper_half], count_middle[upper_half]
        low[go_low], count_low[go_low] = middle[~upper_half], count_middle[~upper_half]
        active = active[~decreasing]

    omega = np.full(design.size, np.nan)
    cluster = count_high - count_low > 1  # narrower than the resolution: a repeated root
    omega[cluster] = 0.5 * (low[cluster] + high[cluster])
    single = np.flatnonzero(~cluster)
    sub = _take(p, design[single])
    f_low, f_high = function(sub, low[single]), function(sub, high[single])
    not_finite = ~(np.isfinite(f_low) & np.isfinite(f_high))
    for task in single[not_finite]:
        failure[design[task]] = (f"frequency equation is not finite on [{low[task]:.12g}, {high[task]:.12g}] rad/s "
                                 f"(overflow); cannot certify the root")
    no_change = (f_low * f_high > 0) | not_finite
    for task in single[no_change & ~not_finite]:
        failure[design[task]] = (f"frequency equation has no sign change on [{low[task]:.12g}, {high[task]:.12g}] "
                                 f"rad/s although the eigenvalue count rises by one there; cannot certify the root")
    single = single[~no_change]
    sub = _take(p, design[single])
    roots = _chandrupatla(function, sub, low[single], high[single], f_low[~no_change], f_high[~no_change],
                          xtol * high[single])
    for task in single[np.isnan(roots)]:
        failure[design[task]] = (f"bracketed root solver did not converge on [{low[task]:.12g}, {high[task]:.12g}] "
                                 f"rad/s in 200 iterations")
    step = np.maximum(1e-8 * roots, 2 * xtol * high[single])
    wrong = ((count(sub, roots - step) != count_low[single]) | (count(sub, roots + step) != count_high[single]))
    for task, root in zip(single[wrong], roots[wrong]):
        failure[design[task]] = (f"root {root:.12g} rad/s of the frequency equation is not the eigenvalue counted "
                                 f"in [{low[task]:.12g}, {high[task]:.12g}] rad/s (count check failed)")
    omega[single] = roots
    result = np.full((size, number), np.nan)
    result[design, target - 1] = omega
    result[failure != None] = np.nan  # noqa: E711
    return _Roots(result, failure)


def _raise_failures(roots: _Roots, family: str) -> np.ndarray:
    failed = np.flatnonzero(roots.failure != None)  # noqa: E711
    if failed.size:
        raise ConvergenceError(f"{family} frequencies of design {failed[0]} ({failed.size} failed): "
                               f"{roots.failure[failed[0]]}")
    return roots.omega


def flexural_frequencies(batch: DesignBatch, count: int = 1) -> np.ndarray:
    """The first ``count`` flexural natural frequencies omega of every design [rad/s].

    Parameters
    ----------
    batch : DesignBatch
    count : int, optional
        Number of lowest modes (repeated roots counted with multiplicity).

    Returns
    -------
    numpy.ndarray
        Shape (size, count), increasing along each row.

    Raises
    ------
    ConvergenceError
        If any design's roots cannot be certified (see :func:`evaluate_designs` for per-design
        status instead).

    Notes
    -----
    Eqs. (15)-(16) with the Wittrick-Williams count of
    :func:`thermovib.structure.modes.flexural_eigenvalue_count`; equal to
    :func:`thermovib.structure.modes.flexural_modes` to rounding.

    Examples
    --------
    >>> from thermovib import load_case
    >>> batch = DesignBatch.from_case(load_case("ssf"), {"truss.length": [32.92, 40.0]})
    >>> np.round(flexural_frequencies(batch, 2) / (2 * np.pi), 4)
    array([[0.1152, 0.2215],
           [0.0918, 0.1723]])
    """
    _check_count(count)
    return _raise_failures(_flexural_roots(batch, count), "flexural")


def torsional_frequencies(batch: DesignBatch, count: int = 1) -> np.ndarray:
    """The first ``count`` torsional natural frequencies omega of every design [rad/s] (Eqs. 17-18).

    See :func:`flexural_frequencies`.
    """
    _check_count(count)
    return _raise_failures(_torsional_roots(batch, count), "torsional")


def _check_count(count) -> None:
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise InputError(f"count = {count!r}: must be an integer >= 1")


def _flexural_roots(batch: DesignBatch, count: int) -> _Roots:
    return _certified_roots(_flexural_count, _flexural_function, _flexural_parameters(batch), _guess(batch), count)


def _torsional_roots(batch: DesignBatch, count: int) -> _Roots:
    return _certified_roots(_torsional_count, _torsional_function, _torsional_parameters(batch), _guess(batch), count)


def flexural_eigenvalue_counts(batch: DesignBatch, omega) -> np.ndarray:
    """Number of flexural natural frequencies below ``omega`` of every design (Wittrick-Williams)."""
    omega = np.broadcast_to(np.asarray(omega, dtype=float), (batch.size,)).copy()
    return _flexural_count(_flexural_parameters(batch), omega)


def torsional_eigenvalue_counts(batch: DesignBatch, omega) -> np.ndarray:
    """Number of torsional natural frequencies below ``omega`` of every design (Wittrick-Williams)."""
    omega = np.broadcast_to(np.asarray(omega, dtype=float), (batch.size,)).copy()
    return _torsional_count(_torsional_parameters(batch), omega)


# --------------------------------------------------------------------------------------------
# Reduction (Eqs. 30-31) and flutter (Eqs. 36-37)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BatchReduction:
    """Single-degree-of-freedom reduction of every design (Eqs. 30-31), one array per quantity.

    Attributes
    ----------
    stiffness : numpy.ndarray
        K of Eq. (31b) [N/m].
    mass : numpy.ndarray
        M of Eq. (31c) [kg].
    omega0 : numpy.ndarray
        omega_0 = sqrt(K / M) [rad/s].
    first_flexural_omega : numpy.ndarray
        The exact first flexural frequency whose mode shape is N_b [rad/s].
    slope_curvature_integral : numpy.ndarray
        integral_0^L N_b' N_b'' dx [1/m^2] (Eq. 36b).
    curvature_integral : numpy.ndarray
        integral_0^L N_b'' dx [1/m] (Eq. 33).
    """

    stiffness: np.ndarray
    mass: np.ndarray
    omega0: np.ndarray
    first_flexural_omega: np.ndarray
    slope_curvature_integral: np.ndarray
    curvature_integral: np.ndarray


def sdof_reduction(batch: DesignBatch, first_flexural_omega=None, *, nodes: int | None = None) -> BatchReduction:
    """K, M and omega_0 of Eqs. (31b, c) with the first flexural mode as N_b and N_sb (Eq. 30).

    Parameters
    ----------
    batch : DesignBatch
    first_flexural_omega : array_like, optional
        First flexural frequency of every design [rad/s]; computed if not given.
    nodes : int, optional
        Gauss-Legendre nodes on [0, L] for every design. By default each design gets the
        fewest of 8, 12, 16, 24, 32 nodes whose a-priori error bound is below 1e-15 (see Notes).

    Notes
    -----
    N_b = phi of Eq. (15a) normalised to phi(L) = 1 and N_sb = psi of Eq. (15b), so that
    N_sb(L) = N_b(L) = 1. As printed in Eq. (31b),
    K = EI int N_b''^2 - P int N_b'^2 + P int N_sb'^2 and (31c)
    M = m_x int N_b^2 + 2 b sigma_sb int N_sb^2 + M_s N_b(L)^2.
    The blanket integrals are done in closed form. The truss integrands are sums of products
    of sin, cos (delta x) and sinh, cosh (epsilon x), whose 2n-th derivative is at most
    (2 kappa / L)^(2n) times the integrand's scale, kappa = max(delta, epsilon) L; the
    n-point Gauss-Legendre error is then below (2 kappa)^(2n) (n!)^4 / ((2n + 1) ((2n)!)^3)
    relative (Davis & Rabinowitz, Methods of Numerical Integration, Sec. 2.7), which picks n.
    The tests compare with 48 nodes and with adaptive quadrature of the scalar mode shapes.
    """
    if first_flexural_omega is None:
        first_flexural_omega = flexural_frequencies(batch, 1)[:, 0]
    omega = np.broadcast_to(np.asarray(first_flexural_omega, dtype=float), (batch.size,))
    p = _flexural_parameters(batch)
    blanket_mass = batch["blanket.width"] * batch["blanket.mass_per_area"]
    if nodes is None:
        delta, epsilon2 = _wavenumbers(p, omega)
        order = _quadrature_order(np.maximum(delta, np.sqrt(epsilon2)) * p["length"])
    else:
        if isinstance(nodes, bool) or not isinstance(nodes, (int, np.integer)) or nodes < 2:
            raise InputError(f"nodes = {nodes!r}: must be an integer >= 2")
        order = np.full(batch.size, nodes)
    columns = [np.empty(batch.size) for _ in range(4)]
    for count in np.unique(order):
        group = np.flatnonzero(order == count)
        for start in range(0, group.size, _BLOCK):
            where = group[start:start + _BLOCK]
            for column, value in zip(columns, _reduction_block(_take(p, where), omega[where], blanket_mass[where],
                                                               int(count))):
                column[where] = value
    stiffness, mass, slope_curvature, curvature = columns
    return BatchReduction(stiffness, mass, np.sqrt(stiffness / mass), np.asarray(omega, dtype=float).copy(),
                          slope_curvature, curvature)


def _quadrature_order(kappa) -> np.ndarray:
    """Fewest Gauss nodes of _QUADRATURE_ORDERS meeting the error bound of sdof_reduction (else the most)."""
    order = np.full(np.shape(kappa), _QUADRATURE_ORDERS[-1])
    with np.errstate(divide="ignore"):
        log_kappa = np.log(2.0 * np.asarray(kappa, dtype=float))
    for count in reversed(_QUADRATURE_ORDERS[:-1]):
        log_factor = 4 * math.lgamma(count + 1) - 3 * math.lgamma(2 * count + 1) - math.log(2 * count + 1)
        order = np.where(2 * count * log_kappa + log_factor < math.log(_QUADRATURE_TOLERANCE), count, order)
    return order


def _reduction_block(p, omega, blanket_mass, nodes):
    length = p["length"]
    unit, weights = _gauss_legendre(1.0, nodes)
    x = length[:, None] * unit                       # (n, q)
    w = length[:, None] * weights
    delta, epsilon2 = _wavenumbers(p, omega)
    epsilon = np.sqrt(epsilon2)
    sin_d, cos_d = _sincos(delta * length)
    sinh_e, cosh_e = _sinhc(epsilon, length), np.cosh(epsilon * length)
    d1 = delta**2 * cos_d + epsilon2 * cosh_e        # Eq. (15c), Phi = D2 phi
    d2 = delta**2 * sin_d + delta * epsilon2 * sinh_e
    tip = d1 * sin_d - d2 * cos_d - d1 * delta * sinh_e + d2 * cosh_e
    c_sin, c_cos, c_sinh, c_cosh = (d1 / tip)[:, None], (-d2 / tip)[:, None], (-d1 * delta / tip)[:, None], (d2 / tip)[:, None]
    dx, e, e2 = delta[:, None], epsilon[:, None], epsilon2[:, None]
    s, c = _sincos(dx * x)
    sh, ch = _sinhc(e, x), np.cosh(e * x)
    shape = c_sin * s + c_cos * c + c_sinh * sh + c_cosh * ch
    slope = dx * (c_sin * c - c_cos * s) + c_sinh * ch + c_cosh * e2 * sh
    curvature = -dx * dx * (c_sin * s + c_cos * c) + e2 * (c_sinh * sh + c_cosh * ch)
    k = p["slowness"] * omega
    sin_kl, cos_kl = _sincos(k * length)
    integral = lambda f: np.sum(f * w, axis=1)
    load = p["load"]
    # psi = sin(kx) / sin(kL) (Eq. 15b, psi(L) = phi(L) = 1) integrates in closed form.
    sine_square, cosine_square = _trigonometric_square_integrals(k * length, sin_kl, cos_kl)
    scale = length / (sin_kl * sin_kl)
    stiffness = (p["stiffness"] * integral(curvature**2) - load * integral(slope**2)
                 + load * k * k * scale * cosine_square)
    mass = p["mass"] * integral(shape**2) + 2.0 * blanket_mass * scale * sine_square + p["tip_mass"]
    return stiffness, mass, integral(slope * curvature), integral(curvature)


def _trigonometric_square_integrals(kl, sin_kl, cos_kl):
    """(1/L) int_0^L sin^2(kx) dx and (1/L) int_0^L cos^2(kx) dx, free of cancellation at small kL."""
    half_sin_2 = sin_kl * cos_kl  # sin(2kL) / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = 0.5 - 0.5 * half_sin_2 / kl
    u2 = (2.0 * kl) ** 2  # 1/2 - sin(2kL)/(4kL) = (u - sin u)/(2u), u = 2kL
    series = u2 / 12.0 * (1.0 - u2 / 20.0 * (1.0 - u2 / 42.0 * (1.0 - u2 / 72.0)))
    sine = np.where(kl < 0.05, series, direct)
    return sine, 1.0 - sine


@dataclass(frozen=True)
class BatchFlutter:
    """Thermal-flutter quantities of every design (Eqs. 36-37), one array per quantity.

    Attributes
    ----------
    shadow_factor : numpy.ndarray
        Width-averaged SHAD of the shadowed longeron, aligned sun [-].
    radiation_temperature : numpy.ndarray
        T_R of Eq. (36d) [K].
    thermal_time_constant : numpy.ndarray
        tau of Eq. (36a) [s].
    kappa, eta, eta_critical : numpy.ndarray
        The nondimensional groups of Eqs. (36b, c) and eta_cr = 2 zeta / kappa (Eq. 37) [-].
    margin : numpy.ndarray
        eta_cr / eta; +inf where eta <= 0 (unconditionally stable) [-].
    stable : numpy.ndarray
        eta < eta_cr (Eq. 37).
    reduction : BatchReduction
    """

    shadow_factor: np.ndarray
    radiation_temperature: np.ndarray
    thermal_time_constant: np.ndarray
    kappa: np.ndarray
    eta: np.ndarray
    eta_critical: np.ndarray
    margin: np.ndarray
    stable: np.ndarray
    reduction: BatchReduction


def radiation_temperature(batch: DesignBatch, shadow=None) -> np.ndarray:
    """T_R = [alpha (1 - SHAD) q_s / (4 sigma epsilon)]^(1/4) [K] (Eq. 36d), aligned SHAD by default."""
    if shadow is None:
        shadow = width_averaged_shadow(batch)
    return (batch["longeron.absorptivity"] * (1.0 - shadow) * batch["sun.flux"]
            / (4.0 * STEFAN_BOLTZMANN * batch["longeron.emissivity"])) ** 0.25


def thermal_time_constant(batch: DesignBatch, shadow=None) -> np.ndarray:
    """tau = rho c d / (4 sigma epsilon T_R^3) [s] (Eq. 36a)."""
    temperature = radiation_temperature(batch, shadow)
    return (batch["longeron.density"] * batch["longeron.specific_heat"] * batch["truss.longeron_width"]
            / (4.0 * STEFAN_BOLTZMANN * batch["longeron.emissivity"] * temperature**3))


def flutter_points(batch: DesignBatch, *, reduction: BatchReduction | None = None, shadow=None,
                   cant_angle=None) -> BatchFlutter:
    """kappa, eta, eta_cr and the stability margin of every design (Eqs. 36-37).

    Parameters
    ----------
    batch : DesignBatch
        Must set ``solar_angle`` [rad] and ``damping_ratio`` [-].
    reduction : BatchReduction, optional
        From :func:`sdof_reduction`; computed if not given.
    shadow : array_like, optional
        Width-averaged SHAD [-]; the aligned value of :func:`width_averaged_shadow` if not given.
    cant_angle : array_like, optional
        gamma of Eq. (36b) [rad]; the designs' truss cant angle if not given.

    Notes
    -----
    T_R (36d), 1/tau = 4 sigma eps T_R^3 / (rho c d) (36a), kappa = 1 / (omega_0 tau) (36c),
    eta = (alpha_T T_R / D)(EI / K) int N_b' N_b'' dx cos(gamma) sin(theta_s) (36b),
    eta_cr = 2 zeta / kappa and stability eta < eta_cr (37).
    """
    if reduction is None:
        reduction = sdof_reduction(batch)
    if shadow is None:
        shadow = width_averaged_shadow(batch)
    shadow = np.broadcast_to(np.asarray(shadow, dtype=float), (batch.size,))
    gamma = batch["truss.cant_angle"] if cant_angle is None else np.asarray(cant_angle, dtype=float)
    temperature = radiation_temperature(batch, shadow)
    tau = thermal_time_constant(batch, shadow)
    kappa = 1.0 / (reduction.omega0 * tau)
    eta = (batch["longeron.thermal_expansion"] * temperature / batch["truss.longeron_spacing"]
           * batch["truss.flexural_stiffness"] / reduction.stiffness * reduction.slope_curvature_integral
           * np.cos(gamma) * np.sin(batch["solar_angle"]))
    eta_critical = 2.0 * batch["damping_ratio"] / kappa
    with np.errstate(divide="ignore", over="ignore"):
        margin = np.where(eta > 0, eta_critical / np.where(eta > 0, eta, 1.0), np.inf)
    return BatchFlutter(np.array(shadow), temperature, tau, kappa, eta, eta_critical, margin, eta < eta_critical,
                        reduction)


# --------------------------------------------------------------------------------------------
# All outputs of a batch, with a status per design
# --------------------------------------------------------------------------------------------

OUTPUTS: dict[str, dict[str, str]] = {
    "shadow_factor": {"unit": "", "description": "width-averaged SHAD of the shadowed longeron, aligned sun (Eqs. 2-4)"},
    "flexural_hz": {"unit": "Hz", "description": "flexural natural frequency (Eqs. 15-16)"},
    "torsional_hz": {"unit": "Hz", "description": "torsional natural frequency (Eqs. 17-18)"},
    "stiffness": {"unit": "N/m", "description": "SDOF stiffness K (Eq. 31b)"},
    "mass": {"unit": "kg", "description": "SDOF mass M (Eq. 31c)"},
    "omega0": {"unit": "rad/s", "description": "SDOF circular frequency omega_0 = sqrt(K/M) (Eq. 31a)"},
    "radiation_temperature": {"unit": "K", "description": "shadowed-longeron radiation temperature T_R (Eq. 36d)"},
    "thermal_time_constant": {"unit": "s", "description": "longeron thermal time constant tau (Eq. 36a)"},
    "kappa": {"unit": "", "description": "structural over thermal response time, 1/(omega_0 tau) (Eq. 36c)"},
    "eta": {"unit": "", "description": "thermal-structural coupling parameter (Eq. 36b)"},
    "eta_critical": {"unit": "", "description": "stability boundary 2 zeta / kappa (Eq. 37)"},
    "flutter_margin": {"unit": "", "description": "eta_critical / eta; inf where eta <= 0 (Eq. 37)"},
    "stable": {"unit": "", "description": "eta < eta_critical (Eq. 37)"},
}
"""Quantities :func:`evaluate_designs` can return; ``flexural_hz`` and ``torsional_hz`` give one
column per mode, ``flexural_1_hz`` ... ``flexural_N_hz``."""

_FLUTTER_OUTPUTS = {"stiffness", "mass", "omega0", "radiation_temperature", "thermal_time_constant",
                    "kappa", "eta", "eta_critical", "flutter_margin", "stable"}
STATUSES = ("ok", "invalid", "failed")
"""Values of the ``status`` column: valid and computed; refused by the input checks; numerical failure."""


def output_columns(outputs, modes: int = 1) -> dict[str, dict[str, str]]:
    """Column name -> {unit, description} for the requested ``outputs``, in output order."""
    columns = {}
    for name in outputs:
        if name not in OUTPUTS:
            raise InputError(f"outputs: {name!r}: unknown output; allowed: {', '.join(OUTPUTS)}")
        meta = OUTPUTS[name]
        if name in ("flexural_hz", "torsional_hz"):
            family = name[:-3]
            for index in range(1, modes + 1):
                columns[f"{family}_{index}_hz"] = {"unit": "Hz", "description": f"{meta['description']}, mode {index}"}
        else:
            columns[name] = dict(meta)
    return columns


def evaluate_designs(batch: DesignBatch, outputs=tuple(OUTPUTS), *, modes: int = 1) -> dict[str, np.ndarray]:
    """Every requested output of every design, with a ``status`` and a ``reason`` per design.

    Parameters
    ----------
    batch : DesignBatch
        The designs; ``solar_angle`` and ``damping_ratio`` are needed for the flutter outputs.
    outputs : sequence of str, optional
        Names from :data:`OUTPUTS` (default: all).
    modes : int, optional
        Number of flexural / torsional frequencies for ``flexural_hz`` / ``torsional_hz``.

    Returns
    -------
    dict of str to numpy.ndarray
        The columns of :func:`output_columns` (float64, ``stable`` bool), ``status`` (one of
        :data:`STATUSES`) and ``reason`` (the one-line message of an invalid or failed design,
        "" otherwise). Outputs of invalid designs, and those a failure prevented, are NaN
        (``stable`` is False there; the status says why).

    Notes
    -----
    Never raises for a bad design: an invalid input (the checks of :func:`validate`) or an
    uncertifiable root marks that design only.
    """
    _check_count(modes)
    outputs = list(outputs)
    columns = output_columns(outputs, modes)
    if _FLUTTER_OUTPUTS & set(outputs):
        for name in ("solar_angle", "damping_ratio"):
            if name not in batch.values:
                raise InputError(f"{name}: needed for the flutter outputs ({', '.join(sorted(_FLUTTER_OUTPUTS & set(outputs)))})")
    result = {name: np.full(batch.size, np.nan) for name in columns}
    if "stable" in result:
        result["stable"] = np.zeros(batch.size, dtype=bool)
    reasons = validate(batch)
    status = np.where(reasons == None, "ok", "invalid").astype(object)  # noqa: E711
    valid = np.flatnonzero(reasons == None)  # noqa: E711
    for start in range(0, valid.size, _BLOCK):
        where = valid[start:start + _BLOCK]
        block = _evaluate_valid(batch.take(where), set(outputs), modes)
        for name, values in block.items():
            if name == "failure":
                failed = values != None  # noqa: E711
                status[where[failed]] = "failed"
                reasons[where[failed]] = values[failed]
            else:
                result[name][where] = values
    # No silent NaN: an output that came out non-finite for a design marked ok fails it, by name
    # (the margin's +inf for eta <= 0 is a value, not a failure).
    for name, values in result.items():
        if values.dtype == bool:
            continue
        bad = (status == "ok") & (np.isnan(values) if name == "flutter_margin" else ~np.isfinite(values))
        for index in np.flatnonzero(bad):
            status[index] = "failed"
            reasons[index] = f"{name} = {values[index]}: not finite (overflow or a degenerate design)"
    result["status"] = status
    result["reason"] = np.where(reasons == None, "", reasons).astype(object)  # noqa: E711
    return result


def _evaluate_valid(batch: DesignBatch, outputs: set[str], modes: int) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    failure = np.full(batch.size, None, dtype=object)

    def note(roots: _Roots, family: str) -> None:
        for index in np.flatnonzero((roots.failure != None) & (failure == None)):  # noqa: E711
            failure[index] = f"{family} modes: {roots.failure[index]}"

    need_flutter = bool(outputs & _FLUTTER_OUTPUTS)
    flexural = None
    if "flexural_hz" in outputs or need_flutter:
        flexural = _flexural_roots(batch, modes if "flexural_hz" in outputs else 1)
        note(flexural, "flexural")
        if "flexural_hz" in outputs:
            for index in range(modes):
                out[f"flexural_{index + 1}_hz"] = flexural.omega[:, index] / (2.0 * math.pi)
    if "torsional_hz" in outputs:
        torsional = _torsional_roots(batch, modes)
        note(torsional, "torsional")
        for index in range(modes):
            out[f"torsional_{index + 1}_hz"] = torsional.omega[:, index] / (2.0 * math.pi)
    shadow = width_averaged_shadow(batch) if ("shadow_factor" in outputs or need_flutter) else None
    if "shadow_factor" in outputs:
        out["shadow_factor"] = shadow
    if need_flutter:
        first = flexural.omega[:, 0]
        ok = np.isfinite(first)
        with np.errstate(invalid="ignore", divide="ignore"):
            reduction = sdof_reduction(batch, np.where(ok, first, 1.0))
            flutter = flutter_points(batch, reduction=reduction, shadow=shadow)
        values = {
            "stiffness": reduction.stiffness, "mass": reduction.mass, "omega0": reduction.omega0,
            "radiation_temperature": flutter.radiation_temperature,
            "thermal_time_constant": flutter.thermal_time_constant, "kappa": flutter.kappa, "eta": flutter.eta,
            "eta_critical": flutter.eta_critical, "flutter_margin": flutter.margin, "stable": flutter.stable,
        }
        for name in outputs & _FLUTTER_OUTPUTS:
            column = values[name].copy()
            if name == "stable":
                column &= ok
            elif name not in ("radiation_temperature", "thermal_time_constant"):
                column[~ok] = np.nan
            out[name] = column
        bad_reduction = ok & ~(reduction.stiffness > 0)
        for index in np.flatnonzero(bad_reduction & (failure == None)):  # noqa: E711
            failure[index] = (f"SDOF stiffness K = {reduction.stiffness[index]:.6g} N/m of Eq. (31b) is not > 0; "
                              f"omega_0 and the flutter quantities are undefined")
        for name in outputs & (_FLUTTER_OUTPUTS - {"stiffness", "mass", "radiation_temperature", "thermal_time_constant"}):
            if name == "stable":
                out[name] &= ~bad_reduction
            else:
                out[name][bad_reduction] = np.nan
    out["failure"] = failure
    return out
