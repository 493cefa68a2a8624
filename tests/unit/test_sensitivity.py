"""Log-sensitivities: closed forms of Eqs. 31-37, scaling laws of the eigenproblem, the step study, the report."""

import math

import pytest

from thermovib import flexural_modes
from thermovib.design import sensitivity as sensitivity_module
from thermovib.design.conditions import OUTPUTS
from thermovib.design.sensitivity import TOLERANCE, sensitivities
from thermovib.report.sensitivity import sensitivity_step

THETA_80 = math.radians(80.0)

MASSES = (
    "truss.mass_per_length",
    "truss.torsional_inertia_per_length",
    "blanket.mass_per_area",
    "spreader_bar.mass",
    "spreader_bar.inertia",
)
"""Every inertia of the structural model (Eqs. 5-10): scaling them all by s scales each frequency by s^-1/2."""

STIFFNESSES = (
    "truss.flexural_stiffness",
    "truss.torsional_stiffness",
    "blanket.tension_x",
    "blanket.tension_y",
    "truss.axial_load",
)
"""Every stiffness and preload of the structural model: scaling them all by s scales each frequency by s^1/2."""


@pytest.fixture(scope="module")
def table(ssf):
    return sensitivities(ssf, solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0)


def elasticity(table, parameter, output):
    return table.row(parameter).derivatives[output]


@pytest.mark.parametrize("output", ["flexural_hz", "torsional_hz", "omega0"])
def test_uniform_mass_scaling_lowers_every_frequency_by_one_half(table, output):
    assert sum(elasticity(table, name, output) for name in MASSES) == pytest.approx(-0.5, abs=1e-7)


@pytest.mark.parametrize("output", ["flexural_hz", "torsional_hz", "omega0"])
def test_uniform_stiffness_scaling_raises_every_frequency_by_one_half(table, output):
    assert sum(elasticity(table, name, output) for name in STIFFNESSES) == pytest.approx(0.5, abs=1e-7)


@pytest.mark.parametrize(
    ("parameter", "output", "expected", "source"),
    [
        ("damping_ratio", "flutter_margin", 1.0, "eta_cr = 2 zeta / kappa, Eq. 37"),
        ("damping_ratio", "eta", 0.0, "Eq. 36b has no zeta"),
        ("longeron.thermal_expansion", "eta", 1.0, "eta proportional to alpha_T, Eq. 36b"),
        ("longeron.thermal_expansion", "flutter_margin", -1.0, "Eqs. 36b, 37"),
        ("longeron.density", "kappa", -1.0, "tau proportional to rho c d, Eq. 36a"),
        ("longeron.specific_heat", "kappa", -1.0, "Eq. 36a"),
        ("longeron.density", "flutter_margin", 1.0, "eta independent of rho, Eqs. 36b, 37"),
        ("sun.flux", "eta", 0.25, "T_R proportional to q_s^(1/4), Eq. 36d"),
        ("sun.flux", "kappa", 0.75, "1/tau proportional to T_R^3, Eq. 36a"),
        ("sun.flux", "flutter_margin", -1.0, "Eqs. 36-37"),
        ("longeron.emissivity", "eta", -0.25, "T_R proportional to eps^(-1/4), Eq. 36d"),
        ("longeron.emissivity", "kappa", 0.25, "1/tau proportional to eps T_R^3, Eq. 36a"),
        ("longeron.emissivity", "flutter_margin", 0.0, "the two cancel in eta kappa"),
        ("solar_angle", "eta", THETA_80 / math.tan(THETA_80), "eta proportional to sin theta_s, Eq. 36b"),
        ("solar_angle", "flutter_margin", -THETA_80 / math.tan(THETA_80), "Eqs. 36b, 37"),
        ("truss.torsional_stiffness", "flexural_hz", 0.0, "flexure does not see GJ, Eq. 16"),
        ("truss.flexural_stiffness", "torsional_hz", 0.0, "torsion does not see EI, Eq. 18"),
    ],
)
def test_closed_forms(table, parameter, output, expected, source):
    assert elasticity(table, parameter, output) == pytest.approx(expected, abs=1e-8), source


def test_cant_angle_enters_eta_as_cos_gamma(ssf):
    gamma = math.radians(10.0)
    canted = sensitivities(ssf, solar_angles=THETA_80, damping_ratios=0.002, cant_angle=gamma)
    # eta proportional to cos(gamma) (Eq. 36b): d ln eta / d ln gamma = -gamma tan(gamma).
    assert elasticity(canted, "truss.cant_angle", "eta") == pytest.approx(-gamma * math.tan(gamma), abs=1e-8)
    assert elasticity(canted, "truss.cant_angle", "flutter_margin") == pytest.approx(gamma * math.tan(gamma), abs=1e-8)


def test_a_zero_parameter_has_zero_elasticity(table):
    row = table.row("truss.cant_angle")
    assert row.value == 0.0 and all(value == 0.0 for value in row.derivatives.values())
    assert "value 0" in row.reason


def test_length_elasticity_of_the_first_frequency_agrees_with_the_mode_solver(ssf, table):
    # An independent path: the single-array certified mode solver, a central difference at 1e-4.
    step = 1e-4
    frequencies = [
        flexural_modes(
            ssf.replace(**{"truss.length": ssf.truss.length * math.exp(sign * step)}), count=1
        ).frequencies_hz[0]
        for sign in (1.0, -1.0)
    ]
    finite = (math.log(frequencies[0]) - math.log(frequencies[1])) / (2 * step)
    assert elasticity(table, "truss.length", "flexural_hz") == pytest.approx(finite, abs=1e-6)  # O(step^2) error


def test_equilibrium_keeps_the_load_on_the_pull(ssf, table):
    equilibrium = sensitivities(
        ssf.replace(preload="equilibrium"), solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0
    )
    names = [row.parameter for row in equilibrium.rows]
    assert "truss.axial_load" not in names and "truss.axial_load" in [row.parameter for row in table.rows]
    # P = 2 b F_x scales with F_x: the stiffness sum rule holds without P.
    stiffness = sum(elasticity(equilibrium, name, "flexural_hz") for name in STIFFNESSES if name != "truss.axial_load")
    assert stiffness == pytest.approx(0.5, abs=1e-7)
    # With P = 2 b F_x the Rayleigh quotient of Eq. (31) is exact, and so are its derivatives.
    for row in equilibrium.rows:
        assert row.derivatives["omega0"] == pytest.approx(row.derivatives["flexural_hz"], abs=1e-6), row.parameter


def test_worst_solar_angle_leaves_the_other_elasticities_unchanged(ssf, table):
    worst = sensitivities(ssf, solar_angles="worst", damping_ratios=0.002, cant_angle=0.0)
    assert "solar_angle" not in [row.parameter for row in worst.rows]
    assert worst.conditions.worst
    for row in worst.rows:
        for output in OUTPUTS:
            assert row.derivatives[output] == pytest.approx(elasticity(table, row.parameter, output), abs=1e-8)


def test_most_severe_listed_condition_is_used(ssf):
    listed = sensitivities(
        ssf, solar_angles=[math.radians(5.0), THETA_80], damping_ratios=[0.02, 0.0002], cant_angle=0.0
    )
    assert listed.conditions.solar_angles == pytest.approx((THETA_80,))
    assert listed.conditions.damping_ratios == (0.0002,)


def test_a_step_outside_the_model_gives_no_value_with_the_reason(ssf):
    black = ssf.replace(**{"longeron.absorptivity": 1.0})
    found = sensitivities(black, solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0)
    row = found.row("longeron.absorptivity")
    assert all(value is None for value in row.derivatives.values())
    assert "leaves the model" in row.reason and "longeron.absorptivity" in row.reason


def test_the_step_study_is_reported_and_a_disagreement_gives_no_value(ssf, table, monkeypatch):
    check = table.method["check"]
    assert (
        check["passed"] is True and check["refused"] == 0 and 0 <= check["largest_relative_error_estimate"] <= TOLERANCE
    )
    assert table.method["steps"] == [1e-3, 5e-4, 2.5e-4]
    monkeypatch.setattr(sensitivity_module, "TOLERANCE", 0.0)
    found = sensitivities(ssf, solar_angles=THETA_80, damping_ratios=0.002, cant_angle=0.0, parameters=["truss.length"])
    row = found.row("truss.length")
    assert all(value is None for value in row.derivatives.values()) and "step study disagrees" in row.reason
    assert found.method["check"]["refused"] == len(OUTPUTS) and found.method["check"]["passed"] is False


def test_the_check_is_relative_as_the_rule_it_applies(table):
    # The estimate is relative to max(1, |value|): a large elasticity may carry a larger absolute error.
    worst = max(
        sensitivity_module.relative_error(error, row.derivatives[name])
        for row in table.rows
        for name, error in row.errors.items()
        if error is not None and row.derivatives[name] is not None
    )
    assert table.method["check"]["largest_relative_error_estimate"] == worst


def test_next_to_buckling_the_entries_the_steps_cannot_resolve_have_no_value(ssf):
    # P = 11,400 N is 99 % of the load at which this array buckles (11,517 N, stated preload): its
    # first frequency ~ (P_cr - P)^(1/2) varies faster than the steps resolve. Those entries get no
    # value, with the reason; the rest of the table is given (the report needs it).
    near = ssf.replace(**{"truss.axial_load": 11400.0})
    found = sensitivities(near, solar_angles=THETA_80, damping_ratios=0.0002)
    refused = [row for row in found.rows if None in row.derivatives.values()]
    assert refused and all("step study disagrees" in row.reason for row in refused)
    assert found.row("damping_ratio").derivatives["flutter_margin"] == pytest.approx(1.0, abs=1e-8)  # Eq. 37
    assert found.method["check"]["refused"] >= len(refused)


def test_rows_are_sorted_by_influence_on_the_margin(table):
    margins = [abs(row.derivatives["flutter_margin"]) for row in table.rows]
    assert margins == sorted(margins, reverse=True)
    assert table.rows[0].parameter == "truss.length"


def test_result_protocol_and_tornado(table, tmp_path):
    data = table.to_dict()
    assert {"conditions", "method", "sensitivities", "case", "thermovib_version", "base_outputs"} <= set(data)
    for entry in data["sensitivities"]:
        elasticities = {f"d_ln_{name}" for name in OUTPUTS}
        assert {"parameter", "unit", "value", *elasticities} <= set(entry)
        assert set(entry["error_estimates"]) == elasticities
        # No key of an elasticity reads as a quantity with a unit (a frequency in Hz, rad/s).
        assert not {"flexural_hz", "torsional_hz", "omega0", "flutter_margin"} & set(entry)
    angle = next(entry for entry in data["sensitivities"] if entry["parameter"] == "solar_angle")
    assert angle["unit"] == "deg" and angle["value"] == pytest.approx(80.0)
    assert data["base_outputs"]["flexural_hz"] == pytest.approx(0.1152, abs=5e-5)  # Fig. 7a
    assert len(table.to_table()) == len(table.rows)
    plot = table.plot()
    assert len(plot.ax.patches) == 15
    assert plot.save(tmp_path / "tornado.svg").stat().st_size > 0


def test_report_section(ssf):
    section = sensitivity_step(ssf, {"flutter": {"smallest_margin": {"solar_angle_deg": 80.0, "damping_ratio": 2e-4}}})
    assert section.key == "sensitivity"
    assert "d ln(output)" in section.html and "truss.length" in section.html
    assert section.results["sensitivities"][0]["parameter"] == "truss.length"
    assert section.results["critical_truss_length"]["critical_value"] > ssf.truss.length
    assert [figure.name for figure in section.figures] == ["sensitivity_tornado"]


def test_report_section_next_to_buckling(ssf):
    # The report's step ran into a ConvergenceError here and the whole report exited 1.
    near = ssf.replace(**{"truss.axial_load": 11400.0})
    section = sensitivity_step(near, {"flutter": {"smallest_margin": {"solar_angle_deg": 80.0, "damping_ratio": 2e-4}}})
    assert "the step study refused" in section.html and "step study disagrees" in section.html
    # The critical length is searched only up to where the array buckles, and the page says so
    # (it said "between 0.1 and 10 times the case value").
    assert "No critical truss length between 0.1 and 1.0" in section.html
    assert "the range searched (invalid beyond truss.length = " in section.html and "buckles" in section.html
