"""``sphinxpy fragments``: the fragments of a run as a table, a CSV file and a plot.

The input is a run folder (its last ``particles_<n>.vtp``, or the snapshot of
its ``.pvd`` series nearest ``--time``, or ``--file NAME`` inside it), one
``.vtp`` snapshot, a ``.pvd`` series (its last snapshot, or the one nearest
``--time``) or a ``restart_*.h5`` checkpoint.  Fragments are found by
:func:`sphinxpy.analysis.fragments.find_fragments`; the table goes to standard
output (and to ``--csv FILE``), the cumulative mass distribution N(>= m) to a
PNG picture beside the snapshot (or ``--png FILE``).  numpy, scipy and
matplotlib are imported when the command runs, not when the parser is built.
"""

from __future__ import annotations

import re
from pathlib import Path

from sphinxpy.cli.commands import UsageError

_SNAPSHOT = re.compile(r"particles_(\d+)\.vtp")
_SMALL_FRAGMENT = 10          # particles: fragments smaller than this are near the resolution limit
_SHOWN_FRACTION = 0.005       # materials below this mass fraction are left out of the table column


def add_parser(sub) -> None:
    """Register the ``fragments`` subcommand on the subparsers ``sub`` of the command line."""
    from sphinxpy.analysis.fragments import DEFAULT_DAMAGE_THRESHOLD, DEFAULT_LINK
    helptext = ("fragments of a run: connected sets of intact particles (friends of friends), "
                "as a table and a plot of the cumulative mass distribution")
    p = sub.add_parser("fragments", help=helptext, description=helptext)
    p.add_argument("input", metavar="RUN_OR_FILE",
                   help="a run folder, a particles_*.vtp, a .pvd series or a restart_*.h5 file")
    p.add_argument("--time", type=float, metavar="T",
                   help="snapshot of the run folder's or the .pvd's series nearest this time [us]")
    p.add_argument("--file", metavar="NAME",
                   help="snapshot file inside the run folder (.vtp or restart .h5)")
    p.add_argument("--link", type=float, default=DEFAULT_LINK, metavar="B",
                   help="link length b: particles closer than b (h_i + h_j)/2 are linked "
                        f"(default {DEFAULT_LINK:g})")
    p.add_argument("--damage-threshold", type=float, default=DEFAULT_DAMAGE_THRESHOLD,
                   metavar="D",
                   help="particles of damage at or above this are dust "
                        f"(default {DEFAULT_DAMAGE_THRESHOLD:g})")
    p.add_argument("--broken", metavar="FILE",
                   help="broken bonds: a text file of particle-id pairs, two integers a line "
                        "(default: those of a restart file)")
    p.add_argument("--csv", metavar="FILE", help="also write the table to this CSV file")
    p.add_argument("--png", metavar="FILE",
                   help="picture of the cumulative mass distribution "
                        "(default: <snapshot>_fragments.png beside the snapshot)")
    p.add_argument("--rows", type=int, default=20, metavar="N",
                   help="fragments shown on standard output, largest first (0: all; default 20)")
    p.set_defaults(func=cmd_fragments)


def cmd_fragments(args) -> int:
    """Find the fragments of the input; print the table, write the CSV and the PNG."""
    from sphinxpy.analysis.fragments import find_fragments, read_particles
    if not args.link > 0:
        raise UsageError(f"--link must be positive, got {args.link:g}")
    source = snapshot_path(Path(args.input), args.time, args.file)
    broken = read_broken_pairs(Path(args.broken)) if args.broken else None
    try:
        particles = read_particles(source)
        if broken is None:
            broken = particles.broken          # a restart file's own broken bonds
        frags = find_fragments(particles, args.link, args.damage_threshold, broken)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    print(format_table(particles, frags, args.rows, broken is not None))
    if args.csv:
        write_csv(Path(args.csv), particles, frags)
        print(f"wrote {args.csv}")
    png = Path(args.png) if args.png else source.with_name(f"{source.stem}_fragments.png")
    plot_cumulative_mass(png, particles, frags)
    print(f"wrote {png}")
    return 0


# ---------------------------------------------------------------- input

def snapshot_path(path: Path, time: float | None = None, file: str | None = None) -> Path:
    """The snapshot file that RUN_OR_FILE, ``--time`` [us] and ``--file`` designate."""
    if not path.exists():
        raise UsageError(f"'{path}' not found; give a run folder, a .vtp, a .pvd or a "
                         "restart_*.h5 file")
    if path.is_dir():
        if file is not None and time is not None:
            raise UsageError("give --time or --file, not both")
        if file is not None:
            target = path / file
            if not target.is_file():
                raise UsageError(f"'{target}' not found in the run folder '{path}'")
            return target
        return _series_entry(_series_of(path), time) if time is not None else _last_snapshot(path)
    if file is not None:
        raise UsageError("--file names a snapshot inside a run folder; give a folder with it")
    if path.suffix == ".pvd":
        return _series_entry(path, time)
    if time is not None:
        raise UsageError("--time picks a snapshot of a run folder or a .pvd series; "
                         f"'{path}' is a single snapshot")
    return path


def _series_of(folder: Path) -> Path:
    """The ``.pvd`` series of a run folder (``particles.pvd`` when there are several)."""
    series = sorted(folder.glob("*.pvd"))
    if not series:
        raise UsageError(f"run folder '{folder}' has no .pvd series to pick --time from")
    if len(series) > 1 and (folder / "particles.pvd").is_file():
        return folder / "particles.pvd"
    if len(series) > 1:
        raise UsageError(f"run folder '{folder}' has several .pvd series "
                         f"({', '.join(s.name for s in series)}); give one of them")
    return series[0]


def _series_entry(pvd: Path, time: float | None) -> Path:
    """The snapshot of series ``pvd`` nearest ``time`` [us] (the last one when None)."""
    from sphinxpy.io.vtkout import PvdSeries
    try:
        entries = PvdSeries.load(pvd).entries
    except (ValueError, OSError) as exc:
        raise UsageError(f"cannot read the series '{pvd}': {exc}") from None
    if not entries:
        raise UsageError(f"series '{pvd}' lists no snapshot")
    times = [t for t, _ in entries]
    pick = (len(entries) - 1 if time is None
            else min(range(len(entries)), key=lambda k: abs(times[k] - time)))
    target = pvd.parent / entries[pick][1]
    if not target.is_file():
        raise UsageError(f"snapshot '{target}' listed in '{pvd}' not found")
    return target


def _last_snapshot(folder: Path) -> Path:
    """The ``particles_<n>.vtp`` of the highest n in a run folder."""
    numbered = [(int(m.group(1)), p) for p in folder.iterdir()
                if (m := _SNAPSHOT.fullmatch(p.name))]
    if not numbered:
        raise UsageError(f"run folder '{folder}' holds no particles_<n>.vtp snapshot; "
                         "give a file with --file")
    return max(numbered)[1]


def read_broken_pairs(path: Path):
    """Broken bonds from a text file: ndarray (k, 2) of particle ids.

    One pair a line, separated by blanks or a comma; ``#`` starts a comment.
    """
    import numpy as np
    if not path.is_file():
        raise UsageError(f"broken-bond file '{path}' not found")
    lines = [line.split("#", 1)[0].replace(",", " ").split()
             for line in path.read_text().splitlines()]
    rows = [words for words in lines if words]
    bad = next((k for k, words in enumerate(rows) if len(words) != 2), None)
    if bad is not None:
        raise UsageError(f"broken-bond file '{path}': each line must hold two particle "
                         f"ids, got '{' '.join(rows[bad])}'")
    try:
        return np.array(rows, dtype=np.int64).reshape(-1, 2)
    except ValueError:
        raise UsageError(f"broken-bond file '{path}' holds a value that is not an "
                         "integer particle id") from None


# ---------------------------------------------------------------- output

def _material_text(fractions, names) -> str:
    """Materials of one fragment by mass fraction, e.g. ``steel 0.93, al 0.07``."""
    order = [k for k in sorted(range(len(names)), key=lambda k: -fractions[k])
             if fractions[k] >= _SHOWN_FRACTION]
    if len(order) == 1 and fractions[order[0]] > 1 - _SHOWN_FRACTION:
        return names[order[0]]
    return ", ".join(f"{names[k]} {fractions[k]:.2f}" for k in order) or "-"


def _cumulative_columns(frags):
    """N(>= m) and the mass fraction in fragments of mass >= m, at each fragment's m."""
    import numpy as np
    from sphinxpy.analysis.fragments import cumulative_mass_distribution
    mass = frags.fragments.mass                     # decreasing
    _, count = cumulative_mass_distribution(mass)
    return count, np.cumsum(mass)[count - 1] / frags.total_mass


def format_table(particles, frags, rows: int = 20, with_broken: bool = False) -> str:
    """The report printed by ``sphinxpy fragments``: header, table, caveat."""
    import numpy as np
    p, f, d = particles, frags.fragments, frags.dust
    axes = "xyz"[:p.ndim]
    total = frags.total_mass
    damage = ("damage from the file" if p.has_damage
              else "no damage array in the file: every particle intact")
    lines = [
        f"fragments of {p.source}  t = {p.time:.6g} us, {p.ndim}d, {p.n} particles",
        f"links: |r_ij| <= {frags.link:g} (h_i + h_j)/2 between particles of damage "
        f"< {frags.damage_threshold:g} ({damage})"
        + (f"; {frags.n_cut} links cut by broken bonds" if with_broken else ""),
        f"{len(f)} fragments; dust {d.count[0]} particles, "
        f"{100 * d.mass[0] / total:.4g} % of the total mass {total:.6g} g",
        ""]
    head = (f"{'fragment':>8} {'particles':>9} {'mass [g]':>11} {'mass frac':>9} "
            f"{'N(>=m)':>7} {'cum frac':>8} "
            + " ".join(f"{a + ' [cm]':>11}" for a in axes) + " "
            + " ".join(f"{'v' + a + ' [cm/us]':>11}" for a in axes)
            + f" {'damage':>6}  material")
    lines.append(head)
    count, cumulative = _cumulative_columns(frags)

    def row(name, group, k, n_ge, cum):
        vectors = " ".join(f"{c:11.4e}" for c in group.com[k, :p.ndim]) + " " + \
            " ".join(f"{c:11.4e}" for c in group.vcom[k, :p.ndim])
        return (f"{name:>8} {group.count[k]:9d} {group.mass[k]:11.4e} "
                f"{group.mass[k] / total:9.4f} {n_ge:>7} {cum:>8} {vectors} "
                f"{group.mean_damage[k]:6.3f}  "
                f"{_material_text(group.material_fraction[k], p.material_names)}")

    shown = len(f) if rows <= 0 else min(rows, len(f))
    lines += [row(str(k + 1), f, k, count[k], f"{cumulative[k]:.4f}") for k in range(shown)]
    if shown < len(f):
        lines.append(f"{'...':>8} {len(f) - shown} more fragments not shown "
                     "(--rows 0 shows all; --csv writes all)")
    if d.count[0]:
        lines.append(row("dust", d, 0, "-", "-"))
    small = int(np.count_nonzero(f.count < _SMALL_FRAGMENT))
    lines += ["", f"note: fragment counts mean something only when the particles far outnumber "
              f"the fragments ({p.n} particles, {len(f)} fragments, {small} of them of fewer "
              f"than {_SMALL_FRAGMENT} particles: those are at the resolution limit)"]
    return "\n".join(lines)


def write_csv(path: Path, particles, frags) -> None:
    """The table of every fragment and the dust as CSV, units in the column names."""
    import csv
    p, f, d = particles, frags.fragments, frags.dust
    axes = "xyz"[:p.ndim]
    count, cumulative = _cumulative_columns(frags)
    header = (["fragment", "particles", "mass_g", "mass_fraction", "n_at_least_mass",
               "cumulative_mass_fraction"] + [f"{a}_cm" for a in axes]
              + [f"v{a}_cm_per_us" for a in axes] + ["mean_damage"]
              + [f"mass_fraction_{name.replace(' ', '_')}" for name in p.material_names])

    def values(group, k):
        return ([int(group.count[k]), repr(float(group.mass[k])),
                 repr(float(group.mass[k] / frags.total_mass))],
                [repr(float(c)) for c in group.com[k, :p.ndim]]
                + [repr(float(c)) for c in group.vcom[k, :p.ndim]]
                + [repr(float(group.mean_damage[k]))]
                + [repr(float(c)) for c in group.material_fraction[k]])

    try:
        with open(path, "w", newline="") as out:
            writer = csv.writer(out)
            writer.writerow(header)
            for k in range(len(f)):
                first, rest = values(f, k)
                writer.writerow([k + 1] + first + [int(count[k]), repr(float(cumulative[k]))]
                                + rest)
            first, rest = values(d, 0)
            writer.writerow(["dust"] + first + ["", ""] + rest)
    except OSError as exc:
        raise UsageError(f"cannot write '{path}': {exc.strerror}") from None


def plot_cumulative_mass(png: Path, particles, frags) -> None:
    """PNG of N(>= m) against the fragment mass m [g], log-log, off screen."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from sphinxpy.analysis.fragments import cumulative_mass_distribution
    p, f = particles, frags.fragments
    fig = Figure(figsize=(7.0, 5.0), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    dust = frags.dust.mass[0] / frags.total_mass if frags.total_mass else 0.0
    ax.set_title(f"{p.source.name}, t = {p.time:.4g} us: {len(f)} fragments, "
                 f"dust {100 * dust:.3g} % of the mass\n"
                 f"links |r_ij| <= {frags.link:g} (h_i + h_j)/2, dust at damage >= "
                 f"{frags.damage_threshold:g}", fontsize=10)
    if len(f):
        m, count = cumulative_mass_distribution(f.mass)
        ax.step(m[::-1], count[::-1], where="pre", color="tab:blue")
        ax.plot(m, count, "o", color="tab:blue", markersize=3)
        one = float(np.median(p.m))
        for particles_, style in ((1, ":"), (_SMALL_FRAGMENT, "--")):
            ax.axvline(particles_ * one, color="grey", linestyle=style,
                       label=f"{particles_} particle{'s' if particles_ > 1 else ''} "
                             f"(median particle mass)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.legend(fontsize=8, loc="upper right")
    else:
        ax.text(0.5, 0.5, "no fragment: every particle is dust", ha="center",
                transform=ax.transAxes)
    ax.set_xlabel("fragment mass m [g]")
    ax.set_ylabel("number of fragments of mass >= m")
    ax.grid(True, which="both", alpha=0.3)
    try:
        fig.savefig(png)
    except OSError as exc:
        raise UsageError(f"cannot write '{png}': {exc.strerror}") from None
