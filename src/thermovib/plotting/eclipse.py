"""The eclipse exit: emergence of the solar disk and the vibration it excites (environment module)."""

from __future__ import annotations

from typing import Any

import numpy as np

from thermovib.plotting import Margins, Plot, new_axes


def plot_eclipse_exit(result: Any, axes: Any = None) -> Plot:
    """Top: visible fraction nu(t); bottom: U - U_qs for the real sunrise and the instant one."""
    plot = new_axes(axes, rows=2, figsize=(6.5, 5.0), margins=Margins(left=0.95, row_gap=0.35))
    top, bottom = plot.axes[:2]
    real, step = result.real, result.step
    fraction = np.interp(real.time, result.profile_time, result.profile_fraction, right=1.0)
    top.plot(real.time, fraction, color="C1", label="real sunrise (penumbra)")
    top.step(
        [0.0, result.step_time, real.time[-1]], [0.0, 1.0, 1.0], where="post", color="0.4", ls="--", label="instant"
    )
    top.set_ylabel("visible fraction of the sun")
    top.set_xlim(0.0, real.time[-1])
    top.legend(fontsize="small")
    top.grid(True, alpha=0.3)
    bottom.plot(step.time, 1e3 * step.vibratory, color="0.5", lw=0.8, label="instant sunrise")
    bottom.plot(real.time, 1e3 * real.vibratory, color="C0", label="real sunrise")
    bottom.axvspan(*result.window, color="0.9", label="amplitude window (fitted)")
    bottom.set_xlabel("time after the end of the umbra [s]")
    bottom.set_ylabel("vibratory tip deflection [mm]")
    bottom.legend(fontsize="small")
    bottom.grid(True, alpha=0.3)
    top.set_title(
        f"Eclipse exit: penumbra {result.events.penumbra_duration:.1f} s, amplitude ratio "
        f"{result.vibratory_amplitude / result.step_vibratory_amplitude:.3g}",
        fontsize="small",
    )
    return plot
