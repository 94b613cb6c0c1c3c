"""The checks of a restart file as it is read: that it is a complete sphinxpy restart file of
a format this version reads, with its root attributes and groups, a valid package list, and
every kept array of those packages with its shape and type (and no other).  The checksums
and the range checks of the values are :mod:`sphinxpy.io.integrity`'s.

A file that fails a check is refused with a one-line :class:`RestartDamaged` (an earlier
checkpoint may serve instead) or, when it is intact but not for this version, a
:class:`~sphinxpy.errors.RestartError`.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from sphinxpy import __version__
from sphinxpy.errors import RestartError
from sphinxpy.io.restart_format import FORMAT_NAME, FORMAT_VERSION, RestartDamaged, text
from sphinxpy.physics import layout
from sphinxpy.physics.registry import Ragged
from sphinxpy.state import ParticleState

__all__ = ["check_header", "read_packages", "check_arrays"]

#: Root attributes every restart file has.
ROOT_ATTRS = ("format_version", "time", "step", "dt", "ndim", "n_particles")
#: Objects every restart file has.
OBJECTS = ("deck", "particles", "materials", "diagnostics/reference")


def check_header(f, path: Path, name: str) -> int:
    """The format version of an open restart file, once its format name, version,
    completion flag, root attributes and groups are checked."""
    fmt = text(f.attrs.get("format"))
    if fmt != FORMAT_NAME:
        what = "no 'format' attribute" if fmt is None else f"format '{fmt}'"
        raise RestartDamaged(f"{name} is not a sphinxpy restart file ({what}); "
                             "give a restart_<step>.h5 file written by sphinxpy")
    version = f.attrs.get("format_version")
    try:
        version = int(version)
    except (TypeError, ValueError):
        raise RestartDamaged(f"{name} has no valid format_version attribute; "
                             "it was not written by sphinxpy") from None
    if version > FORMAT_VERSION:
        code = text(f.attrs.get("code_version")) or "?"
        raise RestartError(f"{name} has format version {version}, newer than the version "
                           f"{FORMAT_VERSION} this sphinxpy {__version__} reads; "
                           f"use sphinxpy {code} or newer")
    if version < 1:
        raise RestartDamaged(f"{name} has an invalid format version {version}")
    if not bool(f.attrs.get("complete", False)):
        raise RestartDamaged(f"{name} is incomplete: the run stopped while writing it; "
                             f"use '{path.name}.prev' or an earlier restart file")
    missing = [a for a in ROOT_ATTRS if a not in f.attrs]
    if missing:
        raise RestartDamaged(f"{name} lacks root attribute(s) {', '.join(missing)}; "
                             "the file is damaged")
    for obj in OBJECTS:
        if obj not in f:
            raise RestartDamaged(f"{name} lacks '/{obj}'; the file is damaged, "
                                 f"use '{path.name}.prev' or an earlier restart file")
    return version


def read_packages(f, version: int, name: str) -> frozenset:
    """The optional packages whose arrays a file holds (checked to form a valid layout)."""
    if version == 1:
        return frozenset({"strength"} if bool(f.attrs.get("with_stress", "s" in f["particles"]))
                         else set())
    try:
        packages = frozenset(json.loads(text(f.attrs["packages"])))
        layout(packages)
    except (KeyError, TypeError, ValueError):
        raise RestartDamaged(f"{name} has no valid 'packages' attribute; the file is "
                             "damaged") from None
    return packages


def check_arrays(arrays: dict, packages: frozenset, n: int, f, name: str,
                 version: int) -> tuple[str, ...]:
    """Every kept array of the packages is present with its shape and type, and no other.

    Returns the kept arrays the file lacks that the deck determines (``Field.from_deck``),
    for :func:`~sphinxpy.io.restart.restore` to recompute.  Any other missing array is an
    older format's (a :class:`RestartError` naming both versions) or damage."""
    expected = ParticleState(0, packages).layout
    kept = {}
    for p, fd in expected.fields(include_inactive=False):
        if isinstance(fd, Ragged):
            kept[fd.start] = ((n + 1,), np.dtype(np.int64), fd.description, False)
            kept[fd.name] = (None, np.dtype(fd.dtype), fd.description, False)
        elif fd.kept:
            kept[fd.name] = (fd.shape(n), np.dtype(fd.dtype), fd.description, fd.from_deck)
    for key in arrays:
        if key not in kept:
            raise RestartError(f"{name} holds particle array '{key}' that this sphinxpy "
                               f"{__version__} does not know; use the sphinxpy version "
                               f"that wrote it ({text(f.attrs.get('code_version'))})")
    recomputed = []
    for key, (shape, dtype, description, from_deck) in kept.items():
        if key not in arrays:
            if from_deck:
                recomputed.append(key)
                continue
            if version < FORMAT_VERSION:
                raise RestartError(
                    f"{name} was written by an older sphinxpy (format {version}), this "
                    f"version reads {FORMAT_VERSION}: it lacks particle array '{key}' "
                    f"({description}); continue it with sphinxpy "
                    f"{text(f.attrs.get('code_version')) or '(the one that wrote it)'}, or "
                    "start the run again")
            raise RestartDamaged(f"{name} lacks particle array '/particles/{key}' "
                                 f"({description}); the file is damaged")
        a = arrays[key]
        if shape is not None and a.shape != shape:
            raise RestartDamaged(f"{name}: particle array '{key}' has shape {a.shape}, "
                                 f"expected {shape} for n_particles = {n}; the file is damaged")
        if a.dtype != dtype:
            raise RestartDamaged(f"{name}: particle array '{key}' has type {a.dtype}, "
                                 f"expected {dtype}; the file is damaged")
    return tuple(recomputed)
