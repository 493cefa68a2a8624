"""What a loaded sweep result says: grid axes, status counts, worst designs, probability of flutter.

Every function takes the DataFrame of :func:`thermovib.sweep.load` (its ``attrs`` name the grid
and Monte Carlo parameters) and returns plain data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from statistics import NormalDist
from typing import Any

import numpy as np

from thermovib.errors import InputError
from thermovib.evaluation import STATUSES

CONFIDENCE = 0.95
"""Default confidence level of the interval on a probability of flutter."""


def wilson_interval(successes: int, trials: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    Parameters
    ----------
    successes : int
        Number of events (designs that flutter).
    trials : int
        Number of trials (valid designs), >= 1.
    confidence : float, optional
        Two-sided confidence level in (0, 1).

    Returns
    -------
    (float, float)
        Lower and upper bound of the proportion [-].

    Notes
    -----
    E. B. Wilson, "Probable inference, the law of succession, and statistical inference", J. Amer.
    Statist. Assoc. 22 (1927), 209-212: p = (k + z^2/2) / (n + z^2) +- z sqrt(k (n-k) / n + z^2/4)
    / (n + z^2). Unlike the normal (Wald) interval it is not empty at k = 0 or k = n, which is
    where an engineer asking "will it flutter?" usually is.

    Examples
    --------
    >>> low, high = wilson_interval(0, 10)
    >>> round(low, 4), round(high, 4)
    (0.0, 0.2775)
    """
    if trials < 1 or not 0 <= successes <= trials:
        raise InputError(
            f"wilson_interval: {successes} events in {trials} trials: need 0 <= events <= trials, trials >= 1"
        )
    if not 0.0 < confidence < 1.0:
        raise InputError(f"confidence = {confidence!r}: must lie in (0, 1)")
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    denominator = trials + z * z
    centre = (successes + z * z / 2.0) / denominator
    half = z * math.sqrt(successes * (trials - successes) / trials + z * z / 4.0) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class FlutterProbability:
    """The fraction of valid designs that flutter (flutter margin eta_cr/eta < 1), with its interval.

    Attributes
    ----------
    designs : int
        Designs whose status is ``ok`` (the sample).
    fluttering : int
        Of those, the designs with flutter margin < 1 (Eq. 37).
    excluded : int
        Designs left out because they are invalid or failed.
    probability : float
        fluttering / designs [-] (NaN when no design is valid).
    low, high : float
        Wilson interval at ``confidence`` [-].
    confidence : float
    """

    designs: int
    fluttering: int
    excluded: int
    probability: float
    low: float
    high: float
    confidence: float

    def to_dict(self) -> dict[str, Any]:
        """Plain data (keys as the attributes)."""
        return {
            "designs": self.designs,
            "fluttering": self.fluttering,
            "excluded": self.excluded,
            "probability": self.probability,
            "low": self.low,
            "high": self.high,
            "confidence": self.confidence,
        }


def grid_axes(frame: Any) -> list[str]:
    """The grid parameters of the sweep (spec names, in grid order); [] for a CSV of thermovib 0.2.0."""
    spec = frame.attrs.get("spec") or {}
    return [axis[0] for axis in spec.get("grid", [])]


def random_parameters(frame: Any) -> list[str]:
    """The Monte Carlo parameters of the sweep (spec names); [] without Monte Carlo."""
    spec = frame.attrs.get("spec") or {}
    return [parameter[0] for parameter in (spec.get("monte_carlo") or {}).get("parameters", [])]


def is_monte_carlo(frame: Any) -> bool:
    """Whether the sweep draws random samples."""
    return bool(random_parameters(frame))


def status_counts(frame: Any) -> dict[str, int]:
    """Designs per status (every status of :data:`thermovib.evaluation.STATUSES`, zeros included)."""
    counts = frame["status"].value_counts()
    return {status: int(counts.get(status, 0)) for status in STATUSES}


def has_flutter_verdict(frame: Any) -> bool:
    """Whether the sweep has an output that says if a design flutters (``margin`` or ``stable``)."""
    return "margin" in frame.columns or "stable" in frame.columns


def fluttering(frame: Any) -> np.ndarray:
    """Per row: a valid design (status ok) that flutters, margin < 1 (Eq. 37) or else ``stable`` False.

    An invalid or failed design never counts: its outputs are empty (a file of thermovib 0.4
    or earlier wrote ``stable`` False there).
    """
    ok = np.asarray(frame["status"] == "ok")
    if "margin" in frame.columns:
        return ok & np.asarray(frame["margin"] < 1.0)
    if "stable" in frame.columns:
        return ok & ~np.asarray(frame["stable"].fillna(True), dtype=bool)
    raise InputError("the sweep has neither margin nor stable among its outputs: no flutter verdict")


def flutter_probability(frame: Any, confidence: float = CONFIDENCE) -> FlutterProbability:
    """Probability that a design of the sweep flutters, over its valid designs (Wilson interval).

    Parameters
    ----------
    frame : pandas.DataFrame
        A sweep result (:func:`thermovib.sweep.load`) or a subset of its rows, with the output
        ``margin`` or ``stable``.
    confidence : float, optional
        Confidence level of the interval.

    Returns
    -------
    FlutterProbability
    """
    ok = np.asarray(frame["status"] == "ok")
    designs, unstable = int(ok.sum()), int(fluttering(frame).sum())
    if designs == 0:
        return FlutterProbability(0, 0, len(frame), math.nan, math.nan, math.nan, confidence)
    low, high = wilson_interval(unstable, designs, confidence)
    return FlutterProbability(designs, unstable, len(frame) - designs, unstable / designs, low, high, confidence)


def flutter_probability_by_grid_point(frame: Any, confidence: float = CONFIDENCE) -> list[dict[str, Any]]:
    """:func:`flutter_probability` of the Monte Carlo samples of each grid point, in grid order.

    Returns
    -------
    list of dict
        Per grid point: the grid values (spec names and units) and the keys of
        :meth:`FlutterProbability.to_dict`.
    """
    axes = grid_axes(frame)
    if not axes:
        return [flutter_probability(frame, confidence).to_dict()]
    out = []
    for values, group in frame.groupby(axes, sort=False):
        point = dict(zip(axes, np.atleast_1d(values).tolist()))
        out.append({**point, **flutter_probability(group, confidence).to_dict()})
    return out


def worst_designs(frame: Any, count: int = 10) -> Any:
    """The ``count`` valid designs with the smallest flutter margin (or the ``stable`` = False ones first).

    Returns
    -------
    pandas.DataFrame
        Rows of ``frame``, most severe first.
    """
    valid = frame[frame["status"] == "ok"]
    if "margin" in frame.columns:
        return valid.sort_values("margin", kind="stable").head(count)
    if "stable" in frame.columns:
        return valid.sort_values("stable", kind="stable").head(count)
    return valid.head(0)
