"""The conditions a design question is asked at, and the outputs of candidate designs under them.

Conditions are lists of solar inclinations theta_s and damping ratios zeta (every pair is a
condition, as the points of Fig. 12) and one truss cant angle gamma. A candidate design is judged
at its *most severe* listed condition, the one with the smallest flutter margin eta_cr / eta
(Eq. 37). ``"worst"`` in place of the solar angles asks for the most severe theta_s in
(0, 90) deg: by Eq. (36b) eta is proportional to sin(theta_s) and nothing else in Eqs. (34-37)
depends on theta_s, so the margin falls monotonically as theta_s rises and its infimum over
(0, 90) deg is the limit theta_s -> 90 deg, margin(theta_s) sin(theta_s). That limit is computed
from the designs evaluated at :data:`WORST_PROBES_DEG`, after checking that margin x sin(theta_s)
is the same at all of them.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermovib.config import SolarArray, degrees
from thermovib.designs import DesignBatch, check_parameter
from thermovib.errors import ConvergenceError, InputError
from thermovib.evaluation import evaluate_designs

WORST = "worst"
"""The value of ``solar_angles`` that asks for the most severe solar inclination in (0, 90) deg."""

WORST_PROBES_DEG = (30.0, 60.0, 85.0)
"""Solar inclinations [deg] at which a "worst" margin is evaluated and its 1/sin(theta_s) law checked."""

WORST_LAW_TOLERANCE = 1e-9
"""Relative spread of margin x sin(theta_s) over the probes above which "worst" is refused."""

OUTPUTS = ("flexural_hz", "torsional_hz", "omega0", "kappa", "eta", "flutter_margin")
"""The outputs of :func:`condition_outputs` (first flexural and torsional frequency, one column each)."""

COLUMNS = ("flexural_1_hz", "torsional_1_hz", "omega0", "kappa", "eta", "flutter_margin")
"""The columns :func:`condition_outputs` returns, in :data:`OUTPUTS` order."""

_EVALUATION_NAMES = {"omega0": "omega0_rad_s", "flutter_margin": "margin"}
"""Names of :func:`~thermovib.evaluation.evaluate_designs` outputs where they differ from the keys used here
(the keys of issue 11's sensitivity table)."""


@dataclass(frozen=True)
class Conditions:
    """Solar inclinations, damping ratios and the cant angle a question is asked at.

    Attributes
    ----------
    solar_angles : tuple of float, or None
        theta_s [rad], each in (-90, 90) deg; None for the most severe in (0, 90) deg ("worst").
    damping_ratios : tuple of float
        zeta [-], each in (0, 1).
    cant_angle : float or None
        gamma [rad] for every design; None keeps the case's truss cant angle.
    """

    solar_angles: tuple[float, ...] | None
    damping_ratios: tuple[float, ...]
    cant_angle: float | None = None

    @classmethod
    def of(cls, *, solar_angles: Any, damping_ratios: Any, cant_angle: float | None = None) -> Conditions:
        """Checked conditions: ``solar_angles`` [rad] a number, a list or ``"worst"``; ``damping_ratios`` [-]."""
        if isinstance(solar_angles, str):
            if solar_angles != WORST:
                raise InputError(
                    f"solar_angle = {solar_angles!r}: must be numbers or {WORST!r}",
                    field="solar_angle",
                    value=solar_angles,
                    allowed=f"must be numbers in (-90, 90) deg or {WORST!r}",
                )
            angles = None
        else:
            angles = tuple(check_parameter("solar_angle", value) for value in _values(solar_angles, "solar_angle"))
        dampings = tuple(check_parameter("damping_ratio", value) for value in _values(damping_ratios, "damping_ratio"))
        gamma = None if cant_angle is None else check_parameter("truss.cant_angle", cant_angle)
        return cls(angles, dampings, gamma)

    @property
    def worst(self) -> bool:
        """Whether the solar inclination is the most severe one in (0, 90) deg."""
        return self.solar_angles is None

    def to_dict(self) -> dict[str, Any]:
        """Plain data, angles in degrees (``solar_angle_deg`` is ``"worst"`` for the most severe)."""
        return {
            "solar_angle_deg": WORST if self.solar_angles is None else [degrees(a) for a in self.solar_angles],
            "damping_ratio": list(self.damping_ratios),
            "cant_angle_deg": None if self.cant_angle is None else degrees(self.cant_angle),
            "rule": (
                "each design at its most severe listed (theta_s, zeta), the smallest eta_cr/eta"
                + (
                    "; theta_s 'worst' is the limit theta_s -> 90 deg (eta proportional to sin theta_s, Eq. 36b)"
                    if self.solar_angles is None
                    else ""
                )
            ),
        }


def _values(values: Any, name: str) -> list[Any]:
    listed = list(values) if isinstance(values, Iterable) else [values]
    if not listed:
        raise InputError(f"{name}: must be a non-empty list of numbers", field=name)
    return listed


@dataclass(frozen=True)
class ConditionOutputs:
    """Outputs of candidate designs at their most severe listed condition.

    Attributes
    ----------
    columns : dict of str to numpy.ndarray
        :data:`COLUMNS` [Hz, Hz, rad/s, -, -, -], NaN where a design is not ok.
    status : numpy.ndarray of str
        "ok", "invalid" or "failed" (:data:`thermovib.evaluation.STATUSES`) per design.
    reason : numpy.ndarray of str
        The one-line reason of a design that is not ok ("" otherwise).
    solar_angle : numpy.ndarray
        theta_s of the most severe condition [rad]; pi/2 for "worst" (the limit).
    damping_ratio : numpy.ndarray
        zeta of the most severe condition [-].
    """

    columns: dict[str, np.ndarray]
    status: np.ndarray
    reason: np.ndarray
    solar_angle: np.ndarray
    damping_ratio: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        """Designs computed without an invalid input or a numerical failure."""
        return self.status == "ok"


def condition_outputs(
    array: SolarArray,
    varied: Mapping[str, Sequence[float] | np.ndarray],
    conditions: Conditions,
    *,
    outputs: Sequence[str] = OUTPUTS,
    preload: str | None = None,
) -> ConditionOutputs:
    """The outputs of the designs ``varied`` from ``array``, each at its most severe condition.

    Parameters
    ----------
    array : SolarArray
        The base case.
    varied : mapping of str to array_like
        Parameters (:data:`thermovib.designs.PARAMETERS`; SI units, angles in radians) to their
        values, one per candidate design. A varied ``solar_angle``, ``damping_ratio`` or
        ``truss.cant_angle`` replaces the corresponding condition.
    conditions : Conditions
    outputs : sequence of str, optional
        A subset of :data:`OUTPUTS`; ``flutter_margin`` is always computed (it ranks conditions).
    preload : {"stated", "equilibrium"}, optional
        Default the case's rule; with ``"equilibrium"`` each design gets P = 2 b F_x.

    Returns
    -------
    ConditionOutputs

    Raises
    ------
    ConvergenceError
        If "worst" is asked and the margin does not follow the 1/sin(theta_s) law of Eq. (36b).
    """
    arrays = {name: np.atleast_1d(np.asarray(values, dtype=float)) for name, values in varied.items()}
    size = max((values.size for values in arrays.values()), default=1)
    if conditions.worst and "solar_angle" in arrays:
        raise InputError(
            "solar_angle: cannot be varied while the solar angle is 'worst'",
            field="solar_angle",
            value=WORST,
            allowed="give solar angles, not 'worst', when solar_angle is the parameter",
        )
    angles = np.radians(WORST_PROBES_DEG) if conditions.solar_angles is None else np.array(conditions.solar_angles)
    if "solar_angle" in arrays:
        angles = np.array([math.nan])  # a placeholder: the varied values replace it
    dampings = np.array([math.nan]) if "damping_ratio" in arrays else np.array(conditions.damping_ratios)
    grid_angles, grid_dampings = np.repeat(angles, dampings.size), np.tile(dampings, angles.size)
    count = grid_angles.size
    designs = {name: np.repeat(np.broadcast_to(values, (size,)), count) for name, values in arrays.items()}
    if "solar_angle" not in arrays:
        designs["solar_angle"] = np.tile(grid_angles, size)
    if "damping_ratio" not in arrays:
        designs["damping_ratio"] = np.tile(grid_dampings, size)
    if conditions.cant_angle is not None and "truss.cant_angle" not in arrays:
        designs["truss.cant_angle"] = np.full(size * count, conditions.cant_angle)
    batch = DesignBatch.from_case(array, designs, preload=preload)
    wanted = list(dict.fromkeys([*outputs, "flutter_margin"]))
    result = evaluate_designs(batch, [_EVALUATION_NAMES.get(name, name) for name in wanted])
    shape = (size, count)
    columns = {
        name: result[_EVALUATION_NAMES.get(name, name)].reshape(shape)
        for name in COLUMNS
        if _EVALUATION_NAMES.get(name, name) in result
    }
    theta = batch["solar_angle"].reshape(shape)
    if conditions.worst:
        columns = _worst_limit(columns, theta, result["status"].reshape(shape) == "ok", dampings.size)
        theta = np.full(shape, 0.5 * math.pi)
    return _most_severe(columns, result["status"].reshape(shape), result["reason"].reshape(shape), theta, batch)


def _worst_limit(
    columns: dict[str, np.ndarray], theta: np.ndarray, ok: np.ndarray, dampings: int
) -> dict[str, np.ndarray]:
    """The limit theta_s -> 90 deg of eta (eta / sin theta_s) and of the margin (margin sin theta_s).

    Conditions are ordered (theta_s, zeta) with zeta fastest; ``dampings`` is the number of zeta.
    """
    sine = np.sin(theta)
    limit = dict(columns)
    limit["flutter_margin"] = columns["flutter_margin"] * sine
    if "eta" in columns:
        limit["eta"] = columns["eta"] / sine
    scaled = limit["flutter_margin"].reshape(theta.shape[0], -1, dampings)
    finite = (ok & np.isfinite(limit["flutter_margin"])).reshape(scaled.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        spread = np.where(finite & finite[:, :1], np.abs(scaled / scaled[:, :1] - 1.0), 0.0)
    if np.any(spread > WORST_LAW_TOLERANCE):
        raise ConvergenceError(
            f"solar angle 'worst': margin x sin(theta_s) varies by {float(np.max(spread)):.3g} (relative) over "
            f"theta_s = {', '.join(f'{v:g}' for v in WORST_PROBES_DEG)} deg; the limit theta_s -> 90 deg "
            "is not the infimum for this model; give solar angles instead"
        )
    return limit


def _most_severe(
    columns: dict[str, np.ndarray], status: np.ndarray, reason: np.ndarray, theta: np.ndarray, batch: DesignBatch
) -> ConditionOutputs:
    size = status.shape[0]
    ok = status == "ok"
    all_ok = ok.all(axis=1)
    margin = np.where(ok, columns["flutter_margin"], np.inf)
    pick = np.argmin(margin, axis=1)
    rows = np.arange(size)
    first_bad = np.argmax(~ok, axis=1)
    out_status = np.where(all_ok, "ok", status[rows, first_bad]).astype(object)
    out_reason = np.where(all_ok, "", reason[rows, first_bad]).astype(object)
    chosen = {name: np.where(all_ok, values[rows, pick], np.nan) for name, values in columns.items()}
    dampings = batch["damping_ratio"].reshape(status.shape)
    return ConditionOutputs(chosen, out_status, out_reason, theta[rows, pick], dampings[rows, pick])
