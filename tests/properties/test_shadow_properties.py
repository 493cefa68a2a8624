"""Properties of the shadowing factor SHAD (Eqs. 2-4) over random geometries.

Notation (heights on the solar disk in units of R_s, measured from its lower rim, as in
Eq. 3b): with rho = D/d, alpha = asin(R_s/S) (Eq. 3c) and p = s/R_s = (S/R_s)/rho (Eq. 2),

    upper(y) = 1 + (atan(y/rho) - gamma) / alpha          (Eqs. 3b, 3d)
    lower(y) = upper(y) - p                                (Eq. 3e)

and SHAD = 1 - (area of the disk inside [lower, upper]) / pi (Eq. 4, docs/paper-readings.md reading). The
covered area is that of the strip clipped to the disk, so SHAD depends only on p and on the
offset c(y) = (upper + lower)/2 - 1 of the strip's centre from the disk's centre.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from strategies import cant_angles, position_ratios, spacing_ratios, suns

from thermovib.geometry.shadow import shadow_factor, width_averaged_shadow_factor

PROPERTY = settings(max_examples=60, deadline=None)


def _edges(position, spacing_ratio, cant_angle, sun):
    """Independent transcription of Eqs. (2), (3b)-(3e): (upper, lower) in units of R_s."""
    half_angle = math.asin(sun.radius / sun.distance)
    projection = sun.distance / (sun.radius * spacing_ratio)
    upper = 1.0 + (math.atan(position / spacing_ratio) - cant_angle) / half_angle
    return upper, upper - projection


def _chord(height):
    """Chord of the unit-radius disk at ``height`` above its lower rim (zero outside)."""
    centred = height - 1.0
    return 2.0 * math.sqrt(max(1.0 - centred * centred, 0.0))


def _shad_by_quadrature(position, spacing_ratio, cant_angle, sun):
    """SHAD from Eq. (4)'s definition: 1 - (1/pi) * integral of the chord over the clipped strip."""
    upper, lower = _edges(position, spacing_ratio, cant_angle, sun)
    top, bottom = min(max(upper, 0.0), 2.0), min(max(lower, 0.0), 2.0)
    if top <= bottom:
        return 1.0
    covered, _ = quad(_chord, bottom, top, epsabs=1e-14, epsrel=1e-13, limit=200)
    return 1.0 - covered / math.pi


@st.composite
def geometries(draw):
    sun = draw(suns())
    spacing_ratio = draw(spacing_ratios)
    return sun, spacing_ratio, draw(cant_angles(sun, spacing_ratio))


@PROPERTY
@given(geometries(), st.lists(position_ratios, min_size=1, max_size=20))
def test_shad_is_a_fraction(geometry, positions):
    sun, spacing_ratio, cant_angle = geometry
    values = shadow_factor(np.array(positions), spacing_ratio, cant_angle, sun=sun)
    assert np.all((values >= 0.0) & (values <= 1.0))


@PROPERTY
@given(geometries(), position_ratios)
def test_shad_equals_uncovered_disk_fraction_by_quadrature(geometry, position):
    # Eq. (4) is the closed-form antiderivative of the chord; quad integrates the chord directly.
    # 1e-11 absolute: quad's requested 1e-14 plus the (h - h0)^(3/2) rim behaviour.
    sun, spacing_ratio, cant_angle = geometry
    library = float(shadow_factor(position, spacing_ratio, cant_angle, sun=sun))
    assert abs(library - _shad_by_quadrature(position, spacing_ratio, cant_angle, sun)) <= 1e-11


@PROPERTY
@given(geometries(), position_ratios)
def test_covered_fraction_is_at_most_the_strip_width_bound(geometry, position):
    # The covered area is at most p * (longest chord 2), so 1 - SHAD <= 2 p / pi: SHAD -> 1 when
    # D/d is large compared with S/R_s (the projection is narrow compared with the disk).
    sun, spacing_ratio, cant_angle = geometry
    projection = sun.distance / (sun.radius * spacing_ratio)
    value = float(shadow_factor(position, spacing_ratio, cant_angle, sun=sun))
    assert 1.0 - value <= 2.0 * projection / math.pi + 1e-15


def _symmetry_defect(position, spacing_ratio, sun):
    """Exact c(y) + c(1 - y) at gamma = 0, the mirror defect of the strip centre [R_s]."""
    upper, lower = _edges(position, spacing_ratio, 0.0, sun)
    mirror_upper, mirror_lower = _edges(1.0 - position, spacing_ratio, 0.0, sun)
    return 0.5 * (upper + lower) - 1.0 + 0.5 * (mirror_upper + mirror_lower) - 1.0


@PROPERTY
@given(suns(), spacing_ratios, position_ratios)
def test_shad_is_symmetric_across_the_member_up_to_the_atan_nonlinearity(sun, spacing_ratio, position):
    """SHAD(y) = SHAD(1 - y) at gamma = 0, to within the bound set by Eq. (3d)'s atan.

    SHAD depends on |c| only, and |d SHAD / d c| <= (longest chord 2) / pi = 2/pi (Eq. 4: moving
    the strip by dc changes the covered area by at most 2 dc), so
        |SHAD(y) - SHAD(1 - y)| <= (2/pi) |c(y) + c(1 - y)|.
    Expanding atan(u) = u - u^3/3 + ... and 1/asin(x) = (1/x)(1 - x^2/6 - 17 x^4/360 ...),
        c(y) + c(1 - y) = -(S/R_s) [y^3 + (1 - y)^3] / (3 rho^3) - (R_s/S) / (6 rho) + ...,
    which would vanish if Eq. (3d) were linear in y_p and alpha = R_s/S exactly. For SSF
    (rho = 60, S/R_s = 215) the bound is about 2e-4 at the member edges, 5e-5 at the centre.
    """
    defect = _symmetry_defect(position, spacing_ratio, sun)
    ratio = sun.distance / sun.radius
    leading = -ratio * (position**3 + (1 - position) ** 3) / (3 * spacing_ratio**3) - 1 / (6 * ratio * spacing_ratio)
    # Next orders: the u^5/5 of atan (times 1/alpha <= S/R_s), the -x/6 of 1/asin(x) times the
    # cubic term, and the -17 x^3/360 of 1/asin(x) (x = R_s/S), each with some margin.
    inverse_ratio = 1.0 / ratio
    next_orders = (
        0.25 * ratio / spacing_ratio**5
        + inverse_ratio / (6 * spacing_ratio**3)
        + 0.06 * inverse_ratio**3 / spacing_ratio
    )
    assert abs(defect - leading) <= next_orders + 1e-12 * (1 + abs(leading))
    values = shadow_factor(np.array([position, 1.0 - position]), spacing_ratio, 0.0, sun=sun)
    assert abs(values[0] - values[1]) <= 2.0 / math.pi * abs(defect) + 1e-13


def test_symmetry_tolerance_is_tight_for_ssf(ssf):
    # The bound is not vacuous: for the SSF truss the defect is real and of the predicted size.
    spacing_ratio = ssf.truss.longeron_spacing / ssf.truss.longeron_width
    position = 0.3
    values = shadow_factor(np.array([position, 1 - position]), spacing_ratio, 0.0, sun=ssf.sun)
    bound = 2.0 / math.pi * abs(_symmetry_defect(position, spacing_ratio, ssf.sun))
    assert 1e-6 < bound < 2e-4
    assert abs(values[0] - values[1]) <= bound + 1e-13


@PROPERTY
@given(suns(), spacing_ratios, st.floats(1.0 + 1e-9, 5.0), st.booleans())
def test_far_field_is_full_sun(sun, spacing_ratio, beyond, above):
    """SHAD = 1 exactly once the projection clears the disk for every point of the member.

    upper <= 0 for all y in [0, 1] iff gamma >= alpha + atan(1/rho); lower >= 2 for all y iff
    gamma <= -alpha (1 + p). ``beyond`` > 1 scales the threshold outwards.
    """
    half_angle = sun.half_angle
    projection = sun.distance / (sun.radius * spacing_ratio)
    if above:
        cant_angle = beyond * (half_angle + math.atan(1.0 / spacing_ratio))
    else:
        cant_angle = -beyond * half_angle * (1.0 + projection)
    assume(abs(cant_angle) < 0.5 * math.pi)
    values = shadow_factor(np.linspace(0.0, 1.0, 41), spacing_ratio, cant_angle, sun=sun)
    assert np.all(values == 1.0)
    assert abs(float(width_averaged_shadow_factor(spacing_ratio, cant_angle, sun=sun)) - 1.0) <= 1e-14


@PROPERTY
@given(suns(), st.floats(2.0, 100.0), position_ratios, st.floats(0.0, 1.0))
def test_full_shadow_when_the_projection_covers_the_disk(sun, spacing_ratio, position, where):
    """SHAD = 0 exactly when upper >= 2 and lower <= 0.

    At position y that holds for gamma in [atan(y/rho) + alpha (1 - p), atan(y/rho) - alpha],
    non-empty when p >= 2 (the projection is at least as wide as the disk).
    """
    projection = sun.distance / (sun.radius * spacing_ratio)
    assume(projection >= 2.0)
    centre = math.atan(position / spacing_ratio)
    low, high = centre + sun.half_angle * (1.0 - projection), centre - sun.half_angle
    cant_angle = low + where * (high - low)
    upper, lower = _edges(position, spacing_ratio, cant_angle, sun)
    assume(upper >= 2.0 and lower <= 0.0)  # rounding at the interval ends
    assert float(shadow_factor(position, spacing_ratio, cant_angle, sun=sun)) == 0.0


def _independent_breakpoints(spacing_ratio, cant_angle, sun):
    """y in (0, 1) where an edge of the strip meets the rim (upper or lower in {0, 2})."""
    projection = sun.distance / (sun.radius * spacing_ratio)
    points = []
    for level in (0.0, 2.0, projection, 2.0 + projection):  # upper = level - 0 ... lower = level - p
        angle = cant_angle + sun.half_angle * (level - 1.0)
        if abs(angle) < 0.5 * math.pi:
            position = spacing_ratio * math.tan(angle)
            if 0.0 < position < 1.0:
                points.append(position)
    return sorted(points)


@PROPERTY
@given(geometries())
def test_width_average_agrees_with_adaptive_quadrature(geometry):
    # quad with the rim-crossing breakpoints resolves the (y - y0)^(3/2) kinks to ~1e-13.
    sun, spacing_ratio, cant_angle = geometry
    integrand = lambda y: float(shadow_factor(y, spacing_ratio, cant_angle, sun=sun))
    reference, _ = quad(
        integrand,
        0.0,
        1.0,
        points=_independent_breakpoints(spacing_ratio, cant_angle, sun) or None,
        epsabs=1e-13,
        epsrel=1e-13,
        limit=400,
    )
    library = float(width_averaged_shadow_factor(spacing_ratio, cant_angle, sun=sun))
    assert abs(library - reference) <= 1e-10


@PROPERTY
@given(geometries())
def test_shad_is_nondecreasing_in_the_offset_of_the_strip_from_the_disk_centre(geometry):
    """For a strip of fixed width p, d(covered)/dc = chord(upper) - chord(lower) <= 0 for c > 0.

    So SHAD is a nondecreasing function of |c(y)|: SHAD falls then rises across the member.
    """
    sun, spacing_ratio, cant_angle = geometry
    positions = np.linspace(0.0, 1.0, 201)
    values = shadow_factor(positions, spacing_ratio, cant_angle, sun=sun)
    offsets = [abs(0.5 * sum(_edges(y, spacing_ratio, cant_angle, sun)) - 1.0) for y in positions]
    ordered = values[np.argsort(offsets, kind="stable")]
    assert np.all(np.diff(ordered) >= -1e-12)


@PROPERTY
@given(suns(), spacing_ratios, st.floats(1.0, 3.0), st.floats(-1.0, 1.0))
def test_shad_is_nondecreasing_in_member_separation(sun, spacing_ratio, factor, angle_fraction):
    """A farther shadower casts a nested (narrower) strip, so SHAD cannot decrease with D/d.

    The upper edge angle atan(y/rho) decreases with rho; the lower one, atan(y/rho) - alpha S /
    (R_s rho), increases since alpha S / R_s >= 1 >= y rho^2 / (rho^2 + y^2) (y <= 1).
    """
    cant_angle = angle_fraction * 2.0 * (sun.half_angle + math.atan(1.0 / spacing_ratio))
    positions = np.linspace(0.0, 1.0, 51)
    near = shadow_factor(positions, spacing_ratio, cant_angle, sun=sun)
    far = shadow_factor(positions, spacing_ratio * factor, cant_angle, sun=sun)
    assert np.all(far >= near - 1e-12)
    averages = width_averaged_shadow_factor([spacing_ratio, spacing_ratio * factor], cant_angle, sun=sun)
    assert averages[1] >= averages[0] - 1e-12
