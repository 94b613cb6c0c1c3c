"""Runs that go wrong: the diagnostic reaches failure.txt, the log (standard error) and the
last row of history.csv, a checkpoint of the failed state is written, and the command line
exits with status 3 (run failed)."""

import csv

import numpy as np
import pytest
from helpers import DECKS

from sphinxpy.cli import main
from sphinxpy.deck import parse_deck_text
from sphinxpy.io import restart
from sphinxpy.run import RunFailure, Simulation

#: The Sod tube without viscosity at a Courant number of 1: the state runs away.
RUNAWAY = (DECKS / "sod.deck").read_text().replace("cfl = 0.3", "cfl = 1.0").replace(
    "alpha = 1.0  beta = 2.0", "alpha = 0  beta = 0").replace("stop = 0.2", "stop = 0.4")
#: ... with the energy watchdog out of the way and a time-step floor it falls below
#: (the first step is 1.5e-3 us; measured: the step falls below 5e-4 us at step 90).
COLLAPSE = RUNAWAY.replace("cfl = 1.0", "cfl = 1.0  dt_min = 5e-4") + \
    "watchdog energy_warn = 1e8  energy_stop = 1e9  checks = false\n"


def last_history_row(folder):
    with open(folder / "history.csv", newline="") as f:
        return list(csv.DictReader(f))[-1]


@pytest.mark.parametrize("text, words", [
    (COLLAPSE, ("below dt_min = 5.000e-04 us", "first bad particle", "material 'gas'", "x = [")),
    (RUNAWAY, ("watchdog stopped the run", "particle id", "of body 1 (gas) at x = [")),
], ids=["time-step collapse", "energy growth"])
def test_failed_run_reports_everywhere_and_exits_3(tmp_path, capsys, text, words):
    deck = tmp_path / "wrong.deck"
    deck.write_text(text)
    out = tmp_path / "run"
    code = main(["run", str(deck), "-o", str(out), "-q"])
    err = capsys.readouterr().err
    assert code == 3, f"exit status {code}, expected 3 (run failed); stderr: {err}"
    failure = (out / "failure.txt").read_text()
    first = failure.splitlines()[0]
    for w in words:
        assert w in failure, f"{w!r} missing from failure.txt: {failure}"
    assert first in err, f"the diagnostic {first!r} is not in the log: {err}"
    row = last_history_row(out)
    assert row["watchdog"] == f"stopped: {first}", \
        f"history.csv's last row does not carry the diagnostic: {row['watchdog']!r}"
    data = restart.read_restart(out / "restart_failed.h5")
    assert abs(float(row["t"]) - data.time) <= 1e-14 * data.time, \
        f"row at t = {row['t']}, checkpoint at {data.time} (history holds 15 digits)"


def test_a_non_finite_value_is_in_the_history(tmp_path):
    sim = Simulation(parse_deck_text(RUNAWAY.replace("stop = 0.4", "stop = 0.05"),
                                     filename="nan.deck"))
    sim.start()
    sim.state.e[17] = np.nan
    with pytest.raises(RunFailure, match="first bad particle 17") as info:
        sim.run(tmp_path, progress=False, resume=True)
    first = str(info.value).splitlines()[0]
    assert "is not finite" in first, first
    assert last_history_row(tmp_path)["watchdog"] == f"stopped: {first}"
