"""Draw figures to SVG and PNG in a background process while the caller goes on computing.

Drawing a figure is pure Python under the GIL (a thread rendering beside a computation made both
slower: 7.1 s against 5.4 s one after the other, benchmarks/report.py machine), so the figures
are pickled (or the functions that make them) and drawn by a worker process. The worker draws
each figure once, to SVG, and rasterises that SVG to the PNG with libvips
(:mod:`thermovib.plotting.render_worker`); libvips is loaded in worker processes only, so this
process stays safe to fork, and a caller whose core is free can fork a second worker and move
the figures the first has not started to it (:meth:`BackgroundRenderer.move`). The worker only
returns bytes; every file is written by the caller, so a killed or interrupted run cannot leave
files behind through the worker.

On Linux, with a non-interactive matplotlib backend (the command line's Agg), the worker is a fork
of the caller made when the first figure is handed over: it has matplotlib imported already, so it
costs no start-up (a fresh interpreter importing matplotlib is about 1.3 s of CPU, which the first
figures waited for). Elsewhere (macOS, where forking a process that has loaded system frameworks
is unsafe, and Windows), or in a process that has loaded libvips itself, it is a plain script that
imports only matplotlib and pyvips (:mod:`thermovib.plotting.render_worker`), started with the
caller's interpreter. Either talks over two pipes and ends by itself when the caller dies.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
import traceback
import warnings
from collections import deque
from collections.abc import Callable, Iterable
from concurrent.futures import CancelledError, Future
from dataclasses import dataclass
from pathlib import Path

from thermovib.plotting import NON_INTERACTIVE_BACKENDS, Plot, chosen_backend, pyplot, render_worker

FORK_WORKER = sys.platform == "linux" and hasattr(os, "fork")
"""Whether the worker may be a fork of the caller (see the module docstring); else the script."""


RENDER_TIMEOUT_S = 600.0
"""Longest wait for one figure [s] before the renderer is declared hung."""

START_TIMEOUT_S = 60.0
"""Longest wait for the worker to end [s] once it has been asked to."""


@dataclass(frozen=True)
class RenderedFigure:
    """One figure drawn once: the SVG, and the PNG rasterised from it (the file contents)."""

    png: bytes
    svg: bytes


class RenderingError(RuntimeError):
    """A figure could not be drawn (in the worker or while handing it over); one line of text."""

    def __init__(self, name: str, error: BaseException | str):
        detail = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
        super().__init__(" ".join(f"figure {name!r} could not be drawn: {detail}".split()))
        self.name = name


def render_figures(plots: Iterable[tuple[str, Plot]], *, png_dpi: float) -> list[RenderedFigure]:
    """SVG and PNG of each named plot, drawn by one worker process (each plot is closed).

    Parameters
    ----------
    plots : iterable of (str, Plot)
        The figures, each with the name its errors give.
    png_dpi : float
        Resolution of the PNGs [dots per inch].

    Returns
    -------
    list of RenderedFigure
        The bytes of both files of each figure, in order.

    Raises
    ------
    RenderingError
        If a figure cannot be drawn.

    Notes
    -----
    Each figure is drawn once, by matplotlib, to SVG (its layout engine runs in that draw); the
    PNG is that SVG rasterised by libvips. The SVG holds no date and takes its element ids from a
    fixed salt, so the same figure gives the same bytes, and so does its PNG.
    """
    with BackgroundRenderer(png_dpi=png_dpi) as renderer:
        futures = [(name, renderer.submit(name, plot)) for name, plot in plots]
        return [renderer.result(name, future) for name, future in futures]


_WORKER_ENDS: set[int] = set()
"""This process's ends of the pipes of its live workers: a forked worker closes its copies, so
that a worker whose caller is done sees the end of its requests even while another one runs."""

_STOPPING_SIGNALS = {signal.SIGINT, signal.SIGTERM}


class _ForkedWorker:
    """The worker as a fork of this process running :func:`render_worker.serve`: the part of the
    :class:`subprocess.Popen` interface the renderer uses (``stdin``, ``stdout``, ``kill``,
    ``poll``, ``wait``).

    Ctrl-C and SIGTERM are blocked across the fork, so that neither can raise in the child before
    it has left the caller's code: the child takes its own handlers, then unblocks them.
    """

    def __init__(self) -> None:
        descriptors: list[int] = []
        try:
            for _ in range(2):
                descriptors.extend(os.pipe())
        except OSError:
            for descriptor in descriptors:
                os.close(descriptor)
            raise
        to_worker, requests, answers, from_worker = descriptors
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOPPING_SIGNALS)
        try:
            with warnings.catch_warnings():
                # Python 3.12+ warns of forking a process with threads (OpenBLAS's pool, the
                # dispatcher): the child takes none of their locks, it only unpickles and draws.
                warnings.simplefilter("ignore", DeprecationWarning)
                pid = os.fork()
        except BaseException:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
            for descriptor in descriptors:
                os.close(descriptor)
            raise
        if pid == 0:  # the worker: serve, and never return into the caller's code
            code = 1
            try:
                signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the caller's handler
                signal.signal(signal.SIGINT, signal.SIG_IGN)  # the caller stops the worker itself
                signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
                for descriptor in (requests, answers, *_WORKER_ENDS - {to_worker, from_worker}):
                    with contextlib.suppress(OSError):
                        os.close(descriptor)
                sys.stdout = sys.stderr  # as in the script: the caller's stdout stays the caller's
                render_worker.serve(os.fdopen(to_worker, "rb"), os.fdopen(from_worker, "wb"))
                code = 0
            except BaseException:
                with contextlib.suppress(BaseException):
                    traceback.print_exc()  # as the script would, instead of dying silently
            finally:
                os._exit(code)
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        os.close(to_worker)
        os.close(from_worker)
        self.pid = pid
        self.returncode: int | None = None
        self.stdin = os.fdopen(requests, "wb")
        self.stdout = os.fdopen(answers, "rb")

    def kill(self) -> None:
        if self.returncode is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGKILL)

    def poll(self) -> int | None:
        if self.returncode is None:
            self._reap(os.WNOHANG)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.returncode is None:
            self._reap(0 if deadline is None else os.WNOHANG)
            if self.returncode is None and deadline is not None:
                if time.monotonic() > deadline:
                    raise subprocess.TimeoutExpired(f"renderer (pid {self.pid})", timeout or 0.0)
                time.sleep(0.01)
        return self.returncode

    def _reap(self, options: int) -> None:
        try:
            pid, status = os.waitpid(self.pid, options)
        except ChildProcessError:  # SIGCHLD ignored: the system reaped it (as subprocess.Popen, status 0)
            pid, status = self.pid, 0
        if pid:
            self.returncode = os.waitstatus_to_exitcode(status)


def forks() -> bool:
    """Whether a worker started now is a fork of this process (no start-up), not the script.

    It is on Linux, called from the main thread (no other thread of the caller's can be inside a
    lock the child needs), with libvips not loaded here (its threads can leave a fork hung, see
    :mod:`thermovib.plotting.render_worker`), and matplotlib on a non-interactive backend or none
    chosen yet (asked without choosing one: on a desktop that would load a window toolkit).
    """
    if not FORK_WORKER or threading.current_thread() is not threading.main_thread() or "pyvips" in sys.modules:
        return False
    return "matplotlib" not in sys.modules or chosen_backend() in (None, *NON_INTERACTIVE_BACKENDS)


class BackgroundRenderer:
    """One worker process that draws the figures handed to it, in order.

    Use as a context manager: leaving the block normally waits for the worker to finish; leaving
    it by an exception (a failed step, SIGTERM, Ctrl-C) stops the worker at once. The worker is
    started with the first figure, so a run that draws none starts no process.

    Parameters
    ----------
    png_dpi : float
        Resolution of the PNGs [dots per inch].
    """

    def __init__(self, png_dpi: float):
        self.png_dpi = png_dpi
        self._process: subprocess.Popen[bytes] | _ForkedWorker | None = None
        self._ends: tuple[int, ...] = ()  # this process's ends of the worker's pipes
        self._jobs: deque[tuple[Future[RenderedFigure], bytes]] = deque()
        self._ready = threading.Condition()
        self._closing = False
        self._dispatcher = threading.Thread(target=self._dispatch, name="figure renderer", daemon=True)
        self._dispatcher.start()

    def _start(self) -> subprocess.Popen[bytes] | _ForkedWorker:
        """The worker process, started on the first call (with ``self._ready`` held)."""
        if self._process is None:
            if forks():
                pyplot()  # Agg chosen and pyplot imported once here, for every worker forked from this process
                with contextlib.suppress(
                    OSError, RuntimeError
                ):  # no fork (out of memory, Python 3.12+ refusing): the script
                    self._process = _ForkedWorker()
            if self._process is None:
                self._process = subprocess.Popen(
                    [sys.executable, "-P", str(Path(render_worker.__file__))],
                    stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE,
                )
            assert self._process.stdin is not None and self._process.stdout is not None
            self._ends = (self._process.stdin.fileno(), self._process.stdout.fileno())
            _WORKER_ENDS.update(self._ends)
        return self._process

    def _dispatch(self) -> None:
        """Send the figures one at a time and hand each answer to its future (a thread of the caller)."""
        while True:
            with self._ready:
                while not self._jobs and not self._closing:
                    self._ready.wait()
                if not self._jobs:
                    break
                future, pickled = self._jobs.popleft()
                if not future.set_running_or_notify_cancel():
                    continue  # cancelled: the renderer is stopping, or the figure was moved
                process = self._process  # started by submit() with the job
            assert process is not None and process.stdin is not None and process.stdout is not None
            try:
                pickle.dump((pickled, self.png_dpi), process.stdin, protocol=pickle.HIGHEST_PROTOCOL)
                process.stdin.flush()
                answer = pickle.load(process.stdout)
            except Exception:
                future.set_exception(BrokenPipeError("the renderer process died"))
                self._fail_pending()
                return
            if answer[0] == "ok":
                future.set_result(RenderedFigure(answer[1], answer[2]))
            else:
                future.set_exception(RuntimeError(answer[1]))
        if self._process is not None and self._process.stdin is not None:
            _WORKER_ENDS.discard(self._ends[0])
            with contextlib.suppress(OSError):
                self._process.stdin.close()

    def _fail_pending(self) -> None:
        with self._ready:
            while self._jobs:
                future, _ = self._jobs.popleft()
                if future.set_running_or_notify_cancel():
                    future.set_exception(BrokenPipeError("the renderer process died"))

    def submit(self, name: str, figure: Plot | Callable[[], Plot]) -> Future[RenderedFigure]:
        """Hand a figure to the worker; the future gives its files.

        ``figure`` is a drawn :class:`Plot` (pickled, and the caller's copy closed) or a picklable
        function of no argument that makes one, which the worker calls: the figure is then built
        there instead of in the caller.
        """
        try:
            pickled = pickle.dumps(figure.figure if isinstance(figure, Plot) else figure)
        except Exception as error:
            raise RenderingError(name, error) from error
        finally:
            if isinstance(figure, Plot):
                figure.close()
        return self._queue(name, pickled)

    def _queue(self, name: str, pickled: bytes) -> Future[RenderedFigure]:
        future: Future[RenderedFigure] = Future()
        with self._ready:
            if self._closing or not self._dispatcher.is_alive():
                raise RenderingError(name, "the renderer process died")
            self._start()  # now, so that the worker starts up while the caller goes on computing
            self._jobs.append((future, pickled))
            self._ready.notify()
        return future

    def move(
        self, name: str, future: Future[RenderedFigure], other: BackgroundRenderer
    ) -> Future[RenderedFigure] | None:
        """Hand a figure this worker has not started to ``other``'s worker instead; None if it has.

        For the end of a run: this process's core is free, so a second worker (a fork, which
        starts at once) takes the figures from the back of the queue while the first goes on from
        its front.
        """
        with self._ready:  # held: the dispatcher cannot start the figure meanwhile
            job = next((job for job in self._jobs if job[0] is future), None)
            if job is None:
                return None
            moved = other._queue(name, job[1])  # first: if ``other`` cannot take it, it stays here
            self._jobs.remove(job)
            future.cancel()
        return moved

    def result(self, name: str, future: Future[RenderedFigure]) -> RenderedFigure:
        """The files of a submitted figure; :class:`RenderingError` if drawing failed or hung."""
        try:
            return future.result(timeout=RENDER_TIMEOUT_S)
        except TimeoutError as error:
            self.stop()
            raise RenderingError(name, f"no answer from the renderer within {RENDER_TIMEOUT_S:g} s") from error
        except CancelledError as error:
            raise RenderingError(name, "the renderer was stopped") from error
        except BrokenPipeError as error:
            raise RenderingError(name, "the renderer process died") from error
        except Exception as error:
            raise RenderingError(name, str(error)) from error

    def _close(self) -> None:
        with self._ready:
            self._closing = True
            self._ready.notify()

    def stop(self) -> None:
        """Stop the worker now, dropping the figures not yet drawn."""
        with self._ready:
            for future, _ in self._jobs:
                future.cancel()
        self._close()
        with self._ready:
            process = self._process
        if process is not None:
            with contextlib.suppress(OSError):
                process.kill()
            process.wait()
        self._dispatcher.join(timeout=START_TIMEOUT_S)
        self._release()

    def _release(self) -> None:
        """Forget the pipes of a worker that has ended (later forks need not close them) and close them."""
        _WORKER_ENDS.difference_update(self._ends)
        if self._process is not None:
            for stream in (self._process.stdin, self._process.stdout):
                if stream is not None:
                    with contextlib.suppress(OSError):
                        stream.close()

    def __enter__(self) -> BackgroundRenderer:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is None:
            self._close()
            self._dispatcher.join()
            if self._process is not None:
                self._process.wait(timeout=START_TIMEOUT_S)
            self._release()
        else:
            self.stop()
