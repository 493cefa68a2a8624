"""The solar-array model: frozen dataclasses in SI units.

Every field carries metadata (paper symbol, unit, description, allowed range) used for
validation, case files, and the report's input table. Angles are stored in radians; case files
give them in degrees (keys ending ``_deg``). Derived quantities are properties.

Symbols follow Johnston & Thornton, Table 1 and the Nomenclature; where the paper reuses a
letter (a, b, alpha, epsilon) the field name says what it is.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

from thermovib import checks
from thermovib.errors import InputError

STEFAN_BOLTZMANN = 5.670374419e-8
"""Stefan-Boltzmann constant sigma [W/(m^2 K^4)] (CODATA 2018, exact in SI)."""

# Each predicate works on a float and elementwise on an array (sweep.batch uses them on arrays).
_CHECKS = {
    "positive": (lambda v: v > 0, "must be > 0"),
    "nonnegative": (lambda v: v >= 0, "must be >= 0"),
    "fraction": (lambda v: (v > 0) & (v <= 1), "must be in (0, 1]"),
    "angle": (lambda v: abs(v) < math.pi / 2, "must be in (-90, 90) deg"),
}


def _spec(symbol: str, unit: str, description: str, check: str) -> Any:
    return field(metadata={"symbol": symbol, "unit": unit, "description": description, "check": check})


def _format_value(value: float, unit: str) -> str:
    if unit == "rad":
        return f"{math.degrees(value):.6g} deg"
    return f"{value:.6g} {unit}".rstrip()


class _Validated:
    """Mixin: checks every field against its metadata on construction."""

    _section = ""

    def __post_init__(self) -> None:
        for spec in fields(self):  # type: ignore[arg-type]
            if "check" not in spec.metadata:
                continue
            value = getattr(self, spec.name)
            where = f"{self._section}.{spec.name}"
            checks.number(value, where)
            check, allowed = _CHECKS[spec.metadata["check"]]
            if not check(value):
                raise InputError(f"{where} = {_format_value(value, spec.metadata['unit'])}: {allowed}")
            object.__setattr__(self, spec.name, float(value))
        self._check_relations()

    def _check_relations(self) -> None:
        pass


@dataclass(frozen=True)
class Truss(_Validated):
    """Central truss modelled as an equivalent Bernoulli-Euler beam and torsion rod (Eqs. 5, 7)."""

    _section = "truss"
    length: float = _spec("L", "m", "solar-array (truss) length", "positive")
    axial_load: float = _spec("P", "N", "central-truss axial compressive force", "nonnegative")
    mass_per_length: float = _spec("m_x", "kg/m", "beam mass per unit length", "positive")
    torsional_inertia_per_length: float = _spec(
        "I_x", "kg m", "equivalent beam mass polar moment of inertia per unit length", "positive"
    )
    flexural_stiffness: float = _spec("EI", "N m^2", "equivalent beam flexural stiffness", "positive")
    torsional_stiffness: float = _spec("GJ", "N m^2", "equivalent beam torsional stiffness", "positive")
    longeron_width: float = _spec("d", "m", "longeron (shadower) cross-sectional width", "positive")
    longeron_spacing: float = _spec("D", "m", "shadower-shadowed longeron separation", "positive")
    cant_angle: float = _spec("gamma", "rad", "truss cant angle", "angle")

    def _check_relations(self) -> None:
        if self.longeron_spacing <= self.longeron_width:
            raise InputError(
                f"truss.longeron_spacing = {self.longeron_spacing:.6g} m: must be > "
                f"truss.longeron_width = {self.longeron_width:.6g} m (longerons may not overlap)"
            )
        if self.axial_load >= self.euler_buckling_load:
            raise InputError(
                f"truss.axial_load = {self.axial_load:.6g} N: must be below the Euler buckling load "
                f"{self.euler_buckling_load:.6g} N of Eq. (14) (a buckled truss has no modes)"
            )

    @property
    def euler_buckling_load(self) -> float:
        """First Euler buckling load P_cr = pi^2 EI / L^2 [N] (Eq. 14, n = 1)."""
        return math.pi**2 * self.flexural_stiffness / self.length**2

    def buckling_load(self, order: int) -> float:
        """Euler buckling load of order n, P_cr = n^2 pi^2 EI / L^2 [N] (Eq. 14)."""
        if order < 1:
            raise InputError(f"buckling order = {order}: must be >= 1")
        return order**2 * self.euler_buckling_load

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
        """Longeron Young's modulus E = EI / I [Pa] (not in Table 1; see NOTES.md on Eq. 28)."""
        return self.flexural_stiffness / self.section_second_moment


@dataclass(frozen=True)
class LongeronThermal(_Validated):
    """Longeron material and surface properties (Eqs. 24, 26, 27)."""

    _section = "longeron"
    density: float = _spec("rho", "kg/m^3", "longeron density", "positive")
    specific_heat: float = _spec("c", "J/(kg K)", "longeron specific heat", "positive")
    absorptivity: float = _spec("alpha", "", "longeron solar absorptivity", "fraction")
    emissivity: float = _spec("epsilon", "", "longeron infrared emissivity", "fraction")
    thermal_expansion: float = _spec("alpha_T", "1/K", "longeron coefficient of thermal expansion", "positive")


@dataclass(frozen=True)
class Blanket(_Validated):
    """One of the two identical pretensioned solar blankets, modelled as a membrane (Eq. 8)."""

    _section = "blanket"
    separation: float = _spec("a", "m", "central truss to solar-blanket separation", "nonnegative")
    width: float = _spec("b", "m", "solar-blanket width", "positive")
    tension_x: float = _spec("F_x", "N/m", "longitudinal membrane tension", "positive")
    tension_y: float = _spec("F_y", "N/m", "transverse membrane tension", "positive")
    mass_per_area: float = _spec("sigma_sb", "kg/m^2", "solar-blanket mass per unit area", "positive")

    @property
    def total_tension(self) -> float:
        """Force of both blankets on the spreader bar, 2 b F_x [N] (equals P in equilibrium)."""
        return 2.0 * self.width * self.tension_x

    @property
    def torsional_tension(self) -> float:
        """Rotational string stiffness of the pair, (2/3) F_x [(b+a)^3 - a^3] [N m] (Eq. 18)."""
        return 2.0 / 3.0 * self.tension_x * ((self.width + self.separation) ** 3 - self.separation**3)

    @property
    def rotary_inertia_per_length(self) -> float:
        """Mass moment of inertia of the pair per length, I_sb = (2/3)[(b+a)^3 - a^3] sigma_sb [kg m] (Eq. 22b)."""
        return 2.0 / 3.0 * self.mass_per_area * ((self.width + self.separation) ** 3 - self.separation**3)

    @property
    def wave_slowness(self) -> float:
        """sqrt(sigma_sb / F_x) [s/m]: blanket string wavenumber per unit circular frequency (Eq. 15b)."""
        return math.sqrt(self.mass_per_area / self.tension_x)


@dataclass(frozen=True)
class SpreaderBar(_Validated):
    """Rigid end spreader bar (Eqs. 9a, 10a)."""

    _section = "spreader_bar"
    mass: float = _spec("M_s", "kg", "spreader-bar mass", "positive")
    inertia: float = _spec("I_s", "kg m^2", "spreader-bar mass moment of inertia about x", "positive")


@dataclass(frozen=True)
class Sun(_Validated):
    """Solar source: flux at the array and the solar disk seen from it (Eqs. 2-4, 24)."""

    _section = "sun"
    flux: float = _spec("q_s", "W/m^2", "solar heat flux", "positive")
    radius: float = _spec("R_s", "m", "radius of the sun", "positive")
    distance: float = _spec("S", "m", "distance to the sun", "positive")

    def _check_relations(self) -> None:
        if self.radius >= self.distance:
            raise InputError(
                f"sun.radius = {self.radius:.6g} m: must be < sun.distance = {self.distance:.6g} m"
            )

    @property
    def half_angle(self) -> float:
        """Angular radius of the solar disk, asin(R_s / S) [rad] (Eq. 3c)."""
        return math.asin(self.radius / self.distance)


@dataclass(frozen=True)
class SolarArray:
    """A split-blanket solar array: the full input of every analysis."""

    truss: Truss
    longeron: LongeronThermal
    blanket: Blanket
    spreader_bar: SpreaderBar
    sun: Sun
    name: str = "custom"
    description: str = ""
    provenance: str = ""

    def __post_init__(self) -> None:
        for section, kind in (
            ("truss", Truss),
            ("longeron", LongeronThermal),
            ("blanket", Blanket),
            ("spreader_bar", SpreaderBar),
            ("sun", Sun),
        ):
            if not isinstance(getattr(self, section), kind):
                raise InputError(f"{section}: must be a {kind.__name__}, got {type(getattr(self, section)).__name__}")
        stiffness = self.static_tip_stiffness
        if not stiffness > 0:
            raise InputError(
                f"truss.axial_load = {self.truss.axial_load:.6g} N: the truss buckles statically against the "
                f"blankets' pull 2 b F_x = {self.blanket.total_tension:.6g} N (static tip stiffness "
                f"{stiffness:.4g} N/m, must be > 0); in equilibrium P = 2 b F_x (Eq. 9a)"
            )

    @property
    def static_tip_stiffness(self) -> float:
        """Static lateral stiffness of the array at the spreader bar [N/m].

        The truss as a cantilever under the compression P (clamped base, moment-free tip,
        Eq. 11a), k_b = EI lambda^3 cos(lambda L) / (sin(lambda L) - lambda L cos(lambda L)) with
        lambda^2 = P / EI (3 EI / L^3 at P = 0), plus the blankets as a string, 2 b F_x / L.
        The array is statically stable only while this is positive (and P is below the Euler load
        of Eq. 14, which keeps the tip-held truss stable). With P = 2 b F_x, as Eq. (9a) requires
        in equilibrium, it vanishes exactly at the Euler load; with P > 2 b F_x it vanishes sooner,
        down to the cantilever's pi^2 EI / (4 L^2). The batch engine (sweep.batch) mirrors it.
        """
        truss = self.truss
        length, stiffness = truss.length, truss.flexural_stiffness
        argument = length * math.sqrt(truss.axial_load / stiffness)  # lambda L
        if argument < 1e-3:  # series of x^3 cos x / (3 (sin x - x cos x)) = 1 - x^2/10 + ...
            beam = 3.0 * stiffness / length**3 * (1.0 - argument**2 / 10.0)
        else:
            beam = (stiffness * argument**3 / length**3 * math.cos(argument)
                    / (math.sin(argument) - argument * math.cos(argument)))
        return beam + self.blanket.total_tension / length

    @property
    def longeron_heat_capacity(self) -> float:
        """rho c d [J/(m^2 K)]: a longeron's heat capacity per unit area of its sunlit face (Eqs. 24, 26, 36a)."""
        return self.longeron.density * self.longeron.specific_heat * self.truss.longeron_width

    def replace(self, **changes: Any) -> "SolarArray":
        """A copy with fields changed; ``"truss.length": 40.0`` style keys reach into sections."""
        top: dict[str, Any] = {}
        nested: dict[str, dict[str, Any]] = {}
        for key, value in changes.items():
            if "." in key:
                section, name = key.split(".", 1)
                nested.setdefault(section, {})[name] = value
            else:
                top[key] = value
        for section, values in nested.items():
            if section not in SECTIONS:
                raise InputError(f"{section}: unknown section; allowed: {', '.join(SECTIONS)}")
            current = getattr(self, section)
            allowed = {f.name for f in fields(current)}
            for name in values:
                if name not in allowed:
                    raise InputError(f"{section}.{name}: unknown field; allowed: {', '.join(sorted(allowed))}")
            top[section] = replace(current, **values)
        return replace(self, **top)

    def to_dict(self) -> dict[str, Any]:
        """The case as nested plain data in SI units (angles in radians)."""
        out: dict[str, Any] = {"name": self.name, "description": self.description, "provenance": self.provenance}
        for section in SECTIONS:
            obj = getattr(self, section)
            out[section] = {f.name: getattr(obj, f.name) for f in fields(obj)}
        return out


SECTIONS: dict[str, type] = {
    "truss": Truss,
    "longeron": LongeronThermal,
    "blanket": Blanket,
    "spreader_bar": SpreaderBar,
    "sun": Sun,
}
"""Case sections in file order, and the dataclass each holds."""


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
