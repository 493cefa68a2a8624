"""The optional [environment] table of a case file (config.Environment, environment.environments)."""

import math
import tomllib
from pathlib import Path

import pytest

from thermovib.cases import case_from_mapping, case_to_toml, load_case
from thermovib.environment.environments import BUILT_IN_SETS, environment_set, stated_orbit
from thermovib.errors import InputError

EXAMPLE = Path(__file__).parents[2] / "examples" / "iss-tle.toml"


def _case(environment: str) -> dict:
    data = tomllib.loads(case_to_toml(load_case("ssf")))
    data["environment"] = tomllib.loads(environment)
    return data


def test_existing_case_files_stay_valid_and_unchanged(ssf):
    assert ssf.environment is None
    assert "environment" not in ssf.to_dict()
    assert environment_set(ssf).name == "nominal" and environment_set(ssf).solar_flux == ssf.sun.flux
    orbit = stated_orbit(ssf)
    assert (orbit.altitude, orbit.beta_angle, orbit.how) == (4e5, 0.0, "default")


def test_every_built_in_set_states_its_source():
    assert set(BUILT_IN_SETS) == {"nominal", "hot", "cold"}
    assert all(item.source for item in BUILT_IN_SETS.values())
    assert BUILT_IN_SETS["hot"].solar_flux > BUILT_IN_SETS["cold"].solar_flux


def test_example_case_round_trips_and_resolves_its_tle():
    array = load_case(EXAMPLE)
    assert case_from_mapping(tomllib.loads(case_to_toml(array)), "again") == array
    orbit = stated_orbit(array)
    assert orbit.how == "tle" and "25544" in orbit.statement.source
    assert -60 < math.degrees(orbit.beta_angle) < -40


def test_elements_and_a_named_set():
    text = """
set = "mine"
[orbit]
altitude = 5.0e5
inclination_deg = 51.6
ascending_node_deg = 30.0
date = "2026-06-21"
[sets.mine]
albedo = 0.28
earth_infrared_flux = 240.0
solar_flux = 1361.0
source = "test"
"""
    array = case_from_mapping(_case(text), "elements.toml")
    assert environment_set(array).solar_flux == 1361.0
    assert stated_orbit(array).how == "elements" and stated_orbit(array).altitude == 5e5
    assert case_from_mapping(tomllib.loads(case_to_toml(array)), "again") == array


@pytest.mark.parametrize("date", ["2026-06-21", "2026-06-21T00:00:00Z", "2026-06-21T00:00:00"])
def test_a_toml_date_is_a_date(date):
    # TOML's own dates (unquoted) mean the same as the quoted ISO 8601 text; a local date-time is UTC.
    text = "[orbit]\ninclination_deg = 51.6\nascending_node_deg = 30.0\ndate = {}\n"
    native = case_from_mapping(_case(text.format(date)), "native.toml")
    quoted = case_from_mapping(_case(text.format(f'"{date}"')), "quoted.toml")
    assert stated_orbit(native).beta_angle == stated_orbit(quoted).beta_angle


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("colour = 1", "environment.colour: unknown key"),
        ("[orbit]\nbeta_angle_deg = 10.0\ntle = ['a', 'b']", "give one of"),
        ("[orbit]\ninclination_deg = 51.6", "needs ascending_node_deg and date"),
        ("[sets.hot]\nalbedo = 1.5\nearth_infrared_flux = 200.0", "environment.sets.hot.albedo = 1.5"),
        ("[sets.hot]\nalbedo = 0.3", "environment.sets.hot.earth_infrared_flux: missing key"),
        ("[orbit]\nheight = 4e5", "environment.orbit.height: unknown key"),
        (
            "[orbit]\ninclination_deg = 51.6\nascending_node_deg = 30.0\ndate = 20260621",
            "date = 20260621: must be a date",
        ),
        (
            "[orbit]\ninclination_deg = 51.6\nascending_node_deg = 30.0\ndate = 03:06:00",
            "date = 03:06:00: must be a date",
        ),
    ],
)
def test_bad_environment_tables(text, fragment):
    with pytest.raises(InputError, match=fragment.replace(".", r"\.").replace("(", r"\(")):
        case_from_mapping(_case(text), "bad.toml")


def test_unknown_selected_set():
    array = case_from_mapping(_case('set = "warm"'), "warm.toml")
    with pytest.raises(InputError, match="no such set"):
        environment_set(array)


def _steps_on(array, *keys):
    from thermovib.report.model import ReportOptions
    from thermovib.report.steps import STEPS

    context = {"options": ReportOptions(quick=True), "report_name": "orbit"}
    for key, _title, step in STEPS:
        if key in keys:
            section = step(array, context)
            context[key] = section.results
    return context


def test_report_uses_the_case_orbit_and_its_sunrise_temperature():
    from thermovib.environment.orbit import sunrise_temperature

    array = case_from_mapping(_case("[orbit]\naltitude = 6.0e5\nbeta_angle_deg = 40.0"), "orbit.toml")
    context = _steps_on(array, "environment", "response", "eclipse_exit")
    environment = context["environment"]
    assert environment["altitude_m"] == 6e5 and environment["beta_angle_deg"] == pytest.approx(40.0)
    start = sunrise_temperature(array)
    assert environment["front_end_of_eclipse_temperature_k"] == start
    assert context["response"]["radiation"]["initial_temperature_k"] == start
    assert context["eclipse_exit"]["sunrise_temperature_k"] == start


def test_report_on_an_orbit_without_night_says_where_the_response_starts():
    from thermovib.environment.orbit import default_orbit, sunrise_temperature
    from thermovib.report.steps import STEPS

    array = case_from_mapping(_case("[orbit]\nbeta_angle_deg = 85.0"), "no-night.toml")
    context = _steps_on(array, "environment")
    assert math.isnan(context["environment"]["front_end_of_eclipse_temperature_k"])
    response = {key: step for key, _title, step in STEPS}["response"](array, context)
    assert response.results["radiation"]["initial_temperature_k"] == sunrise_temperature(array, default_orbit())
    assert "has no night" in response.html


def test_the_inputs_section_lists_an_environment_that_differs_from_the_preset():
    array = case_from_mapping(_case('set = "hot"\n[orbit]\nbeta_angle_deg = 80.0'), "orbit.toml")
    inputs = _steps_on(array, "inputs")["inputs"]
    changed = {row["field"]: (row["preset"], row["case"]) for row in inputs["differences_from_preset"]}
    # Compared as the analyses use them: the preset's orbit is the default 400 km at beta = 0 (not
    # "-"), and the hot set's values are listed with it.
    assert changed == {
        "environment.orbit (given as)": ("default", "beta angle"),
        "environment.orbit.beta_angle_deg": (0.0, 80.0),
        "environment.set": ("nominal", "hot"),
        "environment.set.albedo": (0.3, 0.35),
        "environment.set.earth_infrared_flux": (237.0, 260.0),
        "environment.set.solar_flux": (1390.0, 1414.0),
    }
    assert _steps_on(load_case("ssf"), "inputs")["inputs"]["differences_from_preset"] == []


def test_a_case_restating_the_built_in_values_differs_in_nothing_else():
    # The ISS example states the nominal set in its own words, with the built-in values: only its
    # orbit (from a TLE) differs from the preset's. The page listed the set's values as changes.
    inputs = _steps_on(load_case(str(EXAMPLE)), "inputs")["inputs"]
    fields = {row["field"] for row in inputs["differences_from_preset"]}
    assert fields == {
        "environment.orbit (given as)",
        "environment.orbit.altitude_m",
        "environment.orbit.beta_angle_deg",
    }


def test_the_paper_comparison_names_the_settings_that_switch_it_off():
    from thermovib.report.model import ReportOptions
    from thermovib.report.steps import comparison_step

    section = comparison_step(load_case("ssf"), {"options": ReportOptions(quick=True, response_duration_s=600.0)})
    assert section.results["applicable"] is False
    assert "differ from the paper's (response_duration_s, quick; see results.json" in section.results["reason"]
