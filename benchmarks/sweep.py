"""Benchmark of the sweep engine (issue 6): batch kernels vs. the scalar API, memory, Dask.

Measures, in one run on the same designs (a Monte Carlo around the SSF array of Table 1):

1. designs/s of the batch engine (:func:`thermovib.sweep.batch.evaluate_designs`) for the first
   flexural frequency, the first torsional frequency and the flutter margin (Eqs. 15-18, 31,
   36-37), in chunks of ``--chunk`` designs, validation and per-design status included;
2. the same by a plain per-design loop over the scalar API (``SolarArray.replace``,
   ``sdof_reduction`` for the first flexural mode and K, M; ``torsional_modes``;
   ``flutter_point``), whose roots come from scipy's brentq; it is timed on a subset and
   extrapolated per design;
3. their ratio, and the largest relative difference between the two on the subset;
4. the peak memory of the engine (tracemalloc peak of one chunk, and the process's peak RSS);
5. the speed-up of a full sweep (:func:`thermovib.sweep.runner.run_sweep`, Parquet output) from
   1 to 2 Dask workers (clusters started before the clock starts);
6. with ``--large``: 10 million designs through ``run_sweep`` in a fresh process, and its peak
   RSS (the target is < 1 GB, i.e. memory bounded by the chunk size).

Targets on the 2-core reference machine: ratio >= 100, engine >= 200,000 designs/s.

    python benchmarks/sweep.py [--designs N] [--baseline N] [--large] [--json]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import textwrap
import time
import tracemalloc
from pathlib import Path

import numpy as np

from thermovib import load_case
from thermovib.sweep.batch import DesignBatch, evaluate_designs

OUTPUTS = ["flexural_hz", "torsional_hz", "flutter_margin"]


def designs(count: int, seed: int = 0):
    """A Monte Carlo around SSF: length, tension (P = 2 b F_x), stiffnesses, mass, alpha_T, zeta, theta_s."""
    base = load_case("ssf")
    rng = np.random.default_rng(seed)
    tension = rng.uniform(50.0, 110.0, count)
    varied = {
        "truss.length": rng.uniform(20.0, 45.0, count),
        "blanket.tension_x": tension,
        "truss.axial_load": 2.0 * base.blanket.width * tension,
        "truss.flexural_stiffness": rng.uniform(3e6, 7e6, count),
        "truss.torsional_stiffness": rng.uniform(1e5, 2e5, count),
        "truss.mass_per_length": rng.uniform(3.5, 5.0, count),
        "longeron.thermal_expansion": rng.normal(23.6e-6, 1.2e-6, count),
        "damping_ratio": rng.lognormal(math.log(0.002), 0.5, count),
        "solar_angle": np.radians(rng.uniform(5.0, 80.0, count)),
    }
    return base, varied


def engine(base, varied, chunk: int) -> tuple[float, dict]:
    """Wall time [s] of the batch engine over all designs, and the results."""
    count = len(next(iter(varied.values())))
    results = []
    started = time.perf_counter()
    for start in range(0, count, chunk):
        batch = DesignBatch.from_case(base, {k: v[start:start + chunk] for k, v in varied.items()})
        results.append(evaluate_designs(batch, OUTPUTS))
    elapsed = time.perf_counter() - started
    merged = {name: np.concatenate([r[name] for r in results]) for name in results[0]}
    return elapsed, merged


def chunk_memory(base, varied, chunk: int) -> int:
    """tracemalloc peak [bytes] of evaluating one chunk (numpy allocations included)."""
    batch = DesignBatch.from_case(base, {k: v[:chunk] for k, v in varied.items()})
    tracemalloc.start()
    evaluate_designs(batch, OUTPUTS)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def baseline(base, varied, count: int) -> tuple[float, np.ndarray]:
    """Wall time [s] of the per-design scalar loop over the first ``count`` designs, and its results."""
    from thermovib.coupled.reduction import sdof_reduction
    from thermovib.coupled.stability import flutter_point
    from thermovib.geometry.shadow import member_shadow_factor
    from thermovib.structure.modes import torsional_modes

    shadow = member_shadow_factor(base)  # the designs share D/d and the sun; so does the batch engine
    case_keys = [k for k in varied if "." in k]
    out = np.empty((count, 3))
    started = time.perf_counter()
    for index in range(count):
        array = base.replace(**{k: float(varied[k][index]) for k in case_keys})
        reduction = sdof_reduction(array)
        torsional = torsional_modes(array, count=1)[0]
        point = flutter_point(array, solar_angle=float(varied["solar_angle"][index]),
                              damping_ratio=float(varied["damping_ratio"][index]),
                              reduction=reduction, shadow_factor=shadow)
        out[index] = (reduction.first_flexural_omega / (2 * math.pi), torsional.frequency_hz, point.margin)
    return time.perf_counter() - started, out


SPEC = """
[sweep]
outputs = ["flexural_hz", "torsional_hz", "flutter_margin"]
chunk_size = {chunk}
axial_load = "equilibrium"
[analysis]
solar_angle_deg = 45.0
[grid]
"truss.length" = {{ start = 20.0, stop = 45.0, count = {points} }}
[monte_carlo]
seed = 1
samples = {samples}
"blanket.tension_x" = {{ distribution = "uniform", low = 50.0, high = 110.0 }}
"truss.flexural_stiffness" = {{ distribution = "uniform", low = 3e6, high = 7e6 }}
"longeron.thermal_expansion" = {{ distribution = "normal", mean = 23.6e-6, std = 1.2e-6 }}
"damping_ratio" = {{ distribution = "lognormal", median = 0.002, sigma = 0.5 }}
"""


def _chunk_rows(spec, index: int) -> int:
    """Worker task of the compute-only measurement: evaluate chunk ``index``, return its row count."""
    from thermovib.sweep.runner import compute_chunk

    return compute_chunk(spec, index).num_rows


def dask_speedup(folder: Path, designs_count: int, chunk: int) -> dict:
    """Designs/s on 1 and 2 local Dask workers (cluster start-up not timed).

    ``run_sweep`` end to end (parts written by the workers, then merged by this process) and
    the compute alone (every chunk evaluated on the workers, nothing written).
    """
    from dask.distributed import Client, LocalCluster, wait

    from thermovib.sweep.runner import run_sweep
    from thermovib.sweep.spec import load_spec

    points = 100
    path = folder / "dask.toml"
    path.write_text(SPEC.format(chunk=chunk, points=points, samples=max(designs_count // points, 1)))
    spec = load_spec(path)
    rates, compute = {}, {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            started = time.perf_counter()
            run_sweep(spec, folder / f"dask-{workers}.parquet", scheduler=cluster.scheduler_address, progress=False)
            rates[workers] = spec.size / (time.perf_counter() - started)
            shared = client.scatter(spec, broadcast=True)
            started = time.perf_counter()
            futures = [client.submit(_chunk_rows, shared, index, pure=False) for index in range(spec.chunks)]
            wait(futures)
            assert sum(f.result() for f in futures) == spec.size
            compute[workers] = spec.size / (time.perf_counter() - started)
    return {"designs": spec.size, "rate_1_worker": rates[1], "rate_2_workers": rates[2],
            "speedup": rates[2] / rates[1], "compute_1_worker": compute[1], "compute_2_workers": compute[2],
            "compute_speedup": compute[2] / compute[1]}


def large(folder: Path, total: int, chunk: int) -> dict:
    """run_sweep of ``total`` designs in a fresh process; its wall time and peak RSS."""
    points = 1000
    path = folder / "large.toml"
    path.write_text(SPEC.format(chunk=chunk, points=points, samples=total // points))
    script = textwrap.dedent(f"""
        import resource, sys, time
        from thermovib.sweep.runner import run_sweep
        from thermovib.sweep.spec import load_spec
        spec = load_spec({str(path)!r})
        started = time.perf_counter()
        summary = run_sweep(spec, {str(folder / 'large.parquet')!r}, progress=True)
        elapsed = time.perf_counter() - started
        print(summary.designs, elapsed, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """)
    result = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, text=True)
    rows, elapsed, peak_kib = result.stdout.split()
    size = (folder / "large.parquet").stat().st_size
    return {"designs": int(rows), "elapsed_s": float(elapsed), "designs_per_s": int(rows) / float(elapsed),
            "peak_rss_mib": int(peak_kib) / 1024, "output_mib": size / 2**20}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=400_000, help="designs for the engine (default 400000)")
    parser.add_argument("--baseline", type=int, default=300, help="designs for the scalar loop (default 300)")
    parser.add_argument("--chunk", type=int, default=20_000, help="designs per chunk (default 20000)")
    parser.add_argument("--dask-designs", type=int, default=1_000_000, help="designs for the Dask runs")
    parser.add_argument("--large", action="store_true", help="also run 10 million designs through run_sweep")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    arguments = parser.parse_args(argv)

    load_before = os.getloadavg()[0]
    base, varied = designs(arguments.designs)
    engine(base, {k: v[:arguments.chunk] for k, v in varied.items()}, arguments.chunk)  # warm-up
    elapsed, batch = min((engine(base, varied, arguments.chunk) for _ in range(3)), key=lambda r: r[0])
    engine_rate = arguments.designs / elapsed
    peak_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    chunk_peak = chunk_memory(base, varied, arguments.chunk) / 2**20

    loop_time, scalar = baseline(base, varied, arguments.baseline)
    baseline_rate = arguments.baseline / loop_time
    subset = slice(0, arguments.baseline)
    ok = batch["status"][subset] == "ok"
    got = np.column_stack([batch["flexural_1_hz"][subset], batch["torsional_1_hz"][subset],
                           batch["flutter_margin"][subset]])
    difference = float(np.max(np.abs(got[ok] / scalar[ok] - 1.0)))

    figures = {
        "designs": arguments.designs,
        "engine_designs_per_s": engine_rate,
        "baseline_designs": arguments.baseline,
        "baseline_designs_per_s": baseline_rate,
        "ratio": engine_rate / baseline_rate,
        "max_relative_difference": difference,
        "statuses": {s: int(np.sum(batch["status"] == s)) for s in ("ok", "invalid", "failed")},
        "chunk": arguments.chunk,
        "chunk_peak_mib": chunk_peak,
        "engine_peak_rss_mib": peak_rss,
    }
    with tempfile.TemporaryDirectory() as folder:
        figures["dask"] = dask_speedup(Path(folder), arguments.dask_designs, arguments.chunk)
        if arguments.large:
            figures["large"] = large(Path(folder), 10_000_000, 50_000)

    figures["load_average"] = [load_before, os.getloadavg()[0]]  # other processes distort the Dask figures
    if arguments.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"batch engine   {engine_rate:12,.0f} designs/s  ({arguments.designs:,} designs, chunks of {arguments.chunk:,}; "
          f"first flexural + first torsional + flutter margin)")
    print(f"scalar loop    {baseline_rate:12,.1f} designs/s  ({arguments.baseline} designs, brentq per root)")
    print(f"ratio          {engine_rate / baseline_rate:12,.0f} x        (target >= 100)")
    print(f"agreement      {difference:12.2e} max relative difference on the subset (target <= 1e-10)")
    print(f"memory         {chunk_peak:12.1f} MiB tracemalloc peak per chunk; process peak RSS {peak_rss:.0f} MiB")
    d = figures["dask"]
    print(f"dask           {d['rate_1_worker']:12,.0f} designs/s on 1 worker, {d['rate_2_workers']:,.0f} on 2: "
          f"speed-up {d['speedup']:.2f} ({d['designs']:,} designs through run_sweep, Parquet)")
    print(f"dask compute   {d['compute_1_worker']:12,.0f} designs/s on 1 worker, {d['compute_2_workers']:,.0f} on 2: "
          f"speed-up {d['compute_speedup']:.2f} (chunks evaluated on the workers, nothing written)")
    if "large" in figures:
        g = figures["large"]
        print(f"10M designs    {g['elapsed_s']:12.1f} s ({g['designs_per_s']:,.0f} designs/s), peak RSS "
              f"{g['peak_rss_mib']:.0f} MiB (target < 1024), output {g['output_mib']:.0f} MiB")
    print(f"load average   {figures['load_average'][0]:12.2f} before, {figures['load_average'][1]:.2f} after "
          f"(on {os.cpu_count()} CPUs; anything else running slows the Dask runs first)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
