"""Cross-member shadowing (the paper's first mechanism): shadow tracking during a forced torsional
oscillation (Fig. 11) and the temperature of a shadowed segment (Eq. 24)."""
