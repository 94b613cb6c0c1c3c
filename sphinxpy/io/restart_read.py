"""Reading restart files: :func:`read_restart` (one file, checked as it is read), and the
choice of a file: :func:`latest_restart` (a folder's newest complete checkpoint) and
:func:`read_restart_or_earlier` (a damaged file's ``.prev`` or earlier checkpoints instead).

Version-1 files (before particle ids and per-family tables) are read as well: their
particles get the ids 0..n-1 of deck order.  Every problem with a file raises a one-line
:class:`~sphinxpy.errors.RestartError` naming the file, what is wrong and what to do
(:class:`RestartDamaged` when an earlier checkpoint may serve).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from sphinxpy.errors import RestartError
from sphinxpy.io import integrity
from sphinxpy.io.restart_check import check_arrays, check_header, read_packages
from sphinxpy.io.restart_format import (CHECKPOINT, FORMAT_NAME, SEALED_VERSION, RestartDamaged,
                                        RestartData, checkpoints, text)

__all__ = ["read_restart", "read_restart_or_earlier", "latest_restart"]


# ---------------------------------------------------------------- which file

def _is_complete(path: Path) -> bool:
    """Whether ``path`` is a sphinxpy restart file whose writing finished."""
    import h5py
    try:
        with h5py.File(path, "r") as f:
            return (text(f.attrs.get("format")) == FORMAT_NAME
                    and bool(f.attrs.get("complete", False)))
    except (OSError, ValueError, TypeError):
        return False


def latest_restart(directory) -> Path | None:
    """The complete restart file of the highest step in ``directory``, or None."""
    for _, p in checkpoints(directory):
        if _is_complete(p):
            return p
    return None


def _earlier_candidates(path: Path) -> list[Path]:
    """The files that may stand in for a damaged ``path``: its ``.prev``, then the other
    checkpoints of its folder from the newest down (those of earlier steps only, when the
    name carries a step)."""
    m = CHECKPOINT.fullmatch(path.name)
    limit = int(m.group(1)) if m else None
    found = [p for step, p in checkpoints(path.parent)
             if p != path and (limit is None or step < limit)]
    prev = path.with_name(path.name + ".prev")
    return ([prev] if prev.is_file() else []) + found


def read_restart_or_earlier(path) -> tuple[RestartData, str | None]:
    """Read ``path`` (a restart file, or a run folder: its newest checkpoint); when that file
    is damaged, the newest intact one of ``<name>.prev`` and the folder's earlier checkpoints.

    Returns
    -------
    data : RestartData
        The file read.
    note : str or None
        Why another file than the one asked for was read (None if it was not).

    Raises
    ------
    RestartError
        If the file is missing or of a newer format, or if it and every earlier
        checkpoint are damaged (the message is that of the file asked for).
    """
    path = Path(path)
    if path.is_dir():
        found = checkpoints(path)
        if not found:
            raise RestartError(f"folder '{path}' holds no restart file (restart_<step>.h5)")
        path = found[0][1]
    try:
        return read_restart(path), None
    except RestartDamaged as damage:
        for candidate in _earlier_candidates(path):
            try:
                data = read_restart(candidate)
            except RestartDamaged:
                continue
            return data, (f"{damage}; continuing from '{candidate}' instead (t = "
                          f"{data.time:.6g} us, step {data.step})")
        raise RestartDamaged(f"{damage}; no intact earlier checkpoint found beside it") from None


# ---------------------------------------------------------------- one file

def _scalar(value):
    """A numpy scalar attribute as the Python number it holds (anything else as it is)."""
    return value.item() if isinstance(value, np.generic) else value


def read_restart(path) -> RestartData:
    """Read and check a restart file.

    Raises
    ------
    RestartError
        If the file is missing, not HDF5 (or truncated), not a sphinxpy restart
        file, of a newer format version, incomplete, or inconsistent.
    """
    import h5py
    path = Path(path)
    name = f"restart file '{path}'"
    if not path.exists():
        raise RestartError(f"{name} not found; check the path "
                           "(restart files are named restart_<step>.h5)")
    if not path.is_file():
        raise RestartError(f"{name} is not a file")
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        if "truncated" in str(exc).lower():
            raise RestartDamaged(f"{name} is truncated ({exc}); use '{path.name}.prev' or "
                                 "an earlier restart file") from None
        raise RestartDamaged(f"{name} is not an HDF5 file ({exc}); give a "
                             "restart_<step>.h5 file written by sphinxpy") from None
    try:
        with f:
            return _read_open(f, path, name)
    except RestartError:
        raise
    except Exception as exc:       # whatever a damaged file makes h5py or numpy raise
        raise RestartDamaged(f"{name} is damaged ({type(exc).__name__}: {exc}); "
                             f"use '{path.name}.prev' or an earlier restart file") from None


def _read_materials(g, version: int, name: str) -> dict:
    """Material names and, per family, models, codes and constants (v1: the EOS only)."""
    families = () if version == 1 else tuple(k for k in g if k != "names")
    for key in ("names",) + families:
        if key not in g:
            raise RestartDamaged(f"{name} lacks '/materials/{key}'; the file is damaged")
    out = {"names": [str(s) for s in g["names"].asstr()[()]]}
    if version == 1:
        for key in ("eos_names", "eos_id", "par"):
            if key not in g:
                raise RestartDamaged(f"{name} lacks '/materials/{key}'; the file is damaged")
        out["eos"] = {"models": [str(s) for s in g["eos_names"].asstr()[()]],
                      "id": g["eos_id"][()], "par": g["par"][()]}
        return out
    for fam in families:
        fg = g[fam]
        out[fam] = {"models": [str(s) for s in fg["models"].asstr()[()]], "id": fg["id"][()],
                    "par": fg["par"][()]}
    return out


def _read_rng(f, name: str):
    """The random-generator state of the file: a dict, bytes, or None if it has none."""
    if "rng" not in f or not bool(f["rng"].attrs.get("present", False)):
        return None
    kind, raw = text(f["rng"].attrs.get("kind")), f["rng"].attrs.get("state")
    if kind == "json":
        return json.loads(text(raw))
    if kind == "bytes":
        return raw.tobytes() if isinstance(raw, np.void) else bytes(raw)
    raise RestartDamaged(f"{name}: unknown random-generator state kind '{kind}'")


def _read_open(f, path: Path, name: str) -> RestartData:
    """The content of an open restart file, checked (header, arrays, values, checksums)."""
    version = check_header(f, path, name)
    n = int(f.attrs["n_particles"])
    packages = read_packages(f, version, name)
    arrays = {key: f["particles"][key][()] for key in f["particles"]}
    if version == 1:                       # no ids then: deck order, as the set-up assigns
        arrays["id"] = np.arange(n, dtype=np.int64)
    recomputed = check_arrays(arrays, packages, n, f, name, version)
    materials = _read_materials(f["materials"], version, name)

    reference = {k: _scalar(v) for k, v in f["diagnostics/reference"].attrs.items()
                 if k != "units"}
    rng_state = _read_rng(f, name)

    deck = f["deck"]
    data = RestartData(
        deck_text=_pre_kernel_deck(deck.asstr()[()]), deck_path=text(deck.attrs.get("path")) or "",
        time=float(f.attrs["time"]), step=int(f.attrs["step"]), dt=float(f.attrs["dt"]),
        ndim=int(f.attrs["ndim"]), arrays=arrays, materials=materials,
        reference=reference, rng_state=rng_state,
        code_version=text(f.attrs.get("code_version")) or "", format_version=version,
        path=path, packages=packages,
        limiter=text(f.attrs.get("limiter")) or "none",
        created=text(f.attrs.get("created")) or "",
        n_frozen=int(f.attrs.get("n_frozen", 0)), recomputed=recomputed,
        notes=[f"{name} was written before particle array(s) {', '.join(recomputed)} "
               "existed; recomputed from the deck"] if recomputed else [])
    integrity.check_values(data, name, RestartDamaged)
    if version >= SEALED_VERSION:
        read = {f"particles/{key}": a for key, a in arrays.items()}
        read["deck"] = data.deck_text
        integrity.verify(f, name, read, RestartDamaged)
    return data


def _pre_kernel_deck(deck: str) -> str:
    """A stored canonical deck written before the ``hydro kernel`` keyword existed ran with
    the cubic spline: say so on its hydro line, so that the restart continues it (the default
    kernel has since changed; docs/numerics-changes.md)."""
    lines = deck.split("\n")
    for k, line in enumerate(lines):
        if line.startswith("hydro ") and " kernel = " not in line:
            lines[k] = line + "  kernel = cubic"
    return "\n".join(lines)
