"""Build the report folder atomically: index.html, results.json, figures/ (PNG, SVG, CSV).

The report is assembled in a temporary folder next to the target and moved into place only when
every analysis has succeeded, so an interrupted or failed run leaves the previous report (or
nothing), never a half-written one. SIGTERM is turned into a clean abort for the same reason.

Only what a report wrote is ever replaced: the target must be new, empty, or a previous report,
recognised by its marker file (:data:`MARKER`, which lists the files the report wrote); files
added to a report folder are kept unless ``force`` is given, and a folder holding anything else
is refused. A temporary folder left by a SIGKILL is removed by the next run only if it carries
our marker and its PID is no longer alive; a previous report set aside by a replacement that was
killed between its two renames is put back.

Figures (laid out once, when created) are made, drawn to SVG and rasterised from it to PNG by a
background process while the next steps compute
(:class:`thermovib.plotting.rendering.BackgroundRenderer`); after the last step a second one,
forked then, takes over the figures the first has not started. They return bytes and every file
is written here, into the temporary folder, so the rules above hold for figures as well.
"""

from __future__ import annotations

import contextlib
import datetime
import hashlib
import json
import os
import re
import shlex
import shutil
import signal
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future
from pathlib import Path
from typing import Any

from threadpoolctl import threadpool_limits

from thermovib.config import SolarArray
from thermovib.errors import InputError
from thermovib.plotting.rendering import BackgroundRenderer, RenderedFigure, RenderingError, forks
from thermovib.report.html import render_page
from thermovib.report.model import Figure, ReportError, ReportOptions, Section, Step
from thermovib.report.steps import STEPS
from thermovib.report.variants import report_name
from thermovib.results import provenance, thermovib_version, to_json
from thermovib.text import escape

MARKER = ".thermovib-report"
"""The file that marks a folder as a thermovib report; it lists the files the report wrote."""
WORKSPACE_MARKER = ".thermovib-workspace"
"""The file that marks a temporary folder as a report being built, with the builder's PID."""


def _temporary_prefix(target: Path) -> str:
    return f".{target.name}.tmp-"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return pid != os.getpid()


def _is_ours(folder: Path) -> bool:
    """Whether ``folder`` is a real folder (not a link) carrying one of our markers."""
    if folder.is_symlink() or not folder.is_dir():
        return False
    return any((folder / name).is_file() and not (folder / name).is_symlink() for name in (MARKER, WORKSPACE_MARKER))


def _remove_stale(target: Path) -> list[str]:
    """Tidy what killed runs left beside ``target``; returns what was done, one line each.

    Only folders named like our temporary folders, carrying our marker and the PID of a process
    that no longer exists, are touched. A previous report set aside by a replacement that was
    killed half-way is put back when ``target`` is missing, and removed when the new report is in.
    """
    done = []
    pattern = re.compile(re.escape(_temporary_prefix(target)) + r"(\d+)-(old-)?")
    for candidate in sorted(target.parent.glob(_temporary_prefix(target) + "*")):
        match = pattern.match(candidate.name)
        if not match or _pid_alive(int(match.group(1))) or candidate.is_symlink() or not candidate.is_dir():
            continue
        if not _is_ours(candidate):
            with contextlib.suppress(OSError):  # killed before its marker was written: empty
                candidate.rmdir()
            continue
        if match.group(2) and (candidate / MARKER).is_file() and not os.path.lexists(target):
            os.replace(candidate, target)
            done.append(f"{target}: restored the previous report that an interrupted run had set aside")
        else:
            shutil.rmtree(candidate, ignore_errors=True)
    return done


def _report_files(folder: Path) -> set[str]:
    """Every file and link under ``folder``, as paths relative to it (links are not followed)."""
    found: set[str] = set()
    for root, directories, files in os.walk(folder):
        base = Path(root).relative_to(folder)
        found.update(str(base / name) for name in files)
        found.update(str(base / name) for name in directories if (Path(root) / name).is_symlink())
    return found


def _listed_files(folder: Path) -> set[str] | None:
    """The files the report in ``folder`` wrote, from its marker; None without a readable marker."""
    marker = folder / MARKER
    if marker.is_symlink() or not marker.is_file():
        return None
    try:
        listed = json.loads(marker.read_text(encoding="utf-8")).get("files")
    except (OSError, ValueError, AttributeError):
        return None
    return {str(Path(name)) for name in listed if isinstance(name, str)} if isinstance(listed, list) else None


def _check_target(target: Path, given: str, force: bool) -> None:
    """Refuse, before anything is computed, a target whose replacement would lose files not ours."""
    if target.exists() and not target.is_dir():
        raise InputError(f"--out = {escape(given)!r}: exists and is not a folder")
    if not target.is_dir() or not any(target.iterdir()):
        return
    listed = _listed_files(target)
    if listed is None:
        raise InputError(
            f"--out = {escape(given)!r}: is a folder that holds other files and no thermovib report; "
            "give a new or empty folder"
        )
    foreign = sorted(_report_files(target) - listed - {MARKER})
    if foreign and not force:
        shown = ", ".join(escape(name) for name in foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise InputError(
            f"--out = {escape(given)!r}: holds a previous report and files it did not write ({shown}); "
            "use --force to replace the folder with them"
        )


def _write_marker(workspace: Path) -> None:
    files = sorted(_report_files(workspace) - {WORKSPACE_MARKER})
    record = {"thermovib_version": thermovib_version(), "files": [*files, MARKER]}
    (workspace / MARKER).write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")


PNG_DPI = 110
"""Resolution of the report's PNG figures [dots per inch]."""


def _figure_files(name: str) -> dict[str, str]:
    files = {kind: f"figures/{name}.{kind}" for kind in ("png", "svg", "csv")}
    files["columns"] = f"figures/{name}.columns.json"  # units and descriptions of the CSV's columns
    return files


def _write_figure(workspace: Path, item: Figure, rendered: RenderedFigure) -> None:
    files = _figure_files(item.name)
    (workspace / files["png"]).write_bytes(rendered.png)
    (workspace / files["svg"]).write_bytes(rendered.svg)
    (workspace / files["csv"]).write_text(item.table.to_csv(), encoding="utf-8", newline="")
    (workspace / files["columns"]).write_text(to_json(item.table.metadata()) + "\n", encoding="utf-8")


class _PendingFigures:
    """Figures handed to the renderer, written to the workspace as they come back (in order while
    the steps run)."""

    def __init__(self, renderer: BackgroundRenderer, workspace: Path):
        self.renderer, self.workspace = renderer, workspace
        self.queue: list[tuple[str, Figure, Future[RenderedFigure]]] = []

    def submit(self, title: str, item: Figure) -> None:
        try:
            future = self.renderer.submit(item.name, item.draw)
        except RenderingError as error:
            raise ReportError(title, error) from error
        self.queue.append((title, item, future))

    def write(self, *, wait: bool) -> None:
        """Write the figures drawn so far (all of them if ``wait``); a drawing error is a ReportError.

        With ``wait`` (every step has run, this process's core is free), a second worker forked
        now draws the figures the first has not started, one at a time from the end of the queue,
        while the first goes on from its front.
        """
        if wait and forks():
            with BackgroundRenderer(png_dpi=self.renderer.png_dpi) as second:
                for index in reversed(range(len(self.queue))):
                    title, item, future = self.queue[index]
                    try:
                        moved = self.renderer.move(item.name, future, second)
                        if moved is None:  # the first worker has it: so has it every figure before
                            break
                        rendered = second.result(item.name, moved)
                    except RenderingError as error:
                        raise ReportError(title, error) from error
                    _write_figure(self.workspace, item, rendered)
                    del self.queue[index]
        while self.queue and (wait or self.queue[0][2].done()):
            title, item, future = self.queue.pop(0)
            try:
                rendered = self.renderer.result(item.name, future)
            except RenderingError as error:
                raise ReportError(title, error) from error
            _write_figure(self.workspace, item, rendered)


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


def run_provenance(
    array: SolarArray, options: ReportOptions, *, command_line: Sequence[str] | None = None
) -> dict[str, Any]:
    """Date, thermovib version, command line and SHA-256 of the inputs (case and options) of a report run.

    The hash covers the case in its output form (SI units, angles in degrees) and the options, as
    canonical JSON: two runs with equal inputs have equal hashes whatever the date or the file name.
    """
    inputs = {"case": array.to_dict(), "options": options.to_dict()}
    canonical = json.dumps(json.loads(to_json(inputs)), sort_keys=True, separators=(",", ":"))
    return {
        "date_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "thermovib_version": thermovib_version(),
        "command_line": shlex.join(command_line) if command_line is not None else None,
        "inputs_sha256": hashlib.sha256(canonical.encode("utf-8")).hexdigest(),
        "options": options.to_dict(),
    }


def build_report(
    array: SolarArray,
    out_dir: str | Path = "thermovib-report",
    *,
    quiet: bool = False,
    steps: list[Step] | None = None,
    options: ReportOptions | None = None,
    source: str | None = None,
    command_line: Sequence[str] | None = None,
    on_warning: Callable[[str, str], None] | None = None,
    force: bool = False,
) -> Path:
    """Run every analysis of the paper for ``array`` and write the report folder.

    Parameters
    ----------
    array : SolarArray
        The case to analyse.
    out_dir : str or Path
        Target folder: new, empty, or holding a previous report (recognised by its marker file,
        :data:`MARKER`), which is replaced as a whole at the end of a successful run.
    quiet : bool
        Suppress the progress lines on stderr.
    steps : list, optional
        The analysis steps (default: :data:`thermovib.report.steps.STEPS`).
    options : ReportOptions, optional
        Settings of the analyses (base excitation, tolerance band, solar angles, damping,
        response duration); the defaults reproduce the paper's figures.
    source : str, optional
        What the case was loaded from (a preset name or a case file): names the report of an
        edited copy of a preset after its file.
    command_line : sequence of str, optional
        The command that asked for the report, recorded in the report and results.json.
    on_warning : callable, optional
        Called as ``on_warning(step_key, message)`` for every warning a step raises (the
        command-line interface prints them on stderr); the report shows them in any case.
    force : bool
        Replace a previous report even if files it did not write were added to its folder.

    Returns
    -------
    Path
        The report folder.

    Raises
    ------
    ReportError
        If an analysis failed; the previous report (if any) is left untouched.
    InputError
        If ``out_dir`` is a file, or a folder holding files that are not a thermovib report (with
        ``force``, only files that are not a report's are refused).
    """
    steps = STEPS if steps is None else steps
    options = ReportOptions() if options is None else options
    name = report_name(array, source)
    run = run_provenance(array, options, command_line=command_line)
    target = Path(out_dir).resolve()
    if target.parent.exists():
        notes = _remove_stale(target)
    else:
        notes = []
    _check_target(target, str(out_dir), force)
    target.parent.mkdir(parents=True, exist_ok=True)
    previous_handler = signal.getsignal(signal.SIGTERM)
    in_main_thread = True
    try:
        signal.signal(signal.SIGTERM, _raise_on_sigterm)
    except ValueError:  # not in the main thread
        in_main_thread = False
    workspace: Path | None = None
    try:  # from the creation of the workspace on, a SIGTERM (raised as an exception) removes it
        workspace = Path(tempfile.mkdtemp(dir=target.parent, prefix=f"{_temporary_prefix(target)}{os.getpid()}-"))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(workspace, 0o777 & ~umask)  # mkdtemp makes it private; a report is an ordinary folder
        progress = _Progress(quiet, len(steps))
        for note in notes:
            progress.note(f"thermovib: {note}")
        (workspace / WORKSPACE_MARKER).write_text(json.dumps({"pid": os.getpid()}) + "\n", encoding="utf-8")
        figures_folder = workspace / "figures"
        figures_folder.mkdir()
        context: dict[str, Any] = {"options": options, "report_name": name}
        sections: list[Section] = []
        warnings: list[str] = []
        files: dict[str, dict[str, str]] = {}
        # Figures are drawn by a second process while the next steps compute. That process has a
        # core to itself only if the steps use one: OpenBLAS's second thread then thrashes
        # against it (the cross-member step took 19 s instead of 5.5 s with a busy second core).
        with threadpool_limits(limits=1, user_api="blas"), BackgroundRenderer(png_dpi=PNG_DPI) as renderer:
            pending = _PendingFigures(renderer, workspace)
            for index, (key, title, function) in enumerate(steps, start=1):
                started = time.perf_counter()
                try:
                    section = function(array, context)
                except Exception as error:  # any failure names its step, in one line
                    raise ReportError(title, error) from error
                context[key] = section.results
                for message in section.warnings:
                    warnings.append(message)
                    if on_warning is not None:
                        on_warning(key, message)
                for item in section.figures:
                    pending.submit(title, item)
                    files[item.name] = _figure_files(item.name)
                sections.append(section)
                pending.write(wait=False)
                progress.step(index, title, time.perf_counter() - started)
            started = time.perf_counter()
            pending.write(wait=True)
            progress.note(
                f"figures drawn in the background; {time.perf_counter() - started:.2f} s spent on them after the steps"
            )
        verdict = context.get("conclusions", {}).get("verdict", "")
        results = {
            "report": {"name": name, "figures": files, "warnings": warnings, "verdict": verdict, **run},
            **{section.key: section.results for section in sections},
            **provenance(array),
        }
        (workspace / "results.json").write_text(to_json(results) + "\n", encoding="utf-8")
        page = render_page(
            array, sections, files, figures_folder, name=name, verdict=verdict, warnings=warnings, run=run
        )
        (workspace / "index.html").write_text(page, encoding="utf-8")
        _write_marker(workspace)
        (workspace / WORKSPACE_MARKER).unlink()
        _move_into_place(workspace, target)
    except BaseException:
        if workspace is not None:
            shutil.rmtree(workspace, ignore_errors=True)
        raise
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous_handler)
    progress.note(f"report written to {target}")
    return target


def _move_into_place(workspace: Path, target: Path) -> None:
    """Replace ``target`` by ``workspace``; at every instant a complete report or none is there.

    A previous report is first set aside under a temporary name; if the second rename fails it is
    put back, and if the process is killed between the two, the next run puts it back
    (:func:`_remove_stale`).
    """
    if target.is_dir() and not any(target.iterdir()):
        os.rmdir(target)  # an empty folder the user made for the report
    if os.path.lexists(target):
        retired = Path(tempfile.mkdtemp(dir=target.parent, prefix=f"{_temporary_prefix(target)}{os.getpid()}-old-"))
        os.rmdir(retired)
        os.replace(target, retired)
        try:
            os.replace(workspace, target)
        except BaseException:
            os.replace(retired, target)
            raise
        shutil.rmtree(retired, ignore_errors=True)
    else:
        os.replace(workspace, target)
