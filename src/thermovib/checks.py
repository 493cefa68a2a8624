"""Checks of analysis parameters shared by several analyses (the case itself is checked in config).

Each returns the value as a float or raises :class:`~thermovib.errors.InputError` with a
one-line message naming the parameter, the value and what is allowed.
"""
from __future__ import annotations

import math
import numbers

from thermovib.errors import InputError


def number(value, name: str) -> float:
    """Any finite real number (not bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{name} = {value!r}: must be a number")
    if not math.isfinite(value):
        raise InputError(f"{name} = {value}: must be finite")
    return float(value)


def damping_ratio(value) -> float:
    """Modal damping ratio zeta: a finite number in (0, 1)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"damping_ratio = {value!r} (not a number): must be in (0, 1)")
    if not (math.isfinite(value) and 0.0 < value < 1.0):
        raise InputError(f"damping_ratio = {float(value):g}: must be in (0, 1)")
    return float(value)


def solar_angle(value) -> float:
    """Inclination theta_s of the solar vector [rad]: finite, |theta_s| < 90 deg (lit side faces the sun)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"solar_angle = {value!r}: must be a finite angle [rad]")
    if not abs(value) < math.pi / 2:
        raise InputError(f"solar_angle = {math.degrees(value):.6g} deg: must be in (-90, 90) deg")
    return float(value)


def integer(value, name: str, minimum: int, maximum: int | None = None) -> int:
    """A count or size: a Python int (not bool) >= ``minimum`` and, if given, <= ``maximum``."""
    allowed = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum \
            or (maximum is not None and value > maximum):
        raise InputError(f"{name} = {value!r}: must be an integer {allowed}")
    return value
