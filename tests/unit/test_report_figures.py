"""Figures of the report: Fig. 12's labels never overprint, Fig. 11 has a legend, Fig. 9's maps a colour bar."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from thermovib.parallel_member.stability import stability_map
from thermovib.plotting.flutter import LABEL_GAP, spread_label_heights


@given(st.lists(st.floats(-5.0, 5.0), min_size=1, max_size=30), st.floats(0.01, 1.0))
def test_spread_labels_keep_their_order_and_gap(heights, gap):
    heights = sorted(heights)
    placed = spread_label_heights(heights, gap)
    assert np.all(np.diff(placed) >= gap * (1 - 1e-9))
    assert abs(np.mean(placed - heights) - 0.0) <= gap * len(heights)


def test_fig12_labels_are_apart(ssf):
    angles = [math.radians(value) for value in (5, 10, 20, 30, 40, 50, 60, 70, 80)]
    plot = stability_map(ssf, solar_angles=angles, damping_ratios=[0.02, 0.002], cant_angle=0.0).plot()
    axes = plot.ax
    labels = [text for text in axes.texts if text.get_text().endswith("\u00b0")]
    assert len(labels) == len(angles)
    plot.figure.canvas.draw()
    from matplotlib.text import Text

    boxes = sorted((Text.get_window_extent(text) for text in labels), key=lambda box: box.y0)  # without leaders
    for lower, upper in zip(boxes, boxes[1:]):
        assert not lower.overlaps(upper)
    low, high = axes.get_ylim()
    assert all(low <= 10 ** math.log10(text.xyann[1]) <= high for text in labels)
    assert LABEL_GAP > 0


def test_fig11_has_a_legend(ssf):
    from thermovib.cross_member.tracking import cross_member_shadow_history

    legend = cross_member_shadow_history(ssf).plot().ax.get_legend()
    labels = [text.get_text() for text in legend.get_texts()]
    assert labels[0].startswith("shadowed (exact") and "frames" in labels[1]


def test_fig9_maps_have_a_colour_bar(ssf):
    from thermovib.structure.modes import blanket_modes

    plot = blanket_modes(ssf, count=3).plot()
    bars = [ax for ax in plot.figure.axes if ax.get_ylabel() == "w / w_max"]
    assert len(bars) == 3
