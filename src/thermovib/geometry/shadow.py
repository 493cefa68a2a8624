"""Solar-disk shadowing factor SHAD of one longeron by another (Eqs. 2-4, Fig. 3).

SHAD is the fraction of the solar disk visible from a point of the shadowed member: one minus
the part of the disk covered by the projection of the shadower (Eq. 4). Two readings of the
printed text are applied (``docs/paper-readings.md``):

* Eq. (4) reads SHAD = 1 - [F(b) - F(a)] / pi with
  F(h) = (h - R_s) sqrt(2 h R_s - h^2) / R_s^2 + asin((h - R_s) / R_s).
* Eqs. (3a-e): the lower edge a = b - s is computed from the *unclamped* upper edge b, and only
  then are both clamped to [0, 2 R_s]; clamping b first would make SHAD asymmetric across the
  member, contradicting Fig. 3.

Everything is expressed in units of the solar radius, which keeps the arithmetic well scaled
(heights on the disk are ~1e9 m). Every function works elementwise on arrays of designs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray, Sun, degrees
from thermovib.designs import DesignBatch
from thermovib.errors import InputError
from thermovib.plotting import shadow as shadow_plots
from thermovib.results import Result, Table

_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(24)


def _covered_area_function(height_ratio: np.ndarray) -> np.ndarray:
    """F(h) of Eq. (4) with h in units of R_s: pi/2 + F is the disk area below h, over R_s^2."""
    centred = np.clip(height_ratio, 0.0, 2.0) - 1.0
    return centred * np.sqrt(np.maximum(1.0 - centred * centred, 0.0)) + np.arcsin(centred)


def _edge_heights(position_ratio, spacing_ratio, cant_angle, half_angle, projection_ratio):
    """Unclamped upper edge b/R_s (Eq. 3b) and lower edge a/R_s = b/R_s - s/R_s (Eq. 3e)."""
    # Eq. (3d): beta = gamma + atan(-y_p / D), with y_p / D = (y_p / d) / (D / d).
    beta = cant_angle + np.arctan(-position_ratio / spacing_ratio)
    upper = (half_angle - beta) / half_angle  # Eq. (3b); Eq. (3a) is the centred case, beta = -alpha s / (2 R_s)
    return upper, upper - projection_ratio


def local_shadow_factor(position_ratio, spacing_ratio, cant_angle, half_angle, projection_ratio) -> np.ndarray:
    """SHAD at y_p / d (Eqs. 2-4), elementwise over broadcast arrays [-].

    Parameters
    ----------
    position_ratio : array_like
        y_p / d across the shadowed member (0 and 1 are its edges) [-].
    spacing_ratio : array_like
        D / d [-].
    cant_angle : array_like
        gamma, the angle between the sun line and the plane of the members [rad] (Eq. 3d).
    half_angle : array_like
        alpha = asin(R_s / S), the solar disk's angular radius [rad] (Eq. 3c).
    projection_ratio : array_like
        s / R_s = (S d / D) / R_s, the shadower's projection on the disk (Eq. 2) [-].
    """
    upper, lower = _edge_heights(position_ratio, spacing_ratio, cant_angle, half_angle, projection_ratio)
    covered = (_covered_area_function(upper) - _covered_area_function(lower)) / math.pi
    return np.clip(1.0 - covered, 0.0, 1.0)


def _breakpoints(spacing_ratio, cant_angle, half_angle, projection_ratio):
    """Positions y_p/d where an edge of the projection meets the rim of the disk (SHAD kinks)."""
    # b/R_s = c  <=>  atan(y_p/D) = gamma - alpha (1 - c); edges meet the rim at c = 0 or 2.
    levels = np.stack([0.0 * projection_ratio, 0.0 * projection_ratio + 2.0, projection_ratio, 2.0 + projection_ratio])
    angle = cant_angle - half_angle * (1.0 - levels)
    angle = np.clip(angle, -0.5 * math.pi + 1e-12, 0.5 * math.pi - 1e-12)
    return np.clip(spacing_ratio * np.tan(angle), 0.0, 1.0)


def width_average(spacing_ratio, cant_angle, half_angle, projection_ratio) -> np.ndarray:
    """(1/d) integral_0^d SHAD dy_p over broadcast arrays of designs [-].

    Parameters as in :func:`local_shadow_factor` (without the position).

    Notes
    -----
    SHAD is smooth between the positions where an edge of the shadower's projection crosses the
    rim of the disk, and behaves like (y - y_0)^(3/2) there. The integral is split at those
    breakpoints and each piece is mapped by the smoothstep u -> 3u^2 - 2u^3, which makes the
    integrand smooth, then integrated by 24-point Gauss-Legendre: the result is exact to about
    1e-14 (verified against adaptive quadrature in the tests).
    """
    spacing_ratio, cant_angle, half_angle, projection_ratio = np.broadcast_arrays(
        *(np.asarray(value, dtype=float) for value in (spacing_ratio, cant_angle, half_angle, projection_ratio))
    )
    cuts = np.sort(
        np.concatenate(
            [
                np.zeros((1,) + spacing_ratio.shape),
                _breakpoints(spacing_ratio, cant_angle, half_angle, projection_ratio),
                np.ones((1,) + spacing_ratio.shape),
            ]
        ),
        axis=0,
    )
    unit = 0.5 * (_GAUSS_NODES + 1.0)
    mapped = unit * unit * (3.0 - 2.0 * unit)
    jacobian = 6.0 * unit * (1.0 - unit) * 0.5 * _GAUSS_WEIGHTS
    total = np.zeros(spacing_ratio.shape)
    for start, stop in zip(cuts[:-1], cuts[1:]):
        span = stop - start
        positions = start[..., None] + span[..., None] * mapped
        values = local_shadow_factor(
            positions,
            spacing_ratio[..., None],
            cant_angle[..., None],
            half_angle[..., None],
            projection_ratio[..., None],
        )
        total += span * np.sum(values * jacobian, axis=-1)
    return total


def _sun_terms(radius, distance, spacing_ratio):
    """alpha = asin(R_s / S) (Eq. 3c) and s / R_s = (S / R_s) / (D / d) (Eq. 2)."""
    return np.arcsin(radius / distance), (distance / radius) / spacing_ratio


def _check_spacing(spacing_ratio) -> np.ndarray:
    spacing_ratio = np.asarray(spacing_ratio, dtype=float)
    if np.any(~(spacing_ratio > 0)):
        raise InputError(f"spacing ratio D/d = {np.min(spacing_ratio)}: must be > 0", field="spacing_ratio")
    return spacing_ratio


def shadow_factor(position_ratio, spacing_ratio, cant_angle=0.0, *, sun: Sun) -> np.ndarray:
    """Solar attenuation factor SHAD at a point of the shadowed member (Eqs. 2-4).

    Parameters
    ----------
    position_ratio : array_like
        Position y_p / d across the shadowed member [-]; 0 and 1 are its edges.
    spacing_ratio : array_like
        Member separation over shadower width, D / d [-]; must be > 0.
    cant_angle : array_like, optional
        Angle gamma between the sun line and the line joining the members [rad] (Eq. 3d).
    sun : Sun
        Solar radius and distance (R_s, S).

    Returns
    -------
    numpy.ndarray
        SHAD in [0, 1], broadcast over the three array inputs: 1 is full sun, 0 full shadow.

    Examples
    --------
    >>> from thermovib import load_case
    >>> float(shadow_factor(0.5, 60.0, sun=load_case("ssf").sun))
    0.0
    """
    spacing_ratio = _check_spacing(spacing_ratio)
    half_angle, projection = _sun_terms(sun.radius, sun.distance, spacing_ratio)
    return local_shadow_factor(
        np.asarray(position_ratio, dtype=float),
        spacing_ratio,
        np.asarray(cant_angle, dtype=float),
        half_angle,
        projection,
    )


def width_averaged_shadow_factor(spacing_ratio, cant_angle=0.0, *, sun: Sun) -> np.ndarray:
    """SHAD averaged over the width of the shadowed member, (1/d) integral_0^d SHAD dy_p [-].

    Parameters
    ----------
    spacing_ratio : array_like
        D / d [-].
    cant_angle : array_like, optional
        gamma [rad]; broadcast with ``spacing_ratio``.
    sun : Sun
        Solar radius and distance.

    Returns
    -------
    numpy.ndarray
        The width average in [0, 1] (about 0.12 for the SSF truss at gamma = 0, see Fig. 3).
    """
    spacing_ratio = _check_spacing(spacing_ratio)
    half_angle, projection = _sun_terms(sun.radius, sun.distance, spacing_ratio)
    return width_average(spacing_ratio, cant_angle, half_angle, projection)


def member_shadow_factors(batch: DesignBatch, cant_angle=0.0) -> np.ndarray:
    """Width-averaged SHAD of the shadowed (rear) longeron of every design [-].

    Parameters
    ----------
    batch : DesignBatch
    cant_angle : array_like, optional
        Angle between the sun line and the plane of the two longerons [rad]; 0 (the default) is
        the aligned case used by the thermal models (Eqs. 24, 26, 36d).

    Notes
    -----
    Designs with the same (D/d, R_s, S, gamma) are evaluated once.
    """
    spacing_ratio = batch["truss.longeron_spacing"] / batch["truss.longeron_width"]
    half_angle, projection = _sun_terms(batch["sun.radius"], batch["sun.distance"], spacing_ratio)
    cant = np.broadcast_to(np.asarray(cant_angle, dtype=float), spacing_ratio.shape)
    keys = np.stack([spacing_ratio, cant, half_angle, projection], axis=1)
    if keys.shape[0] == 0:
        return np.empty(0)
    if np.all(keys == keys[0]):
        return np.full(keys.shape[0], width_average(*keys[:1].T)[0])
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    return width_average(*unique.T)[inverse.reshape(-1)]


def member_shadow_factor(array: SolarArray, *, cant_angle: float = 0.0) -> float:
    """Width-averaged SHAD of the shadowed (rear) longeron of ``array`` [-].

    The value used by the thermal models (Eqs. 24, 26, 36d) for a member fully behind another.
    """
    cant_angle = validation.checked(cant_angle, "cant_angle", "angle", "rad")
    return float(member_shadow_factors(DesignBatch.from_array(array), cant_angle)[0])


@dataclass(frozen=True)
class ShadowProfile(Result):
    """SHAD across the shadowed longeron of an array (Fig. 3 for one D/d).

    Attributes
    ----------
    array : SolarArray
        The case the profile came from.
    position_ratio : numpy.ndarray
        y_p / d at which SHAD is given [-].
    shadow_factor : numpy.ndarray
        SHAD at each position [-].
    width_averaged : float
        SHAD averaged over the member width [-].
    spacing_ratio : float
        D / d [-].
    cant_angle : float
        Relative angle gamma used in Eq. (3d) [rad].
    """

    array: SolarArray = field(repr=False)
    position_ratio: np.ndarray
    shadow_factor: np.ndarray
    width_averaged: float
    spacing_ratio: float
    cant_angle: float

    def summary(self) -> dict[str, Any]:
        return {
            "shadow_factor": float(self.width_averaged),
            "spacing_ratio": float(self.spacing_ratio),
            "cant_angle_deg": degrees(self.cant_angle),
        }

    def details(self) -> dict[str, Any]:
        return {
            "profile": [
                {"y_over_d": float(y), "shad": float(value)}
                for y, value in zip(self.position_ratio, self.shadow_factor)
            ]
        }

    def to_table(self) -> Table:
        return Table.of(
            [
                ("y_over_d", "", "position across the shadowed member y_p/d"),
                ("shad", "", "SHAD at that position (Eq. 4)"),
            ],
            [self.position_ratio, self.shadow_factor],
        )

    def plot(self, ax: Any = None) -> Any:
        """SHAD against y_p / d (Fig. 3)."""
        return shadow_plots.plot_shadow_profiles([self], ax=ax)


def shadow_profile(array: SolarArray, *, cant_angle: float = 0.0, points: int = 101) -> ShadowProfile:
    """SHAD across the rear longeron of ``array`` when it lies behind a front one.

    Parameters
    ----------
    array : SolarArray
        The array; D / d comes from its truss, R_s and S from its sun.
    cant_angle : float, optional
        Angle between the sun line and the plane of the two longerons [rad]. 0 (the default) is
        the aligned, parallel-member case of Fig. 3; the array's own cant angle is *not* used,
        because shadowing happens exactly when the sun comes into that plane.
    points : int, optional
        Number of evenly spaced positions y_p / d in [0, 1] (>= 2).

    Returns
    -------
    ShadowProfile
    """
    points = validation.integer(points, "points", 2, 100_000)
    cant_angle = validation.checked(cant_angle, "cant_angle", "angle", "rad")
    spacing_ratio = array.truss.longeron_spacing / array.truss.longeron_width
    positions = np.linspace(0.0, 1.0, points)
    return ShadowProfile(
        array=array,
        position_ratio=positions,
        shadow_factor=shadow_factor(positions, spacing_ratio, cant_angle, sun=array.sun),
        width_averaged=member_shadow_factor(array, cant_angle=cant_angle),
        spacing_ratio=spacing_ratio,
        cant_angle=cant_angle,
    )


def shadow_family(
    array: SolarArray, spacing_ratios, *, cant_angle: float = 0.0, points: int = 101
) -> list[ShadowProfile]:
    """Fig. 3: SHAD profiles for several D / d with the array's longeron width and sun."""
    profiles = []
    for ratio in np.atleast_1d(np.asarray(spacing_ratios, dtype=float)):
        if not ratio > 1:
            raise InputError(f"spacing ratio D/d = {ratio}: must be > 1", field="spacing_ratio")
        variant = array.replace(**{"truss.longeron_spacing": float(ratio) * array.truss.longeron_width})
        profiles.append(shadow_profile(variant, cant_angle=cant_angle, points=points))
    return profiles
