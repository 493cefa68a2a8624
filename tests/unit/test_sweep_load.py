"""thermovib.sweep.load: every result layout reads into the same DataFrame, units and spec attached."""

import json

import numpy as np
import pandas as pd
import pytest

from thermovib.errors import InputError
from thermovib.sweep import load
from thermovib.sweep.analysis import (
    flutter_probability,
    flutter_probability_by_grid_point,
    grid_axes,
    is_monte_carlo,
    status_counts,
    wilson_interval,
    worst_designs,
)
from thermovib.sweep.load import column_meta, sidecar_path
from thermovib.sweep.runner import run_sweep
from thermovib.sweep.spec import spec_from_mapping

SPEC = {
    "sweep": {"outputs": ["flexural_hz", "margin", "stable"], "chunk_size": 4},
    "analysis": {"solar_angle_deg": 80.0, "damping_ratio": 0.002},
    "grid": {"truss.length": [-1.0, 25.0, 35.0], "truss.cant_angle_deg": [0.0, 10.0]},
}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """The same small sweep (one invalid length) written as Parquet and as a CSV."""
    folder = tmp_path_factory.mktemp("load")
    paths = {}
    for kind in ("parquet", "csv"):
        spec = spec_from_mapping({**SPEC, "sweep": {**SPEC["sweep"], "format": kind}})
        paths[kind] = folder / f"tiny.{kind}"
        run_sweep(spec, paths[kind], progress=False)
    return paths


def _legacy_layout(csv_path, tmp_path, parquet_frame):
    """The 0.2.0 layout: the same CSV with ``#`` comment lines (version, spec hash, units) above it, no sidecar."""
    units = ", ".join(f"{name} [{unit or '-'}]" for name, unit in parquet_frame.attrs["units"].items())
    legacy = tmp_path / "legacy.csv"
    legacy.write_text(
        f"# thermovib 0.2.0 sweep of tiny.toml\n# spec_hash: {parquet_frame.attrs['spec_hash']}\n# units: {units}\n"
        + csv_path.read_text()
    )
    return legacy


def test_parquet_carries_units_descriptions_and_spec(results):
    frame = load(results["parquet"])
    assert isinstance(frame, pd.DataFrame) and len(frame) == 6
    assert frame.attrs["units"]["truss.length"] == "m" and frame.attrs["units"]["flexural_1_hz"] == "Hz"
    assert frame.attrs["units"]["truss.cant_angle_deg"] == "deg"
    assert "mode 1" in frame.attrs["columns"]["flexural_1_hz"]["description"]
    assert len(frame.attrs["spec_hash"]) == 64
    assert grid_axes(frame) == ["truss.length", "truss.cant_angle_deg"] and not is_monte_carlo(frame)
    assert status_counts(frame) == {"ok": 4, "invalid": 2, "failed": 0}
    assert frame.loc[0, "reason"].startswith("truss.length = -1 m")


@pytest.mark.parametrize("layout", ["legacy", "sidecar"])
def test_csv_layouts_read_like_the_parquet(results, tmp_path, layout):
    parquet = load(results["parquet"])
    path = _legacy_layout(results["csv"], tmp_path, parquet) if layout == "legacy" else results["csv"]
    assert sidecar_path(results["csv"]).is_file()  # the runner writes a plain CSV and its sidecar
    frame = load(path)
    pd.testing.assert_frame_equal(frame, parquet, check_like=False)  # values and dtypes, including NaN rows
    assert frame.attrs["units"] == parquet.attrs["units"]
    assert frame.attrs["spec_hash"] == parquet.attrs["spec_hash"]
    if layout == "sidecar":
        assert frame.attrs["columns"] == parquet.attrs["columns"] and frame.attrs["spec"] == parquet.attrs["spec"]
    else:  # 0.2.0 wrote units only: the descriptions are today's, and there is no spec
        assert frame.attrs["spec"] is None and frame.attrs["thermovib_version"] == "0.2.0"
        assert (
            frame.attrs["columns"]["truss.length"]["description"]
            == parquet.attrs["columns"]["truss.length"]["description"]
        )


@pytest.mark.parametrize("kind", ["parquet", "csv"])
def test_an_invalid_design_is_never_counted_unstable(results, kind):
    frame = load(results[kind])
    invalid = frame["status"] != "ok"
    assert invalid.sum() == 2  # the two designs with L = -1 m
    # Its outputs are empty: NaN, and NA (not False) for stable, which sum() and ~ skip.
    assert frame.loc[invalid, ["flexural_1_hz", "margin"]].isna().all().all()
    assert frame["stable"].dtype == "boolean" and frame.loc[invalid, "stable"].isna().all()
    assert int((~frame["stable"]).sum()) == int((frame["margin"] < 1.0).sum())
    assert flutter_probability(frame).excluded == 2


def test_refuses_what_is_not_a_result(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load(tmp_path / "missing.parquet")
    other = tmp_path / "other.csv"
    other.write_text("a,b\n1,2\n")
    with pytest.raises(InputError, match="not a thermovib sweep result"):
        load(other)
    text = tmp_path / "notes.txt"
    text.write_text("x")
    with pytest.raises(InputError, match=r"must end in \.parquet"):
        load(text)
    plain = tmp_path / "plain.parquet"
    pd.DataFrame({"a": [1.0]}).to_parquet(plain)
    with pytest.raises(InputError, match=r"no thermovib\.spec_hash"):
        load(plain)


def test_column_meta_knows_mode_columns_and_unknown_names():
    assert column_meta("torsional_3_hz") == {
        "unit": "Hz",
        "description": "torsional natural frequency (Eqs. 17-18), mode 3",
    }
    assert column_meta("solar_angle_deg")["unit"] == "deg"
    assert column_meta("nonsense") == {"unit": "", "description": ""}


def test_wilson_interval_against_the_closed_form():
    # k = 0: the upper bound is z^2 / (n + z^2) (Wilson 1927), z = 1.959964 for 95 %.
    z = 1.959963984540054
    assert wilson_interval(0, 10) == pytest.approx((0.0, z * z / (10 + z * z)), abs=1e-12)
    # Symmetric in k <-> n - k.
    low, high = wilson_interval(3, 20)
    assert wilson_interval(17, 20) == pytest.approx((1 - high, 1 - low), abs=1e-12)
    # 15 of 20 at 95 %: (15 + z^2/2 -+ z sqrt(15 * 5 / 20 + z^2 / 4)) / (20 + z^2), worked by hand to 4 digits.
    assert wilson_interval(15, 20) == pytest.approx((0.5313, 0.8881), abs=5e-5)
    with pytest.raises(InputError, match="trials"):
        wilson_interval(3, 2)
    with pytest.raises(InputError, match="confidence"):
        wilson_interval(1, 2, confidence=1.0)


def test_probability_and_worst_designs_on_a_hand_made_frame():
    frame = pd.DataFrame(
        {
            "design": np.arange(6),
            "truss.length": [10.0, 10.0, 10.0, 20.0, 20.0, 20.0],
            "margin": [0.5, 2.0, 3.0, 0.2, np.nan, np.inf],
            "status": ["ok", "ok", "ok", "ok", "invalid", "ok"],
            "reason": ["", "", "", "", "bad", ""],
        }
    )
    frame.attrs["spec"] = {"grid": [["truss.length", 2, 10.0, 20.0, ""]], "monte_carlo": {"parameters": [["x"]]}}
    probability = flutter_probability(frame)
    assert (probability.designs, probability.fluttering, probability.excluded) == (5, 2, 1)
    assert probability.probability == pytest.approx(0.4)
    assert probability.low < 0.4 < probability.high
    by_point = flutter_probability_by_grid_point(frame)
    assert [(p["truss.length"], p["designs"], p["fluttering"]) for p in by_point] == [(10.0, 3, 1), (20.0, 2, 1)]
    assert worst_designs(frame, 2)["design"].tolist() == [3, 0]


def test_sidecar_columns_may_be_a_list_of_named_entries(results, tmp_path):
    parquet = load(results["parquet"])
    plain = tmp_path / "plain.csv"
    plain.write_text(results["csv"].read_text())
    meta = json.loads(sidecar_path(results["csv"]).read_text())
    sidecar_path(plain).write_text(json.dumps(meta))
    meta = json.loads(sidecar_path(plain).read_text())
    meta["columns"] = [{"name": name, **value} for name, value in meta["columns"].items()]
    sidecar_path(plain).write_text(json.dumps(meta))
    assert load(plain).attrs["columns"] == parquet.attrs["columns"]


def test_a_0_2_0_csv_gets_todays_output_names(tmp_path):
    """0.2.0 called the Eq. 37 margin ``flutter_margin`` and omega_0 ``omega0``; load() gives today's names."""
    old = tmp_path / "old.csv"
    old.write_text(
        "# thermovib 0.2.0 sweep of old.toml\n# spec_hash: " + "0" * 64 + "\n"
        "# units: truss.length [m], flutter_margin [-], omega0 [rad/s]\n"
        "design,status,reason,truss.length,flutter_margin,omega0\n0,ok,,30,2.5,0.1\n"
    )
    frame = load(old)
    assert list(frame.columns) == ["design", "status", "reason", "truss.length", "margin", "omega0_rad_s"]
    assert frame.attrs["units"]["omega0_rad_s"] == "rad/s" and frame.loc[0, "margin"] == 2.5
