"""Reader, parser and validator of sphinxpy input decks: the entry point of the deck modules.

:func:`read_deck` and :func:`parse_deck_text` turn a line-oriented keyword
deck into a :class:`~sphinxpy.deck.validated.Deck` of validated
:class:`~sphinxpy.deck.validated.Statement` objects, with every value converted to
internal cm-g-us units and every default filled in, as declared by the keyword table
:data:`sphinxpy.deck.schema.SECTIONS`.  Every user mistake becomes a :class:`DeckError`
naming file, line and keyword.

Reading happens in stages: source lines (comments, ``&`` continuations,
``include``) and raw statements (section, head words, ``key = value`` pairs,
``end``-terminated blocks) in :mod:`sphinxpy.deck.syntax`; command-line overrides
(:mod:`sphinxpy.deck.overrides`); then validation of each statement against its
:class:`~sphinxpy.deck.schema.Section` (:mod:`sphinxpy.deck.validate_statement`, its values
in :mod:`sphinxpy.deck.validate_values`).  The checks across statements are here: the unit
system before every number, the required sections, the geometry, the defaults that
depend on other values, and the number of output events.
"""

import os
from pathlib import Path

from sphinxpy.deck.overrides import apply_overrides
from sphinxpy.deck.schema import SECTIONS
from sphinxpy.deck.syntax import (Budget, DeckError, Raw, Site, check_singletons,
                                  expand_includes, labels_of, read_text, statements)
from sphinxpy.deck.validate_statement import validate_statement
from sphinxpy.deck.validate_values import NUMBER
from sphinxpy.deck.validated import Deck
from sphinxpy.physics.geometry import GEOMETRIES
from sphinxpy.physics.hydro import KERNEL_H_OVER_DX

__all__ = ["EVENT_LIMITS", "parse_deck_text", "read_deck"]

#: Most events that an interval keyword of ``output`` may ask for up to ``time stop``,
#: and what they are: files written (outputs, checkpoints) or rows of tracers.csv.  With
#: ``every`` at its limit, the default ``tracer_every = every/10`` is at its own.
EVENT_LIMITS = {"every": (100_000, "outputs"), "restart_every": (100_000, "checkpoints"),
                "tracer_every": (1_000_000, "tracer records"),
                "history_every": (1_000_000, "history rows")}

_NDIM = {name: ndim for name, (ndim, _) in GEOMETRIES.items()}


# ---------------------------------------------------------------- deck-wide checks

def _has_number(raw):
    """Return whether a raw statement carries a number."""
    positional = raw.section.positional
    if positional is not None and positional.kind == "text":
        return False
    tokens = raw.head + [t for pair in raw.pairs for t in pair.tokens]
    return any(NUMBER.fullmatch(token) for token in tokens)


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
        return validate_statement(raw, ctx).label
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
    return _NDIM[validate_statement(raw, ctx).label]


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
    resolution = singletons["resolution"].values
    if resolution["h_over_dx"] is None:
        resolution["h_over_dx"] = KERNEL_H_OVER_DX[singletons["hydro"].values["kernel"]]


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


# ---------------------------------------------------------------- entry points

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
    apply_overrides(raws, overrides)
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
        validated.append(validate_statement(raw, ctx))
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
