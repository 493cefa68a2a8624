"""The self-contained HTML page of the report: inline CSS, figures embedded as data URIs."""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path
from typing import Any

from thermovib.config import SolarArray, field_table
from thermovib.results import thermovib_version

_STYLE = """
body { font-family: -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 1100px; padding: 1.5em; color: #1b1f24; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccd; padding-bottom: 0.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eef1f6; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #e3e6ea; }
figcaption { font-size: 0.9em; color: #444; } .meta { color: #555; font-size: 0.9em; }
pre { background: #f6f8fa; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
.agrees { color: #116329; font-weight: 600; } .differs { color: #9a6700; font-weight: 600; }
.conclusion { background: #f3f7ff; border-left: 4px solid #3b6fd4; padding: 0.6em 1em; margin: 0.6em 0; }
"""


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
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _figure_html(name: str, title: str, caption: str, folder: Path) -> str:
    encoded = base64.b64encode((folder / f"{name}.png").read_bytes()).decode("ascii")
    return (
        f'<figure id="fig-{escape(name)}" data-figure="{escape(name)}">'
        f'<img alt="{escape(title)}" src="data:image/png;base64,{encoded}">'
        f"<figcaption><b>{escape(title)}.</b> {escape(caption)} "
        f"Files: figures/{escape(name)}.png, .svg, .csv.</figcaption></figure>"
    )


def inputs_html(array: SolarArray) -> str:
    """The table of every input of the case, with its provenance."""
    rows = []
    for row in field_table(array):
        value, unit = row["value"], row["unit"]
        if unit == "rad":
            value, unit = math.degrees(value), "deg"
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


def render_page(array: SolarArray, sections, files: dict[str, dict[str, str]], figures_folder: Path) -> str:
    """The self-contained HTML page of the report (figures as data URIs)."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>thermovib report: {escape(array.name)}</title>",
        f"<style>{_STYLE}</style></head><body>",
        f"<h1>Thermally induced vibrations of {escape(array.name)}</h1>",
        f'<p class="meta">thermovib {escape(thermovib_version())} &middot; every analysis of Thornton, Chini &amp; Gulik (1995), '
        "&ldquo;Thermally Induced Vibrations of a Self-Shadowed Split-Blanket Solar Array&rdquo;, recomputed for "
        "this case. All values in SI units unless marked. Data: results.json and figures/*.csv.</p>",
        "<nav><ol>"
        + "".join(f'<li><a href="#{escape(s.key)}">{escape(s.title)}</a></li>' for s in sections)
        + "</ol></nav>",
    ]
    for section in sections:
        parts.append(f'<section id="{escape(section.key)}"><h2>{escape(section.title)}</h2>')
        parts.append(section.html)
        for item in section.figures:
            parts.append(_figure_html(item.name, item.title, item.caption, figures_folder))
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts)
