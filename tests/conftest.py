"""Shared fixtures: the embedded SSF case."""

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def ssf():
    """The SSF array of Table 1 (with the solar-radius correction of docs/paper-readings.md)."""
    from thermovib import load_case

    return load_case("ssf")
