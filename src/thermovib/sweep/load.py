"""Read a sweep result (Parquet, or CSV with its sidecar) into a pandas DataFrame, units attached.

Three layouts are read, all written by :func:`thermovib.sweep.runner.run_sweep`:

* Parquet: each field's metadata holds its ``unit`` and ``description``; the schema's metadata
  holds ``thermovib.spec_hash`` and ``thermovib.spec`` (the spec's canonical form, JSON);
* CSV with a sidecar: a plain CSV (a header row, then one row per design) and, beside it,
  ``<file>.csv.meta.json`` holding ``thermovib_version``, ``spec_hash``, ``spec`` and
  ``columns`` (name -> {unit, description});
* the CSV of thermovib 0.2.0: ``# ...`` comment lines (version, ``spec_hash``, ``units``) above
  the header. It carries no descriptions and no spec: descriptions are those thermovib gives
  the same column names today, and ``spec`` is None.

The metadata is in ``DataFrame.attrs`` (see :func:`load`); pandas and pyarrow are in the
``sweep`` extra and imported when a file is first read.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from thermovib.errors import InputError
from thermovib.evaluation import OUTPUTS, STATUSES
from thermovib.sweep.runner import sidecar
from thermovib.sweep.spec import SPEC_PARAMETERS

_BASE_COLUMNS = {
    "design": {"unit": "", "description": "design number (grid point * samples + sample)"},
    "truss.axial_load": {"unit": "N", "description": "central-truss axial load P"},
    "status": {"unit": "", "description": f"one of {', '.join(STATUSES)}"},
    "reason": {"unit": "", "description": "why the design is invalid or failed; empty if ok"},
}
_MODE_COLUMN = re.compile(r"(flexural|torsional)_(\d+)_hz")


def sidecar_path(path: str | Path) -> Path:
    """The metadata file beside the CSV result ``path`` (``<path>.meta.json``)."""
    return sidecar(Path(path))  # the runner's own rule, so the two cannot drift apart


def column_meta(name: str) -> dict[str, str]:
    """{unit, description} thermovib gives the sweep column ``name`` ("" for a name it does not know)."""
    if name in SPEC_PARAMETERS:
        meta = SPEC_PARAMETERS[name]
        return {"unit": meta["unit"], "description": meta["description"]}
    if name in _BASE_COLUMNS:
        return dict(_BASE_COLUMNS[name])
    match = _MODE_COLUMN.fullmatch(name)
    if match:
        family, mode = match.groups()
        return {"unit": "Hz", "description": f"{OUTPUTS[family + '_hz']['description']}, mode {mode}"}
    if name in OUTPUTS:
        return dict(OUTPUTS[name])
    return {"unit": "", "description": ""}


def load(path: str | Path) -> Any:
    """A sweep result as a pandas DataFrame, one row per design, with its units and spec attached.

    Parameters
    ----------
    path : str or Path
        A ``.parquet`` (or ``.pq``) or ``.csv`` file written by ``thermovib sweep``.

    Returns
    -------
    pandas.DataFrame
        The columns as written: ``design``, the varied parameters in spec units (SI, angles in
        degrees under ``*_deg``), the outputs, ``status`` and ``reason``. ``attrs`` holds:

        * ``"columns"``: column name -> ``{"unit": ..., "description": ...}`` ("" = dimensionless);
        * ``"units"``: column name -> unit (the same units, for a quick look-up);
        * ``"spec_hash"``, ``"thermovib_version"``: as recorded in the file (None if absent);
        * ``"spec"``: the spec's canonical form (``grid``, ``monte_carlo``, ``base``, ...), None
          for a CSV of thermovib 0.2.0;
        * ``"source"``: the path read.

    Raises
    ------
    InputError
        If the file does not exist, is not a thermovib sweep result or has the wrong suffix.

    Examples
    --------
    >>> frame = load("sweep-ssf.parquet")  # doctest: +SKIP
    >>> frame.attrs["units"]["truss.length"]  # doctest: +SKIP
    'm'
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"RESULT = {str(path)!r}: no such file")
    suffix = path.suffix.lower()
    if suffix in (".parquet", ".pq"):
        frame, meta = _read_parquet(path)
    elif suffix == ".csv":
        frame, meta = _read_csv(path)
    else:
        raise InputError(f"RESULT = {str(path)!r}: must end in .parquet, .pq or .csv (a thermovib sweep result)")
    columns = meta.get("columns") or {}
    if isinstance(columns, list):  # [{name, unit, description}, ...], as results.Table.metadata() writes
        columns = {entry["name"]: entry for entry in columns if isinstance(entry, dict) and "name" in entry}
    attached = {
        name: {
            **column_meta(name),
            **{k: str(v) for k, v in columns.get(name, {}).items() if k in ("unit", "description")},
        }
        for name in frame.columns
    }
    frame.attrs.update(
        {
            "columns": attached,
            "units": {name: value["unit"] for name, value in attached.items()},
            "spec_hash": meta.get("spec_hash"),
            "thermovib_version": meta.get("thermovib_version"),
            "spec": meta.get("spec"),
            "source": str(path),
        }
    )
    return frame


def _pandas_and_arrow() -> Any:
    try:
        import pandas  # noqa: F401 - to_pandas() needs it
        import pyarrow
        import pyarrow.csv
        import pyarrow.parquet
    except ImportError:
        raise InputError("reading a sweep result needs pandas and pyarrow: pip install 'thermovib[sweep]'") from None
    return pyarrow


def _read_parquet(path: Path) -> tuple[Any, dict[str, Any]]:
    pa = _pandas_and_arrow()
    try:
        table = pa.parquet.read_table(path)
    except (pa.ArrowException, OSError) as error:
        raise InputError(f"RESULT = {str(path)!r}: not a readable Parquet file ({error})") from None
    metadata = {key.decode(): value.decode() for key, value in (table.schema.metadata or {}).items()}
    if "thermovib.spec_hash" not in metadata:
        raise InputError(f"RESULT = {str(path)!r}: not a thermovib sweep result (no thermovib.spec_hash)")
    columns = {}
    for item in table.schema:
        field_meta = {key.decode(): value.decode() for key, value in (item.metadata or {}).items()}
        columns[item.name] = {key: field_meta[key] for key in ("unit", "description") if key in field_meta}
    spec = json.loads(metadata["thermovib.spec"]) if "thermovib.spec" in metadata else None
    meta = {
        "spec_hash": metadata["thermovib.spec_hash"],
        "spec": spec,
        "thermovib_version": (spec or {}).get("thermovib_version"),
        "columns": columns,
    }
    return _frame(table), meta


def _read_csv(path: Path) -> tuple[Any, dict[str, Any]]:
    pa = _pandas_and_arrow()
    sidecar = sidecar_path(path)
    comments = _comment_lines(path)
    if sidecar.is_file():
        try:
            meta = json.loads(sidecar.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as error:
            raise InputError(f"{sidecar}: not a readable thermovib sweep metadata file ({error})") from None
        if not isinstance(meta, dict) or "spec_hash" not in meta:
            raise InputError(f"{sidecar}: not a thermovib sweep metadata file (no spec_hash)")
        if isinstance(meta.get("spec"), str):
            meta["spec"] = json.loads(meta["spec"])
    elif comments:
        meta = _legacy_meta(comments)
    else:
        raise InputError(
            f"RESULT = {str(path)!r}: not a thermovib sweep result (no {sidecar.name} beside it and no # header)"
        )
    try:
        table = pa.csv.read_csv(
            path,
            read_options=pa.csv.ReadOptions(skip_rows=len(comments)),
            convert_options=pa.csv.ConvertOptions(
                strings_can_be_null=False,
                column_types={"status": pa.string(), "reason": pa.string()},
            ),
        )
    except (pa.ArrowException, OSError) as error:
        raise InputError(f"RESULT = {str(path)!r}: not a readable CSV file ({error})") from None
    frame = _frame(table)
    if not sidecar.is_file():  # a 0.2.0 file: its outputs under today's names
        frame = frame.rename(columns=LEGACY_NAMES)
        meta["columns"] = {LEGACY_NAMES.get(name, name): value for name, value in meta["columns"].items()}
    # A CSV does not keep the float type of whole-number values (a grid 25, 30, 35 m): restore it.
    for name in frame.columns:
        if name != "design" and frame[name].dtype.kind in "iu":
            frame[name] = frame[name].astype(float)
    return frame, meta


def _frame(table: Any) -> Any:
    """The table as a DataFrame; a boolean column (``stable``) keeps its empty cells (pandas'
    nullable ``boolean``: NA for an invalid or failed design, skipped by ``sum()`` and ``~``)."""
    import pandas  # optional dependency (the sweep extra), as in _pandas_and_arrow

    return table.to_pandas(types_mapper={_pandas_and_arrow().bool_(): pandas.BooleanDtype()}.get)


LEGACY_NAMES = {
    "stiffness": "stiffness_n_per_m",
    "mass": "mass_kg",
    "omega0": "omega0_rad_s",
    "radiation_temperature": "radiation_temperature_k",
    "thermal_time_constant": "thermal_time_constant_s",
    "flutter_margin": "margin",
}
"""Output names of thermovib 0.2.0 sweeps and the names they have now."""


def _comment_lines(path: Path) -> list[str]:
    lines = []
    with open(path, encoding="utf-8", errors="replace") as stream:
        for line in stream:
            if not line.startswith("#"):
                break
            lines.append(line.rstrip("\n"))
    return lines


def _legacy_meta(comments: list[str]) -> dict[str, Any]:
    """The metadata of a thermovib 0.2.0 CSV from its comment lines (units only, no spec)."""
    meta: dict[str, Any] = {"spec": None, "columns": {}}
    version = re.match(r"# thermovib (\S+) sweep", comments[0])
    meta["thermovib_version"] = version.group(1) if version else None
    for line in comments[1:]:
        key, _, value = line.removeprefix("# ").partition(": ")
        if key == "spec_hash":
            meta["spec_hash"] = value.strip()
        elif key == "units":
            for entry in re.finditer(r"(\S+) \[([^\]]*)\](?:, |$)", value):
                name, unit = entry.groups()
                meta["columns"][name] = {"unit": "" if unit == "-" else unit}
    if "spec_hash" not in meta:
        raise InputError("not a thermovib sweep result (no '# spec_hash:' line)")
    return meta
