"""Orbital thermal environment (Eq. 1): solar, Earth-infrared and albedo fluxes, eclipses."""
