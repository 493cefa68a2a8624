"""The analytic modes (Eqs. 16, 18, 20) beside the FE modes: the model-form error and its causes.

Every analytic mode below the highest reported FE frequency is paired with its FE counterpart:
the i-th flexural (torsional) with the i-th FE mode labelled flexural (torsional), unless an FE
mode of the same symmetry is much nearer in frequency (a truss mode whose kinetic energy is mostly
in the blankets is labelled blanket: see :func:`counterpart`), a blanket pair
(m, n) with the FE blanket modes whose dominant wave numbers are (m, n) (one row per symmetry).
A difference larger than the FE's discretisation error is then explained by re-running the FE with
one idealisation switched (:data:`thermovib.fe.model.DIAGNOSTICS`): the cause is the switch that
brings the FE onto the analytic value, within the diagnostic run's own discretisation error.

This module reads the analytic model to compare with it; the FE itself
(:mod:`thermovib.fe.model`) never does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from thermovib.config import SolarArray
from thermovib.fe.model import MeshSpec, Structure
from thermovib.fe.modes import COUPLED_ENERGY, DEFAULT_MESH, ConvergenceStudy, FEMode, convergence_study
from thermovib.plotting import fe as fe_plots
from thermovib.results import Result, Table
from thermovib.structure.modes import blanket_modes, flexural_modes, torsional_modes

AGREEMENT_FACTOR = 2.0
"""A difference within this many FE discretisation errors (plus 1e-9 relative) counts as none."""


def _tolerance(reference_hz: float, *errors: float) -> float:
    return AGREEMENT_FACTOR * sum(errors) + 1e-9 * abs(reference_hz)


def _nth(modes: tuple[FEMode, ...], family: str, index: int) -> FEMode | None:
    found = [mode for mode in modes if mode.family == family]
    return found[index - 1] if index <= len(found) else None


CLOSER = 10.0
"""An FE mode of the right symmetry this many times closer in frequency than the labelled one is the counterpart."""

NEAR = 0.05
"""... provided it lies within this relative distance of the analytic frequency ...

and carries at least :data:`ENERGY_SHARE` of the labelled mode's share of kinetic energy in truss
and bar (and of :data:`~thermovib.fe.modes.COUPLED_ENERGY`): a blanket mode that leaves the truss
at rest (shares of 1e-15 and below) never stands in for a truss mode, however near its frequency.
The truss modes the labels miss carry 4e-5 (first flexural mode of a 5 m truss) to 3e-4 (slack
blanket, F_x = 10 N/m)."""

ENERGY_SHARE = 1e-3
"""Smallest share of truss and bar kinetic energy of a counterpart, relative to the labelled mode's."""


def counterpart(modes: tuple[FEMode, ...], family: str, index: int, analytic_hz: float) -> tuple[FEMode | None, str]:
    """The FE mode of the analytic truss mode ``index`` of ``family``, and a note if it is not the labelled one.

    The ``index``-th FE mode labelled ``family`` (:func:`_nth`), unless another FE mode of the same
    symmetry (even in y for flexure, odd for torsion) is :data:`CLOSER` times closer to the
    analytic frequency and within :data:`NEAR` of it. The labels come from a fixed share of kinetic
    energy in truss and bar (:data:`thermovib.fe.modes.COUPLED_ENERGY`); on a short truss or a
    slack blanket the truss modes carry less than that share, so they are labelled blanket and
    every later one shifts by an index (the comparison then paired the first flexural mode with
    the second, a spurious +100 %).
    """
    labelled = _nth(modes, family, index)
    floor = ENERGY_SHARE * max(COUPLED_ENERGY, labelled.truss_bar_energy_fraction if labelled is not None else 0.0)
    same = [
        mode for mode in modes if mode.symmetric == (family == "flexural") and mode.truss_bar_energy_fraction >= floor
    ]

    def distance(mode: FEMode | None) -> float:
        return math.inf if mode is None else abs(mode.frequency_hz - analytic_hz) / max(abs(analytic_hz), 1e-300)

    best = min(same, key=distance, default=None)
    if best is None or best is labelled or distance(best) > NEAR or distance(best) * CLOSER > distance(labelled):
        return labelled, ""
    return best, (
        f"; paired with FE mode {best.index}, the nearest {'even' if family == 'flexural' else 'odd'} one in y "
        f"(labelled {best.family}, truss and bar carrying {best.truss_bar_energy_fraction:.2g} of its kinetic "
        f"energy), not with {f'FE mode {labelled.index}' if labelled is not None else 'none'}, labelled {family} "
        f"number {index}"
    )


class Diagnostics:
    """FE runs with one idealisation switched, made when a comparison row first needs them.

    ``fy0`` keeps NY = 1: with F_y = 0 the y-linear twist and the uniform bending shape are exact
    on one element across (see :func:`thermovib.fe.modes.convergence_study`).
    """

    def __init__(self, array: SolarArray, count: int, mesh: MeshSpec):
        self.array, self.count, self.mesh = array, count, mesh

    @cached_property
    def fy0(self) -> ConvergenceStudy:
        mesh = MeshSpec(self.mesh.axial, 1, self.mesh.beam, self.mesh.element)
        return convergence_study(Structure.of_array(self.array, "fy0"), count=self.count, mesh=mesh)

    @property
    def preload_differs(self) -> bool:
        pull = self.array.blanket.total_tension
        return abs(self.array.truss.axial_load - pull) > 1e-12 * pull

    @cached_property
    def equilibrium_array(self) -> SolarArray:
        return self.array.replace(preload="equilibrium")

    @cached_property
    def p_equilibrium(self) -> ConvergenceStudy:
        return convergence_study(Structure.of_array(self.array, "p-equilibrium"), count=self.count, mesh=self.mesh)

    def ran(self) -> list[str]:
        """The diagnostic runs made so far."""
        return [name for name in ("fy0", "p_equilibrium") if name in self.__dict__]


def _row(family, index, analytic_hz, fe: FEMode | None, cause, **extra) -> dict[str, Any]:
    fe_hz = fe.frequency_hz if fe is not None else None
    relative = (fe_hz - analytic_hz) / analytic_hz if fe_hz is not None and analytic_hz is not None else None
    return {
        "family": family,
        "index": index,
        "analytic_hz": analytic_hz,
        "fe_hz": fe_hz,
        "relative_difference": relative,
        "discretisation_error_hz": fe.discretisation_error_hz if fe is not None else None,
        "fe_index": fe.index if fe is not None else None,
        "symmetric": fe.symmetric if fe is not None else None,
        "dominant_mn": list(fe.dominant_mn) if fe is not None else None,
        "cause": cause,
        **extra,
    }


def _truss_rows(array, family, modes, top_hz, diagnostics: Diagnostics) -> list[dict[str, Any]]:
    solve = flexural_modes if family == "flexural" else torsional_modes
    analytic = solve(array, below_hz=top_hz)
    rows = []
    for mode in analytic:
        analytic_hz = mode.frequency_hz
        fe, note = counterpart(modes, family, mode.index, analytic_hz)
        if fe is None:
            continue
        difference = fe.frequency_hz - analytic_hz
        diagnosed: dict[str, float | None] = {}
        if abs(difference) <= _tolerance(analytic_hz, fe.discretisation_error_hz):
            rows.append(_row(family, mode.index, analytic_hz, fe, f"none: within the FE discretisation error{note}"))
            continue
        cause = "unexplained by the FE diagnostics (fy0, p-equilibrium)"
        fy0, _ = counterpart(diagnostics.fy0.all_modes, family, mode.index, analytic_hz)
        diagnosed["fy0_fe_hz"] = fy0.frequency_hz if fy0 is not None else None
        if (
            fy0 is not None
            and abs(fy0.frequency_hz - analytic_hz) <= _tolerance(analytic_hz, fy0.discretisation_error_hz)
            and abs(fy0.frequency_hz - analytic_hz) < 0.5 * abs(difference)
        ):
            what = "the blanket twist w = y Lambda(x)" if family == "torsional" else "the blanket shape"
            cause = (
                f"F_y: with free long edges (F_y w_y = 0) {what} strains the blankets across (energy "
                f"1/2 F_y int w_y^2 dA), which Eq. 13's edge condition leaves out of Eq. "
                f"{18 if family == 'torsional' else 16}; the FE with F_y = 0 gives {fy0.frequency_hz:.6g} Hz, "
                f"on the analytic {analytic_hz:.6g} Hz"
            )
        elif diagnostics.preload_differs:
            analytic_eq = solve(diagnostics.equilibrium_array, count=mode.index)[mode.index - 1].frequency_hz
            fe_eq, _ = counterpart(diagnostics.p_equilibrium.all_modes, family, mode.index, analytic_eq)
            diagnosed["p_equilibrium_fe_hz"] = fe_eq.frequency_hz if fe_eq is not None else None
            diagnosed["p_equilibrium_analytic_hz"] = analytic_eq
            if fe_eq is not None and abs(fe_eq.frequency_hz - analytic_eq) <= _tolerance(
                analytic_eq, fe_eq.discretisation_error_hz
            ):
                cause = (
                    f"P: with P = 2 b F_x in both models they agree ({fe_eq.frequency_hz:.6g} Hz FE, "
                    f"{analytic_eq:.6g} Hz analytic)"
                )
        rows.append(_row(family, mode.index, analytic_hz, fe, cause + note, **diagnosed))
    return rows


def _blanket_rows(
    array, modes, top_hz, diagnostics: Diagnostics, paired: set[int] | None = None
) -> tuple[list[dict[str, Any]], set[int]]:
    """The blanket rows, and the FE modes they use; FE modes in ``paired`` (truss rows') are not used again."""
    rows, used = [], set(paired or ())
    for pair in blanket_modes(array, below_hz=top_hz):
        m, n, analytic_hz = pair.axial_order, pair.transverse_order, pair.frequency_hz
        candidates = [
            mode for mode in modes if mode.family == "blanket" and mode.dominant_mn == (m, n) and mode.index not in used
        ]
        if n == 0:
            strings = [
                mode
                for mode in diagnostics.fy0.all_modes
                if mode.family == "blanket"
                and abs(mode.frequency_hz - analytic_hz) <= _tolerance(analytic_hz, mode.discretisation_error_hz)
            ]
            cause = (
                f"Eq. 13: its edge condition w_y(a) = w_y(a + b) admits psi = c1 + c2 y (Eq. 19a); with free long "
                f"edges and F_y > 0 a y-linear shape carries an unbalanced edge force F_y c2 and is no mode: its "
                f"motion spreads over the odd-n blanket modes. The FE with F_y = 0 has {len(strings)} bar-at-rest "
                f"modes at {analytic_hz:.6g} Hz (Eq. 20's {pair.multiplicity})"
            )
            rows.append(_row("blanket", pair.index, analytic_hz, None, cause, m=m, n=n, fy0_mode_count=len(strings)))
            continue
        for fe in candidates[:2]:
            used.add(fe.index)
            difference = fe.frequency_hz - analytic_hz
            if abs(difference) <= _tolerance(analytic_hz, fe.discretisation_error_hz):
                cause = "none: within the FE discretisation error"
            elif not fe.symmetric and n % 2 == 1:
                cause = (
                    f"not in the analytic model: the antisymmetric pairing of an odd-n shape puts a net moment on the "
                    f"bar (Eq. 10a), so Eq. 20 counts only the symmetric one; in the FE it is a blanket mode with the "
                    f"bar turning (truss and bar energy {fe.truss_bar_energy_fraction:.2g}), moved by its coupling "
                    "to the torsional modes"
                )
            else:
                cause = "unexplained by the FE diagnostics (fy0, p-equilibrium)"
            rows.append(_row("blanket", pair.index, analytic_hz, fe, cause, m=m, n=n))
    return rows, used


@dataclass(frozen=True)
class FEAnalysis(Result):
    """The FE modes of an array, their convergence study and the comparison with the analytic modes.

    Attributes
    ----------
    array : SolarArray
    study : ConvergenceStudy
        The FE as the case states it (every idealisation of the paper off but the structure's).
    diagnostics : Diagnostics
        The FE with F_y = 0 and with P = 2 b F_x.
    comparison : list of dict
        Rows ``{family, index, analytic_hz, fe_hz, relative_difference, cause, ...}``.
    """

    array: SolarArray = field(repr=False)
    study: ConvergenceStudy = field(repr=False)
    diagnostics: Diagnostics = field(repr=False)
    comparison: list[dict[str, Any]]
    diagnostic: str = "none"

    @property
    def modes(self) -> tuple[FEMode, ...]:
        return self.study.modes

    @property
    def mesh(self) -> MeshSpec:
        return self.study.finest.mesh

    def first_mode_differences(self) -> dict[str, dict[str, Any] | None]:
        """The comparison rows of the first flexural and first torsional modes."""
        out: dict[str, dict[str, Any] | None] = {}
        for family in ("flexural", "torsional"):
            rows = [row for row in self.comparison if row["family"] == family and row["index"] == 1]
            out[family] = rows[0] if rows else None
        return out

    def summary(self) -> dict[str, Any]:
        errors = [mode.discretisation_error_hz / mode.frequency_hz for mode in self.modes]
        return {
            "count": len(self.modes),
            "mesh": self.mesh.to_dict(),
            "dof": self.study.finest.dof,
            "diagnostic": self.diagnostic,
            "largest_relative_discretisation_error": float(max(errors)),
            "membrane_element": self.mesh.element,
            "diagnostic_runs": self.diagnostics.ran(),
        }

    def details(self) -> dict[str, Any]:
        return {
            "modes": [mode.to_dict() for mode in self.modes],
            "comparison": self.comparison,
            "convergence": self.study.table(),
            "first_mode_differences": self.first_mode_differences(),
        }

    def to_table(self) -> Table:
        modes = self.modes
        return Table.of(
            [
                ("index", "", "FE mode number"),
                ("frequency_hz", "Hz", "FE natural frequency on the finest mesh"),
                ("discretisation_error_hz", "Hz", "Richardson estimate of the discretisation error"),
                ("family", "", "flexural, torsional or blanket"),
                ("symmetric", "", "even in y"),
                ("truss_bar_energy_fraction", "", "share of kinetic energy in the truss and the bar"),
                ("m", "", "dominant blanket axial wave number"),
                ("n", "", "dominant blanket transverse wave number"),
            ],
            [
                [mode.index for mode in modes],
                [mode.frequency_hz for mode in modes],
                [mode.discretisation_error_hz for mode in modes],
                [mode.family for mode in modes],
                [mode.symmetric for mode in modes],
                [mode.truss_bar_energy_fraction for mode in modes],
                [mode.dominant_mn[0] for mode in modes],
                [mode.dominant_mn[1] for mode in modes],
            ],
        )

    def plot(self, ax: Any = None) -> Any:
        """The first modes' blanket and truss shapes (see :mod:`thermovib.plotting.fe`)."""
        return fe_plots.plot_fe_modes(self.study.finest, self.modes[:6], axes=ax)


def model_form_comparison(
    array: SolarArray, *, count: int = 40, mesh: MeshSpec = DEFAULT_MESH, diagnostic: str = "none"
) -> FEAnalysis:
    """FE modes of ``array`` (three nested meshes from ``mesh``), classified and set beside Eqs. 16, 18, 20.

    Parameters
    ----------
    array : SolarArray
    count : int
        FE modes to report (the lowest of the whole structure).
    mesh : MeshSpec
        Coarsest mesh of the convergence study; it is halved twice.
    diagnostic : str
        An idealisation switched in the reported FE (:data:`~thermovib.fe.model.DIAGNOSTICS`);
        the comparison always uses the FE as stated and the diagnostic runs for the causes.

    Returns
    -------
    FEAnalysis
    """
    structure = Structure.of_array(array, diagnostic)
    study = convergence_study(Structure.of_array(array), count=count, mesh=mesh)
    reported = study if diagnostic == "none" else convergence_study(structure, count=count, mesh=mesh)
    diagnostics = Diagnostics(array, count, mesh)
    top_hz = max(mode.frequency_hz for mode in study.modes)
    rows = _truss_rows(array, "flexural", study.all_modes, top_hz, diagnostics)
    rows += _truss_rows(array, "torsional", study.all_modes, top_hz, diagnostics)
    paired = {row["fe_index"] for row in rows if row["fe_index"] is not None}
    blanket_rows, _ = _blanket_rows(array, study.all_modes, top_hz, diagnostics, paired)
    rows += blanket_rows
    rows.sort(key=lambda row: row["analytic_hz"] if row["analytic_hz"] is not None else math.inf)
    return FEAnalysis(array, reported, diagnostics, rows, diagnostic)


def relative_errors(analysis: FEAnalysis) -> np.ndarray:
    """Discretisation error over frequency of every reported FE mode."""
    return np.array([mode.discretisation_error_hz / mode.frequency_hz for mode in analysis.modes])
