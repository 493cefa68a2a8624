"""The background renderer and the fixed figure layout.

* The worker is a fork of this process (Linux) or a script that imports matplotlib and pyvips
  only, and either draws the same files; the renderer tests run with both.
* The PNG is the SVG rasterised: it has the chosen resolution and shows what matplotlib's own
  raster backend draws, and both files are reproducible.
* libvips is never loaded in this process (a fork after it may hang), and a process that has
  loaded it starts the script instead of forking.
* Leaving the renderer ends its process, normally or by an exception.
* A figure laid out with fixed margins has its panels where the margins say and, for the
  report's plots on the SSF case, no text outside the figure.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import pytest

from thermovib.plotting import Margins, new_axes, render_worker, rendering
from thermovib.plotting.rendering import BackgroundRenderer, RenderingError, render_figures

DPI = 60


def _line_plot(title: str):
    plot = new_axes(figsize=(3.0, 2.0))
    plot.ax.plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.5])
    plot.ax.set_title(title)
    return plot


@pytest.fixture(params=["fork", "script"])
def worker_start(request, monkeypatch):
    """Each test with the forked worker (where this platform allows it) and with the script."""
    if request.param == "fork" and not rendering.FORK_WORKER:
        pytest.skip("this platform starts the worker as a script")
    monkeypatch.setattr(rendering, "FORK_WORKER", request.param == "fork")
    return request.param


def test_the_worker_is_started_the_chosen_way(worker_start):
    with BackgroundRenderer(png_dpi=DPI) as renderer:
        renderer.result("line", renderer.submit("line", _line_plot("started")))
        forked = isinstance(renderer._process, rendering._ForkedWorker)
    assert forked == (worker_start == "fork")
    assert renderer._process.returncode == 0


def test_worker_script_imports_only_the_standard_library_matplotlib_and_pyvips():
    tree = ast.parse(Path(render_worker.__file__).read_text(encoding="utf-8"))
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            imported.add((node.module or "").split(".")[0])
    assert "thermovib" not in imported
    assert {"matplotlib", "pyvips"} <= imported


def test_the_forked_worker_and_the_script_draw_the_same_files(monkeypatch):
    if not rendering.FORK_WORKER:
        pytest.skip("this platform starts the worker as a script")
    drawn = []
    for forked in (True, False):
        monkeypatch.setattr(rendering, "FORK_WORKER", forked)
        drawn.append(render_figures([("line", _line_plot("same bytes"))], png_dpi=DPI)[0])
    assert drawn[0] == drawn[1]
    assert drawn[0].svg.lstrip().startswith(b"<?xml") and b"<svg" in drawn[0].svg


def test_the_png_has_the_chosen_resolution_and_both_files_are_reproducible():
    import io

    import matplotlib.image

    first, second = render_figures([(name, _line_plot("reproducible")) for name in ("first", "second")], png_dpi=DPI)
    assert first == second
    pixels = matplotlib.image.imread(io.BytesIO(first.png))
    assert pixels.shape[:2] == (round(2.0 * DPI), round(3.0 * DPI))  # figsize (3 in, 2 in) at DPI
    assert pixels[..., :3].min() < 0.5 and pixels[..., :3].max() == 1.0  # dark lines on the white figure


def test_the_png_shows_what_matplotlib_draws():
    """The rasterised SVG against matplotlib's own raster backend (Agg), for a figure with text, a
    log axis (mathtext tick labels), a legend and an image: same size, and 6 x 6 pixel block
    averages that differ only where the two rasterisers antialias glyphs and edges differently
    (here at most 0.17 of full scale, 0.008 on average; the Agg image shifted by 2 pixels differs
    from itself by 0.33 at most, and a missing label or image by more)."""
    import io
    import pickle

    import matplotlib.image
    import numpy as np

    plot = new_axes(figsize=(4.0, 3.0))
    plot.ax.semilogy([1.0, 2.0, 3.0], [1e-2, 1.0, 1e2], label="$\\theta_E/\\theta_0$")
    plot.ax.imshow(np.arange(12.0).reshape(3, 4), extent=(1.5, 2.5, 1e-1, 1e1), aspect="auto")
    plot.ax.set(title="rasterised", xlabel="frequency [Hz]")
    plot.ax.legend()
    plot.figure.set_layout_engine("none")
    agg = io.BytesIO()
    pickle.loads(pickle.dumps(plot.figure)).savefig(agg, format="png", dpi=DPI)
    rendered = render_figures([("check", plot)], png_dpi=DPI)[0]
    ours, reference = (matplotlib.image.imread(io.BytesIO(data))[..., :3] for data in (rendered.png, agg.getvalue()))
    assert ours.shape == reference.shape

    def blocks(pixels, size=6):
        rows, columns = (extent // size * size for extent in pixels.shape[:2])
        return pixels[:rows, :columns].reshape(rows // size, size, columns // size, size, 3).mean(axis=(1, 3))

    difference = np.abs(blocks(ours) - blocks(reference))
    assert difference.max() < 0.25 and difference.mean() < 0.015


def test_libvips_is_never_loaded_here_and_a_process_that_has_it_does_not_fork(monkeypatch):
    import sys
    import types

    render_figures([("line", _line_plot("no libvips here"))], png_dpi=DPI)
    assert "pyvips" not in sys.modules
    monkeypatch.setattr(rendering, "FORK_WORKER", True)
    assert rendering.forks()
    monkeypatch.setitem(sys.modules, "pyvips", types.ModuleType("pyvips"))
    assert not rendering.forks()


@pytest.mark.usefixtures("worker_start")
def test_a_figure_that_fails_to_draw_is_one_error_here_and_in_the_worker():
    with BackgroundRenderer(png_dpi=DPI) as renderer:
        first = renderer.submit("broken", _line_plot("$\\frac{1}{$"))
        with pytest.raises(RenderingError, match="figure 'broken' could not be drawn: ValueError"):
            renderer.result("broken", first)
        # The worker survives a figure it could not draw.
        assert renderer.result("fine", renderer.submit("fine", _line_plot("fine"))).png
        with pytest.raises(RenderingError, match="ValueError") as raised:
            render_figures([("broken again", _line_plot("$\\frac{1}{$"))], png_dpi=DPI)
        assert "\n" not in str(raised.value)


@pytest.mark.usefixtures("worker_start")
def test_a_renderer_given_no_figure_starts_no_process():
    """A report whose steps draw nothing pays no interpreter and matplotlib start-up."""
    with BackgroundRenderer(png_dpi=DPI) as renderer:
        pass
    assert renderer._process is None
    with pytest.raises(KeyboardInterrupt), BackgroundRenderer(png_dpi=DPI) as stopped:
        raise KeyboardInterrupt
    assert stopped._process is None and not stopped._dispatcher.is_alive()


@pytest.mark.usefixtures("worker_start")
def test_leaving_by_an_exception_stops_the_worker():
    with pytest.raises(KeyboardInterrupt), BackgroundRenderer(png_dpi=DPI) as renderer:
        for index in range(3):
            renderer.submit(f"figure {index}", _line_plot(str(index)))
        raise KeyboardInterrupt
    assert renderer._process.poll() is not None


def test_fixed_margins_place_the_panels():
    margins = Margins(left=1.0, right=0.5, bottom=0.75, top=0.25, row_gap=0.5, column_gap=0.8)
    plot = new_axes(figsize=(8.0, 6.0), rows=2, columns=2, margins=margins)
    width, height = plot.figure.get_size_inches()
    boxes = [ax.get_position() for ax in plot.axes]
    assert math.isclose(boxes[0].x0 * width, 1.0) and math.isclose((1 - boxes[1].x1) * width, 0.5)
    assert math.isclose(boxes[2].y0 * height, 0.75) and math.isclose((1 - boxes[0].y1) * height, 0.25)
    assert math.isclose((boxes[1].x0 - boxes[0].x1) * width, 0.8)
    assert math.isclose((boxes[0].y0 - boxes[2].y1) * height, 0.5)
    plot.close()


def _report_plots(ssf):
    from thermovib.design.sensitivity import sensitivities
    from thermovib.geometry.shadow import shadow_family
    from thermovib.parallel_member.stability import stability_map
    from thermovib.structure.forced import frequency_response
    from thermovib.structure.modes import free_vibration

    modes = free_vibration(ssf, count=3)
    yield "fig03", shadow_family(ssf, [10.0, 20.0, 40.0, 100.0], points=51)
    yield "fig07", modes.flexural
    yield "fig09", modes.blanket
    yield "fig10", frequency_response(ssf, damping_ratio=0.001, points=101)
    angles = [math.radians(value) for value in (5, 20, 40, 60, 80)]
    yield "fig12", stability_map(ssf, solar_angles=angles, damping_ratios=[0.02, 0.002], cant_angle=0.0)
    yield "tornado", sensitivities(ssf, solar_angles=math.radians(80.0), damping_ratios=0.002, cant_angle=0.0)


def test_no_text_of_a_report_plot_leaves_the_figure(ssf):
    """Each panel's tight box (tick labels drawn, axis labels, title, legend) lies inside the figure."""
    from thermovib.plotting.shadow import plot_shadow_profiles

    for name, result in _report_plots(ssf):
        plot = plot_shadow_profiles(result) if name == "fig03" else result.plot()
        figure = plot.figure
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        bounds = figure.bbox
        for ax in figure.axes:
            if not ax.get_visible():
                continue
            box = ax.get_tightbbox(renderer)
            assert box.x0 >= bounds.x0 - 1 and box.x1 <= bounds.x1 + 1, (name, ax.get_title(), box, bounds)
            assert box.y0 >= bounds.y0 - 1 and box.y1 <= bounds.y1 + 1, (name, ax.get_title(), box, bounds)
        plot.close()


@pytest.mark.skipif(not rendering.FORK_WORKER, reason="this platform starts the worker as a script")
def test_a_failed_fork_falls_back_to_the_script(monkeypatch):
    def no_fork():
        raise OSError("out of memory")

    monkeypatch.setattr(rendering.os, "fork", no_fork)
    with BackgroundRenderer(png_dpi=DPI) as renderer:
        drawn = renderer.result("line", renderer.submit("line", _line_plot("fallback")))
        assert not isinstance(renderer._process, rendering._ForkedWorker)
    assert drawn.png[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.usefixtures("worker_start")
def test_the_worker_ends_with_its_renderer_while_another_one_runs():
    """A forked worker must not hold the pipes of another renderer's worker open (that one would
    never see the end of its requests)."""
    import time

    first = BackgroundRenderer(png_dpi=DPI).__enter__()
    first.result("first", first.submit("first", _line_plot("first")))
    with BackgroundRenderer(png_dpi=DPI) as second:
        second.result("second", second.submit("second", _line_plot("second")))
        started = time.monotonic()
        first.__exit__(None, None, None)
        assert first._process.returncode == 0 and time.monotonic() - started < 5.0


@pytest.mark.usefixtures("worker_start")
def test_an_ignored_sigchld_does_not_fail_the_renderer():
    """With SIGCHLD ignored (inherited from some launchers) the system reaps the worker itself."""
    import signal

    previous = signal.signal(signal.SIGCHLD, signal.SIG_IGN)
    try:
        with BackgroundRenderer(png_dpi=DPI) as renderer:
            assert renderer.result("line", renderer.submit("line", _line_plot("reaped"))).png
        assert renderer._process.returncode == 0
    finally:
        signal.signal(signal.SIGCHLD, previous)


def test_a_renderer_used_off_the_main_thread_starts_the_script(monkeypatch):
    import threading

    monkeypatch.setattr(rendering, "FORK_WORKER", True)
    outcome = {}

    def draw():
        with BackgroundRenderer(png_dpi=DPI) as renderer:
            outcome["png"] = renderer.result("line", renderer.submit("line", _line_plot("thread"))).png
            outcome["forked"] = isinstance(renderer._process, rendering._ForkedWorker)

    worker = threading.Thread(target=draw)
    worker.start()
    worker.join(timeout=120)
    assert outcome == {"png": outcome.get("png"), "forked": False} and outcome["png"][:4] == b"\x89PNG"


@pytest.mark.usefixtures("worker_start")
def test_figures_not_started_move_to_a_second_worker_and_the_rest_come_from_the_first():
    with BackgroundRenderer(png_dpi=DPI) as first, BackgroundRenderer(png_dpi=DPI) as second:
        futures = [first.submit(f"figure {index}", _line_plot(f"figure {index}")) for index in range(6)]
        moved = {}
        for index in reversed(range(6)):
            future = first.move(f"figure {index}", futures[index], second)
            if future is None:
                break
            moved[index] = future
        left = [index for index in range(6) if index not in moved]
        assert left, "the first worker had started none"
        assert moved, "the first worker had started all six (it draws one at a time)"
        for index in left:
            assert first.move(f"figure {index}", futures[index], second) is None  # it has it already
            assert first.result(f"figure {index}", futures[index]).png[:8] == b"\x89PNG\r\n\x1a\n"
        for index, future in moved.items():
            assert futures[index].cancelled()
            assert second.result(f"figure {index}", future).png[:8] == b"\x89PNG\r\n\x1a\n"
    assert first._process.returncode == 0


def test_forkability_is_decided_without_choosing_a_backend(monkeypatch):
    """On a desktop, choosing a backend would load a window toolkit and then refuse the fork."""
    import matplotlib

    from thermovib import plotting

    asked = []
    real = matplotlib.get_backend

    def spy(*args, **kwargs):
        asked.append(kwargs.get("auto_select", True))
        return real(*args, **kwargs)

    monkeypatch.setattr(matplotlib, "get_backend", spy)
    monkeypatch.setattr(rendering, "FORK_WORKER", True)
    assert rendering.forks() and asked and not any(asked)
    monkeypatch.setattr(rendering, "chosen_backend", lambda: None)  # nothing chosen yet
    assert rendering.forks()
    monkeypatch.setattr(rendering, "chosen_backend", lambda: "tkagg")
    assert not rendering.forks()
    chosen = []
    monkeypatch.setattr(plotting, "chosen_backend", lambda: None)
    monkeypatch.setattr(matplotlib, "use", chosen.append)
    monkeypatch.delenv("MPLBACKEND", raising=False)
    plotting.pyplot()
    assert chosen == ["Agg"]


@pytest.mark.usefixtures("worker_start")
def test_a_figure_the_second_renderer_cannot_take_stays_with_the_first():
    with BackgroundRenderer(png_dpi=DPI) as first:
        futures = [first.submit(f"figure {index}", _line_plot(f"figure {index}")) for index in range(3)]
        closed = BackgroundRenderer(png_dpi=DPI)
        closed.__exit__(None, None, None)
        with pytest.raises(RenderingError, match="died"):
            first.move("figure 2", futures[2], closed)
        assert not futures[2].cancelled()
        assert all(first.result(f"figure {index}", future).png for index, future in enumerate(futures))


def _half_made_figure():
    new_axes(figsize=(2.0, 2.0))
    raise ValueError("failed after making its figure")


def test_the_worker_closes_what_a_failed_figure_function_made(monkeypatch):
    import io
    import pickle
    import signal

    import matplotlib.pyplot as plt

    requests = io.BytesIO()
    for _ in range(3):
        pickle.dump((pickle.dumps(_half_made_figure), DPI), requests)
    requests.seek(0)
    answers = io.BytesIO()
    before = set(plt.get_fignums())
    previous = signal.getsignal(signal.SIGINT)
    try:
        render_worker.serve(requests, answers)  # here, in this process: the loop of the worker
    finally:
        signal.signal(signal.SIGINT, previous)
    answers.seek(0)
    replies = [pickle.load(answers) for _ in range(3)]
    assert all(reply == ("error", "ValueError: failed after making its figure") for reply in replies)
    assert set(plt.get_fignums()) <= before
