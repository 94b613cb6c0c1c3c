"""History output, tracers and the domain bound."""

import csv

import numpy as np
import pytest

from sphinxpy.deck import parse_deck_text
from sphinxpy.run import RunFailure, Simulation

from helpers import SOD

BASE = SOD.format(dx=0.0025, dx_right=0.02, density="summation", smoothing="density")


def run(tmp_path, extra):
    sim = Simulation(parse_deck_text(BASE + extra, filename="history-test.deck"))
    sim.run(tmp_path, progress=False)
    return sim


def rows(path):
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_history_has_every_output_and_small_drift(tmp_path):
    sim = run(tmp_path, "output every = 0.04\n")
    hist = rows(tmp_path / "history.csv")
    assert [float(r["t"]) for r in hist] == pytest.approx([0, 0.04, 0.08, 0.12, 0.16, 0.2])
    drift = max(abs(float(r["energy_drift"])) for r in hist)
    assert drift < 1e-3, f"energy drift {drift:.2e} > 1e-3"
    # the particles' mass (1.125 g less the kernel's lattice error, sphinxpy/run/setup.py)
    assert all(float(r["mass"]) == pytest.approx(sim.state.m.sum(), rel=1e-12) for r in hist)
    assert {r["limiter"] for r in hist} <= {"courant", "acceleration"}


def test_tracer_records_post_shock_velocity(tmp_path):
    """A gauge at x = 0.2 sees the shock (arrival 0.114) and then u* = 0.9275 (within 3%)."""
    sim = run(tmp_path, "output every = 0.05  tracer_every = 0.01\n"
                        "tracer gauge position = 0.2\ntracer far position = -0.9\n")
    recs = rows(tmp_path / "tracers.csv")
    gauge = [r for r in recs if r["tracer"] == "gauge"]
    times = [float(r["t"]) for r in gauge]
    assert times == pytest.approx(np.arange(0, 0.2001, 0.01)), times
    assert len([r for r in recs if r["tracer"] == "far"]) == len(gauge)
    index = int(np.flatnonzero(sim.state.id == int(gauge[0]["id"]))[0])
    assert abs(float(gauge[0]["x"]) - 0.2) <= 0.0101, "tracer is not a particle nearest 0.2"
    before = [float(r["vx"]) for r in gauge if float(r["t"]) <= 0.07]   # shock smeared over ~2h
    assert max(abs(v) for v in before) < 0.05, f"gauge moved before the shock: {before}"
    u_end = float(gauge[-1]["vx"])
    assert abs(u_end - 0.92745) < 0.03 * 0.92745, f"post-shock gauge velocity {u_end:.4f}"
    assert float(gauge[-1]["x"]) == pytest.approx(sim.state.x[index, 0], rel=1e-11)


def test_particle_leaving_the_domain_stops_the_run(tmp_path):
    """The free ends expand; with a domain of |x| <= 1.02 the run stops and names the exit."""
    with pytest.raises(RunFailure, match="left the domain"):
        run(tmp_path, "domain lower = -1.02 upper = 1.02\n")
    assert "left the domain" in (tmp_path / "failure.txt").read_text()
    assert (tmp_path / "restart_failed.h5").exists()


def test_progress_log_lines_when_not_a_terminal(capsys, monkeypatch):
    """Off a terminal the progress display writes plain log lines (time, step, dt, rate, ETA)."""
    from sphinxpy.run import control as run_module
    sim = Simulation(parse_deck_text(BASE, filename="progress.deck"))
    sim.start()
    reporter = run_module.ProgressReporter(0.2)
    reporter.tty = False
    reporter.last = -1e9                      # due for a line now
    sim.advance_to(0.05)
    reporter(sim)
    err = capsys.readouterr().err
    assert err.endswith("\n") and "\r" not in err
    for part in ("t = 5.0000e-02 us", "step", "dt =", "steps/s", "ETA"):
        assert part in err, f"'{part}' missing from progress line {err!r}"
