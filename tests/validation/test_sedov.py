"""Sedov-Taylor blast against the similarity solution: the constant xi0 against Kamm & Timmes
(2007), and the 2D Cartesian (cylindrical) blast's shock radius within 3%, energy conserved."""

import numpy as np
import pytest

from sphinxpy.analysis.sedov import shock_radius, xi0
from sphinxpy.deck import parse_deck_text, read_deck
from sphinxpy.io.history import diagnostics
from sphinxpy.run import Simulation

from helpers import DECKS

SHOCK_TOL, ENERGY_TOL = 0.03, 1e-3


@pytest.mark.parametrize("symmetry, published", [("spherical", 1.0328), ("cylindrical", 1.0040)])
def test_xi0_is_the_published_one(symmetry, published):
    """xi0 for gamma = 1.4 to the 4 decimals of Kamm & Timmes (2007), LA-UR-07-2849."""
    got = xi0(symmetry, 1.4)
    assert abs(got - published) < 6e-5, f"xi0 {got:.5f}, published {published} (tolerance 6e-5)"


def check_sedov(name, symmetry, copies):
    """Run a Sedov deck that holds 1/copies of the blast (a quarter, an octant) to its stop
    time: the density peak of the binned radial profile (bins of dx) lies within 3% of R(t),
    the total energy is conserved."""
    sim = Simulation(read_deck(DECKS / f"{name}.deck"))
    sim.start()
    start = diagnostics(sim.state)["total"]
    t_end = sim.deck.section("time")["stop"]
    sim.advance_to(t_end)
    st = sim.state
    r = np.linalg.norm(st.x, axis=1)
    exact = float(shock_radius(t_end, copies * start, symmetry, 1.4))
    dx = sim.deck.section("resolution")["dx"]
    edges = np.arange(0.0, 1.5 * exact, dx)
    count, _ = np.histogram(r, edges)
    total, _ = np.histogram(r, edges, weights=st.rho)
    peak = int(np.argmax(total / np.maximum(count, 1)))
    radius = 0.5 * (edges[peak] + edges[peak + 1])
    error = radius / exact - 1.0
    drift = diagnostics(st)["total"] / start - 1.0
    print(f"{name}: {st.n} particles, shock {radius:.4f} cm, exact {exact:.4f} ({error:+.2%}), "
          f"energy drift {drift:+.1e}")
    assert abs(error) < SHOCK_TOL, (f"{name}: shock radius {radius:.4f} cm, exact {exact:.4f}: "
                                    f"{error:+.2%} (tolerance {SHOCK_TOL:.0%})")
    assert abs(drift) < ENERGY_TOL, f"{name}: energy drift {drift:.2e} (tolerance {ENERGY_TOL:g})"


#: The shock front of the axis row (r < dx) of the RZ blast lags that of all the rows (docs/
#: geometry.md): measured -9.0% at dx = 0.015 cm and -4.9% at 0.01 cm; it is held to this
#: tolerance, the shock radius of all the rows to SHOCK_TOL.
AXIS_TOL = 0.10


def shock_front(radius, rho, edges):
    """The outermost bin centre [cm] of a binned radial profile whose mean density exceeds the
    midpoint between the ambient density (the outermost bin) and the profile's peak: the
    front of the shock, robust to the flat or spiky top that an argmax hops along."""
    count, _ = np.histogram(radius, edges)
    total, _ = np.histogram(radius, edges, weights=rho)
    profile = total / np.maximum(count, 1)
    filled = np.nonzero(count)[0]
    ambient = profile[filled[-1]]
    above = np.nonzero(profile > 0.5 * (ambient + profile.max()))[0]
    return 0.5 * (edges[above[-1]] + edges[above[-1] + 1])


def check_sedov_rz(dx):
    """The spherical blast in RZ (decks/sedov_rz.deck at spacing dx [cm]): the density peak of
    the binned spherical-radius profile (bins of dx) of all particles within SHOCK_TOL of R(t),
    the shock front of the axis row r < dx within AXIS_TOL of that of all the rows, the total
    energy conserved."""
    text = (DECKS / "sedov_rz.deck").read_text().replace("dx = 0.01 ", f"dx = {dx} ")
    sim = Simulation(parse_deck_text(text, filename="sedov_rz.deck"))
    sim.start()
    start = diagnostics(sim.state)["total"]
    t_end = sim.deck.section("time")["stop"]
    sim.advance_to(t_end)
    st = sim.state
    exact = float(shock_radius(t_end, 2.0 * start, "spherical", 1.4))   # a half space: E / 2
    radius = np.hypot(st.x[:, 0], st.x[:, 1])
    edges = np.arange(0.0, 1.5 * exact, dx)
    count, _ = np.histogram(radius, edges)
    total, _ = np.histogram(radius, edges, weights=st.rho)
    k = int(np.argmax(total / np.maximum(count, 1)))
    shock = 0.5 * (edges[k] + edges[k + 1])
    axis = st.x[:, 1] < dx
    front, axis_front = shock_front(radius, st.rho, edges), shock_front(radius[axis],
                                                                        st.rho[axis], edges)
    error, axis_lag = shock / exact - 1.0, axis_front / front - 1.0
    drift = diagnostics(st)["total"] / start - 1.0
    print(f"sedov_rz dx {dx}: {st.n} particles, shock {shock:.4f} cm, exact {exact:.4f} "
          f"({error:+.2%}), front {front:.4f} cm, axis row's front {axis_front:.4f} cm "
          f"({axis_lag:+.2%}), energy drift {drift:+.1e}")
    assert abs(error) < SHOCK_TOL, (f"shock radius {shock:.4f} cm, exact {exact:.4f}: "
                                    f"{error:+.2%} (tolerance {SHOCK_TOL:.0%})")
    assert abs(axis_lag) < AXIS_TOL, (f"axis row's shock front {axis_front:.4f} cm against "
                                      f"{front:.4f} cm of all the rows: {axis_lag:+.2%} "
                                      f"(tolerance {AXIS_TOL:.0%})")
    assert abs(drift) < ENERGY_TOL, f"energy drift {drift:.2e} (tolerance {ENERGY_TOL:g})"


def test_sedov_rz_coarse():
    """The RZ blast at dx = 0.015 cm (6,400 particles)."""
    check_sedov_rz(0.015)


@pytest.mark.slow
def test_sedov_rz():
    """The RZ blast of the deck, dx = 0.01 cm (14,400 particles)."""
    check_sedov_rz(0.01)


def test_sedov_2d_shock_radius_and_energy():
    check_sedov("sedov_2d", "cylindrical", copies=4)
