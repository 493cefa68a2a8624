"""FE mode shapes: the two blankets as a map over (x, y) and the truss's bending and twist along x."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.tri import Triangulation

from thermovib.plotting import COLORBAR_MARGIN, Margins, Plot, new_axes


def fe_mode_fields(solution: Any, mode: Any) -> dict[str, np.ndarray]:
    """Plain arrays of one FE mode: blanket points and deflection, truss bending and twist.

    Returns x_blanket_m, y_blanket_m, w_blanket_m (both blankets, y < 0 mirrored), x_bending_m,
    w_truss_m, x_torsion_m, theta_truss_rad (each scaled so that the largest |w| in the blankets
    or of the truss, or the largest |theta (a + b)|, is 1).
    """
    assembly = solution.assembly
    vector = solution.vector(mode.block, mode.block_index)
    n_blanket = assembly.sizes[0]
    x, y = assembly.blanket_points
    upper, lower = vector[:n_blanket], vector[n_blanket : 2 * n_blanket]
    x_bending, bending_index = assembly.bending_values
    x_torsion, torsion_index = assembly.torsion_values
    span = solution.structure.separation + solution.structure.width
    w_truss, theta = vector[bending_index], vector[torsion_index]
    scale = max(np.max(np.abs(vector[: 2 * n_blanket])), np.max(np.abs(w_truss)), np.max(np.abs(theta)) * span, 1e-300)
    return {
        "x_blanket_m": np.concatenate([x, x]),
        "y_blanket_m": np.concatenate([y, -y]),
        "w_blanket_m": np.concatenate([upper, lower]) / scale,
        "x_bending_m": x_bending,
        "w_truss_m": w_truss / scale,
        "x_torsion_m": x_torsion,
        "theta_truss_rad": theta / scale,
    }


def _blanket_triangulations(solution: Any) -> dict[float, Triangulation]:
    """Triangulations in (x / L, y) of the blanket points with y > 0 and of their mirror images, by
    the sign of y: one Delaunay triangulation, mirrored (the points :func:`fe_mode_fields` maps)."""
    x, y = solution.assembly.blanket_points
    keep = y > 0
    upper = Triangulation(x[keep] / solution.structure.length, y[keep])
    return {1.0: upper, -1.0: Triangulation(upper.x, -upper.y, triangles=upper.triangles)}


def plot_fe_mode(solution: Any, mode: Any, axes: Any = None) -> Plot:
    """One FE mode: the blankets' deflection map (left) and the truss's w(x), theta(x) (a + b) (right)."""
    margins = Margins(top=0.45, column_gap=Margins.column_gap + COLORBAR_MARGIN)  # suptitle; colourbar between
    plot = new_axes(axes, figsize=(9.0, 3.2), columns=2, margins=margins)
    fields = fe_mode_fields(solution, mode)
    length = solution.structure.length
    span = solution.structure.separation + solution.structure.width
    blanket_ax, truss_ax = plot.axes[0], plot.axes[1]
    halves = _blanket_triangulations(solution)
    for sign in (1.0, -1.0):
        keep = np.sign(fields["y_blanket_m"]) == sign
        mesh = blanket_ax.tricontourf(
            halves[sign],
            fields["w_blanket_m"][keep],
            levels=np.linspace(-1.0, 1.0, 21),
            cmap="RdBu_r",
            extend="both",
        )
        mesh.set_rasterized(True)  # thousands of filled polygons: an image in SVG (axes and text stay vector)
    blanket_ax.axhline(0.0, color="k", linewidth=1.5)
    blanket_ax.set_xlabel("x / L")
    blanket_ax.set_ylabel("y [m]")
    blanket_ax.figure.colorbar(mesh, ax=blanket_ax, label="w (scaled)", fraction=0.05, pad=0.02)
    truss_ax.plot(fields["x_bending_m"] / length, fields["w_truss_m"], label="truss w")
    truss_ax.plot(fields["x_torsion_m"] / length, fields["theta_truss_rad"] * span, "--", label="truss theta (a + b)")
    truss_ax.axhline(0.0, color="0.7", linewidth=0.6)
    truss_ax.set_xlim(0.0, 1.0)
    truss_ax.set_xlabel("x / L")
    truss_ax.legend(fontsize="x-small", loc="upper left")
    m, n = mode.dominant_mn
    plot.figure.suptitle(
        f"FE mode {mode.index}: {mode.frequency_hz:.5f} Hz, {mode.family}, "
        f"{'symmetric' if mode.symmetric else 'antisymmetric'}, dominant (m, n) = ({m}, {n})",
        fontsize="small",
    )
    return plot


def plot_fe_modes(solution: Any, modes: Any, axes: Any = None) -> Plot:
    """The blanket maps of several FE modes, one panel each (two columns)."""
    modes = list(modes)
    rows = max(1, (len(modes) + 1) // 2)
    plot = new_axes(axes, figsize=(9.0, 2.4 * rows), rows=rows, columns=2, margins=Margins(row_gap=0.7))
    halves = _blanket_triangulations(solution)  # the same points for every mode
    for ax, mode in zip(plot.axes, modes):
        fields = fe_mode_fields(solution, mode)
        for sign in (1.0, -1.0):
            keep = np.sign(fields["y_blanket_m"]) == sign
            ax.tricontourf(
                halves[sign],
                fields["w_blanket_m"][keep],
                levels=np.linspace(-1.0, 1.0, 21),
                cmap="RdBu_r",
                extend="both",
            ).set_rasterized(True)  # thousands of filled polygons: an image in SVG (axes and text stay vector)
        ax.axhline(0.0, color="k", linewidth=1.5)
        m, n = mode.dominant_mn
        ax.set_title(f"{mode.index}: {mode.frequency_hz:.4f} Hz {mode.family} ({m}, {n})", fontsize="small")
        ax.set_xlabel("x / L")
        ax.set_ylabel("y [m]")
    for ax in plot.axes[len(modes) :]:
        ax.set_visible(False)
    return plot
