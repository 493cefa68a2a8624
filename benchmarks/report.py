"""Benchmark the SSF report: the whole run as a cold process, and each analysis step in it.

Prints wall-clock seconds and ratios against a baseline measured in the same run: a cold
process that only imports thermovib and matplotlib (the fixed cost every command pays), and the
same ratio in CPU time (user + system of the child processes), which a shared machine disturbs
less. The baseline and the report alternate, and the ratio of each report to the import just
before it is printed too, so that a machine changing speed during the run shows instead of
biasing the ratio. Run it with ``python benchmarks/report.py [--repeat N]``; it writes into a
temporary folder.
"""

from __future__ import annotations

import argparse
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CPU_SECONDS: list[float] = []


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def cold(command: list[str]) -> tuple[float, str]:
    started, cpu = time.perf_counter(), _children_cpu()
    result = subprocess.run(command, capture_output=True, text=True, check=True)
    CPU_SECONDS.append(_children_cpu() - cpu)
    return time.perf_counter() - started, result.stderr


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="cold runs of each, alternating (median reported)")
    parser.add_argument("--case", default="ssf")
    arguments = parser.parse_args()

    baseline, baseline_cpu_runs, totals, report_cpu_runs, steps, after = [], [], [], [], {}, []
    with tempfile.TemporaryDirectory() as folder:
        # Baseline and report alternate, so that a machine speeding up or slowing down during the
        # run moves both alike instead of biasing their ratio.
        for _ in range(arguments.repeat):
            baseline.append(cold([sys.executable, "-c", "import thermovib, matplotlib.pyplot"])[0])
            baseline_cpu_runs.append(CPU_SECONDS.pop())
            seconds, stderr = cold(
                [
                    sys.executable,
                    "-m",
                    "thermovib",
                    "report",
                    "--case",
                    arguments.case,
                    "--out",
                    str(Path(folder) / "report"),
                ]
            )
            report_cpu_runs.append(CPU_SECONDS.pop())
            totals.append(seconds)
            for title, step_seconds in re.findall(r"\[\d+/\d+\] (.+?): (\d+\.\d+) s", stderr):
                steps.setdefault(title, []).append(float(step_seconds))
            after += [float(value) for value in re.findall(r"figures drawn .*?; (\d+\.\d+) s spent on them", stderr)]
    base, total = statistics.median(baseline), statistics.median(totals)
    print(f"baseline (cold import of thermovib + matplotlib): {base:.3f} s")
    print(f"report, cold process ({arguments.case}):            {total:.3f} s  = {total / base:.1f} x baseline")
    baseline_cpu, total_cpu = statistics.median(baseline_cpu_runs), statistics.median(report_cpu_runs)
    print(
        f"CPU time: baseline {baseline_cpu:.3f} s, report {total_cpu:.3f} s = {total_cpu / baseline_cpu:.1f} x baseline"
    )
    pairs = sorted(report / import_ for report, import_ in zip(totals, baseline))
    print(f"wall ratio of each report to the import run just before it: {', '.join(f'{r:.1f}' for r in pairs)}")
    if after:
        waited = statistics.median(after)
        print(f"figures still being drawn after the last step: {waited:.3f} s = {100 * waited / total:.1f}% of the run")
    print(f"{'step':<45} {'seconds':>8} {'x baseline':>11} {'share':>7}")
    for title, values in steps.items():
        value = statistics.median(values)
        print(f"{title:<45} {value:8.3f} {value / base:11.2f} {100 * value / total:6.1f}%")


if __name__ == "__main__":
    main()
