"""Invariants of cross-member shadow tracking (hypothesis)."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from thermovib.cross_member.tracking import shadow_tracking
from thermovib.structure.forced import first_torsional_frequency_hz, torsional_response

DEG = math.pi / 180
SETTINGS = settings(max_examples=40, deadline=None)


@pytest.fixture(scope="module")
def response(ssf):
    return torsional_response(
        ssf,
        amplitude=5 * DEG,
        frequency_hz=0.95 * first_torsional_frequency_hz(ssf),
        damping_ratio=0.001,
        tolerance=1e-5,
    )


def _largest_rotation(response, rotation):
    amplitude, _ = response.amplitude_and_phase(np.linspace(0, response.length, 513), rotation=rotation)
    return float(np.max(amplitude))


rotations = st.sampled_from(["total", "elastic"])
fractions = st.floats(0.0, 1.0)


@SETTINGS
@given(rotation=rotations, scale=st.floats(1e-6, 1.0), x=fractions, t=fractions)
def test_no_excitation_gives_no_shadow(response, rotation, scale, x, t):
    # theta_0 -> 0: scale the amplitude until the largest rotation is below gamma - epsilon.
    largest = _largest_rotation(response, rotation)
    weak = dataclasses.replace(response, amplitude=response.amplitude * scale * 9.4 * DEG / largest)
    history = shadow_tracking(response.array, weak, cant_angle=10 * DEG, tolerance_angle=0.5 * DEG, rotation=rotation)
    assert history.section_shadow_intervals(x * weak.length) == []
    assert history.shadowed_intervals(t * weak.period) == []
    assert history.innermost_shadowed_x is None
    assert history.longest_section_shadow == (0.0, None)


@SETTINGS
@given(rotation=rotations, margin=st.floats(1e-3, 1.0), tolerance=st.floats(0.05, 2.0), x=fractions, t=fractions)
def test_cant_larger_than_the_largest_rotation_gives_no_shadow(response, rotation, margin, tolerance, x, t):
    cant = _largest_rotation(response, rotation) + (tolerance + margin) * DEG
    history = shadow_tracking(
        response.array, response, cant_angle=cant, tolerance_angle=tolerance * DEG, rotation=rotation
    )
    assert history.section_shadow_intervals(x * response.length) == []
    assert history.shadowed_intervals(t * response.period) == []
    assert all(not frame["intervals"] for frame in history.frames)


@SETTINGS
@given(rotation=rotations, x=st.floats(0.3, 1.0), tolerance=st.floats(0.05, 3.0))
def test_shadows_are_symmetric_about_the_peak_of_the_motion(response, rotation, x, tolerance):
    history = shadow_tracking(
        response.array, response, cant_angle=10 * DEG, tolerance_angle=tolerance * DEG, rotation=rotation
    )
    position = x * response.length
    _, phase = history.amplitude_and_phase(position)
    peak = (math.pi / 2 - phase) / response.frequency_rad_s
    period = response.period
    intervals = history.section_shadow_intervals(position)
    # Reflect each interval about the peak: the set maps onto itself (mod T_q).
    reflected = sorted(((2 * peak - end) % period, end - start) for start, end in intervals)
    original = sorted((start % period, end - start) for start, end in intervals)
    assert np.allclose(reflected, original, atol=1e-9) if intervals else reflected == []


@SETTINGS
@given(rotation=rotations, t=fractions, tolerance=st.floats(0.05, 3.0), cant=st.floats(4.0, 20.0))
def test_intervals_are_ordered_disjoint_and_inside_the_truss(response, rotation, t, tolerance, cant):
    history = shadow_tracking(
        response.array,
        response,
        cant_angle=cant * DEG,
        tolerance_angle=min(tolerance, cant - 0.1) * DEG,
        rotation=rotation,
    )
    intervals = history.shadowed_intervals(t * response.period)
    edges = [edge for interval in intervals for edge in interval]
    assert edges == sorted(edges)
    assert all(0 <= start < end <= response.length for start, end in intervals)
    assert 0 <= history.shadowed_length(t * response.period) <= response.length


@SETTINGS
@given(rotation=rotations, x=fractions, narrow=st.floats(0.05, 1.0), extra=st.floats(0.0, 2.0))
def test_a_wider_band_shadows_at_least_as_long(response, rotation, x, narrow, extra):
    position = x * response.length
    totals = []
    for tolerance in (narrow, narrow + extra):
        history = shadow_tracking(
            response.array, response, cant_angle=10 * DEG, tolerance_angle=tolerance * DEG, rotation=rotation
        )
        totals.append(float(history.section_shadow_durations(position)[1]))
    assert totals[1] >= totals[0] - 1e-12
