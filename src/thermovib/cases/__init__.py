"""Case files (TOML) and the embedded presets.

A case file has a ``[case]`` table (name, description, provenance) and one table per section of
:class:`thermovib.config.SolarArray`. Keys are the dataclass field names in SI units, except
angles, which are given in degrees under ``<name>_deg``. ``truss.axial_load`` may also be the
string ``"equilibrium"``: P = 2 b F_x, the spreader bar's force balance (Eq. 9a), kept when the case
is varied. Unknown, missing and mistyped keys are refused with an
:class:`~thermovib.errors.InputError` naming the key.
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
from dataclasses import fields
from importlib import resources
from pathlib import Path
from typing import Any

from thermovib import validation
from thermovib.config import SECTIONS, Environment, SolarArray, degrees
from thermovib.errors import InputError
from thermovib.text import escape

_CASE_KEYS = {"name", "description", "provenance"}


def preset_names() -> list[str]:
    """Names of the embedded presets (``ssf``, ...)."""
    return sorted(p.name[:-5] for p in resources.files(__name__).iterdir() if p.name.endswith(".toml"))


def _toml_key(spec) -> str:
    return spec.name + "_deg" if spec.metadata["unit"] == "rad" else spec.name


def case_from_mapping(data: dict[str, Any], source: str = "<case>") -> SolarArray:
    """Build a :class:`SolarArray` from parsed case-file data, refusing anything malformed."""
    allowed_tables = {"case", *SECTIONS, "environment"}
    for table in data:
        if table not in allowed_tables:
            raise InputError(
                f"{source}: [{escape(table)}]: unknown table; allowed: {', '.join(sorted(allowed_tables))}"
            )
    meta = data.get("case", {})
    if not isinstance(meta, dict):
        raise InputError(f"{source}: case: must be a table")
    for key, value in meta.items():
        if key not in _CASE_KEYS:
            raise InputError(
                f"{source}: case.{escape(key)}: unknown key;{_did_you_mean(key, _CASE_KEYS)} allowed: {', '.join(sorted(_CASE_KEYS))}"
            )
        if not isinstance(value, str):
            raise InputError(f"{source}: case.{key} = {validation.shown(value)}: must be a string")
    sections = {}
    preload = "stated"
    for table, kind in SECTIONS.items():
        raw = data.get(table)
        if raw is None:
            raise InputError(f"{source}: [{table}]: missing table")
        if not isinstance(raw, dict):
            raise InputError(f"{source}: {table}: must be a table")
        specs = {_toml_key(spec): spec for spec in fields(kind)}
        for key in raw:
            if key not in specs:
                raise InputError(
                    f"{source}: {table}.{escape(key)}: unknown key;{_did_you_mean(key, specs)} allowed: {', '.join(specs)}"
                )
        values = {}
        for key, spec in specs.items():
            if key not in raw:
                raise InputError(f"{source}: {table}.{key}: missing key ({spec.metadata['description']})")
            value = raw[key]
            if table == "truss" and key == "axial_load" and value == "equilibrium":
                preload = "equilibrium"
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                allowed = ' or "equilibrium" (P = 2 b F_x)' if table == "truss" and key == "axial_load" else ""
                raise InputError(f"{source}: {table}.{key} = {validation.shown(value)}: must be a number{allowed}")
            try:
                number = validation.number(value, f"{table}.{key}")  # a 400-digit integer is refused, not an overflow
            except InputError as error:
                raise InputError(f"{source}: {error}") from None
            values[spec.name] = math.radians(number) if key.endswith("_deg") else number
        if table == "truss" and preload == "equilibrium":
            blanket = data.get("blanket", {})
            try:
                values["axial_load"] = 2.0 * float(blanket["width"]) * float(blanket["tension_x"])
            except (KeyError, TypeError, ValueError):
                raise InputError(
                    f"{source}: truss.axial_load = 'equilibrium': needs blanket.width and blanket.tension_x"
                ) from None
        try:
            sections[table] = kind(**values)
        except InputError as error:
            raise InputError(f"{source}: {error}") from None
    try:
        return SolarArray(
            **sections,
            name=meta.get("name", Path(source).stem),
            description=meta.get("description", ""),
            provenance=meta.get("provenance", "").strip(),
            preload=preload,
            environment=Environment.from_mapping(data["environment"], source) if "environment" in data else None,
        )
    except InputError as error:  # the environment's own errors already name the file
        message = str(error)
        raise InputError(message if message.startswith(f"{source}: ") else f"{source}: {message}") from None


def _did_you_mean(key: str, allowed) -> str:
    """' did you mean X?' for the closest allowed key, or ''."""
    close = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.75)
    return f" did you mean {close[0]!r}?" if close else ""


def load_case(name_or_path: str | Path = "ssf") -> SolarArray:
    """Load an embedded preset by name, or a TOML case file by path.

    Parameters
    ----------
    name_or_path : str or Path
        A preset name (see :func:`preset_names`) or the path of a ``.toml`` case file.

    Returns
    -------
    SolarArray
        The validated array model.

    Examples
    --------
    >>> load_case("ssf").truss.length
    32.92
    """
    text: str
    source = str(name_or_path)
    if isinstance(name_or_path, str) and name_or_path.lower() in preset_names() and not Path(name_or_path).is_file():
        name = name_or_path.lower()
        text = resources.files(__name__).joinpath(f"{name}.toml").read_text(encoding="utf-8")
        source = f"preset {name}"
    else:
        path = Path(name_or_path)
        if path.is_dir():
            raise InputError(
                f"case = {source!r}: is a folder; give a case file (.toml) or a preset ({', '.join(preset_names())})"
            )
        if not path.is_file():
            raise InputError(f"case = {source!r}: no such preset or file; presets: {', '.join(preset_names())}")
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise InputError(f"case = {source!r}: cannot be read ({error})") from None
    return case_from_mapping(parse_toml(text, source), source)


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """Parsed TOML ``text``; InputError naming ``source`` if it is malformed or nested too deeply."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"{source}: malformed TOML: {escape(str(error))}{_quoted_line(text, str(error))}") from None
    except RecursionError:
        raise InputError(f"{source}: malformed TOML: arrays or tables nested too deeply") from None


def _quoted_line(text: str, message: str) -> str:
    """``: `the line` `` of ``text`` that a TOML error message points at ("at line N"), or ""."""
    found = re.search(r"at line (\d+)", message)
    lines = text.splitlines()
    if found is None or not 1 <= int(found.group(1)) <= len(lines):
        return ""
    line = lines[int(found.group(1)) - 1]
    comment = line.find(" #")
    if comment >= 0 and line.count('"', 0, comment) % 2 == 0 and line.count("'", 0, comment) % 2 == 0:
        line = line[:comment]  # a trailing comment, not a # inside a string
    line = line.strip()
    return f": `{escape(line if len(line) <= 60 else line[:57] + '...')}`" if line else ""


def _toml_string(text: str) -> str:
    """``text`` as a TOML basic string; control characters as \\uXXXX escapes, never raw."""
    if "\n" in text:
        body = text.replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
        return '"""\n' + _CONTROL.sub(_unicode_escape, body) + '\n"""'
    return '"' + _CONTROL.sub(_unicode_escape, text.replace("\\", "\\\\").replace('"', '\\"')) + '"'


_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")


def _unicode_escape(match: re.Match[str]) -> str:
    return f"\\u{ord(match.group()):04x}"


def case_to_toml(array: SolarArray) -> str:
    """The array as a case file that :func:`load_case` reads back to an equal array."""
    lines = [
        "# thermovib case file: SI units; angles in degrees (keys ending _deg).",
        '# truss.axial_load is the preload P [N], or "equilibrium" for P = 2 b F_x, the blankets\' pull on the',
        "# spreader bar (Eq. 9a), which then follows any change of blanket.width or blanket.tension_x.",
        "",
        "[case]",
        f"name = {_toml_string(array.name)}",
        f"description = {_toml_string(array.description)}",
        f"provenance = {_toml_string(array.provenance)}",
    ]
    for table in SECTIONS:
        obj = getattr(array, table)
        lines += ["", f"[{table}]"]
        for spec in fields(obj):
            value = getattr(obj, spec.name)
            unit = spec.metadata["unit"]
            if unit == "rad":
                value, unit = degrees(value), "deg"
            entry = f"{_toml_key(spec)} = {value!r}"
            if table == "truss" and spec.name == "axial_load" and array.preload == "equilibrium":
                entry = 'axial_load = "equilibrium"'
                unit = f"N; P = 2 b F_x = {value:.6g} N"
            lines.append(f"{entry:<40}# {spec.metadata['symbol']} [{unit or '-'}] {spec.metadata['description']}")
    if array.environment is not None:
        lines.append(array.environment.to_toml().rstrip("\n"))
    return "\n".join(lines) + "\n"
