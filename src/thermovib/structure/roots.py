"""Certified roots of transcendental frequency equations, for arrays of designs.

The frequency equations (16) and (18) have poles at the blanket string frequencies, and their
roots can lie arbitrarily close together (a torsional mode next to a blanket pole). A sign
change search on a grid both reports poles as roots and misses close pairs. Instead, for every
design at once:

1. an exact *eigenvalue count* J(omega), the number of natural frequencies below omega, is
   computed by the Wittrick-Williams algorithm (:mod:`thermovib.structure.equations`);
2. bisection on J splits the search range into intervals that hold exactly one eigenvalue
   (intervals narrower than a resolution that still hold several are a repeated eigenvalue);
3. each is refined by a bracketed solver (Chandrupatla's) on the frequency equation with its
   denominators cleared (an entire function, so no pole can be returned), and the count is
   checked on both sides of the refined root, inside the isolating interval.

For the first eigenvalue alone, a family may supply a proven lower bound of its second
eigenvalue (interlacing: :func:`lowest_eigenvalues`); a sign change of the cleared equation
below it then certifies the root without counting, and the other designs take steps 1-3. That
root is found by Newton steps (:func:`checked_newton`, torsion: Eq. 18 and its derivative are
cheap) or secant steps (:func:`checked_secant`, flexure: the derivative of Eq. 16 costs more
than a second value), each root certified by a sign change within the tolerance, with
Chandrupatla's method as the fallback.

Nothing is returned that was not certified: a design for which a step fails gets a status code
(:class:`Status`) and the interval concerned, from which :meth:`Roots.message` words the reason;
:meth:`Roots.raise_failures` turns it into :class:`~thermovib.errors.ConvergenceError` for the
analyses of one array.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from thermovib.errors import ConvergenceError
from thermovib.structure import compiled

CountFunction = Callable[[Any, np.ndarray], np.ndarray]
"""J(p, omega): eigenvalues strictly below omega [rad/s] of every design of bundle p (int array)."""
EquationFunction = Callable[[Any, np.ndarray], np.ndarray]
"""g(p, omega): the frequency equation with cleared denominators, zero exactly at the eigenvalues."""
SlopeFunction = Callable[[Any, np.ndarray], tuple[np.ndarray, np.ndarray]]
"""(g, dg/domega)(p, omega): the cleared frequency equation and its derivative [per rad/s]."""

RESOLUTION = 1e-12
"""Relative width below which an interval still holding several eigenvalues is one repeated eigenvalue."""
XTOL = 1e-14
"""Relative tolerance of the refined roots."""
OMEGA_LIMIT = 1e7
"""Search limit of :func:`lowest_eigenvalues` [rad/s]."""
ITERATIONS = 200
"""Iterations of the bracketed solver before it is declared not converged."""


class Status(enum.IntEnum):
    """Outcome of the root search for one design (0 = certified)."""

    OK = 0
    LIMIT = 1
    NEAR_ZERO = 2
    NOT_MONOTONIC = 3
    NOT_FINITE = 4
    NO_SIGN_CHANGE = 5
    NOT_CONVERGED = 6
    COUNT_CHECK = 7


BoundFunction = Callable[[Any], np.ndarray]
"""B(p): a frequency per design [rad/s] below which at most one eigenvalue lies."""

NEWTON_FIRST_TRIAL = 0.9
"""Where in (0, B) Newton starts, as a fraction of B (the first eigenvalue is at 0.74-0.99 of B over
the benchmark's designs, the torsional one at 0.86-0.97: from 0.9 Newton needs one step fewer
than from :data:`FIRST_TRIAL`, which suits Chandrupatla's bracket better)."""
NEWTON_ITERATIONS = 12
"""Most Newton steps of :func:`checked_newton` before its stragglers are handed back."""
NEWTON_STRAGGLERS = 0.01
"""Fraction of elements :func:`checked_newton` may leave unconverged rather than step them all again."""
SECANT_TRIALS = (0.9, 0.95)
"""The two starting points of :func:`checked_secant` in (0, B), as fractions of B (over the
benchmark's designs the first flexural eigenvalue is at 0.74-0.99 of B; from these the secant
certifies it after 8.3 evaluations of Eq. 16, against 12 for Chandrupatla's bracket and 6
values and derivatives, each 2.2 values, for Newton)."""
SECANT_GROWTH = 4.0
"""Factor by which a secant step may exceed the previous one before :func:`checked_secant` abandons the element."""

FIRST_TRIAL = 0.85
"""Where in (0, B) the first trial of the interlacing path goes, as a fraction of B.

The first eigenvalue lies at 0.73-0.99 of the bound over the design spaces of the benchmark;
starting there instead of at the midpoint saves about two equation evaluations per design.
"""
GAP_MARGIN = 1e-12
"""Relative amount by which a second-eigenvalue bound is lowered to cover its own rounding."""


@dataclass(frozen=True)
class EigenProblem:
    """A family of natural frequencies: its eigenvalue count and cleared frequency equation.

    ``second_bound``, if given, is a proven lower bound of the second eigenvalue (from
    interlacing); it certifies a first eigenvalue found by a sign change below it without any
    eigenvalue count (see :func:`lowest_eigenvalues`). ``equation_slope``, if given, returns the
    equation (the same function as ``equation``, up to rounding) and its derivative in omega;
    that first eigenvalue is then refined by :func:`checked_newton`, and by :func:`chandrupatla`
    where Newton's root cannot be certified. ``secant`` (for a family without ``equation_slope``)
    refines it by :func:`checked_secant` instead, on the equation alone, with the same
    certification and the same fallback. ``compiled_kind`` names the family's kernel in
    :mod:`thermovib.structure.compiled`, which takes that first-eigenvalue path over when numba
    is installed.
    """

    name: str
    count: CountFunction
    equation: EquationFunction
    second_bound: BoundFunction | None = None
    equation_slope: SlopeFunction | None = None
    compiled_kind: int | None = None
    secant: bool = False


@dataclass(frozen=True)
class Roots:
    """Certified natural frequencies of every design.

    Attributes
    ----------
    omega_rad_s : numpy.ndarray
        Shape (size, width): the eigenvalues of each design in increasing order, a repeated one
        once per multiplicity; NaN beyond ``number`` and for failed designs [rad/s].
    multiplicity : numpy.ndarray
        Shape (size, width): how many modes share each eigenvalue (0 where none).
    number : numpy.ndarray
        Eigenvalues found per design (the number asked for, or all below the limit).
    status : numpy.ndarray
        :class:`Status` per design.
    low, high, value : numpy.ndarray
        The interval [rad/s] and the value that a failure is about (NaN where none).
    evaluations : int
        Count evaluations plus equation evaluations, summed over designs (for benchmarks).
    """

    omega_rad_s: np.ndarray
    multiplicity: np.ndarray
    number: np.ndarray
    status: np.ndarray
    low: np.ndarray
    high: np.ndarray
    value: np.ndarray
    evaluations: int = 0

    @property
    def ok(self) -> np.ndarray:
        """Designs whose eigenvalues are all certified."""
        return self.status == Status.OK

    def message(self, index: int) -> str:
        """Why the roots of design ``index`` could not be certified ("" if they were)."""
        status = Status(int(self.status[index]))
        low, high, value = (float(a[index]) for a in (self.low, self.high, self.value))
        texts = {
            Status.OK: "",
            Status.LIMIT: f"fewer than {value:.0f} eigenvalues below {high:.3g} rad/s",
            Status.NEAR_ZERO: f"a natural frequency lies below {high:.3g} rad/s; the model is at or near instability",
            Status.NOT_MONOTONIC: (f"eigenvalue count is not monotonic in omega on [{low:.12g}, {high:.12g}] rad/s"),
            Status.NOT_FINITE: (
                f"frequency equation is not finite on [{low:.12g}, {high:.12g}] rad/s (overflow); "
                "cannot certify the root"
            ),
            Status.NO_SIGN_CHANGE: (
                f"frequency equation has no sign change on [{low:.12g}, {high:.12g}] rad/s "
                "although the eigenvalue count rises by one there; cannot certify the root"
            ),
            Status.NOT_CONVERGED: (
                f"bracketed root solver did not converge on [{low:.12g}, {high:.12g}] rad/s in {ITERATIONS} iterations"
            ),
            Status.COUNT_CHECK: (
                f"root {value:.12g} rad/s of the frequency equation is not the eigenvalue counted "
                f"in [{low:.12g}, {high:.12g}] rad/s (count check failed)"
            ),
        }
        return texts[status]

    def raise_failures(self, family: str) -> None:
        """ConvergenceError naming the first failed design, if any failed."""
        failed = np.flatnonzero(~self.ok)
        if failed.size:
            where = f" of design {failed[0]} ({failed.size} failed)" if self.status.size > 1 else ""
            raise ConvergenceError(f"{family} frequencies{where}: {self.message(int(failed[0]))}")


class _Failures:
    """Per-design first failure: status and the numbers its message quotes."""

    def __init__(self, size: int) -> None:
        self.status = np.zeros(size, dtype=np.int8)
        self.low = np.full(size, np.nan)
        self.high = np.full(size, np.nan)
        self.value = np.full(size, np.nan)

    def mark(
        self, designs: np.ndarray, status: Status, low: Any = np.nan, high: Any = np.nan, value: Any = np.nan
    ) -> None:
        designs = np.asarray(designs, dtype=np.int64)
        if designs.size == 0:
            return
        low, high, value = (np.broadcast_to(np.asarray(a, dtype=float), designs.shape) for a in (low, high, value))
        fresh = self.status[designs] == Status.OK
        designs, low, high, value = designs[fresh], low[fresh], high[fresh], value[fresh]
        # One design may appear several times (several intervals): keep its first entry.
        designs, first = np.unique(designs, return_index=True)
        self.status[designs] = status
        self.low[designs], self.high[designs], self.value[designs] = low[first], high[first], value[first]


def lowest_eigenvalues(
    problem: EigenProblem, p: Any, number: int, upper_guess: np.ndarray, *, omega_limit: float = OMEGA_LIMIT
) -> Roots:
    """The lowest ``number`` eigenvalues of every design (repeated ones counted with multiplicity).

    Parameters
    ----------
    problem : EigenProblem
    p : parameter bundle
        The designs.
    number : int
        Eigenvalues wanted per design (>= 1).
    upper_guess : numpy.ndarray
        A frequency per design at which to start looking [rad/s] (ideally an upper bound of the
        first eigenvalue); the search interval doubles from it until it holds ``number``.
    omega_limit : float, optional
        The doubling stops here [rad/s]; designs with fewer eigenvalues below it fail (LIMIT).
    """
    if number == 1 and problem.second_bound is not None:
        return _first_below_second_bound(problem, p, upper_guess, omega_limit)
    size = np.size(upper_guess)
    failures = _Failures(size)
    upper = np.asarray(upper_guess, dtype=float).copy()
    count_upper = np.asarray(problem.count(p, upper), dtype=np.int64)
    evaluations = size
    pending = np.flatnonzero(count_upper < number)
    while pending.size:
        upper[pending] *= 2.0
        over = upper[pending] > omega_limit
        failures.mark(pending[over], Status.LIMIT, high=omega_limit, value=number)
        pending = pending[~over]
        if pending.size:
            count_upper[pending] = problem.count(p.take(pending), upper[pending])
            evaluations += pending.size
        pending = pending[count_upper[pending] < number]
    wanted = np.full(size, number, dtype=np.int64)
    return _certify(problem, p, upper, count_upper, wanted, failures, evaluations)


def _first_below_second_bound(problem: EigenProblem, p: Any, upper_guess: np.ndarray, omega_limit: float) -> Roots:
    """The first eigenvalue, certified by interlacing where possible and by counting elsewhere.

    With B a lower bound of the second eigenvalue, (0, B) holds at most one eigenvalue, and
    the cleared equation is zero in (0, omega_max) exactly at the eigenvalues; so a sign change
    of the equation between B 1e-9 and B (1 - GAP_MARGIN) proves that the first eigenvalue is
    there and alone, and the bracketed solver refines it. Two equation evaluations replace the
    four eigenvalue counts of the general path. Designs without such a sign change (the first
    eigenvalue at or above the bound, or below B 1e-9) take the general path.
    """
    assert problem.second_bound is not None
    high = np.asarray(problem.second_bound(p), dtype=float) * (1.0 - GAP_MARGIN)
    if compiled.ENABLED and problem.compiled_kind is not None and high.size >= compiled.MIN_DESIGNS:
        omega, evaluations = compiled.first_roots(
            problem.compiled_kind,
            p,
            high,
            first=FIRST_TRIAL,
            newton_first=NEWTON_FIRST_TRIAL,
            xtol=XTOL,
            iterations=ITERATIONS,
            newton_iterations=NEWTON_ITERATIONS,
            secant_trials=SECANT_TRIALS,
            secant_growth=SECANT_GROWTH,
        )
    else:
        omega, evaluations = _first_by_sign_change(problem, p, high)
    return _rest_by_counting(problem, p, upper_guess, omega_limit, omega, evaluations)


def _first_by_sign_change(problem: EigenProblem, p: Any, high: np.ndarray) -> tuple[np.ndarray, int]:
    """The root of every design with a sign change of the equation on (B 1e-9, B), refined; NaN for the others.

    With ``equation_slope``, Newton runs first on every design (with ``secant``, the secant
    method): a root it certifies by a sign change inside (B 1e-9, B) is the only eigenvalue
    below B, so those designs need no bracket evaluations; the others are refined by
    Chandrupatla, on the sign change the secant's iterates found where they found one, else on
    (B 1e-9, B).
    """
    size = high.size
    low = high * 1e-9
    omega = np.full(size, np.nan)
    evaluations = 0
    if problem.equation_slope is not None:
        omega, evaluations = checked_newton(
            problem.equation_slope, p, low, high, XTOL * high, first=NEWTON_FIRST_TRIAL, rtol=XTOL
        )
    elif problem.secant:
        omega, evaluations, (lower, upper, f_lower, f_upper) = checked_secant(
            problem.equation, p, low, high, XTOL * high, rtol=XTOL
        )
        # Designs the secant did not certify but framed by a sign change: Chandrupatla on that bracket.
        framed = np.flatnonzero(np.isnan(omega) & np.isfinite(lower))
        if framed.size:
            omega[framed], added = chandrupatla(
                problem.equation,
                p.take(framed),
                lower[framed],
                upper[framed],
                f_lower[framed],
                f_upper[framed],
                XTOL * high[framed],
                rtol=XTOL,
            )
            evaluations += added
    rest = np.flatnonzero(np.isnan(omega))
    if not rest.size:
        return omega, evaluations
    sub = p if rest.size == size else p.take(rest)
    with np.errstate(invalid="ignore", over="ignore"):
        f_low, f_high = problem.equation(sub, low[rest]), problem.equation(sub, high[rest])
    evaluations += 2 * rest.size
    bracketed = np.flatnonzero(np.isfinite(f_low) & np.isfinite(f_high) & (f_low * f_high < 0) & (high[rest] > 0))
    if bracketed.size:
        where = rest[bracketed]
        found, added = chandrupatla(
            problem.equation,
            sub if bracketed.size == rest.size else sub.take(bracketed),
            low[where],
            high[where],
            f_low[bracketed],
            f_high[bracketed],
            XTOL * high[where],
            first=FIRST_TRIAL,
            rtol=XTOL,
        )
        omega[where] = found
        evaluations += added
    return omega, evaluations


def _rest_by_counting(
    problem: EigenProblem, p: Any, upper_guess: np.ndarray, omega_limit: float, omega: np.ndarray, evaluations: int
) -> Roots:
    """Roots for the designs the interlacing path left NaN, by the general path (eigenvalue counts)."""
    size = omega.size
    rest = np.flatnonzero(np.isnan(omega))
    multiplicity = np.ones((size, 1), dtype=np.int64)
    status = np.zeros(size, dtype=np.int8)
    low_out, high_out, value = np.full(size, np.nan), np.full(size, np.nan), np.full(size, np.nan)
    if rest.size:
        general = lowest_eigenvalues(
            replace(problem, second_bound=None),
            p.take(rest),
            1,
            np.asarray(upper_guess, dtype=float)[rest],
            omega_limit=omega_limit,
        )
        omega[rest] = general.omega_rad_s[:, 0]
        multiplicity[rest] = general.multiplicity
        status[rest] = general.status
        low_out[rest], high_out[rest], value[rest] = general.low, general.high, general.value
        evaluations += general.evaluations
    number = np.where(status == Status.OK, 1, 0)
    return Roots(omega[:, None], multiplicity, number, status, low_out, high_out, value, evaluations)


def eigenvalues_below(problem: EigenProblem, p: Any, omega_max: np.ndarray) -> Roots:
    """Every eigenvalue strictly below ``omega_max`` [rad/s] of every design, certified, in increasing order."""
    upper = np.asarray(omega_max, dtype=float).copy()
    count_upper = np.asarray(problem.count(p, upper), dtype=np.int64)
    return _certify(problem, p, upper, count_upper, count_upper.copy(), _Failures(upper.size), upper.size)


def _certify(
    problem: EigenProblem,
    p: Any,
    upper: np.ndarray,
    count_upper: np.ndarray,
    wanted: np.ndarray,
    failures: _Failures,
    evaluations: int,
) -> Roots:
    size = upper.size
    # The equations are degenerate at omega = 0 (sin kL = 0 there), so start just above it.
    floor = upper * 1e-9
    candidates = np.flatnonzero(failures.status == Status.OK)
    if candidates.size:
        low_count = problem.count(p.take(candidates), floor[candidates])
        evaluations += candidates.size
        failures.mark(candidates[low_count != 0], Status.NEAR_ZERO, high=floor[candidates[low_count != 0]])
    active = np.flatnonzero((failures.status == Status.OK) & (wanted > 0))
    design, low, high, n_low, n_high, added = _isolate(
        problem,
        p,
        active,
        floor[active],
        upper[active],
        np.zeros(active.size, dtype=np.int64),
        count_upper[active],
        wanted[active],
        failures,
    )
    evaluations += added
    omega = np.full(design.size, np.nan)
    cluster = n_high - n_low > 1
    omega[cluster] = 0.5 * (low[cluster] + high[cluster])
    single = np.flatnonzero(~cluster)
    refined, added = _refine(
        problem, p, design[single], low[single], high[single], n_low[single], n_high[single], failures
    )
    evaluations += added
    omega[single] = refined

    width = int(max(wanted.max(initial=0), 1))
    result = np.full((size, width), np.nan)
    multiplicity = np.zeros((size, width), dtype=np.int64)
    for slot in range(int((n_high - n_low).max(initial=1))):
        # Interval (n_low, n_high] fills slots n_low .. n_high - 1 of its design.
        inside = (n_low + slot < n_high) & (n_low + slot < wanted[design])
        result[design[inside], n_low[inside] + slot] = omega[inside]
        multiplicity[design[inside], n_low[inside] + slot] = (n_high - n_low)[inside]
    failed = failures.status != Status.OK
    result[failed] = np.nan
    multiplicity[failed] = 0
    number = np.where(failed, 0, wanted)
    return Roots(
        result, multiplicity, number, failures.status, failures.low, failures.high, failures.value, evaluations
    )


def _isolate(
    problem: EigenProblem,
    p: Any,
    design: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    n_low: np.ndarray,
    n_high: np.ndarray,
    wanted: np.ndarray,
    failures: _Failures,
):
    """Split every interval (low, high] until each holds one eigenvalue (or a cluster below the resolution).

    Intervals whose eigenvalues all lie beyond a design's ``wanted`` are dropped. Returns the
    isolating intervals sorted by design and frequency, and the number of count evaluations.
    """
    done: list[tuple[np.ndarray, ...]] = []
    evaluations = 0
    if design.size and np.all(n_high - n_low == 1) and np.all(n_low < wanted):
        return design, low, high, n_low, n_high, evaluations  # already isolated (one interval per design)
    while design.size:
        jump = n_high - n_low
        needed = (jump > 0) & (n_low < wanted)
        design, low, high, n_low, n_high, wanted, jump = (
            a[needed] for a in (design, low, high, n_low, n_high, wanted, jump)
        )
        finished = (jump == 1) | (high - low <= RESOLUTION * high)
        if finished.any():
            done.append(tuple(a[finished] for a in (design, low, high, n_low, n_high)))
        keep = ~finished
        design, low, high, n_low, n_high, wanted = (a[keep] for a in (design, low, high, n_low, n_high, wanted))
        if not design.size:
            break
        middle = 0.5 * (low + high)
        n_middle = np.asarray(problem.count(p.take(design), middle), dtype=np.int64)
        evaluations += design.size
        broken = (n_middle < n_low) | (n_middle > n_high)
        if broken.any():
            failures.mark(design[broken], Status.NOT_MONOTONIC, low[broken], high[broken])
        good = ~broken & (failures.status[design] == Status.OK)
        design, low, high, middle, n_low, n_high, n_middle, wanted = (
            a[good] for a in (design, low, high, middle, n_low, n_high, n_middle, wanted)
        )
        design = np.concatenate([design, design])
        low, high = np.concatenate([low, middle]), np.concatenate([middle, high])
        n_low, n_high = np.concatenate([n_low, n_middle]), np.concatenate([n_middle, n_high])
        wanted = np.concatenate([wanted, wanted])
    if not done:
        empty = np.empty(0)
        return (
            np.empty(0, dtype=np.int64),
            empty,
            empty,
            np.empty(0, dtype=np.int64),
            np.empty(0, dtype=np.int64),
            evaluations,
        )
    design, low, high, n_low, n_high = (np.concatenate(parts) for parts in zip(*done))
    ok = failures.status[design] == Status.OK
    design, low, high, n_low, n_high = (a[ok] for a in (design, low, high, n_low, n_high))
    order = np.lexsort((low, design))
    return (design[order], low[order], high[order], n_low[order], n_high[order], evaluations)


def _refine(
    problem: EigenProblem,
    p: Any,
    design: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    n_low: np.ndarray,
    n_high: np.ndarray,
    failures: _Failures,
):
    """The root in each isolating interval, refined on the equation and checked by the count."""
    roots = np.full(design.size, np.nan)
    if not design.size:
        return roots, 0
    sub = p.take(design)
    f_low, f_high = problem.equation(sub, low), problem.equation(sub, high)
    evaluations = 2 * design.size
    not_finite = ~(np.isfinite(f_low) & np.isfinite(f_high))
    failures.mark(design[not_finite], Status.NOT_FINITE, low[not_finite], high[not_finite])
    no_change = (f_low * f_high > 0) & ~not_finite
    failures.mark(design[no_change], Status.NO_SIGN_CHANGE, low[no_change], high[no_change])
    good = np.flatnonzero(~(not_finite | no_change))
    found, solver_evaluations = chandrupatla(
        problem.equation, sub.take(good), low[good], high[good], f_low[good], f_high[good], XTOL * high[good], rtol=XTOL
    )
    evaluations += solver_evaluations
    roots[good] = found
    stuck = good[np.isnan(found)]
    failures.mark(design[stuck], Status.NOT_CONVERGED, low[stuck], high[stuck])
    good = good[np.isfinite(found)]
    root = roots[good]
    step = np.maximum(1e-8 * root, 2 * XTOL * high[good])
    # Probe inside the isolating interval: a neighbouring eigenvalue closer than the step would
    # otherwise be counted too and fail the check for a perfectly isolated root.
    below = np.maximum(root - step, 0.5 * (low[good] + root))
    above = np.minimum(root + step, 0.5 * (root + high[good]))
    checked = sub.take(good)
    wrong = (problem.count(checked, below) != n_low[good]) | (problem.count(checked, above) != n_high[good])
    evaluations += 2 * good.size
    failures.mark(design[good[wrong]], Status.COUNT_CHECK, low[good[wrong]], high[good[wrong]], root[wrong])
    return roots, evaluations


def chandrupatla(
    function: EquationFunction,
    p: Any,
    low: np.ndarray,
    high: np.ndarray,
    f_low: np.ndarray,
    f_high: np.ndarray,
    xtol: np.ndarray,
    *,
    iterations: int = ITERATIONS,
    first: float = 0.5,
    rtol: float = 0.0,
) -> tuple[np.ndarray, int]:
    """Roots of ``function(p, x)`` in the sign-changing brackets [low, high], elementwise.

    Chandrupatla (Adv. Eng. Softw. 28, 1997, 145-149): inverse quadratic interpolation when it
    is safe, bisection otherwise, and (as in Brent's method) bisection whenever two steps have
    not halved the bracket, so each element converges at least a third as fast as bisection.
    An element is done when its bracket is below ``xtol`` (and below ``rtol`` |x| if ``rtol`` is
    given: a root far below the bracket's scale keeps its relative accuracy) or the function
    vanishes; the end of the bracket with the smaller |f| is returned. The working set is compacted only when half of
    it is done (compaction costs as much as an iteration; done elements in between are carried
    along and ignored). Elements not done after ``iterations`` steps are NaN. The first trial
    point is ``low + first (high - low)``.

    Returns
    -------
    (numpy.ndarray, int)
        The roots and the number of function evaluations.
    """
    root = np.where(f_low == 0, low, high)
    index = np.flatnonzero((f_low != 0) & (f_high != 0))
    a, b, c = high[index], low[index], high[index]
    fa, fb, fc = f_high[index], f_low[index], f_high[index]
    tol = xtol[index]
    t = np.full(index.size, 1.0 - first)
    width = np.abs(b - a)
    width_before = np.full(index.size, np.inf)
    done = np.zeros(index.size, dtype=bool)
    p = p.take(index)
    eps2 = 2.0 * np.finfo(float).eps
    evaluations = 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(iterations):
            if index.size == 0:
                return root, evaluations
            xt = a + t * (b - a)
            ft = function(p, xt)
            evaluations += index.size
            same = (ft > 0) == (fa > 0)
            if np.isfinite(ft).all():
                # Exact selections by arithmetic (1 x + 0 y = x for finite values), free of the
                # mispredicted branches of np.where on a random mask.
                replaced = same.astype(float)
                kept = 1.0 - replaced
                c = replaced * a + kept * b
                fc = replaced * fa + kept * fb
                b = replaced * b + kept * a
                fb = replaced * fb + kept * fa
            else:
                c = np.where(same, a, b)
                fc = np.where(same, fa, fb)
                b = np.where(same, b, a)
                fb = np.where(same, fb, fa)
            a, fa = xt, ft
            # The end with the smaller residual sets the stopping test (as the root it returns):
            # measured from the newest iterate alone, a root just below the interval's end came
            # back within tolerance but inside the rounding band of the eigenvalue count there.
            best = np.where(np.abs(fa) < np.abs(fb), a, b)
            bracket = np.abs(b - a)
            tlim = (eps2 * np.abs(best) + (np.minimum(tol, rtol * np.abs(best)) if rtol else tol)) / bracket
            finished = ((tlim > 0.5) | (fa == 0)) & ~done
            if finished.any():
                root[index[finished]] = best[finished]
                done |= finished
                if 2 * np.count_nonzero(done) >= done.size:
                    keep = ~done
                    index, a, b, c, fa, fb, fc, tol, tlim, bracket, width, width_before, done = (
                        v[keep] for v in (index, a, b, c, fa, fb, fc, tol, tlim, bracket, width, width_before, done)
                    )
                    p = p.take(keep)
            xi = (a - b) / (c - b)
            phi = (fa - fb) / (fc - fb)
            interpolate = (phi * phi < xi) & ((1.0 - phi) ** 2 < 1.0 - xi) & (bracket <= 0.5 * width_before)
            t = np.where(
                interpolate, fa / (fb - fa) * fc / (fb - fc) + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb), 0.5
            )
            t = np.where(done, 0.5, np.minimum(np.maximum(t, tlim), 1.0 - tlim))
            width_before, width = width, bracket
    root[index[~done]] = np.nan
    return root, evaluations


def checked_newton(
    function: SlopeFunction,
    p: Any,
    low: np.ndarray,
    high: np.ndarray,
    xtol: np.ndarray,
    *,
    iterations: int = NEWTON_ITERATIONS,
    first: float = 0.5,
    rtol: float = 0.0,
) -> tuple[np.ndarray, int]:
    """Roots of ``function(p, x)`` inside the brackets (low, high) by Newton steps, each certified by a sign change.

    ``function`` returns the value and the derivative. Newton steps run on every element at once
    from ``low + first (high - low)`` (no per-element bookkeeping) until a step is below xtol / 2
    for all but a few; then each element's Newton point x_N = x - g(x)/g'(x) is checked: g at
    x_N + xtol / 2, on the far side of x_N from x, must have the sign opposite to g(x), and both
    points must lie inside (low, high). The sign change proves a root within xtol / 2 of x_N,
    inside the bracket; that is the root the caller's bracket isolates. Elements that fail the
    check or did not converge are NaN (the caller refines them with :func:`chandrupatla`).
    With ``rtol``, the tolerance is also at most ``rtol`` |x| (relative accuracy for a root far
    below the bracket's scale).

    Returns
    -------
    (numpy.ndarray, int)
        The roots (NaN where not certified) and the number of function evaluations.
    """
    size = np.size(low)
    half_xtol = 0.5 * np.asarray(xtol, dtype=float)
    x = low + first * (high - low)
    evaluations = 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for iteration in range(iterations):
            value, slope = function(p, x)
            evaluations += size
            tol = np.minimum(half_xtol, 0.5 * rtol * np.abs(x)) if rtol else half_xtol
            step = value / slope
            converged = np.abs(step) <= tol
            if iteration == iterations - 1 or np.count_nonzero(converged) >= (1.0 - NEWTON_STRAGGLERS) * size:
                break
            x = x - step
        root = _certified_step(lambda omega: function(p, omega)[0], x, value, step, tol, converged, low, high)
    return root, evaluations + size


def _certified_step(value_at, x, value, step, tol, converged, low, high):
    """x_N = x - step where a sign change certifies it, NaN elsewhere (the last stage of the Newton and secant steps).

    ``value`` is the equation at x, ``value_at(omega)`` evaluates it at the far point
    beyond = x_N - sign(step) tol. Where |step| <= tol (``converged``), a sign change between x
    and beyond, both inside (low, high), proves a root between them: within tol of x_N.
    """
    newton = x - step
    beyond = newton - np.copysign(tol, step)
    far_value = value_at(beyond)
    # A zero at x or at the far point is a root too (x itself, or within tol of x_N).
    proven = (
        converged
        & ((np.signbit(far_value) != np.signbit(value)) | (far_value == 0) | (value == 0))
        & (np.minimum(x, beyond) > low)
        & (np.maximum(x, beyond) < high)
    )
    return np.where(proven, np.where(value == 0, x, newton), np.nan)


def checked_secant(
    function: EquationFunction,
    p: Any,
    low: np.ndarray,
    high: np.ndarray,
    xtol: np.ndarray,
    *,
    iterations: int = NEWTON_ITERATIONS,
    trials: tuple[float, float] = SECANT_TRIALS,
    rtol: float = 0.0,
) -> tuple[np.ndarray, int, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """Roots of ``function(p, x)`` inside the brackets (low, high) by secant steps, each certified by a sign change.

    For brackets (low, high) holding at most one root, with ``function`` of one sign below it
    and of the other above. As :func:`checked_newton` with the derivative replaced by the slope
    of the chord through the last two iterates (superlinear, order 1.6; one evaluation of
    ``function`` per step, which costs less than Newton's value and derivative where the
    derivative is dear). The iterates start at ``low + trials[i] (high - low)``. The
    certification is Newton's: where the step is below xtol / 2, ``function`` at x_N + xtol / 2
    beyond the new iterate x_N must have the sign opposite to the last one, both points inside
    (low, high). A step that would leave (low, high) stops at its end; an element whose step grows
    by more than :data:`SECANT_GROWTH` is abandoned (its iterates are heading for another zero,
    e.g. the trivial one of Eq. 16 at omega = 0).

    Returns
    -------
    (numpy.ndarray, int, tuple of numpy.ndarray)
        The roots (NaN where not certified), the number of function evaluations, and for the
        elements not certified the narrowest bracket (lower, upper, f(lower), f(upper)) inside
        (low, high) that the iterates found (the latest below the root and the earliest above
        it, by their signs); NaN where they found none.
    """
    size = np.size(low)
    half_xtol = np.broadcast_to(0.5 * np.asarray(xtol, dtype=float), (size,))
    span = high - low
    previous, x = low + trials[0] * span, low + trials[1] * span
    bottom, top, half_tol = low, high, half_xtol  # (low, high) and xtol / 2 of the active elements
    # Each element's iterate, value, step and tolerance are kept from the step that first
    # converged: later steps would only wander in the rounding band of the root. When half of
    # them are done (converged or abandoned), the others go on alone (compacted).
    kept_x, kept_value, kept_step, kept_tol = (np.zeros(size) for _ in range(4))
    done = np.zeros(size, dtype=bool)
    live = np.ones(size, dtype=bool)  # neither converged nor abandoned (indexed like ``active``)
    active, sub = np.arange(size), p
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        previous_value, value = function(p, previous), function(p, x)
        history = [(active, previous, previous_value, live), (active, x, value, live)]
        evaluations = 2 * size
        last_step = np.full(size, np.inf)
        for iteration in range(iterations):
            change = value - previous_value
            # Equal values (a flat chord, or both at the root) give a zero step: the sign check decides.
            step = value * (x - previous) / np.where(change == 0, np.inf, change)
            tol = np.minimum(half_tol, 0.5 * rtol * np.abs(x)) if rtol else half_tol
            size_of_step = np.abs(step)
            converged = (size_of_step <= tol) & live
            fresh = np.flatnonzero(converged)
            if fresh.size:
                where = active[fresh]
                for kept, current in ((kept_x, x), (kept_value, value), (kept_step, step), (kept_tol, tol)):
                    kept[where] = current[fresh]
                done[where] = True
            # A step out of (low, high) stops at its end; a step more than GROWTH times the last abandons.
            following = np.minimum(np.maximum(x - step, bottom), top)
            live = live & ~converged & (size_of_step <= SECANT_GROWTH * last_step)
            remaining = np.count_nonzero(live)
            if remaining == 0 or iteration == iterations - 1:
                break
            if remaining <= 0.5 * active.size:
                active, sub = active[live], sub.take(live)
                bottom, top, half_tol = bottom[live], top[live], half_tol[live]
                x, value, following, size_of_step = x[live], value[live], following[live], size_of_step[live]
                live = np.ones(remaining, dtype=bool)
            previous, previous_value, last_step = x, value, size_of_step
            x = following
            value = function(sub, x)
            history.append((active, x, value, live))
            evaluations += active.size
        root = _certified_step(
            lambda omega: function(p, omega), kept_x, kept_value, kept_step, kept_tol, done, low, high
        )
    return root, evaluations + size, _secant_brackets(history, np.flatnonzero(np.isnan(root)), low, high, size)


def _secant_brackets(history, failed, low, high, size):
    """(lower, upper, f(lower), f(upper)) from the iterates of the ``failed`` elements (see :func:`checked_secant`)."""
    bracket = tuple(np.full(size, np.nan) for _ in range(4))
    if not failed.size:
        return bracket
    position = np.full(size, -1)
    position[failed] = np.arange(failed.size)
    rows = []
    for active, x, value, live in history:  # the iterates of each element until it was abandoned
        slot = position[active]
        chosen = (slot >= 0) & live
        rows.append((slot[chosen], x[chosen], value[chosen]))
    slot, x, value = (np.concatenate(part) for part in zip(*rows))
    usable = np.isfinite(value) & (value != 0) & (x > low[failed][slot]) & (x < high[failed][slot])
    slot, x, value = slot[usable], x[usable], value[usable]
    positive = value > 0
    extremes = {}
    for sign in (True, False):
        mine = positive == sign
        lowest, highest = np.full(failed.size, np.inf), np.full(failed.size, -np.inf)
        np.minimum.at(lowest, slot[mine], x[mine])
        np.maximum.at(highest, slot[mine], x[mine])
        extremes[sign] = (lowest, highest)
    # With one root inside, every iterate of the sign below it lies below every one of the other sign.
    for below in (True, False):
        lowest_above, highest_below = extremes[not below][0], extremes[below][1]
        framing = highest_below < lowest_above
        framed = np.flatnonzero(framing)
        for end, target, sign in ((0, highest_below, below), (1, lowest_above, not below)):
            bracket[end][failed[framed]] = target[framed]
            pick = framing[slot] & (positive == sign) & (x == target[slot])
            bracket[end + 2][failed[slot[pick]]] = value[pick]
    # An element whose iterates all have one sign has no bracket (its ends stayed infinite).
    missing = ~(np.isfinite(bracket[0]) & np.isfinite(bracket[1]))
    for part in bracket:
        part[missing] = np.nan
    return bracket
