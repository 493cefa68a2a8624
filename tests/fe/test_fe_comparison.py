"""The FE modes of SSF beside the analytic ones: classification, model-form differences and their causes.

A small study (coarsest mesh 6 x 4 x 6, 16 modes) keeps this fast; its discretisation errors are
below 3e-3 relative (1e-6 for the first four modes, whose differences of 2-3e-3 it explains).
"""

import math

import numpy as np
import pytest

from thermovib.fe.comparison import counterpart, model_form_comparison
from thermovib.fe.model import MeshSpec
from thermovib.fe.modes import FEMode
from thermovib.structure.modes import blanket_frequency_hz, flexural_modes, torsional_modes


@pytest.fixture(scope="module")
def analysis(ssf):
    return model_form_comparison(ssf, count=16, mesh=MeshSpec(6, 4, 6))


def _row(analysis, family, index=None, mn=None, symmetric=None):
    for row in analysis.comparison:
        if row["family"] != family:
            continue
        if index is not None and row["index"] != index:
            continue
        if mn is not None and (row.get("m"), row.get("n")) != mn:
            continue
        if symmetric is not None and row["symmetric"] is not symmetric:
            continue
        return row
    raise AssertionError(f"no comparison row for {family} {index} {mn} {symmetric}")


def test_energy_fractions_add_up_and_label_the_families(analysis):
    for mode in analysis.modes:
        assert sum(mode.energy.values()) == pytest.approx(1.0, abs=1e-9)
        if mode.family == "flexural":
            assert mode.symmetric
        if mode.family == "torsional":
            assert not mode.symmetric
    families = [mode.family for mode in analysis.modes[:4]]
    assert families == ["torsional", "flexural", "blanket", "blanket"]


def test_dominant_wave_numbers_of_the_blanket_modes(analysis, ssf):
    """Each FE blanket mode sits at Eq. 20's f_mn of its dominant (m, n) to within 0.5 %."""
    for mode in analysis.modes:
        if mode.family == "blanket":
            m, n = mode.dominant_mn
            assert mode.frequency_hz == pytest.approx(float(blanket_frequency_hz(ssf, m, n)), rel=5e-3)


def test_first_flexural_mode_has_no_model_form_error(analysis, ssf):
    row = _row(analysis, "flexural", 1)
    assert row["analytic_hz"] == pytest.approx(flexural_modes(ssf, count=1)[0].frequency_hz, rel=1e-12)
    assert abs(row["fe_hz"] - row["analytic_hz"]) <= 2 * row["discretisation_error_hz"] + 1e-9 * row["analytic_hz"]
    assert row["cause"].startswith("none")


def test_torsional_difference_is_the_transverse_tension(analysis, ssf):
    """The FE's free edges make F_y stiffen the twist; with F_y = 0 the FE lands on Eq. 18."""
    row = _row(analysis, "torsional", 1)
    analytic = torsional_modes(ssf, count=1)[0].frequency_hz
    assert row["relative_difference"] > 1e-3 > 100 * row["discretisation_error_hz"] / analytic
    assert row["cause"].startswith("F_y")
    assert row["fy0_fe_hz"] == pytest.approx(analytic, rel=1e-6)


def test_string_modes_of_eq_19a_do_not_exist_with_free_edges(analysis):
    row = _row(analysis, "blanket", mn=(1, 0))
    assert row["fe_hz"] is None
    assert row["cause"].startswith("Eq. 13")
    assert row["fy0_mode_count"] >= 2  # with F_y = 0 the FE recovers Eq. 20's multiplicity 2


def test_antisymmetric_odd_n_pairing_is_a_mode_the_analytic_model_excludes(analysis):
    row = _row(analysis, "blanket", mn=(1, 1), symmetric=False)
    assert row["relative_difference"] < -1e-3
    assert row["cause"].startswith("not in the analytic model")
    symmetric = _row(analysis, "blanket", mn=(1, 1), symmetric=True)
    assert symmetric["cause"].startswith("none")


def test_every_difference_above_the_discretisation_error_has_a_cause(analysis):
    for row in analysis.comparison:
        if row["fe_hz"] is None:
            assert row["cause"]
            continue
        difference = abs(row["fe_hz"] - row["analytic_hz"])
        if difference > 2 * row["discretisation_error_hz"] + 1e-9 * row["analytic_hz"]:
            assert not row["cause"].startswith(("none", "unexplained")), row


def test_result_protocol(analysis):
    data = analysis.to_dict()
    assert {"modes", "comparison", "mesh", "dof", "convergence", "case", "thermovib_version"} <= set(data)
    assert set(data["modes"][0]) >= {
        "index",
        "frequency_hz",
        "family",
        "truss_bar_energy_fraction",
        "symmetric",
        "dominant_mn",
        "discretisation_error_hz",
    }
    assert set(data["comparison"][0]) >= {"family", "index", "analytic_hz", "fe_hz", "relative_difference", "cause"}
    assert len(data["convergence"]) == 3 and data["convergence"][-1]["dof"] == data["dof"]
    assert len(analysis.to_table()) == 16
    assert all(math.isfinite(mode["discretisation_error_hz"]) for mode in data["modes"])
    errors = np.array([m["discretisation_error_hz"] / m["frequency_hz"] for m in data["modes"]])
    assert errors.max() < 3e-3 and errors[:4].max() < 1e-6


def test_results_do_not_depend_on_earlier_eigensolves(ssf, analysis):
    """The same case gives the same FE modes whatever ran before in the process (ARPACK's own start
    vector comes from a seed every call advances), and a degenerate pair (the blanket halves alone,
    in phase and in anti-phase) is listed symmetric mode first."""
    from scipy.sparse import diags
    from scipy.sparse.linalg import eigsh

    eigsh(diags(np.arange(1.0, 60.0)), k=3)  # advances ARPACK's internal seed
    again = model_form_comparison(ssf, count=16, mesh=MeshSpec(6, 4, 6))
    assert [m.frequency_hz for m in again.modes] == [m.frequency_hz for m in analysis.modes]
    assert [m.symmetric for m in again.modes] == [m.symmetric for m in analysis.modes]
    pairs = [
        (first, second)
        for first, second in zip(analysis.modes, analysis.modes[1:])
        if abs(second.frequency_hz - first.frequency_hz) <= 1e-9 * first.frequency_hz
    ]
    assert pairs, "the SSF blankets have degenerate in-phase / anti-phase pairs"
    assert all(first.symmetric and not second.symmetric for first, second in pairs)


def _mode(index, hz, family, symmetric, coupled):
    energy = {"truss": coupled / 2, "bar": coupled / 2, "blankets": 1.0 - coupled}
    return FEMode(index, hz, hz, 1e-9 * hz, 2.0, family, symmetric, energy, (1, 0), 0, index)


def test_a_truss_mode_labelled_blanket_is_still_its_analytic_modescounterpart():
    # The FE modes of a slack blanket (F_x = 10 N/m): the first flexural and torsional modes carry
    # 2e-4 and 3e-4 of their kinetic energy in truss and bar, below the 1e-3 of the labels, so the
    # first mode *labelled* flexural is the second one. Pairing by label gave +100 %.
    modes = (
        _mode(1, 0.044073, "blanket", False, 2.2e-4),
        _mode(2, 0.044088, "blanket", True, 3.2e-4),
        _mode(3, 0.054552, "blanket", False, 1e-4),
        _mode(4, 0.054588, "blanket", True, 1e-15),
        _mode(7, 0.088108, "torsional", False, 1.0e-3 + 1e-6),
        _mode(8, 0.088131, "flexural", True, 1.46e-3),
    )
    flexural, note = counterpart(modes, "flexural", 1, 0.0440878)
    assert flexural.index == 2 and "labelled blanket" in note
    torsional, note = counterpart(modes, "torsional", 1, 0.0440275)  # 0.1 % off: a model-form difference
    assert torsional.index == 1 and note
    # Where the labelled mode is the nearest one, it is kept without a note.
    assert counterpart(modes, "flexural", 1, 0.0881) == (modes[-1], "")
    # No FE mode of the symmetry within 5 %: the labelled one (or none), never a far neighbour.
    assert counterpart(modes, "flexural", 2, 0.3)[0] is None
    # A blanket mode that leaves the truss at rest never stands in for a labelled truss mode, however
    # near: the 1 % between the analytic and the FE truss mode is the model-form error to report.
    near_blanket = (_mode(1, 0.10000, "blanket", True, 1e-15), _mode(2, 0.10100, "flexural", True, 0.5))
    assert counterpart(near_blanket, "flexural", 1, 0.10005) == (near_blanket[1], "")
