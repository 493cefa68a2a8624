"""Build the report folder atomically: index.html, results.json, figures/ (PNG, SVG, CSV).

The report is assembled in a temporary folder next to the target and moved into place only when
every analysis has succeeded, so an interrupted or failed run leaves the previous report (or
nothing), never a half-written one. SIGTERM is turned into a clean abort for the same reason;
temporary folders left by a SIGKILL are removed by the next run.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from thermovib.config import SolarArray
from thermovib.errors import ConvergenceError, InputError
from thermovib.plotting import pyplot
from thermovib.report.html import render_page
from thermovib.report.model import Figure, ReportError, Section, Step
from thermovib.report.steps import STEPS
from thermovib.results import provenance, to_json


def _temporary_prefix(target: Path) -> str:
    return f".{target.name}.tmp-"


def _remove_stale(target: Path) -> None:
    """Remove temporary folders of earlier runs whose process no longer exists."""
    pattern = re.compile(re.escape(_temporary_prefix(target)) + r"(\d+)-")
    for candidate in target.parent.glob(_temporary_prefix(target) + "*"):
        match = pattern.match(candidate.name)
        if not match:
            continue
        pid = int(match.group(1))
        try:
            os.kill(pid, 0)
            alive = pid != os.getpid()
        except ProcessLookupError:
            alive = False
        except PermissionError:
            alive = True
        if not alive:
            shutil.rmtree(candidate, ignore_errors=True)


def _write_figure(folder: Path, item: Figure) -> dict[str, str]:
    png, svg, data = folder / f"{item.name}.png", folder / f"{item.name}.svg", folder / f"{item.name}.csv"
    figure = item.plot.figure
    figure.savefig(png, dpi=110)
    # Keep the layout the PNG computed: a second constrained-layout pass would double the cost.
    figure.set_layout_engine("none")
    figure.savefig(svg)
    pyplot().close(figure)
    data.write_text(item.table.to_csv(), encoding="utf-8", newline="")
    return {"png": f"figures/{png.name}", "svg": f"figures/{svg.name}", "csv": f"figures/{data.name}"}


class _Progress:
    def __init__(self, quiet: bool, total: int):
        self.quiet, self.total, self.start = quiet, total, time.perf_counter()

    def step(self, index: int, title: str, seconds: float) -> None:
        if not self.quiet:
            print(
                f"[{index}/{self.total}] {title}: {seconds:.2f} s (elapsed {time.perf_counter() - self.start:.1f} s)",
                file=sys.stderr,
                flush=True,
            )

    def note(self, text: str) -> None:
        if not self.quiet:
            print(text, file=sys.stderr, flush=True)


def _raise_on_sigterm(signum, frame):  # pragma: no cover - exercised through a subprocess test
    raise KeyboardInterrupt(f"signal {signum}")


def build_report(
    array: SolarArray, out_dir: str | Path = "thermovib-report", *, quiet: bool = False, steps: list[Step] | None = None
) -> Path:
    """Run every analysis of the paper for ``array`` and write the report folder.

    Parameters
    ----------
    array : SolarArray
        The case to analyse.
    out_dir : str or Path
        Target folder (replaced as a whole at the end of a successful run).
    quiet : bool
        Suppress the progress lines on stderr.
    steps : list, optional
        The analysis steps (default: :data:`thermovib.report.steps.STEPS`).

    Returns
    -------
    Path
        The report folder.

    Raises
    ------
    ReportError
        If an analysis failed; the previous report (if any) is left untouched.
    """
    steps = STEPS if steps is None else steps
    target = Path(out_dir).resolve()
    if target.exists() and not target.is_dir():
        raise InputError(f"--out = {str(out_dir)!r}: exists and is not a folder")
    target.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale(target)
    previous_handler = signal.getsignal(signal.SIGTERM)
    in_main_thread = True
    try:
        signal.signal(signal.SIGTERM, _raise_on_sigterm)
    except ValueError:  # not in the main thread
        in_main_thread = False
    workspace = Path(tempfile.mkdtemp(dir=target.parent, prefix=f"{_temporary_prefix(target)}{os.getpid()}-"))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(workspace, 0o777 & ~umask)  # mkdtemp makes it private; a report is an ordinary folder
    progress = _Progress(quiet, len(steps))
    try:
        figures_folder = workspace / "figures"
        figures_folder.mkdir()
        context: dict[str, Any] = {}
        sections: list[Section] = []
        files: dict[str, dict[str, str]] = {}
        for index, (key, title, function) in enumerate(steps, start=1):
            started = time.perf_counter()
            try:
                section = function(array, context)
            except (InputError, ConvergenceError, ArithmeticError, ValueError, RuntimeError) as error:
                raise ReportError(title, error) from error
            context[key] = section.results
            for item in section.figures:
                files[item.name] = _write_figure(figures_folder, item)
            sections.append(section)
            progress.step(index, title, time.perf_counter() - started)
        results = {
            "report": {"figures": files},
            **{section.key: section.results for section in sections},
            **provenance(array),
        }
        (workspace / "results.json").write_text(to_json(results) + "\n", encoding="utf-8")
        (workspace / "index.html").write_text(render_page(array, sections, files, figures_folder), encoding="utf-8")
        _move_into_place(workspace, target)
    except BaseException:
        shutil.rmtree(workspace, ignore_errors=True)
        raise
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous_handler)
    progress.note(f"report written to {target}")
    return target


def _move_into_place(workspace: Path, target: Path) -> None:
    """Replace ``target`` by ``workspace``; at every instant a complete report or none is there."""
    if target.exists():
        retired = Path(tempfile.mkdtemp(dir=target.parent, prefix=f"{_temporary_prefix(target)}{os.getpid()}-old-"))
        os.rmdir(retired)
        os.replace(target, retired)
        os.replace(workspace, target)
        shutil.rmtree(retired, ignore_errors=True)
    else:
        os.replace(workspace, target)
