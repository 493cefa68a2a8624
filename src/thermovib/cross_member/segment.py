"""Temperature of a rear-longeron segment under cross-member shadowing (Eq. 24) and its thermal moment (Eq. 28).

Thornton, Chini & Gulik (1995), "Thermal Analysis": each shadowed segment is isothermal (no axial
conduction, conservative) and obeys Eq. (24),

    rho c d dT/dt = alpha SHAD(t) q_s - 4 sigma epsilon T^4,

with SHAD(t) = 1 in sunlight and the width-averaged SHAD of the aligned members
(:func:`thermovib.geometry.shadow.member_shadow_factor`, 0.118 for SSF) while the section is in
the band gamma +- epsilon, and T(0) = T_0 = (alpha q_s / 4 sigma epsilon)^(1/4), the unshadowed
equilibrium. Earth infrared and albedo are neglected, as in the paper.

Two readings of "the temperature drop" are computed:

* the paper's: one period from T_0, starting at the section's first shadow;
* the periodic steady state reached when the oscillation persists: the fixed point of the
  one-period map T(t0) -> T(t0 + T_q), found by Brent's method. The cycle is judged periodic
  when |P(T) - T| < 1e-9 K; the number of periods to reach it from T_0 follows from the
  contraction factor P'(T*). The thermal time constant (about 1.4 h for SSF) is far longer than
  T_q, so the periodic cycle sits below T_0 by the time-averaged flux deficit, and swings by
  about the single-shadow drop.

Eq. (24) is separable over each constant-SHAD piece: the elapsed time is a closed-form
artanh/arctan expression, written in the increment of the deviation T - T_0 (well conditioned for
millikelvin drops) and inverted by a vectorised, safeguarded Newton iteration; if it does not
converge, :class:`~thermovib.errors.ConvergenceError` is raised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq

from thermovib import validation
from thermovib.config import STEFAN_BOLTZMANN, SolarArray
from thermovib.cross_member.tracking import CrossShadowHistory
from thermovib.errors import ConvergenceError, InputError
from thermovib.geometry.shadow import member_shadow_factor
from thermovib.parallel_member.thermal import sunlit_equilibrium_temperature, thermal_moment
from thermovib.plotting import cross_member as cross_plots
from thermovib.results import Result, Table

DEFAULT_SIGNIFICANCE = 0.01
"""Moment ratio below which a cross-member thermal moment is called insignificant [-]: 1 % of the
parallel-member thermal moment, which the paper shows produces only stable vibrations (Fig. 12)."""

_NEWTON_STEPS = 60
_PERIODIC_RESIDUAL = 1e-9  # K


def unshadowed_temperature(array: SolarArray) -> float:
    """T_0 = (alpha q_s / 4 sigma epsilon)^(1/4) [K]: a sunlit longeron in equilibrium (Eq. 24, SHAD = 1)."""
    return sunlit_equilibrium_temperature(array)


def _shadow_factor(array: SolarArray, shadow_factor: float | None) -> float:
    if shadow_factor is None:
        return member_shadow_factor(array)
    return validation.checked(shadow_factor, "shadow_factor", "shadow_factor")


def _pieces(intervals, period: float) -> list[tuple[float, bool]]:
    """One period from the first shadow entry as (duration, shadowed) pieces."""
    if not intervals:
        return [(period, False)]
    origin = intervals[0][0]
    pieces, cursor = [], 0.0
    for start, end in intervals:
        start, end = start - origin, end - origin
        if start > cursor:
            pieces.append((start - cursor, False))
        pieces.append((end - start, True))
        cursor = end
    if period > cursor:
        pieces.append((period - cursor, False))
    return pieces


def _check_intervals(intervals, period: float) -> list[tuple[float, float]]:
    period = validation.checked(period, "period", "positive", "s")
    checked = sorted((float(a), float(b)) for a, b in intervals)
    for (start, end), following in zip(checked, checked[1:] + [None]):
        if not (math.isfinite(start) and math.isfinite(end) and end > start):
            raise InputError(f"shadow interval ({start}, {end}) s: must have end > start", field="shadow_intervals")
        if following is not None and following[0] < end:
            raise InputError("shadow intervals: must not overlap", field="shadow_intervals")
    if checked and checked[-1][1] - checked[0][0] > period:
        raise InputError(f"shadow intervals span more than one period {period:.6g} s", field="shadow_intervals")
    return checked


class _Segment:
    """Eq. (24) for the deviation u = T - T_0 of one segment with a periodic shadow pattern.

    Within a piece of constant SHAD, Eq. (24) reads C dT/dt = E (T_e^4 - T^4) with C = rho c d,
    E = 4 sigma epsilon and T_e the equilibrium of that SHAD (T_0 sunlit, T_r,eq shadowed), so
    the time to go from T_1 to T_2 = T_1 + delta is in closed form,

        t = C / (4 E T_e^3) [ln|(T_e + T) / (T_e - T)| + 2 arctan(T / T_e)] between T_1 and T_2,

    written in the increment delta and the distance w_1 = T_1 - T_e from the equilibrium,

        t(delta) = C / (4 E T_e^3) [log1p(delta / (2 T_e + w_1)) - log1p(delta / w_1)
                   + 2 arctan(delta T_e / (T_e^2 + T_1 (T_1 + delta)))],

    which is free of cancellation for millikelvin increments on ~300 K. It is inverted for delta
    by a vectorised, safeguarded Newton iteration (dt/d delta = 1 / (dT/dt)).
    """

    def __init__(self, array: SolarArray, intervals, period: float, shadow_factor: float):
        self.capacity = array.longeron_heat_capacity
        self.emission = 4.0 * STEFAN_BOLTZMANN * array.longeron.emissivity
        self.absorbed = array.longeron.absorptivity * array.sun.flux
        self.reference = unshadowed_temperature(array)
        self.shadow_factor = shadow_factor
        self.shadowed_deviation = sunlit_equilibrium_temperature(array, shadow_factor=shadow_factor) - self.reference
        self.pieces = _pieces(intervals, period)
        self.period = period

    def rate(self, deviation, shadowed: bool):
        """du/dt [K/s] of Eq. (24) at the deviation u [K]."""
        # alpha q_s (SHAD - 1) - 4 sigma eps [(T0 + u)^4 - T0^4], expanded to avoid cancellation.
        reference = self.reference
        quartic = deviation * (
            4 * reference**3 + deviation * (6 * reference**2 + deviation * (4 * reference + deviation))
        )
        deficit = self.absorbed * (self.shadow_factor - 1.0) if shadowed else 0.0
        return (deficit - self.emission * quartic) / self.capacity

    def elapsed_time(self, deviation: float, increment, shadowed: bool):
        """Time [s] for Eq. (24) to take the deviation from ``deviation`` to ``deviation + increment`` [K]."""
        equilibrium_deviation = self.shadowed_deviation if shadowed else 0.0
        equilibrium = self.reference + equilibrium_deviation
        distance = deviation - equilibrium_deviation
        start = self.reference + deviation
        increment = np.asarray(increment, dtype=float)
        bracket = (
            np.log1p(increment / (2.0 * equilibrium + distance))
            - np.log1p(increment / distance)
            + 2.0 * np.arctan(increment * equilibrium / (equilibrium**2 + start * (start + increment)))
        )
        return self.capacity / (4.0 * self.emission * equilibrium**3) * bracket

    def advance(self, deviation: float, durations, shadowed: bool) -> np.ndarray:
        """Deviations [K] after each of ``durations`` [s] of one constant-SHAD piece from ``deviation`` [K].

        Raises
        ------
        ConvergenceError
            If the Newton iteration does not converge.
        """
        durations = np.asarray(durations, dtype=float)
        equilibrium_deviation = self.shadowed_deviation if shadowed else 0.0
        distance = deviation - equilibrium_deviation
        if distance == 0.0:
            return np.full(durations.shape, float(deviation))
        # The deviation relaxes monotonically towards the equilibrium, never reaching it:
        # the increment lies strictly between 0 and -distance.
        limit = -distance
        initial_rate = float(self.rate(deviation, shadowed))
        increment = np.clip(initial_rate * durations, min(0.0, 0.5 * limit), max(0.0, 0.5 * limit))
        scale = max(abs(deviation), abs(distance))
        change = np.full(durations.shape, np.inf)
        for _ in range(_NEWTON_STEPS):
            residual = self.elapsed_time(deviation, increment, shadowed) - durations
            step = residual * self.rate(deviation + increment, shadowed)
            proposal = increment - step
            # Stay strictly inside (0, -distance): halve towards the violated end instead.
            outside = (proposal / limit <= 0.0) | (proposal / limit >= 1.0)
            boundary = np.where(proposal / limit <= 0.0, 0.0, limit)
            proposal = np.where(outside, 0.5 * (increment + boundary), proposal)
            if not np.all(np.isfinite(proposal)):
                raise ConvergenceError("Eq. (24) closed form: non-finite Newton iterate")
            change = np.abs(proposal - increment)
            increment = proposal
            if np.all(change <= 4.0 * np.finfo(float).eps * scale):
                return deviation + increment
        raise ConvergenceError(
            f"Eq. (24) closed form: Newton iteration did not converge in {_NEWTON_STEPS} steps "
            f"(last change {float(np.max(change)):.3g} K)"
        )

    def period_map(self, deviation: float, dense: bool = False):
        """Deviation after one period from ``deviation`` at the first entry; optionally the history."""
        times, values, clock = [0.0], [deviation], 0.0
        for duration, shadowed in self.pieces:
            if duration <= 0:
                continue
            if dense:
                local = np.linspace(0.0, duration, max(int(200 * duration / self.period), 8))[1:]
                history = self.advance(deviation, local, shadowed)
                times += list(clock + local)
                values += list(history)
                deviation = float(history[-1])
            else:
                deviation = float(self.advance(deviation, [duration], shadowed)[0])
            clock += duration
        return deviation, (np.array(times), np.array(values))


@dataclass(frozen=True)
class SegmentTemperature(Result):
    """Temperature of one periodically shadowed segment (Eq. 24).

    Times are measured from the segment's first shadow entry. Deviations are T - T_0 [K].

    Attributes
    ----------
    array : SolarArray
    initial_temperature : float
        T_0 [K], the unshadowed equilibrium.
    shadow_factor : float
        SHAD while shadowed [-].
    period : float
        Period of the shadow pattern [s].
    shadow_intervals : tuple
        (t_start, t_end) [s] within one period, first entry at t = 0.
    first_period_time, first_period_deviation : numpy.ndarray
        The first period from T_0 [s], [K].
    periodic_time, periodic_deviation : numpy.ndarray
        One period of the periodic steady state [s], [K].
    contraction : float
        Derivative of the one-period map at the periodic state [-].
    periodic_residual : float
        |P(T*) - T*| [K].
    """

    array: SolarArray = field(repr=False)
    initial_temperature: float
    shadow_factor: float
    period: float
    shadow_intervals: tuple
    first_period_time: np.ndarray = field(repr=False)
    first_period_deviation: np.ndarray = field(repr=False)
    periodic_time: np.ndarray = field(repr=False)
    periodic_deviation: np.ndarray = field(repr=False)
    contraction: float
    periodic_residual: float

    @property
    def shadow_duration(self) -> float:
        """Total shadow per period [s]."""
        return sum(end - start for start, end in self.shadow_intervals)

    @property
    def temperature_drop(self) -> float:
        """Largest drop below T_0 during the first period from T_0 [K] (the paper's reading)."""
        return float(-np.min(self.first_period_deviation))

    @property
    def periodic_mean_drop(self) -> float:
        """T_0 minus the time-mean temperature of the periodic cycle [K] (a slow, static offset)."""
        deviation, time = self.periodic_deviation, self.periodic_time
        return float(-np.trapezoid(deviation, time) / (time[-1] - time[0]))

    @property
    def periodic_swing(self) -> float:
        """Peak-to-peak temperature swing within the periodic cycle [K] (the oscillating part)."""
        return float(np.max(self.periodic_deviation) - np.min(self.periodic_deviation))

    def periods_to_periodic(self, tolerance: float = 0.01) -> int:
        """Periods from T_0 until the start-of-period temperature is within ``tolerance`` of the cycle's offset.

        From the linear contraction |u_k - u*| = |u*| rho^k, rho = :attr:`contraction`.
        """
        if not 0 < tolerance < 1:
            raise InputError(f"tolerance = {tolerance!r}: must be in (0, 1)", field="tolerance", value=tolerance)
        if self.periodic_deviation[0] == 0 or not 0 < self.contraction < 1:
            return 0
        return int(math.ceil(math.log(tolerance) / math.log(self.contraction)))

    def summary(self) -> dict[str, Any]:
        return {
            "initial_temperature_k": self.initial_temperature,
            "shadow_factor": self.shadow_factor,
            "period_s": self.period,
            "shadow_per_period_s": self.shadow_duration,
            "temperature_drop_k": self.temperature_drop,
            "periodic_mean_drop_k": self.periodic_mean_drop,
            "periodic_swing_k": self.periodic_swing,
            "periodic_contraction_per_period": self.contraction,
            "periodic_residual_k": self.periodic_residual,
        }

    def to_table(self) -> Table:
        return Table.of(
            [
                ("time_s", "s", "time from the first shadow"),
                ("deviation_k", "K", "T - T_0 over the first period from T_0"),
            ],
            [self.first_period_time, self.first_period_deviation],
        )


def segment_temperature(
    array: SolarArray, shadow_intervals, period: float, *, shadow_factor: float | None = None
) -> SegmentTemperature:
    """Eq. (24) for a segment shadowed during ``shadow_intervals`` of every ``period``.

    Parameters
    ----------
    array : SolarArray
    shadow_intervals : sequence of (float, float)
        Shadow intervals (t_start, t_end) [s] within one period (non-overlapping).
    period : float
        Period of the pattern [s].
    shadow_factor : float, optional
        SHAD while shadowed [-]; default the aligned width-averaged value of
        :func:`~thermovib.geometry.shadow.member_shadow_factor` (Eq. 4, Fig. 3).

    Returns
    -------
    SegmentTemperature

    Raises
    ------
    ConvergenceError
        If the integration fails, disagrees with a tighter tolerance, or the periodic state
        cannot be bracketed.
    """
    intervals = _check_intervals(shadow_intervals, period)
    shad = _shadow_factor(array, shadow_factor)
    origin = intervals[0][0] if intervals else 0.0
    relative = tuple((start - origin, end - origin) for start, end in intervals)
    segment = _Segment(array, intervals, period, shad)
    _, (first_time, first_deviation) = segment.period_map(0.0, dense=True)

    if not intervals:
        periodic, contraction, residual = 0.0, 0.0, 0.0
    else:
        lowest = segment.shadowed_deviation

        def residual_at(deviation: float) -> float:
            return segment.period_map(deviation)[0] - deviation

        if not (residual_at(0.0) < 0 < residual_at(lowest)):
            raise ConvergenceError(
                "periodic segment temperature not bracketed between T_0 and the shadowed equilibrium"
            )
        periodic = brentq(residual_at, lowest, 0.0, xtol=1e-13, rtol=1e-13, maxiter=200)
        residual = abs(residual_at(periodic))
        if residual > _PERIODIC_RESIDUAL:
            raise ConvergenceError(
                f"periodic segment temperature: residual {residual:.3g} K > {_PERIODIC_RESIDUAL:g} K"
            )
        step = 1e-4 * max(abs(periodic), 1e-3)
        contraction = (segment.period_map(periodic + step)[0] - segment.period_map(periodic - step)[0]) / (2 * step)
    _, (periodic_time, periodic_deviation) = segment.period_map(periodic, dense=True)
    return SegmentTemperature(
        array=array,
        initial_temperature=segment.reference,
        shadow_factor=shad,
        period=float(period),
        shadow_intervals=relative,
        first_period_time=first_time,
        first_period_deviation=first_deviation,
        periodic_time=periodic_time,
        periodic_deviation=periodic_deviation,
        contraction=float(contraction),
        periodic_residual=float(residual),
    )


def _first_period_drop(array: SolarArray, shadow_intervals, period: float, shadow_factor: float) -> float:
    """:attr:`SegmentTemperature.temperature_drop` [K] without the periodic state (Eq. 24)."""
    segment = _Segment(array, _check_intervals(shadow_intervals, period), period, shadow_factor)
    _, (_, first_deviation) = segment.period_map(0.0, dense=True)
    return float(-np.min(first_deviation))


# --------------------------------------------------------------------------------------------
# Cross-member shadowing: the worst section and the thermal moment it could produce
# --------------------------------------------------------------------------------------------


def parallel_member_temperature_difference(array: SolarArray, shadow_factor: float | None = None) -> float:
    """T_0 - T_r,eq [K]: front/rear difference of a fully, permanently shadowed rear longeron (Eq. 26 at rest).

    The reference against which the cross-member gradient is judged.
    """
    shad = _shadow_factor(array, shadow_factor)
    return unshadowed_temperature(array) - sunlit_equilibrium_temperature(array, shadow_factor=shad)


@dataclass(frozen=True)
class ShadowedSegmentTemperature(Result):
    """Eq. (24) for the cross-shadowed rear longeron and the Eq. (28) moment it could produce.

    Attributes
    ----------
    array : SolarArray
    history : CrossShadowHistory
        The shadow tracking it was computed from.
    worst : SegmentTemperature
        The section with the longest shadow per period.
    worst_x : float
        Its position [m].
    profile_x : numpy.ndarray
        Sections ever shadowed [m].
    profile_drop : numpy.ndarray
        First-period drop at those sections [K].
    significance : float
        Moment ratio below which the moment is called insignificant [-].
    """

    array: SolarArray = field(repr=False)
    history: CrossShadowHistory = field(repr=False)
    worst: SegmentTemperature
    worst_x: float
    profile_x: np.ndarray = field(repr=False)
    profile_drop: np.ndarray = field(repr=False)
    significance: float = DEFAULT_SIGNIFICANCE

    @property
    def initial_temperature(self) -> float:
        return self.worst.initial_temperature

    @property
    def max_temperature_drop(self) -> float:
        """Largest first-period drop of any section [K]."""
        return float(max(self.worst.temperature_drop, np.max(self.profile_drop, initial=0.0)))

    @property
    def thermal_moment(self) -> float:
        """Eq. (28) moment of the front/rear difference equal to the drop [N m]."""
        return float(thermal_moment(self.array, self.max_temperature_drop))

    @property
    def oscillating_thermal_moment(self) -> float:
        """Eq. (28) moment of the periodic swing of the worst section [N m]."""
        return float(thermal_moment(self.array, self.worst.periodic_swing))

    @property
    def periodic_offset_moment(self) -> float:
        """Eq. (28) moment of the periodic mean drop of the worst section [N m] (static, not oscillating)."""
        return float(thermal_moment(self.array, self.worst.periodic_mean_drop))

    @property
    def parallel_member_moment(self) -> float:
        """Eq. (28) moment of the parallel-member difference :func:`parallel_member_temperature_difference` [N m]."""
        return float(
            thermal_moment(self.array, parallel_member_temperature_difference(self.array, self.worst.shadow_factor))
        )

    @property
    def moment_ratio(self) -> float:
        """Largest of the two cross-member moments over the parallel-member moment [-]."""
        return max(self.thermal_moment, self.oscillating_thermal_moment) / self.parallel_member_moment

    def tip_deflection_bound(self, moment: float) -> float:
        """Static tip deflection if ``moment`` [N m] acted at once on every section ever shadowed [m].

        Cantilever curvature M / EI over [x_in, L]: w(L) = M (L - x_in)^2 / (2 EI), an upper bound
        since at any instant only a ~10 % L segment is shadowed.
        """
        innermost = self.history.innermost_shadowed_x
        if innermost is None:
            return 0.0
        truss = self.array.truss
        return moment * (truss.length - innermost) ** 2 / (2.0 * truss.flexural_stiffness)

    @property
    def can_drive_vibrations(self) -> bool:
        """Whether the cross-member thermal moment reaches ``significance`` of the parallel-member one."""
        return self.moment_ratio >= self.significance

    def summary(self) -> dict[str, Any]:
        worst = self.worst
        length = self.history.length
        return {
            "initial_temperature_k": self.initial_temperature,
            "shadow_factor": worst.shadow_factor,
            "max_temperature_drop_k": self.max_temperature_drop,
            "worst_section_x_over_l": self.worst_x / length,
            "worst_section_shadow_per_period_s": worst.shadow_duration,
            "periodic_mean_drop_k": worst.periodic_mean_drop,
            "periodic_swing_k": worst.periodic_swing,
            "periodic_residual_k": worst.periodic_residual,
            "periodic_contraction_per_period": worst.contraction,
            "periods_to_periodic_1pct": worst.periods_to_periodic(0.01),
            "time_to_periodic_1pct_s": worst.periods_to_periodic(0.01) * worst.period,
            "periodic_offset_moment_n_m": self.periodic_offset_moment,
            "thermal_moment_n_m": self.thermal_moment,
            "oscillating_thermal_moment_n_m": self.oscillating_thermal_moment,
            "parallel_member_moment_n_m": self.parallel_member_moment,
            "moment_ratio": self.moment_ratio,
            "tip_deflection_bound_m": self.tip_deflection_bound(self.thermal_moment),
            "parallel_member_tip_deflection_m": self.parallel_member_moment
            * self.array.truss.length**2
            / (2.0 * self.array.truss.flexural_stiffness),
            "significance": self.significance,
            "can_drive_vibrations": self.can_drive_vibrations,
        }

    def details(self) -> dict[str, Any]:
        table = self.to_table()
        return {"drop_profile": [dict(zip(table.names, row)) for row in table.rows()]}

    def to_table(self) -> Table:
        """First-period temperature drop along the shadowed sections."""
        length = self.history.length
        return Table.of(
            [("x_over_l", "", "section x/L"), ("drop_k", "K", "largest drop below T_0 in the first period")],
            [self.profile_x / length, self.profile_drop],
        )

    def plot(self, ax: Any = None) -> Any:
        """Temperature of the worst section: first period from T_0 and the periodic cycle."""
        return cross_plots.plot_segment_temperature(self, ax=ax)


def shadowed_segment_temperature(
    history: CrossShadowHistory,
    *,
    shadow_factor: float | None = None,
    sections: int = 17,
    significance: float = DEFAULT_SIGNIFICANCE,
) -> ShadowedSegmentTemperature:
    """Eq. (24) along a cross-shadowed rear longeron, and whether its moment can matter (Eq. 28).

    Parameters
    ----------
    history : CrossShadowHistory
        From :func:`thermovib.cross_member.tracking.cross_member_shadow_history`.
    shadow_factor : float, optional
        SHAD while shadowed; default :func:`~thermovib.geometry.shadow.member_shadow_factor`.
    sections : int, optional
        Sections between the innermost shadowed one and L for the drop profile (>= 2).
    significance : float, optional
        Moment ratio (cross / parallel member) from which the moment is deemed able to drive
        vibrations [-], in (0, 1).

    Returns
    -------
    ShadowedSegmentTemperature

    Notes
    -----
    The worst section is the one with the longest single shadow (a section whose amplitude is
    gamma + epsilon); its shadow per period is also the longest.
    """
    array = history.array
    sections = validation.integer(sections, "sections", 2, 10000)
    significance = validation.checked(significance, "significance", "damping")
    _, worst_x = history.longest_section_shadow
    if worst_x is None:
        worst_x = array.truss.length
    worst = segment_temperature(
        array, history.section_shadow_intervals(worst_x), history.period, shadow_factor=shadow_factor
    )
    innermost = history.innermost_shadowed_x
    if innermost is None:
        profile_x, profile_drop = np.array([]), np.array([])
    else:
        profile_x = np.linspace(innermost, array.truss.length, sections)
        shad = _shadow_factor(array, shadow_factor)
        profile_drop = np.array(
            [_first_period_drop(array, history.section_shadow_intervals(x), history.period, shad) for x in profile_x]
        )
    return ShadowedSegmentTemperature(
        array, history, worst, float(worst_x), profile_x, profile_drop, float(significance)
    )
