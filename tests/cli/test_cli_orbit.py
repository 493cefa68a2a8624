"""``thermovib orbit``: JSON output and bad input."""

import json
from pathlib import Path

import pytest

import thermovib
from thermovib.cli import main


def test_orbit_json(capsys):
    assert main(["orbit", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["minimum_temperature_k"] <= data["sunrise_temperature_k"] < data["maximum_temperature_k"]
    assert 0.38 < data["eclipse_fraction"] < 0.40
    assert data["case"]["name"] == "ssf"


def test_orbit_bad_altitude(capsys):
    assert main(["orbit", "--altitude-km", "-3"]) == 2
    err = capsys.readouterr().err
    # The option and unit the user typed, and the limit that holds (not "> 0": 100 km).
    assert err.startswith("thermovib: error: --altitude-km = -3 km: must be at least 100 km") and err.count("\n") == 1


def test_orbit_without_eclipse_says_so(capsys):
    """At beta 80 deg a 400 km orbit never enters the Earth's shadow: no "nan K" in the text."""
    assert main(["orbit", "--beta-deg", "80"]) == 0
    out = capsys.readouterr().out
    assert "no eclipse at this beta angle" in out and "nan" not in out


def test_orbit_reports_umbra_and_penumbra(capsys):
    assert main(["orbit", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert 35.5 < data["umbra_duration_s"] / 60 < 36.5 and 7.5 < data["penumbra_duration_s"] < 9.0
    low, high = data["view_factor_range"]
    assert 1.0 < low < high < 2.0  # four faces, orientation-dependent
    assert main(["orbit"]) == 0
    out = capsys.readouterr().out
    assert "umbra" in out and "penumbra" in out


def test_orbit_altitude_limit_is_refused_at_once(capsys):
    """Beyond the Hill sphere: refused in the user's unit, no long computation."""
    assert main(["orbit", "--altitude-km", "1e9"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("thermovib: error: --altitude-km = 1e+09 km: must be at most 1.49363e+06 km")


def test_orbit_negative_altitude_names_the_option(capsys):
    assert main(["orbit", "--altitude-km", "-100"]) == 2
    assert capsys.readouterr().err.startswith("thermovib: error: --altitude-km = -100 km: must be at least 100 km")


def test_unknown_environment_set(capsys):
    assert main(["orbit", "--environment", "warm"]) == 2
    assert "--environment = 'warm': must be one of nominal, hot, cold" in capsys.readouterr().err


def test_one_sunrise_temperature_for_every_command(capsys):
    assert main(["orbit", "--json"]) == 0
    orbit = json.loads(capsys.readouterr().out)["sunrise_temperature_k"]
    assert main(["respond", "--model", "radiation", "--duration", "20", "--json"]) == 0
    respond = json.loads(capsys.readouterr().out)["initial_temperature_k"]
    assert main(["eclipse-exit", "--json"]) == 0
    exit_ = json.loads(capsys.readouterr().out)["sunrise_temperature_k"]
    assert orbit == pytest.approx(respond, rel=1e-12) and orbit == pytest.approx(exit_, rel=1e-12)
    # ... and the Python API, called as a user would without an initial temperature
    array = thermovib.load_case("ssf")
    api = thermovib.thermal_response(
        array, solar_angle=0.0, damping_ratio=0.002, duration=20.0, model="radiation"
    ).initial_temperature
    assert api == pytest.approx(orbit, rel=1e-12)


def test_eclipse_exit_done_when(capsys, tmp_path):
    csv = tmp_path / "exit.csv"
    assert main(["eclipse-exit", "--altitude-km", "400", "--beta-deg", "0", "--json", "--csv", str(csv)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert 7.5 < data["penumbra_duration_s"] < 9.0
    assert 0 < data["amplitude_ratio"] < 1 and data["sunrise_temperature_k"] > 200
    assert csv.read_text().splitlines()[0].startswith("time_s")


def test_eclipse_exit_without_sunrise(capsys):
    assert main(["eclipse-exit", "--beta-deg", "80"]) == 2
    assert "--beta-deg = 80: no eclipse" in capsys.readouterr().err


def test_tle_example_case_runs(capsys):
    case = Path(__file__).parents[2] / "examples" / "iss-tle.toml"
    assert main(["orbit", "--case", str(case), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["case"]["environment"]["orbit"]["tle"][0].startswith("1 25544U")
    assert -60 < data["beta_angle_deg"] < -40 and 390e3 < data["altitude_m"] < 440e3


def test_orbit_and_eclipse_exit_write_csv_and_plot(capsys, tmp_path):
    assert main(["orbit", "--csv", str(tmp_path / "o.csv"), "--plot", str(tmp_path / "o.png")]) == 0
    assert (tmp_path / "o.png").stat().st_size > 0
    assert "visible_fraction" in (tmp_path / "o.csv").read_text().splitlines()[0]
    assert main(["eclipse-exit", "--plot", str(tmp_path / "e.svg")]) == 0
    assert (tmp_path / "e.svg").stat().st_size > 0


def _case_with_environment(tmp_path, orbit: str, selected: str = "nominal") -> str:
    path = tmp_path / "orbit-case.toml"
    path.write_text(
        thermovib.case_to_toml(thermovib.load_case("ssf"))
        + f'\n[environment]\nset = "{selected}"\n\n[environment.orbit]\n{orbit}\n',
        encoding="utf-8",
    )
    return str(path)


@pytest.mark.parametrize(
    ("orbit", "selected", "fragment"),
    [
        ("beta_angle_deg = 95.0", "nominal", "environment.orbit.beta_angle_deg = 95 deg: must be in (-90, 90) deg"),
        ("altitude = 0.0", "nominal", "environment.orbit.altitude = 0 m: must be at least 100 km"),
        # 400 km written as 400: the file is in m, and no orbit lasts below 100 km.
        ("altitude = 400.0", "nominal", "environment.orbit.altitude = 400 m: must be at least 100 km = 100000 m"),
        ("beta_angle_deg = 10.0", "warm", "environment = 'warm': no such set"),
        # The altitude of a TLE (mean motion 0.004 rev/day) is the TLE's, not a key of the file.
        (
            'tle = ["1 25544U 98067A   19343.69339541  .00001764  00000-0  38792-4 0  9991", '
            '"2 25544  51.6439 211.2001 0007417  17.6667  85.6398  0.00400000202488"]',
            "nominal",
            "environment.orbit.tle: gives orbit.altitude = 1.67614e+09 m: must be at most",
        ),
    ],
)
def test_a_bad_environment_in_the_case_is_refused_at_load_by_every_command(tmp_path, capsys, orbit, selected, fragment):
    case = _case_with_environment(tmp_path, orbit, selected)
    report = tmp_path / "report"
    for command in (["modes"], ["orbit"], ["report", "--quick", "--out", str(report)]):
        assert main([*command, "--case", case]) == 2
        captured = capsys.readouterr()
        assert captured.err.startswith(f"thermovib: error: {case}: [environment]: {fragment}"), captured.err
        assert captured.err.count("\n") == 1 and captured.out == ""
    assert not report.exists()


def test_an_error_in_a_value_from_the_case_names_no_option_the_user_did_not_give(tmp_path, capsys):
    case = _case_with_environment(tmp_path, "beta_angle_deg = 80.0")
    assert main(["eclipse-exit", "--case", case]) == 2
    err = capsys.readouterr().err
    assert "no eclipse at beta = 80 deg" in err and "--beta-deg" not in err
    assert main(["respond", "--model", "radiation", "--case", case, "--duration", "10"]) == 2
    err = capsys.readouterr().err
    assert "no sunrise temperature" in err and "--initial-temperature-k" not in err and "None" not in err
    assert main(["eclipse-exit", "--case", case, "--beta-deg=80"]) == 2  # given: named as typed
    assert "--beta-deg = 80: no eclipse" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["respond", "--duration", "100"], ["orbit"], ["eclipse-exit"]])
@pytest.mark.parametrize("bad", ["folder", "under a file"])
def test_a_figure_that_cannot_be_written_leaves_no_csv(command, bad, tmp_path, capsys):
    # --csv and --plot are written both or neither: the CSV was left behind when the figure failed.
    if bad == "folder":
        plot = tmp_path / "p.png"
        plot.mkdir()
    else:
        (tmp_path / "file").write_text("")
        plot = tmp_path / "file" / "p.png"
    csv = tmp_path / "e.csv"
    code = main([*command, "--csv", str(csv), "--plot", str(plot)])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("thermovib: error: ") and len(err.splitlines()) == 1
    assert not csv.exists() and sorted(path.name for path in tmp_path.iterdir()) == sorted(
        ["p.png"] if bad == "folder" else ["file"]
    )
