"""Sentences that state an analysis's outcome, worded from its computed numbers.

Kept out of the physics modules: the analyses return numbers and verdicts (booleans); the
report and the command-line interface word them.
"""

from __future__ import annotations

from thermovib.cross_member.segment import ShadowedSegmentTemperature


def cross_member_conclusion(result: ShadowedSegmentTemperature) -> str:
    """Whether cross-member shadowing can drive vibrations, with the numbers that decide it."""
    verdict = "can" if result.can_drive_vibrations else "cannot"
    worst = result.worst
    periods = worst.periods_to_periodic(0.01)
    return (
        f"cross-member shadowing {verdict} drive thermally induced vibrations: the largest drop is "
        f"{result.max_temperature_drop:.3g} K over a {result.history.longest_section_shadow[0]:.3g} s shadow, "
        f"giving M_T = {result.thermal_moment:.3g} N m (Eq. 28), {100 * result.moment_ratio:.3g} % of the "
        f"parallel-member moment {result.parallel_member_moment:.3g} N m (threshold {100 * result.significance:.3g} %); "
        f"if the oscillation persisted for {periods} periods ({periods * worst.period / 3600:.3g} h) the segment "
        f"would settle {worst.periodic_mean_drop:.3g} K below T_0, a slow static bending "
        f"({result.periodic_offset_moment:.3g} N m), while its oscillating swing stays {worst.periodic_swing:.3g} K"
    )
