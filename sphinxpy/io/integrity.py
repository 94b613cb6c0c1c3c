"""Integrity of restart files: checksums written last and verified at load, and range checks
of the values the core indexes with.

* Every dataset carries the attribute ``sha256``: the SHA-256 digest of its type, shape and
  bytes (of its text for string datasets).
* The root attribute ``attributes_sha256`` is the digest of every attribute of every object
  of the file (the ``sha256`` ones included; the root's ``complete`` flag, set after it,
  excluded), so an edited or damaged time, step, time step, reference energy or unit is
  noticed as well as a damaged array.
* :func:`check_values` refuses what the checksums cannot vouch for in a file written by
  hand or by an older version: times that are not finite, a time step that is not
  positive, a negative step, material indices outside the material table, repeated or
  negative particle ids, ragged offsets that do not index their values.

Every refusal is a :class:`~sphinxpy.errors.RestartError` naming the file and the dataset
or attribute.
"""

from __future__ import annotations

import hashlib
import json

import numpy as np

__all__ = ["ATTRIBUTES_DIGEST", "DIGEST", "seal", "verify", "check_values", "content_digest"]

#: Dataset attribute holding the digest of the dataset's content.
DIGEST = "sha256"
#: Root attribute holding the digest of every attribute of the file.
ATTRIBUTES_DIGEST = "attributes_sha256"
#: Root attributes outside the attribute digest: the completion flag (set after sealing)
#: and the digest itself.
_UNSEALED = ("complete", ATTRIBUTES_DIGEST)


def content_digest(value) -> str:
    """SHA-256 (hex) of an array's dtype, shape and bytes, or of a string's or string
    array's text."""
    h = hashlib.sha256()
    if isinstance(value, str):
        h.update(b"str:" + value.encode("utf-8", "surrogatepass"))
    elif isinstance(value, np.ndarray) and value.dtype == object:
        h.update(f"strings{value.shape}:".encode())
        h.update(json.dumps([str(v) for v in value.ravel()]).encode("utf-8", "surrogatepass"))
    else:
        a = np.ascontiguousarray(value)
        h.update(f"{a.dtype.str}{a.shape}:".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def read_dataset(ds):
    """A dataset's content as the digest sees it: text for string datasets, else the array."""
    import h5py
    if h5py.check_string_dtype(ds.dtype) is not None:
        return ds.asstr()[()]
    return ds[()]


def _datasets(f) -> list:
    """(path, dataset) of every dataset of the file, in name order."""
    import h5py
    found = []
    f.visititems(lambda name, obj: found.append((name, obj))
                 if isinstance(obj, h5py.Dataset) else None)
    return found


def _attribute_digest(f) -> str:
    """SHA-256 of every attribute (object path, name, value) of the file, in name order."""
    h = hashlib.sha256()
    found = []
    f.visititems(lambda name, obj: found.append((name, obj)))
    for path, obj in [("/", f)] + found:
        for key in sorted(obj.attrs):
            if path == "/" and key in _UNSEALED:
                continue
            value = obj.attrs[key]
            text = repr(value.tolist() if isinstance(value, (np.ndarray, np.generic)) else value)
            h.update(f"{path}\0{key}\0{text}\n".encode("utf-8", "surrogatepass"))
    return h.hexdigest()


def seal(f) -> None:
    """Give every dataset of an open file its digest, then the root its attribute digest."""
    for _, ds in _datasets(f):
        ds.attrs[DIGEST] = content_digest(read_dataset(ds))
    f.attrs[ATTRIBUTES_DIGEST] = _attribute_digest(f)


def verify(f, name: str, read: dict, damaged) -> None:
    """Raise ``damaged(message)`` unless every digest of the file matches its content.

    Parameters
    ----------
    f : h5py.File
        The open restart file.
    name : str
        How messages name the file (``restart file 'run/restart_00000100.h5'``).
    read : dict
        Dataset path (``particles/x``) -> content already read, so it is not read twice.
    damaged : callable
        ``(message) -> exception`` to raise.
    """
    tail = "; the file was damaged or edited, use an earlier restart file"
    stored = f.attrs.get(ATTRIBUTES_DIGEST)
    if stored is None:
        raise damaged(f"{name} has no '{ATTRIBUTES_DIGEST}' attribute{tail}")
    for path, ds in _datasets(f):
        digest = ds.attrs.get(DIGEST)
        if digest is None:
            raise damaged(f"{name}: dataset '/{path}' has no checksum{tail}")
        content = read[path] if path in read else read_dataset(ds)
        if content_digest(content) != _text(digest):
            raise damaged(f"{name}: dataset '/{path}' does not match its checksum{tail}")
    if _attribute_digest(f) != _text(stored):
        raise damaged(f"{name}: its attributes (time, step, dt, units, reference energies, "
                      f"...) do not match their checksum{tail}")


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def check_values(data, name: str, damaged) -> None:
    """Raise ``damaged(message)`` for values of a read restart that the core cannot use.

    Parameters
    ----------
    data : sphinxpy.io.restart_format.RestartData
    name : str
        How messages name the file.
    damaged : callable
        ``(message) -> exception`` to raise.
    """
    def refuse(what):
        return damaged(f"{name}: {what}; the file is damaged, use an earlier restart file")

    if not (np.isfinite(data.time) and data.time >= 0):
        raise refuse(f"attribute 'time' = {data.time!r} us is not a finite time >= 0")
    if not (np.isfinite(data.dt) and data.dt > 0):
        raise refuse(f"attribute 'dt' = {data.dt!r} us is not a finite positive time step")
    if data.step < 0:
        raise refuse(f"attribute 'step' = {data.step} is negative")
    if data.ndim not in (1, 2, 3):
        raise refuse(f"attribute 'ndim' = {data.ndim} is not 1, 2 or 3")
    arrays, nmat = data.arrays, len(data.materials["names"])
    mat = arrays["mat"]
    if mat.size and (mat.min() < 0 or mat.max() >= nmat):
        bad = int(np.flatnonzero((mat < 0) | (mat >= nmat))[0])
        raise refuse(f"dataset '/particles/mat' holds material index {int(mat[bad])} "
                     f"(particle {bad}) outside the {nmat} materials")
    if arrays["body"].size and arrays["body"].min() < 0:
        raise refuse("dataset '/particles/body' holds a negative body index")
    ids = arrays["id"]
    if ids.size and (ids.min() < 0 or np.unique(ids).size != ids.size):
        raise refuse("dataset '/particles/id' holds negative or repeated particle ids")
    if np.any(arrays["x"][:, data.ndim:] != 0.0):
        raise refuse(f"dataset '/particles/x' has coordinates beyond the run's {data.ndim} "
                     "dimension(s) that are not zero")
    for key, starts in arrays.items():
        if not key.endswith("_start") or key[:-len("_start")] not in arrays:
            continue
        values = arrays[key[:-len("_start")]]
        if starts[0] != 0 or np.any(np.diff(starts) < 0) or starts[-1] != values.shape[0]:
            raise refuse(f"dataset '/particles/{key}' does not index the "
                         f"{values.shape[0]} values of '/particles/{key[:-len('_start')]}'")
