"""Parallel-member shadowing (the paper's second mechanism): longeron thermal model (Eqs. 25-28),
single-degree-of-freedom reduction (Eqs. 30-31), thermal-flutter stability (Eqs. 32-37) and the
time-domain coupled response after sunrise."""
