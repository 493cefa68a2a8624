"""Logarithmic sensitivities of the frequencies and the flutter groups to every parameter.

For every parameter p of the case (and the analysis parameters theta_s and zeta), and every
output f of :data:`OUTPUTS`, :func:`sensitivities` gives the elasticity

    S = d ln f / d ln p = (p / f) df/dp,

the percentage change of f per percentage change of p, at one condition (the most severe of the
listed ones, :mod:`thermovib.design.conditions`), keeping the case's preload rule (with
``axial_load = "equilibrium"`` P follows 2 b F_x, so the load is not a parameter and the
sensitivities to b and F_x include the load they set).

Method: central differences in ln p, D(h) = [ln f(p e^h) - ln f(p e^-h)] / (2 h), at the steps
:data:`STEPS` (h, h/2, h/4), with one Richardson extrapolation per pair,
R(h) = (4 D(h/2) - D(h)) / 3 (the error of D is even in h). The reported value is R(h/2); the
step study's check is that it agrees with R(h) to :data:`TOLERANCE` relative to max(1, |R(h/2)|),
and its estimate |R(h/2) - R(h)| is reported per entry. Every stencil point is a design of one batch evaluated
by :func:`thermovib.evaluation.evaluate_designs`. Complex steps are not used: the kernels
branch on the sign of real quantities (Wittrick-Williams counts, bracketing), which a complex
perturbation does not pass through.

A parameter whose stencil leaves the model's validity (e.g. an absorptivity of 1, a load close
to buckling) has no value for that parameter, with the reason; a parameter equal to 0 has the
elasticity 0 (p df/dp / f with a finite slope). An entry whose step study disagrees has no
value either, with the disagreement as its reason, never a value: it happens next to a
singularity of the output, e.g. a first frequency that vanishes at the buckling load, where
f ~ (P_cr - P)^(1/2) and its derivatives grow faster than the steps resolve. The check of the
method (``method["check"]``) then says how many entries it refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermovib.config import SolarArray, degrees
from thermovib.design.conditions import COLUMNS, OUTPUTS, Conditions, condition_outputs
from thermovib.designs import PARAMETERS
from thermovib.errors import ConvergenceError, InputError
from thermovib.plotting import design as design_plots
from thermovib.results import Result, Table

STEPS = (1e-3, 5e-4, 2.5e-4)
"""Steps h, h/2, h/4 in ln(parameter) of the central differences."""

TOLERANCE = 1e-6
"""Largest allowed |R(h/2) - R(h)| of an elasticity, relative to max(1, |value|)."""


def relative_error(error: float, value: float) -> float:
    """The step study's estimate ``error`` relative to max(1, |value|), as :data:`TOLERANCE` reads it."""
    return error / max(1.0, abs(value))


OUTPUT_KEYS = {
    "flexural_hz": "flexural_hz",
    "torsional_hz": "torsional_hz",
    "omega0": "omega0_rad_s",
    "kappa": "kappa",
    "eta": "eta",
    "flutter_margin": "flutter_margin",
}
"""Keys (with their unit) of the outputs at the base design; the elasticities themselves are dimensionless."""


def elasticity_key(output: str) -> str:
    """The key and column name of d ln(output) / d ln(parameter) in every output (JSON, CSV)."""
    return f"d_ln_{output}"


@dataclass(frozen=True)
class Sensitivity:
    """The elasticities of every output with respect to one parameter.

    Attributes
    ----------
    parameter : str
        Dotted case field or analysis parameter.
    value : float
        Its value at the base design [SI units, rad].
    derivatives : dict of str to float or None
        d ln(output) / d ln(parameter) per output of :data:`OUTPUTS`; None where undefined.
    errors : dict of str to float or None
        The step study's estimate |R(h/2) - R(h)| per output.
    reason : str
        Why some derivatives are None ("" if none is).
    """

    parameter: str
    value: float
    derivatives: dict[str, float | None]
    errors: dict[str, float | None]
    reason: str = ""

    @property
    def unit(self) -> str:
        """The parameter's unit in outputs ("deg" for angles)."""
        unit = PARAMETERS[self.parameter]["unit"]
        return "deg" if unit == "rad" else unit

    @property
    def shown_value(self) -> float:
        """The value in the output unit (degrees for angles)."""
        return degrees(self.value) if PARAMETERS[self.parameter]["unit"] == "rad" else self.value

    @property
    def influence(self) -> tuple[float, float]:
        """Sort key: |d ln margin / d ln p|, then the largest |elasticity| of the other outputs."""
        margin = self.derivatives["flutter_margin"]
        others = [
            abs(value) for name, value in self.derivatives.items() if value is not None and name != "flutter_margin"
        ]
        return (abs(margin) if margin is not None else -1.0, max(others, default=-1.0))

    def to_dict(self) -> dict[str, Any]:
        """``{parameter, unit, value, d_ln_flexural_hz, ..., d_ln_flutter_margin}`` and the errors.

        The elasticities are dimensionless: their keys are those of :meth:`Sensitivities.to_table`
        (``d_ln_`` and the output's name), so that no key reads as a quantity with a unit.
        """
        return {
            "parameter": self.parameter,
            "unit": self.unit,
            "value": self.shown_value,
            **{elasticity_key(name): value for name, value in self.derivatives.items()},
            "error_estimates": {elasticity_key(name): value for name, value in self.errors.items()},
            "reason": self.reason,
        }


@dataclass(frozen=True)
class Sensitivities(Result):
    """The elasticities of the outputs to every parameter, most influential first.

    Attributes
    ----------
    array : SolarArray
    conditions : Conditions
        The single condition the derivatives are taken at.
    preload : {"stated", "equilibrium"}
    base_outputs : dict of str to float
        The outputs at the base design [Hz, Hz, rad/s, -, -, -].
    rows : tuple of Sensitivity
        Sorted by :attr:`Sensitivity.influence`, largest first.
    largest_error : float
        The largest step-study estimate of any entry given, relative to max(1, |value|).
    refused : int
        Entries the step study refused (no value; the row's reason says why).
    """

    array: SolarArray = field(repr=False)
    conditions: Conditions
    preload: str
    base_outputs: dict[str, float]
    rows: tuple[Sensitivity, ...]
    largest_error: float
    refused: int = 0

    def row(self, parameter: str) -> Sensitivity:
        """The row of ``parameter``."""
        for row in self.rows:
            if row.parameter == parameter:
                return row
        raise InputError(f"{parameter}: not among the parameters of this table", field="parameter")

    @property
    def method(self) -> dict[str, Any]:
        """How the derivatives were computed and checked."""
        return {
            "name": "central differences in ln(parameter) with Richardson extrapolation",
            "steps": list(STEPS),
            "value": "R(h/2) = (4 D(h/4) - D(h/2)) / 3",
            "check": {
                "compares": "R(h/2) against R(h) = (4 D(h/2) - D(h)) / 3, relative to max(1, |R(h/2)|)",
                "tolerance": TOLERANCE,
                "largest_relative_error_estimate": self.largest_error,
                "refused": self.refused,
                "passed": self.refused == 0 and self.largest_error <= TOLERANCE,
            },
        }

    def summary(self) -> dict[str, Any]:
        """Conditions, base outputs and the method with its check."""
        return {
            "conditions": self.conditions.to_dict(),
            "preload": self.preload,
            "base_outputs": {OUTPUT_KEYS[name]: value for name, value in self.base_outputs.items()},
            "method": self.method,
            "sorted_by": "|d ln(flutter margin) / d ln(parameter)|, then the largest other |elasticity|",
        }

    def details(self) -> dict[str, Any]:
        """Every row."""
        return {"sensitivities": [row.to_dict() for row in self.rows]}

    def to_table(self) -> Table:
        """One line per parameter: its value and the elasticities."""
        return Table.of(
            [
                ("parameter", "", "dotted case field or analysis parameter"),
                ("unit", "", "unit of the value"),
                ("value", "", "value at the base design (angles in deg)"),
                *((elasticity_key(name), "", f"d ln({name}) / d ln(parameter)") for name in OUTPUTS),
            ],
            [
                [row.parameter for row in self.rows],
                [row.unit for row in self.rows],
                [row.shown_value for row in self.rows],
                *([row.derivatives[name] for row in self.rows] for name in OUTPUTS),
            ],
        )

    def plot(self, ax: Any = None, *, output: str = "flutter_margin") -> Any:
        """A tornado plot of the elasticities of ``output`` (default the flutter margin)."""
        return design_plots.plot_tornado(self, ax=ax, output=output)


def sensitivities(
    array: SolarArray,
    *,
    solar_angles: Any,
    damping_ratios: Any,
    cant_angle: float | None = None,
    parameters: Any = None,
) -> Sensitivities:
    """d ln(output) / d ln(parameter) of the outputs of :data:`OUTPUTS` for every parameter.

    Parameters
    ----------
    array : SolarArray
        The base case (its preload rule holds for every perturbed design).
    solar_angles : float, sequence of float or "worst"
        theta_s [rad]; the derivatives are taken at the most severe listed condition.
    damping_ratios : float or sequence of float
        zeta [-].
    cant_angle : float, optional
        gamma [rad] for every design; default the case's.
    parameters : sequence of str, optional
        Default every parameter of :data:`thermovib.designs.PARAMETERS` that can vary here (not
        ``truss.axial_load`` with ``preload = "equilibrium"``, not ``solar_angle`` for "worst").

    Returns
    -------
    Sensitivities

    Raises
    ------
    ConvergenceError
        If the base design cannot be evaluated.

    Examples
    --------
    >>> import math
    >>> from thermovib import load_case
    >>> table = sensitivities(load_case("ssf"), solar_angles=math.radians(80), damping_ratios=0.002)
    >>> round(table.row("damping_ratio").derivatives["flutter_margin"], 9)
    1.0
    """
    requested = Conditions.of(solar_angles=solar_angles, damping_ratios=damping_ratios, cant_angle=cant_angle)
    severe = condition_outputs(array, {}, requested)
    if not severe.ok[0]:
        raise ConvergenceError(f"the base design could not be evaluated: {severe.reason[0]}")
    conditions = Conditions(
        None if requested.worst else (float(severe.solar_angle[0]),),
        (float(severe.damping_ratio[0]),),
        requested.cant_angle,
    )
    names = _parameters(array, conditions, parameters)
    base = array.values()
    if conditions.cant_angle is not None:
        base["truss.cant_angle"] = conditions.cant_angle
    if conditions.solar_angles is not None:
        base["solar_angle"] = conditions.solar_angles[0]
    base["damping_ratio"] = conditions.damping_ratios[0]
    varying = [name for name in base if _free(array, conditions, name)]
    offsets = np.array([sign * step for step in STEPS for sign in (1.0, -1.0)])
    count = 1 + len(names) * offsets.size
    varied = {name: np.full(count, base[name]) for name in varying}
    for index, name in enumerate(names):
        rows = slice(1 + index * offsets.size, 1 + (index + 1) * offsets.size)
        varied[name][rows] = base[name] * np.exp(offsets)
    found = condition_outputs(array, varied, conditions)
    rows_out = []
    largest, refused = 0.0, 0
    for index, name in enumerate(names):
        stencil = slice(1 + index * offsets.size, 1 + (index + 1) * offsets.size)
        row = _row(name, base[name], found, stencil)
        derivatives, reasons = dict(row.derivatives), [row.reason] if row.reason else []
        for output, error in row.errors.items():
            value = derivatives[output]
            if error is None or value is None:
                continue
            relative = relative_error(error, value)
            if relative > TOLERANCE:
                derivatives[output] = None
                refused += 1
                reasons.append(
                    f"d ln({output}) / d ln({name}): the step study disagrees by {error:.2g} ({relative:.2g} "
                    f"relative to max(1, |value|); steps "
                    f"{', '.join(f'{h:g}' for h in STEPS)}, tolerance {TOLERANCE:g}); no value is given"
                )
            else:
                largest = max(largest, relative)
        rows_out.append(Sensitivity(name, row.value, derivatives, row.errors, "; ".join(reasons)))
    rows_out.sort(key=lambda item: item.influence, reverse=True)
    base_outputs = {output: float(found.columns[column][0]) for output, column in zip(OUTPUTS, COLUMNS)}
    return Sensitivities(array, conditions, array.preload, base_outputs, tuple(rows_out), largest, refused)


def _free(array: SolarArray, conditions: Conditions, name: str) -> bool:
    """Whether ``name`` can be set per design (every parameter but a derived load and a 'worst' angle)."""
    if name == "truss.axial_load" and array.preload == "equilibrium":
        return False
    return not (name == "solar_angle" and conditions.worst)


def _parameters(array: SolarArray, conditions: Conditions, parameters: Any) -> list[str]:
    if parameters is None:
        return [name for name in PARAMETERS if _free(array, conditions, name)]
    names = list(parameters)
    for name in names:
        if name not in PARAMETERS:
            raise InputError(
                f"parameters: {name!r}: unknown; allowed: {', '.join(PARAMETERS)}", field="parameters", value=name
            )
        if not _free(array, conditions, name):
            raise InputError(
                f"parameters: {name!r}: cannot vary here (P follows 2 b F_x in equilibrium; theta_s 'worst' is a limit)",
                field="parameters",
                value=name,
            )
    return names


def _row(name: str, value: float, found: Any, stencil: slice) -> Sensitivity:
    derivatives: dict[str, float | None] = {}
    errors: dict[str, float | None] = {}
    if value == 0.0:
        return Sensitivity(
            name,
            value,
            dict.fromkeys(OUTPUTS, 0.0),
            dict.fromkeys(OUTPUTS, 0.0),
            "value 0: the elasticity p (df/dp) / f is 0",
        )
    ok = found.ok[stencil]
    if not ok.all():
        bad = int(np.flatnonzero(~ok)[0])
        reason = f"a step of {STEPS[bad // 2]:g} in ln({name}) leaves the model: {found.reason[stencil][bad]}"
        return Sensitivity(name, value, dict.fromkeys(OUTPUTS), dict.fromkeys(OUTPUTS), reason)
    reasons = []
    for output, column in zip(OUTPUTS, COLUMNS):
        base = found.columns[column][0]
        values = found.columns[column][stencil]
        if not (
            np.all(np.isfinite(values)) and np.isfinite(base) and np.all(np.sign(values) == np.sign(base)) and base
        ):
            derivatives[output], errors[output] = None, None
            reasons.append(f"{output} = {base:.6g} is not finite and of one sign near the base (no logarithm)")
            continue
        logs = np.log(np.abs(values)).reshape(len(STEPS), 2)
        central = (logs[:, 0] - logs[:, 1]) / (2.0 * np.array(STEPS))
        coarse = (4.0 * central[1] - central[0]) / 3.0
        fine = (4.0 * central[2] - central[1]) / 3.0
        derivatives[output], errors[output] = float(fine), float(abs(fine - coarse))
    return Sensitivity(name, value, derivatives, errors, "; ".join(reasons))
