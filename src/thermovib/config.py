"""The solar-array model: frozen dataclasses in SI units, their ranges and the laws linking them.

Every field carries metadata (paper symbol, unit, description, the name of its range rule in
:data:`thermovib.validation.RULES`) used for validation, case files, sweeps and the report's
input table. Angles are stored in radians; case files give them in degrees (keys ending
``_deg``). Derived quantities are properties.

The relations between fields (:data:`RELATIONS`) are written once, elementwise: the
dataclasses check them for one design, :class:`~thermovib.designs.DesignBatch` for many.

Symbols follow E. A. Thornton, G. P. Chini and D. W. Gulik, "Thermally Induced Vibrations of a
Self-Shadowed Split-Blanket Solar Array", J. Spacecraft and Rockets 32(2), 1995, pp. 302-311,
Table 1 and the Nomenclature; where the paper reuses a letter (a, b, alpha, epsilon) the field
name says what it is.
"""

from __future__ import annotations

import datetime
import math
from dataclasses import dataclass, field, fields, replace
from typing import Any, ClassVar

import numpy as np

from thermovib import validation
from thermovib.errors import InputError
from thermovib.validation import Check, Relation, Values

STEFAN_BOLTZMANN = 5.670374419e-8
"""Stefan-Boltzmann constant sigma [W/(m^2 K^4)] (CODATA 2018, exact in SI)."""

PRELOADS = ("stated", "equilibrium")
"""How the axial load P is set: as stated in the case, or P = 2 b F_x (Eq. 9a, equilibrium)."""


def _spec(symbol: str, unit: str, description: str, check: str) -> Any:
    return field(metadata={"symbol": symbol, "unit": unit, "description": description, "check": check})


# --------------------------------------------------------------------------------------------
# Laws linking fields (elementwise: floats or arrays of designs)
# --------------------------------------------------------------------------------------------


def degrees(angle: float) -> float:
    """``angle`` [rad] in degrees, as the shortest decimal that converts back to the same radians.

    Case files give angles in degrees and the model holds radians (``math.radians``); the degrees
    of ``math.degrees`` do not always come back as written (60 deg gives 59.99999999999999). The
    shortest decimal d with ``math.radians(d) == angle`` is the value written, for every angle
    read from a case file, so a saved case and every ``*_deg`` output repeat the user's numbers.

    Examples
    --------
    >>> degrees(math.radians(60.0)), math.degrees(math.radians(60.0))
    (60.0, 59.99999999999999)
    """
    exact = math.degrees(angle)
    if not math.isfinite(exact):
        return exact
    for digits in range(1, 18):
        shown = float(f"{exact:.{digits}g}")
        if math.radians(shown) == angle:
            return shown
    return exact


def euler_buckling_load(flexural_stiffness, length, order=1):
    """P_cr = n^2 pi^2 EI / L^2 [N] (Eq. 14): the truss with its tip held on the load's line of action."""
    return order**2 * math.pi**2 * flexural_stiffness / length**2


def static_tip_stiffness(length, flexural_stiffness, axial_load, blanket_pull):
    """Static lateral stiffness of the array at the spreader bar [N/m].

    Parameters
    ----------
    length, flexural_stiffness, axial_load : float or array
        L [m], EI [N m^2], P [N].
    blanket_pull : float or array
        Force of both blankets on the spreader bar, 2 b F_x [N].

    Returns
    -------
    float or numpy.ndarray
        The truss as a cantilever under the compression P (clamped base, moment-free tip,
        Eq. 11a), k_b = EI lambda^3 cos(lambda L) / (sin(lambda L) - lambda L cos(lambda L)),
        lambda^2 = P / EI (3 EI / L^3 at P = 0), plus the blankets as a string, 2 b F_x / L.

    Notes
    -----
    The array is statically stable only while this is positive and P is below the Euler load of
    Eq. (14). With P = 2 b F_x, as Eq. (9a) requires in equilibrium, it vanishes exactly at the
    Euler load; with P > 2 b F_x it vanishes sooner, down to the cantilever's pi^2 EI / (4 L^2).
    """
    argument = length * np.sqrt(axial_load / flexural_stiffness)  # lambda L
    small = argument < 1e-3  # x^3 cos x / (3 (sin x - x cos x)) = 1 - x^2/10 + ...
    safe = np.where(small, 1.0, argument)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        cosine = np.cos(safe)
        beam = np.where(
            small,
            3.0 * flexural_stiffness / length**3 * (1.0 - argument**2 / 10.0),
            flexural_stiffness * safe**3 / length**3 * cosine / (np.sin(safe) - safe * cosine),
        )
        return beam + blanket_pull / length


BUCKLING_ITERATIONS = 200
"""Bisection steps of :func:`array_buckling_load` (it stops at full precision, about 55)."""


def array_buckling_load(
    length: Any, flexural_stiffness: Any, blanket_pull: Any, *, equilibrium: bool = False
) -> np.ndarray:
    """The axial load P_cr [N] at which the array buckles, elementwise.

    Parameters
    ----------
    length, flexural_stiffness : array_like
        L [m], EI [N m^2].
    blanket_pull : array_like
        2 b F_x [N], the blankets' force on the spreader bar.
    equilibrium : bool, optional
        The preload rule ``"equilibrium"``: load and pull grow together (P = 2 b F_x), and P_cr is
        the Euler load of Eq. (14). By default (``"stated"``) P grows at the given pull.

    Returns
    -------
    numpy.ndarray
        The Euler load pi^2 EI / L^2 of Eq. (14) in equilibrium or where the pull is at least that
        load; otherwise the load at which the static tip stiffness of :func:`static_tip_stiffness`
        vanishes (found by bisection on (0, pi^2 EI / L^2) to full precision).

    Notes
    -----
    At P = pi^2 EI / L^2 the tip stiffness is (2 b F_x - P) / L, so for a pull below the Euler load
    it changes sign inside (0, P_Euler); in equilibrium (P = 2 b F_x) the two loads coincide,
    which is why :class:`thermovib.config.SolarArray` checks both relations.
    """
    length, stiffness, pull = np.broadcast_arrays(
        *(np.asarray(value, dtype=float) for value in (length, flexural_stiffness, blanket_pull))
    )
    euler = euler_buckling_load(stiffness, length)
    if equilibrium:
        return euler
    low, high = np.zeros_like(euler), np.array(euler, copy=True)
    active = pull < euler
    for _ in range(BUCKLING_ITERATIONS):
        if not active.any():
            break
        middle = 0.5 * (low + high)
        positive = static_tip_stiffness(length, stiffness, middle, pull) > 0
        low = np.where(active & positive, middle, low)
        high = np.where(active & ~positive, middle, high)
        active &= (high - low) > 4e-16 * high
    return np.where(pull < euler, 0.5 * (low + high), euler)


def _pull(values: Values):
    return 2.0 * values["blanket.width"] * values["blanket.tension_x"]


MAX_WAVE_SPEED = 1e12
"""Largest longitudinal wave speed sqrt(F_x / sigma_sb) of a blanket [m/s]: beyond, the blanket's mode
equations overflow double precision. A blanket whose tensions and mass go to zero together (the
limit of a massless blanket) keeps a finite speed and is allowed."""


def _euler(values: Values):
    return euler_buckling_load(values["truss.flexural_stiffness"], values["truss.length"])


def _tip_stiffness(values: Values):
    return static_tip_stiffness(
        values["truss.length"], values["truss.flexural_stiffness"], values["truss.axial_load"], _pull(values)
    )


def _at(value, index):
    return value if index is None else value[index]


RELATIONS: dict[str, Relation] = {
    "longeron_spacing": Relation(
        "truss.longeron_spacing",
        ("truss.longeron_spacing", "truss.longeron_width"),
        lambda v: np.logical_not(v["truss.longeron_spacing"] > v["truss.longeron_width"]),
        lambda v, i: (
            f"truss.longeron_spacing = {_at(v['truss.longeron_spacing'], i):.6g} m: must be > "
            f"truss.longeron_width = {_at(v['truss.longeron_width'], i):.6g} m (longerons may not overlap)"
        ),
    ),
    "euler_load": Relation(
        "truss.axial_load",
        ("truss.axial_load", "truss.flexural_stiffness", "truss.length"),
        lambda v: np.logical_not(v["truss.axial_load"] < _euler(v)),
        lambda v, i: (
            f"truss.axial_load = {_at(v['truss.axial_load'], i):.6g} N: must be below the Euler buckling "
            f"load {_at(_euler(v), i):.6g} N of Eq. (14) (a buckled truss has no modes)"
        ),
    ),
    "wave_speed": Relation(
        "blanket.mass_per_area",
        ("blanket.mass_per_area", "blanket.tension_x"),
        lambda v: np.logical_not(v["blanket.tension_x"] / v["blanket.mass_per_area"] <= MAX_WAVE_SPEED**2),
        lambda v, i: (
            f"blanket.mass_per_area = {_at(v['blanket.mass_per_area'], i):.6g} kg/m^2: too light for its tensions "
            f"(wave speed sqrt(F_x / sigma_sb) above {MAX_WAVE_SPEED:g} m/s, where the mode equations overflow)"
        ),
    ),
    "sun_radius": Relation(
        "sun.radius",
        ("sun.radius", "sun.distance"),
        lambda v: np.logical_not(v["sun.radius"] < v["sun.distance"]),
        lambda v, i: (
            f"sun.radius = {_at(v['sun.radius'], i):.6g} m: must be < sun.distance = {_at(v['sun.distance'], i):.6g} m"
        ),
    ),
    "static_stability": Relation(
        "truss.axial_load",
        ("truss.axial_load", "truss.flexural_stiffness", "truss.length", "blanket.width", "blanket.tension_x"),
        lambda v: np.logical_not(_tip_stiffness(v) > 0),
        lambda v, i: (
            f"truss.axial_load = {_at(v['truss.axial_load'], i):.6g} N: the truss buckles statically "
            f"against the blankets' pull 2 b F_x = {_at(_pull(v), i):.6g} N (static tip stiffness "
            f"{_at(_tip_stiffness(v), i):.4g} N/m, must be > 0); in equilibrium P = 2 b F_x (Eq. 9a)"
        ),
    ),
}
"""Laws linking the fields of a case, by name; see :data:`SECTION_RELATIONS` for where each is checked."""

SECTION_RELATIONS: dict[str, tuple[str, ...]] = {
    "truss": ("longeron_spacing", "euler_load"),
    "longeron": (),
    "blanket": ("wave_speed",),
    "spreader_bar": (),
    "sun": ("sun_radius",),
    "array": ("static_stability",),
}
"""The relations each section checks after its own fields ("array": those spanning sections)."""


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------


class _Validated:
    """Mixin: checks every field against its metadata, then the section's relations."""

    _section: ClassVar[str] = ""

    def __post_init__(self) -> None:
        values: dict[str, float] = {}
        for spec in fields(self):  # type: ignore[arg-type]
            name = f"{self._section}.{spec.name}"
            values[name] = validation.number(getattr(self, spec.name), name)
            object.__setattr__(self, spec.name, values[name])
        checks = validation.field_checks(section_fields(type(self)))
        checks += [Check(RELATIONS[name].field, relation=RELATIONS[name]) for name in SECTION_RELATIONS[self._section]]
        validation.first_violation(checks, values)


def section_fields(kind: type) -> dict[str, dict[str, str]]:
    """Dotted field name -> metadata (symbol, unit, description, check) of a section class."""
    return {f"{kind._section}.{spec.name}": dict(spec.metadata) for spec in fields(kind)}  # type: ignore[attr-defined]


@dataclass(frozen=True)
class Truss(_Validated):
    """Central truss modelled as an equivalent Bernoulli-Euler beam and torsion rod (Eqs. 5, 7)."""

    _section: ClassVar[str] = "truss"
    length: float = _spec("L", "m", "solar-array (truss) length", "positive_dimension")
    axial_load: float = _spec("P", "N", "central-truss axial compressive force", "nonnegative_quantity")
    mass_per_length: float = _spec("m_x", "kg/m", "beam mass per unit length", "positive_quantity")
    torsional_inertia_per_length: float = _spec(
        "I_x", "kg m", "equivalent beam mass polar moment of inertia per unit length", "positive_quantity"
    )
    flexural_stiffness: float = _spec("EI", "N m^2", "equivalent beam flexural stiffness", "positive_quantity")
    torsional_stiffness: float = _spec("GJ", "N m^2", "equivalent beam torsional stiffness", "positive_quantity")
    longeron_width: float = _spec("d", "m", "longeron (shadower) cross-sectional width", "positive_dimension")
    longeron_spacing: float = _spec("D", "m", "shadower-shadowed longeron separation", "positive_dimension")
    cant_angle: float = _spec("gamma", "rad", "truss cant angle", "angle")

    @property
    def euler_buckling_load(self) -> float:
        """First Euler buckling load P_cr = pi^2 EI / L^2 [N] (Eq. 14, n = 1)."""
        return float(euler_buckling_load(self.flexural_stiffness, self.length))

    def buckling_load(self, order: int) -> float:
        """Euler buckling load of order n, P_cr = n^2 pi^2 EI / L^2 [N] (Eq. 14)."""
        order = validation.integer(order, "buckling order", 1)
        return float(euler_buckling_load(self.flexural_stiffness, self.length, order))

    @property
    def longeron_area(self) -> float:
        """Total longeron cross-sectional area A = 4 d^2 [m^2] (Nomenclature)."""
        return 4.0 * self.longeron_width**2

    @property
    def section_second_moment(self) -> float:
        """Principal second moment of the four longerons I = A D^2 / 4 [m^4] (text after Eq. 36d)."""
        return self.longeron_area * self.longeron_spacing**2 / 4.0

    @property
    def longeron_modulus(self) -> float:
        """Longeron Young's modulus E = EI / I [Pa] (Eq. 28; Table 1 gives EI, not E)."""
        return self.flexural_stiffness / self.section_second_moment


@dataclass(frozen=True)
class LongeronThermal(_Validated):
    """Longeron material and surface properties (Eqs. 24, 26, 27)."""

    _section: ClassVar[str] = "longeron"
    density: float = _spec("rho", "kg/m^3", "longeron density", "positive_dimension")
    specific_heat: float = _spec("c", "J/(kg K)", "longeron specific heat", "positive_dimension")
    absorptivity: float = _spec("alpha", "", "longeron solar absorptivity", "fraction")
    emissivity: float = _spec("epsilon", "", "longeron infrared emissivity", "fraction")
    thermal_expansion: float = _spec("alpha_T", "1/K", "longeron coefficient of thermal expansion", "positive_quantity")


@dataclass(frozen=True)
class Blanket(_Validated):
    """One of the two identical pretensioned solar blankets, modelled as a membrane (Eq. 8)."""

    _section: ClassVar[str] = "blanket"
    separation: float = _spec("a", "m", "central truss to solar-blanket separation", "nonnegative_quantity")
    width: float = _spec("b", "m", "solar-blanket width", "positive_dimension")
    tension_x: float = _spec("F_x", "N/m", "longitudinal membrane tension", "positive_quantity")
    tension_y: float = _spec("F_y", "N/m", "transverse membrane tension", "positive_quantity")
    mass_per_area: float = _spec("sigma_sb", "kg/m^2", "solar-blanket mass per unit area", "positive_quantity")

    @property
    def total_tension(self) -> float:
        """Force of both blankets on the spreader bar, 2 b F_x [N] (equals P in equilibrium, Eq. 9a)."""
        return 2.0 * self.width * self.tension_x

    @property
    def span_cubes(self) -> float:
        """(b + a)^3 - a^3 [m^3]: the moment of the blanket pair's strip about the truss axis (Eqs. 18, 22b)."""
        return (self.width + self.separation) ** 3 - self.separation**3

    @property
    def torsional_tension(self) -> float:
        """Rotational string stiffness of the pair, F_I = (2/3) F_x [(b+a)^3 - a^3] [N m] (Eq. 18)."""
        return 2.0 / 3.0 * self.tension_x * self.span_cubes

    @property
    def rotary_inertia_per_length(self) -> float:
        """Mass moment of inertia of the pair per length, I_sb = (2/3)[(b+a)^3 - a^3] sigma_sb [kg m] (Eq. 22b)."""
        return 2.0 / 3.0 * self.mass_per_area * self.span_cubes

    @property
    def wave_slowness(self) -> float:
        """sqrt(sigma_sb / F_x) [s/m]: blanket string wavenumber per unit circular frequency (Eq. 15b)."""
        return math.sqrt(self.mass_per_area / self.tension_x)


@dataclass(frozen=True)
class SpreaderBar(_Validated):
    """Rigid end spreader bar (Eqs. 9a, 10a)."""

    _section: ClassVar[str] = "spreader_bar"
    mass: float = _spec("M_s", "kg", "spreader-bar mass", "positive_quantity")
    inertia: float = _spec("I_s", "kg m^2", "spreader-bar mass moment of inertia about x", "positive_quantity")


@dataclass(frozen=True)
class Sun(_Validated):
    """Solar source: flux at the array and the solar disk seen from it (Eqs. 2-4, 24)."""

    _section: ClassVar[str] = "sun"
    flux: float = _spec("q_s", "W/m^2", "solar heat flux", "positive_quantity")
    radius: float = _spec("R_s", "m", "radius of the sun", "positive_dimension")
    distance: float = _spec("S", "m", "distance to the sun", "positive_dimension")

    @property
    def half_angle(self) -> float:
        """Angular radius of the solar disk, asin(R_s / S) [rad] (Eq. 3c)."""
        return math.asin(self.radius / self.distance)


SECTIONS: dict[str, type] = {
    "truss": Truss,
    "longeron": LongeronThermal,
    "blanket": Blanket,
    "spreader_bar": SpreaderBar,
    "sun": Sun,
}
"""Case sections in file order, and the dataclass each holds."""


def case_fields() -> dict[str, dict[str, str]]:
    """Metadata of every case field by dotted name, in case-file order."""
    out: dict[str, dict[str, str]] = {}
    for kind in SECTIONS.values():
        out.update(section_fields(kind))
    return out


def case_checks(derived: tuple[str, ...] = ()) -> list[Check]:
    """Every check of a case in the order a :class:`SolarArray` makes them.

    Section by section, each section's fields then its relations; fields in ``derived`` (set from
    others, e.g. ``truss.axial_load`` = 2 b F_x) and the relations reading them come last, so a
    design's reason names the input that was given.
    """
    first: list[Check] = []
    last: list[Check] = []
    metadata = case_fields()
    for section in [*SECTIONS, "array"]:
        for name, meta in metadata.items():
            if name.split(".")[0] == section:
                (last if name in derived else first).append(Check(name, meta["check"], meta["unit"]))
        for relation_name in SECTION_RELATIONS[section]:
            relation = RELATIONS[relation_name]
            check = Check(relation.field, relation=relation)
            (last if set(relation.inputs) & set(derived) else first).append(check)
    return first + last


def longeron_heat_capacity(density: Any, specific_heat: Any, width: Any) -> Any:
    """rho c d [J/(m^2 K)]: heat capacity per unit area of a longeron's sunlit face (Eqs. 24, 26, 36a).

    Elementwise on arrays, so one array and a batch of designs use the same expression.
    """
    return density * specific_heat * width


@dataclass(frozen=True)
class SolarArray:
    """A split-blanket solar array: the full input of every analysis.

    Attributes
    ----------
    truss, longeron, blanket, spreader_bar, sun
        The sections.
    name, description, provenance : str
        Where the case came from.
    preload : {"stated", "equilibrium"}
        ``"equilibrium"`` sets P = 2 b F_x (the spreader bar's force balance, Eq. 9a) whenever the
        array is built or varied; ``"stated"`` keeps ``truss.axial_load`` as given.
    """

    truss: Truss
    longeron: LongeronThermal
    blanket: Blanket
    spreader_bar: SpreaderBar
    sun: Sun
    name: str = "custom"
    description: str = ""
    provenance: str = ""
    preload: str = "stated"
    environment: Environment | None = None

    def __post_init__(self) -> None:
        for section, kind in SECTIONS.items():
            if not isinstance(getattr(self, section), kind):
                raise InputError(
                    f"{section}: must be a {kind.__name__}, got {type(getattr(self, section)).__name__}", field=section
                )
        if self.preload not in PRELOADS:
            raise InputError(f"preload = {self.preload!r}: must be one of {', '.join(PRELOADS)}", field="preload")
        if self.preload == "equilibrium" and self.truss.axial_load != self.blanket.total_tension:
            object.__setattr__(self, "truss", replace(self.truss, axial_load=self.blanket.total_tension))
        relation = RELATIONS["static_stability"]
        validation.first_violation([Check(relation.field, relation=relation)], self.values())

    @property
    def static_tip_stiffness(self) -> float:
        """Static lateral stiffness of the array at the spreader bar [N/m] (see :func:`static_tip_stiffness`)."""
        truss = self.truss
        return float(
            static_tip_stiffness(truss.length, truss.flexural_stiffness, truss.axial_load, self.blanket.total_tension)
        )

    @property
    def buckling_load(self) -> float:
        """The axial load P_cr [N] at which the array buckles under its preload rule.

        With ``preload = "equilibrium"`` load and pull grow together (P = 2 b F_x) and P_cr is the
        Euler load of Eq. (14); with ``"stated"`` P grows at the case's pull and P_cr is
        :func:`array_buckling_load`, below the Euler load wherever the pull is.
        """
        truss, equilibrium = self.truss, self.preload == "equilibrium"
        pull = self.blanket.total_tension
        return float(array_buckling_load(truss.length, truss.flexural_stiffness, pull, equilibrium=equilibrium))

    @property
    def longeron_heat_capacity(self) -> float:
        """rho c d [J/(m^2 K)]: a longeron's heat capacity per unit area of its sunlit face (Eqs. 24, 26, 36a)."""
        return longeron_heat_capacity(self.longeron.density, self.longeron.specific_heat, self.truss.longeron_width)

    def values(self) -> dict[str, float]:
        """Every case field by dotted name [SI units, angles in radians]."""
        out: dict[str, float] = {}
        for section in SECTIONS:
            obj = getattr(self, section)
            for spec in fields(obj):
                out[f"{section}.{spec.name}"] = getattr(obj, spec.name)
        return out

    def replace(self, **changes: Any) -> SolarArray:
        """A copy with fields changed; ``"truss.length": 40.0`` style keys reach into sections.

        With ``preload = "equilibrium"`` the axial load follows the blankets (P = 2 b F_x);
        setting ``truss.axial_load`` explicitly then switches the copy to ``"stated"``.
        """
        top: dict[str, Any] = {}
        nested: dict[str, dict[str, Any]] = {}
        for key, value in changes.items():
            if "." in key:
                section, name = key.split(".", 1)
                nested.setdefault(section, {})[name] = value
            else:
                top[key] = value
        if "axial_load" in nested.get("truss", {}) and "preload" not in top:
            top["preload"] = "stated"
        for section in nested:
            if section not in SECTIONS:
                raise InputError(f"{section}: unknown section; allowed: {', '.join(SECTIONS)}", field=section)
        for section in (name for name in SECTIONS if name in nested):  # the order a case is checked in
            values = nested[section]
            current = getattr(self, section)
            allowed = {f.name for f in fields(current)}
            for name in values:
                if name not in allowed:
                    raise InputError(
                        f"{section}.{name}: unknown field; allowed: {', '.join(sorted(allowed))}",
                        field=f"{section}.{name}",
                    )
            top[section] = replace(current, **values)
        return replace(self, **top)

    def to_dict(self) -> dict[str, Any]:
        """The case as nested plain data: SI units, angles in degrees under ``<name>_deg`` keys."""
        out: dict[str, Any] = {
            "name": self.name,
            "description": self.description,
            "provenance": self.provenance,
            "preload": self.preload,
        }
        for section in SECTIONS:
            obj = getattr(self, section)
            out[section] = {}
            for spec in fields(obj):
                value = getattr(obj, spec.name)
                if spec.metadata["unit"] == "rad":
                    out[section][f"{spec.name}_deg"] = degrees(value)
                else:
                    out[section][spec.name] = value
        if self.environment is not None:
            out["environment"] = self.environment.to_dict()
        return out

    def same_structure(self, other: SolarArray) -> bool:
        """Whether ``other`` has the same truss (but for the cant angle), blanket and spreader bar."""
        return (
            replace(self.truss, cant_angle=0.0) == replace(other.truss, cant_angle=0.0)
            and self.blanket == other.blanket
            and self.spreader_bar == other.spreader_bar
        )


def field_table(array: SolarArray) -> list[dict[str, Any]]:
    """Rows (section, name, symbol, value, unit, description) describing every input of ``array``."""
    rows = []
    for section in SECTIONS:
        obj = getattr(array, section)
        for spec in fields(obj):
            rows.append(
                {
                    "section": section,
                    "name": spec.name,
                    "symbol": spec.metadata["symbol"],
                    "value": getattr(obj, spec.name),
                    "unit": spec.metadata["unit"],
                    "description": spec.metadata["description"],
                }
            )
    return rows


# --------------------------------------------------------------------------------------------
# The orbital environment of a case (optional [environment] table; beyond the paper)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class EnvironmentSet:
    """One named set of orbital heating parameters and where its numbers come from.

    Attributes
    ----------
    name : str
        ``nominal``, ``hot``, ``cold`` or any other name.
    albedo : float
        Earth albedo A [-], in [0, 1].
    earth_infrared_flux : float
        Earth outgoing longwave radiation q_IR [W/m^2], >= 0.
    solar_flux : float or None
        Solar flux q_s [W/m^2], > 0; None: the case's ``sun.flux``.
    source : str
        The reference of the numbers.
    """

    name: str
    albedo: float
    earth_infrared_flux: float
    solar_flux: float | None = None
    source: str = ""

    def __post_init__(self) -> None:
        prefix = f"environment.sets.{self.name}"
        object.__setattr__(self, "albedo", validation.checked(self.albedo, f"{prefix}.albedo", "shadow_factor"))
        object.__setattr__(
            self,
            "earth_infrared_flux",
            validation.checked(self.earth_infrared_flux, f"{prefix}.earth_infrared_flux", "nonnegative", "W/m^2"),
        )
        if self.solar_flux is not None:
            object.__setattr__(
                self, "solar_flux", validation.checked(self.solar_flux, f"{prefix}.solar_flux", "positive", "W/m^2")
            )

    def to_dict(self) -> dict[str, Any]:
        """Plain data (SI units)."""
        return {
            "albedo": self.albedo,
            "earth_infrared_flux_w_m2": self.earth_infrared_flux,
            "solar_flux_w_m2": self.solar_flux,
            "source": self.source,
        }


ORBIT_KEYS = ("altitude", "beta_angle_deg", "inclination_deg", "ascending_node_deg", "date", "tle", "source")
"""Keys of a case's ``[environment.orbit]`` table (SI units, angles in degrees)."""


@dataclass(frozen=True)
class OrbitStatement:
    """How a case states its orbit: altitude and beta angle, classical elements and a date, or a TLE.

    Attributes
    ----------
    altitude : float or None
        Circular altitude h [m] (not with ``tle``, which gives it).
    beta_angle : float or None
        beta [rad], the direct input.
    inclination, ascending_node : float or None
        i and Omega [rad]; with ``date`` they give beta.
    date : str or None
        ISO 8601 date (UTC) of the sun's position (default for a TLE: its epoch).
    tle : tuple of two str, or None
        A two-line element set, propagated with SGP4.
    source : str
        Where the elements come from.
    """

    altitude: float | None = None
    beta_angle: float | None = None
    inclination: float | None = None
    ascending_node: float | None = None
    date: str | None = None
    tle: tuple[str, str] | None = None
    source: str = ""

    def __post_init__(self) -> None:
        given = [name for name in ("beta_angle", "inclination", "tle") if getattr(self, name) is not None]
        if len(given) > 1:
            raise InputError(
                f"environment.orbit: give one of beta_angle_deg, inclination_deg (with ascending_node_deg and date) "
                f"or tle, not {' and '.join(given)}",
                field="environment.orbit",
            )
        if (self.inclination is None) != (self.ascending_node is None) or (
            self.inclination is not None and self.date is None
        ):
            raise InputError(
                "environment.orbit: inclination_deg needs ascending_node_deg and date", field="environment.orbit"
            )
        if self.tle is not None and self.altitude is not None:
            raise InputError("environment.orbit: a tle gives the altitude; remove altitude", field="environment.orbit")

    def to_dict(self) -> dict[str, Any]:
        """Plain data (SI units, angles in degrees)."""

        def in_degrees(value: float | None) -> float | None:
            return None if value is None else degrees(value)

        return {
            "altitude_m": self.altitude,
            "beta_angle_deg": in_degrees(self.beta_angle),
            "inclination_deg": in_degrees(self.inclination),
            "ascending_node_deg": in_degrees(self.ascending_node),
            "date": self.date,
            "tle": None if self.tle is None else list(self.tle),
            "source": self.source,
        }


@dataclass(frozen=True)
class Environment:
    """A case's orbital environment: the orbit, the named heating sets and the one analyses use.

    Attributes
    ----------
    selected : str
        Name of the set the analyses use (default ``nominal``).
    sets : tuple of EnvironmentSet
        Sets given in the case; they replace the built-in sets of the same name
        (:mod:`thermovib.environment.environments`).
    orbit : OrbitStatement
    """

    selected: str = "nominal"
    sets: tuple[EnvironmentSet, ...] = ()
    orbit: OrbitStatement = field(default_factory=OrbitStatement)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (SI units, angles in degrees)."""
        return {
            "set": self.selected,
            "sets": {item.name: item.to_dict() for item in self.sets},
            "orbit": self.orbit.to_dict(),
        }

    @classmethod
    def from_mapping(cls, raw: Any, source: str) -> Environment:
        """The ``[environment]`` table of a case file (see :data:`ORBIT_KEYS`), refusing anything malformed."""
        if not isinstance(raw, dict):
            raise InputError(f"{source}: environment: must be a table")
        for key in raw:
            if key not in ("set", "sets", "orbit"):
                raise InputError(f"{source}: environment.{key}: unknown key; allowed: orbit, set, sets")
        selected = raw.get("set", "nominal")
        if not isinstance(selected, str):
            raise InputError(f"{source}: environment.set = {selected!r}: must be a string")
        sets = []
        for name, values in raw.get("sets", {}).items():
            if not isinstance(values, dict):
                raise InputError(f"{source}: environment.sets.{name}: must be a table")
            allowed = ("albedo", "earth_infrared_flux", "solar_flux", "source")
            for key in values:
                if key not in allowed:
                    raise InputError(
                        f"{source}: environment.sets.{name}.{key}: unknown key; allowed: {', '.join(allowed)}"
                    )
            for key in ("albedo", "earth_infrared_flux"):
                if key not in values:
                    raise InputError(f"{source}: environment.sets.{name}.{key}: missing key")
            try:
                sets.append(EnvironmentSet(name=name, **values))
            except InputError as error:
                raise InputError(f"{source}: {error}") from None
        orbit = raw.get("orbit", {})
        if not isinstance(orbit, dict):
            raise InputError(f"{source}: environment.orbit: must be a table")
        for key in orbit:
            if key not in ORBIT_KEYS:
                raise InputError(f"{source}: environment.orbit.{key}: unknown key; allowed: {', '.join(ORBIT_KEYS)}")
        stated: dict[str, Any] = {}
        for key, value in orbit.items():
            if key == "date" and isinstance(value, (datetime.date, datetime.datetime)):
                stated[key] = value.isoformat()  # a TOML date or date-time (a local one is UTC)
            elif key in ("date", "source"):
                if not isinstance(value, str):
                    example = ', e.g. 2026-03-20 or "2026-03-20T03:06:00Z"' if key == "date" else ""
                    raise InputError(
                        f"{source}: environment.orbit.{key} = "
                        f"{value.isoformat() if isinstance(value, datetime.time) else validation.shown(value)}: must be "
                        f"{'a date or date-time' if key == 'date' else 'a string'}{example}"
                    )
                stated[key] = value
            elif key == "tle":
                if not (isinstance(value, list) and len(value) == 2 and all(isinstance(v, str) for v in value)):
                    raise InputError(f"{source}: environment.orbit.tle: must be a list of the two TLE lines")
                stated[key] = (value[0], value[1])
            else:
                number = validation.number(value, f"environment.orbit.{key}")
                stated[key.removesuffix("_deg")] = math.radians(number) if key.endswith("_deg") else number
        try:
            return cls(selected=selected, sets=tuple(sets), orbit=OrbitStatement(**stated))
        except InputError as error:
            raise InputError(f"{source}: {error}") from None

    def to_toml(self) -> str:
        """The ``[environment]`` tables of a case file that :meth:`from_mapping` reads back to an equal value."""

        def text(value: str) -> str:
            return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'

        lines = ["", "[environment]", f"set = {text(self.selected)}"]
        orbit = self.orbit
        lines.append("")
        lines.append("[environment.orbit]")
        for key in ORBIT_KEYS:
            name = key.removesuffix("_deg")
            value = getattr(orbit, name)
            if value is None or (key == "source" and not value):
                continue
            if key == "tle":
                lines.append(f"tle = [{text(value[0])}, {text(value[1])}]")
            elif isinstance(value, str):
                lines.append(f"{key} = {text(value)}")
            else:
                lines.append(f"{key} = {degrees(value) if key.endswith('_deg') else value!r}")
        for item in self.sets:
            lines += ["", f"[environment.sets.{item.name}]", f"albedo = {item.albedo!r}"]
            lines.append(f"earth_infrared_flux = {item.earth_infrared_flux!r}")
            if item.solar_flux is not None:
                lines.append(f"solar_flux = {item.solar_flux!r}")
            lines.append(f"source = {text(item.source)}")
        return "\n".join(lines) + "\n"
