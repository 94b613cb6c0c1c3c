"""``sphinxpy ensemble DECK --seeds N``: one deck over N flaw realisations, with statistics.

The deck runs once per damage seed (first_seed, first_seed + 1, ...), in parallel processes
where cores allow, without output files; the table of every seed with the mean and the
scatter of the fragment count, the largest fragment, the dust, the damaged mass and the spall
strength (from the deck's first tracer: the acoustic estimate rho0 c0 du/2 and, for a 1D
flyer deck, the exact-solution reading, or "n/a" with the reason) goes to standard output,
the same as CSV to
``<deck>_ensemble.csv`` and a plot to ``<deck>_ensemble.png`` (or ``--csv``, ``--png``).
"""

from __future__ import annotations

from pathlib import Path

from sphinxpy.cli.commands import UsageError


def add_parser(sub) -> None:
    """Register the ``ensemble`` subcommand on the subparsers ``sub`` of the command line."""
    helptext = ("run a deck over several flaw realisations (damage seeds) and report the "
                "fragments, damage and spall strength as mean and scatter")
    p = sub.add_parser("ensemble", help=helptext, description=helptext)
    p.add_argument("deck", help="input deck file (with a damage model)")
    p.add_argument("--seeds", type=int, default=8, metavar="N", help="realisations (default 8)")
    p.add_argument("--first-seed", type=int, default=1, metavar="S",
                   help="seed of the first realisation; the others follow (default 1)")
    p.add_argument("--processes", type=int, metavar="P",
                   help="parallel runs (default: one per core, at most one per seed)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a deck value, e.g. --set time.stop=2 (repeatable)")
    p.add_argument("--link", type=float, default=1.0, metavar="B",
                   help="fragment link length in units of (h_i + h_j)/2 (default 1)")
    p.add_argument("--damage-threshold", type=float, default=1.0, metavar="D",
                   help="particles of damage at or above this are dust (default 1)")
    p.add_argument("--csv", metavar="FILE", help="CSV of the table (default <deck>_ensemble.csv)")
    p.add_argument("--png", metavar="FILE", help="plot (default <deck>_ensemble.png)")
    p.set_defaults(func=cmd_ensemble)


def cmd_ensemble(args) -> int:
    """Run the ensemble; print the table, write the CSV and the PNG."""
    from sphinxpy.analysis.ensemble import format_table, plot_ensemble, run_ensemble, write_csv
    from sphinxpy.cli.commands import _load_deck
    deck_path = Path(args.deck)
    if args.seeds < 1:
        raise UsageError(f"--seeds must be at least 1, got {args.seeds}")
    if args.processes is not None and args.processes < 1:
        raise UsageError(f"--processes must be at least 1, got {args.processes}")
    if not args.link > 0:
        raise UsageError(f"--link must be positive, got {args.link:g}")
    deck = _load_deck(args.deck, args.set)            # one-line errors before any run
    if not any(st["damage"] != "none" for st in deck.materials.values()):
        raise UsageError(f"deck '{deck_path}' has no material with a damage model: every "
                         "seed would give the same run")
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    runs = run_ensemble(deck_path.read_text(), str(deck_path), seeds, args.processes,
                        args.link, args.damage_threshold, args.set)
    print(format_table(runs, deck_path.name))
    csv = Path(args.csv) if args.csv else deck_path.with_name(f"{deck_path.stem}_ensemble.csv")
    png = Path(args.png) if args.png else deck_path.with_name(f"{deck_path.stem}_ensemble.png")
    try:
        write_csv(csv, runs)
        plot_ensemble(png, runs, deck_path.name)
    except OSError as exc:
        raise UsageError(f"cannot write the ensemble files: {exc.strerror}") from None
    print(f"wrote {csv} and {png}")
    return 0
