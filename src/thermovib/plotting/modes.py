"""Figs. 7-9: mode shapes of the three families."""
from __future__ import annotations

import numpy as np

from thermovib.plotting import pyplot


def plot_mode_set(mode_set, axes=None, points: int = 201):
    """One panel per mode: truss and blanket shapes along x/L (blanket modes: across y too)."""
    plt = pyplot()
    modes = list(mode_set.modes)
    if axes is None:
        figure, axes = plt.subplots(len(modes), 1, figsize=(6, 1.9 * max(len(modes), 1) + 0.6),
                                    layout="constrained", squeeze=False)
        axes = axes[:, 0]
    else:
        figure = np.atleast_1d(axes)[0].figure
    for ax, mode in zip(np.atleast_1d(axes), modes):
        length = mode.array.truss.length
        x = np.linspace(0.0, length, points)
        if mode.family == "blanket":
            blanket = mode.array.blanket
            y = np.linspace(blanket.separation, blanket.separation + blanket.width, 41)
            grid_x, grid_y = np.meshgrid(x, y)
            shape = mode.shape(grid_x, grid_y)
            ax.pcolormesh(grid_x / length, grid_y, shape, cmap="RdBu_r", vmin=-1, vmax=1, shading="auto",
                          rasterized=True)
            ax.set_ylabel("y [m]")
            label = f"m = {mode.axial_order}, n = {mode.transverse_order}"
        else:
            truss = mode.truss_shape(x)
            blanket_shape = mode.blanket_shape(x)
            scale = max(np.max(np.abs(truss)), np.max(np.abs(blanket_shape)), 1e-300)
            ax.plot(x / length, truss / scale, label="central truss")
            ax.plot(x / length, blanket_shape / scale, "--", label="solar blanket")
            ax.axhline(0.0, color="0.7", linewidth=0.6)
            ax.set_ylabel("shape")
            label = "flexural" if mode.family == "flexural" else "torsional"
            if mode.index == 1:
                ax.legend(fontsize="x-small", loc="upper left")
        ax.set_title(f"{mode.family} mode {mode.index}: f = {mode.frequency_hz:.4f} Hz ({label})", fontsize="small")
        ax.set_xlim(0, 1)
    np.atleast_1d(axes)[-1].set_xlabel("x / L")
    return figure
