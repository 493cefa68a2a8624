"""Chunked, resumable sweep execution, serial or on a Dask cluster, to Parquet or CSV.

A run of a :class:`~thermovib.sweep.spec.SweepSpec` with output ``OUT`` works in the folder
``OUT.parts/``:

* ``manifest.json`` records the spec hash (:meth:`SweepSpec.digest`), the number of designs and
  chunks, the schema's hash and the columns with their units;
* ``part-NNNNNNNN.parquet`` holds chunk N, written atomically (temporary file, then rename);
* ``manifest.parts.jsonl`` holds one entry per part, appended once the part is in place: its
  design range, row count, schema hash, size and SHA-256.

A run that is interrupted (Ctrl-C, kill -9, a lost worker or scheduler) and started again with the
same spec verifies every part against its entry (a part without one, left by a kill between the
rename and the entry, is read whole and checked: schema, rows, design numbers) and computes only
the missing and the damaged chunks, naming each damaged one on stderr; a part is never merged
unverified. A damaged or missing manifest is rebuilt when the parts are this spec's, and named
precisely when they are another's; a folder of a different spec is refused without
``overwrite``. While the run goes on, the parts are appended in design order to a temporary
file next to ``OUT``, which is renamed to ``OUT`` when the last part is in; then the folder is
removed. The result does not depend on the interruption, the chunk order or the number of
workers: every chunk is a pure function of (spec, index), and the tests check that the files are
byte-identical.

One run at a time writes ``OUT``: it holds an advisory lock on ``.OUT.lock`` (with its PID and
host), released by the kernel however the run ends, so a second run is refused with "another run
is writing this output" and a lock left by a killed run is stale and taken over.

Only what a run creates is deleted: a parts folder that is a symbolic link, or that holds files of
other names, is refused rather than emptied.

A CSV result is plain CSV (a header line, then one row per design) with its metadata in the
sidecar ``OUT.meta.json``: ``thermovib_version``, ``spec_hash``, ``spec`` (:meth:`SweepSpec.canonical`)
and ``columns`` (name -> unit, description). A Parquet result carries the same in its schema.

Memory is bounded by the chunk size in both formats: designs are generated per chunk, the result
is assembled one part at a time, and the designs per status are counted while merging (or read a
batch at a time from a finished result). The disk space is estimated before starting; when the
parts and the result would not fit together, each part is deleted as soon as it is merged. On
Dask, a task is a run of up to eight consecutive chunks (so the per-task cost is paid once per
run, not once per chunk) and two tasks per worker are in flight; workers of a local cluster
write their parts themselves and hold one chunk at a time. A ``--scheduler`` address is probed
first (connect, handshake, identity, each with a timeout), so a server that is not a Dask
scheduler or never answers is refused in seconds.
"""

from __future__ import annotations

import asyncio
import contextlib
import csv
import errno
import hashlib
import json
import logging
import os
import re
import shutil
import socket
import sys
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from thermovib.errors import InputError
from thermovib.evaluation import STATUSES, evaluate_designs
from thermovib.parallel_member.reduction import FREQUENCY_TOLERANCE, PRELOAD_CAUSE
from thermovib.results import atomic_target, error_about, provenance, thermovib_version, write_atomic
from thermovib.sweep.spec import SweepSpec
from thermovib.text import escape

fcntl: Any
try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: the lock falls back on the recorded PID
    fcntl = None

MANIFEST = "manifest.json"
JOURNAL = "manifest.parts.jsonl"
CONNECT_TIMEOUT_S = 5.0
"""How long ``--scheduler`` waits for the scheduler to connect, shake hands and answer [s]."""
REQUEST_TIMEOUT_S = 30.0
"""How long a connection to the scheduler may stay silent before it is taken as lost [s]."""
_PART = "part-{:08d}.parquet"


def _pyarrow():
    try:
        import pyarrow
        import pyarrow.csv
        import pyarrow.parquet
    except ImportError:
        raise InputError("thermovib sweep needs pyarrow: pip install 'thermovib[sweep]'") from None
    return pyarrow


def columns(spec: SweepSpec) -> dict[str, dict[str, str]]:
    """Every column of the sweep's table, in order, with its unit and description."""
    return {
        **spec.input_columns(),
        **spec.output_columns(),
        "status": {"unit": "", "description": f"one of {', '.join(STATUSES)}"},
        "reason": {"unit": "", "description": "why the design is invalid or failed; empty if ok"},
    }


def schema(spec: SweepSpec):
    """The Arrow schema of the sweep's table: units in each field's metadata, the spec in the schema's."""
    pa = _pyarrow()
    fields = []
    for name, meta in columns(spec).items():
        if name == "design":
            kind = pa.int64()
        elif name in ("status", "reason"):
            kind = pa.string()
        elif name == "stable":
            kind = pa.bool_()
        else:
            kind = pa.float64()
        fields.append(pa.field(name, kind, metadata={"unit": meta["unit"], "description": meta["description"]}))
    metadata = {
        "thermovib.spec_hash": spec.digest(),
        "thermovib.spec": json.dumps(spec.canonical(), sort_keys=True),
        "thermovib.designs": str(spec.size),
    }
    return pa.schema(fields, metadata=metadata)


def compute_chunk(spec: SweepSpec, index: int):
    """The table (pyarrow.Table) of chunk ``index``: inputs, outputs, status, reason per design.

    A pure function of (spec, index): what a worker runs.
    """
    pa = _pyarrow()
    start, stop = spec.chunk_range(index)
    inputs = spec.inputs(start, stop)
    batch = spec.batch(inputs)
    results = evaluate_designs(batch, spec.computed_outputs, modes=spec.modes)
    target = schema(spec)
    data = {}
    for name in target.names:
        if name in inputs:
            data[name] = inputs[name]
        elif name == "truss.axial_load":
            data[name] = batch["truss.axial_load"]
        else:
            data[name] = results[name]
    # An invalid or failed design has no outputs: null (an empty CSV cell), not NaN or False, so
    # that counting ``stable == False`` counts only designs that flutter.
    missing = np.asarray(results["status"] != "ok")
    outputs = set(spec.output_columns())
    arrays = [
        pa.array(data[f.name], type=f.type, mask=missing if f.name in outputs and missing.any() else None)
        for f in target
    ]
    return pa.Table.from_arrays(arrays, schema=target)


@dataclass(frozen=True)
class SweepSummary:
    """What a sweep run did.

    Attributes
    ----------
    output : Path
        The result file.
    designs : int
        Number of designs (rows).
    statuses : dict of str to int
        Designs per status.
    chunks, chunks_computed : int
        Chunks in the sweep, and how many this run computed (the rest were resumed).
    designs_computed : int
        Designs this run computed.
    elapsed : float
        Wall time of this run [s].
    spec_hash : str
    array : SolarArray
        The base case.
    """

    output: Path
    designs: int
    statuses: dict[str, int]
    chunks: int
    chunks_computed: int
    designs_computed: int
    elapsed: float
    spec_hash: str
    array: Any = field(repr=False, default=None)
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "output": str(self.output),
            "designs": self.designs,
            "statuses": self.statuses,
            "chunks": self.chunks,
            "chunks_computed": self.chunks_computed,
            "designs_computed": self.designs_computed,
            "elapsed_s": self.elapsed,
            "designs_per_s": self.designs_computed / max(self.elapsed, 1e-9),
            "spec_hash": self.spec_hash,
            "notes": list(self.notes),
            **provenance(self.array),
        }


def parts_folder(output: Path) -> Path:
    """The working folder of a run writing ``output``."""
    return output.with_name(output.name + ".parts")


def sidecar(output: Path) -> Path:
    """The metadata file ``<output>.meta.json`` beside a CSV result."""
    return output.with_name(output.name + ".meta.json")


def lock_file(output: Path) -> Path:
    """The lock file ``.<output name>.lock`` beside ``output``, held by the run writing it."""
    return output.with_name(f".{output.name}.lock")


def _manifest(spec: SweepSpec) -> dict[str, Any]:
    return {
        "spec_hash": spec.digest(),
        "thermovib_version": thermovib_version(),
        "source": spec.source,
        "designs": spec.size,
        "chunk_size": spec.chunk_size,
        "chunks": spec.chunks,
        "schema_sha256": _schema_hash(spec),
        "parts_journal": JOURNAL,
        "columns": columns(spec),
    }


def csv_metadata(spec: SweepSpec) -> dict[str, Any]:
    """The sidecar ``<csv>.meta.json`` of a CSV result: version, spec hash, spec, column units."""
    return {
        "thermovib_version": thermovib_version(),
        "spec_hash": spec.digest(),
        "spec": spec.canonical(),
        "columns": columns(spec),
    }


def _schema_hash(spec: SweepSpec) -> str:
    cached = spec.__dict__.get("_schema_hash")
    if cached is None:
        cached = hashlib.sha256(schema(spec).serialize().to_pybytes()).hexdigest()
        object.__setattr__(spec, "_schema_hash", cached)
    return cached


def _existing_hash(output: Path, output_format: str) -> str | None:
    """The spec hash recorded in a finished result (Parquet metadata, or the CSV's sidecar), or None."""
    try:
        if output_format == "parquet":
            import pyarrow.parquet as pq

            metadata = pq.read_schema(output).metadata or {}
            value = metadata.get(b"thermovib.spec_hash")
            return value.decode() if value else None
        recorded = json.loads(sidecar(output).read_text(encoding="utf-8")).get("spec_hash")
        return recorded if isinstance(recorded, str) else None
    except Exception:  # any unreadable file is simply not this sweep's result
        return None


# --------------------------------------------------------------------------------------------
# The lock: one run per output
# --------------------------------------------------------------------------------------------


@contextlib.contextmanager
def output_lock(output: Path) -> Iterator[None]:
    """Hold the lock of ``output`` for the block; InputError if another live run holds it.

    The lock is an advisory ``flock`` on :func:`lock_file`, which records the owner's PID and host.
    The kernel releases it when its owner dies, however it dies, so a lock file left by a killed
    run is recognised as stale and taken over. Where ``flock`` is not supported the recorded PID is
    checked instead.
    """
    path = lock_file(output)
    try:
        output.parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:  # a folder on the way is a file
        raise OSError(errno.ENOTDIR, "Not a directory (a folder on the path is a file)", str(output)) from None
    except OSError as error:
        raise error_about(error, output) from None
    while True:
        try:
            handle = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o666)
        except OSError as error:
            raise error_about(error, output) from None
        try:
            _acquire(handle, path, output)
            if os.path.samestat(os.fstat(handle), os.stat(path, follow_symlinks=False)):
                break  # (else the previous owner removed the file between our open and our lock)
        except FileNotFoundError:
            pass
        except BaseException:
            os.close(handle)
            raise
        os.close(handle)
    try:
        os.ftruncate(handle, 0)
        owner = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.time()}
        os.write(handle, (json.dumps(owner) + "\n").encode())
        yield
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)
        os.close(handle)


def _acquire(handle: int, path: Path, output: Path) -> None:
    if fcntl is not None:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return
        except BlockingIOError:
            raise InputError(f"--out = {str(output)!r}: another run is writing this output{_owner(path)}") from None
        except OSError:  # no flock on this file system: fall back on the recorded PID
            pass
    owner = _owner_record(path)
    if owner and owner.get("host") == socket.gethostname() and _alive(owner.get("pid")):
        raise InputError(f"--out = {str(output)!r}: another run is writing this output{_owner(path)}")


def _owner_record(path: Path) -> dict[str, Any] | None:
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


def _owner(path: Path) -> str:
    record = _owner_record(path)
    if not record or not isinstance(record.get("pid"), int):
        return ""
    return f" (PID {record['pid']} on {escape(str(record.get('host', '?')))}); wait for it to finish"


def _alive(pid: Any) -> bool:
    if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0:
        return False
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


# --------------------------------------------------------------------------------------------
# Parts and their manifest entries
# --------------------------------------------------------------------------------------------


def _entry(spec: SweepSpec, index: int, data: bytes) -> dict[str, Any]:
    start, stop = spec.chunk_range(index)
    return {
        "part": index,
        "start": start,
        "stop": stop,
        "rows": stop - start,
        "schema": _schema_hash(spec),
        "bytes": len(data),
        "sha256": hashlib.sha256(data).hexdigest(),
    }


def _part_bytes(table) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return sink.getvalue().to_pybytes()


def _write_part(spec: SweepSpec, index: int, table, folder: Path) -> dict[str, Any]:
    """Write part ``index`` atomically; its manifest entry (range, rows, schema, checksum)."""
    data = _part_bytes(table)
    path = folder / _PART.format(index)
    with atomic_target(path) as temporary:
        try:
            temporary.write_bytes(data)
        except OSError as error:
            raise error_about(error, path) from None
    return _entry(spec, index, data)


def _read_journal(folder: Path) -> dict[int, dict[str, Any]]:
    """The manifest's part entries by part number; torn or damaged lines are ignored."""
    try:
        text = (folder / JOURNAL).read_bytes().decode("utf-8", errors="replace")
    except FileNotFoundError:
        return {}
    entries = {}
    for line in text.splitlines():
        try:
            entry = json.loads(line)
        except ValueError:
            continue
        if isinstance(entry, dict) and isinstance(entry.get("part"), int):
            entries[entry["part"]] = entry
    return entries


def _check_part(spec: SweepSpec, folder: Path, index: int, entry: dict[str, Any] | None):
    """(entry, None) for a sound part, (None, why) for a damaged one."""
    import pyarrow.parquet as pq

    path = folder / _PART.format(index)
    if path.is_symlink() or not path.is_file():
        return None, "is not a regular file"
    start, stop = spec.chunk_range(index)
    data = path.read_bytes()
    if entry is not None:
        expected = _entry(spec, index, b"")
        for key in ("start", "stop", "rows", "schema"):
            if entry.get(key) != expected[key]:
                return None, f"its manifest entry has {key} = {escape(repr(entry.get(key)))[:40]}, not {expected[key]}"
        if entry.get("bytes") != len(data) or entry.get("sha256") != hashlib.sha256(data).hexdigest():
            return None, "its checksum differs from the one in the manifest"
        return entry, None
    # No entry (the run stopped between the part's rename and its entry): check the content itself.
    import pyarrow as pa

    try:
        table = pq.read_table(pa.BufferReader(data))
    except Exception:  # pyarrow raises several kinds for a damaged file
        return None, "is not a readable Parquet file"
    if not table.schema.equals(schema(spec), check_metadata=True):
        return None, "holds a table of another schema or sweep"
    if table.num_rows != stop - start:
        return None, f"holds {table.num_rows} rows, not {stop - start}"
    if not np.array_equal(table.column("design").to_numpy(), np.arange(start, stop)):
        return None, "holds the designs of another part"
    return _entry(spec, index, data), None


_OURS = re.compile(r"(manifest\.json|manifest\.parts\.jsonl|part-\d{8}\.parquet|\..+\.tmp)")


def _remove_folder(folder: Path) -> None:
    """Remove a parts folder: only the files a run writes there, never through a symbolic link."""
    if folder.is_symlink() or not folder.is_dir():
        raise InputError(f"{folder}: is not a folder of thermovib's (a symbolic link or a file); remove it yourself")
    foreign = sorted(child.name for child in folder.iterdir() if not _OURS.fullmatch(child.name) or child.is_dir())
    if foreign:
        shown = ", ".join(escape(name) for name in foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise InputError(f"{folder}: holds files thermovib did not write ({shown}); remove them yourself")
    for child in folder.iterdir():
        child.unlink(missing_ok=True)
    folder.rmdir()


def _part_hashes(folder: Path) -> set[str]:
    """The spec hashes recorded in the readable part files of ``folder``."""
    import pyarrow.parquet as pq

    found = set()
    for path in sorted(folder.glob("part-*.parquet")):
        try:
            value = (pq.read_schema(path).metadata or {}).get(b"thermovib.spec_hash")
        except Exception:  # a damaged part says nothing about whose it is
            continue
        if value:
            found.add(value.decode(errors="replace"))
    return found


@dataclass
class _State:
    """What :func:`prepare` found: the parts folder, whether the result is done, the sound parts."""

    folder: Path
    done: bool = False
    sound: dict[int, dict[str, Any]] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def prepare(spec: SweepSpec, output: Path, *, overwrite: bool = False) -> tuple[Path, bool]:
    """Check ``output`` and its parts folder; return (folder, whether ``output`` is already this sweep's).

    Raises InputError, before anything is written, if ``output`` or the folder belong to a
    different sweep and ``overwrite`` is not set.
    """
    state = _prepare(spec, output, overwrite=overwrite)
    return state.folder, state.done


def _prepare(spec: SweepSpec, output: Path, *, overwrite: bool) -> _State:
    folder = parts_folder(output)
    state = _State(folder)
    digest = spec.digest()
    if output.is_dir():
        raise InputError(f"--out = {str(output)!r}: is a folder; give a file name")
    if folder.is_symlink() or (folder.exists() and not folder.is_dir()):
        raise InputError(
            f"{folder}: is a symbolic link or a file, not a parts folder of thermovib's; remove it or choose another --out"
        )
    if output.exists() and not overwrite:
        if _existing_hash(output, spec.format) == digest:
            if folder.exists():  # a run that stopped between writing the result and tidying up
                _remove_folder(folder)
            state.done = True
            return state
        raise InputError(
            f"--out = {str(output)!r}: exists and is not the result of this spec; use --overwrite to replace it"
        )
    if not folder.exists():
        return state
    manifest, problem = _read_manifest(folder)
    if manifest is not None and manifest["spec_hash"] != digest:
        if not overwrite:
            raise InputError(
                f"{folder}: holds parts of a different sweep (spec hash {escape(manifest['spec_hash'])[:12]}, "
                f"this spec {digest[:12]}); use --overwrite to discard them"
            )
        _remove_folder(folder)
        return state
    if manifest is None:
        others = _part_hashes(folder) - {digest}
        if others and not overwrite:
            raise InputError(
                f"{folder}: {MANIFEST} {problem}, and the parts are of a different sweep (spec hash "
                f"{escape(sorted(others)[0])[:12]}, this spec {digest[:12]}); use --overwrite to discard them"
            )
        if others:
            _remove_folder(folder)
            return state
        if any(folder.glob("part-*.parquet")):
            state.notes.append(f"{folder / MANIFEST}: {problem}; rebuilt from the parts that verify")
    journal = _read_journal(folder)
    for path in sorted(folder.glob("part-*.parquet")):
        match = re.fullmatch(r"part-(\d{8})\.parquet", path.name)
        index = int(match.group(1)) if match else -1
        if not 0 <= index < spec.chunks:
            state.notes.append(f"{path}: not a part of this sweep ({spec.chunks} parts); removed")
            path.unlink()
            continue
        entry, why = _check_part(spec, folder, index, journal.get(index))
        if entry is None:
            state.notes.append(f"{path.name}: {why}; recomputing it")
            path.unlink()
        else:
            state.sound[index] = entry
    return state


def _read_manifest(folder: Path) -> tuple[dict[str, Any] | None, str]:
    """(manifest, "") or (None, what is wrong with it)."""
    path = folder / MANIFEST
    try:
        data = json.loads(path.read_bytes())
    except FileNotFoundError:
        return None, "is missing"
    except (OSError, ValueError) as error:
        return None, f"is damaged ({escape(str(error))[:80]})"
    if not isinstance(data, dict) or not isinstance(data.get("spec_hash"), str):
        return None, "is damaged (no spec hash)"
    return data, ""


# --------------------------------------------------------------------------------------------
# Disk space
# --------------------------------------------------------------------------------------------

_BYTES_PER_VALUE = {"parquet": 8.5, "csv": 16.0}
"""Bytes per number of a part or result, measured on the example specs (float64 columns)."""


def disk_estimate(spec: SweepSpec, designs: int | None = None) -> tuple[int, int]:
    """Estimated bytes of the parts of ``designs`` designs (default all) and of the merged result."""
    designs = spec.size if designs is None else designs
    values = len(columns(spec)) - 1  # status and reason are dictionary-encoded or short; counted as one
    parts = int(designs * values * _BYTES_PER_VALUE["parquet"])
    merged = int(spec.size * values * _BYTES_PER_VALUE[spec.format])
    return parts, merged


_IN_FLIGHT_CHUNKS = 16
"""Parts on disk at once, at most, when each part is deleted as soon as it is merged."""


def _check_disk(spec: SweepSpec, output: Path, remaining: int, notes: list[str]) -> bool:
    """Whether parts must be deleted once merged (the parts and the result do not fit together).

    InputError, before anything is written, if even the result and the parts in flight do not fit.
    """
    parts, merged = disk_estimate(spec, remaining)
    try:
        free = shutil.disk_usage(output.parent).free
    except OSError:
        return False
    if parts + merged <= free:
        return False
    in_flight = disk_estimate(spec, min(remaining, _IN_FLIGHT_CHUNKS * spec.chunk_size))[0]
    if merged + in_flight <= free:
        notes.append(
            f"{output}: {output.parent} has {_size(free)} free, too little for the parts ({_size(parts)}) and the "
            f"result ({_size(merged)}) together: each part is deleted once merged, so an interrupted run "
            "recomputes the parts merged so far"
        )
        return True
    raise InputError(
        f"--out = {str(output)!r}: the sweep needs about {_size(parts + merged)} ({_size(parts)} of parts, "
        f"then {_size(merged)} of result; at least {_size(merged + in_flight)} deleting each part once merged) "
        f"and {output.parent} has {_size(free)} free; free some space, split the spec or choose another --out"
    )


def _size(count: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if count < 1000 or unit == "PB":
            return f"{count:.3g} {unit}"
        count /= 1000
    return f"{count:.3g} PB"


def _notify(notes: list[str]) -> None:
    """Each note as one warning line on stderr."""
    for note in notes:
        print(f"thermovib: warning: {escape(note)}", file=sys.stderr)


def run_sweep(
    spec: SweepSpec,
    output: str | Path | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    overwrite: bool = False,
    client: Any = None,
) -> SweepSummary:
    """Run (or resume) a sweep and write one row per design to ``output``.

    Parameters
    ----------
    spec : SweepSpec
    output : str or Path, optional
        Result file; default ``<spec name>.parquet`` (or ``.csv``) in the current folder.
    workers : int, optional
        Run the chunks on a local Dask cluster of this many worker processes.
    scheduler : str, optional
        Address of an existing Dask scheduler to run the chunks on (thermovib must be
        installed on its workers; results travel back to this process, so no shared file
        system is needed).
    progress : bool, optional
        Show a progress bar (tqdm, on stderr) with the rate and the remaining time.
    overwrite : bool, optional
        Replace an existing result or parts folder of a different spec.
    client : dask.distributed.Client, optional
        Run the chunks on this client's cluster (for example one from :func:`local_cluster`,
        kept across several sweeps); it stays open. If it was made from a cluster object in this
        process, its workers write the parts themselves.

    Returns
    -------
    SweepSummary

    Notes
    -----
    Damaged parts found on resuming (see the module docstring) are named on stderr, one line
    each, recomputed, and listed in the summary's ``notes``.
    """
    _pyarrow()
    started = time.perf_counter()
    if sum(option is not None for option in (workers, scheduler, client)) > 1:
        raise InputError("--workers, --scheduler and client: give at most one")
    if workers is not None:
        _check_workers(workers)  # before anything is written
    if output is None:
        output = (
            Path(Path(spec.source).stem + "." + spec.format)
            if spec.source != "<spec>"
            else Path("sweep." + spec.format)
        )
    output = Path(output)
    if output.is_dir():
        raise InputError(f"--out = {str(output)!r}: is a folder; give a file name")
    with output_lock(output):
        state = _prepare(spec, output, overwrite=overwrite)
        _notify(state.notes)
        if state.done:
            return _summary(spec, output, [], started, _count(output, spec), state.notes)
        missing = [index for index in range(spec.chunks) if index not in state.sound]
        notes: list[str] = []
        thrifty = _check_disk(spec, output, sum(stop - start for start, stop in map(spec.chunk_range, missing)), notes)
        _notify(notes)
        state.notes += notes
        tally = _run(spec, output, state, missing, workers, scheduler, client, progress, thrifty)
        try:
            _remove_folder(state.folder)
        except InputError as error:  # the result is complete; what is left is not ours to delete
            state.notes.append(str(error))
            _notify([str(error)])
    return _summary(spec, output, missing, started, tally, state.notes)


def _run(spec, output, state, missing, workers, scheduler, client, progress, thrifty=False) -> _Tally:
    folder = state.folder
    with contextlib.ExitStack() as stack:
        if workers is not None:
            client = stack.enter_context(local_cluster(workers))
        elif scheduler is not None:
            client = stack.enter_context(_remote(scheduler))
        if output.exists() or output.is_symlink():
            output.unlink()
        if spec.format == "csv":
            sidecar(output).unlink(missing_ok=True)
        folder.mkdir(parents=True, exist_ok=True)
        if _read_manifest(folder)[0] is None:
            write_atomic(folder / MANIFEST, json.dumps(_manifest(spec), indent=2) + "\n")
        for stray in folder.glob(".*.tmp"):  # left by a killed run (we hold the lock)
            if not stray.is_dir():
                stray.unlink(missing_ok=True)
        merging = re.compile(re.escape(f".{output.name}.") + r"\d+\.tmp")  # a result half-merged by a killed run
        for stray in output.parent.glob(f".{output.name}.*.tmp"):
            if merging.fullmatch(stray.name) and not stray.is_dir():
                stray.unlink(missing_ok=True)
        journal = _Journal(folder, spec, state.sound)
        stack.callback(journal.close)
        bar = stack.enter_context(_progress_bar(spec, missing, progress))
        merger = _Merger(spec, folder, output, journal, thrifty=thrifty)
        try:
            merger.advance()  # parts left by an interrupted run go in first
            if client is None:
                _consume(((index, compute_chunk(spec, index)) for index in missing), spec, folder, bar, merger)
            else:
                try:
                    _run_dask(spec, missing, folder, bar, merger, client)
                except InputError:
                    raise
                except Exception as error:
                    if scheduler is None or (isinstance(error, OSError) and error.filename):  # a file of ours
                        raise
                    text = str(error).splitlines()[0] if str(error) else ""
                    raise ConnectionError(
                        f"--scheduler = {escape(scheduler)!r}: lost the scheduler ({type(error).__name__}"
                        f"{': ' + escape(text)[:120] if text else ''}); {len(journal.entries)} of {spec.chunks} "
                        "parts are kept: run the same command again to resume"
                    ) from None
            merger.finish()
        except BaseException:
            merger.abort()
            raise
    return merger.tally


class _Tally:
    """What the finished result holds, counted part by part: designs per status, and the valid
    designs whose single-mode omega_0 is more than :data:`FREQUENCY_TOLERANCE` off the exact first
    flexural frequency (column ``omega0_error``), with the worst of them."""

    def __init__(self) -> None:
        self.statuses = dict.fromkeys(STATUSES, 0)
        self.valid = 0
        self.omega0_off = 0
        self.worst: tuple[float, int] | None = None  # (omega0_error, design)

    def add(self, part: Any) -> None:
        import pyarrow.compute as pc

        for entry in pc.value_counts(part.column("status")).to_pylist():
            self.statuses[entry["values"]] = self.statuses.get(entry["values"], 0) + entry["counts"]
        if "omega0_error" not in part.column_names:
            return
        # The valid designs by status, compared in Arrow (a tenth of the cost of converting the
        # strings to Python); a valid design's error is never null.
        ok = np.asarray(pc.fill_null(pc.equal(part.column("status"), "ok"), False))
        self.valid += int(ok.sum())
        error = np.asarray(pc.fill_null(part.column("omega0_error"), 0.0), dtype=float)
        off = ok & (np.abs(error) > FREQUENCY_TOLERANCE)
        self.omega0_off += int(off.sum())
        if off.any():
            index = int(np.argmax(np.where(off, np.abs(error), -1.0)))
            if self.worst is None or abs(error[index]) > abs(self.worst[0]):
                self.worst = (float(error[index]), int(part.column("design")[index].as_py()))

    def note(self, axial_load: str = "case") -> str | None:
        """The warning for designs whose omega_0 is off, or None; ``axial_load`` is the spec's preload rule."""
        if not self.omega0_off or self.worst is None:
            return None
        error, design = self.worst
        text = (
            f"{self.omega0_off} of {self.valid} valid designs have the single-mode omega_0 (Eq. 31a) more than "
            f"{100 * FREQUENCY_TOLERANCE:g} % off the exact first flexural frequency (worst: design {design}, "
            f"{100 * error:+.1f} %); their kappa and flutter margin inherit that error (column omega0_error)"
        )
        if axial_load == "equilibrium":
            return text
        return (
            f"{text}. With P as given (sweep.axial_load = 'case'), a P off the blankets' pull 2 b F_x is a "
            f"cause: {PRELOAD_CAUSE}; sweep.axial_load = 'equilibrium' gives each design P = 2 b F_x"
        )


class _Journal:
    """The manifest's part entries, appended one line per part as each is written."""

    def __init__(self, folder: Path, spec: SweepSpec, sound: dict[int, dict[str, Any]]) -> None:
        self.path = folder / JOURNAL
        self.entries = dict(sound)
        recorded = _read_journal(folder)
        # Rewritten once at the start: only the entries of parts that verified, one per line.
        if any(recorded.get(index) != entry for index, entry in sound.items()) or len(recorded) != len(sound):
            write_atomic(self.path, "".join(json.dumps(self.entries[i]) + "\n" for i in sorted(self.entries)))
        try:
            self.stream = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 - closed by close()
        except OSError as error:
            raise error_about(error, self.path) from None

    def add(self, entry: dict[str, Any]) -> None:
        self.entries[entry["part"]] = entry
        try:
            self.stream.write(json.dumps(entry) + "\n")
            self.stream.flush()
        except OSError as error:
            raise error_about(error, self.path) from None

    def close(self) -> None:
        self.stream.close()


def _distributed():
    try:
        import dask
        import dask.distributed
    except ImportError:
        raise InputError("--workers / --scheduler need dask[distributed]: pip install 'thermovib[sweep]'") from None
    return dask


def _check_workers(workers: Any) -> None:
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(f"--workers = {workers!r}: must be an integer >= 1")


@contextlib.contextmanager
def local_cluster(workers: int) -> Iterator[Any]:
    """A Dask client on a new cluster of ``workers`` single-threaded processes on this machine.

    The workers are started with the settings the sweep engine wants (see ``_LOCAL_WORKER_CONFIG``);
    the cluster is shut down when the ``with`` block ends. Use it to run several sweeps on one
    cluster: ``with local_cluster(2) as client: run_sweep(spec, out, client=client)``.
    """
    _check_workers(workers)
    dask = _distributed()
    with dask.config.set(_LOCAL_WORKER_CONFIG):
        cluster = dask.distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        )
    with cluster, dask.distributed.Client(cluster) as client:
        yield client


@contextlib.contextmanager
def _remote(scheduler: str) -> Iterator[Any]:
    """A client of the scheduler at ``scheduler``; InputError "cannot connect to ADDRESS: reason".

    The address is first probed on a connection of its own (connect, Dask handshake and an
    ``identity`` request, each within :data:`CONNECT_TIMEOUT_S`), so that a server that is not a
    Dask scheduler, or one that accepts and never answers, is refused in seconds; the client's
    own requests then have a timeout too (:data:`REQUEST_TIMEOUT_S`).
    """
    dask = _distributed()
    reason = _probe(scheduler)
    if reason is None:
        settings = {
            "distributed.comm.timeouts.connect": f"{CONNECT_TIMEOUT_S}s",
            "distributed.comm.timeouts.tcp": f"{REQUEST_TIMEOUT_S}s",
        }
        try:
            with dask.config.set(settings):
                client = dask.distributed.Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
        except Exception as error:  # whatever the client raises, the answer is the same
            reason = _reason(error)
    if reason is not None:
        raise InputError(f"--scheduler = {escape(scheduler)!r}: cannot connect to {escape(scheduler)}: {reason}")
    # A lost scheduler is reported by the runner in one line; distributed's own log of the lost
    # connection (a traceback per reconnection attempt) would bury it.
    names = ["distributed", *(name for name in logging.root.manager.loggerDict if name.startswith("distributed."))]
    levels = {name: logging.getLogger(name).level for name in names}
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL)
    try:
        with client:
            yield client
    finally:
        for name, level in levels.items():
            logging.getLogger(name).setLevel(level)


def _reason(error: BaseException) -> str:
    if isinstance(error, MemoryError):
        return "it answers, but not as a Dask scheduler"
    if isinstance(error, TimeoutError) or "Timed out" in str(error):
        return f"no answer within {CONNECT_TIMEOUT_S:g} s"
    text = str(error).splitlines()[0] if str(error) else type(error).__name__
    return escape(text)[:200]


def _probe(scheduler: str) -> str | None:
    """None if a Dask scheduler answers at ``scheduler`` in time, else why not (run in a thread of its own)."""
    from distributed.comm import connect

    outcome: list[str | None] = []

    async def identity() -> str | None:
        comm = await asyncio.wait_for(connect(scheduler, timeout=CONNECT_TIMEOUT_S), CONNECT_TIMEOUT_S + 1)
        try:
            await asyncio.wait_for(comm.write({"op": "identity", "reply": True}), CONNECT_TIMEOUT_S)
            reply = await asyncio.wait_for(comm.read(), CONNECT_TIMEOUT_S)
        finally:
            comm.abort()
        if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
            return "it answers, but not as a Dask scheduler"
        return None

    def run() -> None:
        try:
            outcome.append(asyncio.run(identity()))
        except BaseException as error:
            outcome.append(_reason(error))

    thread = threading.Thread(target=run, daemon=True, name="thermovib-scheduler-probe")
    thread.start()
    thread.join(3 * CONNECT_TIMEOUT_S + 2)
    return outcome[0] if outcome else f"no answer within {CONNECT_TIMEOUT_S:g} s"


_LOCAL_WORKER_CONFIG = {
    # Dask starts workers with MALLOC_TRIM_THRESHOLD_=64 KiB, which hands every freed block of the
    # engine (8192 float64 = 64 KiB) back to the OS, so the next block page-faults afresh: the
    # chunks ran about 40 % slower on a worker than in-process. With both thresholds at 64 MiB the
    # blocks stay mapped (about 10 % faster than glibc's defaults in-process, too).
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": 64 * 2**20,
    "distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_": 64 * 2**20,
    # The statistical profiler samples every worker thread 100 times a second; nobody reads it here.
    "distributed.worker.profile.enabled": False,
}


def _progress_bar(spec: SweepSpec, missing: list[int], enabled: bool):
    """tqdm on stderr over all designs, starting at those already done (rate and ETA shown)."""
    from tqdm import tqdm

    remaining = sum(stop - start for start, stop in map(spec.chunk_range, missing))
    return tqdm(
        total=spec.size,
        initial=spec.size - remaining,
        unit="design",
        unit_scale=True,
        file=sys.stderr,
        disable=not enabled,
        dynamic_ncols=True,
        smoothing=0.05,
        desc="sweep",
    )


def _consume(results, spec: SweepSpec, folder: Path, bar, merger: _Merger) -> None:
    for index, table in results:
        entry = _write_part(spec, index, table, folder)
        merger.journal.add(entry)
        bar.update(table.num_rows)
        merger.advance(index, table)


def _run_dask(spec: SweepSpec, missing: list[int], folder: Path, bar, merger: _Merger, client) -> None:
    """Run the ``missing`` chunks as a few large Dask tasks of consecutive chunks.

    Each task evaluates ``_GROUP`` chunks or fewer, so the scheduler, the serialisation and the
    task's set-up are paid once per group, not once per chunk; two tasks per worker are in flight.
    Workers of a local cluster share this file system and write their parts themselves (memory:
    one chunk per worker); those of a remote cluster send the tables back (memory: two groups per
    worker).
    """
    from dask.distributed import as_completed

    workers = max(len(client.scheduler_info().get("workers", {})), 1)
    groups = _groups(missing, workers)
    pending = iter(groups)
    spec_future = client.scatter(spec, broadcast=True)
    target = str(folder) if getattr(client, "cluster", None) is not None else None
    futures = as_completed()
    for group in _take(pending, 2 * workers):
        futures.add(client.submit(_chunk_group, spec_future, group, target, pure=False))
    for future in futures:
        done = future.result()
        future.release()
        for index, rows, table, entry in done:
            if table is not None:
                entry = _write_part(spec, index, table, folder)
            merger.journal.add(entry)
            bar.update(rows)
            merger.advance(index, table)
        for following in _take(pending, 1):
            futures.add(client.submit(_chunk_group, spec_future, following, target, pure=False))


_GROUP = 8
"""Most chunks per Dask task: large enough to amortise the per-task cost, small enough for progress."""


def _groups(missing: list[int], workers: int) -> list[list[int]]:
    """``missing`` cut into runs of consecutive chunks, at most ``_GROUP`` long, about four per worker."""
    size = max(1, min(_GROUP, -(-len(missing) // (4 * workers))))
    groups: list[list[int]] = []
    for index in missing:
        if groups and len(groups[-1]) < size and groups[-1][-1] == index - 1:
            groups[-1].append(index)
        else:
            groups.append([index])
    return groups


def _take(iterator, count: int) -> list:
    out = []
    for _ in range(count):
        try:
            out.append(next(iterator))
        except StopIteration:
            break
    return out


def _chunk_group(spec: SweepSpec, indices: list[int], folder: str | None) -> list[tuple[int, int, Any, Any]]:
    """Run on a worker: (index, rows, table, entry) of each chunk.

    With ``folder`` each part is written there by the worker (table None, its manifest entry
    returned); without, the table travels back (entry None).
    """
    done: list[tuple[int, int, Any, Any]] = []
    for index in indices:
        table = compute_chunk(spec, index)
        if folder is None:
            done.append((index, table.num_rows, table, None))
        else:
            entry = _write_part(spec, index, table, Path(folder))
            done.append((index, table.num_rows, None, entry))
    return done


class _Merger:
    """Appends the parts, in design order, to a temporary result file as they become available.

    Merging overlaps the computation; the file is renamed to the result only when every part is
    in (a CSV result's sidecar ``<csv>.meta.json`` is written just before). An interrupted run
    leaves no result (the temporary file is removed, or ignored and rewritten from the parts by
    the next run). The designs per status are counted on the way, so the summary reads nothing back.
    """

    def __init__(
        self, spec: SweepSpec, folder: Path, output: Path, journal: _Journal, *, thrifty: bool = False
    ) -> None:
        import pyarrow.csv as pcsv
        import pyarrow.parquet as pq

        self.spec, self.folder, self.output, self.journal = spec, folder, output, journal
        self.thrifty = thrifty
        self.schema = schema(spec)
        self.next = 0
        self.tally = _Tally()
        self.temporary = output.with_name(f".{output.name}.{os.getpid()}.tmp")
        self.writer: Any = None
        try:
            if spec.format == "parquet":
                self.writer = pq.ParquetWriter(self.temporary, self.schema)
            else:
                self.writer = pcsv.CSVWriter(
                    str(self.temporary), self.schema, write_options=pcsv.WriteOptions(include_header=True)
                )
        except OSError as error:
            raise error_about(error, output) from None

    def _path(self, index: int) -> Path:
        return self.folder / _PART.format(index)

    def advance(self, index: int | None = None, table=None) -> None:
        """Append every part that is next in order; ``table`` is part ``index`` if already in memory."""
        import pyarrow.parquet as pq

        while self.next < self.spec.chunks and self.next in self.journal.entries:
            if table is not None and index == self.next:
                part = table
            else:
                part = pq.read_table(self._path(self.next), schema=self.schema)
            try:
                self.writer.write_table(part)
            except OSError as error:
                raise error_about(error, self.output) from None
            self.tally.add(part)
            if self.thrifty:  # the disk holds the result, not the result and the parts
                self._path(self.next).unlink(missing_ok=True)
            self.next += 1

    def finish(self) -> None:
        self.advance()
        if self.next != self.spec.chunks:
            raise InputError(f"{self.folder}: {_PART.format(self.next)} missing after the run")
        try:
            self._close()
        except OSError as error:
            raise error_about(error, self.output) from None
        if self.spec.format == "csv":
            write_atomic(sidecar(self.output), json.dumps(csv_metadata(self.spec), indent=2) + "\n")
        os.replace(self.temporary, self.output)

    def abort(self) -> None:
        try:
            self._close()
        except OSError:
            pass
        finally:
            self.temporary.unlink(missing_ok=True)

    def _close(self) -> None:
        if self.writer is not None:
            writer, self.writer = self.writer, None
            writer.close()


def _count(output: Path, spec: SweepSpec) -> _Tally:
    """The tally of a finished result, read a batch at a time (memory: one batch).

    The omega_0 check needs the file's ``omega0_error`` column, which a result written before
    thermovib wrote that column lacks (its spec hash is the same): such a file is counted by status.
    """
    tally = _Tally()
    target = schema(spec)
    checked = ["design", "status", "omega0_error"] if "omega0_error" in _result_names(output) else ["status"]
    types = {name: target.field(name).type for name in checked}
    for batch in iter_results(output, columns=checked, types=types):
        tally.add(batch)
    return tally


def _result_names(path: Path) -> list[str]:
    """The column names of a result file (Parquet schema, or the CSV's header line)."""
    import pyarrow.parquet as pq

    if path.suffix.lower() != ".csv":
        return list(pq.read_schema(path).names)
    with open(path, encoding="utf-8", newline="") as stream:
        for line in stream:
            if not line.startswith("#"):
                return next(csv.reader([line]), [])
    return []


def _summary(
    spec: SweepSpec, output: Path, computed: list[int], started: float, tally: _Tally, notes: list[str]
) -> SweepSummary:
    """The run's summary; the finished result's omega_0 warning, if any, is printed and added to the notes."""
    designs = sum(stop - start for start, stop in map(spec.chunk_range, computed))
    found = [note] if (note := tally.note(spec.axial_load)) else []
    _notify(found)
    return SweepSummary(
        output,
        sum(tally.statuses.values()),
        tally.statuses,
        spec.chunks,
        len(computed),
        designs,
        time.perf_counter() - started,
        spec.digest(),
        spec.base,
        (*notes, *found),
    )


def _csv_convert_options():
    pa = _pyarrow()
    import pyarrow.csv as pcsv

    return pcsv.ConvertOptions(strings_can_be_null=False, column_types={"reason": pa.string(), "status": pa.string()})


def _comment_lines(path: Path) -> int:
    count = 0
    with open(path, "rb") as stream:
        for line in stream:
            if not line.startswith(b"#"):
                break
            count += 1
    return count


def iter_results(
    path: str | Path, columns: list[str] | None = None, types: dict[str, Any] | None = None
) -> Iterator[Any]:
    """A sweep result file (Parquet or CSV) as pyarrow record batches, one at a time.

    ``types`` gives the Arrow type of CSV columns, which a CSV reader would otherwise guess from
    its first block (a column whose first rows are empty, invalid designs, would be typed null).
    """
    _pyarrow()
    import pyarrow.csv as pcsv
    import pyarrow.parquet as pq

    path = Path(path)
    if path.suffix.lower() == ".csv":
        options = _csv_convert_options()
        if types:
            options.column_types = {**options.column_types, **types}
        if columns:
            options.include_columns = columns
        skip = pcsv.ReadOptions(skip_rows=_comment_lines(path))
        with pcsv.open_csv(path, read_options=skip, convert_options=options) as reader:
            yield from reader
        return
    yield from pq.ParquetFile(path).iter_batches(columns=columns)


def read_results(path: str | Path, columns: list[str] | None = None):
    """A sweep result file (Parquet or CSV, plain with its ``.meta.json`` sidecar) as a pyarrow.Table."""
    _pyarrow()
    import pyarrow.csv as pcsv
    import pyarrow.parquet as pq

    path = Path(path)
    if path.suffix.lower() == ".csv":
        options = pcsv.ReadOptions(skip_rows=_comment_lines(path))  # earlier versions wrote "# ..." lines first
        table = pcsv.read_csv(path, read_options=options, convert_options=_csv_convert_options())
        return table.select(columns) if columns else table
    return pq.read_table(path, columns=columns)
