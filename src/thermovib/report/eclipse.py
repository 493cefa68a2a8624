"""Report step: the eclipse exit of the case's orbit (beyond the paper)."""

from __future__ import annotations

import math
from typing import Any

from thermovib.config import SolarArray
from thermovib.errors import InputError
from thermovib.parallel_member.eclipse_exit import eclipse_exit
from thermovib.report.html import escape, number
from thermovib.report.model import Figure, Section, options_of


def eclipse_exit_step(array: SolarArray, context: dict[str, Any]) -> Section:
    """The linear coupled response through the real sunrise of the case's orbit, against an instant sunrise."""
    title = "Eclipse exit: the coupled response through the real sunrise (beyond the paper)"
    # The sunrise temperature of the case's orbit, which the environment step has solved for.
    start = context.get("environment", {}).get("front_end_of_eclipse_temperature_k")
    start = start if start is not None and math.isfinite(start) else None
    options = options_of(context)
    try:
        # The time-domain section's point (theta_s, zeta, gamma = 0), so the two sunrises compare;
        # rtol 1e-7: amplitudes to ~1e-7, far below what the section shows.
        result = eclipse_exit(
            array,
            rtol=1e-7,
            initial_temperature=start,
            solar_angle=math.radians(options.response_solar_angle_deg),
            damping_ratio=options.response_damping_ratio,
            cant_angle=0.0,
        )
    except InputError as error:  # no umbra on the case's orbit: no sunrise
        reason = str(error)
        return Section(
            "eclipse_exit",
            title,
            {"applicable": False, "reason": reason},
            html=f"<p>Not applicable: {escape(reason)}.</p>",
        )
    data = {"applicable": True, **result.summary()}
    vibration, step = (number(1e6 * data[key], 4) for key in ("vibratory_amplitude_m", "step_vibratory_amplitude_m"))
    moment, step_moment = (number(data[key], 4) for key in ("peak_root_moment_n_m", "step_peak_root_moment_n_m"))
    body = (
        f"<p>The case's orbit, {number(data['altitude_km'], 5)} km at &beta; = {number(data['beta_deg'], 4)} deg "
        f"({escape(data['environment_set'])} environment): the umbra lasts {number(data['eclipse_duration_s'] / 60, 4)} min "
        f"and the sun takes {number(data['penumbra_duration_s'], 4)} s to emerge from the Earth's limb (conical shadow, "
        f"thermovib.environment.eclipse). Starting at {number(data['sunrise_temperature_k'], 5)} K, the linear model of Eq. 33 "
        f"driven by the emerging sun at &theta;<sub>s</sub> = {number(data['solar_angle_deg'], 3)} deg (&zeta; = "
        f"{number(data['damping_ratio'], 3)}, &gamma; = {number(data['cant_angle_deg'], 3)} deg, as the time-domain "
        "section) leaves a vibration of "
        f"{vibration} &micro;m at the tip against {step} "
        f"&micro;m after an instant sunrise: a ratio of {number(data['amplitude_ratio'], 4)} (the emergence rate "
        "weighted by the free vibration, the oscillatory root &lambda; of Eq. 34, predicts "
        f"{number(data['predicted_amplitude_ratio'], 4)}). Amplitudes are fitted in the window, apart from the "
        "quasi-static deflection's damping lag. The root "
        f"moment of U - U<sub>qs</sub> (the vibration and that lag) peaks at {moment} N m (instant sunrise: "
        f"{step_moment} N m). "
        f"Model: thermovib.parallel_member.eclipse_exit; <code>thermovib eclipse-exit</code> runs the other models.</p>"
    )
    figure = Figure(
        "eclipse_exit",
        "Eclipse exit: real against instant sunrise",
        f"Visible fraction of the solar disk through the exit penumbra ({math.degrees(result.orbit.beta_angle):.3g} deg beta) "
        "and the vibratory tip deflection it excites, with an instant sunrise delivering the same heat.",
        result.plot,
        result.to_table(),
    )
    return Section("eclipse_exit", title, data, [figure], body)
