"""The validated deck: :class:`Statement` (one statement, every keyword in internal units)
and :class:`Deck` (every statement in canonical order, and the canonical deck text that
parses back into an equal deck).
"""

import numpy as np

from sphinxpy.deck.schema import SECTIONS

__all__ = ["Deck", "Statement", "format_value"]


def format_value(value):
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
            words.append(format_value(self.values[section.positional.name]))
        words += [f"{param.name} = {format_value(self.values[param.name])}"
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

    @property
    def statements(self):
        """tuple of Statement: every statement, in canonical order (to build variants)."""
        return tuple(self._statements)

    def __eq__(self, other):
        if not isinstance(other, Deck):
            return NotImplemented
        return (self.ndim == other.ndim
                and self._statements == other._statements)

    def __repr__(self):
        return f"Deck({self.path!r}, ndim={self.ndim})"
