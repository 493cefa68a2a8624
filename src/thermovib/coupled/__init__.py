"""Parallel-member shadowing: single-degree-of-freedom reduction, thermal flutter stability and
time-domain response (Eqs. 28-37)."""
