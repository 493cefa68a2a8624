"""CLI ``thermovib critical`` and ``thermovib sensitivity``: answers, files, bad input (exit 2), uncertified (exit 1)."""

import json
import math

import pytest

from thermovib import case_to_toml, load_case
from thermovib.cli import main
from thermovib.design import sensitivity as sensitivity_module

DONE_WHEN = ["critical", "truss.length", "--damping", "0.002", "--theta-s-deg", "80", "--cant-deg", "0"]
"""The command of issue 11's "done when"."""


def run(args, capsys):
    try:
        code = main(args)
    except SystemExit as exit_:  # argparse usage errors
        code = exit_.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_one_line_error(code, out, err, fragment):
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("thermovib: error:") and fragment in lines[0], err
    assert "Traceback" not in err


def _case_file(tmp_path, **changes):
    array = load_case("ssf").replace(**changes)
    path = tmp_path / "variant.toml"
    path.write_text(case_to_toml(array))
    return path


def test_done_when_critical_truss_length_is_certified(capsys):
    code, out, _ = run([*DONE_WHEN, "--json"], capsys)
    assert code == 0
    data = json.loads(out)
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
    low, high = data["bracket"]
    assert low <= data["critical_value"] <= high and (high - low) / high < 1e-6
    assert (data["bracket_margins"][0] < 1) != (data["bracket_margins"][1] < 1)
    assert data["certified"] is True
    assert data["base_value"] == 32.92
    assert data["ratio_to_base"] == pytest.approx(data["critical_value"] / 32.92)
    assert data["conditions"]["solar_angle_deg"] == [pytest.approx(80.0)]
    assert data["conditions"]["damping_ratio"] == [0.002] and data["conditions"]["cant_angle_deg"] == 0.0
    assert "buckles" in data["range"]["cut_above"]


def test_critical_text_and_plot(tmp_path, capsys):
    figure = tmp_path / "critical.png"
    code, out, _ = run([*DONE_WHEN, "--plot", str(figure)], capsys)
    assert code == 0
    assert out.startswith("critical truss.length = ") and "certified:" in out and "cut above:" in out
    assert figure.stat().st_size > 0


def test_critical_defaults_are_those_of_flutter(capsys):
    code, out, _ = run(["critical", "truss.length", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["conditions"]["solar_angle_deg"] == [pytest.approx(v) for v in (5, 10, 20, 30, 40, 50, 60, 70, 80)]
    assert data["conditions"]["damping_ratio"] == [0.02, 0.002, 0.0002]
    assert data["conditions"]["cant_angle_deg"] is None  # each design's own, as flutter
    # The first Fig. 12 point to flutter is (80 deg, 0.0002): the smallest margin of the map.
    code, out, _ = run(["critical", "truss.length", "--theta-s-deg", "80", "--damping", "0.0002", "--json"], capsys)
    assert json.loads(out)["critical_value"] == pytest.approx(data["critical_value"], rel=1e-7)


def test_worst_solar_angle(capsys):
    code, out, _ = run([*DONE_WHEN[:4], "--theta-s-deg", "worst", "--cant-deg", "0", "--json"], capsys)
    assert code == 0
    worst = json.loads(out)
    assert worst["conditions"]["solar_angle_deg"] == "worst"
    _, out, _ = run([*DONE_WHEN, "--json"], capsys)
    assert worst["critical_value"] < json.loads(out)["critical_value"]


def test_buckling_and_equilibrium_preload(tmp_path, capsys):
    path = _case_file(tmp_path, preload="equilibrium")
    code, out, _ = run(["critical", "truss.length", "--criterion", "buckling", "--case", str(path), "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    array = load_case(str(path))
    expected = math.pi * math.sqrt(array.truss.flexural_stiffness / array.blanket.total_tension)  # Eq. 14
    assert data["bracket"][0] <= expected <= data["bracket"][1]
    assert data["preload"] == "equilibrium" and data["conditions"]["used"] is False
    code, out, err = run(["critical", "truss.axial_load", "--criterion", "buckling", "--case", str(path)], capsys)
    assert_one_line_error(code, out, err, "equilibrium")


def test_no_crossing_is_an_answer(capsys):
    code, out, _ = run(["critical", "damping_ratio", "--theta-s-deg", "80", "--damping", "0.002", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["critical_value"] is None and data["bracket"] is None and "no crossing" in data["reason"]
    code, out, _ = run(["critical", "damping_ratio", "--theta-s-deg", "80", "--damping", "0.002"], capsys)
    assert code == 0 and out.startswith("no critical damping_ratio")


def test_angle_parameter_in_degrees(tmp_path, capsys):
    path = _case_file(tmp_path, **{"truss.length": 221.3})
    args = [
        "critical",
        "solar_angle_deg",
        "--case",
        str(path),
        "--theta-s-deg",
        "80",
        "--damping",
        "0.002",
        "--cant-deg",
        "0",
    ]
    code, out, _ = run([*args, "--range", "1", "89", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["parameter"] == "solar_angle" and data["unit"] == "deg"
    assert 1 < data["critical_value"] < 89 and data["base_value"] == pytest.approx(80.0)


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["critical", "truss.colour"], "PARAM = 'truss.colour'"),
        (["critical", "truss.length", "--range", "50", "10"], "--range = 50 10: must have LO < HI"),
        (["critical", "truss.length", "--range", "50"], "--range"),
        (["critical", "truss.length", "--theta-s-deg", "hot"], "--theta-s-deg = 'hot'"),
        (["critical", "truss.length", "--theta-s-deg", "95"], "--theta-s-deg = 95"),
        (["critical", "truss.length", "--damping", "1.5"], "--damping = 1.5"),
        (["critical", "truss.length", "--cant-deg", "95"], "--cant-deg = 95"),
        (["critical", "truss.length", "--criterion", "melting"], "--criterion"),
        (
            ["critical", "truss.cant_angle", "--cant-deg", "0"],
            "default range (0.1 to 10 times the case value) is empty",
        ),
        (["critical", "truss.length", "--range", "300", "400"], "starts at an invalid design"),
        (["sensitivity", "--damping", "0"], "--damping = 0"),
        (["sensitivity", "--theta-s-deg", "worst,5"], "--theta-s-deg"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, fragment, capsys):
    code, out, err = run(args, capsys)
    assert_one_line_error(code, out, err, fragment)


def test_bad_plot_file_writes_nothing(tmp_path, capsys):
    target = tmp_path / "margin.txt"
    code, out, err = run([*DONE_WHEN, "--plot", str(target)], capsys)
    assert_one_line_error(code, out, err, "--plot")
    assert not target.exists()


def test_sensitivity_json_and_tornado(tmp_path, capsys):
    figure = tmp_path / "tornado.png"
    code, out, _ = run(
        ["sensitivity", "--theta-s-deg", "80", "--damping", "0.002", "--json", "--plot", str(figure)], capsys
    )
    assert code == 0 and figure.stat().st_size > 0
    data = json.loads(out)
    assert data["method"]["check"]["passed"] is True
    assert "Richardson" in data["method"]["name"]
    elasticities = ["d_ln_flexural_hz", "d_ln_torsional_hz", "d_ln_omega0", "d_ln_kappa", "d_ln_eta"]
    keys = {"parameter", "unit", "value", *elasticities, "d_ln_flutter_margin"}
    assert all(keys <= set(entry) for entry in data["sensitivities"])
    by_name = {entry["parameter"]: entry for entry in data["sensitivities"]}
    assert by_name["damping_ratio"]["d_ln_flutter_margin"] == pytest.approx(1.0, abs=1e-8)  # Eq. 37
    margins = [
        abs(entry["d_ln_flutter_margin"]) for entry in data["sensitivities"] if entry["d_ln_flutter_margin"] is not None
    ]
    assert margins == sorted(margins, reverse=True)


def test_sensitivity_text_table(capsys):
    code, out, _ = run(["sensitivity"], capsys)
    assert code == 0
    lines = out.splitlines()
    assert "zeta = 0.0002" in lines[0] and "theta_s = 80 deg" in lines[0]  # the most severe Fig. 12 point
    assert "check passed" in lines[1]
    assert lines[4].split()[0] == "truss.length"


def test_sensitivity_entries_that_cannot_be_certified_have_no_value(monkeypatch, capsys):
    # Every entry refused: the table says so, entry by entry, and gives no number (JSON null).
    monkeypatch.setattr(sensitivity_module, "TOLERANCE", 0.0)
    code, out, _ = run(["sensitivity", "--json"], capsys)
    data = json.loads(out)
    assert code == 0 and data["method"]["check"]["passed"] is False and data["method"]["check"]["refused"] > 0
    length = next(entry for entry in data["sensitivities"] if entry["parameter"] == "truss.length")
    assert length["d_ln_flexural_hz"] is None and "step study disagrees" in length["reason"]
    code, out, _ = run(["sensitivity"], capsys)
    assert code == 0 and "check refused" in out and "notes:" in out


@pytest.mark.parametrize(
    "parameter, conditions, line, searched",
    [
        (
            "damping_ratio",
            ["--theta-s-deg", "80", "--damping", "0.02,0.002"],
            "theta_s = 80 deg, zeta = searched (listed 0.02,0.002)",
            "damping_ratio",
        ),
        (
            "solar_angle_deg",
            ["--theta-s-deg", "40,80", "--damping", "0.002"],
            "theta_s = searched (listed 40,80 deg), zeta = 0.002",
            "solar_angle",
        ),
    ],
)
def test_critical_of_a_condition_does_not_list_it_as_a_condition(parameter, conditions, line, searched, capsys):
    # The searched damping (or angle) replaces the listed values; those only give the case value.
    code, out, _ = run(["critical", parameter, *conditions], capsys)
    assert code == 0 and f"conditions: {line}, gamma = the case's; each design at its own" in out
    code, out, _ = run(["critical", parameter, *conditions, "--json"], capsys)
    data = json.loads(out)["conditions"]
    assert data["searched"] == searched and "only give the case value" in data["rule"]
    code, out, _ = run(["critical", "truss.length", "--json"], capsys)
    assert json.loads(out)["conditions"]["searched"] is None


def test_critical_prints_a_critical_value_whose_case_value_is_zero(tmp_path, capsys):
    # --cant-deg 0 makes the base value of the searched cant angle 0: no ratio to print.
    case = _case_file(tmp_path, **{"truss.length": 200.0})
    args = ["critical", "truss.cant_angle_deg", "--case", str(case), "--cant-deg", "0", "--range", "0", "89"]
    code, out, err = run(args, capsys)
    assert code == 0, err
    code, data, _ = run([*args, "--json"], capsys)
    data = json.loads(data)
    assert data["base_value"] == 0.0 and data["ratio_to_base"] is None and data["critical_value"] > 0
    assert f"= {data['critical_value']:.8g} deg (the case value is 0 deg)" in out


def test_critical_and_sensitivity_take_the_cases_cant_angle_by_default_as_flutter_does(tmp_path, capsys):
    case = str(_case_file(tmp_path, **{"truss.cant_angle": math.radians(40.0)}))
    conditions = ["--theta-s-deg", "80", "--damping", "0.0005"]
    lengths = {}
    for cant in ([], ["--cant-deg", "40"], ["--cant-deg", "0"]):
        code, out, err = run(["critical", "truss.length", "--case", case, *conditions, *cant, "--json"], capsys)
        assert code == 0, err
        lengths[tuple(cant)] = json.loads(out)["critical_value"]
    assert lengths[()] == lengths[("--cant-deg", "40")] != lengths[("--cant-deg", "0")]
    code, out, err = run(["sensitivity", "--case", case, *conditions, "--json"], capsys)
    assert code == 0, err
    assert json.loads(out)["conditions"]["cant_angle_deg"] is None  # the case's 40 deg, not 0
    code, out, err = run(["sensitivity", "--case", case, *conditions], capsys)
    assert code == 0, err
    assert next(line for line in out.splitlines() if "truss.cant_angle" in line).split()[1] == "40"


def test_the_worst_solar_angle_is_written_as_such_not_in_degrees(capsys):
    code, out, err = run(["critical", "truss.length", "--theta-s-deg", "worst", "--damping", "0.0005"], capsys)
    assert code == 0, err
    assert "theta_s = worst (the most severe in (0, 90) deg)," in out and "worst deg" not in out


def test_condition_angles_are_written_back_as_given(capsys):
    # They came back as 29.999999999999996 and 59.99999999999999 (math.degrees of the radians).
    code, out, _ = run(["critical", "solar_angle_deg", "--json"], capsys)
    assert code == 0 and json.loads(out)["conditions"]["solar_angle_deg"] == [
        5.0,
        10.0,
        20.0,
        30.0,
        40.0,
        50.0,
        60.0,
        70.0,
        80.0,
    ]
    code, out, _ = run(["sensitivity", "--theta-s-deg", "60", "--cant-deg", "60", "--json"], capsys)
    data = json.loads(out)
    assert data["conditions"]["cant_angle_deg"] == 60.0 and data["conditions"]["solar_angle_deg"] == [60.0]
    rows = {row["parameter"]: row for row in data["sensitivities"]}
    assert rows["solar_angle"]["value"] == 60.0 and rows["truss.cant_angle"]["value"] == 60.0


@pytest.mark.parametrize("command", [["sensitivity"], ["critical", "truss.length"]])
def test_the_omega0_of_a_stated_preload_off_the_pull_is_warned_of(tmp_path, capsys, command):
    # As flutter does: with P = 11,300 N against a pull of 667 N, omega_0 of Eq. (31b) as printed
    # is +534 % off, and every elasticity of kappa, eta and the margin (every margin) rests on it.
    path = _case_file(tmp_path, **{"truss.axial_load": 11_300.0})
    code, _, err = run([*command, "--case", str(path), "--theta-s-deg", "80", "--damping", "0.002"], capsys)
    assert code == 0
    assert "the single-mode omega_0" in err and "+534.0 %" in err and "stated preload" in err
    assert "--blanket-force" not in err  # these commands have no such option
    _, _, err = run([*command, "--theta-s-deg", "80", "--damping", "0.002"], capsys)
    assert "omega_0" not in err  # the preset's P is its pull rounded


def test_critical_warns_when_its_answer_rests_on_a_preload_off_the_pull(tmp_path, capsys):
    path = _case_file(tmp_path, **{"truss.length": 120.0})
    command = ["critical", "blanket.width", "--case", str(path), "--theta-s-deg", "80", "--damping", "0.0002"]
    code, out, err = run(command, capsys)
    assert code == 0 and out.startswith("critical blanket.width")
    assert "at the critical blanket.width the single-mode omega_0 (Eq. 31a) is -61.4 % off" in err
    assert "It comes from the stated preload" in err


def test_flutter_with_the_pull_in_the_blanket_term(tmp_path, capsys):
    path = _case_file(tmp_path, **{"truss.axial_load": 11_300.0})
    command = ["flutter", "--case", str(path), "--theta-s-deg", "80", "--damping", "0.0002"]
    code, out, err = run([*command, "--json"], capsys)
    assert code == 0 and json.loads(out)["all_stable"] and "--blanket-force pull" in err
    code, out, err = run([*command, "--blanket-force", "pull", "--json"], capsys)
    data = json.loads(out)
    assert code == 0 and not data["all_stable"] and data["blanket_force"] == "pull"
    assert "single-mode omega_0" not in err  # omega_0 is the exact frequency


def test_respond_records_the_blanket_force_it_used(tmp_path, capsys):
    path = _case_file(tmp_path, **{"truss.axial_load": 11_300.0})
    code, out, err = run(
        ["respond", "--case", str(path), "--duration", "60", "--blanket-force", "pull", "--json"], capsys
    )
    data = json.loads(out)
    assert code == 0 and data["blanket_force"] == "pull" and "single-mode omega_0" not in err
    assert data["omega0_rad_s"] == pytest.approx(2 * math.pi * 0.0302301, rel=1e-6)  # the exact f_1 of this array
