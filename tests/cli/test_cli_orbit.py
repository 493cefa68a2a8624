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
