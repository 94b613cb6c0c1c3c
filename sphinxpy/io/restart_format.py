"""The vocabulary of restart files that the writer and the reader share: the format name and
version, the file names of checkpoints, :class:`RestartData` (what a file holds, as read)
and :class:`RestartDamaged`.  The layout itself is documented in ``docs/restart-format.md``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphinxpy.errors import RestartError

FORMAT_NAME = "sphinxpy-restart"
FORMAT_VERSION = 3
#: The first format version whose files carry checksums (:mod:`sphinxpy.io.integrity`).
SEALED_VERSION = 3
#: The unit system of every stored value (internal units).
UNITS = "cm-g-us"
#: The name of a checkpoint file; the group is its step.
CHECKPOINT = re.compile(r"restart_(\d{8,})\.h5")


class RestartDamaged(RestartError):
    """A restart file that is damaged (truncated, cut short, failing a checksum or a range
    check): an earlier checkpoint may serve instead."""


@dataclass
class RestartData:
    """Everything read from a restart file (arrays in internal cm-g-us units)."""

    deck_text: str
    deck_path: str
    time: float                      # [us]
    step: int
    dt: float                        # [us], the proposed next step
    ndim: int
    arrays: dict[str, np.ndarray]    # kept field name -> array
    materials: dict                  # names; per family (v2) or the EOS only (v1): models, id, par
    reference: dict                  # initial diagnostics (run.diagnostics at t = 0)
    rng_state: object                # dict, bytes or None
    code_version: str
    format_version: int
    path: Path = field(default_factory=lambda: Path("<restart>"))
    packages: frozenset = frozenset()   # the optional packages whose arrays the file holds
    limiter: str = "none"
    created: str = ""
    n_frozen: int = 0                   # the last n_frozen particles are frozen leavers
    recomputed: tuple = ()              # fields the file lacks that restore takes from the deck
    notes: list = field(default_factory=list)   # one-line notices for the user

    @property
    def n_particles(self) -> int:
        return int(self.arrays["x"].shape[0])


def restart_name(directory, step: int) -> Path:
    """The restart file of ``step`` in ``directory``: ``restart_<step:08d>.h5``."""
    return Path(directory) / f"restart_{int(step):08d}.h5"


def checkpoints(directory) -> list[tuple[int, Path]]:
    """(step, path) of every checkpoint file in ``directory``, the highest step first
    (none if ``directory`` is not a folder)."""
    directory = Path(directory)
    if not directory.is_dir():
        return []
    return sorted(((int(m.group(1)), p) for p in directory.iterdir()
                   if (m := CHECKPOINT.fullmatch(p.name)) and p.is_file()), reverse=True)


def text(value) -> str | None:
    """An HDF5 string attribute as str (None if absent)."""
    if value is None:
        return None
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)
