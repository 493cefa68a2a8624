"""``thermovib report`` on the SSF case: files, numbers, self-containment, browser rendering, atomicity."""

import html
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
import pytest

from thermovib.report.build import ReportError, build_report

pytestmark = pytest.mark.slow  # the full SSF report (tens of seconds) and report processes started and killed


@pytest.fixture(scope="module")
def report_run(tmp_path_factory):
    """The report of the SSF case, written once by the command a user runs (``thermovib report``)."""
    folder = tmp_path_factory.mktemp("report") / "thermovib-report"
    result = subprocess.run(
        [sys.executable, "-m", "thermovib", "report", "--out", str(folder)], capture_output=True, text=True, timeout=900
    )
    assert result.returncode == 0, result.stderr
    return folder, result


@pytest.fixture(scope="module")
def report(report_run):
    return report_run[0]


@pytest.fixture(scope="module")
def results(report):
    return json.loads((report / "results.json").read_text())


def test_results_json_records_version_and_case(results, ssf):
    import thermovib

    assert results["thermovib_version"] == thermovib.__version__
    assert results["case"]["truss"]["length"] == ssf.truss.length
    assert results["case"]["sun"]["radius"] == ssf.sun.radius


def test_results_equal_library_values(results, ssf):
    from thermovib.geometry.shadow import member_shadow_factor
    from thermovib.structure.modes import blanket_modes, flexural_modes, torsional_modes

    assert results["shadow"]["shadow_factor"] == member_shadow_factor(ssf)
    assert results["modes"]["flexural_hz"] == flexural_modes(ssf, count=3).frequencies_hz.tolist()
    assert results["modes"]["torsional_hz"] == torsional_modes(ssf, count=3).frequencies_hz.tolist()
    assert results["modes"]["blanket_hz"] == blanket_modes(ssf, count=3).frequencies_hz.tolist()
    assert results["modes"]["euler_buckling_load_n"] == ssf.truss.euler_buckling_load


def test_later_analyses_equal_library_values(results, ssf):
    import math

    from thermovib.cross_member.segment import shadowed_segment_temperature
    from thermovib.cross_member.tracking import cross_member_shadow_history
    from thermovib.parallel_member.stability import stability_map
    from thermovib.structure.forced import frequency_response

    angles = [math.radians(a) for a in (5, 10, 20, 30, 40, 50, 60, 70, 80)]
    fig12 = stability_map(ssf, solar_angles=angles, damping_ratios=[0.02, 0.002, 0.0002], cant_angle=0.0)
    assert results["flutter"]["kappa"] == fig12.kappa
    assert [p["eta"] for p in results["flutter"]["points"]] == [p.eta for p in fig12.points]
    assert results["flutter"]["all_stable"] is True
    history = cross_member_shadow_history(ssf, rotation="elastic")
    assert (
        results["cross_shadow"]["elastic"]["longest_section_shadow_s"] == history.to_dict()["longest_section_shadow_s"]
    )
    drop = shadowed_segment_temperature(history).to_dict()["max_temperature_drop_k"]
    assert results["cross_shadow"]["elastic"]["thermal"]["max_temperature_drop_k"] == drop
    peaks = frequency_response(ssf, damping_ratio=0.001).to_dict()["peaks"]
    assert results["frf"]["peaks"] == json.loads(json.dumps(peaks))


def test_paper_comparison_for_ssf(results):
    table = results["paper_comparison"]
    assert table["applicable"] is True
    rows = {row["quantity"]: row for row in table["rows"]}
    assert rows["first flexural frequency [Hz]"]["agrees"] is True
    # The known discrepancies are reported as such, not hidden (see tests/validation).
    assert rows["second flexural frequency [Hz]"]["agrees"] is False
    assert rows["third blanket mode [Hz], nearest Eq. 20 mode (1, 3)"]["agrees"] is False
    assert table["agreeing"] == sum(row["agrees"] for row in table["rows"]) and table["total"] == len(rows)
    assert set(results["conclusions"]) >= {"self_shadowing", "modes", "cross_member", "parallel_member"}
    assert "cannot drive" in results["conclusions"]["cross_member"]


def test_other_case_has_no_paper_table(tmp_path, ssf):
    from thermovib.report.steps import comparison_step

    section = comparison_step(ssf.replace(**{"truss.length": 40.0}), {})
    assert section.results["applicable"] is False and section.results["rows"] == []
    assert "differs from it" in section.results["reason"] and "Not applicable" in section.html


def test_paper_table_only_with_the_papers_settings(ssf):
    from thermovib.report.model import ReportOptions
    from thermovib.report.steps import comparison_step

    section = comparison_step(ssf, {"options": ReportOptions(tolerance_deg=1.0)})
    assert section.results["applicable"] is False and "settings differ" in section.results["reason"]


def test_every_figure_file_is_valid(report, results):
    import matplotlib.image

    figures = results["report"]["figures"]
    assert set(figures) >= {
        "fig03_shad",
        "fig07_flexural_modes",
        "fig08_torsional_modes",
        "fig09_blanket_modes",
        "fig10_frequency_response",
        "fig11_cross_shadow",
        "eq24_segment_temperature",
        "fig12_stability",
        "response_night_to_day",
    }
    for name, files in figures.items():
        png, svg, data = (report / files[kind] for kind in ("png", "svg", "csv"))
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        pixels = matplotlib.image.imread(png)
        assert pixels.shape[0] > 100 and pixels.shape[1] > 100 and np.std(pixels) > 0.01, name
        root = ElementTree.parse(svg).getroot()
        assert root.tag.endswith("svg"), name
        lines = data.read_text().splitlines()
        assert len(lines) >= 2 and lines[0].strip(), name
        columns = json.loads((report / files["columns"]).read_text())["columns"]
        assert [column["name"] for column in columns] == lines[0].split(","), name


def test_html_references_nothing_outside_its_folder(report):
    page = (report / "index.html").read_text()
    references = re.findall(r'(?:src|href)\s*=\s*"([^"]*)"', page) + re.findall(r"url\(([^)]*)\)", page)
    assert references, "expected embedded figures and anchors"
    for reference in references:
        if reference.startswith("figures/"):  # the links to each figure's SVG, PNG and CSV beside the page
            assert (report / reference).is_file(), reference
        else:
            assert reference.startswith("data:") or reference.startswith("#"), reference[:80]
    assert "<script" not in page.lower()
    assert '<meta name="viewport" content="width=device-width, initial-scale=1">' in page


def test_every_figure_links_to_its_svg_and_tables_scroll(report, results):
    page = (report / "index.html").read_text()
    for name in results["report"]["figures"]:
        assert f'<a href="figures/{name}.svg" title="open the scalable figure (SVG)"><img' in page
    assert page.count("<table>") == page.count('<div class="table-scroll"><table>') > 0


def test_report_records_date_version_command_and_input_hash(report_run, results):
    import datetime
    import hashlib

    from thermovib.report.build import run_provenance
    from thermovib.report.model import ReportOptions

    folder, _ = report_run
    run = results["report"]
    assert datetime.datetime.fromisoformat(run["date_utc"]).tzinfo is not None
    assert run["thermovib_version"] == results["thermovib_version"]
    assert run["command_line"] == f"thermovib report --out {folder}"
    assert run["options"] == json.loads(json.dumps(ReportOptions().to_dict()))
    from thermovib import load_case

    again = run_provenance(load_case("ssf"), ReportOptions())
    assert run["inputs_sha256"] == again["inputs_sha256"] and len(hashlib.sha256().hexdigest()) == 64
    assert run_provenance(load_case("ssf"), ReportOptions(quick=True))["inputs_sha256"] != run["inputs_sha256"]
    page = (folder / "index.html").read_text()
    assert run["date_utc"] in page and run["inputs_sha256"][:16] in page and "thermovib report --out" in page
    assert run["name"] == "ssf" and run["warnings"] == []
    assert f'<p class="verdict" id="verdict">{html.escape(run["verdict"])}</p>' in page


def test_html_holds_every_figure(report, results):
    page = (report / "index.html").read_text()
    for name in results["report"]["figures"]:
        assert f'data-figure="{name}"' in page


def _chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.browser
@pytest.mark.skipif(_chromium() is None and not os.environ.get("CI"), reason="chromium not installed (CI installs it)")
def test_page_renders_in_headless_chromium(report, results, tmp_path):
    browser = _chromium()
    assert browser, "CI must install the Debian chromium package"
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        f"--user-data-dir={tmp_path / 'profile'}",
    ]
    url = (report / "index.html").as_uri()
    shot = tmp_path / "page.png"
    subprocess.run(
        [browser, *flags, "--window-size=1200,2000", f"--screenshot={shot}", url],
        check=True,
        capture_output=True,
        timeout=120,
    )
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)
    assert pixels.shape[0] >= 1000
    assert np.std(pixels[..., :3]) > 0.05, "screenshot is blank"
    dom = subprocess.run(
        [browser, *flags, "--dump-dom", url], check=True, capture_output=True, text=True, timeout=120
    ).stdout
    for name in results["report"]["figures"]:
        assert f'data-figure="{name}"' in dom
    # Every embedded image decoded: the DOM keeps them, and none is a broken reference.
    assert dom.count("<img") == len(results["report"]["figures"])


# Headless Chromium will not make a window narrower than 500 px, so the page is laid out in a
# 390 px wide frame (a phone's width); the probe page is the test's, the report has no script.
_NARROW_PROBE = """<!DOCTYPE html><html><body style="margin:0">
<iframe id="page" src="index.html" style="width:390px;height:3000px;border:0"></iframe><script>
document.getElementById("page").addEventListener("load", function () {
  var doc = this.contentDocument, root = doc.documentElement;
  var wide = Array.from(doc.querySelectorAll("body *")).filter(function (e) {
    return e.getBoundingClientRect().right > root.clientWidth + 1 && !e.closest(".table-scroll");
  }).map(function (e) { return e.tagName; });
  document.body.setAttribute("data-layout", JSON.stringify(
    {scroll: root.scrollWidth, client: root.clientWidth, wide: wide}));
});
</script></body></html>"""


@pytest.mark.browser
@pytest.mark.skipif(_chromium() is None and not os.environ.get("CI"), reason="chromium not installed (CI installs it)")
def test_page_does_not_overflow_a_390_px_screen(report, tmp_path):
    import html as html_module

    copy = tmp_path / "report"
    shutil.copytree(report, copy)
    (copy / "probe.html").write_text(_NARROW_PROBE)
    dom = subprocess.run(
        [
            _chromium(),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--allow-file-access-from-files",
            "--virtual-time-budget=10000",
            f"--user-data-dir={tmp_path / 'profile'}",
            "--window-size=800,2000",
            "--dump-dom",
            (copy / "probe.html").as_uri(),
        ],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    layout = json.loads(html_module.unescape(re.search(r'data-layout="([^"]*)"', dom).group(1)))
    assert layout["client"] == 390
    assert layout["scroll"] <= layout["client"], layout
    assert layout["wide"] == [], layout


@pytest.mark.usefixtures("no_figure_renderer")
def test_failed_step_keeps_previous_report(tmp_path, ssf):
    from thermovib.errors import ConvergenceError
    from thermovib.report.steps import inputs_step

    target = tmp_path / "out"
    build_report(ssf, target, quiet=True, steps=[("inputs", "case inputs", inputs_step)])
    before = (target / "index.html").read_text()

    def failing(array, context):
        raise ConvergenceError("series did not converge")

    with pytest.raises(ReportError, match="step 'broken analysis' failed: ConvergenceError: series did not converge"):
        build_report(
            ssf,
            target,
            quiet=True,
            steps=[("inputs", "case inputs", inputs_step), ("broken", "broken analysis", failing)],
        )
    assert (target / "index.html").read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def _start_report(target: Path):
    return subprocess.Popen(
        [sys.executable, "-m", "thermovib", "report", "--out", str(target)],
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        # SIGINT as at a terminal: a child inherits an ignored SIGINT (a Dask cluster of an earlier
        # test in this worker can leave it so), and Python then installs no KeyboardInterrupt handler.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def _wait_for_workspace(process, parent: Path, timeout: float = 60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if any(p.name.startswith(".out.tmp-") for p in parent.iterdir()):
            return True
        if process.poll() is not None:
            return False
        time.sleep(0.02)
    return False


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_interrupted_report_leaves_nothing(tmp_path, signum):
    target = tmp_path / "out"
    process = _start_report(target)
    assert _wait_for_workspace(process, tmp_path), process.communicate()
    process.send_signal(signum)
    process.communicate(timeout=60)
    assert process.returncode != 0
    assert list(tmp_path.iterdir()) == []


@pytest.mark.usefixtures("no_figure_renderer")  # in this process; the killed one has its renderer
def test_killed_report_leaves_previous_and_next_run_cleans_up(tmp_path, ssf):
    from thermovib.report.steps import inputs_step

    target = tmp_path / "out"
    build_report(ssf, target, quiet=True, steps=[("inputs", "case inputs", inputs_step)])
    before = (target / "index.html").read_text()
    process = _start_report(target)
    assert _wait_for_workspace(process, tmp_path), process.communicate()
    process.kill()  # SIGKILL: no clean-up possible in the process itself
    process.communicate(timeout=60)
    assert (target / "index.html").read_text() == before  # the previous report is intact
    build_report(ssf, target, quiet=True, steps=[("inputs", "case inputs", inputs_step)])
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # the stale workspace is gone


def test_report_cli_prints_location_and_progress(report_run):
    folder, result = report_run
    assert result.stdout.strip() == str(folder.resolve() / "index.html")
    assert re.search(r"\[1/\d+\] case inputs: \d+\.\d\d s \(elapsed", result.stderr)


@pytest.mark.usefixtures("no_figure_renderer")
def test_report_cli_quiet_prints_only_the_location(tmp_path, monkeypatch, capsys):
    from thermovib.cli import main
    from thermovib.report import build
    from thermovib.report.steps import inputs_step

    monkeypatch.setattr(build, "STEPS", [("inputs", "case inputs", inputs_step)])
    assert main(["report", "--quiet", "--out", str(tmp_path / "r")]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and captured.out.strip() == str((tmp_path / "r").resolve() / "index.html")


def test_report_bad_case_exit_2_writes_nothing(tmp_path, capsys):
    # In this process: the exit code of the installed command is tested by
    # tests/cli/test_cli_foundation.py::test_installed_command_exit_code.
    from thermovib.cli import main

    assert main(["report", "--case", str(tmp_path / "none.toml"), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def _undrawable_step(array, context):
    """A step whose figure fails only when drawn: mathtext is parsed at draw time, in the renderer."""
    from thermovib.plotting import new_axes
    from thermovib.report.model import Figure, Section
    from thermovib.results import Table

    plot = new_axes()
    plot.ax.plot([0.0, 1.0], [0.0, 1.0])
    plot.ax.set_title("$\\frac{1}{$")
    data = Table.of([("x", "", "abscissa")], [[0.0, 1.0]])
    return Section("broken", "Broken figure", {}, [Figure("broken_figure", "broken", "-", plot, data)])


def test_figure_drawing_error_is_one_line_and_writes_nothing(tmp_path, ssf):
    target = tmp_path / "out"
    with pytest.raises(ReportError) as raised:
        build_report(ssf, target, quiet=True, steps=[("broken", "broken drawing", _undrawable_step)])
    message = str(raised.value)
    assert "\n" not in message
    assert message.startswith("report step 'broken drawing' failed: RenderingError: figure 'broken_figure' could not")
    assert "ValueError" in message
    assert list(tmp_path.iterdir()) == []


def _process_fields(stat: Path) -> list[str]:
    return stat.read_text().rsplit(")", 1)[1].split()  # state, parent pid, ...


def _running(pid: int) -> bool:
    try:
        return _process_fields(Path(f"/proc/{pid}/stat"))[0] != "Z"  # a zombie has exited
    except OSError:
        return False


def _children(pid: int) -> set[int]:
    children = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = _process_fields(stat)
        except OSError:
            continue
        if int(fields[1]) == pid:
            children.add(int(stat.parent.name))
    return children


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc to find the renderer process")
def test_killed_report_leaves_no_renderer_process(tmp_path):
    process = _start_report(tmp_path / "out")
    deadline = time.monotonic() + 60
    while not (workers := _children(process.pid)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert workers, process.communicate()
    process.kill()
    process.communicate(timeout=60)
    deadline = time.monotonic() + 20
    while (alive := {pid for pid in workers if _running(pid)}) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not alive, "the renderer outlived the killed report"
