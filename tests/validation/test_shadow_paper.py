"""SHAD against the statements of Thornton, Chini & Gulik (1995) about Fig. 3 (SSF truss, D/d = 60, gamma = 0).

Tolerances come from the precision of each statement: "about 12 %" is stated to two significant
figures, so the half-unit interval [11.5 %, 12.5 %) is allowed; "88 %" likewise [87.5 %, 88.5 %).
"""

import numpy as np
import pytest

from thermovib.geometry.shadow import member_shadow_factor, shadow_factor, shadow_profile


def test_ssf_spacing_ratio_is_sixty(ssf):
    # Table 1: D = 0.7620 m, d = 0.01270 m.
    assert ssf.truss.longeron_spacing / ssf.truss.longeron_width == pytest.approx(60.0, rel=1e-12)


def test_fig3_full_shadow_at_member_centre(ssf):
    # Text on Fig. 3: "near the center of the longeron at y_p/d equal to 0.5, the attenuation factor is zero".
    assert shadow_factor(0.5, 60.0, 0.0, sun=ssf.sun) == 0.0


def test_fig3_width_average_about_twelve_percent(ssf):
    # Text on Fig. 3: "an average value of about 12%".
    average = member_shadow_factor(ssf)
    assert 0.115 <= average < 0.125


def test_fig3_eighty_eight_percent_reduction(ssf):
    # Text on Fig. 3 and Concluding Remarks: "about an 88% reduction of the heat flux".
    reduction = 1.0 - member_shadow_factor(ssf)
    assert 0.875 <= reduction < 0.885


def test_table1_solar_radius_misprint_would_contradict_fig3(ssf):
    # docs/paper-readings.md: with Table 1's R_s = 1.435e9 m the member centre is no longer in full shadow,
    # which is why the preset uses the true solar radius.
    misprinted = ssf.replace(**{"sun.radius": 1.435e9})
    assert shadow_factor(0.5, 60.0, 0.0, sun=misprinted.sun) > 0.05
    assert not 0.115 <= member_shadow_factor(misprinted) < 0.125


def test_canted_truss_is_not_shadowed(ssf):
    # "the central truss is canted so that parallel-member shadowing cannot occur": at gamma = 10 deg
    # the shadow falls about D tan(gamma) = 10 member widths away from the rear longeron.
    profile = shadow_profile(ssf, cant_angle=ssf.truss.cant_angle)
    np.testing.assert_array_equal(profile.shadow_factor, 1.0)
