"""The folder a run writes into: made and checked before the run, a manifest of the files
sphinxpy wrote there, stale temporary files cleared, free space checked before each write.

* :meth:`RunFolder.make` makes the folder (or checks the existing one) and proves it is
  writable by creating a probe file with a name as long as the longest sphinxpy writes;
  every failure (the path is a file, permission denied, a read-only file system, a name too
  long) is an :class:`~sphinxpy.errors.OutputError` of one line.
* The manifest ``.sphinxpy-files`` lists, one per line, every file a run wrote in the
  folder (each name is recorded before its file is written).  :meth:`RunFolder.clear`
  (``run --force``) removes only those files, the manifest, a ``STOP`` file and stale
  temporary files, and refuses a folder that holds anything else (a deck, a thesis, the
  working folder of ``-o .``).
* Temporary files of interrupted writes (``.<name>.tmp-<pid>`` of restarts,
  ``.<stem>.<hex>.tmp.<ext>`` of the other files) are removed when a run starts.
* :meth:`RunFolder.ensure_space` refuses a write the file system has no room for before
  it starts: the VTK library aborts the process on a full disk instead of reporting it.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
from pathlib import Path

from sphinxpy.errors import OutputError

__all__ = ["MANIFEST", "RunFolder", "is_temporary"]

MANIFEST = ".sphinxpy-files"
STOP = "STOP"
_TEMPORARY = re.compile(r"\..+\.tmp(-\d+|\.[A-Za-z0-9]+)")
#: Spare room a write leaves on the file system [bytes].
MARGIN = 1 << 16


def is_temporary(name: str) -> bool:
    """Whether a file name is that of a sphinxpy temporary file (an unfinished write)."""
    return bool(_TEMPORARY.fullmatch(name))


def _reason(exc: OSError) -> str:
    """What an OSError says, without the path it repeats."""
    return exc.strerror or str(exc)


class RunFolder:
    """A run's output folder.

    Parameters
    ----------
    path : str or os.PathLike
        The folder (need not exist yet; :meth:`prepare` makes it).
    """

    def __init__(self, path):
        self.path = Path(path)
        self._recorded = None

    # ------------------------------------------------------------ set-up

    def make(self, resume: bool = False) -> list[str]:
        """Make or check the folder; remove unfinished temporary files (and, for a restart,
        the STOP file of the earlier stop); return notes for the user.

        Raises
        ------
        OutputError
            If the folder cannot be made or written (the path is a file, permission is
            denied, the file system is read-only, a name is too long).
        """
        where = f"output folder '{self.path}'"
        try:
            is_file = self.path.exists() and not self.path.is_dir()
            if not is_file:
                self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            hint = ("give a shorter path" if exc.errno == errno.ENAMETOOLONG
                    else "give a folder you can write to")
            raise OutputError(f"cannot make {where}: {_reason(exc)}; {hint} with "
                              "--output DIR") from None
        if is_file:
            raise OutputError(f"{where} is a file, not a folder; give another folder with "
                              "--output DIR")
        self._probe(where, resume)
        notes = []
        with self.writing(self.path):
            removed = self.remove_temporary()
            if resume and (self.path / STOP).exists():
                (self.path / STOP).unlink()
                notes.append(f"removed the STOP file of the earlier stop from {self.path}")
        if removed:
            notes.append(f"removed {removed} unfinished temporary file(s) of an earlier "
                         f"run from {self.path}")
        return notes

    def _probe(self, where: str, resume: bool) -> None:
        """Create and remove a file with a name as long as sphinxpy's longest."""
        probe = self.path / f".sphinxpy-probe-{os.getpid()}".ljust(64, "x")
        try:
            fd = os.open(probe, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            os.close(fd)
            os.unlink(probe)
        except OSError as exc:
            hint = ("continue into another folder with --output DIR" if resume else
                    "give a folder you can write to with --output DIR")
            if exc.errno == errno.ENAMETOOLONG:
                hint = "give a shorter path with --output DIR"
            raise OutputError(f"cannot write in {where}: {_reason(exc)}; {hint}") from None

    def clear(self, force: bool) -> list[str]:
        """Empty a made folder for a new run: refuse one that holds files unless ``force``,
        and then remove only the files sphinxpy wrote; return notes for the user.

        Raises
        ------
        OutputError
            If the folder holds files and ``force`` is not given, or it holds something
            sphinxpy did not write.
        """
        entries = sorted(self.path.iterdir())
        if not entries:
            return []
        if not force:
            raise OutputError(f"output folder '{self.path}' already holds files of an earlier "
                              "run; use --force to overwrite them or --output DIR for another "
                              "folder")
        ours = self.recorded() | {MANIFEST, STOP}
        foreign = [p for p in entries
                   if p.is_dir() or not (p.name in ours or is_temporary(p.name))]
        if foreign:
            names = ", ".join(p.name + ("/" if p.is_dir() else "") for p in foreign[:3])
            more = f" and {len(foreign) - 3} more" if len(foreign) > 3 else ""
            raise OutputError(f"--force removes only files sphinxpy wrote, and output folder "
                              f"'{self.path}' also holds {names}{more}; give another folder "
                              "with --output DIR")
        with self.writing(self.path):
            for p in entries:
                p.unlink()
        self._recorded = set()
        return [f"removed {len(entries)} files of an earlier run from {self.path}"]

    # ------------------------------------------------------------ the manifest

    def recorded(self) -> set[str]:
        """Names of the files the manifest lists."""
        if self._recorded is None:
            try:
                text = (self.path / MANIFEST).read_text(encoding="utf-8", errors="replace")
            except OSError:
                text = ""
            self._recorded = {line for line in text.splitlines() if line}
        return self._recorded

    def record(self, *names: str) -> None:
        """Add file names (relative to the folder) to the manifest, before they are written."""
        new = [n for n in names if n not in self.recorded()]
        if not new:
            return
        with self.writing(self.path / MANIFEST):
            with open(self.path / MANIFEST, "a", encoding="utf-8") as f:
                f.write("".join(n + "\n" for n in new))
        self._recorded.update(new)

    def remove_temporary(self) -> int:
        """Remove the temporary files of unfinished writes; return how many."""
        count = 0
        for p in self.path.iterdir():
            if is_temporary(p.name) and p.is_file():
                p.unlink()
                count += 1
        return count

    # ------------------------------------------------------------ writes

    def free_bytes(self) -> int:
        """Bytes an unprivileged writer may still use on the folder's file system."""
        st = os.statvfs(self.path)
        return st.f_bavail * st.f_frsize

    def ensure_space(self, name: str, nbytes: int) -> None:
        """Raise :class:`OutputError` unless ``nbytes`` (plus a margin) fit for file ``name``."""
        free = self.free_bytes()
        if free < nbytes + MARGIN:
            raise OutputError(f"cannot write '{self.path / name}': no space left on the "
                              f"device ({free / 2**20:.1f} MiB free, about "
                              f"{(nbytes + MARGIN) / 2**20:.1f} MiB needed)")

    @contextlib.contextmanager
    def writing(self, path):
        """Turn an OSError of the enclosed write of ``path`` into an OutputError."""
        try:
            yield
        except OSError as exc:
            raise OutputError(f"cannot write '{path}': {_reason(exc)}") from None
