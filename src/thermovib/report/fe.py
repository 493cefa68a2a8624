"""The report's model-form-error section: the FE model of the whole array beside Eqs. 16, 18 and 20."""

from __future__ import annotations

from typing import Any

from thermovib.config import SolarArray
from thermovib.fe.comparison import model_form_comparison
from thermovib.fe.model import MeshSpec
from thermovib.report.html import escape, number, table
from thermovib.report.model import Figure, Section, options_of

REPORT_MODES = 16
"""FE modes in the report (up to the second flexural and torsional modes for SSF)."""

REPORT_MESH = MeshSpec(6, 4, 6)
"""Coarsest mesh of the report's study (halved twice: 24 x 16 x 24 on the finest, about 1 s of CPU)."""

QUICK_MESH = MeshSpec(3, 2, 3)
"""Coarsest mesh under ``--quick`` (12 x 8 x 12 on the finest, half the CPU): the first flexural
and torsional differences of the SSF variants are those of :data:`REPORT_MESH` to 1e-5, the
estimated discretisation error over the 16 modes some 8 % instead of 0.2 % (the report states it)."""


def _percent(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:+.4f}"


def _conclusion(analysis) -> str:
    first = analysis.first_mode_differences()
    flexural, torsional = first["flexural"], first["torsional"]
    parts = []
    if flexural is not None:
        parts.append(
            f"the first flexural frequency, on which the flutter margin rests (omega_0 of Eq. 31), is "
            f"{flexural['fe_hz']:.6g} Hz in the FE against {flexural['analytic_hz']:.6g} Hz "
            f"({100 * flexural['relative_difference']:+.2g} %, FE discretisation error "
            f"{100 * flexural['discretisation_error_hz'] / flexural['fe_hz']:.1g} %), "
            + (
                "below the report's four significant figures, so the idealisations do not move the flutter margin"
                if abs(flexural["relative_difference"]) < 5e-5
                else "a difference the flutter margin inherits through omega_0 (Eq. 31)"
            )
        )
    if torsional is not None:
        parts.append(
            f"the first torsional frequency is {100 * torsional['relative_difference']:+.3g} % off in the FE "
            f"({torsional['cause'].split(':')[0]})"
        )
    return "Model-form error (FE of the whole array): " + "; ".join(parts) + "."


def fe_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """FE modes of the whole array (scikit-fem), their discretisation errors and the analytic model's error."""
    quick = options_of(context).quick
    analysis = model_form_comparison(array, count=REPORT_MODES, mesh=QUICK_MESH if quick else REPORT_MESH)
    data = analysis.to_dict()
    largest_error = data["largest_relative_discretisation_error"]
    results = {
        "modes": data["modes"],
        "comparison": data["comparison"],
        "mesh": data["mesh"],
        "dof": data["dof"],
        "convergence": data["convergence"],
        "largest_relative_discretisation_error": largest_error,
        "first_mode_differences": data["first_mode_differences"],
        "diagnostic_runs": data["diagnostic_runs"],
        "conclusion": _conclusion(analysis),
    }
    rows = [
        [
            escape(row["family"]),
            escape(row["index"] if row["family"] != "blanket" else f"({row['m']}, {row['n']})"),
            "-" if row["symmetric"] is None else ("even" if row["symmetric"] else "odd"),
            number(row["analytic_hz"], 6),
            number(row["fe_hz"], 6),
            _percent(row["relative_difference"]),
            number(row["discretisation_error_hz"], 2),
            escape(row["cause"]),
        ]
        for row in data["comparison"]
    ]
    mesh = data["mesh"]
    body = (
        "<p>An independent finite-element model (scikit-fem) of the same idealised structure: the truss as a "
        "clamped Euler-Bernoulli beam under P with St-Venant torsion, both blankets as prestressed membranes "
        "(F_x, F_y) with free long edges, the rigid spreader bar carrying their tips. It is solved on three "
        f"nested meshes (finest NX = {mesh['nx']}, NY = {mesh['ny']}, NE = {mesh['ne']}, {data['dof']} DOFs); "
        f"the Richardson estimate of the discretisation error is at most {number(100 * largest_error, 2)} % over "
        f"the {REPORT_MODES} modes shown (run <code>thermovib fe</code> for 40 modes on finer meshes). A difference "
        "larger than that error is explained by re-running the FE with one idealisation switched (F_y = 0; "
        "P = 2 b F_x).</p>"
        + table(
            [
                "family",
                "index / (m, n)",
                "in y",
                "analytic [Hz]",
                "FE [Hz]",
                "difference [%]",
                "FE error [Hz]",
                "cause",
            ],
            rows,
            numeric={3, 4, 5, 6},
        )
        + f'<p class="conclusion">{escape(results["conclusion"])}</p>'
    )
    figure = Figure(
        "fe_modes",
        "FE mode shapes of the whole array",
        "Blanket deflection of the first six FE modes (both blankets, truss on y = 0), each scaled to unit "
        "maximum; the title gives the family and the dominant blanket wave numbers (m, n).",
        analysis.plot,
        analysis.to_table(),
    )
    return Section("fe", "Model-form error: FE model of the whole array vs Eqs. 16, 18, 20", results, [figure], body)
