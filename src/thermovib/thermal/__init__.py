"""Lumped longeron thermal models (Eqs. 24, 26, 27)."""
