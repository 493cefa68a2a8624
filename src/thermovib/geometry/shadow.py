"""Solar-disk shadowing factor SHAD of one longeron by another (Eqs. 2-4, Fig. 3).

SHAD is the fraction of the solar disk visible from a point of the shadowed member: one minus
the part of the disk covered by the projection of the shadower (Eq. 4). The formulas follow the
paper with the corrections of ``shared/paper/NOTES.md``:

* Eq. (4) reads SHAD = 1 - [F(b) - F(a)] / pi with
  F(h) = (h - R_s) sqrt(2 h R_s - h^2) / R_s^2 + asin((h - R_s) / R_s).
* Eqs. (3a-e): the lower edge a = b - s is computed from the *unclamped* upper edge b, and only
  then are both clamped to [0, 2 R_s]; clamping b first would make SHAD asymmetric across the
  member, contradicting Fig. 3.

Everything is expressed in units of the solar radius, which keeps the arithmetic well scaled
(heights on the disk are ~1e9 m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib.config import SolarArray, Sun
from thermovib.errors import InputError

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


def _projection_ratio(spacing_ratio, sun: Sun):
    """Shadower projection width on the disk, s / R_s = (S d / D) / R_s (Eq. 2)."""
    return (sun.distance / sun.radius) / spacing_ratio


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

    Notes
    -----
    Eqs. (2)-(4) of Johnston & Thornton with the NOTES.md reading: a = b - s from the unclamped
    b, then both clamped to [0, 2 R_s]. The disk height is taken linear in angle, as in Eq. (3b).

    Examples
    --------
    >>> from thermovib import load_case
    >>> float(shadow_factor(0.5, 60.0, sun=load_case("ssf").sun))
    0.0
    """
    position_ratio = np.asarray(position_ratio, dtype=float)
    spacing_ratio = np.asarray(spacing_ratio, dtype=float)
    if np.any(~(spacing_ratio > 0)):
        raise InputError(f"spacing ratio D/d = {np.min(spacing_ratio)}: must be > 0")
    upper, lower = _edge_heights(
        position_ratio, spacing_ratio, np.asarray(cant_angle, dtype=float), sun.half_angle,
        _projection_ratio(spacing_ratio, sun),
    )
    covered = (_covered_area_function(upper) - _covered_area_function(lower)) / math.pi
    return np.clip(1.0 - covered, 0.0, 1.0)


def _breakpoints(spacing_ratio, cant_angle, half_angle, projection_ratio):
    """Positions y_p/d where an edge of the projection meets the rim of the disk (SHAD kinks)."""
    # b/R_s = c  <=>  atan(y_p/D) = gamma - alpha (1 - c); edges meet the rim at c = 0 or 2.
    levels = np.stack([0.0 * projection_ratio, 0.0 * projection_ratio + 2.0,
                       projection_ratio, 2.0 + projection_ratio])
    angle = cant_angle - half_angle * (1.0 - levels)
    angle = np.clip(angle, -0.5 * math.pi + 1e-12, 0.5 * math.pi - 1e-12)
    return np.clip(spacing_ratio * np.tan(angle), 0.0, 1.0)


def width_averaged_shadow_factor(spacing_ratio, cant_angle=0.0, *, sun: Sun) -> np.ndarray:
    """SHAD averaged over the width of the shadowed member, (1/d) integral_0^d SHAD dy_p.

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

    Notes
    -----
    SHAD is smooth between the positions where an edge of the shadower's projection crosses the
    rim of the disk, and behaves like (y - y_0)^(3/2) there. The integral is split at those
    breakpoints and each piece is mapped by the smoothstep u -> 3u^2 - 2u^3, which makes the
    integrand smooth, then integrated by 24-point Gauss-Legendre: the result is exact to about
    1e-14 (verified against adaptive quadrature in the tests).
    """
    spacing_ratio, cant_angle = np.broadcast_arrays(
        np.asarray(spacing_ratio, dtype=float), np.asarray(cant_angle, dtype=float)
    )
    if np.any(~(spacing_ratio > 0)):
        raise InputError(f"spacing ratio D/d = {np.min(spacing_ratio)}: must be > 0")
    return _width_average(spacing_ratio, cant_angle, sun.half_angle, _projection_ratio(spacing_ratio, sun))


def _width_average(spacing_ratio, cant_angle, half_angle, projection_ratio) -> np.ndarray:
    """The width average of SHAD (see :func:`width_averaged_shadow_factor`) on broadcast arrays.

    ``half_angle`` (alpha [rad]) and ``projection_ratio`` (s / R_s, Eq. 2) may be per design, as
    in :func:`thermovib.sweep.batch.width_averaged_shadow`.
    """
    cuts = np.sort(
        np.concatenate(
            [np.zeros((1,) + spacing_ratio.shape), _breakpoints(spacing_ratio, cant_angle, half_angle, projection_ratio),
             np.ones((1,) + spacing_ratio.shape)]
        ),
        axis=0,
    )
    unit = 0.5 * (_GAUSS_NODES + 1.0)
    mapped = unit * unit * (3.0 - 2.0 * unit)
    jacobian = 6.0 * unit * (1.0 - unit) * 0.5 * _GAUSS_WEIGHTS
    column = lambda v: np.asarray(v)[..., None]
    total = np.zeros(spacing_ratio.shape)
    for start, stop in zip(cuts[:-1], cuts[1:]):
        span = stop - start
        positions = column(start) + column(span) * mapped
        upper, lower = _edge_heights(positions, column(spacing_ratio), column(cant_angle),
                                     column(half_angle), column(projection_ratio))
        covered = (_covered_area_function(upper) - _covered_area_function(lower)) / math.pi
        total += span * np.sum(np.clip(1.0 - covered, 0.0, 1.0) * jacobian, axis=-1)
    return total


@dataclass(frozen=True)
class ShadowProfile:
    """SHAD across the shadowed longeron of an array (Fig. 3 for one D/d).

    Attributes
    ----------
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
    case : dict
        The full case the profile came from.
    """

    position_ratio: np.ndarray
    shadow_factor: np.ndarray
    width_averaged: float
    spacing_ratio: float
    cant_angle: float
    case: dict[str, Any] = field(repr=False, default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form, as printed by ``thermovib shadow --json``."""
        from thermovib.results import provenance

        return {
            "width_averaged_shad": float(self.width_averaged),
            "spacing_ratio": float(self.spacing_ratio),
            "cant_angle_deg": math.degrees(self.cant_angle),
            "profile": [
                {"y_over_d": float(y), "shad": float(value)}
                for y, value in zip(self.position_ratio, self.shadow_factor)
            ],
            **provenance(self.case),
        }

    def plot(self, ax=None):
        """Plot SHAD against y_p / d; returns the matplotlib Axes."""
        from thermovib.plotting.shadow import plot_shadow_profiles

        return plot_shadow_profiles([self], ax=ax)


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
    if points < 2:
        raise InputError(f"points = {points}: must be >= 2")
    spacing_ratio = array.truss.longeron_spacing / array.truss.longeron_width
    positions = np.linspace(0.0, 1.0, points)
    return ShadowProfile(
        position_ratio=positions,
        shadow_factor=shadow_factor(positions, spacing_ratio, cant_angle, sun=array.sun),
        width_averaged=float(width_averaged_shadow_factor(spacing_ratio, cant_angle, sun=array.sun)),
        spacing_ratio=spacing_ratio,
        cant_angle=cant_angle,
        case=array.to_dict(),
    )


def member_shadow_factor(array: SolarArray, *, cant_angle: float = 0.0) -> float:
    """Width-averaged SHAD of the shadowed (rear) longeron of ``array`` [-].

    The value used by the thermal models (Eqs. 24, 26, 36d) for a member fully behind another.
    """
    spacing_ratio = array.truss.longeron_spacing / array.truss.longeron_width
    return float(width_averaged_shadow_factor(spacing_ratio, cant_angle, sun=array.sun))


def shadow_family(array: SolarArray, spacing_ratios, *, cant_angle: float = 0.0, points: int = 101) -> list[ShadowProfile]:
    """Fig. 3: SHAD profiles for several D / d with the array's longeron width and sun."""
    profiles = []
    for ratio in np.atleast_1d(np.asarray(spacing_ratios, dtype=float)):
        if not ratio > 1:
            raise InputError(f"spacing ratio D/d = {ratio}: must be > 1")
        variant = array.replace(**{"truss.longeron_spacing": ratio * array.truss.longeron_width})
        profiles.append(shadow_profile(variant, cant_angle=cant_angle, points=points))
    return profiles
