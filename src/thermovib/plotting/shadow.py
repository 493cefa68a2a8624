"""Fig. 3: SHAD across the shadowed longeron."""
from __future__ import annotations

from thermovib.plotting import pyplot


def plot_shadow_profiles(profiles, ax=None):
    """SHAD against y_p/d for each profile, labelled by D/d; returns the Axes."""
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    for profile in profiles:
        ax.plot(profile.position_ratio, profile.shadow_factor,
                label=f"D/d = {profile.spacing_ratio:.3g} (mean {profile.width_averaged:.3f})")
    ax.set_xlabel("position across shadowed member, $y_p/d$")
    ax.set_ylabel("SHAD")
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title("Solar attenuation factor (Eqs. 2-4, Fig. 3)")
    return ax
