"""The result protocol every analysis follows, and how results are saved.

Every analysis returns a frozen dataclass deriving from :class:`Result`:

* ``array`` — the :class:`~thermovib.config.SolarArray` it was computed for;
* ``summary()`` — its scalar results as plain data, with units in the keys;
* ``to_dict()`` — the summary, the detailed data and the provenance (thermovib version and the
  full case), ready for JSON;
* ``to_table()`` — its main table as a :class:`Table`, which feeds both the report's CSV files
  and the CLI's ``--csv``;
* ``plot(ax=None)`` — draws it and returns a :class:`thermovib.plotting.Plot`.

One vocabulary in every output (JSON, CSV and the sweep's columns): one name per quantity
(``shadow_factor`` for the width-averaged SHAD, ``omega0_rad_s``, ``margin`` for eta_cr / eta,
``stable`` a boolean, ``true``/``false`` in CSV), the unit in every key (``*_hz``, ``*_m``,
``*_k``, ...; none for a ratio) and angles in degrees under ``*_deg`` keys, including the case
embedded in every JSON. A non-finite number — the infinite margin of a point with eta <= 0, which
no damping can make flutter — is ``null`` in JSON and an empty cell in CSV.
"""

from __future__ import annotations

import csv
import errno
import io
import json
import math
import os
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from thermovib.config import SolarArray


def thermovib_version() -> str:
    """The installed thermovib version ("0.0.0+unknown" when run from an uninstalled tree)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("thermovib")
    except PackageNotFoundError:
        return "0.0.0+unknown"


def provenance(array: SolarArray) -> dict[str, Any]:
    """The ``thermovib_version`` and ``case`` entries every saved result carries."""
    return {"thermovib_version": thermovib_version(), "case": array.to_dict()}


@dataclass(frozen=True)
class Column:
    """One column of a :class:`Table`: its name (with the unit in it), unit and description."""

    name: str
    unit: str
    description: str


@dataclass(frozen=True)
class Table:
    """Named columns of equal length: what a result writes as CSV.

    Attributes
    ----------
    columns : tuple of Column
    data : tuple of sequences
        One sequence per column, in column order.
    """

    columns: tuple[Column, ...]
    data: tuple[Any, ...]

    @classmethod
    def of(cls, columns: Sequence[tuple[str, str, str]], data: Sequence[Any]) -> Table:
        """A table from (name, unit, description) triples and one sequence per column."""
        if len(columns) != len(data):
            raise ValueError("a table needs one data sequence per column")
        lengths = {len(values) for values in data}
        if len(lengths) > 1:
            raise ValueError(f"table columns differ in length: {sorted(lengths)}")
        return cls(tuple(Column(*column) for column in columns), tuple(data))

    @property
    def names(self) -> list[str]:
        return [column.name for column in self.columns]

    def __len__(self) -> int:
        return len(self.data[0]) if self.data else 0

    def rows(self) -> Iterator[list[Any]]:
        """The rows, each a list of plain values."""
        for index in range(len(self)):
            yield [_plain(values[index]) for values in self.data]

    def to_csv(self) -> str:
        """CSV text: one header line of column names, then the rows (floats in full precision)."""
        stream = io.StringIO()
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(self.names)
        writer.writerows(zip(*(_csv_column(values) for values in self.data)))
        return stream.getvalue()

    def metadata(self) -> dict[str, Any]:
        """Units and descriptions of the columns (the sidecar JSON of a CSV file)."""
        return {"columns": [{"name": c.name, "unit": c.unit, "description": c.description} for c in self.columns]}


def _csv_column(values: Any) -> list[str]:
    """The CSV cells of one column: those of :func:`_csv_cell` of each plain value, a float or bool
    array converted at once (a report writes some 50,000 cells)."""
    if isinstance(values, np.ndarray) and values.ndim == 1 and values.dtype.kind == "f":
        cells = list(map(repr, values.tolist()))
        for index in np.flatnonzero(~np.isfinite(values)).tolist():
            cells[index] = ""  # null, as _plain makes NaN and infinities
        return cells
    if isinstance(values, np.ndarray) and values.ndim == 1 and values.dtype.kind == "b":
        return ["true" if value else "false" for value in values.tolist()]
    return [_csv_cell(_plain(value)) for value in values]


def _csv_cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


class Result:
    """Base of every result object (see the module docstring)."""

    array: SolarArray

    def summary(self) -> dict[str, Any]:
        """Scalar results as plain data (units in the keys)."""
        raise NotImplementedError

    def details(self) -> dict[str, Any]:
        """The data beyond the summary that :meth:`to_dict` carries (histories, lists)."""
        return {}

    def to_dict(self) -> dict[str, Any]:
        """Summary, details and provenance, as plain data."""
        return {**self.summary(), **self.details(), **provenance(self.array)}

    def to_table(self) -> Table:
        """The result's main table (CSV)."""
        raise NotImplementedError

    def plot(self, ax: Any = None) -> Any:
        """Draw the result; returns a :class:`thermovib.plotting.Plot`."""
        raise NotImplementedError


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, complex):
        return [value.real, value.imag]
    if isinstance(value, Path):
        return str(value)
    return value


def to_json(data: dict[str, Any]) -> str:
    """Serialise result data; NaN and infinities become null, numpy types plain numbers."""
    return json.dumps(_plain(data), indent=2, allow_nan=False)


@contextmanager
def atomic_target(path: str | Path, suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` if the block succeeds.

    On any exception the temporary file is removed and ``path`` is left as it was. The file
    gets the permissions an ordinary ``open()`` would give it under the user's umask.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    except OSError as error:  # name the file the user asked for, not the temporary one
        raise OSError(error.errno, error.strerror, str(path)) from None
    os.close(handle)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temporary, 0o666 & ~umask)
    try:
        yield Path(temporary)
        os.replace(temporary, path)
    except OSError as error:
        Path(temporary).unlink(missing_ok=True)
        if error.filename in (None, temporary, str(temporary)):  # the user knows the path, not the temporary
            raise error_about(error, path) from None
        raise
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def error_about(error: OSError, path: Path) -> OSError:
    """``error`` (perhaps a library's, with no errno or file name) as an OSError about ``path``."""
    number = error.errno
    if number is None and "No space left on device" in str(error):
        number = errno.ENOSPC
    reason = error.strerror or (os.strerror(number) if number else (str(error).splitlines() or ["error"])[0])
    return OSError(number, reason, str(path))


def write_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder, then rename."""
    with atomic_target(path) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return Path(path)
