"""What a report is made of: sections, each with results, figures and an HTML body."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from thermovib.config import SolarArray
from thermovib.plotting import Plot
from thermovib.results import Table


@dataclass
class Figure:
    """One figure of the report: the drawing and the table of the data behind it."""

    name: str
    title: str
    caption: str
    plot: Plot
    table: Table


@dataclass
class Section:
    """What one analysis step contributes: results (to results.json), figures and HTML body."""

    key: str
    title: str
    results: dict[str, Any]
    figures: list[Figure] = field(default_factory=list)
    html: str = ""


class ReportError(RuntimeError):
    """An analysis step of the report failed; names the step."""

    def __init__(self, step: str, error: BaseException):
        super().__init__(f"report step '{step}' failed: {type(error).__name__}: {error}")
        self.step = step
        self.error = error


Step = tuple[str, str, Callable[[SolarArray, dict[str, Any]], Section]]
"""(key, progress title, function(array, results of the earlier steps) -> Section)."""
