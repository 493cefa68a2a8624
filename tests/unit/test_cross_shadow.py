"""Cross-member shadow tracking (Fig. 11): exact crossing times, instantaneous intervals, summaries."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from thermovib import ConvergenceError, InputError
from thermovib.cross_member.tracking import CrossShadowHistory, cross_member_shadow_history, shadow_tracking

DEG = math.pi / 180


@pytest.fixture(scope="module", params=["total", "elastic"])
def history(request, ssf):
    return cross_member_shadow_history(ssf, rotation=request.param)


def test_entry_and_exit_times_lie_on_the_band_edges(history):
    low, high = history.band
    for x in np.linspace(0.3, 1.0, 8) * history.length:
        for start, end in history.section_shadow_intervals(x):
            for t in (start, end):
                value = float(history.response.rotation(x, t, rotation=history.rotation))
                assert min(abs(value - low), abs(value - high)) < 1e-12
            middle = float(history.response.rotation(x, 0.5 * (start + end), rotation=history.rotation))
            assert low <= middle <= high


def test_instantaneous_intervals_agree_with_section_histories(history):
    rng = np.random.default_rng(3)
    for t in rng.uniform(0, history.period, 25):
        intervals = history.shadowed_intervals(t)
        for x in rng.uniform(0, history.length, 40):
            in_x = any(a <= x <= b for a, b in intervals)
            in_t = any(a <= t <= b or a <= t + history.period <= b for a, b in history.section_shadow_intervals(x))
            assert in_x == in_t


def test_interval_ends_are_roots_in_x(history):
    low, high = history.band
    for frame in history.frames:
        for start, end in frame["intervals"]:
            for x in (start, end):
                if 0 < x < history.length:
                    value = float(history.response.rotation(x, frame["time"], rotation=history.rotation))
                    assert min(abs(value - low), abs(value - high)) < 1e-11


def test_innermost_section_has_amplitude_at_the_lower_band_edge(history):
    innermost = history.innermost_shadowed_x
    amplitude, _ = history.amplitude_and_phase(innermost)
    assert_allclose(amplitude, history.band[0], rtol=1e-12)
    assert history.section_shadow_intervals(0.999 * innermost) == []


def test_longest_single_shadow_is_the_band_limit(history):
    # Longest single stay in [c1, c2] of any sinusoid: amplitude c2, (pi - 2 asin(c1 / c2)) / Omega.
    low, high = history.band
    longest, where = history.longest_section_shadow
    assert_allclose(longest, (math.pi - 2 * math.asin(low / high)) / history.response.frequency_rad_s, rtol=1e-12)
    assert_allclose(history.amplitude_and_phase(where)[0], high, rtol=1e-10)
    grid_longest, _ = history.section_shadow_durations(history.sections)
    assert np.all(grid_longest <= longest * (1 + 1e-12))


def test_frames_are_the_paper_twentieths(history):
    frames = history.frames
    assert len(frames) == 20
    assert_allclose([f["time"] for f in frames], np.arange(20) * history.period / 20)
    data = history.to_dict()
    assert len(data["frames"]) == 20
    for frame in data["frames"]:
        for start, end in frame["intervals_x_over_l"]:
            assert 0 <= start < end <= 1


def test_summary_keys_and_consistency(history):
    data = history.to_dict()
    for key in (
        "excitation_frequency_hz",
        "period_s",
        "tip_elastic_amplification",
        "modes_used",
        "rotation",
        "max_shadowed_length_fraction",
        "innermost_shadowed_x_over_l",
        "longest_section_shadow_s",
        "tip_shadow_s",
        "frames",
        "case",
        "thermovib_version",
    ):
        assert key in data
    assert data["peak_shadowed_length_fraction"] <= data["max_shadowed_length_fraction"] * (1 + 1e-9)
    assert data["tip_shadow_s"] <= data["longest_section_shadow_s"]
    assert data["sections"][-1]["longest_shadow_s"] == pytest.approx(data["tip_shadow_s"])
    assert all(s["longest_shadow_s"] <= s["shadow_per_period_s"] <= 2 * s["longest_shadow_s"] for s in data["sections"])
    assert data["shadow_presence_s"] >= data["longest_section_shadow_s"]
    # max over time is at least the best of a fine time sample.
    times = np.linspace(0, history.period, 97)
    sampled = max(history.shadowed_length(t) for t in times) / history.length
    assert data["max_shadowed_length_fraction"] >= sampled * (1 - 1e-9)


def test_elastic_reading_never_shadows_the_base(ssf):
    history = cross_member_shadow_history(ssf, rotation="elastic")
    assert history.section_shadow_intervals(0.0) == []
    assert history.innermost_shadowed_x > 0


def test_negative_cant_angle_mirrors_the_band(ssf):
    plus = cross_member_shadow_history(ssf)
    minus = shadow_tracking(ssf, plus.response, cant_angle=-ssf.truss.cant_angle, tolerance_angle=0.5 * DEG)
    x = 0.6 * ssf.truss.length
    shifted = [((a + plus.period / 2) % plus.period, b - a) for a, b in plus.section_shadow_intervals(x)]
    mirrored = [(a, b - a) for a, b in minus.section_shadow_intervals(x)]
    assert_allclose(sorted(shifted), sorted(mirrored), atol=1e-9)


@pytest.mark.parametrize(
    "arguments, message",
    [
        ({"amplitude": 0.0}, "amplitude = 0 deg: must be > 0"),
        ({"amplitude": -0.1}, "amplitude = -5.72958 deg: must be > 0"),
        ({"damping_ratio": 0.0}, r"damping_ratio = 0: must be in \(0, 1\)"),
        ({"damping_ratio": 1.2}, r"damping_ratio = 1.2: must be in \(0, 1\)"),
        ({"frequency_ratio": 0.0}, "frequency_ratio = 0: must be > 0"),
        ({"frequency_ratio": -1.0}, "frequency_ratio = -1: must be > 0"),
        ({"tolerance_angle": 0.0}, "tolerance_angle = 0 deg: must be > 0 and < the cant angle"),
        ({"tolerance_angle": 10 * DEG}, "tolerance_angle = 10 deg: must be > 0 and < the cant angle"),
        ({"rotation": "relative"}, "rotation = 'relative': must be one of total, elastic"),
    ],
)
def test_bad_input_is_refused(ssf, arguments, message):
    with pytest.raises(InputError, match=message):
        cross_member_shadow_history(ssf, **arguments)


def test_plot_draws_the_shadow_region(history):
    ax = history.plot().ax
    assert ax.get_xlabel() == "$t / T_q$" and len(ax.collections) == 2


def test_non_finite_rotation_in_a_bracket_raises_convergence_error(history, monkeypatch):
    monkeypatch.setattr(CrossShadowHistory, "_signed_rotation_pairs", lambda self, x, times: np.full(len(x), np.nan))
    with pytest.raises(ConvergenceError, match="non-finite rotation"):
        history.shadowed_intervals(history.peak_time)


def test_batched_intervals_equal_one_time_at_a_time(history):
    times = np.linspace(0.0, history.period, 7, endpoint=False)
    batched = history._shadowed_intervals_at(times)
    for t, row in zip(times, batched):
        single = history.shadowed_intervals(t)
        assert len(row) == len(single)
        assert_allclose(np.ravel(row), np.ravel(single), rtol=0, atol=1e-12 * history.length)


@pytest.mark.parametrize("amplitude_deg, ratio", [(12.0, 0.5), (20.0, 1.5)])
def test_shadow_presence_is_the_time_some_interval_is_shadowed(ssf, amplitude_deg, ratio):
    """shadow_presence (found without locating crossings) against the instantaneous intervals on a
    time grid: the grid's count of shadowed instants differs by at most one instant per transition."""
    history = cross_member_shadow_history(ssf, amplitude=amplitude_deg * DEG, frequency_ratio=ratio, frames=1000)
    shadowed = np.array([bool(frame["intervals"]) for frame in history.frames])
    transitions = int(np.count_nonzero(shadowed != np.roll(shadowed, 1)))
    step = history.period / 1000
    assert history.shadow_presence > 0
    assert abs(history.shadow_presence - step * np.count_nonzero(shadowed)) <= (transitions + 1e-9) * step


@pytest.mark.parametrize("amplitude_deg, ratio", [(10.0, 1.0), (12.0, 0.5), (20.0, 1.5)])
def test_shadow_present_is_whether_an_interval_is_shadowed(ssf, amplitude_deg, ratio):
    """At every frame instant, some section is shadowed exactly when the frame has an interval."""
    history = cross_member_shadow_history(ssf, amplitude=amplitude_deg * DEG, frequency_ratio=ratio, frames=700)
    times = np.array([frame["time"] for frame in history.frames])
    intervals = np.array([bool(frame["intervals"]) for frame in history.frames])
    present = history.shadow_present(times)
    assert present.shape == times.shape and 0 < np.count_nonzero(present) < len(times)
    assert np.array_equal(present, intervals)


def test_a_soft_truss_is_tracked_without_the_cells_multiplying_at_each_halving(ssf, monkeypatch):
    # With GJ = 30 N m^2 (500 modes in the series) the transitions of the shadow presence are
    # tangencies of theta(x) to the band edge, where the slope bound alone let about 1.4 times as
    # many cells through each halving (75,000 at depth 22, minutes per command). The curvature
    # bound keeps them to a fixed number; the presence must still agree with the frames.
    history = cross_member_shadow_history(ssf.replace(**{"truss.torsional_stiffness": 30.0}))
    evaluated = []
    original = CrossShadowHistory._signed_rotation_pairs

    def counted(self, x, times):
        evaluated.append(len(x))
        return original(self, x, times)

    monkeypatch.setattr(CrossShadowHistory, "_signed_rotation_pairs", counted)
    presence = history.shadow_presence
    assert sum(evaluated) < 50_000 and max(evaluated, default=0) < 5_000
    times = np.linspace(0.0, history.period, 801)[:-1]
    shadowed = [bool(intervals) for intervals in history._shadowed_intervals_at(times)]
    assert presence == pytest.approx(history.period * np.mean(shadowed), abs=2 * history.period / 800)
    assert np.array_equal(history.shadow_present(times), shadowed)
