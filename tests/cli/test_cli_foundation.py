"""CLI of the foundation commands: case, shadow, modes; error paths exit 2 with one line."""

import json
import os
import subprocess
import sys
import tomllib

import pytest

from thermovib.cli import main


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_case_show_round_trips(tmp_path, capsys):
    code, out, _ = run(["case", "show", "ssf"], capsys)
    assert code == 0
    data = tomllib.loads(out)
    assert data["truss"]["length"] == 32.92
    assert data["sun"]["radius"] == 6.957e8
    path = tmp_path / "mine.toml"
    path.write_text(out)
    code, out_again, _ = run(["case", "show", str(path)], capsys)
    assert code == 0 and out_again == out


ANGLES_DEG = (3.0, 6.0, 12.0, 15.0, 24.0, 29.0, 30.0, 48.0, 57.0, 60.0, 0.1, -7.3)
"""Angles whose degrees do not survive math.degrees(math.radians(x)) (60 gives 59.99999999999999), and some others."""


@pytest.mark.parametrize("angle", ANGLES_DEG)
def test_angles_are_written_back_as_given(angle, tmp_path, capsys):
    # The case a result records is the file the engineer wrote: 60.0 deg, not 59.99999999999999.
    code, out, _ = run(["case", "show", "ssf"], capsys)
    text = out.replace("cant_angle_deg = 10.0", f"cant_angle_deg = {angle!r}")
    path = tmp_path / "angle.toml"
    path.write_text(text)
    code, shown, _ = run(["case", "show", str(path)], capsys)
    assert code == 0 and f"cant_angle_deg = {angle!r} " in shown
    code, out, _ = run(["flutter", "--case", str(path), "--json"], capsys)
    data = json.loads(out)
    assert data["case"]["truss"]["cant_angle_deg"] == angle and data["cant_angle_deg"] == angle


def test_modes_json_keys_and_figs_7_to_9(capsys):
    code, out, _ = run(["modes", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert set(data) >= {"modes", "euler_buckling_load_n", "thermovib_version", "case"}
    families = [m["family"] for m in data["modes"]]
    assert families.count("flexural") == families.count("torsional") == families.count("blanket") == 3
    frequencies = [m["frequency_hz"] for m in data["modes"]]
    assert frequencies == sorted(frequencies)
    for mode in data["modes"]:
        assert set(mode) >= {"family", "index", "frequency_hz", "period_s"}
        if mode["family"] == "blanket":
            assert {"m", "n"} <= set(mode)
    by_family = {(m["family"], m["index"]): m["frequency_hz"] for m in data["modes"]}
    # Figs. 7a and 8a to the printed digit.
    assert round(by_family[("flexural", 1)], 3) == 0.115
    assert round(by_family[("torsional", 1)], 3) == 0.114
    assert data["euler_buckling_load_n"] == pytest.approx(43905.3, rel=1e-5)


def test_modes_below(capsys):
    code, out, _ = run(["modes", "--below", "0.3", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert all(m["frequency_hz"] < 0.3 for m in data["modes"])
    assert {m["family"] for m in data["modes"]} == {"flexural", "torsional", "blanket"}


def test_modes_text_table(capsys):
    code, out, _ = run(["modes", "--count", "2"], capsys)
    assert code == 0
    assert "flexural" in out and "torsional" in out and "Euler buckling load" in out


def test_shadow_json(capsys):
    code, out, _ = run(["shadow", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert 0.115 <= data["shadow_factor"] < 0.125
    assert {"y_over_d", "shad"} == set(data["profile"][0])


def _case_with(tmp_path, edit):
    from thermovib import case_to_toml, load_case

    text = edit(case_to_toml(load_case("ssf")))
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "edit, fragment",
    [
        (lambda t: t.replace("tension_x = 75.92", "tension_x = -75.92"), "blanket.tension_x = -75.92 N/m: must be > 0"),
        (lambda t: t.replace("[spreader_bar]", "[spreader_bar]\ncolour = 3.0"), "spreader_bar.colour: unknown key"),
        (lambda t: t.replace("length = 32.92", "lenght = 32.92"), "truss.lenght: unknown key; did you mean 'length'?"),
        (lambda t: t.replace("axial_load = 667.2", "axial_load = 5e4"), "below the Euler buckling load"),
        (lambda t: t.replace("emissivity = 0.8", "emissivity = 1.2"), "longeron.emissivity = 1.2: must be in (0, 1]"),
        (lambda t: t.replace("mass = 76.35", 'mass = "heavy"'), "spreader_bar.mass = 'heavy': must be a number"),
        (lambda t: t.replace("width = 4.394", ""), "blanket.width: missing key"),
        (lambda t: t.replace("[truss]", "[truss"), "malformed TOML"),
        # A key given twice: the message quotes the line (tomllib's names no key).
        (
            lambda t: t.replace("length = 32.92", "length = 32.92\nlength = 5.0", 1),
            "malformed TOML: Cannot overwrite a value (at line 23, column 13): `length = 5.0`",
        ),
        (lambda t: t.replace("radius = 695700000.0", "radius = 2e11"), "sun.radius = 2e+11 m: must be < sun.distance"),
        (lambda t: t.replace("length = 32.92", "length = nan"), "truss.length = nan: must be finite"),
        (lambda t: t.replace("cant_angle_deg = 10.0", "cant_angle_deg = 95.0"), "truss.cant_angle = 95 deg"),
        # P below the Euler load but far above the blankets' pull 2 b F_x: the cantilevered truss
        # buckles statically (beyond pi^2 EI / 4 L^2 = 10 976 N with almost no blanket restoring force).
        (
            lambda t: t.replace("tension_x = 75.92", "tension_x = 1.0").replace(
                "axial_load = 667.2", "axial_load = 12000.0"
            ),
            "truss.axial_load = 12000 N: the truss buckles statically against the blankets' pull 2 b F_x = 8.788 N",
        ),
    ],
)
def test_bad_case_file_one_line_exit_2(tmp_path, capsys, edit, fragment):
    path = _case_with(tmp_path, edit)
    before = set(os.listdir(tmp_path))
    code, out, err = run(["modes", "--case", str(path)], capsys)
    assert code == 2
    assert out == ""
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert set(os.listdir(tmp_path)) == before


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["modes", "--count", "0"], "--count = 0: must be an integer in [1, 100000]"),
        (["modes", "--below", "-1"], "--below = -1 Hz: must be a finite frequency > 0 Hz"),
        (["modes", "--count", "x"], "invalid int value"),
        (["modes", "--case", "nonexistent"], "no such preset or file"),
        (["modes", "--case", "/"], "case = '/': is a folder; give a case file (.toml) or a preset (ssf)"),
        (["shadow", "--angle-deg", "90"], "--angle-deg = 90: must be in (-90, 90) deg"),
        (["modes", "--count", "2", "--below", "1"], "not allowed with argument"),
    ],
)
def test_bad_options_one_line_exit_2(capsys, args, fragment):
    code, err = None, None
    try:
        code, _, err = run(args, capsys)
    except SystemExit as exit_:  # argparse usage errors exit through SystemExit
        code = exit_.code
        captured = capsys.readouterr()
        err = captured.err
    assert code == 2
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_installed_command_exit_code(tmp_path):
    # The console script, as a user runs it: bad input gives exit code 2 and no traceback.
    path = _case_with(tmp_path, lambda t: t.replace("tension_x = 75.92", "tension_x = -1.0"))
    result = subprocess.run(
        [sys.executable, "-m", "thermovib", "modes", "--case", str(path)], capture_output=True, text=True
    )
    assert result.returncode == 2
    assert result.stdout == "" and result.stderr.startswith("thermovib: error: ") and "Traceback" not in result.stderr


@pytest.mark.parametrize("command", [["respond", "--csv"], ["flutter", "--plot"], ["report", "--quiet", "--out"]])
def test_unwritable_output_one_line_exit_2(tmp_path, capsys, command):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder\n")
    before = set(os.listdir(tmp_path))
    suffix = {"--csv": "x.csv", "--plot": "x.png", "--out": "report"}[command[-1]]
    code, out, err = run([*command, str(blocker / suffix)], capsys)
    assert code == 2
    assert out == ""
    assert err.startswith("thermovib: error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert set(os.listdir(tmp_path)) == before


def test_preset_names_are_case_insensitive(capsys):
    code, out, err = run(["modes", "--case", "SSF", "--count", "1", "--json"], capsys)
    assert code == 0, err
    assert json.loads(out)["case"]["name"] == "ssf"


def test_usage_errors_name_the_command_once(capsys):
    with pytest.raises(SystemExit) as exit_:  # argparse usage errors exit through SystemExit
        main(["modes", "--count", "x"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err == "thermovib: error: modes: argument --count: invalid int value: 'x'\n"


def test_an_unwritable_path_is_named_with_its_control_characters_escaped(tmp_path, capsys):
    """A path the user typed reaches the terminal escaped, on one line, even from the OSError handler."""
    blocker = tmp_path / "no\x1b[2Jsuch"
    blocker.write_text("a file, so no folder can be made here")
    target = blocker / "out.csv"
    code, _, err = run(["respond", "--duration", "10", "--csv", str(target)], capsys)
    assert code == 2 and err.count("\n") == 1 and err.startswith("thermovib: error: ")
    assert "\x1b" not in err and "no" in err and "such" in err


def test_modes_says_where_a_stated_preload_buckles_the_array_beside_the_euler_load(capsys):
    code, out, _ = run(["modes", "--count", "1"], capsys)
    assert code == 0
    euler, governing = out.strip().splitlines()[-2:]
    assert euler.startswith("Euler buckling load P_cr = 43905.3 N (Eq. 14)")
    code, data, _ = run(["modes", "--count", "1", "--json"], capsys)
    data = json.loads(data)
    assert data["buckling_load_n"] < data["euler_buckling_load_n"]  # SSF's stated P at its pull
    assert governing.startswith(f"the array buckles at P = {data['buckling_load_n']:.6g} N")
    assert governing.endswith(f"P is {100 * data['buckling_load_ratio']:.3f} % of it")


def _ssf_text() -> str:
    from thermovib import case_to_toml, load_case

    return case_to_toml(load_case("ssf"))


@pytest.mark.parametrize(
    ("args", "text", "expected"),
    [
        (["respond", "--duration", "1e7"], None, "--duration = 1e+07 s: gives 36870606 samples, more than 2000000"),
        (["respond", "--duration", "10", "--csv", "{tmp}"], None, "--csv = '{tmp}': is a folder; give a file name"),
        (
            ["modes", "--case", "{case}"],
            lambda text: text.replace("axial_load = 667.2", 'axial_load = "Equilibrium"'),
            "truss.axial_load = 'Equilibrium': must be a number or \"equilibrium\" (P = 2 b F_x)",
        ),
        (
            ["modes", "--case", "{case}"],
            lambda text: text + "\n[environment.orbit]\nfoo = 1\n",
            "thermovib: error: {case}: environment.orbit.foo: unknown key",  # the file named once
        ),
    ],
)
def test_messages_name_what_the_user_wrote(tmp_path, capsys, args, text, expected):
    case = tmp_path / "case.toml"
    if text is not None:
        case.write_text(text(_ssf_text()), encoding="utf-8")
    filled = [item.format(tmp=tmp_path, case=case) for item in args]
    code, out, err = run(filled, capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert expected.format(tmp=tmp_path, case=case) in err


def test_an_empty_item_of_a_list_option_is_refused(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["flutter", "--theta-s-deg", "10,,20"])
    assert exit_.value.code == 2
    assert "--theta-s-deg = '10,,20': must be comma-separated numbers" in capsys.readouterr().err
