"""The ``sphinxpy`` command line: run, restart, check, info, plot, materials, write-deck,
fragments, ensemble, converge.

User mistakes (a bad deck, a missing file, an output folder that would be
overwritten, an unusable restart file) and output folders or files that cannot
be written (a full disk keeps the last good checkpoint) print one clear message
and exit with status 2; a run that fails (bad state, time-step collapse) prints its
diagnostic and exits with status 3; a run stopped by SIGINT, SIGTERM or a STOP
file writes a checkpoint and exits with status 4.  No traceback reaches the
user for any of them.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import warnings
from pathlib import Path

# The core's OpenMP threads do the heavy work; numpy's BLAS threads would only
# spin beside them and take cores away (seen in profiles), so a run uses one
# unless the user asks otherwise.  Set before numpy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from sphinxpy import __version__  # noqa: E402
from sphinxpy.errors import SetupWarning, SphinxError  # noqa: E402

EXIT_USAGE, EXIT_RUN_FAILED, EXIT_INTERRUPTED = 2, 3, 4


class UsageError(SphinxError):
    """A user mistake on the command line (not in a deck)."""


def _load_deck(path: str, overrides=()):
    from sphinxpy.deck import read_deck
    if not Path(path).exists():
        raise UsageError(f"deck file '{path}' not found")
    return read_deck(path, overrides)       # names a folder or an unreadable file


def _output_dir(deck, args):
    """The run folder of a new run, made and emptied (only of sphinxpy's files, with --force)."""
    from sphinxpy.io.runfolder import RunFolder
    folder = RunFolder(args.output if args.output else deck.section("output")["directory"])
    for note in folder.make() + folder.clear(args.force):
        print(f"sphinxpy: {note}", file=sys.stderr)
    return folder


def list_candidates(ndim: int, controls) -> float:
    """Neighbour-list entries per interior particle of a lattice [1].

    The list holds every j closer than (R/2)(1 + skin)(h_i + h_j) (neigh_cells.f90), R the
    kernel's support in units of h: on a lattice with h = h_factor dx, the lattice points of
    the ball of radius R h_factor (1 + skin) dx, less the particle itself (within 10% of the
    lattice count, which steps as lattice shells enter the ball; tests/cli/test_cli.py).
    """
    from math import pi
    from sphinxpy.kernels import constants
    radius = constants(controls.kernel, ndim).support * controls.h_factor * (1.0 + controls.skin)
    ball = {1: 2.0 * radius, 2: pi * radius**2, 3: 4.0 / 3.0 * pi * radius**3}[ndim]
    return ball - 1.0


def memory_estimate(n: int, ndim: int, packages=(), controls=None) -> int:
    """Bytes a run of n particles needs: state arrays (twice: the run driver keeps a copy of
    the state of each call of the core, to go back to the last good step of a failed one),
    neighbour lists, the packages' scratch.

    ``packages``: the optional packages the run uses; ``controls``: its
    :class:`sphinxpy.core.Controls` (defaults when None), which the scratch and the list's
    length (kernel, h_factor, skin) depend on.  The list costs 4 bytes per entry, and as much
    again while it is built (the own lists of neigh_cells.f90), plus 12 bytes of offsets and
    counts per particle.
    """
    from sphinxpy.core import Controls
    from sphinxpy.physics import layout
    from sphinxpy.state import ParticleState
    controls = controls or Controls(ndim=ndim)
    lay = layout(packages)
    scratch = sum(p.scratch_bytes(ndim, controls) for p in lay.packages
                  if p.scratch_bytes is not None and lay.is_active(p))
    per_particle = (2 * ParticleState.bytes_per_particle(packages)
                    + 2 * 4 * list_candidates(ndim, controls) + 12
                    + scratch)
    return int(n * per_particle)


def cmd_check(args) -> int:
    # Counts particles from their positions alone: no state arrays are allocated, so a
    # deck of millions of particles is checked in seconds.
    from sphinxpy import bodies
    from sphinxpy.core import Controls
    from sphinxpy.materials import MaterialTable
    from sphinxpy.physics import active_packages
    from sphinxpy.run import event_times
    from sphinxpy.run.setup import check_body_states, density_notes
    deck = _load_deck(args.deck, args.set)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SetupWarning)
        mats = MaterialTable.from_deck(deck)
    notes = [str(w.message) for w in caught] + density_notes(deck, mats)
    tm, hydro, visc = deck.section("time"), deck.section("hydro"), deck.section("viscosity")
    parts, body_lines = bodies.checked_bodies(deck)
    check_body_states(deck, mats, parts)
    n = sum(bp.x.shape[0] for _, bp in parts)
    print(f"deck        {deck.path}")
    print(f"title       {deck.section('title').label}")
    print(f"geometry    {deck.section('geometry')['dimension']}, method "
          f"{deck.section('method').label}")
    print(f"particles   {n}  ({len(deck.bodies)} bodies, {len(mats)} materials)")
    print("\n".join(body_lines))
    for name, eos, model in zip(mats.names, mats.models("eos"), mats.models("strength")):
        print(f"  material  {name}: eos {eos}, strength {model}")
    print(f"physics     density {hydro['density']}, smoothing {hydro['smoothing']}, "
          f"viscosity alpha {visc['alpha']} beta {visc['beta']}"
          f"{' + Balsara switch' if visc['balsara'] else ''}")
    print(f"time        stop {tm['stop']:g} us, cfl {tm['cfl']:g}, "
          f"{len(event_times(deck, 'every'))} outputs")
    packages = active_packages(deck, mats)
    memory = memory_estimate(n, deck.ndim, packages, Controls.from_deck(deck))
    print(f"packages    {', '.join(sorted(packages)) or 'none beyond hydrodynamics'}")
    print(f"memory      about {memory / 2**20:.1f} MiB")
    for note in notes:
        print(f"warning     {note}")
    return 0


def _execute(sim, folder, args, resume: bool) -> int:
    """Run a simulation into its folder; report failures and interruptions."""
    from sphinxpy.io.restart import latest_restart
    from sphinxpy.run import RunFailure, RunInterrupted
    out = folder.path
    try:
        sim.run(folder, progress=not args.quiet, resume=resume)
    except RunFailure as failure:
        print(f"sphinxpy: {failure}", file=sys.stderr)
        written = [name for name in ("particles_failed.vtp", "restart_failed.h5", "failure.txt")
                   if (out / name).exists()]
        print(f"sphinxpy: last state written to {out} ({', '.join(written)})", file=sys.stderr)
        return EXIT_RUN_FAILED
    except RunInterrupted as stop:
        last = latest_restart(out)
        print(f"\nsphinxpy: stopped at t = {sim.state.t:.6g} us ({stop}); checkpoint "
              f"{last}; continue with: sphinxpy restart {last}", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(sim.summary)
    return 0


def cmd_run(args) -> int:
    from sphinxpy.run import Simulation
    deck = _load_deck(args.deck, args.set)
    folder = _output_dir(deck, args)
    sim = Simulation(deck)
    code = _execute(sim, folder, args, resume=False)
    if code == 0 and args.picture:
        from sphinxpy.io import plotting
        snap = plotting.snapshot_of(sim.state, sim.materials, deck.ndim)
        try:
            folder.record("final.png")
            png = plotting.render(snap, folder.path / "final.png", plotting.PlotOptions(
                field=args.field, title=deck.section("title").label))
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        print(f"wrote {png}")
    return code


def cmd_restart(args) -> int:
    from sphinxpy.deck import parse_deck_text
    from sphinxpy.io.restart import RestartError, read_restart_or_earlier, restore
    from sphinxpy.io.runfolder import RunFolder
    from sphinxpy.run import Simulation
    try:
        data, note = read_restart_or_earlier(args.file)
    except RestartError as exc:
        raise UsageError(str(exc)) from None
    if note:
        print(f"sphinxpy: warning: {note}", file=sys.stderr)
    for notice in data.notes:
        print(f"sphinxpy: notice: {notice}", file=sys.stderr)
    src = data.path
    overrides = list(args.set) + ([f"time.stop={args.stop!r} us"] if args.stop is not None else [])
    deck = parse_deck_text(data.deck_text, filename=data.deck_path or str(src),
                           overrides=overrides)
    with warnings.catch_warnings():     # the run's set-up warned; the restore replaces it
        warnings.simplefilter("ignore")
        sim = Simulation(deck)
    try:
        restore(sim, data)
    except RestartError as exc:
        raise UsageError(str(exc)) from None
    if sim.state.t >= deck.section("time")["stop"]:
        raise UsageError(f"restart time {sim.state.t:.6g} us is at or past the stop time "
                         f"{deck.section('time')['stop']:.6g} us; give a later one with --stop")
    folder = RunFolder(args.output if args.output else src.parent)
    return _execute(sim, folder, args, resume=True)


def cmd_write_deck(args) -> int:
    from sphinxpy.deck.docs import complete_deck
    text = complete_deck(ndim=args.ndim)
    if args.file:
        Path(args.file).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def cmd_info(args) -> int:
    import numpy
    from sphinxpy import core
    print(f"sphinxpy    {__version__}")
    print(f"python      {platform.python_version()} ({sys.executable})")
    print(f"numpy       {numpy.__version__}")
    print(f"platform    {platform.platform()}, {os.cpu_count()} cpus")
    print(f"openmp      {core.threads()} threads (OMP_NUM_THREADS="
          f"{os.environ.get('OMP_NUM_THREADS', 'unset')}, OMP_WAIT_POLICY="
          f"{os.environ.get('OMP_WAIT_POLICY', 'unset')})")
    print(f"compiler    {core.build_info()}")
    return 0


class _Parser(argparse.ArgumentParser):
    """An argument parser whose mistakes are one line (no usage block), exit status 2."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}; see '{self.prog} --help'\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="sphinxpy", description="Smooth particle hydrodynamics for solids under shock.")
    parser.add_argument("--version", action="version", version=f"sphinxpy {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def deck_command(name, helptext, func):
        p = sub.add_parser(name, help=helptext, description=helptext)
        p.add_argument("deck", help="input deck file")
        p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                       help="override a deck value, e.g. --set time.stop=0.1 (repeatable)")
        p.set_defaults(func=func)
        return p

    run = deck_command("run", "run a deck to its stop time", cmd_run)
    run.add_argument("--output", "-o", help="output folder (default: the deck's output directory)")
    run.add_argument("--force", action="store_true",
                     help="replace an earlier run's files (only files sphinxpy wrote)")
    run.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    run.add_argument("--picture", action="store_true", help="render final.png of the last output")
    run.add_argument("--field", default="density", help="field coloured in the picture")
    deck_command("check", "parse and validate a deck; print what the run will be", cmd_check)

    rs = sub.add_parser("restart", help="continue a run from a restart checkpoint")
    rs.add_argument("file", help="a restart_*.h5 checkpoint, or a run folder (its newest one)")
    rs.add_argument("--stop", type=float, help="new stop time [us]")
    rs.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="change a deck value that does not alter the particles, "
                         "e.g. --set output.every=0.01")
    rs.add_argument("--output", "-o", help="output folder (default: the checkpoint's folder)")
    rs.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    rs.set_defaults(func=cmd_restart)

    wd = sub.add_parser("write-deck", help="print a complete commented deck with every keyword")
    wd.add_argument("file", nargs="?", help="write to this file instead of standard output")
    wd.add_argument("--ndim", type=int, choices=(1, 2, 3), default=3)
    wd.set_defaults(func=cmd_write_deck)

    info = sub.add_parser("info", help="versions, compiler, flags and OpenMP threads")
    info.set_defaults(func=cmd_info)

    from sphinxpy.cli import converge, ensemble, fragments, materials, plot
    for module in (plot, materials, fragments, ensemble, converge):
        module.add_parser(sub)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings (overlapping bodies, a density off its material's) as one line each."""
    print(f"sphinxpy: warning: {message}", file=sys.stderr if file is None else file)


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    shown, warnings.showwarning = warnings.showwarning, _show_warning
    try:
        return args.func(args)
    except SphinxError as exc:
        print(f"sphinxpy: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("sphinxpy: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:            # output piped into `head` and the like
        sys.stdout = open(os.devnull, "w")
        return 0
    finally:
        warnings.showwarning = shown
