"""The finite-element model of the whole array: truss beam, two membranes, rigid spreader bar.

The model is a conforming Rayleigh-Ritz discretisation, assembled with scikit-fem, of the energy
functionals whose Euler-Lagrange equations are Eqs. (5), (7), (8), (9a) and (10a) with the
conditions of Eqs. (11)-(12), out-of-plane motion only:

* truss (equivalent beam on 0 <= x <= L, clamped at x = 0, moment-free at the tip):
  U = 1/2 int (EI w''^2 - P w'^2 + GJ theta'^2) dx, T = 1/2 int (m_x w^2 + I_x theta^2) dx,
  cubic Hermite elements for w and quadratic Lagrange elements for theta;
* blankets (a <= |y| <= a + b): U = 1/2 int (F_x w_x^2 + F_y w_y^2) dA, T = 1/2 int sigma_sb w^2 dA,
  biquadratic (Q2) Lagrange quadrilaterals with consistent mass, or linear triangles on
  right-angled cells with row-sum lumped mass (``element="linear"``: a network of springs
  F_x dy/dx and F_y dx/dy between neighbouring nodes and point masses, the discretisation the
  CalculiX deck reproduces exactly); w = 0 on x = 0, the long
  edges free (their natural condition F_y w_y = 0 replaces the paper's Eq. 13);
* spreader bar (rigid): w(L, y) = w(L) + y theta(L) on both blankets' tip edges, with its mass
  M_s on w(L) and its inertia I_s on theta(L).

The array is symmetric about y = 0, so the problem splits exactly into a symmetric block (bending
and blanket shapes even in y) and an antisymmetric one (torsion and odd shapes); each is solved
by a shift-invert sparse eigensolver. :func:`assemble` returns the whole structure's matrices and
the two symmetry bases, so the split can be checked against the unsplit problem.

Nothing here evaluates the analytic model (:mod:`thermovib.structure`): the matrices come from the
energy functionals alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg
import skfem
from skfem.helpers import dot, grad

from thermovib import validation
from thermovib.config import SolarArray
from thermovib.errors import ConvergenceError, InputError

ELEMENTS = ("quadratic", "linear")
"""Membrane elements: biquadratic quadrilaterals (default) or linear triangles on right-angled cells."""

DIAGNOSTICS = ("none", "fy0", "p-equilibrium")
"""Idealisations the FE can switch: none; F_y = 0 (what Eq. 13 lets the torsional modes ignore);
P = 2 b F_x (Eq. 9a's equilibrium instead of the stated P)."""


@dataclass(frozen=True)
class Structure:
    """The data of the FE model [SI units], taken from a :class:`SolarArray` (possibly altered).

    Attributes mirror the case fields: length L [m], axial_load P [N], mass_per_length m_x [kg/m],
    torsional_inertia I_x [kg m], flexural_stiffness EI [N m^2], torsional_stiffness GJ [N m^2],
    separation a [m], width b [m], tension_x F_x [N/m], tension_y F_y [N/m] (may be 0 here),
    mass_per_area sigma_sb [kg/m^2], bar_mass M_s [kg], bar_inertia I_s [kg m^2].
    """

    length: float
    axial_load: float
    mass_per_length: float
    torsional_inertia: float
    flexural_stiffness: float
    torsional_stiffness: float
    separation: float
    width: float
    tension_x: float
    tension_y: float
    mass_per_area: float
    bar_mass: float
    bar_inertia: float
    diagnostic: str = "none"

    @classmethod
    def of_array(cls, array: SolarArray, diagnostic: str = "none") -> Structure:
        """The array's structure, with one idealisation of :data:`DIAGNOSTICS` switched."""
        validation.choice(diagnostic, "diagnostic", DIAGNOSTICS)
        truss, blanket, bar = array.truss, array.blanket, array.spreader_bar
        return cls(
            length=truss.length,
            axial_load=blanket.total_tension if diagnostic == "p-equilibrium" else truss.axial_load,
            mass_per_length=truss.mass_per_length,
            torsional_inertia=truss.torsional_inertia_per_length,
            flexural_stiffness=truss.flexural_stiffness,
            torsional_stiffness=truss.torsional_stiffness,
            separation=blanket.separation,
            width=blanket.width,
            tension_x=blanket.tension_x,
            tension_y=0.0 if diagnostic == "fy0" else blanket.tension_y,
            mass_per_area=blanket.mass_per_area,
            bar_mass=bar.mass,
            bar_inertia=bar.inertia,
            diagnostic=diagnostic,
        )


@dataclass(frozen=True)
class MeshSpec:
    """Elements of one mesh: along each blanket (x), across it (y), along the truss.

    Attributes
    ----------
    axial : int
        Blanket elements along x (NX).
    transverse : int
        Blanket elements across each blanket (NY).
    beam : int
        Truss elements (NE), used for both bending and torsion.
    element : {"quadratic", "linear"}
        Membrane element (see :data:`ELEMENTS`).
    """

    axial: int
    transverse: int
    beam: int
    element: str = "quadratic"

    def __post_init__(self) -> None:
        for name in ("axial", "transverse", "beam"):
            object.__setattr__(self, name, validation.integer(getattr(self, name), f"mesh.{name}", 1, 4096))
        if self.element not in ELEMENTS:
            raise InputError(
                f"mesh.element = {self.element!r}: must be one of {', '.join(ELEMENTS)}",
                field="mesh.element",
                value=self.element,
            )

    def refined(self, level: int, *, transverse: bool = True) -> MeshSpec:
        """The mesh with every element count (but NY if ``transverse`` is false) multiplied by 2**level.

        Examples
        --------
        >>> MeshSpec(12, 8, 12).refined(2).to_dict()
        {'nx': 48, 'ny': 32, 'ne': 48, 'element': 'quadratic'}
        """
        factor = 2**level
        across = self.transverse * factor if transverse else self.transverse
        return MeshSpec(self.axial * factor, across, self.beam * factor, self.element)

    def to_dict(self) -> dict[str, Any]:
        return {"nx": self.axial, "ny": self.transverse, "ne": self.beam, "element": self.element}


@dataclass(frozen=True)
class Assembly:
    """The whole structure's matrices and the maps between its degrees of freedom.

    Attributes
    ----------
    stiffness, mass : scipy.sparse matrix
        K and M of every DOF of the model before constraints: [blanket y > 0, blanket y < 0,
        truss bending (w, w'), truss torsion], with the bar's M_s and I_s on w(L) and theta(L).
    constraint : scipy.sparse matrix
        T: the full DOF vector is T q for the free DOFs q (root fixed, blanket tips on the bar).
    symmetric, antisymmetric : scipy.sparse matrix
        Bases of the even and odd subspaces of q: q = S r_s + A r_a.
    blanket_points : numpy.ndarray
        (2, n) coordinates (x, y) of the y > 0 blanket's DOFs [m]; the y < 0 blanket's are (x, -y).
    blanket_mass : scipy.sparse matrix
        Mass matrix of one blanket divided by sigma_sb (for projections) [m^2].
    tip_bending, tip_torsion : int
        Indices of w(L) and theta(L) in the full DOF vector.
    sizes : tuple of int
        DOFs of one blanket, of bending and of torsion.
    bending_values, torsion_values : tuple of numpy.ndarray
        (x [m], index in the full DOF vector) of the nodal values w(x) and theta(x), by x.
    """

    stiffness: Any
    mass: Any
    constraint: Any
    symmetric: Any
    antisymmetric: Any
    blanket_points: np.ndarray
    blanket_mass: Any
    tip_bending: int
    tip_torsion: int
    sizes: tuple[int, int, int]
    bending_values: tuple[np.ndarray, np.ndarray]
    torsion_values: tuple[np.ndarray, np.ndarray]

    @property
    def dof(self) -> int:
        """Free degrees of freedom of the whole structure (after the constraints)."""
        return int(self.constraint.shape[1])


def _blanket_basis(structure: Structure, mesh: MeshSpec) -> skfem.CellBasis:
    x = np.linspace(0.0, structure.length, mesh.axial + 1)
    y = np.linspace(structure.separation, structure.separation + structure.width, mesh.transverse + 1)
    if mesh.element == "quadratic":
        return skfem.Basis(skfem.MeshQuad.init_tensor(x, y), skfem.ElementQuad2(), intorder=4)
    return skfem.Basis(skfem.MeshTri.init_tensor(x, y), skfem.ElementTriP1(), intorder=2)


def _membrane(structure: Structure, basis: skfem.CellBasis):
    """K, M of one blanket: int (F_x w_x v_x + F_y w_y v_y) dA and int w v dA (Eq. 8's energies)."""

    @skfem.BilinearForm
    def stiffness(u, v, _):
        return structure.tension_x * grad(u)[0] * grad(v)[0] + structure.tension_y * grad(u)[1] * grad(v)[1]

    @skfem.BilinearForm
    def area(u, v, _):
        return u * v

    return stiffness.assemble(basis), area.assemble(basis)


def _bending(structure: Structure, basis: skfem.CellBasis):
    """K, M of the truss in bending: int (EI w'' v'' - P w' v') dx, int m_x w v dx (Eq. 5)."""

    @skfem.BilinearForm
    def stiffness(u, v, _):
        return structure.flexural_stiffness * u.hess[0, 0] * v.hess[0, 0] - structure.axial_load * dot(grad(u), grad(v))

    @skfem.BilinearForm
    def mass(u, v, _):
        return structure.mass_per_length * u * v

    return stiffness.assemble(basis), mass.assemble(basis)


def _torsion(structure: Structure, basis: skfem.CellBasis):
    """K, M of the truss in torsion: int GJ t' s' dx, int I_x t s dx (Eq. 7)."""

    @skfem.BilinearForm
    def stiffness(u, v, _):
        return structure.torsional_stiffness * dot(grad(u), grad(v))

    @skfem.BilinearForm
    def mass(u, v, _):
        return structure.torsional_inertia * u * v

    return stiffness.assemble(basis), mass.assemble(basis)


def _constraint(structure: Structure, points: np.ndarray, beam: skfem.CellBasis, torsion: skfem.CellBasis):
    """T (full <- free), S and A: root fixed, blanket tips w = w(L) +- y theta(L) (Eq. 12)."""
    length = structure.length
    n_blanket = points.shape[1]
    at_root = np.isclose(points[0], 0.0, atol=1e-9 * length)
    at_tip = np.isclose(points[0], length, atol=1e-9 * length)
    interior = np.flatnonzero(~(at_root | at_tip))
    tip = np.flatnonzero(at_tip)
    bending_root = beam.get_dofs(lambda x: np.isclose(x[0], 0.0)).all()
    bending_free = np.setdiff1d(np.arange(beam.N), bending_root)
    tip_bending_local = int(beam.get_dofs(lambda x: np.isclose(x[0], length)).nodal["u"][0])
    torsion_root = torsion.get_dofs(lambda x: np.isclose(x[0], 0.0)).all()
    torsion_free = np.setdiff1d(np.arange(torsion.N), torsion_root)
    tip_torsion_local = int(torsion.get_dofs(lambda x: np.isclose(x[0], length)).nodal["u"][0])
    offsets = (0, n_blanket, 2 * n_blanket, 2 * n_blanket + beam.N)
    n_full = offsets[3] + torsion.N
    # Free DOFs q = [blanket+ interior, blanket- interior, bending free, torsion free].
    columns = (0, interior.size, 2 * interior.size, 2 * interior.size + bending_free.size)
    n_free = columns[3] + torsion_free.size
    rows, cols, vals = [], [], []

    def put(r, c, v):
        rows.append(np.atleast_1d(r))
        cols.append(np.atleast_1d(c))
        vals.append(np.broadcast_to(np.asarray(v, dtype=float), np.atleast_1d(r).shape))

    identity = np.arange(interior.size)
    put(offsets[0] + interior, columns[0] + identity, 1.0)
    put(offsets[1] + interior, columns[1] + identity, 1.0)
    put(offsets[2] + bending_free, columns[2] + np.arange(bending_free.size), 1.0)
    put(offsets[3] + torsion_free, columns[3] + np.arange(torsion_free.size), 1.0)
    w_tip = columns[2] + int(np.flatnonzero(bending_free == tip_bending_local)[0])
    theta_tip = columns[3] + int(np.flatnonzero(torsion_free == tip_torsion_local)[0])
    for side, offset in ((1.0, offsets[0]), (-1.0, offsets[1])):
        put(offset + tip, np.full(tip.size, w_tip), 1.0)
        put(offset + tip, np.full(tip.size, theta_tip), side * points[1, tip])
    constraint = sparse.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_full, n_free)
    )
    # Symmetric: blanket- = blanket+, torsion 0; antisymmetric: blanket- = -blanket+, bending 0.
    n_i, n_w, n_t = interior.size, bending_free.size, torsion_free.size
    eye_i, eye_w, eye_t = sparse.identity(n_i), sparse.identity(n_w), sparse.identity(n_t)
    symmetric = sparse.bmat([[eye_i, None], [eye_i, None], [None, eye_w], [sparse.csr_matrix((n_t, n_i)), None]])
    antisymmetric = sparse.bmat([[eye_i, None], [-eye_i, None], [sparse.csr_matrix((n_w, n_i)), None], [None, eye_t]])
    tips = (offsets[2] + tip_bending_local, offsets[3] + tip_torsion_local)
    return constraint, symmetric.tocsr(), antisymmetric.tocsr(), tips


def assemble(structure: Structure, mesh: MeshSpec) -> Assembly:
    """The whole array's K, M and constraint maps on ``mesh`` (see the module docstring)."""
    blanket = _blanket_basis(structure, mesh)
    line = skfem.MeshLine(np.linspace(0.0, structure.length, mesh.beam + 1))
    beam = skfem.Basis(line, skfem.ElementLineHermite())
    torsion = skfem.Basis(line, skfem.ElementLineP2())
    k_membrane, area = _membrane(structure, blanket)
    if mesh.element == "linear":  # row-sum lumped mass: what point masses in a deck reproduce exactly
        area = sparse.diags(np.asarray(area.sum(axis=1)).ravel()).tocsr()
    k_bending, m_bending = _bending(structure, beam)
    k_torsion, m_torsion = _torsion(structure, torsion)
    m_membrane = structure.mass_per_area * area
    stiffness = sparse.block_diag([k_membrane, k_membrane, k_bending, k_torsion], format="csr")
    mass = sparse.block_diag([m_membrane, m_membrane, m_bending, m_torsion], format="lil")
    points = blanket.doflocs
    constraint, symmetric, antisymmetric, (tip_w, tip_t) = _constraint(structure, points, beam, torsion)
    mass[tip_w, tip_w] += structure.bar_mass
    mass[tip_t, tip_t] += structure.bar_inertia
    return Assembly(
        stiffness=stiffness,
        mass=mass.tocsr(),
        constraint=constraint,
        symmetric=symmetric,
        antisymmetric=antisymmetric,
        blanket_points=points,
        blanket_mass=area,
        tip_bending=tip_w,
        tip_torsion=tip_t,
        sizes=(blanket.N, beam.N, torsion.N),
        bending_values=_nodal_values(beam, 2 * blanket.N),
        torsion_values=_nodal_values(torsion, 2 * blanket.N + beam.N),
    )


def _nodal_values(basis: skfem.CellBasis, offset: int) -> tuple[np.ndarray, np.ndarray]:
    """(x, full-vector index) of the point-value DOFs of a line basis, by increasing x."""
    indices = np.concatenate([basis.nodal_dofs[0], basis.facet_dofs[0] if basis.facet_dofs.size else []])
    indices = np.concatenate([indices, basis.interior_dofs[0]]) if basis.interior_dofs.size else indices
    indices = indices.astype(int)
    x = basis.doflocs[0, indices]
    order = np.argsort(x)
    return x[order], offset + indices[order]


def lowest_modes(stiffness, mass, count: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``count`` lowest eigenpairs of K v = omega^2 M v by shift-invert Lanczos (shift 0).

    Returns omega^2 [rad^2/s^2] ascending and M-normalised vectors (columns). Raises
    :class:`ConvergenceError` if K has a negative eigenvalue (the truss buckled; counted from the
    symmetric factorisation's pivots), if ARPACK does not converge or if a residual is too large.
    """
    size = stiffness.shape[0]
    if count >= size - 1:
        raise InputError(
            f"count = {count}: the mesh has only {size} DOFs in a symmetry block; refine it or ask for fewer modes",
            field="count",
            value=count,
        )
    stiffness, mass = stiffness.tocsc(), mass.tocsc()
    try:
        # Symmetric mode with diagonal pivots: K = P L D L^T P^T, so the signs of U's diagonal are K's
        # inertia (Sylvester): the count of negative omega^2, however far from the shift they lie.
        factor = sparse_linalg.splu(
            stiffness, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )
    except RuntimeError as error:  # exactly singular: a mechanism or a truss exactly at buckling
        raise ConvergenceError(f"FE stiffness matrix is singular ({error}): the structure has a mechanism") from None
    if not np.array_equal(factor.perm_r, factor.perm_c):
        raise ConvergenceError("FE stiffness factorisation pivoted off the diagonal: cannot count negative eigenvalues")
    negative = int(np.count_nonzero(factor.U.diagonal() < 0))
    if negative:
        raise ConvergenceError(
            f"FE stiffness has {negative} negative eigenvalue(s), omega^2 not positive: the truss buckles under P"
        )
    inverse = sparse_linalg.LinearOperator(stiffness.shape, matvec=factor.solve, dtype=float)
    try:
        # A fixed start vector: ARPACK's own is drawn from a seed that every earlier call advances,
        # so the last digits (and the order of degenerate pairs) depended on what ran before.
        start = np.random.default_rng(size).standard_normal(size)
        values, vectors = sparse_linalg.eigsh(
            stiffness, k=count, M=mass, sigma=0.0, which="LM", OPinv=inverse, v0=start
        )
    except sparse_linalg.ArpackNoConvergence as error:
        raise ConvergenceError(f"FE eigensolver (shift-invert Lanczos) did not converge: {error}") from None
    order = np.argsort(values)
    values, vectors = values[order], vectors[:, order]
    residual = np.linalg.norm(stiffness @ vectors - (mass @ vectors) * values, axis=0)
    scale = np.linalg.norm(stiffness @ vectors, axis=0)
    if not np.all(residual <= 1e-6 * scale):
        raise ConvergenceError(f"FE eigenpair residual {float(np.max(residual / scale)):.3g} is above 1e-6")
    norms = np.sqrt(np.einsum("ij,ij->j", vectors, mass @ vectors))
    return values, vectors / norms


def frequency_hz(omega_squared) -> np.ndarray:
    """f = sqrt(omega^2) / (2 pi) [Hz]."""
    return np.sqrt(np.asarray(omega_squared, dtype=float)) / (2.0 * math.pi)
