"""``thermovib sensitivity``: which parameter moves the frequencies and the flutter margin most."""

from __future__ import annotations

from typing import Any

from thermovib.cli._common import (
    add_case_option,
    add_json_option,
    add_plot_option,
    check_plot_file,
    emit,
    load,
    table,
    warn_reduction,
)
from thermovib.cli.critical import OPTIONS, add_condition_options, angles_text, cant_text, condition_arguments
from thermovib.design.conditions import OUTPUTS
from thermovib.design.sensitivity import elasticity_key, sensitivities
from thermovib.parallel_member.reduction import sdof_reduction
from thermovib.plotting.design import OUTPUT_LABELS

HEADERS = {
    "flexural_hz": "flexural f1",
    "torsional_hz": "torsional f1",
    "omega0": "omega0",
    "kappa": "kappa",
    "eta": "eta",
    "flutter_margin": "margin",
}
"""Column headers of the text table, one per output."""


def register(subparsers) -> None:
    """Add the ``sensitivity`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "sensitivity",
        help="d ln(output)/d ln(parameter) of the frequencies, omega0, kappa, eta and the flutter margin",
        description="For every parameter of the case (and theta_s, zeta), the logarithmic derivative "
        "(% change per % change) of the first flexural and torsional frequencies, omega0, kappa, eta and the "
        "flutter margin eta_cr/eta, by central differences with Richardson extrapolation and a checked step "
        "study, at the most severe listed condition. Sorted by the influence on the flutter margin.",
    )
    add_case_option(parser)
    add_json_option(parser)
    add_condition_options(parser)
    parser.add_argument(
        "--output",
        choices=tuple(OUTPUT_LABELS),
        default="flutter_margin",
        help="the output the tornado plot shows (default flutter_margin)",
    )
    add_plot_option(parser, "a tornado plot of the sensitivities")
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    array = load(arguments)
    warn_reduction(sdof_reduction(array))  # the omega_0 every elasticity of kappa, eta and the margin rests on
    result = sensitivities(array, **condition_arguments(arguments))
    if arguments.plot is not None:
        result.plot(output=arguments.output).save(arguments.plot)
    emit(result.to_dict(), arguments.json, _render)
    return 0


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    text = f"{value:+.4f}"
    return "0" if text in ("+0.0000", "-0.0000") else text


def _check_text(check: dict[str, Any]) -> str:
    """The step study's verdict: passed, or how many entries it refused (they have no value)."""
    agreement = f"largest |R(h/2) - R(h)| / max(1, |value|) = {check['largest_relative_error_estimate']:.2g}"
    if check["refused"]:
        return (
            f"refused {check['refused']} entries, given no value (see the notes); the others agree, "
            f"{agreement}, tolerance {check['tolerance']:g}"
        )
    return f"{'passed' if check['passed'] else 'FAILED'} ({agreement}, tolerance {check['tolerance']:g})"


def _render(data: dict[str, Any]) -> str:
    conditions = data["conditions"]
    check = data["method"]["check"]
    rows = [
        (
            row["parameter"],
            f"{row['value']:.6g}",
            row["unit"],
            *(_cell(row[elasticity_key(name)]) for name in OUTPUTS),
        )
        for row in data["sensitivities"]
    ]
    notes = [f"  {row['parameter']}: {row['reason']}" for row in data["sensitivities"] if row["reason"]]
    return "\n".join(
        [
            f"d ln(output) / d ln(parameter) at theta_s = {angles_text(conditions)}, zeta = "
            f"{','.join(f'{v:g}' for v in conditions['damping_ratio'])}, gamma = {cant_text(conditions)}; "
            f"preload {data['preload']}",
            f"method: {data['method']['name']}, steps {', '.join(f'{h:g}' for h in data['method']['steps'])}; "
            f"check {_check_text(check)}",
            table(["parameter", "value", "unit", *(HEADERS[name] for name in OUTPUTS)], rows),
            f"sorted by {data['sorted_by']}",
            *(["notes:", *notes] if notes else []),
        ]
    )
