"""Chunked, resumable sweep execution, serial or on a Dask cluster, to Parquet or CSV.

A run of a :class:`~thermovib.sweep.spec.SweepSpec` with output ``OUT`` works in the folder
``OUT.parts/``:

* ``manifest.json`` records the spec hash (:meth:`SweepSpec.digest`), the number of designs and
  chunks, and the columns with their units;
* ``part-NNNNNNNN.parquet`` holds chunk N, written atomically (temporary file, then rename)
  the moment it is computed, so a part file that exists is complete.

A run that is interrupted (Ctrl-C, kill -9, a lost worker) and started again with the same
spec computes only the missing chunks; a folder with a different spec hash is refused. While
the run goes on, the parts are appended in design order to a temporary file next to ``OUT``,
which is renamed to ``OUT`` when the last part is in; then the folder is removed. The result
does not depend on the interruption, the chunk order or the number of workers: every chunk is
a pure function of (spec, index), and the tests check that the files are byte-identical.

Memory is bounded by the chunk size: designs are generated per chunk, and the result is
assembled one part at a time. On Dask, a task is a run of up to eight consecutive chunks (so the
per-task cost is paid once per run, not once per chunk) and two tasks per worker are in flight;
workers of a local cluster write their parts themselves and hold one chunk at a time.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from thermovib.errors import InputError
from thermovib.evaluation import STATUSES, evaluate_designs
from thermovib.results import atomic_target, provenance, thermovib_version, write_atomic
from thermovib.sweep.spec import SweepSpec

MANIFEST = "manifest.json"
CONNECT_TIMEOUT_S = 5.0
"""How long ``--scheduler`` waits for the scheduler to answer [s]."""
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
    results = evaluate_designs(batch, spec.outputs, modes=spec.modes)
    target = schema(spec)
    data = {}
    for name in target.names:
        if name in inputs:
            data[name] = inputs[name]
        elif name == "truss.axial_load":
            data[name] = batch["truss.axial_load"]
        else:
            data[name] = results[name]
    arrays = [pa.array(data[f.name], type=f.type) for f in target]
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
            **provenance(self.array),
        }


def parts_folder(output: Path) -> Path:
    """The working folder of a run writing ``output``."""
    return output.with_name(output.name + ".parts")


def _manifest(spec: SweepSpec) -> dict[str, Any]:
    return {
        "spec_hash": spec.digest(),
        "thermovib_version": thermovib_version(),
        "source": spec.source,
        "designs": spec.size,
        "chunk_size": spec.chunk_size,
        "chunks": spec.chunks,
        "columns": columns(spec),
    }


def _existing_hash(output: Path, output_format: str) -> str | None:
    """The spec hash recorded in a finished result file, or None if it has none."""
    try:
        if output_format == "parquet":
            import pyarrow.parquet as pq

            metadata = pq.read_schema(output).metadata or {}
            value = metadata.get(b"thermovib.spec_hash")
            return value.decode() if value else None
        with open(output, encoding="utf-8") as stream:
            for line in stream:
                if not line.startswith("#"):
                    return None
                if line.startswith("# spec_hash: "):
                    return line.split(":", 1)[1].strip()
    except Exception:
        return None
    return None


def prepare(spec: SweepSpec, output: Path, *, overwrite: bool = False) -> tuple[Path, bool]:
    """Check ``output`` and its parts folder; return (folder, whether ``output`` is already this sweep's).

    Raises InputError, before anything is written, if ``output`` or the folder belong to a
    different sweep and ``overwrite`` is not set.
    """
    folder = parts_folder(output)
    digest = spec.digest()
    if output.is_dir():
        raise InputError(f"--out = {str(output)!r}: is a folder; give a file name")
    if output.exists() and not overwrite:
        if _existing_hash(output, spec.format) == digest:
            if folder.exists():  # a run that stopped between writing the result and tidying up
                _remove_folder(folder)
            return folder, True
        raise InputError(
            f"--out = {str(output)!r}: exists and is not the result of this spec; use --overwrite to replace it"
        )
    manifest_path = folder / MANIFEST
    if folder.exists():
        try:
            recorded = json.loads(manifest_path.read_text(encoding="utf-8")).get("spec_hash")
        except (OSError, ValueError):
            recorded = None
        if recorded != digest:
            if not overwrite:
                raise InputError(
                    f"{folder}: holds parts of a different sweep (spec hash {str(recorded)[:12]}, this "
                    f"spec {digest[:12]}); use --overwrite to discard them"
                )
            _remove_folder(folder)
    return folder, False


def _remove_folder(folder: Path) -> None:
    for child in folder.iterdir():
        child.unlink()
    folder.rmdir()


def _missing(spec: SweepSpec, folder: Path) -> list[int]:
    for stray in folder.glob(".*.tmp"):  # left by a killed run
        stray.unlink(missing_ok=True)
    return [index for index in range(spec.chunks) if not (folder / _PART.format(index)).exists()]


def _write_part(table, path: Path) -> None:
    import pyarrow.parquet as pq

    with atomic_target(path) as temporary:
        pq.write_table(table, temporary)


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
    folder, done = prepare(spec, output, overwrite=overwrite)
    if done:
        return _summary(spec, output, [], started)
    with contextlib.ExitStack() as stack:
        if workers is not None:
            client = stack.enter_context(local_cluster(workers))
        elif scheduler is not None:
            client = stack.enter_context(_remote(scheduler))
        if output.exists():
            output.unlink()
        folder.mkdir(parents=True, exist_ok=True)
        if not (folder / MANIFEST).exists():
            write_atomic(folder / MANIFEST, json.dumps(_manifest(spec), indent=2) + "\n")
        missing = _missing(spec, folder)
        for stray in output.parent.glob(f".{output.name}.*.tmp"):  # a result half-merged by a killed run
            stray.unlink(missing_ok=True)
        bar = stack.enter_context(_progress_bar(spec, missing, progress))
        merger = _Merger(spec, folder, output)
        try:
            merger.advance()  # parts left by an interrupted run go in first
            if client is None:
                _consume(((index, compute_chunk(spec, index)) for index in missing), folder, bar, merger)
            else:
                _run_dask(spec, missing, folder, bar, merger, client)
            merger.finish()
        except BaseException:
            merger.abort()
            raise
    _remove_folder(folder)
    return _summary(spec, output, missing, started)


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
    dask = _distributed()
    try:
        client = dask.distributed.Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
    except (OSError, TimeoutError, ValueError) as error:
        raise InputError(f"--scheduler = {scheduler!r}: cannot connect ({error})") from None
    with client:
        yield client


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


def _consume(results, folder: Path, bar, merger: _Merger) -> None:
    for index, table in results:
        _write_part(table, folder / _PART.format(index))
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
        for index, rows, table in done:
            if table is not None:
                _write_part(table, folder / _PART.format(index))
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


def _chunk_group(spec: SweepSpec, indices: list[int], folder: str | None) -> list[tuple[int, int, Any]]:
    """Run on a worker: (index, rows, table) of each chunk; each part written to ``folder`` if given (table None)."""
    done = []
    for index in indices:
        table = compute_chunk(spec, index)
        if folder is None:
            done.append((index, table.num_rows, table))
        else:
            _write_part(table, Path(folder) / _PART.format(index))
            done.append((index, table.num_rows, None))
    return done


class _Merger:
    """Appends the parts, in design order, to a temporary result file as they become available.

    Merging overlaps the computation; the file is renamed to the result only when every part is
    in. An interrupted run leaves no result (the temporary file is removed, or ignored and
    rewritten from the parts by the next run).
    """

    def __init__(self, spec: SweepSpec, folder: Path, output: Path) -> None:
        import pyarrow.csv as pcsv
        import pyarrow.parquet as pq

        self.spec, self.folder, self.output = spec, folder, output
        self.schema = schema(spec)
        self.next = 0
        self.temporary = output.with_name(f".{output.name}.{os.getpid()}.tmp")
        output.parent.mkdir(parents=True, exist_ok=True)
        self.stream = None
        if spec.format == "parquet":
            self.writer = pq.ParquetWriter(self.temporary, self.schema)
        else:
            units = ", ".join(f"{name} [{meta['unit'] or '-'}]" for name, meta in columns(spec).items())
            self.stream = open(self.temporary, "wb")  # noqa: SIM115 - held open across advance() calls, closed in _close()
            self.stream.write(
                (
                    f"# thermovib {thermovib_version()} sweep of {spec.source}\n"
                    f"# spec_hash: {spec.digest()}\n# units: {units}\n"
                ).encode()
            )
            self.writer = pcsv.CSVWriter(self.stream, self.schema, write_options=pcsv.WriteOptions(include_header=True))

    def _path(self, index: int) -> Path:
        return self.folder / _PART.format(index)

    def advance(self, index: int | None = None, table=None) -> None:
        """Append every part that is next in order; ``table`` is part ``index`` if already in memory."""
        import pyarrow.parquet as pq

        while self.next < self.spec.chunks and self._path(self.next).exists():
            if table is not None and index == self.next:
                part = table
            else:
                part = pq.read_table(self._path(self.next), schema=self.schema)
            self.writer.write_table(part)
            self.next += 1

    def finish(self) -> None:
        self.advance()
        if self.next != self.spec.chunks:
            raise InputError(f"{self.folder}: {_PART.format(self.next)} missing after the run")
        self._close()
        os.replace(self.temporary, self.output)

    def abort(self) -> None:
        try:
            self._close()
        finally:
            self.temporary.unlink(missing_ok=True)

    def _close(self) -> None:
        if self.writer is not None:
            self.writer.close()
            self.writer = None
        if self.stream is not None:
            self.stream.close()
            self.stream = None


def _summary(spec: SweepSpec, output: Path, computed: list[int], started: float) -> SweepSummary:
    import pyarrow.compute as pc

    statuses = dict.fromkeys(STATUSES, 0)
    table = read_results(output, columns=["status"])
    counts = pc.value_counts(table.column("status"))
    for entry in counts.to_pylist():
        statuses[entry["values"]] = entry["counts"]
    designs = sum(stop - start for start, stop in map(spec.chunk_range, computed))
    return SweepSummary(
        output,
        table.num_rows,
        statuses,
        spec.chunks,
        len(computed),
        designs,
        time.perf_counter() - started,
        spec.digest(),
        spec.base,
    )


def read_results(path: str | Path, columns: list[str] | None = None):
    """A sweep result file (Parquet or thermovib CSV) as a pyarrow.Table."""
    pa = _pyarrow()
    import pyarrow.csv as pcsv
    import pyarrow.parquet as pq

    path = Path(path)
    if path.suffix.lower() == ".csv":
        with open(path, "rb") as stream:
            skip = 0
            for line in stream:
                if not line.startswith(b"#"):
                    break
                skip += 1
        table = pcsv.read_csv(
            path,
            read_options=pcsv.ReadOptions(skip_rows=skip),
            convert_options=pcsv.ConvertOptions(
                strings_can_be_null=False, column_types={"reason": pa.string(), "status": pa.string()}
            ),
        )
        return table.select(columns) if columns else table
    return pq.read_table(path, columns=columns)
