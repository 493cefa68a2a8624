"""Orbit temperature history of a longeron (environment module)."""

from __future__ import annotations

from typing import Any

import numpy as np

from thermovib.plotting import Plot, new_axes


def plot_orbit_temperature(result: Any, ax: Any = None) -> Plot:
    """Temperature over one orbit, eclipse shaded."""
    plot = new_axes(ax, figsize=(6, 3.5))
    axes = plot.ax
    minutes = result.time / 60.0
    axes.plot(minutes, result.temperature, color="C3", label="longeron")
    dark = ~result.sunlit
    if np.any(dark):
        axes.fill_between(
            minutes,
            result.minimum_temperature - 5,
            result.maximum_temperature + 5,
            where=dark,
            color="0.85",
            label="eclipse",
            step="mid",
        )
    axes.set_ylim(result.minimum_temperature - 5, result.maximum_temperature + 5)
    axes.set_xlabel("time from orbit noon [min]")
    axes.set_ylabel("longeron temperature [K]")
    axes.set_title(
        f"Orbit {result.orbit.altitude / 1e3:.0f} km, end of eclipse {result.end_of_eclipse_temperature:.1f} K",
        fontsize="small",
    )
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    return plot
