"""VTK output of SPH particle data for ParaView.

Holds :func:`write_vtp` and :func:`read_vtp` (one VTK XML PolyData ``.vtp``
snapshot per output time, one vertex per particle, fields as point data) and
:class:`PvdSeries` (the ``.pvd`` collection file that lists the snapshots
with their times, so ParaView opens a run as one time series).  Pictures of
snapshots are made by :mod:`sphinxpy.io.plotting`.

Conventions
-----------
* Positions are ``(n, 3)`` float64 arrays; for 1D and 2D runs the unused
  coordinates are zero.
* Scalars are ``(n,)``, vectors ``(n, 3)``, symmetric tensors ``(n, 6)`` in
  Voigt order ``xx, yy, zz, xy, yz, xz``.  That is the order in which
  ParaView reads a 6-component array as a symmetric tensor (XX, YY, ZZ, XY,
  YZ, XZ); the components are also named so in the file.
* The simulation time [us] is stored as field data ``TIME`` and ``TimeValue``
  (1-element float64 arrays, both recognised by ParaView), the number of
  space dimensions as field data ``NDIM``, and the units of the point arrays as
  the string array ``UNITS`` (``"density: g/cm^3"``, ...) with ``TIME_UNIT``.
* Every file is written atomically: into a temporary file in the target
  directory, then moved over the target with :func:`os.replace`, so a run
  killed mid-write never leaves a truncated file.  A snapshot is serialised in
  memory and written by Python, so a failed write is an ``OSError``.

pyvista (and VTK) are imported inside the functions that need them, so that
importing :mod:`sphinxpy` stays cheap.

References
----------
VTK file formats (XML PolyData, ``.pvd`` collections):
https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html
ParaView reader conventions for ``TimeValue`` field data and symmetric
tensor component order: https://docs.paraview.org/
"""

import os
import uuid
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np


TENSOR_COMPONENTS = ("XX", "YY", "ZZ", "XY", "YZ", "XZ")
"""Component names (and order) of 6-component symmetric tensor arrays."""


def _temporary(path):
    """The temporary name a write of ``path`` uses (same folder and suffix)."""
    path = Path(path)
    return path.with_name(f".{path.stem}.{uuid.uuid4().hex}.tmp{path.suffix}")


def _atomic_write(path, write):
    """Call ``write(tmp_path)`` and move the result onto ``path`` atomically.

    The temporary file lives in the same directory (so ``os.replace`` is an
    atomic rename) and keeps the suffix of ``path`` (writers pick the format
    from it).  It is removed if ``write`` fails.
    """
    path = Path(path)
    tmp = _temporary(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def write_atomic(path, data: bytes):
    """Write ``data`` to ``path`` atomically (a temporary file, flushed, then renamed).

    Python does the writing, so a full disk or a vanished folder is an ``OSError``
    (the VTK writers abort the process on a full disk).
    """
    def write(tmp):
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
    return _atomic_write(path, write)


def _check_positions(positions, ndim):
    """Return positions as an ``(n, 3)`` float64 array; validate ``ndim``."""
    if ndim not in (1, 2, 3):
        raise ValueError(f"ndim must be 1, 2 or 3, got {ndim!r}")
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(
            f"positions must have shape (n, 3), got {positions.shape}")
    if np.any(positions[:, ndim:] != 0.0):
        raise ValueError(
            f"ndim = {ndim} but coordinates {ndim}..2 are not all zero")
    return positions


def _check_field(name, values, n_points):
    """Return ``values`` as an array of shape ``(n,)`` or ``(n, k)``."""
    values = np.asarray(values)
    if not (isinstance(name, str) and name):
        raise ValueError(f"field names must be non-empty strings, got {name!r}")
    if values.ndim not in (1, 2) or values.shape[0] != n_points:
        raise ValueError(
            f"field {name!r} must have shape ({n_points},) or "
            f"({n_points}, k), got {values.shape}")
    return values


def _name_tensor_components(mesh, name):
    """Label the components of a 6-component array XX, YY, ZZ, XY, YZ, XZ."""
    array = mesh.GetPointData().GetArray(name)
    for i, component in enumerate(TENSOR_COMPONENTS):
        array.SetComponentName(i, component)


def _mesh(positions, fields, time, ndim, units=None):
    """The pyvista PolyData of one snapshot (see :func:`write_vtp`)."""
    import pyvista

    positions = _check_positions(positions, ndim)
    n_points = positions.shape[0]
    checked = {name: _check_field(name, values, n_points)
               for name, values in fields.items()}
    mesh = pyvista.PolyData(positions)
    for name, values in checked.items():
        mesh.point_data[name] = values
        if values.ndim == 2 and values.shape[1] == len(TENSOR_COMPONENTS):
            _name_tensor_components(mesh, name)
    mesh.field_data["TIME"] = np.array([time], dtype=np.float64)
    mesh.field_data["TimeValue"] = np.array([time], dtype=np.float64)
    mesh.field_data["NDIM"] = np.array([ndim], dtype=np.int32)
    if units:
        listed = {"position": units.get("position", "cm"), **units}
        mesh.field_data["UNITS"] = np.array([f"{name}: {unit}" for name, unit in listed.items()
                                             if name in checked or name == "position"])
        mesh.field_data["TIME_UNIT"] = np.array([units.get("time", "us")])
    return mesh


def vtp_bytes(positions, fields, time, ndim, units=None) -> bytes:
    """One particle snapshot as the bytes of a compressed binary ``.vtp`` file.

    Parameters are those of :func:`write_vtp`.
    """
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    writer = vtkXMLPolyDataWriter()        # the settings of pyvista's save(binary, zlib)
    writer.SetInputData(_mesh(positions, fields, time, ndim, units))
    writer.SetWriteToOutputString(True)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    writer.Write()
    return writer.GetOutputString().encode("latin-1")


def write_vtp(path, positions, fields, time, ndim, units=None):
    """Write one particle snapshot as a compressed binary ``.vtp`` file.

    Parameters
    ----------
    path : str or pathlib.Path
        Target file; its directory must exist.  Written atomically.
    positions : array_like, shape (n, 3)
        Particle positions [cm]; coordinates beyond ``ndim`` must be zero.
    fields : dict of str to array_like
        Point data, each of shape ``(n,)`` (scalar), ``(n, 3)`` (vector),
        ``(n, 6)`` (symmetric tensor, Voigt order xx, yy, zz, xy, yz, xz) or
        ``(n, k)``; units are those of the arrays given (cm-g-us in sphinxpy).
    time : float
        Simulation time of the snapshot [us]; stored as field data ``TIME``
        and ``TimeValue``.
    ndim : int
        Number of space dimensions of the run (1, 2 or 3); stored as field
        data ``NDIM``.
    units : dict of str to str, optional
        Field name -> unit (and ``position``, ``time``, default cm and us); stored as
        the field-data string arrays ``UNITS`` (``"density: g/cm^3"``, ...) and
        ``TIME_UNIT``.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ValueError
        On arrays of the wrong shape or non-zero unused coordinates.
    OSError
        If the file cannot be written.
    """
    return write_atomic(path, vtp_bytes(positions, fields, time, ndim, units))


def read_vtp(path):
    """Read a snapshot written by :func:`write_vtp`.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.vtp`` file.

    Returns
    -------
    positions : numpy.ndarray, shape (n, 3)
        Particle positions [cm].
    fields : dict of str to numpy.ndarray
        Point data arrays, shapes ``(n,)`` or ``(n, k)``.
    time : float
        Simulation time [us] (field data ``TIME``).
    """
    import pyvista

    mesh = pyvista.read(Path(path))
    fields = {name: np.array(mesh.point_data[name])
              for name in mesh.point_data.keys()}
    return (np.array(mesh.points, dtype=np.float64), fields,
            float(mesh.field_data["TIME"][0]))


def _read_pvd_entries(pvd_path):
    """Parse the ``(time, file)`` entries of a ``.pvd`` collection file."""
    try:
        root = ET.parse(pvd_path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{pvd_path} is not valid XML: {exc}") from exc
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise ValueError(f"{pvd_path} is not a VTK Collection (.pvd) file")
    return [(float(ds.get("timestep")), ds.get("file"))
            for ds in root.iter("DataSet")]


def _write_pvd(path, entries):
    """Write a ``.pvd`` collection listing ``entries`` atomically."""
    root = ET.Element("VTKFile", type="Collection", version="0.1",
                      byte_order="LittleEndian")
    collection = ET.SubElement(root, "Collection")
    for time, file in entries:
        ET.SubElement(collection, "DataSet", timestep=repr(time), group="",
                      part="0", file=file)
    tree = ET.ElementTree(root)
    ET.indent(tree)
    _atomic_write(path, lambda tmp: tree.write(tmp, encoding="utf-8",
                                               xml_declaration=True))


class PvdSeries:
    """The ``<name>.pvd`` collection file of a run's snapshots.

    Opening a series whose ``.pvd`` already exists keeps its entries (for a
    restarted run, follow with :meth:`truncate_after`).  The file is
    rewritten atomically on every change, so it is valid at all times.

    Parameters
    ----------
    directory : str or pathlib.Path
        Directory of the ``.pvd`` file; snapshot file names are stored
        relative to it.
    name : str
        Base name of the series; the file is ``directory / (name + '.pvd')``.

    Raises
    ------
    ValueError
        If an existing ``.pvd`` file cannot be parsed.
    """

    def __init__(self, directory, name):
        self.directory = Path(directory)
        self.path = self.directory / f"{name}.pvd"
        self._entries = (_read_pvd_entries(self.path) if self.path.exists()
                         else [])

    @classmethod
    def load(cls, pvd_path):
        """Open the existing series stored in ``pvd_path``.

        Parameters
        ----------
        pvd_path : str or pathlib.Path
            An existing ``.pvd`` file.

        Returns
        -------
        PvdSeries
        """
        pvd_path = Path(pvd_path)
        if not pvd_path.is_file():
            raise FileNotFoundError(f"no .pvd file at {pvd_path}")
        return cls(pvd_path.parent, pvd_path.stem)

    @property
    def entries(self):
        """list of (float, str): ``(time [us], relative file name)``."""
        return list(self._entries)

    def __len__(self):
        return len(self._entries)

    def add(self, time, vtp_path):
        """Append a snapshot and rewrite the ``.pvd`` file.

        Parameters
        ----------
        time : float
            Simulation time of the snapshot [us]; not earlier than the last
            entry.  An entry with the same time is replaced (a restarted
            run re-writing its restart snapshot).
        vtp_path : str or pathlib.Path
            The snapshot file (absolute, or relative to the working
            directory); stored relative to the series directory.

        Raises
        ------
        ValueError
            If ``time`` is not finite or earlier than the last entry.
        """
        time = float(time)
        if not np.isfinite(time):
            raise ValueError(f"snapshot time must be finite, got {time}")
        if self._entries and time < self._entries[-1][0]:
            raise ValueError(
                f"snapshot time {time!r} is before the last entry "
                f"{self._entries[-1][0]!r}; call truncate_after() first")
        if self._entries and time == self._entries[-1][0]:
            self._entries.pop()
        relative = Path(os.path.relpath(Path(vtp_path).absolute(),
                                        self.directory.absolute()))
        self._entries.append((time, relative.as_posix()))
        _write_pvd(self.path, self._entries)

    def truncate_after(self, time):
        """Drop the entries later than ``time`` and rewrite the ``.pvd``.

        Parameters
        ----------
        time : float
            Restart time [us]; entries with a time ``> time`` are dropped
            (their ``.vtp`` files are left on disk).

        Returns
        -------
        int
            Number of entries dropped.
        """
        kept = [entry for entry in self._entries if entry[0] <= time]
        dropped = len(self._entries) - len(kept)
        self._entries = kept
        _write_pvd(self.path, self._entries)
        return dropped


def quiet_vtk():
    """Silence VTK's warning window and logger (e.g. "bad X server")."""
    from vtkmodules.vtkCommonCore import vtkLogger, vtkObject

    vtkObject.GlobalWarningDisplayOff()
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
