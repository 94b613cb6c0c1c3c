"""Units and physical dimensions for sphinxpy input decks.

The internal unit system is the hydrocode convention **cm-g-us**: length in
cm, mass in g, time in microseconds, angles in radians and temperature in
kelvin.  Derived internal units are therefore velocity cm/us, density g/cm^3,
pressure Mbar (1 g/(cm us^2) = 1e11 Pa), specific energy cm^2/us^2
(= 1e8 J/kg) and energy g cm^2/us^2 (= 1e5 J).

A dimension is a tuple of exponents over the base quantities :data:`BASES`.
:func:`parse_unit` turns a unit expression such as ``kg/m^3`` or ``N*m`` into
a :class:`Unit` (factor to internal units plus dimension), and
:func:`system_factor` gives the factor that a bare number of a given dimension
is multiplied by in one of the deck unit systems :data:`SYSTEMS`.
"""

import difflib
import math
import re
import sys
from dataclasses import dataclass
from fractions import Fraction

#: Base quantities, in the order of the exponents of a dimension tuple.
BASES = ("length", "mass", "time", "angle", "temperature")


def _dim(length=0, mass=0, time=0, angle=0, temperature=0):
    """Return the exponent tuple of a dimension given per base quantity."""
    return (length, mass, time, angle, temperature)


#: Named dimensions: name -> exponent tuple over :data:`BASES`.
DIMENSIONS = {
    "dimensionless": _dim(),
    "length": _dim(length=1),
    "area": _dim(length=2),
    "volume": _dim(length=3),
    "inverse_volume": _dim(length=-3),
    "mass": _dim(mass=1),
    "time": _dim(time=1),
    "angle": _dim(angle=1),
    "temperature": _dim(temperature=1),
    "velocity": _dim(length=1, time=-1),
    "acceleration": _dim(length=1, time=-2),
    "density": _dim(length=-3, mass=1),
    "pressure": _dim(length=-1, mass=1, time=-2),
    "energy": _dim(length=2, mass=1, time=-2),
    "specific_energy": _dim(length=2, time=-2),
    "specific_heat": _dim(length=2, time=-2, temperature=-1),
    "rate": _dim(time=-1),
    "specific_power": _dim(length=2, time=-3),
    "density_rate": _dim(length=-3, mass=1, time=-1),
    "pressure_rate": _dim(length=-1, mass=1, time=-3),
    "inverse_pressure": _dim(length=1, mass=-1, time=2),
    "inverse_temperature": _dim(temperature=-1),
}

#: Internal (cm-g-us) unit of each named dimension, as a unit expression.
INTERNAL_UNITS = {
    "dimensionless": "1",
    "length": "cm",
    "area": "cm^2",
    "volume": "cm^3",
    "inverse_volume": "1/cm^3",
    "mass": "g",
    "time": "us",
    "angle": "rad",
    "temperature": "K",
    "velocity": "cm/us",
    "acceleration": "cm/us^2",
    "density": "g/cm^3",
    "pressure": "Mbar",
    "energy": "Mbar*cm^3",
    "specific_energy": "cm^2/us^2",
    "specific_heat": "cm^2/us^2/K",
    "rate": "1/us",
    "specific_power": "cm^2/us^3",
    "density_rate": "g/cm^3/us",
    "pressure_rate": "Mbar/us",
    "inverse_pressure": "1/Mbar",
    "inverse_temperature": "1/K",
}

#: Factors to internal units of the base units (length, mass, time) of each
#: deck unit system; angles are always radians and temperatures kelvin.
SYSTEMS = {
    "cm-g-us": (1, 1, 1),
    "si": (100, 1000, 10 ** 6),
    "cgs": (1, 1, 10 ** 6),
}


class UnitError(ValueError):
    """A unit expression that cannot be parsed or has the wrong dimension."""


@dataclass(frozen=True)
class Unit:
    """A unit: its factor to internal units (an exact rational, so that decimal factors such
    as km/s -> 0.1 cm/us come out as the nearest double, not a product of rounded ones) and
    its dimension.

    Parameters
    ----------
    exact : fractions.Fraction
        Multiply a value in this unit by this factor to get internal units;
        ``factor_to_internal`` is it rounded once to a float.
    dim : tuple of int
        Exponents over :data:`BASES`.
    """

    exact: Fraction
    dim: tuple

    @property
    def factor_to_internal(self) -> float:
        """The factor to internal units, correctly rounded to a float."""
        return float(self.exact)

    def __mul__(self, other):
        dim = tuple(a + b for a, b in zip(self.dim, other.dim))
        return Unit(self.exact * other.exact, dim)

    def __truediv__(self, other):
        return self * other ** -1

    def __pow__(self, power):
        return Unit(self.exact ** power, tuple(a * power for a in self.dim))


def _unit(factor, dimension):
    """Return a :class:`Unit` of the named dimension (factor exact: int, str or Fraction)."""
    return Unit(Fraction(factor), DIMENSIONS[dimension])


_PRESSURE_PA = Fraction(1, 10 ** 11)  # 1 Pa in Mbar
_FORCE_N = Fraction(1, 10 ** 7)  # 1 N = 1 kg m/s^2 in g cm/us^2

#: Unit symbols (case-sensitive) and their definitions in internal units.
SYMBOLS = {
    "1": _unit(1, "dimensionless"),
    "m": _unit(100, "length"),
    "cm": _unit(1, "length"),
    "mm": _unit("1/10", "length"),
    "um": _unit("1/10000", "length"),
    "km": _unit(10 ** 5, "length"),
    "cc": _unit(1, "length") ** 3,
    "s": _unit(10 ** 6, "time"),
    "ms": _unit(1000, "time"),
    "us": _unit(1, "time"),
    "ns": _unit("1/1000", "time"),
    "g": _unit(1, "mass"),
    "kg": _unit(1000, "mass"),
    "rad": _unit(1, "angle"),
    "deg": _unit(Fraction(math.pi) / 180, "angle"),
    "K": _unit(1, "temperature"),
    "Pa": _unit(_PRESSURE_PA, "pressure"),
    "kPa": _unit(10 ** 3 * _PRESSURE_PA, "pressure"),
    "MPa": _unit(10 ** 6 * _PRESSURE_PA, "pressure"),
    "GPa": _unit(10 ** 9 * _PRESSURE_PA, "pressure"),
    "bar": _unit(10 ** 5 * _PRESSURE_PA, "pressure"),
    "kbar": _unit(10 ** 8 * _PRESSURE_PA, "pressure"),
    "Mbar": _unit(1, "pressure"),
    "N": Unit(_FORCE_N, _dim(length=1, mass=1, time=-2)),
    "dyn": Unit(_FORCE_N / 10 ** 5, _dim(length=1, mass=1, time=-2)),
    "J": _unit(100 * _FORCE_N, "energy"),
    "kJ": _unit(10 ** 5 * _FORCE_N, "energy"),
    "MJ": _unit(10 ** 8 * _FORCE_N, "energy"),
    "erg": _unit(_FORCE_N / 10 ** 5, "energy"),
}

_FACTOR = re.compile(r"([A-Za-z]+|1)(?:\^([+-]?\d+)|(\d+))?")

#: Largest power of one factor of a unit expression (``m^3``, ``s^-2``); no deck quantity
#: has a base unit beyond the third power.
MAX_POWER = 9


def _parse_factor(text, expression):
    """Parse one factor such as ``m``, ``s^2`` or ``m3`` of an expression."""
    match = _FACTOR.fullmatch(text)
    if not match:
        raise UnitError(f"cannot read unit '{expression}': bad factor "
                        f"'{text}' (write e.g. kg/m^3, m/s2 or N*m)")
    symbol, power = match.group(1), match.group(2) or match.group(3) or "1"
    digits = power.lstrip("+-")     # length first: Python refuses int() of 4300+ digits
    if len(digits) > len(str(MAX_POWER)) or int(digits) > MAX_POWER:
        raise UnitError(f"power {power} of '{symbol}' in '{expression}' is out of range "
                        f"(at most {MAX_POWER} either way)")
    if symbol not in SYMBOLS:
        close = difflib.get_close_matches(symbol, SYMBOLS, n=3)
        known = ", ".join(sorted(SYMBOLS, key=str.lower))
        hint = (f"did you mean {_quoted(close)}?" if close
                else f"known units: {known}")
        raise UnitError(f"unknown unit '{symbol}' in '{expression}'; {hint}")
    return SYMBOLS[symbol] ** int(power)


def _quoted(names):
    """Return ``'a' or 'b'`` for a list of names."""
    return " or ".join(f"'{name}'" for name in names)


def parse_unit(text):
    """Parse a unit expression into a :class:`Unit`.

    Parameters
    ----------
    text : str
        Products with ``*`` or ``.``, quotients with one or more ``/``, powers
        with ``^`` or a trailing integer: ``kg/m^3``, ``kg/m3``, ``J/kg/K``,
        ``N*m``, ``cm/us``.  Symbols are case-sensitive (``Mbar``).

    Returns
    -------
    Unit

    Raises
    ------
    UnitError
        If a symbol is unknown (with a did-you-mean suggestion), the
        expression is malformed, or its factor to internal units is beyond
        what a float holds.
    """
    if not text:
        raise UnitError("empty unit")
    numerator, *denominators = text.split("/")
    unit = _parse_product(numerator, text)
    for denominator in denominators:
        unit = unit / _parse_product(denominator, text)
    if not Fraction(sys.float_info.min) <= abs(unit.exact) <= Fraction(sys.float_info.max):
        decades = math.log10(unit.exact.numerator) - math.log10(unit.exact.denominator)
        raise UnitError(f"unit '{text}' is 1e{decades:.0f} internal units, beyond what a float "
                        "holds")
    return unit


def _parse_product(text, expression):
    """Parse a ``*``/``.``-separated product of unit factors."""
    unit = SYMBOLS["1"]
    for factor in re.split(r"[*.]", text):
        unit = unit * _parse_factor(factor, expression)
    return unit


def dimension_name(dim):
    """Return the name of a dimension tuple.

    Parameters
    ----------
    dim : tuple of int

    Returns
    -------
    str
        The key of :data:`DIMENSIONS` if the dimension is named there, else a
        product of base quantities such as ``length^2*time^-1``.
    """
    for name, value in DIMENSIONS.items():
        if value == tuple(dim):
            return name
    return "*".join(base if power == 1 else f"{base}^{power}"
                    for base, power in zip(BASES, dim) if power)


def describe_dimension(dim):
    """Return ``a velocity``, ``an energy`` or ``dimensionless``."""
    name = dimension_name(dim).replace("_", " ")
    if name == "dimensionless":
        return name
    return ("an " if name[0] in "aeiou" else "a ") + name


def system_factor(system, dim):
    """Return the factor applied to a bare number in a deck unit system.

    Parameters
    ----------
    system : str
        A key of :data:`SYSTEMS` (``cm-g-us``, ``si`` or ``cgs``).
    dim : tuple of int
        The dimension of the number.

    Returns
    -------
    float
        Multiply a bare number by this to get internal (cm-g-us) units.
    """
    factor = Fraction(1)
    for base, power in zip(SYSTEMS[system], dim):
        factor *= Fraction(base) ** power
    return float(factor)


def to_internal(value, unit_text, dimension):
    """Convert a value in a given unit to internal units, checking dimension.

    Parameters
    ----------
    value : float
    unit_text : str
        A unit expression for :func:`parse_unit`.
    dimension : str
        A key of :data:`DIMENSIONS` the unit must have.

    Returns
    -------
    float

    Raises
    ------
    UnitError
        If the unit is unknown or has another dimension.
    """
    unit = parse_unit(unit_text)
    if unit.dim != DIMENSIONS[dimension]:
        raise UnitError(f"'{unit_text}' is {describe_dimension(unit.dim)}, "
                        f"not {describe_dimension(DIMENSIONS[dimension])}")
    return value * unit.factor_to_internal
