"""Declarative types of the deck keyword table (sections, keywords, ranges).

:class:`Section` and :class:`Param` rows (with :class:`Range` bounds) make up
the table :data:`sphinxpy.deck.schema.SECTIONS`; :func:`applies` evaluates a
keyword's ``applies`` condition.  The table itself lives in
:mod:`sphinxpy.deck.schema`, which re-exports these names.
"""

from dataclasses import dataclass, field

#: Keyword kinds understood by the deck reader (an ``int`` lies in :data:`CORE_INT`).
KINDS = ("real", "int", "bool", "choice", "string", "text", "vector",
         "label-ref")


@dataclass(frozen=True)
class Range:
    """An interval of allowed values; ``None`` bounds are unbounded.

    Parameters
    ----------
    lo, hi : float or None
        Lower and upper bounds.
    lo_open, hi_open : bool
        Whether the bound itself is excluded.
    """

    lo: float = None
    hi: float = None
    lo_open: bool = False
    hi_open: bool = False

    def contains(self, value):
        """Return whether ``value`` lies in the interval."""
        above = (self.lo is None or value > self.lo
                 or (value == self.lo and not self.lo_open))
        below = (self.hi is None or value < self.hi
                 or (value == self.hi and not self.hi_open))
        return above and below

    def __str__(self):
        if self.hi is None:
            return f"{'>' if self.lo_open else '>='} {_bound_text(self.lo)}"
        if self.lo is None:
            return f"{'<' if self.hi_open else '<='} {_bound_text(self.hi)}"
        return (f"{'(' if self.lo_open else '['}{_bound_text(self.lo)}, "
                f"{_bound_text(self.hi)}{')' if self.hi_open else ']'}")


def _bound_text(bound):
    """Return a bound as written in messages: an integer in full, a real with ``%g``."""
    return str(bound) if isinstance(bound, int) else f"{bound:g}"


POSITIVE = Range(lo=0.0, lo_open=True)
NON_NEGATIVE = Range(lo=0.0)
#: Integers the core holds (Fortran default ``integer``, 32 bits): the deck reader refuses
#: an ``int`` keyword outside it, whatever the keyword's own range.
CORE_INT = Range(-2 ** 31, 2 ** 31 - 1)


@dataclass(frozen=True)
class Param:
    """One keyword (or the positional value) of a section.

    Parameters
    ----------
    name : str
        Keyword name (lower case).
    kind : str
        One of :data:`KINDS`; ``text`` is the rest of the line, case kept.
    doc : str
        One-line description.
    default : object
        Default in internal units; ``None`` means no value (optional keyword
        without default) unless ``required``.  A vector default is a scalar
        broadcast to every component.
    dimension : str
        Key of :data:`sphinxpy.units.DIMENSIONS` for real and vector kinds.
    choices : tuple of str
        Allowed values of a ``choice``.
    range : Range or None
        Allowed values of a number (each component of a vector).
    length : int or str or None
        Vector length, or ``'ndim'`` for the geometry dimension.
    required : bool
        Whether the keyword must be given (when it applies).
    package : str
        Physics package owning the keyword.
    applies : dict
        ``{sibling: (values, ...)}``: the keyword is valid only when each
        sibling has one of the values.
    example : str or None
        Example value (one component for ``ndim`` vectors) used in messages
        and in :func:`complete_deck`.
    default_doc : str or None
        How the default is derived when it is not a constant.
    """

    name: str
    kind: str
    doc: str
    default: object = None
    dimension: str = "dimensionless"
    choices: tuple = ()
    range: Range = None
    length: object = None
    required: bool = False
    package: str = "core"
    applies: dict = field(default_factory=dict)
    example: str = None
    default_doc: str = None

    def example_text(self, ndim):
        """Return an example value as it would be written in a deck."""
        text = self.example if self.example is not None else self.default
        if self.kind == "bool":
            text = "yes" if text else "no"
        if self.kind == "vector":
            count = ndim if self.length == "ndim" else self.length
            text = " ".join([str(text)] * count)
        return str(text)


@dataclass(frozen=True)
class Section:
    """One deck section (the first word of a statement).

    Parameters
    ----------
    name : str
        Section name (lower case).
    doc : str
        One-line description.
    params : tuple of Param
        Keywords given as ``key = value``.
    positional : Param or None
        Value written right after the section name (e.g. ``geometry 3d``).
    label : bool
        Whether a label follows the section name (``material gas``).
    repeatable : bool
        Whether the section may appear more than once.
    block : bool
        Whether a header without keywords opens a block closed by ``end``.
    required : bool
        Whether the deck must contain the section (at least once).
    package : str
        Physics package owning the section.
    exactly_one : tuple of tuple of str
        Groups of keywords of which exactly one must be given.
    increasing : tuple of (str, str)
        Pairs of vectors where the second must exceed the first everywhere.
    example_label : str or None
        Label used in examples.
    presets : dict or None
        ``{name: {keyword: value}}`` (internal units): when the statement gives
        ``preset = name``, every keyword it does not give explicitly takes the
        preset's value before defaults are filled.
    frozen : bool
        Whether the section defines the particle set, so that a restart may not change it.
    inherits : tuple of (str, str, str)
        ``(keyword, label-ref keyword, source)``: a ``keyword`` not given takes the value of
        ``source`` in the statement its label-ref keyword names (a body's ``density`` from
        its material's ``rho0``), and then counts as given.
    """

    name: str
    doc: str
    params: tuple = ()
    positional: Param = None
    label: bool = False
    repeatable: bool = False
    block: bool = False
    required: bool = False
    package: str = "core"
    exactly_one: tuple = ()
    increasing: tuple = ()
    example_label: str = None
    presets: dict = None
    frozen: bool = False
    inherits: tuple = ()

    def param(self, name):
        """Return the keyword ``name`` (or the positional) or ``None``."""
        for param in self.all_params():
            if param.name == name:
                return param
        return None

    def all_params(self):
        """Return the positional (if any) followed by the keywords."""
        return ((self.positional,) if self.positional else ()) + self.params

    def example_line(self, ndim=3, values=None):
        """Return an example statement giving every required keyword."""
        values = dict(values or {})
        words = [self.name]
        if self.label:
            words.append(self.example_label)
        if self.positional:
            values.setdefault(self.positional.name, self.positional.example
                              or self.positional.default)
            words.append(str(values[self.positional.name]))
        for param in self.params:
            if param.required and applies(param, values):
                words.append(f"{param.name} = {param.example_text(ndim)}")
                values[param.name] = param.example
        for group in self.exactly_one:
            words.append(f"{group[0]} = {self.param(group[0]).example}")
        return "  ".join(words)


def applies(param, values):
    """Return whether ``param`` applies given its siblings' ``values``."""
    return all(values.get(key) in allowed
               for key, allowed in param.applies.items())


def length_param(name, doc, **kw):
    """Return a real keyword of dimension length."""
    return Param(name, "real", doc, dimension="length", **kw)


def vector_param(name, doc, dimension, **kw):
    """Return a vector keyword with one component per dimension."""
    return Param(name, "vector", doc, dimension=dimension, length="ndim", **kw)
