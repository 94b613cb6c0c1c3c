"""``sphinxpy materials [NAME]``: the material presets, and every constant of one with its
units and source.

    sphinxpy materials               # one line per preset
    sphinxpy materials ofhc_copper   # its constants, units and sources
"""

from __future__ import annotations

from sphinxpy.cli.commands import UsageError

__all__ = ["add_parser"]


def add_parser(sub) -> None:
    """Register the ``materials`` subcommand on the subparsers ``sub`` of the command line."""
    helptext = "list the material presets, or every constant of one with its source"
    p = sub.add_parser("materials", help=helptext, description=helptext)
    p.add_argument("name", nargs="?", help="a preset name: show its constants")
    p.set_defaults(func=cmd_materials)


def _unit(keyword: str) -> str:
    """The internal unit of a material keyword (from the deck schema)."""
    from sphinxpy.deck.schema import SECTIONS
    from sphinxpy.units import INTERNAL_UNITS
    param = SECTIONS["material"].param(keyword)
    unit = INTERNAL_UNITS[param.dimension] if param is not None else "1"
    return "" if unit == "1" else unit


def preset_lines(name: str) -> list[str]:
    """The lines of one preset: models, then each constant group with its source."""
    from sphinxpy.materials.library import preset
    try:
        p = preset(name)
    except KeyError as exc:
        raise UsageError(exc.args[0]) from None
    lines = [f"{p.name}: {p.doc}",
             f"  eos {p.eos}, strength {p.strength} (give strength = none to run it as a "
             "fluid)"]
    for group, sourced in p.constant_sets():
        mark = "" if sourced.verified else "  [not verified]"
        lines.append(f"  {group}{mark}")
        for key, value in sourced.values.items():
            lines.append(f"    {key:<12} {value:<14.6g} {_unit(key)}")
        lines.append(f"    source: {sourced.source}")
    return lines


def cmd_materials(args) -> int:
    from sphinxpy.materials.library import PRESETS
    if args.name:
        print("\n".join(preset_lines(args.name)))
        return 0
    print(f"{'preset':<17}{'rho0 g/cm^3':<13}{'eos':<12}{'strength':<15}description")
    for p in PRESETS.values():
        print(f"{p.name:<17}{p.density.values['rho0']:<13.6g}{p.eos:<12}{p.strength:<15}{p.doc}")
    print("constants and sources: sphinxpy materials NAME")
    return 0
