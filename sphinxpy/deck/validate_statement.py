"""One deck statement validated against its section of the keyword table: its label and
positional value, every ``key = value`` converted (:mod:`sphinxpy.deck.validate_values`),
the keywords a preset or a referenced statement fills in, the defaults, the required and
inapplicable keywords, and the section's exactly-one groups and increasing pairs.  Every
mistake is a :class:`~sphinxpy.errors.DeckError` naming file, line and keyword.
"""

import re

import numpy as np

from sphinxpy.deck.schema import applies
from sphinxpy.deck.syntax import Site, suggest
from sphinxpy.deck.validate_values import convert, default_value
from sphinxpy.deck.validated import Statement, format_value

__all__ = ["validate_statement"]

_LABEL = re.compile(r"[a-z_][a-z0-9_.+-]*")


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
        return label, {positional.name: convert(positional, head, site, ctx)}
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
                f"({low} = {format_value(lower)}, {high} = {format_value(upper)})")


def validate_statement(raw, ctx):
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
        values[param.name] = convert(param, pair.tokens, pair_site, ctx)
        sites[param.name] = pair_site
    filled = _apply_preset(section, values) | _inherit(section, values, ctx.get("statements", {}))
    for param in section.params:
        values.setdefault(param.name, default_value(param, ctx["ndim"]))
    _check_applies(section, values, sites, site, ctx["ndim"], filled)
    _check_constraints(section, values, sites, site)
    if section.positional and not section.label:
        label = values[section.positional.name]
    return Statement(section.name, label, values, raw.site.file,
                     raw.site.line, {key: (s.file, s.line) for key, s in sites.items()})
