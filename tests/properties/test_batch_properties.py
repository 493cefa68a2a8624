"""Batch kernels equal the scalar path on random arrays (hypothesis), failures included.

A batch is built from several random arrays of :mod:`strategies` at once, so every design of
the batch takes a different path through the vectorised root isolation.
"""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from strategies import solar_arrays
from thermovib.config import SECTIONS
from thermovib.errors import ConvergenceError
from thermovib.structure import modes as scalar
from thermovib.sweep import batch as bm
from thermovib.sweep.batch import DesignBatch

RTOL = 1e-10


def batch_of(arrays, **analysis) -> DesignBatch:
    varied = {}
    for section in SECTIONS:
        for name in getattr(arrays[0], section).__dataclass_fields__:
            varied[f"{section}.{name}"] = [getattr(getattr(a, section), name) for a in arrays]
    return DesignBatch.from_case(arrays[0], varied, **analysis)


def scalar_or_failure(function, array, count):
    try:
        return [mode.omega_rad_s for mode in function(array, count=count)]
    except ConvergenceError:
        return None


@settings(max_examples=25, deadline=None)
@given(st.lists(solar_arrays(), min_size=1, max_size=6))
def test_frequencies_equal_the_scalar_path_or_both_fail(arrays):
    batch = batch_of(arrays, solar_angle=0.3, damping_ratio=0.01)
    result = bm.evaluate_designs(batch, ["flexural_hz", "torsional_hz"], modes=3)
    for index, array in enumerate(arrays):
        flexural = scalar_or_failure(scalar.flexural_modes, array, 3)
        torsional = scalar_or_failure(scalar.torsional_modes, array, 3)
        if flexural is None or torsional is None:
            assert result["status"][index] == "failed"
            assert result["reason"][index].startswith("flexural" if flexural is None else "torsional")
            continue
        assert result["status"][index] == "ok", result["reason"][index]
        for family, expected in (("flexural", flexural), ("torsional", torsional)):
            got = [result[f"{family}_{mode}_hz"][index] * 2 * math.pi for mode in (1, 2, 3)]
            assert_allclose(got, expected, rtol=RTOL)


@settings(max_examples=25, deadline=None)
@given(st.lists(solar_arrays(), min_size=1, max_size=6), st.floats(-3.0, 1.5))
def test_counts_equal_the_scalar_counts(arrays, log_omega):
    omega = 10.0**log_omega
    batch = batch_of(arrays)
    flexural = bm.flexural_eigenvalue_counts(batch, omega)
    torsional = bm.torsional_eigenvalue_counts(batch, omega)
    for index, array in enumerate(arrays):
        assert flexural[index] == scalar.flexural_eigenvalue_count(array, omega)
        assert torsional[index] == scalar.torsional_eigenvalue_count(array, omega)


@settings(max_examples=20, deadline=None)
@given(st.lists(solar_arrays(equilibrium_only=True), min_size=1, max_size=5),
       st.floats(-80.0, 80.0), st.floats(1e-4, 0.2))
def test_flutter_outputs_are_consistent(arrays, solar_angle_deg, damping_ratio):
    batch = batch_of(arrays, solar_angle=math.radians(solar_angle_deg), damping_ratio=damping_ratio)
    result = bm.evaluate_designs(batch)
    ok = result["status"] == "ok"
    assert np.all(result["shadow_factor"] >= 0) and np.all(result["shadow_factor"] <= 1)
    # Eq. (37): stable exactly when eta < eta_cr; margin > 1 is the same statement for eta > 0.
    np.testing.assert_array_equal(result["stable"][ok], (result["eta"] < result["eta_critical"])[ok])
    positive = ok & (result["eta"] > 0)
    np.testing.assert_array_equal((result["flutter_margin"] > 1)[positive], result["stable"][positive])
    assert np.all(np.isinf(result["flutter_margin"][ok & (result["eta"] <= 0)]))
    # With P = 2 b F_x, K and M of Eq. (31) are the exact energy functionals, so omega_0, the
    # Rayleigh quotient of the exact first mode, is the exact first flexural frequency.
    pull = 2 * batch["blanket.width"] * batch["blanket.tension_x"]
    equilibrium = ok & (batch["truss.axial_load"] == pull)
    assert_allclose(result["omega0"][equilibrium], 2 * math.pi * result["flexural_1_hz"][equilibrium], rtol=1e-9)
