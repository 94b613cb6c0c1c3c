"""Long runs: checkpoints continue bitwise, stop requests and failures leave a checkpoint."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.io import restart
from sphinxpy.cli import main
from sphinxpy.deck import parse_deck_text
from sphinxpy.run import RunFailure, RunInterrupted, Simulation

from helpers import DECKS, SOD

DECK = SOD.format(dx=0.005, dx_right=0.04, density="summation", smoothing="density") + \
    "output every = 0.02  restart_every = 0.05\n"
DECK = DECK.replace("stop = 0.2", "stop = 0.1")


def deck(text=DECK):
    return parse_deck_text(text, filename="restart-test.deck")


@pytest.mark.parametrize("threads", [1, 2])
def test_restart_continues_bitwise(tmp_path, threads):
    """Run to 0.1 with a checkpoint at 0.05; the run restarted from it ends bitwise equal."""
    previous = core.threads()
    core.set_threads(threads)
    try:
        full = Simulation(deck())
        full.run(tmp_path / "full", progress=False)
        steps = sorted((tmp_path / "full").glob("restart_*.h5"))
        assert len(steps) == 2, f"expected checkpoints at 0.05 and 0.1, found {steps}"
        checkpoint = steps[0]
        data = restart.read_restart(checkpoint)
        assert data.time == pytest.approx(0.05)
        resumed = Simulation(deck())
        restart.restore(resumed, data)
        resumed.run(tmp_path / "resumed", progress=False, resume=True)
    finally:
        core.set_threads(previous)
    assert resumed.state.step == full.state.step and resumed.state.t == full.state.t
    for name, arr in full.state.arrays().items():
        assert np.array_equal(arr, getattr(resumed.state, name)), f"{name} differs after restart"


def test_stop_file_writes_checkpoint(tmp_path):
    """A STOP file present at the start stops the run once the files of t = 0 are written."""
    out = tmp_path / "run"
    out.mkdir()
    (out / "STOP").write_text("")
    sim = Simulation(deck())
    with pytest.raises(RunInterrupted, match="STOP"):
        sim.run(out, progress=False)
    latest = restart.latest_restart(out)
    assert latest is not None and restart.read_restart(latest).step == sim.state.step == 0
    assert (out / "particles_00000.vtp").exists()
    assert len((out / "history.csv").read_text().splitlines()) == 2


def test_failure_writes_diagnostic_and_loadable_checkpoint(tmp_path):
    sim = Simulation(deck())
    sim.start()
    sim.state.e[17] = np.nan
    with pytest.raises(RunFailure, match="first bad particle 17"):
        sim.run(tmp_path, progress=False, resume=True)
    assert "particle 17" in (tmp_path / "failure.txt").read_text()
    data = restart.read_restart(tmp_path / "restart_failed.h5")
    assert np.isnan(data.arrays["e"][17])


def test_failure_of_the_first_derivatives_writes_the_diagnostic(tmp_path):
    """A state the first derivatives refuse (a bad initial particle) leaves failure.txt and
    the bad state too, as the command line says (61435cd wrote neither); no checkpoint, as
    the state has no derivatives to restart from."""
    sim = Simulation(deck())
    sim.state.e[17] = np.nan
    with pytest.raises(RunFailure, match="is not finite") as info:
        sim.run(tmp_path, progress=False)
    assert (tmp_path / "failure.txt").read_text() == f"{info.value}\n"
    assert (tmp_path / "particles_failed.vtp").exists()
    assert not (tmp_path / "restart_failed.h5").exists()


def test_sigterm_writes_checkpoint_and_exits_cleanly(tmp_path):
    """A running `sphinxpy run` that gets SIGTERM checkpoints and exits with status 4."""
    long = DECK.replace("stop = 0.1", "stop = 50").replace("output every = 0.02", "output every = 10")
    path = tmp_path / "long.deck"
    path.write_text(long)
    out = tmp_path / "long_run"
    proc = subprocess.Popen([sys.executable, "-m", "sphinxpy", "run", str(path), "-o", str(out),
                             "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / "particles_00000.vtp").exists() and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 4, err
    assert "SIGTERM" in err and "sphinxpy restart" in err
    assert restart.read_restart(restart.latest_restart(out)).time > 0


def test_cli_restart_with_new_stop_time(tmp_path, capsys):
    src = tmp_path / "r.deck"
    src.write_text(DECK)
    out = tmp_path / "r_run"
    assert main(["run", str(src), "-o", str(out), "--quiet"]) == 0
    last = restart.latest_restart(out)
    assert main(["restart", str(last), "--stop", "0.14", "--quiet"]) == 0
    data = restart.read_restart(restart.latest_restart(out))
    assert data.time == pytest.approx(0.14)
    times = [float(line.split(",")[0]) for line in (out / "history.csv").read_text().splitlines()[1:]]
    assert times == sorted(times) and times[-1] == pytest.approx(0.14)
    assert len(times) == len(set(times))


def test_cli_restart_refuses_changed_particles(tmp_path, capsys):
    src = tmp_path / "r.deck"
    src.write_text(DECK)
    out = tmp_path / "r_run"
    assert main(["run", str(src), "-o", str(out), "--quiet"]) == 0
    last = restart.latest_restart(out)
    assert main(["restart", str(last), "--set", "resolution.dx=0.01", "--stop", "0.2"]) == 2
    err = capsys.readouterr().err
    assert "particles" in err and "may change on restart" in err, err
