"""The analysis steps of the report, in the order of the paper.

Each step takes the array and the results of the earlier steps and returns a
:class:`~thermovib.report.build.Section`: the numbers (which go to results.json under the step's
key), the figures with the data behind them, and the HTML body.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from thermovib.config import SolarArray
from thermovib.report.build import Figure, Section
from thermovib.report.html import escape, inputs_html, number, table


def inputs_step(array: SolarArray, context: dict[str, Any]) -> Section:
    return Section("inputs", "Case inputs and provenance", {"name": array.name}, html=inputs_html(array))


def shadow_step(array: SolarArray, context: dict[str, Any]) -> Section:
    from thermovib.geometry.shadow import shadow_factor, shadow_family, shadow_profile

    profile = shadow_profile(array, points=201)
    ratio = profile.spacing_ratio
    family = shadow_family(array, sorted({10.0, 20.0, 40.0, 100.0, round(ratio, 6)}), points=201)
    from thermovib.plotting.shadow import plot_shadow_profiles

    axes = plot_shadow_profiles(family)
    columns = ["y_over_d"] + [f"shad_D_over_d_{p.spacing_ratio:g}" for p in family]
    rows = np.column_stack([family[0].position_ratio] + [p.shadow_factor for p in family]).tolist()
    centre = float(shadow_factor(0.5, ratio, 0.0, sun=array.sun))
    results = {
        "spacing_ratio": ratio,
        "shad_at_member_centre": centre,
        "width_averaged_shad": profile.width_averaged,
        "flux_reduction_percent": 100.0 * (1.0 - profile.width_averaged),
        "family_width_averaged_shad": {f"{p.spacing_ratio:g}": p.width_averaged for p in family},
    }
    body = (f"<p>Rear longeron behind a front one with the sun in their plane (Eqs. 2-4, with the NOTES.md "
            f"reading of Eqs. 3-4). D/d = {number(ratio, 4)}: SHAD at the member centre = {number(centre, 4)}, "
            f"width-averaged SHAD = {number(profile.width_averaged, 4)}, i.e. a "
            f"{number(results['flux_reduction_percent'], 3)} % reduction of the solar flux on the rear longeron.</p>")
    figure = Figure("fig03_shad", "Fig. 3: SHAD across a shadowed longeron",
                    "Eq. 4 against y_p/d for several D/d at zero relative angle; the case's own D/d is included.",
                    axes.figure, columns, rows)
    return Section("shadow", "Self-shadowing factor SHAD (Eqs. 2-4, Fig. 3)", results, [figure], body)


def _shape_rows(mode_set, points: int = 201):
    first = mode_set[0].array.truss.length
    x = np.linspace(0.0, first, points)
    columns, data = ["x_over_l"], [x / first]
    for mode in mode_set:
        columns += [f"mode{mode.index}_truss", f"mode{mode.index}_blanket"]
        data += [mode.truss_shape(x), mode.blanket_shape(x)]
    return columns, np.column_stack(data).tolist()


def modes_step(array: SolarArray, context: dict[str, Any]) -> Section:
    from thermovib.structure.modes import blanket_modes, free_vibration

    result = free_vibration(array, count=3)
    below = free_vibration(array, below_hz=0.3)
    data = result.to_dict()
    results = {
        "modes": data["modes"],
        "euler_buckling_load_n": data["euler_buckling_load_n"],
        "buckling_loads_n": data["buckling_loads_n"],
        "load_ratio": data["load_ratio"],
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
    }
    rows = []
    for mode in result.sorted_modes():
        extra = f"(m, n) = ({mode.axial_order}, {mode.transverse_order}), x{mode.multiplicity}" if mode.family == "blanket" else ""
        rows.append([escape(mode.family), str(mode.index), number(mode.frequency_hz, 5), number(1 / mode.frequency_hz, 5), escape(extra)])
    body = (table(["family", "index", "frequency [Hz]", "period [s]", "blanket mode"], rows, numeric={1, 2, 3})
            + f"<p>Euler buckling load P<sub>cr</sub> = {number(results['euler_buckling_load_n'], 6)} N (Eq. 14); "
              f"P = {number(array.truss.axial_load)} N is {number(100 * results['load_ratio'], 3)} % of it. "
              f"Below 0.3 Hz: {results['count_below_0_3_hz']['flexural']} flexural, "
              f"{results['count_below_0_3_hz']['torsional']} torsional and "
              f"{results['count_below_0_3_hz']['blanket_with_multiplicity']} blanket modes "
              f"({results['count_below_0_3_hz']['blanket_pairs']} distinct (m, n)). Roots of Eqs. 16 and 18 are "
              "certified by an exact Wittrick-Williams eigenvalue count: no blanket-string pole is returned and no "
              "root is missed.</p>")
    figures = []
    for family, number_, label in (("flexural", 7, result.flexural), ("torsional", 8, result.torsional)):
        columns, data_rows = _shape_rows(label)
        figures.append(Figure(f"fig{number_:02d}_{family}_modes", f"Fig. {number_}: {family} modes",
                              f"First three {family} modes (Eqs. {15 if family == 'flexural' else 17}), truss and "
                              "blanket shapes along the array, each scaled to unit maximum.",
                              label.plot(), columns, data_rows))
    blanket = result.blanket
    blanket_rows = [[m.index, m.axial_order, m.transverse_order, m.frequency_hz, m.multiplicity] for m in blanket]
    figures.append(Figure("fig09_blanket_modes", "Fig. 9: solar-blanket modes",
                          "Lowest three membrane modes of Eq. 20 (y > 0 blanket; truss and spreader bar at rest).",
                          blanket.plot(), ["index", "m", "n", "frequency_hz", "multiplicity"], blanket_rows))
    return Section("modes", "Vibration modes and buckling (Eqs. 14-20, Figs. 7-9)", results, figures, body)


STEPS = [
    ("inputs", "case inputs", inputs_step),
    ("shadow", "shadowing factor (Fig. 3)", shadow_step),
    ("modes", "vibration modes (Figs. 7-9)", modes_step),
]
"""(key, progress title, function) of every report step, in order."""
