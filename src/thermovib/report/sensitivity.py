"""The report's sensitivity section: what moves the frequencies and the flutter margin, and how far to flutter."""

from __future__ import annotations

import math
from typing import Any

from thermovib.config import SolarArray
from thermovib.design.conditions import OUTPUTS
from thermovib.design.critical import critical_value
from thermovib.design.sensitivity import sensitivities
from thermovib.report.html import escape, number, table
from thermovib.report.model import Figure, Section

DEFAULT_SOLAR_ANGLE_DEG = 80.0
DEFAULT_DAMPING_RATIO = 0.0002
"""The Fig. 12 point with the smallest margin, used when the flutter step has not run."""

HEADERS = ("flexural f1", "torsional f1", "omega0", "kappa", "eta", "flutter margin")
"""Column headers of the elasticities, in :data:`thermovib.design.conditions.OUTPUTS` order."""


def _cell(value: Any) -> str:
    return "-" if value is None else number(0.0 if abs(value) < 5e-13 else value, 4)


def sensitivity_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """Log-sensitivities of the frequencies and flutter groups, a tornado plot and the critical truss length.

    Taken at the Fig. 12 point with the smallest margin (from the flutter step), gamma = 0 as in Fig. 12.
    """
    smallest = context.get("flutter", {}).get("smallest_margin", {})
    angle_deg = float(smallest.get("solar_angle_deg", DEFAULT_SOLAR_ANGLE_DEG))
    damping = float(smallest.get("damping_ratio", DEFAULT_DAMPING_RATIO))
    conditions: dict[str, Any] = {"solar_angles": math.radians(angle_deg), "damping_ratios": damping, "cant_angle": 0.0}
    result = sensitivities(array, **conditions)
    length = critical_value(array, "truss.length", **conditions)
    data = result.to_dict()
    for key in ("case", "thermovib_version"):
        data.pop(key, None)
    critical = length.to_dict()
    data["critical_truss_length"] = {
        key: critical[key] for key in ("critical_value", "bracket", "ratio_to_base", "margin_at_base", "reason")
    }
    rows = [
        [
            escape(row.parameter),
            number(row.shown_value, 5),
            escape(row.unit),
            *(_cell(row.derivatives[o]) for o in OUTPUTS),
        ]
        for row in result.rows
    ]
    check = result.method["check"]
    refused = ""
    if check["refused"]:
        reasons = "; ".join(
            escape(f"{row.parameter}: {row.reason}") for row in result.rows if None in row.derivatives.values()
        )
        refused = f", except {check['refused']} entries the step study refused, shown as - ({reasons})"
    if length.critical_value is None:
        low, high = (value / array.truss.length for value in length.searched_range)
        cuts = "; ".join(cut for cut in (length.cut_below, length.cut_above) if cut)
        distance = (
            f"No critical truss length between {number(low, 3)} and {number(high, 3)} times the case value, the "
            f"range searched{f' ({escape(cuts)})' if cuts else ''}: {escape(length.reason)}."
        )
    else:
        distance = (
            f"At this point the array flutters (margin 1) at a truss length of {number(length.critical_value, 6)} m, "
            f"{number(length.ratio_to_base, 4)} times the case's {number(array.truss.length, 5)} m (certified bracket, "
            "<code>thermovib critical truss.length</code>)."
        )
    body = (
        f"<p>Logarithmic derivatives d ln(output) / d ln(parameter) (the % change of the output per % change of the "
        f"parameter) at &theta;<sub>s</sub> = {number(angle_deg, 3)} deg, &zeta; = {number(damping, 3)}, &gamma; = 0 "
        f"(the Fig. 12 point with the smallest margin), preload {escape(array.preload)}. Method: central differences "
        f"in ln(parameter) at steps {', '.join(f'{h:g}' for h in result.method['steps'])} with Richardson "
        f"extrapolation; the two extrapolations agree to {number(check['largest_relative_error_estimate'], 2)} relative to "
        f"max(1, |value|) (tolerance {number(check['tolerance'], 2)}){refused}. Sorted by the influence on the "
        f"flutter margin. {distance}</p>"
        + table(["parameter", "value", "unit", *HEADERS], rows, numeric={1, 3, 4, 5, 6, 7, 8})
    )
    figure = Figure(
        "sensitivity_tornado",
        "Sensitivity of the flutter margin",
        "d ln(eta_cr/eta) / d ln(parameter) of the most influential parameters; CSV: every elasticity.",
        result.plot,
        result.to_table(),
    )
    return Section("sensitivity", "Sensitivities and the distance to flutter (beyond the paper)", data, [figure], body)
