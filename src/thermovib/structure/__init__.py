"""Structural analysis: modes (Eqs. 14-20), certified roots, forced torsional response (Eqs. 21-23)."""
