"""Pictures and movies of particle snapshots, off-screen (no display needed).

A :class:`Snapshot` (positions, point fields, time, dimension, units) comes from a ``.vtp``
file, an entry of a ``.pvd`` series, a restart file, or a running simulation
(:func:`read_snapshot`, :func:`snapshot_of`).  :func:`render` draws one: 1D runs as a line
chart of the field against x, 2D and 3D runs as particles (spheres) coloured by it, with
the units on the axes and the colour bar.  :class:`PlotOptions` chooses the field and its
component (a tensor component, the von Mises value, a principal value, a vector component
or magnitude), the colour range, a log scale, the camera of a 3D picture and a slice
through it.  :func:`movie` renders every snapshot of a series into an animated GIF or PNG
with one colour range (via Pillow, which matplotlib brings; MP4 would need ffmpeg, which no
dependency provides).

pyvista (and VTK) are imported inside the functions that need them.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphinxpy.tensors import principal_values, von_mises

__all__ = ["PlotOptions", "Snapshot", "read_snapshot", "snapshot_of", "image", "png_bytes",
           "render", "movie", "values_of", "series_entries", "COMPONENTS"]

TENSOR = ("xx", "yy", "zz", "xy", "yz", "xz")
#: The components :class:`PlotOptions` accepts, by the kind of field.
COMPONENTS = {"scalar": (), "vector": ("x", "y", "z", "magnitude"),
              "tensor": TENSOR + ("von-mises", "max-principal", "mid-principal",
                                  "min-principal", "mean")}
VIEWS = ("xy", "xz", "yz", "iso")


@dataclass
class Snapshot:
    """One state of the particles, as a picture needs it.

    Attributes
    ----------
    points : ndarray (n, 3)
        Positions [cm] (zero beyond ``ndim``).
    fields : dict of str to ndarray
        Point fields, (n,) or (n, k).
    time : float
        [us].
    ndim : int
    units : dict of str to str
        Field name -> unit (``position`` -> cm); missing names have no unit known.
    """

    points: np.ndarray
    fields: dict
    time: float
    ndim: int
    units: dict = field(default_factory=dict)


@dataclass
class PlotOptions:
    """What a picture shows.

    Parameters
    ----------
    field : str
        Point field to colour by.
    component : str or None
        Of a tensor: xx ... xz, von-mises (default), max-/mid-/min-principal, mean; of a
        vector: x, y, z or magnitude (default).
    vmin, vmax : float or None
        Colour range (default: the data's), in the field's units.
    log : bool
        Logarithmic colour scale (1D: y axis); needs positive values.
    view : str or None
        Camera of a 3D picture: xy, xz, yz (looking along the third axis) or iso.
    slice : tuple (axis, value) or None
        A 3D picture shows only the particles within one smoothing length of the plane
        ``axis = value`` [cm] (axis x, y or z), seen along the axis.
    title : str or None
        Caption before ``t = <time>``.
    window_size : tuple of int
        Width and height [pixels].
    """

    field: str = "density"
    component: str | None = None
    vmin: float | None = None
    vmax: float | None = None
    log: bool = False
    view: str | None = None
    slice: tuple | None = None
    title: str | None = None
    window_size: tuple = (1280, 720)


# ---------------------------------------------------------------- reading

def _units_of(mesh) -> dict:
    if "UNITS" not in mesh.field_data:
        return {}
    pairs = (str(item).split(": ", 1) for item in mesh.field_data["UNITS"])
    return {p[0]: p[1] for p in pairs if len(p) == 2}


def _read_vtp(path: Path) -> Snapshot:
    import pyvista
    mesh = pyvista.read(path)
    fields = {name: np.asarray(mesh.point_data[name]) for name in mesh.point_data.keys()}
    ndim = int(mesh.field_data["NDIM"][0]) if "NDIM" in mesh.field_data else 3
    time = float(mesh.field_data["TIME"][0]) if "TIME" in mesh.field_data else 0.0
    return Snapshot(np.asarray(mesh.points, dtype=float), fields, time, ndim, _units_of(mesh))


def series_entries(pvd: Path) -> list[tuple[float, Path]]:
    """(time [us], file) of every snapshot of a ``.pvd`` series."""
    from sphinxpy.io.vtkout import PvdSeries
    series = PvdSeries.load(pvd)
    return [(t, series.directory / name) for t, name in series.entries]


def snapshot_of(state, materials, ndim: int) -> Snapshot:
    """The snapshot of a simulation's state (its VTK output fields and units)."""
    from sphinxpy.run.outputs import output_fields, output_units
    return Snapshot(state.x, output_fields(state, materials), state.t, ndim,
                    output_units(state, materials))


def _read_restart(path: Path) -> Snapshot:
    from sphinxpy import probes
    from sphinxpy.deck import parse_deck_text
    from sphinxpy.io.restart import read_restart
    from sphinxpy.materials import MaterialTable
    from sphinxpy.state import ParticleState
    data = read_restart(path)
    deck = parse_deck_text(data.deck_text, filename=data.deck_path or str(path))
    mats = MaterialTable.from_deck(deck)
    st = ParticleState(data.n_particles, packages=data.packages)
    for key, a in data.arrays.items():
        setattr(st, key, a)
    st.t = data.time
    st.p[...], st.cs[...] = probes.eos(mats, st.mat, st.rho, st.e)
    return snapshot_of(st, mats, data.ndim)


def read_snapshot(path, time: float | None = None, index: int | None = None) -> Snapshot:
    """The snapshot in a ``.vtp`` file, a restart ``.h5`` file or a ``.pvd`` series.

    Parameters
    ----------
    path : str or os.PathLike
    time : float, optional
        Of a series: the snapshot nearest this time [us].
    index : int, optional
        Of a series: the snapshot of this index (negative from the end; default -1).

    Raises
    ------
    ValueError
        For a file of another kind, an empty series or an index out of range.
    """
    path = Path(path)
    if path.suffix == ".pvd":
        entries = series_entries(path)
        if not entries:
            raise ValueError(f"series '{path}' lists no snapshot yet")
        if time is not None:
            k = int(np.argmin([abs(t - time) for t, _ in entries]))
        else:
            k = -1 if index is None else index
            if not -len(entries) <= k < len(entries):
                raise ValueError(f"series '{path}' has {len(entries)} snapshots; index {k} "
                                 "is out of range")
        return _read_vtp(entries[k][1])
    if path.suffix == ".vtp":
        return _read_vtp(path)
    if path.suffix in (".h5", ".prev") or path.name.endswith(".h5.prev"):
        return _read_restart(path)
    raise ValueError(f"cannot plot '{path}': give a .vtp or .pvd output or a restart .h5 file")


# ---------------------------------------------------------------- values

def values_of(snap: Snapshot, options: PlotOptions) -> tuple[np.ndarray, str]:
    """The scalar values a picture colours by, and their label with the unit.

    Raises
    ------
    ValueError
        For an unknown field or component (the message lists the valid ones).
    """
    name = options.field
    if name not in snap.fields:
        raise ValueError(f"field {name!r} not in the snapshot; available fields: "
                         f"{', '.join(sorted(snap.fields))}")
    a = np.asarray(snap.fields[name], dtype=float)
    kind = "scalar" if a.ndim == 1 else "tensor" if a.shape[1] == 6 else "vector"
    comp = options.component or {"scalar": None, "vector": "magnitude",
                                 "tensor": "von-mises"}[kind]
    if comp is not None and comp not in COMPONENTS[kind]:
        valid = ", ".join(COMPONENTS[kind]) or "none (a scalar)"
        raise ValueError(f"component {comp!r} does not apply to {kind} field {name!r}; "
                         f"valid: {valid}")
    unit = snap.units.get(name)
    if kind == "scalar":
        values, label = a, name
    elif kind == "vector":
        values = np.linalg.norm(a, axis=1) if comp == "magnitude" else a[:, "xyz".index(comp)]
        label = f"|{name}|" if comp == "magnitude" else f"{name}_{comp}"
    elif comp in TENSOR:
        values, label = a[:, TENSOR.index(comp)], f"{name}_{comp}"
    elif comp == "von-mises":
        values, label = von_mises(a), f"{name} (von Mises)"
    elif comp == "mean":
        values, label = a[:, :3].mean(axis=1), f"{name} (mean normal)"
    else:
        k = ("max-principal", "mid-principal", "min-principal").index(comp)
        values, label = principal_values(a)[:, k], f"{name} ({comp})"
    if options.log and not np.any(values > 0):
        raise ValueError(f"--log needs positive values; {label} has none")
    return values, (f"{label} [{unit}]" if unit and unit != "1" else label)


def _sliced(snap: Snapshot, options: PlotOptions) -> np.ndarray:
    """Mask of the particles a picture shows (all, or those near the slice plane)."""
    if options.slice is None or snap.ndim < 3:
        return np.ones(snap.points.shape[0], dtype=bool)
    axis, value = options.slice
    k = "xyz".index(axis)
    h = snap.fields.get("smoothing_length")
    width = (float(np.median(h)) if h is not None and h.size else
             float(np.ptp(snap.points, axis=0).prod() / max(snap.points.shape[0], 1)) ** (1 / 3))
    mask = np.abs(snap.points[:, k] - value) <= width
    if not mask.any():
        raise ValueError(f"no particle lies within {width:.3g} cm of the plane {axis} = "
                         f"{value:g} cm")
    return mask


# ---------------------------------------------------------------- drawing

def _caption(title, time):
    stamp = f"t = {time:.6g} us"
    return f"{title}    {stamp}" if title else stamp


def _point_size(n_points, window_size):
    """Sphere size [pixels]: smaller for many particles, 3 to 12."""
    return float(np.clip(0.5 * min(window_size) / np.sqrt(max(n_points, 1)), 3.0, 12.0))


def _line_plotter(snap, values, label, options):
    """Plotter holding a 2D chart of the values against x (1D runs)."""
    import pyvista
    x = snap.points[:, 0]
    order = np.argsort(x)
    unit = snap.units.get("position", "cm")
    chart = pyvista.Chart2D(x_label=f"x [{unit}]", y_label=label)
    chart.line(x[order], values[order], color="tab:blue", width=2.0)
    chart.scatter(x[order], values[order], color="tab:blue", size=4, style="o")
    chart.title = _caption(options.title, snap.time)
    chart.GetTitleProperties().SetFontSize(22)
    for axis in (chart.x_axis, chart.y_axis):
        axis.label_size = 20
        axis.tick_label_size = 14
    if options.log:
        chart.y_axis.log_scale = True
    if options.vmin is not None or options.vmax is not None:
        lo = options.vmin if options.vmin is not None else float(values.min())
        hi = options.vmax if options.vmax is not None else float(values.max())
        chart.y_range = [lo, hi]
    plotter = pyvista.Plotter(off_screen=True, window_size=list(options.window_size))
    plotter.add_chart(chart)
    return plotter


def _points_plotter(snap, values, label, options):
    """Plotter with the particles as spheres coloured by the values (2D and 3D runs)."""
    import pyvista
    mask = _sliced(snap, options)
    plotter = pyvista.Plotter(off_screen=True, window_size=list(options.window_size))
    clim = None
    if options.vmin is not None or options.vmax is not None:
        clim = [options.vmin if options.vmin is not None else float(values.min()),
                options.vmax if options.vmax is not None else float(values.max())]
    plotter.add_points(pyvista.PolyData(snap.points[mask]), scalars=values[mask],
                       render_points_as_spheres=True, clim=clim, log_scale=options.log,
                       point_size=_point_size(int(mask.sum()), options.window_size),
                       scalar_bar_args={"title": label, "vertical": False, "width": 0.6,
                                        "position_x": 0.2, "position_y": 0.04})
    caption = _caption(options.title, snap.time)
    if options.slice is not None and snap.ndim == 3:
        caption += f"    slice {options.slice[0]} = {options.slice[1]:g} cm"
    plotter.add_text(caption, position="upper_left", font_size=12)
    unit = snap.units.get("position", "cm")
    plotter.show_bounds(location="outer", xtitle=f"x [{unit}]", ytitle=f"y [{unit}]",
                        ztitle=f"z [{unit}]", grid=False)
    view = options.view
    if options.slice is not None and snap.ndim == 3:
        view = {"z": "xy", "y": "xz", "x": "yz"}[options.slice[0]]
    if snap.ndim == 2 or view == "xy":
        plotter.view_xy()
    elif view == "xz":
        plotter.view_xz()
    elif view == "yz":
        plotter.view_yz()
    elif view == "iso":
        plotter.view_isometric()
    return plotter


def image(snap: Snapshot, options: PlotOptions) -> np.ndarray:
    """The picture of a snapshot as an (height, width, 3) uint8 array."""
    import pyvista
    if options.view is not None and options.view not in VIEWS:
        raise ValueError(f"unknown view {options.view!r}; valid: {', '.join(VIEWS)}")
    values, label = values_of(snap, options)
    from sphinxpy.io.vtkout import quiet_vtk
    pyvista.OFF_SCREEN = True
    quiet_vtk()
    plotter = (_line_plotter if snap.ndim == 1 else _points_plotter)(snap, values, label,
                                                                      options)
    try:
        return np.asarray(plotter.screenshot(None, return_img=True))
    finally:
        plotter.close()


def png_bytes(pixels: np.ndarray) -> bytes:
    """The PNG file of an (height, width, 3) uint8 picture."""
    from PIL import Image
    buffer = io.BytesIO()
    Image.fromarray(pixels).save(buffer, format="PNG")
    return buffer.getvalue()


def render(snap: Snapshot, png, options: PlotOptions | None = None) -> Path:
    """Render a snapshot to a PNG picture (written atomically); return its path."""
    from sphinxpy.io.vtkout import write_atomic
    return write_atomic(png, png_bytes(image(snap, options or PlotOptions())))


def movie(pvd, target, options: PlotOptions | None = None, fps: float = 5.0) -> Path:
    """Render every snapshot of a ``.pvd`` series into an animated ``.gif`` or ``.png``.

    Without a colour range in ``options`` the frames share the range of all snapshots.

    Raises
    ------
    ValueError
        For another movie format, or an empty series.
    """
    from PIL import Image

    from sphinxpy.io.vtkout import write_atomic
    target, options = Path(target), options or PlotOptions()
    if target.suffix not in (".gif", ".png"):
        raise ValueError(f"movie '{target}': give a .gif or .png (animated) file; MP4 needs "
                         "ffmpeg, which sphinxpy does not depend on")
    entries = series_entries(Path(pvd))
    if not entries:
        raise ValueError(f"series '{pvd}' lists no snapshot yet")
    if options.vmin is None or options.vmax is None:
        ranges = [values_of(_read_vtp(path), options)[0] for _, path in entries]
        lo = min(float(v.min()) for v in ranges)
        hi = max(float(v.max()) for v in ranges)
        options = PlotOptions(**{**options.__dict__, "vmin": options.vmin if options.vmin
                                 is not None else lo, "vmax": options.vmax
                                 if options.vmax is not None else hi})
    frames = [Image.fromarray(image(_read_vtp(path), options)) for _, path in entries]
    buffer = io.BytesIO()
    frames[0].save(buffer, format=target.suffix[1:].upper(), save_all=True,
                   append_images=frames[1:], duration=int(1000 / fps), loop=0)
    return write_atomic(target, buffer.getvalue())
