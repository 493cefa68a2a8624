"""``thermovib frf`` and ``thermovib cross-shadow``: JSON output and bad input."""

import json
import os
import subprocess
import sys

import pytest

from thermovib.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(autouse=True)
def in_empty_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    yield
    assert os.listdir(tmp_path) == []  # nothing written to disk


def test_frf_json(capsys):
    code, out, err = run(capsys, "frf", "--json", "--points", "41", "--from", "0.1", "--to", "0.25")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["damping_ratio"] == 0.001
    assert {"frequency_hz", "tip_amplification"} <= set(data["points"][0])
    assert [round(peak["frequency_hz"], 3) for peak in data["peaks"]] == [0.114, 0.224]
    assert data["case"]["name"] == "ssf"


def test_frf_text(capsys):
    code, out, _ = run(capsys, "frf", "--points", "21", "--damping", "0.01")
    assert code == 0 and "damping ratio 0.01" in out and "peak [Hz]" in out


@pytest.mark.parametrize("rotation", ["total", "elastic"])
def test_cross_shadow_json(capsys, rotation):
    code, out, err = run(capsys, "cross-shadow", "--json", "--rotation", rotation)
    assert code == 0 and err == ""
    data = json.loads(out)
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
        "initial_temperature_k",
        "max_temperature_drop_k",
        "frames",
        "conclusion",
        "thermal_moment_n_m",
    ):
        assert key in data
    assert data["rotation"] == rotation
    assert len(data["frames"]) == 20
    assert data["can_drive_vibrations"] is False


def test_cross_shadow_text(capsys):
    code, out, _ = run(capsys, "cross-shadow", "--theta0-deg", "4", "--frequency-ratio", "0.97")
    assert code == 0 and "cross-member shadowing" in out and "shadowed x/L" in out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["frf", "--damping", "0"], "--damping = 0: must be in (0, 1)"),
        (["frf", "--damping", "1"], "--damping = 1: must be in (0, 1)"),
        (["frf", "--damping", "-0.1"], "--damping = -0.1: must be in (0, 1)"),
        (["frf", "--from", "-0.1"], "--from = -0.1 Hz: must be > 0"),
        (["frf", "--from", "0.3", "--to", "0.2"], "--to = 0.2 Hz: must be > --from = 0.3 Hz"),
        (["cross-shadow", "--theta0-deg", "0"], "--theta0-deg = 0: must be > 0"),
        (["cross-shadow", "--theta0-deg", "-5"], "--theta0-deg = -5: must be > 0"),
        (["cross-shadow", "--damping", "0"], "--damping = 0: must be in (0, 1)"),
        (["cross-shadow", "--damping", "1.5"], "--damping = 1.5: must be in (0, 1)"),
        (["cross-shadow", "--frequency-ratio", "0"], "--frequency-ratio = 0: must be > 0"),
        (["cross-shadow", "--frequency-ratio", "-0.95"], "--frequency-ratio = -0.95: must be > 0"),
        (["cross-shadow", "--tolerance-deg", "0"], "--tolerance-deg = 0: must be > 0 and < the cant angle 10 deg"),
        (["cross-shadow", "--tolerance-deg", "-1"], "--tolerance-deg = -1: must be > 0 and < the cant angle 10 deg"),
        (["cross-shadow", "--tolerance-deg", "10"], "--tolerance-deg = 10: must be > 0 and < the cant angle 10 deg"),
        (["cross-shadow", "--tolerance-deg", "12"], "--tolerance-deg = 12: must be > 0 and < the cant angle 10 deg"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err == f"thermovib: error: {message}\n"


@pytest.mark.parametrize(
    "argv",
    [
        ["cross-shadow", "--rotation", "relative"],
        ["cross-shadow", "--theta0-deg", "five"],
        ["cross-shadow", "--damping", "nan"],
        ["frf", "--to", "inf"],
    ],
)
def test_malformed_options_are_one_line_exit_2(capsys, argv):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    captured = capsys.readouterr()
    assert exit_info.value.code == 2 and captured.out == ""
    assert captured.err.startswith("thermovib: error:") and captured.err.count("\n") == 1


def test_console_script_reports_bad_input_without_traceback():
    process = subprocess.run(
        [sys.executable, "-c", "from thermovib.cli import run; run()", "cross-shadow", "--damping", "2"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert process.returncode == 2
    assert process.stderr == "thermovib: error: --damping = 2: must be in (0, 1)\n"
    assert "Traceback" not in process.stderr and process.stdout == ""


def test_cross_shadow_where_no_section_reaches_the_band_says_so(capsys, tmp_path_factory):
    # At a 45 deg cant the 17.8 deg swing never reaches the band: no shadow, so no segment
    # temperature (it printed "largest drop -0 K ... persisted for 0 periods" and a worst section at the tip).
    code, out, _ = run(capsys, "case", "show", "ssf")
    case = tmp_path_factory.mktemp("cant") / "c45.toml"
    case.write_text(out.replace("cant_angle_deg = 10.0", "cant_angle_deg = 45.0"))
    code, out, _ = run(capsys, "cross-shadow", "--case", str(case), "--json")
    data = json.loads(out)
    assert code == 0 and data["shadowed"] is False
    assert data["conclusion"].startswith("no section is ever shadowed: the largest rotation amplitude")
    assert "45 +- 0.5 deg" in data["conclusion"]
    assert data["largest_rotation_amplitude_deg"] == pytest.approx(17.84, abs=0.01)
    assert "max_temperature_drop_k" not in data and "worst_section_x_over_l" not in data
    code, out, _ = run(capsys, "cross-shadow", "--case", str(case))
    assert code == 0 and "largest drop" not in out and "no section is ever shadowed" in out


def test_frf_without_a_peak_says_so(capsys):
    # At zeta = 0.9 no mode peaks: the table was printed with its header only.
    code, out, _ = run(capsys, "frf", "--damping", "0.9", "--points", "41")
    assert code == 0 and out.rstrip().endswith(
        "no resonance peak in this band: at this damping the tip response has no local maximum"
    )
    code, out, _ = run(capsys, "frf", "--damping", "0.9", "--points", "41", "--json")
    assert json.loads(out)["peaks"] == []
