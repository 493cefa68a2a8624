"""Cross-member shadow tracking during a forced torsional oscillation (Fig. 11).

A section of the canted truss is shadowed when its rotation theta brings the front and rear
longerons into line with the sun, i.e. when theta lies in the band [gamma - epsilon,
gamma + epsilon] (gamma = cant angle, epsilon = tolerance angle; Thornton, Chini & Gulik (1995),
"Shadowing Analysis"). With the steady-state response of
:mod:`thermovib.structure.forced` every section moves as theta(x, t) = A(x) sin(Omega t + psi(x)),
so the entry and exit times of each section follow in closed form from asin, and the shadowed
x-interval at any instant from certified root finding in x (no frame sampling).

Which rotation decides shadowing is an option (the paper does not say): ``"total"`` (the rotation of the
section in inertial space; right for a sun fixed in inertial space, the default) or
``"elastic"`` (the rotation relative to the base, theta - theta_0 sin Omega t).

Sign convention: a positive rotation turns the longeron plane towards the sun line, so the band
is at +gamma (for a negative cant angle, at -gamma). The other sign only shifts every shadow by
half a period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from thermovib import validation
from thermovib.config import SolarArray, degrees
from thermovib.errors import ConvergenceError, InputError
from thermovib.plotting import cross_member as cross_plots
from thermovib.results import Result, Table
from thermovib.structure.forced import (
    Rotation,
    TorsionalResponse,
    check_rotation,
    first_torsional_frequency_hz,
    torsional_response,
)

DEFAULT_AMPLITUDE = math.radians(5.0)
"""Base rotation amplitude theta_0 of Fig. 11 [rad] (5 deg)."""
DEFAULT_FREQUENCY_RATIO = 0.95
"""Excitation frequency q_1 / f_1 of Fig. 11 [-]."""
DEFAULT_DAMPING_RATIO = 0.001
"""Modal damping ratio of Figs. 10-11 [-] (0.1 %)."""
DEFAULT_TOLERANCE_ANGLE = math.radians(0.5)
"""Shadow tolerance epsilon of Fig. 11 [rad] (0.5 deg)."""
DEFAULT_FRAMES = 20
"""Frames per period in Fig. 11 (t = k T_q / 20)."""

_SECTIONS = 257
_TIMES = 400
_MAX_SUBDIVISIONS = 30
_MAX_BRACKET_STEPS = 300


def _root(function, low: float, high: float) -> float:
    return brentq(function, low, high, xtol=1e-13 * max(abs(high), 1.0), rtol=4 * np.finfo(float).eps, maxiter=200)


@dataclass(frozen=True)
class CrossShadowHistory(Result):
    """Shadowing of the rear longerons over one period of the forced torsional oscillation.

    Attributes
    ----------
    array : SolarArray
    response : TorsionalResponse
        The steady-state torsional response (Eqs. 21-23).
    rotation : str
        "total" or "elastic": the rotation compared with the band.
    cant_angle : float
        Truss cant angle gamma [rad].
    tolerance_angle : float
        Shadow tolerance epsilon [rad]; the band is gamma +- epsilon.
    frame_count : int
        Frames per period for :attr:`frames` (Fig. 11 uses 20).
    """

    array: SolarArray = field(repr=False)
    response: TorsionalResponse = field(repr=False)
    rotation: Rotation
    cant_angle: float
    tolerance_angle: float
    frame_count: int = DEFAULT_FRAMES

    # ---- geometry of the band -----------------------------------------------------------

    @property
    def length(self) -> float:
        return self.response.length

    @property
    def period(self) -> float:
        """Excitation period T_q [s]."""
        return self.response.period

    @property
    def _sign(self) -> float:
        return 1.0 if self.cant_angle > 0 else -1.0

    @property
    def band(self) -> tuple[float, float]:
        """|gamma| - epsilon and |gamma| + epsilon [rad], on the side of the cant."""
        gamma = abs(self.cant_angle)
        return gamma - self.tolerance_angle, gamma + self.tolerance_angle

    def amplitude_and_phase(self, x):
        """A(x) [rad] and psi(x) [rad] of the tracked rotation, sign-folded onto the band side."""
        amplitude, phase = self.response.amplitude_and_phase(x, rotation=self.rotation)
        if self._sign < 0:
            phase = phase + math.pi
        return amplitude, phase

    def _signed_rotation(self, x, t):
        return self._sign * self.response.rotation(x, t, rotation=self.rotation)

    # ---- per-section shadows (closed form) ------------------------------------------------

    def _phase_intervals(self, amplitude: float) -> list[tuple[float, float]]:
        """Shadow intervals in u = Omega t + psi within one period, for a section of amplitude A."""
        low, high = self.band
        if amplitude <= low:
            return []
        enter = math.asin(low / amplitude)
        if amplitude <= high:
            return [(enter, math.pi - enter)]
        inner = math.asin(high / amplitude)
        return [(enter, inner), (math.pi - inner, math.pi - enter)]

    def section_shadow_intervals(self, x: float) -> list[tuple[float, float]]:
        """Shadow intervals (t_start, t_end) [s] of the section at ``x`` [m] within [0, T_q).

        An interval that wraps past T_q is returned with t_end > T_q.
        """
        amplitude, phase = self.amplitude_and_phase(float(x))
        frequency, period = self.response.frequency_rad_s, self.period
        out = []
        for start, end in self._phase_intervals(float(amplitude)):
            t_start = ((start - float(phase)) / frequency) % period
            out.append((t_start, t_start + (end - start) / frequency))
        return sorted(out)

    def band_phases(self, amplitude) -> tuple[np.ndarray, np.ndarray]:
        """Phases u = Omega t + psi [rad] where a section of ``amplitude`` A [rad] meets the band.

        Returns (enter, inner): asin((|gamma| - epsilon) / A) and asin(min((|gamma| + epsilon) / A, 1)),
        NaN where A <= |gamma| - epsilon (never shadowed). The rising pass is [enter, inner], the
        falling one [pi - inner, pi - enter]; they join (inner = pi / 2) when A <= |gamma| + epsilon.
        """
        low, high = self.band
        amplitude = np.asarray(amplitude, dtype=float)
        with np.errstate(invalid="ignore", divide="ignore"):
            enter = np.where(amplitude > low, np.arcsin(np.minimum(low / amplitude, 1.0)), np.nan)
            inner = np.where(amplitude > low, np.arcsin(np.minimum(high / amplitude, 1.0)), np.nan)
        return enter, inner

    def shadow_duration(self, amplitude) -> np.ndarray:
        """Longest single shadow [s] of a section whose rotation amplitude is ``amplitude`` [rad]."""
        low, high = self.band
        amplitude = np.asarray(amplitude, dtype=float)
        enter, inner = self.band_phases(amplitude)
        phase = np.where(amplitude <= low, 0.0, np.where(amplitude <= high, np.pi - 2.0 * enter, inner - enter))
        return phase / self.response.frequency_rad_s

    def section_shadow_durations(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Longest single shadow and total shadow per period [s] of the sections at ``x`` [m]."""
        amplitude, _ = self.amplitude_and_phase(x)
        _, high = self.band
        longest = self.shadow_duration(amplitude)
        total = np.where(np.asarray(amplitude) > high, 2.0 * longest, longest)
        return longest, total

    @property
    def sections(self) -> np.ndarray:
        """The section grid used for the summaries and the figure [m]."""
        return np.linspace(0.0, self.length, _SECTIONS)

    def _amplitude_roots(self, level: float) -> list[float]:
        x = self.sections
        amplitude, _ = self.amplitude_and_phase(x)
        difference = amplitude - level
        roots = []
        for index in np.nonzero(np.sign(difference[:-1]) * np.sign(difference[1:]) < 0)[0]:
            roots.append(
                _root(lambda position: float(self.amplitude_and_phase(position)[0]) - level, x[index], x[index + 1])
            )
        return roots

    @property
    def innermost_shadowed_x(self) -> float | None:
        """Smallest x that is shadowed at some time [m] (A(x) > gamma - epsilon), or None."""
        low, _ = self.band
        x = self.sections
        amplitude, _ = self.amplitude_and_phase(x)
        above = np.nonzero(amplitude > low)[0]
        if len(above) == 0:
            return None
        first = int(above[0])
        if first == 0:
            return 0.0
        return _root(lambda position: float(self.amplitude_and_phase(position)[0]) - low, x[first - 1], x[first])

    @property
    def shadowed(self) -> bool:
        """Whether some section's rotation ever reaches the shadow band (else nothing below applies):
        its amplitude exceeds gamma - epsilon on :attr:`sections`, which is where
        :attr:`longest_section_shadow` finds a shadow, without its root search."""
        return self.largest_rotation_amplitude > self.band[0]

    @property
    def largest_rotation_amplitude(self) -> float:
        """The largest rotation amplitude A(x) along the truss [rad] (over :attr:`sections`)."""
        amplitude, _ = self.amplitude_and_phase(self.sections)
        return float(np.max(amplitude))

    @property
    def longest_section_shadow(self) -> tuple[float, float | None]:
        """(duration [s], x [m]) of the longest single shadow of any section (0, None if none).

        The single-shadow duration is largest for a section whose amplitude equals
        gamma + epsilon, so those sections are found by root finding and compared with the grid.
        """
        _, high = self.band
        roots = self._amplitude_roots(high)
        candidates = list(self.sections) + roots
        amplitude, _ = self.amplitude_and_phase(self.sections)
        # At a root A = gamma + epsilon up to rounding; the supremum is the A -> gamma + epsilon
        # limit from below (just above it, the shadow splits in two at the peak of the motion).
        durations = np.concatenate([self.shadow_duration(amplitude), self.shadow_duration(np.full(len(roots), high))])
        best = int(np.argmax(durations))
        if durations[best] <= 0:
            return 0.0, None
        return float(durations[best]), float(candidates[best])

    @property
    def tip_shadow(self) -> float:
        """Longest single shadow of the section x = L [s]."""
        amplitude, _ = self.amplitude_and_phase(self.length)
        return float(self.shadow_duration(amplitude))

    # ---- shadowed x-intervals at an instant (root finding in x) ----------------------------

    @cached_property
    def _grid_phasor(self) -> np.ndarray:
        return self._sign * self.response.phasor(self.sections, rotation=self.rotation)

    @cached_property
    def _slope_bound(self) -> float:
        """An upper bound of |d theta / dx| over all x and t [rad/m]."""
        return self._derivative_bound(1)

    @cached_property
    def _curvature_bound(self) -> float:
        """An upper bound of |d^2 theta / dx^2| over all x and t [rad/m^2].

        Inside a cell of width h the rotation then stays within C h^2 / 8 of the chord between its
        ends (C this bound). Near a tangency to a level (where the slope bound alone keeps every
        cell within sqrt(h) of the touching point, so that their number grows with each halving)
        this keeps the cells that can hide a crossing to a fixed number.
        """
        return self._derivative_bound(2)

    def _derivative_bound(self, order: int) -> float:
        """theta_0 sum_n |gain_n| beta_n^order: a bound of |d^order theta / dx^order| [rad/m^order]."""
        basis = self.response.basis
        gains = np.abs(basis.modal_gains(self.response.frequency_rad_s, self.response.damping_ratio))
        return float(self.response.amplitude * np.sum(gains * basis.truss_wavenumbers**order))

    def _signed_rotation_pairs(self, x: np.ndarray, times: np.ndarray) -> np.ndarray:
        """Signed rotation theta(x_k, t_k) [rad] at paired positions [m] and times [s] (Eq. 23a)."""
        phasor = self._sign * self.response.phasor(x, rotation=self.rotation)
        return np.imag(phasor * np.exp(1j * self.response.frequency_rad_s * times))

    def _refined_crossings(
        self,
        level: float,
        times: np.ndarray,
        left: np.ndarray,
        right: np.ndarray,
        f_left: np.ndarray,
        f_right: np.ndarray,
    ) -> np.ndarray:
        """Vectorised bracketed root of theta(x, t_k) = ``level`` in [left_k, right_k] [m].

        Every bracket holds a sign change (f = theta - level at its ends). All brackets are
        refined together by the Illinois method (regula falsi whose stale end value is halved),
        with a bisection every third step so the bracket at least halves, until every bracket is
        narrower than 1e-13 max(L, 1).

        Raises
        ------
        ConvergenceError
            If the rotation is not finite or a bracket does not narrow enough.
        """
        tolerance = 1e-13 * max(self.length, 1.0)
        left, right, f_left, f_right = left.copy(), right.copy(), f_left.copy(), f_right.copy()
        last_moved = np.zeros(len(left))  # +1: left end moved last, -1: right end
        for step in range(_MAX_BRACKET_STEPS):
            if not np.any(right - left > tolerance):
                return 0.5 * (left + right)
            middle = 0.5 * (left + right)
            with np.errstate(invalid="ignore", divide="ignore"):
                secant = (left * f_right - right * f_left) / (f_right - f_left)
            use_secant = (step % 3 != 2) & (secant > left) & (secant < right)
            trial = np.where(use_secant, secant, middle)
            f_trial = self._signed_rotation_pairs(trial, times) - level
            if not np.all(np.isfinite(f_trial)):
                raise ConvergenceError(f"shadow crossing of {level:.6g} rad: non-finite rotation in the bracket")
            moves_left = np.sign(f_trial) == np.sign(f_left)
            # Illinois: halve the value kept at an end that has not moved for two steps.
            f_right = np.where(moves_left & (last_moved > 0), 0.5 * f_right, f_right)
            f_left = np.where(~moves_left & (last_moved < 0), 0.5 * f_left, f_left)
            left, f_left = np.where(moves_left, trial, left), np.where(moves_left, f_trial, f_left)
            right, f_right = np.where(moves_left, right, trial), np.where(moves_left, f_right, f_trial)
            last_moved = np.where(moves_left, 1.0, -1.0)
            exact = f_trial == 0.0
            left, right = np.where(exact, trial, left), np.where(exact, trial, right)
        raise ConvergenceError(
            f"shadow crossing of {level:.6g} rad: bracket not narrowed below {tolerance:.3g} m "
            f"in {_MAX_BRACKET_STEPS} steps"
        )

    def _level_crossings_at(self, times: np.ndarray, level: float, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All crossings of theta = ``level`` in [0, L] at every time: (time index, x [m]) pairs.

        ``values`` is the signed rotation on :attr:`sections` at ``times`` (shape times x sections).
        Sign changes of the grid are refined by vectorised bisection; a cell without a sign change
        is halved (to depth 30) while a pair of roots could hide in it given the bounds on
        |d theta / dx| and |d^2 theta / dx^2|.
        """
        x = self.sections
        bound, curvature = self._slope_bound, self._curvature_bound
        difference = values - level
        count = len(x) - 1
        rows = np.repeat(np.arange(len(times)), count)
        left = np.tile(x[:-1], len(times))
        right = np.tile(x[1:], len(times))
        f_left = difference[:, :-1].ravel()
        f_right = difference[:, 1:].ravel()
        root_rows, root_x = [], []
        for depth in range(_MAX_SUBDIVISIONS + 1):
            if len(rows) == 0:
                break
            zero = f_left == 0.0
            root_rows.append(rows[zero])
            root_x.append(left[zero])
            change = ~zero & (f_left * f_right < 0)
            if np.any(change):
                root_rows.append(rows[change])
                root_x.append(
                    self._refined_crossings(
                        level, times[rows[change]], left[change], right[change], f_left[change], f_right[change]
                    )
                )
            # Same sign: two roots can hide in the cell only if both the slope and the curvature
            # bounds allow it.
            width = right - left
            hidden = (
                ~zero
                & ~change
                & (np.abs(f_left) + np.abs(f_right) <= bound * width)
                & (np.minimum(np.abs(f_left), np.abs(f_right)) <= curvature * width**2 / 8.0)
            )
            if depth == _MAX_SUBDIVISIONS or not np.any(hidden):
                break
            rows, left, right, f_left, f_right = (
                rows[hidden],
                left[hidden],
                right[hidden],
                f_left[hidden],
                f_right[hidden],
            )
            middle = 0.5 * (left + right)
            f_middle = self._signed_rotation_pairs(middle, times[rows]) - level
            rows = np.concatenate([rows, rows])
            left, right = np.concatenate([left, middle]), np.concatenate([middle, right])
            f_left, f_right = np.concatenate([f_left, f_middle]), np.concatenate([f_middle, f_right])
        last = difference[:, -1] == 0.0
        root_rows.append(np.nonzero(last)[0])
        root_x.append(np.full(int(np.sum(last)), float(x[-1])))
        return np.concatenate(root_rows).astype(int), np.concatenate(root_x)

    def _shadowed_intervals_at(self, times) -> list[list[tuple[float, float]]]:
        """Shadowed x-intervals [m] at each of ``times`` [s] (see :meth:`shadowed_intervals`)."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        values = np.imag(self._grid_phasor[None, :] * np.exp(1j * self.response.frequency_rad_s * times[:, None]))
        low, high = self.band
        points: list[set[float]] = [{0.0, self.length} for _ in times]
        for level in (low, high):
            rows, roots = self._level_crossings_at(times, level, values)
            for row, root in zip(rows.tolist(), roots.tolist()):
                points[row].add(root)
        ordered = [sorted(point_set) for point_set in points]
        pair_rows = np.concatenate([np.full(len(row_points) - 1, index) for index, row_points in enumerate(ordered)])
        lefts = np.concatenate([row_points[:-1] for row_points in ordered])
        rights = np.concatenate([row_points[1:] for row_points in ordered])
        middles = self._signed_rotation_pairs(0.5 * (lefts + rights), times[pair_rows.astype(int)])
        inside = (rights > lefts) & (low <= middles) & (middles <= high)
        out: list[list[list[float]]] = [[] for _ in times]
        for row, left, right, flag in zip(
            pair_rows.astype(int).tolist(), lefts.tolist(), rights.tolist(), inside.tolist()
        ):
            if not flag:
                continue
            intervals = out[row]
            if intervals and intervals[-1][1] == left:
                intervals[-1][1] = right
            else:
                intervals.append([left, right])
        return [[(float(a), float(b)) for a, b in intervals] for intervals in out]

    def shadowed_intervals(self, t: float) -> list[tuple[float, float]]:
        """Shadowed x-intervals (x_start, x_end) [m] at time ``t`` [s], possibly several or none.

        Every crossing of gamma +- epsilon in [0, L] is found: sign changes on a 257-point grid
        are refined by bisection, and cells without a sign change are subdivided while a
        pair of roots could hide in them given a bound on |d theta / dx|.
        """
        return self._shadowed_intervals_at([float(t)])[0]

    def _shadowed_lengths(self, times) -> np.ndarray:
        return np.array([sum(end - start for start, end in row) for row in self._shadowed_intervals_at(times)])

    def shadowed_length(self, t: float) -> float:
        """Total shadowed length at time ``t`` [m]."""
        return sum(end - start for start, end in self.shadowed_intervals(t))

    @property
    def max_shadowed_length(self) -> tuple[float, float]:
        """(length [m], time [s]): the largest total shadowed length over a period.

        A 400-point time grid, then bounded refinement around its best point.
        """
        times = np.linspace(0.0, self.period, _TIMES, endpoint=False)
        lengths = self._shadowed_lengths(times)
        best = int(np.argmax(lengths))
        if lengths[best] <= 0:
            return 0.0, float(times[best])
        step = times[1] - times[0]
        found = minimize_scalar(
            lambda t: -self.shadowed_length(t),
            bounds=(times[best] - step, times[best] + step),
            method="bounded",
            options={"xatol": 1e-9 * self.period},
        )
        if -found.fun >= lengths[best]:
            return float(-found.fun), float(found.x % self.period)
        return float(lengths[best]), float(times[best])

    @property
    def peak_time(self) -> float:
        """Time at which the tip reaches its largest rotation towards the band [s]."""
        _, phase = self.amplitude_and_phase(self.length)
        return float(((math.pi / 2 - phase) / self.response.frequency_rad_s) % self.period)

    @property
    def peak_shadowed_length(self) -> float:
        """Shadowed length at the peak of the tip motion [m]."""
        return self.shadowed_length(self.peak_time)

    @property
    def shadow_presence(self) -> float:
        """Time per period during which some section is shadowed [s] (transitions by bisection)."""
        times = np.linspace(0.0, self.period, _TIMES + 1)
        present = self.shadow_present(times)
        total = float(np.sum(np.diff(times)[present[:-1] & present[1:]]))
        transitions = np.nonzero(present[:-1] != present[1:])[0]
        if len(transitions) == 0:
            return total
        left, right = times[transitions], times[transitions + 1]
        inside_left = present[transitions]
        for _ in range(44):  # T / (_TIMES 2^44): far below the resolution of the period
            middle = 0.5 * (left + right)
            same = self.shadow_present(middle) == inside_left
            left = np.where(same, middle, left)
            right = np.where(same, right, middle)
        for index, left_end, right_end, flag in zip(
            transitions.tolist(), left.tolist(), right.tolist(), inside_left.tolist()
        ):
            total += (left_end - times[index]) if flag else (times[index + 1] - right_end)
        return total

    def shadow_present(self, times) -> np.ndarray:
        """Whether some section is shadowed at each of ``times`` [s]: gamma - epsilon < theta(x, t) <
        gamma + epsilon for some x in [0, L] (boolean array of the shape of ``times``, flattened).

        The question :meth:`shadowed_intervals` answers, without locating the crossings: a grid
        value inside the band, or a grid cell whose ends lie on opposite sides of it, decides; a
        cell with both ends on one side is halved (to depth 30) while the bounds on |d theta / dx|
        and |d^2 theta / dx^2| let the rotation enter the band between them, as in the search for
        crossings.
        """
        times = np.atleast_1d(np.asarray(times, dtype=float)).ravel()
        values = np.imag(self._grid_phasor[None, :] * np.exp(1j * self.response.frequency_rad_s * times[:, None]))
        if not np.all(np.isfinite(values)):
            raise ConvergenceError("shadow presence: non-finite rotation on the section grid")
        low, high = self.band
        present = np.any((values > low) & (values < high), axis=1)
        x, bound, curvature = self.sections, self._slope_bound, self._curvature_bound
        rows = np.repeat(np.arange(len(times)), len(x) - 1)
        left, right = np.tile(x[:-1], len(times)), np.tile(x[1:], len(times))
        value_left, value_right = values[:, :-1].ravel(), values[:, 1:].ravel()
        for depth in range(_MAX_SUBDIVISIONS + 1):
            through = ((value_left <= low) & (value_right >= high)) | ((value_left >= high) & (value_right <= low))
            present[rows[through]] = True
            below = (value_left <= low) & (value_right <= low)
            gap = np.where(below, 2.0 * low - value_left - value_right, value_left + value_right - 2.0 * high)
            nearest = np.where(
                below, low - np.maximum(value_left, value_right), np.minimum(value_left, value_right) - high
            )
            width = right - left
            hidden = ~present[rows] & ~through & (gap <= bound * width) & (nearest <= curvature * width**2 / 8.0)
            if depth == _MAX_SUBDIVISIONS or not np.any(hidden):
                break
            rows, left, right = rows[hidden], left[hidden], right[hidden]
            value_left, value_right = value_left[hidden], value_right[hidden]
            middle = 0.5 * (left + right)
            value_middle = self._signed_rotation_pairs(middle, times[rows])
            if not np.all(np.isfinite(value_middle)):
                raise ConvergenceError("shadow presence: non-finite rotation inside a section cell")
            present[rows[(value_middle > low) & (value_middle < high)]] = True
            rows = np.concatenate([rows, rows])
            left, right = np.concatenate([left, middle]), np.concatenate([middle, right])
            value_left = np.concatenate([value_left, value_middle])
            value_right = np.concatenate([value_middle, value_right])
        return present

    # ---- Fig. 11 frames ---------------------------------------------------------------------

    @property
    def frames(self) -> list[dict[str, Any]]:
        """The T_q / frame_count frames: time and shadowed x-intervals at each."""
        times = [k * self.period / self.frame_count for k in range(self.frame_count)]
        rows = self._shadowed_intervals_at(times)
        return [{"index": k, "time": t, "intervals": row} for k, (t, row) in enumerate(zip(times, rows))]

    @staticmethod
    def _longest_cyclic_run(flags: list[bool]) -> int:
        if all(flags):
            return len(flags)
        doubled, best, run = flags + flags, 0, 0
        for flag in doubled:
            run = run + 1 if flag else 0
            best = max(best, run)
        return min(best, len(flags))

    def frame_summary(self, frames: list[dict[str, Any]] | None = None) -> dict[str, Any]:
        """Frames showing a shadow and the frame-sampled span of the shadow (first to last frame)."""
        frames = self.frames if frames is None else frames
        flags = [bool(frame["intervals"]) for frame in frames]
        run = self._longest_cyclic_run(flags)
        return {
            "frames_with_shadow": int(sum(flags)),
            "longest_run_frames": run,
            "frame_span_periods": max(run - 1, 0) / self.frame_count,
        }

    # ---- output -------------------------------------------------------------------------------

    def summary(self) -> dict[str, Any]:
        """The scalar results (SI units; lengths also as fractions of L)."""
        length = self.length
        longest, where = self.longest_section_shadow
        max_length, max_time = self.max_shadowed_length
        innermost = self.innermost_shadowed_x
        return {
            "excitation_frequency_hz": self.response.frequency_hz,
            "period_s": self.period,
            "tip_elastic_amplification": self.response.tip_elastic_amplification,
            "modes_used": self.response.modes_used,
            "rotation": self.rotation,
            "shadowed": where is not None,
            "largest_rotation_amplitude_deg": math.degrees(self.largest_rotation_amplitude),
            "cant_angle_deg": degrees(self.cant_angle),
            "tolerance_deg": degrees(self.tolerance_angle),
            "max_shadowed_length_fraction": max_length / length,
            "max_shadowed_length_time_over_period": max_time / self.period,
            "peak_shadowed_length_fraction": self.peak_shadowed_length / length,
            "innermost_shadowed_x_over_l": None if innermost is None else innermost / length,
            "longest_section_shadow_s": longest,
            "longest_section_shadow_x_over_l": None if where is None else where / length,
            "tip_shadow_s": self.tip_shadow,
            "shadow_presence_s": self.shadow_presence,
        }

    def details(self) -> dict[str, Any]:
        frames = self.frames
        table = self.to_table()
        return {
            **self.frame_summary(frames),
            "sections": [dict(zip(table.names, row)) for row in table.rows()],
            "frames": [
                {
                    "index": frame["index"],
                    "time_s": frame["time"],
                    "time_over_period": frame["time"] / self.period,
                    "intervals_x_over_l": [[a / self.length, b / self.length] for a, b in frame["intervals"]],
                }
                for frame in frames
            ],
        }

    def to_table(self, points: int = 33) -> Table:
        """Amplitude, phase and shadow durations of sections along the truss."""
        x = np.linspace(0.0, self.length, points)
        amplitude, phase = self.amplitude_and_phase(x)
        longest, total = self.section_shadow_durations(x)
        return Table.of(
            [
                ("x_over_l", "", "position x/L"),
                ("amplitude_deg", "deg", "rotation amplitude A(x)"),
                ("phase_deg", "deg", "rotation phase psi(x)"),
                ("longest_shadow_s", "s", "longest single shadow of the section"),
                ("shadow_per_period_s", "s", "total shadow of the section per period"),
            ],
            [x / self.length, np.degrees(amplitude), np.degrees(phase), longest, total],
        )

    def shadow_table(self, points: int = 201) -> Table:
        """Every shadow interval of sections along the truss, in fractions of the period (Fig. 11)."""
        rows = []
        for fraction in np.linspace(0.0, 1.0, points):
            for start, stop in self.section_shadow_intervals(fraction * self.length):
                rows.append((fraction, start / self.period, stop / self.period))
        columns = list(zip(*rows)) if rows else [(), (), ()]
        return Table.of(
            [
                ("x_over_l", "", "section x/L"),
                ("shadow_start_over_period", "", "shadow start t/T_q"),
                ("shadow_end_over_period", "", "shadow end t/T_q (may exceed 1: wraps)"),
            ],
            [list(column) for column in columns],
        )

    def plot(self, ax: Any = None) -> Any:
        """Fig. 11: the shadowed region in the (t / T_q, x / L) plane."""
        return cross_plots.plot_cross_shadow(self, ax=ax)


def check_tolerance_angle(tolerance_angle: float, cant_angle: float) -> float:
    """``tolerance_angle`` as a float if 0 < epsilon < |gamma| [rad]."""
    tolerance_angle = validation.number(tolerance_angle, "tolerance_angle")
    if not 0 < tolerance_angle < abs(cant_angle):
        raise InputError(
            f"tolerance_angle = {math.degrees(tolerance_angle):.6g} deg: must be > 0 and < the cant angle "
            f"{math.degrees(abs(cant_angle)):.6g} deg",
            field="tolerance_angle",
            value=tolerance_angle,
            allowed=f"must be > 0 and < the cant angle {math.degrees(abs(cant_angle)):.6g} deg",
        )
    return float(tolerance_angle)


def shadow_tracking(
    array: SolarArray,
    response: TorsionalResponse,
    *,
    cant_angle: float,
    tolerance_angle: float = DEFAULT_TOLERANCE_ANGLE,
    rotation: Rotation = "total",
    frames: int = DEFAULT_FRAMES,
) -> CrossShadowHistory:
    """Track the shadows of a given torsional response (see :func:`cross_member_shadow_history`)."""
    check_rotation(rotation)
    tolerance_angle = check_tolerance_angle(tolerance_angle, cant_angle)
    frames = validation.integer(frames, "frames", 1, 10000)
    return CrossShadowHistory(array, response, rotation, float(cant_angle), tolerance_angle, frames)


def cross_member_shadow_history(
    array: SolarArray,
    *,
    amplitude: float = DEFAULT_AMPLITUDE,
    frequency_ratio: float = DEFAULT_FREQUENCY_RATIO,
    damping_ratio: float = DEFAULT_DAMPING_RATIO,
    tolerance_angle: float = DEFAULT_TOLERANCE_ANGLE,
    rotation: Rotation = "total",
    frames: int = DEFAULT_FRAMES,
    series_tolerance: float = 1e-6,
) -> CrossShadowHistory:
    """Cross-member shadowing during a forced torsional oscillation (Eqs. 21-23, Fig. 11).

    Parameters
    ----------
    array : SolarArray
        The array; its ``truss.cant_angle`` is gamma.
    amplitude : float, optional
        Base rotation amplitude theta_0 [rad], > 0 (Fig. 11: 5 deg).
    frequency_ratio : float, optional
        Excitation frequency as a fraction of the first torsional frequency, q / f_1 [-], > 0
        (Fig. 11: 0.95).
    damping_ratio : float, optional
        Modal damping ratio zeta [-] in (0, 1) (0.001).
    tolerance_angle : float, optional
        Shadow tolerance epsilon [rad], 0 < epsilon < |gamma| (Fig. 11: 0.5 deg).
    rotation : {"total", "elastic"}, optional
        Rotation compared with the band: in inertial space (default) or relative to the base.
    frames : int, optional
        Frames per period for the Fig. 11 snapshots (20).
    series_tolerance : float, optional
        Convergence tolerance of the modal series relative to theta_0 [-].

    Returns
    -------
    CrossShadowHistory

    Raises
    ------
    InputError
        Amplitude <= 0, damping outside (0, 1), frequency ratio <= 0, tolerance <= 0 or >= |gamma|,
        unknown rotation.

    Notes
    -----
    Thornton, Chini & Gulik (1995), "Shadowing Analysis": a section is shadowed while its
    rotation is in gamma +- epsilon.
    """
    gamma = array.truss.cant_angle
    check_rotation(rotation)
    check_tolerance_angle(tolerance_angle, gamma)
    frequency_ratio = validation.checked(frequency_ratio, "frequency_ratio", "positive")
    validation.checked(amplitude, "amplitude", "positive", "rad")
    response = torsional_response(
        array,
        amplitude=amplitude,
        frequency_hz=frequency_ratio * first_torsional_frequency_hz(array),
        damping_ratio=damping_ratio,
        tolerance=series_tolerance,
    )
    return shadow_tracking(
        array, response, cant_angle=gamma, tolerance_angle=tolerance_angle, rotation=rotation, frames=frames
    )
