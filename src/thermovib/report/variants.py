"""Which preset a case derives from, and the fields in which it differs from it.

A case file written by ``thermovib case show PRESET`` keeps the preset's name; a case whose name
is a preset's is compared with that preset. Any other case is compared with the preset it is
nearest to (fewest differing fields), if it shares at least half of that preset's fields.
"""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path
from typing import Any

from thermovib.cases import load_case, preset_names
from thermovib.config import SECTIONS, SolarArray, degrees
from thermovib.environment.environments import environment_set, stated_orbit


def _rows(array: SolarArray) -> dict[str, tuple[float, str]]:
    """Every field by dotted name: (value in output units, unit); angles in degrees."""
    out = {}
    for section in SECTIONS:
        obj = getattr(array, section)
        for spec in fields(obj):
            value, unit = getattr(obj, spec.name), spec.metadata["unit"]
            if unit == "rad":
                out[f"{section}.{spec.name}_deg"] = (degrees(value), "deg")
            else:
                out[f"{section}.{spec.name}"] = (value, unit)
    return out


def _environment_rows(array: SolarArray) -> dict[str, Any]:
    """The environment the analyses use, by dotted name: the orbit (how it is given, its altitude
    and beta angle) and the selected set's values, resolved (the default environment, 400 km,
    beta = 0 and the nominal set, where the case states none). Compared resolved, a case that
    restates a built-in set or the default orbit in its own words differs in nothing."""
    orbit, chosen = stated_orbit(array), environment_set(array)
    return {
        "environment.orbit (given as)": orbit.how,
        "environment.orbit.altitude_m": orbit.altitude,
        "environment.orbit.beta_angle_deg": degrees(orbit.beta_angle),
        "environment.set": chosen.name,
        "environment.set.albedo": chosen.albedo,
        "environment.set.earth_infrared_flux": chosen.earth_infrared_flux,
        "environment.set.solar_flux": chosen.solar_flux,
    }


def _change_percent(stated: Any, preset_value: Any) -> float | None:
    """100 (stated / preset - 1) for two numbers with a non-zero preset value, else None."""
    numbers = all(isinstance(item, (int, float)) and not isinstance(item, bool) for item in (stated, preset_value))
    return 100.0 * (stated / preset_value - 1.0) if numbers and preset_value != 0 else None


def _environment_unit(key: str) -> str:
    if key.endswith("_deg"):
        return "deg"
    if key.endswith("_m"):
        return "m"
    return "W/m^2" if key.endswith("_flux") else ""


def case_differences(array: SolarArray) -> dict[str, Any]:
    """``{"preset": name or None, "differences": [{"field", "unit", "preset", "case", "change_percent"}]}``."""
    ours = _rows(array)
    best: tuple[int, str, list[dict[str, Any]]] | None = None
    for name in preset_names():
        preset = load_case(name)
        theirs = _rows(preset)
        differences = []
        for key, (value, unit) in ours.items():
            reference = theirs[key][0]
            if value != reference:
                differences.append(
                    {
                        "field": key,
                        "unit": unit,
                        "preset": reference,
                        "case": value,
                        "change_percent": _change_percent(value, reference),
                    }
                )
        if preset.preload != array.preload:
            differences.append(
                {
                    "field": "truss.axial_load (rule)",
                    "unit": "",
                    "preset": preset.preload,
                    "case": array.preload,
                    "change_percent": None,
                }
            )
        ours_environment, theirs_environment = _environment_rows(array), _environment_rows(preset)
        for key in sorted(set(ours_environment) | set(theirs_environment)):
            stated, preset_value = ours_environment.get(key), theirs_environment.get(key)
            if stated != preset_value:
                differences.append(
                    {
                        "field": key,
                        "unit": _environment_unit(key),
                        "preset": preset_value,
                        "case": stated,
                        "change_percent": _change_percent(stated, preset_value),
                    }
                )
        rank = 0 if array.name.lower() == name else 1
        if rank == 0 or len(differences) <= len(ours) // 2:
            candidate = (rank * 1000 + len(differences), name, differences)
            if best is None or candidate[0] < best[0]:
                best = candidate
    if best is None:
        return {"preset": None, "differences": []}
    return {"preset": best[1], "differences": best[2]}


def report_name(array: SolarArray, source: str | None = None) -> str:
    """The report's name: the case's own, or for an edited copy of a preset the case file's name.

    ``source`` is what ``--case`` named (a preset or a file path).
    """
    derived = case_differences(array)
    is_file = source is not None and Path(source).suffix.lower() == ".toml"
    if derived["preset"] is not None and derived["differences"] and array.name.lower() == derived["preset"]:
        stem = Path(source).stem if is_file and source is not None else "custom"
        return f"{stem} (variant of {derived['preset']})"
    return array.name
