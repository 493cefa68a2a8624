"""Sweep parts, manifest and lock: damaged leftovers are found, named and recomputed, never merged.

Fault injection: a run is interrupted after some parts (a KeyboardInterrupt from compute_chunk,
as Ctrl-C would), then its parts folder is damaged the ways a disk, a user or a second process
can damage it; the resumed run must end byte-identical to an uninterrupted one.
"""

import json
import os
import shutil
import subprocess
import sys
import textwrap
import time

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from adversarial import SMALL, assert_one_line_error, run_cli, small_spec

from thermovib.errors import InputError
from thermovib.sweep import runner
from thermovib.sweep.runner import JOURNAL, MANIFEST, lock_file, parts_folder, run_sweep


@pytest.fixture
def reference(tmp_path):
    path = tmp_path / "reference.parquet"
    run_sweep(small_spec(), path, progress=False)
    return path


def interrupted(tmp_path, monkeypatch, spec, parts=2, name="out.parquet"):
    """The output path of a run of ``spec`` stopped after ``parts`` parts (their folder kept)."""
    original = runner.compute_chunk
    calls = {"count": 0}

    def stop_after(spec, index):
        calls["count"] += 1
        if calls["count"] > parts:
            raise KeyboardInterrupt
        return original(spec, index)

    monkeypatch.setattr(runner, "compute_chunk", stop_after)
    out = tmp_path / name
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, progress=False)
    monkeypatch.setattr(runner, "compute_chunk", original)
    return out


SPEC4 = SMALL.replace("chunk_size = 10", "chunk_size = 5")  # four chunks of five designs


def part(out, index):
    return parts_folder(out) / f"part-{index:08d}.parquet"


def resume_and_compare(out, spec, capsys, tmp_path, recomputed):
    summary = run_sweep(spec, out, progress=False)
    reference = tmp_path / "uninterrupted.parquet"
    run_sweep(spec, reference, progress=False)
    assert out.read_bytes() == reference.read_bytes()
    err = capsys.readouterr().err
    for name in recomputed:
        assert f"{name}: " in err and "recomputing it" in err
    assert "Traceback" not in err
    assert not parts_folder(out).exists() and not lock_file(out).exists()
    return summary, err


@pytest.mark.parametrize(
    "damage, why",
    [
        ("copy of another part", "checksum differs"),
        ("other schema", "checksum differs"),
        ("truncated", "checksum differs"),
        ("garbage", "checksum differs"),
    ],
)
def test_a_damaged_part_is_recomputed_and_named(tmp_path, monkeypatch, capsys, damage, why):
    spec = small_spec(SPEC4)
    out = interrupted(tmp_path, monkeypatch, spec, parts=3)
    target = part(out, 1)
    if damage == "copy of another part":
        shutil.copyfile(part(out, 0), target)
    elif damage == "other schema":
        pq.write_table(pa.table({"design": list(range(5, 10)), "x": [1.0] * 5}), target)
    elif damage == "truncated":
        target.write_bytes(target.read_bytes()[:100])
    else:
        target.write_bytes(os.urandom(300))
    summary, err = resume_and_compare(out, spec, capsys, tmp_path, ["part-00000001.parquet"])
    assert why in err
    assert summary.chunks_computed == 2  # the damaged part and the one never written
    assert any("part-00000001.parquet" in note for note in summary.notes)


@pytest.mark.parametrize(
    "damage, why",
    [
        ("copy of another part", "holds the designs of another part"),
        ("other schema", "another schema"),
        ("truncated", "not a readable Parquet file"),
    ],
)
def test_without_its_manifest_entry_a_part_is_checked_by_its_content(tmp_path, monkeypatch, capsys, damage, why):
    """A kill between a part's rename and its manifest entry leaves a part with no entry: read it whole."""
    spec = small_spec(SPEC4)
    out = interrupted(tmp_path, monkeypatch, spec, parts=3)
    (parts_folder(out) / JOURNAL).unlink()
    target = part(out, 2)
    if damage == "copy of another part":
        shutil.copyfile(part(out, 0), target)
    elif damage == "other schema":
        pq.write_table(pa.table({"design": list(range(10, 15))}), target)
    else:
        target.write_bytes(target.read_bytes()[:-40])
    summary, err = resume_and_compare(out, spec, capsys, tmp_path, ["part-00000002.parquet"])
    assert why in err
    assert summary.chunks_computed == 2  # parts 0 and 1 verified by their content and kept


@pytest.mark.parametrize("damage", ["missing", "garbage", "not an object", "torn journal"])
def test_a_damaged_manifest_is_rebuilt_from_the_parts_that_verify(tmp_path, monkeypatch, capsys, damage):
    spec = small_spec(SPEC4)
    out = interrupted(tmp_path, monkeypatch, spec, parts=3)
    manifest = parts_folder(out) / MANIFEST
    if damage == "missing":
        manifest.unlink()
    elif damage == "garbage":
        manifest.write_bytes(b"\x00\xffnot json")
    elif damage == "not an object":
        manifest.write_text("[1, 2]")
    else:
        journal = parts_folder(out) / JOURNAL
        journal.write_bytes(journal.read_bytes()[:-30])  # the last entry half-written
    summary, err = resume_and_compare(out, spec, capsys, tmp_path, [])
    assert summary.chunks_computed == 1
    if damage != "torn journal":
        assert f"{MANIFEST}: " in err and "rebuilt from the parts that verify" in err
    else:  # a torn last entry is an interrupted write, not damage: nothing to say about it
        assert not [line for line in err.splitlines() if "single-mode omega_0" not in line]


def test_a_damaged_manifest_beside_parts_of_another_sweep_is_named(tmp_path, monkeypatch):
    out = interrupted(tmp_path, monkeypatch, small_spec(SPEC4), parts=2)
    (parts_folder(out) / MANIFEST).write_text("{")
    other = small_spec(SPEC4.replace("damping_ratio = 0.002", "damping_ratio = 0.003"))
    with pytest.raises(InputError, match=r"manifest\.json is damaged .*parts are of a different sweep.*--overwrite"):
        run_sweep(other, out, progress=False)
    assert len(list(parts_folder(out).glob("part-*"))) == 2  # nothing discarded without --overwrite


LOCK_HOLDER = """
import sys, time
from pathlib import Path
from thermovib.sweep.runner import output_lock
with output_lock(Path(sys.argv[1])):
    print("locked", flush=True)
    time.sleep(60)
"""


def test_a_second_run_on_the_same_output_is_refused(tmp_path, spec_file, capsys):
    out = tmp_path / "out.parquet"
    holder = subprocess.Popen([sys.executable, "-c", LOCK_HOLDER, str(out)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        code, _, err = run_cli(["sweep", spec_file, "--out", out, "--no-progress"], capsys)
        assert_one_line_error(code, err, "another run is writing this output", f"PID {holder.pid}")
        assert sorted(os.listdir(tmp_path)) == [".out.parquet.lock", "small.toml"]  # nothing else touched
    finally:
        holder.kill()
        holder.wait()
    # The holder died (SIGKILL): its lock file is left, and is recognised as stale.
    assert lock_file(out).exists()
    code, _, err = run_cli(["sweep", spec_file, "--out", out, "--no-progress"], capsys)
    assert code == 0, err
    assert sorted(os.listdir(tmp_path)) == ["out.parquet", "small.toml"]


def test_two_runs_started_together_give_one_result_and_one_clear_refusal(tmp_path, spec_file):
    out = tmp_path / "out.parquet"
    command = [sys.executable, "-m", "thermovib", "sweep", str(spec_file), "--out", str(out), "--no-progress"]
    first, second = (subprocess.Popen(command, stderr=subprocess.PIPE, text=True) for _ in range(2))
    results = [(p.wait(timeout=120), p.stderr.read()) for p in (first, second)]
    codes = sorted(code for code, _ in results)
    # Either both ran one after the other (0, 0), or one was refused while the other wrote.
    assert codes in ([0, 0], [0, 2]), results
    for code, err in results:
        if code == 2:
            assert "another run is writing this output" in err and err.count("\n") == 1
    assert pq.read_table(out).num_rows == 20
    reference = tmp_path / "reference.parquet"
    run_sweep(small_spec(), reference, progress=False)
    assert out.read_bytes() == reference.read_bytes()


def test_overwrite_never_deletes_through_a_symbolic_link(tmp_path, monkeypatch, capsys, spec_file):
    mine = tmp_path / "my-data"
    mine.mkdir()
    (mine / "thesis.tex").write_text("years of work")
    (mine / "manifest.json").write_text(json.dumps({"spec_hash": "0" * 64}))
    out = tmp_path / "out.parquet"
    parts_folder(out).symlink_to(mine, target_is_directory=True)
    code, _, err = run_cli(["sweep", spec_file, "--out", out, "--overwrite", "--no-progress"], capsys)
    assert_one_line_error(code, err, "symbolic link")
    assert sorted(os.listdir(mine)) == ["manifest.json", "thesis.tex"]


def test_overwrite_removes_only_the_files_a_run_writes(tmp_path, monkeypatch, capsys):
    out = interrupted(tmp_path, monkeypatch, small_spec(SPEC4), parts=2)
    (parts_folder(out) / "notes.txt").write_text("mine")
    other = small_spec(SPEC4.replace("damping_ratio = 0.002", "damping_ratio = 0.003"))
    with pytest.raises(InputError, match=r"holds files thermovib did not write \(notes\.txt\)"):
        run_sweep(other, out, progress=False, overwrite=True)
    assert (parts_folder(out) / "notes.txt").read_text() == "mine"


def test_no_space_is_refused_before_anything_is_written(tmp_path, monkeypatch, capsys, spec_file):
    monkeypatch.setattr(runner.shutil, "disk_usage", lambda path: shutil._ntuple_diskusage(10**9, 10**9, 1000))
    out = tmp_path / "out.parquet"
    code, _, err = run_cli(["sweep", spec_file, "--out", out, "--no-progress"], capsys)
    assert_one_line_error(code, err, str(out), "the sweep needs about", "1 kB free")
    assert sorted(os.listdir(tmp_path)) == ["small.toml"]


def test_no_space_left_during_the_run_names_the_output(tmp_path, monkeypatch, capsys, spec_file):
    class FullDisk(pq.ParquetWriter):
        """The merged file hits a full disk, as pyarrow reports it (no errno, no file name)."""

        def __init__(self, where, *args, **kwargs):
            self.merging = isinstance(where, (str, os.PathLike)) and str(where).endswith(".tmp")
            super().__init__(where, *args, **kwargs)

        def write_table(self, table, *args, **kwargs):
            if self.merging:
                raise OSError("[Errno 28] Error writing bytes to file. Detail: [errno 28] No space left on device")
            super().write_table(table, *args, **kwargs)

    monkeypatch.setattr(pq, "ParquetWriter", FullDisk)
    out = tmp_path / "out.parquet"
    code, _, err = run_cli(["sweep", spec_file, "--out", out, "--no-progress"], capsys)
    assert_one_line_error(code, err, f"{out}: No space left on device")
    assert not out.exists() and not list(tmp_path.glob(".out.parquet.*"))


def test_an_unwritable_output_is_named_as_given(tmp_path, capsys, spec_file):
    (tmp_path / "file").write_text("a file, not a folder")
    out = tmp_path / "file" / "out.parquet"
    code, _, err = run_cli(["sweep", spec_file, "--out", out, "--no-progress"], capsys)
    assert_one_line_error(code, err, str(out), "Not a directory")


def test_the_summary_does_not_read_the_result_back(tmp_path, monkeypatch):
    """Memory bounded by the chunk size in every format: the statuses are counted while merging."""
    spec = small_spec(SMALL.replace("[sweep]", '[sweep]\nformat = "csv"'))
    monkeypatch.setattr(runner, "read_results", lambda *a, **k: pytest.fail("the whole result was read back"))
    summary = run_sweep(spec, tmp_path / "out.csv", progress=False)
    assert summary.designs == 20 and summary.statuses["invalid"] == 5
    again = run_sweep(spec, tmp_path / "out.csv", progress=False)  # finished: counted a batch at a time
    assert again.statuses == summary.statuses and again.chunks_computed == 0


def test_a_csv_result_is_plain_csv_with_a_sidecar_and_is_recognised_on_rerun(tmp_path):
    pandas = pytest.importorskip("pandas")
    spec = small_spec(SMALL.replace("[sweep]", '[sweep]\nformat = "csv"'))
    out = tmp_path / "out.csv"
    run_sweep(spec, out, progress=False)
    frame = pandas.read_csv(out)
    meta = json.loads((tmp_path / "out.csv.meta.json").read_text())
    assert list(frame.columns) == list(meta["columns"]) and len(frame) == 20
    assert run_sweep(spec, out, progress=False).chunks_computed == 0


def test_a_killed_merge_leaves_parts_that_resume(tmp_path, capsys):
    """kill -9 in the middle of the run, then a rerun: exact, and nothing of the first run's is left."""
    spec_path = tmp_path / "kill.toml"
    spec_path.write_text(
        textwrap.dedent(
            """
            [sweep]
            outputs = ["flexural_hz"]
            chunk_size = 200
            [grid]
            "truss.length" = { start = 20.0, stop = 45.0, count = 4000 }
            """
        )
    )
    out = tmp_path / "out.parquet"
    process = subprocess.Popen(
        [sys.executable, "-m", "thermovib", "sweep", str(spec_path), "--out", str(out), "--no-progress"],
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(parts_folder(out).glob("part-*"))) < 2:
        if process.poll() is not None:
            break
        time.sleep(0.02)
    process.kill()
    process.wait()
    code, _, err = run_cli(["sweep", spec_path, "--out", out, "--no-progress"], capsys)
    assert code == 0, err
    assert "Traceback" not in err
    assert pq.read_table(out).column("design").to_pylist() == list(range(4000))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kill.toml", "out.parquet"]


def test_when_the_parts_and_the_result_do_not_fit_together_parts_are_deleted_once_merged(tmp_path, monkeypatch, capsys):
    spec = small_spec(SPEC4)
    parts, merged = runner.disk_estimate(spec)
    in_flight = runner.disk_estimate(spec, spec.chunk_size)[0]
    free = merged + in_flight + 1  # not enough for everything, enough for the result and one part
    assert free < parts + merged
    monkeypatch.setattr(runner, "_IN_FLIGHT_CHUNKS", 1)
    monkeypatch.setattr(runner.shutil, "disk_usage", lambda path: shutil._ntuple_diskusage(10**12, 10**12, free))
    seen = []
    original = runner._write_part

    def counting(spec, index, table, folder):
        entry = original(spec, index, table, folder)
        seen.append(len(list(folder.glob("part-*.parquet"))))
        return entry

    monkeypatch.setattr(runner, "_write_part", counting)
    out = tmp_path / "out.parquet"
    summary = run_sweep(spec, out, progress=False)
    assert max(seen) == 1  # one part on disk at a time
    assert "each part is deleted once merged" in capsys.readouterr().err
    assert any("deleted once merged" in note for note in summary.notes)
    monkeypatch.undo()
    assert out.read_bytes() == run_sweep(spec, tmp_path / "r.parquet", progress=False).output.read_bytes()


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_results_follow_the_umask(tmp_path, umask):
    spec = small_spec(SMALL.replace("[sweep]", '[sweep]\nformat = "csv"'))
    previous = os.umask(umask)
    try:
        run_sweep(spec, tmp_path / "out.csv", progress=False)
    finally:
        os.umask(previous)
    for name in ("out.csv", "out.csv.meta.json"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask
