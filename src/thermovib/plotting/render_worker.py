"""The renderer process: draws pickled figures to SVG and PNG, one at a time.

Each figure is drawn once, by matplotlib, to SVG; the PNG is that SVG rasterised by libvips
(through pyvips, whose wheels bundle it), so the two files show the same drawing and the figure's
layout, ticks and text are computed once instead of once per format. libvips is loaded only in
this process, never in the caller: a process that forks after libvips has started its threads can
hang in the child (seen in 2 forks of 20), and the caller forks this worker.

Run as a script (``python -P .../render_worker.py``), not imported as part of thermovib: it
needs only matplotlib and pyvips, so it starts in the time they take to import instead of paying
for thermovib, SciPy and the command-line interface as well; a figure handed over as the function
that makes it imports that function's module (which must be importable by name, not ``__main__``)
and what it needs when it is unpickled. On Linux the caller forks
instead and runs :func:`serve` in the child, which starts at once with matplotlib already
imported. The parent writes ``(pickled figure, PNG resolution)`` pairs to its standard input, the
figure being a matplotlib figure or a function of no argument returning an object whose
``figure`` attribute is one, and reads ``("ok", png, svg)`` or ``("error", "Type: message")``
from its standard output, one answer per figure. It ends when its standard
input is closed (the parent finished, or died: then the pipe closes by itself) or when its parent
process is gone.
"""

from __future__ import annotations

import io
import os
import pickle
import signal
import sys
import threading
import time
from typing import Any


def pin_titles(figure: Any) -> None:
    """Keep every panel title where it is instead of re-placing it at each draw.

    matplotlib places a title above whatever sits at the top of its panel by measuring the whole
    y axis of that panel at every draw (a fifth of the time of a figure without a layout engine).
    Re-setting the title at its own height (same text and size) switches that off; the titles
    of thermovib's plots sit at the top of the axes frame either way, with nothing above it.
    """
    for axes in figure.axes:
        title = axes.title
        if title.get_text():
            axes.set_title(title.get_text(), y=title.get_position()[1], fontsize=title.get_fontsize())


SVG_SETTINGS: dict[Any, Any] = {"svg.hashsalt": "thermovib"}
"""How the SVG is written: element ids from a fixed salt (with no date), so that the same figure
gives the same file."""


SVG_UNITS_PER_INCH = 72.0
"""matplotlib's SVG user units (points): the figure's size in inches times this."""


def rasterize(svg: bytes, *, png_dpi: float) -> bytes:
    """PNG bytes of an SVG written by matplotlib, at ``png_dpi`` dots per inch (libvips' SVG loader).

    libvips is told to use one thread: the caller computes on the other core.
    """
    os.environ.setdefault("VIPS_CONCURRENCY", "1")  # read when libvips starts, at the import
    import pyvips  # not at the top: only this process loads libvips (see the module docstring)

    image = pyvips.Image.svgload_buffer(svg, scale=png_dpi / SVG_UNITS_PER_INCH)
    return bytes(image.write_to_buffer(".png"))


def render_figure(figure: Any, *, png_dpi: float) -> tuple[bytes, bytes]:
    """PNG and SVG bytes of ``figure`` from one draw: the SVG, then the PNG rasterised from it.

    The SVG is drawn at ``png_dpi`` so that the artists it holds as images (rasterised ones) have
    the PNG's resolution; the rest of it is vector and does not depend on the resolution.
    """
    import matplotlib  # not at the top: main() sets the signals first

    pin_titles(figure)
    svg = io.BytesIO()
    with matplotlib.rc_context(SVG_SETTINGS):
        figure.savefig(svg, format="svg", metadata={"Date": None}, dpi=png_dpi)
    markup = svg.getvalue()
    return rasterize(markup, png_dpi=png_dpi), markup


def _exit_with_parent(parent: int) -> None:
    while True:
        time.sleep(0.5)
        if os.getppid() != parent:  # the parent was killed (SIGKILL): nobody will read our answers
            os._exit(1)


def main() -> None:
    """Answer the figures read from standard input until it is closed."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # before the import: see serve()
    requests, answers = sys.stdin.buffer, os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    sys.stdout = sys.stderr  # nothing printed by a library can corrupt the answers
    import matplotlib

    matplotlib.use("Agg")
    serve(requests, answers)


def serve(requests: Any, answers: Any) -> None:
    """Read ``(pickled figure, PNG resolution)`` pairs from ``requests`` and write one answer each to
    ``answers`` until ``requests`` is closed (the worker's loop; matplotlib's backend is chosen).

    Also run by a fork of the caller (:class:`thermovib.plotting.rendering.BackgroundRenderer`).
    """
    # Ctrl-C reaches the whole process group; the parent decides and stops the worker itself.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), daemon=True).start()
    import matplotlib.pyplot as plt

    while True:
        try:
            pickled, png_dpi = pickle.load(requests)
        except EOFError:
            return
        try:
            figure = pickle.loads(pickled)
            if callable(figure):  # a function that makes the figure (see the module docstring)
                figure = figure().figure
            answer: tuple[Any, ...] = ("ok", *render_figure(figure, png_dpi=png_dpi))
        except Exception as error:
            answer = ("error", f"{type(error).__name__}: {error}")
        finally:
            plt.close("all")  # this figure, or what a function that failed half-way had made
        pickle.dump(answer, answers, protocol=pickle.HIGHEST_PROTOCOL)
        answers.flush()


if __name__ == "__main__":
    main()
