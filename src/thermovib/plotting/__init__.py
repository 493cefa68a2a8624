"""Figures. The only package that imports matplotlib; physics modules call into it lazily.

Each ``plot_*`` function draws a result object onto new or given axes and returns the
matplotlib Figure or Axes, without showing it.
"""
from __future__ import annotations


def pyplot():
    """matplotlib.pyplot with the non-interactive Agg backend unless one was chosen already."""
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "svg", "pdf", "ps", "cairo") and not _interactive_requested():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _interactive_requested() -> bool:
    import os

    return bool(os.environ.get("MPLBACKEND"))
