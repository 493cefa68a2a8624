"""Natural frequencies against Figs. 7-9 and the text of Thornton, Chini & Gulik (1995) (SSF, Table 1).

The figure captions print three significant figures, so each value must fall in the half-unit
interval of its last printed digit (e.g. 0.115 Hz -> [0.1145, 0.1155)). Disagreements are strict
xfails that state our value.
"""

import math

import pytest

from thermovib.structure.modes import blanket_modes, flexural_modes, free_vibration, torsional_modes


def _rounds_to(value: float, printed: float, decimals: int = 3) -> bool:
    half = 0.5 * 10.0**-decimals
    return printed - half <= value < printed + half


@pytest.fixture(scope="module")
def ssf_modes(ssf):
    return free_vibration(ssf, count=3)


@pytest.mark.parametrize(
    "index, printed",
    [
        (1, 0.115),  # Fig. 7a
        pytest.param(
            2,
            0.222,
            marks=pytest.mark.xfail(
                strict=True,
                reason="Fig. 7b prints 0.222 Hz; Eq. 16 gives 0.22147 Hz, 3e-5 Hz below the rounding "
                "interval [0.2215, 0.2225) whichever of P or 2bF_x is used for the blanket force",
            ),
        ),
        (3, 0.303),  # Fig. 7c
    ],
)
def test_fig7_flexural_frequencies(ssf_modes, index, printed):
    assert _rounds_to(ssf_modes.flexural[index - 1].frequency_hz, printed)


@pytest.mark.parametrize("index, printed", [(1, 0.114), (2, 0.224)])  # Figs. 8a, 8b
def test_fig8_torsional_frequencies(ssf_modes, index, printed):
    assert _rounds_to(ssf_modes.torsional[index - 1].frequency_hz, printed)


def test_fig8c_third_torsional_reading_of_damaged_caption(ssf, ssf_modes):
    # The Fig. 8c caption survives only as "d mode, j3 0.521 112" (docs/paper-readings.md: compute it).
    # Eq. 18 gives 0.3209 Hz, which the OCR fragment matches with '3' misread as '5'; no
    # torsional mode at all rounds to 0.521 Hz, so the literal reading is impossible.
    assert _rounds_to(ssf_modes.torsional[2].frequency_hz, 0.321)
    assert not any(_rounds_to(f, 0.521) for f in torsional_modes(ssf, below_hz=1.0).frequencies_hz)


def test_fig9_first_blanket_mode_is_m1_n0(ssf_modes):
    # Fig. 9a: 0.122 Hz; Eq. 20 with m = 1, n = 0 (the blanket string frequency).
    mode = ssf_modes.blanket[0]
    assert (mode.axial_order, mode.transverse_order) == (1, 0)
    assert _rounds_to(mode.frequency_hz, 0.122)


def test_fig9_second_blanket_mode_is_m1_n2(ssf):
    # Fig. 9b: 0.138 Hz is Eq. 20 with (m, n) = (1, 2). The (1, 1) mode at 0.1264 Hz lies between
    # Figs. 9a and 9b but is not shown in the paper.
    modes = blanket_modes(ssf, below_hz=0.2)
    matches = [m for m in modes if _rounds_to(m.frequency_hz, 0.138)]
    assert [(m.axial_order, m.transverse_order) for m in matches] == [(1, 2)]
    assert _rounds_to(modes[1].frequency_hz, 0.126)


@pytest.mark.xfail(
    strict=True,
    reason="Fig. 9c prints 0.152 Hz, but no (m, n) of Eq. 20 is in "
    "[0.1515, 0.1525): the nearest is (1, 3) at 0.1551 Hz",
)
def test_fig9_third_blanket_mode(ssf):
    assert any(_rounds_to(f, 0.152) for f in blanket_modes(ssf, below_hz=0.2).frequencies_hz)


def test_nine_modes_between_point_one_and_point_three_hz(ssf, ssf_modes):
    # Text: "the nine modes shown are in the range of 0.1 to 0.3 Hz" (Figs. 7-9, three per family).
    # The bounds are stated to one decimal place, so [0.05, 0.35) is the range they express. The
    # blanket modes shown are taken as (1, 0), (1, 2) and (1, 3), the nearest to Figs. 9a-c.
    blanket = {(m.axial_order, m.transverse_order): m for m in blanket_modes(ssf, below_hz=0.2)}
    shown = [*ssf_modes.flexural, *ssf_modes.torsional, blanket[(1, 0)], blanket[(1, 2)], blanket[(1, 3)]]
    assert len(shown) == 9
    assert all(0.05 <= mode.frequency_hz < 0.35 for mode in shown)


@pytest.mark.xfail(
    strict=True,
    reason="read literally (every one below 0.3 Hz) the statement fails: "
    "the third flexural (0.3025 Hz, Fig. 7c's own 0.303) and third torsional "
    "(0.3209 Hz) modes lie above 0.3 Hz",
)
def test_nine_modes_literally_below_point_three_hz(ssf_modes):
    assert all(mode.frequency_hz < 0.3 for mode in [*ssf_modes.flexural, *ssf_modes.torsional])


def test_first_flexural_and_torsional_nearly_identical(ssf_modes):
    # Text: "the first modes in torsion and flexure, are quite close together (0.115 and 0.114 Hz)".
    flexural, torsional = ssf_modes.flexural[0].frequency_hz, ssf_modes.torsional[0].frequency_hz
    assert _rounds_to(flexural, 0.115) and _rounds_to(torsional, 0.114)
    assert abs(flexural - torsional) / flexural < 0.01


def test_blanket_string_poles_at_paper_values(ssf):
    # docs/paper-readings.md: poles of Eqs. 16/18 at 0.1223, 0.2447, ... Hz, i.e. n/(2L) sqrt(F_x/sigma_sb).
    base = math.sqrt(ssf.blanket.tension_x / ssf.blanket.mass_per_area) / (2 * ssf.truss.length)
    assert _rounds_to(base, 0.1223, 4) and _rounds_to(2 * base, 0.2447, 4)
    for mode in [*flexural_modes(ssf, below_hz=1.0), *torsional_modes(ssf, below_hz=1.0)]:
        assert abs(mode.frequency_hz / base - round(mode.frequency_hz / base)) > 1e-6


def test_eq14_buckling_load_small_fraction(ssf):
    # Eq. 14, P_cr = n^2 pi^2 EI / L^2; text: "Normally the compressive force P is a small percentage of P_cr".
    assert ssf.truss.euler_buckling_load == pytest.approx(math.pi**2 * 4.821e6 / 32.92**2, rel=1e-14)
    assert ssf.truss.buckling_load(2) == pytest.approx(4 * ssf.truss.euler_buckling_load, rel=1e-14)
    assert ssf.truss.axial_load / ssf.truss.euler_buckling_load < 0.02


def test_axial_load_is_blanket_tension_rounded(ssf):
    # docs/paper-readings.md: P = 667.2 N is 2 b F_x = 667.185 N rounded (four significant figures).
    assert round(ssf.blanket.total_tension, 1) == ssf.truss.axial_load
