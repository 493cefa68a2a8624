"""The analysis steps of the report, in the order of the paper.

Each step takes the array and the results of the earlier steps and returns a
:class:`~thermovib.report.model.Section`: the numbers (which go to results.json under the step's
key), the figures with the data behind them, and the HTML body.
"""

from __future__ import annotations

import math
from dataclasses import fields
from functools import partial
from typing import Any

import numpy as np

from thermovib.cases import load_case
from thermovib.config import SolarArray, degrees
from thermovib.cross_member.segment import shadowed_segment_temperature
from thermovib.cross_member.tracking import cross_member_shadow_history, shadow_tracking
from thermovib.environment.orbit import case_orbit, default_orbit, orbit_temperature, sunrise_temperature
from thermovib.errors import InputError
from thermovib.geometry.shadow import member_shadow_factor, shadow_factor, shadow_family, shadow_profile
from thermovib.parallel_member.response import thermal_response
from thermovib.parallel_member.stability import stability_map
from thermovib.plotting import Margins, Plot, new_axes
from thermovib.plotting.shadow import plot_shadow_profiles
from thermovib.report.comparison import compare_with_paper
from thermovib.report.eclipse import eclipse_exit_step
from thermovib.report.fe import fe_step
from thermovib.report.html import differences_html, escape, inputs_html, number, table
from thermovib.report.model import Figure, ReportOptions, Section, Step, not_applicable, options_of
from thermovib.report.prose import (
    cross_member_conclusion,
    flutter_verdict,
    preload_warning,
    reduction_warning,
    response_verdict,
    unshadowed_reason,
)
from thermovib.report.sensitivity import sensitivity_step
from thermovib.report.variants import case_differences
from thermovib.results import Table
from thermovib.structure.forced import frequency_response
from thermovib.structure.modes import blanket_frequency_hz, blanket_modes, free_vibration


def inputs_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """The case's inputs, its differences from the preset it derives from, and its provenance."""
    derived = case_differences(array)
    warning = preload_warning(array)
    results: dict[str, Any] = {
        "name": array.name,
        "preload": array.preload,
        "derived_from_preset": derived["preset"],
        "differences_from_preset": derived["differences"],
    }
    body = differences_html(derived) + inputs_html(array)
    return Section("inputs", "Case inputs and provenance", results, html=body, warnings=[warning] if warning else [])


def shadow_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """SHAD across the rear longeron and its width average (Eqs. 2-4, Fig. 3)."""
    profile = shadow_profile(array, points=201)
    ratio = profile.spacing_ratio
    family = shadow_family(array, sorted({10.0, 20.0, 40.0, 100.0, round(ratio, 6)}), points=201)
    data = Table.of(
        [("y_over_d", "", "position across the shadowed member y_p/d")]
        + [(f"shad_D_over_d_{p.spacing_ratio:g}", "", f"SHAD for D/d = {p.spacing_ratio:g}") for p in family],
        [family[0].position_ratio] + [p.shadow_factor for p in family],
    )
    centre = float(shadow_factor(0.5, ratio, 0.0, sun=array.sun))
    canted = member_shadow_factor(array, cant_angle=array.truss.cant_angle)
    results = {
        "shadow_factor_at_case_cant_angle": canted,
        "spacing_ratio": ratio,
        "shad_at_member_centre": centre,
        "shadow_factor": profile.width_averaged,
        "flux_reduction_percent": 100.0 * (1.0 - profile.width_averaged),
        "family_shadow_factor": {f"{p.spacing_ratio:g}": p.width_averaged for p in family},
    }
    body = (
        f"<p>Rear longeron behind a front one with the sun in their plane (Eqs. 2-4, with the project's "
        f"reading of Eqs. 3-4, docs/paper-readings.md). D/d = {number(ratio, 4)}: SHAD at the member centre = {number(centre, 4)}, "
        f"width-averaged SHAD = {number(profile.width_averaged, 4)}, i.e. a "
        f"{number(results['flux_reduction_percent'], 3)} % reduction of the solar flux on the rear longeron.</p>"
    )
    figure = Figure(
        "fig03_shad",
        "Fig. 3: SHAD across a shadowed longeron",
        "Eq. 4 against y_p/d for several D/d at zero relative angle; the case's own D/d is included.",
        partial(plot_shadow_profiles, family),
        data,
    )
    return Section("shadow", "Self-shadowing factor SHAD (Eqs. 2-4, Fig. 3)", results, [figure], body)


def modes_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """Flexural, torsional and blanket modes and the buckling loads (Eqs. 14-20, Figs. 7-9)."""
    result = free_vibration(array, count=3)
    below = free_vibration(array, below_hz=0.3)
    data = result.to_dict()
    results = {
        "modes": data["modes"],
        "euler_buckling_load_n": data["euler_buckling_load_n"],
        "buckling_loads_n": data["buckling_loads_n"],
        "load_ratio": data["load_ratio"],
        "buckling_load_n": data["buckling_load_n"],
        "buckling_load_ratio": data["buckling_load_ratio"],
        "flexural_hz": result.flexural.frequencies_hz.tolist(),
        "torsional_hz": result.torsional.frequencies_hz.tolist(),
        "blanket_hz": result.blanket.frequencies_hz.tolist(),
        "count_below_0_3_hz": {
            "flexural": len(below.flexural),
            "torsional": len(below.torsional),
            "blanket_pairs": len(below.blanket),
            "blanket_with_multiplicity": int(sum(m.multiplicity for m in below.blanket)),
        },
        "blanket_modes_below_0_2_hz": [m.to_dict() for m in blanket_modes(array, below_hz=0.2)],
        "blanket_by_mn": {f"m1n{n}": float(blanket_frequency_hz(array, 1, n)) for n in range(4)},
    }
    # The nine modes of Figs. 7-9: three flexural, three torsional and the blanket modes nearest
    # Figs. 9a-c, (1, 0), (1, 2), (1, 3); "0.1 to 0.3 Hz" stated to one decimal is [0.05, 0.35).
    shown = [
        *result.flexural.frequencies_hz,
        *result.torsional.frequencies_hz,
        *(results["blanket_by_mn"][key] for key in ("m1n0", "m1n2", "m1n3")),
    ]
    results["shown_modes_in_stated_range"] = int(sum(0.05 <= f < 0.35 for f in shown))
    results["shown_modes_below_0_3_hz"] = int(sum(f < 0.3 for f in shown))
    rows = []
    for mode in result.sorted_modes():
        extra = (
            f"(m, n) = ({mode.axial_order}, {mode.transverse_order}), x{mode.multiplicity}"
            if mode.family == "blanket"
            else ""
        )
        rows.append(
            [
                escape(mode.family),
                str(mode.index),
                number(mode.frequency_hz, 5),
                number(1 / mode.frequency_hz, 5),
                escape(extra),
            ]
        )
    body = (
        table(["family", "index", "frequency [Hz]", "period [s]", "blanket mode"], rows, numeric={1, 2, 3})
        + f"<p>Euler buckling load P<sub>cr</sub> = {number(results['euler_buckling_load_n'], 6)} N (Eq. 14); "
        f"P = {number(array.truss.axial_load)} N is {number(100 * results['load_ratio'], 3)} % of it. "
        + (
            "The array buckles at that load (P = 2 b F_x grows with it). "
            if array.preload == "equilibrium"
            else f"With the stated preload at the blankets' pull the array buckles sooner, at P = "
            f"{number(results['buckling_load_n'], 6)} N (the static tip stiffness vanishes there): P is "
            f"{number(100 * results['buckling_load_ratio'], 3)} % of it. "
        )
        + f"Below 0.3 Hz: {results['count_below_0_3_hz']['flexural']} flexural, "
        f"{results['count_below_0_3_hz']['torsional']} torsional and "
        f"{results['count_below_0_3_hz']['blanket_with_multiplicity']} blanket modes "
        f"({results['count_below_0_3_hz']['blanket_pairs']} distinct (m, n)). Roots of Eqs. 16 and 18 are "
        "certified by an exact Wittrick-Williams eigenvalue count: no blanket-string pole is returned and no "
        "root is missed.</p>"
    )
    figures = []
    for family, number_, label in (("flexural", 7, result.flexural), ("torsional", 8, result.torsional)):
        figures.append(
            Figure(
                f"fig{number_:02d}_{family}_modes",
                f"Fig. {number_}: {family} modes",
                f"First three {family} modes (Eqs. {15 if family == 'flexural' else 17}), truss and "
                "blanket shapes along the array, each scaled to unit maximum.",
                label.plot,
                label.shape_table(),
            )
        )
    blanket = result.blanket
    figures.append(
        Figure(
            "fig09_blanket_modes",
            "Fig. 9: solar-blanket modes",
            "Lowest three membrane modes of Eq. 20 (y > 0 blanket; truss and spreader bar at rest).",
            blanket.plot,
            blanket.to_table(),
        )
    )
    return Section("modes", "Vibration modes and buckling (Eqs. 14-20, Figs. 7-9)", results, figures, body)


FIG10_DAMPING_RATIO = 0.001
"""Damping ratio of Fig. 10 and Fig. 11 (zeta = 0.1 %)."""


def frf_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """The frequency response to a torsional base excitation (Eqs. 21-23, Fig. 10)."""
    options = options_of(context)
    damping = options.excitation_damping_ratio
    response = frequency_response(array, damping_ratio=damping, points=101 if options.quick else 401)
    data = response.to_dict()
    results = {
        "damping_ratio": data["damping_ratio"],
        "modes_used": data["modes_used"],
        "series_change": data["series_change"],
        "peaks": data["peaks"],
    }
    rows = [
        [
            str(peak["mode_index"]),
            number(peak["natural_frequency_hz"], 6),
            number(peak["frequency_hz"], 6),
            number(peak["amplification"], 5),
            number(peak["max_amplification"], 5),
        ]
        for peak in data["peaks"]
    ]
    body = (
        f"<p>Steady-state response to the base rotation &theta;<sub>0</sub> sin &Omega;t (Eqs. 21-23) with the "
        f"quadrant-correct phase of Eq. 23c, &zeta; = {number(damping, 3)}, "
        f"{data['modes_used']} torsional modes: doubling the series' cut-off changed the response by at most "
        f"{number(data['series_change'], 2)} &theta;<sub>0</sub> (the test of convergence, not a bound of the "
        "truncation error: the series is not monotone). "
        "Each resonance peak is located by refinement, not read off the grid.</p>"
        + (
            table(
                ["mode", "natural frequency [Hz]", "peak frequency [Hz]", "tip theta_E/theta_0", "max over x"],
                rows,
                numeric={0, 1, 2, 3, 4},
            )
            if rows
            else f"<p>No resonance peak between {number(float(response.frequencies_hz[0]), 4)} and "
            f"{number(float(response.frequencies_hz[-1]), 4)} Hz: at &zeta; = {number(damping, 3)} the tip response "
            "has no local maximum in this band.</p>"
        )
    )
    figure = Figure(
        "fig10_frequency_response",
        "Fig. 10: frequency response to torsional base excitation",
        f"Elastic amplification theta_E/theta_0 at the tip and its maximum over x, zeta = {100 * damping:.3g} %.",
        response.plot,
        response.to_table(),
    )
    return Section("frf", "Forced torsional response (Eqs. 21-23, Fig. 10)", results, [figure], body)


FIG11_SETTINGS = {"amplitude_deg": 5.0, "frequency_ratio": 0.95, "damping_ratio": 0.001, "tolerance_deg": 0.5}
"""The cross-member shadowing scenario of Fig. 11: theta_0 = 5 deg, q_1 = 0.95 f_1, gamma +- 0.5 deg."""

CROSS_TITLE = "Cross-member shadowing (Eqs. 21-24, Fig. 11)"

_CROSS_KEYS = (
    "excitation_frequency_hz",
    "period_s",
    "tip_elastic_amplification",
    "modes_used",
    "max_shadowed_length_fraction",
    "peak_shadowed_length_fraction",
    "innermost_shadowed_x_over_l",
    "longest_section_shadow_s",
    "longest_section_shadow_x_over_l",
    "tip_shadow_s",
    "frames_with_shadow",
    "frame_span_periods",
)


def _cross_settings(context: dict[str, Any]) -> dict[str, Any]:
    options = options_of(context)
    return {
        "amplitude_deg": options.excitation_amplitude_deg,
        "frequency_ratio": options.excitation_frequency_ratio,
        "damping_ratio": options.excitation_damping_ratio,
        "tolerance_deg": options.tolerance_deg,
    }


def _plot_rotation_readings(readings: dict[str, Any]) -> Plot:
    """Fig. 11 for each rotation reading, side by side (drawn by the report's renderer process)."""
    plot = new_axes(None, columns=2, figsize=(11, 4.2), sharey=True, margins=Margins(column_gap=0.45))
    for ax, (rotation, history) in zip(plot.axes, readings.items()):
        history.plot(ax=ax)
        ax.set_title(f"{rotation} rotation", fontsize="small")
    return plot


def cross_shadow_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """Cross-member shadow tracking and the segment temperature (Fig. 11, Eq. 24), both readings.

    Not applicable, with the reason, when the cant angle is within the tolerance band (the
    longerons are then in line at rest: parallel-member shadowing, not an on-off shadow) or when
    no section's rotation ever reaches the band.
    """
    shown = _cross_settings(context)
    cant_deg = math.degrees(array.truss.cant_angle)
    if abs(cant_deg) <= shown["tolerance_deg"]:
        return not_applicable(
            "cross_shadow",
            CROSS_TITLE,
            f"the cant angle gamma = {cant_deg:.4g} deg is within the tolerance band epsilon = "
            f"{shown['tolerance_deg']:.4g} deg, so the rear longeron is in the front one's shadow already at rest: "
            "that is parallel-member shadowing (the thermal-flutter section), not the on-off shadow of an "
            "oscillation that Fig. 11 tracks",
            {"settings": shown, "cant_angle_deg": cant_deg, "shadowed": False},
        )
    settings: dict[str, Any] = {
        "amplitude": math.radians(shown["amplitude_deg"]),
        "frequency_ratio": shown["frequency_ratio"],
        "damping_ratio": shown["damping_ratio"],
        "tolerance_angle": math.radians(shown["tolerance_deg"]),
    }
    # One steady-state response (Eq. 23) serves both readings; only the tracking differs.
    first = cross_member_shadow_history(array, rotation="total", **settings)
    readings = {
        "total": first,
        "elastic": shadow_tracking(
            array,
            first.response,
            cant_angle=array.truss.cant_angle,
            tolerance_angle=settings["tolerance_angle"],
            rotation="elastic",
        ),
    }
    shadowed = {rotation: history.shadowed for rotation, history in readings.items()}
    results: dict[str, Any] = {"settings": shown, "cant_angle_deg": cant_deg, "shadowed": any(shadowed.values())}
    if not any(shadowed.values()):
        widest = max(readings.values(), key=lambda history: history.largest_rotation_amplitude)
        reason = unshadowed_reason(widest, shown["amplitude_deg"], shown["frequency_ratio"], shown["damping_ratio"])
        results["largest_rotation_amplitude_deg"] = math.degrees(widest.largest_rotation_amplitude)
        return not_applicable("cross_shadow", CROSS_TITLE, reason, results)
    thermal = {
        rotation: shadowed_segment_temperature(history) for rotation, history in readings.items() if shadowed[rotation]
    }
    for rotation, history in readings.items():
        data = history.to_dict()
        results[rotation] = {key: data[key] for key in _CROSS_KEYS}
        results[rotation]["shadowed"] = shadowed[rotation]
        results[rotation]["frames"] = data["frames"]
        if rotation in thermal:
            heat = thermal[rotation].to_dict()
            results[rotation]["thermal"] = {
                key: value for key, value in heat.items() if key not in ("case", "thermovib_version", "drop_profile")
            }
            results[rotation]["thermal"]["conclusion"] = cross_member_conclusion(thermal[rotation])
        else:
            results[rotation]["thermal"] = None
    decisive = "total" if shadowed["total"] else "elastic"
    results["conclusion"] = results[decisive]["thermal"]["conclusion"]
    if decisive != "total":
        results["conclusion"] += " (elastic reading; with the total rotation no section is shadowed)"
    total, elastic = results["total"], results["elastic"]

    def cell(values: dict[str, Any], key: str, scale: float, digits: int) -> str:
        value = values[key]
        return number(None if value is None else scale * value, digits)

    rows = []
    for label, key, scale, digits in (
        ("shadowed length at the peak of the motion [% L]", "peak_shadowed_length_fraction", 100, 3),
        ("largest shadowed length over the period [% L]", "max_shadowed_length_fraction", 100, 3),
        ("innermost shadowed section [x/L]", "innermost_shadowed_x_over_l", 1, 3),
        ("longest single shadow at any section [s]", "longest_section_shadow_s", 1, 3),
        ("  ... at section [x/L]", "longest_section_shadow_x_over_l", 1, 3),
        ("longest single shadow at the tip x = L [s]", "tip_shadow_s", 1, 3),
        ("span of T_q/20 frames showing a shadow [T_q]", "frame_span_periods", 1, 3),
    ):
        rows.append([escape(label), cell(total, key, scale, digits), cell(elastic, key, scale, digits)])
    for label, key, digits in (
        ("largest temperature drop, Eq. 24 [K]", "max_temperature_drop_k", 3),
        ("thermal moment of that drop, Eq. 28 [N m]", "thermal_moment_n_m", 3),
        ("ratio to the parallel-member thermal moment", "moment_ratio", 3),
    ):
        rows.append(
            [escape(label)]
            + [number(None if r["thermal"] is None else r["thermal"][key], digits) for r in (total, elastic)]
        )
    body = (
        f"<p>Base rotation &theta;<sub>0</sub> = {number(shown['amplitude_deg'], 3)} deg at "
        f"q<sub>1</sub> = {number(shown['frequency_ratio'], 3)} f<sub>1</sub> = "
        f"{number(total['excitation_frequency_hz'], 4)} Hz (T<sub>q</sub> = {number(total['period_s'], 4)} s), "
        f"&zeta; = {number(shown['damping_ratio'], 3)}; a section is shadowed while its rotation is within "
        f"&gamma; &plusmn; {number(shown['tolerance_deg'], 2)} deg (&gamma; = {number(cant_deg, 4)} deg). The paper "
        "does not say which rotation decides: <i>total</i> (the section in inertial space, physically right for a "
        "sun fixed in inertial space, the default) or <i>elastic</i> (relative to the base). Crossing times are "
        "exact (closed form per section), not sampled. A dash: that reading shadows no section.</p>"
        + table(["quantity", "total rotation", "elastic rotation"], rows, numeric={1, 2})
        + f'<p class="conclusion">{escape(results["conclusion"])}.</p>'
    )
    points = 51 if options_of(context).quick else 201
    tables = {rotation: history.shadow_table(points=points) for rotation, history in readings.items()}
    shadow_data = Table.of(
        [("rotation", "", "rotation reading"), *((c.name, c.unit, c.description) for c in tables["total"].columns)],
        [
            [rotation for rotation, data in tables.items() for _ in range(len(data))],
            *([value for data in tables.values() for value in data.data[index]] for index in range(3)),
        ],
    )
    fig11 = Figure(
        "fig11_cross_shadow",
        "Fig. 11: cross-member shadowing during torsional oscillation",
        "Shadowed region of the rear longeron in the (t/T_q, x/L) plane over one period, for the total and "
        "the elastic rotation reading.",
        partial(_plot_rotation_readings, readings),
        shadow_data,
    )
    segment = thermal[decisive]
    fig24 = Figure(
        "eq24_segment_temperature",
        "Eq. 24: temperature of the longest-shadowed segment",
        f"Isothermal shadowed segment from the unshadowed equilibrium T_0 over one period ({decisive} reading); "
        "CSV: temperature drop along the shadowed sections.",
        segment.plot,
        segment.to_table(),
    )
    return Section("cross_shadow", CROSS_TITLE, results, [fig11, fig24], body)


FIG12_SOLAR_ANGLES_DEG = ReportOptions().solar_angles_deg
"""Solar inclinations of the SSF points of Fig. 12 ("theta_s = 5 through 80 deg")."""

FIG12_DAMPING_RATIOS = ReportOptions().damping_ratios
"""Damping ratios of the Fig. 12 stability boundaries."""


def _point_rows(points: Any) -> list[list[str]]:
    rows = []
    for p in points:
        rate = p.growth_rate
        if not math.isfinite(rate):
            trend = "no oscillation"
        else:
            trend = "grows" if rate > 0 else "decays"
        rows.append(
            [
                number(math.degrees(p.solar_angle), 3),
                number(p.damping_ratio, 3),
                number(p.eta, 5),
                number(p.eta_critical, 5),
                number(p.margin, 4),
                number(rate if math.isfinite(rate) else None, 4),
                trend,
                "stable" if p.stable else "<b>flutter</b>",
            ]
        )
    return rows


def flutter_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """Thermal-flutter stability of the Fig. 12 points (Eqs. 30-37), at gamma = 0 and the case's cant angle."""
    options = options_of(context)
    angles = [math.radians(value) for value in options.solar_angles_deg]
    points = 21 if options.quick else 61
    fig12 = stability_map(
        array, solar_angles=angles, damping_ratios=options.damping_ratios, cant_angle=0.0, boundary_points=points
    )
    operating = stability_map(
        array,
        solar_angles=angles,
        damping_ratios=options.damping_ratios,
        cant_angle=array.truss.cant_angle,
        reduction=fig12.reduction,
        boundary_points=points,
    )
    data = fig12.to_dict()
    for key in ("case", "thermovib_version"):
        data.pop(key, None)
    smallest = min(fig12.points, key=lambda point: point.margin)
    operating_data = operating.to_dict()
    results = {
        **data,
        "settings": {
            "solar_angles_deg": list(options.solar_angles_deg),
            "damping_ratios": list(options.damping_ratios),
        },
        "smallest_margin": {
            "value": smallest.margin,
            "solar_angle_deg": degrees(smallest.solar_angle),
            "damping_ratio": smallest.damping_ratio,
        },
        "at_case_cant_angle": {
            "cant_angle_deg": degrees(array.truss.cant_angle),
            "all_stable": operating.all_stable,
            "minimum_margin": operating.minimum_margin,
            "points": operating_data["points"],
        },
        "verdict": flutter_verdict(fig12, operating),
    }
    reduction = fig12.reduction
    warning = reduction_warning(reduction)
    headers = ["theta_s [deg]", "zeta", "eta", "eta_cr", "margin eta_cr/eta", "Re s [1/s]", "vibration", "verdict"]
    numeric = {0, 1, 2, 3, 4, 5}
    body = (
        f"<p>Single-degree-of-freedom reduction with the first flexural mode (Eqs. 30-31): "
        f"K = {number(reduction.stiffness, 6)} N/m, M = {number(reduction.mass, 6)} kg, "
        f"&omega;<sub>0</sub> = {number(reduction.omega0_rad_s, 7)} rad/s "
        f"({number(reduction.frequency_hz, 6)} Hz; exact first flexural frequency {number(reduction.first_flexural_hz, 6)} Hz). "
        f"T<sub>R</sub> = {number(fig12.radiation_temperature, 5)} K, &tau; = {number(fig12.thermal_time_constant, 5)} s, "
        f"&kappa; = {number(fig12.kappa, 5)} (Eq. 36). Criterion &eta; &lt; &eta;<sub>cr</sub> = 2&zeta;/&kappa; (Eq. 37); "
        "a margin is &ldquo;unbounded&rdquo; where &eta; &le; 0 (the sun heats the rear longeron's other side: no "
        "flutter at any damping); JSON writes it as null.</p>"
        + f'<p class="conclusion">{escape(results["verdict"])}</p>'
        + "<h3>Fig. 12 points (&gamma; = 0)</h3>"
        + table(headers, _point_rows(fig12.points), numeric=numeric)
        + f"<h3>At the case's cant angle &gamma; = {number(math.degrees(array.truss.cant_angle), 4)} deg</h3>"
        + table(headers, _point_rows(operating.points), numeric=numeric)
    )
    figure = Figure(
        "fig12_stability",
        "Fig. 12: stability boundaries",
        "eta_cr = 2 zeta/kappa for each damping ratio and the case's points for gamma = 0, theta_s = "
        f"{', '.join(f'{v:g}' for v in options.solar_angles_deg)} deg.",
        fig12.plot,
        fig12.to_table(),
    )
    return Section(
        "flutter",
        "Parallel-member shadowing: thermal flutter (Eqs. 25-37, Fig. 12)",
        results,
        [figure],
        body,
        warnings=[warning] if warning else [],
    )


def _plot_orbit_temperatures(front: Any, rear: Any) -> Plot:
    """The sunlit longeron's orbit temperature with the permanently shadowed one's (renderer process)."""
    plot = front.plot()
    ax = plot.ax
    ax.plot(rear.time / 60.0, rear.temperature, color="C0", label="rear longeron, shadowed all day")
    ax.set_ylim(min(rear.minimum_temperature, front.minimum_temperature) - 5, front.maximum_temperature + 5)
    ax.legend(fontsize="small")
    return plot


def environment_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """Longeron temperatures over the case's orbit (beyond the paper)."""
    orbit = case_orbit(array)
    front = orbit_temperature(array, orbit)
    rear = orbit_temperature(array, orbit, shadow_factor=member_shadow_factor(array))
    results = {
        "altitude_m": orbit.altitude,
        "beta_angle_deg": degrees(orbit.beta_angle),
        "period_s": orbit.period,
        "eclipse_fraction": orbit.eclipse_fraction,
        "front_end_of_eclipse_temperature_k": front.end_of_eclipse_temperature,
        "front_temperature_range_k": [front.minimum_temperature, front.maximum_temperature],
        "rear_shadowed_temperature_range_k": [rear.minimum_temperature, rear.maximum_temperature],
    }
    body = (
        f"<p>Beyond the paper (Eq. 1 with Earth infrared and albedo): a {number(orbit.altitude / 1e3, 3)} km circular "
        f"orbit at &beta; = {number(math.degrees(orbit.beta_angle), 3)} deg, period {number(orbit.period / 60, 4)} min, "
        f"{number(100 * orbit.eclipse_fraction, 3)} % in eclipse (the case's orbit, "
        f"{escape(orbit.set_name)} environment set). A sunlit longeron cycles between "
        f"{number(front.minimum_temperature, 4)} K and {number(front.maximum_temperature, 4)} K; "
        + (
            f"it starts the day at {number(front.end_of_eclipse_temperature, 4)} K, the initial temperature of the "
            "radiation model below. "
            if math.isfinite(front.end_of_eclipse_temperature)
            else "the sun never sets on this orbit, so it has no sunrise temperature. "
        )
        + "Model and assumptions: thermovib.environment.orbit.</p>"
    )
    fig = Figure(
        "orbit_temperature",
        "Orbit temperature of the longerons",
        "Periodic temperature over one orbit of a sunlit and of a permanently shadowed longeron; eclipse shaded.",
        partial(_plot_orbit_temperatures, front, rear),
        Table.of(
            [
                ("time_s", "s", "time from orbit noon"),
                ("front_temperature_k", "K", "sunlit longeron"),
                ("rear_temperature_k", "K", "permanently shadowed longeron"),
                ("sunlit", "", "in daylight"),
            ],
            [front.time, front.temperature, rear.temperature, front.sunlit],
        ),
    )
    return Section("environment", "Orbital environment (beyond the paper, Eq. 1)", results, [fig], body)


RESPONSE_SOLAR_ANGLE_DEG = ReportOptions().response_solar_angle_deg
RESPONSE_DAMPING_RATIO = ReportOptions().response_damping_ratio
RESPONSE_DURATION_S = ReportOptions().response_duration_s


def _sunrise_start(array: SolarArray, context: dict[str, Any]) -> tuple[float | None, str]:
    """The radiation model's initial temperature [K] and what the text says of it.

    The sunrise temperature of the case's orbit (solved by the environment step, or by
    :func:`sunrise_temperature` when that step did not run); on an orbit without a night, that of
    the default orbit (400 km, beta = 0), said in the text.
    """
    start = context.get("environment", {}).get("front_end_of_eclipse_temperature_k")
    try:
        if start is None:
            start = sunrise_temperature(array)
    except InputError:  # no eclipse on the case's orbit
        start = math.nan
    if math.isfinite(start):
        return start, " (the sunrise temperature of the case's orbit)"
    return sunrise_temperature(array, default_orbit()), (
        " (the case's orbit has no night: the sunrise temperature of the default orbit, 400 km at beta = 0)"
    )


def response_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """The coupled response after a night-to-day transition (linear and radiation models)."""
    options = options_of(context)
    start, start_note = _sunrise_start(array, context)
    duration = min(options.response_duration_s, 300.0) if options.quick else options.response_duration_s
    settings: dict[str, Any] = {
        "solar_angle": math.radians(options.response_solar_angle_deg),
        "damping_ratio": options.response_damping_ratio,
        "duration": duration,
        "cant_angle": 0.0,
    }
    linear = thermal_response(array, model="linear", **settings)
    # rtol 1e-8: the integrator error is ~rtol of the vibration amplitude (tests/unit/test_response.py),
    # far below what the plot or the fitted rate resolve.
    radiating = thermal_response(
        array, model="radiation", initial_temperature=start, rtol=1e-6 if options.quick else 1e-8, **settings
    )
    results: dict[str, Any] = {"linear": linear.summary(), "radiation": radiating.summary()}
    results["verdict"] = response_verdict(results["radiation"])
    body = (
        f"<p>Night-to-day transition with parallel-member shadowing at &theta;<sub>s</sub> = "
        f"{number(options.response_solar_angle_deg, 3)} deg, &gamma; = 0, &zeta; = "
        f"{number(options.response_damping_ratio, 3)}: Eq. 33 (linear) and, beyond the paper, with longeron "
        f"radiation (Eq. 26) in the loop from {number(radiating.initial_temperature, 4)} K{start_note}. After "
        f"{number(duration, 4)} s the tip has moved {number(1e3 * linear.tip_displacement[-1], 4)} mm (linear) / "
        f"{number(1e3 * radiating.tip_displacement[-1], 4)} mm (radiation).</p>"
        f'<p class="conclusion">{escape(results["verdict"])}</p>'
    )
    history = radiating.to_table()
    data = Table.of(
        [
            *((c.name, c.unit, c.description) for c in history.columns[:4]),
            ("linear_model_tip_displacement_m", "m", "U(t) of the linear model (Eq. 33)"),
        ],
        [*history.data[:4], np.interp(radiating.time, linear.time, linear.tip_displacement)],
    )
    figure = Figure(
        "response_night_to_day",
        "Time-domain response after sunrise",
        "Tip displacement U(t) (radiation model) with its quasi-static part, and the vibratory part with "
        "the fitted envelope.",
        radiating.plot,
        data,
    )
    return Section(
        "response", "Time-domain coupled response (Eqs. 29-33, beyond the paper with Eq. 26)", results, [figure], body
    )


def _is_ssf(array: SolarArray) -> bool:
    preset = load_case("ssf")
    return all(
        getattr(array, section) == getattr(preset, section)
        for section in ("truss", "longeron", "blanket", "spreader_bar", "sun")
    )


def comparison_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """Every value the paper states for SSF against thermovib's (SSF only)."""
    title = "Paper vs thermovib"
    if not _is_ssf(array):
        reason = (
            "the paper's published values are for the SSF array of Table 1 and this case differs from it, so there "
            "is no value-by-value comparison (run the report on the ssf preset for it)"
        )
        return not_applicable("paper_comparison", title, reason, {"rows": []})
    options, paper = options_of(context), ReportOptions()
    if options != paper:
        changed = [
            item.name for item in fields(ReportOptions) if getattr(options, item.name) != getattr(paper, item.name)
        ]
        reason = (
            f"the report's analysis settings differ from the paper's ({', '.join(changed)}; see results.json, "
            "report.options), so its numbers are not the published ones; run the report without them for the "
            "comparison"
        )
        return not_applicable("paper_comparison", title, reason, {"rows": []})
    rows = compare_with_paper(context)
    html_rows = []
    for row in rows:
        verdict = '<span class="agrees">agrees</span>' if row["agrees"] else '<span class="differs">differs</span>'
        html_rows.append(
            [
                escape(row["quantity"]),
                escape(row["source"]),
                escape(row["paper"]),
                number(row["ours"], 5),
                number(row["difference"], 3),
                verdict,
                escape(row["note"]),
            ]
        )
    agreeing = sum(row["agrees"] for row in rows)
    body = (
        f"<p>Every value and claim the paper states for SSF, against thermovib. Agreement rules: a printed number "
        f"agrees if ours rounds to it at the printed digits; an &ldquo;about&rdquo; statement if ours lies in the interval "
        f"its precision expresses; a claim if ours says the same. {agreeing} of {len(rows)} agree; the others are the "
        f"known discrepancies, with the reason.</p>"
        + table(
            ["quantity", "source", "paper", "thermovib", "difference", "verdict", "note"], html_rows, numeric={3, 4}
        )
    )
    return Section(
        "paper_comparison",
        "Paper vs thermovib",
        {"applicable": True, "agreeing": agreeing, "total": len(rows), "rows": rows},
        html=body,
    )


_STATED_ELSEWHERE = ("cross_shadow", "paper_comparison")


def conclusions_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """The conclusions and a one-paragraph verdict, worded from the numbers of the earlier steps.

    A statement is made only for the analyses that ran; a section that did not apply says why.
    """
    statements: dict[str, str] = {}
    verdict: list[str] = []
    shadow, modes = context.get("shadow"), context.get("modes")
    cross, flutter, response = context.get("cross_shadow"), context.get("flutter"), context.get("response")
    if shadow:
        statements["self_shadowing"] = (
            f"Self-shadowing: a longeron directly behind another (D/d = {shadow['spacing_ratio']:.4g}) loses "
            f"{shadow['flux_reduction_percent']:.1f} % of the solar flux (width-averaged SHAD "
            f"{shadow['shadow_factor']:.4f}); at the case's cant angle of "
            f"{math.degrees(array.truss.cant_angle):.4g} deg the width-averaged SHAD is "
            f"{shadow['shadow_factor_at_case_cant_angle']:.4f} (the sun that far off the longerons' plane: the "
            "cross-member mechanism, where the truss must twist by the cant angle for a shadow, Fig. 11). The "
            "parallel-member flutter analysis takes the SHAD of longerons in line, as the paper does, and the cant "
            "angle only through cos(gamma) in Eq. 28."
        )
    if modes:
        counts = modes["count_below_0_3_hz"]
        flexural, torsional = modes["flexural_hz"][0], modes["torsional_hz"][0]
        statements["modes"] = (
            f"Modes: {counts['flexural']} flexural, {counts['torsional']} torsional and "
            f"{counts['blanket_with_multiplicity']} blanket modes lie below 0.3 Hz; the first flexural "
            f"({flexural:.4f} Hz) and torsional ({torsional:.4f} Hz) frequencies differ by "
            f"{100 * abs(flexural - torsional) / flexural:.2f} %. P is {100 * modes['load_ratio']:.2f} % of the "
            f"Euler buckling load and {100 * modes['buckling_load_ratio']:.2f} % of the load at which the array "
            "buckles."
        )
        verdict.append(f"first flexural frequency {flexural:.4g} Hz, first torsional {torsional:.4g} Hz")
    if cross:
        if cross.get("applicable", True) is False:
            statements["cross_member"] = f"Cross-member shadowing: not applicable, {cross['reason']}."
            verdict.append("cross-member shadowing does not occur (section 'Cross-member shadowing' says why)")
        else:
            text = cross["conclusion"]
            statements["cross_member"] = text[0].upper() + text[1:] + "."
            verdict.append(text.split(":", 1)[0])
    if flutter:
        statements["parallel_member"] = "Parallel-member shadowing: " + flutter["verdict"]
        fig12_unstable = sum(not point["stable"] for point in flutter["points"])
        operating = flutter["at_case_cant_angle"]
        operating_unstable = sum(not point["stable"] for point in operating["points"])
        total = len(flutter["points"])
        verdict.append(
            "no thermal flutter at any of the "
            f"{total} design points at gamma = 0 or at the case's {operating['cant_angle_deg']:.4g} deg"
            if fig12_unstable == 0 and operating_unstable == 0
            else f"THERMAL FLUTTER at {fig12_unstable} of {total} design points at gamma = 0 and at "
            f"{operating_unstable} of {total} at the case's {operating['cant_angle_deg']:.4g} deg cant angle"
        )
    if response:
        statements["time_domain"] = "Time domain: " + response["verdict"]
        rate = response["radiation"]["fitted_rate_per_s"]
        if rate is not None and math.isfinite(rate):
            verdict.append(
                f"after sunrise at theta_s = {response['radiation']['solar_angle_deg']:.3g} deg the vibration "
                f"{'grows' if rate > 0 else 'decays'} ({rate:.3g} 1/s)"
            )
    model_form = context.get("fe")
    if isinstance(model_form, dict) and model_form.get("conclusion"):
        statements["model_form"] = model_form["conclusion"]
    for key, section in context.items():
        if isinstance(section, dict) and section.get("applicable") is False and key not in _STATED_ELSEWHERE:
            statements[key] = f"{key.replace('_', ' ').capitalize()}: not applicable, {section['reason']}."
    summary = f"Verdict for {context.get('report_name', array.name)}: " + "; ".join(verdict) + "." if verdict else ""
    results = {**statements, "verdict": summary}
    body = "".join(f'<p class="conclusion">{escape(text)}</p>' for text in statements.values())
    return Section("conclusions", "Conclusions (computed for this case)", results, html=body)


STEPS: list[Step] = [
    ("inputs", "case inputs", inputs_step),
    ("shadow", "shadowing factor (Fig. 3)", shadow_step),
    ("modes", "vibration modes (Figs. 7-9)", modes_step),
    ("fe", "FE model and model-form error", fe_step),
    ("frf", "frequency response (Fig. 10)", frf_step),
    ("cross_shadow", "cross-member shadowing (Fig. 11, Eq. 24)", cross_shadow_step),
    ("flutter", "thermal flutter stability (Fig. 12)", flutter_step),
    ("environment", "orbital environment", environment_step),
    ("response", "time-domain response", response_step),
    ("paper_comparison", "paper vs thermovib", comparison_step),
    ("sensitivity", "sensitivities and critical length", sensitivity_step),
    ("eclipse_exit", "eclipse exit (beyond the paper)", eclipse_exit_step),
    ("conclusions", "conclusions", conclusions_step),
]
"""(key, progress title, function) of every report step, in order. The FE model-form check comes
right after the modes it checks; its figure, the dearest to draw, is then drawn while the later
steps compute instead of after them."""
