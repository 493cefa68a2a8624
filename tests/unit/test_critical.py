"""Critical parameter values: certified brackets, closed forms, the preload rule, cuts and errors."""

import math

import numpy as np
import pytest

from thermovib import InputError, flutter_point
from thermovib.config import array_buckling_load, euler_buckling_load, static_tip_stiffness
from thermovib.design.critical import CERTIFIED_WIDTH, critical_value
from thermovib.report.prose import critical_omega0_warning

THETA_80 = math.radians(80.0)


def assert_certified(found):
    """The returned bracket holds the value, is narrower than 1e-6 relative, and m - 1 changes sign across it."""
    low, high = found.bracket
    assert low <= found.critical_value <= high
    assert (high - low) / max(abs(low), abs(high)) < CERTIFIED_WIDTH
    margins = found.bracket_margins
    assert (margins[0] < 1.0) != (margins[1] < 1.0)


@pytest.fixture(scope="module")
def length_80(ssf):
    return critical_value(ssf, "truss.length", solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0)


def test_critical_truss_length_is_certified_by_the_scalar_api(ssf, length_80):
    assert_certified(length_80)
    # Independently of the batch search: the single-design flutter analysis on both sides of the bracket.
    low, high = length_80.bracket
    margins = [
        flutter_point(
            ssf.replace(**{"truss.length": value}), solar_angle=THETA_80, damping_ratio=0.002, cant_angle=0.0
        ).margin
        for value in (low, high)
    ]
    assert margins[0] > 1.0 > margins[1]
    assert length_80.margin_at_base == pytest.approx(
        flutter_point(ssf, solar_angle=THETA_80, damping_ratio=0.002, cant_angle=0.0).margin, rel=1e-12
    )
    assert length_80.ratio_to_base == pytest.approx(length_80.critical_value / ssf.truss.length)


def test_the_range_is_cut_at_the_first_invalid_design_with_its_reason(ssf, length_80):
    assert length_80.requested_range == pytest.approx((3.292, 329.2))
    searched_high = length_80.searched_range[1]
    assert length_80.critical_value < searched_high < 329.2
    assert length_80.cut_below is None
    assert "buckles statically" in length_80.cut_above
    # The cut lies where the case's own check starts refusing the design.
    with pytest.raises(InputError):
        ssf.replace(**{"truss.length": searched_high * (1 + 1e-6)})
    ssf.replace(**{"truss.length": searched_high})


def test_equilibrium_buckling_length_is_the_euler_length_of_eq14(ssf):
    array = ssf.replace(preload="equilibrium")
    found = critical_value(array, "truss.length", criterion="buckling")
    assert_certified(found)
    # P = 2 b F_x = pi^2 EI / L^2 (Eq. 14) at the crossing.
    expected = math.pi * math.sqrt(array.truss.flexural_stiffness / array.blanket.total_tension)
    assert found.bracket[0] <= expected <= found.bracket[1]
    assert found.margin_at_base == pytest.approx(array.truss.euler_buckling_load / array.truss.axial_load)


def test_stated_load_above_the_pull_buckles_statically_before_euler(ssf):
    # SSF states P = 667.2 N, 0.015 N above 2 b F_x: the cantilever buckles against the blankets first.
    found = critical_value(ssf, "truss.length", criterion="buckling")
    assert_certified(found)
    pull = ssf.blanket.total_tension
    stiffness = [
        static_tip_stiffness(length, ssf.truss.flexural_stiffness, ssf.truss.axial_load, pull)
        for length in found.bracket
    ]
    assert stiffness[0] > 0 > stiffness[1]
    euler_length = math.pi * math.sqrt(ssf.truss.flexural_stiffness / ssf.truss.axial_load)
    assert found.critical_value < euler_length


def test_preload_rule_decides_whether_the_tension_sets_the_load(ssf):
    # Equilibrium: P follows 2 b F_x, so F_x reaches buckling at pi^2 EI / (2 b L^2) (Eq. 14).
    equilibrium = ssf.replace(preload="equilibrium")
    found = critical_value(equilibrium, "blanket.tension_x", criterion="buckling", search_range=(10.0, 1e4))
    assert_certified(found)
    expected = euler_buckling_load(ssf.truss.flexural_stiffness, ssf.truss.length) / (2 * ssf.blanket.width)
    assert found.bracket[0] <= expected <= found.bracket[1]
    # Stated: P stays 667.2 N; a stronger pull only stabilises the truss, no crossing.
    stated = critical_value(ssf, "blanket.tension_x", criterion="buckling", search_range=(10.0, 1e4))
    assert stated.critical_value is None and stated.bracket is None
    assert "no crossing" in stated.reason and "above 1" in stated.reason


def test_axial_load_cannot_be_the_parameter_in_equilibrium(ssf):
    with pytest.raises(InputError, match="equilibrium"):
        critical_value(ssf.replace(preload="equilibrium"), "truss.axial_load", criterion="buckling")
    stated = critical_value(ssf, "truss.axial_load", criterion="buckling", search_range=(100.0, 1e5))
    assert_certified(stated)


def test_critical_damping_follows_the_linear_margin_law(ssf):
    # eta_cr = 2 zeta / kappa (Eq. 37): the margin is proportional to zeta, so zeta_cr = zeta / margin.
    found = critical_value(
        ssf, "damping_ratio", solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0, search_range=(1e-8, 0.5)
    )
    assert_certified(found)
    assert found.critical_value == pytest.approx(0.002 / found.margin_at_base, rel=1e-6)
    assert found.unit == ""


def test_no_crossing_in_the_default_range_is_an_answer(ssf):
    found = critical_value(ssf, "damping_ratio", solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0)
    assert found.critical_value is None and found.bracket is None and found.ratio_to_base is None
    assert "no crossing" in found.reason and "smallest" in found.reason
    data = found.to_dict()
    assert data["critical_value"] is None and data["certified"] is False and data["reason"]


def test_critical_solar_angle_in_degrees_matches_the_sine_law(ssf):
    array = ssf.replace(**{"truss.length": 221.3})
    margin_80 = flutter_point(array, solar_angle=THETA_80, damping_ratio=0.002, cant_angle=0.0).margin
    found = critical_value(
        array,
        "solar_angle",
        solar_angles=THETA_80,
        damping_ratios=0.002,
        cant_angle=0.0,
        search_range=(math.radians(1.0), math.radians(89.0)),
    )
    assert_certified(found)
    # eta is proportional to sin(theta_s) (Eq. 36b): margin(theta) = margin(80) sin(80) / sin(theta).
    expected = math.asin(margin_80 * math.sin(THETA_80))
    assert found.critical_value == pytest.approx(expected, rel=1e-6)
    data = found.to_dict()
    assert data["unit"] == "deg"
    assert data["critical_value"] == pytest.approx(math.degrees(expected), rel=1e-6)
    assert data["base_value"] == pytest.approx(80.0)


def test_worst_solar_angle_is_the_limit_at_90_degrees(ssf, length_80):
    worst = critical_value(ssf, "truss.length", solar_angles="worst", damping_ratios=0.002, cant_angle=0.0)
    assert_certified(worst)
    assert worst.margin_at_base == pytest.approx(length_80.margin_at_base * math.sin(THETA_80), rel=1e-12)
    near_90 = critical_value(
        ssf, "truss.length", solar_angles=math.radians(89.999), damping_ratios=0.002, cant_angle=0.0
    )
    assert worst.critical_value < near_90.critical_value < length_80.critical_value
    assert worst.critical_value == pytest.approx(near_90.critical_value, rel=1e-6)
    assert worst.to_dict()["conditions"]["solar_angle_deg"] == "worst"


def test_each_design_is_judged_at_its_most_severe_listed_condition(ssf, length_80):
    listed = critical_value(
        ssf,
        "truss.length",
        solar_angles=[math.radians(value) for value in (5.0, 40.0, 80.0)],
        damping_ratios=[0.02, 0.002],
        cant_angle=0.0,
    )
    assert listed.critical_value == pytest.approx(length_80.critical_value, rel=1e-7)


def test_array_buckling_load_is_euler_or_the_static_limit():
    length, stiffness = 30.0, 4.8e6
    euler = euler_buckling_load(stiffness, length)
    pulls = np.array([0.0, 0.5 * euler, 0.99 * euler, euler, 2.0 * euler])
    loads = array_buckling_load(length, stiffness, pulls)
    assert loads[3:] == pytest.approx([euler, euler], rel=1e-15)
    assert np.all(loads[:3] < euler) and np.all(np.diff(loads[:3]) > 0)
    # With no pull the cantilever buckles at pi^2 EI / (4 L^2); otherwise the tip stiffness vanishes there.
    assert loads[0] == pytest.approx(euler / 4.0, rel=1e-12)
    for pull, load in zip(pulls[:3], loads[:3]):
        assert static_tip_stiffness(length, stiffness, load * (1 - 1e-9), pull) > 0
        assert static_tip_stiffness(length, stiffness, load * (1 + 1e-9), pull) < 0


@pytest.mark.parametrize("preload", ["stated", "equilibrium"])
def test_the_cases_buckling_load_is_where_critical_finds_the_array_buckling(ssf, preload):
    array = ssf.replace(**{"truss.axial_load": 11000.0}) if preload == "stated" else ssf.replace(preload=preload)
    found = critical_value(array, "truss.axial_load" if preload == "stated" else "truss.length", criterion="buckling")
    if preload == "stated":  # P grows at the case's pull: the static limit, far below the Euler load
        low, high = found.bracket
        assert low <= array.buckling_load <= high and array.buckling_load < 0.3 * array.truss.euler_buckling_load
    else:  # P = 2 b F_x: the Euler load of Eq. (14)
        assert array.buckling_load == array.truss.euler_buckling_load
        assert found.margin_at_base == pytest.approx(array.buckling_load / array.truss.axial_load, rel=1e-12)


def test_result_protocol_and_plot(ssf, length_80, tmp_path):
    data = length_80.to_dict()
    assert {
        "parameter",
        "unit",
        "criterion",
        "critical_value",
        "bracket",
        "base_value",
        "ratio_to_base",
        "conditions",
        "margin_at_base",
        "case",
        "thermovib_version",
    } <= set(data)
    assert data["parameter"] == "truss.length" and data["unit"] == "m" and data["criterion"] == "flutter"
    assert data["conditions"]["solar_angle_deg"] == [pytest.approx(80.0)]
    table = length_80.to_table()
    assert table.names == ["truss_length_m", "margin"] and len(table) == len(length_80.values)
    assert length_80.summary()["certified"] is True
    plot = length_80.plot()
    assert plot.ax.get_xlabel() == "truss.length [m]"
    assert plot.save(tmp_path / "critical.png").stat().st_size > 0


@pytest.mark.parametrize(
    ("keywords", "message"),
    [
        ({"parameter": "truss.colour"}, "unknown"),
        ({"parameter": "truss.length", "criterion": "melting"}, "criterion"),
        ({"parameter": "truss.length", "search_range": (10.0, 5.0)}, "LO < HI"),
        ({"parameter": "truss.cant_angle"}, "default range"),
        ({"parameter": "damping_ratio", "criterion": "buckling"}, "does not depend"),
    ],
)
def test_bad_questions_are_refused(ssf, keywords, message):
    with pytest.raises(InputError, match=message):
        critical_value(ssf, solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0, **keywords)


def test_flutter_criterion_needs_conditions_and_a_valid_start(ssf):
    with pytest.raises(InputError, match="needed"):
        critical_value(ssf, "truss.length")
    with pytest.raises(InputError, match="starts at an invalid design"):
        critical_value(ssf, "truss.length", solar_angles=THETA_80, damping_ratios=0.002, search_range=(300.0, 400.0))


def test_a_critical_value_resting_on_a_preload_off_the_pull_says_so(ssf):
    # Widening the blankets of a 120 m truss with P as given: the critical width has P = 667.2 N
    # against a pull 2 b F_x of 5404 N, and Eq. (31b) as printed (P in its blanket term) puts
    # omega_0 61 % below the modes' frequency. With P = 2 b F_x per design omega_0 is exact.
    array = ssf.replace(**{"truss.length": 120.0})
    settings = dict(solar_angles=math.radians(80), damping_ratios=0.0002)
    stated = critical_value(array, "blanket.width", **settings)
    assert stated.omega0_error_at_critical == pytest.approx(-0.614, abs=1e-3)
    assert stated.to_dict()["omega0_error_at_critical"] == stated.omega0_error_at_critical
    warning = critical_omega0_warning(stated)
    assert "stated preload" in warning and "2 b F_x = 5404.19 N" in warning
    balanced = critical_value(array.replace(preload="equilibrium"), "blanket.width", **settings)
    assert abs(balanced.omega0_error_at_critical) < 1e-9 and critical_omega0_warning(balanced) is None
