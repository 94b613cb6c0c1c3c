"""``sphinxpy plot``: a picture (or a movie) of a run's output, a series or a restart file.

    sphinxpy plot run/particles.pvd --field pressure --log --png p.png
    sphinxpy plot run/restart_00001200.h5 --field stress --component xx --range=-0.1,0.1
    sphinxpy plot run/particles.pvd --slice z=0 --movie run.gif

pyvista is imported when the command runs, not when the parser is built.
"""

from __future__ import annotations

from pathlib import Path

from sphinxpy.cli.commands import UsageError

__all__ = ["add_parser"]


def _slice(text: str) -> tuple[str, float]:
    """``z=0.1`` -> ('z', 0.1)."""
    axis, eq, value = text.partition("=")
    try:
        if eq and axis.strip() in ("x", "y", "z"):
            return axis.strip(), float(value)
    except ValueError:
        pass
    raise UsageError(f"--slice '{text}' must look like AXIS=VALUE with axis x, y or z and the "
                     "value in cm (e.g. --slice z=0.1)")


def _range(text: str) -> tuple[float, float]:
    """``-1e-3,1e-3`` -> (-0.001, 0.001), MIN below MAX."""
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise UsageError(f"--range '{text}' must be MIN,MAX (e.g. --range=-1e-3,1e-3)") from None
    if not lo < hi:
        raise UsageError(f"--range {lo:g},{hi:g}: MIN must be below MAX")
    return lo, hi


def add_parser(sub) -> None:
    """Register the ``plot`` subcommand on the subparsers ``sub`` of the command line."""
    from sphinxpy.io.plotting import COMPONENTS, VIEWS
    helptext = "render a .vtp output, a .pvd series or a restart file to a PNG (or a movie)"
    p = sub.add_parser("plot", help=helptext, description=helptext)
    p.add_argument("file", help="a particles_*.vtp, a particles.pvd or a restart_*.h5 file")
    p.add_argument("--field", default="density", help="field to colour by (default density)")
    components = sorted({c for cs in COMPONENTS.values() for c in cs})
    p.add_argument("--component", choices=components, metavar="C",
                   help="of a tensor: xx yy zz xy yz xz, von-mises (default), max-principal, "
                        "mid-principal, min-principal, mean; of a vector: x y z, magnitude "
                        "(default)")
    p.add_argument("--range", metavar="MIN,MAX",
                   help="colour range in the field's units (--range=-1e-3,1e-3 when MIN is "
                        "negative)")
    p.add_argument("--log", action="store_true", help="logarithmic colour scale")
    p.add_argument("--view", choices=VIEWS, help="camera of a 3D picture (default: VTK's)")
    p.add_argument("--slice", metavar="AXIS=VALUE",
                   help="3D: only the particles within a smoothing length of a plane [cm]")
    p.add_argument("--time", type=float, metavar="T",
                   help="of a series: the snapshot nearest this time [us] (default the last)")
    p.add_argument("--index", type=int, metavar="K", help="of a series: snapshot K")
    p.add_argument("--png", help="picture file (default: FILE with .png)")
    p.add_argument("--movie", metavar="OUT",
                   help="of a series: an animated .gif or .png of every snapshot")
    p.add_argument("--fps", type=float, default=5.0, help="frames per second of the movie")
    p.add_argument("--title", help="title text")
    p.set_defaults(func=cmd_plot)


def cmd_plot(args) -> int:
    from sphinxpy.errors import RestartError
    from sphinxpy.io import plotting
    src = Path(args.file)
    if not src.is_file():
        raise UsageError(f"file '{src}' not found")
    vmin, vmax = _range(args.range) if args.range else (None, None)
    options = plotting.PlotOptions(
        field=args.field, component=args.component, log=args.log, view=args.view,
        slice=_slice(args.slice) if args.slice else None, title=args.title, vmin=vmin,
        vmax=vmax)
    try:
        if args.movie:
            if src.suffix != ".pvd":
                raise UsageError(f"--movie needs a .pvd series, not '{src}'")
            out = plotting.movie(src, args.movie, options, fps=args.fps)
        else:
            snap = plotting.read_snapshot(src, time=args.time, index=args.index)
            out = plotting.render(snap, Path(args.png) if args.png else src.with_suffix(".png"),
                                  options)
    except (ValueError, RestartError) as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"cannot write the picture: {exc}") from None
    print(f"wrote {out}")
    return 0
