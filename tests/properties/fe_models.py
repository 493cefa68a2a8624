"""Independent finite-element models of the array's flexural and torsional vibration.

Written for the tests only: nothing here imports :mod:`thermovib.structure`. The models are
conforming Rayleigh-Ritz discretisations of the same energy functionals that Eqs. (5), (7),
(8), (9a), (10a), (11) and (12) are the Euler-Lagrange equations of:

* flexure: U = 1/2 int (EI w''^2 - P w'^2) dx + 1/2 int T psi'^2 dx,
  K_e = 1/2 int m_x w^2 dx + 1/2 int mu psi^2 dx + 1/2 M_s w(L)^2,
  with T = 2 b F_x (both blankets as one string), mu = 2 b sigma_sb, w(0) = w'(0) = 0,
  psi(0) = 0, psi(L) = w(L); M_y(L) = 0 is natural.
* torsion: U = 1/2 int GJ theta'^2 dx + 1/2 int F_I Lambda'^2 dx,
  K_e = 1/2 int I_x theta^2 dx + 1/2 int I_sb Lambda^2 dx + 1/2 I_s theta(L)^2,
  with F_I = (2/3) F_x [(b+a)^3 - a^3], I_sb = (2/3) sigma_sb [(b+a)^3 - a^3],
  theta(0) = Lambda(0) = 0, Lambda(L) = theta(L).

Beam and strings both use cubic Hermite elements (nodal value and slope) with consistent mass
and exactly integrated geometric stiffness. The trial spaces are conforming, so every
discrete eigenvalue is an upper bound of the exact one of the same index (min-max principle),
and halving the elements gives nested spaces, so the discrete eigenvalues decrease
monotonically under that refinement. The string slope at the tip is its own degree of freedom
(the blanket and the truss meet with different slopes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg


def _hermite_matrices(h: float):
    """Element matrices on a cubic Hermite element of length h, DOFs [u0, u0', u1, u1'].

    Returns int N''N'', int N'N' and int N N (the bending, string/geometric and mass kernels).
    """
    bending = (
        np.array(
            [
                [12, 6 * h, -12, 6 * h],
                [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                [-12, -6 * h, 12, -6 * h],
                [6 * h, 2 * h * h, -6 * h, 4 * h * h],
            ]
        )
        / h**3
    )
    stretching = np.array(
        [
            [36, 3 * h, -36, 3 * h],
            [3 * h, 4 * h * h, -3 * h, -h * h],
            [-36, -3 * h, 36, -3 * h],
            [3 * h, -h * h, -3 * h, 4 * h * h],
        ]
    ) / (30.0 * h)
    mass = (
        np.array(
            [
                [156, 22 * h, 54, -13 * h],
                [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                [54, 13 * h, 156, -22 * h],
                [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
            ]
        )
        * h
        / 420.0
    )
    return bending, stretching, mass


def _line(elements: int, length: float, bending: float, stretching: float, density: float):
    """Assembled (K, M) of a uniform Hermite line, all 2 (elements + 1) DOFs, none constrained."""
    h = length / elements
    kb, ks, me = _hermite_matrices(h)
    element_k = bending * kb + stretching * ks
    element_m = density * me
    size = 2 * (elements + 1)
    stiffness, mass = np.zeros((size, size)), np.zeros((size, size))
    for index in range(elements):
        window = slice(2 * index, 2 * index + 4)
        stiffness[window, window] += element_k
        mass[window, window] += element_m
    return stiffness, mass


def _couple(truss_line, string_line, tip_mass: float):
    """Join a truss line and a string line at the tip value; clamp/fix their base DOFs.

    Truss DOFs kept: all but the base value and base slope (clamped; for a rod, the base slope
    is not a constraint, see ``rod``). String DOFs kept: all but the base value; its tip value
    is the truss tip value.
    """
    (truss_k, truss_m, truss_fixed), (string_k, string_m) = truss_line, string_line
    n_truss, n_string = truss_k.shape[0], string_k.shape[0]
    truss_free = [i for i in range(n_truss) if i not in truss_fixed]
    truss_map = {dof: new for new, dof in enumerate(truss_free)}
    tip = truss_map[n_truss - 2]
    next_index = len(truss_free)
    string_map = {}
    for dof in range(1, n_string):  # string value at x = 0 is fixed
        if dof == n_string - 2:
            string_map[dof] = tip  # psi(L) = w(L), Lambda(L) = theta(L)
        else:
            string_map[dof] = next_index
            next_index += 1
    size = next_index
    stiffness, mass = np.zeros((size, size)), np.zeros((size, size))
    for matrix_in, matrix_out in ((truss_k, stiffness), (truss_m, mass)):
        index = np.array(truss_free)
        matrix_out[np.ix_(range(len(index)), range(len(index)))] += matrix_in[np.ix_(index, index)]
    string_dofs = np.array(sorted(string_map))
    targets = np.array([string_map[d] for d in string_dofs])
    stiffness[np.ix_(targets, targets)] += string_k[np.ix_(string_dofs, string_dofs)]
    mass[np.ix_(targets, targets)] += string_m[np.ix_(string_dofs, string_dofs)]
    mass[tip, tip] += tip_mass
    return stiffness, mass, tip


@dataclass(frozen=True)
class FiniteElementModel:
    """Assembled generalised eigenproblem K x = omega^2 M x of one mode family."""

    stiffness: np.ndarray
    mass: np.ndarray
    tip_dof: int

    def omegas(self) -> np.ndarray:
        """All discrete natural frequencies [rad/s], increasing (negative omega^2 -> nan)."""
        squared = self._squared()
        return np.sqrt(np.where(squared >= 0, squared, np.nan))

    def count_below(self, omega: float) -> int:
        """Number of discrete eigenvalues strictly below omega.

        From the generalised eigenvalues rather than the inertia of K - omega^2 M: with very weak
        blankets (the adversarial tests) the string rows of K - omega^2 M are ~1e-12 of the
        truss rows, below the absolute rounding of a standard symmetric eigensolver.
        """
        return int(np.sum(self._squared() < omega * omega))

    def _squared(self) -> np.ndarray:
        if not hasattr(self, "_cache"):
            object.__setattr__(self, "_cache", scipy.linalg.eigh(self.stiffness, self.mass, eigvals_only=True))
        return self._cache

    def modes(self):
        """(omegas, eigenvectors) with each eigenvector scaled to a unit tip value."""
        squared, vectors = scipy.linalg.eigh(self.stiffness, self.mass)
        return np.sqrt(np.abs(squared)), vectors / vectors[self.tip_dof]


def flexural_model(array, truss_elements: int, string_elements: int) -> FiniteElementModel:
    """FE model of the flexural family (beam with preload, blanket string, spreader-bar mass)."""
    truss, blanket = array.truss, array.blanket
    beam_k, beam_m = _line(
        truss_elements, truss.length, truss.flexural_stiffness, -truss.axial_load, truss.mass_per_length
    )
    string = _line(
        string_elements,
        truss.length,
        0.0,
        2.0 * blanket.width * blanket.tension_x,
        2.0 * blanket.width * blanket.mass_per_area,
    )
    stiffness, mass, tip = _couple((beam_k, beam_m, {0, 1}), string, array.spreader_bar.mass)
    return FiniteElementModel(stiffness, mass, tip)


def torsional_model(array, rod_elements: int, string_elements: int) -> FiniteElementModel:
    """FE model of the torsional family (torsion rod, rotational blanket string, tip inertia)."""
    truss, blanket = array.truss, array.blanket
    span = (blanket.width + blanket.separation) ** 3 - blanket.separation**3
    rod_k, rod_m = _line(rod_elements, truss.length, 0.0, truss.torsional_stiffness, truss.torsional_inertia_per_length)
    string = _line(
        string_elements,
        truss.length,
        0.0,
        2.0 / 3.0 * blanket.tension_x * span,
        2.0 / 3.0 * blanket.mass_per_area * span,
    )
    stiffness, mass, tip = _couple((rod_k, rod_m, {0}), string, array.spreader_bar.inertia)
    return FiniteElementModel(stiffness, mass, tip)


def elements_for(wavenumber_length: float, per_radian: float = 1.5, minimum: int = 6) -> int:
    """Elements so that a wave of phase ``wavenumber_length`` over L gets ``per_radian`` elements per radian."""
    return max(minimum, int(math.ceil(per_radian * wavenumber_length)))


def flexural_mesh(array, omega_max: float, scale: float = 1.0) -> tuple[int, int]:
    """(truss, string) element numbers resolving waves up to omega_max (an FE choice, not the library's)."""
    truss, blanket = array.truss, array.blanket
    # Largest beam wavenumber at omega_max: root of EI r^4 - P r^2 - m omega^2 = 0.
    load, stiffness = truss.axial_load, truss.flexural_stiffness
    beam = math.sqrt(
        (load + math.sqrt(load**2 + 4 * stiffness * truss.mass_per_length * omega_max**2)) / (2 * stiffness)
    )
    string = math.sqrt(blanket.mass_per_area / blanket.tension_x) * omega_max
    return (int(scale * elements_for(beam * truss.length)), int(scale * elements_for(string * truss.length)))


def torsional_mesh(array, omega_max: float, scale: float = 1.0) -> tuple[int, int]:
    """(rod, string) element numbers resolving waves up to omega_max."""
    truss, blanket = array.truss, array.blanket
    rod = math.sqrt(truss.torsional_inertia_per_length / truss.torsional_stiffness) * omega_max
    string = math.sqrt(blanket.mass_per_area / blanket.tension_x) * omega_max
    return (int(scale * elements_for(rod * truss.length)), int(scale * elements_for(string * truss.length)))
