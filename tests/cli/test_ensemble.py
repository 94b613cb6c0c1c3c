"""``sphinxpy ensemble``: one deck over several seeds, the table, the files, user errors."""

import csv

import numpy as np

from sphinxpy.analysis.ensemble import MEASURES, run_ensemble, run_realisation, summary
from sphinxpy.cli import main

from helpers import DECKS

SMALL = (DECKS / "spall_1d_cagnoux_glenn.deck").read_text().replace(
    "dx = 0.002 cm", "dx = 0.008 cm").replace("stop = 3.0 us", "stop = 2.0 us")


def test_ensemble_table_csv_and_plot(tmp_path, capsys):
    """Two seeds of a coarse spall deck: a row per seed, mean and std, a CSV with the same
    numbers and a PNG; the seeds give different thresholds and so different runs; two
    parallel processes give the same realisations bit for bit."""
    deck = tmp_path / "spall.deck"
    deck.write_text(SMALL)
    assert main(["ensemble", str(deck), "--seeds", "2", "--processes", "1"]) == 0
    out = capsys.readouterr().out
    assert "ensemble of 2 flaw realisations" in out and "mean" in out and "std" in out
    rows = list(csv.reader(open(tmp_path / "spall_ensemble.csv")))
    assert [r[0] for r in rows[1:]] == ["1", "2", "mean", "std"]
    assert (tmp_path / "spall_ensemble.png").stat().st_size > 10000
    one, two = (run_realisation(SMALL, str(deck), s) for s in (1, 2))
    stats = summary([one, two])
    assert np.isfinite(one.spall_strength) and one.spall_strength != two.spall_strength
    assert abs(float(rows[3][5]) - 100 * stats["spall_strength"][0]) < 1e-9
    parallel = run_ensemble(SMALL, str(deck), [1, 2], processes=2)
    for serial, par in zip((one, two), parallel):
        assert par.seed == serial.seed and np.array_equal(par.masses, serial.masses)
        same = [np.array_equal(par.measure(n), serial.measure(n), equal_nan=True)
                for n in MEASURES]
        assert all(same), "parallel processes changed a realisation"


def test_ensemble_needs_a_damage_model(tmp_path, capsys):
    deck = tmp_path / "sod.deck"
    deck.write_text((DECKS / "sod.deck").read_text())
    assert main(["ensemble", str(deck), "--seeds", "2"]) == 2
    err = capsys.readouterr().err
    assert "no material with a damage model" in err and "Traceback" not in err
    assert main(["ensemble", str(deck), "--seeds", "0"]) == 2
