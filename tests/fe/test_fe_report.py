"""The report's model-form-error section (report/fe.py)."""

import pickle

import pytest

from thermovib.report.fe import QUICK_MESH, REPORT_MODES, fe_step
from thermovib.report.model import ReportOptions
from thermovib.report.steps import STEPS


@pytest.fixture(scope="module")
def section(ssf):
    return fe_step(ssf, {})


def test_section_results_and_body(section):
    results = section.results
    assert section.key == "fe"
    assert len(results["modes"]) == REPORT_MODES
    assert results["largest_relative_discretisation_error"] < 3e-3
    assert results["first_mode_differences"]["torsional"]["cause"].startswith("F_y")
    assert "flutter margin" in results["conclusion"]
    assert "<table>" in section.html and "Richardson" in section.html and "F_y" in section.html


def test_section_figure_can_be_handed_to_the_renderer(section):
    (figure,) = section.figures
    assert len(figure.table) == REPORT_MODES
    drawn = pickle.loads(pickle.dumps(figure.draw))()  # as the report's renderer process does
    assert len(drawn.axes) == 6  # the first six FE modes
    drawn.close()


def test_step_comes_right_after_the_modes_it_checks_and_before_the_conclusions():
    keys = [key for key, _, _ in STEPS]
    assert keys.index("fe") == keys.index("modes") + 1 and keys.index("fe") < keys.index("conclusions")


def test_quick_runs_the_study_on_the_coarser_meshes(ssf, section):
    quick = fe_step(ssf, {"options": ReportOptions(quick=True)})
    assert quick.results["mesh"]["nx"] == QUICK_MESH.refined(2).axial < section.results["mesh"]["nx"]
    assert f"finest NX = {QUICK_MESH.refined(2).axial}" in quick.html
    for family in ("flexural", "torsional"):  # the first modes' model-form differences are unchanged
        fine, coarse = (s.results["first_mode_differences"][family]["relative_difference"] for s in (section, quick))
        assert coarse == pytest.approx(fine, abs=1e-5)
