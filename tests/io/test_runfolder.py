"""Output folders: every I/O failure is one clear line and a non-zero exit; a full disk
stops the run keeping the last good checkpoint; --force removes only what sphinxpy wrote;
stale temporary files are cleared."""

import errno
import os

import pytest

from sphinxpy.cli import main
from sphinxpy.deck import parse_deck_text
from sphinxpy.errors import OutputError
from sphinxpy.io import restart, runfolder
from sphinxpy.io.runfolder import MANIFEST, RunFolder
from sphinxpy.run import Simulation

from helpers import SOD

SMALL = (SOD.format(dx=0.01, dx_right=0.08, density="summation", smoothing="density")
         .replace("stop = 0.2", "stop = 0.04") + "output every = 0.01  restart_every = 0.02\n")


@pytest.fixture
def deck_file(tmp_path):
    path = tmp_path / "small.deck"
    path.write_text(SMALL)
    return path


def one_line_error(capsys, *expect):
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    lines = [line for line in err.splitlines() if line.startswith("sphinxpy: error:")]
    assert len(lines) == 1, err
    for text in expect:
        assert text in lines[0], f"'{text}' not in {lines[0]!r}"
    return lines[0]


def test_folder_that_is_a_file(tmp_path, deck_file, capsys):
    target = tmp_path / "results"
    target.write_text("not a folder")
    assert main(["run", str(deck_file), "-o", str(target), "--quiet"]) == 2
    one_line_error(capsys, "is a file, not a folder", "--output")


def test_path_too_long(tmp_path, deck_file, capsys):
    target = tmp_path / ("x" * 300)
    assert main(["run", str(deck_file), "-o", str(target), "--quiet"]) == 2
    one_line_error(capsys, "File name too long", "shorter path")


def test_folder_that_cannot_be_made(deck_file, capsys):
    """/sys refuses new folders even to root: a real failure, not a simulated one."""
    assert main(["run", str(deck_file), "-o", "/sys/sphinxpy-run", "--quiet"]) == 2
    one_line_error(capsys, "cannot make output folder '/sys/sphinxpy-run'",
                   "Operation not permitted")


def refuse_writes_in(monkeypatch, folder, code, text):
    """Make every new file in ``folder`` fail as on a read-only or forbidden folder."""
    real = os.open

    def guarded(path, flags, *args, **kw):
        if os.path.dirname(os.fspath(path)) == str(folder) and flags & os.O_CREAT:
            raise OSError(code, text)
        return real(path, flags, *args, **kw)

    monkeypatch.setattr(runfolder.os, "open", guarded)


def test_unwritable_folder(tmp_path, deck_file, capsys, monkeypatch):
    target = tmp_path / "locked"
    target.mkdir()
    refuse_writes_in(monkeypatch, target, errno.EACCES, "Permission denied")
    assert main(["run", str(deck_file), "-o", str(target), "--quiet"]) == 2
    one_line_error(capsys, f"cannot write in output folder '{target}'", "Permission denied")


def test_read_only_run_folder_at_restart(tmp_path, deck_file, capsys, monkeypatch):
    out = tmp_path / "run"
    assert main(["run", str(deck_file), "-o", str(out), "--quiet"]) == 0
    capsys.readouterr()
    last = restart.latest_restart(out)
    refuse_writes_in(monkeypatch, out, errno.EROFS, "Read-only file system")
    assert main(["restart", str(last), "--stop", "0.06", "--quiet"]) == 2
    one_line_error(capsys, "Read-only file system", "continue into another folder")
    monkeypatch.undo()
    other = tmp_path / "continued"
    assert main(["restart", str(last), "--stop", "0.06", "--quiet", "-o", str(other)]) == 0
    assert restart.read_restart(restart.latest_restart(other)).time == pytest.approx(0.06)


def test_full_disk_stops_the_run_and_keeps_the_last_good_checkpoint(tmp_path, monkeypatch):
    """The file system fills after the checkpoint at 0.02: the run stops at the next file
    with an OutputError naming that checkpoint, which loads; no temporary is left."""
    out = tmp_path / "run"
    sim = Simulation(parse_deck_text(SMALL, filename="full.deck"))
    real = RunFolder.free_bytes

    def free(self):
        full = any(p.name.startswith("restart_") for p in self.path.iterdir())
        return 1000 if full else real(self)

    monkeypatch.setattr(RunFolder, "free_bytes", free)
    with pytest.raises(OutputError) as info:
        sim.run(out, progress=False)
    message = str(info.value)
    good = restart.latest_restart(out)
    assert "\n" not in message and "no space left" in message and f"'{good}'" in message, message
    assert f"sphinxpy restart {good}" in message
    data = restart.read_restart(good)
    assert data.time == pytest.approx(0.02)
    assert not [p for p in out.iterdir() if runfolder.is_temporary(p.name)]


def limited_run(deck, out, max_bytes):
    """``sphinxpy run deck -o out`` in a process whose files may not grow past
    ``max_bytes`` (RLIMIT_FSIZE: the kernel refuses the write with EFBIG, as a full disk
    refuses it with ENOSPC, whatever library writes); returns the process."""
    import resource
    import signal
    import subprocess
    import sys

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (max_bytes, max_bytes))

    return subprocess.run([sys.executable, "-m", "sphinxpy", "run", str(deck), "-o", str(out),
                           "--quiet"], preexec_fn=limit, capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"), timeout=300)


def test_file_the_system_refuses_to_grow_stops_the_run_and_the_restart_loses_nothing(
        tmp_path, capsys):
    """history.csv (a row every 1e-4 us) outgrows what the system lets a file hold after
    the checkpoint at 0.02 us: one line, exit 2, that checkpoint named and intact, no
    temporary; restarted from it (no limit), the run writes the uninterrupted run's files
    (61435cd: a traceback, exit 1)."""
    deck = tmp_path / "rows.deck"
    deck.write_text(SMALL.replace("stop = 0.04", "stop = 0.05")
                    .replace("restart_every = 0.02", "restart_every = 0.02  history_every = 1e-4"))
    whole = tmp_path / "whole"
    assert main(["run", str(deck), "-o", str(whole), "--quiet"]) == 0
    max_bytes = max(p.stat().st_size for p in whole.glob("restart_*.h5")) + 4096
    assert (whole / "history.csv").stat().st_size > max_bytes
    out = tmp_path / "limited"
    proc = limited_run(deck, out, max_bytes)
    lines = proc.stderr.strip().splitlines()
    good = restart.latest_restart(out)
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, \
        (proc.returncode, proc.stderr)
    assert f"cannot write '{out / 'history.csv'}'" in lines[0] and f"'{good}'" in lines[0], \
        lines[0]
    assert restart.read_restart(good).time == pytest.approx(0.02)
    assert not [p for p in out.iterdir() if runfolder.is_temporary(p.name)]
    capsys.readouterr()
    assert main(["restart", str(good), "--quiet"]) == 0
    for name in sorted(p.name for p in whole.glob("particles*")):
        assert (out / name).read_bytes() == (whole / name).read_bytes(), f"{name} differs"

    def rows(path):
        table = [line.split(",") for line in path.read_text().splitlines()]
        wall = table[0].index("wall")
        return [row[:wall] + row[wall + 1:] for row in table]

    one, two = rows(whole / "history.csv"), rows(out / "history.csv")
    assert len(one) == len(two) and one == two, \
        f"history differs: {len(two)} rows, uninterrupted {len(one)}"


def test_checkpoint_the_system_refuses_to_write_is_one_line(tmp_path, deck_file):
    """A restart file larger than the system lets a file grow fails inside HDF5: one line,
    exit 2, no checkpoint and no temporary left (61435cd: h5py tracebacks)."""
    out = tmp_path / "limited"
    proc = limited_run(deck_file, out, 30_000)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, \
        (proc.returncode, proc.stderr)
    assert "cannot write restart file" in lines[0] and "no checkpoint was written yet" \
        in lines[0], lines[0]
    left = sorted(p.name for p in out.iterdir() if p.name.startswith(("restart", ".restart")))
    assert not left, left


def test_write_error_in_the_middle_of_a_file_is_one_line(tmp_path, deck_file, capsys,
                                                         monkeypatch):
    """A write that fails with ENOSPC after part of a VTK file: exit 2, one line, the
    last checkpoint named, no partial or temporary file."""
    from sphinxpy.io import vtkout
    out = tmp_path / "run"
    real_open, calls = open, []

    def failing(name, mode="r", *args, **kw):
        f = real_open(name, mode, *args, **kw)
        if "w" in mode and str(name).endswith(".vtp"):
            calls.append(name)
            if len(calls) == 4:
                f.close()
                raise OSError(errno.ENOSPC, "No space left on device")
        return f

    monkeypatch.setattr(vtkout, "open", failing, raising=False)
    assert main(["run", str(deck_file), "-o", str(out), "--quiet"]) == 2
    line = one_line_error(capsys, "No space left on device", "restart_")
    assert "particles_00003.vtp" in line
    assert not (out / "particles_00003.vtp").exists()
    assert not [p for p in out.iterdir() if runfolder.is_temporary(p.name)]


# ---------------------------------------------------------------- --force


def test_force_never_removes_a_file_sphinxpy_did_not_write(tmp_path, deck_file, capsys):
    folder = tmp_path / "thesis"
    folder.mkdir()
    (folder / "thesis.tex").write_text("three years of work")
    assert main(["run", str(deck_file), "-o", str(folder), "--force", "--quiet"]) == 2
    one_line_error(capsys, "removes only files sphinxpy wrote", "thesis.tex")
    assert (folder / "thesis.tex").read_text() == "three years of work"


def test_force_into_the_working_folder_keeps_the_deck(tmp_path, deck_file, capsys,
                                                      monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data.csv").write_text("1,2,3\n")
    assert main(["run", "small.deck", "-o", ".", "--force", "--quiet"]) == 2
    one_line_error(capsys, "removes only files sphinxpy wrote")
    assert (tmp_path / "small.deck").read_text() == SMALL
    assert (tmp_path / "data.csv").exists()


def test_force_replaces_an_earlier_run_and_only_its_files(tmp_path, deck_file, capsys):
    out = tmp_path / "run"
    assert main(["run", str(deck_file), "-o", str(out), "--quiet"]) == 0
    first = set(p.name for p in out.iterdir())
    assert MANIFEST in first and "particles_00004.vtp" in first
    listed = (out / MANIFEST).read_text().split()
    assert set(listed) >= first - {MANIFEST}, set(first) - set(listed)
    assert main(["run", str(deck_file), "-o", str(out), "--quiet"]) == 2
    one_line_error(capsys, "already holds files", "--force")
    (out / "notes.txt").write_text("mine")
    assert main(["run", str(deck_file), "-o", str(out), "--force", "--quiet"]) == 2
    one_line_error(capsys, "notes.txt")
    (out / "notes.txt").unlink()
    (out / "particles_00099.vtp").write_text("not written by sphinxpy")
    assert main(["run", str(deck_file), "-o", str(out), "--force", "--quiet"]) == 2
    one_line_error(capsys, "particles_00099.vtp")
    (out / "particles_00099.vtp").unlink()
    assert main(["run", str(deck_file), "-o", str(out), "--force", "--quiet"]) == 0
    assert set(p.name for p in out.iterdir()) == first


def test_stale_temporaries_are_cleared_on_the_next_run(tmp_path, deck_file, capsys):
    out = tmp_path / "run"
    assert main(["run", str(deck_file), "-o", str(out), "--quiet"]) == 0
    stale = [out / ".restart_00000099.h5.tmp-4242",
             out / ".particles_00002.0123456789abcdef0123456789abcdef.tmp.vtp"]
    for p in stale:
        p.write_bytes(b"half a file")
    capsys.readouterr()
    last = restart.latest_restart(out)
    assert main(["restart", str(last), "--stop", "0.05", "--quiet"]) == 0
    assert "removed 2 unfinished temporary file(s)" in capsys.readouterr().err
    assert not any(p.exists() for p in stale)
