"""Sweep specifications (TOML) and lazy, deterministic design generation.

A spec names a base case, the parameters to vary and the outputs wanted::

    [sweep]
    case = "ssf"                  # preset name, or a case file relative to the spec
    outputs = ["flexural_hz", "torsional_hz", "margin"]   # default: all
    modes = 3                     # frequencies per family for flexural_hz / torsional_hz
    chunk_size = 20000            # designs per part file (and per Dask task)
    format = "parquet"            # or "csv"
    axial_load = "equilibrium"    # P = 2 b F_x per design; default "case" (P as given)

    [analysis]                    # values of the analysis parameters not varied
    solar_angle_deg = 30.0

    [grid]                        # Cartesian product, last key fastest
    "truss.length" = { start = 20.0, stop = 45.0, count = 11 }
    "truss.cant_angle_deg" = { start = 0.0, stop = 20.0, step = 5.0 }
    "blanket.tension_x" = [50.0, 75.92, 100.0]

    [monte_carlo]                 # every grid point gets the same samples (common random numbers)
    seed = 2026
    samples = 100
    "longeron.thermal_expansion" = { distribution = "normal", mean = 23.6e-6, std = 1.2e-6 }
    "damping_ratio" = { distribution = "lognormal", median = 0.002, sigma = 0.5 }

Parameter names are the dotted case-file keys (SI units, angles in degrees under ``*_deg``) and
the analysis parameters ``solar_angle_deg`` and ``damping_ratio``. Unquoted dotted keys
(``truss.length = {...}``) mean the same as quoted ones.

Designs are numbered 0 .. size-1; design i is grid point i // samples with sample i % samples.
Any range of designs is generated on its own (grid points by ``numpy.unravel_index``, random
samples in fixed blocks of :data:`SAMPLE_BLOCK` from a stream seeded by (seed, parameter,
block)), so memory is bounded by the range asked for and a design's values never depend on
how a run was chunked, parallelised or interrupted.
"""

from __future__ import annotations

import hashlib
import json
import math
import zlib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.cases import load_case, parse_toml, preset_names
from thermovib.designs import PARAMETERS, DesignBatch, check_parameter
from thermovib.errors import InputError
from thermovib.evaluation import OUTPUTS, output_columns
from thermovib.results import thermovib_version
from thermovib.text import escape

SAMPLE_BLOCK = 4096
"""Monte Carlo samples drawn per random stream; fixed, so samples do not depend on chunking."""

DEFAULT_CHUNK_SIZE = 20_000
FORMATS = ("parquet", "csv")
AXIAL_LOAD_MODES = ("case", "equilibrium")
DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("median", "sigma"),
}
"""Monte Carlo distributions and their parameters (lognormal: median e^mu and sigma of ln x)."""

OMEGA0_DEPENDENT = frozenset({"kappa", "eta", "eta_critical", "margin", "stable"})
"""Outputs computed from the single-mode omega_0 of Eq. (31a) (Eqs. 36-37), which inherit its error."""

_SWEEP_KEYS = {"case", "outputs", "modes", "chunk_size", "format", "axial_load"}
_TABLES = {"sweep", "analysis", "grid", "monte_carlo"}
_RANGE_KEYS = {"start", "stop", "count", "step", "spacing", "values"}
_MAX_MODES = 20
MAX_AXIS_VALUES = 10_000_000
"""Most values of one grid parameter (held in memory: 80 MB); larger sweeps multiply several axes."""
MAX_DESIGNS = 2**53
"""Most designs of a sweep (design numbers stay exact in float64 and int64)."""
MAX_CHUNK_SIZE = 10_000_000
"""Most designs per chunk (the memory of a run grows with the chunk size)."""
MAX_SAMPLES = MAX_DESIGNS


def spec_parameters() -> dict[str, dict[str, Any]]:
    """Spec parameter name -> {parameter (batch name), unit, scale to SI, description}."""
    out = {}
    for name, meta in PARAMETERS.items():
        if meta["unit"] == "rad":
            out[f"{name}_deg"] = {
                "parameter": name,
                "unit": "deg",
                "scale": math.pi / 180.0,
                "description": meta["description"],
            }
        else:
            out[name] = {"parameter": name, "unit": meta["unit"], "scale": 1.0, "description": meta["description"]}
    return out


SPEC_PARAMETERS = spec_parameters()


@dataclass(frozen=True)
class GridAxis:
    """One grid parameter: its spec name and values [spec units]."""

    name: str
    values: np.ndarray


@dataclass(frozen=True)
class RandomParameter:
    """One Monte Carlo parameter: its spec name, distribution and the distribution's parameters."""

    name: str
    distribution: str
    arguments: dict[str, float]

    def draw(self, seed: int, block: int) -> np.ndarray:
        """The SAMPLE_BLOCK samples of block ``block`` [spec units]."""
        key = (zlib.crc32(self.name.encode()), block)
        generator = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))
        args = self.arguments
        if self.distribution == "uniform":
            return generator.uniform(args["low"], args["high"], SAMPLE_BLOCK)
        if self.distribution == "normal":
            return generator.normal(args["mean"], args["std"], SAMPLE_BLOCK)
        return generator.lognormal(math.log(args["median"]), args["sigma"], SAMPLE_BLOCK)


@dataclass(frozen=True)
class SweepSpec:
    """A parsed, validated sweep specification.

    Attributes
    ----------
    base : SolarArray
        The base case.
    analysis : dict of str to float
        Analysis parameters not varied, in SI units (``solar_angle`` [rad], ``damping_ratio``).
    grid : tuple of GridAxis
    random : tuple of RandomParameter
    seed, samples : int
        Monte Carlo seed and samples per grid point (samples = 1 without Monte Carlo).
    outputs : tuple of str
    modes : int
    chunk_size : int
    format : str
    axial_load : str
        "case" (P as given) or "equilibrium" (P = 2 b F_x of every design).
    source : str
        Where the spec came from.
    """

    base: Any
    analysis: dict[str, float]
    grid: tuple[GridAxis, ...]
    random: tuple[RandomParameter, ...]
    seed: int
    samples: int
    outputs: tuple[str, ...]
    modes: int
    chunk_size: int
    format: str
    axial_load: str
    source: str = field(default="<spec>", compare=False)

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return tuple(axis.values.size for axis in self.grid)

    @property
    def size(self) -> int:
        """Number of designs (grid points x samples)."""
        return math.prod(self.grid_shape) * self.samples

    @property
    def chunks(self) -> int:
        """Number of chunks of ``chunk_size`` designs."""
        return -(-self.size // self.chunk_size)

    def chunk_range(self, index: int) -> tuple[int, int]:
        """First and one-past-last design of chunk ``index``."""
        start = index * self.chunk_size
        return start, min(start + self.chunk_size, self.size)

    @property
    def varied(self) -> tuple[str, ...]:
        """Spec names of the varied parameters, grid first."""
        return tuple(a.name for a in self.grid) + tuple(r.name for r in self.random)

    def input_columns(self) -> dict[str, dict[str, str]]:
        """Input column name -> {unit, description} written for every design."""
        columns = {"design": {"unit": "", "description": "design number (grid point * samples + sample)"}}
        for name in self.varied:
            meta = SPEC_PARAMETERS[name]
            columns[name] = {"unit": meta["unit"], "description": meta["description"]}
        if self.axial_load == "equilibrium":
            columns["truss.axial_load"] = {
                "unit": "N",
                "description": "central-truss axial load P = 2 b F_x (equilibrium)",
            }
        return columns

    @property
    def computed_outputs(self) -> tuple[str, ...]:
        """The outputs the sweep writes: :attr:`outputs` and, if one of them inherits the error of
        the single-mode omega_0 (kappa, eta, eta_critical, margin, stable), ``omega0_error`` too,
        so that every design's error stands beside the numbers that carry it."""
        if set(self.outputs) & OMEGA0_DEPENDENT and "omega0_error" not in self.outputs:
            return (*self.outputs, "omega0_error")
        return self.outputs

    def output_columns(self) -> dict[str, dict[str, str]]:
        return output_columns(self.computed_outputs, self.modes)

    def inputs(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """Values of the varied parameters of designs start .. stop-1 [spec units]."""
        if not 0 <= start <= stop <= self.size:
            raise InputError(f"design range [{start}, {stop}): must lie in [0, {self.size}]")
        design = np.arange(start, stop, dtype=np.int64)
        values: dict[str, np.ndarray] = {"design": design}
        point, sample = np.divmod(design, self.samples)
        if self.grid:
            for axis, index in zip(self.grid, np.unravel_index(point, self.grid_shape)):
                values[axis.name] = axis.values[index]
        if self.random:
            blocks, offsets = np.divmod(sample, SAMPLE_BLOCK)
            unique = np.unique(blocks)
            for parameter in self.random:
                drawn = np.stack([parameter.draw(self.seed, int(block)) for block in unique])
                values[parameter.name] = drawn[np.searchsorted(unique, blocks), offsets]
        return values

    def batch(self, inputs: dict[str, np.ndarray]) -> DesignBatch:
        """The designs of :meth:`inputs` in SI units."""
        varied = {
            SPEC_PARAMETERS[name]["parameter"]: values * SPEC_PARAMETERS[name]["scale"]
            for name, values in inputs.items()
            if name != "design"
        }
        if not varied:
            varied = {"truss.length": np.full(len(inputs["design"]), self.base.truss.length)}
        preload = "equilibrium" if self.axial_load == "equilibrium" else None
        return DesignBatch.from_case(self.base, varied, preload=preload, **self.analysis)

    def canonical(self) -> dict[str, Any]:
        """Everything that determines the results, as plain data (hashed by :meth:`digest`)."""
        return {
            "thermovib_version": thermovib_version(),
            "base": self.base.to_dict(),
            # Angles in degrees, as in every output (the base case's to_dict() does the same).
            "analysis": {
                (f"{name}_deg" if name == "solar_angle" else name): (
                    math.degrees(value) if name == "solar_angle" else value
                )
                for name, value in self.analysis.items()
            },
            # Each axis by its size, ends and the hash of its exact values (compact for huge grids).
            "grid": [
                [
                    axis.name,
                    int(axis.values.size),
                    float(axis.values[0]),
                    float(axis.values[-1]),
                    hashlib.sha256(np.ascontiguousarray(axis.values, dtype="<f8").tobytes()).hexdigest(),
                ]
                for axis in self.grid
            ],
            "monte_carlo": {
                "seed": self.seed,
                "samples": self.samples,
                "block": SAMPLE_BLOCK,
                "parameters": [[r.name, r.distribution, r.arguments] for r in self.random],
            },
            "outputs": list(self.outputs),
            "modes": self.modes,
            "chunk_size": self.chunk_size,
            "axial_load": self.axial_load,
        }

    def digest(self) -> str:
        """SHA-256 of :meth:`canonical`: equal exactly when two specs give the same parts."""
        return _digest(self)


def _digest(spec: SweepSpec) -> str:
    # Cached on the (frozen) spec object, outside its fields: every chunk's schema carries it.
    cached = spec.__dict__.get("_digest")
    if cached is None:
        text = json.dumps(spec.canonical(), sort_keys=True, separators=(",", ":"))
        cached = hashlib.sha256(text.encode()).hexdigest()
        object.__setattr__(spec, "_digest", cached)
    return cached


# --------------------------------------------------------------------------------------------
# Parsing
# --------------------------------------------------------------------------------------------


def _flatten(table: dict[str, Any], where: str, leaf_keys: set[str], control: set[str]) -> dict[str, Any]:
    """Parameter name -> definition; unquoted dotted keys (nested tables of a section) flattened."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        if key in control:
            continue
        if isinstance(value, dict) and not (set(value) & leaf_keys) and value and key in _SECTION_NAMES:
            for inner, definition in _flatten(value, f"{where}.{key}", leaf_keys, set()).items():
                out[f"{key}.{inner}"] = definition
        else:
            out[key] = value
    return out


_SECTION_NAMES = {name.split(".")[0] for name in SPEC_PARAMETERS if "." in name}


def _check_parameter(name: str, where: str) -> None:
    if name not in SPEC_PARAMETERS:
        hint = f" (angles are given in degrees: {name}_deg)" if f"{name}_deg" in SPEC_PARAMETERS else ""
        raise InputError(f"{where}.{escape(name)}: unknown parameter{hint}; allowed: {', '.join(SPEC_PARAMETERS)}")


@dataclass(frozen=True)
class _AxisPlan:
    """A grid axis before its values are made: its size is checked first, against every other axis."""

    name: str
    count: int
    make: Any


def _plan_axis(name: str, definition, where: str) -> _AxisPlan:
    key = f"{where}.{name}"
    if isinstance(definition, list):
        definition = {"values": definition}
    if not isinstance(definition, dict):
        raise InputError(
            f"{key} = {validation.shown(definition)}: must be a list of values or a table "
            f"{{start, stop, count}} or {{start, stop, step}}"
        )
    for option in definition:
        if option not in _RANGE_KEYS:
            raise InputError(f"{key}.{option}: unknown key; allowed: {', '.join(sorted(_RANGE_KEYS))}")
    if "values" in definition:
        if set(definition) - {"values"}:
            raise InputError(f"{key}: give either values or start/stop/count|step, not both")
        values = definition["values"]
        if not isinstance(values, list) or not values:
            raise InputError(f"{key}.values = {validation.shown(values)}: must be a non-empty list of numbers")
        if len(values) > MAX_AXIS_VALUES:
            raise InputError(f"{key}.values: {len(values)} values; at most {MAX_AXIS_VALUES:,} per grid parameter")
        numbers = np.array([validation.number(v, f"{key}.values") for v in values])
        return _AxisPlan(name, numbers.size, lambda: numbers)
    for required in ("start", "stop"):
        if required not in definition:
            raise InputError(f"{key}.{required}: missing (a range needs start, stop and count or step)")
    start, stop = (
        validation.number(definition["start"], f"{key}.start"),
        validation.number(definition["stop"], f"{key}.stop"),
    )
    spacing = definition.get("spacing", "linear")
    if spacing not in ("linear", "log"):
        raise InputError(f"{key}.spacing = {validation.shown(spacing)}: must be 'linear' or 'log'")
    if ("count" in definition) == ("step" in definition):
        raise InputError(f"{key}: give exactly one of count and step")
    if "count" in definition:
        count = validation.integer(definition["count"], f"{key}.count", 1, MAX_AXIS_VALUES)
        if count == 1 and start != stop:
            raise InputError(f"{key}.count = 1: needs start = stop (use a list for one value)")
        if spacing == "log":
            if start <= 0 or stop <= 0:
                raise InputError(f"{key}: a log range needs start and stop > 0")
            return _AxisPlan(name, count, lambda: np.geomspace(start, stop, count))
        if not math.isfinite(stop - start):
            raise InputError(f"{key}: stop - start = {stop:g} - {start:g} overflows; give a list of values")
        return _AxisPlan(name, count, lambda: np.linspace(start, stop, count))
    if spacing == "log":
        raise InputError(f"{key}.spacing = 'log': needs count, not step")
    step = validation.number(definition["step"], f"{key}.step")
    if step == 0 or (stop - start) * step < 0:
        raise InputError(f"{key}.step = {step:g}: must be non-zero and lead from start = {start:g} to stop = {stop:g}")
    ratio = (stop - start) / step
    if not math.isfinite(ratio) or ratio >= MAX_AXIS_VALUES:
        raise InputError(
            f"{key}: (stop - start) / step = {ratio:.3g} values; at most {MAX_AXIS_VALUES:,} per grid parameter"
        )
    count = int(math.floor(ratio * (1 + 1e-12) + 1e-9)) + 1
    return _AxisPlan(name, count, lambda: start + step * np.arange(count))


def _random_parameter(name: str, definition, where: str) -> RandomParameter:
    key = f"{where}.{name}"
    if not isinstance(definition, dict) or "distribution" not in definition:
        raise InputError(
            f"{key}: must be a table with distribution = "
            f"{' | '.join(repr(d) for d in DISTRIBUTIONS)} and its parameters"
        )
    distribution = definition["distribution"]
    if distribution not in DISTRIBUTIONS:
        raise InputError(f"{key}.distribution = {distribution!r}: must be one of {', '.join(DISTRIBUTIONS)}")
    names = DISTRIBUTIONS[distribution]
    for option in definition:
        if option != "distribution" and option not in names:
            raise InputError(
                f"{key}.{option}: unknown key for a {distribution} distribution; allowed: {', '.join(names)}"
            )
    arguments = {}
    for option in names:
        if option not in definition:
            raise InputError(f"{key}.{option}: missing (a {distribution} distribution needs {' and '.join(names)})")
        arguments[option] = validation.number(definition[option], f"{key}.{option}")
    if distribution == "uniform" and not arguments["low"] < arguments["high"]:
        raise InputError(f"{key}: low = {arguments['low']:g} must be < high = {arguments['high']:g}")
    if distribution == "normal" and not arguments["std"] > 0:
        raise InputError(f"{key}.std = {arguments['std']:g}: must be > 0")
    if distribution == "lognormal":
        if not arguments["median"] > 0:
            raise InputError(f"{key}.median = {arguments['median']:g}: must be > 0")
        if not arguments["sigma"] > 0:
            raise InputError(f"{key}.sigma = {arguments['sigma']:g}: must be > 0")
    return RandomParameter(name, distribution, arguments)


def spec_from_mapping(
    data: dict[str, Any], source: str = "<spec>", *, base_dir: Path | None = None, case: str | None = None
) -> SweepSpec:
    """Build a :class:`SweepSpec` from parsed TOML data, refusing anything malformed.

    Parameters
    ----------
    data : dict
        The parsed spec.
    source : str
        Name used in error messages.
    base_dir : Path, optional
        Folder that a relative case-file path in ``sweep.case`` is relative to.
    case : str, optional
        Base case overriding ``sweep.case`` (a preset name or a path).
    """
    for table in data:
        if table not in _TABLES:
            raise InputError(f"{source}: [{table}]: unknown table; allowed: {', '.join(sorted(_TABLES))}")
        if not isinstance(data[table], dict):
            raise InputError(f"{source}: {table}: must be a table")
    sweep = data.get("sweep", {})
    for key in sweep:
        if key not in _SWEEP_KEYS:
            raise InputError(f"{source}: sweep.{key}: unknown key; allowed: {', '.join(sorted(_SWEEP_KEYS))}")
    try:
        return _parse(data, sweep, source, base_dir, case)
    except InputError as error:
        message = str(error)
        raise InputError(message if message.startswith(source) else f"{source}: {message}") from None


def _parse(data, sweep, source, base_dir, case) -> SweepSpec:
    case_name = case if case is not None else sweep.get("case", "ssf")
    if not isinstance(case_name, str):
        raise InputError(f"sweep.case = {case_name!r}: must be a preset name or a case-file path")

    if case is None and case_name not in preset_names() and base_dir is not None and not Path(case_name).is_absolute():
        case_name = str(base_dir / case_name)
    base = load_case(case_name)

    outputs = sweep.get("outputs", list(OUTPUTS))
    if not isinstance(outputs, list) or not outputs or not all(isinstance(o, str) for o in outputs):
        raise InputError(f"sweep.outputs = {outputs!r}: must be a non-empty list of names from {', '.join(OUTPUTS)}")
    for name in outputs:
        if name not in OUTPUTS:
            raise InputError(f"sweep.outputs: {name!r}: unknown output; allowed: {', '.join(OUTPUTS)}")
    if len(set(outputs)) != len(outputs):
        raise InputError(f"sweep.outputs = {outputs!r}: lists an output twice")
    modes = validation.integer(sweep.get("modes", 1), "sweep.modes", 1)
    if modes > _MAX_MODES:
        raise InputError(f"sweep.modes = {modes}: must be <= {_MAX_MODES}")
    chunk_size = validation.integer(sweep.get("chunk_size", DEFAULT_CHUNK_SIZE), "sweep.chunk_size", 1, MAX_CHUNK_SIZE)
    output_format = sweep.get("format", "parquet")
    if output_format not in FORMATS:
        raise InputError(f"sweep.format = {output_format!r}: must be one of {', '.join(FORMATS)}")
    axial_load = sweep.get("axial_load", "case")
    if axial_load not in AXIAL_LOAD_MODES:
        raise InputError(
            f"sweep.axial_load = {axial_load!r}: must be 'case' (P as given) or "
            f"'equilibrium' (P = 2 b F_x of every design)"
        )

    grid_table = data.get("grid", {})
    plans = []
    for name, definition in _flatten(grid_table, "grid", _RANGE_KEYS, set()).items():
        _check_parameter(name, "grid")
        plans.append(_plan_axis(name, definition, "grid"))

    monte_carlo = data.get("monte_carlo", {})
    parameters = _flatten(monte_carlo, "monte_carlo", {"distribution"}, {"seed", "samples"})
    random = []
    for name, definition in parameters.items():
        _check_parameter(name, "monte_carlo")
        random.append(_random_parameter(name, definition, "monte_carlo"))
    if random:
        if "seed" not in monte_carlo:
            raise InputError("monte_carlo.seed: missing (an integer >= 0 makes the samples reproducible)")
        if "samples" not in monte_carlo:
            raise InputError("monte_carlo.samples: missing (samples per grid point, an integer >= 1)")
        seed = validation.integer(monte_carlo["seed"], "monte_carlo.seed", 0, 2**128 - 1)
        samples = validation.integer(monte_carlo["samples"], "monte_carlo.samples", 1, MAX_SAMPLES)
    else:
        for key in ("seed", "samples"):
            if key in monte_carlo:
                raise InputError(f"monte_carlo.{key}: given without any random parameter")
        seed, samples = 0, 1
    designs = math.prod(plan.count for plan in plans) * samples
    if designs > MAX_DESIGNS:  # before any axis is made
        counts = " x ".join(f"{plan.count:,}" for plan in plans) + (f" x {samples:,} samples" if random else "")
        raise InputError(f"sweep: {counts} = {designs:.3g} designs; at most 2^53 = {MAX_DESIGNS:.3g}")
    names = [plan.name for plan in plans] + [r.name for r in random]
    for name in names:
        if names.count(name) > 1:
            raise InputError(f"{name}: varied twice (in [grid] and [monte_carlo]); vary it in one place")
    if axial_load == "equilibrium" and "truss.axial_load" in names:
        raise InputError("truss.axial_load: cannot be varied with sweep.axial_load = 'equilibrium' (P = 2 b F_x)")

    analysis_table = data.get("analysis", {})
    analysis = {}
    for key, value in analysis_table.items():
        if key not in ("solar_angle_deg", "damping_ratio"):
            raise InputError(f"analysis.{key}: unknown key; allowed: damping_ratio, solar_angle_deg")
        if key in names:
            raise InputError(f"analysis.{key}: also varied; give it in one place")
        meta = SPEC_PARAMETERS[key]
        given = validation.number(value, f"analysis.{key}")
        try:  # the same range as the command line's options
            analysis[meta["parameter"]] = check_parameter(meta["parameter"], given * meta["scale"])
        except InputError as error:
            raise InputError(
                f"analysis.{key} = {given:g}{' ' + meta['unit'] if meta['unit'] else ''}: {error.allowed}"
            ) from None
    flutter = [o for o in outputs if o not in ("shadow_factor", "flexural_hz", "torsional_hz")]
    if flutter:
        for key in ("solar_angle_deg", "damping_ratio"):
            if key not in names and SPEC_PARAMETERS[key]["parameter"] not in analysis:
                raise InputError(f"analysis.{key}: missing (needed for the outputs {', '.join(flutter)})")

    spec = SweepSpec(
        base=base,
        analysis=analysis,
        grid=tuple(GridAxis(plan.name, plan.make()) for plan in plans),
        random=tuple(random),
        seed=seed,
        samples=samples,
        outputs=tuple(outputs),
        modes=modes,
        chunk_size=chunk_size,
        format=output_format,
        axial_load=axial_load,
    )
    return spec


def load_spec(path: str | Path, *, case: str | None = None) -> SweepSpec:
    """Read and validate a sweep spec TOML file.

    Parameters
    ----------
    path : str or Path
        The spec file.
    case : str, optional
        Base case (preset name or case-file path) overriding the spec's ``sweep.case``.

    Returns
    -------
    SweepSpec
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"spec = {str(path)!r}: no such file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(f"spec = {str(path)!r}: cannot be read ({error})") from None
    data = parse_toml(text, str(path))
    spec = spec_from_mapping(data, str(path), base_dir=path.parent, case=case)
    return replace(spec, source=str(path))
