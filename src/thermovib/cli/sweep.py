"""``thermovib sweep``: design-space sweeps (grids and Monte Carlo) at scale, resumable, on Dask."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from thermovib.cli._common import add_json_option, emit, table
from thermovib.errors import InputError
from thermovib.sweep.reference import help_text
from thermovib.sweep.runner import run_sweep
from thermovib.sweep.spec import load_spec


def _positive_int(option: str):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} = {text!r}: must be an integer >= 1") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"{option} = {value}: must be an integer >= 1")
        return value

    return parse


def register(subparsers) -> None:
    """Add the ``sweep`` command to ``subparsers``."""
    parser = subparsers.add_parser(
        "sweep",
        help="evaluate a grid / Monte Carlo of designs from a TOML spec, resumably, optionally on Dask",
        description="Evaluate every design of SPEC (a TOML sweep spec, see examples/) and write one row per "
        "design to a Parquet or CSV file. Interrupted runs resume when started again.",
        epilog=help_text(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("spec", metavar="SPEC.toml", help="sweep specification")
    parser.add_argument("--out", metavar="FILE", help="result file (default: <spec name>.parquet or .csv here)")
    parser.add_argument(
        "--format", choices=("parquet", "csv"), help="output format (default: the spec's, else parquet)"
    )
    parser.add_argument(
        "--case",
        metavar="NAME_OR_FILE",
        help="base case overriding the spec's sweep.case (default: the spec's, else ssf)",
    )
    scale = parser.add_mutually_exclusive_group()
    scale.add_argument(
        "--workers",
        type=_positive_int("--workers"),
        metavar="N",
        help="run the chunks on a local Dask cluster of N worker processes",
    )
    scale.add_argument("--scheduler", metavar="ADDRESS", help="run the chunks on an existing Dask cluster")
    parser.add_argument(
        "--overwrite", action="store_true", help="replace a result or parts folder left by a different spec"
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_json_option(parser)
    parser.set_defaults(handler=_run)


def _run(arguments) -> int:
    spec = load_spec(arguments.spec, case=arguments.case)
    if arguments.format is not None:
        spec = replace(spec, format=arguments.format)
    output = Path(arguments.out) if arguments.out else Path(Path(arguments.spec).stem + "." + spec.format)
    suffix = output.suffix.lower().lstrip(".")
    if not (suffix in ("parquet", "csv", "pq") and (suffix == "csv") == (spec.format == "csv")):
        raise InputError(f"--out = {str(output)!r}: must end in .{spec.format} for format {spec.format}")
    summary = run_sweep(
        spec,
        output,
        workers=arguments.workers,
        scheduler=arguments.scheduler,
        progress=not arguments.no_progress,
        overwrite=arguments.overwrite,
    )

    def render(data):
        rows = [
            ("designs", data["designs"]),
            *((f"status {k}", v) for k, v in data["statuses"].items()),
            ("chunks computed", f"{data['chunks_computed']} of {data['chunks']}"),
            ("wall time [s]", f"{data['elapsed_s']:.2f}"),
            ("designs/s", f"{data['designs_per_s']:,.0f}"),
            ("output", data["output"]),
            ("spec hash", data["spec_hash"][:16]),
        ]
        return table(["", "value"], rows)

    emit(summary.to_dict(), arguments.json, render)
    return 0
