"""Keyword values of a deck statement, as the keyword table declares them: numbers with their
units converted to internal cm-g-us units (a bare number in the deck's unit system), in
range and fitting the core's integers; vectors of the geometry's length; yes/no words,
choices and labels that the deck defines; and the defaults.  Every mistake is a
:class:`~sphinxpy.errors.DeckError` naming file, line and keyword.
"""

import math
import re
import sys
import unicodedata

import numpy as np

from sphinxpy import units
from sphinxpy.deck.syntax import suggest
from sphinxpy.keywords import CORE_INT

__all__ = ["NUMBER", "convert", "default_value"]

#: A number as a deck writes it.
NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
#: A number written against its unit (``2ms``, ``1.5e-3s``, ``7.8g/cc``).
_NUMBER_UNIT = re.compile(r"([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)([A-Za-z].*)")
_BOOLS = {"yes": True, "true": True, "on": True,
          "no": False, "false": False, "off": False}


def _numbers(param, tokens, site, system):
    """Return the numbers of a value in internal units."""
    dim = units.DIMENSIONS[param.dimension]
    values, pending = [], []
    split = []
    for token in tokens:
        joined = None if NUMBER.fullmatch(token) else _NUMBER_UNIT.fullmatch(token)
        split += list(joined.groups()) if joined else [token]
    for token in split:
        if NUMBER.fullmatch(token):
            pending.append(token)
            continue
        if not pending:
            expected = units.describe_dimension(dim)
            message = (f"unit '{token}' has no number before it" if values
                       else f"expects a number ({expected}), got '{token}'")
            raise site.error(param.name, f"'{param.name}' {message}")
        try:
            unit = units.parse_unit(token)
        except units.UnitError as exc:
            raise site.error(param.name, f"'{param.name}': {exc}") from None
        if unit.dim != dim:
            raise site.error(param.name, f"'{param.name}' is "
                             f"{units.describe_dimension(dim)}; '{token}' is "
                             f"{units.describe_dimension(unit.dim)}")
        values += [_scaled(param, x, unit.factor_to_internal, site) for x in pending]
        pending = []
    bare = units.system_factor(system, dim)
    return values + [_scaled(param, x, bare, site) for x in pending]


def _scaled(param, literal, factor, site):
    """Return a number of the deck times its unit's factor, refusing what no float holds.

    A nonzero number that ends up below the smallest normal float (``1e-320``, or
    ``1e-307 ns`` in microseconds) is refused like one that overflows: as zero or a
    denormal it would divide by zero or lose its digits later.
    """
    value = float(literal) * factor
    if not math.isfinite(value):
        raise site.error(param.name, f"'{param.name}': number too large ({literal})")
    mantissa = re.split("[eE]", literal)[0]
    if abs(value) < sys.float_info.min and any(unicodedata.digit(char, 0)
                                               for char in mantissa):
        raise site.error(param.name, f"'{param.name}': number too small ({literal}; in "
                         f"internal units it must be 0 or at least "
                         f"{sys.float_info.min:.3g})")
    return value


def _check_range(param, values, site):
    """Raise unless every value lies in the keyword's range."""
    for value in values:
        if param.range and not param.range.contains(value):
            raise site.error(param.name, f"'{param.name}' = {value:g} is out "
                             f"of range (must be {param.range})")


def _one_word(param, tokens, site):
    """Return the single (lower-case) word of a value."""
    if len(tokens) != 1:
        raise site.error(param.name, f"'{param.name}' takes one value, got "
                         f"{len(tokens)}: {' '.join(tokens)}")
    return tokens[0].lower()


def convert(param, tokens, site, ctx):
    """Return the value of a keyword in internal units, or raise."""
    kind = param.kind
    if kind == "string":
        return " ".join(tokens)
    if kind == "text":
        return tokens[0]
    if kind in ("real", "int", "vector"):
        return _convert_number(param, tokens, site, ctx)
    word = _one_word(param, tokens, site)
    if kind == "bool" and word not in _BOOLS:
        raise site.error(param.name, f"'{param.name}' must be yes or no, "
                         f"got '{word}'", "Valid: yes/no, true/false, on/off.")
    if kind == "bool":
        return _BOOLS[word]
    if kind == "choice" and word not in param.choices:
        raise site.error(word, f"unknown {param.name} '{word}'",
                         suggest(word, param.choices))
    labels = ctx["labels"].get(param.name, ())
    if kind == "label-ref" and word not in labels:
        raise site.error(word, f"undefined {param.name} '{word}'",
                         suggest(word, labels, f"{param.name} labels"))
    return word


def _convert_number(param, tokens, site, ctx):
    """Return the value of a real, int or vector keyword."""
    values = _numbers(param, tokens, site, ctx["system"])
    if param.kind == "vector":
        length = ctx["ndim"] if param.length == "ndim" else param.length
        if len(values) != length:
            plural = "s" if length > 1 else ""
            raise site.error(param.name, f"'{param.name}' needs {length} "
                             f"number{plural} (geometry {ctx['ndim']}d), got "
                             f"{len(values)}")
        _check_range(param, values, site)
        return np.array(values, dtype=float)
    if len(values) != 1:
        raise site.error(param.name, f"'{param.name}' takes one number, got "
                         f"{len(values)}")
    if param.kind == "int" and not values[0].is_integer():
        raise site.error(param.name, f"'{param.name}' must be an integer, "
                         f"got '{' '.join(tokens)}'")
    if param.kind == "int" and not CORE_INT.contains(values[0]):
        raise site.error(param.name, f"'{param.name}' = {' '.join(tokens)} does not fit "
                         f"the core's 32-bit integers (must be {CORE_INT})")
    _check_range(param, values, site)
    return int(values[0]) if param.kind == "int" else values[0]


def default_value(param, ndim):
    """Return the default value of a keyword."""
    if param.kind == "vector" and param.default is not None:
        length = ndim if param.length == "ndim" else param.length
        return np.full(length, float(param.default))
    return param.default
