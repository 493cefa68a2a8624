"""Shared helpers for result objects: provenance and saving.

Every result object has ``to_dict()`` (plain JSON-ready data) and ``plot()``. Saved results carry
the thermovib version and the full case they came from, so they can be reproduced.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator


def provenance(case: dict[str, Any] | None) -> dict[str, Any]:
    """The ``thermovib_version`` and ``case`` entries every saved result carries."""
    from thermovib import __version__

    return {"thermovib_version": __version__, "case": case or {}}


def _plain(value: Any) -> Any:
    import numpy as np

    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, complex):
        return [value.real, value.imag]
    return value


def to_json(data: dict[str, Any]) -> str:
    """Serialise result data; NaN/inf become null, numpy types plain numbers."""
    return json.dumps(_plain(data), indent=2, allow_nan=False)


@contextmanager
def atomic_target(path: str | Path, suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` if the block succeeds.

    On any exception the temporary file is removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    except OSError as error:  # name the file the user asked for, not the temporary one
        raise OSError(error.errno, error.strerror, str(path)) from None
    os.close(handle)
    try:
        yield Path(temporary)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder, then rename."""
    with atomic_target(path) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return Path(path)


def save_result(result: Any, path: str | Path) -> Path:
    """Save ``result.to_dict()`` as JSON at ``path`` (atomically)."""
    return write_atomic(path, to_json(result.to_dict()) + "\n")
