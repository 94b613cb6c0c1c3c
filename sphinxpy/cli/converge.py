"""``sphinxpy converge``: a deck with a known answer at several resolutions, methods and
kernels; a table, a CSV file and a picture of the error against wall time with the observed
orders (:mod:`sphinxpy.analysis.convergence`, :mod:`sphinxpy.analysis.known_answers` and its
:mod:`sphinxpy.analysis.answers`).

The resolutions are particles per cm (1/dx); the deck's spacings are scaled to each (a body's
own dx with the deck's).  numpy and matplotlib are imported when the command runs.
"""

from __future__ import annotations

import sys
from pathlib import Path

from sphinxpy.cli.commands import UsageError, _load_deck


def add_parser(sub) -> None:
    """Register the ``converge`` subcommand on the subparsers ``sub`` of the command line."""
    from sphinxpy.kernels import KERNELS
    from sphinxpy.physics.method import METHODS
    helptext = ("run a deck with a known answer (ideal-gas shock tube: exact Riemann solution; "
                "1D plate impact: Hugoniot state; Noh implosion, planar, cylindrical or "
                "spherical in 1D, 2D, RZ or 3D: exact solution; 1D or 2D-strip elastic impact: "
                "wave speed c_L; bar in tension: Swegle growth rate) at several resolutions, "
                "methods and kernels; table and picture of the error against wall time with "
                "the observed orders")
    p = sub.add_parser("converge", help=helptext, description=helptext)
    p.add_argument("deck", help="input deck file")
    p.add_argument("--resolutions", type=float, nargs="+", required=True, metavar="N",
                   help="particles per cm (1/dx) of the deck's resolution, e.g. 400 800 1600")
    p.add_argument("--methods", nargs="+", choices=METHODS, metavar="METHOD",
                   help=f"methods to compare ({', '.join(METHODS)}; default: the deck's)")
    p.add_argument("--kernels", nargs="+", choices=tuple(KERNELS), metavar="KERNEL",
                   help=f"kernels to compare ({', '.join(KERNELS)}; default: the deck's)")
    p.add_argument("--h-over-dx", type=float, metavar="ETA",
                   help="smoothing length over spacing of every run (default: the deck's)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a deck value, e.g. --set time.stop=0.1 (repeatable)")
    p.add_argument("--output", "-o", metavar="DIR",
                   help="folder of convergence.md, .csv and .png (default: <deck>_converge)")
    p.add_argument("--quiet", "-q", action="store_true", help="no line per run")
    p.set_defaults(func=cmd_converge)


def cmd_converge(args) -> int:
    """Run the study; print the table; write the Markdown table, the CSV and the picture."""
    from sphinxpy.analysis import convergence
    from sphinxpy.analysis.known_answers import known_answer
    from sphinxpy.materials import MaterialTable
    if args.h_over_dx is not None and not args.h_over_dx > 0:
        raise UsageError(f"--h-over-dx must be positive, got {args.h_over_dx:g}")
    if min(args.resolutions) <= 0:
        raise UsageError(f"--resolutions must be positive particles per cm, got {args.resolutions}")
    deck = _load_deck(args.deck, args.set)
    answer = known_answer(deck, MaterialTable.from_deck(deck))
    out = Path(args.output) if args.output else Path(f"{Path(args.deck).stem}_converge")
    if out.exists() and not out.is_dir():
        raise UsageError(f"output '{out}' exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    print(f"{deck.path}: {answer.describe()}")

    def report(m):
        if not args.quiet:
            errors = ", ".join(f"{k} {v:.3e}" for k, v in m.errors.items())
            print(f"  {m.label}, 1/dx {m.resolution:g}: {m.particles} particles, {m.steps} "
                  f"steps, {m.wall:.3g} s: {errors}", flush=True)

    runs = convergence.study(deck, args.resolutions, args.methods or (None,),
                             args.kernels or (None,), args.h_over_dx, report)
    text = convergence.table(runs)
    print(text)
    (out / "convergence.md").write_text(f"{answer.describe()}\n\n{text}\n")
    convergence.write_csv(runs, out / "convergence.csv")
    png = convergence.plot(runs, out / "convergence.png", title=Path(args.deck).name)
    print(f"wrote {out / 'convergence.md'}, {out / 'convergence.csv'} and {png}",
          file=sys.stderr)
    return 0
