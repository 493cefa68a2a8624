"""Arrays of designs: the container every kernel of thermovib evaluates.

A :class:`DesignBatch` holds one float64 array per case field (every field of every section of
:class:`~thermovib.config.SolarArray`, dotted names, SI units, angles in radians) and per analysis
parameter (:data:`ANALYSIS_PARAMETERS`). The analyses of one array run on a batch of one
(:meth:`DesignBatch.from_array`); a sweep runs the same kernels on thousands of designs.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.config import SolarArray, case_checks, case_fields
from thermovib.errors import InputError

ANALYSIS_PARAMETERS: dict[str, dict[str, str]] = {
    "solar_angle": {
        "symbol": "theta_s",
        "unit": "rad",
        "check": "angle",
        "description": "inclination of the solar vector from the blanket normal (Fig. 6)",
    },
    "damping_ratio": {
        "symbol": "zeta",
        "unit": "",
        "check": "damping",
        "description": "equivalent viscous damping ratio of the first flexural mode (Eq. 32a)",
    },
}
"""Analysis parameters that are not part of a case (Eqs. 32a, 36b)."""

PARAMETERS: dict[str, dict[str, str]] = {**case_fields(), **ANALYSIS_PARAMETERS}
"""Every parameter a batch can vary: dotted case fields [SI units] and the analysis parameters."""


def check_parameter(name: str, value: Any) -> float:
    """One analysis or case parameter checked by its rule (InputError naming it), as a float."""
    meta = PARAMETERS[name]
    return validation.checked(value, name, meta["check"], meta["unit"])


@dataclass(frozen=True)
class DesignBatch:
    """Arrays of designs: one float64 array of length ``size`` per parameter [SI units].

    Attributes
    ----------
    values : dict of str to numpy.ndarray
        Dotted case fields (``"truss.length"``) and analysis parameters (``"solar_angle"`` [rad],
        ``"damping_ratio"`` [-]), each of shape (size,).
    size : int
        Number of designs.
    derived : tuple of str
        Parameters computed from others (``truss.axial_load`` = 2 b F_x in equilibrium);
        :meth:`verdicts` checks them last, so a design's reason names the input that was given.
    """

    values: dict[str, np.ndarray]
    size: int
    derived: tuple[str, ...] = ()

    @classmethod
    def from_case(
        cls,
        base: SolarArray,
        varied: Mapping[str, Any] | None = None,
        *,
        solar_angle: float | None = None,
        damping_ratio: float | None = None,
        preload: str | None = None,
    ) -> DesignBatch:
        """Designs that take ``base``'s values except for the ``varied`` arrays.

        Parameters
        ----------
        base : SolarArray
            The base case.
        varied : mapping of str to array_like, optional
            Parameter name (see :data:`PARAMETERS`; SI units, angles in radians) to values;
            all arrays broadcast to one length.
        solar_angle : float, optional
            theta_s for every design not varying it [rad].
        damping_ratio : float, optional
            zeta for every design not varying it [-].
        preload : {"stated", "equilibrium"}, optional
            Default ``base.preload``. With ``"equilibrium"`` every design gets P = 2 b F_x.
        """
        varied = dict(varied or {})
        for name in varied:
            if name not in PARAMETERS:
                raise InputError(f"{name}: unknown parameter; allowed: {', '.join(PARAMETERS)}", field=name)
        arrays = [np.atleast_1d(np.asarray(value, dtype=float)) for value in varied.values()]
        for name, array in zip(varied, arrays):
            if array.ndim != 1:
                raise InputError(
                    f"{name}: must be a one-dimensional array of designs, got shape {array.shape}", field=name
                )
        try:
            size = int(np.broadcast_shapes(*(a.shape for a in arrays))[0]) if arrays else 1
        except ValueError:
            raise InputError("varied parameters: arrays must all have the same length") from None
        constants = dict(base.values())
        for name, value in (("solar_angle", solar_angle), ("damping_ratio", damping_ratio)):
            if value is not None:
                constants[name] = float(value)
        names = list(constants) + [name for name in varied if name not in constants]
        row = {name: index for index, name in enumerate(names)}
        # One allocation and one broadcast pass for every column (separate np.full calls on
        # arrays of a sweep's chunk size cost ten times more); each column is a contiguous row.
        columns = np.empty((len(names), size))
        fixed = [name for name in constants if name not in varied]
        columns[[row[name] for name in fixed]] = np.array([constants[name] for name in fixed], dtype=float)[:, None]
        for name, array in zip(varied, arrays):
            columns[row[name]] = array
        values = dict(zip(names, columns))
        preload = base.preload if preload is None else preload
        derived: tuple[str, ...] = ()
        if preload == "equilibrium":
            if "truss.axial_load" in varied:
                raise InputError(
                    "truss.axial_load: cannot be varied with preload = 'equilibrium' (P = 2 b F_x)",
                    field="truss.axial_load",
                )
            values["truss.axial_load"] = 2.0 * values["blanket.width"] * values["blanket.tension_x"]
            derived = ("truss.axial_load",)
        elif preload != "stated":
            raise InputError(f"preload = {preload!r}: must be 'stated' or 'equilibrium'", field="preload")
        return cls(values, size, derived)

    @classmethod
    def from_array(cls, array: SolarArray, **analysis: float) -> DesignBatch:
        """A batch of one: ``array`` and the given analysis parameters (already checked)."""
        values = {name: np.array([value]) for name, value in array.values().items()}
        for name, value in analysis.items():
            if name not in ANALYSIS_PARAMETERS:
                raise InputError(f"{name}: unknown analysis parameter; allowed: {', '.join(ANALYSIS_PARAMETERS)}")
            values[name] = np.array([float(value)])
        return cls(values, 1)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[name]
        except KeyError:
            raise InputError(
                f"{name}: not set in this batch (give it in the base or as a varied parameter)", field=name
            ) from None

    def __contains__(self, name: str) -> bool:
        return name in self.values

    def __len__(self) -> int:
        return self.size

    def take(self, index: Any) -> DesignBatch:
        """The designs at ``index`` (integer array, slice or boolean mask)."""
        values = {name: array[index] for name, array in self.values.items()}
        size = len(next(iter(values.values())))
        return DesignBatch(values, size, self.derived)

    def verdicts(self) -> validation.Verdicts:
        """Each design's first failed check (the case's, then the analysis parameters')."""
        checks = case_checks(self.derived)
        checks += validation.field_checks(
            {name: meta for name, meta in ANALYSIS_PARAMETERS.items() if name in self.values}
        )
        if self.size > 1:
            # A check whose inputs are the same in every design (the base values of a sweep)
            # has one outcome: evaluated on the first design, it drops out if it passes.
            constant = {
                name
                for name, column in self.values.items()
                if column[0] == column[-1] and bool(np.all(column == column[0]))
            }
            fixed = [check for check in checks if set(_inputs(check)) <= constant]
            first = {name: column[:1] for name, column in self.values.items()}
            if fixed and not validation.verdicts(fixed, first, 1).invalid[0]:
                checks = [check for check in checks if not set(_inputs(check)) <= constant]
        return validation.verdicts(checks, self.values, self.size)

    def array(self, index: int, base: SolarArray) -> SolarArray:
        """Design ``index`` as a :class:`SolarArray` (names and provenance from ``base``)."""
        changes = {name: float(self.values[name][index]) for name in case_fields()}
        return base.replace(**changes, preload="stated")


def _inputs(check: validation.Check) -> tuple[str, ...]:
    """The fields a check reads."""
    return tuple(check.relation.inputs) if check.relation is not None else (check.field,)
