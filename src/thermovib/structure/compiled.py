"""Optional compiled refinement of the first flexural and torsional frequency (numba).

When numba is installed (``pip install thermovib[fast]``), :func:`first_roots` runs, for batches
of at least :data:`MIN_DESIGNS` designs (numba is imported and the kernels compiled on the first), the
interlacing path of :func:`thermovib.structure.roots.lowest_eigenvalues` for the first
eigenvalue one design at a time in compiled code: the sign change of the cleared frequency
equation between B 1e-9 and B (1 - GAP_MARGIN), B the proven lower bound of the second
eigenvalue: first secant steps (flexure) or Newton steps (torsion), the steps of the numpy path,
each root certified by a sign change within the tolerance, then Chandrupatla's bracketed solver
to the same relative tolerance (on the secant's sign change, else on (B 1e-9, B)). It certifies
exactly what the numpy path certifies (a sign change below the bound, within the tolerance)
and agrees with it to 1e-13 on ordinary designs (see :data:`ENABLED`); designs it cannot
certify come back NaN and take the numpy path's general route (eigenvalue counts). The
kernels run one design at a time with scalar libm calls, which cost about as much as numpy's
vectorised passes: on the benchmark the compiled path is only slightly faster. Without numba, or with the environment
variable ``THERMOVIB_COMPILED=1`` unset, nothing here runs and the numpy kernels do all the work.

The frequency equations are those of :mod:`thermovib.structure.equations` written for one
design: g_flex of :func:`~thermovib.structure.equations.flexural_equation` (from the collected
tip values of :func:`~thermovib.structure.equations.flexural_tip`) and g_tors of
:func:`~thermovib.structure.equations.torsional_equation`; the tests check both against the
array versions to rounding.
"""

from __future__ import annotations

import importlib
import importlib.util
import math
import os
from typing import Any

import numpy as np

AVAILABLE = importlib.util.find_spec("numba") is not None
"""Whether numba is installed (found without importing it: the import alone costs a good part of a second)."""

ENABLED = AVAILABLE and os.environ.get("THERMOVIB_COMPILED", "0") == "1"
"""Whether :func:`first_roots` is used for large batches: numba installed and asked for with
``THERMOVIB_COMPILED=1``. Opt-in, so that installing numba never changes a result: the compiled
equations round differently from numpy's, which is invisible on ordinary designs (4e-13) but not
on ill-conditioned ones (near buckling, or a first mode within 1e-14 of a blanket pole, K and M
can differ by 1e-5 between the two paths, both off the exact value by as much)."""

MIN_DESIGNS = 4096
"""Smallest batch given to the compiled kernels: below it numpy is as fast, and a single design
(every command of the CLI, the report) never pays numba's import and its first compilation."""

FLEXURAL = 0
TORSIONAL = 1
_EPS2 = 2.0 * float(np.finfo(float).eps)


_KERNELS: list[str] = []
"""Names of the functions :func:`_compile` replaces by their compiled versions, in order."""
_COMPILED = False


def _jit(function: Any) -> Any:
    """Mark ``function`` as a kernel; it stays plain Python until :func:`_compile`."""
    _KERNELS.append(function.__name__)
    return function


def _compile() -> None:
    """Import numba and replace every kernel of this module by its compiled version (once).

    The kernels call each other through this module's globals, which numba resolves when it
    compiles a kernel on its first call: by then every one of them is compiled.
    """
    global _COMPILED
    if not _COMPILED:
        numba = importlib.import_module("numba")
        for name in _KERNELS:
            globals()[name] = numba.njit(cache=True, error_model="numpy")(globals()[name])
        _COMPILED = True


@_jit
def _sincos(angle):  # pragma: no cover - compiled
    """sin and cos from one tangent of the half angle, as :func:`thermovib.structure.equations.sincos`
    (one libm call instead of two, and the numpy path's rounding)."""
    half = math.tan(0.5 * angle)
    square = half * half
    scale = 1.0 / (1.0 + square)
    return 2.0 * half * scale, (1.0 - square) * scale


@_jit
def _flexural_value(columns, index, omega):  # pragma: no cover - compiled
    """g_flex(omega) of one design; ``columns`` rows are the FlexuralParameters fields in order."""
    length, load, mass, stiffness = columns[0, index], columns[1, index], columns[2, index], columns[3, index]
    tip_mass, tension, slowness = columns[4, index], columns[5, index], columns[6, index]
    mass_omega2 = mass * omega * omega
    discriminant = math.sqrt(load * load + 4.0 * mass_omega2 * stiffness)
    delta = math.sqrt((discriminant + load) / (2.0 * stiffness))
    epsilon2 = 2.0 * mass_omega2 / (discriminant + load)
    epsilon = math.sqrt(epsilon2)
    sin_d, cos_d = _sincos(delta * length)
    phase = epsilon * length
    square = phase * phase
    if phase < 0.1:  # Taylor series, truncation below 1e-17 relative
        sinh_e = length * (1.0 + square / 6.0 * (1.0 + square / 20.0 * (1.0 + square / 42.0 * (1.0 + square / 72.0))))
        cosh_e = 1.0 + square / 2.0 * (1.0 + square / 12.0 * (1.0 + square / 30.0 * (1.0 + square / 56.0)))
    else:  # one exponential for both; sinh(v) loses at most a few ulps for v >= 0.1
        growth = math.exp(phase)
        decay = 1.0 / growth
        sinh_e = 0.5 * (growth - decay) / epsilon
        cosh_e = 0.5 * (growth + decay)
    delta2 = delta * delta
    total = delta2 + epsilon2
    difference = delta2 - epsilon2
    product_cc, product_ss = cos_d * cosh_e, sin_d * sinh_e
    shape = total * (cosh_e * sin_d - delta * sinh_e * cos_d)
    slope = delta * difference * (1.0 - product_cc) + 2.0 * delta2 * epsilon2 * product_ss
    squares = delta2 * delta2 + epsilon2 * epsilon2
    shear = (
        -2.0 * delta2 * delta * epsilon2 - delta * squares * product_cc + delta2 * epsilon2 * difference * product_ss
    )
    third = shear - difference * slope
    wavenumber = slowness * omega
    sin_k, cos_k = _sincos(wavenumber * length)
    return (
        sin_k * (stiffness * third + load * slope + tip_mass * omega * omega * shape)
        - tension * wavenumber * cos_k * shape
    )


@_jit
def _torsional_value(columns, index, omega):  # pragma: no cover - compiled
    """g_tors(omega) of one design; ``columns`` rows are the TorsionalParameters fields in order."""
    length, stiffness, torsion_slowness = columns[0, index], columns[1, index], columns[2, index]
    tip_inertia, tension, slowness = columns[3, index], columns[4, index], columns[5, index]
    beta_l = torsion_slowness * omega * length
    wavenumber = slowness * omega
    sin_k, cos_k = _sincos(wavenumber * length)
    sin_beta, cos_beta = _sincos(beta_l)
    return (
        sin_k * (stiffness * beta_l / length * cos_beta - tip_inertia * omega * omega * sin_beta)
        + tension * wavenumber * cos_k * sin_beta
    )


@_jit
def _torsional_slope(columns, index, omega):  # pragma: no cover - compiled
    """d g_tors / d omega of one design, as :func:`~thermovib.structure.equations.torsional_equation_slope`."""
    length, stiffness, torsion_slowness = columns[0, index], columns[1, index], columns[2, index]
    tip_inertia, tension, slowness = columns[3, index], columns[4, index], columns[5, index]
    beta = torsion_slowness * omega
    wavenumber = slowness * omega
    sin_k, cos_k = _sincos(wavenumber * length)
    sin_beta, cos_beta = _sincos(beta * length)
    inertia = tip_inertia * omega * omega
    truss = stiffness * beta * cos_beta - inertia * sin_beta
    blanket = tension * wavenumber
    beta_rate = torsion_slowness * length
    phase_rate = slowness * length
    truss_rate = (stiffness * torsion_slowness - inertia * beta_rate) * cos_beta - (
        stiffness * beta * beta_rate + 2.0 * tip_inertia * omega
    ) * sin_beta
    value = sin_k * truss + blanket * cos_k * sin_beta
    slope = (
        phase_rate * (cos_k * truss - blanket * sin_k * sin_beta)
        + sin_k * truss_rate
        + tension * slowness * cos_k * sin_beta
        + blanket * beta_rate * cos_k * cos_beta
    )
    return value, slope


@_jit
def _value(kind, columns, index, omega):  # pragma: no cover - compiled
    if kind == 0:
        return _flexural_value(columns, index, omega)
    return _torsional_value(columns, index, omega)


@_jit
def _newton(columns, index, lower, upper, start, tol, rtol, iterations):  # pragma: no cover - compiled
    """As :func:`~thermovib.structure.roots.checked_newton` for one torsional design (NaN if not certified)."""
    x = start
    for iteration in range(iterations):
        value, slope = _torsional_slope(columns, index, x)
        half = 0.5 * min(tol, rtol * abs(x))
        step = value / slope
        if not math.isfinite(step):
            return np.nan, iteration + 1
        if abs(step) <= half:
            newton = x - step
            beyond = newton - math.copysign(half, step)
            far = _torsional_value(columns, index, beyond)
            inside = min(x, beyond) > lower and max(x, beyond) < upper
            if inside and (value == 0.0 or far == 0.0 or (far < 0.0) != (value < 0.0)):
                return (x if value == 0.0 else newton), iteration + 2
            return np.nan, iteration + 2
        x = x - step
    return np.nan, iterations


@_jit
def _framing(frame, point, point_value, lower, upper):  # pragma: no cover - compiled
    """``frame`` = (lowest and highest iterate with a positive value, lowest and highest with a
    negative one, then their four values) after the iterate ``point``, if its value is finite and
    non-zero and it lies inside (lower, upper)."""
    positive_low, positive_high, negative_low, negative_high, f_pl, f_ph, f_nl, f_nh = frame
    if math.isfinite(point_value) and point_value != 0.0 and lower < point < upper:
        if point_value > 0.0:
            if point < positive_low:
                positive_low, f_pl = point, point_value
            if point > positive_high:
                positive_high, f_ph = point, point_value
        else:
            if point < negative_low:
                negative_low, f_nl = point, point_value
            if point > negative_high:
                negative_high, f_nh = point, point_value
    return positive_low, positive_high, negative_low, negative_high, f_pl, f_ph, f_nl, f_nh


@_jit
def _secant(
    kind, columns, index, lower, upper, start, second, tol, rtol, iterations, growth
):  # pragma: no cover - compiled
    """As :func:`~thermovib.structure.roots.checked_secant` for one design.

    Returns (root or NaN, evaluations, bracket lower, upper, f(lower), f(upper)); the bracket is
    NaN unless the root is NaN and the iterates framed it by a sign change.
    """
    previous, x = start, second
    previous_value, value = _value(kind, columns, index, previous), _value(kind, columns, index, x)
    evaluations = 2
    # The lowest and highest usable iterate of each sign, with its value (see _framing).
    frame = (np.inf, -np.inf, np.inf, -np.inf, np.nan, np.nan, np.nan, np.nan)
    frame = _framing(frame, previous, previous_value, lower, upper)
    frame = _framing(frame, x, value, lower, upper)
    root = np.nan
    last_step = np.inf
    for iteration in range(iterations):
        change = value - previous_value
        step = value * (x - previous) / change if change != 0.0 else 0.0 * value
        half = 0.5 * min(tol, rtol * abs(x))
        size_of_step = abs(step)
        if size_of_step <= half:
            newton = x - step
            beyond = newton - math.copysign(half, step)
            far = _value(kind, columns, index, beyond)
            evaluations += 1
            inside = min(x, beyond) > lower and max(x, beyond) < upper
            if inside and (value == 0.0 or far == 0.0 or (far < 0.0) != (value < 0.0)):
                return (x if value == 0.0 else newton), evaluations, np.nan, np.nan, np.nan, np.nan
            break
        following = min(max(x - step, lower), upper)
        if not size_of_step <= growth * last_step or iteration == iterations - 1:
            evaluations += 1  # the numpy path's certifying evaluation covers every element
            break
        previous, previous_value, last_step = x, value, size_of_step
        x = following
        value = _value(kind, columns, index, x)
        evaluations += 1
        frame = _framing(frame, x, value, lower, upper)
    positive_low, positive_high, negative_low, negative_high = frame[0], frame[1], frame[2], frame[3]
    f_positive_low, f_positive_high, f_negative_low, f_negative_high = frame[4], frame[5], frame[6], frame[7]
    if positive_high < negative_low and math.isfinite(positive_high) and math.isfinite(negative_low):
        return root, evaluations, positive_high, negative_low, f_positive_high, f_negative_low
    if negative_high < positive_low and math.isfinite(negative_high) and math.isfinite(positive_low):
        return root, evaluations, negative_high, positive_low, f_negative_high, f_positive_low
    return root, evaluations, np.nan, np.nan, np.nan, np.nan


@_jit
def _chandrupatla(
    kind, columns, index, lower, upper, f_lower, f_upper, first, tol, xtol, iterations
):  # pragma: no cover - compiled
    """Chandrupatla's method, as thermovib.structure.roots.chandrupatla for one element: (root or NaN, evaluations)."""
    if f_lower == 0.0:
        return lower, 0
    if f_upper == 0.0:
        return upper, 0
    a, b, c = upper, lower, upper
    fa, fb, fc = f_upper, f_lower, f_upper
    t = 1.0 - first
    width = abs(b - a)
    width_before = np.inf
    for iteration in range(iterations):
        xt = a + t * (b - a)
        ft = _value(kind, columns, index, xt)
        if (ft > 0.0) == (fa > 0.0):
            c, fc = a, fa
        else:
            c, fc = b, fb
            b, fb = a, fa
        a, fa = xt, ft
        best = a if abs(fa) < abs(fb) else b  # the stopping test from the better end, as the numpy path
        bracket = abs(b - a)
        tlim = (_EPS2 * abs(best) + min(tol, xtol * abs(best))) / bracket
        if tlim > 0.5 or fa == 0.0:
            return best, iteration + 1
        xi = (a - b) / (c - b)
        phi = (fa - fb) / (fc - fb)
        if phi * phi < xi and (1.0 - phi) ** 2 < 1.0 - xi and bracket <= 0.5 * width_before:
            t = fa / (fb - fa) * fc / (fb - fc) + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb)
        else:
            t = 0.5
        t = min(max(t, tlim), 1.0 - tlim)
        width_before, width = width, bracket
    return np.nan, iterations


@_jit
def _first_roots(  # pragma: no cover - compiled
    kind, columns, high, first, newton_first, xtol, iterations, newton_iterations, secant_first, secant_second, growth
):
    """Per design: the root in (B 1e-9, B) certified by a sign change and refined by Chandrupatla (NaN if not)."""
    size = high.size
    roots = np.empty(size)
    evaluations = 0
    for index in range(size):
        upper = high[index]
        lower = upper * 1e-9
        tol = xtol * upper
        roots[index] = np.nan
        if kind == 1 and upper > 0.0:  # Newton first: a certified root needs no bracket (as the numpy path)
            root, used = _newton(columns, index, lower, upper, upper * newton_first, tol, xtol, newton_iterations)
            evaluations += used
            if math.isfinite(root):
                roots[index] = root
                continue
        if kind == 0 and upper > 0.0:  # the secant method first (as the numpy path)
            root, used, frame_low, frame_high, f_frame_low, f_frame_high = _secant(
                kind,
                columns,
                index,
                lower,
                upper,
                lower + secant_first * (upper - lower),
                lower + secant_second * (upper - lower),
                tol,
                xtol,
                newton_iterations,
                growth,
            )
            evaluations += used
            if math.isfinite(root):
                roots[index] = root
                continue
            if math.isfinite(frame_low):  # framed by the secant's iterates: Chandrupatla there
                root, used = _chandrupatla(
                    kind, columns, index, frame_low, frame_high, f_frame_low, f_frame_high, 0.5, tol, xtol, iterations
                )
                evaluations += used
                roots[index] = root
                continue
        f_low = _value(kind, columns, index, lower)
        f_high = _value(kind, columns, index, upper)
        evaluations += 2
        if not (math.isfinite(f_low) and math.isfinite(f_high) and f_low * f_high < 0.0 and upper > 0.0):
            continue
        root, used = _chandrupatla(kind, columns, index, lower, upper, f_low, f_high, first, tol, xtol, iterations)
        evaluations += used
        roots[index] = root
    return roots, evaluations


def first_roots(
    kind: int,
    p: Any,
    high: np.ndarray,
    *,
    first: float,
    newton_first: float,
    xtol: float,
    iterations: int,
    newton_iterations: int,
    secant_trials: tuple[float, float] = (0.9, 0.95),
    secant_growth: float = 4.0,
):
    """First eigenvalue of every design below ``high`` [rad/s] (B (1 - GAP_MARGIN)), certified, or NaN.

    Parameters
    ----------
    kind : {FLEXURAL, TORSIONAL}
    p : FlexuralParameters or TorsionalParameters
    high : numpy.ndarray
        The lowered second-eigenvalue bound of every design [rad/s].
    first, newton_first, xtol, iterations, newton_iterations, secant_trials, secant_growth
        The first trial fractions (Chandrupatla, Newton), relative tolerance, iteration limits
        (Chandrupatla; Newton and secant), the two secant starts and the secant's growth limit
        of the numpy path.

    Returns
    -------
    (numpy.ndarray, int)
        The roots [rad/s] (NaN where not certified here) and the equation evaluations.
    """
    _compile()
    names = p._names()
    size = np.size(high)
    columns = np.empty((len(names), size))
    for row, name in enumerate(names):
        columns[row] = np.broadcast_to(np.asarray(getattr(p, name), dtype=float), (size,))
    high = np.ascontiguousarray(high, dtype=float)
    roots, evaluations = _first_roots(
        kind,
        columns,
        high,
        float(first),
        float(newton_first),
        float(xtol),
        int(iterations),
        int(newton_iterations),
        float(secant_trials[0]),
        float(secant_trials[1]),
        float(secant_growth),
    )
    return roots, int(evaluations)
