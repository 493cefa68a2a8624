"""Cross-member shadowing against Thornton, Chini & Gulik (1995), "Cross-Member Shadowing" (Figs. 10-11, Eq. 24).

Case: SSF (Table 1), theta_0 = 5 deg, q_1 = 0.95 f_1, zeta = 0.1 %, gamma = 10 +- 0.5 deg.

Which rotation decides shadowing is not stated in the paper (docs/paper-readings.md); every statement is
checked in both readings: "total" (rotation in inertial space) and "elastic" (relative to the
base). Tolerances come from the printed precision: "0.109 Hz" -> [0.1085, 0.1095); "9.2 s" ->
[9.15, 9.25); "about 10 %" (one significant figure) -> [5 %, 15 %); "about 4/20" (one digit in
the numerator) -> [3.5/20, 4.5/20) of T_q; "about 1.8 s" -> [1.75, 1.85) s.

Summary of the verdicts: no section is ever shadowed continuously for 4/20 of T_q in either
reading (the longest single stay of a sinusoid in a 9.5-10.5 deg band is 2.8/20 of T_q,
whatever its amplitude); the elastic reading reproduces "4/20 ... about 1.8 s" as the span from
the first to the last T_q/20 frame that shows a shadow, and puts the longest-shadowed section
near x = L; the total reading gives 6/20 and puts it at 0.43 L.
"""

import numpy as np
import pytest

from thermovib.cross_member.segment import (
    DEFAULT_SIGNIFICANCE,
    parallel_member_temperature_difference,
    segment_temperature,
    shadowed_segment_temperature,
)
from thermovib.cross_member.tracking import cross_member_shadow_history
from thermovib.structure.forced import frequency_response
from thermovib.structure.modes import torsional_modes

READINGS = ["total", "elastic"]


def within(value, low, high):
    return low <= value < high


@pytest.fixture(scope="module")
def histories(ssf):
    return {rotation: cross_member_shadow_history(ssf, rotation=rotation) for rotation in READINGS}


@pytest.fixture(scope="module")
def summaries(histories):
    return {rotation: {**history.summary(), **history.frame_summary()} for rotation, history in histories.items()}


def literal_xfail(reason):
    return pytest.mark.xfail(strict=True, reason=reason)


# ---- Fig. 11 caption: "q_1 = 0.109 Hz, T_q = 9.2 s" with q_1 = 0.95 f_1 -------------------------


def test_first_torsional_frequency_fig8(ssf):
    # Fig. 8a: f_1 = 0.114 Hz.
    assert within(torsional_modes(ssf, count=1).frequencies_hz[0], 0.1135, 0.1145)


def test_excitation_frequency_fig11_caption(summaries):
    # Fig. 11 caption: q_1 = 0.109 Hz.
    assert within(summaries["total"]["excitation_frequency_hz"], 0.1085, 0.1095)


def test_excitation_period_fig11_caption(summaries):
    # Fig. 11 caption: T_q = 9.2 s.
    assert within(summaries["total"]["period_s"], 9.15, 9.25)


# ---- Fig. 10: "large elastic deformations occur near the resonant frequencies" -------------------


def test_frequency_response_peaks_at_the_torsional_modes(ssf):
    # Fig. 10 with zeta = 0.1 %; its peaks sit at the Fig. 8 frequencies 0.114 and 0.224 Hz.
    response = frequency_response(ssf, damping_ratio=0.001, points=61)
    peaks = [peak["frequency_hz"] for peak in response.peaks]
    assert within(peaks[0], 0.1135, 0.1145)
    assert within(peaks[1], 0.2235, 0.2245)
    # "large": each peak is over ten times the response midway to its neighbouring peaks.
    for left, right in zip(response.peaks[:-1], response.peaks[1:]):
        middle = np.interp(
            0.5 * (left["frequency_hz"] + right["frequency_hz"]), response.frequencies_hz, response.tip_amplification
        )
        assert min(left["amplification"], right["amplification"]) > 10 * middle


# ---- "shadowed segments ... typically about 10 % L" ---------------------------------------------


@pytest.mark.parametrize("rotation", READINGS)
def test_typical_segment_is_about_ten_percent(histories, rotation):
    # Median over the T_q/20 frames that show a shadow.
    history = histories[rotation]
    lengths = [
        sum(end - start for start, end in frame["intervals"]) / history.length
        for frame in history.frames
        if frame["intervals"]
    ]
    assert within(float(np.median(lengths)), 0.05, 0.15)


@pytest.mark.parametrize("rotation", READINGS)
def test_largest_segment_is_about_ten_percent(summaries, rotation):
    assert within(summaries[rotation]["max_shadowed_length_fraction"], 0.05, 0.15)
    assert within(summaries[rotation]["peak_shadowed_length_fraction"], 0.05, 0.15)


# ---- "A section near x = L comes into alignment first ... moves inward ... to some minimum
# ---- position as the vibration approaches its peak amplitude. Then ... back towards x = L" --------


@pytest.mark.parametrize("rotation", READINGS)
def test_shadow_enters_at_the_tip_and_turns_at_the_peak(histories, rotation):
    history = histories[rotation]
    length = history.length
    x = np.linspace(history.innermost_shadowed_x * 1.001, length, 25)
    entries = [history.section_shadow_intervals(position)[0][0] for position in x]
    assert np.all(np.diff(entries) < 0)  # the tip enters first, inner sections later
    innermost_at_peak = history.shadowed_intervals(history.peak_time)[0][0]
    assert abs(innermost_at_peak - history.innermost_shadowed_x) < 1e-3 * length


# ---- "the segment ... near x = L is shadowed at most for about 4/20 of the period T_q, or about 1.8 s"

NO_SECTION = (
    "no section stays in the 9.5-10.5 deg band for 4/20 T_q: the longest single stay of any sinusoid "
    "is (pi - 2 asin(9.5/10.5)) / Omega = 2.8/20 T_q = 1.29 s"
)


@pytest.mark.parametrize(
    "rotation",
    [
        pytest.param("total", marks=literal_xfail("total reading: the tip is shadowed 0.10 s per pass")),
        pytest.param("elastic", marks=literal_xfail("elastic reading: the tip is shadowed 0.18 s per pass")),
    ],
)
def test_tip_shadowed_for_four_twentieths_literal(summaries, rotation):
    summary = summaries[rotation]
    assert within(summary["tip_shadow_s"] / summary["period_s"], 3.5 / 20, 4.5 / 20)


@pytest.mark.parametrize(
    "rotation",
    [
        pytest.param("total", marks=literal_xfail(NO_SECTION)),
        pytest.param("elastic", marks=literal_xfail(NO_SECTION)),
    ],
)
def test_some_section_shadowed_for_four_twentieths(summaries, rotation):
    summary = summaries[rotation]
    assert within(summary["longest_section_shadow_s"] / summary["period_s"], 3.5 / 20, 4.5 / 20)


@pytest.mark.parametrize(
    "rotation",
    [
        pytest.param("total", marks=literal_xfail("total reading: frames 2-8 show a shadow, a span of 6/20 T_q")),
        "elastic",
    ],
)
def test_frame_span_of_the_shadow_is_four_twentieths(summaries, rotation):
    # Read as the span from the first to the last T_q/20 frame showing a shadow (Fig. 11 is drawn
    # from such frames): elastic frames 3-7.
    assert within(summaries[rotation]["frame_span_periods"], 3.5 / 20, 4.5 / 20)


@pytest.mark.parametrize(
    "rotation",
    [
        pytest.param("total", marks=literal_xfail("total reading: the frame span is 6/20 T_q = 2.8 s")),
        "elastic",
    ],
)
def test_frame_span_is_about_one_point_eight_seconds(summaries, rotation):
    summary = summaries[rotation]
    assert within(summary["frame_span_periods"] * summary["period_s"], 1.75, 1.85)


@pytest.mark.parametrize(
    "rotation",
    [
        pytest.param("total", marks=literal_xfail("total reading: the longest-shadowed section is at 0.43 L")),
        "elastic",
    ],
)
def test_longest_shadowed_section_is_near_the_tip(summaries, rotation):
    # "near x = L" read as the outer quarter of the array (no number in the text).
    assert summaries[rotation]["longest_section_shadow_x_over_l"] >= 0.75


# ---- Eq. (24): "the temperature decrease is quite small ... little possibility that a thermal
# ---- moment will be created by cross-member shadowing" ------------------------------------------


@pytest.mark.parametrize("rotation", READINGS)
def test_temperature_drop_cannot_drive_vibrations(histories, rotation):
    result = shadowed_segment_temperature(histories[rotation])
    assert result.can_drive_vibrations is False
    # The drop is a tiny fraction of the unshadowed temperature and of the parallel-member difference.
    assert result.max_temperature_drop < 1e-3 * result.initial_temperature
    assert result.moment_ratio < result.significance


def test_drop_over_the_papers_one_point_eight_seconds_is_small(ssf, histories):
    # The paper integrates Eq. (24) over a 1.8 s shadow from T_0; M_T is proportional to Delta T (Eq. 28).
    result = segment_temperature(ssf, [(0.0, 1.8)], histories["elastic"].period)
    assert result.temperature_drop < 1e-3 * result.initial_temperature
    assert result.temperature_drop / parallel_member_temperature_difference(ssf) < DEFAULT_SIGNIFICANCE
