"""Command-line overrides of a deck (``sphinxpy run deck --set time.stop=0.1``): each
``section.key=value`` (of a singleton section) or ``section.<label or n>.key=value`` (of a
repeatable one) replaces or adds a ``key = value`` pair of the raw statement it addresses,
before validation.  A malformed override or one that addresses no statement is a
:class:`~sphinxpy.errors.DeckError` of the file :data:`COMMAND_LINE`, line = its number.
"""

from sphinxpy.deck.syntax import TOKEN, Raw, Site, section_of, split_pairs, suggest

__all__ = ["COMMAND_LINE", "apply_overrides"]

#: How messages name the command line, as the file of an override.
COMMAND_LINE = "<command line>"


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


def apply_overrides(raws, overrides):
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
