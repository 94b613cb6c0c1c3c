"""Sod's shock tube (decks/sod.deck, gamma = 1.4, t = 0.2) against the exact Riemann solution,
with the default settings (issue 12, point 3): L1(rho) over the wave fan converges at an observed
order of at least 0.9 from 400 to 1600 particles per cm of the left state, the star pressure and
velocity on the plateaus are within 0.5% at 1600, and mass, momentum and energy are conserved."""

import numpy as np
import pytest

from sphinxpy.analysis.convergence import measure, variant_deck
from sphinxpy.analysis.known_answers import RiemannAnswer
from sphinxpy.deck import parse_deck_text, read_deck
from sphinxpy.run import Simulation, diagnostics

from helpers import DECKS, simulate

RESOLUTIONS = (400, 800, 1600)
SOD = read_deck(DECKS / "sod.deck")


def answer():
    return RiemannAnswer((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4, 0.0, 0.2, (-1.0, 1.0))


@pytest.fixture(scope="module")
def runs():
    return {n: measure(variant_deck(SOD, n)) for n in RESOLUTIONS}


def test_density_converges_at_first_order(runs):
    """L1(rho) falls at an observed order >= 0.9 on each doubling, 400 -> 800 -> 1600."""
    errors = [runs[n].errors["L1(rho)"] for n in RESOLUTIONS]
    orders = np.log(np.array(errors[:-1]) / errors[1:]) / np.log(2.0)
    print(f"Sod L1(rho): {', '.join(f'{e:.3e}' for e in errors)}; orders "
          f"{', '.join(f'{o:.2f}' for o in orders)}")
    assert errors[0] < 6e-3, f"L1(rho) {errors[0]:.3e} at 400 particles/cm > 6e-3"
    assert np.all(orders >= 0.9), f"observed orders {orders} below 0.9"


def test_star_state_within_half_a_percent(runs):
    """p* = 0.30313 and u* = 0.92745 on the plateaus at 1600 particles per cm, within 0.5%."""
    errors = runs[1600].errors
    print(f"Sod at 1600/cm: p* {errors['p*']:+.2e}, u* {errors['u*']:+.2e}")
    for key in ("p*", "u*"):
        assert abs(errors[key]) < 5e-3, f"{key} off by {errors[key]:+.2e} (tolerance 0.5%)"


def test_conservation():
    """Mass exact, momentum to round-off, total energy to 1e-3 relative (400 particles/cm)."""
    sim = Simulation(variant_deck(SOD, 400))
    mass = sim.state.m.sum()
    sim.start()
    sim.advance_to(0.2)
    d = diagnostics(sim.state)
    scale = float(np.sum(sim.state.m * np.abs(sim.state.v[:, 0])))
    assert abs(d["px"]) < 1e-13 * scale, f"momentum {d['px']:.3e} (scale {scale:.3e})"
    drift = abs(d["total"] - sim.reference["total"]) / sim.reference["total"]
    print(f"energy drift {drift:.2e}")
    assert drift < 1e-3, f"total energy drift {drift:.2e} > 1e-3"
    assert d["mass"] == mass


@pytest.mark.parametrize("density,smoothing,tolerance", [
    # measured at 400/cm: 0.0133, 0.0130, 0.0048, 0.0521
    ("continuity", "density", 0.015), ("continuity", "rate", 0.015), ("summation", "rate", 0.006),
    # A fixed h cannot follow the rarefaction (h/dx falls from 1.1 to ~0.5 there): looser bound.
    ("summation", "fixed", 0.06)])
def test_other_density_and_smoothing_modes(density, smoothing, tolerance):
    """Continuity density (eq. 1), dh/dt = (h/d) div v and fixed h also solve Sod (400/cm, the
    default kernel and h/dx)."""
    text = (DECKS / "sod.deck").read_text().replace(
        "density = summation  smoothing = density", f"density = {density}  smoothing = {smoothing}")
    sim = simulate(parse_deck_text(text, filename="sod-modes.deck"), 0.2)
    err = answer().errors(sim)["L1(rho)"]
    print(f"{density}/{smoothing}: L1(rho) = {err:.5f}")
    assert err <= tolerance, f"{density}/{smoothing}: L1 density error {err:.4f} > {tolerance}"
