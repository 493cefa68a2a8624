"""Sentences that state an analysis's outcome, worded from its computed numbers.

Kept out of the physics modules: the analyses return numbers and verdicts (booleans); the
report and the command-line interface word them. Nothing here is worded in advance: every
"stable", "grows" or "decays" follows from a computed sign or comparison.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from thermovib.config import SolarArray
from thermovib.cross_member.segment import ShadowedSegmentTemperature
from thermovib.cross_member.tracking import CrossShadowHistory
from thermovib.parallel_member.reduction import FREQUENCY_TOLERANCE, PRELOAD_CAUSE

RATE_AGREEMENT = 0.1
"""Largest relative difference of the fitted vibration rate from Eq. (34)'s prediction stated
without a caveat (the full report's runs agree to 1e-5; --quick's 300 s at rtol 1e-6 may not)."""

PRELOAD_TOLERANCE = 0.01
"""Relative difference of a stated P from 2 b F_x above which the report and the commands warn."""


def unshadowed_reason(
    history: CrossShadowHistory, amplitude_deg: float, frequency_ratio: float, damping_ratio: float
) -> str:
    """Why a history with no shadowed section (:attr:`CrossShadowHistory.shadowed` False) has no segment temperature."""
    return (
        f"no section is ever shadowed: the largest rotation amplitude along the truss, "
        f"{math.degrees(history.largest_rotation_amplitude):.4g} deg (base rotation {amplitude_deg:.4g} deg at "
        f"{frequency_ratio:.4g} f_1, zeta = {damping_ratio:.3g}), never reaches the band gamma +- epsilon = "
        f"{math.degrees(history.cant_angle):.4g} +- {math.degrees(history.tolerance_angle):.4g} deg, so the "
        "cross-member shadow cannot drive vibrations here"
    )


def cross_member_conclusion(result: ShadowedSegmentTemperature) -> str:
    """Whether cross-member shadowing can drive vibrations, with the numbers that decide it."""
    verdict = "can" if result.can_drive_vibrations else "cannot"
    worst = result.worst
    periods = worst.periods_to_periodic(0.01)
    return (
        f"cross-member shadowing {verdict} drive thermally induced vibrations: the largest drop is "
        f"{_g(result.max_temperature_drop, 3)} K over a {_g(result.history.longest_section_shadow[0], 3)} s shadow, "
        f"giving M_T = {_g(result.thermal_moment, 3)} N m (Eq. 28), {_g(100 * result.moment_ratio, 3)} % of the "
        f"parallel-member moment {_g(result.parallel_member_moment, 3)} N m (threshold {100 * result.significance:.3g} %); "
        f"if the oscillation persisted for {periods} periods ({_g(periods * worst.period / 3600, 3)} h) the segment "
        f"would settle {_g(worst.periodic_mean_drop, 3)} K below T_0, a slow static bending "
        f"({_g(result.periodic_offset_moment, 3)} N m), while its oscillating swing stays {_g(worst.periodic_swing, 3)} K"
    )


def _g(value: float, digits: int) -> str:
    """``value`` to ``digits`` significant figures, with no "-0" for a zero."""
    text = f"{value:.{digits}g}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _angles(values: Sequence[float]) -> str:
    return ", ".join(f"{value:g}" for value in values) + " deg"


def _which_flutter(points: Sequence[Any]) -> str:
    """The unstable points, grouped by damping ratio: "zeta = 0.0002 at theta_s = 5, 10 deg; ..."."""
    groups: dict[float, list[float]] = {}
    for point in points:
        if not point.stable:
            groups.setdefault(point.damping_ratio, []).append(math.degrees(point.solar_angle))
    return "; ".join(f"zeta = {zeta:g} at theta_s = {_angles(angles)}" for zeta, angles in groups.items())


def points_statement(points: Sequence[Any], where: str) -> str:
    """Which points of a stability map flutter and which do not, and whether their vibration grows or decays."""
    total = len(points)
    unstable = [point for point in points if not point.stable]
    growing = sum(1 for point in points if math.isfinite(point.growth_rate) and point.growth_rate > 0)
    decaying = sum(1 for point in points if math.isfinite(point.growth_rate) and point.growth_rate <= 0)
    if not unstable:
        head = f"{where}: stable at all {total} points (eta < eta_cr)"
    elif len(unstable) == total:
        head = f"{where}: THERMAL FLUTTER at all {total} points (eta >= eta_cr)"
    else:
        head = (
            f"{where}: THERMAL FLUTTER at {len(unstable)} of {total} points ({_which_flutter(points)}), "
            f"stable at the other {total - len(unstable)}"
        )
    return f"{head}; the vibration grows at {growing} and decays at {decaying} of them"


def flutter_verdict(fig12: Any, operating: Any) -> str:
    """The outcome of the two stability maps of the report (gamma = 0 and the case's cant angle).

    Where the single-mode omega_0 is off the exact first flexural frequency by more than
    :data:`~thermovib.parallel_member.reduction.FREQUENCY_TOLERANCE`, the verdict says so: every
    margin inherits that error (near buckling omega_0 can be several times the exact frequency).
    """
    smallest = min(fig12.points, key=lambda point: point.margin)
    margin = "unbounded" if not math.isfinite(smallest.margin) else f"{smallest.margin:.4g}"
    reduction = fig12.reduction
    caveat = (
        ""
        if abs(reduction.frequency_error) <= FREQUENCY_TOLERANCE
        else f" These margins rest on the single-mode omega_0 of Eq. (31a), {100 * reduction.frequency_error:+.3g} % "
        f"off the exact first flexural frequency ({reduction.omega0_rad_s / (2 * math.pi):.4g} Hz against "
        f"{reduction.first_flexural_hz:.4g} Hz): kappa and every margin inherit that error."
    )
    return (
        points_statement(fig12.points, "Fig. 12 points (gamma = 0)")
        + f"; smallest margin eta_cr/eta = {margin} at theta_s = {math.degrees(smallest.solar_angle):.3g} deg, "
        f"zeta = {smallest.damping_ratio:.3g}. "
        + points_statement(
            operating.points, f"At the case's cant angle of {math.degrees(operating.cant_angle):.4g} deg"
        )
        + "."
        + caveat
    )


def response_verdict(summary: dict[str, Any]) -> str:
    """The time-domain outcome, "grows" or "decays" from the sign of the fitted rate."""
    rate = summary["fitted_rate_per_s"]
    predicted = summary["predicted_rate_per_s"]
    if rate is None or not math.isfinite(rate):
        trend = "shows no fitted vibration rate"
        omega0 = summary.get("omega0_rad_s")
        if omega0 is not None and math.isfinite(omega0) and omega0 > 0:
            period = 2.0 * math.pi / omega0
            # The envelope fit needs five extrema of U - U_qs, 2.5 periods (envelope_rate).
            trend += (
                f": the record, {summary['duration_s']:.4g} s, is shorter than the 2.5 periods of 2 pi / omega_0 = "
                f"{period:.4g} s the fit needs"
                if summary["duration_s"] < 2.5 * period
                else ": its vibratory part has too few extrema to fit an envelope"
            )
    else:
        trend = f"{'grows' if rate > 0 else 'decays'} at {rate:.4g} 1/s"
    predicted_text = (
        "" if predicted is None or not math.isfinite(predicted) else f" (Eq. 34 predicts {predicted:.4g} 1/s)"
    )
    error = summary.get("rate_error")
    if error is not None and math.isfinite(error) and abs(error) > RATE_AGREEMENT:
        predicted_text += (
            f", {100 * abs(error):.2g} % apart: this record does not resolve the rate (a longer duration or a "
            "tighter integrator tolerance would)"
        )
    return (
        f"{summary['duration_s']:.4g} s after a night-to-day transition at theta_s = {summary['solar_angle_deg']:.3g} "
        f"deg (radiation model) the tip is displaced {1e3 * summary['final_tip_displacement_m']:.3g} mm "
        f"(quasi-static part {1e3 * summary['final_quasi_static_m']:.3g} mm) and the vibration {trend}{predicted_text}."
    )


def preload_warning(array: SolarArray) -> str | None:
    """A stated P more than 1 % off the blankets' pull 2 b F_x, worded; None otherwise."""
    pull = array.blanket.total_tension
    difference = array.truss.axial_load / pull - 1.0
    if array.preload != "stated" or abs(difference) <= PRELOAD_TOLERANCE:
        return None
    return (
        f"truss.axial_load = {array.truss.axial_load:.6g} N differs from the blankets' pull "
        f"2 b F_x = {pull:.6g} N by {100 * difference:+.1f} %; the truss is then not in equilibrium "
        f'with the blankets (write axial_load = "equilibrium" in the case file for P = 2 b F_x)'
    )


def critical_omega0_warning(found: Any) -> str | None:
    """The single-mode omega_0 of the design at a critical value more than 1 % off its exact frequency, worded.

    ``found`` is a :class:`~thermovib.design.critical.CriticalValue`; None if its omega_0 is within
    :data:`FREQUENCY_TOLERANCE` or there is no crossing. Names a stated preload off the blankets'
    pull at that design as the cause (as :func:`reduction_warning`).
    """
    error = found.omega0_error_at_critical
    if error is None or abs(error) <= FREQUENCY_TOLERANCE:
        return None
    text = (
        f"at the critical {found.parameter} the single-mode omega_0 (Eq. 31a) is {100 * error:+.1f} % off the "
        "exact first flexural frequency; the critical value inherits that error"
    )
    design = found.array
    if found.parameter in design.values():
        design = design.replace(**{found.parameter: found.critical_value})
    if preload_warning(design) is None:
        return text
    pull = design.blanket.total_tension
    return (
        f"{text}. It comes from the stated preload: there P = {design.truss.axial_load:.6g} N and the blankets "
        f'pull 2 b F_x = {pull:.6g} N, and {PRELOAD_CAUSE} (write axial_load = "equilibrium" in the case file '
        "for P = 2 b F_x)"
    )


def reduction_warning(reduction: Any, *, pull_option: str | None = None) -> str | None:
    """The single-mode omega_0 (Eq. 31) more than 1 % off the exact first flexural frequency, worded; or None.

    Where the reduction uses Eq. (31b) as printed, its array states a preload off the blankets'
    pull and 2 b F_x in the blanket term would bring omega_0 within the tolerance, the warning
    names that cause and gives that omega_0; ``pull_option`` is how the caller's user asks for it
    (e.g. ``"--blanket-force pull"``), None where the caller has no such option.
    """
    if abs(reduction.frequency_error) <= FREQUENCY_TOLERANCE:
        return None
    text = (
        f"the single-mode omega_0 = {reduction.omega0_rad_s:.6g} rad/s differs from the exact first "
        f"flexural frequency {reduction.first_flexural_omega_rad_s:.6g} rad/s by "
        f"{100 * reduction.frequency_error:+.1f} %; kappa and the flutter margin inherit that error"
    )
    pulled = reduction.blanket_pull_omega0_rad_s
    error = pulled / reduction.first_flexural_omega_rad_s - 1.0
    if reduction.blanket_force != "printed" or preload_warning(reduction.array) is None:
        return text
    if not abs(error) <= FREQUENCY_TOLERANCE:  # not the preload's doing (user shapes): no remedy to give
        return text
    off = "the exact frequency to rounding" if abs(error) < 1e-9 else f"{100 * error:+.2g} % off"
    remedy = (
        f"{pull_option} puts 2 b F_x there: omega_0 = {pulled:.6g} rad/s, {off}"
        if pull_option is not None
        else f"with 2 b F_x there omega_0 = {pulled:.6g} rad/s, {off}; this command uses Eq. (31b) as printed, "
        'and axial_load = "equilibrium" in the case file gives P = 2 b F_x'
    )
    return f"{text}, and the verdicts may change: it comes from the stated preload, and {PRELOAD_CAUSE} ({remedy})"
