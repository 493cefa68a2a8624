"""Sweep runs: results, output formats, resumption after Ctrl-C and kill -9, and Dask."""

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from numpy.testing import assert_array_equal

from thermovib.errors import InputError
from thermovib.evaluation import evaluate_designs
from thermovib.sweep import runner
from thermovib.sweep.runner import parts_folder, read_results, run_sweep
from thermovib.sweep.spec import load_spec, spec_from_mapping

SMALL = """
[sweep]
modes = 2
chunk_size = 37
axial_load = "equilibrium"
[analysis]
solar_angle_deg = 60.0
[grid]
"truss.length" = { start = 20.0, stop = 40.0, count = 5 }
"blanket.tension_x" = [-5.0, 60.0, 90.0]
[monte_carlo]
seed = 3
samples = 20
"damping_ratio" = { distribution = "lognormal", median = 0.002, sigma = 0.5 }
"longeron.thermal_expansion" = { distribution = "normal", mean = 23.6e-6, std = 1.2e-6 }
"""


def assert_same_results(path, reference):
    """Same schema (units, spec hash), same values (NaN where NaN), and the same bytes on disk."""
    left, right = pq.read_table(path), pq.read_table(reference)
    assert left.schema.equals(right.schema, check_metadata=True)
    for name in left.column_names:
        a, b = left.column(name).to_numpy(zero_copy_only=False), right.column(name).to_numpy(zero_copy_only=False)
        assert_array_equal(a, b)  # NaN (invalid or failed designs) compares equal to NaN
    assert Path(path).read_bytes() == Path(reference).read_bytes()


def small_spec(text=SMALL):
    return spec_from_mapping(tomllib.loads(text), "small.toml")


def test_rows_equal_the_batch_engine_with_units_and_statuses(tmp_path):
    spec = small_spec()
    summary = run_sweep(spec, tmp_path / "out.parquet", progress=False)
    table = read_results(tmp_path / "out.parquet")
    assert table.num_rows == spec.size == 300 and summary.designs == 300
    assert_array_equal(table.column("design").to_numpy(), np.arange(300))
    expected = evaluate_designs(spec.batch(spec.inputs(0, spec.size)), spec.outputs, modes=2)
    ok = expected["status"] == "ok"
    for name in spec.output_columns():
        column = table.column(name)
        assert_array_equal(column.to_numpy(zero_copy_only=False)[ok], expected[name][ok])
        # An invalid design has no outputs: null, not NaN or (for stable) False.
        assert column.is_null().to_pylist() == list(~ok)
    assert table.column("status").to_pylist() == list(expected["status"])
    # The negative tension makes 100 designs invalid, with the reason, not a crash or a bare NaN.
    assert summary.statuses == {"ok": 200, "invalid": 100, "failed": 0}
    reasons = set(
        table.filter(table.column("status").to_numpy(zero_copy_only=False) == "invalid").column("reason").to_pylist()
    )
    assert reasons == {"blanket.tension_x = -5 N/m: must be > 0"}
    units = {field.name: field.metadata[b"unit"].decode() for field in table.schema}
    assert units["truss.length"] == "m" and units["flexural_1_hz"] == "Hz" and units["truss.axial_load"] == "N"
    assert table.schema.metadata[b"thermovib.spec_hash"].decode() == spec.digest()
    assert not parts_folder(tmp_path / "out.parquet").exists()


OFF = """
[sweep]
outputs = ["flexural_hz", "margin"]
chunk_size = 2
[analysis]
solar_angle_deg = 80.0
damping_ratio = 0.002
[grid]
"truss.length" = [-1.0, 25.0, 240.0]
"truss.flexural_stiffness" = [8e6]
"blanket.tension_x" = [60.0]
"""


def test_outputs_that_inherit_omega0_come_with_its_error_and_a_warning(tmp_path, capsys):
    spec = small_spec(OFF)
    assert list(spec.output_columns()) == ["flexural_1_hz", "margin", "omega0_error"]
    summary = run_sweep(spec, tmp_path / "off.parquet", progress=False)
    table = read_results(tmp_path / "off.parquet")
    errors = table.column("omega0_error").to_pylist()
    assert errors[0] is None and errors[2] == pytest.approx(0.464, abs=1e-3)
    expected = "2 of 2 valid designs have the single-mode omega_0 (Eq. 31a) more than 1 % off"
    assert len(summary.notes) == 1 and summary.notes[0].startswith(expected)
    assert "worst: design 2, +46.4 %" in summary.notes[0]
    assert "sweep.axial_load = 'equilibrium'" in summary.notes[0]  # P as given, off the pull: the cause
    assert expected in capsys.readouterr().err
    # Run again on the finished result: the same warning, from the file.
    again = run_sweep(spec, tmp_path / "off.parquet", progress=False)
    assert again.notes == summary.notes and again.statuses == summary.statuses
    # Outputs that do not depend on omega_0 get no extra column and no warning.
    plain = small_spec(OFF.replace('["flexural_hz", "margin"]', '["flexural_hz"]'))
    assert list(plain.output_columns()) == ["flexural_1_hz"]
    assert run_sweep(plain, tmp_path / "plain.parquet", progress=False).notes == ()
    # With P = 2 b F_x per design those omega_0 are the exact frequencies: no warning.
    balanced = small_spec(OFF.replace("[sweep]\n", '[sweep]\naxial_load = "equilibrium"\n'))
    assert run_sweep(balanced, tmp_path / "balanced.parquet", progress=False).notes == ()


def test_a_finished_csv_whose_first_megabyte_is_invalid_designs_runs_again(tmp_path):
    # The tally of a finished CSV read omega0_error with the type a CSV reader guesses from its first
    # block: 16,000 invalid designs (empty cells) first typed it null, and the first number raised.
    text = OFF.replace("chunk_size = 2", 'chunk_size = 20000\nformat = "csv"').replace(
        '"truss.length" = [-1.0, 25.0, 240.0]\n"truss.flexural_stiffness" = [8e6]\n"blanket.tension_x" = [60.0]',
        '"blanket.tension_x" = [-1.0, 60.0]\n"truss.length" = { start = 20.0, stop = 40.0, count = 16000 }',
    )
    spec = small_spec(text)
    first = run_sweep(spec, tmp_path / "big.csv", progress=False)
    again = run_sweep(spec, tmp_path / "big.csv", progress=False)
    assert again.statuses == first.statuses == {"ok": 16000, "invalid": 16000, "failed": 0}
    assert again.notes == first.notes


def test_a_finished_result_without_the_omega0_column_is_counted_by_status(tmp_path):
    # A result written before sweeps wrote omega0_error has the same spec hash: it is done, and
    # counted without the check (the CSV reader raised on the missing column).
    spec = small_spec(OFF.replace("chunk_size = 2", 'chunk_size = 2\nformat = "csv"'))
    path = tmp_path / "off.csv"
    summary = run_sweep(spec, path, progress=False)
    lines = [line.rsplit(",", 3) for line in path.read_text().splitlines()]
    path.write_text("".join(f"{head},{status},{reason}\n" for head, _, status, reason in lines))
    again = run_sweep(spec, path, progress=False)
    assert again.statuses == summary.statuses and again.notes == ()


def test_csv_is_plain_with_its_units_in_a_sidecar_and_the_same_values(tmp_path):
    spec = small_spec()
    run_sweep(spec, tmp_path / "out.parquet", progress=False)
    csv_spec = small_spec(SMALL.replace("[sweep]", '[sweep]\nformat = "csv"'))
    run_sweep(csv_spec, tmp_path / "out.csv", progress=False)
    lines = (tmp_path / "out.csv").read_text().splitlines()
    assert lines[0].startswith('"design","truss.length"') and len(lines) == spec.size + 1
    assert not any(line.startswith("#") for line in lines)  # no comment lines: plain CSV readers read it
    meta = json.loads((tmp_path / "out.csv.meta.json").read_text())
    assert set(meta) == {"thermovib_version", "spec_hash", "spec", "columns"}
    assert meta["spec_hash"] == spec.digest() and meta["spec"]["chunk_size"] == 37
    assert meta["columns"]["truss.length"]["unit"] == "m" and meta["columns"]["flexural_1_hz"]["unit"] == "Hz"
    assert list(meta["columns"]) == lines[0].replace('"', "").split(",")
    parquet, csv = read_results(tmp_path / "out.parquet"), read_results(tmp_path / "out.csv")
    for name in parquet.column_names:
        left = parquet.column(name).to_numpy(zero_copy_only=False)
        right = csv.column(name).to_numpy(zero_copy_only=False)
        if left.dtype.kind == "f":
            np.testing.assert_allclose(right, left, rtol=1e-15, equal_nan=True)
        else:
            assert_array_equal(right, left)


def test_a_finished_run_is_not_recomputed_and_a_different_one_is_refused(tmp_path):
    out = tmp_path / "out.parquet"
    spec = small_spec()
    run_sweep(spec, out, progress=False)
    stamp = out.stat().st_mtime_ns
    again = run_sweep(spec, out, progress=False)
    assert again.chunks_computed == 0 and out.stat().st_mtime_ns == stamp and again.designs == 300
    other = small_spec(SMALL.replace("seed = 3", "seed = 4"))
    with pytest.raises(InputError, match="exists and is not the result of this spec; use --overwrite"):
        run_sweep(other, out, progress=False)
    assert out.stat().st_mtime_ns == stamp
    assert run_sweep(other, out, progress=False, overwrite=True).chunks_computed == other.chunks


def test_parts_of_a_different_spec_are_refused(tmp_path):
    out = tmp_path / "out.parquet"
    folder = parts_folder(out)
    folder.mkdir()
    (folder / "manifest.json").write_text(json.dumps({"spec_hash": "0" * 64}))
    with pytest.raises(InputError, match="holds parts of a different sweep"):
        run_sweep(small_spec(), out, progress=False)
    assert not out.exists()
    run_sweep(small_spec(), out, progress=False, overwrite=True)
    assert out.exists() and not folder.exists()


def test_interrupted_run_resumes_to_the_same_table(tmp_path, monkeypatch):
    spec = small_spec()
    reference = tmp_path / "reference.parquet"
    run_sweep(spec, reference, progress=False)
    calls = {"count": 0}
    original = runner.compute_chunk

    def interrupt_after_three(spec, index):
        calls["count"] += 1
        if calls["count"] > 3:
            raise KeyboardInterrupt
        return original(spec, index)

    monkeypatch.setattr(runner, "compute_chunk", interrupt_after_three)
    out = tmp_path / "out.parquet"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, progress=False)
    monkeypatch.setattr(runner, "compute_chunk", original)
    parts = sorted(p.name for p in parts_folder(out).iterdir())
    assert parts == [
        "manifest.json",
        "manifest.parts.jsonl",
        "part-00000000.parquet",
        "part-00000001.parquet",
        "part-00000002.parquet",
    ]
    assert not out.exists()
    summary = run_sweep(spec, out, progress=False)
    assert summary.chunks_computed == spec.chunks - 3
    assert_same_results(out, reference)


KILL_SPEC = """
[sweep]
modes = 2
chunk_size = 1000
[analysis]
solar_angle_deg = 45.0
damping_ratio = 0.002
[grid]
"truss.length" = { start = 20.0, stop = 45.0, count = 100 }
[monte_carlo]
seed = 11
samples = 1000
"blanket.tension_x" = { distribution = "uniform", low = 60.0, high = 90.0 }
"""


def _start(spec_path: Path, out: Path):
    return subprocess.Popen(
        [sys.executable, "-m", "thermovib", "sweep", str(spec_path), "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # SIGINT as at a terminal: a child inherits an ignored SIGINT, and then Python installs no
        # KeyboardInterrupt handler (CI once ran this after a Dask cluster left this worker so).
        preexec_fn=_default_sigint,
    )


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _wait_for_parts(out: Path, count: int, process, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        folder = parts_folder(out)
        if folder.exists() and len(list(folder.glob("part-*.parquet"))) >= count:
            return
        if process.poll() is not None:
            pytest.fail(f"sweep ended before it could be interrupted: {process.communicate()}")
        time.sleep(0.02)
    process.kill()
    pytest.fail("no part files appeared")


@pytest.fixture(scope="module")
def kill_reference(tmp_path_factory):
    """KILL_SPEC run once, uninterrupted: the table both kinds of interruption must resume to."""
    folder = tmp_path_factory.mktemp("kill-reference")
    spec_path = folder / "kill.toml"
    spec_path.write_text(KILL_SPEC)
    reference = folder / "reference.parquet"
    run_sweep(load_spec(spec_path), reference, progress=False)
    return reference


@pytest.mark.slow
@pytest.mark.parametrize("how", ["kill -9", "Ctrl-C"])
def test_a_killed_subprocess_resumes_to_the_same_table(tmp_path, how, kill_reference):
    spec_path = tmp_path / "kill.toml"
    spec_path.write_text(KILL_SPEC)
    spec = load_spec(spec_path)
    out = tmp_path / "out.parquet"
    process = _start(spec_path, out)
    _wait_for_parts(out, 2, process)
    process.send_signal(signal.SIGKILL if how == "kill -9" else signal.SIGINT)
    _, stderr = process.communicate(timeout=30)
    if how == "kill -9":
        assert process.returncode == -signal.SIGKILL
    else:
        assert process.returncode == 130 and stderr.strip().endswith("thermovib: interrupted")
        assert "Traceback" not in stderr
    assert not out.exists()
    done = len(list(parts_folder(out).glob("part-*.parquet")))
    assert 2 <= done < spec.chunks
    if how == "kill -9":
        assert list(tmp_path.glob(".out.parquet.*.tmp"))  # the result being merged as parts arrive
    summary = run_sweep(spec, out, progress=False)
    assert summary.chunks_computed == spec.chunks - done
    assert not list(tmp_path.glob(".*.tmp"))
    resumed = pq.read_table(out)
    assert resumed.num_rows == spec.size
    assert_array_equal(resumed.column("design").to_numpy(), np.arange(spec.size))
    assert_same_results(out, kill_reference)


@pytest.fixture
def no_leaked_processes():
    yield
    deadline = time.monotonic() + 10
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not multiprocessing.active_children()


@pytest.mark.slow
def test_dask_runs_equal_the_serial_run(tmp_path, monkeypatch, no_leaked_processes):
    """--workers, --scheduler and a kept client give the serial bytes, also when resuming around gaps."""
    spec = small_spec()
    serial = tmp_path / "serial.parquet"
    run_sweep(spec, serial, progress=False)
    local = tmp_path / "local.parquet"
    summary = run_sweep(spec, local, workers=2, progress=False)
    assert summary.chunks_computed == spec.chunks
    assert_same_results(local, serial)

    # A partial run whose missing chunks are not consecutive (parts 0 and 2 kept): the workers
    # get runs of chunks that skip the gaps.
    out = tmp_path / "out.parquet"
    original = runner.compute_chunk
    calls = {"count": 0}

    def interrupt_after_three(spec, index):
        calls["count"] += 1
        if calls["count"] > 3:
            raise KeyboardInterrupt
        return original(spec, index)

    monkeypatch.setattr(runner, "compute_chunk", interrupt_after_three)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, progress=False)
    monkeypatch.setattr(runner, "compute_chunk", original)
    (parts_folder(out) / "part-00000001.parquet").unlink()
    with runner.local_cluster(2) as client:
        remote = tmp_path / "remote.parquet"  # an existing scheduler: the tables travel back
        run_sweep(spec, remote, scheduler=client.scheduler.address, progress=False)
        summary = run_sweep(spec, out, client=client, progress=False)
        assert client.status == "running"  # a client passed in stays open
    assert_same_results(remote, serial)
    assert summary.chunks_computed == spec.chunks - 2
    assert_same_results(out, serial)


def test_bad_run_options(tmp_path):
    spec = small_spec()
    with pytest.raises(InputError, match="--workers = 0"):
        run_sweep(spec, tmp_path / "out.parquet", workers=0)
    with pytest.raises(InputError, match="give at most one"):
        run_sweep(spec, tmp_path / "out.parquet", workers=2, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(InputError, match=r"--workers = 1\.5"), runner.local_cluster(1.5):  # type: ignore[arg-type]
        pass
    (tmp_path / "folder").mkdir()
    with pytest.raises(InputError, match="is a folder"):
        run_sweep(spec, tmp_path / "folder")
    assert sorted(os.listdir(tmp_path)) == ["folder"]
