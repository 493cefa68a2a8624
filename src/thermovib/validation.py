"""Input checks written once, evaluated elementwise.

Every input of every analysis is checked by one *rule* (the range of a single field) or one
*relation* (a law linking several fields, e.g. the axial load below the Euler load). Rules and
relations work on plain floats and on arrays of designs alike, so the same check serves

* a single design (a :class:`~thermovib.config.SolarArray`, an analysis parameter): the first
  violated check is raised as :class:`~thermovib.errors.InputError`, carrying the field name;
* a batch of designs (:class:`~thermovib.designs.DesignBatch`): every design gets its first
  violated check as a one-line reason, and the others are evaluated.

Messages name the field, the value (angles in degrees) and what is allowed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermovib.errors import InputError
from thermovib.text import escape

Values = Mapping[str, Any]
"""Inputs by dotted name (``"truss.length"``), as floats or arrays of designs [SI units]."""


MAGNITUDE = (1e-9, 1e15)
"""Smallest and largest magnitude of a bounded quantity [SI units]: the model squares and multiplies
its inputs (frequencies to the fourth power, products of stiffnesses and lengths), and beyond the
largest its arithmetic leaves double precision. The smallest applies to the dimensions the model
divides by (lengths, widths, the longerons' heat capacity, the sun's radius and distance); masses
and tensions may go to zero (the limits the mode tests take)."""


@dataclass(frozen=True)
class Rule:
    """The allowed range of one field: an elementwise predicate and its wording.

    A rule with ``bounds`` (low, high) also requires the value to lie in [low, high] (0 is exempt
    from a low bound of 0), worded apart from the rule itself.
    """

    allows: Callable[[Any], Any]
    allowed: str
    bounds: tuple[float, float] | None = None

    def admits(self, value: Any) -> Any:
        """Elementwise: the value satisfies the rule and its bounds."""
        ok = self.allows(value)
        if self.bounds is not None:
            ok = ok & (value >= self.bounds[0]) & (value <= self.bounds[1])
        return ok

    def wording(self, value: Any) -> str:
        """What is allowed, for a value that fails the rule."""
        if self.bounds is not None and bool(self.allows(value)):
            low, high = self.bounds
            reach = f"in [{low:g}, {high:g}]" if low > 0 else f"<= {high:g}"
            return f"must be {reach} (SI units; beyond, the model's arithmetic overflows double precision)"
        return self.allowed


def _positive(value):
    return value > 0


def _nonnegative(value):
    return value >= 0


def _fraction(value):
    return (value > 0) & (value <= 1)


def _angle(value):
    return np.abs(value) < 0.5 * math.pi


def _open_unit(value):
    return (value > 0) & (value < 1)


def _closed_unit(value):
    return (value >= 0) & (value <= 1)


RULES: dict[str, Rule] = {
    "positive": Rule(_positive, "must be > 0"),
    "nonnegative": Rule(_nonnegative, "must be >= 0"),
    "positive_quantity": Rule(_positive, "must be > 0", bounds=(0.0, MAGNITUDE[1])),
    "nonnegative_quantity": Rule(_nonnegative, "must be >= 0", bounds=(0.0, MAGNITUDE[1])),
    "positive_dimension": Rule(_positive, "must be > 0", bounds=MAGNITUDE),
    "fraction": Rule(_fraction, "must be in (0, 1]"),
    "angle": Rule(_angle, "must be in (-90, 90) deg"),
    "damping": Rule(_open_unit, "must be in (0, 1)"),
    "shadow_factor": Rule(_closed_unit, "must be in [0, 1]"),
}
"""Field ranges by name; each field's metadata names its rule."""


def format_value(value: float, unit: str) -> str:
    """A value as a message shows it: angles [rad] in degrees, others with their SI unit."""
    if unit == "rad":
        return f"{math.degrees(value):.6g} deg"
    return f"{value:.6g} {unit}".rstrip()


def shown(value: Any) -> str:
    """``value`` as a message echoes it: integers of more than 20 digits as 1.234e+399, text cut to 80
    characters with control characters escaped."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and abs(int(value)) >= 10**20:
        digits = str(abs(int(value)))
        return f"{'-' if value < 0 else ''}{digits[0]}.{digits[1:4]}e+{len(digits) - 1}"
    text = escape(repr(value))
    return text if len(text) <= 80 else text[:77] + "..."


def number(value: Any, name: str) -> float:
    """``value`` as a float if it is a finite real number (not a bool); else InputError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(
            f"{name} = {shown(value)}: must be a number", field=name, value=value, allowed="must be a number"
        )
    try:
        result = float(value)
    except OverflowError:
        raise InputError(
            f"{name} = {shown(value)}: must be a finite number",
            field=name,
            value=shown(value),
            allowed="must be a finite number",
        ) from None
    if not math.isfinite(result):
        raise InputError(f"{name} = {value}: must be finite", field=name, value=result, allowed="must be finite")
    return result


def integer(value: Any, name: str, minimum: int, maximum: int | None = None) -> int:
    """A count or size: an integer (not bool) >= ``minimum`` and, if given, <= ``maximum``."""
    allowed = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, np.integer))
        or value < minimum
        or (maximum is not None and value > maximum)
    ):
        raise InputError(
            f"{name} = {shown(value)}: must be an integer {allowed}",
            field=name,
            value=value,
            allowed=f"must be an integer {allowed}",
        )
    return int(value)


def choice(value: Any, name: str, choices: Iterable[str]) -> Any:
    """``value`` if it is one of ``choices``, else an InputError naming the field and the choices."""
    choices = tuple(choices)
    if value not in choices:
        allowed = f"must be one of {', '.join(choices)}"
        raise InputError(f"{name} = {value!r}: {allowed}", field=name, value=value, allowed=allowed)
    return value


def checked(value: Any, name: str, rule: str, unit: str = "") -> float:
    """``value`` as a float after the finite-number check and ``rule``; InputError naming ``name``."""
    result = number(value, name)
    if not bool(RULES[rule].admits(result)):
        allowed = RULES[rule].wording(result)
        raise InputError(f"{name} = {format_value(result, unit)}: {allowed}", field=name, value=result, allowed=allowed)
    return result


@dataclass(frozen=True)
class Relation:
    """A law linking several inputs, checked elementwise.

    Attributes
    ----------
    field : str
        The input the message is about (the one a user changes to satisfy it).
    inputs : tuple of str
        Every input it reads.
    violated : callable
        ``violated(values)`` -> bool or bool array: where the law fails.
    message : callable
        ``message(values, index)`` -> the one-line reason for design ``index`` (``None`` for a
        single design of floats).
    """

    field: str
    inputs: tuple[str, ...]
    violated: Callable[[Values], Any]
    message: Callable[[Values, Any], str]


@dataclass(frozen=True)
class Check:
    """One step of a validation: a rule on a field, or a relation."""

    field: str
    rule: str | None = None
    unit: str = ""
    relation: Relation | None = None


def field_checks(fields: Mapping[str, Mapping[str, str]]) -> list[Check]:
    """A :class:`Check` per field from its metadata (``check`` names the rule, ``unit`` its unit)."""
    return [Check(name, meta["check"], meta["unit"]) for name, meta in fields.items()]


def _pick(value: Any, index: Any) -> Any:
    return value if index is None else value[index]


def _reason(check: Check, values: Values, index: Any) -> str:
    if check.relation is not None:
        with np.errstate(all="ignore"):  # the law is evaluated over every design, invalid ones included
            return check.relation.message(values, index)
    value = _pick(values[check.field], index)
    if not math.isfinite(value):
        return f"{check.field} = {value}: must be finite"
    assert check.rule is not None
    return f"{check.field} = {format_value(value, check.unit)}: {RULES[check.rule].wording(value)}"


def first_violation(checks: Iterable[Check], values: Values) -> None:
    """Raise InputError for the first check that a single design of floats fails."""
    for check in checks:
        if _fails(check, values):
            reason = _reason(check, values, None)
            raise InputError(
                reason, field=check.field, value=values.get(check.field), allowed=reason.split(": ", 1)[-1]
            )


def _fails(check: Check, values: Values) -> Any:
    if check.relation is not None:
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            return np.asarray(check.relation.violated(values), dtype=bool)
    value = values[check.field]
    assert check.rule is not None
    with np.errstate(invalid="ignore"):
        return np.logical_not(np.isfinite(value)) | np.logical_not(RULES[check.rule].admits(value))


@dataclass(frozen=True)
class Verdicts:
    """Per-design outcome of a batch validation.

    Attributes
    ----------
    invalid : numpy.ndarray of bool
        Designs failing a check.
    field : numpy.ndarray of object
        The field of each invalid design's first failed check (``None`` where valid).
    reason : numpy.ndarray of object
        Its one-line message (``None`` where valid).
    """

    invalid: np.ndarray
    field: np.ndarray
    reason: np.ndarray


def verdicts(checks: Iterable[Check], values: Values, size: int) -> Verdicts:
    """Every design's first failed check, in order; a design's later checks are not reported."""
    invalid = np.zeros(size, dtype=bool)
    field = np.full(size, None, dtype=object)
    reason = np.full(size, None, dtype=object)
    for check in checks:
        if check.relation is not None and not all(name in values for name in check.relation.inputs):
            continue
        if check.relation is None and check.field not in values:
            continue
        bad = np.broadcast_to(_fails(check, values), (size,)) & ~invalid
        if bad.any():
            for index in np.flatnonzero(bad):
                field[index] = check.field
                reason[index] = _reason(check, values, index)
            invalid |= bad
    return Verdicts(invalid, field, reason)
