"""Shared fixtures: the embedded SSF case."""

import os
import pickle
from concurrent.futures import Future

import pytest
from hypothesis import settings

os.environ.setdefault("MPLBACKEND", "Agg")
# One BLAS thread per process: `make test` runs one worker per core, and OpenBLAS's second thread
# then spins against the other worker (the finite-element property tests took 37 s of CPU instead
# of 6 s on a busy machine). Set before numpy is imported, so the processes the tests start
# (the command line, Dask workers) inherit it.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

# `make test` (and CI) draws the same hypothesis examples on every run, so a red run can be
# rerun and a green one means the same thing twice; `make fuzz` draws fresh examples (up to 1000
# for tests that do not set their own max_examples).
settings.register_profile("default", derandomize=True, database=None)
settings.register_profile("fuzz", derandomize=False, max_examples=1000)
settings.load_profile(os.environ.get("THERMOVIB_HYPOTHESIS_PROFILE", "default"))


@pytest.fixture(scope="session")
def ssf():
    """The SSF array of Table 1 (with the solar-radius correction of docs/paper-readings.md)."""
    from thermovib import load_case

    return load_case("ssf")


def _group(item: pytest.Item) -> str | None:
    names = sorted(
        str(mark.args[0] if mark.args else mark.kwargs.get("name", "default"))
        for mark in item.iter_markers("xdist_group")
    )
    return "_".join(names) or None


@pytest.hookimpl(trylast=True)  # after pytest has ordered the tests by their fixtures' parameters
def pytest_collection_modifyitems(config, items):
    """One unit of work per test file for ``--dist loadgroup``, the expensive units first.

    ``make test`` distributes with ``--dist loadgroup --no-loadscope-reorder``: the tests of a
    file stay on one worker (its module-scoped fixtures, such as a built report, are computed
    once), except where a file gives its tests their own ``xdist_group`` (the report cases: one
    group per case, so the eight reports are shared between the workers). The groups holding
    ``slow`` tests are handed out first, the most ``slow`` tests first, so that the short files
    fill the end of the run on both workers instead of one long file running alone at the end.
    """
    for item in items:
        if _group(item) is None:
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::", 1)[0]))
    slow: dict[str | None, int] = {}
    first_seen: dict[str | None, int] = {}
    for index, item in enumerate(items):
        group = _group(item)
        first_seen.setdefault(group, index)
        slow[group] = slow.get(group, 0) + any(item.iter_markers("slow"))
    items.sort(key=lambda item: (-slow[_group(item)], first_seen[_group(item)]))


class _NoRenderer:
    """Stands in for the report's renderer process where the steps of a test draw no figure."""

    def __init__(self, png_dpi: float):
        self.png_dpi = png_dpi

    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        return None

    def __getattr__(self, name):
        raise AssertionError(f"this test's report steps draw no figure, yet the report called renderer.{name}")


class _UndrawnRenderer(_NoRenderer):
    """The renderer's interface without drawing: each figure is made as in the worker (the
    function that makes it pickled, unpickled and called) and closed undrawn; its files are empty."""

    def submit(self, name, draw):
        from thermovib.plotting.rendering import RenderedFigure  # thermovib after the BLAS settings above

        pickle.loads(pickle.dumps(draw))().close()
        future = Future()
        future.set_result(RenderedFigure(png=b"", svg=b""))
        return future

    def result(self, name, future):
        return future.result()

    def move(self, name, future, other):
        return None  # every figure is done when handed over: none is left to move


@pytest.fixture(scope="session")
def undrawn_renderer():
    """A stand-in for the report's renderer that draws nothing (see tests/report/test_report_cases.py)."""
    return _UndrawnRenderer


@pytest.fixture
def no_figure_renderer(monkeypatch):
    """Reports built in this test start no renderer process (their steps draw no figure).

    Starting the process costs an interpreter and matplotlib (1.5-2 s of CPU) per report, and
    the tests that use this fixture check folders, options and messages of reports made of the
    ``inputs`` step only. The renderer itself is exercised wherever a report draws figures
    (tests/report), including when the report is interrupted or killed.
    """
    from thermovib.report import build

    monkeypatch.setattr(build, "BackgroundRenderer", _NoRenderer)
