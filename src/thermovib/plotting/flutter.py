"""Fig. 12 (thermal-flutter stability map) and the time-domain response after sunrise."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from thermovib.plotting import Margins, Plot, new_axes


def plot_stability_map(stability_map: Any, ax: Any = None) -> Plot:
    """eta against kappa on log-log axes: boundaries eta_cr = 2 zeta / kappa and the design points.

    Points with eta <= 0 (theta_s <= 0, unconditionally stable) cannot be drawn on log axes and
    are listed in the legend instead.
    """
    plot = new_axes(ax, figsize=(6, 4.5))
    axes = plot.ax
    for zeta, row in zip(stability_map.damping_ratios, stability_map.boundary_eta):
        axes.loglog(stability_map.boundary_kappa, row, label=f"boundary, $\\zeta$ = {zeta:g}")
    # eta does not depend on zeta: one square per theta_s.
    seen: dict[float, Any] = {}
    for point in stability_map.points:
        seen.setdefault(point.solar_angle, point)
    drawable = [point for point in seen.values() if point.eta > 0]
    hidden = [point for point in seen.values() if point.eta <= 0]
    if drawable:
        axes.loglog(
            [point.kappa for point in drawable],
            [point.eta for point in drawable],
            "s",
            color="black",
            markerfacecolor="none",
            label=f"design points, $\\gamma$ = {math.degrees(stability_map.cant_angle):g} deg",
        )
        _label_points(axes, drawable)
    if hidden:
        angles = ", ".join(f"{math.degrees(point.solar_angle):g}" for point in hidden)
        axes.plot([], [], " ", label=f"$\\theta_s$ = {angles} deg: $\\eta \\leq 0$, unconditionally stable")
    axes.set_xlabel("$\\kappa = 1/(\\omega_0 \\tau)$")
    axes.set_ylabel("$\\eta$")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize="x-small", loc="lower left")
    axes.set_title("Thermal-flutter stability (Eq. 37, Fig. 12): unstable above a boundary", fontsize="small")
    return plot


LABEL_GAP = 0.045
"""Smallest vertical distance between two design-point labels, as a fraction of the axis height."""


def spread_label_heights(heights: Any, gap: float) -> np.ndarray:
    """Label heights nearest ``heights`` (sorted ascending) with at least ``gap`` between neighbours.

    Pushes each label up past its lower neighbour, then shifts the whole column down so the labels
    are centred on the points they name.
    """
    heights = np.asarray(heights, dtype=float)
    placed = heights.copy()
    for index in range(1, placed.size):
        placed[index] = max(placed[index], placed[index - 1] + gap)
    return placed - 0.5 * (np.max(placed - heights) if placed.size else 0.0)


def _label_points(axes: Any, points: list[Any]) -> None:
    """theta_s beside each design point; labels of close points are spread apart, with a leader line."""
    ordered = sorted(points, key=lambda point: point.eta)
    low, high = axes.get_ylim()
    span = math.log10(high / low)
    heights = spread_label_heights([math.log10(point.eta) for point in ordered], LABEL_GAP * span)
    for point, height in zip(ordered, heights):
        axes.annotate(
            f"{math.degrees(point.solar_angle):g}\u00b0",  # the degree sign as text: no mathtext parse per label
            (point.kappa, point.eta),
            xytext=(point.kappa * 10 ** (0.06 * span), 10**height),
            textcoords="data",
            fontsize="x-small",
            va="center",
            arrowprops={"arrowstyle": "-", "color": "0.5", "linewidth": 0.5, "shrinkA": 1, "shrinkB": 3},
        )
    if heights.size:  # keep the outermost labels inside the axes
        gap = LABEL_GAP * span
        axes.set_ylim(min(low, 10 ** (heights[0] - gap)), max(high, 10 ** (heights[-1] + gap)))


def plot_response(response: Any, axes: Any = None) -> Plot:
    """Two panels: U(t) with U_qs(t); the vibratory part with the fitted and predicted envelopes."""
    plot = new_axes(axes, rows=2, figsize=(7, 5.5), sharex=True, margins=Margins(left=0.95, row_gap=0.3))
    top, bottom = plot.axes[:2]
    time = response.time
    top.plot(time, response.tip_displacement, label="U(t)")
    top.plot(time, response.quasi_static, "--", label="quasi-static $U_{qs}(t)$")
    top.set_ylabel("tip displacement [m]")
    top.legend(fontsize="small")
    top.set_title(
        f"{response.model} model, $\\theta_s$ = {math.degrees(response.solar_angle):g} deg, "
        f"$\\zeta$ = {response.damping_ratio:g}",
        fontsize="small",
    )
    vibratory = response.vibratory
    bottom.plot(time, vibratory, linewidth=0.6, label="vibratory $U - U_{qs}$")
    amplitude = np.max(np.abs(vibratory[: max(len(time) // 20, 2)]))
    for rate, style, label in (
        (response.fitted_rate, "k--", "fitted envelope"),
        (response.predicted_rate, "r:", "Eq. (34) envelope"),
    ):
        if math.isfinite(rate):
            envelope = amplitude * np.exp(rate * time)
            bottom.plot(time, envelope, style, linewidth=1.0, label=f"{label}, {rate:.4g} 1/s")
            bottom.plot(time, -envelope, style, linewidth=1.0)
    bottom.set_xlabel("time after sunrise [s]")
    bottom.set_ylabel("vibratory part [m]")
    bottom.legend(fontsize="x-small", loc="upper right")
    return plot


def plot_characteristic_roots(point: Any, ax: Any = None) -> Plot:
    """The three roots of q(s) of Eq. (34) in the complex plane for one design point.

    The imaginary axis is the stability boundary: the oscillatory pair crosses it where eta =
    eta_cr (Eq. 37, thermal flutter); a real root right of it is the slow drift of eta < 0.
    """
    plot = new_axes(ax, figsize=(5.5, 4.0))
    axes = plot.ax
    roots = np.asarray(point.roots, dtype=complex)
    axes.axvline(0.0, color="grey", linewidth=0.8, label="stability boundary Re s = 0")
    axes.plot(roots.real, roots.imag, "x", color="C3", markersize=9, mew=2, label="roots of q(s) (Eq. 34)")
    axes.set_xlabel("Re s [1/s]")
    axes.set_ylabel("Im s [rad/s]")
    axes.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="x-small", loc="best")
    margin = "inf" if not math.isfinite(point.margin) else f"{point.margin:.4g}"
    axes.set_title(
        f"theta_s = {math.degrees(point.solar_angle):g} deg, zeta = {point.damping_ratio:g}: "
        f"{'stable' if point.stable else 'FLUTTER'}, margin eta_cr/eta = {margin}",
        fontsize="small",
    )
    return plot


def plot_reduction_terms(reduction: Any, names: Any, ax: Any = None) -> Plot:
    """The three terms of K (Eq. 31b) and of M (Eq. 31c), each as a share of its total [%].

    ``names`` are the six terms' names, those of K first.
    """
    plot = new_axes(ax, figsize=(6.0, 3.6), margins=Margins(left=2.1, top=0.5))
    axes = plot.ax
    count = len(reduction.stiffness_terms)
    labels = [f"{name}  ({'K' if index < count else 'M'})" for index, name in enumerate(names)]
    shares = [100.0 * term / reduction.stiffness for term in reduction.stiffness_terms] + [
        100.0 * term / reduction.mass for term in reduction.mass_terms
    ]
    colours = ["C0"] * len(reduction.stiffness_terms) + ["C1"] * len(reduction.mass_terms)
    positions = np.arange(len(shares))[::-1]
    axes.barh(positions, shares, color=colours)
    axes.set_yticks(positions, labels, fontsize="small")
    axes.axvline(0.0, color="black", linewidth=0.8)
    axes.set_xlabel("share of K or M [%]")
    axes.set_title(
        f"Single-mode model (Eqs. 30-31): K = {reduction.stiffness:.4g} N/m,\n"
        f"M = {reduction.mass:.4g} kg, omega_0 = {reduction.omega0_rad_s:.4g} rad/s",
        fontsize="small",
    )
    return plot
