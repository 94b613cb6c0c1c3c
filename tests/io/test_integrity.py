"""Restart integrity: flipped bits, edited attributes and impossible values are refused with
the dataset named; a damaged newest checkpoint gives way to an earlier one, with a note."""

import shutil

import h5py
import numpy as np
import pytest
from helpers import simulate, sod_deck

from sphinxpy.cli import main
from sphinxpy.io.restart import (RestartDamaged, RestartError, read_restart,
                                 read_restart_or_earlier, restart_name, write_restart)

DX = 0.01


@pytest.fixture(scope="module")
def started():
    """A Sod run advanced a few steps (shared; tests must not modify it)."""
    return simulate(sod_deck(DX), 0.02)


def flip(path, offset, bit):
    """Flip one bit of a file in place."""
    with open(path, "r+b") as f:
        f.seek(offset)
        byte = f.read(1)[0]
        f.seek(offset)
        f.write(bytes([byte ^ (1 << bit)]))


def particle_extents(path):
    """(dataset name, file offset, bytes) of every contiguous /particles dataset."""
    with h5py.File(path, "r") as f:
        return [(name, ds.id.get_offset(), ds.id.get_storage_size())
                for name, ds in f["particles"].items() if ds.id.get_offset() is not None]


def test_every_flip_inside_particle_data_is_refused_naming_the_dataset(tmp_path, started):
    """100 single-bit flips at random places of the /particles/* data: each is refused."""
    good = write_restart(tmp_path / "good.h5", started)
    extents = particle_extents(good)
    assert {name for name, _, _ in extents} >= {"x", "v", "mat", "id", "rho", "e"}
    rng = np.random.default_rng(14)
    missed = []
    for trial in range(100):
        name, start, size = extents[rng.integers(len(extents))]
        bad = tmp_path / "bad.h5"
        shutil.copyfile(good, bad)
        flip(bad, start + int(rng.integers(size)), int(rng.integers(8)))
        try:
            read_restart(bad)
            missed.append(name)
        except RestartDamaged as exc:
            assert f"/particles/{name}'" in str(exc) or "material index" in str(exc), str(exc)
            assert "\n" not in str(exc)
    assert not missed, f"{len(missed)} of 100 flips were not detected (in {missed})"


@pytest.mark.parametrize("key, value, expect", [
    ("time", np.nan, "attribute 'time'"),
    ("dt", 0.0, "attribute 'dt'"),
    ("dt", 1e300, "attributes .* do not match their checksum"),
    ("step", -5, "attribute 'step' = -5"),
    ("n_particles", 12, "shape"),
])
def test_edited_attributes_are_refused(tmp_path, started, key, value, expect):
    path = write_restart(tmp_path / "r.h5", started)
    with h5py.File(path, "a") as f:
        f.attrs[key] = value
    with pytest.raises(RestartDamaged, match=expect):
        read_restart(path)


def test_values_the_core_would_index_with_are_range_checked(tmp_path, started):
    """A material index outside the table (which crashed the core) is refused even when
    the file's checksums were recomputed by whoever edited it."""
    from sphinxpy.io import integrity
    for edit, expect in ((lambda f: f["particles/mat"].__setitem__(3, 7), "material index 7"),
                         (lambda f: f["particles/id"].__setitem__(3, 4), "repeated"),
                         (lambda f: f["particles/x"].__setitem__((3, 2), 1.0), "beyond")):
        path = write_restart(tmp_path / "r.h5", started)
        with h5py.File(path, "a") as f:
            edit(f)
            integrity.seal(f)
        with pytest.raises(RestartDamaged, match=expect):
            read_restart(path)


def test_damaged_newest_checkpoint_gives_way_to_an_earlier_one(tmp_path, started):
    older = write_restart(restart_name(tmp_path, 10), started)
    newest = write_restart(restart_name(tmp_path, 20), started)
    name, start, size = particle_extents(newest)[0]
    flip(newest, start + size // 2, 3)
    data, note = read_restart_or_earlier(newest)
    assert data.path == older and "restart_00000010.h5" in note and name in note, note
    data, note = read_restart_or_earlier(tmp_path)           # a run folder: its newest file
    assert data.path == older and note
    write_restart(newest.with_name(newest.name + ".tmp"), started)   # not a candidate
    shutil.copyfile(older, newest.with_name(newest.name + ".prev"))
    data, note = read_restart_or_earlier(newest)
    assert data.path.name == "restart_00000020.h5.prev", note
    flip(older, particle_extents(older)[0][1], 0)
    newest.with_name(newest.name + ".prev").unlink()
    with pytest.raises(RestartDamaged, match="no intact earlier checkpoint"):
        read_restart_or_earlier(newest)


def test_intact_file_reads_without_note(tmp_path, started):
    path = write_restart(restart_name(tmp_path, 5), started)
    data, note = read_restart_or_earlier(path)
    assert note is None and data.step == started.state.step
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(RestartError, match="holds no restart file"):
        read_restart_or_earlier(empty)


def test_cli_restart_uses_earlier_checkpoint_and_says_so(tmp_path, capsys):
    deck = tmp_path / "r.deck"
    deck.write_text("geometry 1d\ntime stop = 0.04\nresolution dx = 0.01\n"
                    "output every = 0.02  restart_every = 0.02\n"
                    "material gas  eos = ideal-gas\n"
                    "body box  material = gas  lower = -1  upper = 0  density = 1  pressure = 1\n"
                    "body box  material = gas  lower = 0  upper = 1  density = 0.125  "
                    "pressure = 0.1  dx = 0.08\n")
    out = tmp_path / "run"
    assert main(["run", str(deck), "-o", str(out), "--quiet"]) == 0
    files = sorted(out.glob("restart_*.h5"))
    assert len(files) == 2, files
    name, start, size = particle_extents(files[-1])[1]
    flip(files[-1], start + 1, 5)
    assert main(["restart", str(files[-1]), "--stop", "0.06", "--quiet"]) == 0
    err = capsys.readouterr().err
    assert f"continuing from '{files[0]}'" in err and f"/particles/{name}'" in err, err
