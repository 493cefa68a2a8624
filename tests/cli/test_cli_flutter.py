"""CLI ``thermovib flutter`` and ``thermovib respond``: outputs, files, and bad input (exit 2)."""

import csv
import json
import math
import subprocess
import sys

import pytest

from thermovib.cli import main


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
    assert len(lines) == 1 and lines[0].startswith("thermovib: error:") and fragment in lines[0]
    assert "Traceback" not in err


def test_flutter_defaults_reproduce_fig12(capsys):
    code, out, _ = run(["flutter", "--json", "--cant-deg", "0"], capsys)
    assert code == 0
    data = json.loads(out)
    assert {
        "stiffness_n_per_m",
        "mass_kg",
        "omega0_rad_s",
        "first_flexural_hz",
        "radiation_temperature_k",
        "thermal_time_constant_s",
        "kappa",
        "points",
        "case",
        "thermovib_version",
    } <= set(data)
    assert data["cant_angle_deg"] == 0.0
    pairs = [(p["solar_angle_deg"], p["damping_ratio"]) for p in data["points"]]
    expected = [(t, z) for t in (5, 10, 20, 30, 40, 50, 60, 70, 80) for z in (0.02, 0.002, 0.0002)]
    assert pairs == [pytest.approx(pair, rel=1e-14) for pair in expected]  # via radians and back
    for point in data["points"]:
        assert {"solar_angle_deg", "damping_ratio", "eta", "eta_critical", "margin", "stable", "roots"} <= set(point)
        assert point["stable"] is True and point["margin"] > 1
        assert len(point["roots"]) == 3 and all(len(pair) == 2 for pair in point["roots"])
    assert data["all_stable"] is True
    assert data["first_flexural_hz"] == pytest.approx(data["omega0_rad_s"] / (2 * math.pi), rel=1e-4)


def test_flutter_cant_angle_default_is_the_cases_as_in_the_api(capsys, ssf):
    from thermovib.parallel_member.stability import stability_map

    code, out, _ = run(["flutter", "--json", "--theta-s-deg", "40", "--damping", "0.002"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["cant_angle_deg"] == pytest.approx(math.degrees(ssf.truss.cant_angle), rel=1e-15)
    api = stability_map(ssf, solar_angles=[math.radians(40)], damping_ratios=[0.002])
    assert data["points"][0]["eta"] == api.points[0].eta


def test_flutter_text_and_options(capsys):
    code, out, _ = run(["flutter", "--theta-s-deg=-10,0,45", "--damping", "0.01", "--cant-deg", "10"], capsys)
    assert code == 0
    assert "all points stable" in out and "inf" in out
    text = out
    code, out, _ = run(["flutter", "--theta-s-deg=-10,45", "--damping", "0.01", "--cant-deg", "10", "--json"], capsys)
    data = json.loads(out)
    negative, positive = data["points"]
    assert negative["margin"] is None and negative["stable"] is True and negative["eta"] < 0
    # Stable against flutter, but its real root is positive: marked, and the footnote gives that root.
    assert negative["divergent"] and not positive["divergent"]
    rows = text.splitlines()[4:7]  # after the K, SHAD, header and rule lines: theta_s = -10, 0, 45
    assert [row.split()[5] for row in rows] == ["stable*", "stable", "stable"], text
    assert f"positive (up to {negative['thermal_root_per_s']:.3g} 1/s)" in text
    code, out, _ = run(["flutter", "--theta-s-deg", "45", "--damping", "0.01", "--cant-deg", "0", "--json"], capsys)
    aligned = json.loads(out)["points"][0]
    assert positive["eta"] == pytest.approx(aligned["eta"] * math.cos(math.radians(10)), rel=1e-12)


def test_flutter_plot_file(tmp_path, capsys):
    path = tmp_path / "fig12.png"
    code, _, _ = run(["flutter", "--plot", str(path)], capsys)
    assert code == 0 and path.stat().st_size > 1000
    assert [p.name for p in tmp_path.iterdir()] == ["fig12.png"]


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--damping", "0"], "--damping = 0: must be in (0, 1)"),
        (["--damping", "1"], "--damping = 1: must be in (0, 1)"),
        (["--damping", "0.1,1.5"], "--damping = 1.5"),
        (["--theta-s-deg", "90"], "--theta-s-deg = 90: must be in (-90, 90) deg"),
        (["--theta-s-deg=-95"], "--theta-s-deg = -95"),
        (["--cant-deg", "90"], "--cant-deg = 90"),
        (["--damping", "abc"], "--damping"),
        (["--theta-s-deg", "nan"], "--theta-s-deg"),
        (["--plot", "fig.gif"], "--plot"),
    ],
)
def test_flutter_bad_input(args, fragment, capsys):
    assert_one_line_error(*run(["flutter", *args], capsys), fragment)


def test_respond_default_runs_and_decays(capsys):
    code, out, _ = run(["respond", "--duration", "600", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["model"] == "linear" and data["solar_angle_deg"] == 80 and data["stable"] is True
    assert data["cant_angle_deg"] == pytest.approx(10.0)  # the case's, as thermal_response takes it
    assert data["fitted_rate_per_s"] < 0
    assert data["fitted_rate_per_s"] == pytest.approx(data["predicted_rate_per_s"], rel=1e-2)
    assert set(data["history"]) == {
        "time_s",
        "tip_displacement_m",
        "quasi_static_m",
        "vibratory_m",
        "temperature_difference_k",
    }
    code, out, _ = run(["respond", "--duration", "100"], capsys)
    assert code == 0 and "fitted rate" in out and "stable" in out


def test_respond_writes_csv(tmp_path, capsys):
    path = tmp_path / "history.csv"
    code, out, _ = run(["respond", "--duration", "120", "--model", "nonlinear", "--csv", str(path)], capsys)
    assert code == 0 and str(path) in out
    rows = list(csv.DictReader(path.open()))
    assert rows[0]["time_s"] == "0.0" and float(rows[-1]["time_s"]) == pytest.approx(120.0)
    assert [p.name for p in tmp_path.iterdir()] == ["history.csv"]  # no temporary left behind


def test_respond_radiation_with_initial_temperature(capsys):
    code, out, _ = run(
        [
            "respond",
            "--model",
            "radiation",
            "--duration",
            "60",
            "--initial-temperature-k",
            "200",
            "--theta-s-deg",
            "30",
            "--json",
        ],
        capsys,
    )
    assert code == 0
    data = json.loads(out)
    assert data["initial_temperature_k"] == 200.0 and data["final_temperature_difference_k"] > 0


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--duration", "0"], "--duration = 0 s: must be > 0"),
        (["--duration=-5"], "--duration = -5 s"),
        (["--damping", "1.5"], "--damping = 1.5: must be in (0, 1)"),
        (["--damping", "0"], "--damping = 0"),
        (["--theta-s-deg", "90"], "--theta-s-deg = 90"),
        (["--theta-s-deg=-90"], "--theta-s-deg = -90"),
        (["--initial-temperature-k", "200"], "--initial-temperature-k: only used with --model radiation"),
        (["--model", "radiation", "--initial-temperature-k", "0"], "--initial-temperature-k = 0"),
        (["--model", "quadratic"], "--model"),
        (["--rtol", "0.1"], "--rtol"),
    ],
)
def test_respond_bad_input_writes_nothing(tmp_path, args, fragment, capsys):
    path = tmp_path / "out.csv"
    assert_one_line_error(*run(["respond", *args, "--csv", str(path)], capsys), fragment)
    assert list(tmp_path.iterdir()) == []


def test_subprocess_error_has_no_traceback():
    process = subprocess.run(
        [sys.executable, "-m", "thermovib", "respond", "--damping", "2"], capture_output=True, text=True
    )
    assert process.returncode == 2
    assert process.stderr.strip() == "thermovib: error: --damping = 2: must be in (0, 1)"


def test_preload_off_equilibrium_is_warned_about(tmp_path, capsys):
    """F_x lowered to 60 N/m with P kept at 667.2 N: P is 26.5 % above 2 b F_x, and the single-mode
    omega_0 drifts 11 % from the exact first flexural frequency; both are said on stderr (issue 10)."""
    from thermovib import case_to_toml, load_case

    path = tmp_path / "slack.toml"
    path.write_text(case_to_toml(load_case("ssf")).replace("tension_x = 75.92", "tension_x = 60.0"))
    assert main(["flutter", "--case", str(path), "--json"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and all(line.startswith("thermovib: warning: ") for line in err)
    assert "differs from the blankets' pull 2 b F_x = 527.28 N by +26.5 %" in err[0]
    assert "omega_0" in err[1] and "by +11.3 %" in err[1]
    path.write_text(path.read_text().replace("axial_load = 667.2", 'axial_load = "equilibrium"'))
    assert main(["flutter", "--case", str(path), "--json"]) == 0
    assert "thermovib: warning" not in capsys.readouterr().err


def test_ssf_gives_no_preload_warning(capsys):
    assert main(["respond", "--duration", "200", "--json"]) == 0
    assert capsys.readouterr().err == ""


def test_check_exits_3_only_when_a_point_flutters(tmp_path, capsys):
    assert main(["flutter", "--check", "--json"]) == 0  # SSF: every Fig. 12 point stable
    capsys.readouterr()
    from thermovib import case_to_toml, load_case

    path = tmp_path / "long.toml"  # the 240 m truss of issue 10: some points flutter
    path.write_text(case_to_toml(load_case("ssf")).replace("length = 32.92", "length = 240.0"))
    assert main(["flutter", "--case", str(path), "--check", "--json"]) == 3
    data = json.loads(capsys.readouterr().out)
    assert not data["all_stable"] and any(point["stable"] for point in data["points"])
    assert main(["flutter", "--case", str(path), "--json"]) == 0  # without --check the map is just reported


def test_a_point_without_an_oscillatory_root_prints(capsys):
    # zeta near 1: all three roots of Eq. 34 real, so no growth rate (NaN). The table shows it.
    assert main(["flutter", "--damping", "0.999999999", "--theta-s-deg", "80"]) == 0
    out = capsys.readouterr().out
    assert "stable" in out and "nan" in out
