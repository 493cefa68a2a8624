"""Guaranteed root isolation for transcendental frequency equations.

The frequency equations (16) and (18) have poles at the blanket string frequencies, and their
roots can lie arbitrarily close together (e.g. a torsional mode next to a blanket pole). A sign
change search on a grid both reports poles as roots and misses close pairs. Instead:

1. An exact *eigenvalue count* J(omega), the number of natural frequencies below omega, is
   computed by the Wittrick-Williams algorithm (Wittrick & Williams, Q. J. Mech. Appl. Math. 24,
   1971, 263-284) in :mod:`thermovib.structure.modes`.
2. Bisection on J isolates every eigenvalue in an interval that holds exactly one.
3. Each is refined with Brent's method on the frequency equation with its denominators cleared
   (an entire function, so no pole can be returned), and the count is checked on both sides of
   the refined root.

If any step cannot be certified, :class:`~thermovib.errors.ConvergenceError` is raised; a partial
list is never returned.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from scipy.optimize import brentq

from thermovib.errors import ConvergenceError

CountFunction = Callable[[float], int]
CharacteristicFunction = Callable[[float], float]


@dataclass(frozen=True)
class Eigenvalue:
    """A certified natural frequency omega [rad/s] and how many modes share it."""

    omega: float
    multiplicity: int = 1


def _isolate(count: CountFunction, lower: float, upper: float, count_lower: int, count_upper: int,
             resolution: float) -> list[tuple[float, float, int, int]]:
    """Split (lower, upper] into intervals holding exactly one eigenvalue (or a cluster below resolution)."""
    done: list[tuple[float, float, int, int]] = []
    stack = [(lower, upper, count_lower, count_upper)]
    while stack:
        low, high, n_low, n_high = stack.pop()
        jump = n_high - n_low
        if jump < 0:
            raise ConvergenceError(
                f"eigenvalue count decreased from {n_low} at {low:.12g} rad/s to {n_high} at {high:.12g} rad/s"
            )
        if jump == 0:
            continue
        if jump == 1 or high - low <= resolution * high:
            done.append((low, high, n_low, n_high))
            continue
        middle = 0.5 * (low + high)
        n_middle = count(middle)
        stack.append((middle, high, n_middle, n_high))
        stack.append((low, middle, n_low, n_middle))
    return sorted(done)


def _refine(count: CountFunction, characteristic: CharacteristicFunction, low: float, high: float,
            n_low: int, n_high: int, xtol: float) -> Eigenvalue:
    jump = n_high - n_low
    if jump > 1:  # a cluster narrower than the resolution: a repeated root
        return Eigenvalue(0.5 * (low + high), jump)
    f_low, f_high = characteristic(low), characteristic(high)
    if f_low == 0.0:
        root = low
    elif f_high == 0.0:
        root = high
    elif f_low * f_high > 0:
        raise ConvergenceError(
            f"frequency equation has no sign change on [{low:.12g}, {high:.12g}] rad/s although the "
            f"eigenvalue count rises by one there; cannot certify the root"
        )
    else:
        root = brentq(characteristic, low, high, xtol=xtol * high, rtol=1e-15, maxiter=200)
    step = max(1e-8 * root, 2 * xtol * high)
    # Probe inside the isolating interval: a neighbouring eigenvalue closer than the step would
    # otherwise be counted too and fail the check for a perfectly isolated root.
    below, above = max(root - step, 0.5 * (low + root)), min(root + step, 0.5 * (root + high))
    if count(below) != n_low or count(above) != n_high:
        raise ConvergenceError(
            f"root {root:.12g} rad/s of the frequency equation is not the eigenvalue counted in "
            f"[{low:.12g}, {high:.12g}] rad/s (count check failed)"
        )
    return Eigenvalue(root, 1)


def eigenvalues_below(count: CountFunction, characteristic: CharacteristicFunction, omega_max: float,
                      *, resolution: float = 1e-12, xtol: float = 1e-14) -> list[Eigenvalue]:
    """Every eigenvalue in (0, omega_max], certified, in increasing order.

    Parameters
    ----------
    count : callable
        J(omega): exact number of eigenvalues strictly below omega [rad/s]; J(0) = 0.
    characteristic : callable
        Frequency equation with cleared denominators; zero exactly at the eigenvalues.
    omega_max : float
        Upper end of the search [rad/s].
    resolution : float, optional
        Relative width below which an interval still holding several eigenvalues is reported as
        one repeated eigenvalue.
    xtol : float, optional
        Relative tolerance of the refined roots.
    """
    n_max = count(omega_max)
    # The equations are degenerate at omega = 0 (sin kL = 0 there), so start just above it.
    floor = omega_max * 1e-9
    if count(floor) != 0:
        raise ConvergenceError(
            f"a natural frequency lies below {floor:.3g} rad/s; the model is at or near instability"
        )
    intervals = _isolate(count, floor, omega_max, 0, n_max, resolution)
    roots = [_refine(count, characteristic, *interval, xtol) for interval in intervals]
    if sum(root.multiplicity for root in roots) != n_max:
        raise ConvergenceError(f"found {sum(r.multiplicity for r in roots)} of the {n_max} eigenvalues below {omega_max:.6g} rad/s")
    return roots


def first_eigenvalues(count: CountFunction, characteristic: CharacteristicFunction, number: int,
                      omega_guess: float, *, omega_limit: float = 1e7) -> list[Eigenvalue]:
    """The lowest ``number`` eigenvalues (repeated ones counted with multiplicity).

    The search interval grows from ``omega_guess`` by doubling until it holds ``number``
    eigenvalues; beyond ``omega_limit`` rad/s a ConvergenceError is raised.
    """
    upper = omega_guess
    while count(upper) < number:
        upper *= 2.0
        if upper > omega_limit:
            raise ConvergenceError(f"fewer than {number} eigenvalues below {omega_limit:.3g} rad/s")
    roots = eigenvalues_below(count, characteristic, upper)
    selected: list[Eigenvalue] = []
    total = 0
    for root in roots:
        if total >= number:
            break
        selected.append(root)
        total += root.multiplicity
    return selected
