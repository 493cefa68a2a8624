"""Fig. 10 (frequency response) and the forced torsional response along the truss."""
from __future__ import annotations

import math

import numpy as np

from thermovib.plotting import pyplot


def plot_frequency_response(response, ax=None):
    """Elastic amplification at the tip and its maximum over x against frequency, peaks marked."""
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4), layout="constrained")
    ax.semilogy(response.frequencies_hz, response.tip_amplification, label=r"tip, $|\theta_E(L)|/\theta_0$")
    ax.semilogy(response.frequencies_hz, response.max_amplification, "--", linewidth=0.9,
                label=r"max over $x$")
    for peak in response.peaks:
        ax.plot(peak["frequency_hz"], peak["amplification"], "v", color="C3", markersize=5)
        ax.annotate(f"{peak['frequency_hz']:.4f} Hz\n{peak['amplification']:.3g}",
                    (peak["frequency_hz"], peak["amplification"]), textcoords="offset points", xytext=(4, 2),
                    fontsize="x-small")
    ax.set_xlabel("excitation frequency [Hz]")
    ax.set_ylabel(r"elastic amplification $\theta_E/\theta_0$")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(f"Torsional frequency response (Fig. 10), $\\zeta$ = {100 * response.damping_ratio:.3g} %, "
                 f"{response.modes_used} modes", fontsize="small")
    return ax


def plot_torsional_response(response, ax=None, points: int = 201):
    """Amplitude of the total and elastic rotation along the truss [deg]."""
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
    x = np.linspace(0.0, response.length, points)
    for rotation, style in (("total", "-"), ("elastic", "--")):
        amplitude, _ = response.amplitude_and_phase(x, rotation=rotation)
        ax.plot(x / response.length, np.degrees(amplitude), style, label=f"{rotation} rotation")
    ax.set_xlabel("x / L")
    ax.set_ylabel("amplitude [deg]")
    ax.set_xlim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(f"Forced torsion: q = {response.frequency_hz:.4f} Hz, "
                 f"$\\theta_0$ = {math.degrees(response.amplitude):.3g} deg", fontsize="small")
    return ax
