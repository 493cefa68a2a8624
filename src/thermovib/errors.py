"""Exceptions raised by thermovib.

Both subclass built-ins so callers can catch them generically; the CLI turns them into a
one-line message and exit code 2 (:class:`InputError`) or 1 (:class:`ConvergenceError`).
"""

from __future__ import annotations

from typing import Any


class InputError(ValueError):
    """An input is outside what the model accepts.

    The message names the field, the value and what is allowed. ``field`` is the dotted name of
    the input (``"truss.axial_load"``, ``"damping_ratio"``) when the error is about one, so a
    caller (the CLI) can name it in its own terms; ``value`` is the value given, in SI units, and
    ``allowed`` the part of the message that says what is allowed.
    """

    def __init__(
        self, message: str, *, field: str | None = None, value: Any = None, allowed: str | None = None
    ) -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.allowed = allowed


class ConvergenceError(RuntimeError):
    """A numerical method could not certify its answer (root not bracketed, series not converged)."""
