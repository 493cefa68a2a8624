"""Every output of many designs at once, with a status per design: what a sweep evaluates.

For each design of a :class:`~thermovib.designs.DesignBatch` this runs the same kernels as the
analyses of one array: the width-averaged SHAD (Eqs. 2-4), the first N flexural and torsional
frequencies (Eqs. 15-18, certified), the reduction K, M, omega_0 (Eqs. 30-31) and the flutter
groups (Eqs. 36-37). A design never gets a silently wrong number: an invalid input (the checks
of :mod:`thermovib.config` and the analysis parameters) marks it ``invalid``, an uncertifiable
root or a non-finite output ``failed``, each with its one-line reason.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from thermovib import validation
from thermovib.designs import DesignBatch
from thermovib.errors import InputError
from thermovib.geometry.shadow import member_shadow_factors
from thermovib.parallel_member.reduction import reductions
from thermovib.parallel_member.stability import flutter_groups
from thermovib.structure.modes import MAX_MODES, flexural_roots, torsional_roots

OUTPUTS: dict[str, dict[str, str]] = {
    "shadow_factor": {
        "unit": "",
        "description": "width-averaged SHAD of the shadowed longeron, aligned sun (Eqs. 2-4)",
    },
    "flexural_hz": {"unit": "Hz", "description": "flexural natural frequency (Eqs. 15-16)"},
    "torsional_hz": {"unit": "Hz", "description": "torsional natural frequency (Eqs. 17-18)"},
    "stiffness_n_per_m": {"unit": "N/m", "description": "SDOF stiffness K (Eq. 31b)"},
    "mass_kg": {"unit": "kg", "description": "SDOF mass M (Eq. 31c)"},
    "omega0_rad_s": {"unit": "rad/s", "description": "SDOF circular frequency omega_0 = sqrt(K/M) (Eq. 31a)"},
    "omega0_error": {
        "unit": "",
        "description": "omega_0 / omega_1 - 1: error of the single-mode omega_0 against the exact first flexural "
        "frequency (Eq. 16), which kappa and the margin inherit",
    },
    "radiation_temperature_k": {"unit": "K", "description": "shadowed-longeron radiation temperature T_R (Eq. 36d)"},
    "thermal_time_constant_s": {"unit": "s", "description": "longeron thermal time constant tau (Eq. 36a)"},
    "kappa": {"unit": "", "description": "structural over thermal response time, 1/(omega_0 tau) (Eq. 36c)"},
    "eta": {"unit": "", "description": "thermal-structural coupling parameter (Eq. 36b)"},
    "eta_critical": {"unit": "", "description": "stability boundary 2 zeta / kappa (Eq. 37)"},
    "margin": {"unit": "", "description": "eta_critical / eta; inf where eta <= 0 (Eq. 37)"},
    "stable": {"unit": "", "description": "eta < eta_critical (Eq. 37)"},
}
"""Quantities :func:`evaluate_designs` can return; ``flexural_hz`` and ``torsional_hz`` give one
column per mode, ``flexural_1_hz`` ... ``flexural_N_hz``."""

FLUTTER_OUTPUTS = frozenset(
    {
        "stiffness_n_per_m",
        "mass_kg",
        "omega0_rad_s",
        "omega0_error",
        "radiation_temperature_k",
        "thermal_time_constant_s",
        "kappa",
        "eta",
        "eta_critical",
        "margin",
        "stable",
    }
)
"""The outputs that need the analysis parameters ``solar_angle`` and ``damping_ratio``."""

STATUSES = ("ok", "invalid", "failed")
"""Values of the ``status`` column: valid and computed; refused by the input checks; numerical failure."""

BLOCK = 8192
"""Most designs per kernel pass: keeps the working set in cache (a batch is cut into equal passes)."""


def output_columns(outputs: Iterable[str], modes: int = 1) -> dict[str, dict[str, str]]:
    """Column name -> {unit, description} for the requested ``outputs``, in output order."""
    columns = {}
    for name in outputs:
        if name not in OUTPUTS:
            raise InputError(f"outputs: {name!r}: unknown output; allowed: {', '.join(OUTPUTS)}", field="outputs")
        meta = OUTPUTS[name]
        if name in ("flexural_hz", "torsional_hz"):
            family = name[:-3]
            for index in range(1, modes + 1):
                columns[f"{family}_{index}_hz"] = {"unit": "Hz", "description": f"{meta['description']}, mode {index}"}
        else:
            columns[name] = dict(meta)
    return columns


def evaluate_designs(
    batch: DesignBatch, outputs: Iterable[str] = tuple(OUTPUTS), *, modes: int = 1
) -> dict[str, np.ndarray]:
    """Every requested output of every design, with a ``status`` and a ``reason`` per design.

    Parameters
    ----------
    batch : DesignBatch
        The designs; ``solar_angle`` and ``damping_ratio`` are needed for the flutter outputs.
    outputs : sequence of str, optional
        Names from :data:`OUTPUTS` (default: all).
    modes : int, optional
        Number of flexural / torsional frequencies for ``flexural_hz`` / ``torsional_hz``.

    Returns
    -------
    dict of str to numpy.ndarray
        The columns of :func:`output_columns` (float64, ``stable`` bool), ``status`` (one of
        :data:`STATUSES`) and ``reason`` (the one-line message of an invalid or failed design,
        "" otherwise). Outputs of invalid designs, and those a failure prevented, are NaN
        (``stable`` is False there; the status says why).

    Notes
    -----
    Never raises for a bad design: an invalid input or an uncertifiable root marks that design only.
    """
    modes = validation.integer(modes, "modes", 1, MAX_MODES)
    outputs = list(outputs)
    columns = output_columns(outputs, modes)
    wanted = set(outputs)
    if FLUTTER_OUTPUTS & wanted:
        for name in ("solar_angle", "damping_ratio"):
            if name not in batch:
                raise InputError(
                    f"{name}: needed for the flutter outputs ({', '.join(sorted(FLUTTER_OUTPUTS & wanted))})",
                    field=name,
                )
    result = {name: np.full(batch.size, np.nan) for name in columns}
    if "stable" in result:
        result["stable"] = np.zeros(batch.size, dtype=bool)
    verdicts = batch.verdicts()
    # Status codes (indices into STATUSES) and reasons by design; the object columns are built once.
    code = verdicts.invalid.astype(np.int8)
    reasons: dict[int, str] = {int(index): verdicts.reason[index] for index in np.flatnonzero(verdicts.invalid)}
    valid = np.flatnonzero(~verdicts.invalid)
    # Equal blocks of at most BLOCK designs (a short last block costs more per design).
    blocks = -(-valid.size // BLOCK)
    step = max(-(-valid.size // max(blocks, 1)), 1)
    for start in range(0, valid.size, step):
        where = valid[start : start + step]
        whole = where.size == batch.size
        if whole:
            part = batch
        elif where[-1] - where[0] == where.size - 1:  # consecutive designs: a slice (views, no copy)
            part = batch.take(slice(int(where[0]), int(where[-1]) + 1))
        else:
            part = batch.take(where)
        block, failure = _evaluate_valid(part, wanted, modes)
        for name, values in block.items():
            if whole:
                column = np.asarray(values, dtype=result[name].dtype)
                result[name] = column if column.flags.writeable and column.base is None else column.copy()
            else:
                result[name][where] = values
        for index, message in failure.items():
            code[where[index]] = STATUSES.index("failed")
            reasons[int(where[index])] = message
    # No silent NaN: an output that came out non-finite for a design marked ok fails it, by name
    # (the margin's +inf for eta <= 0 is a value, not a failure).
    for name, values in result.items():
        if values.dtype == bool:
            continue
        bad = (np.isnan(values) if name == "margin" else ~np.isfinite(values)) & (code == 0)
        for design in np.flatnonzero(bad):
            code[design] = STATUSES.index("failed")
            reasons[int(design)] = f"{name} = {values[design]}: not finite (overflow or a degenerate design)"
    result["status"] = np.array(STATUSES, dtype=object)[code]
    reason = np.full(batch.size, "", dtype=object)
    for index, message in reasons.items():
        reason[index] = message
    result["reason"] = reason
    return result


def _evaluate_valid(batch: DesignBatch, outputs: set[str], modes: int) -> tuple[dict[str, np.ndarray], dict[int, str]]:
    """The outputs of valid designs, and the first failure message of each design that failed (by index)."""
    out: dict[str, np.ndarray] = {}
    failure: dict[int, str] = {}

    def note(found: Any, family: str) -> None:
        for index in np.flatnonzero(~found.ok):
            failure.setdefault(int(index), f"{family} modes: {found.message(int(index))}")

    need_flutter = bool(outputs & FLUTTER_OUTPUTS)
    flexural = None
    if "flexural_hz" in outputs or need_flutter:
        flexural = flexural_roots(batch, modes if "flexural_hz" in outputs else 1)
        note(flexural, "flexural")
        if "flexural_hz" in outputs:
            for index in range(modes):
                out[f"flexural_{index + 1}_hz"] = flexural.omega_rad_s[:, index] / (2.0 * math.pi)
    if "torsional_hz" in outputs:
        torsional = torsional_roots(batch, modes)
        note(torsional, "torsional")
        for index in range(modes):
            out[f"torsional_{index + 1}_hz"] = torsional.omega_rad_s[:, index] / (2.0 * math.pi)
    shadow = member_shadow_factors(batch) if ("shadow_factor" in outputs or need_flutter) else None
    if "shadow_factor" in outputs:
        out["shadow_factor"] = shadow  # type: ignore[assignment]
    if need_flutter:
        assert flexural is not None
        first = flexural.omega_rad_s[:, 0]
        ok = np.isfinite(first)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            reduction = reductions(batch, np.where(ok, first, 1.0))
            groups = flutter_groups(batch, reduction, shadow_factor=shadow)
        values = {
            "stiffness_n_per_m": reduction.stiffness,
            "mass_kg": reduction.mass,
            "omega0_rad_s": reduction.omega0_rad_s,
            "omega0_error": reduction.omega0_rad_s / first - 1.0,
            "radiation_temperature_k": groups.radiation_temperature,
            "thermal_time_constant_s": groups.thermal_time_constant,
            "kappa": groups.kappa,
            "eta": groups.eta,
            "eta_critical": groups.eta_critical,
            "margin": groups.margin,
            "stable": groups.stable,
        }
        bad_reduction = ok & ~(reduction.stiffness > 0)
        for design in np.flatnonzero(bad_reduction):
            failure.setdefault(
                int(design),
                f"SDOF stiffness K = {reduction.stiffness[design]:.6g} N/m of Eq. (31b) is not > 0; "
                f"omega_0 and the flutter quantities are undefined",
            )
        for name in outputs & FLUTTER_OUTPUTS:
            column = np.array(values[name], copy=True)
            if name == "stable":
                column &= ok & ~bad_reduction
            elif name not in ("radiation_temperature_k", "thermal_time_constant_s"):
                column[~ok] = np.nan
                if name not in ("stiffness_n_per_m", "mass_kg"):
                    column[bad_reduction] = np.nan
            out[name] = column
    return out, failure
