"""External gravity (sphinxpy/physics/gravity.py, fortran/external/ext_gravity.f90): free fall
is exact for the leapfrog, and kinetic + internal + potential energy is conserved."""

import csv

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.deck import parse_deck_text
from sphinxpy.io.history import diagnostics
from sphinxpy.run import Simulation

G = 1e-2      # [cm/us^2], strong so that the runs are short

DECK = """title  a gas box in gravity
geometry 2d
time stop = {stop}  cfl = 0.1
hydro density = summation
resolution dx = 0.05
material gas  eos = ideal-gas  gamma = 1.4
body box  material = gas  lower = 0 0  upper = 1 0.5  density = 1  energy = {e} &
          velocity = 0.01 0.02
gravity g = 0 -{g}
output every = {stop}
"""


def test_free_fall_follows_the_parabola_to_round_off():
    """A pressureless body (e = 0) falls as x0 + v0 t + g t^2 / 2 at every particle, to 1e-13
    of the displacement, whatever the time steps."""
    sim = Simulation(parse_deck_text(DECK.format(stop=10.0, e=0.0, g=G), filename="fall.deck"))
    x0, v0 = sim.state.x.copy(), sim.state.v.copy()
    sim.start()
    sim.advance_to(10.0)
    t = sim.state.t
    expect = x0 + v0 * t + 0.5 * np.array([0.0, -G, 0.0]) * t ** 2
    err = np.abs(sim.state.x - expect).max() / np.abs(expect - x0).max()
    print(f"\nfree fall over {sim.state.step} steps: error {err:.1e} of the displacement")
    assert sim.state.step > 10 and err < 1e-13, f"free fall error {err:.2e} (tolerance 1e-13)"
    assert np.abs(sim.state.v - (v0 + np.array([0.0, -G, 0.0]) * t)).max() < 1e-15


def test_total_energy_with_potential_is_conserved(tmp_path):
    """A gas box settling on a symmetry plane (the floor y = 0) under gravity: kinetic +
    internal - sum m g.x stays within 1e-4 of its start while the potential energy changes by
    far more; history.csv books the potential energy in its package column."""
    text = DECK.format(stop=8.0, e=0.01, g=G).replace("velocity = 0.01 0.02",
                                                       "velocity = 0 0") \
        + "boundary reflect  axis = y  position = 0\n"
    deck = parse_deck_text(text, filename="box.deck")
    sim = Simulation(deck)
    sim.run(tmp_path, progress=False)
    d0, d1 = sim.reference, diagnostics(sim.state, sim.controls)
    drift = abs(d1["total"] - d0["total"]) / abs(d0["total"])
    change = abs(d1["package"] - d0["package"]) / abs(d0["total"])
    print(f"\npotential energy change {change:.2e} of the total, total drift {drift:.1e}")
    assert change > 1e-3, "the test did not move the body in the field"
    assert drift < 1e-4, f"energy drift {drift:.2e} (tolerance 1e-4)"
    rows = list(csv.DictReader(open(tmp_path / "history.csv")))
    u = -float(sim.state.m @ (sim.state.x[:, 1] * -G))
    assert float(rows[-1]["package"]) == pytest.approx(u, rel=1e-12)


def test_no_gravity_costs_nothing():
    """Without a gravity section the control is zero and the core adds nothing."""
    deck = parse_deck_text(DECK.format(stop=1.0, e=1.0, g=G).replace("gravity g = 0 -", "$"),
                           filename="none.deck")
    assert core.Controls.from_deck(deck).gravity == (0.0, 0.0, 0.0)
