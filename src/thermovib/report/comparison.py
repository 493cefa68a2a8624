"""The "paper vs thermovib" table: every value the paper states for SSF against ours.

The paper's values live in ``paper_values.toml`` beside this module, each with its source
(figure, equation or sentence), the rule that decides agreement (printed digits, the interval an
"about" expresses, or a yes/no claim) and, for known disagreements, the reason.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from typing import Any

from thermovib.errors import InputError


def paper_values() -> list[dict[str, Any]]:
    """The entries of paper_values.toml, in order."""
    text = resources.files(__package__).joinpath("paper_values.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)["value"]


def lookup(results: dict[str, Any], path: str) -> Any:
    """``results["a"]["b"][0]`` for the path "a.b.0"."""
    value: Any = results
    for part in path.split("."):
        if isinstance(value, list):
            value = value[int(part)]
        elif isinstance(value, dict) and part in value:
            value = value[part]
        else:
            raise InputError(f"paper_values.toml: result path {path!r} not found in the report results (at {part!r})")
    return value


def _verdict(entry: dict[str, Any], ours: Any) -> tuple[bool, Any]:
    kind = entry["kind"]
    if kind == "digits":
        half = 0.5 * 10.0 ** -entry["decimals"]
        return entry["value"] - half <= ours < entry["value"] + half, ours - entry["value"]
    if kind == "range":
        middle = 0.5 * (entry["low"] + entry["high"])
        return entry["low"] <= ours < entry["high"], ours - middle
    if kind == "claim":
        return bool(ours) == entry["expected"], None
    raise InputError(f"paper_values.toml: kind = {kind!r}: must be digits, range or claim")


def compare_with_paper(results: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per paper value: quantity, source, paper, ours, difference, agrees, note."""
    rows = []
    for entry in paper_values():
        ours = lookup(results, entry["result"])
        agrees, difference = _verdict(entry, ours)
        rows.append(
            {
                "quantity": entry["quantity"],
                "source": entry["source"],
                "statement": entry["statement"],
                "paper": entry["printed"],
                "ours": ours,
                "difference": difference,
                "agrees": agrees,
                "rule": entry["kind"],
                "note": entry.get("note", ""),
            }
        )
    return rows
