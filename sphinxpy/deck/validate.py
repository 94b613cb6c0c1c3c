"""Reader, parser and validator of sphinxpy input decks.

:func:`read_deck` and :func:`parse_deck_text` turn a line-oriented keyword
deck into a :class:`Deck` of validated :class:`Statement` objects, with every
value converted to internal cm-g-us units and every default filled in, as
declared by the keyword table :data:`sphinxpy.deck.schema.SECTIONS`.  Every user
mistake becomes a :class:`DeckError` naming file, line and keyword.

Reading happens in stages: source lines (comments, ``&`` continuations,
``include``), raw statements (section, head words, ``key = value`` pairs,
``end``-terminated blocks), command-line overrides, then validation of each
statement against its :class:`~sphinxpy.deck.schema.Section`.
"""

import math
import os
import re
import sys
import unicodedata
from pathlib import Path

import numpy as np

from sphinxpy import units
from sphinxpy.deck.syntax import (  # noqa: F401  (DeckError re-exported)
    TOKEN, Budget, DeckError, Raw, Site, check_singletons, expand_includes,
    labels_of, read_text, section_of, split_pairs, statements, suggest)
from sphinxpy.deck.schema import SECTIONS, applies
from sphinxpy.keywords import CORE_INT
from sphinxpy.physics.geometry import GEOMETRIES

_LABEL = re.compile(r"[a-z_][a-z0-9_.+-]*")
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
#: A number written against its unit (``2ms``, ``1.5e-3s``, ``7.8g/cc``).
_NUMBER_UNIT = re.compile(r"([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)([A-Za-z].*)")
_BOOLS = {"yes": True, "true": True, "on": True,
          "no": False, "false": False, "off": False}
COMMAND_LINE = "<command line>"

#: Most events that an interval keyword of ``output`` may ask for up to ``time stop``,
#: and what they are: files written (outputs, checkpoints) or rows of tracers.csv.  With
#: ``every`` at its limit, the default ``tracer_every = every/10`` is at its own.
EVENT_LIMITS = {"every": (100_000, "outputs"), "restart_every": (100_000, "checkpoints"),
                "tracer_every": (1_000_000, "tracer records"),
                "history_every": (1_000_000, "history rows")}


# ---------------------------------------------------------------- values

def _numbers(param, tokens, site, system):
    """Return the numbers of a value in internal units."""
    dim = units.DIMENSIONS[param.dimension]
    values, pending = [], []
    split = []
    for token in tokens:
        joined = None if _NUMBER.fullmatch(token) else _NUMBER_UNIT.fullmatch(token)
        split += list(joined.groups()) if joined else [token]
    for token in split:
        if _NUMBER.fullmatch(token):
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


def _convert(param, tokens, site, ctx):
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


def _default(param, ndim):
    """Return the default value of a keyword."""
    if param.kind == "vector" and param.default is not None:
        length = ndim if param.length == "ndim" else param.length
        return np.full(length, float(param.default))
    return param.default


# ---------------------------------------------------------------- validation

_NDIM = {name: ndim for name, (ndim, _) in GEOMETRIES.items()}


def _head(raw, site, ctx):
    """Return the label and positional value of a statement's head words."""
    section, head = raw.section, list(raw.head)
    example = f"(e.g. {section.example_line(ctx['ndim'] or 3)})"
    label = None
    if section.label and not head:
        raise site.error(section.name, f"missing label {example}")
    if section.label:
        label = head.pop(0).lower()
        if not _LABEL.fullmatch(label):
            raise site.error(label, f"bad label '{label}' (start with a "
                             "letter; use letters, digits, _ . + -)")
    positional = section.positional
    if positional is None and head:
        raise site.error(head[0], f"unexpected '{head[0]}' (expected "
                         "'key = value')")
    if positional is None:
        return label, {}
    if head:
        return label, {positional.name: _convert(positional, head, site, ctx)}
    if positional.required:
        raise site.error(section.name, f"missing {positional.name} {example}")
    return label, {positional.name: positional.default}


def _inapplicable(param, values, section):
    """Return the message for a keyword given where it does not apply."""
    key, allowed = next((key, allowed)
                        for key, allowed in param.applies.items()
                        if values.get(key) not in allowed)
    if section.positional and section.positional.name == key:
        return (f"'{param.name}' does not apply to {section.name} "
                f"{values[key]} (applies to: {', '.join(allowed)})")
    return (f"'{param.name}' does not apply when {key} = {values[key]} "
            f"(applies to {key}: {', '.join(allowed)})")


def _apply_preset(section, values):
    """Fill the keywords not given from the statement's preset; return their names."""
    name = values.get("preset")
    if not section.presets or name is None:
        return set()
    filled = {key for key in section.presets[name]
              if key not in values and section.param(key) is not None}
    values.update({key: section.presets[name][key] for key in filled})
    return filled


def _inherit(section, values, statements):
    """Fill the keywords not given that the section takes from the statement a label-ref
    names (a body's density from its material's rho0); return their names."""
    filled = set()
    for key, ref, source in section.inherits:
        target = statements.get((ref, values.get(ref)))
        if values.get(key) is None and target is not None and target[source] is not None:
            values[key] = target[source]
            filled.add(key)
    return filled


def _check_applies(section, values, sites, site, ndim, filled=frozenset()):
    """Check required and inapplicable keywords; blank inapplicable ones.

    Keywords in ``filled`` (taken from a preset) count as given for the
    required check, but are blanked rather than refused where they do not
    apply (a preset carries the constants of several EOS).
    """
    for param in section.params:
        if applies(param, values):
            if param.required and param.name not in sites.keys() | filled:
                raise site.error(param.name, f"missing required keyword "
                                 f"'{param.name}' (e.g. {param.name} = "
                                 f"{param.example_text(ndim)})")
        elif param.name in sites:
            raise sites[param.name].error(
                param.name, _inapplicable(param, values, section))
        else:
            values[param.name] = None


def _check_constraints(section, values, sites, site):
    """Check the exactly-one groups and increasing pairs of a section."""
    for group in section.exactly_one:
        given = [name for name in group if name in sites]
        if len(given) != 1:
            raise site.error(group[0], "give exactly one of " + " or ".join(
                f"'{name}'" for name in group) + f" ({len(given)} given)")
    for low, high in section.increasing:
        lower, upper = values[low], values[high]
        if lower is not None and upper is not None and \
                not np.all(upper > lower):
            each = " in every component" if np.ndim(lower) else ""
            raise sites.get(high, site).error(
                high, f"'{high}' must exceed '{low}'{each} "
                f"({low} = {_format(lower)}, {high} = {_format(upper)})")


def _validate(raw, ctx):
    """Return the validated :class:`Statement` of a raw statement."""
    section = raw.section
    label = raw.head[0].lower() if section.label and raw.head else None
    prefix = section.name + (f" {label}" if label else "")
    site = Site(raw.site.file, raw.site.line, prefix)
    label, values = _head(raw, site, ctx)
    sites = {}
    for pair in raw.pairs:
        pair_site = Site(pair.site.file, pair.site.line, prefix)
        param = next((p for p in section.params if p.name == pair.key), None)
        if param is None:
            raise pair_site.error(pair.key, f"unknown keyword '{pair.key}'",
                                  suggest(pair.key, [p.name for p in
                                           section.params], "keywords")
                                  or f"'{section.name}' takes no keywords.")
        values[param.name] = _convert(param, pair.tokens, pair_site, ctx)
        sites[param.name] = pair_site
    filled = _apply_preset(section, values) | _inherit(section, values, ctx.get("statements", {}))
    for param in section.params:
        values.setdefault(param.name, _default(param, ctx["ndim"]))
    _check_applies(section, values, sites, site, ctx["ndim"], filled)
    _check_constraints(section, values, sites, site)
    if section.positional and not section.label:
        label = values[section.positional.name]
    return Statement(section.name, label, values, raw.site.file,
                     raw.site.line, {key: (s.file, s.line) for key, s in sites.items()})


def _has_number(raw):
    """Return whether a raw statement carries a number."""
    positional = raw.section.positional
    if positional is not None and positional.kind == "text":
        return False
    tokens = raw.head + [t for pair in raw.pairs for t in pair.tokens]
    return any(_NUMBER.fullmatch(token) for token in tokens)


def _unit_system(raws):
    """Return the deck unit system; ``units`` must precede all numbers."""
    ctx = {"system": "cm-g-us", "ndim": None, "labels": {}}
    for index, raw in enumerate(raws):
        if raw.section.name != "units":
            continue
        early = next((r for r in raws[:index] if _has_number(r)), None)
        if early is not None:
            raise raw.site.error("units", "units: must come before every "
                                 "statement with a number (line "
                                 f"{early.site.line} has one); move it to "
                                 "the top of the deck")
        return _validate(raw, ctx).label
    return ctx["system"]


def _missing_section(section, filename, ndim):
    """Return the error for a required section absent from the deck."""
    return DeckError(f"missing required section '{section.name}' (e.g. "
                     f"{section.example_line(ndim)})", filename, 0,
                     section.name)


def _geometry(raws, filename):
    """Return the geometry dimension of the deck."""
    raw = next((r for r in raws if r.section.name == "geometry"), None)
    if raw is None:
        raise _missing_section(SECTIONS["geometry"], filename, 3)
    ctx = {"system": "cm-g-us", "ndim": None, "labels": {}}
    return _NDIM[_validate(raw, ctx).label]


def _override_target(raws, section, name, rest, site, text):
    """The raw statement and keyword an override addresses: ``section.key`` of a singleton,
    ``material.<label>.key`` of a labelled section, ``body.<n>.key`` (1-based, deck order)
    of an unlabelled one."""
    if not section.repeatable:
        raw = next((r for r in raws if r.section is section), None)
        if raw is None:
            raw = Raw(section, [], site)
            raws.append(raw)
        return raw, rest
    which, dot, key = rest.rpartition(".")
    example = (f"{name}.<label>.key=value, e.g. material.al.yield=0.003" if section.label
               else f"{name}.<n>.key=value with n counted from 1, e.g. body.2.velocity=0.1")
    if not (dot and which and key):
        raise site.error(name, f"override '{text}' of a repeatable section must look like "
                         f"{example}")
    of_section = [r for r in raws if r.section is section]
    if section.label:
        raw = next((r for r in of_section if r.head and r.head[0].lower() == which), None)
        if raw is None:
            labels = [r.head[0].lower() for r in of_section if r.head]
            raise site.error(which, f"override '{text}': no {name} labelled '{which}'",
                             suggest(which, labels, f"{name} labels"))
        return raw, key
    if not (which.isdigit() and 1 <= int(which) <= len(of_section)):
        raise site.error(which, f"override '{text}': the deck has {len(of_section)} {name} "
                         f"statement(s); number them from 1 ({example})")
    return of_section[int(which) - 1], key


def _apply_overrides(raws, overrides):
    """Apply ``section.key=value`` overrides to singleton statements, and
    ``section.<label or n>.key=value`` ones to repeatable statements."""
    for number, text in enumerate(overrides, 1):
        site = Site(COMMAND_LINE, number)
        target, equals, value = text.partition("=")
        name, dot, rest = target.strip().lower().partition(".")
        if not (equals and dot and rest.strip()):
            raise site.error(text, f"override '{text}' must look like "
                             "section.key=value (e.g. time.stop=0.1)")
        section = section_of(name, site)
        raw, key = _override_target(raws, section, name, rest.strip(), site, text)
        tokens = [key.strip(), "="] + TOKEN.findall(value)
        _, pairs = split_pairs(tokens, site, section)
        raw.replace(pairs[0])
        raw.add(pairs[1:])


def _derive_defaults(singletons, filename):
    """Fill the defaults that depend on other values or the file name."""
    output = singletons["output"].values
    if output["every"] is None:
        output["every"] = singletons["time"].values["stop"] / 10.0
    if output["tracer_every"] is None:
        output["tracer_every"] = output["every"] / 10.0
    if output["history_every"] is None:
        output["history_every"] = output["every"]
    if output["directory"] is None:
        output["directory"] = Path(filename).stem.strip("<>") + "_run"
    if output["restart_every"] is None:
        output["restart_every"] = singletons["time"].values["stop"] / 4.0


def _check_event_counts(singletons):
    """Refuse an output interval that would ask for more events than :data:`EVENT_LIMITS`."""
    output, stop = singletons["output"], singletons["time"].values["stop"]
    for name, (limit, events) in EVENT_LIMITS.items():
        every = output.values[name]
        if stop / every > limit * (1.0 + 1e-9):
            file, line = output.site_of(name)
            raise DeckError(f"output: '{name}' = {every:g} us would write {stop / every:.3g} "
                            f"{events} up to stop = {stop:g} us (at most {limit}); give a "
                            f"larger '{name}'", file, line, name)


# ---------------------------------------------------------------- results

def _format(value):
    """Return a value as written in a canonical deck."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, np.ndarray):
        return " ".join(repr(float(x)) for x in value)
    return repr(value) if isinstance(value, float) else str(value)


def _equal(a, b):
    """Return whether two keyword values are equal (arrays elementwise)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and bool(np.all(a == b))
    return a == b


class Statement:
    """One validated deck statement.

    Parameters
    ----------
    section : str
        Section name.
    label : str or None
        Label (``material gas``) or positional value (``body box``).
    values : dict
        Every keyword of the section (and the positional) in internal units;
        ``None`` for optional keywords without value.
    file : str
        File the statement came from.
    line : int
        Line of the statement header (0 if the section was absent).
    sites : dict or None
        ``{keyword: (file, line)}`` of the keywords given explicitly (in the deck or on
        the command line).

    Notes
    -----
    Values are reached as ``stmt["stop"]`` or ``stmt.stop``.  Equality
    compares section, label and values, not the source location.
    """

    def __init__(self, section, label, values, file, line, sites=None):
        self.section, self.label, self.values = section, label, values
        self.file, self.line, self.sites = file, line, dict(sites or {})

    def __getitem__(self, key):
        return self.values[key]

    def __getattr__(self, name):
        values = self.__dict__.get("values", {})
        if name in values:
            return values[name]
        raise AttributeError(f"{self.__dict__.get('section')} has no "
                             f"keyword '{name}'")

    def __eq__(self, other):
        if not isinstance(other, Statement):
            return NotImplemented
        return (self.section == other.section and self.label == other.label
                and self.values.keys() == other.values.keys()
                and all(_equal(v, other.values[k])
                        for k, v in self.values.items()))

    def __repr__(self):
        return f"Statement({self.canonical()!r})"

    def site_of(self, keyword):
        """Return ``(file, line)`` where ``keyword`` was given (the statement's if not given)."""
        return self.sites.get(keyword, (self.file, self.line))

    def canonical(self):
        """Return the statement as one canonical deck line."""
        section = SECTIONS[self.section]
        words = [self.section] + ([self.label] if section.label else [])
        if section.positional:
            words.append(_format(self.values[section.positional.name]))
        words += [f"{param.name} = {_format(self.values[param.name])}"
                  for param in section.params
                  if self.values[param.name] is not None]
        return "  ".join(words)


class Deck:
    """A validated input deck.

    Parameters
    ----------
    path : str
        Deck file name.
    ndim : int
        Geometry dimension (1, 2 or 3).
    statements : list of Statement
        Every section in canonical order, singletons filled with defaults.

    Attributes
    ----------
    text : str
        The fully resolved deck in canonical form (includes expanded,
        overrides applied, internal units); parsing it gives an equal deck.
    """

    def __init__(self, path, ndim, statements):
        self.path, self.ndim, self._statements = path, ndim, statements
        self.text = ("$ sphinxpy deck, canonical form (cm-g-us units)\n"
                     + "".join(s.canonical() + "\n" for s in statements))

    def section(self, name):
        """Return the statement of a singleton section (defaults filled)."""
        if name not in SECTIONS or SECTIONS[name].repeatable:
            raise KeyError(f"'{name}' is not a singleton section")
        return next(s for s in self._statements if s.section == name)

    def blocks(self, name):
        """Return the statements of a repeatable section, in deck order."""
        if name not in SECTIONS or not SECTIONS[name].repeatable:
            raise KeyError(f"'{name}' is not a repeatable section")
        return [s for s in self._statements if s.section == name]

    @property
    def materials(self):
        """dict: material label -> Statement, in deck order."""
        return {s.label: s for s in self.blocks("material")}

    @property
    def bodies(self):
        """list of Statement: the bodies, in deck order."""
        return self.blocks("body")

    def __eq__(self, other):
        if not isinstance(other, Deck):
            return NotImplemented
        return (self.ndim == other.ndim
                and self._statements == other._statements)

    def __repr__(self):
        return f"Deck({self.path!r}, ndim={self.ndim})"


def parse_deck_text(text, filename="<deck>", base_dir=".", overrides=()):
    """Parse and validate deck text.

    Parameters
    ----------
    text : str
        The deck.
    filename : str
        Name used in messages and for the default output directory.
    base_dir : str
        Directory that ``include`` paths are relative to.
    overrides : sequence of str
        ``section.key=value`` settings applied to singleton sections.

    Returns
    -------
    Deck

    Raises
    ------
    DeckError
        For any mistake in the deck or the overrides.
    """
    stack = () if filename.startswith("<") else (os.path.realpath(filename),)
    budget = Budget()
    budget.charge(len(text.encode("utf-8", "surrogatepass")), Site(filename, 0), filename)
    raws = statements(expand_includes(text, filename, base_dir, stack, budget))
    check_singletons(raws)
    system = _unit_system(raws)
    _apply_overrides(raws, overrides)
    ndim = _geometry(raws, filename)
    present = {raw.section.name for raw in raws}
    for section in SECTIONS.values():
        if section.required and section.name not in present:
            raise _missing_section(section, filename, ndim)
        if section.name not in present and not section.repeatable:
            raws.append(Raw(section, [], Site(filename, 0)))
    ctx = {"system": system, "ndim": ndim, "labels": labels_of(raws), "statements": {}}
    order = list(SECTIONS)
    validated = []
    for raw in sorted(raws, key=lambda raw: order.index(raw.section.name)):
        validated.append(_validate(raw, ctx))
        ctx["statements"][raw.section.name, validated[-1].label] = validated[-1]
    singletons = {s.section: s for s in validated}
    _derive_defaults(singletons, filename)
    _check_event_counts(singletons)
    return Deck(filename, ndim, validated)


def read_deck(path, overrides=()):
    """Read, parse and validate a deck file.

    Parameters
    ----------
    path : str or os.PathLike
        The deck file; ``include`` paths are relative to its directory.
    overrides : sequence of str
        ``section.key=value`` settings, e.g. ``time.stop=0.1``.

    Returns
    -------
    Deck

    Raises
    ------
    DeckError
        If the file cannot be read or the deck is wrong.
    """
    path = str(path)
    text = read_text(path, Site(path, 0), Budget())
    return parse_deck_text(text, path, os.path.dirname(path) or ".",
                           overrides)
