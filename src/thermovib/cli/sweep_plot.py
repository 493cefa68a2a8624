"""``thermovib sweep-plot``: one output of a sweep result drawn over the design space."""

from __future__ import annotations

from typing import Any

from thermovib.cli._common import add_json_option, check_plot_file, emit
from thermovib.report.sweep import probability_text, sweep_figure
from thermovib.results import thermovib_version
from thermovib.sweep import load
from thermovib.sweep.analysis import FlutterProbability, flutter_probability_by_grid_point, grid_axes, status_counts

MAX_PRINTED_POINTS = 20
"""Most grid points whose probability of flutter the text output lists (``--json`` has them all)."""


def _counts(point: dict[str, Any]) -> dict[str, Any]:
    return {
        key: point[key] for key in ("designs", "fluttering", "excluded", "probability", "low", "high", "confidence")
    }


def register(subparsers) -> None:
    """Add the ``sweep-plot`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "sweep-plot",
        help="plot a sweep result: scatter or filled contour, flutter boundary, probability of flutter",
        description="Draw the output --color of the sweep result RESULT (Parquet or CSV from `thermovib sweep`) "
        "against --x (and --y). Two grid axes of a grid without Monte Carlo give a filled contour, anything "
        "else a scatter; the flutter boundary margin = 1 (Eq. 37) is drawn where the result has margin. "
        "For a Monte Carlo sweep the probability of flutter over the valid designs is printed with its 95 % "
        "Wilson interval.",
    )
    parser.add_argument("result", metavar="RESULT", help="sweep result file (.parquet or .csv)")
    parser.add_argument("--x", required=True, metavar="PARAM", help="column on the horizontal axis")
    parser.add_argument("--y", metavar="PARAM", help="column on the vertical axis (default: --color itself)")
    parser.add_argument("--color", required=True, metavar="OUTPUT", help="output that colours the designs")
    parser.add_argument("--plot", required=True, metavar="FILE", help="figure file to write (png, pdf, svg)")
    add_json_option(parser)
    parser.set_defaults(handler=_run)


def _run(arguments) -> int:
    check_plot_file(arguments.plot)
    frame = load(arguments.result)
    drawn = sweep_figure(frame, x=arguments.x, y=arguments.y, color=arguments.color)
    drawn.plot.save(arguments.plot)
    data: dict[str, Any] = {
        "result": arguments.result,
        "x": arguments.x,
        "y": arguments.y,
        "color": arguments.color,
        "kind": drawn.kind,
        "designs": len(frame),
        "statuses": status_counts(frame),
        "plotted": drawn.plotted,
        "flutter_boundary": drawn.boundary,
        "flutter_probability": drawn.probability.to_dict() if drawn.probability is not None else None,
        "flutter_probability_by_grid_point": (
            flutter_probability_by_grid_point(frame) if drawn.probability is not None and grid_axes(frame) else None
        ),
        "plot": arguments.plot,
        "spec_hash": frame.attrs["spec_hash"],
        "thermovib_version": thermovib_version(),
    }

    def render(data: dict[str, Any]) -> str:
        counts = ", ".join(f"{status} {count}" for status, count in data["statuses"].items())
        lines = [f"{data['designs']} designs ({counts}); {data['kind']} of {data['color']}"]
        if drawn.probability is not None:
            lines.append(probability_text(drawn.probability))
        points = data["flutter_probability_by_grid_point"] or []
        if 1 < len(points) <= MAX_PRINTED_POINTS:
            for point in points:
                where = ", ".join(f"{name} = {point[name]:g}" for name in grid_axes(frame))
                lines.append(f"  at {where}: {probability_text(FlutterProbability(**_counts(point)))}")
        lines.append(f"plot written to {data['plot']}")
        return "\n".join(lines)

    emit(data, arguments.json, render)
    return 0
