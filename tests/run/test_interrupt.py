"""Interrupted runs lose nothing: a run stopped by SIGTERM, SIGINT or a STOP file and
restarted from its checkpoint writes the same files, row for row and file for file, as a
run that never stopped; fine tracer and history records do not shorten the time step."""

import csv
import os
import signal

import numpy as np
import pytest

from sphinxpy.deck import parse_deck_text
from sphinxpy.errors import RunInterrupted
from sphinxpy.io import restart
from sphinxpy.run import Simulation
from sphinxpy.run import simulation as simulation_module

from helpers import SOD

DECK = (SOD.format(dx=0.01, dx_right=0.08, density="summation", smoothing="density")
        .replace("stop = 0.2", "stop = 0.1")
        + "output every = 0.02  restart_every = 0.05  tracer_every = 0.003  "
          "history_every = 0.007\n"
          "tracer gauge position = 0.2\ntracer back position = -0.3\n")


def deck():
    return parse_deck_text(DECK, filename="interrupt.deck")


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole")
    Simulation(deck()).run(out, progress=False)
    return out


def stop_at(monkeypatch, folder, how, when, occurrence=2):
    """Ask for a stop right after the ``occurrence``-th core call that ends on an output
    time (``when = "event"``) or between output times (``"between"``)."""
    real = simulation_module.core.advance
    outputs = simulation_module.event_times(deck(), "every")
    seen = []

    def advance(st, *args):
        result = real(st, *args)
        kind = "event" if np.any(outputs == st.t) else "between"
        if kind == when:
            seen.append(st.t)
            if len(seen) == occurrence:
                if how == "STOP":
                    (folder / "STOP").write_text("")
                else:
                    os.kill(os.getpid(), getattr(signal, how))
        return result

    monkeypatch.setattr(simulation_module.core, "advance", advance)
    return seen


def rows(path, drop=()):
    with path.open(newline="") as f:
        table = list(csv.reader(f))
    keep = [k for k, name in enumerate(table[0]) if name not in drop]
    return [[r[k] for k in keep] for r in table]


def assert_same_files(whole, pieces):
    """Every output of the uninterrupted run is in the restarted one, equal."""
    ignore = {"summary.txt", ".sphinxpy-files"}
    names = {p.name for p in whole.iterdir() if not p.name.startswith("restart_")} - ignore
    got = {p.name for p in pieces.iterdir() if not p.name.startswith("restart_")} - ignore
    assert got == names, f"files differ: missing {names - got}, extra {got - names}"
    for name in sorted(names):
        if name.endswith(".csv"):
            a, b = rows(whole / name, drop=("wall",)), rows(pieces / name, drop=("wall",))
            assert len(a) == len(b), f"{name}: {len(b)} rows, uninterrupted {len(a)}"
            bad = [k for k, (x, y) in enumerate(zip(a, b)) if x != y]
            assert not bad, f"{name}: row {bad[0]} differs: {b[bad[0]]} != {a[bad[0]]}"
        else:
            assert (whole / name).read_bytes() == (pieces / name).read_bytes(), \
                f"{name} differs from the uninterrupted run's"
    for ckpt in whole.glob("restart_*.h5"):
        one, two = restart.read_restart(ckpt), restart.read_restart(pieces / ckpt.name)
        for key, a in one.arrays.items():
            assert np.array_equal(a, two.arrays[key]), f"{ckpt.name}: {key} differs"


@pytest.mark.parametrize("how", ["SIGTERM", "SIGINT", "STOP"])
@pytest.mark.parametrize("when", ["event", "between"])
def test_interrupted_and_restarted_run_writes_the_same_files(tmp_path, monkeypatch,
                                                             uninterrupted, how, when):
    out = tmp_path / "pieces"
    out.mkdir()
    seen = stop_at(monkeypatch, out, how, when)
    sim = Simulation(deck())
    with pytest.raises(RunInterrupted, match=how):
        sim.run(out, progress=False)
    assert len(seen) >= 2, f"the run never had two core calls ending {when} output times"
    monkeypatch.undo()
    stopped_at = sim.state.t
    data = restart.read_restart(restart.latest_restart(out))
    assert data.time == stopped_at and 0 < stopped_at < 0.1, (data.time, stopped_at)
    notes = []
    resumed = Simulation(deck())
    resumed.notify = notes.append
    restart.restore(resumed, data)
    resumed.run(out, progress=False, resume=True)
    assert not (out / "STOP").exists(), "the STOP file was left in place"
    if how == "STOP":
        assert any("removed the STOP file" in n for n in notes), notes
    assert_same_files(uninterrupted, out)


def test_records_do_not_shorten_the_time_step(tmp_path):
    """With tracer and history records 40x finer than the steps, the run takes the same
    steps as without them (steps land only on output and checkpoint times)."""
    coarse = Simulation(deck())
    coarse.run(tmp_path / "coarse", progress=False)
    fine = Simulation(parse_deck_text(DECK.replace("tracer_every = 0.003", "tracer_every = 1e-5")
                                      .replace("history_every = 0.007", "history_every = 2e-5"),
                                      filename="fine.deck"))
    fine.run(tmp_path / "fine", progress=False)
    assert fine.state.step == coarse.state.step, (fine.state.step, coarse.state.step)
    assert np.array_equal(fine.state.x, coarse.state.x), "the fine records changed the run"
    n_rows = len((tmp_path / "fine" / "tracers.csv").read_text().splitlines()) - 1
    assert n_rows == 2 * 10001, f"{n_rows} tracer rows, expected 2 x 10001"


def gauge_rows(text, folder):
    sim = Simulation(parse_deck_text(text, filename="gauge.deck"))
    sim.run(folder, progress=False)
    with (folder / "tracers.csv").open(newline="") as f:
        return sim, {float(r["t"]): r for r in csv.DictReader(f) if r["tracer"] == "gauge"}


def test_interpolated_record_agrees_with_a_step_landing_there(tmp_path):
    """The gauge record at t = 0.051 us, interpolated inside a step, agrees with that of a
    run whose steps land on 0.051 (an output time there): position to dt^2 max|a|,
    velocity to a tenth of dt max|a| (a record taken at the nearest step would be off by
    up to dt max|a|); the record at the stop time is the final state exactly."""
    sim, inside = gauge_rows(DECK, tmp_path / "inside")
    _, landed = gauge_rows(DECK.replace("output every = 0.02", "output every = 0.051"),
                           tmp_path / "landed")
    assert sorted(inside) == sorted(landed) and 0.051 in inside
    dt, amax = sim.state.dt, np.abs(sim.state.a).max()
    dx = abs(float(inside[0.051]["x"]) - float(landed[0.051]["x"]))
    dv = abs(float(inside[0.051]["vx"]) - float(landed[0.051]["vx"]))
    assert dx <= dt ** 2 * amax, f"position differs by {dx:.3e} > {dt ** 2 * amax:.3e}"
    assert dv <= 0.1 * dt * amax, f"velocity differs by {dv:.3e} > {0.1 * dt * amax:.3e}"
    final = sim.state.x[sim.state.id == int(inside[0.1]["id"]), 0][0]
    assert inside[0.1]["x"] == f"{final:.12g}", (inside[0.1]["x"], final)
