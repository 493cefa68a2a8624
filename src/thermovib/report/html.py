"""The self-contained HTML page of the report: inline CSS, figures embedded as data URIs."""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path
from typing import Any

from thermovib.config import SolarArray, degrees, field_table
from thermovib.results import thermovib_version

STYLESHEET = """
body { font-family: -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 1100px; padding: 1.5em; color: #1b1f24; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccd; padding-bottom: 0.2em; margin-top: 2em; }
.table-scroll { overflow-x: auto; max-width: 100%; margin: 0.8em 0; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #ccd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eef1f6; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #e3e6ea; }
pre, code { white-space: pre-wrap; overflow-wrap: anywhere; } td, th { overflow-wrap: anywhere; }
figcaption { font-size: 0.9em; color: #444; } .meta { color: #555; font-size: 0.9em; }
pre { background: #f6f8fa; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
.agrees { color: #116329; font-weight: 600; } .differs { color: #9a6700; font-weight: 600; }
.not-applicable { background: #fff8e6; border-left: 4px solid #c58a00; padding: 0.6em 1em; }
.warning { background: #fff1f0; border-left: 4px solid #c0392b; padding: 0.6em 1em; margin: 0.6em 0; }
.verdict { background: #eef6ee; border-left: 4px solid #2e7d32; padding: 0.8em 1em; font-size: 1.05em; }
@media (max-width: 600px) { body { padding: 0.7em; } h1 { font-size: 1.3em; } }
.conclusion { background: #f3f7ff; border-left: 4px solid #3b6fd4; padding: 0.6em 1em; margin: 0.6em 0; }
"""


def page_head(title: str) -> list[str]:
    """The opening of every thermovib HTML page: charset, phone viewport, ``title``, the stylesheet."""
    return [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{escape(title)}</title>",
        f"<style>{STYLESHEET}</style></head><body>",
    ]


def escape(value: Any) -> str:
    """``value`` as HTML text."""
    return html.escape(str(value), quote=True)


def number(value: Any, digits: int = 6) -> str:
    """A number for display: general format with ``digits`` significant figures."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "unbounded" if value > 0 else "-unbounded"
        return f"{value:.{digits}g}"
    return escape(value)


def table(headers: list[str], rows: list[list[Any]], numeric: set[int] | None = None) -> str:
    """An HTML table; cells of the ``numeric`` columns are right-aligned."""
    numeric = numeric or set()
    head = "".join(f"<th>{escape(h)}</th>" for h in headers)
    body = []
    for row in rows:
        cells = []
        for index, cell in enumerate(row):
            css = ' class="num"' if index in numeric else ""
            cells.append(f"<td{css}>{cell}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (
        f'<div class="table-scroll"><table><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody></table></div>'
    )


def _figure_html(name: str, title: str, caption: str, folder: Path) -> str:
    encoded = base64.b64encode((folder / f"{name}.png").read_bytes()).decode("ascii")
    return (
        f'<figure id="fig-{escape(name)}" data-figure="{escape(name)}">'
        f'<a href="figures/{escape(name)}.svg" title="open the scalable figure (SVG)">'
        f'<img alt="{escape(title)}" src="data:image/png;base64,{encoded}"></a>'
        f"<figcaption><b>{escape(title)}.</b> {escape(caption)} "
        f'Files: <a href="figures/{escape(name)}.png">PNG</a>, <a href="figures/{escape(name)}.svg">SVG</a>, '
        f'<a href="figures/{escape(name)}.csv">CSV</a> (data).</figcaption></figure>'
    )


def inputs_html(array: SolarArray) -> str:
    """The table of every input of the case, with its provenance."""
    rows = []
    for row in field_table(array):
        value, unit = row["value"], row["unit"]
        if unit == "rad":
            value, unit = degrees(value), "deg"
        rows.append(
            [
                escape(f"{row['section']}.{row['name']}"),
                escape(row["symbol"]),
                number(value),
                escape(unit or "-"),
                escape(row["description"]),
            ]
        )
    provenance = f"<pre>{escape(array.provenance)}</pre>" if array.provenance else "<p>No provenance given.</p>"
    return (
        f"<p>{escape(array.description)}</p>"
        + table(["field", "symbol", "value", "unit", "description"], rows, numeric={2})
        + "<h3>Provenance</h3>"
        + provenance
    )


def differences_html(derived: dict[str, Any]) -> str:
    """The table of the fields in which the case differs from the preset it derives from."""
    preset, differences = derived["preset"], derived["differences"]
    if preset is None:
        return "<p>This case does not derive from an embedded preset.</p>"
    if not differences:
        return f"<p>This case is the <code>{escape(preset)}</code> preset, unchanged.</p>"
    rows = [
        [
            escape(row["field"]),
            number(row["preset"]),
            number(row["case"]),
            escape(row["unit"] or "-"),
            number(row["change_percent"], 3),
        ]
        for row in differences
    ]
    return (
        f"<h3>Changes from the <code>{escape(preset)}</code> preset</h3>"
        f"<p>{len(differences)} field{'s differ' if len(differences) != 1 else ' differs'} from the preset; every other "
        "input is the preset's.</p>"
        + table(["field", "preset", "this case", "unit", "change [%]"], rows, numeric={1, 2, 4})
    )


def render_page(
    array: SolarArray,
    sections,
    files: dict[str, dict[str, str]],
    figures_folder: Path,
    *,
    name: str | None = None,
    verdict: str = "",
    warnings: list[str] | None = None,
    run: dict[str, Any] | None = None,
) -> str:
    """The self-contained HTML page of the report (figures as data URIs, linked to their SVG files).

    ``name`` titles the report (default the case's), ``verdict`` is the one-paragraph outcome shown
    first, ``warnings`` are shown above it, ``run`` is the provenance of the run (date, command line,
    input hash).
    """
    title = name or array.name
    run = run or {}
    meta = [f"thermovib {escape(run.get('thermovib_version', thermovib_version()))}"]
    if run.get("date_utc"):
        meta.append(f"run {escape(run['date_utc'])}")
    if run.get("command_line"):
        meta.append(f"command <code>{escape(run['command_line'])}</code>")
    if run.get("inputs_sha256"):
        meta.append(f"inputs SHA-256 <code>{escape(run['inputs_sha256'][:16])}</code>&hellip;")
    parts = [
        *page_head(f"thermovib report: {title}"),
        f"<h1>Thermally induced vibrations of {escape(title)}</h1>",
        f'<p class="meta">{" &middot; ".join(meta)}</p>',
        '<p class="meta">Every analysis of E. A. Thornton, G. P. Chini and D. W. Gulik (1995), '
        "&ldquo;Thermally Induced Vibrations of a Self-Shadowed Split-Blanket Solar Array&rdquo;, recomputed for "
        "this case. All values in SI units unless marked. Data: results.json and figures/*.csv.</p>",
    ]
    parts += [f'<p class="warning"><b>Warning:</b> {escape(text)}.</p>' for text in warnings or []]
    if verdict:
        parts.append(f'<p class="verdict" id="verdict">{escape(verdict)}</p>')
    parts.append(
        "<nav><ol>"
        + "".join(f'<li><a href="#{escape(s.key)}">{escape(s.title)}</a></li>' for s in sections)
        + "</ol></nav>"
    )
    for section in sections:
        parts.append(f'<section id="{escape(section.key)}"><h2>{escape(section.title)}</h2>')
        parts.append(section.html)
        for item in section.figures:
            parts.append(_figure_html(item.name, item.title, item.caption, figures_folder))
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts)
