"""The critical value of one parameter: where the flutter margin reaches 1 or the truss buckles.

For one case field or analysis parameter p (:data:`thermovib.designs.PARAMETERS`) and a
criterion, :func:`critical_value` finds the p at which the criterion's margin m(p) crosses 1:

* ``"flutter"``: m = eta_cr / eta of Eq. (37) at the most severe listed condition
  (:mod:`thermovib.design.conditions`); m < 1 is thermal flutter;
* ``"buckling"``: m = P_cr / P, with P_cr the load at which the array buckles; m < 1 is buckled.
  With ``axial_load = "equilibrium"`` load and pull are one (P = 2 b F_x) and P_cr is the Euler
  load of Eq. (14); with ``"stated"`` P grows at the case's pull and P_cr is
  :func:`array_buckling_load` (the Euler load, or the static buckling of the cantilevered truss
  against the pull where that comes first). Either way m = 1 where the case's checks start
  refusing the design.

The case's preload rule holds for every candidate: with ``axial_load = "equilibrium"`` P follows
2 b F_x (and P cannot be the parameter); with ``"stated"`` P stays as given.

Method (every step on arrays of candidate designs, :func:`thermovib.evaluation.evaluate_designs`):

1. Scan: :data:`SCAN_POINTS` values over the range (geometric where it does not include 0)
   plus the start value (the base value, clipped into the range).
2. Cut: from the start value outwards the range ends at the first design that is invalid (its
   input check fails) or failed (an uncertified root); the boundary between the last good and
   the first bad value is refined as in 4, and the bad design's reason is reported.
3. Bracket: the sign change of m - 1 between neighbouring scanned values nearest the start value.
4. Refine: :data:`REFINE_POINTS` interior values per pass, keeping the sub-interval of the first
   sign change from the start side, until the bracket is narrower than :data:`TARGET_WIDTH`
   relative. The answer is certified: m - 1 has opposite signs at the two ends of the returned
   bracket, both evaluated, and the bracket is narrower than :data:`CERTIFIED_WIDTH` relative.

No sign change on the scan is an answer ("no crossing in the range", with the margin's extremes),
not an error. Two crossings closer than one scan step can be missed; the scan has
:data:`SCAN_POINTS` values, so on the default range (0.1x to 10x) a step is 3.7 %.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import RELATIONS, SolarArray, array_buckling_load, case_checks, degrees
from thermovib.design.conditions import Conditions, condition_outputs
from thermovib.designs import ANALYSIS_PARAMETERS, PARAMETERS, DesignBatch, check_parameter
from thermovib.errors import ConvergenceError, InputError
from thermovib.plotting import design as design_plots
from thermovib.results import Result, Table

CRITERIA = {
    "flutter": "flutter margin eta_cr/eta = 1 (Eq. 37)",
    "buckling": "axial load P = buckling load P_cr (Eq. 14, static buckling against 2 b F_x)",
}
"""The criteria :func:`critical_value` knows, and what their crossing is."""

DEFAULT_RANGE = (0.1, 10.0)
"""The default search range, as multiples of the base value."""

SCAN_POINTS = 129
"""Values of the first scan over the range."""

REFINE_POINTS = 32
"""Interior values per refinement pass (the bracket shrinks 33-fold per pass)."""

TARGET_WIDTH = 1e-8
"""Relative bracket width at which refinement stops."""

CERTIFIED_WIDTH = 1e-6
"""Relative bracket width below which a crossing is certified."""

MAX_PASSES = 60
"""Refinement passes before giving up (ConvergenceError)."""

MarginFunction = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]
"""values [SI] -> (margin [-], status, reason) of the candidate designs."""


@dataclass(frozen=True)
class CriticalValue(Result):
    """The value of a parameter at which a criterion is crossed (or why there is none in the range).

    Attributes
    ----------
    array : SolarArray
    parameter : str
        Dotted case field or analysis parameter (:data:`thermovib.designs.PARAMETERS`).
    criterion : {"flutter", "buckling"}
    conditions : Conditions
    preload : {"stated", "equilibrium"}
    base_value : float
        The parameter's value in the case (or of the most severe listed condition) [SI].
    margin_at_base : float
        The criterion's margin of the base design [-] (inf where eta <= 0).
    critical_value : float or None
        The crossing [SI]; None if there is none in the searched range.
    bracket : tuple of float or None
        Values [SI] across which m - 1 changes sign, narrower than :data:`CERTIFIED_WIDTH` relative.
    bracket_margins : tuple of float or None
        The margins at the two ends of ``bracket`` [-].
    requested_range, searched_range : tuple of float
        The range asked for and the part of it searched after the cuts [SI].
    cut_below, cut_above : str or None
        The reason of the first bad design below / above the start value, if the range was cut.
    crossings : int
        Sign changes of m - 1 found on the scan.
    reason : str
        Why there is no crossing ("" if there is one).
    values, margins : numpy.ndarray
        The scanned values [SI] that were good, and their margins [-].
    omega0_error_at_critical : float or None
        omega_0 / omega_1 - 1 of the design at the critical value (flutter criterion): the error of
        the single-mode frequency of Eq. (31a) that its margin rests on; None without a crossing.
    """

    array: SolarArray = field(repr=False)
    parameter: str
    criterion: str
    conditions: Conditions
    preload: str
    base_value: float
    margin_at_base: float
    critical_value: float | None
    bracket: tuple[float, float] | None
    bracket_margins: tuple[float, float] | None
    requested_range: tuple[float, float]
    searched_range: tuple[float, float]
    cut_below: str | None
    cut_above: str | None
    crossings: int
    reason: str
    values: np.ndarray = field(repr=False)
    margins: np.ndarray = field(repr=False)
    omega0_error_at_critical: float | None = None

    @property
    def unit(self) -> str:
        """The unit of the parameter in outputs ("deg" for angles)."""
        unit = PARAMETERS[self.parameter]["unit"]
        return "deg" if unit == "rad" else unit

    def shown(self, value: float | None) -> float | None:
        """A value [SI] in the output unit (degrees for angles)."""
        if value is None:
            return None
        return degrees(value) if PARAMETERS[self.parameter]["unit"] == "rad" else value

    @property
    def ratio_to_base(self) -> float | None:
        """critical_value / base_value [-] (None without a crossing or for a zero base)."""
        if self.critical_value is None or self.base_value == 0:
            return None
        return self.critical_value / self.base_value

    @property
    def relative_width(self) -> float | None:
        """Bracket width over the larger magnitude of its ends [-]."""
        if self.bracket is None:
            return None
        return _relative_width(*self.bracket)

    def _conditions(self) -> dict[str, Any]:
        """The conditions, and for a searched condition (theta_s, zeta) what its listed values mean."""
        conditions = {**self.conditions.to_dict(), "used": self.criterion == "flutter", "searched": None}
        symbol = SEARCHED_CONDITIONS.get(self.parameter)
        if symbol is not None:
            conditions["searched"] = self.parameter
            conditions["rule"] = (
                f"each design at its own {symbol} and the most severe other listed condition; the listed "
                f"{symbol} values only give the case value, the most severe of them"
            )
        return conditions

    def summary(self) -> dict[str, Any]:
        """The answer and its certificate (values in the parameter's output unit)."""
        return {
            "parameter": self.parameter,
            "unit": self.unit,
            "criterion": self.criterion,
            "criterion_description": CRITERIA[self.criterion],
            "critical_value": self.shown(self.critical_value),
            "bracket": None if self.bracket is None else [self.shown(value) for value in self.bracket],
            "bracket_margins": None if self.bracket_margins is None else list(self.bracket_margins),
            "relative_width": self.relative_width,
            "certified": self.bracket is not None,
            "base_value": self.shown(self.base_value),
            "ratio_to_base": self.ratio_to_base,
            "margin_at_base": self.margin_at_base,
            "conditions": self._conditions(),
            "preload": self.preload,
            "range": {
                "requested": [self.shown(value) for value in self.requested_range],
                "searched": [self.shown(value) for value in self.searched_range],
                "cut_below": self.cut_below,
                "cut_above": self.cut_above,
            },
            "crossings_on_scan": self.crossings,
            "reason": self.reason,
            "omega0_error_at_critical": self.omega0_error_at_critical,
        }

    def details(self) -> dict[str, Any]:
        """The scan: every good value and its margin."""
        return {"scan": {"values": [self.shown(value) for value in self.values], "margins": self.margins.tolist()}}

    def to_table(self) -> Table:
        """The scanned values and margins."""
        name = self.parameter.replace(".", "_")
        unit = self.unit
        return Table.of(
            [
                (f"{name}_{unit.replace('/', '_per_').replace(' ', '_')}" if unit else name, unit, self.parameter),
                ("margin", "", "eta_cr/eta" if self.criterion == "flutter" else "P_cr/P"),
            ],
            [[self.shown(value) for value in self.values], self.margins],
        )

    def plot(self, ax: Any = None) -> Any:
        """The margin against the parameter, the line m = 1 and the crossing marked."""
        return design_plots.plot_critical(self, ax=ax)


def _relative_width(low: float, high: float) -> float:
    scale = max(abs(low), abs(high))
    return abs(high - low) / scale if scale > 0 else 0.0


def critical_value(
    array: SolarArray,
    parameter: str,
    *,
    criterion: str = "flutter",
    solar_angles: Any = None,
    damping_ratios: Any = None,
    cant_angle: float | None = None,
    search_range: tuple[float, float] | None = None,
) -> CriticalValue:
    """The value of ``parameter`` at which ``criterion`` is crossed, bracketed and certified.

    Parameters
    ----------
    array : SolarArray
        The base case (its preload rule applies to every candidate).
    parameter : str
        A key of :data:`thermovib.designs.PARAMETERS` (``"truss.length"``, ``"damping_ratio"``...).
    criterion : {"flutter", "buckling"}, optional
        See :data:`CRITERIA`.
    solar_angles : float, sequence of float or "worst"
        theta_s [rad] of the conditions (needed for ``"flutter"``).
    damping_ratios : float or sequence of float
        zeta [-] of the conditions (needed for ``"flutter"``).
    cant_angle : float, optional
        gamma [rad] for every design; default the case's.
    search_range : (float, float), optional
        Values [SI units, radians] to search in; default 0.1 to 10 times the base value.

    Returns
    -------
    CriticalValue

    Raises
    ------
    InputError
        An unknown parameter or criterion, a bad range, a base value of 0 without a range, the
        axial load as parameter with ``preload = "equilibrium"``, or a bad start design.
    ConvergenceError
        If a design inside the bracket fails, so that the crossing cannot be certified.

    Examples
    --------
    >>> import math
    >>> from thermovib import load_case
    >>> found = critical_value(load_case("ssf"), "truss.length", solar_angles=math.radians(80),
    ...                        damping_ratios=0.002, cant_angle=0.0)
    >>> round(found.critical_value)
    221
    """
    _check_question(array, parameter, criterion)
    conditions = _question_conditions(criterion, solar_angles, damping_ratios, cant_angle)
    margin = (
        _flutter_margins(array, parameter, conditions)
        if criterion == "flutter"
        else _buckling_margins(array, parameter)
    )
    base = _base_value(array, parameter, conditions, criterion)
    low, high = _range(parameter, base, search_range)
    start = min(max(base, low), high)
    base_margin, base_status, base_reason = margin(np.array([base]))
    if base_status[0] != "ok":
        raise ConvergenceError(f"the base design could not be evaluated: {base_reason[0]}")
    scan = _Scan.run(margin, low, high, start, lambda value: _format(parameter, value))
    common: dict[str, Any] = {
        "array": array,
        "parameter": parameter,
        "criterion": criterion,
        "conditions": conditions,
        "preload": array.preload,
        "base_value": base,
        "margin_at_base": float(base_margin[0]),
        "requested_range": (low, high),
        "searched_range": (float(scan.values[0]), float(scan.values[-1])),
        "cut_below": scan.cut_below,
        "cut_above": scan.cut_above,
        "values": scan.values,
        "margins": scan.margins,
    }
    changes = np.flatnonzero((scan.margins[:-1] < 1.0) != (scan.margins[1:] < 1.0))
    if changes.size == 0:
        return CriticalValue(
            **common,
            critical_value=None,
            bracket=None,
            bracket_margins=None,
            crossings=0,
            reason=_no_crossing(scan, parameter),
        )
    nearest = changes[np.argmin([_distance(scan.values[k], scan.values[k + 1], start) for k in changes])]
    ends = (float(scan.values[nearest]), float(scan.values[nearest + 1]))
    end_margins = (float(scan.margins[nearest]), float(scan.margins[nearest + 1]))
    if ends[1] <= start:  # refine from the side nearer the start value
        ends, end_margins = ends[::-1], end_margins[::-1]
    bracket, bracket_margins = _refine_crossing(margin, ends, end_margins)
    ordered = sorted(zip(bracket, bracket_margins))
    bracket, bracket_margins = (ordered[0][0], ordered[1][0]), (ordered[0][1], ordered[1][1])
    critical = _interpolate(bracket, bracket_margins)
    return CriticalValue(
        **common,
        critical_value=critical,
        bracket=bracket,
        bracket_margins=bracket_margins,
        crossings=int(changes.size),
        reason="",
        omega0_error_at_critical=_omega0_error(array, parameter, conditions, critical)
        if criterion == "flutter"
        else None,
    )


def _omega0_error(array: SolarArray, parameter: str, conditions: Conditions, value: float) -> float | None:
    """omega_0 / omega_1 - 1 of the design with ``parameter`` = ``value`` (None if it cannot be evaluated)."""
    found = condition_outputs(array, {parameter: np.array([value])}, conditions, outputs=("flexural_hz", "omega0"))
    if found.status[0] != "ok":
        return None
    return float(found.columns["omega0"][0] / (2.0 * math.pi * found.columns["flexural_1_hz"][0]) - 1.0)


def _check_question(array: SolarArray, parameter: str, criterion: str) -> None:
    """Refuse an unknown parameter or criterion, and the load as parameter in equilibrium."""
    if parameter not in PARAMETERS:
        raise InputError(
            f"parameter = {parameter!r}: unknown; allowed: {', '.join(PARAMETERS)}",
            field="parameter",
            value=parameter,
            allowed=f"must be one of {', '.join(PARAMETERS)}",
        )
    validation.choice(criterion, "criterion", CRITERIA)
    if array.preload == "equilibrium" and parameter == "truss.axial_load":
        raise InputError(
            "truss.axial_load: cannot be the parameter with preload = 'equilibrium' (P = 2 b F_x); "
            "vary blanket.tension_x or blanket.width, or state the axial load in the case",
            field="parameter",
            value=parameter,
            allowed="a parameter other than truss.axial_load (P follows 2 b F_x in equilibrium)",
        )


def _question_conditions(criterion: str, solar_angles: Any, damping_ratios: Any, cant_angle: Any) -> Conditions:
    """The checked conditions; the buckling criterion needs none (no solar angle or damping enters it)."""
    if criterion == "flutter" and (solar_angles is None or damping_ratios is None):
        raise InputError("solar_angles and damping_ratios: needed for the flutter criterion", field="solar_angle")
    if solar_angles is None and damping_ratios is None:
        gamma = cant_angle if cant_angle is None else check_parameter("truss.cant_angle", cant_angle)
        return Conditions((), (), gamma)
    return Conditions.of(
        solar_angles=0.0 if solar_angles is None else solar_angles,
        damping_ratios=0.5 if damping_ratios is None else damping_ratios,
        cant_angle=cant_angle,
    )


def _flutter_margins(array: SolarArray, parameter: str, conditions: Conditions) -> MarginFunction:
    def margin(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        found = condition_outputs(array, {parameter: values}, conditions, outputs=("flutter_margin",))
        return found.columns["flutter_margin"], found.status, found.reason

    return margin


_BUCKLING_RELATIONS = (RELATIONS["euler_load"], RELATIONS["static_stability"])


def _buckling_margins(array: SolarArray, parameter: str) -> MarginFunction:
    def margin(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        batch = DesignBatch.from_case(array, {parameter: values})
        # The buckling relations are what the margin measures; every other check still applies.
        checks = [check for check in case_checks(batch.derived) if check.relation not in _BUCKLING_RELATIONS]
        checks += validation.field_checks(
            {name: meta for name, meta in ANALYSIS_PARAMETERS.items() if name in batch.values}
        )
        verdicts = validation.verdicts(checks, batch.values, batch.size)
        pull = 2.0 * batch["blanket.width"] * batch["blanket.tension_x"]
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            load = array_buckling_load(  # derived: P = 2 b F_x, load and pull grow together
                batch["truss.length"], batch["truss.flexural_stiffness"], pull, equilibrium=bool(batch.derived)
            )
            result = np.where(verdicts.invalid, np.nan, load / batch["truss.axial_load"])
        status = np.where(verdicts.invalid, "invalid", "ok").astype(object)
        reason = np.where(verdicts.invalid, verdicts.reason, "").astype(object)
        return result, status, reason

    return margin


SEARCHED_CONDITIONS = {"solar_angle": "theta_s", "damping_ratio": "zeta"}
"""Analysis parameters that can be the searched parameter, and their symbols."""


def _base_value(array: SolarArray, parameter: str, conditions: Conditions, criterion: str) -> float:
    if parameter in ANALYSIS_PARAMETERS:
        if criterion != "flutter":
            raise InputError(
                f"parameter = {parameter!r}: the buckling criterion does not depend on it",
                field="parameter",
                value=parameter,
                allowed="a case field for the buckling criterion",
            )
        if parameter == "solar_angle" and conditions.worst:
            raise InputError(
                "solar_angle: cannot be the parameter while the solar angle is 'worst'",
                field="solar_angle",
                value="worst",
                allowed="give solar angles, not 'worst', when solar_angle is the parameter",
            )
        severe = condition_outputs(array, {}, conditions, outputs=("flutter_margin",))
        if not severe.ok[0]:
            raise ConvergenceError(f"the base design could not be evaluated: {severe.reason[0]}")
        return float(severe.solar_angle[0] if parameter == "solar_angle" else severe.damping_ratio[0])
    if parameter == "truss.cant_angle" and conditions.cant_angle is not None:
        return conditions.cant_angle
    return float(array.values()[parameter])


def _range(parameter: str, base: float, search_range: tuple[float, float] | None) -> tuple[float, float]:
    if search_range is None:
        if base == 0:
            raise InputError(
                f"{parameter} = 0 in the case: the default range (0.1 to 10 times the case value) is empty; "
                "give a search range"
            )
        ends = sorted((DEFAULT_RANGE[0] * base, DEFAULT_RANGE[1] * base))
        return float(ends[0]), float(ends[1])
    try:
        low, high = (validation.number(value, "search_range") for value in search_range)
    except (TypeError, ValueError):
        raise InputError("search_range: must be two numbers (LO, HI)", field="search_range") from None
    if not low < high:
        raise InputError(
            f"search_range = ({low:g}, {high:g}): must have LO < HI",
            field="search_range",
            value=(low, high),
            allowed="must have LO < HI",
        )
    return low, high


def _spaced(low: float, high: float, count: int) -> np.ndarray:
    if low > 0:
        return np.geomspace(low, high, count)
    if high < 0:
        return -np.geomspace(-low, -high, count)
    return np.linspace(low, high, count)


def _distance(low: float, high: float, start: float) -> float:
    if low <= start <= high or high <= start <= low:
        return 0.0
    nearer = low if abs(low - start) < abs(high - start) else high
    if nearer * start > 0:
        return abs(math.log(nearer / start))
    return abs(nearer - start) / max(abs(start), abs(nearer))


def _interpolate(bracket: tuple[float, float], margins: tuple[float, float]) -> float:
    """The zero of log(margin), linear between the bracket's ends (the midpoint if that is undefined)."""
    (low, high), (m_low, m_high) = bracket, margins
    if m_low > 0 and m_high > 0 and math.isfinite(m_low) and math.isfinite(m_high) and m_low != m_high:
        fraction = math.log(m_low) / (math.log(m_low) - math.log(m_high))
        return low + min(max(fraction, 0.0), 1.0) * (high - low)
    return 0.5 * (low + high)


def _refine_crossing(
    margin: MarginFunction, ends: tuple[float, float], end_margins: tuple[float, float]
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Shrink ``ends`` (first one nearer the start value) around the first sign change of m - 1."""
    near, far = ends
    m_near, m_far = end_margins
    for _ in range(MAX_PASSES):
        if _relative_width(near, far) <= TARGET_WIDTH:
            break
        interior = np.linspace(near, far, REFINE_POINTS + 2)[1:-1]
        margins, status, reason = margin(interior)
        bad = np.flatnonzero(status != "ok")
        if bad.size:
            raise ConvergenceError(
                f"the design at {interior[bad[0]]:.9g} inside the bracket [{min(near, far):.9g}, "
                f"{max(near, far):.9g}] could not be evaluated ({reason[bad[0]]}); the crossing is not certified"
            )
        values = np.concatenate(([near], interior, [far]))
        margins = np.concatenate(([m_near], margins, [m_far]))
        change = int(np.flatnonzero((margins[:-1] < 1.0) != (margins[1:] < 1.0))[0])
        near, far, m_near, m_far = values[change], values[change + 1], margins[change], margins[change + 1]
    if (m_near < 1.0) == (m_far < 1.0) or _relative_width(near, far) >= CERTIFIED_WIDTH:
        raise ConvergenceError(
            f"the crossing could not be certified: bracket [{near:.9g}, {far:.9g}] with margins {m_near:.6g}, "
            f"{m_far:.6g} after {MAX_PASSES} passes"
        )
    return (float(near), float(far)), (float(m_near), float(m_far))


@dataclass(frozen=True)
class _Scan:
    """The good part of the scan around the start value, with the reasons of the cuts."""

    values: np.ndarray
    margins: np.ndarray
    cut_below: str | None
    cut_above: str | None

    @classmethod
    def run(cls, margin: MarginFunction, low: float, high: float, start: float, show: Callable[[float], str]) -> _Scan:
        values = np.unique(np.concatenate((_spaced(low, high, SCAN_POINTS), [start])))
        margins, status, reason = margin(values)
        good = status == "ok"
        index = int(np.searchsorted(values, start))
        if not good[index]:
            raise InputError(
                f"the search range starts at an invalid design, {show(start)} (the end nearest the case value): "
                f"{reason[index]}"
            )
        first, last = index, index
        while first > 0 and good[first - 1]:
            first -= 1
        while last < values.size - 1 and good[last + 1]:
            last += 1
        kept_values, kept_margins = list(values[first : last + 1]), list(margins[first : last + 1])
        cuts: list[str | None] = [None, None]
        for side, inside, outside in ((0, first, first - 1), (1, last, last + 1)):
            if 0 <= outside < values.size:
                value, value_margin, cuts[side] = _refine_cut(
                    margin, (values[inside], margins[inside]), values[outside], reason[outside], status[outside], show
                )
                if value == values[inside]:
                    continue
                if side == 0:
                    kept_values.insert(0, value)
                    kept_margins.insert(0, value_margin)
                else:
                    kept_values.append(value)
                    kept_margins.append(value_margin)
        return cls(np.array(kept_values, dtype=float), np.array(kept_margins, dtype=float), cuts[0], cuts[1])


def _refine_cut(
    margin: MarginFunction,
    inside: tuple[float, float],
    outside: float,
    reason: str,
    status: str,
    show: Callable[[float], str],
) -> tuple[float, float, str]:
    """The last good value before ``outside`` to :data:`TARGET_WIDTH`, its margin and the bad design's reason."""
    good, good_margin = inside
    bad, bad_reason, bad_status = outside, reason, status
    for _ in range(MAX_PASSES):
        if _relative_width(good, bad) <= TARGET_WIDTH:
            break
        interior = np.linspace(good, bad, REFINE_POINTS + 2)[1:-1]
        margins, statuses, reasons = margin(interior)
        failing = np.flatnonzero(statuses != "ok")
        stop = int(failing[0]) if failing.size else interior.size
        if stop > 0:
            good, good_margin = float(interior[stop - 1]), float(margins[stop - 1])
        if failing.size:
            bad, bad_reason, bad_status = float(interior[stop]), reasons[stop], statuses[stop]
    return good, good_margin, f"{bad_status} beyond {show(good)}: {bad_reason}"


def _format(parameter: str, value: float) -> str:
    """``parameter = value unit`` as messages show it (angles in degrees)."""
    unit = PARAMETERS[parameter]["unit"]
    shown = f"{math.degrees(value):.9g} deg" if unit == "rad" else f"{value:.9g} {unit}".rstrip()
    return f"{parameter} = {shown}"


def _no_crossing(scan: _Scan, parameter: str) -> str:
    margins = scan.margins
    above = bool(np.all(margins >= 1.0))
    where = int(np.argmin(margins)) if above else int(np.argmax(margins))
    return (
        f"no crossing in the searched range, {_format(parameter, scan.values[0])} to "
        f"{_format(parameter, scan.values[-1]).split(' = ', 1)[1]}: the margin stays {'above' if above else 'below'} 1 "
        f"({'smallest' if above else 'largest'} {margins[where]:.6g} at {_format(parameter, scan.values[where])})"
    )
