"""Figures and an HTML page from a finished sweep result (``thermovib sweep-plot`` and ``sweep-report``).

:func:`sweep_figure` draws one output of a result: a filled contour when x and y are the two
grid axes of a deterministic grid (one design per grid point), a scatter otherwise, with the
flutter boundary margin = 1 (Eq. 37) where the sweep has the margin. For a Monte Carlo sweep it
also gives the probability of flutter with its Wilson interval.

:func:`build_sweep_report` writes ``index.html`` (the base case, the spec, status counts, figures
and the worst designs, figures embedded) with ``summary.json`` and ``figures/`` into a new or
empty folder, atomically: the page is assembled in a temporary folder beside it and renamed.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from thermovib.cases import case_from_mapping
from thermovib.config import SECTIONS, SolarArray
from thermovib.errors import InputError
from thermovib.plotting import Plot
from thermovib.plotting.rendering import render_figures
from thermovib.plotting.sweep import plot_histogram, plot_sweep_contour, plot_sweep_scatter
from thermovib.report.html import escape, inputs_html, number, page_head, table
from thermovib.results import thermovib_version, to_json
from thermovib.sweep import load
from thermovib.sweep.analysis import (
    FlutterProbability,
    flutter_probability,
    flutter_probability_by_grid_point,
    fluttering,
    grid_axes,
    has_flutter_verdict,
    is_monte_carlo,
    random_parameters,
    status_counts,
    worst_designs,
)

NOT_PLOTTABLE = ("design", "status", "reason")
"""Columns that are not quantities."""

WORST_DESIGNS = 10
"""Rows of the report's table of the designs closest to flutter."""

PNG_DPI = 110
"""Resolution of the report's PNG figures [dots per inch]."""


def label(frame: Any, name: str) -> str:
    """``name [unit]`` for an axis (``[-]`` for a dimensionless column)."""
    unit = frame.attrs.get("units", {}).get(name, "")
    return f"{name} [{unit or '-'}]"


def check_column(frame: Any, name: str, option: str) -> None:
    """Refuse ``name`` unless it is a quantity column of ``frame`` (InputError naming ``option``)."""
    allowed = [c for c in frame.columns if c not in NOT_PLOTTABLE]
    if name not in allowed:
        raise InputError(f"{option} = {name!r}: not a column of this result; allowed: {', '.join(allowed)}")


@dataclass
class SweepFigure:
    """One drawn figure of a sweep result and what it shows.

    Attributes
    ----------
    plot : Plot
    kind : str
        ``"contour"`` or ``"scatter"``.
    plotted : int
        Designs drawn with a finite colour value.
    boundary : bool
        Whether the sweep has a flutter margin, so that margin = 1 could be drawn or marked.
    probability : FlutterProbability or None
        For a Monte Carlo sweep with a flutter verdict: the probability of flutter over its valid designs.
    """

    plot: Plot
    kind: str
    plotted: int
    boundary: bool
    probability: FlutterProbability | None


def _grid_table(frame: Any, x: str, y: str, column: str) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(x values, y values, column on the grid) if every (x, y) grid point holds exactly one design."""
    if column not in frame.columns:
        return None
    counts = frame.groupby([y, x]).size()
    if counts.max() != 1:
        return None
    grid = frame.pivot(index=y, columns=x, values=column)
    values = np.array(grid.to_numpy(dtype=float), dtype=float)
    values[np.asarray(frame.pivot(index=y, columns=x, values="status").to_numpy() != "ok")] = np.nan
    return np.asarray(grid.columns, dtype=float), np.asarray(grid.index, dtype=float), values


def sweep_figure(frame: Any, *, x: str, y: str | None = None, color: str, title: str = "") -> SweepFigure:
    """Draw output ``color`` of a sweep result against ``x`` (and ``y``).

    Parameters
    ----------
    frame : pandas.DataFrame
        A result of :func:`thermovib.sweep.load`.
    x, y : str
        Columns for the axes (a varied parameter or an output). Without ``y`` the vertical axis
        is ``color`` itself.
    color : str
        The output that colours the designs.
    title : str, optional

    Returns
    -------
    SweepFigure
    """
    for name, option in ((x, "--x"), (y, "--y"), (color, "--color")):
        if name is not None:
            check_column(frame, name, option)
    ok = np.asarray(frame["status"] == "ok")
    values = np.where(ok, np.asarray(frame[color], dtype=float), np.nan)
    logarithmic = color == "margin"
    probability = flutter_probability(frame) if is_monte_carlo(frame) and has_flutter_verdict(frame) else None
    if probability is not None:
        title = (title + "\n" if title else "") + probability_text(probability)
    has_margin = "margin" in frame.columns
    axes = grid_axes(frame)
    if y is not None and x in axes and y in axes and x != y and not is_monte_carlo(frame):
        gridded = _grid_table(frame, x, y, color)
        if gridded is not None:
            margin = _grid_table(frame, x, y, "margin")
            plot = plot_sweep_contour(
                *gridded,
                margin=margin[2] if margin is not None else None,
                x_label=label(frame, x),
                y_label=label(frame, y),
                color_label=label(frame, color),
                logarithmic=logarithmic,
                title=title,
            )
            return SweepFigure(plot, "contour", int(np.isfinite(gridded[2]).sum()), has_margin, probability)
    x_values = np.asarray(frame[x], dtype=float)
    y_values = values if y is None else np.asarray(frame[y], dtype=float)
    varied = set(axes) | set(random_parameters(frame))
    boundary = None
    if y is not None and has_margin and varied == {x, y}:
        boundary = (x_values, y_values, np.where(ok, np.asarray(frame["margin"], dtype=float), np.nan))
    plot = plot_sweep_scatter(
        x_values,
        y_values,
        values,
        unstable=fluttering(frame) if has_flutter_verdict(frame) else None,
        margin_line=y is None and color == "margin",
        boundary=boundary,
        x_label=label(frame, x),
        y_label=label(frame, color if y is None else y),
        color_label=label(frame, color),
        logarithmic=logarithmic,
        title=title,
    )
    return SweepFigure(plot, "scatter", int(np.isfinite(values).sum()), has_margin, probability)


def probability_text(probability: FlutterProbability) -> str:
    """One line: the probability of flutter with its interval and sample."""
    if probability.designs == 0:
        return "probability of flutter: undefined (no valid design)"
    percent = round(100 * probability.confidence)
    return (
        f"probability of flutter: {100 * probability.probability:.3g} % "
        f"({percent} % Wilson interval {100 * probability.low:.3g} % to {100 * probability.high:.3g} %; "
        f"{probability.fluttering} of {probability.designs} valid designs)"
    )


# --------------------------------------------------------------------------------------------
# The HTML page
# --------------------------------------------------------------------------------------------


def base_case(spec: dict[str, Any] | None) -> SolarArray | None:
    """The base case recorded in a result's spec (``spec["base"]``, see ``SolarArray.to_dict``), or None."""
    base = (spec or {}).get("base")
    if not isinstance(base, dict):
        return None
    mapping: dict[str, Any] = {
        "case": {key: base[key] for key in ("name", "description", "provenance") if isinstance(base.get(key), str)}
    }
    for section in SECTIONS:
        mapping[section] = dict(base.get(section, {}))
    if base.get("preload") == "equilibrium":
        mapping["truss"]["axial_load"] = "equilibrium"
    try:
        return case_from_mapping(mapping, "the result's spec")
    except InputError:
        return None


def _outputs(frame: Any) -> list[str]:
    parameters = set(grid_axes(frame)) | set(random_parameters(frame)) | {"truss.axial_load"}
    return [c for c in frame.columns if c not in NOT_PLOTTABLE and c not in parameters and c != "stable"]


def _report_figures(frame: Any) -> list[tuple[str, str, str, Plot]]:
    """(name, title, caption, plot) of each figure of the report."""
    figures = []
    outputs = _outputs(frame)
    color = "margin" if "margin" in outputs else (outputs[0] if outputs else None)
    axes = grid_axes(frame) or random_parameters(frame)
    if color is not None and axes:
        drawn = sweep_figure(frame, x=axes[0], y=axes[1] if len(axes) > 1 else None, color=color)
        caption = f"{drawn.kind} of {color} over {' and '.join(axes[:2])}; invalid or failed designs in grey"
        if drawn.boundary:
            caption += "; the red line or rings mark the flutter boundary margin = 1 (Eq. 37)"
        figures.append(("sweep-map", f"{color} over the design space", caption + ".", drawn.plot))
    if color is not None:
        valid = frame[frame["status"] == "ok"]
        plot = plot_histogram(
            np.asarray(valid[color], dtype=float), label=label(frame, color), logarithmic=color == "margin"
        )
        figures.append(("histogram", f"Distribution of {color}", f"{color} over the {len(valid)} valid designs.", plot))
    return figures


def _figure_html(name: str, title: str, caption: str, png: bytes) -> str:
    encoded = base64.b64encode(png).decode("ascii")
    return (
        f'<figure id="fig-{escape(name)}" data-figure="{escape(name)}">'
        f'<img alt="{escape(title)}" src="data:image/png;base64,{encoded}">'
        f"<figcaption><b>{escape(title)}.</b> {escape(caption)} Files: figures/{escape(name)}.png, .svg.</figcaption>"
        "</figure>"
    )


def _columns_html(frame: Any) -> str:
    rows = [
        [escape(name), escape(meta["unit"] or "-"), escape(meta["description"])]
        for name, meta in frame.attrs.get("columns", {}).items()
    ]
    return table(["column", "unit", "description"], rows)


def _worst_html(frame: Any) -> str:
    worst = worst_designs(frame, WORST_DESIGNS)
    if worst.empty:
        return "<p>No valid design has a flutter verdict to rank.</p>"
    shown = [c for c in frame.columns if c != "reason"]
    rows = [[number(_scalar(worst[c].iloc[i])) for c in shown] for i in range(len(worst))]
    return table([label(frame, c) for c in shown], rows, numeric=set(range(len(shown))))


def _scalar(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


def summary(frame: Any) -> dict[str, Any]:
    """What the sweep report states, as plain data (``summary.json``)."""
    counts = status_counts(frame)
    data: dict[str, Any] = {
        "result": frame.attrs.get("source"),
        "designs": len(frame),
        "statuses": counts,
        "grid": grid_axes(frame),
        "monte_carlo": random_parameters(frame),
        "spec_hash": frame.attrs.get("spec_hash"),
        "spec": frame.attrs.get("spec"),
        "columns": frame.attrs.get("columns"),
        "thermovib_version": thermovib_version(),
        "result_thermovib_version": frame.attrs.get("thermovib_version"),
    }
    if has_flutter_verdict(frame):
        data["flutter_probability"] = flutter_probability(frame).to_dict()
        if is_monte_carlo(frame) and grid_axes(frame):
            data["flutter_probability_by_grid_point"] = flutter_probability_by_grid_point(frame)
        worst = worst_designs(frame, WORST_DESIGNS)
        data["worst_designs"] = [{c: _scalar(worst[c].iloc[i]) for c in worst.columns} for i in range(len(worst))]
    return data


def _page(frame: Any, data: dict[str, Any], figures: list[tuple[str, str, str, bytes]]) -> str:
    source = str(frame.attrs.get("source"))
    spec = frame.attrs.get("spec")
    counts = data["statuses"]
    sections = []
    conclusion = ""
    if "flutter_probability" in data:
        probability = data["flutter_probability"]
        if is_monte_carlo(frame):
            text = probability_text(FlutterProbability(**probability))
        else:
            text = f"{probability['fluttering']} of {probability['designs']} valid designs flutter (margin < 1, Eq. 37)"
        conclusion = f'<p class="conclusion">{escape(text)}.</p>'
    status_rows = [[escape(s), number(n)] for s, n in counts.items()]
    sections.append(("status", "Status of the designs", conclusion + table(["status", "designs"], status_rows, {1})))
    reasons = frame.loc[frame["status"] != "ok", "reason"].value_counts().head(10)
    if len(reasons):
        rows = [[escape(reason), number(int(n))] for reason, n in reasons.items()]
        sections[-1] = (
            sections[-1][0],
            sections[-1][1],
            sections[-1][2] + "<h3>Most common reasons</h3>" + table(["reason", "designs"], rows, {1}),
        )
    points = data.get("flutter_probability_by_grid_point")
    if points and len(points) > 1:
        axes = grid_axes(frame)
        rows = [
            [number(point[name]) for name in axes]
            + [number(point["designs"]), number(point["fluttering"])]
            + [number(100 * point[key], 3) if point["designs"] else "-" for key in ("probability", "low", "high")]
            for point in points
        ]
        headers = [label(frame, name) for name in axes] + ["valid designs", "flutter", "P [%]", "low [%]", "high [%]"]
        body = f"<p>Wilson {round(100 * points[0]['confidence'])} % intervals.</p>" + table(
            headers, rows, set(range(len(headers)))
        )
        sections.append(("probability", "Probability of flutter per grid point", body))
    sections.append(("figures", "Figures", "".join(_figure_html(*item) for item in figures) or "<p>No figure.</p>"))
    sections.append(("worst", f"The {WORST_DESIGNS} designs closest to flutter", _worst_html(frame)))
    inputs = "<h3>Columns</h3>" + _columns_html(frame)
    if spec is not None:
        array = base_case(spec)
        varied = ", ".join(grid_axes(frame) + random_parameters(frame)) or "nothing"
        fixed = ", ".join(
            f"{name} = {value:g} deg" if name.endswith("_deg") else f"{name} = {value:g}"
            for name, value in sorted((spec.get("analysis") or {}).items())
        )
        inputs = (
            f"<p>Varied: {escape(varied)}. Analysis parameters not varied: {escape(fixed or 'none')}. "
            "Every other input is the base case's:</p>"
            + (inputs_html(array) if array is not None else "<p>The base case could not be rebuilt.</p>")
            + "<h3>Spec (canonical form; its SHA-256 is the spec hash)</h3>"
            + f"<pre>{escape(json.dumps(spec, indent=2, sort_keys=True))}</pre>"
            + inputs
        )
    else:
        inputs = "<p>This file (thermovib 0.2.0 CSV) records no spec.</p>" + inputs
    sections.append(("inputs", "Inputs and spec", inputs))
    parts = [
        *page_head(f"thermovib sweep report: {Path(source).name}"),
        f"<h1>Sweep {escape(Path(source).name)}</h1>",
        f'<p class="meta">thermovib {escape(thermovib_version())} &middot; {len(frame)} designs &middot; spec hash '
        f"{escape(str(data['spec_hash'])[:16])} &middot; data: summary.json and the result file itself.</p>",
        "<nav><ol>"
        + "".join(f'<li><a href="#{key}">{escape(title)}</a></li>' for key, title, _ in sections)
        + "</ol></nav>",
    ]
    for key, title, body in sections:
        parts.append(f'<section id="{key}"><h2>{escape(title)}</h2>{body}</section>')
    parts.append("</body></html>")
    return "\n".join(parts)


def build_sweep_report(result: str | Path, out_dir: str | Path) -> Path:
    """Write the HTML report of a sweep result into ``out_dir`` (which must not exist or be empty).

    Parameters
    ----------
    result : str or Path
        A sweep result file (see :func:`thermovib.sweep.load`).
    out_dir : str or Path
        The report folder: ``index.html``, ``summary.json``, ``figures/*.png`` and ``*.svg``.

    Returns
    -------
    Path
        The report folder.

    Raises
    ------
    InputError
        If ``out_dir`` is a file or a non-empty folder (nothing is written), or ``result`` is not
        a sweep result.
    """
    target = Path(out_dir)
    if target.exists() and (not target.is_dir() or any(target.iterdir())):
        raise InputError(f"--out = {str(out_dir)!r}: exists and is not an empty folder; give a new or empty folder")
    frame = load(result)
    data = summary(frame)
    figures = _report_figures(frame)
    drawn = render_figures(((name, plot) for name, _, _, plot in figures), png_dpi=PNG_DPI)
    rendered = [(name, title, caption, files) for (name, title, caption, _), files in zip(figures, drawn)]
    target.parent.mkdir(parents=True, exist_ok=True)
    workspace = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.tmp-"))
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(workspace, 0o777 & ~umask)
        (workspace / "figures").mkdir()
        for name, _, _, files in rendered:
            (workspace / "figures" / f"{name}.png").write_bytes(files.png)
            (workspace / "figures" / f"{name}.svg").write_bytes(files.svg)
        (workspace / "summary.json").write_text(to_json(data) + "\n", encoding="utf-8")
        page = _page(frame, data, [(name, title, caption, files.png) for name, title, caption, files in rendered])
        (workspace / "index.html").write_text(page, encoding="utf-8")
        if target.exists():
            target.rmdir()  # empty, checked above
        os.replace(workspace, target)
    except BaseException:
        shutil.rmtree(workspace, ignore_errors=True)
        raise
    return target
