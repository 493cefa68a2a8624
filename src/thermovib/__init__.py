"""thermovib: thermally induced vibrations and thermal flutter of split-blanket solar arrays.

Implements Johnston & Thornton, "Thermally Induced Vibrations of a Self-Shadowed Split-Blanket
Solar Array" (J. Spacecraft and Rockets), and extends it.
"""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("thermovib")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

from thermovib.errors import ConvergenceError, InputError
from thermovib.config import (
    Blanket,
    LongeronThermal,
    SolarArray,
    SpreaderBar,
    Sun,
    Truss,
    STEFAN_BOLTZMANN,
)
from thermovib.cases import load_case, case_to_toml, preset_names

__all__ = [
    "__version__",
    "InputError",
    "ConvergenceError",
    "Truss",
    "LongeronThermal",
    "Blanket",
    "SpreaderBar",
    "Sun",
    "SolarArray",
    "STEFAN_BOLTZMANN",
    "load_case",
    "case_to_toml",
    "preset_names",
]
