"""Table.to_csv: whole float and bool columns are converted at once; the text is that of the cell rule."""

import csv
import io
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from thermovib.results import Table

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)


def _cell(value):
    """The CSV rule, one plain value at a time: null for non-finite floats, lower-case booleans, repr of floats."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return repr(float(value)) if math.isfinite(value) else ""
    if value is None:
        return ""
    return str(int(value)) if isinstance(value, np.integer) else str(value)


@given(st.lists(st.tuples(FLOATS, st.booleans(), st.integers(-(10**6), 10**6), FLOATS), min_size=0, max_size=30))
def test_columns_at_once_give_the_cells_of_the_plain_values(rows):
    floats = np.array([row[0] for row in rows], dtype=float)
    flags = np.array([row[1] for row in rows], dtype=bool)
    counts = np.array([row[2] for row in rows], dtype=int)
    mixed = [row[3] if index % 2 else None for index, row in enumerate(rows)]  # a list column with nulls
    table = Table.of(
        [("x", "m", ""), ("flag", "", ""), ("count", "", ""), ("mixed", "", "")], [floats, flags, counts, mixed]
    )
    lines = list(csv.reader(io.StringIO(table.to_csv())))
    assert lines[0] == ["x", "flag", "count", "mixed"]
    expected = [[_cell(a), _cell(b), _cell(c), _cell(d)] for a, b, c, d in zip(floats, flags, counts, mixed)]
    assert lines[1:] == expected
    assert all(float(cell) == value for cell, value in zip((line[0] for line in lines[1:]), floats) if cell)
