"""Hypothesis strategies for random valid SolarArray cases and shadowing geometries.

Ranges are physically plausible but broad (a 5 m boom to a 100 m array). Stiffnesses, masses
and tensions are drawn log-uniformly so every decade is sampled. The axial load is drawn as
P = r min(2 b F_x, 0.95 P_cr): the paper's equilibrium P = 2 b F_x (r = 1, when it is below
the Euler load) or a fraction of it. P never exceeds the blanket pull 2 b F_x: with P > 2 b F_x
the cantilever can buckle below the Euler load of Eq. (14) (the string's restoring tip force
no longer balances the preload), which the library reports as a ConvergenceError and which
``tests/unit/test_modes.py`` checks separately.
"""

from __future__ import annotations

import math

from hypothesis import strategies as st

from thermovib import Sun, load_case

SSF = load_case("ssf")


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Floats in [low, high] with a uniform exponent."""
    return st.floats(math.log10(low), math.log10(high)).map(lambda exponent: 10.0**exponent)


@st.composite
def solar_arrays(draw, *, equilibrium_only: bool = False):
    """A random valid SolarArray built from the SSF preset with ``replace``."""
    length = draw(st.floats(5.0, 100.0))
    width = draw(st.floats(0.5, 6.0))
    tension_x = draw(log_uniform(1.0, 500.0))
    pull = 2.0 * width * tension_x
    if equilibrium_only:  # P = 2 b F_x exactly: EI large enough that this is below 0.95 P_cr
        least = max(1e4, pull * length**2 / (0.95 * math.pi**2) * 1.001)
        flexural_stiffness = draw(log_uniform(least, max(1e8, 10 * least)))
        ratio = 1.0
    else:
        flexural_stiffness = draw(log_uniform(1e4, 1e8))
        ratio = draw(st.sampled_from([1.0, 0.0]) | st.floats(0.0, 1.0))
    euler = math.pi**2 * flexural_stiffness / length**2
    axial_load = ratio * min(pull, 0.95 * euler)
    return SSF.replace(
        **{
            "truss.length": length,
            "truss.axial_load": axial_load,
            "truss.mass_per_length": draw(log_uniform(0.3, 50.0)),
            "truss.torsional_inertia_per_length": draw(log_uniform(0.01, 20.0)),
            "truss.flexural_stiffness": flexural_stiffness,
            "truss.torsional_stiffness": draw(log_uniform(1e3, 1e7)),
            "blanket.separation": draw(st.floats(0.0, 3.0)),
            "blanket.width": width,
            "blanket.tension_x": tension_x,
            "blanket.tension_y": draw(log_uniform(0.01, 1.0)),
            "blanket.mass_per_area": draw(log_uniform(0.1, 5.0)),
            "spreader_bar.mass": draw(log_uniform(1.0, 500.0)),
            "spreader_bar.inertia": draw(log_uniform(1.0, 5000.0)),
        }
    )


spacing_ratios = st.floats(2.0, 200.0)
"""D / d of the shadowing pair [-]."""

position_ratios = st.floats(0.0, 1.0)
"""y_p / d across the shadowed member [-]."""


@st.composite
def suns(draw):
    """The real sun seen from 1 au, or a nearer, larger-looking one (S / R_s from 20 to 2000).

    A larger disk (smaller S / R_s) makes the projection narrow compared with the disk, which
    exercises partial shadowing that the real sun only shows for D / d above about 108.
    """
    if draw(st.booleans()):
        return SSF.sun
    radius = 6.957e8
    return Sun(flux=1390.0, radius=radius, distance=radius * draw(log_uniform(20.0, 2000.0)))


def cant_angles(sun: Sun, spacing_ratio: float, widths: float = 3.0) -> st.SearchStrategy[float]:
    """Cant angles gamma [rad] up to ``widths`` times the shadower's angular size plus the disk."""
    reach = widths * (sun.half_angle + math.atan(1.0 / spacing_ratio))
    return st.floats(-reach, reach)
