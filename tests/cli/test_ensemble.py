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


#: A small flyer deck whose pull-back carries the spall stress: the Cagnoux-Glenn steel with
#: its yield stress lowered to 0.1 kbar (docs/fracture.md, section 15), dx = 0.004 cm.
FLYER = (DECKS / "spall_1d_cagnoux_glenn.deck").read_text().replace(
    "dx = 0.002 cm", "dx = 0.004 cm").replace("stop = 3.0 us", "stop = 2.0 us").replace(
    "strength = epp", "strength = epp  yield = 0.1 kbar")


def test_ensemble_reads_the_flyer_pullback_through_the_exact_solution(tmp_path, capsys):
    """Two seeds of a small 1D flyer deck: the table carries the exact-solution reading
    beside the acoustic one, and each seed's value is matched_spall_stress of the same run's
    pull-back (sampled here independently) with the reference at dx/2 = 0.002 cm on the
    bracket of 0.2 to 1 times the impact stress, to 1e-3; it lies above the acoustic
    estimate, which reads low behind the step release."""
    from sphinxpy.analysis.spall import pullback
    from sphinxpy.analysis.spall_reference import free_surface_velocity, matched_spall_stress
    from sphinxpy.deck import parse_deck_text
    from sphinxpy.run import Simulation
    deck = tmp_path / "flyer.deck"
    deck.write_text(FLYER)
    assert main(["ensemble", str(deck), "--seeds", "2", "--processes", "1"]) == 0
    out = capsys.readouterr().out
    rows = [line.split() for line in out.splitlines() if line.split()[:1] in (["1"], ["2"])]
    head = next(line for line in out.splitlines() if line.lstrip().startswith("seed"))
    assert "spall_matched [GPa]" in head and "spall_strength [GPa]" in head, head
    column = head.split().index("spall_matched") - 1       # "[GPa]" words before it: one
    for seed, row in zip((1, 2), rows):
        sim = Simulation(parse_deck_text(FLYER, filename=str(deck),
                                         overrides=[f"damage.seed={seed}"]))
        sim.start()
        surface = int(np.argmax(sim.state.x[:, 0]))
        times = np.append(np.arange(0.005, 2.0, 0.005), 2.0)
        velocity = np.empty(times.size)
        for k, t in enumerate(times):
            sim.advance_to(t)
            velocity[k] = sim.state.v[surface, 0]
        top, low, _ = pullback(times, velocity)
        mats = sim.materials
        impact = 0.5 * 7.83 * 0.4578 * 0.03
        expected = matched_spall_stress(
            top - low, lambda s: (times, free_surface_velocity(mats, 0.2, 0.4, 0.03, 7.83, s,
                                                                 0.002, times)),
            (0.2 * impact, impact))
        table = float(row[column]) / 100.0
        acoustic = 0.5 * 7.83 * 0.4578 * (top - low)
        print(f"seed {seed}: table {table * 100:.4f} GPa, matched_spall_stress "
              f"{expected * 100:.4f} GPa, acoustic {acoustic * 100:.3f} GPa")
        assert abs(table / expected - 1.0) < 1e-3, \
            f"table {table} against {expected} Mbar (tol 1e-3)"
        assert table > acoustic


def test_ensemble_says_why_there_is_no_exact_solution_reading(tmp_path, capsys):
    """A flyer deck the reference cannot reproduce (the flyer made of another material)
    gives "n/a" in the exact-solution column and the reason under the table; the acoustic
    estimate is still there."""
    text = SMALL.replace("material steel ", "material steel2 preset = steel4340  eos = "
                         "gruneisen  strength = epp  damage = cagnoux-glenn  "
                         "spall_stress = 35 kbar\nmaterial steel ", 1).replace(
        "body box  material = steel  lower = -0.2 cm", "body box  material = steel2  lower = "
        "-0.2 cm")
    deck = tmp_path / "two.deck"
    deck.write_text(text)
    assert main(["ensemble", str(deck), "--seeds", "2", "--processes", "1"]) == 0
    out = capsys.readouterr().out
    assert "spall_matched n/a: the flyer and the target are of different materials" in out, out
    seed_rows = [line.split() for line in out.splitlines() if line.split()[:1] == ["1"]]
    assert seed_rows[0][-2] == "n/a" and float(seed_rows[0][-3]) > 0, seed_rows
