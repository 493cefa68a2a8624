"""FE modes of one mesh, their classification, and the mesh-refinement (Richardson) study.

Each mode is labelled from its kinetic-energy split and its symmetry in y:

* ``flexural``: even in y, with more than :data:`COUPLED_ENERGY` of its kinetic energy in the
  truss and the spreader bar;
* ``torsional``: odd in y, same energy rule;
* ``blanket``: the rest (truss and bar practically at rest, the paper's third class).

The dominant blanket wave numbers (m, n) are those of the function sin(m pi x / L)
cos(n pi (y - a) / b) carrying the largest share of the y > 0 blanket's kinetic energy (an
M-weighted projection on the FE mesh).

The symmetry blocks are nested under uniform refinement (halving every element), so each FE
eigenvalue of a block decreases monotonically towards the exact one of the same index (min-max
principle). :func:`convergence_study` uses three such meshes and Richardson's extrapolation per
mode: p = log2[(f_1 - f_2) / (f_2 - f_3)], error of f_3 ~ (f_2 - f_3) / (2^p - 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from thermovib import validation
from thermovib.config import SolarArray
from thermovib.fe.model import Assembly, MeshSpec, Structure, assemble, frequency_hz, lowest_modes

COUPLED_ENERGY = 1e-3
"""Share of kinetic energy in truss and bar above which a mode is flexural or torsional, not blanket.

The blanket modes the paper decouples carry 1e-15 (even n, exactly decoupled) to about 2e-4
(odd-n antisymmetric shapes that load the bar in torsion) in the SSF array; its flexural and
torsional modes carry 1e-2 and more."""

REFINEMENTS = 3
"""Meshes of a convergence study (the coarsest and two uniform halvings)."""

DEFAULT_MESH = MeshSpec(12, 8, 12)
"""Coarsest mesh of the default study (NX, NY, NE); the study refines it twice."""

DEGENERATE_RTOL = 1e-10
"""omega^2 of a symmetric and an antisymmetric mode that agree to this (relative) are one degenerate pair."""

MAX_AXIAL_ORDER = 24
MAX_TRANSVERSE_ORDER = 24


@dataclass(frozen=True)
class BlockSolution:
    """Eigenpairs of one symmetry block on one mesh."""

    symmetric: bool
    omega_squared: np.ndarray
    full_vectors: np.ndarray  # columns: full DOF vectors (before constraints), M-normalised


@dataclass(frozen=True)
class MeshSolution:
    """The lowest modes of both symmetry blocks on one mesh."""

    structure: Structure
    mesh: MeshSpec
    assembly: Assembly = field(repr=False)
    blocks: tuple[BlockSolution, BlockSolution] = field(repr=False)

    @property
    def dof(self) -> int:
        return self.assembly.dof

    @cached_property
    def ordered(self) -> list[tuple[int, int]]:
        """(block, index within block) of every computed mode, by increasing frequency.

        Modes of the two blocks whose omega^2 agree to DEGENERATE_RTOL are one degenerate pair
        (the two blanket halves moving alone, in phase or in anti-phase): the symmetric one comes
        first, instead of whichever rounding made lower.
        """
        pairs = [(b, i) for b, block in enumerate(self.blocks) for i in range(block.omega_squared.size)]
        pairs.sort(key=lambda pair: (self.blocks[pair[0]].omega_squared[pair[1]], pair[0]))
        values = [float(self.blocks[b].omega_squared[i]) for b, i in pairs]
        for position in range(1, len(pairs)):
            degenerate = values[position] - values[position - 1] <= DEGENERATE_RTOL * abs(values[position])
            if degenerate and pairs[position][0] < pairs[position - 1][0]:
                pairs[position - 1], pairs[position] = pairs[position], pairs[position - 1]
                values[position - 1], values[position] = values[position], values[position - 1]
        return pairs

    def vector(self, block: int, index: int) -> np.ndarray:
        return self.blocks[block].full_vectors[:, index]

    def energy_split(self, block: int, index: int) -> dict[str, float]:
        """Kinetic-energy fractions of one mode in the blankets, the truss and the bar."""
        assembly, vector = self.assembly, self.vector(block, index)
        n_blanket = assembly.sizes[0]
        mass = assembly.mass
        blanket_part = vector[: 2 * n_blanket]
        blanket = float(blanket_part @ (mass[: 2 * n_blanket, : 2 * n_blanket] @ blanket_part))
        bar = (
            self.structure.bar_mass * vector[assembly.tip_bending] ** 2
            + self.structure.bar_inertia * vector[assembly.tip_torsion] ** 2
        )
        total = float(vector @ (mass @ vector))
        truss = total - blanket - bar
        return {"blankets": blanket / total, "truss": max(truss, 0.0) / total, "bar": bar / total}

    @cached_property
    def _projection(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M-weighted sin(m pi x/L) cos(n pi (y - a)/b) on the y > 0 blanket: (weighted, norms, (m, n) table)."""
        assembly, structure = self.assembly, self.structure
        x, y = assembly.blanket_points
        m = np.arange(1, min(MAX_AXIAL_ORDER, 2 * self.mesh.axial) + 1)
        n = np.arange(0, min(MAX_TRANSVERSE_ORDER, 2 * self.mesh.transverse) + 1)
        along = np.sin(np.outer(m, x) * math.pi / structure.length)
        across = np.cos(np.outer(n, y - structure.separation) * math.pi / structure.width)
        functions = (along[:, None, :] * across[None, :, :]).reshape(-1, x.size)
        weighted = np.asarray(assembly.blanket_mass @ functions.T)
        norms = np.einsum("kd,dk->k", functions, weighted)
        table = np.stack(np.meshgrid(m, n, indexing="ij"), axis=-1).reshape(-1, 2)
        return weighted, norms, table

    def dominant_mn(self, block: int, index: int) -> tuple[int, int]:
        """(m, n) of sin(m pi x/L) cos(n pi (y - a)/b) carrying most of the y > 0 blanket's energy."""
        weighted, norms, table = self._projection
        vector = self.vector(block, index)[: self.assembly.sizes[0]]
        share = (vector @ weighted) ** 2 / norms
        m, n = table[int(np.argmax(share))]
        return int(m), int(n)


def solve_mesh(structure: Structure, mesh: MeshSpec, count: int) -> MeshSolution:
    """The ``count`` lowest modes of each symmetry block of the array on ``mesh``."""
    count = validation.integer(count, "count", 1, 2000)
    assembly = assemble(structure, mesh)
    blocks = []
    for symmetric, basis in ((True, assembly.symmetric), (False, assembly.antisymmetric)):
        transform = (assembly.constraint @ basis).tocsr()
        stiffness = (transform.T @ assembly.stiffness @ transform).tocsr()
        mass = (transform.T @ assembly.mass @ transform).tocsr()
        omega_squared, vectors = lowest_modes(stiffness, mass, count)
        blocks.append(BlockSolution(symmetric, omega_squared, transform @ vectors))
    return MeshSolution(structure, mesh, assembly, (blocks[0], blocks[1]))


THEORETICAL_ORDER = {"quadratic": 4.0, "linear": 2.0}
"""Convergence order of the eigenvalues in h for each membrane element (Q2 membrane, cubic Hermite
beam and P2 torsion all converge as h^4; linear triangles as h^2)."""


def richardson(coarse, middle, fine, theoretical_order: float = 4.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Observed order, extrapolated value and error estimate of ``fine`` from three halvings.

    The extrapolation uses the observed order p, but never more than ``theoretical_order`` (an
    observed order above it comes from cancelling error terms and would understate the error).
    Where the differences do not decrease monotonically (or are at rounding level) the order is
    NaN and the error estimate is the conservative |middle - fine|.
    """
    coarse, middle, fine = (np.asarray(v, dtype=float) for v in (coarse, middle, fine))
    first, second = coarse - middle, middle - fine
    with np.errstate(divide="ignore", invalid="ignore"):
        order = np.log2(first / second)
    usable = (first > 0) & (second > 0) & np.isfinite(order) & (order >= 0.5) & (order <= 12.0)
    usable &= np.abs(second) > 1e-13 * np.abs(fine)
    used = np.minimum(np.where(usable, order, 1.0), theoretical_order)
    correction = np.where(usable, second / (2.0**used - 1.0), np.abs(second))
    # The estimate is never below the last change over 2^p - 1 nor below a rounding floor.
    error = np.maximum(np.abs(correction), 1e-12 * np.abs(fine))
    extrapolated = np.where(usable, fine - correction, fine)
    return np.where(usable, order, np.nan), extrapolated, error


@dataclass(frozen=True)
class FEMode:
    """One FE mode of the finest mesh, classified, with its discretisation error."""

    index: int
    frequency_hz: float
    extrapolated_hz: float
    discretisation_error_hz: float
    convergence_order: float
    family: str
    symmetric: bool
    energy: dict[str, float]
    dominant_mn: tuple[int, int]
    block: int
    block_index: int

    @property
    def truss_bar_energy_fraction(self) -> float:
        return self.energy["truss"] + self.energy["bar"]

    def to_dict(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "frequency_hz": self.frequency_hz,
            "family": self.family,
            "truss_bar_energy_fraction": self.truss_bar_energy_fraction,
            "symmetric": self.symmetric,
            "dominant_mn": list(self.dominant_mn),
            "discretisation_error_hz": self.discretisation_error_hz,
            "extrapolated_hz": self.extrapolated_hz,
            "convergence_order": self.convergence_order,
            "energy_fractions": dict(self.energy),
        }


def _family(symmetric: bool, coupled: float) -> str:
    if coupled <= COUPLED_ENERGY:
        return "blanket"
    return "flexural" if symmetric else "torsional"


@dataclass(frozen=True)
class ConvergenceStudy:
    """Modes of the array on three nested meshes and their Richardson error estimates.

    Attributes
    ----------
    solutions : tuple of MeshSolution
        Coarsest to finest.
    count : int
        Modes reported (the lowest of both blocks together, on the finest mesh).
    """

    solutions: tuple[MeshSolution, ...]
    count: int

    @property
    def finest(self) -> MeshSolution:
        return self.solutions[-1]

    @cached_property
    def modes(self) -> tuple[FEMode, ...]:
        """The lowest ``count`` modes of the finest mesh, classified, with their errors."""
        return self.all_modes[: self.count]

    @cached_property
    def all_modes(self) -> tuple[FEMode, ...]:
        """Every mode computed on the finest mesh (the lowest ``count`` of each symmetry block)."""
        estimates = []
        for block in range(2):
            sequences = [frequency_hz(solution.blocks[block].omega_squared) for solution in self.solutions]
            coarse, middle, fine = sequences[-3:]
            order = THEORETICAL_ORDER[self.finest.mesh.element]
            estimates.append(richardson(coarse, middle, fine, theoretical_order=order))
        finest, out = self.finest, []
        for index, (block, position) in enumerate(finest.ordered, start=1):
            order, extrapolated, error = (values[position] for values in estimates[block])
            energy = finest.energy_split(block, position)
            symmetric = finest.blocks[block].symmetric
            out.append(
                FEMode(
                    index=index,
                    frequency_hz=float(frequency_hz(finest.blocks[block].omega_squared[position])),
                    extrapolated_hz=float(extrapolated),
                    discretisation_error_hz=float(error),
                    convergence_order=float(order),
                    family=_family(symmetric, energy["truss"] + energy["bar"]),
                    symmetric=symmetric,
                    energy=energy,
                    dominant_mn=finest.dominant_mn(block, position),
                    block=block,
                    block_index=position,
                )
            )
        return tuple(out)

    def table(self) -> list[dict[str, Any]]:
        """Per mesh: its element counts, DOFs and the frequency of every reported mode [Hz]."""
        rows = []
        for solution in self.solutions:
            frequencies = [
                float(frequency_hz(solution.blocks[mode.block].omega_squared[mode.block_index])) for mode in self.modes
            ]
            rows.append({**solution.mesh.to_dict(), "dof": solution.dof, "frequencies_hz": frequencies})
        return rows


def convergence_study(
    structure: Structure, *, count: int, mesh: MeshSpec = DEFAULT_MESH, meshes: int = REFINEMENTS
) -> ConvergenceStudy:
    """The lowest ``count`` modes on ``mesh`` and ``meshes - 1`` uniform halvings of it (at least three)."""
    meshes = validation.integer(meshes, "meshes", 3, 6)
    # With F_y = 0 the transverse factor of K and M is the same matrix, so the y-linear twist and
    # the uniform bending shape are exact on any NY: keep NY (refining it only multiplies the
    # degenerate string modes at f_m0 and breaks the index matching across meshes).
    across = structure.tension_y > 0.0
    with threadpool_limits(limits=1):
        solutions = tuple(
            solve_mesh(structure, mesh.refined(level, transverse=across), count) for level in range(meshes)
        )
    return ConvergenceStudy(solutions, count)


def fe_modes(array: SolarArray, *, count: int = 10, mesh: MeshSpec = DEFAULT_MESH, diagnostic: str = "none"):
    """The classified FE modes of ``array`` with their discretisation errors (see :func:`convergence_study`)."""
    return convergence_study(Structure.of_array(array, diagnostic), count=count, mesh=mesh).modes
