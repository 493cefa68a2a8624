"""Orbit temperature history of a longeron (environment module)."""
from __future__ import annotations

import numpy as np

from thermovib.plotting import pyplot


def plot_orbit_temperature(result, ax=None):
    """Temperature over one orbit, eclipse shaded; returns the Axes."""
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
    minutes = result.time / 60.0
    ax.plot(minutes, result.temperature, color="C3")
    dark = ~result.sunlit
    if np.any(dark):
        ax.fill_between(minutes, result.minimum_temperature - 5, result.maximum_temperature + 5, where=dark,
                        color="0.85", label="eclipse", step="mid")
    ax.set_ylim(result.minimum_temperature - 5, result.maximum_temperature + 5)
    ax.set_xlabel("time from orbit noon [min]")
    ax.set_ylabel("longeron temperature [K]")
    ax.set_title(f"Orbit {result.orbit.altitude / 1e3:.0f} km, end of eclipse {result.end_of_eclipse_temperature:.1f} K",
                 fontsize="small")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax
