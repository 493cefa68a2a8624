"""The report on the cases engineers bring: every valid case runs and its verdicts are the computed ones.

Each report costs seconds, so the cases run with ``ReportOptions(quick=True)`` (coarser grids,
shorter response): the verdicts checked here do not depend on that resolution. Drawing the
thirteen figures (PNG and SVG) is most of a report's cost, so it is done for the cases marked
DRAWN, which between them take each figure through its different paths (cross-member section
not applicable, applicable; stable and fluttering truss); the other cases make every figure
from its pickled ``Figure.draw``, as the renderer process does, but draw none.
"""

import json
import math

import pytest

from thermovib.parallel_member.stability import stability_map
from thermovib.report import build
from thermovib.report.build import build_report
from thermovib.report.model import ReportOptions

QUICK = ReportOptions(quick=True)
DRAWN = {"cant 0 deg (the geometry of Fig. 12)", "cant 20 deg", "fluttering 240 m truss"}


CASES = {
    "cant 0 deg (the geometry of Fig. 12)": {"truss.cant_angle": 0.0},
    "cant 0.5 deg (on the tolerance band)": {"truss.cant_angle": math.radians(0.5)},
    "cant 14 deg": {"truss.cant_angle": math.radians(14.0)},
    "cant 20 deg": {"truss.cant_angle": math.radians(20.0)},
    "cant 30 deg": {"truss.cant_angle": math.radians(30.0)},
    "stiff truss": {"truss.torsional_stiffness": 4e5},
    "slack blanket": {"blanket.tension_x": 22.776},
    "fluttering 240 m truss": {"truss.length": 240.0},
}


# One xdist group per case: `make test` shares the eight reports between its workers, and the
# tests of one case stay together, on the worker that built its report.
@pytest.fixture(
    scope="module",
    params=[pytest.param(name, marks=pytest.mark.xdist_group(f"report case: {name}")) for name in CASES],
    ids=list(CASES),
)
def case_report(request, ssf, tmp_path_factory, undrawn_renderer):
    array = ssf.replace(**CASES[request.param])
    with pytest.MonkeyPatch.context() as patch:
        if request.param not in DRAWN:
            patch.setattr(build, "BackgroundRenderer", undrawn_renderer)
        folder = build_report(array, tmp_path_factory.mktemp("case") / "report", quiet=True, options=QUICK)
    return array, folder, json.loads((folder / "results.json").read_text()), request.param in DRAWN


@pytest.mark.slow
def test_report_completes_with_every_section(case_report):
    _array, folder, results, drawn = case_report
    for key in ("inputs", "shadow", "modes", "frf", "cross_shadow", "flutter", "environment", "response"):
        section = results[key]
        assert section.get("applicable", True) or section["reason"], key
    page = (folder / "index.html").read_text()
    assert 'class="verdict"' in page and results["report"]["verdict"].startswith("Verdict for ")
    for name, files in results["report"]["figures"].items():
        assert all((folder / path).is_file() for path in files.values()), name
        assert not drawn or all((folder / path).stat().st_size > 0 for path in files.values()), name


@pytest.mark.slow
def test_cross_member_section_says_why_it_does_not_apply(case_report):
    array, folder, results, _drawn = case_report
    cross = results["cross_shadow"]
    cant_deg = math.degrees(array.truss.cant_angle)
    if abs(cant_deg) <= QUICK.tolerance_deg:
        assert cross["applicable"] is False and "within the tolerance band" in cross["reason"]
    elif cross.get("applicable") is False:
        assert "no section is ever shadowed" in cross["reason"]
        assert cross["largest_rotation_amplitude_deg"] < cant_deg - QUICK.tolerance_deg
    else:
        assert cross["total"]["shadowed"] or cross["elastic"]["shadowed"]
    conclusion = results["conclusions"]["cross_member"]
    assert ("not applicable" in conclusion) == (cross.get("applicable") is False)
    assert "Not applicable" in (folder / "index.html").read_text() or cross.get("applicable", True)


@pytest.mark.slow
def test_flutter_verdict_counts_the_points_that_flutter(case_report):
    array, _folder, results, _drawn = case_report
    angles = [math.radians(value) for value in QUICK.solar_angles_deg]
    library = stability_map(array, solar_angles=angles, damping_ratios=QUICK.damping_ratios, cant_angle=0.0)
    unstable = sum(not point.stable for point in library.points)
    total = len(library.points)
    verdict = results["flutter"]["verdict"]
    if unstable == 0:
        assert f"stable at all {total} points" in verdict
    else:
        assert f"THERMAL FLUTTER at {unstable} of {total} points" in verdict or f"at all {total} points" in verdict
    growing = sum(point.growth_rate > 0 for point in library.points if math.isfinite(point.growth_rate))
    assert f"grows at {growing} and decays at" in verdict
    assert ("THERMAL FLUTTER" in results["report"]["verdict"]) == (
        unstable > 0 or not results["flutter"]["at_case_cant_angle"]["all_stable"]
    )


@pytest.mark.slow
def test_response_verdict_follows_the_sign_of_the_rate(case_report):
    _array, _folder, results, _drawn = case_report
    rate = results["response"]["radiation"]["fitted_rate_per_s"]
    verdict = results["response"]["verdict"]
    if rate is None:
        assert "no fitted vibration rate" in verdict
    else:
        assert ("grows" in verdict) == (rate > 0) and ("decays" in verdict) == (rate <= 0)


@pytest.mark.slow
def test_variant_is_named_after_its_file_and_lists_its_changes(case_report):
    _array, folder, results, _drawn = case_report
    changed = {row["field"] for row in results["inputs"]["differences_from_preset"]}
    assert results["inputs"]["derived_from_preset"] == "ssf" and changed
    assert results["report"]["name"] == "custom (variant of ssf)"
    page = (folder / "index.html").read_text()
    assert "Changes from the <code>ssf</code> preset" in page
    assert all(field in page for field in changed)


def test_fluttering_truss_is_reported_as_such(ssf):
    from thermovib.report.steps import conclusions_step, flutter_step

    context = {"options": QUICK}
    context["flutter"] = flutter_step(ssf.replace(**{"truss.length": 240.0}), context).results
    assert context["flutter"]["all_stable"] is False
    statements = conclusions_step(ssf, context).results
    assert "THERMAL FLUTTER" in statements["parallel_member"] and "THERMAL FLUTTER" in statements["verdict"]
    stable_points = sum(point["stable"] for point in context["flutter"]["points"])
    assert stable_points > 0 and f"stable at the other {stable_points}" in statements["parallel_member"]


def test_a_verdict_resting_on_a_wrong_omega0_says_so(ssf):
    from thermovib.report.steps import conclusions_step, flutter_step

    # P = 11,000 N, 96 % of where this array buckles: the single-mode omega_0 is 0.19 Hz against an
    # exact 0.046 Hz, and every margin inherits that. The verdict said "stable" without a word of it.
    near = ssf.replace(**{"truss.axial_load": 11000.0})
    context = {"options": QUICK}
    context["flutter"] = flutter_step(near, context).results
    caveat = "These margins rest on the single-mode omega_0 of Eq. (31a), +314 % off the exact first flexural"
    assert caveat in context["flutter"]["verdict"]
    assert caveat in conclusions_step(near, context).results["parallel_member"]
    assert "single-mode omega_0" not in flutter_step(ssf, {"options": QUICK}).results["verdict"]


@pytest.mark.parametrize("error, caveat", [(0.47, True), (-0.2, True), (6e-6, False), (None, False)])
def test_a_fitted_rate_far_from_eq34_is_not_stated_bare(error, caveat):
    from thermovib.report.prose import response_verdict

    # --quick with a damping of 1e-6: the 300 s record at rtol 1e-6 fits -6.19e-7 1/s where Eq. 34
    # gives -4.20e-7 1/s; the verdict stated it as the decay rate.
    summary = {
        "fitted_rate_per_s": -6.186e-07,
        "predicted_rate_per_s": -4.198e-07,
        "rate_error": error,
        "duration_s": 300.0,
        "solar_angle_deg": 80.0,
        "final_tip_displacement_m": -0.0079,
        "final_quasi_static_m": -0.0079,
    }
    text = response_verdict(summary)
    assert ("this record does not resolve the rate" in text) is caveat
    assert not caveat or f"{100 * abs(error):.2g} % apart" in text


def test_a_frequency_response_without_a_peak_says_so(ssf):
    import dataclasses

    from thermovib.report.steps import frf_step

    section = frf_step(ssf, {"options": dataclasses.replace(QUICK, excitation_damping_ratio=0.9)})
    assert section.results["peaks"] == [] and "No resonance peak between" in section.html
    assert "<table" not in section.html


def test_the_eclipse_exit_section_runs_at_the_time_domain_sections_point(ssf):
    import dataclasses

    from thermovib.report.eclipse import eclipse_exit_step

    # It ran at theta_s 80 deg, zeta 0.002 and the case's cant whatever the --response-* settings,
    # while the time-domain section beside it used those settings and gamma = 0.
    options = dataclasses.replace(QUICK, response_solar_angle_deg=60.0, response_damping_ratio=0.01)
    section = eclipse_exit_step(ssf, {"options": options})
    results = section.results
    assert (results["solar_angle_deg"], results["damping_ratio"], results["cant_angle_deg"]) == (60.0, 0.01, 0.0)
    assert "as the time-domain section" in section.html


def test_no_fitted_rate_says_why():
    from thermovib.report.prose import response_verdict

    # A 220 m truss: omega_0 = 0.0237 rad/s, a 265 s period, in the 300 s of a quick report.
    summary = {
        "fitted_rate_per_s": None,
        "predicted_rate_per_s": -1e-5,
        "rate_error": None,
        "duration_s": 300.0,
        "solar_angle_deg": 80.0,
        "final_tip_displacement_m": -1.02,
        "final_quasi_static_m": -1.15,
        "omega0_rad_s": 0.0237,
    }
    assert "shorter than the 2.5 periods of 2 pi / omega_0 = 265.1 s the fit needs" in response_verdict(summary)
