"""Fig. 10 (frequency response) and the forced torsional response along the truss."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from thermovib.plotting import Plot, new_axes


def plot_frequency_response(response: Any, ax: Any = None) -> Plot:
    """Elastic amplification at the tip and its maximum over x against frequency, peaks marked."""
    plot = new_axes(ax, figsize=(6.5, 4))
    axes = plot.ax
    axes.semilogy(response.frequencies_hz, response.tip_amplification, label=r"tip, $|\theta_E(L)|/\theta_0$")
    axes.semilogy(response.frequencies_hz, response.max_amplification, "--", linewidth=0.9, label=r"max over $x$")
    for peak in response.peaks:
        axes.plot(peak["frequency_hz"], peak["amplification"], "v", color="C3", markersize=5)
        axes.annotate(
            f"{peak['frequency_hz']:.4f} Hz\n{peak['amplification']:.3g}",
            (peak["frequency_hz"], peak["amplification"]),
            textcoords="offset points",
            xytext=(4, 2),
            fontsize="x-small",
        )
    axes.set_xlabel("excitation frequency [Hz]")
    axes.set_ylabel(r"elastic amplification $\theta_E/\theta_0$")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize="small")
    axes.set_title(
        f"Torsional frequency response (Fig. 10), $\\zeta$ = {100 * response.damping_ratio:.3g} %, "
        f"{response.modes_used} modes",
        fontsize="small",
    )
    return plot


def plot_torsional_response(response: Any, ax: Any = None, points: int = 201) -> Plot:
    """Amplitude of the total and elastic rotation along the truss [deg]."""
    plot = new_axes(ax, figsize=(6, 3.5))
    axes = plot.ax
    x = np.linspace(0.0, response.length, points)
    for rotation, style in (("total", "-"), ("elastic", "--")):
        amplitude, _ = response.amplitude_and_phase(x, rotation=rotation)
        axes.plot(x / response.length, np.degrees(amplitude), style, label=f"{rotation} rotation")
    axes.set_xlabel("x / L")
    axes.set_ylabel("amplitude [deg]")
    axes.set_xlim(0, 1)
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    axes.set_title(
        f"Forced torsion: q = {response.frequency_hz:.4f} Hz, $\\theta_0$ = {math.degrees(response.amplitude):.3g} deg",
        fontsize="small",
    )
    return plot
