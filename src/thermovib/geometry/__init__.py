"""Shadowing geometry: the solar-disk shadowing factor SHAD (Eqs. 2-4)."""
