"""Restart files: round trip, layout, atomic writes, refusals, compatibility checks."""

import os
import re
from pathlib import Path

import json

import h5py
import numpy as np
import pytest
from helpers import SOD, simulate, sod_deck

from sphinxpy import __version__
from sphinxpy.io import restart_write
from sphinxpy.io.restart_format import checkpoints
from sphinxpy.deck import parse_deck_text
from sphinxpy.io.restart import (FORMAT_NAME, FORMAT_VERSION, RestartError, latest_restart,
                              read_restart, restart_name, restore, write_restart)
from sphinxpy.run import Simulation
from sphinxpy.physics import layout
from sphinxpy.physics.registry import Ragged
from sphinxpy.units import INTERNAL_UNITS

DX = 0.01
T1, T2 = 0.02, 0.04


@pytest.fixture(scope="module")
def started():
    """A Sod run advanced a few steps (shared; tests must not modify it)."""
    return simulate(sod_deck(DX), T1)


def kept_names(st):
    """The arrays restarts keep: the evolved and constant fields of the active packages."""
    return list(st.arrays(kept_only=True))


ALL_FIELDS = [f for _, f in layout().fields()]


def written(tmp_path, sim, step=None):
    return write_restart(restart_name(tmp_path, sim.state.step if step is None else step), sim)


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if ".tmp-" in p.name)


# ---------------------------------------------------------------- round trip

def test_round_trip_is_bitwise(tmp_path, started):
    path = written(tmp_path, started)
    data = read_restart(path)
    fresh = Simulation(sod_deck(DX))
    restore(fresh, data)
    old, new = started.state, fresh.state
    assert old.step > 0 and old.t > 0, "the fixture did not advance"
    for name in kept_names(old):
        a, b = getattr(old, name), getattr(new, name)
        assert a.dtype == b.dtype, f"{name}: dtype {b.dtype} != {a.dtype}"
        assert a.shape == b.shape, f"{name}: shape {b.shape} != {a.shape}"
        assert np.array_equal(a, b), f"{name}: restored values differ"
        assert a.tobytes() == b.tobytes(), f"{name}: not bitwise equal"
    assert (new.t, new.dt, new.step) == (old.t, old.dt, old.step)
    assert new.n == old.n and new.packages == old.packages
    assert fresh.reference == started.reference
    assert fresh.limiter == started.limiter
    assert np.array_equal(new.p, old.p), "pressure of the restored state not evaluated"
    assert data.code_version == __version__ and data.format_version == FORMAT_VERSION
    assert data.deck_text == started.deck.text
    assert data.deck_path == "sod-test.deck"


def test_restored_arrays_are_owned_copies(tmp_path, started):
    data = read_restart(written(tmp_path, started))
    fresh = Simulation(sod_deck(DX))
    restore(fresh, data)
    fresh.state.x[0, 0] += 1.0
    assert data.arrays["x"][0, 0] != fresh.state.x[0, 0]
    assert fresh.state.x.flags.c_contiguous and fresh.state.x.flags.writeable


def test_continuation_is_bitwise(tmp_path):
    reference = simulate(sod_deck(DX), T1)
    data = read_restart(write_restart(tmp_path / "r.h5", reference))
    restored = Simulation(sod_deck(DX))
    restore(restored, data)            # no start(): the state carries its derivatives
    reference.advance_to(T2)
    restored.advance_to(T2)
    a, b = reference.state, restored.state
    assert b.step > data.step, "the restored run did not step"
    assert (a.t, a.dt, a.step) == (b.t, b.dt, b.step)
    for name, arr in a.arrays().items():
        assert np.array_equal(arr, getattr(b, name)), \
            f"{name} differs after continuing from the restart"


def test_rng_state_round_trips(tmp_path, started):
    fresh = Simulation(sod_deck(DX))
    restore(fresh, read_restart(written(tmp_path, started)))
    assert not hasattr(fresh, "rng_state")
    with h5py.File(restart_name(tmp_path, started.state.step)) as f:
        assert f["rng"].attrs["present"] == False  # noqa: E712 (numpy bool)
    for state in ({"bit_generator": "PCG64", "state": {"state": 2**100 + 7, "inc": 3}},
                  b"\x00\x01opaque\xff"):
        started.rng_state = state
        try:
            path = write_restart(tmp_path / "rng.h5", started)
        finally:
            del started.rng_state
        data = read_restart(path)
        assert data.rng_state == state
        fresh = Simulation(sod_deck(DX))
        restore(fresh, data)
        assert fresh.rng_state == state


# ---------------------------------------------------------------- layout

def test_file_layout_and_attributes(tmp_path, started):
    path = written(tmp_path, started)
    assert path == tmp_path / f"restart_{started.state.step:08d}.h5"
    st = started.state
    with h5py.File(path, "r") as f:
        a = f.attrs
        assert a["format"] == FORMAT_NAME and a["format_version"] == FORMAT_VERSION
        assert a["complete"] == True  # noqa: E712
        assert a["code_version"] == __version__ and a["units"] == "cm-g-us"
        assert "T" in a["created"]
        assert (a["time"], a["step"], a["dt"]) == (st.t, st.step, st.dt)
        assert (a["ndim"], a["n_particles"]) == (1, st.n)
        assert f["deck"].asstr()[()] == started.deck.text
        assert f["deck"].attrs["path"] == "sod-test.deck"
        names = set(f["particles"])
        assert names == set(kept_names(st)), names
        assert "s" not in names and "p" not in names
        for fd in ALL_FIELDS:
            if fd.name in names:
                ds = f["particles"][fd.name]
                assert ds.attrs["units"] == INTERNAL_UNITS[fd.dimension], fd.name
                assert ds.attrs["description"] == fd.description, fd.name
                assert ds.dtype == np.dtype(fd.dtype), fd.name
        assert "id" in names and np.array_equal(f["particles"]["id"][()], np.arange(st.n))
        assert json.loads(a["packages"]) == []
        g = f["materials"]
        assert list(g["names"].asstr()[()]) == started.materials.names
        for family in ("eos", "strength", "method"):
            assert list(g[family]["models"].asstr()[()]) == started.materials.models(family)
            assert np.array_equal(g[family]["id"][()], started.materials.id(family))
            assert np.array_equal(g[family]["par"][()], started.materials.par(family))
        assert list(g["eos"]["models"].asstr()[()]) == ["ideal-gas"]
        assert g["eos"]["par"].dtype == np.float64 and g.attrs["units"] == "cm-g-us"
        ref = f["diagnostics/reference"].attrs
        assert {k: ref[k] for k in started.reference} == started.reference


def test_write_refuses_unstarted_simulation(tmp_path):
    with pytest.raises(RestartError, match="not been started"):
        write_restart(tmp_path / "r.h5", Simulation(sod_deck(DX)))
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- atomic writes

def test_rewrite_keeps_one_previous_file(tmp_path, started):
    path = tmp_path / "r.h5"
    prev = tmp_path / "r.h5.prev"
    write_restart(path, started)
    first = path.read_bytes()
    assert not prev.exists()
    write_restart(path, started)
    assert prev.read_bytes() == first
    second = path.read_bytes()
    write_restart(path, started)
    assert prev.read_bytes() == second
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.h5", "r.h5.prev"]
    assert read_restart(prev).step == started.state.step


def test_failed_write_leaves_no_temporary_and_keeps_old_file(tmp_path, started, monkeypatch):
    path = tmp_path / "r.h5"
    write_restart(path, started)
    before = path.read_bytes()
    seen = []

    def broken(f, sim):
        seen.append(f.filename)
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(restart_write, "_write_materials", broken)
    with pytest.raises(RestartError, match="disk full"):
        write_restart(path, started)
    assert seen and ".tmp-" in seen[0], "the writer did not write to a temporary file"
    assert leftovers(tmp_path) == []
    assert path.read_bytes() == before, "a failed write touched the existing file"
    assert not (tmp_path / "r.h5.prev").exists()


def test_failed_write_of_any_kind_removes_temporary(tmp_path, started, monkeypatch):
    def broken(f, sim):
        raise RuntimeError("bug while writing")

    monkeypatch.setattr(restart_write, "_write_rng", broken)
    with pytest.raises(RuntimeError, match="bug while writing"):
        write_restart(tmp_path / "r.h5", started)
    assert list(tmp_path.iterdir()) == []


def test_complete_flag_is_set_last(tmp_path, started, monkeypatch):
    flags = []
    real = restart_write._write_rng

    def spy(f, sim):
        real(f, sim)
        flags.append(bool(f.attrs["complete"]))

    monkeypatch.setattr(restart_write, "_write_rng", spy)
    path = write_restart(tmp_path / "r.h5", started)
    assert flags == [False], "complete was set before the last group was written"
    with h5py.File(path) as f:
        assert f.attrs["complete"] == True  # noqa: E712


def test_write_into_missing_folder_is_refused(tmp_path, started):
    with pytest.raises(RestartError, match="does not exist"):
        write_restart(tmp_path / "nowhere" / "r.h5", started)


# ---------------------------------------------------------------- refusals

def test_missing_file(tmp_path):
    with pytest.raises(RestartError, match="not found"):
        read_restart(tmp_path / "restart_00000001.h5")


def test_truncated_file(tmp_path, started):
    path = written(tmp_path, started)
    raw = path.read_bytes()
    cut = tmp_path / "cut.h5"
    cut.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(RestartError, match="cut.h5.* truncated") as info:
        read_restart(cut)
    message = str(info.value)
    assert "\n" not in message and ".prev" in message


def test_text_file(tmp_path):
    path = tmp_path / "restart_00000010.h5"
    path.write_text("this is not a restart file\n")
    with pytest.raises(RestartError, match="not an HDF5 file"):
        read_restart(path)


def test_foreign_hdf5_file(tmp_path):
    path = tmp_path / "other.h5"
    with h5py.File(path, "w") as f:
        f["x"] = np.arange(10.0)
        f.attrs["complete"] = True
    with pytest.raises(RestartError, match="not a sphinxpy restart file"):
        read_restart(path)
    with h5py.File(path, "a") as f:
        f.attrs["format"] = "someone-else"
    with pytest.raises(RestartError, match="not a sphinxpy restart file"):
        read_restart(path)


def _edit(path, fn):
    with h5py.File(path, "a") as f:
        fn(f)


def test_incomplete_file(tmp_path, started):
    path = written(tmp_path, started)
    _edit(path, lambda f: f.attrs.__setitem__("complete", False))
    with pytest.raises(RestartError, match="incomplete") as info:
        read_restart(path)
    assert f"{path.name}.prev" in str(info.value)
    _edit(path, lambda f: f.attrs.__delitem__("complete"))
    with pytest.raises(RestartError, match="incomplete"):
        read_restart(path)


def test_future_format_version(tmp_path, started):
    path = written(tmp_path, started)
    _edit(path, lambda f: f.attrs.__setitem__("format_version", FORMAT_VERSION + 1))
    with pytest.raises(RestartError, match="newer"):
        read_restart(path)


def test_missing_or_inconsistent_arrays(tmp_path, started):
    path = written(tmp_path, started)
    _edit(path, lambda f: f["particles"].__delitem__("x0"))
    with pytest.raises(RestartError, match="x0"):
        read_restart(path)

    path = written(tmp_path, started, step=1)
    def shorten(f):
        rho = f["particles/rho"][()]
        del f["particles/rho"]
        f["particles/rho"] = rho[:-1]
    _edit(path, shorten)
    with pytest.raises(RestartError, match="'rho' has shape"):
        read_restart(path)

    path = written(tmp_path, started, step=2)
    _edit(path, lambda f: f.__delitem__("materials"))
    with pytest.raises(RestartError, match="materials"):
        read_restart(path)


# ---------------------------------------------------------------- compatibility

def deck_with(changes):
    """The Sod deck at DX with text replacements old -> new."""
    text = SOD.format(dx=DX, dx_right=8 * DX, density="summation", smoothing="density")
    for old, new in changes.items():
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return parse_deck_text(text, filename="sod-test.deck")


def test_restore_accepts_changed_time_output_viscosity(tmp_path, started):
    data = read_restart(written(tmp_path, started))
    deck = deck_with({"stop = 0.2": "stop = 0.5",
                      "viscosity alpha = 1.0": "viscosity alpha = 0.5",
                      "cfl = 0.3": "cfl = 0.25"})
    assert deck.section("time")["stop"] == 0.5
    fresh = Simulation(deck)
    restore(fresh, data)
    assert fresh.state.step == started.state.step
    assert np.array_equal(fresh.state.x, started.state.x)
    text = started.deck.text.replace("every = 0.02", "every = 0.05")
    assert text != started.deck.text
    restore(Simulation(parse_deck_text(text)), data)


@pytest.mark.parametrize("old,new,section", [
    ("density = 0.125", "density = 0.25", "body"),          # same count, other mass
    ("pressure = 0.1", "pressure = 0.2", "body"),
    ("h_over_dx = 1.5", "h_over_dx = 1.6", "resolution"),
    ("gamma = 1.4", "gamma = 1.67", "material"),
])
def test_restore_refuses_changed_particle_set(tmp_path, started, old, new, section):
    data = read_restart(written(tmp_path, started))
    fresh = Simulation(deck_with({old: new}))
    assert fresh.state.n == started.state.n
    with pytest.raises(RestartError, match=f"section '{section}") as info:
        restore(fresh, data)
    message = str(info.value)
    changeable = message.split("only the ")[1].split(" sections may change")[0].split(", ")
    assert {"time", "output"} <= set(changeable) and "\n" not in message
    assert not {"body", "material", "resolution", "geometry"} & set(changeable)
    assert str(data.path) in message
    key = old.split(" = ")[0]
    assert f"{key}: {old.split(' = ')[1]} -> {new.split(' = ')[1]}" in message, message


@pytest.mark.parametrize("changes", [{"dx = 0.01": "dx = 0.005"},       # resolution dx
                                     {"dx = 0.08": "dx = 0.04"}])      # one body's dx
def test_restore_refuses_other_particle_count(tmp_path, started, changes):
    data = read_restart(written(tmp_path, started))
    fresh = Simulation(deck_with(changes))
    before = fresh.state
    with pytest.raises(RestartError, match=f"{started.state.n} particles"):
        restore(fresh, data)
    assert fresh.state is before, "a refused restore changed the simulation"


def test_restore_refuses_other_dimension(tmp_path, started):
    data = read_restart(written(tmp_path, started))
    data.ndim = 2
    with pytest.raises(RestartError, match="1d"):
        restore(Simulation(sod_deck(DX)), data)


# ---------------------------------------------------------------- names

def test_restart_name_and_latest(tmp_path, started):
    assert restart_name(tmp_path, 42) == tmp_path / "restart_00000042.h5"
    assert latest_restart(tmp_path) is None
    assert latest_restart(tmp_path / "missing") is None
    for step in (5, 120, 30):
        write_restart(restart_name(tmp_path, step), started)
    assert latest_restart(tmp_path) == restart_name(tmp_path, 120)
    write_restart(restart_name(tmp_path, 120), started)           # .prev is not a candidate
    assert latest_restart(tmp_path) == restart_name(tmp_path, 120)
    _edit(restart_name(tmp_path, 120), lambda f: f.attrs.__setitem__("complete", False))
    assert latest_restart(tmp_path) == restart_name(tmp_path, 30)
    restart_name(tmp_path, 999).write_text("junk")
    (tmp_path / f".restart_00001000.h5.tmp-{os.getpid()}").write_text("junk")
    assert latest_restart(tmp_path) == restart_name(tmp_path, 30)


def test_checkpoints_lists_the_checkpoint_files_highest_step_first(tmp_path):
    assert checkpoints(tmp_path / "missing") == []
    for step in (7, 123456789, 30):
        restart_name(tmp_path, step).write_text("")
    (tmp_path / "restart_00000040.h5.prev").write_text("")        # not a checkpoint name
    (tmp_path / "restart_0000050.h5").write_text("")               # fewer than 8 digits
    restart_name(tmp_path, 60).mkdir()                             # a folder, not a file
    found = checkpoints(tmp_path)
    expected = [(step, restart_name(tmp_path, step)) for step in (123456789, 30, 7)]
    assert found == expected, f"checkpoints listed {found}, expected {expected}"


# ---------------------------------------------------------------- documentation

DOC = Path(__file__).resolve().parents[2] / "docs" / "restart-format.md"


def test_documented_example_reads_a_restart(tmp_path, started, capsys):
    path = written(tmp_path, started)
    text = DOC.read_text()
    code = text.split("```python\n")[1].split("```")[0]
    assert 'path = "' in code
    code = re.sub(r'path = "[^"]*"', f"path = {str(path)!r}", code)
    scope = {}
    exec(compile(code, str(DOC), "exec"), scope)
    assert np.array_equal(scope["x"], started.state.x)
    assert np.array_equal(scope["rho"], started.state.rho)
    assert scope["deck"] == started.deck.text
    assert "g/cm^3" in capsys.readouterr().out


def test_documentation_covers_the_file(tmp_path, started):
    text = DOC.read_text()
    with h5py.File(written(tmp_path, started), "r") as f:
        for key in f.attrs:
            assert f"| `{key}` |" in text, f"root attribute {key} is not documented"
        for fd in ALL_FIELDS:
            names = [fd.start, fd.name] if isinstance(fd, Ragged) else [fd.name] * fd.kept
            for name in names:
                assert f"| `{name}` |" in text, f"particle array {name} not documented"
        for group in ("deck", "particles", "materials", "diagnostics/reference", "rng"):
            assert group in f and f"/{group}" in text, group


# ---------------------------------------------------------------- version 1

V1 = Path(__file__).resolve().parents[1] / "data"


#: Largest relative difference of a continued version-1 run from an uninterrupted one: 0 (bit
#: for bit) unless the numerics of the file's deck changed since it was written
#: (docs/numerics-changes.md): the Sod deck's summation density (one pair kernel) moved by
#: round-off; the moving flyer's neighbour list is rebuilt at other steps since the
#: common-displacement skin criterion, so its list reference (x0, h0) differs and the
#: physical fields agree to round-off; and since the pair-volume form of the SPH equations
#: today's first half of the flyer's run differs from 0.1.0's at the shock (measured: x 4.0e-6,
#: v 2.7e-4, rho 2.6e-5, e 4.8e-3, S 7.2e-3 of their sizes), so 1e-2 there (a field misread
#: gives order 1).  The Sod deck's smoothing = density h now carries the lattice factor
#: (1 + eps)^(1/d) (docs/numerics-changes.md, 2026-12-15), which the file's h of 0.1.0 lacks:
#: the continued run starts from the old h, the uninterrupted one from the new, and they
#: differ at the shock (measured: x 8.6e-5, v 1.2e-3, rho 7.9e-4, h 9.0e-4, a 3.3e-3), so
#: 1e-2 there as well.
V1_TOLERANCE = {"restart_v1_sod.h5": 1e-2, "restart_v1_flyer_jc.h5": 1e-2}


@pytest.mark.parametrize("name", sorted(V1_TOLERANCE))
def test_version_1_files_continue(name):
    """A file written by sphinxpy 0.1.0 before the refactor (format 1: no ids, EOS table only)
    is read, and the run continued from it equals an uninterrupted run of the same deck to
    the stop time (which also stopped at the checkpoint's time), to V1_TOLERANCE of each
    field's size (the flyer's list reference x0, h0 aside)."""
    data = read_restart(V1 / name)
    assert data.format_version == 1
    assert np.array_equal(data.arrays["id"], np.arange(data.n_particles))
    deck = parse_deck_text(data.deck_text, filename=name)
    continued = Simulation(deck)
    restore(continued, data)
    stop = deck.section("time")["stop"]
    continued.advance_to(stop)
    # the reference starts with the file's masses: 0.1.0 did not scale them to the kernel's
    # lattice sum under summation density (docs/numerics-changes.md, default kernel entry)
    reference = Simulation(deck)
    reference.state.m[:] = data.arrays["m"]
    reference.start()
    reference.advance_to(data.time)
    reference.advance_to(stop)
    assert continued.state.step == reference.state.step
    tol = V1_TOLERANCE[name]
    for key, arr in reference.state.arrays(kept_only=True).items():
        got = getattr(continued.state, key)
        if tol == 0.0 or arr.dtype.kind != "f":
            assert np.array_equal(arr, got), f"{name}: {key} differs"
        elif not (name == "restart_v1_flyer_jc.h5" and key in ("x0", "h0")):
            err = np.abs(got - arr).max() / max(np.abs(arr).max(), 1e-300)
            assert err <= tol, f"{name}: {key} differs by {err:.2e} (tolerance {tol:.0e})"
