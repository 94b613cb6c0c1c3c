"""Writing restart files, atomically: to ``.<name>.tmp-<pid>`` in the same folder, flushed,
sealed with checksums (:mod:`sphinxpy.io.integrity`), closed and synced, then renamed onto
``<name>``; an existing ``<name>`` is kept as ``<name>.prev``.  The root attribute
``complete`` is set last, so a file without it was cut short.  A file holds every array the
active packages declare as kept, the resolved deck, the material tables, the initial
diagnostics and the random-generator state (``docs/restart-format.md``).
"""

from __future__ import annotations

import json
import os
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from sphinxpy import __version__
from sphinxpy.errors import RestartError
from sphinxpy.io import integrity
from sphinxpy.io.restart_format import FORMAT_NAME, FORMAT_VERSION, UNITS
from sphinxpy.physics.registry import Ragged
from sphinxpy.units import INTERNAL_UNITS

__all__ = ["write_restart"]


def _particles(sim):
    """The particles a checkpoint holds: the moving ones, then those frozen where they left
    the domain (deck ``domain leave = freeze``); and the count of the frozen."""
    frozen = getattr(sim, "frozen", None)
    if frozen is None:
        return sim.state, 0
    return sim.state.join(frozen), frozen.n


def _write_root(f, sim) -> None:
    """The root attributes: format, version, time, step, time step, sizes, packages."""
    st = sim.state
    f.attrs["format"] = FORMAT_NAME
    f.attrs["format_version"] = np.int64(FORMAT_VERSION)
    f.attrs["complete"] = False
    f.attrs["code_version"] = __version__
    f.attrs["created"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    f.attrs["time"] = np.float64(st.t)
    f.attrs["step"] = np.int64(st.step)
    f.attrs["dt"] = np.float64(st.dt)
    f.attrs["ndim"] = np.int64(sim.deck.ndim)
    whole, n_frozen = _particles(sim)
    f.attrs["n_particles"] = np.int64(whole.n)
    f.attrs["n_frozen"] = np.int64(n_frozen)
    f.attrs["packages"] = json.dumps(sorted(st.packages))
    f.attrs["units"] = UNITS
    f.attrs["limiter"] = str(getattr(sim, "limiter", "none"))


def _write_deck(f, sim) -> None:
    """The dataset ``/deck``: the resolved deck text and the path it was read from."""
    import h5py
    ds = f.create_dataset("deck", data=sim.deck.text, dtype=h5py.string_dtype("utf-8"))
    path = getattr(sim.deck, "path", None)
    ds.attrs["path"] = "" if path is None else str(path)


def _write_particles(f, sim, compression=None) -> None:
    """The group ``/particles``: every kept array of the active packages, with its units."""
    g = f.create_group("particles")
    g.attrs["units"] = UNITS
    opts = {"compression": compression, "shuffle": True} if compression else {}
    st = _particles(sim)[0]
    for p, fd in st.layout.fields(include_inactive=False):
        ragged = isinstance(fd, Ragged)
        if not ragged and not fd.kept:
            continue
        for name in ([fd.start, fd.name] if ragged else [fd.name]):
            a = np.ascontiguousarray(getattr(st, name))
            ds = g.create_dataset(name, data=a, dtype=a.dtype, **opts)
            ds.attrs["units"] = INTERNAL_UNITS[fd.dimension] if name == fd.name else "1"
            ds.attrs["description"] = fd.description
            ds.attrs["package"] = p.name


def _write_materials(f, sim) -> None:
    """The group ``/materials``: the names, and per family the models, codes and constants."""
    import h5py
    mats = sim.materials
    g = f.create_group("materials")
    s = h5py.string_dtype("utf-8")
    g.create_dataset("names", data=np.array(mats.names, dtype=object), dtype=s)
    g.attrs["units"] = UNITS
    for fam in mats.families:
        fg = g.create_group(fam.name)
        fg.create_dataset("models", data=np.array(mats.models(fam.name), dtype=object), dtype=s)
        fg.create_dataset("id", data=mats.id(fam.name))
        fg.create_dataset("par", data=mats.par(fam.name))
        fg.attrs["slots"] = json.dumps([list(fam.by_name[m].slots)
                                        for m in mats.models(fam.name)])


def _write_diagnostics(f, sim) -> None:
    """The group ``/diagnostics/reference``: the diagnostics at t = 0, as attributes."""
    g = f.create_group("diagnostics").create_group("reference")
    g.attrs["units"] = "mass g, momentum g cm/us, energy g cm^2/us^2"
    for key, value in sim.reference.items():
        g.attrs[key] = value


def _write_rng(f, sim) -> None:
    """The group ``/rng``: the random-generator state (a dict as JSON, or bytes), if any."""
    g = f.create_group("rng")
    state = getattr(sim, "rng_state", None)
    if state is None:
        g.attrs["present"] = False
    elif isinstance(state, dict):
        g.attrs["present"] = True
        g.attrs["kind"] = "json"
        g.attrs["state"] = json.dumps(state)
    elif isinstance(state, (bytes, bytearray)):
        g.attrs["present"] = True
        g.attrs["kind"] = "bytes"
        g.attrs["state"] = np.void(bytes(state))
    else:
        raise RestartError(f"cannot store the random-generator state of type "
                           f"{type(state).__name__}; it must be a dict or bytes")


def _fsync(path: Path) -> None:
    """Push a file (or a folder entry) to disk; best effort."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _keep_previous(final: Path, prev: Path) -> None:
    """Keep the existing ``final`` as ``prev`` (one previous checkpoint only)."""
    if prev.exists() or prev.is_symlink():
        prev.unlink()
    try:
        os.link(final, prev)          # final stays in place until it is replaced
    except OSError:
        os.replace(final, prev)       # no hard links on this file system


def write_restart(path, sim, compression: str | None = None) -> Path:
    """Write the complete state of a started ``sim`` to the restart file ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (e.g. :func:`restart_name` of the run folder).
    sim : sphinxpy.run.Simulation
        A started simulation (``sim.reference`` set, derivatives current).
    compression : str, optional
        h5py compression filter of the particle arrays (``"gzip"``; lossless).

    Returns
    -------
    Path
        The file written.  An earlier file of that name is kept as ``<name>.prev``.
    """
    import h5py
    final = Path(path)
    if sim.reference is None:
        raise RestartError(f"cannot write restart file '{final}': the simulation has not "
                           "been started (call Simulation.start() first)")
    if not final.parent.is_dir():
        raise RestartError(f"cannot write restart file '{final}': folder "
                           f"'{final.parent}' does not exist; create it first")
    tmp = final.with_name(f".{final.name}.tmp-{os.getpid()}")
    prev = final.with_name(final.name + ".prev")
    try:
        # HDF5 writes through a Python file: a write the system refuses (full disk, file
        # too large) comes back as an exception, where HDF5's own file driver leaves its
        # cache broken and the process segfaults at exit.
        with open(tmp, "w+b") as raw, h5py.File(raw, "w") as f:
            _write_root(f, sim)
            _write_deck(f, sim)
            _write_particles(f, sim, compression)
            _write_materials(f, sim)
            _write_diagnostics(f, sim)
            _write_rng(f, sim)
            integrity.seal(f)
            f.flush()
            f.attrs["complete"] = True     # last: everything else is on disk
            f.flush()
        _fsync(tmp)
        if final.exists():
            _keep_previous(final, prev)
        os.replace(tmp, final)
        _fsync(final.parent)
    except (OSError, SystemError) as exc:      # SystemError: h5py's wrapping of an OSError
        raise RestartError(f"cannot write restart file '{final}': {_system_reason(exc)}; "
                           "check the folder's permissions and free space") from exc
    finally:
        if tmp.exists():
            tmp.unlink()
    return final


def _system_reason(exc: BaseException) -> str:
    """The operating system's reason for a failed write: the OSError in the chain of
    ``exc`` (its ``strerror`` when it has one), else ``exc`` itself."""
    cause = exc
    while cause is not None and not isinstance(cause, OSError):
        cause = cause.__cause__ or cause.__context__
    if cause is None:
        return str(exc)
    return cause.strerror or str(cause)
