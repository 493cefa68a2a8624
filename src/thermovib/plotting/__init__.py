"""Figures: the only package that imports matplotlib.

Each ``plot_*`` function draws a result object onto new or given axes and returns a
:class:`Plot`, without showing it. matplotlib is imported when a figure is first drawn (by
:func:`pyplot`), so that ``import thermovib`` and the analyses do not pay for it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from thermovib.results import atomic_target

FIGURE_FORMATS = ("png", "pdf", "svg")
"""File formats :meth:`Plot.save` writes (by the file name's suffix)."""


NON_INTERACTIVE_BACKENDS = ("agg", "svg", "pdf", "ps", "cairo")
"""matplotlib backends with no window system (nothing a forked process could share with its parent)."""


def chosen_backend() -> str | None:
    """matplotlib's backend in lower case if one has been chosen, else None, without choosing one.

    ``matplotlib.get_backend()`` would choose one, and where a display is available it picks an
    interactive backend and loads its window toolkit.
    """
    import matplotlib

    try:
        backend = matplotlib.get_backend(auto_select=False)
    except TypeError:  # matplotlib before 3.10
        backend = matplotlib.rcParams._get_backend_or_none()  # type: ignore[attr-defined]
    return None if backend is None else str(backend).lower()


def pyplot() -> Any:
    """matplotlib.pyplot with the non-interactive Agg backend unless one was chosen (MPLBACKEND)."""
    import matplotlib

    if not os.environ.get("MPLBACKEND") and chosen_backend() not in NON_INTERACTIVE_BACKENDS:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


@dataclass
class Plot:
    """What every ``plot()`` returns: the matplotlib Figure and the Axes drawn on.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    axes : tuple of matplotlib.axes.Axes
        The axes drawn on, in reading order (``axes[0]`` for a single panel).
    """

    figure: Any
    axes: tuple[Any, ...]

    @property
    def ax(self) -> Any:
        """The first (often the only) Axes."""
        return self.axes[0]

    def save(self, path: str | Path, *, dpi: int | None = None) -> Path:
        """Write the figure to ``path`` (.png, .pdf or .svg) atomically, then close it."""
        path = Path(path)
        kind = path.suffix.lstrip(".").lower()
        if kind not in FIGURE_FORMATS:
            raise ValueError(f"{path}: must end in .png, .pdf or .svg")
        try:
            with atomic_target(path, suffix=path.suffix) as temporary:
                self.figure.savefig(temporary, format=kind, dpi=dpi)
        finally:
            self.close()
        return path

    def close(self) -> None:
        """Release the figure."""
        pyplot().close(self.figure)


@dataclass(frozen=True)
class Margins:
    """A fixed figure layout: margins and gaps between panels [inches].

    The defaults fit one tick-label column, an axis label and a title of the default sizes.
    Every figure is laid out once, when it is created, instead of by a layout engine at each draw
    (matplotlib's constrained layout measures every text twice per draw: a third of the cost of a
    report's figures).
    """

    left: float = 0.85
    right: float = 0.2
    bottom: float = 0.55
    top: float = 0.3
    row_gap: float = 0.55
    column_gap: float = 0.75

    def apply(self, figure: Any, rows: int, columns: int) -> None:
        """Place the ``rows`` x ``columns`` grid of ``figure``'s subplots with these margins."""
        width, height = figure.get_size_inches()
        panel_width = max((width - self.left - self.right - (columns - 1) * self.column_gap) / columns, 0.1)
        panel_height = max((height - self.bottom - self.top - (rows - 1) * self.row_gap) / rows, 0.1)
        figure.subplots_adjust(
            left=self.left / width,
            right=1.0 - self.right / width,
            bottom=self.bottom / height,
            top=1.0 - self.top / height,
            wspace=self.column_gap / panel_width,
            hspace=self.row_gap / panel_height,
        )


COLORBAR_MARGIN = 0.75
"""Room for a colourbar's tick labels and label at the right of its panel [inches]."""


def new_axes(
    ax: Any = None,
    *,
    figsize: tuple[float, float] = (6.0, 4.0),
    rows: int = 1,
    columns: int = 1,
    margins: Margins | None = None,
    **options: Any,
) -> Plot:
    """A Plot on the given Axes (or sequence of Axes), or on a new figure of ``rows`` x ``columns`` panels.

    A new figure is laid out with fixed ``margins`` (default :class:`Margins`); given Axes keep
    the layout of their figure.
    """
    if ax is not None:
        axes = tuple(np.atleast_1d(np.asarray(ax, dtype=object)).ravel())
        return Plot(axes[0].figure, axes)
    figure, grid = pyplot().subplots(rows, columns, figsize=figsize, squeeze=False, **options)
    (Margins() if margins is None else margins).apply(figure, rows, columns)
    return Plot(figure, tuple(grid.ravel()))
