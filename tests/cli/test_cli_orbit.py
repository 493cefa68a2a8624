"""``thermovib orbit``: JSON output and bad input."""

import json

from thermovib.cli import main


def test_orbit_json(capsys):
    assert main(["orbit", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["minimum_temperature_k"] <= data["end_of_eclipse_temperature_k"] < data["maximum_temperature_k"]
    assert 0.38 < data["eclipse_fraction"] < 0.40
    assert data["case"]["name"] == "ssf"


def test_orbit_bad_altitude(capsys):
    assert main(["orbit", "--altitude-km", "-3"]) == 2
    err = capsys.readouterr().err
    assert err == "thermovib: error: --altitude-km = -3 km: must be > 0\n"  # the option and unit the user typed


def test_orbit_without_eclipse_says_so(capsys):
    """At beta 80 deg a 400 km orbit never enters the Earth's shadow: no "nan K" in the text."""
    assert main(["orbit", "--beta-deg", "80"]) == 0
    out = capsys.readouterr().out
    assert "no eclipse at this beta angle" in out and "nan" not in out
