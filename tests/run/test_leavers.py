"""Particles that leave the domain: the deck chooses stop (the run fails with a diagnostic) or
remove (the run goes on without them; their mass and energy are booked)."""

import numpy as np
import pytest

from sphinxpy.deck import parse_deck_text
from sphinxpy.errors import RunFailure
from sphinxpy.io.history import diagnostics
from sphinxpy.run import Simulation

DECK = """
title leavers
geometry 1d
time stop = 0.4 cfl = 0.3
resolution dx = 0.01 h_over_dx = 1.5
material gas eos = ideal-gas gamma = 1.4
domain lower = -0.1 upper = 1.0 {leave}
body box material = gas lower = 0.0 upper = 0.5 density = 1.0 pressure = 1e-3
body box material = gas lower = 0.7 upper = 0.75 density = 1.0 pressure = 1e-3 velocity = 1.0
"""


def simulation(leave):
    sim = Simulation(parse_deck_text(DECK.format(leave=leave), filename="leavers.deck"))
    sim.notify = lambda text: None
    sim.start()
    return sim


def test_stop_is_the_default():
    sim = simulation("")
    with pytest.raises(RunFailure, match="left the domain"):
        sim.advance_to(0.4)


def test_removed_particles_are_booked():
    """The debris body (5 particles, 0.05 g/cm^2) leaves; the run goes on; mass and energy left
    plus removed equal the initial ones (energy to 1e-4, the run's own drift)."""
    sim = simulation("leave = remove")
    start = diagnostics(sim.state)
    sim.advance_to(0.4)
    st, now = sim.state, diagnostics(sim.state)
    assert st.t == pytest.approx(0.4)
    assert st.n == 50, f"{st.n} particles left, expected the 50 of the slab"
    mass = now["mass"] + sim.removed("mass")
    assert abs(sim.removed("mass") - 0.05) < 1e-12, f"removed mass {sim.removed('mass')}, 0.05"
    assert abs(mass - start["mass"]) < 1e-12 * start["mass"], f"mass {mass} vs {start['mass']}"
    drift = (now["total"] + sim.removed("energy")) / start["total"] - 1.0
    assert abs(drift) < 1e-4, f"energy drift with the removed energy {drift:.2e} (tolerance 1e-4)"
    assert sim.removed("energy") > 0.4 * 0.5 * 0.05, \
        f"removed energy {sim.removed('energy'):.3g} below the debris' kinetic energy"


def test_select_keeps_every_field_of_the_chosen_particles():
    st = simulation("").state
    keep = np.arange(st.n) % 3 == 0
    part = st.select(keep)
    assert part.n == int(keep.sum())
    for name, arr in st.arrays().items():
        assert np.array_equal(getattr(part, name), arr[keep]), f"field {name} not selected"
