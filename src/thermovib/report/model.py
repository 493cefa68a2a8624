"""What a report is made of: sections, each with results, figures and an HTML body."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any

from thermovib.config import SolarArray
from thermovib.errors import InputError
from thermovib.plotting import Plot
from thermovib.report.html import escape
from thermovib.results import Table


@dataclass
class Figure:
    """One figure of the report: how to draw it and the table of the data behind it.

    ``draw`` makes the figure: a function of no argument returning the :class:`Plot` (a result's
    ``plot`` method, or a module-level function with its arguments bound by
    :func:`functools.partial`). It is pickled and called by the report's renderer process, so
    the figure is built there, beside the next step's computation, instead of in the report's
    process. Where that process is a fresh interpreter (not a fork: macOS, Windows, a report
    built off the main thread) the function's module must be importable there by name.
    """

    name: str
    title: str
    caption: str
    draw: Callable[[], Plot]
    table: Table


@dataclass
class Section:
    """What one analysis step contributes: results (to results.json), figures and HTML body."""

    key: str
    title: str
    results: dict[str, Any]
    figures: list[Figure] = field(default_factory=list)
    html: str = ""
    warnings: list[str] = field(default_factory=list)
    """Sentences the user must see (shown at the top of the report and in results.json)."""


class ReportError(RuntimeError):
    """An analysis step of the report failed; names the step."""

    def __init__(self, step: str, error: BaseException):
        super().__init__(f"report step '{step}' failed: {type(error).__name__}: {error}")
        self.step = step
        self.error = error


Step = tuple[str, str, Callable[[SolarArray, dict[str, Any]], Section]]
"""(key, progress title, function(array, results of the earlier steps) -> Section)."""


@dataclass(frozen=True)
class ReportOptions:
    """The settings of the report's analyses; the defaults reproduce the paper's figures.

    Every step reads them from ``context["options"]`` (the step signature stays
    ``step(array, context) -> Section``). Angles in degrees: these are the user's settings, shown
    in the report as given.

    Attributes
    ----------
    excitation_amplitude_deg : float
        Base rotation amplitude theta_0 of the cross-member scenario [deg] (Fig. 11: 5).
    excitation_frequency_ratio : float
        Excitation frequency q_1 / f_1 of the cross-member scenario [-] (Fig. 11: 0.95).
    excitation_damping_ratio : float
        Modal damping ratio of the forced response, Figs. 10 and 11 [-] (0.001).
    tolerance_deg : float
        Shadow tolerance band epsilon of the cross-member scenario [deg] (Fig. 11: 0.5).
    solar_angles_deg : tuple of float
        Solar inclinations theta_s of the flutter points [deg] (Fig. 12: 5 to 80).
    damping_ratios : tuple of float
        Damping ratios of the flutter boundaries and points [-] (Fig. 12: 0.02, 0.002, 0.0002).
    response_solar_angle_deg : float
        theta_s of the time-domain response [deg] (80).
    response_damping_ratio : float
        Damping ratio of the time-domain response [-] (0.002).
    response_duration_s : float
        Duration of the time-domain response [s] (1800).
    quick : bool
        Reduced resolution (coarser grids and FE meshes, looser integrator tolerance, shorter
        response) for smoke tests; the numbers are then not the report's published ones.
    """

    excitation_amplitude_deg: float = 5.0
    excitation_frequency_ratio: float = 0.95
    excitation_damping_ratio: float = 0.001
    tolerance_deg: float = 0.5
    solar_angles_deg: tuple[float, ...] = (5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0)
    damping_ratios: tuple[float, ...] = (0.02, 0.002, 0.0002)
    response_solar_angle_deg: float = 80.0
    response_damping_ratio: float = 0.002
    response_duration_s: float = 1800.0
    quick: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "solar_angles_deg", tuple(float(v) for v in self.solar_angles_deg))
        object.__setattr__(self, "damping_ratios", tuple(float(v) for v in self.damping_ratios))
        for name in ("excitation_amplitude_deg", "excitation_frequency_ratio", "tolerance_deg", "response_duration_s"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"{name} = {value!r}: must be a finite number > 0", field=name, value=value)
        for name in ("excitation_damping_ratio", "response_damping_ratio"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0 < value < 1):
                raise InputError(f"{name} = {value!r}: must be in (0, 1)", field=name, value=value)
        if not self.solar_angles_deg or not all(abs(v) < 90 for v in self.solar_angles_deg):
            raise InputError(
                f"solar_angles_deg = {list(self.solar_angles_deg)}: must be one or more angles in (-90, 90) deg",
                field="solar_angles_deg",
                value=list(self.solar_angles_deg),
            )
        if not self.damping_ratios or not all(0 < v < 1 for v in self.damping_ratios):
            raise InputError(
                f"damping_ratios = {list(self.damping_ratios)}: must be one or more values in (0, 1)",
                field="damping_ratios",
                value=list(self.damping_ratios),
            )
        if not abs(self.response_solar_angle_deg) < 90:
            raise InputError(
                f"response_solar_angle_deg = {self.response_solar_angle_deg!r}: must be in (-90, 90) deg",
                field="response_solar_angle_deg",
                value=self.response_solar_angle_deg,
            )

    def to_dict(self) -> dict[str, Any]:
        """The options as plain data (units in the keys)."""
        return {spec.name: getattr(self, spec.name) for spec in fields(self)}


def options_of(context: dict[str, Any]) -> ReportOptions:
    """The report options a step runs with (the defaults when a step is run on its own)."""
    options = context.get("options")
    return options if isinstance(options, ReportOptions) else ReportOptions()


def not_applicable(key: str, title: str, reason: str, results: dict[str, Any] | None = None) -> Section:
    """A section that does not apply to this case, saying why (``results["applicable"] = False``)."""
    data = {"applicable": False, "reason": reason, **(results or {})}
    return Section(key, title, data, html=f'<p class="not-applicable"><b>Not applicable:</b> {escape(reason)}.</p>')
