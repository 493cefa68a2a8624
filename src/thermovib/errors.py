"""Exceptions raised by thermovib.

Both subclass built-ins so callers can catch them generically; the CLI turns them into a
one-line message and exit code 2 (``InputError``) or 1 (``ConvergenceError``).
"""


class InputError(ValueError):
    """An input is outside what the model accepts (names the field, value and allowed range)."""


class ConvergenceError(RuntimeError):
    """A numerical method could not guarantee its answer (root not bracketed, series not converged)."""
